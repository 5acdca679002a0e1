#include "sim/engine/model.hpp"

#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>

namespace shoal {

namespace {

int find_override(const ChannelSpec& c, int to, int from) {
    for (std::size_t k = 0; k < c.links.size(); ++k) {
        if (c.links[k].to == to && c.links[k].from == from) return static_cast<int>(k);
    }
    return -1;
}

// Links given as (from, to) pairs in (to, from) order; fills the delay class and loss of each
// from the channel (class 0 is the channel's delay; each override with a delay adds one).
struct LinkBuilder {
    const ChannelSpec& channel;
    std::vector<DelayModel>& delays;
    std::vector<char>& uses_range;
    std::map<int, int> override_class;  // channel.links index -> delay class

    void add(LinkSet& set, int from, int to) {
        int delay = 0;
        double loss = channel.loss;
        const int k = find_override(channel, to + 1, from + 1);
        if (k >= 0) {
            if (channel.links[k].delay) {
                auto it = override_class.find(k);
                if (it == override_class.end()) {
                    delays.emplace_back(*channel.links[k].delay);
                    uses_range.push_back(channel.links[k].delay->model ==
                                         DelaySpec::Model::acoustic);
                    it = override_class.emplace(k, static_cast<int>(delays.size()) - 1).first;
                }
                delay = it->second;
            }
            if (channel.links[k].loss) loss = *channel.links[k].loss;
        }
        set.from.push_back(from);
        set.to.push_back(to);
        set.sender.push_back(from < 0 ? 0 : from);
        set.delay.push_back(delay);
        set.loss.push_back(loss);
    }
};

// CSR rows both ways for links already sorted by (to, from).
void index_links(LinkSet& set, int n, int senders) {
    set.senders = senders;
    set.first.assign(std::size_t(n) + 1, 0);
    for (int to : set.to) ++set.first[std::size_t(to) + 1];
    for (int i = 0; i < n; ++i) set.first[i + 1] += set.first[i];
    set.out_first.assign(std::size_t(senders) + 1, 0);
    for (int s : set.sender) ++set.out_first[std::size_t(s) + 1];
    for (int s = 0; s < senders; ++s) set.out_first[s + 1] += set.out_first[s];
    set.out_links.assign(set.size(), 0);
    std::vector<int> at(set.out_first.begin(), set.out_first.end() - 1);
    for (std::size_t l = 0; l < set.size(); ++l)
        set.out_links[at[set.sender[l]]++] = static_cast<int>(l);
}

StepSwitches compile_switches(const Mission& mi, std::shared_ptr<const LeaderPath> leader) {
    StepSwitches sw;
    sw.leader =
        leader ? std::move(leader) : std::make_shared<const LeaderPath>(mi.leader, mi.time.end);
    sw.predict = mi.channel.compensation == Compensation::predict;
    sw.predict_events = sw.predict && mi.channel.compensate_event_messages;
    if (mi.channel.max_age) sw.max_age = *mi.channel.max_age;
    sw.average = mi.sampling.average;
    sw.observer = mi.observers.disturbance;
    const double tau = mi.fxtdo.input_filter_tau;
    sw.input_filter_gain = tau > 0.0 ? 1.0 - std::exp(-mi.time.step / tau) : 0.0;
    sw.linear_do_bandwidth = mi.linear_do.bandwidth;
    sw.eso_bandwidth = mi.eso.bandwidth;
    sw.gamma = mi.consensus.neighbour_weight;
    sw.fxetc = mi.controller.law == ControlLaw::fxetc;
    sw.paper_coupling = mi.controller.coupling == Coupling::paper;
    sw.accel_limit = mi.controller.accel_limit;
    sw.time_triggered = mi.trigger.mode == TriggerMode::time;
    sw.hold_control = mi.trigger.holds == Holds::control;
    sw.static_threshold = mi.trigger.static_threshold;
    sw.disturbance_noise_std = mi.disturbance.noise_std;
    sw.disturbance_frame = mi.disturbance.frame;
    sw.measurement_noise_std = std::sqrt(mi.channel.measurement_noise_variance);
    sw.loss_seed = mi.seed ^ 0xD1B54A32D192ED03ull;
    return sw;
}

}  // namespace

SparseGraph make_graph(const Mission& mi) {
    const int n = static_cast<int>(mi.vehicles.followers.size());
    std::vector<GraphEdge> edges;
    edges.reserve(mi.topology.edges.size());
    // The leader's edge (from = -1) sorts first in each row; make_sparse_graph keeps it apart.
    // Less what a running timeline took down: its links, and every link of a lost follower.
    for (const TopologyEdge& e : mi.topology.edges) {
        if (!mi.effects.removes(e)) edges.push_back({e.to, e.from, e.weight});
    }
    return make_sparse_graph(n, edges);
}

namespace {

// The coupling of the paper's law, (L+R)^-1: factored sparse for the broadcast form, else dense.
void compile_coupling(Model& m, bool broadcast) {
    if (broadcast) {
        std::string why;
        m.LR_sparse = SparseCoupling::factor(leader_laplacian(m.graph), why);
        if (!m.LR_sparse) throw std::invalid_argument("topology: " + why);
    } else if (m.sw.paper_coupling) {
        m.LR_inverse = leader_laplacian(to_dense(m.graph)).inverse();
    }
}

// The followers: lost ones, formation offsets, each vehicle's true parameters (drawn from the
// seed, in follower order) and the thrust limit.
void compile_vehicles(Model& m, const Mission& mi) {
    const int n = m.n;
    m.lost.assign(std::size_t(n), 0);
    for (const int i : mi.effects.lost) m.lost[std::size_t(i)] = 1;
    m.any_lost = !mi.effects.lost.empty();
    m.offsets.resize(5, n);
    for (int i = 0; i < n; ++i) m.offsets.col(i) = to_vec5(mi.vehicles.followers[i].offset);
    m.nominal = nominal_parameters(mi.vehicles);
    std::mt19937_64 parameter_rng(mi.seed);
    for (int i = 0; i < n; ++i)
        m.truth.push_back(vary_parameters(m.nominal, mi.vehicles.variation, parameter_rng));
    if (mi.vehicles.thrust_limit) m.thrust_limit = to_vec5(*mi.vehicles.thrust_limit);
}

// The links of messages 1, 2 and 3 (docs/scenario.md section 2) with their delay classes and
// losses, indexed both ways; message 3's set follows the coupling.
void compile_links(Model& m, const Mission& mi, bool broadcast) {
    const int n = m.n;
    const SparseGraph& g = m.graph;
    m.delays.emplace_back(mi.channel.delay);
    m.delay_uses_range.push_back(mi.channel.delay.model == DelaySpec::Model::acoustic);
    LinkBuilder links{mi.channel, m.delays, m.delay_uses_range, {}};
    for (int i = 0; i < n; ++i) {
        if (g.leader(i) > 0) links.add(m.leader_links, -1, i);
    }
    for (int i = 0; i < n; ++i) {
        for (int k = g.first[i]; k < g.first[i + 1]; ++k) links.add(m.state_links, g.from[k], i);
    }
    if (broadcast) {
        // One broadcast per sender: validate_mission made the channel's delay the same on every
        // link and lossless, so every follower hears it at the step the pairs would have.
        for (int j = 0; j < n; ++j) links.add(m.event_links, j, j);
        for (std::size_t l = 0; l < m.state_links.size(); ++l)
            m.neighbour_event_link.push_back(m.state_links.from[l]);
    } else if (m.sw.paper_coupling) {
        // Every follower needs every g_j (the inverse is dense): message 3 reaches all
        // (kMaxDenseFollowers bounds this all-to-all set; docs/modelling.md).
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                if (i != j) links.add(m.event_links, j, i);
            }
        }
        for (std::size_t l = 0; l < m.state_links.size(); ++l) {
            const int to = m.state_links.to[l], from = m.state_links.from[l];
            m.neighbour_event_link.push_back(paper_event_link(n, to, from));
        }
    } else {
        m.event_links = m.state_links;
        for (std::size_t l = 0; l < m.state_links.size(); ++l)
            m.neighbour_event_link.push_back(static_cast<int>(l));
    }
    index_links(m.leader_links, n, 1);
    index_links(m.state_links, n, n);
    index_links(m.event_links, n, n);
    m.acoustic = make_acoustic(mi, n, m.T, m.leader_links, m.state_links, m.event_links);
}

