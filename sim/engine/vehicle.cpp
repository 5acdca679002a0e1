#include "sim/engine/vehicle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "control/horner.hpp"
#include "sim/mission/limits.hpp"

namespace shoal {

PlantParameters preset_parameters(const std::string& preset) {
    if (preset == "formation-literature") {
        return {(Vec5() << 215, 265, 265, 80, 80).finished(),
                (Vec5() << 70, 100, 100, 50, 50).finished(), 69.42};
    }
    if (preset == "remus100") {
        return {(Vec5() << 31.87, 60.47, 60.47, 7.47, 7.45).finished(),
                (Vec5() << 1.59, 3.02, 3.02, 10.79, 7.45).finished(), 6.09};
    }
    throw std::invalid_argument("unknown vehicle preset '" + preset + "'");
}

PlantParameters nominal_parameters(const VehiclesSpec& spec) {
    if (!spec.parameters) return preset_parameters(spec.preset);
    PlantParameters p;
    for (int k = 0; k < 5; ++k) {
        p.mass(k) = spec.parameters->mass[k];
        p.damping(k) = spec.parameters->damping[k];
    }
    p.restoring = spec.parameters->restoring;
    return p;
}

PlantParameters vary_parameters(const PlantParameters& nominal, double variation,
                                std::mt19937_64& rng) {
    std::uniform_real_distribution<double> delta(-variation, variation);
    PlantParameters p = nominal;
    for (int k = 0; k < 5; ++k) p.mass(k) *= 1.0 + delta(rng);
    for (int k = 0; k < 5; ++k) p.damping(k) *= 1.0 + delta(rng);
    p.restoring *= 1.0 + delta(rng);
    return p;
}

namespace {

// cos and sin of kPlantLanes angles, within about an ulp of libm's: x = j pi/2 + r with pi/2 in
// Cody and Waite's three parts (the first times any j below 2^29 exact), Cephes' polynomials for
// sin r and cos r on [-pi/4, pi/4], and the quadrant's swap and signs by select. An angle beyond
// 1e5 rad, or not finite, goes to libm.
void lane_sincos(const PlantLane& x, PlantLane& c, PlantLane& s) {
    constexpr double kPio2[] = {1.57079625129699707031e0, 7.54978941586159635336e-8,
                                5.39030285815811905290e-15};
    const PlantLane j = (x * (2.0 / M_PI)).round();
    const PlantLane r = ((x - j * kPio2[0]) - j * kPio2[1]) - j * kPio2[2];
    const PlantLane z = r * r;
    const PlantLane sin_r =
        r + r * z *
                horner(z, {1.58962301576546568060e-10, -2.50507477628578072866e-8,
                           2.75573136213857245213e-6, -1.98412698295895385996e-4,
                           8.33333333332211858878e-3, -1.66666666666666307295e-1});
    const PlantLane cos_r = 1.0 - 0.5 * z +
                            z * z *
                                horner(z, {-1.13585365213876817300e-11, 2.08757008419747316778e-9,
                                           -2.75573141792967388112e-7, 2.48015872888517045348e-5,
                                           -1.38888888888730564116e-3, 4.16666666666665929218e-2});
    // The quadrant j mod 4: (cos, sin) = (cos r, sin r), (-sin r, cos r), (-cos r, -sin r),
    // (sin r, -cos r).
    const PlantLane q = j - 4.0 * (0.25 * j).floor();
    const auto swap = (q == 1.0) || (q == 3.0);
    c = swap.select(sin_r, cos_r);
    s = swap.select(cos_r, sin_r);
    c = ((q == 1.0) || (q == 2.0)).select(-c, c);
    s = ((q == 2.0) || (q == 3.0)).select(-s, s);
    s = (x == 0.0).select(x, s);  // sin(-0) = -0, as libm's
    if ((x.abs() <= 1e5).all()) return;
    for (int l = 0; l < kPlantLanes; ++l) {
        if (std::abs(x[l]) <= 1e5) continue;
        c[l] = std::cos(x[l]);
        s[l] = std::sin(x[l]);
    }
}

}  // namespace

Attitude::Attitude(const Vec5& eta) {
    Attitude a[kPlantLanes];
    const double theta[kPlantLanes] = {eta(3)}, psi[kPlantLanes] = {eta(4)};
    attitudes(theta, psi, 1, a);
    *this = a[0];
}

void attitudes(const double* theta, const double* psi, int count, Attitude* out) {
    PlantLane t = PlantLane::Zero(), p = PlantLane::Zero();
    for (int l = 0; l < count; ++l) {
        t[l] = theta[l];
        p[l] = psi[l];
    }
    PlantLane ct, st, cp, sp;
    lane_sincos(t, ct, st);
    lane_sincos(p, cp, sp);
    for (int l = 0; l < count; ++l) out[l] = Attitude(ct[l], st[l], cp[l], sp[l]);
}

void earth_velocities(const Mat5X& eta, const Mat5X& nu, long begin, long count, Mat5X& v,
                      Attitude* attitude) {
    for (long g = begin; g < begin + count; g += kPlantLanes) {
        const int lanes = int(std::min<long>(kPlantLanes, begin + count - g));
        double theta[kPlantLanes], psi[kPlantLanes];
        for (int l = 0; l < lanes; ++l) {
            theta[l] = eta(3, g + l);
            psi[l] = eta(4, g + l);
        }
        Attitude group[kPlantLanes];
        Attitude* a = attitude ? attitude + g : group;
        attitudes(theta, psi, lanes, a);
        for (int l = 0; l < lanes; ++l) v.col(g + l) = body_to_earth(a[l], nu.col(g + l));
    }
}

Mat5X earth_velocities(const Mat5X& eta, const Mat5X& nu) {
    Mat5X v(5, eta.cols());
    earth_velocities(eta, nu, 0, eta.cols(), v);
    return v;
}

namespace {

// The model's formulas, written once over the number type T: double for one follower, PlantLane
// for kPlantLanes of them side by side. Each lane of a PlantLane expression does exactly the
// operations, in the same order, that the double one does, so both forms give the same bits.
template <class T>
T filled(double v) {
    if constexpr (std::is_same_v<T, double>) {
        return v;
    } else {
        return T::Constant(v);
    }
}

template <class T>
struct Turn {
    T c_theta, s_theta, c_psi, s_psi;
};

Turn<double> turn_of(const Attitude& a) {
    return {a.c_theta, a.s_theta, a.c_psi, a.s_psi};
}

// cos and sin of a small angle d by their Taylor series, exact to round-off for |d| < 0.01
// (the first omitted terms are d^8/8! and d^7/7!, below 1e-20); larger turns use libm.
void small_sincos(double d, double& c, double& s) {
    if (std::abs(d) >= 0.01) {
        c = std::cos(d);
        s = std::sin(d);
        return;
    }
    const double d2 = d * d;
    c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
    s = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
}

// The same, lane by lane: the series in every lane, then libm in the (rare) lanes that turn by
// 0.01 rad or more.
void small_sincos(const PlantLane& d, PlantLane& c, PlantLane& s) {
    const PlantLane d2 = d * d;
    c = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0));
    s = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
    if ((d.abs() < 0.01).all()) return;
    for (int l = 0; l < kPlantLanes; ++l) {
        if (std::abs(d[l]) < 0.01) continue;
        c[l] = std::cos(d[l]);
        s[l] = std::sin(d[l]);
    }
}

