// The mission and its live edits (docs/api.md, "Mission" and "Live edits by resource"). Every
// live edit is a copy of the current mission changed through its JSON document
// (sim/live/live_edit.hpp), so it is validated exactly as a mission file is, then sent to the
// runner as one EditMission command.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/live/live_edit.hpp"
#include "sim/mission/mission_fields.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"
#include "web/handlers.hpp"
#include "web/limits.hpp"

namespace shoal {

namespace {

using nlohmann::json;

ApiError stale(std::uint64_t wanted, std::uint64_t current) {
    return ApiError(409, "stale_revision",
                    "the mission is at revision " + std::to_string(current) + ", not " +
                        std::to_string(wanted) + "; GET /api/v1/mission and retry",
                    "If-Match");
}

ApiResponse edit_response(const CommandResult& r, const std::vector<std::string>& warnings) {
    ApiResponse out =
        json_response({{"revision", r.revision}, {"message", r.message}, {"warnings", warnings}});
    tag_revision(out, r.revision);
    return out;
}

// A live edit through the mission's JSON document.
ApiResponse apply_json_edit(RunSource& runner, const ApiRequest& req,
                            const std::function<void(const Mission&, json&)>& edit) {
    return apply_edit(runner, req, [&](const Mission& base) {
        return edit_mission_json(base, [&](json& doc) { edit(base, doc); });
    });
}

int follower_count(const Mission& m) {
    return static_cast<int>(m.vehicles.followers.size());
}

// {to} 1..n and {from} 0..n (0 is the leader) of a link route; anything else is no resource.
std::pair<int, int> link_ends(const Params& params, const Mission& m) {
    const int n = follower_count(m);
    const auto to = parse_number<int>(params.at("to"));
    const auto from = parse_number<int>(params.at("from"));
    if (!to || *to < 1 || *to > n) {
        throw ApiError(
            404, "unknown_follower",
            "no follower " + params.at("to") + " (followers are 1.." + std::to_string(n) + ")",
            "to");
    }
    if (!from || *from < 0 || *from > n) {
        throw ApiError(404, "unknown_follower",
                       "no sender " + params.at("from") + " (0 is the leader, followers are 1.." +
                           std::to_string(n) + ")",
                       "from");
    }
    return {*to, *from};
}

// The index of the channel.links override for (to, from), or -1.
int override_index(const json& doc, int to, int from) {
    const json& links = doc.at("channel").at("links");
    for (std::size_t k = 0; k < links.size(); ++k) {
        if (links[k].at("to") == to && links[k].at("from") == from) return static_cast<int>(k);
    }
    return -1;
}

std::string sender_name(int from) {
    return from == 0 ? std::string("the leader") : "follower " + std::to_string(from);
}

}  // namespace

ApiResponse apply_edit(RunSource& runner, const ApiRequest& req,
                       const std::function<Mission(const Mission&)>& change) {
    const std::optional<std::uint64_t> wanted = if_match(req);
    for (int attempt = 1;; ++attempt) {
        VersionedMission base = current_mission(runner);
        if (wanted && *wanted != base.revision) throw stale(*wanted, base.revision);
        Mission next = change(base.mission);
        const std::vector<std::string> warnings = theorem_warnings(next);
        const CommandResult r =
            run_command(runner, command::EditMission{std::move(next), base.revision});
        if (r.refusal == RefusalKind::stale) {
            if (wanted) throw stale(*wanted, r.revision);
            if (attempt < limits::kEditAttempts) continue;
        }
        check(r);
        return edit_response(r, warnings);
    }
}

ApiResponse get_mission(const ApiContext& ctx, const ApiRequest&, const Params&) {
    const VersionedMission v = current_mission(ctx.runner);
    ApiResponse r = json_response(mission_to_json(v.mission));
    tag_revision(r, v.revision);
    return r;
}

ApiResponse put_mission(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    const json body = parse_body(req);
    const std::optional<std::uint64_t> wanted = if_match(req);
    Mission m = mission_from_json(body);
    const std::vector<std::string> warnings = theorem_warnings(m);
    // The revision is compared on the simulation thread, so no edit can slip in between.
    const CommandResult r = run_command(ctx.runner, command::ReplaceMission{std::move(m), wanted});
    if (r.refusal == RefusalKind::stale && wanted) throw stale(*wanted, r.revision);
    check(r);
    return edit_response(r, warnings);
}

ApiResponse patch_mission(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    const json patch = parse_body(req);
    return apply_edit(ctx.runner, req,
                      [&](const Mission& base) { return apply_merge_patch(base, patch); });
}

ApiResponse patch_gains(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    const json patch = parse_body(req);
    require_object(patch, "", "a JSON merge patch object of gain sections");
    std::vector<std::string> sections;
    const Mission defaults;
    visit_gain_sections(defaults,
                        [&](const char* key, const auto&) { sections.emplace_back(key); });
    for (const auto& item : patch.items()) {
        if (std::find(sections.begin(), sections.end(), item.key()) == sections.end()) {
            std::string names;
            for (const std::string& s : sections) names += (names.empty() ? "" : ", ") + s;
            throw ApiError(
                422, "invalid_body",
                "not a gain section (" + names + "); PATCH /api/v1/mission edits the rest",
                item.key());
        }
    }
    return apply_edit(ctx.runner, req,
                      [&](const Mission& base) { return apply_merge_patch(base, patch); });
}

ApiResponse put_link(const ApiContext& ctx, const ApiRequest& req, const Params& params) {
    double weight = 1.0;
    if (!req.body.empty()) {
        const json body = parse_body(req);
        require_object(body, "", "an object {\"weight\": w}");
        only_keys(body, {"weight"});
        if (const auto it = body.find("weight"); it != body.end()) {
            if (!it->is_number() || !(it->get<double>() > 0) || !std::isfinite(it->get<double>())) {
                throw ApiError(422, "invalid_body",
                               "a link weight is a positive number; DELETE removes a link",
                               "weight");
            }
            weight = it->get<double>();
        }
    }
    return apply_edit(ctx.runner, req, [&](const Mission& base) {
        const auto [to, from] = link_ends(params, base);
        Mission edited = base;
        set_link_weight(edited.topology, to - 1, from - 1, weight);
        validate_mission(edited);
        return edited;
    });
}

ApiResponse delete_link(const ApiContext& ctx, const ApiRequest& req, const Params& params) {
    return apply_edit(ctx.runner, req, [&](const Mission& base) {
        const auto [to, from] = link_ends(params, base);
        if (!(link_weight(base.topology, to - 1, from - 1) > 0)) {
            throw ApiError(
                404, "unknown_link",
                "follower " + std::to_string(to) + " does not receive from " + sender_name(from));
        }
        Mission edited = base;
        set_link_weight(edited.topology, to - 1, from - 1, 0.0);
        // The link's channel override goes with it (the loader refuses overrides of absent
        // links).
        std::erase_if(edited.channel.links, [to = to, from = from](const LinkSpec& l) {
            return l.to == to && l.from == from;
        });
        validate_mission(edited);
        return edited;
    });
}

ApiResponse put_offset(const ApiContext& ctx, const ApiRequest& req, const Params& params) {
    json body = parse_body(req);
    json offset;
    if (body.is_array()) {
        offset = std::move(body);
    } else if (body.is_object() && body.contains("offset")) {
        only_keys(body, {"offset"});
        offset = std::move(body["offset"]);
    } else {
        throw ApiError(422, "invalid_body", "must be [x, y, z, theta, psi] or {\"offset\": [...]}",
                       "offset");
    }
    return apply_edit(ctx.runner, req, [&](const Mission& base) {
        const auto& followers = base.vehicles.followers;
        const auto it =
            std::find_if(followers.begin(), followers.end(),
                         [&](const FollowerSpec& f) { return f.name == params.at("name"); });
        if (it == followers.end()) {
            throw ApiError(404, "unknown_follower", "no follower named '" + params.at("name") + "'",
                           "name");
        }
        // edit_follower knows the compact (generated) fleet form as well as the listed one.
        const auto i = static_cast<std::size_t>(it - followers.begin());
        return edit_follower(base, i, {{"offset", offset}});
    });
}

ApiResponse put_channel_delay(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    const json body = parse_body(req);
    require_object(body, "channel.delay",
                   "a delay object {model, value, expression, sound_speed, processing}");
    return apply_json_edit(ctx.runner, req,
                           [&](const Mission&, json& doc) { doc["channel"]["delay"] = body; });
}

ApiResponse put_channel_link(const ApiContext& ctx, const ApiRequest& req, const Params& params) {
    const json body = parse_body(req);
    require_object(body, "", "an object {\"delay\"?: {...}, \"loss\"?: p}");
    only_keys(body, {"delay", "loss"});
    return apply_json_edit(ctx.runner, req, [&](const Mission& base, json& doc) {
        const auto [to, from] = link_ends(params, base);
        const json link = {{"to", to},
                           {"from", from},
                           {"delay", body.value("delay", json(nullptr))},
                           {"loss", body.value("loss", json(nullptr))}};
        json& links = doc["channel"]["links"];
        if (const int k = override_index(doc, to, from); k >= 0) {
            links[static_cast<std::size_t>(k)] = link;
        } else {
            links.push_back(link);
        }
    });
}

ApiResponse delete_channel_link(const ApiContext& ctx, const ApiRequest& req,
                                const Params& params) {
    return apply_json_edit(ctx.runner, req, [&](const Mission& base, json& doc) {
        const auto [to, from] = link_ends(params, base);
        const int k = override_index(doc, to, from);
        if (k < 0) {
            throw ApiError(404, "unknown_override",
                           "no channel override for the link to " + std::to_string(to) + " from " +
                               std::to_string(from));
        }
        doc["channel"]["links"].erase(static_cast<std::size_t>(k));
    });
}

ApiResponse put_disturbance(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    const json body = parse_body(req);
    require_object(body, "disturbance", "a disturbance object {frame, dofs, noise_std}");
    return apply_json_edit(ctx.runner, req,
                           [&](const Mission&, json& doc) { doc["disturbance"] = body; });
}

}  // namespace shoal
