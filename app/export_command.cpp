#include "app/export_command.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "app/exit_codes.hpp"
#include "app/results_options.hpp"
#include "record/recording.hpp"
#include "sim/engine/model.hpp"

namespace shoal {

struct ExportCommandLine::Options {
    CLI::App* command = nullptr;
    std::string recording;
    ResultsOptions results;
};

ExportCommandLine::ExportCommandLine(CLI::App& app) : options_(std::make_unique<Options>()) {
    Options& o = *options_;
    o.command = app.add_subcommand(
        "export", "write a recording's samples as timeseries.h5 or timeseries.csv (as run --out)");
    o.command->add_option("recording", o.recording, "a recording (.mcap) of run or serve")
        ->required()
        ->check(CLI::ExistingFile);
    o.command->add_option("--to", o.results.format, "h5 (HDF5) or csv")
        ->required()
        ->check(CLI::IsMember({"csv", "h5"}));
    o.command->add_option("--out", o.results.dir, "the folder to write into")->required();
    add_results_options(*o.command, o.results);
    o.command->remove_option(o.command->get_option("--format"));  // --to says it
}

ExportCommandLine::~ExportCommandLine() = default;

// Every sample in the recording's order, laid out by the first mission's followers: a session
// that replaced the mission by one with other followers is refused (its samples would not share
// the follower axis). Series computed against the offsets (formation_error, ...) use the first
// mission's; the recorded ones are exported as recorded.
std::optional<int> ExportCommandLine::run() const {
    const Options& o = *options_;
    if (!*o.command) return std::nullopt;
    const Recording recording(o.recording);
    if (recording.missions().empty() || recording.size() == 0) {
        throw std::runtime_error(o.recording + " holds no mission or no sample to export");
    }
    const Mission& first = recording.missions().front().mission;
    for (const auto& r : recording.missions()) {
        if (r.mission.vehicles.followers.size() != first.vehicles.followers.size()) {
            throw std::runtime_error(o.recording + ": revision " + std::to_string(r.revision) +
                                     " at t = " + std::to_string(r.t) + " s has " +
                                     std::to_string(r.mission.vehicles.followers.size()) +
                                     " followers, the first mission " +
                                     std::to_string(first.vehicles.followers.size()) +
                                     "; export a recording of one fleet");
        }
    }
    const auto model = make_model(first, 1);
    ResultsFile file(o.results, first);
    SampleWriter& writer = file.writer();
    writer.begin(*model);
    recording.samples(0, recording.size(),
                      [&](std::size_t, const recording::Sample& s) { writer.add(s.record); });
    writer.finish();
    file.check();
    std::printf("%s: %zu samples of %zu followers from %s\n", file.path().c_str(), recording.size(),
                first.vehicles.followers.size(), o.recording.c_str());
    if (recording.recovery()) {
        std::printf("  the recording was cut short: its samples up to the last whole chunk\n");
    }
    return kExitOk;
}

}  // namespace shoal