// The attitude after turning by (d_theta, d_psi), by angle addition.
template <class T>
Turn<T> turned(const Turn<T>& a, const T& d_theta, const T& d_psi) {
    T ct, st, cp, sp;
    small_sincos(d_theta, ct, st);
    small_sincos(d_psi, cp, sp);
    return {a.c_theta * ct - a.s_theta * st, a.s_theta * ct + a.c_theta * st,
            a.c_psi * cp - a.s_psi * sp, a.s_psi * cp + a.c_psi * sp};
}

// J(eta) nu.
template <class T>
void body_to_earth(const Turn<T>& a, const T* nu, T* x) {
    const T &u = nu[0], &v = nu[1], &w = nu[2];
    x[0] = a.c_psi * a.c_theta * u - a.s_psi * v + a.c_psi * a.s_theta * w;
    x[1] = a.s_psi * a.c_theta * u + a.c_psi * v + a.s_psi * a.s_theta * w;
    x[2] = -a.s_theta * u + a.c_theta * w;
    x[3] = nu[3];
    x[4] = nu[4] / a.c_theta;
}

// C(nu) nu, from the masses m11, m22, m33 (the follower's own, or the nominal model's for all).
template <class M, class T>
void coriolis_times(const M* mass, const T* nu, T* c) {
    const M &m11 = mass[0], &m22 = mass[1], &m33 = mass[2];
    const T &u = nu[0], &v = nu[1], &w = nu[2], &q = nu[3], &r = nu[4];
    c[0] = m33 * w * q - m22 * v * r;
    c[1] = m11 * u * r;
    c[2] = -m11 * u * q;
    c[3] = -m33 * w * u + m11 * u * w;
    c[4] = m22 * v * u - m11 * u * v;
}

