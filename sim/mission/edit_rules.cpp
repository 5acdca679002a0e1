#include "sim/mission/edit_rules.hpp"

namespace shoal {

std::optional<LiveEditRefusal> live_edit_refusal(const Mission& running, const Mission& edited) {
    const auto& before = running.vehicles.followers;
    const auto& after = edited.vehicles.followers;
    if (after.size() != before.size()) {
        return LiveEditRefusal{"vehicles.followers",
                               "a live edit keeps the followers; replacing the mission changes "
                               "their number"};
    }
    for (std::size_t i = 0; i < before.size(); ++i) {
        if (after[i].name != before[i].name) {
            return LiveEditRefusal{"vehicles.followers[" + std::to_string(i) + "].name",
                                   "a live edit keeps the followers' names"};
        }
    }
    if (edited.time.step != running.time.step)
        return LiveEditRefusal{"time.step", "the integration step changes only with a new mission"};
    if (edited.sampling.period != running.sampling.period) {
        return LiveEditRefusal{"sampling.period",
                               "the sampling period changes only with a new mission"};
    }
    return std::nullopt;
}

}  // namespace shoal
