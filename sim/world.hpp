// The world: a Model (the compiled mission; const while stepping, like MuJoCo's mjModel) and a
// WorldState (everything that changes; copying it is a checkpoint, hashing it a determinism
// test), advanced by `step`. Order within one step and the message fine print follow
// SCENARIO.md sections 2, 5, 6 and 9.
#pragma once

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "control/consensus_controller.hpp"
#include "control/event_trigger.hpp"
#include "control/fxtdo.hpp"
#include "control/linear_observers.hpp"
#include "control/graph.hpp"
#include "control/leader_observer.hpp"
#include "sim/channel.hpp"
#include "sim/disturbance.hpp"
#include "sim/leader.hpp"
#include "sim/mission.hpp"
#include "sim/vehicle.hpp"

namespace shoal {

// One directed channel: follower `to` hears `from` (-1: the leader) over `delay`.
struct LinkModel {
    int from = -1, to = 0;
    int delay = 0;   // index into Model::delays
    double loss = 0;
};

struct Model {
    Mission mission;
    int n = 0;
    double h = 0, T = 0;
    long steps_per_sample = 0, total_steps = 0;

    Graph graph;
    Eigen::VectorXd self_weight;       // c_i + a_i0
    Eigen::MatrixXd LR_inverse;        // (L + R)^-1, paper coupling only

    Mat5X offsets;                     // o_i, one column per follower
    PlantParameters nominal;
    std::vector<PlantParameters> truth;   // per follower, nominal x (1 + delta)
    std::optional<Vec5> thrust_limit;
    DisturbanceProfile disturbance;

    std::vector<DelayModel> delays;
    std::vector<LinkModel> leader_links;   // message 1: leader -> i where a_i0 > 0
    std::vector<LinkModel> state_links;    // message 2: j -> i where a_ij > 0
    std::vector<LinkModel> event_links;    // message 3: neighbours, or every pair under paper
    std::vector<int> neighbour_event_link; // state_links[l]'s pair as an event_links index

    ObserverLinks observer_links;          // state_links then leader_links
    NeighbourLinks neighbour_links;        // state_links with weights a_ij
    FxtdoGains fxtdo;
    LeaderObserverGains fxtso;
    ControllerGains controller;
    TriggerGains trigger;
    double noise_std = 0;                  // measurement noise, sqrt(variance)
};

// Builds the model; the mission must already be valid (validate_mission). Throws
// std::invalid_argument for expressions that do not compile.
std::unique_ptr<Model> make_model(const Mission& mission);

enum class RunStatus { running, finished, diverged };

struct Divergence {
    double time = 0;
    int vehicle = -1;        // 0-based follower
    std::string quantity;    // e.g. "theta", "U", "p_hat"
    double value = 0;
    std::string describe(const Model& m) const;
};

// What a sample logs, before that sample's control update (SCENARIO.md section 6).
struct SampleRecord {
    double t = 0;
    LeaderState leader;
    Mat5X eta, v, p_hat, v_hat, d_true, d_hat, U_held, U_event, e1, e2, s;   // U_event: at the last event
    std::vector<char> event;
};

struct WorldState {
    long step = 0;
    double t = 0;
    RunStatus status = RunStatus::running;
    Divergence divergence;

    Mat5X eta, nu;                 // true plant
    Mat5X E;                       // E' = U (eq. 15)
    Eigen::ArrayXd f_filtered;     // FxTDO input low-pass state (section 9)
    FxtdoState fxtdo;
    LinearDoState linear_do;       // observers.disturbance = do
    EsoState eso;                  // observers.disturbance = eso
    Eigen::ArrayXd d_hat;          // the active disturbance observer's estimate (5 n)
    Mat5X p_hat, v_hat;            // FxTSO
    Mat5X F;                       // sliding-surface integrator (eq. 28)
    Mat5X U_applied;               // acceleration command used over the current step
    Mat5X U_held;                  // zero-order hold under trigger.holds = control
    Mat5X U_event;                 // the (sampled) command at each follower's last event
    Mat5X v_prev, U_prev;          // for d = p'' - U over the previous step
    Mat5X d_true;

    // integrate-and-dump sums over (t_m - T, t_m] (sampling.average)
    Mat5X sum_U, sum_delta, sum_eps, sum_g;
    Vec5 sum_p0, sum_v0;
    int sum_count = 0;

    std::vector<LinkState<10>> leader_links, state_links;   // (p, v)
    std::vector<LinkState<15>> event_links;                 // (delta, eps, g)

    std::vector<long> events;
    std::vector<double> last_event_time, min_interval, sum_interval;
    long samples = 0;

    // Disturbance expressions at the start of the current step (a memo: a pure function of t).
    double disturbance_at = -1.0;
    Vec5 disturbance_start = Vec5::Zero();

    std::mt19937_64 rng;
    SampleRecord sample;           // valid when the last step was a sample
    bool sampled = false;
};

WorldState make_world(const Model& m);

// Advances one integration step h. Leaves status diverged (with its reason) instead of
// producing non-finite state; finished once t reaches the mission's end.
void step(const Model& m, WorldState& s);

// FNV-1a over every number of the state (and the RNG): same mission + seed -> same hash.
std::uint64_t state_hash(const WorldState& s);

}  // namespace shoal