// J(eta)^-1 x. The translational block is a rotation Rz(psi) Ry(theta): its inverse is its
// transpose.
template <class T>
void earth_to_body(const Turn<T>& a, const T* x, T* nu) {
    nu[0] = a.c_psi * a.c_theta * x[0] + a.s_psi * a.c_theta * x[1] - a.s_theta * x[2];
    nu[1] = -a.s_psi * x[0] + a.c_psi * x[1];
    nu[2] = a.c_psi * a.s_theta * x[0] + a.s_psi * a.s_theta * x[1] + a.c_theta * x[2];
    nu[3] = x[3];
    nu[4] = a.c_theta * x[4];
}

// J'(eta, nu) x.
template <class T>
void jacobian_rate_times(const Turn<T>& a, const T* nu, const T* x, T* y) {
    const T &theta_dot = nu[3], psi_dot = nu[4] / a.c_theta;
    const T &ct = a.c_theta, &st = a.s_theta, &cp = a.c_psi, &sp = a.s_psi;
    y[0] = (-sp * psi_dot * ct - cp * st * theta_dot) * x[0] - cp * psi_dot * x[1] +
           (-sp * psi_dot * st + cp * ct * theta_dot) * x[2];
    y[1] = (cp * psi_dot * ct - sp * st * theta_dot) * x[0] - sp * psi_dot * x[1] +
           (cp * psi_dot * st + sp * ct * theta_dot) * x[2];
    y[2] = -ct * theta_dot * x[0] - st * theta_dot * x[2];
    y[3] = filled<T>(0.0);
    y[4] = st / (ct * ct) * theta_dot * x[4];
}

// x limited to [-limit, limit]; a NaN stays NaN (and is caught as a divergence).
double clamp_to(double x, double limit) {
    return std::min(std::max(x, -limit), limit);
}
PlantLane clamp_to(const PlantLane& x, double limit) {
    const PlantLane low = (x < -limit).select(PlantLane::Constant(-limit), x);
    return (limit < low).select(PlantLane::Constant(limit), low);
}

// tau = M^ J^-1 (U - J' nu) + C^ nu + D^ nu + g^ with the nominal model, optionally saturated.
template <class T>
void feedback_linearise(const PlantParameters& nominal, const Turn<T>& a, const T* nu, const T* U,
                        const std::optional<Vec5>& thrust_limit, T* tau) {
    T rate[5], cmd[5], nu_dot_cmd[5], c[5];
    jacobian_rate_times(a, nu, nu, rate);
    for (int k = 0; k < 5; ++k) cmd[k] = U[k] - rate[k];
    earth_to_body(a, cmd, nu_dot_cmd);
    coriolis_times(nominal.mass.data(), nu, c);
    for (int k = 0; k < 5; ++k) {
        // g^ is zero but for pitch; adding the zero keeps the sign of a zero sum as before.
        const T g = k == 3 ? T(nominal.restoring * a.s_theta) : filled<T>(0.0);
        tau[k] = nominal.mass[k] * nu_dot_cmd[k] + c[k] + nominal.damping[k] * nu[k] + g;
        if (thrust_limit) tau[k] = clamp_to(tau[k], (*thrust_limit)[k]);
    }
}

