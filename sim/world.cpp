#include "sim/world.hpp"

#include "control/scratch.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace shoal {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Sane bounds past which a run is declared diverged rather than left to overflow.
constexpr double kMaxPitch = 85.0 * M_PI / 180.0;   // J(eta) is singular at +-90 degrees
constexpr double kMaxPosition = 1e6;                // m
constexpr double kMaxBodyRate = 1e4;                // m/s, rad/s
constexpr double kMaxCommand = 1e8;                 // m/s^2

Vec5 to_vec5(const Vec5Array& a) { return Eigen::Map<const Vec5>(a.data()); }

int find_override(const ChannelSpec& c, int to, int from) {
    for (std::size_t k = 0; k < c.links.size(); ++k) {
        if (c.links[k].to == to && c.links[k].from == from) return static_cast<int>(k);
    }
    return -1;
}

// Message payload helpers: [0,5) first vector, [5,10) second, [10,15) third.
template <int N>
Vec5 part(const Message<N>& msg, int k) {
    return Eigen::Map<const Vec5>(msg.payload.data() + 5 * k);
}
template <int N>
void set_part(Message<N>& msg, int k, const Vec5& v) {
    Eigen::Map<Vec5>(msg.payload.data() + 5 * k) = v;
}

}  // namespace

std::unique_ptr<Model> make_model(const Mission& mi) {
    auto m = std::make_unique<Model>();
    m->mission = mi;
    m->disturbance = DisturbanceProfile(mi.disturbance);
    const int n = static_cast<int>(mi.vehicles.followers.size());
    m->n = n;
    m->h = mi.time.step;
    m->T = mi.sampling.period;
    m->steps_per_sample = std::lround(mi.sampling.period / mi.time.step);
    m->total_steps = std::lround(mi.time.end / mi.time.step);

    m->graph = graph_from_edges(n, mi.topology.edges);
    m->self_weight = in_degree(m->graph) + m->graph.leader;
    if (mi.controller.coupling == Coupling::paper) m->LR_inverse = leader_laplacian(m->graph).inverse();

    m->offsets.resize(5, n);
    for (int i = 0; i < n; ++i) m->offsets.col(i) = to_vec5(mi.vehicles.followers[i].offset);
    m->nominal = nominal_parameters(mi.vehicles);
    std::mt19937_64 parameter_rng(mi.seed);
    for (int i = 0; i < n; ++i) m->truth.push_back(vary_parameters(m->nominal, mi.vehicles.variation, parameter_rng));
    if (mi.vehicles.thrust_limit) m->thrust_limit = to_vec5(*mi.vehicles.thrust_limit);

    // Delay 0 is the channel's default; each override with a delay adds its own.
    m->delays.emplace_back(mi.channel.delay);
    auto make_link = [&](int from, int to) {
        LinkModel l{from, to, 0, mi.channel.loss};
        const int k = find_override(mi.channel, to + 1, from + 1);
        if (k >= 0) {
            if (mi.channel.links[k].delay) {
                m->delays.emplace_back(*mi.channel.links[k].delay);
                l.delay = static_cast<int>(m->delays.size()) - 1;
            }
            if (mi.channel.links[k].loss) l.loss = *mi.channel.links[k].loss;
        }
        return l;
    };
    for (int i = 0; i < n; ++i) {
        if (m->graph.leader(i) > 0) m->leader_links.push_back(make_link(-1, i));
    }
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            if (m->graph.adjacency(i, j) > 0) m->state_links.push_back(make_link(j, i));
        }
    }
    if (mi.controller.coupling == Coupling::paper) {
        // Every follower needs every g_j (the inverse is dense): message 3 reaches all.
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j) {
                if (i != j) m->event_links.push_back(make_link(j, i));
            }
        }
        for (const auto& l : m->state_links) {
            m->neighbour_event_link.push_back(l.to * (n - 1) + (l.from < l.to ? l.from : l.from - 1));
        }
    } else {
        m->event_links = m->state_links;
        for (std::size_t l = 0; l < m->state_links.size(); ++l) m->neighbour_event_link.push_back(static_cast<int>(l));
    }

    const std::size_t ns = m->state_links.size(), nl = m->leader_links.size();
    m->observer_links.receiver.resize(ns + nl);
    m->observer_links.gain_p.resize(ns + nl);
    m->observer_links.gain_v.resize(ns + nl);
    m->neighbour_links.receiver.resize(ns);
    m->neighbour_links.weight.resize(ns);
    for (std::size_t l = 0; l < ns; ++l) {
        const auto& link = m->state_links[l];
        const double a = m->graph.adjacency(link.to, link.from);
        m->observer_links.receiver[l] = link.to;
        m->observer_links.gain_p(l) = mi.fxtso.k4 * a;
        m->observer_links.gain_v(l) = mi.fxtso.k6 * a;
        m->neighbour_links.receiver[l] = link.to;
        m->neighbour_links.weight(l) = a;
    }
    for (std::size_t l = 0; l < nl; ++l) {
        const auto& link = m->leader_links[l];
        const double a = m->graph.leader(link.to);
        m->observer_links.receiver[ns + l] = link.to;
        m->observer_links.gain_p(ns + l) = mi.fxtso.k5 * a;
        m->observer_links.gain_v(ns + l) = mi.fxtso.k7 * a;
    }

    const auto& ob = mi.observers;
    m->fxtdo = {mi.fxtdo.k1, mi.fxtdo.k2, mi.fxtdo.k3, ob.alpha, ob.beta};
    m->fxtso = {mi.fxtso.k4, mi.fxtso.k5, mi.fxtso.k6, mi.fxtso.k7, ob.alpha, ob.beta};
    const auto& c = mi.controller;
    m->controller = {c.rho1, c.rho2, c.rho3, c.rho4, c.beta1, c.beta2, c.beta3, c.beta4, c.b1, c.b2, c.b3, c.b4,
                     c.kappa1, c.kappa2, c.kappa3, c.chi, ob.alpha, ob.beta,
                     PowerShape{c.power_cap.value_or(std::numeric_limits<double>::infinity()), c.linear_zone}};
    if (c.law == ControlLaw::fsmc) {
        // The finite-time counterpart: the same surface and reaching law without the
        // super-linear (fixed-time) terms (docs/baselines.md).
        m->controller.b2 = m->controller.b4 = m->controller.kappa2 = 0.0;
    }
    m->trigger = {mi.trigger.kappa4, mi.trigger.kappa5};
    m->noise_std = std::sqrt(mi.channel.measurement_noise_variance);
    return m;
}

