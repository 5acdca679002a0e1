// Generated fleets: topology generators (degrees, symmetry, seeds), formation patterns and the
// seeded scatter, the compact form read and written back, and every refusal's path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "control/reachability.hpp"
#include "sim/mission/formation.hpp"
#include "sim/mission/limits.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"
#include "sim/mission/topology_generators.hpp"
#include "tests/support/refusal.hpp"

namespace shoal {
namespace {

using nlohmann::json;

// n followers on a grid of 10 m, for the generators that look at slots.
std::vector<FollowerSpec> grid_followers(int n, int columns = 0) {
    FormationSpec f;
    f.columns = columns;
    std::vector<FollowerSpec> out(static_cast<std::size_t>(n));
    const auto slots = formation_slots(f, n);
    for (int i = 0; i < n; ++i) out[i].offset = slots[i];
    return out;
}

std::vector<TopologyEdge> generate(LinkGeneratorSpec g, int n, int columns = 0) {
    TopologySpec t;
    t.generator = g;
    return generated_edges(t, grid_followers(n, columns));
}

// In-degree of each follower (links it hears from followers).
std::vector<int> degrees(const std::vector<TopologyEdge>& edges, int n) {
    std::vector<int> d(static_cast<std::size_t>(n), 0);
    for (const auto& e : edges) {
        if (e.from != kLeaderSender) ++d[e.to];
    }
    return d;
}

void expect_symmetric_and_sorted(const std::vector<TopologyEdge>& edges) {
    EXPECT_TRUE(std::is_sorted(edges.begin(), edges.end(), edge_before));
    std::set<std::pair<int, int>> links;
    for (const auto& e : edges) {
        EXPECT_NE(e.to, e.from);
        EXPECT_TRUE(links.insert({e.to, e.from}).second) << "duplicate " << e.to << " " << e.from;
    }
    for (const auto& [to, from] : links) {
        if (from != kLeaderSender) {
            EXPECT_TRUE(links.count({from, to})) << to << " " << from;
        }
    }
}

// A topology of these edges alone (link_weight reads a TopologySpec).
TopologySpec spec_of(const std::vector<TopologyEdge>& edges) {
    TopologySpec t;
    t.edges = edges;
    return t;
}

LinkGeneratorSpec pattern(LinkPattern p, int neighbours) {
    LinkGeneratorSpec g;
    g.pattern = p;
    g.neighbours = neighbours;
    return g;
}

TEST(TopologyGenerators, RingAndPathDegrees) {
    const auto ring = generate(pattern(LinkPattern::ring, 4), 12);
    expect_symmetric_and_sorted(ring);
    EXPECT_EQ(degrees(ring, 12), std::vector<int>(12, 4));
    EXPECT_GT(link_weight(spec_of(ring), 0, 11), 0.0) << "the ring wraps";
    EXPECT_GT(link_weight(spec_of(ring), 0, 10), 0.0);
    const auto path = generate(pattern(LinkPattern::path, 2), 6);
    expect_symmetric_and_sorted(path);
    EXPECT_EQ(degrees(path, 6), (std::vector<int>{1, 2, 2, 2, 2, 1}));
}

TEST(TopologyGenerators, GridFourAndEightNeighbours) {
    // 3 x 4 grid (columns 4): corners, edges and the interior.
    const auto four = generate(pattern(LinkPattern::grid, 4), 12, 4);
    expect_symmetric_and_sorted(four);
    EXPECT_EQ(degrees(four, 12), (std::vector<int>{2, 3, 3, 2, 3, 4, 4, 3, 2, 3, 3, 2}));
    LinkGeneratorSpec g = pattern(LinkPattern::grid, 8);
    g.columns = 4;
    const auto eight = generate(g, 12, 4);
    expect_symmetric_and_sorted(eight);
    EXPECT_EQ(degrees(eight, 12), (std::vector<int>{3, 5, 5, 3, 5, 8, 8, 5, 3, 5, 5, 3}));
    // No link wraps around a row's end.
    EXPECT_EQ(link_weight(spec_of(eight), 3, 4), 0.0);
}

TEST(TopologyGenerators, NearestNeighboursOverTheSlots) {
    // On a line of slots 10 m apart, the 2 nearest are the neighbours on each side.
    FormationSpec line;
    line.pattern = FormationPattern::line;
    std::vector<FollowerSpec> followers(7);
    const auto slots = formation_slots(line, 7);
    for (int i = 0; i < 7; ++i) followers[i].offset = slots[i];
    TopologySpec t;
    t.generator = pattern(LinkPattern::nearest, 2);
    const auto edges = generated_edges(t, followers);
    expect_symmetric_and_sorted(edges);
    EXPECT_EQ(link_weight(spec_of(edges), 3, 2), 1.0);
    EXPECT_EQ(link_weight(spec_of(edges), 3, 4), 1.0);
    EXPECT_EQ(link_weight(spec_of(edges), 3, 5), 0.0);
    // On a grid every follower has at least k neighbours (more where it is someone else's).
    const auto grid = generate(pattern(LinkPattern::nearest, 6), 100);
    expect_symmetric_and_sorted(grid);
    for (const int d : degrees(grid, 100)) {
        EXPECT_GE(d, 6);
        EXPECT_LE(d, 12);
    }
}

TEST(TopologyGenerators, GeometricIsSeededAndWithinTheRadius) {
    LinkGeneratorSpec g = pattern(LinkPattern::geometric, 2);
    g.radius = 15.0;  // a 10 m grid: the 4 sides (10 m) and the diagonals (14.1 m)
    const auto all = generate(g, 100);
    expect_symmetric_and_sorted(all);
    EXPECT_EQ(all, generate(pattern(LinkPattern::grid, 8), 100));
    g.probability = 0.5;
    g.seed = 7;
    const auto half = generate(g, 100);
    expect_symmetric_and_sorted(half);
    EXPECT_EQ(half, generate(g, 100)) << "the same seed gives the same links";
    EXPECT_LT(half.size(), all.size());
    EXPECT_GT(half.size(), all.size() / 4);
    g.seed = 8;
    EXPECT_NE(generate(g, 100), half) << "another seed, other links";
}

// Every pair within the radius is drawn for, however many there are: 10^4 followers with a
// radius over the whole fleet hold 49 995 000 pairs, of which a probability of 0.005 keeps
// 249 975 on average (sd 499). Collecting the candidates stopped at 500 000 pairs once, and
// most of the links vanished.
TEST(TopologyGenerators, GeometricDrawsEveryPairOfALargeFleet) {
    LinkGeneratorSpec g = pattern(LinkPattern::geometric, 2);
    g.radius = 1e5;
    g.probability = 0.005;
    const auto edges = generate(g, 10000);
    const double pairs = 10000.0 * 9999.0 / 2.0, mean = pairs * 0.005;
    const double sd = std::sqrt(pairs * 0.005 * 0.995);
    const double kept = static_cast<double>(edges.size()) / 2.0;
    EXPECT_NEAR(kept, mean, 5 * sd) << "links kept: " << edges.size();
    std::set<int> heard;
    for (const auto& e : edges) heard.insert(e.to);
    EXPECT_EQ(heard.size(), 10000u) << "every follower hears about 50 others";
}

// Small documents that would expand without bound are refused where they are written: a long
// fleet prefix (10^4 names of it), any string past kMaxStringBytes, a long follower name.
TEST(MissionLimits, StringsAndNamesAreBounded) {
    json fleet = json::parse(R"({"vehicles": {"fleet": {"count": 10000, "name_prefix": "AUV"}},
                                 "topology": {"generator": {"pattern": "ring", "neighbours": 2},
                                              "leader_links": {"every": 1}}})");
    fleet["vehicles"]["fleet"]["name_prefix"] = std::string(100000, 'x');
    expect_json_refused(fleet, "vehicles.fleet.name_prefix", "a string is at most 4096 bytes");
    fleet["vehicles"]["fleet"]["name_prefix"] = std::string(60, 'x');
    expect_json_refused(fleet, "vehicles.fleet.name_prefix", "a name prefix is at most 59 bytes");
    json described = json::object();
    described["description"] = std::string(kMaxStringBytes + 1, 'd');
    expect_json_refused(described, "description", "at most 4096 bytes");
    Mission m = load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
    m.vehicles.followers[2].name = std::string(kMaxNameBytes + 1, 'n');
    expect_mission_refused(m, "vehicles.followers[2].name", "a name is at most 64 bytes");
}

TEST(TopologyGenerators, CompleteAndLeaderRules) {
    const auto complete = generate(pattern(LinkPattern::complete, 2), 6);
    EXPECT_EQ(complete.size(), 30u);
    TopologySpec t;
    t.leader_links = LeaderLinksSpec{LeaderRule::every, 4, 0.5};
    const auto every = generated_edges(t, grid_followers(10));
    EXPECT_EQ(every,
              (std::vector<TopologyEdge>{
                  {0, kLeaderSender, 0.5}, {4, kLeaderSender, 0.5}, {8, kLeaderSender, 0.5}}));
    // The slots nearest the leader (offset 0) of a 3-column grid: the first row's middle,
    // then its two sides.
    t.leader_links = LeaderLinksSpec{LeaderRule::nearest, 3, 1.0};
    const auto nearest = generated_edges(t, grid_followers(9, 3));
    ASSERT_EQ(nearest.size(), 3u);
    EXPECT_EQ(nearest[0].to, 0);
    EXPECT_EQ(nearest[1].to, 1);
    EXPECT_EQ(nearest[2].to, 2);
}

TEST(TopologyGenerators, WrittenEdgesAreTheDifference) {
    const auto base = generate(pattern(LinkPattern::ring, 2), 5);
    std::vector<TopologyEdge> target = base;
    TopologySpec edited = spec_of(target);
    set_link_weight(edited, 0, 1, 0.0);              // removed
    set_link_weight(edited, 2, 3, 0.5);              // re-weighted
    set_link_weight(edited, 4, kLeaderSender, 1.0);  // added
    const auto written = written_difference(base, edited.edges);
    EXPECT_EQ(written,
              (std::vector<TopologyEdge>{{0, 1, 0.0}, {2, 3, 0.5}, {4, kLeaderSender, 1.0}}));
    EXPECT_EQ(apply_written_edges(base, written), edited.edges);
}

TEST(Formation, PatternsKeepTheirSpacingAndLeaveTheLeadersSlot) {
    for (const auto p : {FormationPattern::grid, FormationPattern::wedge, FormationPattern::circle,
                         FormationPattern::line}) {
        FormationSpec f;
        f.pattern = p;
        f.spacing = 8.0;
        f.orientation = 0.3;
        const auto slots = formation_slots(f, 37);
        double closest = INFINITY;
        for (std::size_t i = 0; i < slots.size(); ++i) {
            EXPECT_GE(std::hypot(slots[i][0], slots[i][1]), 8.0 - 1e-9) << "leader's slot, " << i;
            for (std::size_t j = 0; j < i; ++j) {
                closest = std::min(
                    closest, std::hypot(slots[i][0] - slots[j][0], slots[i][1] - slots[j][1]));
            }
        }
        EXPECT_NEAR(closest, 8.0, 1e-9) << static_cast<int>(p);
    }
}

TEST(Formation, ScatterIsSeededAndBounded) {
    FleetSpec fleet;
    fleet.scatter = {3.0, 0.1, 42};
    const LeaderSpec leader;
    const auto a = generate_fleet(fleet, 50, leader);
    EXPECT_EQ(a, generate_fleet(fleet, 50, leader));
    EXPECT_EQ(a[0].name, "AUV1");
    EXPECT_EQ(a[49].name, "AUV50");
    const auto centred = [&] {
        FleetSpec still = fleet;
        still.scatter = {};
        return generate_fleet(still, 50, leader);
    }();
    double largest = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        for (int k = 0; k < 3; ++k)
            largest = std::max(largest, std::abs(a[i].eta[k] - centred[i].eta[k]));
        for (int k = 3; k < 5; ++k) EXPECT_LE(std::abs(a[i].eta[k] - centred[i].eta[k]), 0.1);
        EXPECT_EQ(a[i].nu, centred[i].nu);
    }
    EXPECT_LE(largest, 3.0);
    EXPECT_GT(largest, 2.0) << "50 x 3 draws in [-3, 3] should come near the bound";
    fleet.scatter.seed = 43;
    EXPECT_NE(generate_fleet(fleet, 50, leader), a);
    // Unscattered, a follower starts on its slot relative to the leader's planned start.
    EXPECT_NEAR(centred[0].eta[0] - leader.radius, centred[0].offset[0], 1e-12);
}

