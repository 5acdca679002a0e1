// Fleet summaries (docs/scenario.md section 10): a per-follower quantity over the whole fleet as
// its minimum, median, 95th percentile and maximum. One definition for the report, the API's state
// event, the console's fleet bands and the sweeps.
#pragma once

#include <cstddef>
#include <vector>

namespace shoal {

struct FleetSummary {
    double min = 0, median = 0, p95 = 0, max = 0;
    std::size_t count = 0;  // values summarised (NaNs are skipped)
};

// Percentiles by linear interpolation between order statistics (numpy's default). Takes the
// values by copy: it partially sorts them. An empty (or all-NaN) input gives NaNs and count 0.
FleetSummary summarize(std::vector<double> values);

// The q-quantile (0 <= q <= 1) of `sorted`, ascending and NaN-free, as summarize computes it.
double quantile_sorted(const std::vector<double>& sorted, double q);

}  // namespace shoal
