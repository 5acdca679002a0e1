// shoal: the command line. `run` simulates a mission headless and prints its report, `bounds`
// prints the theorem bounds, `validate` checks a mission file, `compare` writes the article's
// Section 4 report, `serve` runs it live behind the HTTP API and its console, in a window or for
// browsers (app/serve.cpp), `snapshot` and `console` draw the mission console off-screen or in
// a window (app/console.cpp).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "app/console.hpp"
#include "app/replay.hpp"
#include "app/serve.hpp"
#include "app/size.hpp"
#include "app/sweep.hpp"
#include "record/recorder.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/live/run.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_docs.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/report/metrics.hpp"
#include "study/compare.hpp"
#include "study/process.hpp"
#include "study/sweep_spec.hpp"
#include "ui/remote_console.hpp"

namespace {

// Exit codes: distinct, so scripts can tell a refused mission from a diverged run.
constexpr int kExitOk = 0;
constexpr int kExitError = 1;
constexpr int kExitInvalidMission = 2;
constexpr int kExitDiverged = 3;

void print_progress(double fraction) {
    const int width = 40, filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r[%.*s%*s] %3d %%", filled, "########################################",
                 width - filled, "", static_cast<int>(fraction * 100.0));
    std::fflush(stderr);
}

int cmd_run(const std::string& path, std::optional<double> t_end, const std::string& out_dir,
            bool bench, const shoal::RecorderOptions& record, int threads) {
    const shoal::Mission mission = shoal::load_mission_file(path);
    shoal::RunOptions options;
    options.t_end = t_end;
    options.threads = threads;
    std::optional<shoal::Recorder> recorder;
    if (!record.path.empty()) {
        recorder.emplace(record);
        options.observer = &*recorder;
    }
    std::ofstream csv;
    if (!out_dir.empty() && !bench) {
        std::filesystem::create_directories(out_dir);
        shoal::check_write_target((std::filesystem::path(out_dir) / "timeseries.csv").string());
        shoal::check_write_target((std::filesystem::path(out_dir) / "metrics.json").string());
        csv.open(std::filesystem::path(out_dir) / "timeseries.csv");
        if (!csv) throw std::runtime_error("cannot write " + out_dir + "/timeseries.csv");
        options.timeseries = &csv;
    }
    const bool show_progress = !bench && isatty(STDERR_FILENO);
    if (show_progress) options.progress = print_progress;
    const auto start = std::chrono::steady_clock::now();
    const shoal::RunResult result = shoal::run_mission(mission, options);
    const std::optional<shoal::RecorderStats> recorded =
        recorder ? std::optional<shoal::RecorderStats>(recorder->finish()) : std::nullopt;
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
                    result.metrics.t_end, shoal::status_name(result.metrics.status).c_str());
    } else {
        std::cout << shoal::format_report(result.metrics);
        std::printf("\nwall time %.3f s, state hash %016llx\n", wall,
                    static_cast<unsigned long long>(result.hash));
    }
    if (!out_dir.empty() && !bench) {
        std::ofstream metrics(std::filesystem::path(out_dir) / "metrics.json");
        metrics << shoal::metrics_to_json(result.metrics).dump(2) << '\n';
        if (!metrics) throw std::runtime_error("cannot write " + out_dir + "/metrics.json");
    }
    return result.metrics.status == shoal::RunStatus::diverged ? kExitDiverged : kExitOk;
}

int cmd_bounds(const std::string& path) {
    const shoal::Mission m = shoal::load_mission_file(path);
    const shoal::Bounds b = shoal::calc_mission_bounds(m);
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
    for (const auto& w : shoal::theorem_warnings(m)) std::printf("  warning: %s\n", w.c_str());
    return kExitOk;
}