// The plant's parameters and its inputs over one step, for either number type.
template <class T>
struct StepInputs {
    const T *mass, *damping, &restoring, *tau;
    const T* dist[3];
};

// eta' = J(eta) nu and nu' = M^-1 (tau + tau_dist - C(nu) nu - D nu - g(eta)); g has only its
// pitch entry W_GML sin(theta).
template <class T>
void derivative(const StepInputs<T>& in, const Turn<T>& a, const T* nu, const T* dist, T* de,
                T* dn) {
    body_to_earth(a, nu, de);
    T c[5];
    coriolis_times(in.mass, nu, c);
    for (int k = 0; k < 5; ++k) {
        T f = in.tau[k] + dist[k] - c[k] - in.damping[k] * nu[k];
        if (k == 3) f = f - in.restoring * a.s_theta;
        dn[k] = f / in.mass[k];
    }
}

template <class T>
void rk4(const StepInputs<T>& in, double h, const Turn<T>& a1, T* eta, T* nu) {
    T k1e[5], k1n[5], k2e[5], k2n[5], k3e[5], k3n[5], k4e[5], k4n[5], n[5];
    derivative(in, a1, nu, in.dist[0], k1e, k1n);
    for (int k = 0; k < 5; ++k) n[k] = nu[k] + 0.5 * h * k1n[k];
    derivative(in, turned<T>(a1, 0.5 * h * k1e[3], 0.5 * h * k1e[4]), n, in.dist[1], k2e, k2n);
    for (int k = 0; k < 5; ++k) n[k] = nu[k] + 0.5 * h * k2n[k];
    derivative(in, turned<T>(a1, 0.5 * h * k2e[3], 0.5 * h * k2e[4]), n, in.dist[1], k3e, k3n);
    for (int k = 0; k < 5; ++k) n[k] = nu[k] + h * k3n[k];
    derivative(in, turned<T>(a1, h * k3e[3], h * k3e[4]), n, in.dist[2], k4e, k4n);
    for (int k = 0; k < 5; ++k) {
        eta[k] += h / 6.0 * (k1e[k] + 2.0 * k2e[k] + 2.0 * k3e[k] + k4e[k]);
        nu[k] += h / 6.0 * (k1n[k] + 2.0 * k2n[k] + 2.0 * k3n[k] + k4n[k]);
    }
}

