// Runs a mission to its end as fast as it can (the headless `shoal run`, tests, benchmarks).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>

#include "sim/live/run_observer.hpp"
#include "sim/mission/mission.hpp"
#include "sim/report/metrics.hpp"
#include "sim/report/timeseries.hpp"

namespace shoal {

struct RunOptions {
    std::optional<double> t_end;         // overrides mission.time.end
    std::ostream* timeseries = nullptr;  // timeseries.csv, wide, every default series and follower
    SampleWriter* samples = nullptr;     // any other results file (sim/report/timeseries.hpp)
    std::function<void(double fraction)> progress;  // called about every 1 % of the run
    int threads = 1;                                // parallel stages (same bits for any count)
    RunObserver* observer = nullptr;  // told of the mission (revision 1) and every step
};

struct RunResult {
    RunMetrics metrics;
    std::uint64_t hash = 0;  // state_hash at the end
    Divergence divergence;   // where and in what, when metrics.status is diverged
};

// The mission must be valid (validate_mission); throws std::invalid_argument otherwise.
RunResult run_mission(const Mission& mission, const RunOptions& options = {});

}  // namespace shoal
