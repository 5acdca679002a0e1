// The live topology as the console reads and edits it: a sorted list of weighted links
// (receiver, sender, weight), whatever form the mission holds it in. Every panel that draws or
// edits links goes through these two functions, so that the mission's form is read in one place.
#pragma once

#include <vector>

#include "control/graph.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

// A link: follower `to` hears `from` (0-based; from = -1 is the leader) with weight a_ij > 0:
// control/graph.hpp's GraphEdge, the one (to, from, weight) triple of the code base.

// Every link of the mission's topology, sorted by (to, from).
std::vector<GraphEdge> graph_edges(const Mission& mission);

// The mission with link (to, from) at `weight` (0 removes it; a removed link also loses its
// per-link channel override, which would otherwise name a link that no longer exists).
Mission with_link(const Mission& mission, int to, int from, double weight);

// The links into each follower, as offsets into a (to, from)-sorted edge list: the links into
// follower i are edges[first[i]] .. edges[first[i + 1] - 1].
std::vector<int> first_edge_of_each(const std::vector<GraphEdge>& edges, int followers);

}  // namespace shoal
