// Planning an action into a running mission's timeline, and taking a planned one back: the one
// rule the API's POST and DELETE /api/v1/mission/timeline and the console's timeline strip
// share (docs/missions.md, "Timeline"). The edited mission then goes through validate_mission
// like every live edit.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

// Why `a` cannot be planned in a run that has reached `now` (its time has passed), or nothing.
std::optional<std::string> planned_too_late(const TimelineAction& a, double now);

// Inserts `a` after every action at or before its time, so that planned actions keep their
// order (and their indices below it).
void plan_action(std::vector<TimelineAction>& timeline, TimelineAction a);

}  // namespace shoal
