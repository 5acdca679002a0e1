// The 3-D view: its camera's arithmetic (projection of known points, the matrices, orbit, pan,
// zoom and their clamps, picking along a ray, hostile numbers), the hull's axes, and the panel
// in the console: golden images of the paper mission and of fleet-1000, a click that selects a
// follower everywhere, drags and the wheel that move the camera, and input far out of range.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "fuzz/targets.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/console_fixture.hpp"
#include "tests/support/floats.hpp"
#include "tests/support/golden.hpp"
#include "tests/support/missions.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/offscreen.hpp"
#include "ui/view3d/camera.hpp"
#include "ui/view3d/hull.hpp"

using namespace shoal;
using namespace shoal::view3d;

namespace {

const Viewport kViewport{100, 50, 800, 600};

double focal(const Viewport& v) {
    return 0.5 * v.height / std::tan(kFieldOfView / 2.0);
}

// Looking due north along the surface from 100 m south of the origin.
OrbitCamera looking_north() {
    OrbitCamera c;
    c.set_target(Vec3::Zero());
    c.set_angles(M_PI, 0.0);
    c.set_distance(100.0);
    return c;
}

}  // namespace

TEST(View3dCamera, TheTargetIsAtTheViewportsCentre) {
    OrbitCamera c;
    c.set_target(Vec3(10, 20, 5));
    c.set_angles(0.4, 0.3);
    c.set_distance(70);
    const Projected p = Projector(c, kViewport)(Vec3(10, 20, 5));
    ASSERT_TRUE(p.visible);
    EXPECT_NEAR(p.at.x, 500.0, 1e-9);
    EXPECT_NEAR(p.at.y, 350.0, 1e-9);
    EXPECT_NEAR(p.depth, 70.0, 1e-9);
    EXPECT_NEAR((c.eye() - c.target()).norm(), 70.0, 1e-9);
}

TEST(View3dCamera, KnownPointsProjectWhereAPinholeSaysTheyDo) {
    const Projector project(looking_north(), kViewport);
    const double f = focal(kViewport);
    // 10 m east of the target at 100 m: right of the centre by f / 10.
    const Projected east = project(Vec3(0, 10, 0));
    EXPECT_NEAR(east.at.x, 500.0 + f * 0.1, 1e-9);
    EXPECT_NEAR(east.at.y, 350.0, 1e-9);
    // NED: 10 m deeper is lower on the screen.
    const Projected deeper = project(Vec3(0, 0, 10));
    EXPECT_NEAR(deeper.at.x, 500.0, 1e-9);
    EXPECT_NEAR(deeper.at.y, 350.0 + f * 0.1, 1e-9);
    // 100 m farther north: at twice the depth, half the offset.
    const Projected far = project(Vec3(100, 10, 0));
    EXPECT_NEAR(far.depth, 200.0, 1e-9);
    EXPECT_NEAR(far.at.x, 500.0 + f * 0.05, 1e-9);
    EXPECT_FALSE(project(Vec3(-150, 0, 0)).visible) << "behind the eye";
    EXPECT_FALSE(project(Vec3(kNaN, 0, 0)).visible);
}

TEST(View3dCamera, DeeperIsLowerOnTheScreenFromEveryAngle) {
    for (double yaw = -3.0; yaw <= 3.0; yaw += 0.75) {
        for (double pitch = -1.5; pitch <= 1.5; pitch += 0.5) {
            OrbitCamera c;
            c.set_angles(yaw, pitch);
            const Projector project(c, kViewport);
            EXPECT_GT(project(Vec3(0, 0, 1)).at.y, project(Vec3(0, 0, -1)).at.y)
                << "yaw " << yaw << ", pitch " << pitch;
        }
    }
}

