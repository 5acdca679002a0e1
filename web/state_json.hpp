// The /state document of one snapshot, also the data of the event stream's `state` events: the
// run's status, the leader, a fleet summary, and the selected vehicles with the selected fields
// (web/selection.hpp), each field read through the sample-series table (sim/sample_series.hpp).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "sim/runner.hpp"
#include "web/selection.hpp"

namespace shoal {

struct StateSelection {
    std::optional<std::vector<int>> vehicles;  // 0-based; nullopt: every vehicle
    StateFields fields = all_state_fields();
};

// Above this many followers the event stream carries the fleet summary and only the vehicles
// asked for (none unless ?vehicles= says): a state of 10 000 vehicles is megabytes.
inline constexpr std::size_t kFleetSummaryAbove = 20;

nlohmann::json state_json(const Snapshot& s, const StateSelection& selection = {});

// {"followers", per quantity {min, median, p95, max} (sim/fleet_summary.hpp), "worst"}: the
// formation error (position part, m), velocity error, leader-estimate error, disturbance-estimate
// error and events; `worst` the five followers farthest from their slots.
nlohmann::json fleet_json(const Snapshot& s);

}  // namespace shoal
