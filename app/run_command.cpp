#include "app/run_command.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include "app/exit_codes.hpp"
#include "app/mission_argument.hpp"
#include "app/results_options.hpp"
#include "record/recorder.hpp"
#include "sim/engine/model.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/live/run.hpp"
#include "sim/mission/mission_docs.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/mission_theorems.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {

namespace {

void print_progress(double fraction) {
    const int width = 40, filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r[%.*s%*s] %3d %%", filled, "########################################",
                 width - filled, "", static_cast<int>(fraction * 100.0));
    std::fflush(stderr);
}

int cmd_run(const MissionArgument& argument, std::optional<double> t_end,
            const ResultsOptions& results, bool bench, const RecorderOptions& record, int threads) {
    const std::string& path = argument.path;
    const Mission mission = argument.load();
    const std::string& out_dir = results.dir;
    RunOptions options;
    options.t_end = t_end;
    options.threads = threads;
    std::optional<Recorder> recorder;
    if (!record.path.empty()) {
        recorder.emplace(record);
        options.observer = &*recorder;
    }
    std::optional<ResultsFile> series;
    if (!out_dir.empty() && !bench) {
        series.emplace(results, mission);  // makes the folder
        check_write_target((std::filesystem::path(out_dir) / "metrics.json").string());
        options.samples = &series->writer();
    }
    const bool show_progress = !bench && isatty(STDERR_FILENO);
    if (show_progress) options.progress = print_progress;
    const auto start = std::chrono::steady_clock::now();
    const RunResult result = run_mission(mission, options);
    const std::optional<RecorderStats> recorded =
        recorder ? std::optional<RecorderStats>(recorder->finish()) : std::nullopt;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (show_progress) std::fprintf(stderr, "\r%60s\r", "");
    if (recorded) {
        if (!recorded->error.empty()) {
            throw std::runtime_error("recording " + record.path + ": " + recorded->error);
        }
        std::fprintf(stderr, "shoal run: recorded %ld samples to %s (%.2f MB)\n", recorded->samples,
                     record.path.c_str(), static_cast<double>(recorded->bytes) / 1e6);
    }
    if (bench) {
        std::printf("%s: %.3f s wall for %.0f s simulated (%s)\n", path.c_str(), wall,
                    result.metrics.t_end, status_name(result.metrics.status).c_str());
    } else {
        std::cout << format_report(result.metrics);
        std::printf("\nwall time %.3f s, state hash %016llx\n", wall,
                    static_cast<unsigned long long>(result.hash));
    }
    if (series) series->check();
    if (!out_dir.empty() && !bench) {
        std::ofstream metrics(std::filesystem::path(out_dir) / "metrics.json");
        metrics << metrics_to_json(result.metrics).dump(2) << '\n';
        if (!metrics) throw std::runtime_error("cannot write " + out_dir + "/metrics.json");
    }
    return result.metrics.status == RunStatus::diverged ? kExitDiverged : kExitOk;
}

int cmd_bounds(const MissionArgument& argument) {
    const Mission m = argument.load();
    const Bounds b = calc_mission_bounds(m);
    std::printf("%s: n = %d followers\n", m.name.c_str(), b.n);
    std::printf("  lambda2(sym L)         = %.6f\n", b.lambda2);
    std::printf("  lambda_min(sym(L+R))   = %.6f\n", b.lambda_min);
    std::printf("  a_i0,min               = %.6f\n", b.leader_weight_min);
    for (int k = 0; k < 6; ++k)
        std::printf("  varpi_%d                = %.6f\n", k + 1, b.varpi[k]);
    std::printf("  T_d (Theorem 1)        = %.3f s   (article: ~30 s)\n", b.T_d);
    std::printf("  T_e (Theorem 2)        = %.3f s   (article: ~15 s)\n", b.T_e);
    std::printf("  T_s (Theorem 3)        = %.3f s   (article: ~102 s; Omega = %.3g)\n", b.T_s,
                m.bounds.omega);
    const PathPeaks peaks = leader_peak_accelerations(m);
    std::printf("  sup |U_0| x y z        = %.6g m/s^2 (%s)\n", peaks.position.value,
                describe_peak(peaks.position).c_str());
    std::printf("  sup |U_0| theta psi    = %.6g rad/s^2 (%s)\n", peaks.angle.value,
                describe_peak(peaks.angle).c_str());
    for (const auto& w : theorem_warnings(m)) std::printf("  warning: %s\n", w.c_str());
    return kExitOk;
}

