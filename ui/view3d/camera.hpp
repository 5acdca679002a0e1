// The 3-D view's camera (docs/console.md, "3-D view"): an orbit camera about a target point in
// the mission's NED frame (x north, y east, z down, m), its view-projection, the projection of
// world points to the screen, and the ray under a screen point for picking. Pure arithmetic on
// plain values, no ImGui: the panel draws what this projects. Every setter clamps (distance,
// pitch, coordinates) and ignores non-finite input, so that no drag, wheel or fleet far away
// can leave the camera in a state it cannot draw from.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <span>

namespace shoal::view3d {

using Vec3 = Eigen::Vector3d;  // NED, m

inline constexpr double kMinDistance = 0.5;      // m from the target
inline constexpr double kMaxDistance = 1.0e6;    // m
inline constexpr double kMaxPitch = 1.553;       // rad (89 degrees): never straight up or down
inline constexpr double kMaxCoordinate = 1.0e7;  // m: a target farther out is clamped
inline constexpr double kFieldOfView = 0.7854;   // rad, vertical (45 degrees)
inline constexpr double kMaxScreen = 1.0e5;      // px from the viewport: farther projections clamp

// Where the view is drawn on the screen, px (top-left corner and size).
struct Viewport {
    double x = 0, y = 0, width = 1, height = 1;
};

struct ScreenPoint {
    double x = 0, y = 0;
};

// A world point on the screen: `depth` is its distance along the view axis (m), `visible`
// whether it lies in front of the near plane (and was finite).
struct Projected {
    ScreenPoint at;
    double depth = 0;
    bool visible = false;
};

struct Ray {
    Vec3 origin, direction;  // direction of unit length
};

class OrbitCamera {
  public:
    // Looking from the south-west, 30 degrees above the horizon, 100 m out.
    OrbitCamera() = default;

    const Vec3& target() const { return target_; }
    double yaw() const { return yaw_; }      // the eye's bearing from the target, rad from north
    double pitch() const { return pitch_; }  // the eye's elevation above the target, rad
    double distance() const { return distance_; }
    Vec3 eye() const;
    // Unit vectors of the camera in NED: forward (eye to target), right and up on the screen.
    Vec3 forward() const;
    Vec3 right() const;
    Vec3 up() const;

    void set_target(const Vec3& target);
    void set_angles(double yaw, double pitch);
    void set_distance(double distance);
    // Drag: the eye turns about the target (which stays where it is on the screen).
    void orbit(double yaw_by, double pitch_by);
    // Drag: the target moves with the pointer, by `dx, dy` px on a viewport of `height` px.
    void pan(double dx, double dy, double height);
    // Wheel: the distance divided by `factor` (> 1 comes closer).
    void zoom(double factor);
    // Target at the box's centre, distance so that the box's bounding sphere fills the view.
    void fit(const Vec3& lo, const Vec3& hi, const Viewport& viewport);

    // Column-vector matrices: clip = projection * view * (p, 1), OpenGL's conventions (camera
    // looking down its -z, clip w = depth), for whoever wants the matrices themselves.
    Eigen::Matrix4d view() const;
    Eigen::Matrix4d projection(const Viewport& viewport) const;
    double near_plane() const;

  private:
    Vec3 target_ = Vec3::Zero();
    double yaw_ = -2.356;  // south-west
    double pitch_ = 0.5236;
    double distance_ = 100.0;
};

// The camera frozen for one frame, in the arithmetic the panel runs for every point it draws.
class Projector {
  public:
    Projector(const OrbitCamera& camera, const Viewport& viewport);

    Projected operator()(const Vec3& p) const;
    // The segment a-b cut at the near plane and projected; none when wholly behind it.
    std::optional<std::pair<ScreenPoint, ScreenPoint>> segment(const Vec3& a, const Vec3& b) const;
    // Pixels one metre spans at `depth` m.
    double pixels_per_metre(double depth) const { return focal_ / depth; }
    double focal() const { return focal_; }  // px
    // The ray from the eye through screen point q.
    Ray ray(ScreenPoint q) const;
    const Vec3& eye() const { return eye_; }

  private:
    ScreenPoint screen(const Vec3& camera_space) const;
    Vec3 to_camera(const Vec3& p) const;  // (right, up, forward) coordinates

    Vec3 eye_, right_, up_, forward_;
    double near_;
    Viewport viewport_;  // made finite and at least a pixel across
    double focal_ = 1, cx_ = 0, cy_ = 0;
};

// The point nearest the ray's origin among those the ray passes within reach of: `radius` m, or
// `angle` rad as seen from the eye (a few pixels over the focal length), whichever is larger.
// Points behind the origin and non-finite ones are never picked. -1 when none is in reach.
int pick(const Ray& ray, std::span<const Vec3> points, double radius, double angle);

}  // namespace shoal::view3d