int cmd_compare(const std::string& missions, const std::string& out, int jobs,
                std::optional<double> t_end, bool figures) {
    shoal::CompareOptions options;
    options.missions_dir = missions;
    options.out_dir = out;
    options.jobs = jobs;
    options.t_end = t_end;
    options.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const auto start = std::chrono::steady_clock::now();
    shoal::CompareResult result = shoal::run_compare(options);
    if (figures) {
        // The figures are drawn by matplotlib (Debian's python3-matplotlib) from the runs' CSV.
        // No shell between us and the script: --out may hold any character (a quote or a
        // command substitution in it stays part of a folder name).
        shoal::run_process_checked(
            {"/usr/bin/python3", SHOAL_SOURCE_DIR "/scripts/figures.py", out, missions},
            "drawing the figures");
        for (const auto& f : shoal::figure_files()) result.files.push_back(f);
    }
    int missing = 0;
    for (const auto& f : result.files) {
        if (!std::filesystem::exists(std::filesystem::path(out) / f)) {
            std::fprintf(stderr, "shoal: compare did not write %s\n", f.c_str());
            ++missing;
        }
    }
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("shoal compare: %zu runs, %zu files in %s (%.1f s); read %s/report.md\n",
                result.runs.size(), result.files.size(), out.c_str(), wall, out.c_str());
    return missing == 0 ? kExitOk : kExitError;
}

