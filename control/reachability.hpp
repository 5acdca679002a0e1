// Which followers the leader's information reaches, and in how many hops (information flows
// from `from` to `to` along each edge). L + R is non-singular exactly when every follower is
// reached (for non-negative weights), and a follower k hops out gets the leader's state k
// delays late (docs/scenario.md section 10).
#pragma once

#include <span>
#include <vector>

#include "control/topology_edge.hpp"

namespace shoal {

// Breadth-first search from the leader: hops[i] = 1 for a follower that hears the leader, and
// -1 for one that no chain of links reaches. O(n + edges); edges need not be sorted. Edges whose
// ends are outside [-1, n) are ignored (validation refuses them first).
std::vector<int> leader_hops(int n, std::span<const TopologyEdge> edges);

// The followers (0-based, ascending) that no chain of links connects to the leader.
std::vector<int> unreachable_followers(int n, std::span<const TopologyEdge> edges);

}  // namespace shoal
