#include "ui/view3d/hull.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace shoal::view3d {

namespace {

// The hull's shape as fractions of its length: the widest ring (its radius) a third of the way
// back from the nose; the fins from 0.3 L behind the centre to the tail, 1.8 radii tall.
constexpr double kRingAt = 0.17, kRadius = 0.13;
constexpr double kFinRoot = 0.3, kFinSpan = 1.8 * kRadius;

// Towards the light: above, a little to the south-west; the top of a hull is its bright side.
const Vec3 kLight = Vec3(-0.35, -0.25, -0.9).normalized();

ImVec2 at(const ScreenPoint& p) {
    return ImVec2(static_cast<float>(p.x), static_cast<float>(p.y));
}

}  // namespace

Mesh::Mesh(ImDrawList* dl)
    : dl_(dl),
      uv_(ImGui::GetFontTexUvWhitePixel()),
      split_((dl->Flags & ImDrawListFlags_AllowVtxOffset) != 0) {}

bool Mesh::room(unsigned vertices) {
    if (full_) return false;
    if (!split_ && dl_->_VtxCurrentIdx + vertices > kVertexBudget) full_ = true;
    return !full_;
}

void Mesh::triangle(ImVec2 a, ImVec2 b, ImVec2 c, ImU32 colour) {
    if (!room(3)) return;
    dl_->PrimReserve(3, 3);
    const ImDrawIdx i = static_cast<ImDrawIdx>(dl_->_VtxCurrentIdx);
    dl_->PrimWriteIdx(i);
    dl_->PrimWriteIdx(static_cast<ImDrawIdx>(i + 1));
    dl_->PrimWriteIdx(static_cast<ImDrawIdx>(i + 2));
    dl_->PrimWriteVtx(a, uv_, colour);
    dl_->PrimWriteVtx(b, uv_, colour);
    dl_->PrimWriteVtx(c, uv_, colour);
}

void Mesh::dot(ImVec2 p, float half, ImU32 colour) {
    if (!room(4)) return;
    dl_->PrimReserve(6, 4);
    dl_->PrimRect(ImVec2(p.x - half, p.y - half), ImVec2(p.x + half, p.y + half), colour);
}

ImU32 shaded(ImU32 colour, double light) {
    const double k = std::clamp(light, 0.0, 1.0);
    auto channel = [&](int shift) {
        const double v = static_cast<double>((colour >> shift) & 0xFF) * k;
        return static_cast<ImU32>(std::lround(v)) << shift;
    };
    return channel(IM_COL32_R_SHIFT) | channel(IM_COL32_G_SHIFT) | channel(IM_COL32_B_SHIFT) |
           (colour & IM_COL32_A_MASK);
}

Vec3 forward_axis(const Pose& pose) {
    const double ct = std::cos(pose.theta), st = std::sin(pose.theta);
    return {ct * std::cos(pose.psi), ct * std::sin(pose.psi), -st};
}

void draw_hull(Mesh& mesh, const Projector& project, const Pose& pose, double length,
               ImU32 colour) {
    // Body axes in NED: forward, starboard (level: no roll), and down = forward x starboard.
    const Vec3 f = forward_axis(pose);
    const Vec3 r(-std::sin(pose.psi), std::cos(pose.psi), 0.0);
    const Vec3 d = f.cross(r);
    const Vec3& c = pose.at;
    const Vec3 nose = c + f * (0.5 * length), tail = c - f * (0.5 * length);
    const Vec3 ring_centre = c + f * (kRingAt * length);
    const double radius = kRadius * length;
    const std::array<Vec3, 4> ring = {ring_centre - d * radius, ring_centre + r * radius,
                                      ring_centre + d * radius, ring_centre - r * radius};
    std::array<Projected, 4> ring_on_screen;
    for (int k = 0; k < 4; ++k) ring_on_screen[k] = project(ring[k]);
    const Projected nose_on = project(nose), tail_on = project(tail), centre_on = project(c);
    if (!nose_on.visible || !tail_on.visible || !centre_on.visible) return;
    for (const Projected& p : ring_on_screen) {
        if (!p.visible) return;
    }

    const Vec3& eye = project.eye();
    // A face of a convex body: drawn when it faces the eye, shaded by its outward normal.
    auto face = [&](const Vec3& a, const Projected& pa, const Vec3& b, const Projected& pb,
                    const Vec3& q, const Projected& pq) {
        Vec3 n = (b - a).cross(q - a);
        const Vec3 centroid = (a + b + q) / 3.0;
        if (n.dot(centroid - c) < 0) n = -n;
        if (n.dot(centroid - eye) >= 0) return;
        const double light = 0.45 + 0.55 * std::max(0.0, n.normalized().dot(kLight));
        mesh.triangle(at(pa.at), at(pb.at), at(pq.at), shaded(colour, light));
    };
    // A fin: a flat plate, seen from either side.
    const Vec3 root = c - f * (kFinRoot * length);
    auto fin = [&](const Vec3& out) {
        const Vec3 tip = tail + out * (kFinSpan * length) + f * (0.05 * length);
        const Projected tip_on = project(tip), root_on = project(root);
        if (!tip_on.visible || !root_on.visible) return;
        const Vec3 n = (tail - root).cross(tip - root).normalized();
        const double light = 0.35 + 0.5 * std::abs(n.dot(kLight));
        mesh.triangle(at(root_on.at), at(tail_on.at), at(tip_on.at), shaded(colour, light * 0.85));
    };
    // Painter's order within the vehicle: the fins farther than its centre, the hull, the rest.
    const std::array<Vec3, 4> fins = {-d, r, d, -r};
    auto fin_depth = [&](const Vec3& out) {
        return project(tail + out * (kFinSpan * length * 0.5)).depth;
    };
    for (const Vec3& out : fins) {
        if (fin_depth(out) > centre_on.depth) fin(out);
    }
    for (int k = 0; k < 4; ++k) {
        const int j = (k + 1) % 4;
        face(nose, nose_on, ring[k], ring_on_screen[k], ring[j], ring_on_screen[j]);
        face(tail, tail_on, ring[j], ring_on_screen[j], ring[k], ring_on_screen[k]);
    }
    for (const Vec3& out : fins) {
        if (fin_depth(out) <= centre_on.depth) fin(out);
    }
}

void draw_arrow(Mesh& mesh, const Projector& project, const Pose& pose, double length,
                ImU32 colour) {
    const Vec3 f = forward_axis(pose);
    const Projected nose = project(pose.at + f * (0.5 * length)),
                    tail = project(pose.at - f * (0.5 * length));
    if (!nose.visible || !tail.visible) return;
    const double dx = nose.at.x - tail.at.x, dy = nose.at.y - tail.at.y;
    const double len = std::hypot(dx, dy);
    // Seen nose-on the arrow has no direction: a small triangle all the same.
    const double ux = len > 0.5 ? dx / len : 0.0, uy = len > 0.5 ? dy / len : -1.0;
    const double half = std::max(1.5, 0.35 * len);
    const double reach = std::max(len, 3.0);
    const ImVec2 tip(static_cast<float>(tail.at.x + ux * reach),
                     static_cast<float>(tail.at.y + uy * reach));
    mesh.triangle(tip,
                  ImVec2(static_cast<float>(tail.at.x - uy * half),
                         static_cast<float>(tail.at.y + ux * half)),
                  ImVec2(static_cast<float>(tail.at.x + uy * half),
                         static_cast<float>(tail.at.y - ux * half)),
                  colour);
}

}  // namespace shoal::view3d
