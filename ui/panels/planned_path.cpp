#include "ui/panels/planned_path.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/engine/leader.hpp"
#include "ui/locate.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr float kHandle = 5.0f;        // px: half the side of a waypoint's square
constexpr float kLegPick = 6.0f;       // px: a double-click this close to a leg adds a waypoint
constexpr std::size_t kPoints = 2000;  // the line's samples: one polyline at any fleet size

float distance_to_segment(ImVec2 q, ImVec2 a, ImVec2 b, float& along) {
    const float dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    along = len2 > 0 ? std::clamp(((q.x - a.x) * dx + (q.y - a.y) * dy) / len2, 0.0f, 1.0f) : 0;
    return std::hypot(q.x - (a.x + along * dx), q.y - (a.y + along * dy));
}

}  // namespace

std::vector<Eigen::Vector3d> planned_path_points(const Mission& m, std::size_t count) {
    std::vector<Eigen::Vector3d> points;
    try {
        const LeaderPath path(m.leader, m.time.end);
        // The spiral's one turn, a route's whole course (one period of a closed one), an
        // expression over the run.
        const double span =
            path.kind() == PathKind::spiral ? std::min(path.span(), m.time.end) : path.span();
        points.reserve(count + 1);
        for (std::size_t k = 0; k <= count; ++k) {
            const LeaderState l = path.at(span * double(k) / double(count));
            points.emplace_back(l.p(0), l.p(1), l.p(2));
        }
    } catch (const std::exception&) {
        // A mission the runner holds was validated; nothing to draw otherwise.
        points.clear();
    }
    return points;
}

void PlannedPath::rebuild(const Mission& m) {
    line_.clear();
    waypoints_.clear();
    dragged_ = -1;
    for (const Eigen::Vector3d& p : planned_path_points(m, kPoints))
        line_.push_back({p.x(), p.y()});
    if (m.leader.path.kind == PathKind::waypoints) {
        for (const Waypoint& w : m.leader.path.waypoints) waypoints_.push_back({w.x, w.y});
    }
}

void PlannedPath::draw(ImDrawList* dl, const ToScreen& screen) const {
    if (line_.size() > 1) {
        std::vector<ImVec2> points;
        points.reserve(line_.size());
        for (const Xy& p : line_) points.push_back(screen(p));
        dl->AddPolyline(points.data(), static_cast<int>(points.size()), planned_path_colour(130),
                        ImDrawFlags_None, 1.5f);
    }
    char label[16];
    for (std::size_t k = 0; k < waypoints_.size(); ++k) {
        const Xy w = int(k) == dragged_ ? drag_to_ : waypoints_[k];
        const ImVec2 q = screen(w);
        const bool held = int(k) == dragged_;
        dl->AddRectFilled(ImVec2(q.x - kHandle, q.y - kHandle),
                          ImVec2(q.x + kHandle, q.y + kHandle),
                          planned_path_colour(held ? 255 : 150));
        dl->AddRect(ImVec2(q.x - kHandle, q.y - kHandle), ImVec2(q.x + kHandle, q.y + kHandle),
                    IM_COL32(0, 0, 0, 200));
        std::snprintf(label, sizeof label, "%zu", k);
        dl->AddText(ImVec2(q.x + kHandle + 2, q.y - kHandle - 2), planned_path_colour(220), label);
        locate("formation.waypoint[" + std::to_string(k) + "]",
               Rect{{q.x - kHandle, q.y - kHandle}, {q.x + kHandle, q.y + kHandle}});
    }
}

int PlannedPath::handle_at(ImVec2 q, const ToScreen& screen) const {
    for (std::size_t k = waypoints_.size(); k-- > 0;) {
        const ImVec2 p = screen(waypoints_[k]);
        if (std::abs(p.x - q.x) <= kHandle + 2 && std::abs(p.y - q.y) <= kHandle + 2) return int(k);
    }
    return -1;
}

void PlannedPath::send(const Mission& edited, Commands& out) {
    refusal_ = send_edit(out, edited);
}

bool PlannedPath::mouse(const Mission& m, bool hovered, bool active, const ToScreen& screen,
                        const ToWorld& world, Commands& out) {
    if (m.leader.path.kind != PathKind::waypoints || waypoints_.empty()) return false;
    const ImGuiIO& io = ImGui::GetIO();
    auto& list = m.leader.path.waypoints;
    if (dragged_ >= 0) {
        const Xy w = world(io.MousePos);
        // A tenth of a metre, as the slots move.
        drag_to_ = {std::round((waypoints_[dragged_].x + w.x - drag_from_.x) * 10) / 10,
                    std::round((waypoints_[dragged_].y + w.y - drag_from_.y) * 10) / 10};
        ImGui::SetTooltip("waypoints[%d] (%.1f, %.1f) m", dragged_, drag_to_.x, drag_to_.y);
        if (active) return true;
        // Released: the waypoint moves (its depth and speed kept).
        if (std::size_t(dragged_) < list.size() &&
            (drag_to_.x != list[dragged_].x || drag_to_.y != list[dragged_].y)) {
            Mission edited = m;
            edited.leader.path.waypoints[dragged_].x = drag_to_.x;
            edited.leader.path.waypoints[dragged_].y = drag_to_.y;
            send(edited, out);
        }
        dragged_ = -1;
        return true;
    }
    if (!hovered) return false;
    const int k = handle_at(io.MousePos, screen);
    const bool remove = k >= 0 && (ImGui::IsMouseClicked(ImGuiMouseButton_Right) ||
                                   ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete), false));
    if (remove && std::size_t(k) < list.size()) {
        Mission edited = m;
        edited.leader.path.waypoints.erase(edited.leader.path.waypoints.begin() + k);
        send(edited, out);
        return true;
    }
    if (k >= 0 && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) return true;
    if (k >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
        dragged_ = k;
        drag_from_ = world(io.MousePos);
        drag_to_ = waypoints_[k];
        return true;
    }
    if (k >= 0) {
        const Waypoint& w = list[std::size_t(k)];
        ImGui::SetTooltip(
            "waypoints[%d] (%.1f, %.1f, %.1f) m\ndrag to move it, right-click or "
            "Delete to remove it",
            k, w.x, w.y, w.z);
        return false;
    }
    // A double-click on a leg adds a waypoint there, its depth between the leg's ends.
    if (ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
        const bool closed = m.leader.path.end == PathEnd::loop;
        const std::size_t legs = closed ? list.size() : list.size() - 1;
        for (std::size_t leg = 0; leg < legs; ++leg) {
            const std::size_t next = (leg + 1) % list.size();
            float along = 0;
            const float d = distance_to_segment(io.MousePos, screen(waypoints_[leg]),
                                                screen(waypoints_[next]), along);
            if (d > kLegPick) continue;
            const Xy w = world(io.MousePos);
            Waypoint added = list[leg];
            added.x = std::round(w.x * 10) / 10;
            added.y = std::round(w.y * 10) / 10;
            added.z = list[leg].z + along * (list[next].z - list[leg].z);
            Mission edited = m;
            edited.leader.path.waypoints.insert(
                edited.leader.path.waypoints.begin() + long(leg) + 1, added);
            send(edited, out);
            return true;
        }
    }
    return false;
}

}  // namespace shoal
