// `shoal compare`: the article's Section 4 as one command. Runs every shipped variant in
// parallel, then writes a report folder: per-run metrics (and time series for the figures),
// one markdown table per comparison with the article's numbers beside shoal's, summary.json,
// and report.md with a verdict per claim of the article.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/report/metrics.hpp"

namespace shoal {

struct CompareOptions {
    std::string missions_dir;  // holds paper.json, variants/, ablation/, sweep/, faults/, survey/
    std::string out_dir;
    int jobs = 0;                 // 0: one per core
    std::optional<double> t_end;  // shorten every run (tests); the report says so
    std::function<void(const std::string& line)> log;  // progress, one line per finished run
};

struct VariantRun {
    std::string id;  // path below missions_dir without ".json", e.g. "ablation/paper-k3-13"
    std::string file;
    bool timeseries = false;  // the figures need its time series
    RunMetrics metrics;
    double wall_seconds = 0;
};

struct CompareResult {
    std::vector<VariantRun> runs;
    std::vector<std::string> files;  // every file written, relative to out_dir
};

// Every mission below missions_dir (top level, variants/, ablation/, sweep/), and those of
// faults/ and survey/ that have a timeline, sorted by id.
std::vector<VariantRun> find_variants(const std::string& missions_dir);

// Runs and writes everything but the figures (see scripts/figures.py). Throws MissionError
// for a shipped mission that does not load, std::runtime_error for I/O failures.
CompareResult run_compare(const CompareOptions& options);

// The figure files scripts/figures.py promises, relative to out_dir.
const std::vector<std::string>& figure_files();

}  // namespace shoal
