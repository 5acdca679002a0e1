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
#include "sim/expression.hpp"
#include "sim/json_fields.hpp"
#include "sim/mission_json.hpp"
#include "sim/mission_sections.hpp"
#include "sim/topology.hpp"

namespace shoal {

namespace {
constexpr double kHalfPi = 1.5707963267948966;
}  // namespace

void validate_generator(const LinkGeneratorSpec& g, int n) {
    const std::string path = "topology.generator";
    require_positive(g.weight, path + ".weight");
    const auto neighbours = [&](bool even) {
        if (g.neighbours < 1 || g.neighbours > kMaxGeneratedNeighbours ||
            (even && g.neighbours % 2 != 0)) {
            refuse(path + ".neighbours", std::string("must be ") + (even ? "an even number " : "") +
                                             "in 1.." + std::to_string(kMaxGeneratedNeighbours) +
                                             ", got " + std::to_string(g.neighbours));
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
            if (g.columns < 0) {
                refuse(path + ".columns",
                       "must be >= 0 (0: ceil(sqrt(n))), got " + std::to_string(g.columns));
            }
            break;
        case LinkPattern::geometric:
            require_positive(g.radius, path + ".radius");
            if (!std::isfinite(g.probability) || g.probability <= 0 || g.probability > 1) {
                refuse(path + ".probability",
                       "must be in (0, 1], got " + format_number(g.probability));
            }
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
    require_positive(l.weight, path + ".weight");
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

// Only the chosen model's fields are range-checked: the others are inert, and refusing a
// stale value there would block switching models.
void validate_delay(const DelaySpec& d, const std::string& path, const Mission& m) {
    require_finite(d.value, child_path(path, "value"));
    require_finite(d.sound_speed, child_path(path, "sound_speed"));
    require_finite(d.processing, child_path(path, "processing"));
    switch (d.model) {
        case DelaySpec::Model::constant:
            if (d.value < 0) {
                refuse(child_path(path, "value"),
                       "a delay cannot be negative, got " + format_number(d.value));
            }
            break;
        case DelaySpec::Model::acoustic:
            require_positive(d.sound_speed, child_path(path, "sound_speed"));
            if (d.processing < 0) {
                refuse(child_path(path, "processing"),
                       "a processing delay cannot be negative, got " + format_number(d.processing));
            }
            break;
        case DelaySpec::Model::expression: {
            const std::string expr_path = child_path(path, "expression");
            const TimeExpression delay = compile_expression(d.expression, expr_path);
            // The channel evaluates the delay at send times, which are sample times.
            const double period = m.sampling.period;
            const auto samples = static_cast<long long>(std::floor(m.time.end / period + 1e-9));
            for (long long k = 0; k <= samples; ++k) {
                const double t = static_cast<double>(k) * period;
                const double value = evaluate_expression(delay, t, expr_path);
                if (!std::isfinite(value) || value < 0) {
                    refuse(expr_path, "evaluates to " + format_number(value) +
                                          " at t = " + format_number(t) +
                                          " s; a delay must be finite and non-negative");
                }
            }
            break;
        }
    }
}

void validate_time(const Mission& m) {
    require_positive(m.time.step, "time.step");
    require_positive(m.time.end, "time.end");
    require_positive(m.sampling.period, "sampling.period");
    const double ratio = m.sampling.period / m.time.step;
    const double whole = std::round(ratio);
    if (whole < 1 || std::abs(ratio - whole) > 1e-9 * ratio) {
        refuse("sampling.period", "must be a whole multiple of time.step (" +
                                      format_number(m.time.step) +
                                      " s); period / step = " + format_number(ratio));
    }
}

void validate_fleet(const FleetSpec& fleet) {
    const std::string path = "vehicles.fleet";
    const FormationSpec& f = fleet.formation;
    require_positive(f.spacing, path + ".formation.spacing");
    if (f.columns < 0) {
        refuse(path + ".formation.columns",
               "must be >= 0 (0: ceil(sqrt(count))), got " + std::to_string(f.columns));
    }
    if (!std::isfinite(f.half_angle) || f.half_angle <= 0 || f.half_angle > kHalfPi) {
        refuse(path + ".formation.half_angle",
               "must be in (0, pi/2] rad, got " + format_number(f.half_angle));
    }
    require_finite(f.orientation, path + ".formation.orientation");
    for (const auto& [start, key] : {std::pair{&fleet.start_eta, "eta"}, {&fleet.start_nu, "nu"}}) {
        if (!*start) continue;
        for (std::size_t k = 0; k < 5; ++k) {
            require_finite((**start)[k], index_path(path + ".start." + key, k));
        }
    }
    require_non_negative(fleet.scatter.position, path + ".scatter.position");
    require_non_negative(fleet.scatter.angle, path + ".scatter.angle");
}

void validate_vehicles(const Mission& m) {
    const VehiclesSpec& v = m.vehicles;
    bool known_preset = false;
    for (const auto preset : kPresets) known_preset = known_preset || preset == v.preset;
    if (!known_preset) {
        refuse("vehicles.preset",
               "expected one of " + quoted_list(kPresets) + ", got \"" + v.preset + "\"");
    }
    if (v.parameters) {
        for (std::size_t k = 0; k < 5; ++k) {
            require_positive(v.parameters->mass[k], index_path("vehicles.parameters.mass", k));
            require_positive(v.parameters->damping[k],
                             index_path("vehicles.parameters.damping", k));
        }
        require_non_negative(v.parameters->restoring, "vehicles.parameters.restoring");
    }
    if (!std::isfinite(v.variation) || v.variation < 0 || v.variation > 0.5) {
        refuse("vehicles.variation", "must be in [0, 0.5], got " + format_number(v.variation));
    }
    if (v.thrust_limit) {
        for (std::size_t k = 0; k < 5; ++k) {
            require_positive((*v.thrust_limit)[k], index_path("vehicles.thrust_limit", k));
        }
    }

    if (v.fleet) validate_fleet(*v.fleet);
    const std::size_t n = v.followers.size();
    check_fleet_size(n);
    // Checked here, before the n x n topology, because it depends on the fleet size alone.
    if (m.controller.coupling == Coupling::paper &&
        n > static_cast<std::size_t>(kMaxDenseFollowers)) {
        refuse("controller.coupling", "the dense (L+R)^-1 of \"paper\" coupling is limited to " +
                                          std::to_string(kMaxDenseFollowers) + " followers, got " +
                                          std::to_string(n) + "; use \"local\"");
    }

    std::unordered_map<std::string, std::size_t> first_with_name;
    for (std::size_t i = 0; i < n; ++i) {
        const FollowerSpec& f = v.followers[i];
        const std::string path = index_path("vehicles.followers", i);
        if (f.name.empty()) refuse(path + ".name", "a follower needs a non-empty name");
        if (const auto [it, inserted] = first_with_name.emplace(f.name, i); !inserted) {
            refuse(path + ".name", "\"" + f.name + "\" is already the name of " +
                                       index_path("vehicles.followers", it->second));
        }
        for (std::size_t k = 0; k < 5; ++k) {
            require_finite(f.eta[k], index_path(path + ".eta", k));
            require_finite(f.nu[k], index_path(path + ".nu", k));
            require_finite(f.offset[k], index_path(path + ".offset", k));
        }
        if (std::abs(f.eta[3]) >= 1.4) {
            refuse(path + ".eta[3]",
                   "initial pitch must satisfy |theta| < 1.4 rad (J is singular "
                   "at pi/2), got " +
                       format_number(f.eta[3]));
        }
    }
}

void validate_leader(const LeaderSpec& l) {
    require_finite(l.radius, "leader.radius");
    require_finite(l.omega, "leader.omega");
    require_finite(l.climb, "leader.climb");
    // theta0 = -atan(c / (R w)): needs R w != 0 and the same pitch margin as the followers.
    if (l.radius * l.omega == 0) {
        refuse(l.radius == 0 ? "leader.radius" : "leader.omega",
               "the leader's pitch -atan(c / (R w)) needs R w != 0");
    }
    const double pitch = std::atan(l.climb / (l.radius * l.omega));
    if (std::abs(pitch) >= 1.4) {
        refuse("leader.climb", "the leader's pitch atan(c / (R w)) = " + format_number(pitch) +
                                   " rad is too steep; |theta| < 1.4 rad is needed");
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
        if (!std::isfinite(e.weight) || !(e.weight > 0)) {
            refuse(path,
                   "a link's weight must be finite and positive, got " + format_number(e.weight));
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

void validate_channel(const Mission& m) {
    const ChannelSpec& c = m.channel;
    const int n = static_cast<int>(m.vehicles.followers.size());
    validate_delay(c.delay, "channel.delay", m);
    require_probability(c.loss, "channel.loss");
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
    require_non_negative(c.measurement_noise_variance, "channel.measurement_noise_variance");
}

void validate_disturbance(const DisturbanceSpec& d) {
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
            previous = segment.until;
            compile_expression(segment.expression, path + ".expression");  // parsing is the check
        }
    }
    require_non_negative(d.noise_std, "disturbance.noise_std");
}

void validate_gains(const Mission& m) {
    const std::pair<double, const char*> positive[] = {
        {m.fxtdo.k1, "fxtdo.k1"},
        {m.fxtdo.k2, "fxtdo.k2"},
        {m.fxtdo.k3, "fxtdo.k3"},
        {m.fxtso.k4, "fxtso.k4"},
        {m.fxtso.k5, "fxtso.k5"},
        {m.fxtso.k6, "fxtso.k6"},
        {m.fxtso.k7, "fxtso.k7"},
        {m.controller.rho1, "controller.rho1"},
        {m.controller.rho2, "controller.rho2"},
        {m.controller.rho3, "controller.rho3"},
        {m.controller.rho4, "controller.rho4"},
        {m.controller.beta1, "controller.beta1"},
        {m.controller.beta2, "controller.beta2"},
        {m.controller.beta3, "controller.beta3"},
        {m.controller.beta4, "controller.beta4"},
        {m.controller.b1, "controller.b1"},
        {m.controller.b2, "controller.b2"},
        {m.controller.b3, "controller.b3"},
        {m.controller.b4, "controller.b4"},
        {m.controller.kappa1, "controller.kappa1"},
        {m.controller.kappa2, "controller.kappa2"},
        {m.controller.kappa3, "controller.kappa3"},
        {m.controller.chi, "controller.chi"},
        {m.bounds.omega, "bounds.omega"},
        {m.metrics.window_end, "metrics.window_end"},
        {m.metrics.steady_window, "metrics.steady_window"},
        {m.metrics.disturbance_tolerance, "metrics.disturbance_tolerance"},
        {m.metrics.leader_position_tolerance, "metrics.leader_position_tolerance"},
        {m.metrics.leader_velocity_tolerance, "metrics.leader_velocity_tolerance"},
        {m.metrics.formation_position_tolerance, "metrics.formation_position_tolerance"},
        {m.metrics.formation_angle_tolerance, "metrics.formation_angle_tolerance"},
    };
    for (const auto& [value, path] : positive) require_positive(value, path);

    require_non_negative(m.fxtdo.input_filter_tau, "fxtdo.input_filter_tau");
    const double alpha = m.observers.alpha;
    if (!std::isfinite(alpha) || alpha <= 0 || alpha >= 1) {
        refuse("observers.alpha", "must be in (0, 1), got " + format_number(alpha));
    }
    const double beta = m.observers.beta;
    if (!std::isfinite(beta) || beta <= 1) {
        refuse("observers.beta", "must be greater than 1, got " + format_number(beta));
    }
    if (m.controller.power_cap) require_positive(*m.controller.power_cap, "controller.power_cap");
    require_non_negative(m.controller.linear_zone, "controller.linear_zone");
    if (m.controller.accel_limit) {
        require_positive(*m.controller.accel_limit, "controller.accel_limit");
    }
    const double gamma = m.consensus.neighbour_weight;
    if (!std::isfinite(gamma) || gamma <= 0 || gamma > 1) {
        refuse("consensus.neighbour_weight", "must be in (0, 1], got " + format_number(gamma));
    }
    require_non_negative(m.trigger.kappa4, "trigger.kappa4");
    require_non_negative(m.trigger.kappa5, "trigger.kappa5");
    require_non_negative(m.trigger.static_threshold, "trigger.static_threshold");
    // Explicit Euler on a first/second-order linear observer is stable while h * bandwidth < 1.
    for (const auto& [bandwidth, path] : {std::pair{m.linear_do.bandwidth, "do.bandwidth"},
                                          std::pair{m.eso.bandwidth, "eso.bandwidth"}}) {
        require_positive(bandwidth, path);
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
    validate_leader(m.leader);
    validate_topology(m);
    validate_channel(m);
    validate_disturbance(m.disturbance);
    validate_gains(m);
}

}  // namespace shoal