int cmd_validate(const std::string& path) {
    const shoal::Mission m = shoal::load_mission_file(path);
    std::printf("%s: valid mission '%s' (%zu followers)\n", path.c_str(), m.name.c_str(),
                m.vehicles.followers.size());
    for (const auto& w : shoal::theorem_warnings(m)) std::printf("  warning: %s\n", w.c_str());
    return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"shoal: a mission console for multi-AUV formations"};
    app.set_version_flag("--version", SHOAL_VERSION);
    app.require_subcommand(1);

    std::string mission;
    std::optional<double> t_end;
    std::string out_dir;
    bool bench = false;
    auto* run = app.add_subcommand(
        "run", "simulate a mission headless as fast as possible and print its report");
    run->add_option("mission", mission, "mission file (JSON)")->required();
    run->add_option("--t-end", t_end, "stop at this simulated time, s")->check(CLI::PositiveNumber);
    run->add_option("--out", out_dir, "write metrics.json and timeseries.csv into this folder");
    run->add_flag("--bench", bench, "time the run only (no files, no report)");
    int threads = 1;
    const std::string threads_help =
        "worker threads for the simulation's parallel stages (results do not depend on it)";
    run->add_option("--threads", threads, threads_help)
        ->check(CLI::Range(1, shoal::kMaxThreads))
        ->capture_default_str();
    shoal::RecorderOptions run_record;
    run_record.when_full = shoal::RecorderOptions::WhenFull::block;  // headless: lose nothing
    run->add_option("--record", run_record.path,
                    "record the run to this MCAP file (docs/recordings.md)");
    run->add_flag("--record-messages", run_record.messages,
                  "also record every message sent and delivered");

    auto* bounds = app.add_subcommand(
        "bounds", "print the Theorem 1-3 bounds T_d, T_e, T_s and the graph quantities");
    bounds->add_option("mission", mission, "mission file (JSON)")->required();
    auto* validate = app.add_subcommand(
        "validate", "check a mission file; exit 2 with the reason if it is refused");
    validate->add_option("mission", mission, "mission file (JSON)")->required();

    std::string docs_file;
    auto* mission_docs = app.add_subcommand(
        "mission-docs",
        "print the mission field table of docs/missions.md (from sim/mission/mission_fields.hpp)");
    mission_docs->add_option("--write", docs_file,
                             "replace the table in this markdown file instead");

    std::string missions_dir = SHOAL_SOURCE_DIR "/missions";
    std::string compare_out = "out/compare";
    int jobs = 0;
    bool no_figures = false;
    auto* compare = app.add_subcommand(
        "compare", "run every shipped variant in parallel and write the Section 4 report");
    compare->add_option("--missions", missions_dir,
                        "folder with paper.json, variants/, ablation/, sweep/");
    compare->add_option("--out", compare_out, "report folder");
    compare->add_option("--jobs", jobs, "parallel runs (default: one per core)")
        ->check(CLI::Range(0, shoal::kMaxSweepJobs));
    compare->add_option("--t-end", t_end, "stop every run at this simulated time, s (quick checks)")
        ->check(CLI::PositiveNumber);
    compare->add_flag("--no-figures", no_figures, "skip the matplotlib figures");

    shoal::ServeOptions serve_options;
    auto* serve = app.add_subcommand(
        "serve", "run a mission live behind the HTTP API (docs/api.md) until SIGINT/SIGTERM");
    serve->add_option("mission", serve_options.mission, "mission file (JSON)")->required();
    serve->add_option("--threads", serve_options.threads, threads_help)
        ->check(CLI::Range(1, shoal::kMaxThreads))
        ->capture_default_str();
    serve->add_option("--port", serve_options.port, "TCP port; 0 picks a free one (printed)")
        ->check(CLI::Range(0, 65535));
    serve->add_option("--listen", serve_options.listen,
                      "address to listen on; other than loopback needs a token");
    serve
        ->add_option("--token", serve_options.token,
                     "bearer token every API route needs (docs/security.md)")
        ->envname("SHOAL_TOKEN");
    serve->add_option("--token-file", serve_options.token_file,
                      "file whose first line is the token (not in ps)");
    serve->add_option(
        "--allow-host", serve_options.allow_hosts,
        "a Host name to answer besides loopback and --listen (repeatable; * for any)");
    // The range is the Runner's to check (it throws, naming rtf and the range: exit 1).
    serve->add_option("--rtf", serve_options.rtf,
                      "real-time factor: " + shoal::real_time_factor_range());
    serve->add_flag("--paused", serve_options.paused,
                    "start paused (POST /api/v1/control {\"action\":\"start\"})");
    serve->add_option("--history", serve_options.history, "samples kept for GET /api/v1/history")
        ->check(CLI::PositiveNumber);
    serve
        ->add_option("--missions-dir", serve_options.missions_dir,
                     "the one folder a served console opens and saves mission files in, by name "
                     "(default: the mission's folder)")
        ->check(CLI::ExistingDirectory);
    serve->add_option("--autosave", serve_options.autosave,
                      "file the live mission is saved to at every accepted edit (default: in the "
                      "state folder beside a copy of the mission; off: none)");
    serve->add_flag("--resume", serve_options.resume,
                    "start from the autosaved mission of a previous serve");
    serve->add_option("--console", serve_options.console, shoal::kConsoleModeHelp)
        ->transform(CLI::CheckedTransformer(shoal::console_mode_names(), CLI::ignore_case));
    serve->add_flag_callback(
        "--headless", [&] { serve_options.console = shoal::ConsoleMode::headless; },
        "same as --console headless: no window, the console is served to browsers");
    serve->add_option(
        "--record", serve_options.record,
        "record the session to this MCAP file: missions, edits, samples (docs/recordings.md)");
    serve->add_flag("--record-messages", serve_options.record_messages,
                    "also record every message sent and delivered");
    serve
        ->add_option("--size", serve_options.size,
                     "the console's size WIDTHxHEIGHT until a browser or window sets it")
        ->check(shoal::size_validator({shoal::kMinConsoleWidth, shoal::kMinConsoleHeight},
                                      {shoal::kMaxConsoleWidth, shoal::kMaxConsoleHeight}))
        ->capture_default_str();

    const shoal::ConsoleCommandLine console_commands(app);  // snapshot, console (app/console.cpp)
    const shoal::SweepCommandLine sweep_commands(app);      // sweep, sweep merge (app/sweep.cpp)
    const shoal::ReplayCommandLine replay_command(app);     // replay (app/replay.cpp)

    CLI11_PARSE(app, argc, argv);
    try {
        if (*run) return cmd_run(mission, t_end, out_dir, bench, run_record, threads);
        if (*bounds) return cmd_bounds(mission);
        if (*validate) return cmd_validate(mission);
        if (*mission_docs) {
            if (docs_file.empty()) {
                std::fputs(shoal::mission_field_table().c_str(), stdout);
            } else {
                shoal::write_field_table(docs_file);
            }
            return 0;
        }
        if (*compare) return cmd_compare(missions_dir, compare_out, jobs, t_end, !no_figures);
        if (*serve) return shoal::cmd_serve(serve_options);
        if (const auto code = console_commands.run()) return *code;
        if (const auto code = sweep_commands.run()) return *code;
        if (const auto code = replay_command.run()) return *code;
    } catch (const shoal::MissionError& e) {
        std::fprintf(stderr, "shoal: invalid mission: %s\n", e.what());
        return kExitInvalidMission;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shoal: %s\n", e.what());
        return kExitError;
    }
    return kExitError;
}
