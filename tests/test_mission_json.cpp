// Mission files: the article's mission, canonical round trips, and every refusal's path and reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"
#include "tests/support/missions.hpp"
#include "tests/support/refusal.hpp"
#include "tests/support/temp_dir.hpp"

namespace shoal {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// ---- the article's mission ----------------------------------------------------------------

TEST(PaperLiteralMission, Validates) {
    const Mission m = make_paper_literal_mission();
    EXPECT_NO_THROW(validate_mission(m));
    EXPECT_EQ(m.name, "paper-literal");
}

TEST(PaperLiteralMission, HoldsTable2AndTopologyA) {
    const Mission m = make_paper_literal_mission();
    ASSERT_EQ(m.vehicles.followers.size(), 5u);
    EXPECT_EQ(m.vehicles.followers[2].name, "AUV3");
    EXPECT_EQ(m.vehicles.followers[1].eta[0], 110.0);
    EXPECT_EQ(m.vehicles.followers[4].eta[1], 50.0);
    EXPECT_DOUBLE_EQ(m.vehicles.followers[0].eta[3], std::numbers::pi / 6);
    EXPECT_EQ(m.vehicles.followers[0].nu[0], 0.5);
    EXPECT_EQ(m.vehicles.followers[4].offset[0], -25.0);
    EXPECT_EQ(m.vehicles.followers[4].offset[1], 25.0);

    // Ring 1-2-4-5-3-1 both ways: 10 directed edges, symmetric, leader to 1 and 2.
    int follower_links = 0;
    for (const TopologyEdge& e : m.topology.edges) {
        if (e.from == kLeaderSender) continue;
        ++follower_links;
        EXPECT_EQ(e.weight, 1.0);
        EXPECT_EQ(link_weight(m.topology, e.from, e.to), 1.0) << e.to << " " << e.from;
    }
    EXPECT_EQ(follower_links, 10);
    EXPECT_EQ(link_weight(m.topology, 1, 3), 1.0);  // a_24
    EXPECT_EQ(link_weight(m.topology, 4, 2), 1.0);  // a_53
    EXPECT_EQ(link_weight(m.topology, 0, 3), 0.0);  // a_14
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(link_weight(m.topology, i, kLeaderSender), i < 2 ? 1.0 : 0.0) << i;
    }
    EXPECT_TRUE(std::is_sorted(m.topology.edges.begin(), m.topology.edges.end(), edge_before));

    ASSERT_EQ(m.disturbance.dofs[0].size(), 2u);
    EXPECT_EQ(m.disturbance.dofs[0][0].until, 400.0);
    EXPECT_TRUE(std::isinf(m.disturbance.dofs[0][1].until));
    EXPECT_EQ(m.disturbance.dofs[3][1].expression, "5 + 0.5*cos(0.1*t) + sin(0.1*t)");
    EXPECT_TRUE(m.disturbance.dofs[1].empty());
    EXPECT_TRUE(m.disturbance.dofs[2].empty());
    EXPECT_EQ(m.disturbance.dofs[4].size(), 2u);
}

// ---- round trips --------------------------------------------------------------------------

TEST(MissionJson, RoundTripOfPaperLiteral) {
    const json once = literal_mission_json();
    EXPECT_EQ(mission_to_json(mission_from_json(once)), once);
    EXPECT_TRUE(once["disturbance"]["dofs"]["u"][1]["until"].is_null());
    EXPECT_TRUE(once["vehicles"]["parameters"].is_null());
    EXPECT_TRUE(once["controller"]["power_cap"].is_null());
}

