// The 5-DOF AUV (SCENARIO.md section 1): eta' = J(eta) nu, M nu' + C(nu) nu + D nu + g(eta) = tau,
// the on-board feedback linearisation with the nominal model, and one RK4 step.
#pragma once

#include <optional>
#include <random>

#include "control/types.hpp"
#include "sim/mission.hpp"

namespace shoal {

struct PlantParameters {
    Vec5 mass;
    Vec5 damping;
    double restoring = 0;  // W_GML
};

PlantParameters preset_parameters(const std::string& preset);  // SCENARIO.md section 8
PlantParameters nominal_parameters(const VehiclesSpec& spec);
// Each parameter times (1 + delta), delta ~ U[-variation, variation], drawn in a fixed order.
PlantParameters vary_parameters(const PlantParameters& nominal, double variation,
                                std::mt19937_64& rng);

struct Attitude {
    double c_theta, s_theta, c_psi, s_psi;
    explicit Attitude(const Vec5& eta);
    // The attitude after turning by (d_theta, d_psi), by angle addition: an RK4 stage moves the
    // angles by h/2 or h times their rates, so this replaces two sincos with a few multiplies.
    Attitude turned(double d_theta, double d_psi) const;

  private:
    Attitude() = default;
};

Vec5 body_to_earth(const Attitude& a, const Vec5& nu);                       // J(eta) nu
Vec5 earth_to_body(const Attitude& a, const Vec5& x);                        // J(eta)^-1 x
Vec5 jacobian_rate_times(const Attitude& a, const Vec5& nu, const Vec5& x);  // J'(eta, nu) x
Vec5 coriolis_times(const PlantParameters& p, const Vec5& nu);               // C(nu) nu
Vec5 restoring_force(const PlantParameters& p, const Attitude& a);           // g(eta)

// tau = M^ J^-1 (U - J' nu) + C^ nu + D^ nu + g^, optionally saturated per DOF.
Vec5 feedback_linearise(const PlantParameters& nominal, const Vec5& eta, const Vec5& nu,
                        const Vec5& U, const std::optional<Vec5>& thrust_limit);
Vec5 feedback_linearise(const PlantParameters& nominal, const Attitude& a, const Vec5& nu,
                        const Vec5& U, const std::optional<Vec5>& thrust_limit);

// nu' for the true plant under thrust tau and disturbance force tau_dist.
Vec5 body_acceleration(const PlantParameters& p, const Vec5& eta, const Vec5& nu,
                       const Vec5& tau_force);

// Classical RK4 over h with tau held; the disturbance force is given at t, t + h/2, t + h.
// `start`, when given, is Attitude(eta) already computed by the caller (it saves two sincos).
void rk4_step(const PlantParameters& p, double h, const Vec5& tau, const Vec5 tau_dist[3],
              Vec5& eta, Vec5& nu, const Attitude* start = nullptr);

// Kinetic energy 1/2 nu' M nu, and the restoring potential W_GML (1 - cos theta).
double kinetic_energy(const PlantParameters& p, const Vec5& nu);
double restoring_potential(const PlantParameters& p, const Vec5& eta);

}  // namespace shoal
