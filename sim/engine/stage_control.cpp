// Stages of control: consensus errors and the candidate command; sampling, trigger and sends.
#include <cmath>

#include "control/scratch.hpp"
#include "sim/engine/parallel.hpp"
#include "sim/engine/stages.hpp"

namespace shoal {

namespace {

struct PaperView {
    Mat5X g_view;  // g as one follower sees it (paper coupling), reused row after row
};

}  // namespace

void stage_consensus_control(StepContext& c) {
    const Model& m = c.m;
    WorldState& s = c.s;
    StepWork& w = s.work;
    Messages& box = s.messages;
    const int n = m.n;
    for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
        w.delta.middleCols(b, len) = w.p_meas.middleCols(b, len) -
                                     (s.p_hat.middleCols(b, len) + m.offsets.middleCols(b, len));
        w.eps.middleCols(b, len) = w.v_meas.middleCols(b, len) - s.v_hat.middleCols(b, len);
    });
    if (c.k == 0) {
        for (int j = 0; j < n; ++j) {
            box.event.outbox.at(j, 0).set_part(0, w.delta.col(j));
            box.event.outbox.at(j, 0).set_part(1, w.eps.col(j));
        }
    }
    // The neighbours' delta, eps as last received (message 3).
    const double t = c.t;
    for_blocks(m.threads, long(m.state_links.size()), kLinkBlock, [&](long b, long len) {
        for (long l = b; l < b + len; ++l) {
            const int e = m.neighbour_event_link[l];
            const Reception& rc = box.event.links[e];
            const int i = m.state_links.to[l];
            if (!rc.usable) {
                w.recv_delta.col(l) = w.delta.col(i);
                w.recv_eps.col(l) = w.eps.col(i);
                continue;
            }
            const Message<15>& msg = box.event.outbox.at(m.event_links.sender[e], rc.current);
            w.recv_delta.col(l) = msg.part(0);
            w.recv_eps.col(l) = msg.part(1);
            if (m.sw.predict_events) w.recv_delta.col(l) += (t - msg.t_stamp) * w.recv_eps.col(l);
        }
    });
    const bool fxetc = m.sw.fxetc, local = !m.sw.paper_coupling;
    const Eigen::Map<const Mat5X> d_hat(s.d_hat.data(), 5, n);
    const Vec5 U0 = c.leader.U;
    for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
        calc_consensus_error(m.self_weight, m.sw.gamma, m.neighbour_links, w.delta, w.recv_delta,
                             w.e1, b, len);
        calc_consensus_error(m.self_weight, m.sw.gamma, m.neighbour_links, w.eps, w.recv_eps, w.e2,
                             b, len);
        calc_surface_terms(m.controller, w.e1, w.e2, s.F, w.terms, b, len);
        // FxETC: the fixed-time consensus feedback itself, without the integral sliding surface
        // and its reaching law (docs/baselines.md).
        if (fxetc) w.terms.g.middleCols(b, len) = w.terms.F_dot.middleCols(b, len);
        // Local coupling reads the block's own g only: the same pass (paper coupling mixes every
        // g_j, so it waits for the whole fleet's below).
        if (local) calc_control_local(U0, d_hat, w.terms.g, m.self_weight, w.U_candidate, b, len);
    });
    if (c.k == 0) {
        for (int j = 0; j < n; ++j) box.event.outbox.at(j, 0).set_part(2, w.terms.g.col(j));
    }
    if (m.LR_sparse) {
        // Broadcast paper coupling: one g_seen for the fleet, mixed once per arrival.
        for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
            for (long j = b; j < b + len; ++j) {
                const Reception& rc = box.event.links[std::size_t(j)];
                w.g_seen.col(j) = rc.usable ? box.event.outbox.at(int(j), rc.current).part(2)
                                            : Vec5(w.terms.g.col(j));
            }
        });
        if ((w.g_seen.array() != w.g_mixed_from.array()).any()) {
            m.LR_sparse->mix(w.g_seen, w.g_mixed, w.mix_work);
            w.g_mixed_from = w.g_seen;
        }
        for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
            calc_control_paper_broadcast(U0, d_hat, w.terms.g, w.g_seen, w.g_mixed,
                                         m.LR_sparse->inverse_diagonal(), w.U_candidate, b, len);
        });
    } else if (!local) {
        for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
            Mat5X& view = scratch_buffers<PaperView>().g_view;
            for (long i = b; i < b + len; ++i) {
                view = w.terms.g;
                for (int j = 0; j < n; ++j) {
                    if (j == i) continue;
                    const Reception& rc = box.event.links[paper_event_link(n, int(i), j)];
                    if (rc.usable) view.col(j) = box.event.outbox.at(j, rc.current).part(2);
                }
                w.U_candidate.col(i) =
                    calc_control_paper_row(U0, d_hat, w.terms.g, view, m.LR_inverse, i);
            }
        });
    }
    if (m.sw.accel_limit) {
        const double u_max = *m.sw.accel_limit;
        w.U_candidate = w.U_candidate.cwiseMax(-u_max).cwiseMin(u_max);
    }
}

