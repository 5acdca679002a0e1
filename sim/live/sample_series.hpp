// The sample series, listed once: name, width, meaning and how to read each
// one. The runner's history (GET /history, the console's plots), timeseries.csv of `shoal run`
// and the per-vehicle fields of GET /state are all laid out from this table, so a series added
// here appears everywhere, with its documentation, and nothing lists them again.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "control/types.hpp"
#include "sim/engine/leader.hpp"

namespace shoal {

// What a series is read from: a sample (SampleRecord) or a live snapshot. A matrix the source
// does not have is null, and no series that needs it is read from that source.
struct SeriesFrame {
    const LeaderState* leader = nullptr;
    const Mat5X* offsets = nullptr;  // the formation offsets in force
    const Mat5X *eta = nullptr, *v = nullptr, *p_hat = nullptr, *v_hat = nullptr;
    const Mat5X *d = nullptr, *d_hat = nullptr, *U = nullptr, *U_event = nullptr;
    const Mat5X *e1 = nullptr, *e2 = nullptr, *s = nullptr;
    const Mat5X* current = nullptr;            // the water's velocity at each follower
    const std::vector<char>* fired = nullptr;  // the trigger fired at this sample
};

enum class SeriesScope { follower, leader };

struct SampleSeries {
    const char* name;   // history series name (GET /history?series=)
    const char* csv;    // block name in timeseries.csv; null: not written there
    const char* state;  // field of each vehicle in GET /state; null: not there
    bool history;       // kept in the runner's history
    SeriesScope scope;  // per follower, or one for the leader
    int width;          // 5 (x y z theta psi) or 1
    const char* units;  // of each component, space-separated ("m m m rad rad"), for files
    const char* doc;    // one line, for docs and the OpenAPI document
    // Writes the `width` values of follower i (the leader's for leader scope: i is ignored).
    void (*read)(const SeriesFrame& f, Eigen::Index i, double* out);
};

// Every series, in the order of timeseries.csv's blocks and of the history's columns.
std::span<const SampleSeries> sample_series();
// The series of that history name, or null.
const SampleSeries* find_series(std::string_view name);
// The names of the series kept in the history, in table order.
const std::vector<std::string>& history_series_names();

struct SampleRecord;
// The frame of a sample, with the offsets in force (null: the series that need them are not read).
SeriesFrame sample_frame(const SampleRecord& r, const Mat5X* offsets);

inline constexpr const char* kAxisNames[5] = {"x", "y", "z", "theta", "psi"};

// eta - p0 - offset: follower i's formation error (docs/scenario.md section 1: the target is
// p0 + o_i).
inline Vec5 formation_error(const Mat5X& eta, const Mat5X& offsets, const Vec5& p0,
                            Eigen::Index i) {
    return eta.col(i) - offsets.col(i) - p0;
}

}  // namespace shoal
