// The console's one plotting widget, drawn on ImDrawList (Debian's Dear ImGui 1.86 has no plot
// add-on): time series with axes, ticks, legend and a hover read-out, panned and zoomed through
// a time window that linked plots share; and an event raster (one row per follower, a tick per
// trigger). Every panel that plots uses these two functions.
#pragma once

#include <imgui.h>

#include <cmath>
#include <span>
#include <string_view>

namespace shoal {

// The visible time range. Following, the right edge tracks the newest sample (and the window
// grows from t = 0 until it spans `span`); a drag or the wheel in a plot stops following, which
// is the plot's pause; a double-click follows again.
struct TimeWindow {
    double span = 60.0;  // s
    double end = 0.0;    // right edge, s
    bool follow = true;

    void track(double latest);  // call once a frame, before drawing
    double begin() const;
    double visible_span() const;

  private:
    double latest_ = 0.0;
};

struct PlotLine {
    std::string_view label;  // legend and read-out; lines sharing a label share a legend entry
    ImU32 colour = 0;
    std::span<const double> t, y;  // same length, t ascending
    bool dashed = false;           // estimates, dashed beside the true value they estimate
};

// A fleet band: the range [lo, hi] across followers shaded, its middle (the median) as a line.
struct PlotBand {
    std::string_view label;  // legend and read-out, e.g. "fleet (1000)"
    ImU32 colour = 0;
    std::span<const double> t, lo, mid, hi;  // same length, t ascending
};

struct PlotOptions {
    std::string_view title;
    std::string_view note;            // after the legend, e.g. "solid d, dashed d^"
    bool invert_y = false;            // depth grows downwards
    bool markers = false;             // points only (inter-event intervals)
    double cursor_t = NAN;            // a vertical marker, e.g. the current time in a preview
    std::span<const PlotBand> bands;  // drawn under the lines
    // A run compared with (docs/console.md, "Compare runs"): its lines drawn long-dashed under
    // the live ones, one legend entry `overlay_label`; each line's label names its vehicle.
    std::span<const PlotLine> overlay;
    std::string_view overlay_label;
};

// A plot of `size` (x <= 0: the available width) at the cursor.
void plot(const char* id, ImVec2 size, TimeWindow& window, std::span<const PlotLine> lines,
          const PlotOptions& options = {});

struct RasterRow {
    std::string_view label;
    ImU32 colour = 0;
    std::span<const double> times;    // ascending event times
    std::span<const double> weights;  // per event in [0, 1] (its tick's opacity); none: all 1
};

// One row per entry, a tick per event; the hover read-out gives the event time and the interval
// since the previous event of that row.
void event_raster(const char* id, ImVec2 size, TimeWindow& window, std::span<const RasterRow> rows,
                  std::string_view title = {});

// Tick spacing of 1, 2 or 5 x 10^k giving about `count` ticks over `range` (also used by the
// formation view's metre grid).
double nice_step(double range, int count);

}  // namespace shoal
