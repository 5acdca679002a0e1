// Fleet summaries: the order statistics SCENARIO.md section 10 reports for a fleet.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim/fleet_summary.hpp"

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

}  // namespace
}  // namespace shoal
