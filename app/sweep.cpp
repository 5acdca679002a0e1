#include "app/sweep.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "sim/report/metrics.hpp"
#include "study/sweep_run.hpp"

namespace shoal {

namespace {
// The same exit codes as `shoal run`: 2 for a refused spec, 3 for a diverged --only point.
constexpr int kExitOk = 0;
constexpr int kExitRefused = 2;
constexpr int kExitDiverged = 3;
}  // namespace

struct SweepCommandLine::Options {
    CLI::App* sweep = nullptr;
    CLI::App* merge = nullptr;
    std::string spec, out;
    int jobs = 0;
    std::string shard;
    bool resume = false, mpi = false, no_report = false;
    std::optional<long> only;
    std::vector<std::string> merge_dirs;
    std::string merge_out;
    bool merge_no_report = false;
};

SweepCommandLine::SweepCommandLine(CLI::App& app) : options_(std::make_unique<Options>()) {
    Options& o = *options_;
    o.sweep =
        app.add_subcommand("sweep", "run a parameter sweep or Monte Carlo study (docs/sweeps.md)");
    o.sweep->add_option("spec", o.spec, "sweep spec (JSON: base mission, axes, sampler)");
    o.sweep->add_option("--out", o.out,
                        "output folder: runs.csv, timing.csv, sweep.json, report.md, figures/");
    o.sweep
        ->add_option("--jobs", o.jobs,
                     "parallel runs in this process (default: one per core; 1 under --mpi)")
        ->check(CLI::Range(0, kMaxSweepJobs));
    o.sweep->add_option("--shard", o.shard,
                        "I/K: run only the points with index % K == I (batch schedulers)");
    o.sweep->add_flag("--resume", o.resume,
                      "complete the sweep already in --out (after a crash or kill)");
    o.sweep
        ->add_option("--only", o.only,
                     "write point INDEX's mission to OUT/point-INDEX/ and run it there")
        ->check(CLI::NonNegativeNumber);
    o.sweep->add_flag("--mpi", o.mpi, "share the points among the ranks of mpirun");
    o.sweep->add_flag("--no-report", o.no_report, "skip report.md and the matplotlib figures");
    o.merge = o.sweep->add_subcommand("merge", "join shard folders of one sweep into one output");
    o.merge->add_option("dirs", o.merge_dirs, "shard output folders")->required();
    o.merge->add_option("--out", o.merge_out, "merged output folder")->required();
    o.merge->add_flag("--no-report", o.merge_no_report, "skip report.md and the figures");
}

SweepCommandLine::~SweepCommandLine() = default;

namespace {

SweepOptions base_options(bool report) {
    SweepOptions so;
    so.version = SHOAL_VERSION;
    so.commit = SHOAL_COMMIT;
    so.progress_terminal = isatty(STDERR_FILENO);
    if (report) so.report_script = SHOAL_SOURCE_DIR "/scripts/sweep_report.py";
    return so;
}

void print_outcome(const SweepOutcome& r, const std::string& out) {
    std::printf(
        "shoal sweep: %ld points (%ld run now): %ld finished, %ld diverged, %ld invalid; "
        "%s/runs.csv%s\n",
        r.points, r.ran, r.finished, r.diverged, r.invalid, out.c_str(),
        r.whole && r.files.size() > 3 ? (", " + out + "/report.md").c_str() : "");
}

std::pair<int, int> parse_shard(const std::string& text) {
    int i = 0, k = 0;
    char slash = 0, rest = 0;
    if (std::sscanf(text.c_str(), "%d%c%d%c", &i, &slash, &k, &rest) != 3 || slash != '/' ||
        k < 1 || i < 0 || i >= k) {
        throw SweepError("--shard '" + text + "': expected I/K with 0 <= I < K, e.g. 0/4");
    }
    return {i, k};
}

int run_command(const std::string& spec_file, const std::string& out, int jobs,
                const std::string& shard, bool resume, bool mpi, bool report,
                std::optional<long> only) {
    if (spec_file.empty()) throw SweepError("sweep: name a spec file (missions/sweeps/*.json)");
    if (out.empty()) throw SweepError("sweep: --out DIR is required");
    const SweepSpec spec = load_sweep_spec(spec_file);
    if (only) {
        const OnlyRun r = run_only(spec, *only, out);
        if (r.ran) std::cout << format_report(r.result.metrics);
        std::printf("\n%s\n%s\nwrote %s/ (mission.json, metrics.json, timeseries.csv, row.csv)\n",
                    r.header.c_str(), r.row.c_str(), r.dir.c_str());
        return r.result.metrics.status == RunStatus::diverged ? kExitDiverged : kExitOk;
    }
    SweepOptions so = base_options(report);
    so.out_dir = out;
    so.resume = resume;
    if (!shard.empty()) std::tie(so.shard, so.shards) = parse_shard(shard);
    if (mpi) {
        const auto cluster = make_mpi_cluster();
        so.jobs = jobs > 0 ? jobs : 1;
        try {
            const SweepOutcome r = run_sweep(spec, so, *cluster);
            if (cluster->rank() == 0) print_outcome(r, out);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "shoal: rank %d: %s\n", cluster->rank(), e.what());
            abort_mpi_job(dynamic_cast<const SweepError*>(&e) ? kExitRefused : 1);
        }
        return kExitOk;
    }
    so.jobs = jobs > 0 ? jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    LocalCluster cluster;
    print_outcome(run_sweep(spec, so, cluster), out);
    return kExitOk;
}

}  // namespace

std::optional<int> SweepCommandLine::run() const {
    const Options& o = *options_;
    if (!*o.sweep) return std::nullopt;
    try {
        if (*o.merge) {
            SweepOptions so = base_options(!o.merge_no_report);
            so.out_dir = o.merge_out;
            const SweepOutcome r = merge_sweeps(o.merge_dirs, so);
            print_outcome(r, o.merge_out);
            return kExitOk;
        }
        return run_command(o.spec, o.out, o.jobs, o.shard, o.resume, o.mpi, !o.no_report, o.only);
    } catch (const SweepError& e) {
        std::fprintf(stderr, "shoal: refused: %s\n", e.what());
        return kExitRefused;
    }
}

}  // namespace shoal
