// The 3-D view's depth grid: a square grid at a round depth just below the deepest vehicle (NED:
// z down), the sea surface's outline above it, and a depth scale from the surface down to the
// grid at one corner, labelled in metres. Ten or so lines a side at any extent.
#pragma once

#include <imgui.h>

#include "ui/view3d/camera.hpp"

namespace shoal::view3d {

struct DepthGrid {
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // the grid's square, m (north, east)
    double step = 1;                        // between its lines, m
    double floor = 1;                       // its depth z, m
    double depth_step = 1;                  // between the scale's ticks, m
};

// The grid under the box lo..hi (finite; the view's scene).
DepthGrid depth_grid(const Vec3& lo, const Vec3& hi);

void draw_depth_grid(ImDrawList* dl, const Projector& project, const DepthGrid& grid);

}  // namespace shoal::view3d