TEST(MissionJson, RoundTripWithEveryOptionalSet) {
    Mission m = make_paper_literal_mission();
    m.seed = 18446744073709551615ull;
    m.vehicles.parameters =
        VehicleParameters{{31.87, 60.47, 60.47, 7.47, 7.45}, {1.59, 3.02, 3.02, 10.79, 7.45}, 6.09};
    m.vehicles.thrust_limit = Vec5Array{100, 100, 100, 20, 20};
    m.channel.links.push_back(
        {3, 1, DelaySpec{DelaySpec::Model::acoustic, 0, "", 1480, 0.1}, 0.25});
    m.channel.links.push_back({1, 0, std::nullopt, 0.5});
    m.channel.compensation = Compensation::predict;
    m.disturbance.frame = DisturbanceFrame::earth_acceleration;
    m.controller.power_cap = 0.1;
    m.controller.accel_limit = 3.0;
    m.controller.coupling = Coupling::local;
    m.trigger.holds = Holds::broadcast;
    m.observers.initial_estimate = InitialEstimate::leader_plan;
    m.leader.omega = 0.1 / 3.0;  // not a short decimal: the text must keep every bit

    const json once = mission_to_json(m);
    const Mission back = mission_from_json(once);
    EXPECT_EQ(mission_to_json(back), once);
    EXPECT_EQ(back.seed, 18446744073709551615ull);
    EXPECT_EQ(back.leader.omega, 0.1 / 3.0);
    ASSERT_EQ(back.channel.links.size(), 2u);
    ASSERT_TRUE(back.channel.links[0].delay.has_value());
    EXPECT_EQ(back.channel.links[0].delay->model, DelaySpec::Model::acoustic);
    EXPECT_EQ(back.channel.links[0].delay->sound_speed, 1480.0);
    EXPECT_FALSE(back.channel.links[1].delay.has_value());
    EXPECT_EQ(back.channel.links[1].loss, 0.5);
    EXPECT_EQ(back.vehicles.parameters->restoring, 6.09);
    EXPECT_EQ(once["channel"]["links"][1]["delay"], json(nullptr));
    EXPECT_EQ(once["disturbance"]["frame"], "earth-acceleration");
}

TEST(MissionJson, ShippedMissionsSurviveSaveAndReload) {
    const fs::path folder = fs::path(SHOAL_SOURCE_DIR) / "missions";
    std::vector<fs::path> files;
    if (fs::is_directory(folder)) {
        for (const auto& entry : fs::directory_iterator(folder)) {
            if (entry.path().extension() == ".json") files.push_back(entry.path());
        }
    }
    ASSERT_GE(files.size(), 3u) << "the shipped missions are missing";
    TempDir dir("shoal-mission");
    for (const auto& file : files) {
        SCOPED_TRACE(file.string());
        const Mission loaded = load_mission_file(file.string());
        const std::string copy = (dir.path() / file.filename()).string();
        save_mission_file(loaded, copy);
        EXPECT_EQ(mission_to_json(load_mission_file(copy)), mission_to_json(loaded));
    }
}

TEST(MissionJson, ShippedPaperLiteralIsTheArticle) {
    const fs::path file = fs::path(SHOAL_SOURCE_DIR) / "missions" / "paper-literal.json";
    ASSERT_TRUE(fs::exists(file));
    Mission shipped = load_mission_file(file.string());
    shipped.description.clear();  // prose only; every number and switch must match
    EXPECT_EQ(mission_to_json(shipped), literal_mission_json());
}

TEST(MissionJson, AbsentKeysKeepTheDefaults) {
    const json full = literal_mission_json();
    const json sparse = {{"vehicles", {{"followers", full["vehicles"]["followers"]}}},
                         {"topology", full["topology"]},
                         {"controller", {{"kappa1", 0.25}}}};
    const Mission m = mission_from_json(sparse);
    const Mission defaults;
    EXPECT_EQ(m.controller.kappa1, 0.25);
    EXPECT_EQ(m.controller.kappa2, defaults.controller.kappa2);
    EXPECT_EQ(m.name, "mission");
    EXPECT_EQ(m.time.end, 800.0);
    EXPECT_EQ(m.channel.delay.expression, "2 + sin(0.1*pi*t)");
    EXPECT_EQ(m.fxtdo.k3, 30.0);  // a switch of the practical scheme (docs/scenario.md section 9)
    EXPECT_TRUE(m.disturbance.dofs[0].empty());
}

TEST(MissionJson, DelayObjectNeedsOnlyItsModelsFields) {
    json j = literal_mission_json();
    j["channel"]["delay"] = {{"model", "constant"}, {"value", 1.5}};
    const Mission m = mission_from_json(j);
    EXPECT_EQ(m.channel.delay.model, DelaySpec::Model::constant);
    EXPECT_EQ(m.channel.delay.value, 1.5);
    EXPECT_EQ(m.channel.delay.sound_speed, 1500.0);
}

