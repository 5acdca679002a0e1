// Where the timeline strip (ui/timeline_strip.hpp) puts its marks: time to pixels over the
// mission's span, and marks closer than a few pixels merged into one that counts them, so that a
// timeline of a thousand actions stays a row of legible marks at any width. Pure: no ImGui.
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
    double t = 0.0;     // when it acts: the applied time, else the planned one
    int kind = 0;       // ActionKind as an int (the colour)
    bool applied = false;
    std::size_t entry = 0;  // its place in the list the caller gave
};

enum class MarkFill { hollow, filled, mixed };  // planned, applied, some of each

struct StripMark {
    float x = 0.0f;                    // the mean of its items' positions
    std::vector<std::size_t> entries;  // the items' `entry`, in time order
    int kind = -1;                     // the items' common kind; -1 when they differ
    MarkFill fill = MarkFill::hollow;
};

// The marks, left to right: items sorted by time, and an item within `min_gap` px of the first
// item of the mark being built joins it (so that a mark never spans more than min_gap).
std::vector<StripMark> cluster_marks(std::vector<MarkItem> items, const StripScale& scale,
                                     float min_gap);

// The mark whose position is nearest to x within `reach` px, or -1.
int mark_at(const std::vector<StripMark>& marks, float x, float reach);

}  // namespace shoal
