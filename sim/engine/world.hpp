// The world: a Model (sim/engine/model.hpp, the compiled mission; const while stepping, like
// MuJoCo's mjModel) and a WorldState (everything that changes; copying it is a checkpoint, hashing
// it a determinism test), advanced by `step`, a sequence of named stages over all followers
// (sim/engine/stages.hpp). Order within one step and the message fine print follow docs/scenario.md
// sections 2, 5, 6 and 9.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "control/linear_observers.hpp"
#include "sim/engine/leader.hpp"
#include "sim/engine/messages.hpp"
#include "sim/engine/model.hpp"

namespace shoal {

enum class RunStatus { running, finished, diverged };

struct Divergence {
    double time = 0;
    int vehicle = -1;      // 0-based follower
    std::string quantity;  // e.g. "theta", "U", "p_hat"
    double value = 0;
    std::string describe(const Model& m) const;
};

// What a sample logs, before that sample's control update (docs/scenario.md section 6).
struct SampleRecord {
    double t = 0;
    LeaderState leader;
    // U_applied: the command applied over the last step, the U of d = p'' - U (which is not
    // WorldState::U_held, the zero-order hold); U_event: at the last event.
    Mat5X eta, v, p_hat, v_hat, d_true, d_hat, U_applied, U_event, e1, e2, s;
    // The water's velocity at each follower, as a rate of eta (north, east, down, 0, 0).
    Mat5X current;
    std::vector<char> event;
};

// Values a step computes and uses within itself (not state: each is written before it is read
// in every step); held here so that the stages' threads share them and a step allocates nothing.
struct StepWork {
    std::vector<Attitude> attitude;
    Mat5X v_true, p_meas, v_meas, f;
    Vec5 p0_meas, v0_meas;
    Mat5X recv_p, recv_v, delta, eps, recv_delta, recv_eps, e1, e2, U_candidate;
    SurfaceTerms terms;
    Mat5X powers_p, powers_v;        // FxTSO link terms
    Mat5X U_s, delta_s, eps_s, g_s;  // what a sample sends and triggers on
    Mat5X tau, noise;                // thrust from the feedback linearisation; plant noise
    // Per follower block (sim/engine/parallel.hpp): the plant's pass found a follower of the block
    // past a divergence bound, checked where the block's values are still in its thread's cache;
    // stage_check_divergence then names the first one.
    std::vector<char> out_of_bounds;
    // Per follower block: the plant sampled a current past kMaxCurrentSpeed (and its value).
    std::vector<char> current_fault;
    std::vector<double> current_fault_value;
    // Broadcast paper coupling (Model::LR_sparse): g as every follower sees it, its mix through
    // (L+R)^-1, the g_seen that mix was made from (NaN at first: mix again only when it
    // changes, at an arrival), and the solve's scratch. Empty otherwise.
    Mat5X g_seen, g_mixed, g_mixed_from, mix_work;
    // An input that left its declared range while running (a delay or disturbance expression
    // at a time validation did not check, sim/mission/limits.hpp): the quantity, or null.
    // stage_check_divergence ends the run on it, reported as a divergence.
    const char* input_fault = nullptr;
    double input_fault_value = 0, input_fault_time = 0;
};

struct WorldState {
    long step = 0;
    double t = 0;
    RunStatus status = RunStatus::running;
    Divergence divergence;

    Mat5X eta, nu;              // true plant
    Mat5X E;                    // E' = U (eq. 15)
    Eigen::ArrayXd f_filtered;  // FxTDO input low-pass state (section 9)
    FxtdoState fxtdo;
    LinearDoState linear_do;  // observers.disturbance = do
    EsoState eso;             // observers.disturbance = eso
    Eigen::ArrayXd d_hat;     // the active disturbance observer's estimate (5 n)
    Mat5X p_hat, v_hat;       // FxTSO
    Mat5X F;                  // sliding-surface integrator (eq. 28)
    Mat5X U_applied;          // acceleration command used over the current step
    Mat5X U_held;             // zero-order hold under trigger.holds = control
    Mat5X U_event;            // the (sampled) command at each follower's last event
    Mat5X v_prev, U_prev;     // for d = p'' - U over the previous step
    Mat5X d_true;