// ---- refusals while reading ---------------------------------------------------------------

TEST(MissionJsonRefuses, UnknownTopLevelKey) {
    json j = literal_mission_json();
    j["colour"] = "blue";
    expect_json_refused(j, "colour", "unknown key; expected one of name,");
}

TEST(MissionJsonRefuses, UnknownNestedKey) {
    json j = literal_mission_json();
    j["controller"]["kapa1"] = 0.1;
    expect_json_refused(j, "controller.kapa1", "unknown key");
    json k = literal_mission_json();
    k["channel"]["links"] = json::array({{{"to", 1}, {"from", 0}, {"lag", 1}}});
    expect_json_refused(k, "channel.links[0].lag", "expected one of to, from, delay, loss");
}

TEST(MissionJsonRefuses, WrongType) {
    json j = literal_mission_json();
    j["controller"]["kappa1"] = "0.1";
    expect_json_refused(j, "controller.kappa1", "expected a number, got a string");
    json k = literal_mission_json();
    k["trigger"]["mode"] = 1;
    expect_json_refused(k, "trigger.mode", "expected one of \"event\", \"time\", got a number");
    json l = literal_mission_json();
    l["time"] = json::array();
    expect_json_refused(l, "time", "expected an object, got an array");
    expect_json_refused(json::array(), "(file)", "expected an object");
}

TEST(MissionJsonRefuses, WrongArrayLength) {
    json j = literal_mission_json();
    j["vehicles"]["followers"][2]["eta"] = {1, 2, 3, 4};
    expect_json_refused(j, "vehicles.followers[2].eta", "got 4 elements");
    json k = literal_mission_json();
    k["vehicles"]["followers"][2]["eta"][3] = nullptr;
    expect_json_refused(k, "vehicles.followers[2].eta[3]", "expected a number, got null");
}

TEST(MissionJsonRefuses, UnknownChoice) {
    json j = literal_mission_json();
    j["channel"]["compensation"] = "guess";
    expect_json_refused(j, "channel.compensation", "\"none\", \"predict\"");
    json k = literal_mission_json();
    k["disturbance"]["frame"] = "body";
    expect_json_refused(k, "disturbance.frame", "got \"body\"");
}

TEST(MissionJsonRefuses, NonFiniteNumber) {
    // JSON text cannot hold NaN or infinity, but a document built in code can.
    json j = literal_mission_json();
    j["controller"]["kappa1"] = std::numeric_limits<double>::infinity();
    expect_json_refused(j, "controller.kappa1", "finite");
    json k = literal_mission_json();
    k["topology"]["adjacency"][1][4] = std::numeric_limits<double>::quiet_NaN();
    expect_json_refused(k, "topology.adjacency[1][4]", "finite");
}

TEST(MissionJsonRefuses, OverflowingNumberInAFile) {
    // nlohmann refuses 1e400 while parsing (out_of_range 406) rather than making it infinity.
    TempDir dir("shoal-mission");
    const std::string file = (dir.path() / "huge.json").string();
    std::ofstream(file) << R"({"controller": {"kappa1": 1e400}})";
    expect_refused([&] { load_mission_file(file); }, file, "not valid JSON");
}

TEST(MissionJsonRefuses, SeedMustBeANonNegativeInteger) {
    json j = literal_mission_json();
    j["seed"] = -1;
    expect_json_refused(j, "seed", "non-negative integer, got -1");
    j["seed"] = 1.5;
    expect_json_refused(j, "seed", "non-negative integer, got 1.5");
    j["seed"] = 7.0;
    EXPECT_EQ(mission_from_json(j).seed, 7u);
}

TEST(MissionJsonRefuses, LinkEndsMustBeIntegers) {
    json j = literal_mission_json();
    j["channel"]["links"] = json::array({{{"to", 1.5}, {"from", 0}}});
    expect_json_refused(j, "channel.links[0].to", "expected an integer, got 1.5");
    j["channel"]["links"] = json::array({{{"to", 1}, {"from", "leader"}}});
    expect_json_refused(j, "channel.links[0].from", "expected an integer, got a string");
}

