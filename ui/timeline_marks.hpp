// Where the timeline strip (ui/timeline_strip.hpp) puts its marks: time to pixels over the
// mission's span, and actions closer than a few pixels merged into one mark that counts them and
// spans them, so that a timeline of a thousand actions stays a row of legible marks at any
// width (a burst is a dot, a long series one bar). Pure: no ImGui.
#pragma once

#include <cstddef>
#include <vector>

namespace shoal {

// The strip's time axis: [t0, t1] s drawn over [x0, x1] px.
struct StripScale {
    double t0 = 0.0, t1 = 1.0;
    float x0 = 0.0f, x1 = 1.0f;
    // Clamped to the strip: an action before t0 or after t1 sits at its edge.
    float x(double t) const;
    double t(float x) const;
};

// One action as the strip sees it.
struct MarkItem {
    double t = 0.0;  // when it acts: the applied time, else the planned one
    int kind = 0;    // ActionKind as an int (the colour)
    bool applied = false;
    std::size_t entry = 0;  // its place in the list the caller gave
};

enum class MarkFill { hollow, filled, mixed };  // planned, applied, some of each

struct StripMark {
    float x = 0.0f;                    // the mean of its items' positions
    float x_min = 0.0f, x_max = 0.0f;  // its first and last item's
    std::vector<std::size_t> entries;  // the items' `entry`, in time order
    int kind = -1;                     // the items' common kind; -1 when they differ
    MarkFill fill = MarkFill::hollow;
};

// The marks, left to right: items sorted by time, and an item within `min_gap` px of the last
// item of the mark being built joins it (so that two marks are always more than min_gap apart).
std::vector<StripMark> cluster_marks(std::vector<MarkItem> items, const StripScale& scale,
                                     float min_gap);

// The mark whose span is nearest to x within `reach` px, or -1.
int mark_at(const std::vector<StripMark>& marks, float x, float reach);

}  // namespace shoal
