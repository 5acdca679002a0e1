#include "ui/history.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sim/report/fleet_summary.hpp"

namespace shoal {

namespace {

constexpr std::size_t kMaxRows = 20000;  // a cache this long drops its oldest rows in chunks
constexpr std::size_t kTrimRows = 2000;
constexpr int kPoseComponents = 5;
constexpr int kBandComponents = kPoseComponents + 1;  // the xyz infinity norm, then x y z theta psi

}  // namespace

const std::vector<std::string>& HistoryCache::series() {
    static const std::vector<std::string> names = {
        "formation_error", "velocity_error", "d", "d_hat", "p_hat_error", "p_hat", "U", "eta"};
    return names;
}

int HistoryCache::series_index(std::string_view name) {
    const auto& s = series();
    const auto it = std::find(s.begin(), s.end(), name);
    if (it == s.end())
        throw std::out_of_range("unknown history series '" + std::string(name) + "'");
    return static_cast<int>(it - s.begin());
}

void HistoryCache::clear(const Snapshot& snapshot, std::vector<int> held) {
    names_ = snapshot.names;
    held_ = std::move(held);
    slot_.assign(names_.size(), -1);
    for (std::size_t k = 0; k < held_.size(); ++k)
        slot_[static_cast<std::size_t>(held_[k])] = static_cast<int>(k);
    t_.clear();
    columns_.assign(series().size(), {});
    for (auto& c : columns_) c.assign(held_.size() * kPoseComponents, {});
    bands_.assign(series().size() * kBandComponents * 3, {});
    leader_.assign(kPoseComponents, {});
    events_.assign(names_.size(), {});
    triggered_.clear();
}

void HistoryCache::update(const RunSource& runner, const Snapshot& snapshot, bool reset,
                          const std::vector<int>& selection) {
    const int n = static_cast<int>(snapshot.names.size());
    std::vector<int> held;
    if (n <= kHoldEveryFollower) {
        for (int i = 0; i < n; ++i) held.push_back(i);
    } else {
        for (const int i : selection) {
            if (i >= 0 && i < n) held.push_back(i);
        }
        std::sort(held.begin(), held.end());
    }
    if (reset || snapshot.names != names_ || held != held_ ||
        (!t_.empty() && snapshot.t < t_.back())) {
        clear(snapshot, std::move(held));
    }
    std::vector<std::string> wanted = series();
    wanted.emplace_back("events");
    wanted.emplace_back("leader");
    const double since = t_.empty() ? -std::numeric_limits<double>::infinity() : t_.back();
    const std::vector<HistoryRow> rows = runner.history(wanted, since);
    const std::size_t width =
        series().size() * kPoseComponents * names_.size() + names_.size() + kPoseComponents;
    for (const HistoryRow& row : rows) {
        // The runner changed its layout under us (a new mission between two reads): start over.
        if (row.values.size() != width) {
            clear(snapshot, held_);
            return;
        }
        append(row);
    }
    trim();
}

void HistoryCache::append(const HistoryRow& row) {
    const std::size_t n = names_.size();
    t_.push_back(row.t);
    for (std::size_t s = 0; s < series().size(); ++s) {
        const double* x =
            row.values.data() + s * kPoseComponents * n;  // follower i's component k at 5 i + k
        for (std::size_t h = 0; h < held_.size(); ++h) {
            for (int k = 0; k < kPoseComponents; ++k) {
                columns_[s][h * kPoseComponents + k].push_back(
                    x[static_cast<std::size_t>(held_[h]) * kPoseComponents + k]);
            }
        }
        for (int k = -1; k < kPoseComponents; ++k) {
            scratch_.resize(n);
            for (std::size_t i = 0; i < n; ++i) {
                const double* p = x + i * kPoseComponents;
                scratch_[i] =
                    k >= 0 ? p[k] : std::max({std::abs(p[0]), std::abs(p[1]), std::abs(p[2])});
            }
            const FleetSummary f = summarize(scratch_);
            auto* b = &bands_[(s * kBandComponents + static_cast<std::size_t>(k + 1)) * 3];
            b[0].push_back(f.min);
            b[1].push_back(f.median);
            b[2].push_back(f.max);
        }
    }
    const double* events = row.values.data() + series().size() * kPoseComponents * n;
    std::size_t fired = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (events[i] > 0.5) events_[i].push_back(row.t), ++fired;
    }
    triggered_.push_back(n > 0 ? static_cast<double>(fired) / static_cast<double>(n) : 0.0);
    for (int k = 0; k < kPoseComponents; ++k)
        leader_[k].push_back(events[n + static_cast<std::size_t>(k)]);
}

void HistoryCache::trim() {
    if (t_.size() <= kMaxRows) return;
    const auto cut = static_cast<std::ptrdiff_t>(kTrimRows);
    const double first = t_[kTrimRows];
    auto drop = [&](std::vector<double>& c) { c.erase(c.begin(), c.begin() + cut); };
    drop(t_);
    drop(triggered_);
    for (auto& s : columns_) {
        for (auto& c : s) drop(c);
    }
    for (auto& c : bands_) drop(c);
    for (auto& c : leader_) drop(c);
    for (auto& e : events_) e.erase(e.begin(), std::lower_bound(e.begin(), e.end(), first));
}

bool HistoryCache::holds(int i) const {
    return i >= 0 && i < static_cast<int>(slot_.size()) && slot_[static_cast<std::size_t>(i)] >= 0;
}

std::span<const double> HistoryCache::follower(std::string_view series, int i, int k) const {
    if (!holds(i) || k < 0 || k >= kPoseComponents)
        throw std::out_of_range("follower or component not held");
    const auto slot = static_cast<std::size_t>(slot_[static_cast<std::size_t>(i)]);
    return columns_[static_cast<std::size_t>(series_index(series))]
                   [slot * kPoseComponents + static_cast<std::size_t>(k)];
}

FleetBand HistoryCache::band(std::string_view series, int k) const {
    if (k < -1 || k >= kPoseComponents) throw std::out_of_range("no such component");
    const auto* b = &bands_.at((static_cast<std::size_t>(series_index(series)) * kBandComponents +
                                static_cast<std::size_t>(k + 1)) *
                               3);
    return {b[0], b[1], b[2]};
}

std::span<const double> HistoryCache::leader(int k) const {
    return leader_.at(static_cast<std::size_t>(k));
}

std::span<const double> HistoryCache::event_times(int i) const {
    return events_.at(static_cast<std::size_t>(i));
}

}  // namespace shoal