TEST(MissionFile, UnreadableFile) {
    TempDir dir("shoal-mission");
    const std::string file = (dir.path() / "absent.json").string();
    expect_refused([&] { load_mission_file(file); }, file, "cannot open");
}

TEST(MissionFile, SyntaxError) {
    TempDir dir("shoal-mission");
    const std::string file = (dir.path() / "broken.json").string();
    std::ofstream(file) << R"({"name": "x",})";
    expect_refused([&] { load_mission_file(file); }, file,
                   "not valid JSON: [json.exception.parse_error");
}

TEST(MissionFile, ErrorPathsAreRelativeToTheDocument) {
    TempDir dir("shoal-mission");
    const std::string file = (dir.path() / "bad.json").string();
    json j = literal_mission_json();
    j["time"]["step"] = -0.01;
    std::ofstream(file) << j.dump();
    expect_refused([&] { load_mission_file(file); }, "time.step", "positive");
}

// ---- validation ---------------------------------------------------------------------------

TEST(MissionJsonRefuses, NonPositiveStep) {
    json j = literal_mission_json();
    j["time"]["step"] = 0;
    expect_json_refused(j, "time.step", "must be positive and at most 1 s");
    expect_json_refused(j, "time.step", "got 0");
    j["time"]["step"] = -0.01;
    expect_json_refused(j, "time.step", "must be positive");
}

TEST(MissionJsonRefuses, NonPositiveEndAndPeriod) {
    json j = literal_mission_json();
    j["time"]["end"] = 0;
    expect_json_refused(j, "time.end", "positive");
    json k = literal_mission_json();
    k["sampling"]["period"] = -0.5;
    expect_json_refused(k, "sampling.period", "positive");
}

TEST(MissionJsonRefuses, PeriodNotAWholeNumberOfSteps) {
    json j = literal_mission_json();
    j["time"]["step"] = 0.03;
    expect_json_refused(j, "sampling.period", "whole multiple of time.step");
    j["time"]["step"] = 1.0;  // T / h = 0.5
    expect_json_refused(j, "sampling.period", "whole multiple");
    j["time"]["step"] = 0.1;  // 0.5 / 0.1 = 5 within rounding
    EXPECT_NO_THROW(mission_from_json(j));
}

TEST(MissionJsonRefuses, NoFollowers) {
    json j = literal_mission_json();
    j["vehicles"]["followers"] = json::array();
    j["topology"] = {{"adjacency", json::array()}, {"leader", json::array()}};
    expect_json_refused(j, "vehicles.followers", "at least one follower is needed");
}

TEST(MissionJsonRefuses, TooManyFollowers) {
    json j = literal_mission_json();
    json followers = json::array();
    for (int i = 0; i < kMaxFollowers + 1; ++i) {
        followers.push_back({{"name", "AUV" + std::to_string(i + 1)}});
    }
    j["vehicles"]["followers"] = std::move(followers);
    expect_json_refused(j, "vehicles.followers", "at most 10000 followers");
}

TEST(MissionJsonRefuses, TopologyShape) {
    json j = literal_mission_json();
    j["topology"]["adjacency"].erase(4);
    expect_json_refused(j, "topology.adjacency", "expected 5 rows");
    json k = literal_mission_json();
    k["topology"]["adjacency"][1].erase(0);
    expect_json_refused(k, "topology.adjacency[1]", "expected 5 entries");
    json l = literal_mission_json();
    l["topology"]["leader"] = {1, 1, 0};
    expect_json_refused(l, "topology.leader", "got 3");
}

TEST(MissionJsonRefuses, NegativeWeightAndSelfLoop) {
    json j = literal_mission_json();
    j["topology"]["adjacency"][1][4] = -1;
    expect_json_refused(j, "topology.adjacency[1][4]", "non-negative, got -1");
    json k = literal_mission_json();
    k["topology"]["adjacency"][2][2] = 1;
    expect_json_refused(k, "topology.adjacency[2][2]", "a_ii must be 0");
    json l = literal_mission_json();
    l["topology"]["leader"][3] = -0.5;
    expect_json_refused(l, "topology.leader[3]", "non-negative");
}

