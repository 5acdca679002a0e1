// The plotted history, pulled from Runner::history a frame at a time and held as columns (one
// contiguous vector per column, as plots want them). A fleet of any size is held in bounded
// memory: every sample's fleet band (min, median, max over the followers,
// sim/report/fleet_summary.hpp) of each plotted quantity, every follower's trigger times, and the
// full series only of the followers drawn one by one: all of a small fleet, the selection of a
// large one.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sim/live/runner.hpp"

namespace shoal {

// Fleets up to this size keep every follower's series (trails and lines for all of them).
inline constexpr int kHoldEveryFollower = 64;

// A quantity across the fleet at each sample: three columns beside HistoryCache::t().
struct FleetBand {
    std::span<const double> min, median, max;
};

class HistoryCache {
  public:
    // The per-follower series the cache holds (Runner::series_names), in this order.
    static const std::vector<std::string>& series();

    // Appends the rows newer than the newest held; starts over after a reset, a new fleet, or
    // when `selection` asks for followers it does not hold (their past is pulled whole then).
    void update(const RunSource& runner, const Snapshot& snapshot, bool reset,
                const std::vector<int>& selection);

    std::span<const double> t() const { return t_; }
    // Component k (x y z theta psi) of follower i's series; throws std::out_of_range unless held.
    std::span<const double> follower(std::string_view series, int i, int k) const;
    bool holds(int i) const;
    // The fleet band of component k of a series; k = -1: of max(|x|, |y|, |z|).
    FleetBand band(std::string_view series, int k) const;
    std::span<const double> leader(int k) const;
    std::span<const double> event_times(
        int i) const;  // samples at which follower i's trigger fired
    std::span<const double> triggered() const {
        return triggered_;
    }  // share of the fleet, each sample
    int followers() const { return static_cast<int>(names_.size()); }
    std::size_t size() const { return t_.size(); }

  private:
    static int series_index(std::string_view series);
    void clear(const Snapshot& snapshot, std::vector<int> held);
    void append(const HistoryRow& row);
    void trim();

    std::vector<std::string> names_;
    std::vector<int> held_;  // followers whose series are held, ascending
    std::vector<int> slot_;  // follower -> its place in held_, or -1
    std::vector<double> t_;
    std::vector<std::vector<std::vector<double>>> columns_;  // [series][slot * 5 + k]: a column
    std::vector<std::vector<double>> bands_;   // [series][(k + 1) * 3 + {min, median, max}]
    std::vector<std::vector<double>> leader_;  // [k]
    std::vector<std::vector<double>> events_;  // [follower]: trigger times
    std::vector<double> triggered_;
    std::vector<double> scratch_;
};

}  // namespace shoal
