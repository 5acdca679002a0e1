// The per-sample time series `shoal run` writes (timeseries.csv): time, the leader, and per
// follower its true and estimated states, d and d^, the held U, the event flag, e1, e2, s.
#pragma once

#include <ostream>

#include "sim/world.hpp"

namespace shoal {

void write_timeseries_header(std::ostream& out, const Model& m);
void write_timeseries_row(std::ostream& out, const SampleRecord& r);

}  // namespace shoal