TEST(MissionJsonRefuses, UnreachableFollowersAreNamed) {
    Mission m = make_paper_literal_mission();
    // Cut AUV3 and AUV5 off: nobody sends to them (they may still send to others).
    for (int j = kLeaderSender; j < 5; ++j) {
        set_link_weight(m.topology, 2, j, 0.0);
        set_link_weight(m.topology, 4, j, 0.0);
    }
    try {
        validate_mission(m);
        ADD_FAILURE() << "accepted";
    } catch (const MissionError& e) {
        EXPECT_EQ(e.path(), "topology");
        EXPECT_EQ(e.reason(), "followers AUV3, AUV5 are not reachable from the leader");
        EXPECT_STREQ(e.what(), "topology: followers AUV3, AUV5 are not reachable from the leader");
    }
    // Information flows j -> i when a_ij > 0: AUV5 still sends to AUV3 and AUV4, but that
    // does not make it reachable.
    Mission one = make_paper_literal_mission();
    for (int j = kLeaderSender; j < 5; ++j) set_link_weight(one.topology, 4, j, 0.0);
    expect_mission_refused(one, "topology", "follower AUV5 is not reachable");
}

TEST(MissionJsonRefuses, NegativeConstantDelay) {
    json j = literal_mission_json();
    j["channel"]["delay"] = {{"model", "constant"}, {"value", -1}};
    expect_json_refused(j, "channel.delay.value", "non-negative and at most 1000 s, got -1");
}

TEST(MissionJsonRefuses, AcousticDelayFields) {
    json j = literal_mission_json();
    j["channel"]["delay"] = {{"model", "acoustic"}, {"processing", -0.1}};
    expect_json_refused(j, "channel.delay.processing", "non-negative");
    j["channel"]["delay"] = {{"model", "acoustic"}, {"sound_speed", 0}};
    expect_json_refused(j, "channel.delay.sound_speed", "in [100, 10000] m/s");
}

TEST(MissionJsonRefuses, UnparsableDelayExpression) {
    json j = literal_mission_json();
    j["channel"]["delay"]["expression"] = "2 +* t";
    expect_json_refused(j, "channel.delay.expression", "Unexpected operator");
    j["channel"]["delay"]["expression"] = "2 + x";
    expect_json_refused(j, "channel.delay.expression", "Unexpected token \"x\"");
}

TEST(MissionJsonRefuses, UnparsableDisturbanceExpression) {
    json j = literal_mission_json();
    j["disturbance"]["dofs"]["u"][1]["expression"] = "20 - cos(";
    expect_json_refused(j, "disturbance.dofs.u[1].expression", "cannot parse \"20 - cos(\"");
}

TEST(MissionJsonRefuses, DelayExpressionNegativeAtSomeSample) {
    json j = literal_mission_json();
    // 1 - t: 1, 0.5, 0 (still allowed), then -0.5 at the fourth sample.
    j["channel"]["delay"]["expression"] = "1 - t";
    expect_json_refused(j, "channel.delay.expression", "-0.5 at t = 1.5 s");
    j["channel"]["delay"]["expression"] = "1 / (t - 2)";  // infinite at the sample t = 2
    expect_json_refused(j, "channel.delay.expression", "non-negative");
    // The constant pi is defined: 2 + sin(pi t / 10) is the default and valid.
    j["channel"]["delay"]["expression"] = "2 + sin(0.1*pi*t)";
    EXPECT_NO_THROW(mission_from_json(j));
}

TEST(MissionJsonRefuses, LossOutsideUnitInterval) {
    json j = literal_mission_json();
    j["channel"]["loss"] = 1.5;
    expect_json_refused(j, "channel.loss", "non-negative and at most 1, got 1.5");
    json k = literal_mission_json();
    k["channel"]["links"] = json::array({{{"to", 1}, {"from", 0}, {"loss", -0.1}}});
    expect_json_refused(k, "channel.links[0].loss", "[0, 1]");
}

