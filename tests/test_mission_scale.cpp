// The shipped fleet missions (missions/scale/): small files, sparse links a few hops from the
// leader, the compact form kept through a save, and fleet-100 converging.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "control/reachability.hpp"
#include "sim/engine/world.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {
namespace {

namespace fs = std::filesystem;

std::string fleet_path(int n) {
    return std::string(SHOAL_SOURCE_DIR) + "/missions/scale/fleet-" + std::to_string(n) + ".json";
}

class ShippedFleet : public ::testing::TestWithParam<int> {};

TEST_P(ShippedFleet, IsSmallSparseAndNearTheLeader) {
    const int n = GetParam();
    const std::string path = fleet_path(n);
    EXPECT_LE(fs::file_size(path), 64u * 1024u) << "a fleet mission file is at most 64 KiB";
    const Mission m = load_mission_file(path);
    ASSERT_EQ(static_cast<int>(m.vehicles.followers.size()), n);
    EXPECT_EQ(m.controller.coupling, Coupling::local);
    EXPECT_EQ(m.channel.compensation, Compensation::predict);

    std::vector<int> degree(static_cast<std::size_t>(n), 0);
    for (const auto& e : m.topology.edges) {
        if (e.from != kLeaderSender) ++degree[e.to];
    }
    // About four neighbours (the goal: four to eight): a 4-neighbour grid, 4 inside and 2 or 3 on
    // its border (3.6 on average at 100 followers, 3.96 at 10 000).
    const double mean = std::accumulate(degree.begin(), degree.end(), 0.0) / n;
    EXPECT_GE(mean, 3.5);
    EXPECT_LE(mean, 8.0);
    EXPECT_EQ(*std::max_element(degree.begin(), degree.end()), 4);

    const std::vector<int> hops = leader_hops(n, m.topology.edges);
    EXPECT_EQ(std::count(hops.begin(), hops.end(), -1), 0);
    // A leader-linked follower is 1 hop from the leader; every other one 2, through a neighbour.
    EXPECT_LE(*std::max_element(hops.begin(), hops.end()), 2)
        << "every follower hears the leader directly or through one neighbour";
    EXPECT_GE(std::count(hops.begin(), hops.end(), 1), n / 2) << "a leader link every 2nd";

    // Saved, it stays compact: the recipe, no follower list and no expanded links.
    const nlohmann::json saved = mission_to_json(m);
    EXPECT_LE(saved.dump(2).size(), 64u * 1024u);
    EXPECT_FALSE(saved["vehicles"].contains("followers"));
    EXPECT_TRUE(saved["topology"]["edges"].empty());
    EXPECT_EQ(mission_from_json(saved), m);
}

INSTANTIATE_TEST_SUITE_P(Missions, ShippedFleet, ::testing::Values(100, 1000, 10000));

// fleet-100 settles within the formation tolerance (0.2 m) and holds it over the whole 800 s
// (measured: worst follower settled at 11.5 s, worst steady error 0.027 m; on 8 neighbours and
// a leader link to every 4th follower instead of every 2nd it never settled, 0.19-0.33 m,
// docs/missions.md).
TEST(ShippedFleet100, Converges) {
    const Mission m = load_mission_file(fleet_path(100));
    const auto model = make_model(m);
    WorldState s = make_world(*model);
    MetricsAccumulator acc(*model);
    while (s.status == RunStatus::running) {
        step(*model, s);
        if (s.sampled) acc.add(s.sample);
    }
    const RunMetrics r = acc.finish(s);
    EXPECT_EQ(s.status, RunStatus::finished);
    EXPECT_LT(r.settling[kFormationPosition], 30.0) << "worst follower's formation settling";
    EXPECT_LT(r.steady[kFormationPosition], 0.1)
        << "worst follower's steady formation error (tolerance 0.2 m)";
}

// The report's theorem bounds are the model's, made once per model: a rebind to a model with
// other gains reports that model's bounds, not the first one's.
TEST(FleetMetrics, BoundsAreTheBoundModels) {
    const Mission a = load_mission_file(fleet_path(100));
    Mission b = a;
    b.fxtdo.k1 *= 4.0;           // Theorem 1's T_d
    b.controller.kappa1 *= 4.0;  // Theorem 3's T_s
    const auto model_a = make_model(a), model_b = make_model(b);
    WorldState s = make_world(*model_a);
    MetricsAccumulator acc(*model_a);
    step(*model_a, s);
    acc.add(s.sample);
    const Bounds first = acc.finish(s).bounds, expected_a = calc_mission_bounds(a);
    EXPECT_EQ(first.T_d, expected_a.T_d);
    EXPECT_EQ(first.T_s, expected_a.T_s);
    EXPECT_EQ(first.lambda_min, expected_a.lambda_min);
    acc.rebind(*model_b);
    const Bounds second = acc.finish(s).bounds, expected_b = calc_mission_bounds(b);
    EXPECT_NE(expected_b.T_d, expected_a.T_d) << "the edit should move T_d";
    EXPECT_EQ(second.T_d, expected_b.T_d);
    EXPECT_EQ(second.T_s, expected_b.T_s);
}

}  // namespace
}  // namespace shoal
