#include "sim/engine/world.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>

#include "sim/engine/parallel.hpp"
#include "sim/engine/stages.hpp"
#include "sim/mission/limits.hpp"

namespace shoal {

namespace {
// A value not known yet: no mix of g started, no true disturbance before the first step.
constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

// Every declared member of the state (visit_state) at its shape's zero: a member make_world
// gives no other start begins here.
struct Shaper {
    int n;
    template <class T>
    requires std::is_arithmetic_v<T> || std::is_enum_v<T>
    void field(const char*, T&) {}
    template <class T>
    void field(const char*, std::vector<T>& x) {
        x.assign(std::size_t(n), T{});
    }
    void field(const char*, Mat5X& x) { x.setZero(5, n); }
    void field(const char*, Vec5& x) { x.setZero(); }
    void field(const char*, Eigen::ArrayXd& x) { x.setZero(5 * Eigen::Index(n)); }
    void field(const char*, Messages&) {}         // laid out by make_messages
    void field(const char*, std::mt19937_64&) {}  // seeded from the mission
};

// The step's buffers at their final sizes, so that stepping never resizes them.
StepWork make_work(const Model& m, const Mat5X& eta) {
    const int n = m.n;
    const Eigen::Index links = Eigen::Index(m.observer_links.receiver.size());
    const Eigen::Index ns = Eigen::Index(m.state_links.size());
    StepWork w;
    w.attitude.reserve(std::size_t(n));
    for (int i = 0; i < n; ++i) w.attitude.emplace_back(eta.col(i));
    for (Mat5X* x :
         {&w.v_true, &w.p_meas, &w.v_meas, &w.f, &w.delta, &w.eps, &w.e1, &w.e2, &w.U_candidate,
          &w.terms.F_dot, &w.terms.s, &w.terms.g, &w.U_s, &w.delta_s, &w.eps_s, &w.g_s, &w.tau}) {
        x->setZero(5, n);
    }
    for (Mat5X* x : {&w.recv_p, &w.recv_v, &w.powers_p, &w.powers_v}) x->setZero(5, links);
    for (Mat5X* x : {&w.recv_delta, &w.recv_eps}) x->setZero(5, ns);
    w.noise.setZero(5, n);
    w.out_of_bounds.assign(std::size_t((n + kFollowerBlock - 1) / kFollowerBlock), 0);
    w.current_fault.assign(w.out_of_bounds.size(), 0);
    w.current_fault_value.assign(w.out_of_bounds.size(), 0.0);
    if (m.LR_sparse) {
        for (Mat5X* x : {&w.g_seen, &w.g_mixed, &w.mix_work}) x->setZero(5, n);
        w.g_mixed_from.setConstant(5, n, kUnknown);
    }
    w.p0_meas.setZero();
    w.v0_meas.setZero();
    return w;
}
}  // namespace

WorldState make_world(const Model& m) {
    const int n = m.n;
    const auto& mi = m.mission;
    WorldState s;
    Shaper shaper{n};
    visit_state(s, shaper);
    s.rng.seed(mi.seed ^ 0x9E3779B97F4A7C15ull);  // a stream apart from the parameter draws
    for (int i = 0; i < n; ++i) {
        s.eta.col(i) = to_vec5(mi.vehicles.followers[i].eta);
        s.nu.col(i) = to_vec5(mi.vehicles.followers[i].nu);
    }
    const Mat5X v0 = earth_velocities(s.eta, s.nu);
    const Eigen::Map<const Eigen::ArrayXd> f0(v0.data(), 5 * n);
    s.f_filtered = f0;
    s.fxtdo = make_fxtdo_state(f0);
    s.linear_do = make_linear_do_state(mi.linear_do.bandwidth, f0);
    s.eso = make_eso_state(f0);
    if (mi.observers.initial_estimate == InitialEstimate::leader_plan) {
        const LeaderState l = m.sw.leader->at(0.0);
        s.p_hat = l.p.replicate(1, n);
        s.v_hat = l.v.replicate(1, n);
    }
    s.v_prev = v0;
    s.d_true = Mat5X::Constant(5, n, kUnknown);
    s.messages = make_messages(m);
    post_initial_messages(s.messages);
    s.min_interval.assign(n, std::numeric_limits<double>::infinity());
    for (Mat5X* x : {&s.sample.eta, &s.sample.v, &s.sample.p_hat, &s.sample.v_hat, &s.sample.d_true,
                     &s.sample.d_hat, &s.sample.U_applied, &s.sample.U_event, &s.sample.e1,
                     &s.sample.e2, &s.sample.s, &s.sample.current}) {
        x->setZero(5, n);
    }
    s.sample.event.assign(std::size_t(n), 0);
    s.work = make_work(m, s.eta);
    return s;
}

std::string Divergence::describe(const Model& m) const {
    std::ostringstream o;
    o << "diverged at t = " << time << " s: ";
    if (vehicle >= 0 && vehicle < m.n) o << m.mission.vehicles.followers[vehicle].name << ' ';
    o << quantity << " = " << value;
    if (quantity == "theta") o << " rad (pitch beyond +-85 deg, J(eta) singular)";
    // An expression's value at a time validation did not check (sim/mission/limits.hpp).
    if (quantity == "delay") o << " s; a delay must be " << describe_range(kDelayRange, "s");
    if (quantity == "current") {
        o << " m/s; a current must be within +-" << kMaxCurrentSpeed << " m/s";
    }
    if (quantity == "disturbance") {
        o << "; a disturbance must be " << describe_range(kDisturbanceRange, "");
    }
    return o.str();
}

void step(const Model& m, WorldState& s) {
    if (s.status != RunStatus::running) return;
    StepContext c{m, s, s.step, s.t, s.step % m.steps_per_sample == 0, m.sw.leader->at(s.t)};
    stage_deliver(c);
    stage_measure(c);
    stage_disturbance_observer(c);
    stage_receive(c);
    stage_consensus_control(c);
    stage_sample_trigger_send(c);
    stage_leader_observer(c);
    stage_plant(c);
    ++s.step;
    s.t = s.step * m.h;
    if (stage_check_divergence(m, s)) return;
    if (s.step >= m.total_steps) s.status = RunStatus::finished;
}

void rebind_world(const Model& old_model, const Model& new_model, WorldState& s) {
    carry_over(old_model, new_model, s.messages);
    s.work = make_work(new_model, s.eta);
}

namespace {
// FNV-1a over 8-byte words (the tail byte by byte): a recorder hashes every sample, and a
// multiply per word instead of per byte makes that an eighth of the work.
struct Hasher {
    std::uint64_t h = 1469598103934665603ull;
    void bytes(const void* p, std::size_t n) {
        const auto* c = static_cast<const unsigned char*>(p);
        std::size_t k = 0;
        for (; k + 8 <= n; k += 8) {
            std::uint64_t word;
            std::memcpy(&word, c + k, 8);
            h ^= word;
            h *= 1099511628211ull;
        }
        for (; k < n; ++k) {
            h ^= c[k];
            h *= 1099511628211ull;
        }
    }
    template <class T>
    void value(const T& x) {
        bytes(&x, sizeof x);
    }
    template <class T>
    void vec(const std::vector<T>& x) {
        bytes(x.data(), sizeof(T) * x.size());
    }
    void mat(const Mat5X& x) { bytes(x.data(), sizeof(double) * x.size()); }
    void arr(const Eigen::ArrayXd& x) { bytes(x.data(), sizeof(double) * x.size()); }
    // The declared state (visit_state), each member by its kind.
    template <class T>
    requires std::is_arithmetic_v<T> || std::is_enum_v<T>
    void field(const char*, const T& x) { value(x); }
    template <class T>
    void field(const char*, const std::vector<T>& x) {
        vec(x);
    }
    void field(const char*, const Mat5X& x) { mat(x); }
    void field(const char*, const Vec5& x) { bytes(x.data(), sizeof(double) * 5); }
    void field(const char*, const Eigen::ArrayXd& x) { arr(x); }
    void field(const char*, const Messages& m) {
        mailbox(m.leader);
        mailbox(m.state);
        mailbox(m.event);
        const SendRecords& r = m.records;
        value(r.capacity);
        vec(r.step);
        vec(r.t);
        vec(r.arrival);
        bytes(r.positions.data(), sizeof(double) * std::size_t(r.positions.size()));
        // The modem's (none without it: the bytes, and the pinned hashes, stay as they were).
        vec(r.fate);
        vec(m.link_stats);
    }
    // The generator by what it will draw: its next state_size outputs determine its state (the
    // tempering is invertible), and drawing them from a copy costs about a microsecond, where
    // writing the state as text cost 200 us at every recorded sample.
    void field(const char*, const std::mt19937_64& generator) {
        std::mt19937_64 rng = generator;
        std::array<std::uint64_t, std::mt19937_64::state_size> next;
        for (std::uint64_t& x : next) x = rng();
        bytes(next.data(), sizeof next);
    }
    template <int N>
    void mailbox(const Mailbox<N>& box) {
        value(box.outbox.capacity);
        vec(box.outbox.next);
        // Sender by sender, each ring in slot order, whatever the storage order (the pinned
        // hashes were made sender-major).
        for (std::size_t sender = 0; sender < box.outbox.next.size(); ++sender) {
            for (long slot = 0; slot < box.outbox.capacity; ++slot) {
                const auto& msg = box.outbox.at(int(sender), slot);
                value(msg.t_send);
                value(msg.t_stamp);
                value(msg.sample);
                bytes(msg.payload.data(), sizeof(double) * N);
            }
        }
        for (const Reception& r : box.links) {
            value(r.current);
            value(r.due);
            value(static_cast<char>(r.usable));
        }
    }
};
}  // namespace

std::uint64_t state_hash(const WorldState& s) {
    Hasher H;
    visit_state(s, H);
    return H.h;
}

}  // namespace shoal
