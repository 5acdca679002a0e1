#include "sim/vehicle.hpp"

#include <cmath>
#include <stdexcept>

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

Attitude::Attitude(const Vec5& eta)
    : c_theta(std::cos(eta(3))),
      s_theta(std::sin(eta(3))),
      c_psi(std::cos(eta(4))),
      s_psi(std::sin(eta(4))) {}

namespace {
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
}  // namespace

Attitude Attitude::turned(double d_theta, double d_psi) const {
    double ct, st, cp, sp;
    small_sincos(d_theta, ct, st);
    small_sincos(d_psi, cp, sp);
    Attitude a;
    a.c_theta = c_theta * ct - s_theta * st;
    a.s_theta = s_theta * ct + c_theta * st;
    a.c_psi = c_psi * cp - s_psi * sp;
    a.s_psi = s_psi * cp + c_psi * sp;
    return a;
}

Vec5 body_to_earth(const Attitude& a, const Vec5& nu) {
    const double u = nu(0), v = nu(1), w = nu(2);
    Vec5 x;
    x(0) = a.c_psi * a.c_theta * u - a.s_psi * v + a.c_psi * a.s_theta * w;
    x(1) = a.s_psi * a.c_theta * u + a.c_psi * v + a.s_psi * a.s_theta * w;
    x(2) = -a.s_theta * u + a.c_theta * w;
    x(3) = nu(3);
    x(4) = nu(4) / a.c_theta;
    return x;
}

Vec5 earth_to_body(const Attitude& a, const Vec5& x) {
    // The translational block is a rotation Rz(psi) Ry(theta): its inverse is its transpose.
    Vec5 nu;
    nu(0) = a.c_psi * a.c_theta * x(0) + a.s_psi * a.c_theta * x(1) - a.s_theta * x(2);
    nu(1) = -a.s_psi * x(0) + a.c_psi * x(1);
    nu(2) = a.c_psi * a.s_theta * x(0) + a.s_psi * a.s_theta * x(1) + a.c_theta * x(2);
    nu(3) = x(3);
    nu(4) = a.c_theta * x(4);
    return nu;
}

Vec5 jacobian_rate_times(const Attitude& a, const Vec5& nu, const Vec5& x) {
    const double theta_dot = nu(3), psi_dot = nu(4) / a.c_theta;
    const double ct = a.c_theta, st = a.s_theta, cp = a.c_psi, sp = a.s_psi;
    Vec5 y;
    y(0) = (-sp * psi_dot * ct - cp * st * theta_dot) * x(0) - cp * psi_dot * x(1) +
           (-sp * psi_dot * st + cp * ct * theta_dot) * x(2);
    y(1) = (cp * psi_dot * ct - sp * st * theta_dot) * x(0) - sp * psi_dot * x(1) +
           (cp * psi_dot * st + sp * ct * theta_dot) * x(2);
    y(2) = -ct * theta_dot * x(0) - st * theta_dot * x(2);
    y(3) = 0.0;
    y(4) = st / (ct * ct) * theta_dot * x(4);
    return y;
}

Vec5 coriolis_times(const PlantParameters& p, const Vec5& nu) {
    const double m11 = p.mass(0), m22 = p.mass(1), m33 = p.mass(2);
    const double u = nu(0), v = nu(1), w = nu(2), q = nu(3), r = nu(4);
    Vec5 c;
    c(0) = m33 * w * q - m22 * v * r;
    c(1) = m11 * u * r;
    c(2) = -m11 * u * q;
    c(3) = -m33 * w * u + m11 * u * w;
    c(4) = m22 * v * u - m11 * u * v;
    return c;
}

Vec5 restoring_force(const PlantParameters& p, const Attitude& a) {
    Vec5 g = Vec5::Zero();
    g(3) = p.restoring * a.s_theta;
    return g;
}

Vec5 feedback_linearise(const PlantParameters& nominal, const Vec5& eta, const Vec5& nu,
                        const Vec5& U, const std::optional<Vec5>& thrust_limit) {
    return feedback_linearise(nominal, Attitude(eta), nu, U, thrust_limit);
}

Vec5 feedback_linearise(const PlantParameters& nominal, const Attitude& a, const Vec5& nu,
                        const Vec5& U, const std::optional<Vec5>& thrust_limit) {
    const Vec5 nu_dot_cmd = earth_to_body(a, U - jacobian_rate_times(a, nu, nu));
    Vec5 tau = nominal.mass.cwiseProduct(nu_dot_cmd) + coriolis_times(nominal, nu) +
               nominal.damping.cwiseProduct(nu) + restoring_force(nominal, a);
    if (thrust_limit) tau = tau.cwiseMax(-*thrust_limit).cwiseMin(*thrust_limit);
    return tau;
}

Vec5 body_acceleration(const PlantParameters& p, const Vec5& eta, const Vec5& nu,
                       const Vec5& tau_force) {
    const Attitude a(eta);
    return (tau_force - coriolis_times(p, nu) - p.damping.cwiseProduct(nu) - restoring_force(p, a))
        .cwiseQuotient(p.mass);
}

void rk4_step(const PlantParameters& p, double h, const Vec5& tau, const Vec5 tau_dist[3],
              Vec5& eta, Vec5& nu, const Attitude* start) {
    auto deriv_at = [&](const Attitude& a, const Vec5& n, const Vec5& dist, Vec5& de, Vec5& dn) {
        de = body_to_earth(a, n);
        dn = (tau + dist - coriolis_times(p, n) - p.damping.cwiseProduct(n) - restoring_force(p, a))
                 .cwiseQuotient(p.mass);
    };
    const Attitude a1 = start ? *start : Attitude(eta);
    Vec5 k1e, k1n, k2e, k2n, k3e, k3n, k4e, k4n;
    deriv_at(a1, nu, tau_dist[0], k1e, k1n);
    deriv_at(a1.turned(0.5 * h * k1e(3), 0.5 * h * k1e(4)), nu + 0.5 * h * k1n, tau_dist[1], k2e,
             k2n);
    deriv_at(a1.turned(0.5 * h * k2e(3), 0.5 * h * k2e(4)), nu + 0.5 * h * k2n, tau_dist[1], k3e,
             k3n);
    deriv_at(a1.turned(h * k3e(3), h * k3e(4)), nu + h * k3n, tau_dist[2], k4e, k4n);
    eta += h / 6.0 * (k1e + 2.0 * k2e + 2.0 * k3e + k4e);
    nu += h / 6.0 * (k1n + 2.0 * k2n + 2.0 * k3n + k4n);
}

double kinetic_energy(const PlantParameters& p, const Vec5& nu) {
    return 0.5 * nu.cwiseProduct(p.mass).dot(nu);
}

double restoring_potential(const PlantParameters& p, const Vec5& eta) {
    return p.restoring * (1.0 - std::cos(eta(3)));
}

}  // namespace shoal
