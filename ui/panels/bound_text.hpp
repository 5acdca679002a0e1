// A fixed-time bound (T_d, T_e, T_s of docs/scenario.md, sections 3 to 5) as the gains and the
// topology panels print it: seconds to a tenth, or infinity where the bound does not hold.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

namespace shoal {

inline std::string bound_seconds(double v) {
    if (!std::isfinite(v)) return "\u221E";
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", v);
    return text;
}

}  // namespace shoal
