// Formation view: the top view (x north up, y east right, as NED is drawn on a chart) and the
// depth profile. Leader and followers with their trails (Runner history), the target slots
// p0 + o_i, the links of the live topology (a link lights up while an event message crosses it:
// Runner::events_since and the link's delay), and the followers' estimates of the leader.
// Dragging a slot moves that follower's offset. A large fleet is drawn as points when zoomed
// out (vehicles when zoomed in), a click picks a follower (Ctrl+click adds), and only the
// selection's links, slots, trails and labels are drawn: every follower's only when few.
// In an ocean current (environment.current) the water is drawn as arrows on a grid over the
// view and at each vehicle; under the acoustic modem (channel.acoustic) the modem's range is a
// circle around each selected follower and the links take the colour of their delivery ratio.
#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include "sim/engine/channel.hpp"
#include "sim/engine/current.hpp"
#include "ui/edit.hpp"
#include "ui/graph_edges.hpp"
#include "ui/link_delays.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/panels/chart_glyphs.hpp"
#include "ui/panels/planned_path.hpp"
#include "ui/plot.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr float kDepthHeight = 120.0f;
constexpr float kSlotRadius = 6.0f;
constexpr double kMinExtent = 10.0;  // m: the smallest square the auto-fit shows
constexpr float kPickRadius = 8.0f;  // px: a click this close to a vehicle picks it
constexpr float kVehiclePixels = 14.0f;

