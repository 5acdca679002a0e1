// Minimum separation (docs/scenario.md section 10): the smallest distance |p_i - p_j| (x, y, z of
// the true positions) between any two vehicles, the leader included. A safety figure: the article's
// controller keeps no distance. Found with a uniform grid, so that a sample of a fleet of
// 10 000 costs about linear time, not the 5 10^7 pairs.
#pragma once

#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "control/types.hpp"

namespace shoal {

struct Separation {
    double distance = std::numeric_limits<double>::infinity();
    int a = -2, b = -2;  // the pair: -1 is the leader, else a 0-based follower; -2: none
    double time = std::numeric_limits<double>::quiet_NaN();
    bool found() const { return a > -2; }
};

// Reused between calls (one per accumulator), so that samples allocate nothing once grown.
struct SeparationGrid {
    std::vector<std::pair<std::uint64_t, int>> cells;  // (cell key, vehicle), sorted
    Eigen::Matrix3Xd points;
    std::vector<int> column;
    double cell_hint = 0.0;  // the last answer: the next sample's grid starts from it
};

// The closest pair among the followers (columns of eta, rows x y z) and the leader at p0.
// Non-finite positions are skipped (a diverged run reports up to its divergence).
Separation closest_pair(const Mat5X& eta, const Vec5& leader_p, double t, SeparationGrid& grid);

// The same by comparing every pair: the reference the tests check the grid against.
Separation closest_pair_brute_force(const Mat5X& eta, const Vec5& leader_p, double t);

}  // namespace shoal
