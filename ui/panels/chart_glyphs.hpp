// The formation chart's glyphs, drawn into an ImGui draw list on a chart where north is up and
// east is right: a vehicle's triangle, the chart's legend, and a current's arrow.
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

}  // namespace shoal
