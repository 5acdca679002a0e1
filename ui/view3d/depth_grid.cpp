#include "ui/view3d/depth_grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "ui/plot.hpp"
#include "ui/theme.hpp"
#include "ui/view3d/screen_point.hpp"

namespace shoal::view3d {

namespace {

constexpr int kLines = 8;  // about this many grid lines a side (nice_step)
constexpr int kMaxLines = 40;

void line(ImDrawList* dl, const Projector& project, const Vec3& a, const Vec3& b, ImU32 colour,
          float thickness = 1.0f) {
    if (const auto seg = project.segment(a, b))
        dl->AddLine(to_imvec(seg->first), to_imvec(seg->second), colour, thickness);
}

void label(ImDrawList* dl, const Projector& project, const Vec3& p, ImU32 colour,
           const char* text) {
    const Projected q = project(p);
    if (q.visible) dl->AddText(ImVec2(to_imvec(q.at).x + 3, to_imvec(q.at).y - 7), colour, text);
}

}  // namespace

DepthGrid depth_grid(const Vec3& lo, const Vec3& hi) {
    DepthGrid g;
    const double extent = std::clamp(std::max(hi.x() - lo.x(), hi.y() - lo.y()), 10.0, 1e7);
    g.step = nice_step(extent * 1.2, kLines);
    const double margin = 0.1 * extent;
    g.x0 = std::floor((lo.x() - margin) / g.step) * g.step;
    g.x1 = std::ceil((hi.x() + margin) / g.step) * g.step;
    g.y0 = std::floor((lo.y() - margin) / g.step) * g.step;
    g.y1 = std::ceil((hi.y() + margin) / g.step) * g.step;
    const double deepest = std::clamp(hi.z(), 0.0, 1e7);
    g.depth_step = nice_step(std::max(deepest - std::min(lo.z(), 0.0), 1.0), 4);
    g.floor = (std::floor(deepest / g.depth_step) + 1.0) * g.depth_step;
    return g;
}

void draw_depth_grid(ImDrawList* dl, const Projector& project, const DepthGrid& g) {
    const ImU32 grid = IM_COL32(170, 200, 230, 40), surface = IM_COL32(90, 160, 230, 70);
    const ImU32 text = (muted_colour() & ~IM_COL32_A_MASK) | (200u << IM_COL32_A_SHIFT);
    const int nx = static_cast<int>(std::lround((g.x1 - g.x0) / g.step));
    const int ny = static_cast<int>(std::lround((g.y1 - g.y0) / g.step));
    if (nx < 1 || ny < 1 || nx > kMaxLines || ny > kMaxLines) return;
    char buffer[48];
    for (int k = 0; k <= nx; ++k) {
        const double x = g.x0 + k * g.step;
        line(dl, project, Vec3(x, g.y0, g.floor), Vec3(x, g.y1, g.floor), grid);
        std::snprintf(buffer, sizeof buffer, "x %g", std::abs(x) < 1e-9 ? 0.0 : x);
        label(dl, project, Vec3(x, g.y0, g.floor), text, buffer);
    }
    for (int k = 0; k <= ny; ++k) {
        const double y = g.y0 + k * g.step;
        line(dl, project, Vec3(g.x0, y, g.floor), Vec3(g.x1, y, g.floor), grid);
        if (k > 0) {
            std::snprintf(buffer, sizeof buffer, "y %g", std::abs(y) < 1e-9 ? 0.0 : y);
            label(dl, project, Vec3(g.x0, y, g.floor), text, buffer);
        }
    }
    // The surface, z = 0, outlined over the grid's square.
    const Vec3 corners[4] = {{g.x0, g.y0, 0}, {g.x1, g.y0, 0}, {g.x1, g.y1, 0}, {g.x0, g.y1, 0}};
    for (int k = 0; k < 4; ++k) line(dl, project, corners[k], corners[(k + 1) % 4], surface);
    // The depth scale at the corner (x1, y1), the one without x or y labels: the surface down to
    // the grid, a tick a step.
    const Vec3 top(g.x1, g.y1, 0.0);
    line(dl, project, top, Vec3(g.x1, g.y1, g.floor), IM_COL32(200, 220, 240, 150), 1.5f);
    // Labels a line of text apart at least, the grid's depth always.
    const int ticks = std::min(static_cast<int>(std::lround(g.floor / g.depth_step)), kMaxLines);
    const float spacing = ImGui::GetTextLineHeight();
    float last_y = -1e9f;
    for (int k = ticks; k >= 0; --k) {
        const double z = k * g.depth_step;
        line(dl, project, Vec3(g.x1, g.y1 + 0.15 * g.step, z), Vec3(g.x1, g.y1, z),
             IM_COL32(200, 220, 240, 150));
        const Projected q = project(Vec3(g.x1, g.y1, z));
        if (!q.visible || (k != ticks && std::abs(static_cast<float>(q.at.y) - last_y) < spacing))
            continue;
        last_y = static_cast<float>(q.at.y);
        std::snprintf(buffer, sizeof buffer, k == ticks ? "z %g m (grid)" : "z %g", z);
        label(dl, project, Vec3(g.x1, g.y1, z), text, buffer);
    }
}

}  // namespace shoal::view3d
