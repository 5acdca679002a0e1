// Leader paths (docs/missions.md, "Leader paths"; docs/modelling.md): every kind's v_0 and U_0
// are the derivatives of its p_0 in all five DOF, its angles follow its direction, the spiral is
// the article's formula to the bit, bad paths are refused at their JSON path, and a formation
// follows a lawnmower about as closely as the spiral.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

#include "sim/engine/leader.hpp"
#include "sim/engine/world.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/report/metrics.hpp"
#include "tests/support/missions.hpp"
#include "tests/support/refusal.hpp"
#include "tests/support/temp_dir.hpp"

namespace shoal {
namespace {

using nlohmann::json;

LeaderSpec waypoint_leader(PathEnd end) {
    LeaderSpec l;
    l.path.kind = PathKind::waypoints;
    l.path.waypoints = {
        {0, 0, 5, std::nullopt}, {80, 0, 5, 1.5}, {80, 60, 12, std::nullopt}, {-20, 90, 12, 0.8}};
    l.path.speed = 1.2;
    l.path.turn_radius = 12;
    l.path.end = end;
    return l;
}

LeaderSpec lawnmower_leader() {
    LeaderSpec l;
    l.path.kind = PathKind::lawnmower;
    l.path.origin = {60, 0};
    l.path.heading = std::numbers::pi / 2;
    l.path.lane_length = 150;
    l.path.lane_spacing = 30;
    l.path.lanes = 4;
    l.path.depth = 3;
    l.path.speed = 1.0;
    l.path.turn_radius = 15;
    return l;
}

struct Kind {
    std::string name;
    LeaderSpec leader;
};

std::vector<Kind> every_kind() {
    std::vector<Kind> kinds;
    kinds.push_back({"spiral", LeaderSpec{}});
    kinds.push_back({"waypoints hold", waypoint_leader(PathEnd::hold)});
    kinds.push_back({"waypoints loop", waypoint_leader(PathEnd::loop)});
    kinds.push_back({"waypoints reverse", waypoint_leader(PathEnd::reverse)});
    LeaderSpec smooth = waypoint_leader(PathEnd::hold);
    smooth.path.smoothing = 8;
    kinds.push_back({"waypoints smoothing", smooth});
    kinds.push_back({"lawnmower", lawnmower_leader()});
    LeaderSpec expr;
    expr.path.kind = PathKind::expression;
    expr.path.x = "40*sin(0.02*t) + 0.3*t";
    expr.path.y = "25*cos(0.03*t)";
    expr.path.z = "2 + 0.01*t";
    kinds.push_back({"expression", expr});
    LeaderSpec samples;
    samples.path.kind = PathKind::samples;
    for (int k = 0; k <= 40; ++k) {
        const double t = 10.0 + 5.0 * k;
        samples.path.samples.push_back(
            {t, 30 * std::cos(0.01 * t), 30 * std::sin(0.01 * t) + 0.2 * t, 1 + 0.01 * t});
    }
    kinds.push_back({"samples", samples});
    return kinds;
}

// Central differences of p_0 (for v_0) and of v_0 (for U_0), over the path and a little past
// its end; the worst absolute error of each, over all five DOF.
TEST(LeaderPath, VelocityAndAccelerationAreTheDerivativesOfThePosition) {
    constexpr double h = 1e-4;
    for (const Kind& k : every_kind()) {
        SCOPED_TRACE(k.name);
        const LeaderPath path(k.leader, 400.0);
        const double span = std::min(path.span() * 1.3 + 10, 900.0);
        double worst_v = 0, worst_U = 0, worst_heading = 0;
        for (double t = 0.0137; t < span; t += 0.0731) {
            const LeaderState a = path.at(t - h), b = path.at(t + h), l = path.at(t);
            worst_v = std::max(worst_v, ((b.p - a.p) / (2 * h) - l.v).cwiseAbs().maxCoeff());
            worst_U = std::max(worst_U, ((b.v - a.v) / (2 * h) - l.U).cwiseAbs().maxCoeff());
            // The angles follow the direction of motion while the leader moves.
            const double horizontal = std::hypot(l.v(0), l.v(1));
            if (horizontal > 0.2) {
                const double psi = std::atan2(l.v(1), l.v(0));
                const double theta = -std::atan2(l.v(2), horizontal);
                worst_heading = std::max(
                    {worst_heading, std::abs(std::remainder(l.p(4) - psi, 2 * std::numbers::pi)),
                     std::abs(l.p(3) - theta)});
            }
        }
        std::printf("%-20s worst |v_0 - dp_0/dt| %.3g, |U_0 - dv_0/dt| %.3g, heading %.3g rad\n",
                    k.name.c_str(), worst_v, worst_U, worst_heading);
        EXPECT_LT(worst_v, 1e-6);
        EXPECT_LT(worst_U, 1e-6);
        EXPECT_LT(worst_heading, 0.05);
    }
}

// The article's spiral keeps its doubles: the formula of docs/scenario.md section 1, as written.
TEST(LeaderPath, TheSpiralIsTheArticlesFormulaToTheBit) {
    LeaderSpec s;
    s.radius = 60.0;
    s.omega = 0.002 * std::numbers::pi;
    s.climb = 0.03;
    const LeaderPath path(s, 800.0);
    for (double t = 0; t <= 800.0; t += 0.37) {
        const double R = s.radius, w = s.omega, c = s.climb;
        const LeaderState l = path.at(t);
        EXPECT_EQ(l.p(0), R * std::cos(w * t));
        EXPECT_EQ(l.p(1), R * std::sin(w * t));
        EXPECT_EQ(l.p(2), c * t);
        EXPECT_EQ(l.p(3), -std::atan(c / (R * w)));
        EXPECT_EQ(l.p(4), w * t + M_PI / 2.0);
        EXPECT_EQ(l.v(0), -R * w * std::sin(w * t));
        EXPECT_EQ(l.U(1), -R * w * w * std::sin(w * t));
    }
}

// A route flies its waypoints: straight legs exactly (the spline reproduces them), arcs within
// a step^2 / 4 of their acceleration; hold stops at the last, loop and reverse come back.
TEST(LeaderPath, RoutesPassTheirWaypointsAndEndAsAsked) {
    const LeaderPath hold(waypoint_leader(PathEnd::hold), 0.0);
    const LeaderState start = hold.at(0.0);
    EXPECT_NEAR(start.p(0), 0.0, 1e-9);
    EXPECT_NEAR(start.v(0), 1.2, 1e-9);  // the cruise speed, along the first leg
    EXPECT_NEAR(start.p(4), 0.0, 1e-9);
    const LeaderState end = hold.at(hold.span() + 50);
    EXPECT_NEAR(end.p(0), -20.0, 1e-6);
    EXPECT_NEAR(end.p(1), 90.0, 1e-6);
    EXPECT_LT(end.v.norm(), 1e-9);
    EXPECT_LT(end.U.norm(), 1e-9);

    const LeaderPath loop(waypoint_leader(PathEnd::loop), 0.0);
    for (const double t : {3.0, 77.0, 190.0}) {
        const LeaderState a = loop.at(t), b = loop.at(t + loop.span());
        EXPECT_NEAR((a.p.head<4>() - b.p.head<4>()).norm(), 0.0, 1e-6);
        EXPECT_NEAR(std::abs(b.p(4) - a.p(4)), 2 * std::numbers::pi, 1e-6);  // one turn more
    }
    // Out and back, with a turnaround at either end that turns left by half a turn.
    const LeaderPath reverse(waypoint_leader(PathEnd::reverse), 0.0);
    for (const double t : {3.0, 150.0}) {
        const LeaderState a = reverse.at(t), b = reverse.at(t + reverse.span());
        EXPECT_NEAR((a.p.head<4>() - b.p.head<4>()).norm(), 0.0, 1e-6);
        EXPECT_NEAR(b.p(4) - a.p(4), 2 * std::numbers::pi, 1e-6);
    }
    // Halfway round it flies the legs back: through waypoints[2] the other way.
    bool back_through = false;
    for (double t = reverse.span() / 2; t < reverse.span(); t += 0.5) {
        const LeaderState l = reverse.at(t);
        if (std::hypot(l.p(0) - 80, l.p(1) - 30) < 0.5 && l.v(1) < -0.5) back_through = true;
    }
    EXPECT_TRUE(back_through);
}

// lawnmower-8's route laid by hand (lanes along +x, 60 m apart, quarter turns of 25 m), flown
// at 2 m/s: the spline stays within a step^2 v^2 / (4 r) of it, a little more where an arc meets
// a lane (the acceleration's step is rounded there).
Eigen::Vector3d laid_lawnmower(double s) {
    const double L = 400, w = 60, r = 25, depth = 10;
    const double quarter = M_PI * r / 2, crossing = w - 2 * r;
    for (int j = 0;; ++j) {
        const double lane = L - (j == 0 ? r : 2 * r);
        const double x0 = j == 0 ? 0 : (j % 2 == 1 ? L - r : r), dir = j % 2 == 0 ? 1 : -1;
        if (s <= lane || j == 5) return {x0 + dir * s, w * j, depth};
        s -= lane;
        const double xe = j % 2 == 0 ? L - r : r;  // where the lane's straight part ends
        const auto arc = [&](double cx, double cy, double a0, double turn, double u) {
            const double a = a0 + turn * u / r;
            return Eigen::Vector3d(cx + r * std::cos(a), cy + r * std::sin(a), depth);
        };
        const double side = j % 2 == 0 ? 1 : -1;  // turning left on even lanes, right on odd
        if (s <= quarter) return arc(xe, w * j + r, -M_PI / 2, side, s);
        s -= quarter;
        if (s <= crossing) return {xe + dir * r, w * j + r + s, depth};
        s -= crossing;
        if (s <= quarter) return arc(xe, w * (j + 1) - r, side > 0 ? 0 : M_PI, side, s);
        s -= quarter;
    }
}

TEST(LeaderPath, TheFlownLawnmowerKeepsToTheLaidOne) {
    const Mission m =
        load_mission_file(std::string(SHOAL_SOURCE_DIR) + "/missions/survey/lawnmower-8.json");
    const LeaderPath path(m.leader, m.time.end);
    double worst = 0, worst_t = 0;
    for (double t = 0; t < 1280; t += 0.05) {  // up to the stop
        const double e = (path.at(t).p.head<3>() - laid_lawnmower(2.0 * t)).norm();
        if (e > worst) worst = e, worst_t = t;
    }
    std::printf(
        "lawnmower-8: the flown path is within %.4g m of the laid one (worst at t = %.2f "
        "s, %s)\n",
        worst, worst_t, path.name_at(worst_t).c_str());
    EXPECT_LT(worst, 0.05);
}

TEST(LeaderPath, ThePeakAccelerationNamesItsLeg) {
    const PathPeaks lawn = LeaderPath(lawnmower_leader(), 0.0).peak_accelerations();
    std::printf(
        "lawnmower: sup |U_0| %.4g m/s^2 (dof %d) at t = %.2f s, %s; angles %.4g rad/s^2 "
        "at t = %.2f s, %s\n",
        lawn.position.value, lawn.position.dof, lawn.position.t, lawn.position.where.c_str(),
        lawn.angle.value, lawn.angle.t, lawn.angle.where.c_str());
    // A turn of radius 15 m at 1 m/s: v^2 / r, within the spline's rounding.
    EXPECT_NEAR(lawn.position.value, 1.0 / 15, 0.01);
    EXPECT_NE(lawn.position.where.find("turn"), std::string::npos) << lawn.position.where;
    const PathPeaks spiral = LeaderPath().peak_accelerations();
    EXPECT_DOUBLE_EQ(spiral.position.value, 60.0 * std::pow(0.002 * std::numbers::pi, 2));
}

// ---- refusals -------------------------------------------------------------------------------

Mission with_leader(const LeaderSpec& l) {
    Mission m = make_paper_literal_mission();
    m.leader = l;
    return m;
}

TEST(LeaderPathRefuses, WhatCannotBeFlown) {
    LeaderSpec one = waypoint_leader(PathEnd::hold);
    one.path.waypoints.resize(1);
    expect_mission_refused(with_leader(one), "leader.path.waypoints", "at least two");

    LeaderSpec slow = waypoint_leader(PathEnd::hold);
    slow.path.waypoints[1].speed = 0.0;
    expect_mission_refused(with_leader(slow), "leader.path.waypoints[1][3]", "positive");
    slow.path.waypoints[1].speed = std::nullopt;
    slow.path.speed = -1;
    expect_mission_refused(with_leader(slow), "leader.path.speed", "positive");

    LeaderSpec tight = waypoint_leader(PathEnd::hold);
    tight.path.turn_radius = 70;
    expect_mission_refused(with_leader(tight), "leader.path.waypoints[2]", "turn radius");

    LeaderSpec same = waypoint_leader(PathEnd::hold);
    same.path.waypoints[2] = same.path.waypoints[1];
    expect_mission_refused(with_leader(same), "leader.path.waypoints[2]", "same point");

    LeaderSpec lanes = lawnmower_leader();
    lanes.path.lane_spacing = 20;
    expect_mission_refused(with_leader(lanes), "leader.path.lane_spacing", "at least");

    LeaderSpec expr;
    expr.path.kind = PathKind::expression;
    expr.path.y = "sin(t";
    expect_mission_refused(with_leader(expr), "leader.path.y", "");
    expr.path.y = "sqrt(100 - t)";
    expect_mission_refused(with_leader(expr), "leader.path.y", "evaluates to");

    LeaderSpec steep;
    steep.path.kind = PathKind::expression;
    steep.path.z = "8*t";
    expect_mission_refused(with_leader(steep), "leader.path.z", "pitch");

    LeaderSpec samples;
    samples.path.kind = PathKind::samples;
    samples.path.samples = {{0, 0, 0, 0}, {2, 1, 0, 0}, {2, 2, 0, 0}};
    expect_mission_refused(with_leader(samples), "leader.path.samples[2][0]", "increase");
}

TEST(LeaderPathRefuses, JsonOfTheWrongShape) {
    json j = mission_to_json(make_paper_literal_mission());
    j["leader"]["path"] = {{"kind", "waypoints"}, {"waypoints", {{0, 0}, {1, 2, 3}}}};
    expect_json_refused(j, "leader.path.waypoints[0]", "[x, y, z]");
    j["leader"]["path"] = {{"kind", "zigzag"}};
    expect_json_refused(j, "leader.path.kind", "expected one of");
    j["leader"]["path"] = {{"kind", "samples"}, {"file", "track.csv"}};
    expect_json_refused(j, "leader.path.samples", "at least two");
}

TEST(LeaderPathFile, SamplesAreReadBesideTheMissionAndSavedInline) {
    TempDir dir("shoal-path");
    {
        std::ofstream csv(dir.path() / "track.csv");
        csv << "t,x,y,z\n# a survey track\n0,0,0,2\n10,10,0,2\n20,20,5,2\n30,30,10,2\n";
    }
    json j = mission_to_json(make_paper_literal_mission());
    j["leader"]["path"] = {{"kind", "samples"}, {"file", "track.csv"}};
    const std::string file = (dir.path() / "m.json").string();
    std::ofstream(file) << j.dump();
    const Mission m = load_mission_file(file);
    ASSERT_EQ(m.leader.path.samples.size(), 4u);
    EXPECT_EQ(m.leader.path.samples[2].y, 5.0);
    // Written back with the samples inline: the copy runs the same wherever it goes.
    EXPECT_EQ(mission_from_json(mission_to_json(m)), m);

    for (const auto& [name, keyword] :
         {std::pair{"../track.csv", "inside"}, std::pair{"/etc/passwd", "inside"},
          std::pair{"missing.csv", "missing.csv"}}) {
        j["leader"]["path"]["file"] = name;
        std::ofstream(file) << j.dump();
        expect_refused([&] { load_mission_file(file); }, "leader.path.file", keyword);
    }
    {
        std::ofstream csv(dir.path() / "bad.csv");
        csv << "0,0,0,0\n1,2,three,4\n";
    }
    j["leader"]["path"]["file"] = "bad.csv";
    std::ofstream(file) << j.dump();
    expect_refused([&] { load_mission_file(file); }, "leader.path.file", "line 2");
}

// ---- a formation on a lawnmower ------------------------------------------------------------

struct Following {
    double steady = 0;  // the report's steady formation position error, worst follower, m
    double worst = 0;   // the largest |p_i - p_0 - o_i| after the first 100 s (turns included), m
};

Following follow(const Mission& mission) {
    const auto model = make_model(mission);
    WorldState s = make_world(*model);
    MetricsAccumulator acc(*model);
    Following f;
    const double from = 100.0;  // the start's transient is over in about 25 s
    while (s.status == RunStatus::running) {
        step(*model, s);
        if (!s.sampled) continue;
        acc.add(s.sample);
        if (s.sample.t < from) continue;
        for (int i = 0; i < model->n; ++i) {
            const Vec5 o = to_vec5(mission.vehicles.followers[std::size_t(i)].offset);
            const double e =
                (s.sample.eta.col(i).head<3>() - s.sample.leader.p.head<3>() - o.head<3>()).norm();
            f.worst = std::max(f.worst, e);
        }
    }
    const RunMetrics r = acc.finish(s);
    EXPECT_EQ(r.status, RunStatus::finished) << r.divergence;
    f.steady = r.steady[kFormationPosition];
    return f;
}

// The survey missions the benchmark compares with their spiral bases differ from them in the
// leader alone (and their names).
TEST(PathMission, TheSurveyMissionsDifferFromTheirBasesInTheLeaderOnly) {
    for (const auto& [survey, base] :
         {std::pair{"survey/paper-lawnmower.json", "paper.json"},
          std::pair{"survey/fleet-1000-survey.json", "scale/fleet-1000.json"}}) {
        SCOPED_TRACE(survey);
        Mission a = shipped_mission(survey);
        const Mission b = shipped_mission(base);
        EXPECT_EQ(a.leader.path.kind, PathKind::lawnmower);
        a.leader = b.leader;
        a.name = b.name;
        a.description = b.description;
        // A generated fleet starts on the leader's start: compare the recipe, not the states.
        if (a.vehicles.fleet) a.vehicles.followers = b.vehicles.followers;
        EXPECT_EQ(mission_to_json(a), mission_to_json(b));
    }
    const Mission eight = shipped_mission("survey/lawnmower-8.json");
    EXPECT_EQ(eight.vehicles.followers.size(), 8u);
    EXPECT_EQ(eight.leader.path.lanes, 6);
    EXPECT_EQ(eight.leader.path.speed, 2.0);
}

TEST(PathMission, AFormationFollowsALawnmowerAsCloselyAsTheSpiral) {
    // The practical switches of missions/paper.json, written out in both (docs/scenario.md
    // section 9); the leader on a lawnmower at the spiral's speed.
    const Mission spiral = shipped_mission("paper.json");
    const Mission lawn = shipped_mission("survey/paper-lawnmower.json");
    const Following a = follow(spiral), b = follow(lawn);
    std::printf(
        "steady formation error: spiral %.4g m, lawnmower %.4g m; worst "
        "after 100 s: spiral %.4g m, lawnmower %.4g m\n",
        a.steady, b.steady, a.worst, b.worst);
    // Of the same order: within a factor of ten of the spiral's, and well under a metre.
    EXPECT_LT(b.steady, 10 * a.steady + 0.01);
    EXPECT_LT(b.worst, 1.0);
}

}  // namespace
}  // namespace shoal
