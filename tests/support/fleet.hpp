// Test fleets of any size, made in C++ from the paper mission: followers AUV1..AUVn on a square
// grid of slots around the leader, each starting a little off its slot, a ring topology (each
// hears its two neighbours) with a leader link every tenth follower, local coupling. For the
// console's and the server's large-N tests.
#pragma once

#include "sim/mission/mission.hpp"

namespace shoal {

inline constexpr double kFleetSpacing = 8.0;  // m between neighbouring slots

Mission make_test_fleet(int followers);

}  // namespace shoal
