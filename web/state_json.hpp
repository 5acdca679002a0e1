// The /state document of one snapshot, also the data of the event stream's `state` events: the
// run's status, the leader, a fleet summary, and the selected vehicles with the selected fields
// (web/selection.hpp), each field read through the sample-series table
// (sim/live/sample_series.hpp).
#pragma once

#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "sim/live/runner.hpp"
#include "web/selection.hpp"

namespace shoal {

struct StateSelection {
    std::optional<std::vector<int>> vehicles;  // 0-based; nullopt: every vehicle
    StateFields fields = all_state_fields();
};

// Above this many followers the event stream carries the fleet summary and only the vehicles
// asked for (none unless ?vehicles= says): a state of 10 000 vehicles is megabytes.
inline constexpr std::size_t kFleetSummaryAbove = 20;

// `fleet`: the snapshot's fleet_json when the caller holds it already (FleetJsonCache).
nlohmann::json state_json(const Snapshot& s, const StateSelection& selection = {},
                          const nlohmann::json* fleet = nullptr);

// {"followers", per quantity {min, median, p95, max} (sim/report/fleet_summary.hpp), "worst"}: the
// formation error (position part, m), velocity error, leader-estimate error, disturbance-estimate
// error and events; `worst` the five followers farthest from their slots.
nlohmann::json fleet_json(const Snapshot& s);

// fleet_json of the newest snapshot, made once however many requests read it: for 10 000
// followers it is five sorts of 10 000 values, about 2.5 ms, where the rest of a
// `?vehicles=1-50` state takes a few tenths (docs/performance.md). Safe from any thread.
class FleetJsonCache {
  public:
    std::shared_ptr<const nlohmann::json> get(const std::shared_ptr<const Snapshot>& snapshot);

  private:
    std::mutex mutex_;
    std::weak_ptr<const Snapshot> snapshot_;  // which snapshot json_ is of (by owner, not address)
    std::shared_ptr<const nlohmann::json> json_;
};

}  // namespace shoal
