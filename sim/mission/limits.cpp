#include "sim/mission/limits.hpp"

#include <cmath>

#include "sim/mission/number_text.hpp"

namespace shoal {

std::string describe_range(const Range& r, std::string_view unit) {
    const std::string u = unit.empty() ? "" : " " + std::string(unit);
    const bool low = std::isfinite(r.min), high = std::isfinite(r.max);
    if (low && high && r.min == 0 && r.min_open && !r.max_open) {
        return "positive and at most " + short_number_text(r.max) + u;
    }
    if (low && high && r.min == 0 && !r.min_open && !r.max_open) {
        return "non-negative and at most " + short_number_text(r.max) + u;
    }
    if (low && high) {
        return std::string("in ") + (r.min_open ? "(" : "[") + short_number_text(r.min) + ", " +
               short_number_text(r.max) + (r.max_open ? ")" : "]") + u;
    }
    if (low) return (r.min_open ? "greater than " : "at least ") + short_number_text(r.min) + u;
    if (high) return (r.max_open ? "less than " : "at most ") + short_number_text(r.max) + u;
    return "any finite number";
}

}  // namespace shoal
