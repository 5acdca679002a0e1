// The timeline's actions (sim/mission/timeline_actions.hpp).
#include "sim/mission/timeline_actions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "control/reachability.hpp"
#include "sim/mission/edit_rules.hpp"
#include "sim/mission/formation.hpp"
#include "sim/mission/json_fields.hpp"
#include "sim/mission/limits.hpp"
#include "sim/mission/mission_fields.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/mission_names.hpp"
#include "sim/mission/number_text.hpp"

namespace shoal {

using nlohmann::json;

namespace {

constexpr double kMaxTransition = 1e5;  // s

std::string follower_name(const Mission& m, int i) {
    return i == kLeaderSender ? std::string("the leader")
                              : m.vehicles.followers[std::size_t(i)].name;
}

// A 1-based follower of the action, as a 0-based index; refused when out of range.
int follower_index(const Mission& m, int number, const std::string& path) {
    const int n = int(m.vehicles.followers.size());
    if (number < 1 || number > n) {
        refuse(path, "follower " + std::to_string(number) + " does not exist (1.." +
                         std::to_string(n) + ")");
    }
    return number - 1;
}

std::vector<int> listed_followers(const Mission& m, const TimelineAction& a,
                                  const std::string& path) {
    if (a.followers.empty()) refuse(path + ".followers", "name at least one follower");
    std::vector<int> out;
    for (std::size_t k = 0; k < a.followers.size(); ++k) {
        out.push_back(follower_index(m, a.followers[k], index_path(path + ".followers", k)));
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

void insert_sorted(std::vector<int>& v, int x) {
    const auto it = std::lower_bound(v.begin(), v.end(), x);
    if (it == v.end() || *it != x) v.insert(it, x);
}

void set_link(Mission& m, const TimelineAction& a, const std::string& path, bool down) {
    const int to = follower_index(m, a.to, path + ".to");
    const int from = a.from == 0 ? kLeaderSender : follower_index(m, a.from, path + ".from");
    const TopologyEdge e{to, from, 1.0};
    const auto& declared = m.topology.edges;
    if (!std::binary_search(declared.begin(), declared.end(), e, edge_before)) {
        refuse(path, follower_name(m, to) + " <- " + follower_name(m, from) +
                         " is not a link of the topology");
    }
    auto& links = m.effects.links_down;
    const auto it = std::lower_bound(links.begin(), links.end(), e, edge_before);
    const bool is_down = it != links.end() && it->to == to && it->from == from;
    if (down && !is_down) links.insert(it, e);
    if (!down && is_down) links.erase(it);
}

// Every declared link into or out of each follower, down or up.
void set_follower_links(Mission& m, const std::vector<int>& followers, bool down) {
    auto& links = m.effects.links_down;
    const auto touches = [&](const TopologyEdge& e) {
        return std::binary_search(followers.begin(), followers.end(), e.to) ||
               (e.from != kLeaderSender &&
                std::binary_search(followers.begin(), followers.end(), e.from));
    };
    if (down) {
        for (const auto& e : m.topology.edges) {
            if (touches(e)) links.push_back({e.to, e.from, 1.0});
        }
        std::sort(links.begin(), links.end(), edge_before);
        links.erase(std::unique(links.begin(), links.end(),
                                [](const TopologyEdge& x, const TopologyEdge& y) {
                                    return x.to == y.to && x.from == y.from;
                                }),
                    links.end());
    } else {
        std::erase_if(links, touches);
    }
}

// The disturbance of `dof` with `g` added over (a, b]: the segments split at a and b, each piece
// inside the interval summing its expression and g.
std::vector<DisturbanceSegment> add_gust(const std::vector<DisturbanceSegment>& segments, double a,
                                         double b, const std::string& g) {
    std::vector<double> cuts{a, b};
    for (const auto& s : segments) cuts.push_back(s.until);
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    std::vector<DisturbanceSegment> out;
    for (const double until : cuts) {
        // The segment covering the piece that ends at `until`; beyond the last one, zero.
        std::string base = "0";
        for (const auto& s : segments) {
            if (s.until >= until) {
                base = s.expression;
                break;
            }
        }
        const bool inside = until > a && until <= b;
        out.push_back({until, inside ? "(" + base + ") + (" + g + ")" : base});
    }
    return out;
}

// A change of the mission's document (the timeline left out: an action never plans another),
// read back through the loader so that it is validated as a file is.
// `replace_sections`: each top-level key of the patch replaces that section whole (a topology
// replaced, an edit recorded from a live session); otherwise a JSON merge patch (RFC 7386).
void apply_patch(Mission& m, const json& patch, double at, const std::string& path,
                 bool replace_sections) {
    if (patch.contains("timeline")) {
        refuse(path, "an action cannot change the timeline itself");
    }
    json doc = mission_to_json(m);
    doc.erase("timeline");
    if (replace_sections) {
        for (const auto& [key, value] : patch.items()) doc[key] = value;
    } else {
        doc.merge_patch(patch);
    }
    Mission next;
    try {
        next = mission_from_json(doc);
    } catch (const MissionError& e) {
        refuse(path, "at t = " + format_number(at) + " s, " + e.path() + ": " + e.reason());
    }
    if (const auto why = live_edit_refusal(m, next)) refuse(path, why->path + ": " + why->reason);
    next.timeline = std::move(m.timeline);
    next.effects = std::move(m.effects);
    // Links taken down that the new topology no longer has are simply gone.
    std::erase_if(next.effects.links_down, [&](const TopologyEdge& e) {
        return !std::binary_search(next.topology.edges.begin(), next.topology.edges.end(), e,
                                   edge_before);
    });
    m = std::move(next);
}

std::vector<Vec5Array> offsets_of(const Mission& m) {
    std::vector<Vec5Array> out;
    for (const auto& f : m.vehicles.followers) out.push_back(f.offset);
    return out;
}

}  // namespace

std::optional<FormationBlend> apply_action(Mission& m, const TimelineAction& a,
                                           const std::string& path) {
    if (!std::isfinite(a.at) || a.at < 0 || a.at > kMaxRunSeconds) {
        refuse(path + ".at", "must be a time in [0, " + format_number(kMaxRunSeconds) +
                                 "] s, got " + format_number(a.at));
    }
    switch (a.action) {
        case ActionKind::link_down:
        case ActionKind::link_up:
            set_link(m, a, path, a.action == ActionKind::link_down);
            break;
        case ActionKind::links_down:
        case ActionKind::links_up:
            set_follower_links(m, listed_followers(m, a, path), a.action == ActionKind::links_down);
            break;
        case ActionKind::vehicle_lost:
            for (const int i : listed_followers(m, a, path)) insert_sorted(m.effects.lost, i);
            break;
        case ActionKind::vehicle_rejoin:
            for (const int i : listed_followers(m, a, path)) std::erase(m.effects.lost, i);
            break;
        case ActionKind::formation: {
            const std::size_t n = m.vehicles.followers.size();
            std::vector<Vec5Array> to;
            if (a.pattern) {
                to = formation_slots(*a.pattern, int(n));
            } else if (a.offsets.size() == n) {
                to = a.offsets;
            } else {
                refuse(path + ".offsets", "give one offset per follower (" + std::to_string(n) +
                                              "), or a pattern; got " +
                                              std::to_string(a.offsets.size()));
            }
            for (std::size_t i = 0; i < to.size(); ++i) {
                for (std::size_t k = 0; k < 5; ++k) {
                    if (!std::isfinite(to[i][k]) || std::abs(to[i][k]) > 1e6) {
                        refuse(
                            index_path(index_path(path + ".offsets", i), k),
                            "must be a finite offset within 1e6, got " + format_number(to[i][k]));
                    }
                }
            }
            if (!std::isfinite(a.transition) || a.transition < 0 || a.transition > kMaxTransition) {
                refuse(path + ".transition", "must be in [0, " + format_number(kMaxTransition) +
                                                 "] s, got " + format_number(a.transition));
            }
            if (a.transition > 0)
                return FormationBlend{offsets_of(m), to, a.at, a.at + a.transition};
            for (std::size_t i = 0; i < n; ++i) m.vehicles.followers[i].offset = to[i];
            break;
        }
        case ActionKind::gust: {
            if (!std::isfinite(a.duration) || a.duration <= 0 || a.duration > kMaxRunSeconds) {
                refuse(path + ".duration", "must be in (0, " + format_number(kMaxRunSeconds) +
                                               "] s, got " + format_number(a.duration));
            }
            if (a.expression.empty()) refuse(path + ".expression", "missing: the gust, of t");
            Mission next = m;
            auto& segments = next.disturbance.dofs[std::size_t(a.dof)];
            segments = add_gust(segments, a.at, a.at + a.duration, a.expression);
            try {
                validate_mission(next);
            } catch (const MissionError& e) {
                refuse(path + ".expression", e.reason());
            }
            m = std::move(next);
            break;
        }
        case ActionKind::gains:
        case ActionKind::channel:
        case ActionKind::topology:
        case ActionKind::edit: {
            const json patch = json::parse(a.patch);
            if (a.action == ActionKind::gains) {
                for (const auto& item : patch.items()) {
                    const std::string key = item.key();  // a lambda cannot capture a binding
                    bool known = false;
                    visit_gain_sections(
                        m, [&](const char* name, const auto&) { known = known || key == name; });
                    if (!known) {
                        refuse(path + ".gains." + key,
                               "not a gain section (fxtdo, fxtso, observers, controller, "
                               "consensus, trigger)");
                    }
                }
            }
            apply_patch(m, patch, a.at, path,
                        a.action == ActionKind::topology || a.action == ActionKind::edit);
            break;
        }
    }
    return std::nullopt;
}

void blend_offsets(Mission& m, const FormationBlend& b, double t) {
    const double u = std::clamp((t - b.start) / (b.end - b.start), 0.0, 1.0);
    const double s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    for (std::size_t i = 0; i < m.vehicles.followers.size(); ++i) {
        for (std::size_t k = 0; k < 5; ++k) {
            m.vehicles.followers[i].offset[k] =
                u >= 1.0 ? b.to[i][k] : b.from[i][k] + s * (b.to[i][k] - b.from[i][k]);
        }
    }
}

std::vector<int> cut_off_followers(const Mission& m) {
    if (m.effects.empty()) return {};
    std::vector<TopologyEdge> edges;
    edges.reserve(m.topology.edges.size());
    for (const auto& e : m.topology.edges) {
        if (!m.effects.removes(e)) edges.push_back(e);
    }
    return unreachable_followers(int(m.vehicles.followers.size()), edges);
}

std::vector<std::string> validate_timeline(const Mission& m) {
    if (m.timeline.empty()) return {};
    Mission running = m;
    running.timeline.clear();
    std::vector<std::string> warnings;
    std::vector<int> cut_before;
    for (std::size_t k = 0; k < m.timeline.size(); ++k) {
        const TimelineAction& a = m.timeline[k];
        const std::string path = index_path("timeline", k);
        (void)apply_action(running, a, path);
        const std::vector<int> cut = cut_off_followers(running);
        if (!cut.empty() && running.controller.coupling == Coupling::paper) {
            refuse(path, "cuts " + follower_name(running, cut.front()) +
                             " off from the leader, which the paper coupling's (L+R)^-1 "
                             "cannot take; use controller.coupling local");
        }
        if (cut != cut_before && !cut.empty()) {
            std::string names;
            for (std::size_t c = 0; c < std::min<std::size_t>(cut.size(), 20); ++c) {
                names += (c ? ", " : "") + follower_name(running, cut[c]);
            }
            if (cut.size() > 20) names += " and " + std::to_string(cut.size() - 20) + " more";
            warnings.push_back("t = " + format_number(a.at) + " s (" + path + ", " +
                               name_of(kActionKinds, a.action) + "): " + names +
                               (cut.size() == 1 ? " is" : " are") + " cut off from the leader");
        }
        cut_before = cut;
    }
    return warnings;
}

}  // namespace shoal
