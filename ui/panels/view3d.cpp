// 3-D view (docs/console.md, "3-D view"): the fleet in the mission's NED frame (x north, y east,
// z down, so deeper is lower on the screen), seen through an orbit camera (ui/view3d/camera.hpp):
// the leader and the followers as hulls with fins posed by their pitch and yaw, their trails,
// the links of the live topology (lit while an event message crosses one), the slots p0 + o_i, the
// leader's planned path, and a depth grid under the fleet with drop lines from the vehicles to it.
// A click picks a follower (Ctrl adds it) into the selection every panel shares. A large fleet is
// drawn within a budget: hulls sorted back to front where they are big enough on the screen, arrows
// where smaller, dots where tiny, nothing outside the view; links, slots, trails and labels only
// for the selection.
#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/engine/current.hpp"
#include "ui/graph_edges.hpp"
#include "ui/link_delays.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/panels/chart_glyphs.hpp"
#include "ui/panels/planned_path.hpp"
#include "ui/plot.hpp"
#include "ui/theme.hpp"
#include "ui/view3d/camera.hpp"
#include "ui/view3d/depth_grid.hpp"
#include "ui/view3d/hull.hpp"
#include "ui/view3d/screen_point.hpp"

namespace shoal {

namespace {

using view3d::Pose;
using view3d::Projected;
using view3d::Vec3;

constexpr double kHullLength = 2.0;        // m: a small survey AUV
constexpr double kMinHullPixels = 34.0;    // a vehicle drawn one by one is never smaller
constexpr double kHullPixels = 9.0;        // smaller than this on screen: an arrow
constexpr double kArrowPixels = 2.5;       // smaller than this: a dot
constexpr float kPickPixels = 8.0f;        // a click this close to a vehicle picks it
constexpr std::size_t kTrailPoints = 300;  // each trail decimated to at most this many
constexpr std::size_t kPathPoints = 1000;
constexpr double kTurnStep = 0.1745;  // rad: an arrow key turns the view by 10 degrees
constexpr double kDragTurn = 0.008;   // rad per px dragged

class View3dPanel final : public Panel {
  public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands&) override {
        if (serial_ != state.mission_serial) {
            edges_ = graph_edges(state.mission);
            delays_.rebuild(state.mission);
            try {
                water_ = CurrentField(state.mission.environment.current);
            } catch (const std::exception&) {
                water_ = CurrentField();  // a mission is validated before it gets here
            }
            path_ = planned_path_points(state.mission, kPathPoints);
            serial_ = state.mission_serial;
        }
        toolbar();
        const ImVec2 size = ImGui::GetContentRegionAvail();
        const ImVec2 at = ImGui::GetCursorScreenPos();
        ImGui::InvisibleButton("##view3d", ImVec2(std::max(size.x, 1.0f), std::max(size.y, 1.0f)),
                               ImGuiButtonFlags_MouseButtonLeft |
                                   ImGuiButtonFlags_MouseButtonRight |
                                   ImGuiButtonFlags_MouseButtonMiddle);
        ImGui::SetItemUsingMouseWheel();
        locate("view3d.view");
        if (static_cast<int>(state.mission.vehicles.followers.size()) != s.eta.cols()) return;
        const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
        const view3d::Viewport viewport{at.x, at.y, std::max(size.x, 1.0f), std::max(size.y, 1.0f)};
        const Scene scene = make_scene(s, state);
        if (fitted_) camera_.fit(scene.lo, scene.hi, viewport);
        camera_input(viewport, hovered, active);
        if (fitted_) camera_.fit(scene.lo, scene.hi, viewport);
        const view3d::Projector project(camera_, viewport);
        pick(scene, state, project, hovered);

        ImDrawList* dl = ImGui::GetWindowDrawList();
        const ImVec2 end(at.x + size.x, at.y + size.y);
        dl->PushClipRect(at, end, true);
        dl->AddRectFilled(at, end, IM_COL32(6, 16, 30, 255));
        view3d::draw_depth_grid(dl, project, view3d::depth_grid(scene.lo, scene.hi));
        drop_lines(dl, project, scene, state);
        if (show_path_) polyline(dl, project, path_, planned_path_colour(140), 1.5f);
        if (show_trails_) trails(dl, project, scene, state);
        if (show_links_) links(dl, project, scene, s, state);
        if (show_slots_) slots(dl, project, scene, state);
        if (water_.active()) water(dl, project, scene, s, state);
        modem_ranges(dl, project, scene, state);
        view3d::Mesh mesh(dl);
        vehicles(mesh, project, scene, s, state, viewport);
        axes(dl, end);
        hint(dl, at, end, mesh.full());
        dl->PopClipRect();
        tooltip(scene, s, hovered && !ImGui::IsMouseDragging(ImGuiMouseButton_Left));
    }

