// Stages of motion: the leader observer and integrators, the on-board feedback linearisation
// with the plant, and the divergence check.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sim/engine/parallel.hpp"
#include "sim/engine/stages.hpp"
#include "sim/mission/limits.hpp"

namespace shoal {

namespace {
// Sane bounds past which a run is declared diverged rather than left to overflow.
constexpr double kMaxPlantPitch = 85.0 * M_PI / 180.0;  // J(eta) is singular at +-90 degrees
constexpr double kMaxPosition = 1e6;                    // m
constexpr double kMaxBodyRate = 1e4;                    // m/s, rad/s
constexpr double kMaxCommand = 1e8;                     // m/s^2

// The bounds past which a follower has diverged, written once for the fast check and for the
// report. The per-DOF ones: 5 n values each, follower by follower; "finite" is |x| <= max.
struct Bound {
    const char* what;
    const double* x;
    double limit;
};

std::array<Bound, 7> dof_bounds(const WorldState& s) {
    constexpr double kFinite = std::numeric_limits<double>::max();
    return {{{"eta", s.eta.data(), kFinite},
             {"nu", s.nu.data(), kMaxBodyRate},
             {"U", s.U_applied.data(), kMaxCommand},
             {"p_hat", s.p_hat.data(), kMaxPosition},
             {"v_hat", s.v_hat.data(), kFinite},
             {"d_hat", s.d_hat.data(), kFinite},
             {"F", s.F.data(), kFinite}}};
}

struct Fault {
    const char* what = nullptr;  // nullptr: within bounds
    double value = 0.0;
};

// Follower i's pitch and position, once its eta is known to be finite.
Fault pose_fault(const WorldState& s, int i) {
    if (std::abs(s.eta(3, i)) > kMaxPlantPitch) return {"theta", s.eta(3, i)};
    if (s.eta.col(i).head<3>().cwiseAbs().maxCoeff() > kMaxPosition)
        return {"position", s.eta.col(i).head<3>().norm()};
    return {};
}

// Every |x| <= limit (false on a NaN), without branches so that it vectorises.
bool all_within(const double* x, long count, double limit) {
    long outside = 0;
    for (long j = 0; j < count; ++j) outside |= !(std::abs(x[j]) <= limit);
    return outside == 0;
}

// Every bound over the followers [b, b + len) at once: true when none is past any of them, the
// case of every step of a run that does not diverge.
bool in_bounds(const WorldState& s, long b, long len) {
    for (const Bound& bound : dof_bounds(s))
        if (!all_within(bound.x + 5 * b, 5 * len, bound.limit)) return false;
    for (long i = b; i < b + len; ++i)
        if (pose_fault(s, int(i)).what) return false;
    return true;
}
}  // namespace

void stage_leader_observer(StepContext& c) {
    const Model& m = c.m;
    WorldState& s = c.s;
    StepWork& w = s.work;
    const int n = m.n;
    const double h = m.h;
    const long links = long(m.observer_links.receiver.size());
    for_blocks(m.threads, links, kLinkBlock, [&](long b, long len) {
        calc_observer_powers(m.fxtso, m.observer_links, w.recv_p, w.recv_v, s.p_hat, s.v_hat,
                             w.powers_p, w.powers_v, b, len);
    });
    const Vec5 U0 = c.leader.U;
    const bool fxetc = m.sw.fxetc;
    for_blocks(m.threads, n, kFollowerBlock, [&](long b, long len) {
        leader_observer_update(m.observer_links, h, U0, w.powers_p, w.powers_v, s.p_hat, s.v_hat, b,
                               len);
        if (!fxetc) s.F.middleCols(b, len) += h * w.terms.F_dot.middleCols(b, len);
        s.E.middleCols(b, len) += h * s.U_applied.middleCols(b, len);
    });
    const Eigen::Map<const Eigen::ArrayXd> U_flat(s.U_applied.data(), 5 * n);
    if (m.sw.observer == DisturbanceObserver::linear_do) {
        linear_do_step(m.sw.linear_do_bandwidth, h, s.d_hat, U_flat, s.linear_do);
    } else if (m.sw.observer == DisturbanceObserver::eso) {
        const Eigen::Map<const Eigen::ArrayXd> v_flat(w.v_meas.data(), 5 * n);
        eso_step(m.sw.eso_bandwidth, h, v_flat, U_flat, s.eso);
    }
}

void stage_plant(StepContext& c) {
    const Model& m = c.m;
    WorldState& s = c.s;
    StepWork& w = s.work;
    const double t = c.t, h = m.h;
    // The end of this step is the start of the next: evaluate the expressions once per time.
    const DisturbanceProfile& disturbance = *m.disturbance;
    if (s.disturbance_at != t) s.disturbance_start = disturbance(t);
    const Vec5 dist[3] = {s.disturbance_start, disturbance(t + 0.5 * h), disturbance(t + h)};
    s.disturbance_start = dist[2];
    s.disturbance_at = (s.step + 1) * h;
    for (const Vec5& d : dist) {
        for (int k = 0; k < 5; ++k) {
            if (!(std::isfinite(d[k]) && kDisturbanceRange.contains(d[k])) && !w.input_fault) {
                w.input_fault = "disturbance";
                w.input_fault_value = d[k];
                w.input_fault_time = t;
            }
        }
    }
    const double noise_std = m.sw.disturbance_noise_std;
    if (noise_std > 0) {
        std::normal_distribution<double> dist_noise(0.0, noise_std);
        for (int i = 0; i < m.n; ++i) {
            for (int k = 0; k < 5; ++k) w.noise(k, i) = dist_noise(s.rng);
        }
    }
    const DisturbanceFrame frame = m.sw.disturbance_frame;
    const CurrentField& current = m.current;
    const CurrentField::Instant now[3] = {current.at(t), current.at(t + 0.5 * h),
                                          current.at(t + h)};
    for_blocks(m.threads, m.n, kFollowerBlock, [&](long b, long len) {
        // The block in groups of kPlantLanes followers; the lanes past the block's end repeat
        // its last follower and are not written back.
        PlantLanes x;
        // The previous step's velocity and command for the next step's d = p'' - U, copied
        // block by block for the same reason as the measurements (stage_measure).
        s.v_prev.middleCols(b, len) = w.v_true.middleCols(b, len);
        s.U_prev.middleCols(b, len) = s.U_applied.middleCols(b, len);
        for (long g = b; g < b + len; g += kPlantLanes) {
            const int used = int(std::min<long>(kPlantLanes, b + len - g));
            for (int l = 0; l < kPlantLanes; ++l) {
                const long i = g + std::min(l, used - 1);
                const Attitude& a = w.attitude[i];
                const PlantParameters& p = m.truth[i];
                const Vec5 noise = w.noise.col(i);
                for (int q = 0; q < 3; ++q) {
                    const Vec5 d = dist[q] + noise;
                    Vec5 force;
                    switch (frame) {
                        case DisturbanceFrame::body_acceleration:
                            force = p.mass.cwiseProduct(d);
                            break;
                        case DisturbanceFrame::body_force:
                            force = d;
                            break;
                        case DisturbanceFrame::earth_acceleration:
                            force = p.mass.cwiseProduct(earth_to_body(a, d));
                            break;
                    }
                    for (int k = 0; k < 5; ++k) x.tau_dist[q][k][l] = force[k];
                }
                for (int k = 0; k < 5; ++k) {
                    x.mass[k][l] = p.mass[k];
                    x.damping[k][l] = p.damping[k];
                    x.U[k][l] = s.U_applied(k, i);
                    x.eta[k][l] = s.eta(k, i);
                    x.nu[k][l] = s.nu(k, i);
                }
                x.restoring[l] = p.restoring;
                x.c_theta[l] = a.c_theta;
                x.s_theta[l] = a.s_theta;
                x.c_psi[l] = a.c_psi;
                x.s_psi[l] = a.s_psi;
            }
            feedback_linearise(m.nominal, m.thrust_limit, x);
            // A lost follower is the bare vehicle: no thrust, and none of the lumped
            // disturbance, which the scenario defines for a vehicle under control; it coasts to
            // rest on its damping (docs/modelling.md, "A lost follower").
            if (m.any_lost) {
                for (int l = 0; l < kPlantLanes; ++l) {
                    if (!m.lost[std::size_t(g + std::min(l, used - 1))]) continue;
                    for (int k = 0; k < 5; ++k) {
                        x.tau[k][l] = 0.0;
                        for (int q = 0; q < 3; ++q) x.tau_dist[q][k][l] = 0.0;
                    }
                }
            }
            if (!current.active()) {
                rk4_step(h, x);
            } else if (double bad = 0; !rk4_step(h, current, now, x, bad)) {
                w.current_fault[std::size_t(b / kFollowerBlock)] = 1;
                w.current_fault_value[std::size_t(b / kFollowerBlock)] = bad;
            }
            for (int l = 0; l < used; ++l) {
                for (int k = 0; k < 5; ++k) {
                    w.tau(k, g + l) = x.tau[k][l];
                    s.eta(k, g + l) = x.eta[k][l];
                    s.nu(k, g + l) = x.nu[k][l];
                }
            }
        }
        // Every value the check reads is final for this step once the block's motion is.
        w.out_of_bounds[std::size_t(b / kFollowerBlock)] = !in_bounds(s, b, len);
    });
}

bool stage_check_divergence(const Model& m, WorldState& s) {
    if (s.work.input_fault) {
        s.status = RunStatus::diverged;
        s.divergence = {s.work.input_fault_time, -1, s.work.input_fault, s.work.input_fault_value};
        return true;
    }
    // A current sampled by the plant past its limit (an expression at a place or time that
    // validation did not check): the first block's, as a divergence of the input.
    for (std::size_t b = 0; b < s.work.current_fault.size(); ++b) {
        if (!s.work.current_fault[b]) continue;
        s.status = RunStatus::diverged;
        s.divergence = {s.t - m.h, -1, "current", s.work.current_fault_value[b]};
        return true;
    }
    if (std::none_of(s.work.out_of_bounds.begin(), s.work.out_of_bounds.end(),
                     [](char out) { return out != 0; })) {
        return false;
    }
    // Something is out: the first follower and quantity, in this order, is the one reported.
    const std::array<Bound, 7> bounds = dof_bounds(s);
    for (int i = 0; i < m.n; ++i) {
        auto fail = [&](const char* what, double value) {
            s.status = RunStatus::diverged;
            s.divergence = {s.t, i, what, value};
            return true;
        };
        for (int k = 0; k < 5; ++k) {
            for (const Bound& b : bounds) {
                const double x = b.x[5 * i + k];
                if (!(std::abs(x) <= b.limit)) return fail(b.what, x);
            }
        }
        if (const Fault f = pose_fault(s, i); f.what) return fail(f.what, f.value);
    }
    return false;
}

}  // namespace shoal
