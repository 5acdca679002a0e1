#include "sim/live/live_edit.hpp"

#include "sim/mission/mission_json.hpp"

namespace shoal {

Mission edit_mission_json(const Mission& base, const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json doc = mission_to_json(base);
    edit(doc);
    return mission_from_json(doc);
}

Mission apply_merge_patch(const Mission& base, const nlohmann::json& patch) {
    return edit_mission_json(base, [&](nlohmann::json& doc) { doc.merge_patch(patch); });
}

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
