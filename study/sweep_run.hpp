// `shoal sweep`: runs a spec's points (threads, shards, MPI ranks), commits each run to a
// journal, and assembles DIR/runs.csv (sorted by index: the same bytes for any split),
// DIR/timing.csv and DIR/sweep.json; `merge` joins shard folders; `--only` reruns one point.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/live/run.hpp"
#include "study/sweep_cluster.hpp"
#include "study/sweep_spec.hpp"

namespace shoal {

struct SweepOptions {
    std::string out_dir;
    int jobs = 1;               // worker threads per process
    int shard = 0, shards = 1;  // this process covers the points with index % shards == shard
    bool resume = false;        // complete the sweep already in out_dir
    bool progress = true;       // on stderr
    bool progress_terminal = false;
    std::string report_script;    // scripts/sweep_report.py; empty: no report
    std::string version, commit;  // shoal's, for sweep.json
};

struct SweepOutcome {
    long points = 0;  // in this output (the shard's, or all)
    long ran = 0;     // by this call (the others were in the journal)
    long finished = 0, diverged = 0, invalid = 0;
    bool whole = false;              // covers every point of the spec (not one shard)
    std::vector<std::string> files;  // written, relative to out_dir
};

// Throws SweepError for a refused spec or point and for an out_dir that holds something else
// (nothing there is changed then); std::runtime_error for I/O failures.
SweepOutcome run_sweep(const SweepSpec& spec, const SweepOptions& options, SweepCluster& cluster);

// Joins shard outputs (or any outputs of the same spec and build) into out_dir: refuses them
// unless their fingerprints and builds agree and their rows cover every point exactly once.
SweepOutcome merge_sweeps(const std::vector<std::string>& dirs, const SweepOptions& options);

// `--only INDEX`: writes the point's mission to out_dir/point-INDEX/mission.json, runs it there
// (metrics.json, timeseries.csv, row.csv: header and the row runs.csv holds for it).
struct OnlyRun {
    std::string dir;
    Mission mission;
    RunResult result;
    std::string header, row;
    bool ran = false;  // false: the point is invalid (row.csv says why)
};
OnlyRun run_only(const SweepSpec& spec, long index, const std::string& out_dir);

// sweep.json: the expanded spec, the build, the fingerprint, the shard.
nlohmann::json sweep_manifest(const SweepSpec& spec, long points, const SweepOptions& options);

}  // namespace shoal
