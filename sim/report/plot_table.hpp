// What each of the console's plots shows (docs/console.md, "Plots"), listed once: the plots
// panel draws these series, its "CSV" button saves them and GET /api/v1/plots/{name} serves
// them, so the file holds exactly what the plot draws (every follower, or those asked for).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/live/run_source.hpp"

namespace shoal {

// Components [first, first + count) of a history series (sim/live/sample_series.hpp).
struct PlotSeries {
    const char* series;
    int first = 0, count = 1;
};

struct PlotDefinition {
    const char* name;  // position, angle, velocity, disturbance, leader, control, events
    const char* doc;   // one line, for docs and the OpenAPI document
    std::vector<PlotSeries> series;
};

std::span<const PlotDefinition> plot_definitions();
const PlotDefinition* find_plot(std::string_view name);
std::string plot_names();  // "position, angle, ...", for messages

// The plot's data as CSV: a header `t,COLUMN,...` (a follower's column NAME_SERIES_AXIS, or
// NAME_SERIES for a one-wide series, as timeseries.csv names them; the leader's leader_AXIS),
// then one row per sample of the run's history. Numbers in the shortest form that reads back
// to the same double (std::to_chars), so the file's values equal GET /history's. `followers`:
// 0-based, all when null.
std::string plot_csv(const RunSource& run, const PlotDefinition& plot,
                     const std::vector<int>* followers = nullptr);

}  // namespace shoal