TEST(MissionJsonRefuses, LinkEndsOutOfRange) {
    json j = literal_mission_json();
    j["channel"]["links"] = json::array({{{"to", 6}, {"from", 1}}});
    expect_json_refused(j, "channel.links[0].to", "1..5, got 6");
    j["channel"]["links"] = json::array({{{"to", 0}, {"from", 1}}});
    expect_json_refused(j, "channel.links[0].to", "got 0");
    j["channel"]["links"] = json::array({{{"to", 1}, {"from", 7}}});
    expect_json_refused(j, "channel.links[0].from", "0 (the leader)");
}

TEST(MissionJsonRefuses, LinkWithoutAnEdge) {
    json j = literal_mission_json();
    j["channel"]["links"] = json::array({{{"to", 3}, {"from", 0}}});  // a_30 = 0
    expect_json_refused(j, "channel.links[0]", "does not receive from the leader");
    j["channel"]["links"] = json::array({{{"to", 1}, {"from", 4}}});  // a_14 = 0
    expect_json_refused(j, "channel.links[0]", "follower 1 does not receive from follower 4");
}

TEST(MissionJsonRefuses, DuplicateLinkOverride) {
    json j = literal_mission_json();
    j["channel"]["links"] =
        json::array({{{"to", 2}, {"from", 4}}, {{"to", 1}, {"from", 0}}, {{"to", 2}, {"from", 4}}});
    expect_json_refused(j, "channel.links[2]", "channel.links[0]");
}

TEST(MissionJsonRefuses, LinkDelayIsValidatedWithItsPath) {
    json j = literal_mission_json();
    j["channel"]["links"] =
        json::array({{{"to", 2}, {"from", 4}, {"delay", {{"model", "constant"}, {"value", -2}}}}});
    expect_json_refused(j, "channel.links[0].delay.value", "negative");
}

TEST(MissionJsonRefuses, NegativeNoise) {
    json j = literal_mission_json();
    j["channel"]["measurement_noise_variance"] = -0.002;
    expect_json_refused(j, "channel.measurement_noise_variance", "non-negative");
    json k = literal_mission_json();
    k["disturbance"]["noise_std"] = -1;
    expect_json_refused(k, "disturbance.noise_std", "non-negative");
}

TEST(MissionJsonRefuses, SegmentsNotIncreasing) {
    json j = literal_mission_json();
    j["disturbance"]["dofs"]["q"] =
        json::array({{{"until", 400}, {"expression", "1"}}, {{"until", 300}, {"expression", "2"}}});
    expect_json_refused(j, "disturbance.dofs.q[1].until", "strictly increasing");
    // Two "forever" segments are not increasing either.
    j["disturbance"]["dofs"]["q"] = json::array({{{"expression", "1"}}, {{"expression", "2"}}});
    expect_json_refused(j, "disturbance.dofs.q[1].until", "strictly increasing");
}

TEST(MissionJsonRefuses, NonPositiveGains) {
    const std::vector<std::pair<std::string, std::string>> gains = {
        {"fxtdo", "k1"},          {"fxtdo", "k2"},          {"fxtdo", "k3"},
        {"fxtso", "k4"},          {"fxtso", "k5"},          {"fxtso", "k6"},
        {"fxtso", "k7"},          {"controller", "rho1"},   {"controller", "rho2"},
        {"controller", "rho3"},   {"controller", "rho4"},   {"controller", "beta1"},
        {"controller", "beta2"},  {"controller", "beta3"},  {"controller", "beta4"},
        {"controller", "b1"},     {"controller", "b2"},     {"controller", "b3"},
        {"controller", "b4"},     {"controller", "kappa1"}, {"controller", "kappa2"},
        {"controller", "kappa3"}, {"controller", "chi"},
    };
    for (const auto& [section, key] : gains) {
        SCOPED_TRACE(section + "." + key);
        json j = literal_mission_json();
        j[section][key] = 0;
        expect_json_refused(j, section + "." + key, "must be positive and at most");
        expect_json_refused(j, section + "." + key, "got 0");
    }
}

TEST(MissionJsonRefuses, ObserverExponents) {
    json j = literal_mission_json();
    j["observers"]["alpha"] = 1.0;
    expect_json_refused(j, "observers.alpha", "(0, 1)");
    json k = literal_mission_json();
    k["observers"]["beta"] = 1.0;
    expect_json_refused(k, "observers.beta", "in (1, 10]");
}

