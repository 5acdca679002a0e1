#include "app/compare_command.hpp"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include "app/exit_codes.hpp"
#include "study/compare.hpp"
#include "study/process.hpp"
#include "study/sweep_spec.hpp"

namespace shoal {

namespace {

int cmd_compare(const std::string& missions, const std::string& out, int jobs,
                std::optional<double> t_end, bool figures) {
    CompareOptions options;
    options.missions_dir = missions;
    options.out_dir = out;
    options.jobs = jobs;
    options.t_end = t_end;
    options.log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
    const auto start = std::chrono::steady_clock::now();
    CompareResult result = run_compare(options);
    if (figures) {
        // The figures are drawn by matplotlib (Debian's python3-matplotlib) from the runs' CSV.
        // No shell between us and the script: --out may hold any character (a quote or a
        // command substitution in it stays part of a folder name).
        run_process_checked(
            {"/usr/bin/python3", SHOAL_SOURCE_DIR "/scripts/figures.py", out, missions},
            "drawing the figures");
        for (const auto& f : figure_files()) result.files.push_back(f);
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

}  // namespace

struct CompareCommandLine::Options {
    CLI::App* compare = nullptr;
    std::string missions_dir = SHOAL_SOURCE_DIR "/missions";
    std::string out = "out/compare";
    int jobs = 0;
    std::optional<double> t_end;
    bool no_figures = false;
};

CompareCommandLine::CompareCommandLine(CLI::App& app) : options_(std::make_unique<Options>()) {
    Options& o = *options_;
    o.compare = app.add_subcommand(
        "compare", "run every shipped variant in parallel and write the Section 4 report");
    o.compare->add_option(
        "--missions", o.missions_dir,
        "folder with paper.json, variants/, ablation/, sweep/ (and faults/, survey/)");
    o.compare->add_option("--out", o.out, "report folder");
    o.compare->add_option("--jobs", o.jobs, "parallel runs (default: one per core)")
        ->check(CLI::Range(0, kMaxSweepJobs));
    o.compare
        ->add_option("--t-end", o.t_end, "stop every run at this simulated time, s (quick checks)")
        ->check(CLI::PositiveNumber);
    o.compare->add_flag("--no-figures", o.no_figures, "skip the matplotlib figures");
}

CompareCommandLine::~CompareCommandLine() = default;

std::optional<int> CompareCommandLine::run() const {
    const Options& o = *options_;
    if (!*o.compare) return std::nullopt;
    return cmd_compare(o.missions_dir, o.out, o.jobs, o.t_end, !o.no_figures);
}

}  // namespace shoal
