#include "ui/layout.hpp"

#include <algorithm>
#include <cmath>

namespace shoal {

namespace {

constexpr std::array<PanelInfo, kPanelCount> kPanels = {{
    {PanelId::mission, "mission", "Mission"},
    {PanelId::formation, "formation", "Formation"},
    {PanelId::topology, "topology", "Topology"},
    {PanelId::offsets, "offsets", "Offsets"},
    {PanelId::delays, "delays", "Delays & channel"},
    {PanelId::disturbances, "disturbances", "Disturbances"},
    {PanelId::gains, "gains", "Gains"},
    {PanelId::plots, "plots", "Plots"},
    {PanelId::metrics, "metrics", "Metrics"},
    {PanelId::view3d, "view3d", "3-D view"},
}};

constexpr std::array<WindowInfo, kWindowCount> kWindows = {{
    {WindowId::mission, "Mission", {PanelId::mission}, 1},
    {WindowId::formation, "Formation", {PanelId::formation, PanelId::view3d}, 2},
    {WindowId::metrics, "Metrics", {PanelId::metrics}, 1},
    {WindowId::plots, "Plots", {PanelId::plots}, 1},
    {WindowId::formation_editors, "Edit: formation", {PanelId::topology, PanelId::offsets}, 2},
    {WindowId::control_editors,
     "Edit: channel & control",
     {PanelId::delays, PanelId::disturbances, PanelId::gains},
     3},
}};

// Fractions of the 1600 x 900 design: a mission bar across the top, its last row the scenario
// timeline strip (ui/timeline_strip.hpp); the formation view over the metrics on the left; the
// plots in the middle; the editors on the right.
constexpr float kMissionHeight = 94.0f;
constexpr float kLeftWidth = 0.35f, kMiddleWidth = 0.3375f;
constexpr float kFormationHeight = 0.64f;  // of the height below the mission bar
constexpr float kFormationEditorsHeight = 0.43f;

}  // namespace

const std::array<PanelInfo, kPanelCount>& panels() {
    return kPanels;
}

const PanelInfo& panel_info(PanelId id) {
    return kPanels[static_cast<int>(id)];
}

std::optional<PanelId> find_panel(std::string_view name) {
    for (const PanelInfo& p : kPanels) {
        if (name == p.name) return p.id;
    }
    return std::nullopt;
}

const std::array<WindowInfo, kWindowCount>& windows() {
    return kWindows;
}

WindowId window_of(PanelId panel) {
    for (const WindowInfo& w : kWindows) {
        for (int k = 0; k < w.count; ++k) {
            if (w.panels[k] == panel) return w.id;
        }
    }
    return WindowId::mission;
}

Rect window_rect(WindowId window, ImVec2 display) {
    const float w = display.x, h = display.y;
    const float top = std::min(kMissionHeight, h * 0.2f);
    const float x1 = std::round(w * kLeftWidth), x2 = std::round(w * (kLeftWidth + kMiddleWidth));
    const float y_formation = std::round(top + (h - top) * kFormationHeight);
    const float y_editors = std::round(top + (h - top) * kFormationEditorsHeight);
    switch (window) {
        case WindowId::mission:
            return {{0, 0}, {w, top}};
        case WindowId::formation:
            return {{0, top}, {x1, y_formation}};
        case WindowId::metrics:
            return {{0, y_formation}, {x1, h}};
        case WindowId::plots:
            return {{x1, top}, {x2, h}};
        case WindowId::formation_editors:
            return {{x2, top}, {w, y_editors}};
        case WindowId::control_editors:
            return {{x2, y_editors}, {w, h}};
    }
    return {{0, 0}, {w, h}};
}

}  // namespace shoal