// The FxTSO's links (eqs. 19-20) with their gains: the state links, then the leader links (this
// order fixes the bits), in CSR rows per follower; and the consensus's neighbour links.
void compile_observer_links(Model& m, const Mission& mi) {
    const int n = m.n;
    const SparseGraph& g = m.graph;
    const std::size_t ns = m.state_links.size(), nl = m.leader_links.size();
    ObserverLinks& ol = m.observer_links;
    ol.receiver.resize(ns + nl);
    ol.gain_p.resize(Eigen::Index(ns + nl));
    ol.gain_v.resize(Eigen::Index(ns + nl));
    for (std::size_t l = 0; l < ns; ++l) {
        const double a = g.weight[l];  // state links are the graph's links, in its order
        ol.receiver[l] = m.state_links.to[l];
        ol.gain_p(Eigen::Index(l)) = mi.fxtso.k4 * a;
        ol.gain_v(Eigen::Index(l)) = mi.fxtso.k6 * a;
    }
    for (std::size_t l = 0; l < nl; ++l) {
        const int i = m.leader_links.to[l];
        ol.receiver[ns + l] = i;
        ol.gain_p(Eigen::Index(ns + l)) = mi.fxtso.k5 * g.leader(i);
        ol.gain_v(Eigen::Index(ns + l)) = mi.fxtso.k7 * g.leader(i);
    }
    // Rows: follower i's state links in order, then its leader link.
    ol.first.assign(std::size_t(n) + 1, 0);
    ol.order.clear();
    ol.order.reserve(ns + nl);
    for (int i = 0; i < n; ++i) {
        for (int l = m.state_links.first[i]; l < m.state_links.first[i + 1]; ++l)
            ol.order.push_back(l);
        for (int l = m.leader_links.first[i]; l < m.leader_links.first[i + 1]; ++l) {
            ol.order.push_back(static_cast<int>(ns) + l);
        }
        ol.first[i + 1] = static_cast<int>(ol.order.size());
    }
    NeighbourLinks& nb = m.neighbour_links;
    nb.receiver = m.state_links.to;
    nb.weight = Eigen::Map<const Eigen::ArrayXd>(g.weight.data(), Eigen::Index(ns));
    nb.first = m.state_links.first;
}