WorldState make_world(const Model& m) {
    const int n = m.n;
    const auto& mi = m.mission;
    WorldState s;
    s.rng.seed(mi.seed ^ 0x9E3779B97F4A7C15ull);   // a stream apart from the parameter draws
    s.eta.resize(5, n);
    s.nu.resize(5, n);
    Mat5X v0(5, n);
    for (int i = 0; i < n; ++i) {
        s.eta.col(i) = to_vec5(mi.vehicles.followers[i].eta);
        s.nu.col(i) = to_vec5(mi.vehicles.followers[i].nu);
        v0.col(i) = body_to_earth(Attitude(s.eta.col(i)), s.nu.col(i));
    }
    const Mat5X zero = Mat5X::Zero(5, n);
    s.E = zero;
    const Eigen::Map<const Eigen::ArrayXd> f0(v0.data(), 5 * n);
    s.f_filtered = f0;
    s.fxtdo = make_fxtdo_state(f0);
    s.linear_do = make_linear_do_state(mi.linear_do.bandwidth, f0);
    s.eso = make_eso_state(f0);
    s.d_hat = Eigen::ArrayXd::Zero(5 * n);
    if (mi.observers.initial_estimate == InitialEstimate::leader_plan) {
        const LeaderState l = leader_state(mi.leader, 0.0);
        s.p_hat = l.p.replicate(1, n);
        s.v_hat = l.v.replicate(1, n);
    } else {
        s.p_hat = zero;
        s.v_hat = zero;
    }
    s.F = s.U_applied = s.U_held = s.U_event = s.U_prev = zero;
    s.v_prev = v0;
    s.d_true = Mat5X::Constant(5, n, kNaN);
    s.sum_U = s.sum_delta = s.sum_eps = s.sum_g = zero;
    s.sum_p0.setZero();
    s.sum_v0.setZero();
    s.leader_links.resize(m.leader_links.size());
    s.state_links.resize(m.state_links.size());
    s.event_links.resize(m.event_links.size());
    s.events.assign(n, 0);
    s.last_event_time.assign(n, 0.0);
    s.min_interval.assign(n, std::numeric_limits<double>::infinity());
    s.sum_interval.assign(n, 0.0);
    return s;
}