TEST(View3dCamera, TheMatricesAgreeWithTheProjector) {
    OrbitCamera c;
    c.set_target(Vec3(-30, 12, 8));
    c.set_angles(2.1, 0.6);
    c.set_distance(55);
    const Projector project(c, kViewport);
    const Eigen::Matrix4d vp = c.projection(kViewport) * c.view();
    for (const Vec3& p : {Vec3(-30, 12, 8), Vec3(0, 0, 0), Vec3(-50, 40, 20), Vec3(-10, -5, 2)}) {
        const Eigen::Vector4d clip = vp * Eigen::Vector4d(p.x(), p.y(), p.z(), 1.0);
        const Projected q = project(p);
        ASSERT_TRUE(q.visible);
        EXPECT_NEAR(clip.w(), q.depth, 1e-9) << "clip w is the depth";
        const double sx = kViewport.x + (clip.x() / clip.w() + 1.0) * 0.5 * kViewport.width;
        const double sy = kViewport.y + (1.0 - clip.y() / clip.w()) * 0.5 * kViewport.height;
        EXPECT_NEAR(sx, q.at.x, 1e-7);
        EXPECT_NEAR(sy, q.at.y, 1e-7);
    }
}

TEST(View3dCamera, OrbitKeepsTheTargetAndTheDistance) {
    OrbitCamera c;
    c.set_target(Vec3(5, -7, 3));
    c.set_distance(42);
    const Vec3 eye = c.eye();
    c.orbit(0.7, -0.3);
    EXPECT_EQ(c.target(), Vec3(5, -7, 3));
    EXPECT_NEAR((c.eye() - c.target()).norm(), 42.0, 1e-9);
    EXPECT_GT((c.eye() - eye).norm(), 1.0) << "the eye moved";
    const Projected p = Projector(c, kViewport)(c.target());
    EXPECT_NEAR(p.at.x, 500.0, 1e-9);
    EXPECT_NEAR(p.at.y, 350.0, 1e-9);
    // A full turn comes back.
    c.orbit(2 * M_PI, 0.0);
    c.orbit(-0.7, 0.3);
    EXPECT_NEAR((c.eye() - eye).norm(), 0.0, 1e-9);
}

TEST(View3dCamera, PitchStopsShortOfStraightUpAndDown) {
    OrbitCamera c;
    c.orbit(0.0, 100.0);
    EXPECT_DOUBLE_EQ(c.pitch(), kMaxPitch);
    EXPECT_TRUE(c.up().allFinite());
    EXPECT_NEAR(c.right().norm(), 1.0, 1e-12);
    c.orbit(0.0, -100.0);
    EXPECT_DOUBLE_EQ(c.pitch(), -kMaxPitch);
}

TEST(View3dCamera, ZoomClampsAndIgnoresWhatIsNoFactor) {
    OrbitCamera c;
    c.set_distance(100);
    c.zoom(2.0);
    EXPECT_DOUBLE_EQ(c.distance(), 50.0);
    c.zoom(1e12);
    EXPECT_DOUBLE_EQ(c.distance(), kMinDistance);
    c.zoom(1e-300);
    EXPECT_DOUBLE_EQ(c.distance(), kMaxDistance);
    for (const double bad : {0.0, -3.0, kNaN, kInf, -kInf}) {
        c.zoom(bad);
        EXPECT_DOUBLE_EQ(c.distance(), kMaxDistance) << bad;
    }
}

TEST(View3dCamera, PanMovesTheSceneWithThePointer) {
    OrbitCamera c = looking_north();
    const Vec3 old_target = c.target();
    c.pan(80.0, -30.0, kViewport.height);
    const Projected p = Projector(c, kViewport)(old_target);
    EXPECT_NEAR(p.at.x, 500.0 + 80.0, 1e-6) << "what was under the pointer stays under it";
    EXPECT_NEAR(p.at.y, 350.0 - 30.0, 1e-6);
}

TEST(View3dCamera, NonFiniteAndHugeInputsClampInsteadOfBreakingTheCamera) {
    OrbitCamera c = looking_north();
    const Vec3 eye = c.eye();
    c.set_target(Vec3(kNaN, 0, 0));
    c.set_angles(kNaN, kInf);
    c.set_distance(kNaN);
    c.orbit(kInf, 0.0);
    c.orbit(0.0, kNaN);
    c.pan(kNaN, 1.0, 600);
    c.pan(1.0, 1.0, kNaN);
    c.fit(Vec3(kNaN, 0, 0), Vec3(1, 1, 1), kViewport);
    EXPECT_EQ(c.eye(), eye) << "nothing non-finite is taken";
    c.set_target(Vec3(1e300, -1e300, 1e308));
    EXPECT_EQ(c.target(), Vec3(kMaxCoordinate, -kMaxCoordinate, kMaxCoordinate));
    c.pan(1e300, -1e300, 600);
    c.orbit(1e300, -1e300);
    c.set_distance(1e300);
    EXPECT_TRUE(c.eye().allFinite());
    EXPECT_DOUBLE_EQ(c.distance(), kMaxDistance);
    const Projector project(c, Viewport{0, 0, 1e-300, kNaN});
    const Projected p = project(Vec3(1e300, 1e300, 1e300));
    EXPECT_TRUE(std::isfinite(p.at.x) && std::isfinite(p.at.y));
    const Ray r = project.ray({kNaN, kInf});
    EXPECT_TRUE(r.direction.allFinite());
}

