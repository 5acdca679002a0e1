// The topology contract: one expanded, sorted edge list however the topology was written (the
// article's matrix or an edge list), reachability in hops, and every refusal's path.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "control/reachability.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"
#include "tests/support/refusal.hpp"

namespace shoal {
namespace {

using nlohmann::json;

// The article's mission with its topology written as an edge list instead of the matrix.
json literal_as_edge_list() {
    json j = mission_to_json(make_paper_literal_mission());
    json edges = json::array();
    for (const auto& e : make_paper_literal_mission().topology.edges) {
        edges.push_back({e.to + 1, e.from + 1});
    }
    std::reverse(edges.begin(), edges.end());  // any order is accepted
    j["topology"] = {{"edges", edges}};
    return j;
}

TEST(Reachability, HopsFromTheLeader) {
    // Path 1-2-3-4 both ways, the leader talks to 2 only; 5 hears 4 but nobody hears 5.
    std::vector<TopologyEdge> edges = {{1, kLeaderSender, 1},
                                       {0, 1, 1},
                                       {1, 0, 1},
                                       {1, 2, 1},
                                       {2, 1, 1},
                                       {2, 3, 1},
                                       {3, 2, 1},
                                       {4, 3, 1}};
    EXPECT_EQ(leader_hops(6, edges), (std::vector<int>{2, 1, 2, 3, 4, -1}));
    EXPECT_EQ(unreachable_followers(6, edges), (std::vector<int>{5}));
    // Information flows from `from` to `to` only: 5 sending to 4 does not reach 5.
    edges.push_back({3, 5, 1});
    EXPECT_EQ(unreachable_followers(6, edges), (std::vector<int>{5}));
    edges.push_back({5, 4, 1});
    EXPECT_TRUE(unreachable_followers(6, edges).empty());
    EXPECT_EQ(leader_hops(6, edges)[5], 5);
    // No leader link: nobody is reached.
    const std::vector<TopologyEdge> lost(edges.begin() + 1, edges.end());
    EXPECT_EQ(unreachable_followers(6, lost).size(), 6u);
}

TEST(TopologyEdges, SetAndLookUpKeepTheOrder) {
    TopologySpec t;
    set_link_weight(t, 2, 0, 1.0);
    set_link_weight(t, 0, 1, 0.5);
    set_link_weight(t, 2, kLeaderSender, 2.0);
    set_link_weight(t, 1, 2, 1.0);
    EXPECT_EQ(t.edges, (std::vector<TopologyEdge>{
                           {0, 1, 0.5}, {1, 2, 1.0}, {2, kLeaderSender, 2.0}, {2, 0, 1.0}}));
    EXPECT_EQ(link_weight(t, 2, kLeaderSender), 2.0);
    EXPECT_EQ(link_weight(t, 1, 0), 0.0);
    set_link_weight(t, 0, 1, 0.75);  // changes the weight in place
    EXPECT_EQ(link_weight(t, 0, 1), 0.75);
    set_link_weight(t, 1, 2, 0.0);  // removes
    EXPECT_EQ(t.edges.size(), 3u);
    const auto to2 = links_to(t, 2);
    ASSERT_EQ(to2.size(), 2u);
    EXPECT_EQ(to2[0].from, kLeaderSender);
    EXPECT_TRUE(links_to(t, 1).empty());
}

TEST(TopologyForms, MatrixAndEdgeListMeanTheSameMission) {
    const Mission dense = make_paper_literal_mission();
    const Mission sparse = mission_from_json(literal_as_edge_list());
    EXPECT_EQ(sparse.topology.edges, dense.topology.edges);
    EXPECT_EQ(sparse.topology.form, TopologyForm::sparse);
    EXPECT_EQ(dense.topology.form, TopologyForm::dense);
}

TEST(TopologyForms, EachIsSavedAsItWasWritten) {
    const json dense = mission_to_json(make_paper_literal_mission());
    EXPECT_TRUE(dense["topology"].contains("adjacency"));
    EXPECT_EQ(mission_to_json(mission_from_json(dense)), dense);

    const json once = mission_to_json(mission_from_json(literal_as_edge_list()));
    ASSERT_TRUE(once["topology"].contains("edges"));
    EXPECT_FALSE(once["topology"].contains("adjacency"));
    EXPECT_EQ(once["topology"]["edges"][0], json({1, 0, 1.0}));  // sorted, the leader first
    EXPECT_EQ(mission_to_json(mission_from_json(once)), once);
}

TEST(TopologyRefuses, EdgeListEntries) {
    const json base = literal_as_edge_list();
    const auto with = [&](const json& entry) {
        json j = base;
        j["topology"]["edges"].push_back(entry);
        return j;
    };
    const std::string last =
        "topology.edges[" + std::to_string(base["topology"]["edges"].size()) + "]";
    expect_json_refused(with({1}), last, "expected [to, from] or [to, from, weight]");
    expect_json_refused(with("1-2"), last, "expected [to, from]");
    expect_json_refused(with({6, 1}), last + "[0]", "follower number 1..5, got 6");
    expect_json_refused(with({0, 1}), last + "[0]", "follower number 1..5, got 0");
    expect_json_refused(with({1, 6}), last + "[1]", "0 (the leader) or a follower number 1..5");
    expect_json_refused(with({1, 1}), last, "does not receive from itself");
    expect_json_refused(with({1, 4, 0}), last + "[2]", "must be positive");
    expect_json_refused(with({1, 4, -1}), last + "[2]", "must be positive");
    expect_json_refused(with({1.5, 4}), last + "[0]", "expected an integer");
    // A duplicate names both entries.
    json twice = base;
    twice["topology"]["edges"].push_back(twice["topology"]["edges"][0]);
    expect_json_refused(twice, last, "duplicate link: topology.edges[0]");
}

TEST(TopologyRefuses, BothFormsAtOnceOrHalfAMatrix) {
    json both = literal_as_edge_list();
    both["topology"]["leader"] = {1, 1, 0, 0, 0};
    expect_json_refused(both, "topology.leader", "not both");
    json half = mission_to_json(make_paper_literal_mission());
    half["topology"].erase("leader");
    expect_json_refused(half, "topology.leader", "needs adjacency and leader");
}

TEST(TopologyRefuses, UnreachableFromAnEdgeList) {
    json j = literal_as_edge_list();
    json kept = json::array();
    for (const auto& e : j["topology"]["edges"]) {
        if (e[1] != 0) kept.push_back(e);  // no follower hears the leader
    }
    j["topology"]["edges"] = kept;
    expect_json_refused(j, "topology", "followers AUV1, AUV2, AUV3, AUV4, AUV5 are not reachable");
}

TEST(TopologyRefuses, ExpandedEdgesBuiltInCode) {
    const auto refused_at = [](const Mission& m) {
        try {
            validate_mission(m);
        } catch (const MissionError& e) {
            return e.path();
        }
        return std::string("accepted");
    };
    Mission unsorted = make_paper_literal_mission();
    std::swap(unsorted.topology.edges[0], unsorted.topology.edges[1]);
    EXPECT_EQ(refused_at(unsorted), "topology.edges[1]");
    Mission outside = make_paper_literal_mission();
    outside.topology.edges.push_back({5, 0, 1.0});
    EXPECT_EQ(refused_at(outside),
              "topology.edges[" + std::to_string(outside.topology.edges.size() - 1) + "]");
    Mission weightless = make_paper_literal_mission();
    weightless.topology.edges[3].weight = 0.0;
    EXPECT_EQ(refused_at(weightless), "topology.edges[3]");
}

}  // namespace
}  // namespace shoal
