// The two non-finite doubles the tests feed to the code under test, by name.
#pragma once

#include <limits>

namespace shoal {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace shoal
