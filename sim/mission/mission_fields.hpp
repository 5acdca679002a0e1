// Each mission field declared once: its JSON name, its member, unit, physical range and one
// line of doc. From these declarations come the JSON reader and writer of the plain
// sections, the range checks (refusals name the path), the field table of docs/missions.md
// (`shoal mission-docs`) and the mission's JSON schema (mission_schema()).
//
// `visit_fields(spec, visitor)` calls, for each field in the order of the file:
//   visitor.field(info, member)               number, integer, seed, boolean, string, Vec5Array
//                                             and their std::optional (null in JSON)
//   visitor.choice(info, member, names)       an enumeration and its table
//                                             (sim/mission/mission_names.hpp)
//   visitor.forever(info, member)             a time where +infinity is written null (JSON has
//                                             no infinity): a disturbance segment's end
//   visitor.section(info, member)             a std::optional of another declared section (null
//                                             in JSON): a link's own delay
// with `spec` const for the writer and the checks, mutable for the reader.
#pragma once

#include <limits>
#include <string_view>
#include <type_traits>
#include <vector>

#include "sim/mission/limits.hpp"
#include "sim/mission/mission.hpp"
#include "sim/mission/mission_names.hpp"

namespace shoal {

// Validation evaluates delay and disturbance expressions at this many sample times at most:
// the first half of them and the rest spread evenly to the end (the engine checks every value
// while it runs).
inline constexpr int kExpressionChecks = 4096;

// The sample times at which validate_mission evaluates the delay and disturbance expressions:
// every sample of a run of up to kExpressionChecks samples (sim/mission/mission_fields.hpp), else
// the first half of them and the rest spread evenly to time.end, so that validating costs the same
// for any run length. The engine checks every value it uses while it runs.
std::vector<double> expression_check_times(const Mission& m);

struct FieldInfo {
    std::string_view name;  // the JSON key
    std::string_view unit;  // SI, "" for none
    Range range;            // for numbers (each component of a Vec5Array), integers, seeds
    std::string_view doc;   // one line
};

template <class S, class T>
using Same = std::is_same<std::remove_const_t<S>, T>;

// ---- the sections -------------------------------------------------------------------------

template <class S, class V>
requires Same<S, TimeSpec>::value void visit_fields(S& s, V& v) {
    v.field({"step", "s", positive_up_to(1.0), "integration step h (T / h whole)"}, s.step);
    v.field({"end", "s", positive_up_to(kMaxRunSeconds), "run length (at most 1e8 steps)"}, s.end);
}

template <class S, class V>
requires Same<S, SamplingSpec>::value void visit_fields(S& s, V& v) {
    v.field({"period", "s", positive_up_to(100.0), "sampling period T, a whole multiple of h"},
            s.period);
    v.field({"average", "", {}, "integrate-and-dump over (t_m - T, t_m] (section 9)"}, s.average);
}

template <class S, class V>
requires Same<S, VehicleParameters>::value void visit_fields(S& s, V& v) {
    v.field({"mass", "kg, kg m^2", positive_up_to(1e6), "m11 m22 m33 m55 m66"}, s.mass);
    v.field({"damping", "N s/m, N m s/rad", positive_up_to(1e6), "d11 d22 d33 d55 d66"}, s.damping);
    v.field({"restoring", "N m", non_negative_up_to(1e6), "W_GML"}, s.restoring);
}

template <class S, class V>
requires Same<S, VehiclesSpec>::value void visit_fields(S& s, V& v) {
    v.field({"preset", "", {}, "\"formation-literature\" or \"remus100\" (section 8)"}, s.preset);
    v.field({"variation", "", within(0.0, 0.5), "parameters times 1 + U[-variation, variation]"},
            s.variation);
    v.field({"thrust_limit", "N, N m", positive_up_to(1e9), "per-DOF |tau| limit; null: none"},
            s.thrust_limit);
}

template <class S, class V>
requires Same<S, FollowerSpec>::value void visit_fields(S& s, V& v) {
    v.field({"name", "", {}, "shown in reports; unique, not empty"}, s.name);
    v.field({"eta", "m, rad", within(-1e6, 1e6), "initial x y z theta psi (|theta| < 1.4)"}, s.eta);
    v.field({"nu", "m/s, rad/s", within(-100.0, 100.0), "initial u v w q r (body frame)"}, s.nu);
    v.field({"offset", "m, rad", within(-1e5, 1e5), "formation offset o_i"}, s.offset);
}

template <class S, class V>
requires Same<S, FormationSpec>::value void visit_fields(S& s, V& v) {
    v.choice({"pattern", "", {}, "where the slots are"}, s.pattern, kFormationPatterns);
    v.field({"spacing", "m", positive_up_to(1e4), "between neighbouring slots"}, s.spacing);
    v.field({"columns", "", within(0, kMaxFollowers), "grid: slots per row; 0: ceil(sqrt(n))"},
            s.columns);
    v.field({"half_angle", "rad", Range{0.0, 1.5707963267948966, true, false},
             "wedge: each arm's angle from the axis"},
            s.half_angle);
    v.field({"orientation", "rad", within(-7.0, 7.0), "the pattern's turn about z"}, s.orientation);
}

template <class S, class V>
requires Same<S, ScatterSpec>::value void visit_fields(S& s, V& v) {
    v.field({"position", "m", non_negative_up_to(1e4), "x, y, z each within +-position"},
            s.position);
    v.field({"angle", "rad", non_negative_up_to(1.0), "theta, psi each within +-angle"}, s.angle);
    v.field({"seed", "", {}, "the scatter's own random stream"}, s.seed);
}

template <class S, class V>
requires Same<S, LeaderSpec>::value void visit_fields(S& s, V& v) {
    v.field({"radius", "m", within(-1e5, 1e5), "R of the spiral (R w != 0)"}, s.radius);
    v.field({"omega", "rad/s", within(-10.0, 10.0), "w of the spiral"}, s.omega);
    v.field({"climb", "m/s", within(-10.0, 10.0), "c: z grows (diving, NED)"}, s.climb);
}

// leader.path (docs/missions.md, "Leader paths"); its lists (waypoints, origin, samples) are
// read and written by sim/mission/leader_path_json.cpp.
template <class S, class V>
requires Same<S, LeaderPathSpec>::value void visit_fields(S& s, V& v) {
    v.choice({"kind", "", {}, "spiral (leader.radius, omega, climb) or a path below"}, s.kind,
             kPathKinds);
    v.field({"speed", "m/s", positive_up_to(100.0), "waypoints, lawnmower: cruise speed"}, s.speed);
    v.field({"turn_radius", "m", positive_up_to(1e5), "waypoints, lawnmower: each corner's arc"},
            s.turn_radius);
    v.field({"smoothing", "m", non_negative_up_to(1e5),
             "> 0: instead, each corner's arc takes this much of either leg"},
            s.smoothing);
    v.choice({"end", "", {}, "after the last waypoint: stop, close the loop, fly them back"}, s.end,
             kPathEnds);
    v.field({"heading", "rad", within(-7.0, 7.0), "lawnmower: the first lane's direction (0: +x)"},
            s.heading);
    v.field({"lane_length", "m", positive_up_to(1e5), "lawnmower"}, s.lane_length);
    v.field({"lane_spacing", "m", within(-1e5, 1e5),
             "lawnmower: each lane at +90 deg of the heading from the last (< 0: -90 deg)"},
            s.lane_spacing);
    v.field({"lanes", "", within(1, 1000), "lawnmower"}, s.lanes);
    v.field({"depth", "m", within(-1e4, 1e4), "lawnmower: z of the lanes"}, s.depth);
    v.field({"x", "m", {}, "expression: muparser of t"}, s.x);
    v.field({"y", "m", {}, "expression: muparser of t"}, s.y);
    v.field({"z", "m", {}, "expression: muparser of t (depth)"}, s.z);
    v.field(
        {"file", "", {}, "samples: CSV t,x,y,z beside the mission, read when samples is absent"},
        s.file);
}

template <class S, class V>
requires Same<S, LinkGeneratorSpec>::value void visit_fields(S& s, V& v) {
    v.choice({"pattern", "", {}, "which links (each both ways)"}, s.pattern, kLinkPatterns);
    v.field({"neighbours", "", within(1, kMaxGeneratedNeighbours),
             "ring, path: k (even); grid: 4 or 8; nearest: k"},
            s.neighbours);
    v.field({"columns", "", within(0, kMaxFollowers), "grid: followers per row; 0: ceil(sqrt(n))"},
            s.columns);
    v.field({"radius", "m", non_negative_up_to(1e5), "geometric: slots within it are linked"},
            s.radius);
    v.field({"probability", "", Range{0.0, 1.0, true, false},
             "geometric: each pair within the radius kept with it"},
            s.probability);
    v.field({"seed", "", {}, "geometric: its own random stream"}, s.seed);
    v.field({"weight", "", kWeightRange, "a_ij of every generated link"}, s.weight);
}

template <class S, class V>
requires Same<S, DelaySpec>::value void visit_fields(S& s, V& v) {
    v.choice({"model", "", {}, "which of the fields below gives the delay"}, s.model, kDelayModels);
    v.field({"value", "s", kDelayRange, "constant delay"}, s.value);
    v.field({"expression", "s", {}, "muparser of t (send time); in [0, 1000] s"}, s.expression);
    v.field({"sound_speed", "m/s", within(100.0, 1e4), "acoustic: range / sound_speed"},
            s.sound_speed);
    v.field({"processing", "s", kDelayRange, "acoustic: added to range / c"}, s.processing);
}

// A per-link override (channel.links[]). The checks that depend on the fleet and the topology (a
// follower number, an existing link, no duplicate) are sim/mission/mission_validate.cpp's.
template <class S, class V>
requires Same<S, LinkSpec>::value void visit_fields(S& s, V& v) {
    v.field({"to", "", within(1, kMaxFollowers), "the receiving follower, 1..n (required)"}, s.to);
    v.field({"from", "", within(0, kMaxFollowers), "the sender: 0 the leader, else a follower"},
            s.from);
    v.section({"delay", "", {}, "this link's delay, as channel.delay; null: the channel's"},
              s.delay);
    v.field({"loss", "", within(0.0, 1.0), "this link's loss probability; null: channel.loss"},
            s.loss);
}

template <class S, class V>
requires Same<S, AcousticSpec>::value void visit_fields(S& s, V& v) {
    v.field({"enabled", "", {}, "the modem model below; off: range / c + processing only"},
            s.enabled);
    v.field({"max_range", "m", positive_up_to(1e6), "nothing is heard beyond it; null: no limit"},
            s.max_range);
    v.choice({"packet_error", "", {}, "range-dependent packet loss (sonar: the default)"},
             s.packet_error, kPacketErrorModels);
    v.field({"range_50", "m", positive_up_to(1e6), "logistic: half the packets lost here"},
            s.range_50);
    v.field({"width", "m", positive_up_to(1e6), "logistic: 1 / slope"}, s.width);
    v.field({"source_level", "dB re 1 uPa at 1 m", within(100.0, 250.0), "sonar: SL"},
            s.source_level);
    v.field({"frequency", "kHz", within(0.1, 1000.0), "sonar: carrier (Thorp, noise)"},
            s.frequency);
    v.field({"spreading", "", within(1.0, 2.0), "sonar: k (1 cylindrical, 2 spherical)"},
            s.spreading);
    v.field({"shipping", "", within(0.0, 1.0), "sonar: shipping activity (ambient noise)"},
            s.shipping);
    v.field({"wind", "m/s", non_negative_up_to(50.0), "sonar: wind speed (ambient noise)"}, s.wind);
    v.field({"bandwidth", "Hz", positive_up_to(1e6), "sonar: receiver bandwidth B"}, s.bandwidth);
    v.field({"bit_rate", "bit/s", positive_up_to(1e7), "a packet lasts packet_bits / bit_rate"},
            s.bit_rate);
    v.field({"packet_bits", "bit", within(1, 1000000), "one packet per sender per transmission"},
            s.packet_bits);
    v.choice({"collisions", "", {}, "overlapping arrivals: both lost, or only the weaker"},
             s.collisions, kCollisionRules);
    v.field({"half_duplex", "", {}, "no reception while transmitting"}, s.half_duplex);
    v.field({"tdma_slots", "", within(0, 100000), "slots per TDMA frame; 0: no TDMA"},
            s.tdma_slots);
    v.field({"tdma_slot", "s", positive_up_to(100.0), "TDMA slot length"}, s.tdma_slot);
}

template <class S, class V>
requires Same<S, ChannelSpec>::value void visit_fields(S& s, V& v) {
    v.field({"loss", "", within(0.0, 1.0), "probability a message is lost"}, s.loss);
    v.field({"measurement_noise_variance", "m^2, rad^2", non_negative_up_to(1e4),
             "Gaussian, on every measured eta and eta'"},
            s.measurement_noise_variance);
    v.choice({"compensation", "", {}, "predict: propagate messages 1 and 2 over their age"},
             s.compensation, kCompensations);
    v.field({"compensate_event_messages", "", {}, "also propagate message 3 as delta + a eps"},
            s.compensate_event_messages);
    v.field({"max_age", "s", positive_up_to(1e6),
             "a message older than this is not used (the link pulls nowhere); null: any age"},
            s.max_age);
}

template <class S, class V>
requires Same<S, DisturbanceSpec>::value void visit_fields(S& s, V& v) {
    v.choice({"frame", "", {}, "what the expressions are"}, s.frame, kFrames);
    v.field({"noise_std", "as the frame", non_negative_up_to(1e4), "Gaussian added per step"},
            s.noise_std);
}

// One piece of a DOF's disturbance (disturbance.dofs.u, v, w, q, r): it holds over (the previous
// segment's until, until]; mission_validate.cpp checks the order and the expression's values.
template <class S, class V>
requires Same<S, DisturbanceSegment>::value void visit_fields(S& s, V& v) {
    v.forever({"until", "s", {}, "the segment's end, increasing; null: forever"}, s.until);
    v.field({"expression", "as the frame", {}, "muparser of t"}, s.expression);
}

template <class S, class V>
requires Same<S, CurrentSpec>::value void visit_fields(S& s, V& v) {
    const Range speed = within(-kMaxCurrentSpeed, kMaxCurrentSpeed);
    v.choice({"kind", "", {}, "which of the fields below give the current (none: still water)"},
             s.kind, kCurrentKinds);
    v.field({"velocity", "m/s", speed, "uniform; gradient: at origin (north east down)"},
            s.velocity);
    v.field({"origin", "m", within(-1e6, 1e6), "gradient: where the velocity is `velocity`"},
            s.origin);
    v.field({"dv_dx", "1/s", within(-10.0, 10.0), "gradient: the velocity's change along x"},
            s.dv_dx);
    v.field({"dv_dy", "1/s", within(-10.0, 10.0), "gradient: the velocity's change along y"},
            s.dv_dy);
    v.field({"dv_dz", "1/s", within(-10.0, 10.0), "gradient: the velocity's change along z"},
            s.dv_dz);
    v.field({"north", "m/s", {}, "expression: muparser of t, x, y, z"}, s.north);
    v.field({"east", "m/s", {}, "expression: muparser of t, x, y, z"}, s.east);
    v.field({"down", "m/s", {}, "expression: muparser of t, x, y, z"}, s.down);
    v.field({"file", "", {}, "grid: CSV beside the mission (t,)x,y,z,north,east,down"}, s.file);
    v.field({"tidal_amplitude", "m/s", non_negative_up_to(kMaxCurrentSpeed),
             "added to any kind: amplitude sin(2 pi t / period + phase)"},
            s.tidal_amplitude);
    v.field({"tidal_period", "s", positive_up_to(1e7), "tidal: period (M2: 44714 s)"},
            s.tidal_period);
    v.field({"tidal_phase", "rad", within(-7.0, 7.0), "tidal: phase at t = 0"}, s.tidal_phase);
    v.field(
        {"tidal_direction", "rad", within(-7.0, 7.0), "tidal: heading of the flood, from north"},
        s.tidal_direction);
}

template <class S, class V>
requires Same<S, CurrentLayer>::value void visit_fields(S& s, V& v) {
    v.field({"depth", "m", within(-1e4, 1e5), "z of this layer (by increasing depth)"}, s.depth);
    v.field({"velocity", "m/s", within(-kMaxCurrentSpeed, kMaxCurrentSpeed),
             "north east down at this depth"},
            s.velocity);
}

template <class S, class V>
requires Same<S, FxtdoSpec>::value void visit_fields(S& s, V& v) {
    v.field({"k1", "", positive_up_to(1e6), "FxTDO gain (section 3)"}, s.k1);
    v.field({"k2", "", positive_up_to(1e6), "FxTDO gain"}, s.k2);
    v.field({"k3", "", positive_up_to(1e6), "FxTDO sign gain; Theorem 1: above sup |d|"}, s.k3);
    v.field({"input_filter_tau", "s", non_negative_up_to(100.0),
             "low-pass on the FxTDO input; 0: none (section 9)"},
            s.input_filter_tau);
}

template <class S, class V>
requires Same<S, FxtsoSpec>::value void visit_fields(S& s, V& v) {
    v.field({"k4", "", positive_up_to(1e6), "FxTSO position gain, neighbours"}, s.k4);
    v.field({"k5", "", positive_up_to(1e6), "FxTSO position gain, leader"}, s.k5);
    v.field({"k6", "", positive_up_to(1e6), "FxTSO velocity gain, neighbours"}, s.k6);
    v.field({"k7", "", positive_up_to(1e6), "FxTSO velocity gain, leader"}, s.k7);
}

template <class S, class V>
requires Same<S, ObserversSpec>::value void visit_fields(S& s, V& v) {
    v.field({"alpha", "", Range{0.0, 1.0, true, true}, "power below 1 (FxTDO, FxTSO, kappa1)"},
            s.alpha);
    v.field({"beta", "", Range{1.0, 10.0, true, false}, "power above 1 (FxTDO, FxTSO, kappa2)"},
            s.beta);
    v.choice({"initial_estimate", "", {}, "FxTSO start: zero or the leader's plan"},
             s.initial_estimate, kInitialEstimates);
    v.choice({"disturbance", "", {}, "which observer estimates d (docs/baselines.md)"},
             s.disturbance, kDisturbanceObservers);
}

template <class S, class V>
requires Same<S, LinearDoSpec>::value void visit_fields(S& s, V& v) {
    v.field({"bandwidth", "rad/s", positive_up_to(1e4), "l; l h < 1"}, s.bandwidth);
}

template <class S, class V>
requires Same<S, EsoSpec>::value void visit_fields(S& s, V& v) {
    v.field({"bandwidth", "rad/s", positive_up_to(1e4), "omega_o; omega_o h < 1"}, s.bandwidth);
}

template <class S, class V>
requires Same<S, ControllerSpec>::value void visit_fields(S& s, V& v) {
    const Range power = positive_up_to(1000.0);
    const Range gain = positive_up_to(1e6);
    v.field({"rho1", "", power, "surface power rho2/rho1 (Table 1)"}, s.rho1);
    v.field({"rho2", "", power, "Table 1"}, s.rho2);
    v.field({"rho3", "", power, "surface power rho4/rho3"}, s.rho3);
    v.field({"rho4", "", power, "Table 1"}, s.rho4);
    v.field({"beta1", "", power, "surface power beta2/beta1"}, s.beta1);
    v.field({"beta2", "", power, "Table 1"}, s.beta2);
    v.field({"beta3", "", power, "surface power beta4/beta3"}, s.beta3);
    v.field({"beta4", "", power, "Table 1"}, s.beta4);
    v.field({"b1", "", gain, "surface gain"}, s.b1);
    v.field({"b2", "", gain, "surface gain"}, s.b2);
    v.field({"b3", "", gain, "surface gain"}, s.b3);
    v.field({"b4", "", gain, "surface gain"}, s.b4);
    v.field({"kappa1", "", gain, "reaching gain, power alpha"}, s.kappa1);
    v.field({"kappa2", "", gain, "reaching gain, power beta"}, s.kappa2);
    v.field({"kappa3", "", gain, "robust gain (tanh)"}, s.kappa3);
    v.field({"chi", "", gain, "tanh width"}, s.chi);
    v.choice({"law", "", {}, "the article's controller or a baseline"}, s.law, kControlLaws);
    v.choice({"coupling", "", {}, "paper: (L+R)^-1 g; local: g_i / (c_i + a_i0)"}, s.coupling,
             kCouplings);
    v.field({"power_cap", "", positive_up_to(1e6), "X: powers > 1 linear beyond it; null: none"},
            s.power_cap);
    v.field({"linear_zone", "", non_negative_up_to(1e6), "eps: powers < 1 linear inside it"},
            s.linear_zone);
    v.field({"accel_limit", "m/s^2", positive_up_to(1e8), "U_max per component; null: none"},
            s.accel_limit);
}

template <class S, class V>
requires Same<S, ConsensusSpec>::value void visit_fields(S& s, V& v) {
    v.field({"neighbour_weight", "", Range{0.0, 1.0, true, false},
             "gamma: weight of the neighbours' received values (section 9)"},
            s.neighbour_weight);
}

template <class S, class V>
requires Same<S, TriggerSpec>::value void visit_fields(S& s, V& v) {
    v.choice({"mode", "", {}, "event, or time (every sample an event)"}, s.mode, kTriggerModes);
    v.field({"static_threshold", "m/s^2", non_negative_up_to(1e6), "fxetc: W = |U_c - U_h| - c"},
            s.static_threshold);
    v.choice({"holds", "", {}, "what is held between events (section 9)"}, s.holds, kHolds);
    v.field({"kappa4", "", non_negative_up_to(1e6), "relative threshold (eq. 31)"}, s.kappa4);
    v.field({"kappa5", "m/s^2", non_negative_up_to(1e6), "absolute threshold"}, s.kappa5);
}

template <class S, class V>
requires Same<S, BoundsSpec>::value void visit_fields(S& s, V& v) {
    v.field({"omega", "", positive_up_to(1e3), "Omega of Theorem 3"}, s.omega);
}

template <class S, class V>
requires Same<S, MetricsSpec>::value void visit_fields(S& s, V& v) {
    const Range time = positive_up_to(kMaxRunSeconds);
    v.field({"window_end", "s", time, "settling window [0, window_end)"}, s.window_end);
    v.field({"steady_window", "s", time, "steady state: mean over the last this many s"},
            s.steady_window);
    v.field({"disturbance_tolerance", "m/s^2", positive_up_to(1e6), "FxTDO settled"},
            s.disturbance_tolerance);
    v.field({"leader_position_tolerance", "m", positive_up_to(1e6), "FxTSO position settled"},
            s.leader_position_tolerance);
    v.field({"leader_velocity_tolerance", "m/s", positive_up_to(1e6), "FxTSO velocity settled"},
            s.leader_velocity_tolerance);
    v.field({"formation_position_tolerance", "m", positive_up_to(1e6), "formation settled (xyz)"},
            s.formation_position_tolerance);
    v.field({"formation_angle_tolerance", "rad", positive_up_to(1e6), "formation settled (angles)"},
            s.formation_angle_tolerance);
}

// The sections made of plain fields only, with their JSON keys, in the file's order. (vehicles,
// topology, channel and disturbance add lists and recipes to their plain fields.)
template <class M, class V>
requires Same<M, Mission>::value void visit_plain_sections(M& m, V&& visit) {
    visit("time", m.time);
    visit("sampling", m.sampling);
    visit("leader", m.leader);
    visit("fxtdo", m.fxtdo);
    visit("fxtso", m.fxtso);
    visit("observers", m.observers);
    visit("do", m.linear_do);
    visit("eso", m.eso);
    visit("controller", m.controller);
    visit("consensus", m.consensus);
    visit("trigger", m.trigger);
    visit("bounds", m.bounds);
    visit("metrics", m.metrics);
}

// The sections an operator tunes as gains, live (PATCH /api/v1/gains), in declaration order.
template <class M, class V>
requires Same<M, Mission>::value void visit_gain_sections(M& m, V&& visit) {
    visit("fxtdo", m.fxtdo);
    visit("fxtso", m.fxtso);
    visit("observers", m.observers);
    visit("controller", m.controller);
    visit("consensus", m.consensus);
    visit("trigger", m.trigger);
}

}  // namespace shoal
