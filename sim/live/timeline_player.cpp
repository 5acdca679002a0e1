#include "sim/live/timeline_player.hpp"

#include "sim/mission/json_fields.hpp"

namespace shoal {

bool TimelinePlayer::advance(Mission& running, double t) {
    bool changed = false;
    while (next_ < plan_.size() && plan_[next_].at <= t) {
        const TimelineAction& a = plan_[next_];
        if (auto blend = apply_action(running, a, index_path("timeline", next_))) {
            blend_ = std::move(blend);
        }
        applied_.push_back({next_, t, a.action, cut_off_followers(running)});
        ++next_;
        changed = true;
    }
    if (blend_) {
        blend_offsets(running, *blend_, t);
        if (t >= blend_->end) blend_.reset();
        changed = true;
    }
    return changed;
}

bool TimelinePlayer::replan(std::vector<TimelineAction> plan) {
    if (plan.size() < next_) return false;
    for (std::size_t k = 0; k < next_; ++k) {
        if (!(plan[k] == plan_[k])) return false;
    }
    plan_ = std::move(plan);
    return true;
}

}  // namespace shoal
