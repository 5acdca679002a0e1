#include "sim/report/timeline_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "sim/mission/mission_names.hpp"

namespace shoal {

void TimelineMetrics::on_actions(const std::vector<AppliedAction>& applied, std::size_t first_new,
                                 const Mission& m) {
    const auto name = [&](int i) { return m.vehicles.followers[std::size_t(i)].name; };
    for (std::size_t k = first_new; k < applied.size(); ++k) {
        const AppliedAction& a = applied[k];
        ActionReport report;
        report.index = a.index;
        report.t = a.t;
        report.action = name_of(kActionKinds, a.action);
        std::vector<int> newly, restored;
        std::set_difference(a.cut_off.begin(), a.cut_off.end(), cut_now_.begin(), cut_now_.end(),
                            std::back_inserter(newly));
        std::set_difference(cut_now_.begin(), cut_now_.end(), a.cut_off.begin(), a.cut_off.end(),
                            std::back_inserter(restored));
        const std::size_t r = reports_.size();
        for (const int i : newly) {
            report.cut_off.push_back(name(i));
            cuts_.push_back({r, i, a.t});
            for (auto& rec : recovering_) {
                if (std::binary_search(rec.followers.begin(), rec.followers.end(), i))
                    rec.closed = true;
            }
        }
        for (const int i : restored) {
            report.restored.push_back(name(i));
            for (auto& c : cuts_) {
                if (c.follower == i && c.until < 0) c.until = a.t;
            }
        }
        // A link back (or a follower back in reach): the formation's recovery is watched, every
        // follower the leader reaches now.
        const bool reconnects = a.action == ActionKind::link_up ||
                                a.action == ActionKind::links_up ||
                                a.action == ActionKind::vehicle_rejoin || !restored.empty();
        if (reconnects) {
            std::vector<int> reached;
            for (int i = 0; i < int(m.vehicles.followers.size()); ++i) {
                if (!std::binary_search(a.cut_off.begin(), a.cut_off.end(), i))
                    reached.push_back(i);
            }
            recovering_.push_back({r, std::move(reached), a.t, a.t, a.t});
            report.watched = true;
        }
        cut_now_ = a.cut_off;
        reports_.push_back(std::move(report));
    }
}

void TimelineMetrics::add(double t, const std::vector<double>& formation_error, double tolerance) {
    double& peak = reports_.back().peak_error;
    for (std::size_t i = 0; i < formation_error.size(); ++i) {
        if (std::binary_search(cut_now_.begin(), cut_now_.end(), int(i))) continue;
        if (std::isnan(peak) || formation_error[i] > peak) peak = formation_error[i];
    }
    for (auto& r : recovering_) {
        if (r.closed) continue;
        r.last_sample = t;
        for (const int i : r.followers) {
            if (!(formation_error[std::size_t(i)] <= tolerance)) r.last_outside = t;
        }
    }
}

std::vector<ActionReport> TimelineMetrics::finish(double t_end) const {
    std::vector<ActionReport> out = reports_;
    for (auto& report : out) report.cut_off_for.assign(report.cut_off.size(), 0.0);
    std::vector<std::size_t> filled(out.size(), 0);
    for (const auto& c : cuts_) {
        out[c.report].cut_off_for[filled[c.report]++] = (c.until < 0 ? t_end : c.until) - c.since;
    }
    for (const auto& r : recovering_) {
        // Within tolerance at the last sample watched: recovered after the last one outside it
        // (at once when none was).
        if (r.last_outside < r.last_sample) {
            out[r.report].recovery = r.last_outside - r.since;
        }
    }
    return out;
}

}  // namespace shoal
