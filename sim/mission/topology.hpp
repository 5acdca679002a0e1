// A mission's topology read and changed link by link (TopologySpec in sim/mission/mission.hpp).
// Every operation keeps the edges sorted by (to, from), so a look-up is a binary search.
#pragma once

#include <span>

#include "sim/mission/mission.hpp"

namespace shoal {

// a_{to,from}: the weight with which follower `to` hears `from` (0-based, kLeaderSender for the
// leader); 0 when there is no such link. O(log edges).
double link_weight(const TopologySpec& t, int to, int from);

// Sets a_{to,from}; a weight <= 0 removes the link. O(edges) at worst (one insertion).
void set_link_weight(TopologySpec& t, int to, int from, double weight);

// The links follower `to` hears, leader first, then by sender.
std::span<const TopologyEdge> links_to(const TopologySpec& t, int to);

}  // namespace shoal