void stage_sample_trigger_send(StepContext& c) {
    const Model& m = c.m;
    WorldState& s = c.s;
    StepWork& w = s.work;
    const int n = m.n;
    const long k = c.k;
    const double t = c.t, h = m.h;
    const bool average = m.sw.average;
    // The command applied over the step: the held one or the candidate.
    const auto apply = [&](long b, long len) {
        s.U_applied.middleCols(b, len) =
            m.sw.hold_control ? s.U_held.middleCols(b, len) : w.U_candidate.middleCols(b, len);
    };
    if (average) {
        for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
            s.sum_U.middleCols(b, len) += w.U_candidate.middleCols(b, len);
            s.sum_delta.middleCols(b, len) += w.delta.middleCols(b, len);
            s.sum_eps.middleCols(b, len) += w.eps.middleCols(b, len);
            s.sum_g.middleCols(b, len) += w.terms.g.middleCols(b, len);
            if (!c.is_sample) apply(b, len);  // between samples nothing else moves U_held
        });
        s.sum_p0 += w.p0_meas;
        s.sum_v0 += w.v0_meas;
        ++s.sum_count;
    }

    s.sampled = c.is_sample;
    if (c.is_sample) {
        auto& r = s.sample;
        r.t = t;
        r.leader = c.leader;
        r.eta = s.eta;
        r.v = w.v_true;
        r.p_hat = s.p_hat;
        r.v_hat = s.v_hat;
        r.d_true = s.d_true;
        r.d_hat = Eigen::Map<const Mat5X>(s.d_hat.data(), 5, n);
        r.U_applied = s.U_prev;
        r.U_event = s.U_event;
        r.e1 = w.e1;
        r.e2 = w.e2;
        r.s = w.terms.s;
        if (m.current.active()) {
            for (int i = 0; i < n; ++i)
                r.current.col(i).head<3>() = m.current(t, s.eta.col(i).head<3>());
        }
        r.event.assign(std::size_t(n), 0);

        // Integrate-and-dump (section 9) or point samples; the t = 0 messages stay point samples.
        const bool use_mean = average && k > 0 && s.sum_count > 0;
        const double inv = use_mean ? 1.0 / s.sum_count : 1.0;
        const Vec5 p0_s = use_mean ? Vec5(s.sum_p0 * inv) : w.p0_meas;
        const Vec5 v0_s = use_mean ? Vec5(s.sum_v0 * inv) : w.v0_meas;
        const double stamp = use_mean ? t - (m.T - h) / 2.0 : t;
        const bool fxetc = m.sw.fxetc;
        for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
            if (use_mean) {
                w.U_s.middleCols(b, len) = s.sum_U.middleCols(b, len) * inv;
                w.delta_s.middleCols(b, len) = s.sum_delta.middleCols(b, len) * inv;
                w.eps_s.middleCols(b, len) = s.sum_eps.middleCols(b, len) * inv;
                w.g_s.middleCols(b, len) = s.sum_g.middleCols(b, len) * inv;
            } else {
                w.U_s.middleCols(b, len) = w.U_candidate.middleCols(b, len);
                w.delta_s.middleCols(b, len) = w.delta.middleCols(b, len);
                w.eps_s.middleCols(b, len) = w.eps.middleCols(b, len);
                w.g_s.middleCols(b, len) = w.terms.g.middleCols(b, len);
            }
            for (long i = b; i < b + len; ++i) {
                const Vec5 U_i = w.U_s.col(i), held = s.U_event.col(i);
                const bool event = k == 0 || m.sw.time_triggered ||
                                   (fxetc ? is_static_event(m.sw.static_threshold, U_i, held)
                                          : is_event(m.trigger, U_i, held));
                if (!event) continue;
                r.event[i] = 1;
                s.U_event.col(i) = U_i;
                if (m.sw.hold_control) s.U_held.col(i) = U_i;
                if (s.events[i] > 0) {
                    const double interval = t - s.last_event_time[i];
                    s.min_interval[i] = std::min(s.min_interval[i], interval);
                    s.sum_interval[i] += interval;
                }
                ++s.events[i];
                s.last_event_time[i] = t;
            }
        });
        if (k > 0) {
            Messages& box = s.messages;
            double bad_delay = 0;
            if (!prepare_sends(m, box, s.samples, k, t, s.eta, c.leader.p, bad_delay)) {
                w.input_fault = "delay";
                w.input_fault_value = bad_delay;
                w.input_fault_time = t;
            }
            const SendRecords& rec = box.records;
            for (int j = 0; j < n; ++j) {
                if (!r.event[j]) continue;
                Message<15> msg;
                msg.t_send = t;
                msg.t_stamp = stamp;
                msg.sample = s.samples;
                msg.set_part(0, w.delta_s.col(j));
                msg.set_part(1, w.eps_s.col(j));
                msg.set_part(2, w.g_s.col(j));
                send(m, m.event_links, rec, 3, box.event, j, msg);
            }
            Message<10> lead;
            lead.t_send = t;
            lead.t_stamp = stamp;
            lead.sample = s.samples;
            lead.set_part(0, p0_s);
            lead.set_part(1, v0_s);
            send(m, m.leader_links, rec, 1, box.leader, 0, lead);
            for (int j = 0; j < n; ++j) {
                Message<10> msg;
                msg.t_send = t;
                msg.t_stamp = t;
                msg.sample = s.samples;
                msg.set_part(0, s.p_hat.col(j));
                msg.set_part(1, s.v_hat.col(j));
                send(m, m.state_links, rec, 2, box.state, j, msg);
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

    if (c.is_sample || !average) {
        for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) { apply(b, len); });
    }
}

}  // namespace shoal
