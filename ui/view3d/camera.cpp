#include "ui/view3d/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shoal::view3d {

namespace {

// NED's up: the camera's screen-up leans towards the surface, z = 0 above z = 10.
const Vec3 kWorldUp(0.0, 0.0, -1.0);

bool finite(const Vec3& v) {
    return v.allFinite();
}

double clamp_screen(double v, double low, double high) {
    return std::clamp(v, low - kMaxScreen, high + kMaxScreen);
}

// A viewport anything can be drawn into: finite, at least a pixel across.
Viewport sane(const Viewport& v) {
    auto size = [](double s) { return std::isfinite(s) ? std::clamp(s, 1.0, 1e6) : 1.0; };
    auto place = [](double p) { return std::isfinite(p) ? std::clamp(p, -1e6, 1e6) : 0.0; };
    return {place(v.x), place(v.y), size(v.width), size(v.height)};
}

}  // namespace

Vec3 OrbitCamera::eye() const {
    return target_ - distance_ * forward();
}

Vec3 OrbitCamera::forward() const {
    const double c = std::cos(pitch_);
    // From the eye, at bearing yaw and elevation pitch from the target, towards the target.
    return -Vec3(c * std::cos(yaw_), c * std::sin(yaw_), -std::sin(pitch_));
}

Vec3 OrbitCamera::right() const {
    return forward().cross(kWorldUp).normalized();  // |pitch| < 90 degrees: never parallel
}

Vec3 OrbitCamera::up() const {
    return right().cross(forward());
}

void OrbitCamera::set_target(const Vec3& target) {
    if (!finite(target)) return;
    target_ = target.cwiseMax(-kMaxCoordinate).cwiseMin(kMaxCoordinate);
}

void OrbitCamera::set_angles(double yaw, double pitch) {
    if (std::isfinite(yaw)) yaw_ = std::remainder(yaw, 2.0 * M_PI);
    if (std::isfinite(pitch)) pitch_ = std::clamp(pitch, -kMaxPitch, kMaxPitch);
}

void OrbitCamera::set_distance(double distance) {
    if (std::isfinite(distance)) distance_ = std::clamp(distance, kMinDistance, kMaxDistance);
}

void OrbitCamera::orbit(double yaw_by, double pitch_by) {
    if (!std::isfinite(yaw_by) || !std::isfinite(pitch_by)) return;
    set_angles(std::remainder(yaw_ + std::remainder(yaw_by, 2.0 * M_PI), 2.0 * M_PI),
               pitch_ + std::clamp(pitch_by, -M_PI, M_PI));
}

void OrbitCamera::pan(double dx, double dy, double height) {
    if (!std::isfinite(dx) || !std::isfinite(dy) || !(height >= 1.0)) return;
    const double metres_per_px = distance_ * 2.0 * std::tan(kFieldOfView / 2.0) / height;
    const double limit = 4.0 * kMaxScreen;  // px: a larger jump is no drag
    const Vec3 moved = target_ - right() * (std::clamp(dx, -limit, limit) * metres_per_px) +
                       up() * (std::clamp(dy, -limit, limit) * metres_per_px);
    set_target(moved);
}

void OrbitCamera::zoom(double factor) {
    if (!std::isfinite(factor) || factor <= 0.0) return;
    set_distance(distance_ / factor);
}

void OrbitCamera::fit(const Vec3& lo, const Vec3& hi, const Viewport& viewport) {
    if (!finite(lo) || !finite(hi)) return;
    set_target(0.5 * (lo + hi));
    const double radius = std::max(0.5 * (hi - lo).norm(), 1.0);
    const Viewport v = sane(viewport);
    const double aspect = v.width / v.height;
    const double half_y = kFieldOfView / 2.0;
    const double half_x = std::atan(std::tan(half_y) * std::clamp(aspect, 1e-3, 1e3));
    set_distance(radius / std::sin(std::min(half_x, half_y)));
    // The sphere is loose for a flat fleet: the nearest distance (bisected, to 1 %) at which
    // every corner of the box stays within 92 % of the view.
    auto fits = [&] {
        const Projector project(*this, v);
        for (int k = 0; k < 8; ++k) {
            const Vec3 corner(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(),
                              k & 4 ? hi.z() : lo.z());
            const Projected p = project(corner);
            if (!p.visible || std::abs(p.at.x - v.x - 0.5 * v.width) > 0.46 * v.width ||
                std::abs(p.at.y - v.y - 0.5 * v.height) > 0.46 * v.height)
                return false;
        }
        return true;
    };
    double good = distance_, near = 0.3 * distance_;
    for (int step = 0; step < 7; ++step) {
        set_distance(0.5 * (good + near));
        (fits() ? good : near) = distance_;
    }
    set_distance(good);
}

