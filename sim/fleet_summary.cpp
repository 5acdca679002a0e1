#include "sim/fleet_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shoal {

double quantile_sorted(const std::vector<double>& sorted, double q) {
    if (sorted.empty()) return std::numeric_limits<double>::quiet_NaN();
    const double pos = q * double(sorted.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
    const double w = pos - double(lo);
    return sorted[lo] + w * (sorted[hi] - sorted[lo]);
}

FleetSummary summarize(std::vector<double> values) {
    values.erase(
        std::remove_if(values.begin(), values.end(), [](double v) { return std::isnan(v); }),
        values.end());
    FleetSummary s;
    s.count = values.size();
    if (values.empty()) {
        const double nan = std::numeric_limits<double>::quiet_NaN();
        s.min = s.median = s.p95 = s.max = nan;
        return s;
    }
    // Fleets of 10 000: a full sort is 10^5 comparisons, well under a millisecond.
    std::sort(values.begin(), values.end());
    s.min = values.front();
    s.max = values.back();
    s.median = quantile_sorted(values, 0.5);
    s.p95 = quantile_sorted(values, 0.95);
    return s;
}

}  // namespace shoal
