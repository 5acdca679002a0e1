// Fleet summaries: the order statistics docs/scenario.md section 10 reports for a fleet.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "sim/report/fleet_summary.hpp"

namespace shoal {
namespace {

TEST(FleetSummary, OrderStatisticsInterpolateAsNumpy) {
    // numpy.percentile([5, 1, 4, 2, 3], [50, 95]) = [3.0, 4.8]
    const FleetSummary s = summarize({5, 1, 4, 2, 3});
    EXPECT_EQ(s.count, 5u);
    EXPECT_DOUBLE_EQ(s.min, 1);
    EXPECT_DOUBLE_EQ(s.median, 3);
    EXPECT_DOUBLE_EQ(s.p95, 4.8);
    EXPECT_DOUBLE_EQ(s.max, 5);
}

TEST(FleetSummary, SkipsNaNAndReportsEmptyAsNaN) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const FleetSummary s = summarize({nan, 2.0, nan, 4.0});
    EXPECT_EQ(s.count, 2u);
    EXPECT_DOUBLE_EQ(s.median, 3.0);
    const FleetSummary e = summarize({nan});
    EXPECT_EQ(e.count, 0u);
    EXPECT_TRUE(std::isnan(e.min) && std::isnan(e.median) && std::isnan(e.p95) &&
                std::isnan(e.max));
}

TEST(FleetSummary, SingleFollowerIsItsOwnSummary) {
    const FleetSummary s = summarize({0.25});
    EXPECT_DOUBLE_EQ(s.min, 0.25);
    EXPECT_DOUBLE_EQ(s.p95, 0.25);
    EXPECT_DOUBLE_EQ(s.max, 0.25);
}

TEST(FleetSummary, SelectionGivesTheSortedOrderStatistics) {
    // Ties and sizes whose 0.5 and 0.95 positions fall on and between order statistics.
    std::mt19937_64 rng(3);
    std::uniform_int_distribution<int> value(0, 40);
    for (const std::size_t n : {2u, 3u, 20u, 21u, 1000u, 10001u}) {
        std::vector<double> v(n);
        for (double& x : v) x = 0.25 * value(rng);
        const FleetSummary s = summarize(v);
        std::sort(v.begin(), v.end());
        EXPECT_EQ(s.min, v.front()) << n;
        EXPECT_EQ(s.max, v.back()) << n;
        EXPECT_EQ(s.median, quantile_sorted(v, 0.5)) << n;
        EXPECT_EQ(s.p95, quantile_sorted(v, 0.95)) << n;
    }
}

}  // namespace
}  // namespace shoal
