// The per-sample time series `shoal run` writes (timeseries.csv): time, the leader, and per
// follower its true and estimated states, d and d^, the applied U, the U of its last event
// (the staircase the trigger holds or broadcasts), e1, e2, s, and the event flag.
#pragma once

#include <ostream>

#include "sim/engine/world.hpp"

namespace shoal {

void write_timeseries_header(std::ostream& out, const Model& m);
void write_timeseries_row(std::ostream& out, const SampleRecord& r);

}  // namespace shoal
