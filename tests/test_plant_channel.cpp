// The simulated world's physics and plumbing (sim/): the 5-DOF AUV plant and its feedback
// linearisation, parameter presets and variation, the acoustic channel, delay models,
// disturbance profiles and the leader's spiral. Expected values come from docs/scenario.md
// sections 1, 2, 6 and 8 and from the equations of motion, not from the code's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "sim/engine/channel.hpp"
#include "sim/engine/current.hpp"
#include "sim/engine/disturbance.hpp"
#include "sim/engine/expression.hpp"
#include "sim/engine/leader.hpp"
#include "sim/engine/messages.hpp"
#include "sim/engine/model.hpp"
#include "sim/engine/vehicle.hpp"
#include "sim/mission/mission.hpp"
#include "tests/support/floats.hpp"

namespace shoal {
namespace {

// J(eta) of docs/scenario.md section 1, written out as a matrix.
Mat5 jacobian(const Vec5& eta) {
    const double ct = std::cos(eta(3)), st = std::sin(eta(3)), cp = std::cos(eta(4)),
                 sp = std::sin(eta(4));
    Mat5 J;
    J << cp * ct, -sp, cp * st, 0, 0,  //
        sp * ct, cp, sp * st, 0, 0,    //
        -st, 0, ct, 0, 0,              //
        0, 0, 0, 1, 0,                 //
        0, 0, 0, 0, 1 / ct;
    return J;
}

struct Rng {
    std::mt19937_64 gen{20250601};
    double uniform(double lo, double hi) {
        return std::uniform_real_distribution<double>(lo, hi)(gen);
    }
    Vec5 eta() {  // |theta| < 1.2, any yaw
        Vec5 e;
        e << uniform(-100, 100), uniform(-100, 100), uniform(0, 50), uniform(-1.2, 1.2),
            uniform(-4, 4);
        return e;
    }
    Vec5 vec(double scale) {
        Vec5 v;
        for (int k = 0; k < 5; ++k) v(k) = uniform(-scale, scale);
        return v;
    }
};

PlantParameters literature() {
    return preset_parameters("formation-literature");
}

// ---------------------------------------------------------------------------------------------
// Kinematics

// The attitudes are made by shoal's own vector sincos (sim/engine/vehicle.cpp): within an ulp or so
// of libm's at any angle (libm itself beyond 1e5 rad), and the same bits for a vehicle whether its
// attitude is made alone (Attitude(eta)) or in a group of eight (the measurement stage).
TEST(Kinematics, AttitudeFollowsLibmAndDoesNotDependOnItsGroup) {
    std::mt19937_64 gen(11);
    double worst = 0.0;
    for (double range : {1e-6, 0.1, 1.6, 100.0, 1e5, 1e8}) {
        std::uniform_real_distribution<double> angle(-range, range);
        for (int trial = 0; trial < 2000; ++trial) {
            double theta[kPlantLanes], psi[kPlantLanes];
            for (int l = 0; l < kPlantLanes; ++l) {
                theta[l] = angle(gen);
                psi[l] = angle(gen);
            }
            Attitude group[kPlantLanes];
            attitudes(theta, psi, kPlantLanes, group);
            for (int l = 0; l < kPlantLanes; ++l) {
                Vec5 eta = Vec5::Zero();
                eta(3) = theta[l];
                eta(4) = psi[l];
                const Attitude alone(eta);
                ASSERT_EQ(alone.c_theta, group[l].c_theta);
                ASSERT_EQ(alone.s_theta, group[l].s_theta);
                ASSERT_EQ(alone.c_psi, group[l].c_psi);
                ASSERT_EQ(alone.s_psi, group[l].s_psi);
                worst = std::max({worst, std::abs(alone.c_theta - std::cos(theta[l])),
                                  std::abs(alone.s_theta - std::sin(theta[l])),
                                  std::abs(alone.c_psi - std::cos(psi[l])),
                                  std::abs(alone.s_psi - std::sin(psi[l]))});
                if (std::abs(theta[l]) < 1e-3) {
                    EXPECT_LE(std::abs(alone.s_theta - std::sin(theta[l])),
                              3e-16 * std::abs(std::sin(theta[l])));
                }
            }
        }
    }
    EXPECT_LE(worst, 3e-16);
    const double special[kPlantLanes] = {0.0, -0.0, kInf, std::numeric_limits<double>::quiet_NaN()};
    Attitude a[kPlantLanes];
    attitudes(special, special, 4, a);
    EXPECT_EQ(a[0].c_theta, 1.0);
    EXPECT_EQ(a[0].s_theta, 0.0);
    EXPECT_TRUE(std::signbit(a[1].s_theta));
    EXPECT_TRUE(std::isnan(a[2].c_theta) && std::isnan(a[3].s_psi));
}

TEST(Kinematics, BodyToEarthIsTheJacobian) {
    Rng rng;
    for (int trial = 0; trial < 200; ++trial) {
        const Vec5 eta = rng.eta(), nu = rng.vec(2.0);
        const Attitude a(eta);
        EXPECT_LT((body_to_earth(a, nu) - jacobian(eta) * nu).norm(),
                  1e-13 * (1.0 + nu.norm() / std::cos(eta(3))));
    }
}

// The fleet's v = J(eta) nu (measurement, world start, snapshots) is each follower's own
// body_to_earth to the bit, wherever a follower falls in the groups of eight and the blocks;
// the attitudes it keeps are the followers' own.
TEST(Kinematics, FleetVelocitiesAreEachFollowersOwn) {
    Rng rng;
    const int n = 21;  // two whole groups and a tail of five
    Mat5X eta(5, n), nu(5, n);
    for (int i = 0; i < n; ++i) {
        eta.col(i) = rng.eta();
        nu.col(i) = rng.vec(2.0);
    }
    const Mat5X v = earth_velocities(eta, nu);
    Mat5X part = Mat5X::Zero(5, n);
    std::vector<Attitude> kept(static_cast<std::size_t>(n));
    earth_velocities(eta, nu, 3, 13, part, kept.data());
    for (int i = 0; i < n; ++i) {
        const Attitude a{Vec5(eta.col(i))};
        const Vec5 own = body_to_earth(a, nu.col(i));
        for (int k = 0; k < 5; ++k) ASSERT_EQ(v(k, i), own(k)) << "follower " << i;
        const bool inside = i >= 3 && i < 16;
        for (int k = 0; k < 5; ++k) ASSERT_EQ(part(k, i), inside ? own(k) : 0.0) << i;
        if (inside) {
            EXPECT_EQ(kept[i].c_theta, a.c_theta);
            EXPECT_EQ(kept[i].s_psi, a.s_psi);
        }
    }
}

TEST(Kinematics, EarthToBodyIsTheInverse) {
    Rng rng;
    for (int trial = 0; trial < 500; ++trial) {
        const Vec5 eta = rng.eta(), nu = rng.vec(2.0), x = rng.vec(2.0);
        const Attitude a(eta);
        EXPECT_LT((earth_to_body(a, body_to_earth(a, nu)) - nu).norm(), 1e-12 * (1.0 + nu.norm()));
        EXPECT_LT((body_to_earth(a, earth_to_body(a, x)) - x).norm(), 1e-12 * (1.0 + x.norm()));
    }
}

// d/dt J(eta(t)) x along eta' = J(eta) nu, by a central difference of J along that direction.
TEST(Kinematics, JacobianRateIsTheTimeDerivative) {
    Rng rng;
    const double dt = 1e-5;
    for (int trial = 0; trial < 200; ++trial) {
        const Vec5 eta = rng.eta(), nu = rng.vec(1.0), x = rng.vec(2.0);
        const Vec5 eta_dot = jacobian(eta) * nu;
        const Vec5 fd =
            ((jacobian(eta + dt * eta_dot) - jacobian(eta - dt * eta_dot)) * x) / (2.0 * dt);
        const Vec5 rate = jacobian_rate_times(Attitude(eta), nu, x);
        // Truncation ~ dt^2 |J'''|, round-off ~ eps |J x| / dt: both far below 1e-6.
        EXPECT_LT((rate - fd).norm(), 1e-6 * (fd.norm() + x.norm() * nu.norm()))
            << "trial " << trial;
    }
}

// ---------------------------------------------------------------------------------------------
// Dynamics and feedback linearisation

TEST(Plant, FeedbackLinearisationIsExactWithTrueModel) {
    Rng rng;
    for (const char* preset : {"formation-literature", "remus100"}) {
        const PlantParameters p = preset_parameters(preset);
        for (int trial = 0; trial < 300; ++trial) {
            const Vec5 eta = rng.eta(), nu = rng.vec(1.5), U = rng.vec(3.0);
            const Attitude a(eta);
            const Vec5 tau = feedback_linearise(p, eta, nu, U, std::nullopt);
            const Vec5 nu_dot = body_acceleration(p, eta, nu, tau);
            const Vec5 Jnu_dot = body_to_earth(a, nu_dot), Jdot_nu = jacobian_rate_times(a, nu, nu);
            const Vec5 p_ddot = Jnu_dot + Jdot_nu;
            const double scale =
                U.norm() + Jnu_dot.norm() + Jdot_nu.norm() + tau.cwiseQuotient(p.mass).norm();
            EXPECT_LT((p_ddot - U).norm(), 1e-9 * scale) << preset << " trial " << trial;
        }
    }
}

TEST(Plant, ThrustLimitSaturatesEachDof) {
    const PlantParameters p = literature();
    Vec5 eta, nu, U;
    eta << 0, 0, 1, 0.3, 0.5;
    nu << 0.5, 0.1, 0, 0.02, 0.01;
    U << 5.0, -5.0, 0.0, 0.0, 0.0;
    const Vec5 free = feedback_linearise(p, eta, nu, U, std::nullopt);
    const Vec5 limit = Vec5::Constant(100.0);
    const Vec5 tau = feedback_linearise(p, eta, nu, U, limit);
    for (int k = 0; k < 5; ++k) {
        EXPECT_LE(std::abs(tau(k)), 100.0);
        EXPECT_DOUBLE_EQ(tau(k), std::clamp(free(k), -100.0, 100.0));
    }
    EXPECT_GT(std::abs(free(0)), 100.0);  // the test must actually saturate something
}

// RK4 with tau = feedback_linearise(U) held over each step: the earth-frame acceleration is U up
// to the hold. Over a step the achieved acceleration A(t) drifts at K = dA/dt ~ (d/m) |nu'| +
// |nu| |nu'| + |rates| |nu'| (damping, Coriolis, J' terms) <~ 0.1 m/s^3 here, so the step's mean
// acceleration (v_{k+1} - v_k) / h = U + (h/2) K + O(h^2): < 1e-3 m/s^2 at h = 0.01.
TEST(Plant, HeldFeedbackLinearisationTracksConstantAcceleration) {
    const PlantParameters p = literature();
    const double h = 0.01;
    Vec5 eta, nu, U;
    eta << 10, -5, 2, std::numbers::pi / 12, std::numbers::pi / 6;
    nu << 0.5, 0.05, -0.02, 0.01, 0.02;
    U << 0.05, -0.04, 0.02, 0.01, -0.01;
    const Vec5 zero[3] = {Vec5::Zero(), Vec5::Zero(), Vec5::Zero()};
    Vec5 v = body_to_earth(Attitude(eta), nu);
    double worst = 0.0;
    for (int k = 0; k < 100; ++k) {
        const Vec5 tau = feedback_linearise(p, eta, nu, U, std::nullopt);
        rk4_step(p, h, tau, zero, eta, nu);
        const Vec5 v_next = body_to_earth(Attitude(eta), nu);
        worst = std::max(worst, ((v_next - v) / h - U).cwiseAbs().maxCoeff());
        v = v_next;
    }
    EXPECT_LT(worst, 1e-3);
    // Open loop (tau = 0) the same start decelerates visibly: the check above is meaningful.
    Vec5 eta0, nu0;
    eta0 << 10, -5, 2, std::numbers::pi / 12, std::numbers::pi / 6;
    nu0 << 0.5, 0.05, -0.02, 0.01, 0.02;
    const Vec5 v0 = body_to_earth(Attitude(eta0), nu0);
    rk4_step(p, h, Vec5::Zero(), zero, eta0, nu0);
    EXPECT_GT(((body_to_earth(Attitude(eta0), nu0) - v0) / h - U).cwiseAbs().maxCoeff(), 0.05);
}

// The plant stage steps kPlantLanes followers side by side (sim/engine/stage_plant.cpp). Each lane
// must give exactly what the one-follower feedback_linearise and rk4_step give for that follower,
// with its own parameters, whichever lane it is in: in the portable build bit for bit (the pins and
// the thread-count hash depend on it), with -march=native up to FMA contraction. Lane 5 pitches at
// 3 rad/s, so its RK4 turns reach 0.015 rad and take libm's sincos instead of the series; lanes 2
// and 6 saturate on the thrust limit.
TEST(Plant, LanesGiveEachFollowerItsOwnStep) {
#ifdef SHOAL_PORTABLE
    const double tolerance = 0.0;
#else
    const double tolerance = 1e-12;
#endif
    Rng rng;
    std::mt19937_64 gen(7);
    const PlantParameters nominal = literature();
    Vec5 limit;
    limit << 400, 400, 400, 200, 200;
    const double h = 0.01;
    PlantParameters truth[kPlantLanes];
    Vec5 eta[kPlantLanes], nu[kPlantLanes], U[kPlantLanes], dist[kPlantLanes][3];
    PlantLanes x;
    for (int l = 0; l < kPlantLanes; ++l) {
        truth[l] = vary_parameters(nominal, 0.2, gen);
        eta[l] = rng.eta();
        nu[l] = rng.vec(0.5);
        U[l] = rng.vec(l == 2 || l == 6 ? 5.0 : 0.2);
        if (l == 5) nu[l](3) = 3.0;
        for (auto& d : dist[l]) d = rng.vec(50.0);
        const Attitude a(eta[l]);
        for (int k = 0; k < 5; ++k) {
            x.mass[k][l] = truth[l].mass[k];
            x.damping[k][l] = truth[l].damping[k];
            x.U[k][l] = U[l][k];
            x.eta[k][l] = eta[l][k];
            x.nu[k][l] = nu[l][k];
            for (int q = 0; q < 3; ++q) x.tau_dist[q][k][l] = dist[l][q][k];
        }
        x.restoring[l] = truth[l].restoring;
        x.c_theta[l] = a.c_theta;
        x.s_theta[l] = a.s_theta;
        x.c_psi[l] = a.c_psi;
        x.s_psi[l] = a.s_psi;
    }
    feedback_linearise(nominal, limit, x);
    PlantLanes in_water = x;
    rk4_step(h, x);
    // The same lanes in a sheared, tidal current: each lane as the one-follower step in it.
    CurrentSpec spec;
    spec.kind = CurrentKind::profile;
    spec.profile = {{10.0, {0.2, -0.1, 0.0}}, {25.0, {0.0, 0.1, 0.01}}, {40.0, {-0.1, 0.0, -0.0}}};
    spec.tidal_amplitude = 0.3;
    spec.tidal_period = 600.0;
    spec.tidal_direction = 0.7;
    const CurrentField water(spec);
    const double t0 = 12.34;
    const CurrentField::Instant now[3] = {water.at(t0), water.at(t0 + 0.5 * h), water.at(t0 + h)};
    double bad = 0;
    ASSERT_TRUE(rk4_step(h, water, now, in_water, bad));
    int interpolated = 0;
    for (int l = 0; l < kPlantLanes; ++l) {
        const Vec5 tau = feedback_linearise(nominal, eta[l], nu[l], U[l], limit);
        Vec5 e = eta[l], n = nu[l];
        ASSERT_TRUE(rk4_step(truth[l], h, t0, water, tau, dist[l], e, n, bad));
        interpolated += eta[l](2) > 10.0 && eta[l](2) < 40.0;
        for (int k = 0; k < 5; ++k) {
            EXPECT_NEAR(in_water.eta[k][l], e[k], tolerance * std::abs(e[k])) << "lane " << l;
            EXPECT_NEAR(in_water.nu[k][l], n[k], tolerance * std::abs(n[k])) << "lane " << l;
        }
    }
    EXPECT_GT(interpolated, 0) << "some lanes between the layers";
    EXPECT_LT(interpolated, kPlantLanes) << "and some held beyond them";
    int saturated = 0;
    for (int l = 0; l < kPlantLanes; ++l) {
        const Vec5 tau = feedback_linearise(nominal, eta[l], nu[l], U[l], limit);
        saturated += (tau.cwiseAbs() - limit).maxCoeff() == 0.0;
        Vec5 e = eta[l], n = nu[l];
        rk4_step(truth[l], h, tau, dist[l], e, n);
        for (int k = 0; k < 5; ++k) {
            EXPECT_NEAR(x.tau[k][l], tau[k], tolerance * std::abs(tau[k])) << "lane " << l;
            EXPECT_NEAR(x.eta[k][l], e[k], tolerance * std::abs(e[k])) << "lane " << l;
            EXPECT_NEAR(x.nu[k][l], n[k], tolerance * std::abs(n[k])) << "lane " << l;
        }
        EXPECT_NE(e, eta[l]);
    }
    EXPECT_EQ(saturated, 2);
}

TEST(Plant, Rk4MatchesExactLinearSolution) {
    // Surge alone, no rates: m u' = tau - d u, exact u(t) = tau/d + (u0 - tau/d) e^(-d t / m).
    const PlantParameters p = literature();
    const double h = 0.01, tau_u = 50.0;
    Vec5 eta = Vec5::Zero(), nu = Vec5::Zero();
    nu(0) = 1.0;
    Vec5 tau = Vec5::Zero();
    tau(0) = tau_u;
    const Vec5 zero[3] = {Vec5::Zero(), Vec5::Zero(), Vec5::Zero()};
    for (int k = 0; k < 200; ++k) rk4_step(p, h, tau, zero, eta, nu);
    const double m = p.mass(0), d = p.damping(0), t = 2.0, u_inf = tau_u / d;
    const double u_exact = u_inf + (1.0 - u_inf) * std::exp(-d * t / m);
    const double x_exact = u_inf * t + (1.0 - u_inf) * m / d * (1.0 - std::exp(-d * t / m));
    // RK4 global error ~ t (h d/m)^4 / 120 ~ 1e-12 relative.
    EXPECT_NEAR(nu(0), u_exact, 1e-10);
    EXPECT_NEAR(eta(0), x_exact, 1e-10);
    EXPECT_EQ(nu.tail<4>().norm(), 0.0);
    // A disturbance force acts like thrust.
    Vec5 eta2 = Vec5::Zero(), nu2 = Vec5::Zero();
    nu2(0) = 1.0;
    const Vec5 dist[3] = {tau, tau, tau};
    for (int k = 0; k < 200; ++k) rk4_step(p, h, Vec5::Zero(), dist, eta2, nu2);
    EXPECT_NEAR(nu2(0), u_exact, 1e-10);
}

// E' = -nu^T D nu <= 0: Coriolis is skew (no work) and g(eta) derives from W (1 - cos theta).
TEST(Plant, UnforcedEnergyDecreasesMonotonically) {
    const double h = 0.01;
    const Vec5 zero[3] = {Vec5::Zero(), Vec5::Zero(), Vec5::Zero()};
    for (const bool restoring : {false, true}) {
        PlantParameters p = literature();
        if (!restoring) p.restoring = 0.0;
        ASSERT_EQ(p.restoring > 0.0, restoring);
        Vec5 eta, nu;
        eta << 0, 0, 5, 0.4, 0.3;
        nu << 1.2, -0.4, 0.3, 0.25, -0.3;
        auto energy = [&] { return kinetic_energy(p, nu) + restoring_potential(p, eta); };
        double E = energy();
        const double E0 = E;
        for (int k = 0; k < 1500; ++k) {
            rk4_step(p, h, Vec5::Zero(), zero, eta, nu);
            const double E_next = energy();
            ASSERT_LT(E_next, E) << (restoring ? "mechanical" : "kinetic")
                                 << " energy rose at step " << k;
            E = E_next;
        }
        EXPECT_LT(E, 0.5 * E0);
    }
    // The energy functions themselves.
    const PlantParameters p = literature();
    Vec5 nu;
    nu << 1, 2, 0, 0, 1;
    EXPECT_DOUBLE_EQ(kinetic_energy(p, nu), 0.5 * (215 * 1 + 265 * 4 + 80 * 1));
    Vec5 eta = Vec5::Zero();
    eta(3) = std::numbers::pi / 3;
    EXPECT_DOUBLE_EQ(restoring_potential(p, eta), 69.42 * 0.5);
}

// ---------------------------------------------------------------------------------------------
// Parameters (docs/scenario.md section 8)

void expect_parameters(const PlantParameters& p, const Vec5& mass, const Vec5& damping,
                       double restoring) {
    for (int k = 0; k < 5; ++k) {
        EXPECT_DOUBLE_EQ(p.mass(k), mass(k)) << "m" << k;
        EXPECT_DOUBLE_EQ(p.damping(k), damping(k)) << "d" << k;
    }
    EXPECT_DOUBLE_EQ(p.restoring, restoring);
}

TEST(Parameters, PresetsMatchTheTable) {
    expect_parameters(preset_parameters("formation-literature"),
                      (Vec5() << 215, 265, 265, 80, 80).finished(),
                      (Vec5() << 70, 100, 100, 50, 50).finished(), 69.42);
    expect_parameters(preset_parameters("remus100"),
                      (Vec5() << 31.87, 60.47, 60.47, 7.47, 7.45).finished(),
                      (Vec5() << 1.59, 3.02, 3.02, 10.79, 7.45).finished(), 6.09);
    EXPECT_THROW(preset_parameters("nautilus"), std::invalid_argument);
    EXPECT_THROW(preset_parameters(""), std::invalid_argument);
    // The mission default is the formation-literature set.
    VehiclesSpec spec;
    expect_parameters(nominal_parameters(spec), (Vec5() << 215, 265, 265, 80, 80).finished(),
                      (Vec5() << 70, 100, 100, 50, 50).finished(), 69.42);
    spec.parameters = VehicleParameters{{1, 2, 3, 4, 5}, {6, 7, 8, 9, 10}, 11};
    expect_parameters(nominal_parameters(spec), (Vec5() << 1, 2, 3, 4, 5).finished(),
                      (Vec5() << 6, 7, 8, 9, 10).finished(), 11);
}

TEST(Parameters, VariationIsSeededAndBounded) {
    const PlantParameters nominal = literature();
    const double variation = 0.10;
    auto draw = [&](unsigned long long seed) {
        std::mt19937_64 rng(seed);
        return vary_parameters(nominal, variation, rng);
    };
    const PlantParameters a = draw(1), b = draw(1), c = draw(2);
    for (int k = 0; k < 5; ++k) {
        EXPECT_EQ(a.mass(k), b.mass(k));
        EXPECT_EQ(a.damping(k), b.damping(k));
    }
    EXPECT_EQ(a.restoring, b.restoring);
    int differ = 0;
    for (int k = 0; k < 5; ++k) differ += (a.mass(k) != c.mass(k)) + (a.damping(k) != c.damping(k));
    differ += a.restoring != c.restoring;
    EXPECT_EQ(differ, 11);  // continuous draws: every parameter differs between seeds

    // Within +-variation of nominal, and actually varied (over many vehicles, both signs seen).
    std::mt19937_64 rng(7);
    double lo = 0.0, hi = 0.0;
    for (int vehicle = 0; vehicle < 200; ++vehicle) {
        const PlantParameters p = vary_parameters(nominal, variation, rng);
        for (int k = 0; k < 5; ++k) {
            for (const double r :
                 {p.mass(k) / nominal.mass(k) - 1.0, p.damping(k) / nominal.damping(k) - 1.0}) {
                EXPECT_LE(std::abs(r), variation + 1e-15);
                lo = std::min(lo, r);
                hi = std::max(hi, r);
            }
        }
        const double r = p.restoring / nominal.restoring - 1.0;
        EXPECT_LE(std::abs(r), variation + 1e-15);
    }
    EXPECT_LT(lo, -0.09);
    EXPECT_GT(hi, 0.09);
    // Zero variation: the nominal set.
    std::mt19937_64 rng0(3);
    expect_parameters(vary_parameters(nominal, 0.0, rng0), nominal.mass, nominal.damping,
                      nominal.restoring);
}

// ---------------------------------------------------------------------------------------------
// Channel (docs/scenario.md section 2 and section 6's fine print)

// One link, follower 0 -> follower 1 (message 2), under `delay`: the message store driven directly.
struct OneLink {
    Model m;
    Messages box;
    explicit OneLink(const std::string& delay, double loss = 0.0) {
        DelaySpec spec;
        spec.expression = delay;
        m.n = 2;
        m.h = 0.01;
        m.delays.emplace_back(spec);
        m.delay_uses_range = {0};
        LinkSet& l = m.state_links;
        l.from = {0};
        l.to = {1};
        l.sender = {0};
        l.delay = {0};
        l.loss = {loss};
        l.first = {0, 0, 1};
        l.out_first = {0, 1, 1};
        l.out_links = {0};
        l.senders = 2;
        m.leader_links.first = m.event_links.first = {0, 0, 0};
        m.leader_links.out_first = {0, 0};
        m.event_links.out_first = {0, 0, 0};
        m.event_links.senders = 2;
        box = make_messages(m);
        post_initial_messages(box);
        box.state.outbox.at(0, 0).payload[0] = -1.0;  // the t = 0 message
    }
    // Follower 0 sends `value` at step k (its sample number: sample).
    void send_at(long k, long sample, double value) {
        const Mat5X eta = Mat5X::Zero(5, 2);
        double bad_delay = 0;
        EXPECT_TRUE(prepare_sends(m, box, sample, k, k * m.h, eta, Vec5::Zero(), bad_delay));
        Message<10> msg;
        msg.t_send = msg.t_stamp = k * m.h;
        msg.sample = sample;
        msg.payload[0] = value;
        send(m, m.state_links, box.records, 2, box.state, 0, msg);
    }
    void deliver_at(long k) { deliver(m, m.state_links, box.records, 2, box.state, k, 0, 1); }
    const Message<10>& held() const { return box.state.outbox.at(0, box.state.links[0].current); }
};

TEST(Channel, ArrivalStep) {
    const double h = 0.01;
    EXPECT_EQ(arrival_step(50, 0.5, 2.0, h), 250);    // due exactly on a step: that step
    EXPECT_EQ(arrival_step(50, 0.5, 2.001, h), 251);  // just after: the next one
    EXPECT_EQ(arrival_step(50, 0.5, 1.995, h), 250);  // 249.5 rounds up
    EXPECT_EQ(arrival_step(100, 1.0, 3.0, h), 400);
    EXPECT_EQ(arrival_step(200, 2.0, 0.5, h), 250);
    // Never in the step it was sent, even with no delay at all.
    EXPECT_EQ(arrival_step(100, 1.0, 0.0, h), 101);
    EXPECT_EQ(arrival_step(0, 0.0, 0.0, h), 1);
    EXPECT_EQ(arrival_step(100, 1.0, 1e-6, h), 101);
    EXPECT_EQ(arrival_step(100, 1.0, 0.01, h), 101);
    EXPECT_EQ(arrival_step(100, 1.0, 0.0100001, h), 102);
    // Over a long run with the default delay the rule holds step by step.
    for (long k = 0; k < 80000; k += 37) {
        const double t = k * h, delay = 2.0 + std::sin(0.1 * std::numbers::pi * t);
        const long a = arrival_step(k, t, delay, h);
        EXPECT_GE(a * h, t + delay - 1e-9) << "k=" << k;
        EXPECT_LT((a - 1) * h, t + delay + 1e-9) << "k=" << k;
        EXPECT_GT(a, k);
    }
}

TEST(Channel, NewestSentWinsWhenMessagesOvertake) {
    // Sent at 1 s with a 3 s delay, then at 2 s with 0.5 s: the second overtakes the first.
    OneLink link("t < 1.5 ? 3 : 0.5");
    ASSERT_TRUE(link.box.state.links[0].usable);  // the t = 0 message is usable at once
    EXPECT_EQ(link.held().t_send, 0.0);
    for (long step = 0; step <= 400; ++step) {
        if (step == 100) link.send_at(100, 1, 1.0);
        if (step == 200) link.send_at(200, 2, 2.0);
        link.deliver_at(step);
        if (step < 250) {
            EXPECT_EQ(link.held().t_send, 0.0) << "nothing new has arrived at step " << step;
        } else {
            EXPECT_EQ(link.held().t_send, 2.0) << "step " << step;
            EXPECT_EQ(link.held().payload[0], 2.0);
        }
    }
    EXPECT_EQ(link.box.state.links[0].due, kNever) << "the overtaken message is discarded";
    // A message sent later that arrives after an older one replaces it.
    link.send_at(450, 3, 3.0);  // 0.5 s: due at step 500
    link.deliver_at(499);
    EXPECT_EQ(link.held().t_send, 2.0);
    link.deliver_at(500);
    EXPECT_EQ(link.held().t_send, 4.5);
    EXPECT_EQ(link.held().payload[0], 3.0);
}

TEST(Channel, SeveralDueInOneStepKeepNewest) {
    // Sent at 0.1, 0.3, 0.5 s, all due at 1.0 s; one at 0.9 s due at 1.1 s.
    OneLink link("t < 0.6 ? 1 - t : 0.2");
    link.send_at(10, 1, 1.0);
    link.send_at(30, 2, 3.0);
    link.send_at(50, 3, 5.0);
    link.send_at(90, 4, 9.0);
    for (long step = 0; step < 100; ++step) link.deliver_at(step);
    EXPECT_EQ(link.held().t_send, 0.0);
    link.deliver_at(100);
    EXPECT_EQ(link.held().payload[0], 5.0);
    EXPECT_EQ(link.box.state.links[0].due, 110);
    link.deliver_at(110);
    EXPECT_EQ(link.held().payload[0], 9.0);
    EXPECT_EQ(link.box.state.links[0].due, kNever);
}

TEST(Channel, MessagesAreHeldOncePerSenderWithManyInFlight) {
    // A 3 s delay and a message every 0.5 s: six or seven in flight at once, held in one ring
    // per sender that grows to what is needed and no further.
    OneLink link("3");
    for (long sample = 1; sample <= 40; ++sample) {
        for (long step = (sample - 1) * 50 + 1; step <= sample * 50; ++step) link.deliver_at(step);
        link.send_at(sample * 50, sample, double(sample));
    }
    EXPECT_EQ(link.box.state.outbox.capacity, 8);
    EXPECT_EQ(link.box.state.outbox.slots.size(), 2u * 8u);  // two senders, one ring each
    EXPECT_LE(link.box.records.capacity, 8);
    // The newest arrived: sent 3 s (six samples) before the last delivery step.
    EXPECT_EQ(link.held().payload[0], 34.0);
}

TEST(Channel, LossIsPerLinkDeterministicAndAboutTheProbability) {
    auto delivered = [](double loss) {
        OneLink link("0.01", loss);
        int got = 0;
        for (long sample = 1; sample <= 2000; ++sample) {
            link.send_at(sample * 50, sample, double(sample));
            link.deliver_at(sample * 50 + 1);
            if (link.held().payload[0] == double(sample)) ++got;
        }
        return got;
    };
    EXPECT_EQ(delivered(0.0), 2000);
    const int half = delivered(0.5);
    EXPECT_EQ(delivered(0.5), half) << "same seed, same losses";
    EXPECT_NEAR(half, 1000, 120);  // binomial(2000, 0.5): sd 22
    EXPECT_EQ(delivered(1.0), 0);
}

// ---------------------------------------------------------------------------------------------
// Delay models and expressions

TEST(Delay, Models) {
    DelaySpec constant;
    constant.model = DelaySpec::Model::constant;
    constant.value = 1.5;
    const DelayModel c(constant);
    EXPECT_DOUBLE_EQ(c(0.0, 10.0), 1.5);
    EXPECT_DOUBLE_EQ(c(123.4, 1000.0), 1.5);

    const DelayModel e{DelaySpec{}};  // default: 2 + sin(0.1 pi t)
    EXPECT_NEAR(e(5.0, 0.0), 3.0, 1e-14);
    EXPECT_NEAR(e(0.0, 0.0), 2.0, 1e-14);
    EXPECT_NEAR(e(15.0, 50.0), 1.0, 1e-14);
    EXPECT_NEAR(e(1.0, 0.0), 2.0 + std::sin(0.1 * std::numbers::pi), 1e-14);

    DelaySpec acoustic;
    acoustic.model = DelaySpec::Model::acoustic;
    acoustic.sound_speed = 1500.0;
    acoustic.processing = 0.25;
    const DelayModel a(acoustic);
    EXPECT_NEAR(a(7.0, 300.0), 300.0 / 1500.0 + 0.25, 1e-15);
    EXPECT_NEAR(a(0.0, 0.0), 0.25, 1e-15);

    DelaySpec bad;
    bad.expression = "2 + * t";
    EXPECT_THROW(DelayModel{bad}, std::invalid_argument);
}

TEST(Expression, EvaluatesAndRejects) {
    const TimeExpression x("10 - 2*cos(0.05*t) + sin(0.01*t)");
    EXPECT_NEAR(x(3.0), 10 - 2 * std::cos(0.15) + std::sin(0.03), 1e-14);
    EXPECT_EQ(x.text(), "10 - 2*cos(0.05*t) + sin(0.01*t)");
    TimeExpression moved = TimeExpression("t*t");
    EXPECT_DOUBLE_EQ(moved(3.0), 9.0);
    try {
        TimeExpression bad("2 + * t");
        ADD_FAILURE() << "accepted a malformed expression";
    } catch (const std::invalid_argument& err) {
        EXPECT_NE(std::string(err.what()).find("2 + * t"), std::string::npos) << err.what();
    }
    EXPECT_THROW(TimeExpression("sin(t"), std::invalid_argument);
    EXPECT_THROW(TimeExpression("2 * u"), std::invalid_argument);  // only t is defined
}

// ---------------------------------------------------------------------------------------------
// Disturbance profiles (article eq. 7, docs/scenario.md section 1)

TEST(Disturbance, SegmentsSwitchAfterTheirEnd) {
    DisturbanceSpec spec;
    spec.dofs[0] = {{400.0, "10 - 2*cos(0.05*t) + sin(0.01*t)"},
                    {kInf, "20 - 2*cos(0.1*t) + sin(0.1*t)"}};
    spec.dofs[3] = {{10.0, "1"}};  // ends at 10 s
    const DisturbanceProfile d(spec);
    auto first = [](double t) { return 10 - 2 * std::cos(0.05 * t) + std::sin(0.01 * t); };
    auto second = [](double t) { return 20 - 2 * std::cos(0.1 * t) + std::sin(0.1 * t); };
    EXPECT_NEAR(d(0.0)(0), first(0.0), 1e-13);
    EXPECT_NEAR(d(400.0)(0), first(400.0), 1e-13);     // (0, 400]: 400 is still the first
    EXPECT_NEAR(d(400.01)(0), second(400.01), 1e-13);  // the second from just after
    EXPECT_NEAR(d(799.0)(0), second(799.0), 1e-13);
    EXPECT_GT(std::abs(first(400.0) - second(400.0)), 1.0);  // the switch is visible
    for (double t : {0.0, 5.0, 400.0, 700.0}) {
        EXPECT_EQ(d(t)(1), 0.0);  // no segments: 0
        EXPECT_EQ(d(t)(2), 0.0);
        EXPECT_EQ(d(t)(4), 0.0);
    }
    EXPECT_EQ(d(10.0)(3), 1.0);
    EXPECT_EQ(d(10.5)(3), 0.0);  // past its last segment
    EXPECT_EQ(DisturbanceProfile()(3.0).norm(), 0.0);
}

TEST(Disturbance, PaperMissionProfile) {
    const DisturbanceProfile d(make_paper_literal_mission().disturbance);
    const double t1 = 123.0, t2 = 456.0;
    Vec5 e1, e2;
    e1 << 10 - 2 * std::cos(0.05 * t1) + std::sin(0.01 * t1), 0, 0,
        1.5 + 0.5 * std::cos(0.05 * t1) + std::sin(0.01 * t1),
        0.5 + 0.1 * std::cos(0.05 * t1) + std::sin(0.01 * t1);
    e2 << 20 - 2 * std::cos(0.1 * t2) + std::sin(0.1 * t2), 0, 0,
        5 + 0.5 * std::cos(0.1 * t2) + std::sin(0.1 * t2),
        2 + 0.1 * std::cos(0.1 * t2) + std::sin(0.1 * t2);
    EXPECT_LT((d(t1) - e1).norm(), 1e-12);
    EXPECT_LT((d(t2) - e2).norm(), 1e-12);
    DisturbanceSpec bad;
    bad.dofs[2] = {{kInf, "cos("}};
    EXPECT_THROW(DisturbanceProfile{bad}, std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Leader (docs/scenario.md section 1)

TEST(Leader, DerivativesAreConsistent) {
    const LeaderSpec spec;
    const double dt = 1e-3;
    for (double t : {0.0, 17.0, 250.0, 799.0}) {
        const LeaderState l = leader_state(spec, t);
        const LeaderState a = leader_state(spec, t + dt), b = leader_state(spec, t - dt);
        // Truncation dt^2 / 6 |p'''| (R w^3 ~ 1e-5) and round-off eps |p| / dt (~1e-11).
        EXPECT_LT(((a.p - b.p) / (2 * dt) - l.v).cwiseAbs().maxCoeff(), 1e-9) << "t=" << t;
        EXPECT_LT(((a.v - b.v) / (2 * dt) - l.U).cwiseAbs().maxCoeff(), 1e-9) << "t=" << t;
        EXPECT_NEAR(l.v.head<2>().norm(), spec.radius * spec.omega, 1e-13);
        EXPECT_NEAR(l.U.head<2>().norm(), spec.radius * spec.omega * spec.omega, 1e-15);
        EXPECT_DOUBLE_EQ(l.v(2), spec.climb);
        EXPECT_NEAR(l.p(3), -std::atan(spec.climb / (spec.radius * spec.omega)), 1e-15);
        EXPECT_NEAR(l.p(4), spec.omega * t + std::numbers::pi / 2, 1e-12);
    }
    const LeaderState l0 = leader_state(spec, 0.0);
    EXPECT_NEAR(l0.p(0), 60.0, 1e-12);
    EXPECT_NEAR(l0.p(1), 0.0, 1e-12);
    EXPECT_NEAR(l0.p(2), 0.0, 1e-12);
    // The heading points along the horizontal velocity (psi = w t + pi/2 on a counter-clockwise
    // circle).
    const LeaderState l = leader_state(spec, 100.0);
    EXPECT_NEAR(std::atan2(l.v(1), l.v(0)), std::remainder(l.p(4), 2 * std::numbers::pi), 1e-12);
}

// docs/scenario.md section 1: theta0 = -atan(c / (R w)); the mission validator accepts any R w != 0
// with |atan(c / (R w))| < 1.4, so a clockwise spiral (w < 0) is a valid mission. (Regression:
// -atan2(c, R w) gave about -3.06 rad here.)
TEST(Leader, ClockwiseSpiralPitch) {
    LeaderSpec spec;
    spec.omega = -0.002 * std::numbers::pi;
    const LeaderState l = leader_state(spec, 10.0);
    EXPECT_NEAR(l.p(3), -std::atan(spec.climb / (spec.radius * spec.omega)), 1e-15);
    EXPECT_LT(std::abs(l.p(3)), 1.4);  // the validator's pitch margin
    // The kinematics are still those of the circle.
    EXPECT_NEAR(l.v.head<2>().norm(), spec.radius * std::abs(spec.omega), 1e-13);
}

}  // namespace
}  // namespace shoal
