// Reading the scenario timeline (sim/mission/timeline_json.hpp).
#include "sim/mission/timeline_json.hpp"

#include <algorithm>
#include <string>

#include "sim/mission/json_fields.hpp"
#include "sim/mission/number_text.hpp"

namespace shoal {

using nlohmann::json;

std::vector<std::string_view> action_keys(ActionKind kind) {
    switch (kind) {
        case ActionKind::link_down:
        case ActionKind::link_up:
            return {"to", "from"};
        case ActionKind::links_down:
        case ActionKind::links_up:
        case ActionKind::vehicle_lost:
        case ActionKind::vehicle_rejoin:
            return {"followers"};
        case ActionKind::formation:
            return {"offsets", "pattern", "transition"};
        case ActionKind::gust:
            return {"dof", "expression", "duration"};
        case ActionKind::channel:
            return {"channel"};
        case ActionKind::topology:
            return {"topology"};
        case ActionKind::gains:
            return {"gains"};
        case ActionKind::edit:
            return {"patch"};
    }
    return {};
}

TimelineAction read_timeline_action(const json& j, const std::string& path) {
    if (!j.is_object()) refuse(path, "expected an action object, got " + describe(j));
    TimelineAction a;
    const json* kind = j.contains("action") ? &j.at("action") : nullptr;
    if (kind == nullptr) refuse(child_path(path, "action"), "missing: every action names its kind");
    a.action = read_choice(*kind, child_path(path, "action"), kActionKinds);
    std::vector<std::string_view> keys = action_keys(a.action);
    keys.push_back("at");
    keys.push_back("action");
    const Fields f(j, path, keys);
    const json* at = f.find("at");
    if (at == nullptr) refuse(f.path("at"), "missing: the time the action takes effect, s");
    a.at = read_number(*at, f.path("at"));
    if (const json* v = f.find("to")) a.to = read_int(*v, f.path("to"));
    if (const json* v = f.find("from")) a.from = read_int(*v, f.path("from"));
    if (const json* list = f.find("followers")) {
        read_array(*list, f.path("followers"));
        for (std::size_t k = 0; k < list->size(); ++k) {
            a.followers.push_back(read_int((*list)[k], index_path(f.path("followers"), k)));
        }
    }
    if (const json* list = f.find("offsets")) {
        read_array(*list, f.path("offsets"));
        for (std::size_t k = 0; k < list->size(); ++k) {
            a.offsets.push_back(read_vec5((*list)[k], index_path(f.path("offsets"), k)));
        }
    }
    if (const json* p = f.find("pattern")) {
        FormationSpec pattern;
        read_plain(*p, f.path("pattern"), pattern);
        a.pattern = pattern;
    }
    f.number("transition", a.transition);
    if (const json* v = f.find("dof")) {
        const std::string dof = read_string(*v, f.path("dof"));
        const auto it = std::find(kDofNames.begin(), kDofNames.end(), dof);
        if (it == kDofNames.end()) {
            refuse(f.path("dof"),
                   "expected one of " + quoted_list(kDofNames) + ", got \"" + dof + "\"");
        }
        a.dof = int(it - kDofNames.begin());
    }
    f.string("expression", a.expression);
    f.number("duration", a.duration);
    // The sections an action replaces, kept as the merge patch of the mission they make.
    for (const std::string_view key : {"channel", "topology"}) {
        if (const json* v = f.find(key)) {
            if (!v->is_object()) refuse(f.path(key), "expected an object, got " + describe(*v));
            a.patch = json{{std::string(key), *v}}.dump();
        }
    }
    for (const std::string_view key : {"gains", "patch"}) {
        if (const json* v = f.find(key)) {
            if (!v->is_object()) refuse(f.path(key), "expected an object, got " + describe(*v));
            a.patch = v->dump();
        }
    }
    return a;
}

std::vector<TimelineAction> read_timeline(const json& j, const std::string& path) {
    read_array(j, path);
    if (j.size() > kMaxTimelineActions) {
        refuse(path, std::to_string(j.size()) + " actions exceed the limit of " +
                         std::to_string(kMaxTimelineActions));
    }
    std::vector<TimelineAction> out;
    out.reserve(j.size());
    for (std::size_t k = 0; k < j.size(); ++k) {
        out.push_back(read_timeline_action(j[k], index_path(path, k)));
        // In time order, so that timeline[k] means the same action in the file, in a refusal
        // and in the run.
        if (k > 0 && out[k].at < out[k - 1].at) {
            refuse(child_path(index_path(path, k), "at"),
                   format_number(out[k].at) + " s comes before the previous action's " +
                       format_number(out[k - 1].at) + " s; list the actions in time order");
        }
    }
    return out;
}

}  // namespace shoal