TEST(View3dCamera, FarProjectionsAreClampedNearTheViewport) {
    const Projector project(looking_north(), kViewport);
    // Just beyond the near plane (1 m at 100 m out) and far to the side: millions of px out.
    const Projected p = project(Vec3(-98, 1e6, 0));
    ASSERT_TRUE(p.visible);
    EXPECT_LE(p.at.x, kViewport.x + kViewport.width + kMaxScreen);
}

TEST(View3dCamera, ASegmentIsCutAtTheNearPlane) {
    const Projector project(looking_north(), kViewport);
    const auto seg = project.segment(Vec3(0, 10, 0), Vec3(-200, 10, 0));  // through the eye plane
    ASSERT_TRUE(seg.has_value());
    const Projected front = project(Vec3(0, 10, 0));
    EXPECT_NEAR(seg->first.x, front.at.x, 1e-9);
    EXPECT_TRUE(std::isfinite(seg->second.x) && std::isfinite(seg->second.y));
    EXPECT_GT(seg->second.x, front.at.x) << "the cut end is nearer, so farther to the side";
    EXPECT_FALSE(project.segment(Vec3(-200, 0, 0), Vec3(-300, 5, 0)).has_value());
}

TEST(View3dCamera, FitShowsTheWholeBox) {
    OrbitCamera c;
    c.set_angles(-2.3, 0.5);
    const Vec3 lo(-40, 10, 0), hi(60, 90, 25);
    c.fit(lo, hi, kViewport);
    const Projector project(c, kViewport);
    for (int k = 0; k < 8; ++k) {
        const Vec3 corner(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                          k & 4 ? hi.z() : lo.z());
        const Projected p = project(corner);
        ASSERT_TRUE(p.visible);
        EXPECT_GE(p.at.x, kViewport.x);
        EXPECT_LE(p.at.x, kViewport.x + kViewport.width);
        EXPECT_GE(p.at.y, kViewport.y);
        EXPECT_LE(p.at.y, kViewport.y + kViewport.height);
    }
}

TEST(View3dCamera, TheRayThroughAPointOnTheScreenPassesThroughIt) {
    OrbitCamera c;
    c.set_angles(0.9, 0.4);
    const Projector project(c, kViewport);
    const Vec3 p(12, -8, 6);
    const Ray r = project.ray(project(p).at);
    const Vec3 v = p - r.origin;
    EXPECT_NEAR((v - v.dot(r.direction) * r.direction).norm(), 0.0, 1e-9);
    EXPECT_NEAR(r.direction.norm(), 1.0, 1e-12);
}

TEST(View3dCamera, PickReturnsTheNearestVehicleAlongTheRay) {
    const Ray ray{Vec3::Zero(), Vec3(1, 0, 0)};
    std::vector<Vec3> points = {Vec3(30, 0.2, 0), Vec3(10, 0.0, 0.3), Vec3(20, 0, 0),
                                Vec3(-5, 0, 0),   Vec3(kNaN, 0, 0),   Vec3(15, 9, 0)};
    EXPECT_EQ(pick(ray, points, 1.0, 0.0), 1) << "the nearest of those the ray passes through";
    points[1] = Vec3(10, 2.0, 0);  // now out of 1 m's reach
    EXPECT_EQ(pick(ray, points, 1.0, 0.0), 2);
    EXPECT_EQ(pick(ray, points, 1.0, 0.25), 1) << "reach grows with distance: 0.25 rad at 10 m";
    EXPECT_EQ(pick(ray, {}, 1.0, 0.0), -1);
    EXPECT_EQ(pick(ray, std::vector<Vec3>{Vec3(-5, 0, 0), Vec3(5, 3, 0)}, 1.0, 0.0), -1)
        << "behind the eye, and out of reach";
}

