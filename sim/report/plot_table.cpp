#include "sim/report/plot_table.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>

#include "sim/live/sample_series.hpp"

namespace shoal {

namespace {

const std::array<PlotDefinition, 7> kPlots = {{
    {"position", "position error p - p0 - o, x y z (m)", {{"formation_error", 0, 3}}},
    {"angle", "angle error, theta psi (rad)", {{"formation_error", 3, 2}}},
    {"velocity", "velocity error v - v0, x y z (m/s)", {{"velocity_error", 0, 3}}},
    {"disturbance",
     "disturbance d and its estimate d_hat, x y z (m/s^2)",
     {{"d", 0, 3}, {"d_hat", 0, 3}}},
    {"leader",
     "the leader p0, the estimates p_hat and their error p_hat - p0, x y z (m)",
     {{"leader", 0, 3}, {"p_hat", 0, 3}, {"p_hat_error", 0, 3}}},
    {"control", "control input U, x y z (m/s^2)", {{"U", 0, 3}}},
    {"events", "1 at a sample where the follower's trigger fired", {{"events", 0, 1}}},
}};

void append_cell(std::string& out, double x) {
    if (std::isnan(x)) {
        out += "nan";
        return;
    }
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, r.ptr);
}

}  // namespace

std::span<const PlotDefinition> plot_definitions() {
    return kPlots;
}

const PlotDefinition* find_plot(std::string_view name) {
    for (const PlotDefinition& p : kPlots) {
        if (name == p.name) return &p;
    }
    return nullptr;
}

std::string plot_names() {
    std::string out;
    for (const PlotDefinition& p : kPlots) out += (out.empty() ? "" : ", ") + std::string(p.name);
    return out;
}

std::string plot_csv(const RunSource& run, const PlotDefinition& plot,
                     const std::vector<int>* followers) {
    const std::vector<std::string>& all = run.snapshot()->names;
    std::vector<std::string> names;
    if (followers == nullptr) {
        names = all;
    } else {
        for (const int i : *followers) names.push_back(all.at(static_cast<std::size_t>(i)));
    }
    // Which values of a history row (the plot's series, in order) go out, and their header.
    std::vector<std::size_t> picked;
    std::string out = "t";
    std::vector<std::string> series;
    std::size_t at = 0;
    for (const PlotSeries& p : plot.series) {
        const SampleSeries& s = *find_series(p.series);
        series.emplace_back(p.series);
        const bool leader = s.scope == SeriesScope::leader;
        const std::size_t blocks = leader ? 1 : names.size();
        for (std::size_t b = 0; b < blocks; ++b) {
            for (int k = p.first; k < p.first + p.count; ++k) {
                picked.push_back(at + b * static_cast<std::size_t>(s.width) +
                                 static_cast<std::size_t>(k));
                out += ',';
                out += leader ? std::string("leader") : names[b] + "_" + p.series;
                if (s.width > 1) out += std::string("_") + kAxisNames[k];
            }
        }
        at += blocks * static_cast<std::size_t>(s.width);
    }
    out += '\n';
    for (const HistoryRow& row :
         run.history(series, -std::numeric_limits<double>::infinity(), followers)) {
        append_cell(out, row.t);
        for (const std::size_t c : picked) {
            out += ',';
            append_cell(out, c < row.values.size() ? row.values[c] : NAN);
        }
        out += '\n';
    }
    return out;
}

}  // namespace shoal