  private:
    struct Scene {
        int n = 0;
        Pose leader;
        std::vector<Pose> followers;
        std::vector<Vec3> positions, slots;  // followers' true positions; slots p0 + o_i
        Vec3 lo, hi;                         // the box the camera fits and the grid spans
    };

    bool whole(int n) const { return n <= kFleetDrawnWhole; }
    bool detailed(const ConsoleState& state, int n, int i) const {
        return whole(n) || state.selection.contains(i);
    }
    static ImU32 colour(const ConsoleState& state, int n, int i) {
        if (n > kFleetDrawnWhole && !state.selection.contains(i)) return fleet_colour();
        return follower_colour(i, n, state.selection.place(i));
    }

    void toolbar() {
        ImGui::Checkbox("trails", &show_trails_);
        ImGui::SameLine();
        ImGui::Checkbox("links", &show_links_);
        ImGui::SameLine();
        ImGui::Checkbox("slots", &show_slots_);
        ImGui::SameLine();
        ImGui::Checkbox("path", &show_path_);
        ImGui::SameLine();
        trail_and_fit(trail_, fitted_);
        locate("view3d.fit");
    }

    Scene make_scene(const Snapshot& s, const ConsoleState& state) const {
        const Mission& m = state.mission;
        Scene scene;
        const int n = static_cast<int>(s.eta.cols());
        scene.n = n;
        scene.leader = {Vec3(s.leader.p(0), s.leader.p(1), s.leader.p(2)), s.leader.p(3),
                        s.leader.p(4)};
        scene.followers.resize(n);
        scene.positions.resize(n);
        scene.slots.resize(n);
        scene.lo = scene.hi = scene.leader.at;
        auto grow = [&](const Vec3& p) {
            if (!p.allFinite()) return;
            scene.lo = scene.lo.cwiseMin(p);
            scene.hi = scene.hi.cwiseMax(p);
        };
        for (int i = 0; i < n; ++i) {
            scene.positions[i] = Vec3(s.eta(0, i), s.eta(1, i), s.eta(2, i));
            scene.followers[i] = {scene.positions[i], s.eta(3, i), s.eta(4, i)};
            const auto& o = m.vehicles.followers[i].offset;
            scene.slots[i] = scene.leader.at + Vec3(o[0], o[1], o[2]);
            grow(scene.positions[i]);
            if (detailed(state, n, i)) grow(scene.slots[i]);
        }
        if (!scene.lo.allFinite() || !scene.hi.allFinite()) scene.lo = scene.hi = Vec3::Zero();
        return scene;
    }

