// The 5-DOF AUV (docs/scenario.md section 1): eta' = J(eta) nu,
// M nu' + C(nu) nu + D nu + g(eta) = tau, the on-board feedback linearisation with the nominal
// model, and one RK4 step.
#pragma once

#include <optional>
#include <random>

#include "control/types.hpp"
#include "sim/engine/current.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

struct PlantParameters {
    Vec5 mass;
    Vec5 damping;
    double restoring = 0;  // W_GML
};

PlantParameters preset_parameters(const std::string& preset);  // docs/scenario.md section 8
PlantParameters nominal_parameters(const VehiclesSpec& spec);
// Each parameter times (1 + delta), delta ~ U[-variation, variation], drawn in a fixed order.
PlantParameters vary_parameters(const PlantParameters& nominal, double variation,
                                std::mt19937_64& rng);

// cos and sin of the pitch theta and the yaw psi, which J(eta) needs. Made by attitudes(), so
// that a follower's attitude is the same bits whether it is made alone or with others.
struct Attitude {
    double c_theta, s_theta, c_psi, s_psi;
    explicit Attitude(const Vec5& eta);
    Attitude(double c_theta_, double s_theta_, double c_psi_, double s_psi_)
        : c_theta(c_theta_), s_theta(s_theta_), c_psi(c_psi_), s_psi(s_psi_) {}
    Attitude() = default;
};

inline constexpr int kPlantLanes = 8;

// The attitudes of `count` (at most kPlantLanes) vehicles at once, in vector registers.
void attitudes(const double* theta, const double* psi, int count, Attitude* out);

Vec5 body_to_earth(const Attitude& a, const Vec5& nu);                       // J(eta) nu
Vec5 earth_to_body(const Attitude& a, const Vec5& x);                        // J(eta)^-1 x
Vec5 jacobian_rate_times(const Attitude& a, const Vec5& nu, const Vec5& x);  // J'(eta, nu) x

// v = J(eta) nu for the fleet's followers [begin, begin + count), their attitudes made eight at a
// time; `attitude`, indexed by follower, keeps them when given (the plant's RK4 starts from them).
void earth_velocities(const Mat5X& eta, const Mat5X& nu, long begin, long count, Mat5X& v,
                      Attitude* attitude = nullptr);
// The same over the whole fleet.
Mat5X earth_velocities(const Mat5X& eta, const Mat5X& nu);

// tau = M^ J^-1 (U - J' nu) + C^ nu + D^ nu + g^, optionally saturated per DOF.
Vec5 feedback_linearise(const PlantParameters& nominal, const Vec5& eta, const Vec5& nu,
                        const Vec5& U, const std::optional<Vec5>& thrust_limit);
Vec5 feedback_linearise(const PlantParameters& nominal, const Attitude& a, const Vec5& nu,
                        const Vec5& U, const std::optional<Vec5>& thrust_limit);

// nu' for the true plant under the body force tau_force (thrust and disturbance): the derivative
// rk4_step integrates.
Vec5 body_acceleration(const PlantParameters& p, const Vec5& eta, const Vec5& nu,
                       const Vec5& tau_force);

// Classical RK4 over h with tau held; the disturbance force is given at t, t + h/2, t + h.
// `start`, when given, is Attitude(eta) already computed by the caller (it saves two sincos).
// An RK4 stage's attitude is the start's turned by h/2 or h times the angle rates, by angle
// addition (a few multiplies instead of two sincos).
void rk4_step(const PlantParameters& p, double h, const Vec5& tau, const Vec5 tau_dist[3],
              Vec5& eta, Vec5& nu, const Attitude* start = nullptr);

// kPlantLanes followers side by side, struct of arrays: the plant stage's form of rk4_step. Each
// lane goes through exactly the arithmetic of rk4_step (one definition, vehicle.cpp), so a
// follower's bits do not depend on the lane or the group it is in; the lanes run in vector
// registers.
using PlantLane = Eigen::Array<double, kPlantLanes, 1>;
struct PlantLanes {
    PlantLane mass[5], damping[5], restoring;  // each lane's true parameters
    PlantLane c_theta, s_theta, c_psi, s_psi;  // Attitude(eta) at the step's start
    PlantLane U[5];                            // the commanded earth-frame acceleration
    PlantLane tau[5];                          // thrust, held over the step
    PlantLane tau_dist[3][5];                  // disturbance force at t, t + h/2, t + h
    PlantLane eta[5], nu[5];                   // the state, advanced in place
};
// x.tau from x.U, x.nu and the attitude, as feedback_linearise does for one follower.
void feedback_linearise(const PlantParameters& nominal, const std::optional<Vec5>& thrust_limit,
                        PlantLanes& x);
void rk4_step(double h, PlantLanes& x);

// The same two steps in a current (docs/modelling.md, "Ocean current"): the water moves at
// v_c(t, p), sampled at each RK4 stage's time and position, and the plant is integrated in the
// relative velocity nu_r = nu - nu_c (nu_c = J(eta)^-1 [v_c, 0, 0]):
//     eta' = J(eta) nu_r + [v_c, 0, 0],   M nu_r' + C(nu_r) nu_r + D nu_r + g(eta) = tau + tau_dist
// and nu = nu_r + nu_c at the step's end. `t` is the step's start. Returns false when a sampled
// current was not finite or faster than kMaxCurrentSpeed (its value in `bad`).
bool rk4_step(const PlantParameters& p, double h, double t, const CurrentField& current,
              const Vec5& tau, const Vec5 tau_dist[3], Vec5& eta, Vec5& nu, double& bad);
// The lanes' form takes the field at the step's start, middle and end (CurrentField::at of t,
// t + h/2, t + h), taken once for all the followers.
bool rk4_step(double h, const CurrentField& current, const CurrentField::Instant now[3],
              PlantLanes& x, double& bad);

// Kinetic energy 1/2 nu' M nu, and the restoring potential W_GML (1 - cos theta).
double kinetic_energy(const PlantParameters& p, const Vec5& nu);
double restoring_potential(const PlantParameters& p, const Vec5& eta);

}  // namespace shoal
