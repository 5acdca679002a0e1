// The sparse topology's recipe expanded (TopologySpec::generator and ::leader_links in
// sim/mission/mission.hpp), and the written edge list as the difference between what the recipe
// gives and what the mission holds, so that saving gives back the compact form (docs/missions.md).
#pragma once

#include <span>
#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

// What the recipe gives over these followers (their offsets are the formation slots): the
// generator's links both ways, then the leader links, sorted by (to, from), no duplicates.
// Cost: ring, path, grid, complete O(links); nearest and geometric sweep the slots sorted by x.
// The parameters must be valid (validate_mission); an invalid generator gives no links.
std::vector<TopologyEdge> generated_edges(const TopologySpec& t,
                                          const std::vector<FollowerSpec>& followers);

// `base` with each of `written` applied in turn: a positive weight sets that link, 0 removes it.
// Both sorted by (to, from); the result is too. O(base + written).
std::vector<TopologyEdge> apply_written_edges(std::span<const TopologyEdge> base,
                                              std::span<const TopologyEdge> written);

// The inverse: the entries that turn `base` into `target` (changed or added links with their
// weights, removed ones with weight 0), sorted. apply_written_edges(base, result) == target.
std::vector<TopologyEdge> written_difference(std::span<const TopologyEdge> base,
                                             std::span<const TopologyEdge> target);

}  // namespace shoal
