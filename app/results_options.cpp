#include "app/results_options.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <stdexcept>

#include "record/h5_results.hpp"
#include "sim/io/file_rules.hpp"
#include "web/selection.hpp"

namespace shoal {

namespace {

SeriesSelection selection_of(const ResultsOptions& o, const Mission& m) {
    const auto& followers = m.vehicles.followers;
    SeriesSelection s = default_selection(int(followers.size()));
    if (!o.series.empty()) {
        try {
            s.series = parse_series(o.series);
        } catch (const std::invalid_argument& e) {
            throw std::runtime_error(std::string("--series: ") + e.what());
        }
    }
    if (!o.vehicles.empty()) {
        std::vector<std::string> names;
        for (const auto& f : followers) names.push_back(f.name);
        try {
            s.followers = parse_vehicles(o.vehicles, names, "--vehicles");
        } catch (const std::exception& e) {  // the API's refusal (web/selection.cpp)
            throw std::runtime_error(std::string("--vehicles: ") + e.what());
        }
    }
    return s;
}

}  // namespace

void add_results_options(CLI::App& command, ResultsOptions& o) {
    command.add_option("--format", o.format, "the series file: csv or h5 (HDF5)")
        ->check(CLI::IsMember({"csv", "h5"}))
        ->capture_default_str();
    command.add_flag("--tidy", o.tidy,
                     "timeseries.csv in long form: t, vehicle, quantity, component, value");
    command.add_option("--series", o.series,
                       "the series written, comma-separated (default: those of timeseries.csv), "
                       "named as GET /api/v1/history names them (docs/api.md)");
    command.add_option("--vehicles", o.vehicles,
                       "the followers written: 1-based indexes, ranges and names, as the API's "
                       "?vehicles= (docs/api.md)");
}

ResultsFile::ResultsFile(const ResultsOptions& o, const Mission& mission) {
    const bool h5 = o.format == "h5";
    if (o.tidy && h5) {
        throw std::runtime_error("--tidy is a layout of timeseries.csv; not with --format h5");
    }
    SeriesSelection selection = selection_of(o, mission);
    path_ = (std::filesystem::path(o.dir) / (h5 ? "timeseries.h5" : "timeseries.csv")).string();
    std::filesystem::create_directories(o.dir);
    check_write_target(path_);
    if (h5) {
        check_write_target(path_ + ".part");
        writer_ = std::make_unique<H5Results>(path_, std::move(selection));
        return;
    }
    csv_.open(path_);
    if (!csv_) throw std::runtime_error("cannot write " + path_);
    writer_ = std::make_unique<TimeseriesCsv>(csv_, o.tidy ? CsvLayout::tidy : CsvLayout::wide,
                                              std::move(selection));
}

void ResultsFile::check() const {
    if (csv_.is_open() && !csv_) throw std::runtime_error("cannot write " + path_);
}

}  // namespace shoal
