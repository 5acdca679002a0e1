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

}  // namespace shoal
