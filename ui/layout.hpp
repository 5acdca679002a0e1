// Where each panel sits. The console has a fixed tiling (no docking in Dear ImGui 1.86), computed
// from the display size; tests use the same rectangles to check that every panel is drawn where
// it belongs.
#pragma once

#include <imgui.h>

#include <array>
#include <optional>
#include <string_view>

namespace shoal {

enum class PanelId {
    mission,
    formation,
    topology,
    offsets,
    delays,
    disturbances,
    gains,
    plots,
    metrics,
    view3d
};
inline constexpr int kPanelCount = 10;

struct PanelInfo {
    PanelId id;
    const char* name;  // command-line name: `shoal snapshot --panel NAME`
    const char* title;
};

const std::array<PanelInfo, kPanelCount>& panels();
const PanelInfo& panel_info(PanelId id);
std::optional<PanelId> find_panel(std::string_view name);

struct Rect {
    ImVec2 min, max;
    float width() const { return max.x - min.x; }
    float height() const { return max.y - min.y; }
};

// The windows of the console. The editors share two windows, one tab per panel.
enum class WindowId { mission, formation, metrics, plots, formation_editors, control_editors };
inline constexpr int kWindowCount = 6;

struct WindowInfo {
    WindowId id;
    const char* title;
    std::array<PanelId, 3> panels;  // the tabs, or the one panel (first `count`)
    int count;
};

const std::array<WindowInfo, kWindowCount>& windows();
WindowId window_of(PanelId panel);
Rect window_rect(WindowId window, ImVec2 display);

}  // namespace shoal