    // integrate-and-dump sums over (t_m - T, t_m] (sampling.average)
    Mat5X sum_U, sum_delta, sum_eps, sum_g;
    Vec5 sum_p0, sum_v0;
    int sum_count = 0;

    Messages messages;  // messages 1-3, held once per sender

    std::vector<long> events;
    std::vector<double> last_event_time, min_interval, sum_interval;
    long samples = 0;

    // Disturbance expressions at the start of the current step (a memo: a pure function of t).
    double disturbance_at = -1.0;
    Vec5 disturbance_start = Vec5::Zero();

    std::mt19937_64 rng;
    SampleRecord sample;  // valid when the last step was a sample
    bool sampled = false;

    StepWork work;  // not state: excluded from the hash
};

// Every member of the world that is state, declared once, in the order state_hash reads them
// (the pinned hashes were made in this order): `v.field(name, member)` for each. A member
// declared here is hashed, and starts at its shape's zero (5 x n, n, 5 n) unless make_world
// gives it more. Not declared, because they are not state: t (step times h), the divergence's
// report, the disturbance memo, the sample record (what the last sample logged), d_true (made
// afresh every step) and the step's work buffers.
template <class S, class V>
requires std::is_same_v<std::remove_const_t<S>, WorldState>
void visit_state(S& s, V& v) {
    v.field("step", s.step);
    v.field("status", s.status);
    v.field("eta", s.eta);
    v.field("nu", s.nu);
    v.field("E", s.E);
    v.field("p_hat", s.p_hat);
    v.field("v_hat", s.v_hat);
    v.field("F", s.F);
    v.field("U_applied", s.U_applied);
    v.field("U_held", s.U_held);
    v.field("U_event", s.U_event);
    v.field("v_prev", s.v_prev);
    v.field("U_prev", s.U_prev);
    v.field("sum_U", s.sum_U);
    v.field("sum_delta", s.sum_delta);
    v.field("sum_eps", s.sum_eps);
    v.field("sum_g", s.sum_g);
    v.field("sum_p0", s.sum_p0);
    v.field("sum_v0", s.sum_v0);
    v.field("sum_count", s.sum_count);
    v.field("samples", s.samples);
    v.field("last_event_time", s.last_event_time);
    v.field("min_interval", s.min_interval);
    v.field("sum_interval", s.sum_interval);
    v.field("f_filtered", s.f_filtered);
    v.field("fxtdo.f_hat", s.fxtdo.f_hat);
    v.field("fxtdo.d_hat", s.fxtdo.d_hat);
    v.field("fxtdo.f_prev", s.fxtdo.f_prev);
    v.field("do.z", s.linear_do.z);
    v.field("eso.z1", s.eso.z1);
    v.field("eso.z2", s.eso.z2);
    v.field("d_hat", s.d_hat);
    v.field("messages", s.messages);
    v.field("events", s.events);
    v.field("rng", s.rng);
}

WorldState make_world(const Model& m);

// Advances one integration step h. Leaves status diverged (with its reason) instead of
// producing non-finite state; finished once t reaches the mission's end.
void step(const Model& m, WorldState& s);

// FNV-1a over every number of the state (and the RNG): same mission + seed -> same hash.
std::uint64_t state_hash(const WorldState& s);

// After a live edit replaced the model (same followers): the messages follow the new links.
void rebind_world(const Model& old_model, const Model& new_model, WorldState& s);

// The true formation error p_i - p_0 - o_i (docs/scenario.md section 7): the one definition.
inline Vec5 formation_error(const Model& m, const Mat5X& eta, Eigen::Index i, const Vec5& p0) {
    return eta.col(i) - m.offsets.col(i) - p0;
}

}  // namespace shoal
