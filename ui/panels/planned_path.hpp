// The leader's planned path on the formation panel's top view (docs/console.md): the path drawn
// ahead of and behind the leader, and for a waypoint route its waypoints as handles. Dragging a
// handle moves that waypoint, a double-click on a leg adds one there, a right-click or Delete on
// a handle removes it: each a live edit checked by validate_mission (ui/edit.hpp), its refusal
// shown under the view. One line and a handful of handles, whatever the fleet's size.
#pragma once

#include <imgui.h>

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <vector>

#include "sim/mission/mission.hpp"
#include "ui/commands.hpp"
#include "ui/edit.hpp"

namespace shoal {

// The leader's planned path p_0 (x, y, z) at count + 1 times over what the views draw of it: the
// spiral's one turn, a route's whole course (one period of a closed one), an expression over the
// run. Empty when the path cannot be flown. The top view's line and the 3-D view's.
std::vector<Eigen::Vector3d> planned_path_points(const Mission& m, std::size_t count);

class PlannedPath {
  public:
    struct Xy {
        double x, y;  // north, east
    };
    using ToScreen = std::function<ImVec2(Xy)>;
    using ToWorld = std::function<Xy(ImVec2)>;

    // The line sampled again for a new or edited mission.
    void rebuild(const Mission& m);
    void draw(ImDrawList* dl, const ToScreen& screen) const;
    // The top view's mouse, each frame before the view's own handling: true while the path holds
    // the mouse (a handle pressed or dragged, a waypoint added or removed), so that the view then
    // neither picks, drags a slot nor pans.
    bool mouse(const Mission& m, bool hovered, bool active, const ToScreen& screen,
               const ToWorld& world, Commands& out);
    const std::optional<Refusal>& refusal() const { return refusal_; }

  private:
    int handle_at(ImVec2 q, const ToScreen& screen) const;
    void send(const Mission& edited, Commands& out);

    std::vector<Xy> line_;
    std::vector<Xy> waypoints_;  // the handles: a waypoint route's waypoints, else none
    int dragged_ = -1;
    Xy drag_from_{0, 0}, drag_to_{0, 0};
    std::optional<Refusal> refusal_;
};

}  // namespace shoal
