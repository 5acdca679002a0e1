// What a scenario timeline's faults did (docs/missions.md, "Timeline"): for each action, the
// followers it cut off from the leader and for how long, and, for an action that brought links
// back, its recovery: the time until the formation position error |p_i - o_i - p_0|inf of every
// follower the leader reaches came back within metrics.formation_position_tolerance for good.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sim/mission/mission.hpp"
#include "sim/mission/timeline_actions.hpp"

namespace shoal {

struct ActionReport {
    std::size_t index = 0;  // in the timeline
    double t = 0.0;         // when it took effect, s
    std::string action;
    std::vector<std::string> cut_off;   // the followers it cut off (names)
    std::vector<double> cut_off_for;    // how long each stayed cut off, s (to the run's end)
    std::vector<std::string> restored;  // the followers it brought back in the leader's reach
    // An action that brings links back (link_up, links_up, vehicle_rejoin, or any that
    // reconnects followers) has its recovery watched: the s until every follower the leader
    // reaches stayed within tolerance; nullopt: not by the run's end.
    bool watched = false;
    std::optional<double> recovery;
    // The largest formation position error of a follower the leader reaches, over the samples
    // from this action to the next, m (NaN: no sample).
    double peak_error = std::numeric_limits<double>::quiet_NaN();
};

class TimelineMetrics {
  public:
    // Actions applied[first_new..] have just taken effect in `m`.
    void on_actions(const std::vector<AppliedAction>& applied, std::size_t first_new,
                    const Mission& m);
    bool watching() const { return !reports_.empty(); }
    // A sample's formation position errors (one per follower), at time t.
    void add(double t, const std::vector<double>& formation_error, double tolerance);
    std::vector<ActionReport> finish(double t_end) const;

  private:
    struct Cut {
        std::size_t report;
        int follower;
        double since;
        double until = -1;  // < 0: still cut off
    };
    struct Recovery {
        std::size_t report;
        std::vector<int> followers;
        double since;
        double last_outside;  // the last sample time any was outside the tolerance
        double last_sample;
        bool closed = false;  // a later action cut one of them off again
    };
    std::vector<ActionReport> reports_;
    std::vector<Cut> cuts_;
    std::vector<int> cut_now_;  // sorted
    std::vector<Recovery> recovering_;
};

}  // namespace shoal
