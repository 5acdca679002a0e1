// Generated fleets (FleetSpec in sim/mission/mission.hpp): formation slots on a pattern, generated
// names, and a seeded initial-state scatter around the slots (docs/missions.md).
#pragma once

#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

// The offsets o_i of `count` followers on the pattern, in follower order (x, y in the
// horizontal plane; z and the angles 0). No slot is the leader's own (offset 0).
std::vector<Vec5Array> formation_slots(const FormationSpec& f, int count);

// Columns of a grid of `count`: the given number, or ceil(sqrt(count)) for 0.
int grid_columns(int columns, int count);

// The fleet's followers: name_prefix1..name_prefixN, offsets on the slots, initial states
// start + slot + scatter (positions and angles), every follower's nu the start's. The scatter
// draws five uniforms per follower in follower order from its own seed, so a fleet is the same
// on every platform.
std::vector<FollowerSpec> generate_fleet(const FleetSpec& fleet, int count,
                                         const LeaderSpec& leader);

}  // namespace shoal