TEST(View3dHull, TheForwardAxisFollowsPitchAndYaw) {
    EXPECT_TRUE(forward_axis({Vec3::Zero(), 0.0, 0.0}).isApprox(Vec3(1, 0, 0)));
    EXPECT_TRUE(forward_axis({Vec3::Zero(), 0.0, M_PI / 2}).isApprox(Vec3(0, 1, 0)))
        << "psi = 90 degrees: east";
    const Vec3 up = forward_axis({Vec3::Zero(), 0.3, 0.0});
    EXPECT_LT(up.z(), 0.0) << "nose up (theta > 0) points towards the surface: z < 0 in NED";
    EXPECT_NEAR(up.norm(), 1.0, 1e-12);
}

// ---- the panel in the console -------------------------------------------------------------------

TEST(ConsoleSnapshot, View3dPaperAtThirtySeconds) {
    auto runner = runner_at(paper_mission(), 30.0);
    RecordingCommands sink;
    Console console(*runner, sink, {"paper.json", PanelId::view3d});
    expect_matches_golden(render_offscreen(console, 1600, 900), "view3d-paper-t30");
    EXPECT_EQ(console.state().panel_errors, 0u) << console.state().panel_error;
}

TEST(ConsoleSnapshot, View3dFleet1000AtTenSeconds) {
    const Mission m = load_mission_file(SHOAL_SOURCE_DIR "/missions/scale/fleet-1000.json");
    auto runner = runner_at(m, 10.0);
    RecordingCommands sink;
    Console console(*runner, sink, {"fleet-1000.json", PanelId::view3d});
    expect_matches_golden(render_offscreen(console, 1600, 900), "view3d-fleet-1000-t10");
    EXPECT_EQ(console.state().panel_errors, 0u) << console.state().panel_error;
}

// The whole console at 30 s, the 3-D tab opened, driven through ImGui's input as the window is.
class ConsoleView3d : public ConsoleDriver {
  protected:
    void SetUp() override {
        start(paper_mission(), 30.0);
        click(centre("tab.view3d"));
        frames(2);
    }

    void drag(ImVec2 from, ImVec2 by, int button, int steps = 8) {
        ImGuiIO& io = ImGui::GetIO();
        io.MousePos = from;
        frames(1);
        io.MouseDown[button] = true;
        frames(1);
        for (int k = 1; k <= steps; ++k) {
            io.MousePos = ImVec2(from.x + by.x * k / steps, from.y + by.y * k / steps);
            frames(1);
        }
        io.MouseDown[button] = false;
        frames(1);
    }

    float spread(int a, int b) const {
        const ImVec2 p = centre("view3d.vehicle[" + std::to_string(a) + "]");
        const ImVec2 q = centre("view3d.vehicle[" + std::to_string(b) + "]");
        return std::hypot(p.x - q.x, p.y - q.y);
    }
};

TEST_F(ConsoleView3d, AClickOnAVehicleSelectsItEverywhere) {
    ASSERT_TRUE(console_->state().selection.empty());
    click(centre("view3d.vehicle[2]"));
    EXPECT_EQ(console_->state().selection.followers(), std::vector<int>{2});
    click(centre("view3d.vehicle[4]"), true);
    EXPECT_EQ(console_->state().selection.followers(), (std::vector<int>{2, 4}))
        << "Ctrl+click adds";
    const ImVec2 view = centre("view3d.view");
    const Rect r = *console_->widgets().find("view3d.view");
    click(ImVec2(r.min.x + 8, view.y));  // the left edge: no vehicle there
    EXPECT_EQ(console_->state().selection.followers(), (std::vector<int>{2, 4}))
        << "a click on nothing leaves the selection";
    EXPECT_TRUE(sink_.commands.empty()) << "picking is view state: nothing is sent";
}

