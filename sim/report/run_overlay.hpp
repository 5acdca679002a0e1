// A second run shown beside the live one (docs/console.md, "Compare runs"): its history, read
// once from a recording (record/recording_overlay.hpp) or from the timeseries.csv of a
// `shoal run --out` folder (read_results_overlay below), and never changed after. The plots draw
// it dashed, on its own time axis, matching vehicles by name; a series the source does not hold
// is absent, and `notes` says why.
#pragma once

#include <cstddef>
#include <map>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/live/run_source.hpp"

namespace shoal {

// At most this many values (samples x columns) are held: fleet-1000 over 800 s would be 3 GB.
inline constexpr std::size_t kMaxOverlayValues = std::size_t{24} << 20;

// A source that cannot be an overlay, and why; the message names the source. `code` is the
// API's error type: not_found, forbidden_path (a name that would leave the missions folder),
// wrong_format, too_large, no_vehicle_in_common.
struct OverlayRefused : std::runtime_error {
    explicit OverlayRefused(const std::string& message, const char* code_ = "wrong_format")
        : std::runtime_error(message), code(code_) {}
    const char* code;
};

struct RunOverlay {
    std::string name;                   // the legend's, e.g. "paper-delay2"
    std::string source;                 // the file or folder as it was named
    std::vector<std::string> vehicles;  // the followers' names
    std::vector<double> t;              // ascending
    // Per history series (sim/live/sample_series.hpp) it holds: its columns in history_columns'
    // order (per follower its `width` components; the leader's `width` for a leader series).
    std::map<std::string, std::vector<std::vector<double>>, std::less<>> series;
    std::vector<std::string> notes;  // what it lacks and why, for the console and GET /compare

    bool holds(std::string_view s) const { return series.find(s) != series.end(); }
    // Component k of vehicle `name`'s series; empty when the overlay has no such vehicle/series.
    std::span<const double> follower(std::string_view s, std::string_view name, int k) const;
    std::span<const double> leader(std::string_view s, int k) const;
};

// Gathers history rows (history_row's stored layout: every history series, `vehicles` followers)
// into an overlay. Rows must come in ascending t; the first that does not (a reset) ends it,
// with a note. Throws OverlayRefused when there is no row or it would exceed kMaxOverlayValues.
class OverlayBuilder {
  public:
    OverlayBuilder(std::string name, std::string source, std::vector<std::string> vehicles);
    // False once a row went back in time (the rest is ignored).
    bool add(const HistoryRow& row);
    void note(std::string text) { overlay_.notes.push_back(std::move(text)); }
    RunOverlay finish();

  private:
    RunOverlay overlay_;
    std::vector<std::vector<double>*> columns_;  // the stored layout's columns, in order
    bool ended_ = false;
};

// The overlay of a `shoal run --out` folder's timeseries.csv (the wide layout): the series it
// holds, and those computed from them (velocity_error = v - v0, p_hat_error = p_hat - p0,
// v_hat_error = v_hat - v0). formation_error needs the offsets in force, which the file does not
// hold: it is absent, with a note. Throws OverlayRefused (no timeseries.csv, the tidy layout, a
// header or row it cannot read).
RunOverlay read_results_overlay(const std::string& folder, std::string name);

}  // namespace shoal
