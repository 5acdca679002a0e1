// The scenario missions' timelines (missions/faults/, missions/survey/): for each action that took
// effect, how large the formation error grew until the next one, who was cut off from the leader
// and for how long, and how long the formation took to recover once links came back
// (sim/report/timeline_metrics.hpp; docs/missions.md, "Timeline").
#include <algorithm>
#include <cmath>
#include <string>

#include "study/compare_report.hpp"

namespace shoal::compare {

namespace {

// At most this many names in a cell; the rest as a count.
constexpr std::size_t kNamesShown = 4;

// "AUV2 (150.0 s)", or "AUV5, AUV15, AUV25, AUV35 and 6 more (600.0 s each)" when every one was
// cut off as long, else each with its own time.
std::string cut_off_cell(const ActionReport& a) {
    if (a.cut_off.empty()) return "-";
    const bool same = std::all_of(a.cut_off_for.begin(), a.cut_off_for.end(), [&](double t) {
        return std::abs(t - a.cut_off_for.front()) < 1e-9;
    });
    std::string out;
    const std::size_t shown = std::min(a.cut_off.size(), kNamesShown);
    for (std::size_t k = 0; k < shown; ++k) {
        if (k > 0) out += ", ";
        out += a.cut_off[k];
        if (!same && k < a.cut_off_for.size()) {
            out += ' ';
            out += seconds(a.cut_off_for[k]);
        }
    }
    if (a.cut_off.size() > shown)
        out += " and " + std::to_string(a.cut_off.size() - shown) + " more";
    if (same && !a.cut_off_for.empty())
        out += " (" + seconds(a.cut_off_for.front()) + (a.cut_off.size() > 1 ? " each)" : ")");
    return out;
}

std::string recovery_cell(const ActionReport& a) {
    if (!a.watched) return "-";
    return a.recovery ? seconds(*a.recovery) : "not by the end";
}

}  // namespace

void timeline(const Suite& s, Report& r) {
    std::string body =
        "Every run whose mission has a timeline, one row per action as it took effect. *Peak* is "
        "the largest formation position error `|p_i - o_i - p_0|inf` of a follower the leader "
        "reaches, from this action to the next (for a formation change at a turn: through its "
        "transition and the turn). *Cut off*: the followers the action left with no path of "
        "links from the leader, and for how long. *Recovery*, for an action that brings links "
        "back: the time until every follower the leader reaches stayed within "
        "`metrics.formation_position_tolerance` (docs/missions.md, \"Timeline\").\n\n";
    int missions = 0;
    for (const auto& run : s.runs()) {
        const RunMetrics& m = run.metrics;
        if (m.actions.empty()) continue;
        ++missions;
        std::vector<std::vector<std::string>> rows;
        for (const auto& a : m.actions) {
            rows.push_back({"timeline[" + std::to_string(a.index) + "]", seconds(a.t), a.action,
                            std::isnan(a.peak_error) ? "-" : num(a.peak_error, 3) + " m",
                            cut_off_cell(a), recovery_cell(a)});
        }
        body +=
            "### `" + run.id + "` (" + outcome(m) +
            "; steady formation error, worst follower, cut-off ones included: " +
            num(m.steady[kFormationPosition], 3) + " m)\n\n" +
            table({"action", "at", "kind", "peak formation error", "cut off", "recovery"}, rows) +
            "\n";
    }
    if (missions == 0) body += "No run had a timeline.\n";
    r.sections.push_back({"timeline", "Scenario timelines: turns, faults and recovery", body});
}

}  // namespace shoal::compare