class FormationPanel final : public Panel {
  public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands& out) override {
        if (serial_ != state.mission_serial) {
            delays_.rebuild(state.mission);
            edges_ = graph_edges(state.mission);
            try {
                water_ = CurrentField(state.mission.environment.current);
            } catch (const std::exception&) {
                water_ = CurrentField();  // a mission is validated before it gets here
            }
            path_.rebuild(state.mission);
            serial_ = state.mission_serial;
        }
        toolbar();
        const ImVec2 avail = ImGui::GetContentRegionAvail();
        const float top_h =
            std::max(80.0f, avail.y - kDepthHeight - ImGui::GetStyle().ItemSpacing.y);
        top_view(s, state, out, ImVec2(avail.x, top_h));
        depth_profile(s, state);
    }

  private:
    struct Xy {
        double x, y;  // north, east
    };

    void toolbar() {
        ImGui::Checkbox("links", &show_links_);
        ImGui::SameLine();
        ImGui::Checkbox("estimates", &show_estimates_);
        ImGui::SameLine();
        trail_and_fit(trail_, fitted_);
        ImGui::SameLine();
        ImGui::TextColored(as_vec4(muted_colour()),
                           "wheel: zoom, drag: pan or move a slot \u25CB or waypoint \u25A1");
    }

    ImVec2 screen(Xy p) const {
        return ImVec2(origin_.x + static_cast<float>((p.y - centre_.y) * scale_),
                      origin_.y - static_cast<float>((p.x - centre_.x) * scale_));
    }
    Xy world(ImVec2 q) const {
        return {centre_.x - (q.y - origin_.y) / scale_, centre_.y + (q.x - origin_.x) / scale_};
    }

    // Drawn one by one (slot, trail, label, estimate, links): every follower of a small fleet,
    // the selection of a large one.
    bool whole(int n) const { return n <= kFleetDrawnWhole; }
    bool detailed(const ConsoleState& state, int n, int i) const {
        return whole(n) || state.selection.contains(i);
    }

    // What the top view draws this frame, in world metres (x north, y east).
    struct TopScene {
        int n = 0;
        Xy leader{0, 0};
        std::vector<Xy> followers, slots;  // true positions; slots p0 + o_i
        std::vector<int> trailed;          // followers whose trails are drawn
        std::size_t first = 0;             // the history's first row within the trail
        bool history_ok = false;           // the history holds this fleet
    };

    // The top view: the scene, the fit, the operator's gestures, then the picture and the
    // tooltips, each below.
    void top_view(const Snapshot& s, const ConsoleState& state, Commands& out, ImVec2 size) {
        if (static_cast<int>(state.mission.vehicles.followers.size()) != s.eta.cols()) {
            ImGui::Dummy(
                size);  // a new fleet on its way to the runner: drawn from its first snapshot
            return;
        }
        const TopScene scene = top_scene(s, state);
        const ImVec2 at = ImGui::GetCursorScreenPos();
        ImGui::InvisibleButton(
            "##top", ImVec2(std::max(size.x, 1.0f), std::max(size.y, 1.0f)),
            ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
        ImGui::SetItemUsingMouseWheel();
        const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
        const ImVec2 end(at.x + size.x, at.y + size.y);
        origin_ = ImVec2((at.x + end.x) * 0.5f, (at.y + end.y) * 0.5f);
        if (fitted_) fit(scene, state.history, size);
        // Vehicles as triangles where the fleet's spacing leaves room for them (or few are drawn).
        const int n = scene.n;
        const double spacing = n > 1 ? std::sqrt(extent_area(scene.followers) / n) : kMinExtent;
        const bool glyphs = whole(n) || spacing * scale_ >= kVehiclePixels;
        interact(scene, state, out, hovered, active);
        ImDrawList* dl = ImGui::GetWindowDrawList();
        dl->PushClipRect(at, end, true);
        dl->AddRectFilled(at, end, IM_COL32(8, 20, 34, 255));
        grid(dl, at, end);
        path_.draw(dl, [this](PlannedPath::Xy p) { return screen({p.x, p.y}); });
        const ImRect view(ImVec2(at.x - 10, at.y - 10), ImVec2(end.x + 10, end.y + 10));  // culling
        draw_trails(dl, scene, state);
        if (show_links_) links(dl, s, state, scene.leader, scene.followers);
        if (water_.active()) water(dl, s, state, at, end, scene.followers);
        if (const auto& range = state.mission.channel.acoustic.max_range;
            state.mission.channel.acoustic.enabled && range) {
            for (const int i : state.selection.followers()) {
                if (i >= scene.n) continue;
                dl->AddCircle(screen(scene.followers[i]), static_cast<float>(*range * scale_),
                              IM_COL32(120, 200, 255, 110), 64, 1.0f);
            }
        }
        draw_slots(dl, scene, s, state, view, glyphs);
        draw_vehicles(dl, scene, s, state, view, glyphs);
        chart_legend(dl, at, !whole(n));
        dl->PopClipRect();
        tooltips(scene, s, state, hovered);
        if (refusal_) error_text(refusal_->message);
        if (path_.refusal()) error_text(path_.refusal()->message);
    }

    TopScene top_scene(const Snapshot& s, const ConsoleState& state) const {
        const Mission& m = state.mission;
        const HistoryCache& h = state.history;
        TopScene scene;
        scene.n = static_cast<int>(s.eta.cols());
        const int n = scene.n;
        const std::span<const double> t = h.t();
        scene.first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), s.t - trail_) -
                                               t.begin());
        scene.history_ok = h.followers() == n;
        scene.leader = {s.leader.p(0), s.leader.p(1)};
        scene.followers.resize(n);
        scene.slots.resize(n);
        for (int i = 0; i < n; ++i) {
            scene.followers[i] = {s.eta(0, i), s.eta(1, i)};
            const auto& o = m.vehicles.followers[i].offset;
            scene.slots[i] = {scene.leader.x + o[0], scene.leader.y + o[1]};
        }
        // The trails are the true positions sampled (not rebuilt from the formation error and
        // today's offsets, which would move the whole trail when an offset is edited).
        if (scene.history_ok) {
            for (int i = 0; i < n; ++i) {
                if (h.holds(i) && detailed(state, n, i)) scene.trailed.push_back(i);
            }
        }
        return scene;
    }

    // Centre and scale that show the leader, every vehicle and slot and the trails drawn.
    void fit(const TopScene& scene, const HistoryCache& h, ImVec2 size) {
        double x0 = scene.leader.x, x1 = scene.leader.x, y0 = scene.leader.y, y1 = scene.leader.y;
        auto grow = [&](Xy p) {
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
            x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y),
            y1 = std::max(y1, p.y);
        };
        for (int i = 0; i < scene.n; ++i) grow(scene.followers[i]), grow(scene.slots[i]);
        if (scene.history_ok) {
            const std::span<const double> t = h.t();
            const auto lx = h.leader(0), ly = h.leader(1);
            for (std::size_t r = scene.first; r < t.size(); ++r) grow({lx[r], ly[r]});
            for (const int i : scene.trailed) {
                const auto ex = h.follower("eta", i, 0), ey = h.follower("eta", i, 1);
                for (std::size_t r = scene.first; r < t.size(); ++r) grow({ex[r], ey[r]});
            }
        }
        centre_ = {(x0 + x1) * 0.5, (y0 + y1) * 0.5};
        const double dx = std::max(x1 - x0, kMinExtent) * 1.15,
                     dy = std::max(y1 - y0, kMinExtent) * 1.15;
        scale_ = std::min(size.x / dy, size.y / dx);
    }

    // A drawn slot under the mouse is dragged (its offset sent when let go); a click (no drag)
    // picks the nearest vehicle; elsewhere the view pans and zooms.
    void interact(const TopScene& scene, const ConsoleState& state, Commands& out, bool hovered,
                  bool active) {
        const Mission& m = state.mission;
        const int n = scene.n;
        const ImGuiIO& io = ImGui::GetIO();
        const auto to_screen = [this](PlannedPath::Xy p) { return screen({p.x, p.y}); };
        const auto to_world = [this](ImVec2 q) {
            const Xy w = world(q);
            return PlannedPath::Xy{w.x, w.y};
        };
        const bool on_path = path_.mouse(m, hovered, active, to_screen, to_world, out);
        if (hovered && !on_path && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
            dragged_slot_ = -1;
            for (int i = 0; i < n; ++i) {
                if (!detailed(state, n, i)) continue;
                const ImVec2 q = screen(scene.slots[i]);
                if (std::hypot(q.x - io.MousePos.x, q.y - io.MousePos.y) <= kSlotRadius + 3.0f)
                    dragged_slot_ = i;
            }
            drag_from_ = world(io.MousePos);
            press_at_ = io.MousePos;
        }
        const bool released =
            ImGui::IsItemDeactivated() && ImGui::IsMouseReleased(ImGuiMouseButton_Left);
        const bool click =
            released && !on_path &&
            std::hypot(io.MousePos.x - press_at_.x, io.MousePos.y - press_at_.y) < 3.0f;
        if (dragged_slot_ >= 0 && !active) {
            // Released: the offset moves by the drag (to a tenth of a metre), so a drag along one
            // axis leaves the other exactly as it was, wherever on the circle it was grabbed.
            const Xy d = drag_delta();
            Mission edited = m;
            auto& o = edited.vehicles.followers[dragged_slot_].offset;
            o[0] += d.x;
            o[1] += d.y;
            if (o != m.vehicles.followers[dragged_slot_].offset) refusal_ = send_edit(out, edited);
            dragged_slot_ = -1;
        }
        if (click) {
            const int i = nearest(scene.followers, io.MousePos);
            if (i >= 0 && io.KeyCtrl) {
                state.selection.toggle(i);
            } else if (i >= 0) {
                state.selection.only(i);
            }
        }
        if (active && !on_path && dragged_slot_ < 0 &&
            (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f) &&
            (ImGui::IsMouseDragging(ImGuiMouseButton_Left) ||
             ImGui::IsMouseDragging(ImGuiMouseButton_Right))) {
            centre_.x += io.MouseDelta.y / scale_;
            centre_.y -= io.MouseDelta.x / scale_;
            fitted_ = false;
        }
        if (hovered && io.MouseWheel != 0.0f) {
            const Xy before = world(io.MousePos);
            scale_ *= std::pow(1.2, io.MouseWheel);
            const Xy after = world(io.MousePos);
            centre_.x += before.x - after.x;
            centre_.y += before.y - after.y;
            fitted_ = false;
        }
        if (hovered && !on_path && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) {
            fitted_ = true;
        }
    }

    // The leader's trail and those of the followers drawn one by one.
    void draw_trails(ImDrawList* dl, const TopScene& scene, const ConsoleState& state) const {
        const HistoryCache& h = state.history;
        const std::span<const double> t = h.t();
        if (!scene.history_ok || scene.first + 1 >= t.size()) return;
        std::vector<ImVec2> line;
        line.reserve(t.size() - scene.first);
        const auto lx = h.leader(0), ly = h.leader(1);
        for (std::size_t r = scene.first; r < t.size(); ++r) line.push_back(screen({lx[r], ly[r]}));
        dl->AddPolyline(line.data(), static_cast<int>(line.size()),
                        with_alpha(leader_colour(), 110), ImDrawFlags_None, 1.0f);
        for (const int i : scene.trailed) {
            const auto ex = h.follower("eta", i, 0), ey = h.follower("eta", i, 1);
            line.clear();
            for (std::size_t r = scene.first; r < t.size(); ++r)
                line.push_back(screen({ex[r], ey[r]}));
            dl->AddPolyline(line.data(), static_cast<int>(line.size()),
                            with_alpha(colour(state, scene.n, i), 130), ImDrawFlags_None, 1.0f);
            const ImVec2 head = line.back();
            locate("formation.trail[" + std::to_string(i) + "]", Rect{head, head});
        }
    }

    // Each slot tied to its vehicle (the one being dragged where the mouse has it), and the
    // follower's estimate of the leader.
    void draw_slots(ImDrawList* dl, const TopScene& scene, const Snapshot& s,
                    const ConsoleState& state, const ImRect& view, bool glyphs) const {
        const int n = scene.n;
        for (int i = 0; i < n; ++i) {
            if (!detailed(state, n, i) && !glyphs) continue;
            const ImU32 c = colour(state, n, i);
            Xy slot = scene.slots[i];
            if (i == dragged_slot_) slot = {slot.x + drag_delta().x, slot.y + drag_delta().y};
            const ImVec2 q = screen(slot);
            if (!view.Contains(q)) continue;
            dl->AddLine(screen(scene.followers[i]), q, with_alpha(c, 60), 1.0f);
            dl->AddCircle(q, kSlotRadius, with_alpha(c, i == dragged_slot_ ? 255 : 170), 16, 1.5f);
            if (detailed(state, n, i)) {
                locate("formation.slot[" + std::to_string(i) + "]",
                       Rect{{q.x - kSlotRadius, q.y - kSlotRadius},
                            {q.x + kSlotRadius, q.y + kSlotRadius}});
            }
            if (show_estimates_ && detailed(state, n, i)) {
                const ImVec2 e = screen({s.p_hat(0, i), s.p_hat(1, i)});
                dl->AddLine(ImVec2(e.x - 4, e.y), ImVec2(e.x + 4, e.y), c, 1.5f);
                dl->AddLine(ImVec2(e.x, e.y - 4), ImVec2(e.x, e.y + 4), c, 1.5f);
            }
        }
    }

    // The leader, the fleet (glyphs or points), then the selection over it.
    void draw_vehicles(ImDrawList* dl, const TopScene& scene, const Snapshot& s,
                       const ConsoleState& state, const ImRect& view, bool glyphs) const {
        const int n = scene.n;
        vehicle_glyph(dl, screen(scene.leader), s.leader.p(4), 9.0f, leader_colour(), "L");
        for (int i = 0; i < n; ++i) {
            if (state.selection.contains(i) && !whole(n)) continue;
            const ImVec2 q = screen(scene.followers[i]);
            if (!view.Contains(q)) continue;
            if (glyphs) {
                vehicle_glyph(dl, q, s.eta(4, i), 7.5f, colour(state, n, i),
                              whole(n) ? std::to_string(i + 1).c_str() : "");
            } else {
                dl->AddRectFilled(ImVec2(q.x - 1.5f, q.y - 1.5f), ImVec2(q.x + 1.5f, q.y + 1.5f),
                                  fleet_colour());
            }
            if (whole(n)) locate("formation.vehicle[" + std::to_string(i) + "]", Rect{q, q});
        }
        for (const int i : state.selection.followers()) {
            if (i >= n) continue;
            const ImVec2 q = screen(scene.followers[i]);
            if (!whole(n))
                vehicle_glyph(dl, q, s.eta(4, i), 7.5f, colour(state, n, i), s.names[i].c_str());
            dl->AddCircle(q, 11.0f, IM_COL32(255, 255, 255, 200), 20, 1.5f);
            locate("formation.vehicle[" + std::to_string(i) + "]", Rect{q, q});
        }
    }

    // A slot's offset, a vehicle's distance from its slot, or the offset being dragged to.
    void tooltips(const TopScene& scene, const Snapshot& s, const ConsoleState& state,
                  bool hovered) const {
        const Mission& m = state.mission;
        const ImGuiIO& io = ImGui::GetIO();
        if (hovered && dragged_slot_ < 0) {
            bool on_slot = false;
            for (int i = 0; i < scene.n && !on_slot; ++i) {
                if (!detailed(state, scene.n, i)) continue;
                const ImVec2 q = screen(scene.slots[i]);
                if (std::hypot(q.x - io.MousePos.x, q.y - io.MousePos.y) <= kSlotRadius + 3.0f) {
                    const auto& o = m.vehicles.followers[i].offset;
                    ImGui::SetTooltip("%s slot: p0 + o, o = (%.1f, %.1f, %.1f) m\ndrag to move it",
                                      s.names[i].c_str(), o[0], o[1], o[2]);
                    on_slot = true;
                }
            }
            if (const int i = nearest(scene.followers, io.MousePos); !on_slot && i >= 0) {
                ImGui::SetTooltip(
                    "%s: %.2f m from its slot\nclick to pick it, Ctrl+click to add it",
                    s.names[i].c_str(), s.formation_error.col(i).head<3>().norm());
            }
        } else if (dragged_slot_ >= 0) {
            const auto& o = m.vehicles.followers[dragged_slot_].offset;
            ImGui::SetTooltip("%s offset (%.1f, %.1f) m", s.names[dragged_slot_].c_str(),
                              o[0] + drag_delta().x, o[1] + drag_delta().y);
        }
    }

    // The follower drawn nearest `q`, within kPickRadius; -1 when none is.
    int nearest(const std::vector<Xy>& followers, ImVec2 q) const {
        int best = -1;
        float best_d = kPickRadius;
        for (int i = 0; i < static_cast<int>(followers.size()); ++i) {
            const ImVec2 p = screen(followers[i]);
            const float d = std::hypot(p.x - q.x, p.y - q.y);
            if (d <= best_d) best = i, best_d = d;
        }
        return best;
    }

    static double extent_area(const std::vector<Xy>& p) {
        double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
        for (const Xy& q : p) {
            if (!std::isfinite(q.x) || !std::isfinite(q.y)) continue;
            x0 = std::min(x0, q.x), x1 = std::max(x1, q.x), y0 = std::min(y0, q.y),
            y1 = std::max(y1, q.y);
        }
        return x0 <= x1 ? std::max(x1 - x0, 1.0) * std::max(y1 - y0, 1.0) : 1.0;
    }

    static ImU32 colour(const ConsoleState& state, int n, int i) {
        return follower_colour(i, n, state.selection.place(i));
    }

    // How far the dragged slot has moved, rounded to a tenth of a metre.
    Xy drag_delta() const {
        const Xy w = world(ImGui::GetIO().MousePos);
        return {std::round((w.x - drag_from_.x) * 10.0) / 10.0,
                std::round((w.y - drag_from_.y) * 10.0) / 10.0};
    }

    void grid(ImDrawList* dl, ImVec2 at, ImVec2 end) const {
        const Xy a = world(at), b = world(end);  // a: top-left (x max, y min)
        const double step = nice_step(std::max(b.y - a.y, a.x - b.x), 8);
        const ImU32 line = IM_COL32(255, 255, 255, 18), text = with_alpha(muted_colour(), 200);
        char label[32];
        for (double y = std::ceil(a.y / step) * step; y <= b.y; y += step) {
            const float sx = screen({0, y}).x;
            dl->AddLine(ImVec2(sx, at.y), ImVec2(sx, end.y), line);
            std::snprintf(label, sizeof label, "y %g", std::abs(y) < 1e-9 ? 0.0 : y);
            dl->AddText(ImVec2(sx + 2, end.y - ImGui::GetTextLineHeight() - 1), text, label);
        }
        for (double x = std::ceil(b.x / step) * step; x <= a.x; x += step) {
            const float sy = screen({x, 0}).y;
            dl->AddLine(ImVec2(at.x, sy), ImVec2(end.x, sy), line);
            std::snprintf(label, sizeof label, "x %g", std::abs(x) < 1e-9 ? 0.0 : x);
            dl->AddText(ImVec2(at.x + 2, sy - ImGui::GetTextLineHeight()), text, label);
        }
    }

    // The links drawn: all of them in a small fleet, those into or out of a selected follower
    // in a large one. While an event message (message 3) crosses a drawn link, it lights up.
    void links(ImDrawList* dl, const Snapshot& s, const ConsoleState& state, Xy leader,
               const std::vector<Xy>& followers) const {
        const int n = static_cast<int>(followers.size());
        auto position = [&](int v) { return v < 0 ? leader : followers[v]; };
        auto arrow = [&](int from, int to, ImU32 colour, float thickness) {
            const ImVec2 a = screen(position(from)), b = screen(position(to));
            const float len = std::hypot(b.x - a.x, b.y - a.y);
            if (len < 1.0f) return;
            const ImVec2 u((b.x - a.x) / len, (b.y - a.y) / len);
            const ImVec2 tip(b.x - u.x * 9.0f,
                             b.y - u.y * 9.0f);  // stop short of the receiver's glyph
            dl->AddLine(a, tip, colour, thickness);
            dl->AddTriangleFilled(tip, ImVec2(tip.x - u.x * 6 - u.y * 3, tip.y - u.y * 6 + u.x * 3),
                                  ImVec2(tip.x - u.x * 6 + u.y * 3, tip.y - u.y * 6 - u.x * 3),
                                  colour);
        };
        auto drawn = [&](const GraphEdge& e) {
            return whole(n) || state.selection.contains(e.to) ||
                   (e.from >= 0 && state.selection.contains(e.from));
        };
        // Under the acoustic modem, each link's delivery ratio so far: red (none) to green (all).
        std::map<std::pair<int, int>, double> ratio;
        if (s.metrics && s.metrics->acoustic) {
            for (const auto& l : s.metrics->channel) {
                if (l.stats.sent > 0)
                    ratio[{l.from_index, l.to_index}] =
                        double(l.stats.delivered) / double(l.stats.sent);
            }
        }
        auto link_shade = [&](const GraphEdge& e) {
            const auto it = ratio.find({e.from, e.to});
            if (it == ratio.end()) return link_colour();
            const double q = std::clamp(it->second, 0.0, 1.0);
            return IM_COL32(static_cast<int>(230 * (1 - q) + 60 * q),
                            static_cast<int>(70 * (1 - q) + 200 * q), 70, 200);
        };
        // Senders whose event messages are drawn in flight, with the links they travel on.
        std::vector<std::vector<int>> out(static_cast<std::size_t>(n));
        for (const GraphEdge& e : edges_) {
            if (e.to < 0 || e.to >= n || e.from >= n || !drawn(e)) continue;
            arrow(e.from, e.to, link_shade(e), 1.0f);
            if (e.from >= 0) out[static_cast<std::size_t>(e.from)].push_back(e.to);
        }
        for (const TriggerEvent& e : state.events) {
            const int j = e.follower;
            if (j < 0 || j >= n) continue;
            for (const int i : out[static_cast<std::size_t>(j)]) {
                const Xy a = position(j), b = position(i);
                const double delay = delays_(i, j, e.t, std::hypot(a.x - b.x, a.y - b.y));
                const double u = (s.t - e.t) / delay;
                if (!(u >= 0.0 && u <= 1.0)) continue;
                arrow(j, i, with_alpha(flash_colour(), 120), 1.5f);
                const ImVec2 p = screen({a.x + (b.x - a.x) * u, a.y + (b.y - a.y) * u});
                dl->AddCircleFilled(p, 3.0f, flash_colour(), 10);
            }
        }
    }

    // The water's velocity as arrows: faint ones on a grid of the view, bright ones at the
    // vehicles drawn, kCurrentPixels long per m/s (at the vehicles' depths; the grid at the
    // fleet's mean depth).
    void water(ImDrawList* dl, const Snapshot& s, const ConsoleState& state, ImVec2 at, ImVec2 end,
               const std::vector<Xy>& followers) const {
        constexpr float kCurrentPixels = 60.0f;
        const int n = static_cast<int>(followers.size());
        double depth = 0.0;
        for (int i = 0; i < n; ++i) depth += s.eta(2, i) / n;
        constexpr int kCells = 8;
        for (int r = 0; r < kCells; ++r) {
            for (int c = 0; c < kCells; ++c) {
                const ImVec2 q(at.x + (c + 0.5f) * (end.x - at.x) / kCells,
                               at.y + (r + 0.5f) * (end.y - at.y) / kCells);
                const Xy w = world(q);
                current_arrow(dl, q, water_(s.t, Vec3(w.x, w.y, depth)), kCurrentPixels,
                              IM_COL32(110, 170, 230, 70));
            }
        }
        for (int i = 0; i < n; ++i) {
            if (!detailed(state, n, i)) continue;
            current_arrow(dl, screen(followers[i]), water_(s.t, s.eta.col(i).head<3>()),
                          kCurrentPixels, IM_COL32(120, 210, 255, 220));
        }
    }

    void depth_profile(const Snapshot& s, const ConsoleState& state) {
        const HistoryCache& h = state.history;
        depth_window_.span = std::max(trail_, 1.0);
        depth_window_.track(s.t);
        std::vector<PlotLine> lines;
        lines.push_back({"leader", leader_colour(), h.t(), h.leader(2)});
        const int n = h.followers();
        for (int i = 0; i < n; ++i) {
            if (!h.holds(i) || (n > kFewFollowers && !state.selection.contains(i))) continue;
            lines.push_back(
                {i < static_cast<int>(s.names.size()) ? std::string_view(s.names[i]) : "",
                 colour(state, n, i), h.t(), h.follower("eta", i, 2)});
        }
        PlotOptions options;
        options.title = "depth z (m, down)";
        options.invert_y = true;
        if (n > kFewFollowers) {
            const FleetBand b = h.band("eta", 2);
            depth_band_ = PlotBand{"fleet", fleet_colour(), h.t(), b.min, b.median, b.max};
            options.bands = std::span(&depth_band_, 1);
        }
        plot("depth", ImVec2(0, kDepthHeight), depth_window_, lines, options);
    }

    LinkDelays delays_;
    CurrentField water_;
    std::vector<GraphEdge> edges_;
    std::uint64_t serial_ = 0;
    PlotBand depth_band_;
    ImVec2 press_at_{0, 0};  // where the left button went down, to tell a click from a drag
    bool show_links_ = true, show_estimates_ = true, fitted_ = true;
    double trail_ = 120.0;
    Xy centre_{0, 0};
    double scale_ = 1.0;
    ImVec2 origin_{0, 0};
    int dragged_slot_ = -1;
    Xy drag_from_{0, 0};  // where the drag of a slot began, in the world
    std::optional<Refusal> refusal_;
    PlannedPath path_;
    TimeWindow depth_window_;
};

}  // namespace

std::unique_ptr<Panel> make_formation_panel() {
    return std::make_unique<FormationPanel>();
}

}  // namespace shoal
