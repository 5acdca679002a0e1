// What the 3-D view draws a vehicle with: flat-shaded triangles and dots written straight into an
// ImGui draw list (no anti-aliased fringes: a hull costs a few dozen vertices, a dot four), a
// hull with four fins posed by the vehicle's pitch theta and yaw psi (the 5-DOF model has no
// roll, docs/scenario.md section 1), and the arrow a distant vehicle shrinks to.
#pragma once

#include <imgui.h>

#include "ui/view3d/camera.hpp"

namespace shoal::view3d {

// Keeps a draw list within ImGui's 16-bit indices: where the renderer honours ImDrawCmd::VtxOffset
// (the OpenGL 3 backend on GL >= 3.2: both platforms' contexts are 3.3), ImGui starts a new
// command past 65536 vertices by itself; where it does not, nothing more is drawn once
// kVertexBudget vertices are in the list, and full() says so.
class Mesh {
  public:
    static constexpr unsigned kVertexBudget = 60000;

    explicit Mesh(ImDrawList* dl);
    void triangle(ImVec2 a, ImVec2 b, ImVec2 c, ImU32 colour);
    void dot(ImVec2 at, float half, ImU32 colour);  // a square `2 half` px across
    bool full() const { return full_; }
    ImDrawList* list() const { return dl_; }

  private:
    bool room(unsigned vertices);

    ImDrawList* dl_;
    ImVec2 uv_;
    bool split_;
    bool full_ = false;
};

struct Pose {
    Vec3 at;
    double theta = 0, psi = 0;  // pitch (nose up > 0) and yaw (from north, clockwise), rad
};

// The body's forward axis in NED: (cos theta cos psi, cos theta sin psi, -sin theta).
Vec3 forward_axis(const Pose& pose);

// A hull `length` m long (a spindle of eight faces, back faces culled) and its four tail fins,
// lit from above; `colour` is the lit side's.
void draw_hull(Mesh& mesh, const Projector& project, const Pose& pose, double length, ImU32 colour);

// A vehicle too small for a hull: one triangle from its tail to its nose as projected.
void draw_arrow(Mesh& mesh, const Projector& project, const Pose& pose, double length,
                ImU32 colour);

// `colour` with its red, green and blue scaled by `light` in [0, 1].
ImU32 shaded(ImU32 colour, double light);

}  // namespace shoal::view3d