// ---- the compact form ---------------------------------------------------------------------

json fleet_mission(int count) {
    json j = mission_to_json(make_paper_literal_mission());
    j["vehicles"].erase("followers");
    j["vehicles"]["fleet"] = {{"count", count},
                              {"formation", {{"pattern", "grid"}, {"spacing", 10}}},
                              {"scatter", {{"position", 2}, {"seed", 5}}}};
    j["topology"] = {{"generator", {{"pattern", "grid"}, {"neighbours", 8}}},
                     {"leader_links", {{"every", 5}}}};
    j["controller"]["coupling"] = "local";
    return j;
}

TEST(FleetJson, CompactInCompactOut) {
    const Mission m = mission_from_json(fleet_mission(400));
    ASSERT_EQ(m.vehicles.followers.size(), 400u);
    EXPECT_EQ(m.vehicles.followers[399].name, "AUV400");
    const json once = mission_to_json(m);
    EXPECT_FALSE(once["vehicles"].contains("followers"));
    EXPECT_TRUE(once["vehicles"]["fleet"]["overrides"].empty());
    EXPECT_TRUE(once["topology"]["edges"].empty());
    EXPECT_LT(once.dump().size(), 4000u) << "400 followers in a few lines";
    const Mission back = mission_from_json(once);
    EXPECT_EQ(back, m);
    EXPECT_EQ(mission_to_json(back), once);
}

