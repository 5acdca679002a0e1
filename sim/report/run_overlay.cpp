#include "sim/report/run_overlay.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <optional>

#include "sim/io/file_rules.hpp"
#include "sim/live/sample_series.hpp"
#include "sim/report/timeseries.hpp"

namespace shoal {

namespace {

std::size_t columns_of(const SampleSeries& s, std::size_t n) {
    return static_cast<std::size_t>(s.width) * (s.scope == SeriesScope::leader ? 1 : n);
}

int vehicle_index(const RunOverlay& o, std::string_view name) {
    const auto it = std::find(o.vehicles.begin(), o.vehicles.end(), name);
    return it == o.vehicles.end() ? -1 : static_cast<int>(it - o.vehicles.begin());
}

std::optional<double> parse_value(std::string_view text) {
    if (text == "nan" || text == "-nan") return NAN;
    if (text == "inf") return INFINITY;
    if (text == "-inf") return -INFINITY;
    double v = 0;
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return std::nullopt;
    return v;
}

std::vector<std::string_view> split_line(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = line.find(',', start);
        out.push_back(line.substr(start, comma - start));
        if (comma == std::string_view::npos) return out;
        start = comma + 1;
    }
}

// Where a timeseries.csv column goes: a table series, a follower (-1: the leader's), a component.
struct Place {
    const SampleSeries* series = nullptr;
    int vehicle = -1, k = 0;
};

// The column's place, by the longest block suffix that matches (so "AUV1_d_hat_x" is d_hat's, not
// a follower "AUV1_d" of "hat_x"); the follower's name is what precedes it.
std::optional<Place> place_of(std::string_view column, std::vector<std::string>& vehicles) {
    const SampleSeries* best = nullptr;
    std::size_t best_length = 0;
    int best_k = 0;
    for (const SampleSeries& s : sample_series()) {
        if (s.csv == nullptr) continue;
        for (int k = 0; k < s.width; ++k) {
            const std::string block =
                s.width == 1 ? std::string(s.csv) : std::string(s.csv) + "_" + kAxisNames[k];
            if (s.scope == SeriesScope::leader) {
                if (column == block) return Place{&s, -1, k};
                continue;
            }
            const std::string suffix = "_" + block;
            if (column.size() > suffix.size() && column.ends_with(suffix) &&
                suffix.size() > best_length) {
                best = &s, best_length = suffix.size(), best_k = k;
            }
        }
    }
    if (best == nullptr) return std::nullopt;
    const std::string name(column.substr(0, column.size() - best_length));
    auto it = std::find(vehicles.begin(), vehicles.end(), name);
    if (it == vehicles.end()) it = vehicles.insert(vehicles.end(), name);
    return Place{best, static_cast<int>(it - vehicles.begin()), best_k};
}

// What `stored` minus `reference` is, column by column (the reference a leader series).
std::vector<std::vector<double>> minus_leader(const std::vector<std::vector<double>>& stored,
                                              const std::vector<std::vector<double>>& reference) {
    std::vector<std::vector<double>> out = stored;
    for (std::size_t c = 0; c < out.size(); ++c) {
        const std::vector<double>& r = reference[c % reference.size()];
        for (std::size_t j = 0; j < out[c].size(); ++j) out[c][j] -= r[j];
    }
    return out;
}

}  // namespace

std::span<const double> RunOverlay::follower(std::string_view s, std::string_view name,
                                             int k) const {
    const auto it = series.find(s);
    const SampleSeries* info = find_series(s);
    const int i = vehicle_index(*this, name);
    if (it == series.end() || info == nullptr || i < 0 || k < 0 || k >= info->width) return {};
    return it->second[static_cast<std::size_t>(i * info->width + k)];
}

std::span<const double> RunOverlay::leader(std::string_view s, int k) const {
    const auto it = series.find(s);
    if (it == series.end() || k < 0 || static_cast<std::size_t>(k) >= it->second.size()) return {};
    return it->second[static_cast<std::size_t>(k)];
}

OverlayBuilder::OverlayBuilder(std::string name, std::string source,
                               std::vector<std::string> vehicles) {
    overlay_.name = std::move(name);
    overlay_.source = std::move(source);
    overlay_.vehicles = std::move(vehicles);
    for (const SampleSeries& s : sample_series()) {
        if (!s.history) continue;
        auto& columns = overlay_.series[s.name];
        columns.resize(columns_of(s, overlay_.vehicles.size()));
        for (auto& c : columns) columns_.push_back(&c);
    }
}

bool OverlayBuilder::add(const HistoryRow& row) {
    if (ended_) return false;
    if (!overlay_.t.empty() && !(row.t > overlay_.t.back())) {
        ended_ = true;
        note("the run went back to t = " + std::to_string(row.t) +
             " s after t = " + std::to_string(overlay_.t.back()) +
             " s (a reset or a new mission): shown up to there");
        return false;
    }
    if (row.values.size() != columns_.size())
        throw OverlayRefused(overlay_.source + ": a sample at t = " + std::to_string(row.t) +
                             " has another fleet than the first");
    if ((overlay_.t.size() + 1) * (columns_.size() + 1) > kMaxOverlayValues)
        throw OverlayRefused(overlay_.source + ": " + std::to_string(overlay_.vehicles.size()) +
                                 " followers over more than " + std::to_string(overlay_.t.size()) +
                                 " samples is more than the " + std::to_string(kMaxOverlayValues) +
                                 " values an overlay may hold",
                             "too_large");
    overlay_.t.push_back(row.t);
    for (std::size_t c = 0; c < columns_.size(); ++c) columns_[c]->push_back(row.values[c]);
    return true;
}