TEST_F(ConsoleView3d, DragTurnsTheViewAndTheWheelZooms) {
    const ImVec2 before = centre("view3d.vehicle[0]");
    const ImVec2 view = centre("view3d.view");
    drag(ImVec2(view.x - 100, view.y + 60), ImVec2(120, 0), 0);
    const ImVec2 turned = centre("view3d.vehicle[0]");
    EXPECT_GT(std::hypot(turned.x - before.x, turned.y - before.y), 5.0f) << "the view turned";
    EXPECT_TRUE(console_->state().selection.empty()) << "a drag is no click";

    const float wide = spread(0, 3);
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = view;
    io.MouseWheel = 2.0f;
    frames(1);
    frames(1);
    EXPECT_GT(spread(0, 3), wide * 1.2f) << "the wheel came closer";

    const ImVec2 still = centre("view3d.vehicle[0]");
    drag(ImVec2(view.x - 100, view.y + 60), ImVec2(50, 40), 1);  // right drag: pan
    const ImVec2 panned = centre("view3d.vehicle[0]");
    // With the pointer, by as much at the target's depth (the vehicle is not quite there).
    EXPECT_GT(panned.x - still.x, 25.0f) << "panning moves the scene with the pointer";
    EXPECT_LT(panned.x - still.x, 100.0f);
    EXPECT_GT(panned.y - still.y, 20.0f);
    EXPECT_LT(panned.y - still.y, 80.0f);
}

TEST_F(ConsoleView3d, InputFarOutOfRangeNeitherCrashesNorBreaksTheView) {
    ImGuiIO& io = ImGui::GetIO();
    const ImVec2 view = centre("view3d.view");
    for (const float wheel : {1e30f, -1e30f, 500.0f, -500.0f}) {
        io.MousePos = view;
        io.MouseWheel = wheel;
        frames(1);
    }
    drag(view, ImVec2(1e9f, -1e9f), 0, 2);
    drag(view, ImVec2(-1e9f, 1e9f), 1, 2);
    drag(view, ImVec2(3e8f, 3e8f), 2, 2);
    io.MousePos = view;
    io.KeyShift = true;
    drag(view, ImVec2(1e7f, 0), 0, 2);
    io.KeyShift = false;
    io.MousePos = view;  // the keys work while the pointer is over the view
    for (const int key : {ImGuiKey_LeftArrow, ImGuiKey_UpArrow, ImGuiKey_PageUp, ImGuiKey_PageDown,
                          ImGuiKey_Home}) {
        for (int k = 0; k < 40; ++k) {
            io.KeysDown[io.KeyMap[key]] = true;
            frames(1);
            io.KeysDown[io.KeyMap[key]] = false;
        }
    }
    frames(2);
    EXPECT_EQ(console_->state().panel_errors, 0u) << console_->state().panel_error;
    // Home fitted the view again: the fleet is back on the screen.
    const Rect r = *console_->widgets().find("view3d.view");
    const ImVec2 v = centre("view3d.vehicle[0]");
    EXPECT_TRUE(v.x >= r.min.x && v.x <= r.max.x && v.y >= r.min.y && v.y <= r.max.y);
}

