// The scenario timeline in a mission file (docs/missions.md, "Timeline"): a list of
// {"at": seconds, "action": NAME, ...}, each action with the keys of its kind only.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/mission/mission.hpp"
#include "sim/mission/mission_field_visitors.hpp"
#include "sim/mission/mission_names.hpp"

namespace shoal {

// Reads `timeline` (refusing, at timeline[k].KEY, what its kind does not take, and actions out
// of time order). The actions' meaning is checked against the
// mission by validate_timeline (sim/mission/timeline_actions.hpp).
std::vector<TimelineAction> read_timeline(const nlohmann::json& j, const std::string& path);

// One action, its refusals at `path`.KEY (the API's POST body: path "").
TimelineAction read_timeline_action(const nlohmann::json& j, const std::string& path);

// The keys an action of `kind` takes besides "at" and "action".
std::vector<std::string_view> action_keys(ActionKind kind);

template <class Json>
Json action_json(const TimelineAction& a) {
    Json j;
    j["at"] = a.at;
    j["action"] = name_of(kActionKinds, a.action);
    const auto patch = [&] { return Json::parse(a.patch); };
    switch (a.action) {
        case ActionKind::link_down:
        case ActionKind::link_up:
            j["to"] = a.to;
            j["from"] = a.from;
            break;
        case ActionKind::links_down:
        case ActionKind::links_up:
        case ActionKind::vehicle_lost:
        case ActionKind::vehicle_rejoin:
            j["followers"] = a.followers;
            break;
        case ActionKind::formation:
            if (a.pattern) {
                write_section(j["pattern"], *a.pattern);
            } else {
                j["offsets"] = a.offsets;
            }
            j["transition"] = a.transition;
            break;
        case ActionKind::gust:
            j["dof"] = std::string(kDofNames[std::size_t(a.dof)]);
            j["expression"] = a.expression;
            j["duration"] = a.duration;
            break;
        case ActionKind::channel:
        case ActionKind::topology:
            j[name_of(kActionKinds, a.action)] = patch()[name_of(kActionKinds, a.action)];
            break;
        case ActionKind::gains:
            j["gains"] = patch();
            break;
        case ActionKind::edit:
            j["patch"] = patch();
            break;
    }
    return j;
}

}  // namespace shoal
