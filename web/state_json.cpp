#include "web/state_json.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "sim/report/fleet_summary.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {

namespace {

using nlohmann::json;
using Index = Eigen::Index;

constexpr std::size_t kWorstShown = 5;

json vec5_json(const Vec5& x) {
    return json::array({x(0), x(1), x(2), x(3), x(4)});
}

json summary_json(const FleetSummary& f) {
    return {
        {"min", f.min}, {"median", f.median}, {"p95", f.p95}, {"max", f.max}, {"count", f.count}};
}

// The norm of the position part (x, y, z) of column i of a minus b, NaN when a lacks it.
double position_gap(const Mat5X& a, const Vec5& b, Index i) {
    if (i >= a.cols()) return std::nan("");
    return (a.col(i).head<3>() - b.head<3>()).norm();
}

}  // namespace

json state_json(const Snapshot& s, const StateSelection& selection, const json* fleet) {
    const SeriesFrame frame = snapshot_frame(s);
    const auto n = static_cast<Index>(s.names.size());
    json vehicles = json::array();
    const auto add = [&](Index i) {
        json v = {{"index", i + 1}, {"name", s.names[static_cast<std::size_t>(i)]}};
        double values[5];
        // Every snapshot matrix has a column per follower (Runner::publish).
        for (const SampleSeries* series : selection.fields.series) {
            series->read(frame, i, values);
            v[series->state] = json::array({values[0], values[1], values[2], values[3], values[4]});
        }
        if (selection.fields.events) {
            v["events"] = static_cast<std::size_t>(i) < s.events.size()
                              ? json(s.events[static_cast<std::size_t>(i)])
                              : json(nullptr);
        }
        vehicles.push_back(std::move(v));
    };
    if (selection.vehicles) {
        for (const int i : *selection.vehicles) {
            if (i >= 0 && i < n) add(i);
        }
    } else {
        for (Index i = 0; i < n; ++i) add(i);
    }
    return {{"mission", s.mission_name},
            {"revision", s.revision},
            {"sequence", s.sequence},
            {"t", s.t},
            {"step", s.step},
            {"samples", s.samples},
            {"status", status_name(s.status)},
            {"divergence", s.divergence.empty() ? json(nullptr) : json(s.divergence)},
            {"paused", s.paused},
            {"rtf", s.rtf},
            {"measured_rtf", s.measured_rtf},
            {"leader", {{"p", vec5_json(s.leader.p)}, {"v", vec5_json(s.leader.v)}}},
            {"followers", n},
            {"fleet", fleet != nullptr ? *fleet : fleet_json(s)},
            {"vehicles", std::move(vehicles)}};
}

json fleet_json(const Snapshot& s) {
    const auto n = static_cast<Index>(s.names.size());
    std::vector<double> formation(static_cast<std::size_t>(n)), velocity(formation.size()),
        leader_estimate(formation.size()), disturbance(formation.size()), events(formation.size());
    for (Index i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        formation[k] =
            i < s.formation_error.cols() ? s.formation_error.col(i).head<3>().norm() : std::nan("");
        velocity[k] = position_gap(s.v, s.leader.v, i);
        leader_estimate[k] = position_gap(s.p_hat, s.leader.p, i);
        disturbance[k] = i < s.d_hat.cols() && i < s.d_true.cols()
                             ? (s.d_hat.col(i) - s.d_true.col(i)).norm()
                             : std::nan("");
        events[k] = k < s.events.size() ? static_cast<double>(s.events[k]) : std::nan("");
    }
    // The five farthest from their slots, worst first (NaN, a diverged follower, first of all).
    std::vector<std::size_t> order(formation.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const std::size_t shown = std::min(kWorstShown, order.size());
    const auto worse = [&](std::size_t a, std::size_t b) {
        const double x = formation[a], y = formation[b];
        if (std::isnan(x) != std::isnan(y)) return std::isnan(x);
        return x > y || (x == y && a < b);
    };
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(shown),
                      order.end(), worse);
    json worst = json::array();
    for (std::size_t k = 0; k < shown; ++k) {
        worst.push_back({{"index", order[k] + 1},
                         {"name", s.names[order[k]]},
                         {"formation_error", formation[order[k]]}});
    }
    return {{"followers", n},
            {"formation_error", summary_json(summarize(std::move(formation)))},
            {"velocity_error", summary_json(summarize(std::move(velocity)))},
            {"leader_estimate_error", summary_json(summarize(std::move(leader_estimate)))},
            {"disturbance_estimate_error", summary_json(summarize(std::move(disturbance)))},
            {"events", summary_json(summarize(std::move(events)))},
            {"worst", std::move(worst)}};
}

std::shared_ptr<const json> FleetJsonCache::get(const std::shared_ptr<const Snapshot>& snapshot) {
    const std::lock_guard lock(mutex_);
    const bool same = !snapshot_.owner_before(snapshot) && !snapshot.owner_before(snapshot_);
    if (!same || !json_) {
        json_ = std::make_shared<const json>(fleet_json(*snapshot));
        snapshot_ = snapshot;
    }
    return json_;
}

}  // namespace shoal