TEST(MissionJsonRefuses, PracticalSwitchRanges) {
    const std::vector<std::tuple<std::string, std::string, double, std::string>> cases = {
        {"fxtdo", "input_filter_tau", -0.05, "non-negative"},
        {"controller", "power_cap", 0.0, "positive"},
        {"controller", "linear_zone", -1e-3, "non-negative"},
        {"controller", "accel_limit", -5.0, "positive"},
        {"consensus", "neighbour_weight", 0.0, "positive and at most 1"},
        {"consensus", "neighbour_weight", 1.5, "positive and at most 1"},
        {"trigger", "kappa4", -0.1, "non-negative"},
        {"trigger", "kappa5", -0.2, "non-negative"},
        {"bounds", "omega", 0.0, "positive"},
    };
    for (const auto& [section, key, value, keyword] : cases) {
        SCOPED_TRACE(section + "." + key);
        json j = literal_mission_json();
        j[section][key] = value;
        expect_json_refused(j, section + "." + key, keyword);
    }
    json ok = literal_mission_json();
    ok["controller"]["power_cap"] = 0.1;
    ok["controller"]["accel_limit"] = nullptr;
    ok["consensus"]["neighbour_weight"] = 1.0;
    EXPECT_EQ(mission_from_json(ok).controller.power_cap, 0.1);
}

TEST(MissionJsonRefuses, VehicleParameters) {
    json j = literal_mission_json();
    j["vehicles"]["variation"] = 0.6;
    expect_json_refused(j, "vehicles.variation", "non-negative and at most 0.5");
    json k = literal_mission_json();
    k["vehicles"]["parameters"] = {{"mass", {215, 265, 0, 80, 80}}};
    expect_json_refused(k, "vehicles.parameters.mass[2]", "positive");
    k["vehicles"]["parameters"] = {{"damping", {70, 100, 100, 50, -50}}};
    expect_json_refused(k, "vehicles.parameters.damping[4]", "positive");
    k["vehicles"]["parameters"] = {{"restoring", -1}};
    expect_json_refused(k, "vehicles.parameters.restoring", "non-negative");
    json l = literal_mission_json();
    l["vehicles"]["thrust_limit"] = {100, 100, 0, 20, 20};
    expect_json_refused(l, "vehicles.thrust_limit[2]", "positive");
    json p = literal_mission_json();
    p["vehicles"]["preset"] = "remus600";
    expect_json_refused(p, "vehicles.preset", "\"formation-literature\", \"remus100\"");
}

TEST(MissionJsonRefuses, FollowerNames) {
    json j = literal_mission_json();
    j["vehicles"]["followers"][3]["name"] = "";
    expect_json_refused(j, "vehicles.followers[3].name", "non-empty");
    j["vehicles"]["followers"][3]["name"] = "AUV2";
    expect_json_refused(j, "vehicles.followers[3].name", "vehicles.followers[1]");
}

TEST(MissionJsonRefuses, InitialPitchNearSingularity) {
    json j = literal_mission_json();
    j["vehicles"]["followers"][2]["eta"][3] = -1.45;
    expect_json_refused(j, "vehicles.followers[2].eta[3]", "|theta| < 1.4");
}

TEST(MissionJsonRefuses, MetricsTolerances) {
    for (const char* key : {"window_end", "steady_window", "disturbance_tolerance",
                            "leader_position_tolerance", "leader_velocity_tolerance",
                            "formation_position_tolerance", "formation_angle_tolerance"}) {
        SCOPED_TRACE(key);
        json j = literal_mission_json();
        j["metrics"][key] = 0;
        expect_json_refused(j, std::string("metrics.") + key, "positive");
    }
}

TEST(MissionJsonRefuses, LeaderWithoutAPitch) {
    json j = literal_mission_json();
    j["leader"]["omega"] = 0;
    expect_json_refused(j, "leader.omega", "R w != 0");
}