std::string Divergence::describe(const Model& m) const {
    std::ostringstream o;
    o << "diverged at t = " << time << " s: ";
    if (vehicle >= 0 && vehicle < m.n) o << m.mission.vehicles.followers[vehicle].name << ' ';
    o << quantity << " = " << value;
    if (quantity == "theta") o << " rad (pitch beyond +-85 deg, J(eta) singular)";
    return o.str();
}

namespace {

// Buffers reused from step to step (see control/scratch.hpp); nothing in them outlives a step.
struct StepScratch {
    std::vector<Attitude> attitude;
    Mat5X v_true, p_meas, v_meas, f, recv_p, recv_v, delta, eps, recv_delta, recv_eps;
};

void add_noise(Mat5X& x, double std_dev, std::mt19937_64& rng) {
    if (std_dev <= 0.0) return;
    std::normal_distribution<double> noise(0.0, std_dev);
    for (Eigen::Index k = 0; k < x.size(); ++k) x.data()[k] += noise(rng);
}

bool lost(double loss, std::mt19937_64& rng) {
    if (loss <= 0.0) return false;
    return std::uniform_real_distribution<double>(0.0, 1.0)(rng) < loss;
}

double range_xyz(const Vec5& a, const Vec5& b) { return (a.head<3>() - b.head<3>()).norm(); }

template <int N>
void send(const Model& m, WorldState& s, const LinkModel& link, LinkState<N>& state, double t_stamp,
          const Message<N>& content, double range) {
    if (lost(link.loss, s.rng)) return;
    Message<N> msg = content;
    msg.t_send = s.t;
    msg.t_stamp = t_stamp;
    msg.arrival_step = arrival_step(s.step, s.t, m.delays[link.delay](s.t, range), m.h);
    state.in_flight.push_back(msg);
}

// Checks every follower's state; the first offending quantity is the divergence's reason.
bool check_divergence(const Model& m, WorldState& s) {
    for (int i = 0; i < m.n; ++i) {
        auto fail = [&](const char* what, double value) {
            s.status = RunStatus::diverged;
            s.divergence = {s.t, i, what, value};
            return true;
        };
        for (int k = 0; k < 5; ++k) {
            if (!std::isfinite(s.eta(k, i))) return fail("eta", s.eta(k, i));
            if (!std::isfinite(s.nu(k, i)) || std::abs(s.nu(k, i)) > kMaxBodyRate) return fail("nu", s.nu(k, i));
            if (!std::isfinite(s.U_applied(k, i)) || std::abs(s.U_applied(k, i)) > kMaxCommand)
                return fail("U", s.U_applied(k, i));
            if (!std::isfinite(s.p_hat(k, i)) || std::abs(s.p_hat(k, i)) > kMaxPosition)
                return fail("p_hat", s.p_hat(k, i));
            if (!std::isfinite(s.v_hat(k, i))) return fail("v_hat", s.v_hat(k, i));
            if (!std::isfinite(s.d_hat(5 * i + k))) return fail("d_hat", s.d_hat(5 * i + k));
            if (!std::isfinite(s.F(k, i))) return fail("F", s.F(k, i));
        }
        if (std::abs(s.eta(3, i)) > kMaxPitch) return fail("theta", s.eta(3, i));
        if (s.eta.col(i).head<3>().cwiseAbs().maxCoeff() > kMaxPosition) return fail("position", s.eta.col(i).head<3>().norm());
    }
    return false;
}

}  // namespace

