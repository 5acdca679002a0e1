// Whole-mission checks that do not depend on JSON: ranges, T/h whole, the topology's edges in
// order and reachable, per-link overrides naming existing links, delay expressions evaluable.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>

#include "control/reachability.hpp"
#include "sim/engine/expression.hpp"
#include "sim/mission/json_fields.hpp"
#include "sim/mission/limits.hpp"
#include "sim/mission/mission_field_visitors.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/mission_sections.hpp"
#include "sim/mission/timeline_actions.hpp"
#include "sim/mission/topology.hpp"

namespace shoal {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

std::vector<double> expression_check_times(const Mission& m) {
    const double period = m.sampling.period;
    if (!(period > 0) || !(m.time.end > 0) || !std::isfinite(m.time.end / period)) return {0.0};
    const double samples = std::floor(m.time.end / period + 1e-9);
    std::vector<double> times;
    if (samples + 1 <= kExpressionChecks) {
        for (double k = 0; k <= samples; ++k) times.push_back(k * period);
        return times;
    }
    // The first half of the checks on the first samples, the rest spread evenly to the end.
    const int head = kExpressionChecks / 2, tail = kExpressionChecks - head;
    for (int k = 0; k < head; ++k) times.push_back(k * period);
    for (int k = 1; k <= tail; ++k) {
        const double sample = std::floor(samples * k / tail);
        if (sample >= head) times.push_back(sample * period);
    }
    times.erase(std::unique(times.begin(), times.end()), times.end());
    return times;
}

void validate_generator(const LinkGeneratorSpec& g, int n) {
    const std::string path = "topology.generator";
    check_ranges(g, path);
    const auto neighbours = [&](bool even) {
        if (even && g.neighbours % 2 != 0) {
            refuse(path + ".neighbours", "must be an even number (k/2 on each side), got " +
                                             std::to_string(g.neighbours));
        }
    };
    switch (g.pattern) {
        case LinkPattern::ring:
        case LinkPattern::path:
            neighbours(true);
            break;
        case LinkPattern::nearest:
            neighbours(false);
            break;
        case LinkPattern::grid:
            if (g.neighbours != 4 && g.neighbours != 8) {
                refuse(path + ".neighbours",
                       "a grid links 4 or 8 neighbours, got " + std::to_string(g.neighbours));
            }
            break;
        case LinkPattern::geometric:
            require_positive(g.radius, path + ".radius");
            break;
        case LinkPattern::complete:
            if (n > kMaxCompleteFollowers) {
                refuse(path + ".pattern", "complete links every pair and is limited to " +
                                              std::to_string(kMaxCompleteFollowers) +
                                              " followers, got " + std::to_string(n) +
                                              "; use a sparse pattern");
            }
            break;
    }
}

void validate_leader_links(const LeaderLinksSpec& l) {
    const std::string path = "topology.leader_links";
    const char* key = l.rule == LeaderRule::every ? ".every" : ".nearest";
    if (l.count < 1 || l.count > kMaxFollowers) {
        refuse(path + key,
               "must be 1.." + std::to_string(kMaxFollowers) + ", got " + std::to_string(l.count));
    }
    if (!std::isfinite(l.weight) || !kWeightRange.contains(l.weight)) {
        refuse(path + ".weight",
               "must be " + describe_range(kWeightRange, "") + ", got " + format_number(l.weight));
    }
}

void check_fleet_size(std::size_t n) {
    if (n == 0) refuse("vehicles.followers", "at least one follower is needed");
    if (n > static_cast<std::size_t>(kMaxFollowers)) {
        refuse("vehicles.followers", "at most " + std::to_string(kMaxFollowers) +
                                         " followers are supported, got " + std::to_string(n));
    }
}

namespace {

// The simulator's own expression type, with failures turned into refusals at `path`.
TimeExpression compile_expression(const std::string& text, const std::string& path) {
    try {
        return TimeExpression(text);
    } catch (const std::invalid_argument& e) {
        refuse(path, e.what());
    }
}

double evaluate_expression(const TimeExpression& e, double t, const std::string& path) {
    try {
        return e(t);
    } catch (const std::runtime_error& err) {
        refuse(path, "cannot evaluate at t = " + format_number(t) + " s: " + err.what());
    }
}

// Delays are evaluated at send times, which are sample times: the delay and disturbance
// expressions are checked at expression_check_times(m), a bounded set, so that validation costs
// the same for any run length.
void check_expression_values(const TimeExpression& e, const Mission& m, const std::string& path,
                             double after, double until, const Range& allowed,
                             std::string_view what) {
    for (const double t : expression_check_times(m)) {
        if (t <= after || t > until) continue;  // another segment's times
        const double value = evaluate_expression(e, t, path);
        if (!std::isfinite(value) || !allowed.contains(value)) {
            refuse(path, "evaluates to " + format_number(value) + " at t = " + format_number(t) +
                             " s; " + std::string(what) + " must be " +
                             describe_range(allowed, "") + " there");
        }
    }
}

void validate_delay(const DelaySpec& d, const std::string& path, const Mission& m) {
    check_ranges(d, path);
    if (d.model == DelaySpec::Model::expression) {
        const std::string expr_path = child_path(path, "expression");
        const TimeExpression delay = compile_expression(d.expression, expr_path);
        check_expression_values(delay, m, expr_path, -kInfinity, kInfinity, kDelayRange,
                                "a delay (s)");
    }
}

void validate_time(const Mission& m) {
    check_ranges(m.time, "time");
    check_ranges(m.sampling, "sampling");
    const double ratio = m.sampling.period / m.time.step;
    const double whole = std::round(ratio);
    if (whole < 1 || std::abs(ratio - whole) > 1e-9 * ratio) {
        refuse("sampling.period", "must be a whole multiple of time.step (" +
                                      format_number(m.time.step) +
                                      " s); period / step = " + format_number(ratio));
    }
    const double steps = m.time.end / m.time.step;
    if (steps > kMaxSteps) {
        refuse("time.end", "the run would take " + format_number(steps) +
                               " integration steps (time.end / time.step); at most " +
                               format_number(kMaxSteps) + " are allowed");
    }
}

void validate_fleet(const FleetSpec& fleet) {
    check_ranges(fleet.formation, "vehicles.fleet.formation");
    check_ranges(fleet.scatter, "vehicles.fleet.scatter");
    // The start is a follower's state: the same ranges as a follower's eta and nu.
    FollowerSpec start;
    start.eta = fleet.start_eta.value_or(Vec5Array{});
    start.nu = fleet.start_nu.value_or(Vec5Array{});
    check_ranges(start, "vehicles.fleet.start");
}

void validate_vehicles(const Mission& m) {
    const VehiclesSpec& v = m.vehicles;
    bool known_preset = false;
    for (const auto preset : kPresets) known_preset = known_preset || preset == v.preset;
    if (!known_preset) {
        refuse("vehicles.preset",
               "expected one of " + quoted_list(kPresets) + ", got \"" + v.preset + "\"");
    }
    check_ranges(v, "vehicles");
    if (v.parameters) check_ranges(*v.parameters, "vehicles.parameters");
    if (v.fleet) validate_fleet(*v.fleet);
    const std::size_t n = v.followers.size();
    check_fleet_size(n);

    std::unordered_map<std::string, std::size_t> first_with_name;
    for (std::size_t i = 0; i < n; ++i) {
        const FollowerSpec& f = v.followers[i];
        const std::string path = index_path("vehicles.followers", i);
        if (f.name.empty()) refuse(path + ".name", "a follower needs a non-empty name");
        if (f.name.size() > kMaxNameBytes)
            refuse(path + ".name", "a name is at most " + std::to_string(kMaxNameBytes) +
                                       " bytes, got " + std::to_string(f.name.size()));
        if (const auto [it, inserted] = first_with_name.emplace(f.name, i); !inserted) {
            refuse(path + ".name", "\"" + f.name + "\" is already the name of " +
                                       index_path("vehicles.followers", it->second));
        }
        check_ranges(f, path);
        if (std::abs(f.eta[3]) >= kMaxInitialPitch) {
            refuse(path + ".eta[3]",
                   "initial pitch must satisfy |theta| < " + format_number(kMaxInitialPitch) +
                       " rad (J is singular at pi/2), got " + format_number(f.eta[3]));
        }
    }
}

void validate_leader(const LeaderSpec& l, double duration) {
    check_ranges(l, "leader");
    validate_leader_path(l, duration);
    if (l.path.kind != PathKind::spiral) return;
    // theta0 = -atan(c / (R w)): needs R w != 0 and the same pitch margin as the followers.
    if (l.radius * l.omega == 0) {
        refuse(l.radius == 0 ? "leader.radius" : "leader.omega",
               "the leader's pitch -atan(c / (R w)) needs R w != 0");
    }
    const double pitch = std::atan(l.climb / (l.radius * l.omega));
    if (std::abs(pitch) >= kMaxInitialPitch) {
        refuse("leader.climb", "the leader's pitch atan(c / (R w)) = " + format_number(pitch) +
                                   " rad is too steep; |theta| < " +
                                   format_number(kMaxInitialPitch) + " rad is needed");
    }
}

// The expanded edges, however they were written: in range, sorted by (to, from) without
// duplicates, positive weights, every follower reachable. O(followers + links).
void validate_topology(const Mission& m) {
    const TopologySpec& t = m.topology;
    const auto& followers = m.vehicles.followers;
    const int n = static_cast<int>(followers.size());
    if (t.generator) validate_generator(*t.generator, n);
    if (t.leader_links) validate_leader_links(*t.leader_links);
    if (t.edges.size() > static_cast<std::size_t>(kMaxLinks)) {
        refuse("topology", std::to_string(t.edges.size()) + " links exceed the limit of " +
                               std::to_string(kMaxLinks));
    }
    for (std::size_t k = 0; k < t.edges.size(); ++k) {
        const TopologyEdge& e = t.edges[k];
        const std::string path = index_path("topology.edges", k);
        if (e.to < 0 || e.to >= n || e.from < kLeaderSender || e.from >= n) {
            refuse(path, "link to " + std::to_string(e.to) + " from " + std::to_string(e.from) +
                             " is outside the fleet (0-based followers 0.." +
                             std::to_string(n - 1) + ", -1 the leader)");
        }
        if (e.to == e.from) {
            refuse(path, "a follower does not receive from itself: " + followers[e.to].name);
        }
        if (!std::isfinite(e.weight) || !kWeightRange.contains(e.weight)) {
            refuse(path, "a link's weight must be " + describe_range(kWeightRange, "") + ", got " +
                             format_number(e.weight));
        }
        if (k > 0 && !edge_before(t.edges[k - 1], e)) {
            refuse(path, "links must be sorted by (to, from) without duplicates");
        }
    }
    const std::vector<int> unreachable = unreachable_followers(n, t.edges);
    if (!unreachable.empty()) {
        // A huge fleet would make the message unreadable; the first names locate the problem.
        constexpr std::size_t kListed = 20;
        std::string names;
        for (std::size_t k = 0; k < std::min(kListed, unreachable.size()); ++k) {
            if (k > 0) names += ", ";
            names += followers[unreachable[k]].name;
        }
        if (unreachable.size() > kListed) {
            names += " and " + std::to_string(unreachable.size() - kListed) + " more";
        }
        refuse("topology", unreachable.size() == 1
                               ? "follower " + names + " is not reachable from the leader"
                               : "followers " + names + " are not reachable from the leader");
    }
}

// The modem model (docs/modelling.md, "Acoustic channel") sits on the acoustic delay, and decides
// collisions within one sampling period: every arrival must be over before the next period's
// transmissions (or, under TDMA, before the next slot's).
void validate_acoustic(const Mission& m) {
    const AcousticSpec& a = m.channel.acoustic;
    const std::string path = "channel.acoustic";
    check_ranges(a, path);
    if (!a.enabled) return;
    if (m.channel.delay.model != DelaySpec::Model::acoustic) {
        refuse("channel.delay.model",
               "the modem model (channel.acoustic.enabled) needs the "
               "\"acoustic\" delay, got \"" +
                   std::string(name_of(kDelayModels, m.channel.delay.model)) + "\"");
    }
    for (std::size_t k = 0; k < m.channel.links.size(); ++k) {
        if (m.channel.links[k].delay) {
            refuse(index_path("channel.links", k) + ".delay",
                   "under the modem model every link has the acoustic delay");
        }
    }
    if (m.controller.coupling == Coupling::paper &&
        m.vehicles.followers.size() > std::size_t(kMaxCompleteFollowers)) {
        refuse(path + ".enabled",
               "\"paper\" coupling links every pair of followers: the modem "
               "model takes at most " +
                   std::to_string(kMaxCompleteFollowers) +
                   " followers with it (use coupling \"local\")");
    }
    const double duration = a.packet_bits / a.bit_rate;
    const bool listens = a.collisions != CollisionRule::none || a.half_duplex;
    if (listens && !a.max_range) {
        refuse(path + ".max_range",
               "collisions and half duplex need a range that bounds who hears "
               "whom; set max_range or turn both off");
    }
    if (!listens) return;
    const double last_bit = duration + *a.max_range / m.channel.delay.sound_speed;
    if (a.tdma_slots == 0 && !(last_bit < m.sampling.period)) {
        refuse(path + ".packet_bits",
               "a packet (" + format_number(duration) + " s) and its travel over max_range (" +
                   format_number(last_bit - duration) + " s) must end within the sampling period " +
                   format_number(m.sampling.period) + " s");
    }
    if (a.tdma_slots > 0 && !(last_bit <= a.tdma_slot)) {
        refuse(path + ".tdma_slot", "a slot must hold a packet (" + format_number(duration) +
                                        " s) and its travel over max_range (" +
                                        format_number(last_bit - duration) + " s), got " +
                                        format_number(a.tdma_slot) + " s");
    }
}

void validate_channel(const Mission& m) {
    const ChannelSpec& c = m.channel;
    const int n = static_cast<int>(m.vehicles.followers.size());
    check_ranges(c, "channel");
    validate_delay(c.delay, "channel.delay", m);
    std::map<std::pair<int, int>, std::size_t> seen;
    for (std::size_t k = 0; k < c.links.size(); ++k) {
        const LinkSpec& link = c.links[k];
        const std::string path = index_path("channel.links", k);
        if (link.to < 1 || link.to > n) {
            refuse(path + ".to", "must be a follower number 1.." + std::to_string(n) + ", got " +
                                     std::to_string(link.to));
        }
        if (link.from < 0 || link.from > n) {
            refuse(path + ".from", "must be 0 (the leader) or a follower number 1.." +
                                       std::to_string(n) + ", got " + std::to_string(link.from));
        }
        const double weight = link_weight(m.topology, link.to - 1, link.from - 1);
        if (weight <= 0) {
            const std::string sender =
                link.from == 0 ? "the leader" : "follower " + std::to_string(link.from);
            refuse(path, "no such link in the topology: follower " + std::to_string(link.to) +
                             " does not receive from " + sender);
        }
        if (const auto [it, inserted] = seen.emplace(std::pair(link.to, link.from), k); !inserted) {
            refuse(path, "duplicate override: " + index_path("channel.links", it->second) +
                             " already sets the link to " + std::to_string(link.to) + " from " +
                             std::to_string(link.from));
        }
        if (link.delay) validate_delay(*link.delay, path + ".delay", m);
        if (link.loss) require_probability(*link.loss, path + ".loss");
    }
    validate_acoustic(m);
}

// Beyond kMaxDenseFollowers, `paper` coupling broadcasts message 3 and factors L+R
// (sim/engine/model.hpp): exact only when every follower hears a broadcast at the same step, so the
// channel's delay must be the same on every link and lossless, and L+R must be symmetric for its
// LDL^T.
void validate_paper_broadcast(const Mission& m) {
    const int n = static_cast<int>(m.vehicles.followers.size());
    if (m.controller.coupling != Coupling::paper || n <= kMaxDenseFollowers) return;
    const std::string why = "beyond " + std::to_string(kMaxDenseFollowers) +
                            " followers \"paper\" coupling broadcasts message 3 to every "
                            "follower at once (docs/modelling.md), so ";
    const ChannelSpec& c = m.channel;
    if (c.delay.model == DelaySpec::Model::acoustic) {
        refuse("channel.delay.model", why +
                                          "the delay must be the same on every link; an acoustic "
                                          "delay depends on each link's range (use \"constant\" "
                                          "or \"expression\", or coupling \"local\")");
    }
    if (c.loss > 0.0) {
        refuse("channel.loss", why + "no link may lose messages, got " + format_number(c.loss));
    }
    for (std::size_t k = 0; k < c.links.size(); ++k) {
        if (c.links[k].delay || c.links[k].loss) {
            refuse(index_path("channel.links", k),
                   why + "no link may have a delay or loss of its own");
        }
    }
    const auto& edges = m.topology.edges;
    const auto& followers = m.vehicles.followers;
    for (const TopologyEdge& e : edges) {
        if (e.from == kLeaderSender) continue;
        const double back = link_weight(m.topology, e.from, e.to);  // 0: no link back
        if (back == e.weight) continue;
        refuse("topology",
               why + "L+R must be symmetric (every link both ways, with one weight): " +
                   followers[e.to].name + " hears " + followers[e.from].name + " with weight " +
                   format_number(e.weight) + ", but " + followers[e.from].name +
                   (back > 0.0
                        ? " hears " + followers[e.to].name + " with weight " + format_number(back)
                        : " does not hear " + followers[e.to].name));
    }
}

void validate_disturbance(const Mission& m) {
    const DisturbanceSpec& d = m.disturbance;
    check_ranges(d, "disturbance");
    for (std::size_t k = 0; k < kDofNames.size(); ++k) {
        const std::string list_path = "disturbance.dofs." + std::string(kDofNames[k]);
        double previous = -std::numeric_limits<double>::infinity();
        for (std::size_t s = 0; s < d.dofs[k].size(); ++s) {
            const DisturbanceSegment& segment = d.dofs[k][s];
            const std::string path = index_path(list_path, s);
            // +infinity is "forever" (null in JSON); NaN and -infinity mean nothing here.
            if (std::isnan(segment.until) ||
                segment.until == -std::numeric_limits<double>::infinity()) {
                refuse(path + ".until",
                       "must be a number or null (forever), got " + format_number(segment.until));
            }
            if (s > 0 && !(segment.until > previous)) {
                refuse(path + ".until", "segments must end in strictly increasing order: " +
                                            format_number(segment.until) + " does not follow " +
                                            format_number(previous));
            }
            const std::string expr_path = path + ".expression";
            check_expression_values(compile_expression(segment.expression, expr_path), m, expr_path,
                                    previous, segment.until, kDisturbanceRange, "a disturbance");
            previous = segment.until;
        }
    }
}

void validate_gains(const Mission& m) {
    visit_gain_sections(m, [](const char* key, const auto& s) { check_ranges(s, key); });
    check_ranges(m.bounds, "bounds");
    check_ranges(m.metrics, "metrics");
    check_ranges(m.linear_do, "do");
    check_ranges(m.eso, "eso");
    // Explicit Euler on a first/second-order linear observer is stable while h * bandwidth < 1.
    for (const auto& [bandwidth, path] : {std::pair{m.linear_do.bandwidth, "do.bandwidth"},
                                          std::pair{m.eso.bandwidth, "eso.bandwidth"}}) {
        if (bandwidth * m.time.step >= 1.0) {
            refuse(path,
                   "bandwidth x time.step must stay below 1 for a stable explicit step, got " +
                       format_number(bandwidth * m.time.step));
        }
    }
}

}  // namespace

void validate_mission(const Mission& m) {
    validate_time(m);
    validate_vehicles(m);
    validate_leader(m.leader, m.time.end);
    validate_topology(m);
    validate_channel(m);
    validate_paper_broadcast(m);
    validate_disturbance(m);
    validate_current(m);
    validate_gains(m);
    (void)validate_timeline(m);  // the warnings are `shoal validate`'s to print
}

}  // namespace shoal
