// The Model: a mission compiled once for stepping (MuJoCo's mjModel). Every switch and gain the
// step reads is a field here, already in the form the step uses (a filter's 1 - exp(-h/tau), an
// enum instead of a string, a sparse graph in CSR form), so that `step` never reads the Mission.
// The Mission is kept beside it for the readers that report it (metrics, runner, time series).
#pragma once

#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "control/consensus_controller.hpp"
#include "control/event_trigger.hpp"
#include "control/fxtdo.hpp"
#include "control/graph.hpp"
#include "control/leader_observer.hpp"
#include "control/sparse_coupling.hpp"
#include "sim/engine/acoustic.hpp"
#include "sim/engine/channel.hpp"
#include "sim/engine/current.hpp"
#include "sim/engine/disturbance.hpp"
#include "sim/engine/leader.hpp"
#include "sim/engine/vehicle.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

// Under paper coupling message 3 goes over every ordered pair of followers, sorted by (to, from):
// the index of the pair's event link.
inline int paper_event_link(int n, int to, int from) {
    return to * (n - 1) + (from < to ? from : from - 1);
}

// A mission's five numbers (plain data) as the engine's vector.
inline Vec5 to_vec5(const Vec5Array& a) {
    return Eigen::Map<const Vec5>(a.data());
}

// The directed links of one message kind, sorted by (to, from); `from == -1` is the leader.
// CSR both ways: links [first[i], first[i + 1]) feed follower i, and out_links[out_first[s] ..
// out_first[s + 1]) are the links sender s of this kind's outbox talks on.
struct LinkSet {
    std::vector<int> from, to;
    std::vector<int> sender;     // index in the kind's outbox: 0 for the leader, else `from`
    std::vector<int> delay;      // index into Model::delays
    std::vector<double> loss;    // probability a message is lost on this link
    std::vector<int> first;      // n + 1
    std::vector<int> out_first;  // senders + 1
    std::vector<int> out_links;
    int senders = 0;
    std::size_t size() const { return from.size(); }
};

// The compiled switches of docs/scenario.md sections 2, 5 and 9 (one field per mission switch).
struct StepSwitches {
    // p_0(t) and its derivatives. Shared, and never changed once built: the models that follow
    // one another in a run share it while the leader is the same (remake_model).
    std::shared_ptr<const LeaderPath> leader = std::make_shared<const LeaderPath>();
    bool predict = false;         // channel.compensation = predict (messages 1, 2)
    bool predict_events = false;  // ... and message 3 (channel.compensate_event_messages)
    double max_age = std::numeric_limits<double>::infinity();  // channel.max_age
    bool average = false;  // sampling.average (integrate-and-dump)
    DisturbanceObserver observer = DisturbanceObserver::fxtdo;
    double input_filter_gain = 0.0;  // 1 - exp(-h / fxtdo.input_filter_tau); 0: no filter
    double linear_do_bandwidth = 0.0;
    double eso_bandwidth = 0.0;
    double gamma = 1.0;                  // consensus.neighbour_weight
    bool fxetc = false;                  // controller.law = fxetc (g = F', static trigger)
    bool paper_coupling = false;         // controller.coupling = paper ((L+R)^-1 mixing)
    std::optional<double> accel_limit;   // controller.accel_limit
    bool time_triggered = false;         // trigger.mode = time
    bool hold_control = false;           // trigger.holds = control (else broadcast)
    double static_threshold = 0.0;       // trigger.static_threshold (fxetc)
    double disturbance_noise_std = 0.0;  // disturbance.noise_std
    DisturbanceFrame disturbance_frame = DisturbanceFrame::body_acceleration;
    double measurement_noise_std = 0.0;  // sqrt(channel.measurement_noise_variance)
    unsigned long long loss_seed = 0;    // seeds the per-link loss draws
};

struct Model {
    Mission mission;  // as given; read by reporters, never by `step`
    int n = 0;
    double h = 0, T = 0;
    long steps_per_sample = 0, total_steps = 0;
    int threads = 1;  // worker threads for the parallel stages (results do not depend on it)

    SparseGraph graph;
    Eigen::VectorXd self_weight;  // c_i + a_i0
    Eigen::MatrixXd LR_inverse;   // (L + R)^-1, paper coupling up to the dense limit
    // Paper coupling beyond the dense limit: L + R factored, and message 3 broadcast (one event
    // link per sender, from j to j, heard by every follower at once; docs/modelling.md).
    std::optional<SparseCoupling> LR_sparse;

    Mat5X offsets;  // o_i, one column per follower
    // Followers a timeline lost (mission.effects): thrusters off, so their plants drift.
    std::vector<unsigned char> lost;
    bool any_lost = false;
    PlantParameters nominal;
    std::vector<PlantParameters> truth;  // per follower, nominal x (1 + delta)
    std::optional<Vec5> thrust_limit;
    // Shared and never changed, as the leader's path is (remake_model).
    std::shared_ptr<const DisturbanceProfile> disturbance =
        std::make_shared<const DisturbanceProfile>();
    CurrentField current;  // environment.current; inactive: still water

    std::vector<DelayModel> delays;         // 0: the channel's; then per-link overrides
    std::vector<char> delay_uses_range;     // acoustic: depends on the range, not only on t_send
    LinkSet leader_links;                   // message 1: leader -> i where a_i0 > 0
    LinkSet state_links;                    // message 2: j -> i where a_ij > 0
    LinkSet event_links;                    // message 3: neighbours, all pairs, or broadcasts
    std::vector<int> neighbour_event_link;  // state_links[l]'s pair as an event_links index
    AcousticModel acoustic;                 // channel.acoustic: the modem over these links

    ObserverLinks observer_links;    // state_links then leader_links, with CSR rows
    NeighbourLinks neighbour_links;  // state_links with weights a_ij
    FxtdoGains fxtdo;
    LeaderObserverGains fxtso;
    ControllerGains controller;
    TriggerGains trigger;
    StepSwitches sw;
};

// The graph a mission's topology describes, in CSR form: the one place that reads
// `mission.topology`.
SparseGraph make_graph(const Mission& mission);

// Worker threads a model may use: 1 .. kMaxThreads (results are the same for every count).
inline constexpr int kMaxThreads = 256;

// Builds the model; the mission must already be valid (validate_mission). Throws
// std::invalid_argument for expressions that do not compile. `threads` >= 1. Paper coupling
// with more than `dense_coupling_limit` followers takes the sparse, broadcast form (its
// mission must meet validate_mission's conditions for it; tests lower the limit to compare the
// two forms on one mission).
std::unique_ptr<Model> make_model(const Mission& mission, int threads = 1,
                                  int dense_coupling_limit = kMaxDenseFollowers);
// make_model for a mission that takes over from `previous`'s in the same run (a live edit, a
// timeline action, each step of a formation blend). The leader's path is `previous`'s own when
// the leader and the run's length are unchanged, and so is the disturbance when it is: sampling
// a route into its spline and compiling the disturbance's expressions are most of a model's
// build, and a blend builds a model every step.
std::unique_ptr<Model> remake_model(const Model& previous, const Mission& mission, int threads);

}  // namespace shoal
