// Shared linear-algebra shapes. Per-follower quantities are stored as 5 x n column blocks
// (one column per follower, rows x y z theta psi), so that the whole fleet's fractional powers
// are evaluated in one contiguous, vectorised pass.
#pragma once

#include <Eigen/Dense>

namespace shoal {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;
using Mat5X = Eigen::Matrix<double, 5, Eigen::Dynamic>;

}  // namespace shoal
