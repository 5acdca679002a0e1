// The scenario timeline live (docs/api.md, "Timeline"): the planned actions and the edits
// received, with when each took effect; planning an action and taking a planned one back, both
// live edits of the mission's timeline; and the session so far as a mission.
#include <string>

#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/timeline_json.hpp"
#include "sim/mission/timeline_plan.hpp"
#include "web/handlers.hpp"

namespace shoal {

namespace {

using nlohmann::json;

json entry_json(const TimelineEntry& e) {
    json j = action_json<json>(e.action);
    j["source"] = e.plan_index ? "plan" : "edit";
    j["index"] = e.plan_index ? json(*e.plan_index) : json(nullptr);
    j["applied"] = e.applied;
    j["applied_t"] = e.applied ? json(e.applied_t) : json(nullptr);
    j["revision"] = e.applied ? json(e.revision) : json(nullptr);
    return j;
}

std::size_t parse_index(const Params& params) {
    const std::string& text = params.at("index");
    if (text.empty() || text.size() > 9 ||
        text.find_first_not_of("0123456789") != std::string::npos)
        throw ApiError(400, "invalid_path", "the action's index must be a whole number", "index");
    return std::stoul(text);
}

}  // namespace

ApiResponse get_timeline(const ApiContext& ctx, const ApiRequest&, const Params&) {
    const VersionedMission v = current_mission(ctx.runner);
    json actions = json::array();
    for (const auto& e : ctx.runner.timeline()) actions.push_back(entry_json(e));
    ApiResponse r = json_response({{"revision", v.revision}, {"actions", actions}});
    tag_revision(r, v.revision);
    return r;
}

ApiResponse post_timeline(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    const TimelineAction action = read_timeline_action(parse_body(req), "");
    const auto snapshot = ctx.runner.snapshot();
    if (snapshot) {
        if (const auto why = planned_too_late(action, snapshot->t))
            throw ApiError(422, "invalid_body", *why, "at");
    }
    return apply_edit(ctx.runner, req, [&](const Mission& base) {
        Mission m = base;
        plan_action(m.timeline, action);
        return m;
    });
}

ApiResponse delete_timeline_action(const ApiContext& ctx, const ApiRequest& req,
                                   const Params& params) {
    const std::size_t index = parse_index(params);
    for (const auto& e : ctx.runner.timeline()) {
        if (e.plan_index == index && e.applied) {
            throw ApiError(409, "conflict",
                           "timeline[" + std::to_string(index) +
                               "] took effect at t = " + std::to_string(e.applied_t) +
                               " s; only a planned action can be "
                               "taken back",
                           "index");
        }
    }
    return apply_edit(ctx.runner, req, [&](const Mission& base) {
        if (index >= base.timeline.size()) {
            throw ApiError(404, "not_found",
                           "the timeline has " + std::to_string(base.timeline.size()) +
                               " actions; there is no timeline[" + std::to_string(index) + "]",
                           "index");
        }
        Mission m = base;
        m.timeline.erase(m.timeline.begin() + std::ptrdiff_t(index));
        return m;
    });
}

ApiResponse get_session(const ApiContext& ctx, const ApiRequest&, const Params&) {
    const VersionedMission v = current_mission(ctx.runner);
    ApiResponse r = json_response(mission_to_json(ctx.runner.session_mission()));
    tag_revision(r, v.revision);
    return r;
}

}  // namespace shoal
