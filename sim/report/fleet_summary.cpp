#include "sim/report/fleet_summary.hpp"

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

namespace {
// quantile_sorted's interpolation between the order statistics at floor(pos) and the next, found
// by nth_element (which reorders `values`) and the least of what lies above it.
double quantile_selected(std::vector<double>& values, double q) {
    const double pos = q * double(values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const auto at = values.begin() + static_cast<std::ptrdiff_t>(lo);
    std::nth_element(values.begin(), at, values.end());
    const double low = *at;
    const double high = lo + 1 < values.size() ? *std::min_element(at + 1, values.end()) : low;
    const double w = pos - double(lo);
    return low + w * (high - low);
}
}  // namespace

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
    // The order statistics by selection, O(n), not a sort: the API's /state of 10 000 followers
    // makes five summaries (docs/performance.md). The same values as quantile_sorted's.
    const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
    s.min = *lo;
    s.max = *hi;
    s.median = quantile_selected(values, 0.5);
    s.p95 = quantile_selected(values, 0.95);
    return s;
}

}  // namespace shoal
