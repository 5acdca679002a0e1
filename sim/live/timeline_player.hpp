// A mission's timeline played in a run (docs/missions.md, "Timeline"): before each step, the
// actions whose time has come are applied to the running mission (sim/mission/
// timeline_actions.hpp) and a formation change under way moves the offsets; the run then
// rebinds its world to the changed mission (sim/live/world_rebind.hpp), the same way a live edit is
// applied. Between two actions a step costs one comparison.
#pragma once

#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "sim/mission/mission.hpp"
#include "sim/mission/timeline_actions.hpp"

namespace shoal {

class TimelinePlayer {
  public:
    explicit TimelinePlayer(std::vector<TimelineAction> plan) : plan_(std::move(plan)) {}

    // Whether anything is due at simulated time t (an action, or a blend under way).
    bool due(double t) const { return blend_ || (next_ < plan_.size() && plan_[next_].at <= t); }
    // Applies what is due at t to `running`; true when it changed. The mission was validated
    // with its timeline (validate_timeline), so an action that throws here is a defect.
    bool advance(Mission& running, double t);

    const std::vector<TimelineAction>& plan() const { return plan_; }
    std::size_t applied_count() const { return next_; }
    const std::vector<AppliedAction>& applied() const { return applied_; }
    // A new plan whose first applied_count() actions are the ones already applied; false
    // (and nothing changed) otherwise.
    bool replan(std::vector<TimelineAction> plan);

  private:
    std::vector<TimelineAction> plan_;
    std::size_t next_ = 0;
    std::optional<FormationBlend> blend_;
    std::vector<AppliedAction> applied_;
};

}  // namespace shoal
