// Stages of sensing: delivery, measurement, the disturbance observer, received messages 1-2.
#include <algorithm>
#include <cmath>

#include "sim/engine/parallel.hpp"
#include "sim/engine/stages.hpp"

namespace shoal {

namespace {

// One distribution per call: the draws' order (and the distribution's cached second value) is
// part of the pinned bits.
void add_noise(Mat5X& x, double std_dev, std::mt19937_64& rng) {
    if (std_dev <= 0.0) return;
    std::normal_distribution<double> noise(0.0, std_dev);
    for (Eigen::Index k = 0; k < x.size(); ++k) x.data()[k] += noise(rng);
}

}  // namespace

void stage_deliver(StepContext& c) {
    const Model& m = c.m;
    Messages& box = c.s.messages;
    // The three kinds' links one after another in one pass: one wait for the threads, not three.
    const long nl = long(m.leader_links.size()), ns = long(m.state_links.size()),
               ne = long(m.event_links.size());
    for_blocks(m.threads, nl + ns + ne, kLinkBlock, [&](long b, long len) {
        const auto range = [&](long first, long size, auto&& deliver_range) {
            const long lo = std::max(b, first), hi = std::min(b + len, first + size);
            if (lo < hi) deliver_range(std::size_t(lo - first), std::size_t(hi - lo));
        };
        range(0, nl, [&](std::size_t at, std::size_t count) {
            deliver(m, m.leader_links, box.records, 1, box.leader, c.k, at, count);
        });
        range(nl, ns, [&](std::size_t at, std::size_t count) {
            deliver(m, m.state_links, box.records, 2, box.state, c.k, at, count);
        });
        range(nl + ns, ne, [&](std::size_t at, std::size_t count) {
            deliver(m, m.event_links, box.records, 3, box.event, c.k, at, count);
        });
    });
}

void stage_measure(StepContext& c) {
    const Model& m = c.m;
    WorldState& s = c.s;
    StepWork& w = s.work;
    const double h = m.h;
    for_blocks(m.threads, m.n, kFollowerBlock, [&](long b, long len) {
        earth_velocities(s.eta, s.nu, b, len, w.v_true, w.attitude.data());
        // The true lumped disturbance over the previous step: p'' - U with U held over it.
        if (c.k > 0) {
            s.d_true.middleCols(b, len) =
                (w.v_true.middleCols(b, len) - s.v_prev.middleCols(b, len)) / h -
                s.U_prev.middleCols(b, len);
        }
        // Copied here, block by block, rather than whole after the pass: a serial copy would
        // read the other threads' blocks across the cores' caches in every step.
        w.p_meas.middleCols(b, len) = s.eta.middleCols(b, len);
        w.v_meas.middleCols(b, len) = w.v_true.middleCols(b, len);
    });
    const double noise_std = m.sw.measurement_noise_std;
    add_noise(w.p_meas, noise_std, s.rng);
    add_noise(w.v_meas, noise_std, s.rng);
    w.p0_meas = c.leader.p;
    w.v0_meas = c.leader.v;
    if (noise_std > 0.0) {
        std::normal_distribution<double> noise(0.0, noise_std);
        for (int k = 0; k < 5; ++k) w.p0_meas(k) += noise(s.rng);
        for (int k = 0; k < 5; ++k) w.v0_meas(k) += noise(s.rng);
    }
}

void stage_disturbance_observer(StepContext& c) {
    const Model& m = c.m;
    WorldState& s = c.s;
    StepWork& w = s.work;
    const int n = m.n;
    const Eigen::Map<const Eigen::ArrayXd> v_flat(w.v_meas.data(), 5 * n);
    switch (m.sw.observer) {
        case DisturbanceObserver::fxtdo:
            // FxTDO (eq. 16) on f = v - E, optionally low-passed (docs/scenario.md section 9).
            for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
                const Eigen::Index at = 5 * b, count = 5 * len;
                if (c.k > 0) {
                    w.f.middleCols(b, len) = w.v_meas.middleCols(b, len) - s.E.middleCols(b, len);
                    const Eigen::Map<const Eigen::ArrayXd> f_flat(w.f.data(), 5 * n);
                    const double gain = m.sw.input_filter_gain;
                    if (gain > 0.0) {
                        s.f_filtered.segment(at, count) +=
                            gain * (f_flat.segment(at, count) - s.f_filtered.segment(at, count));
                        fxtdo_step(m.fxtdo, m.h, s.f_filtered, s.fxtdo, at, count);
                    } else {
                        fxtdo_step(m.fxtdo, m.h, f_flat, s.fxtdo, at, count);
                    }
                }
                s.d_hat.segment(at, count) = s.fxtdo.d_hat.segment(at, count);
            });
            break;
        case DisturbanceObserver::linear_do:
            s.d_hat = linear_do_estimate(m.sw.linear_do_bandwidth, s.linear_do, v_flat);
            break;
        case DisturbanceObserver::eso:
            s.d_hat = s.eso.z2;
            break;
    }
}

void stage_receive(StepContext& c) {
    const Model& m = c.m;
    WorldState& s = c.s;
    StepWork& w = s.work;
    Messages& box = s.messages;
    // The t = 0 messages (posted by make_world) carry the values at t = 0.
    if (c.k == 0) {
        box.leader.outbox.at(0, 0).set_part(0, w.p0_meas);
        box.leader.outbox.at(0, 0).set_part(1, w.v0_meas);
        for (int j = 0; j < m.n; ++j) {
            box.state.outbox.at(j, 0).set_part(0, s.p_hat.col(j));
            box.state.outbox.at(j, 0).set_part(1, s.v_hat.col(j));
        }
    }
    const long ns = long(m.state_links.size()), nl = long(m.leader_links.size());
    const bool predict = m.sw.predict;
    const Vec5 U0 = c.leader.U;
    const double t = c.t;
    auto view = [&](const Message<10>* msg, int receiver, long col) {
        if (!msg) {  // nothing arrived yet: the link pulls nowhere
            w.recv_p.col(col) = s.p_hat.col(receiver);
            w.recv_v.col(col) = s.v_hat.col(receiver);
            return;
        }
        Vec5 p = msg->part(0), v = msg->part(1);
        if (predict) {
            const double a = t - msg->t_stamp;
            p += a * v + 0.5 * a * a * U0;
            v += a * U0;
        }
        w.recv_p.col(col) = p;
        w.recv_v.col(col) = v;
    };
    for_blocks(m.threads, ns + nl, kLinkBlock, [&](long b, long len) {
        for (long l = b; l < b + len; ++l) {
            if (l < ns) {
                const Reception& rc = box.state.links[l];
                const Message<10>* msg =
                    rc.usable ? &box.state.outbox.at(m.state_links.sender[l], rc.current) : nullptr;
                view(msg, m.state_links.to[l], l);
            } else {
                const Reception& rc = box.leader.links[l - ns];
                const Message<10>* msg = rc.usable ? &box.leader.outbox.at(0, rc.current) : nullptr;
                view(msg, m.leader_links.to[l - ns], l);
            }
        }
    });
}

}  // namespace shoal
