// The formation chart's glyphs, drawn into an ImGui draw list on a chart where north is up and
// east is right: a vehicle's triangle, the chart's legend, and a current's arrow; and the arrow
// itself, which the 3-D view draws too.
#pragma once

#include <imgui.h>

#include <Eigen/Dense>

namespace shoal {

// A vehicle heading psi (rad from north, clockwise) at `at`, `size` px, with its label.
void vehicle_glyph(ImDrawList* dl, ImVec2 at, double psi, float size, ImU32 colour,
                   const char* label);
// The legend in the chart's top left corner; `fleet` adds the selection's row.
void chart_legend(ImDrawList* dl, ImVec2 at, bool fleet);
// The water's velocity v (m/s, NED) as an arrow from `from`, pixels_per_mps long per m/s.
void current_arrow(ImDrawList* dl, ImVec2 from, const Eigen::Vector3d& v, float pixels_per_mps,
                   ImU32 colour);
// A line from `from` to `tip` with a 5 px head at `tip`; nothing if shorter than min_length px.
void screen_arrow(ImDrawList* dl, ImVec2 from, ImVec2 tip, ImU32 colour, float thickness,
                  float min_length);

// The toolbar's trail length (s of history drawn) and its Fit button, in the top and 3-D views.
void trail_and_fit(double& trail_seconds, bool& fitted);

}  // namespace shoal
