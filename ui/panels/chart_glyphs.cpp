// The formation chart's glyphs (ui/panels/chart_glyphs.hpp).
#include "ui/panels/chart_glyphs.hpp"

#include <cmath>

#include "ui/theme.hpp"

namespace shoal {

void vehicle_glyph(ImDrawList* dl, ImVec2 at, double psi, float size, ImU32 colour,
                   const char* label) {
    // Heading psi from north, clockwise: on screen north is up and east is right.
    const float sx = static_cast<float>(std::sin(psi)), sy = static_cast<float>(-std::cos(psi));
    const ImVec2 nose(at.x + sx * size, at.y + sy * size);
    const ImVec2 left(at.x - sx * size * 0.6f + sy * size * 0.55f,
                      at.y - sy * size * 0.6f - sx * size * 0.55f);
    const ImVec2 right(at.x - sx * size * 0.6f - sy * size * 0.55f,
                       at.y - sy * size * 0.6f + sx * size * 0.55f);
    dl->AddTriangleFilled(nose, left, right, colour);
    dl->AddTriangle(nose, left, right, IM_COL32(0, 0, 0, 160), 1.0f);
    dl->AddText(ImVec2(at.x + size * 0.8f, at.y - size * 1.3f), colour, label);
}

void chart_legend(ImDrawList* dl, ImVec2 at, bool fleet) {
    const float x = at.x + 6, y = at.y + 4, lh = ImGui::GetTextLineHeight();
    const float rows = fleet ? 5.0f : 4.0f;
    dl->AddRectFilled(ImVec2(x - 3, y - 2), ImVec2(x + 170, y + lh * rows + 2),
                      IM_COL32(0, 0, 0, 120), 3.0f);
    vehicle_glyph(dl, ImVec2(x + 6, y + lh * 0.5f), 0.0, 6.0f, leader_colour(), "");
    dl->AddText(ImVec2(x + 16, y), leader_colour(), "leader, followers");
    dl->AddCircle(ImVec2(x + 6, y + lh * 1.5f), 5.0f, slot_colour(), 16, 1.5f);
    dl->AddText(ImVec2(x + 16, y + lh), leader_colour(), "slot p0 + o_i");
    dl->AddLine(ImVec2(x + 2, y + lh * 2.5f), ImVec2(x + 10, y + lh * 2.5f), leader_colour(), 1.5f);
    dl->AddLine(ImVec2(x + 6, y + lh * 2.1f), ImVec2(x + 6, y + lh * 2.9f), leader_colour(), 1.5f);
    dl->AddText(ImVec2(x + 16, y + lh * 2), leader_colour(), "estimate of the leader");
    dl->AddLine(ImVec2(x, y + lh * 3.5f), ImVec2(x + 12, y + lh * 3.5f), flash_colour(), 2.0f);
    dl->AddText(ImVec2(x + 16, y + lh * 3), leader_colour(), "event message in flight");
    if (fleet) {
        dl->AddCircle(ImVec2(x + 6, y + lh * 4.5f), 5.0f, IM_COL32(255, 255, 255, 200), 16, 1.5f);
        dl->AddText(ImVec2(x + 16, y + lh * 4), leader_colour(), "selected: links, slot, trail");
    }
}

void current_arrow(ImDrawList* dl, ImVec2 from, const Eigen::Vector3d& v, float pixels_per_mps,
                   ImU32 colour) {
    // North is up, east is right.
    const ImVec2 tip(from.x + static_cast<float>(v.y()) * pixels_per_mps,
                     from.y - static_cast<float>(v.x()) * pixels_per_mps);
    screen_arrow(dl, from, tip, colour, 1.2f, 1.0f);
}

void screen_arrow(ImDrawList* dl, ImVec2 from, ImVec2 tip, ImU32 colour, float thickness,
                  float min_length) {
    const float len = std::hypot(tip.x - from.x, tip.y - from.y);
    if (len < min_length) return;
    const ImVec2 u((tip.x - from.x) / len, (tip.y - from.y) / len);
    dl->AddLine(from, tip, colour, thickness);
    dl->AddTriangleFilled(tip, ImVec2(tip.x - u.x * 5 - u.y * 2.5f, tip.y - u.y * 5 + u.x * 2.5f),
                          ImVec2(tip.x - u.x * 5 + u.y * 2.5f, tip.y - u.y * 5 - u.x * 2.5f),
                          colour);
}

void trail_and_fit(double& trail_seconds, bool& fitted) {
    ImGui::SetNextItemWidth(90.0f);
    float trail = static_cast<float>(trail_seconds);
    if (ImGui::DragFloat("trail", &trail, 1.0f, 0.0f, 2000.0f, "%.0f s")) trail_seconds = trail;
    ImGui::SameLine();
    if (ImGui::Button("Fit")) fitted = true;
}

}  // namespace shoal
