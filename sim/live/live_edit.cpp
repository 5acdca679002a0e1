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

nlohmann::json changed_sections(const Mission& before, const Mission& after) {
    nlohmann::json a = mission_to_json(before), b = mission_to_json(after);
    a.erase("timeline");
    b.erase("timeline");
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [key, value] : b.items()) {
        if (!a.contains(key) || a.at(key) != value) out[key] = value;
    }
    return out;
}

std::optional<LiveEditRefusal> applied_actions_changed(std::size_t applied, const Mission& running,
                                                       const Mission& edited) {
    for (std::size_t k = 0; k < applied; ++k) {
        if (k >= edited.timeline.size() || !(edited.timeline[k] == running.timeline[k])) {
            return LiveEditRefusal{"timeline[" + std::to_string(k) + "]",
                                   "this action has taken effect; only the planned ones after "
                                   "it may change"};
        }
    }
    return std::nullopt;
}

}  // namespace shoal
