#include "sim/mission/timeline_plan.hpp"

#include <algorithm>

namespace shoal {

std::optional<std::string> planned_too_late(const TimelineAction& a, double now) {
    if (a.at >= now) return std::nullopt;
    return "at = " + std::to_string(a.at) +
           " s is before the run's time, t = " + std::to_string(now) +
           " s: plan an action from now on";
}

void plan_action(std::vector<TimelineAction>& timeline, TimelineAction a) {
    const auto at = std::upper_bound(timeline.begin(), timeline.end(), a.at,
                                     [](double t, const TimelineAction& b) { return t < b.at; });
    timeline.insert(at, std::move(a));
}

}  // namespace shoal