// RK4 in a current: (eta, nu_r) integrated, the current sampled at each stage's time and place by
// `sample(when, eta, v_c)`, `when` 0, 1, 2 for the step's start t, t + h/2 and t + h; the
// derivative is the still-water one of nu_r, plus v_c in eta'.
template <class T, class Sample>
void rk4_in_current(const StepInputs<T>& in, double h, const Turn<T>& a1, T* eta, T* nu,
                    Sample&& sample) {
    T vc[5], e[5], nr[5], n[5];
    T k1e[5], k1n[5], k2e[5], k2n[5], k3e[5], k3n[5], k4e[5], k4n[5];
    vc[3] = vc[4] = filled<T>(0.0);
    auto relative = [&](const Turn<T>& a, const T* velocity, T* out, double sign) {
        T body[5];
        earth_to_body(a, vc, body);
        for (int k = 0; k < 5; ++k) out[k] = velocity[k] + sign * body[k];
    };
    // A stage's derivative at the current last sampled, vc.
    auto stage = [&](const Turn<T>& a, const T* rel, const T* dist, T* de, T* dn) {
        derivative(in, a, rel, dist, de, dn);
        for (int k = 0; k < 3; ++k) de[k] = de[k] + vc[k];
    };
    // The first stage's current is the one that makes nu_r.
    sample(0, eta, vc);
    relative(a1, nu, nr, -1.0);
    stage(a1, nr, in.dist[0], k1e, k1n);
    for (int k = 0; k < 5; ++k) {
        e[k] = eta[k] + 0.5 * h * k1e[k];
        n[k] = nr[k] + 0.5 * h * k1n[k];
    }
    sample(1, e, vc);
    stage(turned<T>(a1, 0.5 * h * k1e[3], 0.5 * h * k1e[4]), n, in.dist[1], k2e, k2n);
    for (int k = 0; k < 5; ++k) {
        e[k] = eta[k] + 0.5 * h * k2e[k];
        n[k] = nr[k] + 0.5 * h * k2n[k];
    }
    sample(1, e, vc);
    stage(turned<T>(a1, 0.5 * h * k2e[3], 0.5 * h * k2e[4]), n, in.dist[1], k3e, k3n);
    for (int k = 0; k < 5; ++k) {
        e[k] = eta[k] + h * k3e[k];
        n[k] = nr[k] + h * k3n[k];
    }
    sample(2, e, vc);
    stage(turned<T>(a1, h * k3e[3], h * k3e[4]), n, in.dist[2], k4e, k4n);
    T d_theta = filled<T>(0.0), d_psi = filled<T>(0.0);
    for (int k = 0; k < 5; ++k) {
        const T de = h / 6.0 * (k1e[k] + 2.0 * k2e[k] + 2.0 * k3e[k] + k4e[k]);
        eta[k] += de;
        nr[k] += h / 6.0 * (k1n[k] + 2.0 * k2n[k] + 2.0 * k3n[k] + k4n[k]);
        if (k == 3) d_theta = de;
        if (k == 4) d_psi = de;
    }
    sample(2, eta, vc);
    relative(turned<T>(a1, d_theta, d_psi), nr, nu, 1.0);
}

}  // namespace

Vec5 body_to_earth(const Attitude& a, const Vec5& nu) {
    Vec5 x;
    body_to_earth(turn_of(a), nu.data(), x.data());
    return x;
}

Vec5 earth_to_body(const Attitude& a, const Vec5& x) {
    Vec5 nu;
    earth_to_body(turn_of(a), x.data(), nu.data());
    return nu;
}

Vec5 jacobian_rate_times(const Attitude& a, const Vec5& nu, const Vec5& x) {
    Vec5 y;
    jacobian_rate_times(turn_of(a), nu.data(), x.data(), y.data());
    return y;
}

Vec5 feedback_linearise(const PlantParameters& nominal, const Vec5& eta, const Vec5& nu,
                        const Vec5& U, const std::optional<Vec5>& thrust_limit) {
    return feedback_linearise(nominal, Attitude(eta), nu, U, thrust_limit);
}

Vec5 feedback_linearise(const PlantParameters& nominal, const Attitude& a, const Vec5& nu,
                        const Vec5& U, const std::optional<Vec5>& thrust_limit) {
    Vec5 tau;
    feedback_linearise(nominal, turn_of(a), nu.data(), U.data(), thrust_limit, tau.data());
    return tau;
}

Vec5 body_acceleration(const PlantParameters& p, const Vec5& eta, const Vec5& nu,
                       const Vec5& tau_force) {
    const Vec5 none = Vec5::Zero();
    const StepInputs<double> in{p.mass.data(),
                                p.damping.data(),
                                p.restoring,
                                tau_force.data(),
                                {none.data(), none.data(), none.data()}};
    Vec5 eta_dot, nu_dot;
    derivative(in, turn_of(Attitude(eta)), nu.data(), none.data(), eta_dot.data(), nu_dot.data());
    return nu_dot;
}