void step(const Model& m, WorldState& s) {
    if (s.status != RunStatus::running) return;
    const auto& mi = m.mission;
    const int n = m.n;
    const long k = s.step;
    const double t = s.t, h = m.h;
    const bool is_sample = k % m.steps_per_sample == 0;
    const bool predict = mi.channel.compensation == Compensation::predict;
    const bool average = mi.sampling.average;
    const LeaderState L = leader_state(mi.leader, t);

    for (auto& l : s.leader_links) deliver(l, k);
    for (auto& l : s.state_links) deliver(l, k);
    for (auto& l : s.event_links) deliver(l, k);

    // Measurements: true eta and eta' plus the channel's measurement noise.
    StepScratch& w = scratch_buffers<StepScratch>();
    auto& attitude = w.attitude;
    attitude.clear();
    Mat5X& v_true = w.v_true;
    v_true.resize(5, n);
    for (int i = 0; i < n; ++i) {
        attitude.emplace_back(s.eta.col(i));
        v_true.col(i) = body_to_earth(attitude[i], s.nu.col(i));
    }
    Mat5X& p_meas = w.p_meas;
    Mat5X& v_meas = w.v_meas;
    p_meas = s.eta;
    v_meas = v_true;
    add_noise(p_meas, m.noise_std, s.rng);
    add_noise(v_meas, m.noise_std, s.rng);
    Vec5 p0_meas = L.p, v0_meas = L.v;
    if (m.noise_std > 0.0) {
        std::normal_distribution<double> noise(0.0, m.noise_std);
        for (int c = 0; c < 5; ++c) p0_meas(c) += noise(s.rng);
        for (int c = 0; c < 5; ++c) v0_meas(c) += noise(s.rng);
    }

    // The true lumped disturbance over the previous step: p'' - U with U held over it.
    if (k > 0) s.d_true = (v_true - s.v_prev) / h - s.U_prev;

    // The disturbance estimate d^_k from the measurement at t_k.
    const Eigen::Map<const Eigen::ArrayXd> v_flat(v_meas.data(), 5 * n);
    switch (mi.observers.disturbance) {
        case DisturbanceObserver::fxtdo:
            // FxTDO (eq. 16) on f = v - E, optionally low-passed (SCENARIO.md section 9).
            if (k > 0) {
                w.f = v_meas - s.E;
                const Eigen::Map<const Eigen::ArrayXd> f_flat(w.f.data(), 5 * n);
                const double tau = mi.fxtdo.input_filter_tau;
                if (tau > 0.0) {
                    s.f_filtered += (1.0 - std::exp(-h / tau)) * (f_flat - s.f_filtered);
                    fxtdo_step(m.fxtdo, h, s.f_filtered, s.fxtdo);
                } else {
                    fxtdo_step(m.fxtdo, h, f_flat, s.fxtdo);
                }
            }
            s.d_hat = s.fxtdo.d_hat;
            break;
        case DisturbanceObserver::linear_do:
            s.d_hat = linear_do_estimate(mi.linear_do.bandwidth, s.linear_do, v_flat);
            break;
        case DisturbanceObserver::eso:
            s.d_hat = s.eso.z2;
            break;
    }
    const Eigen::Map<const Mat5X> d_hat(s.d_hat.data(), 5, n);

    // Every link's t = 0 message is usable at t = 0 (SCENARIO.md section 6).
    if (k == 0) {
        for (auto& l : s.leader_links) {
            l.current.t_send = l.current.t_stamp = 0.0;
            set_part(l.current, 0, p0_meas);
            set_part(l.current, 1, v0_meas);
        }
        for (std::size_t l = 0; l < s.state_links.size(); ++l) {
            auto& cur = s.state_links[l].current;
            cur.t_send = cur.t_stamp = 0.0;
            set_part(cur, 0, s.p_hat.col(m.state_links[l].from));
            set_part(cur, 1, s.v_hat.col(m.state_links[l].from));
        }
    }

    // What each receiver holds, propagated over its age under `predict` (messages 1, 2).
    const std::size_t ns = m.state_links.size(), nl = m.leader_links.size();
    Mat5X& recv_p = w.recv_p;
    Mat5X& recv_v = w.recv_v;
    recv_p.resize(5, ns + nl);
    recv_v.resize(5, ns + nl);
    auto view = [&](const Message<10>& msg, int receiver, std::size_t col) {
        if (msg.t_send < 0.0) {   // nothing arrived yet: the link pulls nowhere
            recv_p.col(col) = s.p_hat.col(receiver);
            recv_v.col(col) = s.v_hat.col(receiver);
            return;
        }
        Vec5 p = part(msg, 0), v = part(msg, 1);
        if (predict) {
            const double a = t - msg.t_stamp;
            p += a * v + 0.5 * a * a * L.U;
            v += a * L.U;
        }
        recv_p.col(col) = p;
        recv_v.col(col) = v;
    };
    for (std::size_t l = 0; l < ns; ++l) view(s.state_links[l].current, m.state_links[l].to, l);
    for (std::size_t l = 0; l < nl; ++l) view(s.leader_links[l].current, m.leader_links[l].to, ns + l);

    // Controller (eqs. 27-30): own errors, and the neighbours' as last received (message 3).
    Mat5X& delta = w.delta;
    Mat5X& eps = w.eps;
    delta = p_meas - (s.p_hat + m.offsets);
    eps = v_meas - s.v_hat;
    if (k == 0) {
        for (std::size_t l = 0; l < m.event_links.size(); ++l) {
            auto& cur = s.event_links[l].current;
            cur.t_send = cur.t_stamp = 0.0;
            set_part(cur, 0, delta.col(m.event_links[l].from));
            set_part(cur, 1, eps.col(m.event_links[l].from));
        }
    }
    Mat5X& recv_delta = w.recv_delta;
    Mat5X& recv_eps = w.recv_eps;
    recv_delta.resize(5, ns);
    recv_eps.resize(5, ns);
    for (std::size_t l = 0; l < ns; ++l) {
        const auto& msg = s.event_links[m.neighbour_event_link[l]].current;
        const int i = m.state_links[l].to;
        if (msg.t_send < 0.0) {
            recv_delta.col(l) = delta.col(i);
            recv_eps.col(l) = eps.col(i);
            continue;
        }
        recv_delta.col(l) = part(msg, 0);
        recv_eps.col(l) = part(msg, 1);
        if (predict && mi.channel.compensate_event_messages) recv_delta.col(l) += (t - msg.t_stamp) * recv_eps.col(l);
    }
    const double gamma = mi.consensus.neighbour_weight;
    const Mat5X e1 = calc_consensus_error(m.self_weight, gamma, m.neighbour_links, delta, recv_delta);
    const Mat5X e2 = calc_consensus_error(m.self_weight, gamma, m.neighbour_links, eps, recv_eps);
    SurfaceTerms terms = calc_surface_terms(m.controller, e1, e2, s.F);
    const bool fxetc = mi.controller.law == ControlLaw::fxetc;
    // FxETC: the fixed-time consensus feedback itself, without the integral sliding surface and
    // its reaching law (docs/baselines.md).
    if (fxetc) terms.g = terms.F_dot;
    if (k == 0) {
        for (std::size_t l = 0; l < m.event_links.size(); ++l) {
            set_part(s.event_links[l].current, 2, terms.g.col(m.event_links[l].from));
        }
    }
    Mat5X U_candidate;
    if (mi.controller.coupling == Coupling::paper) {
        std::vector<Mat5X> g_seen(n, terms.g);
        for (std::size_t l = 0; l < m.event_links.size(); ++l) {
            const auto& msg = s.event_links[l].current;
            if (msg.t_send >= 0.0) g_seen[m.event_links[l].to].col(m.event_links[l].from) = part(msg, 2);
        }
        U_candidate = calc_control_paper(L.U, d_hat, terms.g, g_seen, m.LR_inverse);
    } else {
        U_candidate = calc_control_local(L.U, d_hat, terms.g, m.self_weight);
    }
    if (mi.controller.accel_limit) {
        const double u_max = *mi.controller.accel_limit;
        U_candidate = U_candidate.cwiseMax(-u_max).cwiseMin(u_max);
    }

    if (average) {
        s.sum_U += U_candidate;
        s.sum_delta += delta;
        s.sum_eps += eps;
        s.sum_g += terms.g;
        s.sum_p0 += p0_meas;
        s.sum_v0 += v0_meas;
        ++s.sum_count;
    }

    s.sampled = is_sample;
    if (is_sample) {
        auto& r = s.sample;
        r.t = t;
        r.leader = L;
        r.eta = s.eta;
        r.v = v_true;
        r.p_hat = s.p_hat;
        r.v_hat = s.v_hat;
        r.d_true = s.d_true;
        r.d_hat = d_hat;
        r.U_held = s.U_prev;
        r.U_event = s.U_event;
        r.e1 = e1;
        r.e2 = e2;
        r.s = terms.s;
        r.event.assign(n, 0);

        // Integrate-and-dump (section 9) or point samples; the t = 0 messages stay point samples.
        const bool use_mean = average && k > 0 && s.sum_count > 0;
        const double inv = use_mean ? 1.0 / s.sum_count : 1.0;
        const Mat5X U_s = use_mean ? Mat5X(s.sum_U * inv) : U_candidate;
        const Mat5X delta_s = use_mean ? Mat5X(s.sum_delta * inv) : delta;
        const Mat5X eps_s = use_mean ? Mat5X(s.sum_eps * inv) : eps;
        const Mat5X g_s = use_mean ? Mat5X(s.sum_g * inv) : terms.g;
        const Vec5 p0_s = use_mean ? Vec5(s.sum_p0 * inv) : p0_meas;
        const Vec5 v0_s = use_mean ? Vec5(s.sum_v0 * inv) : v0_meas;
        const double stamp = use_mean ? t - (m.T - h) / 2.0 : t;

        for (int i = 0; i < n; ++i) {
            const bool event = k == 0 || mi.trigger.mode == TriggerMode::time ||
                               (fxetc
                                    ? is_static_event(mi.trigger.static_threshold, U_s.col(i), s.U_event.col(i))
                                    : is_event(m.trigger, U_s.col(i), s.U_event.col(i)));
            if (!event) continue;
            r.event[i] = 1;
            s.U_event.col(i) = U_s.col(i);
            if (mi.trigger.holds == Holds::control) s.U_held.col(i) = U_s.col(i);
            if (s.events[i] > 0) {
                const double interval = t - s.last_event_time[i];
                s.min_interval[i] = std::min(s.min_interval[i], interval);
                s.sum_interval[i] += interval;
            }
            ++s.events[i];
            s.last_event_time[i] = t;
        }
        if (k > 0) {
            for (std::size_t l = 0; l < m.event_links.size(); ++l) {
                const int j = m.event_links[l].from;
                if (!r.event[j]) continue;
                Message<15> msg;
                set_part(msg, 0, delta_s.col(j));
                set_part(msg, 1, eps_s.col(j));
                set_part(msg, 2, g_s.col(j));
                send(m, s, m.event_links[l], s.event_links[l], stamp, msg,
                     range_xyz(s.eta.col(j), s.eta.col(m.event_links[l].to)));
            }
            for (std::size_t l = 0; l < nl; ++l) {
                Message<10> msg;
                set_part(msg, 0, p0_s);
                set_part(msg, 1, v0_s);
                send(m, s, m.leader_links[l], s.leader_links[l], stamp, msg,
                     range_xyz(L.p, s.eta.col(m.leader_links[l].to)));
            }
            for (std::size_t l = 0; l < ns; ++l) {
                const int j = m.state_links[l].from;
                Message<10> msg;
                set_part(msg, 0, s.p_hat.col(j));
                set_part(msg, 1, s.v_hat.col(j));
                send(m, s, m.state_links[l], s.state_links[l], t, msg,
                     range_xyz(s.eta.col(j), s.eta.col(m.state_links[l].to)));
            }
        }
        s.sum_U.setZero();
        s.sum_delta.setZero();
        s.sum_eps.setZero();
        s.sum_g.setZero();
        s.sum_p0.setZero();
        s.sum_v0.setZero();
        s.sum_count = 0;
        ++s.samples;
    }

    s.U_applied = mi.trigger.holds == Holds::broadcast ? U_candidate : s.U_held;

    leader_observer_step(m.fxtso, m.observer_links, h, L.U, recv_p, recv_v, s.p_hat, s.v_hat);
    if (!fxetc) s.F += h * terms.F_dot;
    s.E += h * s.U_applied;
    const Eigen::Map<const Eigen::ArrayXd> U_flat(s.U_applied.data(), 5 * n);
    if (mi.observers.disturbance == DisturbanceObserver::linear_do) {
        linear_do_step(mi.linear_do.bandwidth, h, s.d_hat, U_flat, s.linear_do);
    } else if (mi.observers.disturbance == DisturbanceObserver::eso) {
        eso_step(mi.eso.bandwidth, h, v_flat, U_flat, s.eso);
    }

    // Plant: on-board feedback linearisation, then RK4 with tau held over the step.
    // The end of this step is the start of the next: evaluate the expressions once per time.
    if (s.disturbance_at != t) s.disturbance_start = m.disturbance(t);
    const Vec5 dist[3] = {s.disturbance_start, m.disturbance(t + 0.5 * h), m.disturbance(t + h)};
    s.disturbance_start = dist[2];
    s.disturbance_at = (s.step + 1) * h;
    std::normal_distribution<double> dist_noise(0.0, mi.disturbance.noise_std > 0 ? mi.disturbance.noise_std : 1.0);
    for (int i = 0; i < n; ++i) {
        Vec5 eta = s.eta.col(i), nu = s.nu.col(i);
        const Vec5 tau = feedback_linearise(m.nominal, attitude[i], nu, s.U_applied.col(i), m.thrust_limit);
        Vec5 noise = Vec5::Zero();
        if (mi.disturbance.noise_std > 0) {
            for (int c = 0; c < 5; ++c) noise(c) = dist_noise(s.rng);
        }
        const PlantParameters& p = m.truth[i];
        Vec5 tau_dist[3];
        for (int q = 0; q < 3; ++q) {
            const Vec5 d = dist[q] + noise;
            switch (mi.disturbance.frame) {
                case DisturbanceFrame::body_acceleration:
                    tau_dist[q] = p.mass.cwiseProduct(d);
                    break;
                case DisturbanceFrame::body_force:
                    tau_dist[q] = d;
                    break;
                case DisturbanceFrame::earth_acceleration:
                    tau_dist[q] = p.mass.cwiseProduct(earth_to_body(attitude[i], d));
                    break;
            }
        }
        rk4_step(p, h, tau, tau_dist, eta, nu, &attitude[i]);
        s.eta.col(i) = eta;
        s.nu.col(i) = nu;
    }

    s.v_prev = v_true;
    s.U_prev = s.U_applied;
    ++s.step;
    s.t = s.step * h;
    if (check_divergence(m, s)) return;
    if (s.step >= m.total_steps) s.status = RunStatus::finished;
}