// The gains of the observers (eq. 16, eqs. 19-20), the controller (eq. 30) and the trigger
// (eqs. 31-34).
void compile_gains(Model& m, const Mission& mi) {
    const auto& ob = mi.observers;
    m.fxtdo = {mi.fxtdo.k1, mi.fxtdo.k2, mi.fxtdo.k3, ob.alpha, ob.beta};
    m.fxtso = {mi.fxtso.k4, mi.fxtso.k5, mi.fxtso.k6, mi.fxtso.k7, ob.alpha, ob.beta};
    const auto& c = mi.controller;
    m.controller = {
        c.rho1,
        c.rho2,
        c.rho3,
        c.rho4,
        c.beta1,
        c.beta2,
        c.beta3,
        c.beta4,
        c.b1,
        c.b2,
        c.b3,
        c.b4,
        c.kappa1,
        c.kappa2,
        c.kappa3,
        c.chi,
        ob.alpha,
        ob.beta,
        PowerShape{c.power_cap.value_or(std::numeric_limits<double>::infinity()), c.linear_zone}};
    if (c.law == ControlLaw::fsmc) {
        // The finite-time counterpart: the same surface and reaching law without the
        // super-linear (fixed-time) terms (docs/baselines.md).
        m.controller.b2 = m.controller.b4 = m.controller.kappa2 = 0.0;
    }
    m.trigger = {mi.trigger.kappa4, mi.trigger.kappa5};
}

// `previous`: the model this one takes over from in a run (remake_model), or null.
std::unique_ptr<Model> build_model(const Mission& mi, int threads, int dense_coupling_limit,
                                   const Model* previous) {
    auto m = std::make_unique<Model>();
    m->mission = mi;
    m->threads = std::max(1, threads);
    m->disturbance = previous && previous->mission.disturbance == mi.disturbance
                         ? previous->disturbance
                         : std::make_shared<const DisturbanceProfile>(mi.disturbance);
    m->current = CurrentField(mi.environment.current);
    const int n = static_cast<int>(mi.vehicles.followers.size());
    m->n = n;
    m->h = mi.time.step;
    m->T = mi.sampling.period;
    m->steps_per_sample = std::lround(mi.sampling.period / mi.time.step);
    m->total_steps = std::lround(mi.time.end / mi.time.step);
    const bool same_leader = previous && previous->mission.leader == mi.leader &&
                             previous->mission.time.end == mi.time.end;
    m->sw = compile_switches(mi, same_leader ? previous->sw.leader : nullptr);

    m->graph = make_graph(mi);
    m->self_weight = in_degree(m->graph) + m->graph.leader;
    const bool broadcast = m->sw.paper_coupling && n > dense_coupling_limit;
    compile_coupling(*m, broadcast);
    compile_vehicles(*m, mi);
    compile_links(*m, mi, broadcast);
    compile_observer_links(*m, mi);
    compile_gains(*m, mi);
    return m;
}

}  // namespace

std::unique_ptr<Model> make_model(const Mission& mi, int threads, int dense_coupling_limit) {
    return build_model(mi, threads, dense_coupling_limit, nullptr);
}

std::unique_ptr<Model> remake_model(const Model& previous, const Mission& mi, int threads) {
    return build_model(mi, threads, kMaxDenseFollowers, &previous);
}

}  // namespace shoal