RunOverlay OverlayBuilder::finish() {
    if (overlay_.t.empty()) throw OverlayRefused(overlay_.source + ": holds no samples");
    return std::move(overlay_);
}

RunOverlay read_results_overlay(const std::string& folder, std::string name) {
    const std::string path = (std::filesystem::path(folder) / "timeseries.csv").string();
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0) {
        const bool h5 = std::filesystem::exists(std::filesystem::path(folder) / "timeseries.h5");
        throw OverlayRefused(folder + ": no timeseries.csv in it" +
                                 (h5 ? std::string(" (its timeseries.h5 is not read: run with "
                                                   "--format csv, or record the run with --record)")
                                     : std::string(" (a `shoal run --out` folder holds one)")),
                             "not_found");
    }
    std::string text;
    try {
        text = read_regular_file(path, kMaxSampleFileBytes, "results table");
    } catch (const FileRefused& e) {
        throw OverlayRefused(e.what());
    }
    std::string_view rest(text);
    const auto next_line = [&rest]() {
        const std::size_t end = rest.find('\n');
        std::string_view line = rest.substr(0, end);
        rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 1);
        if (line.ends_with('\r')) line.remove_suffix(1);
        return line;
    };
    const std::vector<std::string_view> header = split_line(next_line());
    if (header.size() == 5 && header[1] == "vehicle" && header[2] == "quantity")
        throw OverlayRefused(path +
                             ": the tidy layout (--tidy) is not read; write the wide one (the "
                             "default) to compare with it");
    if (header.empty() || header[0] != "t")
        throw OverlayRefused(path + ": not a shoal timeseries.csv (its first column is not t)");
    std::vector<std::string> vehicles;
    std::vector<std::optional<Place>> places;
    for (std::size_t c = 1; c < header.size(); ++c) places.push_back(place_of(header[c], vehicles));

    RunOverlay o;
    o.name = std::move(name);
    o.source = folder;
    o.vehicles = vehicles;
    // The file's series, all columns of all vehicles, NaN until read.
    std::map<std::string, std::vector<std::vector<double>>, std::less<>> read;
    for (const auto& p : places) {
        if (p) read[p->series->name].resize(columns_of(*p->series, vehicles.size()));
    }
    std::size_t line_number = 1;
    while (!rest.empty()) {
        const std::string_view line = next_line();
        ++line_number;
        if (line.empty()) continue;
        const std::vector<std::string_view> cells = split_line(line);
        const auto where = [&] { return path + ":" + std::to_string(line_number) + ": "; };
        if (cells.size() != header.size())
            throw OverlayRefused(where() + std::to_string(cells.size()) +
                                 " cells, the header has " + std::to_string(header.size()));
        const std::optional<double> t = parse_value(cells[0]);
        if (!t || !std::isfinite(*t)) throw OverlayRefused(where() + "t is not a number");
        if (!o.t.empty() && !(*t > o.t.back())) {
            o.notes.push_back("t goes back at line " + std::to_string(line_number) +
                              ": shown up to there");
            break;
        }
        if ((o.t.size() + 1) * header.size() > kMaxOverlayValues)
            throw OverlayRefused(path + ": more than the " + std::to_string(kMaxOverlayValues) +
                                     " values an overlay may hold",
                                 "too_large");
        o.t.push_back(*t);
        for (auto& [series, columns] : read) {
            for (auto& c : columns) c.push_back(NAN);
        }
        for (std::size_t c = 1; c < cells.size(); ++c) {
            const auto& p = places[c - 1];
            if (!p) continue;
            const std::optional<double> v = parse_value(cells[c]);
            if (!v)
                throw OverlayRefused(where() + "column " + std::string(header[c]) +
                                     " is not a number: '" + std::string(cells[c]) + "'");
            const std::size_t column =
                static_cast<std::size_t>(std::max(p->vehicle, 0) * p->series->width + p->k);
            read[p->series->name][column].back() = *v;
        }
    }
    if (o.t.empty()) throw OverlayRefused(path + ": holds no samples");
    if (vehicles.empty()) throw OverlayRefused(path + ": holds no follower's series");

    for (auto& [series, columns] : read) {
        if (find_series(series)->history) o.series[series] = columns;
    }
    const auto derive = [&](const char* out, const char* of, const char* reference) {
        if (read.count(of) && read.count(reference))
            o.series[out] = minus_leader(read[of], read[reference]);
    };
    derive("velocity_error", "v", "leader_v");
    derive("p_hat_error", "p_hat", "leader");
    derive("v_hat_error", "v_hat", "leader_v");
    for (const SampleSeries& s : sample_series()) {
        if (!s.history || o.holds(s.name)) continue;
        o.notes.push_back(std::string(s.name) +
                          (std::string_view(s.name) == "formation_error"
                               ? ": timeseries.csv does not hold the offsets in force (record the "
                                 "run with --record to compare it)"
                               : ": not in timeseries.csv (written without it, --series)"));
    }
    return o;
}

}  // namespace shoal