namespace {
struct Hasher {
    std::uint64_t h = 1469598103934665603ull;
    void bytes(const void* p, std::size_t n) {
        const auto* c = static_cast<const unsigned char*>(p);
        for (std::size_t k = 0; k < n; ++k) {
            h ^= c[k];
            h *= 1099511628211ull;
        }
    }
    void mat(const Mat5X& x) { bytes(x.data(), sizeof(double) * x.size()); }
    void arr(const Eigen::ArrayXd& x) { bytes(x.data(), sizeof(double) * x.size()); }
    template <int N>
    void links(const std::vector<LinkState<N>>& ls) {
        for (const auto& l : ls) {
            bytes(&l.current, sizeof(l.current));
            for (const auto& msg : l.in_flight) bytes(&msg, sizeof(msg));
        }
    }
};
}  // namespace

std::uint64_t state_hash(const WorldState& s) {
    Hasher H;
    H.bytes(&s.step, sizeof(s.step));
    H.bytes(&s.status, sizeof(s.status));
    for (const Mat5X* x : {&s.eta, &s.nu, &s.E, &s.p_hat, &s.v_hat, &s.F, &s.U_applied, &s.U_held, &s.U_event,
                           &s.v_prev, &s.U_prev, &s.sum_U, &s.sum_delta, &s.sum_eps, &s.sum_g})
        H.mat(*x);
    H.bytes(s.sum_p0.data(), sizeof(double) * 5);
    H.bytes(s.sum_v0.data(), sizeof(double) * 5);
    H.bytes(&s.sum_count, sizeof(s.sum_count));
    H.bytes(&s.samples, sizeof(s.samples));
    H.bytes(s.last_event_time.data(), sizeof(double) * s.last_event_time.size());
    H.bytes(s.min_interval.data(), sizeof(double) * s.min_interval.size());
    H.bytes(s.sum_interval.data(), sizeof(double) * s.sum_interval.size());
    H.arr(s.f_filtered);
    H.arr(s.fxtdo.f_hat);
    H.arr(s.fxtdo.d_hat);
    H.arr(s.fxtdo.f_prev);
    H.arr(s.linear_do.z);
    H.arr(s.eso.z1);
    H.arr(s.eso.z2);
    H.arr(s.d_hat);
    H.links(s.leader_links);
    H.links(s.state_links);
    H.links(s.event_links);
    H.bytes(s.events.data(), sizeof(long) * s.events.size());
    std::ostringstream rng;
    rng << s.rng;
    const std::string r = rng.str();
    H.bytes(r.data(), r.size());
    return H.h;
}

}  // namespace shoal