int cmd_validate(const MissionArgument& argument) {
    const Mission m = argument.load();
    std::printf("%s: valid mission '%s' (%zu followers)\n", argument.path.c_str(), m.name.c_str(),
                m.vehicles.followers.size());
    for (const auto& w : theorem_warnings(m)) std::printf("  warning: %s\n", w.c_str());
    return kExitOk;
}

}  // namespace

struct RunCommandLine::Options {
    CLI::App* run = nullptr;
    CLI::App* bounds = nullptr;
    CLI::App* validate = nullptr;
    CLI::App* mission_docs = nullptr;
    MissionArgument mission;
    std::optional<double> t_end;
    ResultsOptions results;
    bool bench = false;
    int threads = 1;
    RecorderOptions record;
    std::string docs_file;
};

RunCommandLine::RunCommandLine(CLI::App& app) : options_(std::make_unique<Options>()) {
    Options& o = *options_;
    o.run = app.add_subcommand(
        "run", "simulate a mission headless as fast as possible and print its report");
    add_mission_argument(*o.run, o.mission, "mission file (JSON)");
    o.run->add_option("--t-end", o.t_end, "stop at this simulated time, s")
        ->check(CLI::PositiveNumber);
    o.run->add_option("--out", o.results.dir,
                      "write metrics.json and timeseries.csv (or .h5) into this folder");
    add_results_options(*o.run, o.results);
    o.run->add_flag("--bench", o.bench, "time the run only (no files, no report)");
    o.run->add_option("--threads", o.threads, kThreadsHelp)
        ->check(CLI::Range(1, kMaxThreads))
        ->capture_default_str();
    o.record.when_full = RecorderOptions::WhenFull::block;  // headless: lose nothing
    o.run->add_option("--record", o.record.path,
                      "record the run to this MCAP file (docs/recordings.md)");
    o.run->add_flag("--record-messages", o.record.messages,
                    "also record every message sent and delivered");

    o.bounds = app.add_subcommand(
        "bounds", "print the Theorem 1-3 bounds T_d, T_e, T_s and the graph quantities");
    add_mission_argument(*o.bounds, o.mission, "mission file (JSON)");
    o.validate = app.add_subcommand(
        "validate", "check a mission file; exit 2 with the reason if it is refused");
    add_mission_argument(*o.validate, o.mission, "mission file (JSON)");

    o.mission_docs = app.add_subcommand(
        "mission-docs",
        "print the mission field table of docs/missions.md (from sim/mission/mission_fields.hpp)");
    o.mission_docs->add_option("--write", o.docs_file,
                               "replace the table in this markdown file instead");
}

RunCommandLine::~RunCommandLine() = default;

std::optional<int> RunCommandLine::run() const {
    const Options& o = *options_;
    if (*o.run) return cmd_run(o.mission, o.t_end, o.results, o.bench, o.record, o.threads);
    if (*o.bounds) return cmd_bounds(o.mission);
    if (*o.validate) return cmd_validate(o.mission);
    if (*o.mission_docs) {
        if (o.docs_file.empty()) {
            std::fputs(mission_field_table().c_str(), stdout);
        } else {
            write_field_table(o.docs_file);
        }
        return kExitOk;
    }
    return std::nullopt;
}

}  // namespace shoal