    // Left drag turns the view about its target, right or middle drag (or Shift with the left)
    // pans, the wheel zooms; arrows turn, Page Up/Down zoom, Home or a double-click fits again.
    // Turning keeps a fitted view fitted (it follows the fleet); panning and zooming free it.
    void camera_input(const view3d::Viewport& viewport, bool hovered, bool active) {
        const ImGuiIO& io = ImGui::GetIO();
        if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) press_at_ = io.MousePos;
        const bool moved = io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f;
        const bool left = ImGui::IsMouseDragging(ImGuiMouseButton_Left);
        const bool pan = ImGui::IsMouseDragging(ImGuiMouseButton_Right) ||
                         ImGui::IsMouseDragging(ImGuiMouseButton_Middle) || (left && io.KeyShift);
        if (active && moved && pan) {
            camera_.pan(io.MouseDelta.x, io.MouseDelta.y, viewport.height);
            fitted_ = false;
        } else if (active && moved && left) {
            camera_.orbit(io.MouseDelta.x * kDragTurn, io.MouseDelta.y * kDragTurn);
        }
        if (hovered && io.MouseWheel != 0.0f) {
            camera_.zoom(std::pow(1.15, std::clamp(io.MouseWheel, -20.0f, 20.0f)));
            fitted_ = false;
        }
        if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) fitted_ = true;
        if (!hovered || io.WantTextInput) return;
        auto pressed = [](ImGuiKey key) { return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key)); };
        if (pressed(ImGuiKey_LeftArrow)) camera_.orbit(-kTurnStep, 0);
        if (pressed(ImGuiKey_RightArrow)) camera_.orbit(kTurnStep, 0);
        if (pressed(ImGuiKey_UpArrow)) camera_.orbit(0, kTurnStep);
        if (pressed(ImGuiKey_DownArrow)) camera_.orbit(0, -kTurnStep);
        if (pressed(ImGuiKey_PageUp)) camera_.zoom(1.25), fitted_ = false;
        if (pressed(ImGuiKey_PageDown)) camera_.zoom(1.0 / 1.25), fitted_ = false;
        if (pressed(ImGuiKey_Home)) fitted_ = true;
    }

    // The follower under the pointer (for the tooltip), and a click's pick into the selection.
    void pick(const Scene& scene, const ConsoleState& state, const view3d::Projector& project,
              bool hovered) {
        hovered_ = -1;
        if (!hovered) return;
        const ImGuiIO& io = ImGui::GetIO();
        const view3d::Ray ray = project.ray({io.MousePos.x, io.MousePos.y});
        hovered_ =
            view3d::pick(ray, scene.positions, 0.5 * kHullLength, kPickPixels / project.focal());
        const bool click = ImGui::IsItemDeactivated() &&
                           ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
                           std::hypot(io.MousePos.x - press_at_.x, io.MousePos.y - press_at_.y) < 3;
        if (!click || hovered_ < 0) return;
        if (io.KeyCtrl) {
            state.selection.toggle(hovered_);
        } else {
            state.selection.only(hovered_);
        }
    }

    // A line through world points, broken where a point lies behind the eye.
    static void polyline(ImDrawList* dl, const view3d::Projector& project,
                         const std::vector<Vec3>& points, ImU32 colour, float thickness) {
        std::vector<ImVec2> run;
        run.reserve(points.size());
        auto flush = [&] {
            if (run.size() > 1)
                dl->AddPolyline(run.data(), static_cast<int>(run.size()), colour, ImDrawFlags_None,
                                thickness);
            run.clear();
        };
        for (const Vec3& p : points) {
            const Projected q = project(p);
            if (!q.visible) {
                flush();
                continue;
            }
            run.push_back(view3d::to_imvec(q.at));
        }
        flush();
    }

    // The last trail_ seconds of x, y, z as sampled, decimated to kTrailPoints.
    std::vector<Vec3> trail_points(const HistoryCache& h, std::span<const double> x,
                                   std::span<const double> y, std::span<const double> z,
                                   double now) const {
        const std::span<const double> t = h.t();
        const std::size_t first = static_cast<std::size_t>(
            std::lower_bound(t.begin(), t.end(), now - trail_) - t.begin());
        std::vector<Vec3> points;
        if (first >= t.size()) return points;
        const std::size_t stride = (t.size() - first + kTrailPoints - 1) / kTrailPoints;
        for (std::size_t r = first; r < t.size(); r += stride)
            points.emplace_back(x[r], y[r], z[r]);
        if ((t.size() - 1 - first) % stride != 0)
            points.emplace_back(x[t.size() - 1], y[t.size() - 1], z[t.size() - 1]);
        return points;
    }

    void trails(ImDrawList* dl, const view3d::Projector& project, const Scene& scene,
                const ConsoleState& state) const {
        const HistoryCache& h = state.history;
        if (h.followers() != scene.n || h.size() < 2) return;
        const double now = h.t().back();
        polyline(dl, project, trail_points(h, h.leader(0), h.leader(1), h.leader(2), now),
                 with_alpha(leader_colour(), 110), 1.0f);
        for (int i = 0; i < scene.n; ++i) {
            if (!h.holds(i) || !detailed(state, scene.n, i)) continue;
            polyline(dl, project,
                     trail_points(h, h.follower("eta", i, 0), h.follower("eta", i, 1),
                                  h.follower("eta", i, 2), now),
                     with_alpha(colour(state, scene.n, i), 130), 1.0f);
        }
    }

    // From each vehicle drawn one by one straight down to the depth grid: where it is over the
    // grid, and how deep.
    void drop_lines(ImDrawList* dl, const view3d::Projector& project, const Scene& scene,
                    const ConsoleState& state) const {
        const double floor = view3d::depth_grid(scene.lo, scene.hi).floor;
        auto drop = [&](const Vec3& p, ImU32 c) {
            const Vec3 foot(p.x(), p.y(), floor);
            if (const auto seg = project.segment(p, foot))
                dl->AddLine(view3d::to_imvec(seg->first), view3d::to_imvec(seg->second),
                            with_alpha(c, 60), 1.0f);
            if (const Projected q = project(foot); q.visible)
                dl->AddCircleFilled(view3d::to_imvec(q.at), 2.0f, with_alpha(c, 90), 8);
        };
        drop(scene.leader.at, leader_colour());
        for (int i = 0; i < scene.n; ++i) {
            if (detailed(state, scene.n, i)) drop(scene.positions[i], colour(state, scene.n, i));
        }
    }

    // The links drawn: all of them in a small fleet, those into or out of a selected follower in
    // a large one; an arrowhead where the receiver is. While an event message (message 3)
    // crosses a drawn link, timed with that link's delay at its send time, a dot travels along
    // it, as in the top view.
    void links(ImDrawList* dl, const view3d::Projector& project, const Scene& scene,
               const Snapshot& s, const ConsoleState& state) const {
        const int n = scene.n;
        auto position = [&](int v) { return v < 0 ? scene.leader.at : scene.positions[v]; };
        auto drawn = [&](const GraphEdge& e) {
            return e.to >= 0 && e.to < n && e.from < n &&
                   (whole(n) || state.selection.contains(e.to) ||
                    (e.from >= 0 && state.selection.contains(e.from)));
        };
        std::vector<std::vector<int>> heard_by(static_cast<std::size_t>(n));
        for (const GraphEdge& e : edges_) {
            if (!drawn(e)) continue;
            if (e.from >= 0) heard_by[static_cast<std::size_t>(e.from)].push_back(e.to);
            const auto seg = project.segment(position(e.from), position(e.to));
            if (!seg) continue;
            const ImVec2 a = view3d::to_imvec(seg->first), b = view3d::to_imvec(seg->second);
            const float len = std::hypot(b.x - a.x, b.y - a.y);
            if (len < 12.0f) continue;
            const ImVec2 u((b.x - a.x) / len, (b.y - a.y) / len);
            const ImVec2 tip(b.x - u.x * 10.0f, b.y - u.y * 10.0f);  // short of the hull
            dl->AddLine(a, tip, with_alpha(link_colour(), 150), 1.0f);
            dl->AddTriangleFilled(tip, ImVec2(tip.x - u.x * 6 - u.y * 3, tip.y - u.y * 6 + u.x * 3),
                                  ImVec2(tip.x - u.x * 6 + u.y * 3, tip.y - u.y * 6 - u.x * 3),
                                  with_alpha(link_colour(), 170));
        }
        for (const TriggerEvent& e : state.events) {
            const int j = e.follower;
            if (j < 0 || j >= n) continue;
            for (const int i : heard_by[static_cast<std::size_t>(j)]) {
                const Vec3 a = position(j), b = position(i);
                const double u = (s.t - e.t) / delays_(i, j, e.t, (b - a).norm());
                if (!(u >= 0.0 && u <= 1.0)) continue;
                if (const auto seg = project.segment(a, b))
                    dl->AddLine(view3d::to_imvec(seg->first), view3d::to_imvec(seg->second),
                                with_alpha(flash_colour(), 120), 1.5f);
                if (const Projected q = project(a + (b - a) * u); q.visible)
                    dl->AddCircleFilled(view3d::to_imvec(q.at), 3.0f, flash_colour(), 10);
            }
        }
    }

    void slots(ImDrawList* dl, const view3d::Projector& project, const Scene& scene,
               const ConsoleState& state) const {
        for (int i = 0; i < scene.n; ++i) {
            if (!detailed(state, scene.n, i)) continue;
            const Projected q = project(scene.slots[i]);
            if (!q.visible) continue;
            const ImU32 c = colour(state, scene.n, i);
            if (const auto seg = project.segment(scene.positions[i], scene.slots[i]))
                dl->AddLine(view3d::to_imvec(seg->first), view3d::to_imvec(seg->second),
                            with_alpha(c, 60), 1.0f);
            dl->AddCircle(view3d::to_imvec(q.at), 5.0f, with_alpha(c, 170), 12, 1.5f);
        }
    }

    // An arrow from p along the water's velocity v, `metres_per_speed` m drawn per m/s.
    static void current_arrow(ImDrawList* dl, const view3d::Projector& project, const Vec3& p,
                              const Vec3& v, double metres_per_speed, ImU32 colour) {
        const auto seg = project.segment(p, p + v * metres_per_speed);
        if (!seg) return;
        screen_arrow(dl, view3d::to_imvec(seg->first), view3d::to_imvec(seg->second), colour, 1.0f,
                     2.0f);
    }

    // The ocean current (environment.current) now: arrows on an 8 x 8 grid over the depth
    // grid's square at the fleet's mean depth, scaled so the fastest spans most of a cell, and
    // at each vehicle drawn one by one.
    void water(ImDrawList* dl, const view3d::Projector& project, const Scene& scene,
               const Snapshot& s, const ConsoleState& state) const {
        constexpr int kCells = 8;
        const view3d::DepthGrid g = view3d::depth_grid(scene.lo, scene.hi);
        double depth = 0.0;
        for (const Vec3& p : scene.positions) depth += p.z() / std::max(scene.n, 1);
        std::vector<std::pair<Vec3, Vec3>> samples;
        double fastest = 0.0;
        for (int r = 0; r < kCells; ++r) {
            for (int c = 0; c < kCells; ++c) {
                const Vec3 p(g.x0 + (r + 0.5) * (g.x1 - g.x0) / kCells,
                             g.y0 + (c + 0.5) * (g.y1 - g.y0) / kCells, depth);
                const Vec3 v = water_(s.t, p);
                if (!v.allFinite()) continue;
                fastest = std::max(fastest, v.norm());
                samples.emplace_back(p, v);
            }
        }
        if (!(fastest > 1e-9)) return;
        const double scale = 0.8 * std::min(g.x1 - g.x0, g.y1 - g.y0) / kCells / fastest;
        for (const auto& [p, v] : samples)
            current_arrow(dl, project, p, v, scale, IM_COL32(110, 170, 230, 90));
        for (int i = 0; i < scene.n; ++i) {
            if (!detailed(state, scene.n, i)) continue;
            const Vec3 v = water_(s.t, scene.positions[i]);
            if (v.allFinite())
                current_arrow(dl, project, scene.positions[i], v, scale,
                              IM_COL32(120, 210, 255, 220));
        }
    }

    // Under the acoustic modem (channel.acoustic) with a range: that range around each selected
    // follower, as a sphere's three great circles (horizontal, north-down, east-down).
    void modem_ranges(ImDrawList* dl, const view3d::Projector& project, const Scene& scene,
                      const ConsoleState& state) const {
        const AcousticSpec& a = state.mission.channel.acoustic;
        if (!a.enabled || !a.max_range || !(*a.max_range > 0.0)) return;
        constexpr int kSegments = 48;
        const double r = *a.max_range;
        for (const int i : state.selection.followers()) {
            if (i >= scene.n) continue;
            const Vec3& c = scene.positions[i];
            for (int plane = 0; plane < 3; ++plane) {
                auto at = [&](int k) {
                    const double u = 2.0 * M_PI * k / kSegments;
                    const double p = r * std::cos(u), q = r * std::sin(u);
                    return plane == 0   ? Vec3(c.x() + p, c.y() + q, c.z())
                           : plane == 1 ? Vec3(c.x() + p, c.y(), c.z() + q)
                                        : Vec3(c.x(), c.y() + p, c.z() + q);
                };
                const ImU32 colour = IM_COL32(120, 200, 255, plane == 0 ? 120 : 60);
                for (int k = 0; k < kSegments; ++k) {
                    if (const auto seg = project.segment(at(k), at(k + 1)))
                        dl->AddLine(view3d::to_imvec(seg->first), view3d::to_imvec(seg->second),
                                    colour, 1.0f);
                }
            }
        }
    }

    // Back to front; each at the detail its size on the screen allows.
    void vehicles(view3d::Mesh& mesh, const view3d::Projector& project, const Scene& scene,
                  const Snapshot& s, const ConsoleState& state,
                  const view3d::Viewport& viewport) const {
        const int n = scene.n;
        struct Drawn {
            double depth;
            int index;  // n: the leader
            ImVec2 at;
        };
        std::vector<Drawn> drawn;
        drawn.reserve(static_cast<std::size_t>(n) + 1);
        const double margin = 40.0;
        auto consider = [&](const Vec3& p, int index) {
            const Projected q = project(p);
            if (!q.visible || q.at.x < viewport.x - margin ||
                q.at.x > viewport.x + viewport.width + margin || q.at.y < viewport.y - margin ||
                q.at.y > viewport.y + viewport.height + margin)
                return;
            drawn.push_back({q.depth, index, view3d::to_imvec(q.at)});
        };
        for (int i = 0; i < n; ++i) consider(scene.positions[i], i);
        consider(scene.leader.at, n);
        std::sort(drawn.begin(), drawn.end(),
                  [](const Drawn& a, const Drawn& b) { return a.depth > b.depth; });
        ImDrawList* dl = mesh.list();
        for (const Drawn& d : drawn) {
            const bool leader = d.index == n;
            const bool one_by_one = leader || detailed(state, n, d.index);
            const Pose& pose = leader ? scene.leader : scene.followers[d.index];
            const ImU32 c = leader ? leader_colour() : colour(state, n, d.index);
            const double pixels = kHullLength * project.pixels_per_metre(d.depth);
            if (one_by_one) {
                const double length =
                    std::max(kHullLength, kMinHullPixels / project.pixels_per_metre(d.depth));
                view3d::draw_hull(mesh, project, pose, length, c);
            } else if (pixels >= kHullPixels) {
                view3d::draw_hull(mesh, project, pose, kHullLength, c);
            } else if (pixels >= kArrowPixels) {
                view3d::draw_arrow(mesh, project, pose, kHullLength, c);
            } else {
                mesh.dot(d.at, 1.0f, c);
            }
            if (leader) {
                dl->AddText(ImVec2(d.at.x + 10, d.at.y - 18), leader_colour(), "L");
                continue;
            }
            if (state.selection.contains(d.index)) {
                dl->AddCircle(d.at, 14.0f, IM_COL32(255, 255, 255, 200), 20, 1.5f);
                dl->AddText(ImVec2(d.at.x + 12, d.at.y - 20), c, s.names[d.index].c_str());
            } else if (whole(n)) {
                dl->AddText(ImVec2(d.at.x + 10, d.at.y - 18), c,
                            n <= kFewFollowers ? s.names[d.index].c_str()
                                               : std::to_string(d.index + 1).c_str());
            }
            if (one_by_one)
                locate("view3d.vehicle[" + std::to_string(d.index) + "]", Rect{d.at, d.at});
        }
    }

    // North, east and down from the bottom-right corner, as the camera turns them.
    void axes(ImDrawList* dl, ImVec2 end) const {
        const ImVec2 o(end.x - 42, end.y - 42);
        const Vec3 r = camera_.right(), u = camera_.up();
        const char* names[3] = {"N", "E", "D"};
        const ImU32 colours[3] = {IM_COL32(235, 110, 100, 230), IM_COL32(120, 210, 120, 230),
                                  IM_COL32(120, 160, 250, 230)};
        for (int k = 0; k < 3; ++k) {
            const Vec3 axis = Vec3::Unit(k);
            const ImVec2 tip(o.x + static_cast<float>(26 * axis.dot(r)),
                             o.y - static_cast<float>(26 * axis.dot(u)));
            dl->AddLine(o, tip, colours[k], 2.0f);
            dl->AddText(ImVec2(tip.x - 3, tip.y - 7), colours[k], names[k]);
        }
    }

    static void hint(ImDrawList* dl, ImVec2 at, ImVec2 end, bool full) {
        const float lh = ImGui::GetTextLineHeight();
        dl->AddText(ImVec2(at.x + 6, end.y - lh - 4), with_alpha(muted_colour(), 220),
                    "drag: turn   right/Shift-drag: pan   wheel: zoom   double-click: fit");
        if (full) {
            dl->AddText(ImVec2(at.x + 6, at.y + 4), error_colour(),
                        "too many vertices for this renderer: part of the fleet is not drawn");
        }
    }

    void tooltip(const Scene& scene, const Snapshot& s, bool show) const {
        if (!show || hovered_ < 0 || hovered_ >= scene.n) return;
        const int i = hovered_;
        ImGui::SetTooltip(
            "%s: depth z = %.1f m, %.2f m from its slot\nclick to pick it, "
            "Ctrl+click to add it",
            s.names[i].c_str(), scene.positions[i].z(), s.formation_error.col(i).head<3>().norm());
    }

    std::vector<GraphEdge> edges_;
    LinkDelays delays_;
    CurrentField water_;
    std::vector<Vec3> path_;
    std::uint64_t serial_ = 0;
    view3d::OrbitCamera camera_;
    bool fitted_ = true;
    bool show_trails_ = true, show_links_ = true, show_slots_ = true, show_path_ = true;
    double trail_ = 120.0;
    ImVec2 press_at_{0, 0};
    int hovered_ = -1;
};

}  // namespace

std::unique_ptr<Panel> make_view3d_panel() {
    return std::make_unique<View3dPanel>();
}

}  // namespace shoal