double OrbitCamera::near_plane() const {
    return std::clamp(0.01 * distance_, 0.05, 10.0);
}

Eigen::Matrix4d OrbitCamera::view() const {
    const Vec3 r = right(), u = up(), f = forward(), e = eye();
    Eigen::Matrix4d v = Eigen::Matrix4d::Identity();
    v.block<1, 3>(0, 0) = r.transpose();
    v.block<1, 3>(1, 0) = u.transpose();
    v.block<1, 3>(2, 0) = -f.transpose();
    v(0, 3) = -r.dot(e);
    v(1, 3) = -u.dot(e);
    v(2, 3) = f.dot(e);
    return v;
}

Eigen::Matrix4d OrbitCamera::projection(const Viewport& viewport) const {
    // Infinite far plane: nothing of a mission is too far to draw.
    const double f = 1.0 / std::tan(kFieldOfView / 2.0);
    const Viewport v = sane(viewport);
    const double aspect = v.width / v.height;
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
    p(0, 0) = f / aspect;
    p(1, 1) = f;
    p(2, 2) = -1.0;
    p(2, 3) = -2.0 * near_plane();
    p(3, 2) = -1.0;
    return p;
}

Projector::Projector(const OrbitCamera& camera, const Viewport& viewport)
    : eye_(camera.eye()),
      right_(camera.right()),
      up_(camera.up()),
      forward_(camera.forward()),
      near_(camera.near_plane()),
      viewport_(sane(viewport)) {
    focal_ = 0.5 * viewport_.height / std::tan(kFieldOfView / 2.0);
    cx_ = viewport_.x + 0.5 * viewport_.width;
    cy_ = viewport_.y + 0.5 * viewport_.height;
}

Vec3 Projector::to_camera(const Vec3& p) const {
    const Vec3 d = p - eye_;
    return {d.dot(right_), d.dot(up_), d.dot(forward_)};
}

ScreenPoint Projector::screen(const Vec3& c) const {
    return {
        clamp_screen(cx_ + focal_ * c.x() / c.z(), viewport_.x, viewport_.x + viewport_.width),
        clamp_screen(cy_ - focal_ * c.y() / c.z(), viewport_.y, viewport_.y + viewport_.height)};
}

Projected Projector::operator()(const Vec3& p) const {
    Projected out;
    if (!finite(p)) return out;
    const Vec3 c = to_camera(p);
    out.depth = c.z();
    out.visible = c.z() >= near_;
    if (out.visible) out.at = screen(c);
    return out;
}

std::optional<std::pair<ScreenPoint, ScreenPoint>> Projector::segment(const Vec3& a,
                                                                      const Vec3& b) const {
    if (!finite(a) || !finite(b)) return std::nullopt;
    Vec3 ca = to_camera(a), cb = to_camera(b);
    if (ca.z() < near_ && cb.z() < near_) return std::nullopt;
    // The end behind the near plane moved along the segment onto it.
    if (ca.z() < near_) ca = cb + (ca - cb) * ((cb.z() - near_) / (cb.z() - ca.z()));
    if (cb.z() < near_) cb = ca + (cb - ca) * ((ca.z() - near_) / (ca.z() - cb.z()));
    return std::pair(screen(ca), screen(cb));
}

Ray Projector::ray(ScreenPoint q) const {
    const double x =
        std::isfinite(q.x) ? clamp_screen(q.x, viewport_.x, viewport_.x + viewport_.width) : cx_;
    const double y =
        std::isfinite(q.y) ? clamp_screen(q.y, viewport_.y, viewport_.y + viewport_.height) : cy_;
    const Vec3 d = forward_ + right_ * ((x - cx_) / focal_) - up_ * ((y - cy_) / focal_);
    return {eye_, d.normalized()};
}

int pick(const Ray& ray, std::span<const Vec3> points, double radius, double angle) {
    int best = -1;
    double best_t = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec3 v = points[i] - ray.origin;
        const double t = v.dot(ray.direction);
        if (!(t > 0.0) || !(t < best_t)) continue;  // also drops NaN
        const double off = (v - t * ray.direction).norm();
        if (off <= std::max(radius, angle * t)) best = static_cast<int>(i), best_t = t;
    }
    return best;
}

}  // namespace shoal::view3d