TEST(ValidateMission, GuardsValuesSetInCode) {
    Mission m = make_paper_literal_mission();
    m.controller.kappa2 = std::numeric_limits<double>::quiet_NaN();
    expect_mission_refused(m, "controller.kappa2", "finite");
    Mission k = make_paper_literal_mission();
    k.vehicles.followers[1].nu[2] = std::numeric_limits<double>::infinity();
    expect_mission_refused(k, "vehicles.followers[1].nu[2]", "finite");
}

// ---- saving -------------------------------------------------------------------------------

TEST(MissionFile, SaveIntoMissingFolderThrowsAndLeavesNoTemporary) {
    TempDir dir("shoal-mission");
    const std::string target = (dir.path() / "no-such-folder" / "m.json").string();
    expect_refused([&] { save_mission_file(make_paper_literal_mission(), target); }, target,
                   "cannot write");
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(fs::is_empty(dir.path())) << "no temporary file is left";
}

TEST(MissionFile, SaveReplacesAnExistingFile) {
    TempDir dir("shoal-mission");
    const std::string target = (dir.path() / "m.json").string();
    save_mission_file(make_paper_literal_mission(), target);
    Mission changed = make_paper_literal_mission();
    changed.name = "changed";
    changed.controller.kappa3 = 2.5;
    save_mission_file(changed, target);
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1)
        << "the target alone: no temporary file is left";
    const Mission back = load_mission_file(target);
    EXPECT_EQ(back.name, "changed");
    EXPECT_EQ(back.controller.kappa3, 2.5);
    EXPECT_EQ(mission_to_json(back), mission_to_json(changed));
}

TEST(MissionFile, SavedFileIsIndentedAndOrderedLikeTheMission) {
    TempDir dir("shoal-mission");
    const std::string target = (dir.path() / "m.json").string();
    save_mission_file(make_paper_literal_mission(), target);
    std::ifstream in(target);
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    EXPECT_EQ(text.rfind("{\n  \"name\": \"paper-literal\",\n  \"description\"", 0), 0u);
    EXPECT_LT(text.find("\"time\""), text.find("\"metrics\""));
    EXPECT_EQ(text.back(), '\n');
}

// ---- theorem conditions -------------------------------------------------------------------

TEST(TheoremWarnings, TheArticlesTable1BreaksOnlyTheOddRule) {
    // Table 1 satisfies Theorem 4's ratios and orderings, but its rho1 = 10 is even.
    EXPECT_EQ(theorem_warnings(Mission{}),
              (std::vector<std::string>{"Theorem 4: rho1 = 10 is not a positive odd integer"}));
}

TEST(TheoremWarnings, NoneWhenEveryConditionHolds) {
    Mission m;
    // Odd powers with rho4/rho3 = 3/7 = rho2/(2 rho1 - rho2).
    m.controller.rho1 = 5;
    m.controller.rho2 = 3;
    m.controller.rho3 = 7;
    m.controller.rho4 = 3;
    EXPECT_TRUE(theorem_warnings(m).empty());
}

TEST(TheoremWarnings, Theorem4RatioWhenRho4Changes) {
    Mission m;
    m.controller.rho4 = 5;
    const auto warnings = theorem_warnings(m);
    ASSERT_EQ(warnings.size(), 2u);
    EXPECT_EQ(
        warnings[1],
        "Theorem 4: rho4/rho3 = 0.5555555555555556 != rho2/(2 rho1 - rho2) = 0.3333333333333333");
}

TEST(TheoremWarnings, OrderingsAndTheorem3) {
    Mission m;
    m.controller.beta2 = 3;  // beta2 > beta1 broken (and the beta ratio with it)
    m.controller.kappa3 = 0.3;
    const auto warnings = theorem_warnings(m);
    const auto has = [&](const std::string& text) {
        for (const auto& w : warnings) {
            if (w.find(text) != std::string::npos) return true;
        }
        return false;
    };
    EXPECT_TRUE(has("Theorem 4: beta2 = 3 > beta1 = 5 is required"));
    EXPECT_TRUE(has("Theorem 4: beta4/beta3"));
    EXPECT_TRUE(has("Theorem 3: kappa3 = 0.3 must exceed kappa4 + kappa5 = 0.3"));
}

}  // namespace
}  // namespace shoal
