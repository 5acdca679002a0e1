// One row of runs.csv per point: the columns are listed once here (name and how a run gives
// it), and the header, the rows, the docs and the report script all follow this list.
#pragma once

#include <string>
#include <vector>

#include "sim/live/run.hpp"
#include "sim/mission/mission.hpp"
#include "study/sweep_spec.hpp"

namespace shoal {

// How a point ended: run to its end, diverged, or refused by validation ("invalid" rows).
struct PointOutcome {
    const Mission* mission = nullptr;  // null for an invalid point
    RunResult result;
    std::string invalid_reason;
};

// A column after index and the axes, and the one-line meaning docs/sweeps.md lists.
struct RowColumn {
    std::string name;
    std::string doc;
};
const std::vector<RowColumn>& row_columns();
bool is_row_column(const std::string& name);

// "index,<axes...>,seed,status,..." (no newline). The seed column is left out when an axis is
// the seed itself (path "seed", named "seed").
std::string row_header(const SweepSpec& spec);
// The point's row (no newline): numbers in their shortest round-trip form, "never" for a time
// that never settled, empty for undefined, text quoted as CSV needs.
std::string format_row(const SweepSpec& spec, const SweepPoint& point, const PointOutcome& outcome);

// CSV quoting (RFC 4180) where needed, and its inverse for one row.
std::string csv_field(const std::string& text);
std::vector<std::string> split_csv_row(const std::string& row);

}  // namespace shoal