TEST(FleetJson, AnEditOfOneFollowerIsWrittenAsThatFollowerOnly) {
    Mission m = mission_from_json(fleet_mission(100));
    m = edit_follower(m, 16, {{"offset", {1, 2, 0, 0, 0}}});
    set_link_weight(m.topology, 3, 40, 0.25);  // a new long link
    set_link_weight(m.topology, 1, 0, 0.0);    // a generated one removed
    validate_mission(m);
    const json once = mission_to_json(m);
    const json& overrides = once["vehicles"]["fleet"]["overrides"];
    ASSERT_EQ(overrides.size(), 1u);
    EXPECT_EQ(overrides[0], json({{"follower", 17}, {"offset", {1.0, 2.0, 0.0, 0.0, 0.0}}}));
    EXPECT_EQ(once["topology"]["edges"], json({{2, 1, 0.0}, {4, 41, 0.25}}));
    EXPECT_EQ(mission_from_json(once), m);
}

TEST(FleetJson, RefusalsNameTheirPath) {
    const json base = fleet_mission(100);
    const auto with = [&](const std::string& pointer, const json& value) {
        json j = base;
        j[json::json_pointer(pointer)] = value;
        return j;
    };
    expect_json_refused(with("/vehicles/fleet/count", 0), "vehicles.fleet.count", "1..10000");
    expect_json_refused(with("/vehicles/fleet/count", 10001), "vehicles.fleet.count", "got 10001");
    expect_json_refused(with("/vehicles/followers", json::array()), "vehicles.followers",
                        "not both");
    expect_json_refused(with("/vehicles/fleet/formation/pattern", "star"),
                        "vehicles.fleet.formation.pattern", "\"grid\", \"wedge\"");
    expect_json_refused(with("/vehicles/fleet/formation/spacing", 0),
                        "vehicles.fleet.formation.spacing", "positive");
    expect_json_refused(with("/vehicles/fleet/formation/half_angle", 2),
                        "vehicles.fleet.formation.half_angle", "at most 1.570796327 rad");
    expect_json_refused(with("/vehicles/fleet/scatter/position", -1),
                        "vehicles.fleet.scatter.position", "non-negative");
    expect_json_refused(with("/vehicles/fleet/shape", 1), "vehicles.fleet.shape", "unknown key");
    expect_json_refused(with("/vehicles/fleet/overrides", {{{"follower", 101}}}),
                        "vehicles.fleet.overrides[0].follower", "1..100, got 101");
    expect_json_refused(with("/vehicles/fleet/overrides", {{{"offset", {0, 0, 0, 0, 0}}}}),
                        "vehicles.fleet.overrides[0]", "names its follower");
    expect_json_refused(with("/vehicles/fleet/overrides", {{{"follower", 3}}, {{"follower", 3}}}),
                        "vehicles.fleet.overrides[1].follower", "twice");

    expect_json_refused(with("/topology/generator/neighbours", 5), "topology.generator.neighbours",
                        "4 or 8");
    expect_json_refused(with("/topology/generator", {{"pattern", "ring"}, {"neighbours", 3}}),
                        "topology.generator.neighbours", "even");
    expect_json_refused(
        with("/topology/generator", {{"pattern", "ring"}, {"neighbours", 1000000000}}),
        "topology.generator.neighbours", "in [1, 100]");
    expect_json_refused(with("/topology/generator", {{"pattern", "nearest"}, {"neighbours", 0}}),
                        "topology.generator.neighbours", "in [1, 100]");
    expect_json_refused(with("/topology/generator", {{"pattern", "geometric"}}),
                        "topology.generator.radius", "positive");
    expect_json_refused(
        with("/topology/generator", {{"pattern", "geometric"}, {"radius", 20}, {"probability", 2}}),
        "topology.generator.probability", "at most 1, got 2");
    json complete = with("/topology/generator", {{"pattern", "complete"}});
    complete["vehicles"]["fleet"]["count"] = 201;
    expect_json_refused(complete, "topology.generator.pattern", "limited to 200");
    expect_json_refused(with("/topology/generator/weight", -1), "topology.generator.weight",
                        "positive");
    expect_json_refused(with("/topology/leader_links", {{"every", 2}, {"nearest", 3}}),
                        "topology.leader_links", "exactly one rule");
    expect_json_refused(with("/topology/leader_links", {{"every", 0}}),
                        "topology.leader_links.every", "1..10000");
    expect_json_refused(with("/topology/leader", {1}), "topology.leader", "not both");
    expect_json_refused(with("/topology/edges", {{1, 2, -1}}), "topology.edges[0][2]",
                        "or 0 to remove");
    // Without a recipe, weight 0 means nothing and is refused.
    json plain = base;
    plain["topology"] = {{"edges", {{1, 0}, {2, 1, 0}}}};
    expect_json_refused(plain, "topology.edges[1][2]", "leave a link out");
    // A recipe that leaves followers unreachable is refused like any topology.
    expect_json_refused(with("/topology/leader_links", nullptr), "topology", "are not reachable");
    // Geometric links over every pair of a 10 000 fleet would be 10^8: refused, not built.
    json huge = with("/topology/generator", {{"pattern", "geometric"}, {"radius", 1e5}});
    huge["vehicles"]["fleet"]["count"] = 10000;
    expect_json_refused(huge, "topology", "exceed the limit of 1000000");
}

}  // namespace
}  // namespace shoal