void rk4_step(const PlantParameters& p, double h, const Vec5& tau, const Vec5 tau_dist[3],
              Vec5& eta, Vec5& nu, const Attitude* start) {
    const StepInputs<double> in{p.mass.data(),
                                p.damping.data(),
                                p.restoring,
                                tau.data(),
                                {tau_dist[0].data(), tau_dist[1].data(), tau_dist[2].data()}};
    rk4(in, h, turn_of(start ? *start : Attitude(eta)), eta.data(), nu.data());
}

void feedback_linearise(const PlantParameters& nominal, const std::optional<Vec5>& thrust_limit,
                        PlantLanes& x) {
    feedback_linearise(nominal, Turn<PlantLane>{x.c_theta, x.s_theta, x.c_psi, x.s_psi}, x.nu, x.U,
                       thrust_limit, x.tau);
}

void rk4_step(double h, PlantLanes& x) {
    const StepInputs<PlantLane> in{
        x.mass, x.damping, x.restoring, x.tau, {x.tau_dist[0], x.tau_dist[1], x.tau_dist[2]}};
    rk4(in, h, Turn<PlantLane>{x.c_theta, x.s_theta, x.c_psi, x.s_psi}, x.eta, x.nu);
}

bool rk4_step(const PlantParameters& p, double h, double t, const CurrentField& current,
              const Vec5& tau, const Vec5 tau_dist[3], Vec5& eta, Vec5& nu, double& bad) {
    const StepInputs<double> in{p.mass.data(),
                                p.damping.data(),
                                p.restoring,
                                tau.data(),
                                {tau_dist[0].data(), tau_dist[1].data(), tau_dist[2].data()}};
    bool ok = true;
    const double times[3] = {t, t + 0.5 * h, t + h};
    auto sample = [&](int when, const double* pose, double* vc) {
        const Vec3 v = current(times[when], Vec3(pose[0], pose[1], pose[2]));
        for (int k = 0; k < 3; ++k) {
            vc[k] = v[k];
            if (!(std::abs(v[k]) <= kMaxCurrentSpeed) && ok) {
                ok = false;
                bad = v[k];
            }
        }
    };
    rk4_in_current(in, h, turn_of(Attitude(eta)), eta.data(), nu.data(), sample);
    return ok;
}

bool rk4_step(double h, const CurrentField& current, const CurrentField::Instant now[3],
              PlantLanes& x, double& bad) {
    const StepInputs<PlantLane> in{
        x.mass, x.damping, x.restoring, x.tau, {x.tau_dist[0], x.tau_dist[1], x.tau_dist[2]}};
    bool ok = true;
    auto sample = [&](int when, const PlantLane* pose, PlantLane* vc) {
        const double* const place[3] = {pose[0].data(), pose[1].data(), pose[2].data()};
        double* const velocity[3] = {vc[0].data(), vc[1].data(), vc[2].data()};
        current(now[when], kPlantLanes, place, velocity);
        // All lanes within the bound at once (the case of every sane current), else the first.
        if ((vc[0].abs() <= kMaxCurrentSpeed && vc[1].abs() <= kMaxCurrentSpeed &&
             vc[2].abs() <= kMaxCurrentSpeed)
                .all())
            return;
        for (int l = 0; l < kPlantLanes; ++l) {
            for (int k = 0; k < 3; ++k) {
                if (!(std::abs(vc[k][l]) <= kMaxCurrentSpeed) && ok) {
                    ok = false;
                    bad = vc[k][l];
                }
            }
        }
    };
    rk4_in_current(in, h, Turn<PlantLane>{x.c_theta, x.s_theta, x.c_psi, x.s_psi}, x.eta, x.nu,
                   sample);
    return ok;
}

double kinetic_energy(const PlantParameters& p, const Vec5& nu) {
    return 0.5 * nu.cwiseProduct(p.mass).dot(nu);
}

double restoring_potential(const PlantParameters& p, const Vec5& eta) {
    return p.restoring * (1.0 - std::cos(eta(3)));
}

}  // namespace shoal