// The console fuzz target (fuzz/console_target.cpp) reaches the 3-D view: a batch that opens its
// tab at the target's 800 x 450 and turns, pans, zooms, picks and keys in it is handled (every
// event applied in time, no assertion, no exception). The places are found as the target lays
// the console out; fuzz/make_seeds.py writes the same batch into the corpus.
TEST(FuzzRegressions, TheConsoleTargetDrivesThe3dView) {
    auto runner = runner_at(paper_mission(), 0.0);
    RecordingCommands sink;
    Console console(*runner, sink, ConsoleOptions{});
    OffscreenRenderer renderer(800, 450);
    ImGui::SetCurrentContext(renderer.context());
    renderer.frame(console);
    renderer.frame(console);
    const auto tab = console.widgets().find("tab.view3d");
    ASSERT_TRUE(tab.has_value());
    const float tx = (tab->min.x + tab->max.x) * 0.5f, ty = (tab->min.y + tab->max.y) * 0.5f;
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = ImVec2(tx, ty);
    renderer.frame(console);
    io.MouseDown[0] = true;
    renderer.frame(console);
    io.MouseDown[0] = false;
    renderer.frame(console);
    renderer.frame(console);
    const auto view = console.widgets().find("view3d.view");
    ASSERT_TRUE(view.has_value()) << "the tab opens the 3-D view";
    const float vx = (view->min.x + view->max.x) * 0.5f, vy = (view->min.y + view->max.y) * 0.5f;

    using nlohmann::json;
    json events = json::array();
    auto click = [&](float x, float y, int button, bool shift) {
        events.push_back({{"type", "mouse_move"}, {"x", x}, {"y", y}});
        events.push_back(
            {{"type", "mouse_down"}, {"button", button}, {"x", x}, {"y", y}, {"shift", shift}});
    };
    auto release = [&](float x, float y, int button) {
        events.push_back({{"type", "mouse_up"}, {"button", button}, {"x", x}, {"y", y}});
    };
    click(tx, ty, 0, false);
    release(tx, ty, 0);
    for (const int button : {0, 1, 2}) {
        click(vx, vy, button, false);
        for (int k = 1; k <= 4; ++k)
            events.push_back({{"type", "mouse_move"}, {"x", vx + 15 * k}, {"y", vy - 9 * k}});
        release(vx + 60, vy - 36, button);
    }
    click(vx, vy, 0, true);  // Shift: pan
    events.push_back({{"type", "mouse_move"}, {"x", -500.5}, {"y", 4000.25}});
    release(-500.5, 4000.25, 0);
    events.push_back({{"type", "mouse_move"}, {"x", vx}, {"y", vy}});
    events.push_back({{"type", "wheel"}, {"dx", 0}, {"dy", -3}});
    events.push_back({{"type", "wheel"}, {"dx", 0}, {"dy", 7}});
    for (const char* key : {"ArrowLeft", "ArrowUp", "PageUp", "PageDown", "Home"}) {
        events.push_back({{"type", "key_down"}, {"key", key}});
        events.push_back({{"type", "key_up"}, {"key", key}});
    }
    click(vx, vy, 0, false);
    release(vx, vy, 0);
    EXPECT_EQ(fuzz::console_input(json{{"events", events}}.dump()), "");
}

// view3d::Mesh keeps a draw list within ImGui's 16-bit indices: where the renderer cannot honour
// VtxOffset it stops at its budget (and says so), where it can, ImGui starts a new command past
// 65 536 vertices and every triangle is kept. Drawn for real through the off-screen renderer.
TEST(ConsoleView3dMesh, StaysWithinSixteenBitIndicesEitherWay) {
    OffscreenRenderer renderer(320, 240);
    ImGui::SetCurrentContext(renderer.context());
    for (const bool split : {false, true}) {
        SCOPED_TRACE(split ? "the renderer splits" : "the renderer cannot split");
        unsigned vertices = 0;
        int commands = 0;
        bool full = false, offset = false;
        renderer.frame([&] {
            ImGui::SetNextWindowPos(ImVec2(0, 0));
            ImGui::SetNextWindowSize(ImVec2(320, 240));
            ImGui::Begin("mesh");
            ImDrawList* dl = ImGui::GetWindowDrawList();
            if (!split) dl->Flags &= ~ImDrawListFlags_AllowVtxOffset;
            ASSERT_EQ((dl->Flags & ImDrawListFlags_AllowVtxOffset) != 0, split)
                << "both platforms' contexts are OpenGL 3.3: the backend honours VtxOffset";
            view3d::Mesh mesh(dl);
            for (int k = 0; k < 30000; ++k)  // 90 000 vertices
                mesh.triangle(ImVec2(10, 10), ImVec2(20, 10), ImVec2(15, 20), IM_COL32_WHITE);
            full = mesh.full();
            vertices = static_cast<unsigned>(dl->VtxBuffer.Size);
            for (const ImDrawCmd& c : dl->CmdBuffer) offset = offset || c.VtxOffset > 0;
            commands = dl->CmdBuffer.Size;
            ImGui::End();
        });
        if (split) {
            EXPECT_FALSE(full);
            EXPECT_GE(vertices, 90000u);
            EXPECT_TRUE(offset) << "a command past 65 536 vertices, " << commands << " in all";
        } else {
            EXPECT_TRUE(full) << "the budget was reached and said so";
            EXPECT_LE(vertices, 65535u);
        }
    }
}
