// The ocean current (docs/modelling.md, "Ocean current"): the field's kinds, the plant in the
// relative velocity nu_r = nu - nu_c (Fossen 2021), and the world sampling it at every vehicle.
// The expected values come from the equations of motion: an unforced vehicle ends up moving with
// the water, and holding station against it takes the thrust that the damping of nu_r = -nu_c
// (and the Munk moment of C(nu_r) nu_r) asks for.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <vector>

#include "bench/fleet.hpp"
#include "sim/engine/current.hpp"
#include "sim/engine/vehicle.hpp"
#include "sim/engine/world.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/temp_dir.hpp"

namespace shoal {
namespace {

CurrentSpec uniform(double north, double east, double down) {
    CurrentSpec c;
    c.kind = CurrentKind::uniform;
    c.velocity = {north, east, down};
    return c;
}

// J(eta) nu's translational part: the vehicle's velocity over the ground.
Vec3 ground_velocity(const Vec5& eta, const Vec5& nu) {
    return body_to_earth(Attitude(eta), nu).head<3>();
}

TEST(CurrentPlant, UnforcedVehicleDriftsWithAUniformCurrent) {
    const CurrentField water(uniform(0.3, -0.2, 0.05));
    const Vec3 vc(0.3, -0.2, 0.05);
    const PlantParameters p = preset_parameters("formation-literature");
    Vec5 eta, nu;
    eta << 10, -5, 20, 0.2, 0.7;
    nu << 0.5, 0.1, 0, 0.02, -0.03;
    const Vec5 tau = Vec5::Zero();
    const Vec5 none[3] = {Vec5::Zero(), Vec5::Zero(), Vec5::Zero()};
    const double h = 0.01;
    double error_at_60 = 0, error_at_200 = 0, bad = 0;
    for (long k = 0; k < 20000; ++k) {
        ASSERT_TRUE(rk4_step(p, h, k * h, water, tau, none, eta, nu, bad));
        if (k + 1 == 6000) error_at_60 = (ground_velocity(eta, nu) - vc).norm();
    }
    error_at_200 = (ground_velocity(eta, nu) - vc).norm();
    std::printf("drift: |v - v_c| = %.3g m/s at 60 s, %.3g m/s at 200 s\n", error_at_60,
                error_at_200);
    // The slowest mode is surge, m11 / d11 = 3.1 s: 0.5 m/s relative at the start is below
    // 1e-6 m/s after about 13 time constants.
    EXPECT_LT(error_at_60, 1e-6);
    EXPECT_LT(error_at_200, 1e-12);
    EXPECT_LT(std::abs(nu(3)) + std::abs(nu(4)), 1e-12) << "the water does not turn the vehicle";
}

TEST(CurrentPlant, StationKeepingTakesTheForceTheDampingPredicts) {
    // A PD hold on the origin through the on-board feedback linearisation (true parameters, no
    // knowledge of the water): in the steady state the vehicle is still, and its thrust balances
    // the water alone. A PD leaves steady offsets: the Munk moment turns it a little (0.06 rad).
    const Vec3 vc(0.4, 0.1, 0.0);
    const CurrentField water(uniform(vc.x(), vc.y(), vc.z()));
    const PlantParameters p = preset_parameters("formation-literature");
    Vec5 eta = Vec5::Zero(), nu = Vec5::Zero(), tau = Vec5::Zero();
    const Vec5 none[3] = {Vec5::Zero(), Vec5::Zero(), Vec5::Zero()};
    const double h = 0.01, kp = 0.5, kd = 1.5;
    double bad = 0;
    for (long k = 0; k < 40000; ++k) {
        const Vec5 v = body_to_earth(Attitude(eta), nu);
        const Vec5 U = -kp * eta - kd * v;
        tau = feedback_linearise(p, eta, nu, U, std::nullopt);
        ASSERT_TRUE(rk4_step(p, h, k * h, water, tau, none, eta, nu, bad));
    }
    ASSERT_LT(body_to_earth(Attitude(eta), nu).norm(), 1e-9) << "held still";
    // At rest the water passes at nu_r = -nu_c: tau = D nu_r + C(nu_r) nu_r + g(eta).
    Vec5 vc5 = Vec5::Zero();
    vc5.head<3>() = vc;
    const Vec5 r = -earth_to_body(Attitude(eta), vc5);
    const double u = r(0), v = r(1), w = r(2);
    Vec5 expected;
    expected << p.damping(0) * u, p.damping(1) * v, p.damping(2) * w,
        (p.mass(0) - p.mass(2)) * u * w + p.restoring * std::sin(eta(3)),
        (p.mass(1) - p.mass(0)) * u * v;  // the Munk moment (m22 - m11) u_r v_r
    std::printf(
        "station keeping: psi %.4f rad, tau = [%.6f %.6f %.6f %.6f %.6f] N, N m; "
        "D nu_r + C(nu_r) nu_r + g = [%.6f %.6f %.6f %.6f %.6f]\n",
        eta(4), tau(0), tau(1), tau(2), tau(3), tau(4), expected(0), expected(1), expected(2),
        expected(3), expected(4));
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(tau(k), expected(k), 1e-6) << k;
    // The surge and sway forces are the damping's: -d11 and -d22 times the water's speed
    // along the body axes (|tau| about 28.3 N and 9.6 N here).
    EXPECT_NEAR(std::hypot(tau(0) / p.damping(0), tau(1) / p.damping(1)), vc.norm(), 1e-6);
}

TEST(CurrentPlant, StillWaterGivesTheSameStepAsWithoutCurrent) {
    // A current of zero through the current's path agrees with the still-water step (to
    // rounding: the two paths order their additions differently).
    const CurrentField zero(uniform(0, 0, 0));
    const PlantParameters p = preset_parameters("remus100");
    Vec5 eta_a, nu_a;
    eta_a << 1, 2, 3, 0.3, -0.4;
    nu_a << 1.2, -0.1, 0.05, 0.01, 0.02;
    Vec5 eta_b = eta_a, nu_b = nu_a, tau;
    tau << 3, 1, -2, 0.5, 0.1;
    const Vec5 dist[3] = {Vec5::Constant(0.1), Vec5::Constant(0.2), Vec5::Constant(0.3)};
    double bad = 0;
    for (int k = 0; k < 100; ++k) {
        rk4_step(p, 0.01, tau, dist, eta_a, nu_a);
        rk4_step(p, 0.01, k * 0.01, zero, tau, dist, eta_b, nu_b, bad);
    }
    EXPECT_LT((eta_a - eta_b).norm(), 1e-12);
    EXPECT_LT((nu_a - nu_b).norm(), 1e-12);
}

TEST(CurrentField, KindsGiveTheirVelocities) {
    const Vec3 at(10, 20, 15);
    EXPECT_TRUE(CurrentField(uniform(0.3, 0, 0)).active());
    EXPECT_FALSE(CurrentField(CurrentSpec{}).active());
    EXPECT_EQ(CurrentField(uniform(0.3, -0.1, 0))(5.0, at), Vec3(0.3, -0.1, 0));

    CurrentSpec profile;
    profile.kind = CurrentKind::profile;
    profile.profile = {{0.0, {0.4, 0, 0}}, {20.0, {0.0, 0.2, 0}}, {50.0, {0, 0, 0}}};
    const CurrentField shear(profile);
    EXPECT_LT((shear(0, Vec3(0, 0, 15)) - Vec3(0.1, 0.15, 0)).norm(), 1e-15);
    EXPECT_EQ(shear(0, Vec3(0, 0, -3)), Vec3(0.4, 0, 0)) << "held above the first depth";
    EXPECT_EQ(shear(0, Vec3(0, 0, 80)), Vec3(0, 0, 0)) << "held below the last";

    CurrentSpec tide = profile;
    tide.tidal_amplitude = 0.3;
    tide.tidal_period = 1000;
    tide.tidal_direction = M_PI / 2;  // flooding east
    const CurrentField tidal(tide);
    const Vec3 quarter = tidal(250, Vec3(0, 0, 15)) - shear(250, Vec3(0, 0, 15));
    EXPECT_LT((quarter - Vec3(0, 0.3, 0)).norm(), 1e-12);

    CurrentSpec gradient = uniform(0.1, 0, 0);
    gradient.kind = CurrentKind::gradient;
    gradient.origin = {10, 0, 0};
    gradient.dv_dz = {-0.01, 0, 0};
    gradient.dv_dy = {0, 0.002, 0};
    EXPECT_LT((CurrentField(gradient)(0, at) - Vec3(0.1 - 0.15, 0.04, 0)).norm(), 1e-15);

    CurrentSpec expr;
    expr.kind = CurrentKind::expression;
    expr.north = "0.1*sin(t) + 0.001*x";
    expr.east = "-0.002*z";
    expr.down = "y/1000";
    EXPECT_LT((CurrentField(expr)(2.0, at) - Vec3(0.1 * std::sin(2.0) + 0.01, -0.03, 0.02)).norm(),
              1e-15);

    CurrentSpec grid;
    grid.kind = CurrentKind::grid;
    grid.grid.t = {0, 100};
    grid.grid.x = {0};
    grid.grid.y = {0};
    grid.grid.z = {0, 10};
    grid.grid.velocity = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {1, 2, 0}};
    const CurrentField gridded(grid);
    EXPECT_LT((gridded(25, Vec3(5, 5, 5)) - Vec3(0.5, 0.5, 0)).norm(), 1e-15);
    EXPECT_LT((gridded(500, Vec3(0, 0, 99)) - Vec3(1, 2, 0)).norm(), 1e-15) << "held";
}

// The plant samples eight places at one time at once; each must get the bits that the field at
// that one place gives (the tide added the same way, the profile's layers read the same way).
TEST(CurrentField, ManyPlacesAtOnceGiveEachPlacesOwnBits) {
    CurrentSpec profile;
    profile.kind = CurrentKind::profile;
    profile.profile = {{0.0, {0.07, 0.07, 0}}, {20.0, {0.0, 0.2, 0.01}}, {30.0, {-0.07, -0.07, 0}}};
    // Two layers take the lanes' own loop (one interval for all places), more take layered.
    CurrentSpec two_layers = profile;
    two_layers.profile = {{5.0, {0.07, -0.0, 0}}, {25.0, {-0.07, 0.02, -0.01}}};
    CurrentSpec gradient = uniform(0.1, 0, 0);
    gradient.kind = CurrentKind::gradient;
    gradient.dv_dz = {-0.01, 0, 0.003};
    std::vector<CurrentSpec> specs = {uniform(0.3, -0.1, 0.02), profile, two_layers, gradient};
    for (std::size_t k = 0, kinds = specs.size(); k < kinds; ++k) {
        CurrentSpec tide = specs[k];
        tide.tidal_amplitude = 0.3;
        tide.tidal_period = 44714.16;
        tide.tidal_phase = 1.2;
        tide.tidal_direction = 0.7;
        specs.push_back(tide);
    }
    constexpr int kPlaces = 8;
    double x[kPlaces], y[kPlaces], z[kPlaces], vn[kPlaces], ve[kPlaces], vd[kPlaces];
    for (int l = 0; l < kPlaces; ++l) {
        x[l] = 10.0 * l - 31.7;
        y[l] = 3.3 * l;
        z[l] = 4.7 * l - 2.0;  // above the first layer, between each pair, below the last
    }
    const double* const place[3] = {x, y, z};
    double* const v[3] = {vn, ve, vd};
    for (const CurrentSpec& spec : specs) {
        const CurrentField water(spec);
        for (double t : {0.0, 0.005, 123.456, 3.0e4}) {
            water(water.at(t), kPlaces, place, v);
            for (int l = 0; l < kPlaces; ++l) {
                const Vec3 one = water(t, Vec3(x[l], y[l], z[l]));
                const Vec3 lane(vn[l], ve[l], vd[l]);
                for (int k = 0; k < 3; ++k) {  // bits, the sign of a zero included
                    EXPECT_EQ(std::bit_cast<std::uint64_t>(lane[k]),
                              std::bit_cast<std::uint64_t>(one[k]))
                        << "kind " << int(spec.kind) << ", layers " << spec.profile.size()
                        << ", tide " << spec.tidal_amplitude << ", t " << t << ", place " << l
                        << ", axis " << k;
                }
            }
        }
    }
}

TEST(CurrentMission, ReadsWritesAndRefuses) {
    const Mission base = make_paper_literal_mission();
    EXPECT_EQ(base.environment.current.kind, CurrentKind::none) << "still water by default";
    nlohmann::json j = mission_to_json(base);
    j["environment"]["current"]["kind"] = "profile";
    j["environment"]["current"]["profile"] = {{{"depth", 0}, {"velocity", {0.3, 0, 0}}},
                                              {{"depth", 30}, {"velocity", {0, 0, 0}}}};
    const Mission m = mission_from_json(j);
    ASSERT_EQ(m.environment.current.profile.size(), 2u);
    EXPECT_EQ(mission_from_json(mission_to_json(m)), m) << "round trip";

    j["environment"]["current"]["profile"][1]["depth"] = -1;
    try {
        mission_from_json(j);
        FAIL() << "depths out of order";
    } catch (const MissionError& e) {
        EXPECT_EQ(e.path(), "environment.current.profile[1].depth") << e.what();
    }
    nlohmann::json far = mission_to_json(base);
    far["environment"]["current"] = {{"kind", "uniform"}, {"velocity", {30, 0, 0}}};
    EXPECT_THROW(mission_from_json(far), MissionError) << "faster than any sea";
    nlohmann::json expr = mission_to_json(base);
    expr["environment"]["current"] = {{"kind", "expression"}, {"north", "1 +"}};
    try {
        mission_from_json(expr);
        FAIL() << "an expression that does not parse";
    } catch (const MissionError& e) {
        EXPECT_EQ(e.path(), "environment.current.north") << e.what();
    }
    // A grid file is read beside a mission file only, never for a mission given as JSON.
    nlohmann::json grid = mission_to_json(base);
    grid["environment"]["current"] = {{"kind", "grid"}, {"file", "current.csv"}};
    try {
        mission_from_json(grid);
        FAIL() << "no folder to read from";
    } catch (const MissionError& e) {
        EXPECT_EQ(e.path(), "environment.current.file") << e.what();
    }
    grid["environment"]["current"]["file"] = "../current.csv";
    EXPECT_THROW(mission_from_json(grid, "/tmp"), MissionError) << "outside the folder";
}

TEST(CurrentMission, GridIsReadFromItsCsvBesideTheMission) {
    const TempDir dir("current-grid");
    {
        std::ofstream csv(dir.path() / "current.csv");
        csv << "x,y,z,north,east,down\n";
        for (double x : {0.0, 100.0})
            for (double y : {0.0, 100.0})
                for (double z : {0.0, 50.0})
                    csv << x << ',' << y << ',' << z << ",0.2," << 0.001 * x << ",0\n";
    }
    nlohmann::json j = mission_to_json(make_paper_literal_mission());
    j["environment"]["current"] = {{"kind", "grid"}, {"file", "current.csv"}};
    const std::string path = (dir.path() / "mission.json").string();
    std::ofstream(path) << j.dump();
    const Mission m = load_mission_file(path);
    const CurrentField field(m.environment.current);
    EXPECT_LT((field(0, Vec3(50, 20, 10)) - Vec3(0.2, 0.05, 0)).norm(), 1e-15);
    // Saved, the grid travels inline: the mission reads back without its file.
    EXPECT_EQ(mission_from_json(mission_to_json(m)), m);

    std::ofstream(dir.path() / "current.csv") << "x,y,z,north,east,down\n0,0,0,1,2\n";
    try {
        load_mission_file(path);
        FAIL() << "a short row";
    } catch (const MissionError& e) {
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    }
}

// The world samples the current at each follower: the same bits for any thread count (the
// expression's parsers are per thread), and the samples log it.
TEST(CurrentWorld, ThreadsGiveOneHashAndSamplesLogTheCurrent) {
    Mission fleet = make_ring_fleet(150, 10, 8.0);
    fleet.time.end = 4.0;
    fleet.environment.current.kind = CurrentKind::expression;
    fleet.environment.current.north = "0.2 + 0.001*y";
    fleet.environment.current.east = "0.05*sin(0.1*t) - 0.002*z";
    std::uint64_t hashes[3];
    for (int threads : {1, 2, 3}) {
        const auto model = make_model(fleet, threads);
        WorldState s = make_world(*model);
        while (s.status == RunStatus::running) step(*model, s);
        ASSERT_EQ(s.status, RunStatus::finished) << s.divergence.describe(*model);
        hashes[threads - 1] = state_hash(s);
        const Vec3 at = s.sample.eta.col(7).head<3>();
        EXPECT_NEAR(s.sample.current(0, 7), 0.2 + 0.001 * at.y(), 1e-15);
    }
    EXPECT_EQ(hashes[0], hashes[1]);
    EXPECT_EQ(hashes[0], hashes[2]);
}

TEST(CurrentWorld, AnExpressionPastItsLimitEndsTheRunNamingIt) {
    Mission m = make_ring_fleet(3, 10, 8.0);
    m.environment.current.kind = CurrentKind::expression;
    m.environment.current.north = "t > 1 ? 50 : 0";
    const auto model = make_model(m);
    WorldState s = make_world(*model);
    while (s.status == RunStatus::running) step(*model, s);
    ASSERT_EQ(s.status, RunStatus::diverged);
    EXPECT_EQ(s.divergence.quantity, "current");
    EXPECT_NE(s.divergence.describe(*model).find("a current must be within"), std::string::npos);
}

}  // namespace
}  // namespace shoal
