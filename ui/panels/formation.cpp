// Formation view: the top view (x north up, y east right, as NED is drawn on a chart) and the
// depth profile. Leader and followers with their trails (Runner history), the target slots
// p0 + o_i, the links of the live topology (a link lights up while an event message crosses it:
// Runner::events_since and the link's delay), and the followers' estimates of the leader.
// Dragging a slot moves that follower's offset.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

#include <imgui.h>
#include <imgui_internal.h>

#include "sim/channel.hpp"
#include "ui/edit.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/plot.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr float kDepthHeight = 120.0f;
constexpr float kSlotRadius = 6.0f;
constexpr double kMinExtent = 10.0;   // m: the smallest square the auto-fit shows

ImU32 with_alpha(ImU32 c, int alpha) { return (c & ~IM_COL32_A_MASK) | (static_cast<ImU32>(alpha) << IM_COL32_A_SHIFT); }

// The delay of each live link, as the channel evaluates it (sim/channel.hpp), for the flashes.
class LinkDelays {
public:
    void rebuild(const Mission& m) {
        global_.emplace(m.channel.delay);
        overrides_.clear();
        for (const LinkSpec& l : m.channel.links) {
            if (l.delay) overrides_.emplace(std::pair(l.to - 1, l.from - 1), DelayModel(*l.delay));
        }
    }
    // from = -1: the leader.
    double operator()(int to, int from, double t_send, double range) const {
        const auto it = overrides_.find({to, from});
        return it != overrides_.end() ? it->second(t_send, range) : (*global_)(t_send, range);
    }

private:
    std::optional<DelayModel> global_;
    std::map<std::pair<int, int>, DelayModel> overrides_;
};

class FormationPanel final : public Panel {
public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands& out) override {
        if (serial_ != state.mission_serial) {
            delays_.rebuild(state.mission);
            serial_ = state.mission_serial;
        }
        toolbar();
        const ImVec2 avail = ImGui::GetContentRegionAvail();
        const float top_h = std::max(80.0f, avail.y - kDepthHeight - ImGui::GetStyle().ItemSpacing.y);
        top_view(s, state, out, ImVec2(avail.x, top_h));
        depth_profile(s, state);
    }

private:
    struct Xy {
        double x, y;   // north, east
    };

    void toolbar() {
        ImGui::Checkbox("links", &show_links_);
        ImGui::SameLine();
        ImGui::Checkbox("estimates", &show_estimates_);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(90.0f);
        float trail = static_cast<float>(trail_);
        if (ImGui::DragFloat("trail", &trail, 1.0f, 0.0f, 2000.0f, "%.0f s")) trail_ = trail;
        ImGui::SameLine();
        if (ImGui::Button("Fit")) fitted_ = true;
        ImGui::SameLine();
        ImGui::TextColored(as_vec4(muted_colour()), "wheel: zoom, drag: pan or move a slot \u25CB");
    }

    ImVec2 screen(Xy p) const {
        return ImVec2(origin_.x + static_cast<float>((p.y - centre_.y) * scale_),
                      origin_.y - static_cast<float>((p.x - centre_.x) * scale_));
    }
    Xy world(ImVec2 q) const {
        return {centre_.x - (q.y - origin_.y) / scale_, centre_.y + (q.x - origin_.x) / scale_};
    }

    void top_view(const Snapshot& s, const ConsoleState& state, Commands& out, ImVec2 size) {
        const Mission& m = state.mission;
        const int n = static_cast<int>(s.eta.cols());
        if (static_cast<int>(m.vehicles.followers.size()) != n) {
            ImGui::Dummy(size);   // a new fleet on its way to the runner: drawn from its first snapshot
            return;
        }
        const HistoryCache& h = state.history;
        const std::span<const double> t = h.t();
        const std::size_t first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), s.t - trail_) - t.begin());
        const bool history_ok = h.followers() == n;

        const Xy leader{s.leader.p(0), s.leader.p(1)};
        std::vector<Xy> followers(n), slots(n), estimates(n);
        for (int i = 0; i < n; ++i) {
            followers[i] = {s.eta(0, i), s.eta(1, i)};
            const auto& o = m.vehicles.followers[i].offset;
            slots[i] = {leader.x + o[0], leader.y + o[1]};
            estimates[i] = {s.p_hat(0, i), s.p_hat(1, i)};
        }
        // The trails are the true positions sampled (not rebuilt from the formation error and
        // today's offsets, which would move the whole trail when an offset is edited).
        std::vector<std::span<const double>> ex(n), ey(n);
        std::span<const double> lx, ly;
        if (history_ok) {
            for (int i = 0; i < n; ++i) ex[i] = h.follower("eta", i, 0), ey[i] = h.follower("eta", i, 1);
            lx = h.leader(0), ly = h.leader(1);
        }
        auto trail_point = [&](int i, std::size_t r) { return Xy{ex[i][r], ey[i][r]}; };

        const ImVec2 at = ImGui::GetCursorScreenPos();
        ImGui::InvisibleButton("##top", ImVec2(std::max(size.x, 1.0f), std::max(size.y, 1.0f)),
                               ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
        ImGui::SetItemUsingMouseWheel();
        const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
        const ImVec2 end(at.x + size.x, at.y + size.y);
        origin_ = ImVec2((at.x + end.x) * 0.5f, (at.y + end.y) * 0.5f);

        if (fitted_) {
            double x0 = leader.x, x1 = leader.x, y0 = leader.y, y1 = leader.y;
            auto grow = [&](Xy p) {
                if (!std::isfinite(p.x) || !std::isfinite(p.y)) return;
                x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
            };
            for (int i = 0; i < n; ++i) grow(followers[i]), grow(slots[i]);
            if (history_ok) {
                for (std::size_t r = first; r < t.size(); ++r) {
                    grow({lx[r], ly[r]});
                    for (int i = 0; i < n; ++i) grow(trail_point(i, r));
                }
            }
            centre_ = {(x0 + x1) * 0.5, (y0 + y1) * 0.5};
            const double dx = std::max(x1 - x0, kMinExtent) * 1.15, dy = std::max(y1 - y0, kMinExtent) * 1.15;
            scale_ = std::min(size.x / dy, size.y / dx);
        }

        // Interaction: a slot under the mouse is dragged; elsewhere the view pans and zooms.
        const ImGuiIO& io = ImGui::GetIO();
        if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
            dragged_slot_ = -1;
            for (int i = 0; i < n; ++i) {
                const ImVec2 q = screen(slots[i]);
                if (std::hypot(q.x - io.MousePos.x, q.y - io.MousePos.y) <= kSlotRadius + 3.0f) dragged_slot_ = i;
            }
            drag_from_ = world(io.MousePos);
        }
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
        if (active && dragged_slot_ < 0 && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f) &&
            (ImGui::IsMouseDragging(ImGuiMouseButton_Left) || ImGui::IsMouseDragging(ImGuiMouseButton_Right))) {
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
        if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) fitted_ = true;

        ImDrawList* dl = ImGui::GetWindowDrawList();
        dl->PushClipRect(at, end, true);
        dl->AddRectFilled(at, end, IM_COL32(8, 20, 34, 255));
        grid(dl, at, end);

        if (history_ok && first + 1 < t.size()) {
            std::vector<ImVec2> line;
            line.reserve(t.size() - first);
            for (std::size_t r = first; r < t.size(); ++r) line.push_back(screen({lx[r], ly[r]}));
            dl->AddPolyline(line.data(), static_cast<int>(line.size()), with_alpha(leader_colour(), 110), ImDrawFlags_None, 1.0f);
            for (int i = 0; i < n; ++i) {
                line.clear();
                for (std::size_t r = first; r < t.size(); ++r) line.push_back(screen(trail_point(i, r)));
                dl->AddPolyline(line.data(), static_cast<int>(line.size()), with_alpha(follower_colour(i), 130), ImDrawFlags_None, 1.0f);
                const ImVec2 head = line.back();
                locate("formation.trail[" + std::to_string(i) + "]", Rect{head, head});
            }
        }

        if (show_links_) links(dl, s, state, leader, followers);

        for (int i = 0; i < n; ++i) {
            const ImU32 c = follower_colour(i);
            Xy slot = slots[i];
            if (i == dragged_slot_) slot = {slot.x + drag_delta().x, slot.y + drag_delta().y};
            const ImVec2 q = screen(slot);
            dl->AddLine(screen(followers[i]), q, with_alpha(c, 60), 1.0f);
            dl->AddCircle(q, kSlotRadius, with_alpha(c, i == dragged_slot_ ? 255 : 170), 16, 1.5f);
            locate("formation.slot[" + std::to_string(i) + "]",
                   Rect{{q.x - kSlotRadius, q.y - kSlotRadius}, {q.x + kSlotRadius, q.y + kSlotRadius}});
            if (show_estimates_) {
                const ImVec2 e = screen(estimates[i]);
                dl->AddLine(ImVec2(e.x - 4, e.y), ImVec2(e.x + 4, e.y), c, 1.5f);
                dl->AddLine(ImVec2(e.x, e.y - 4), ImVec2(e.x, e.y + 4), c, 1.5f);
            }
        }
        vehicle(dl, screen(leader), s.leader.p(4), 9.0f, leader_colour(), "L");
        for (int i = 0; i < n; ++i) {
            const ImVec2 q = screen(followers[i]);
            vehicle(dl, q, s.eta(4, i), 7.5f, follower_colour(i), std::to_string(i + 1).c_str());
            locate("formation.vehicle[" + std::to_string(i) + "]", Rect{q, q});
        }
        legend(dl, at);
        dl->PopClipRect();

        if (hovered && dragged_slot_ < 0) {
            for (int i = 0; i < n; ++i) {
                const ImVec2 q = screen(slots[i]);
                if (std::hypot(q.x - io.MousePos.x, q.y - io.MousePos.y) <= kSlotRadius + 3.0f) {
                    const auto& o = m.vehicles.followers[i].offset;
                    ImGui::SetTooltip("%s slot: p0 + o, o = (%.1f, %.1f, %.1f) m\ndrag to move it",
                                      s.names[i].c_str(), o[0], o[1], o[2]);
                }
            }
        } else if (dragged_slot_ >= 0) {
            const auto& o = m.vehicles.followers[dragged_slot_].offset;
            ImGui::SetTooltip("%s offset (%.1f, %.1f) m", s.names[dragged_slot_].c_str(), o[0] + drag_delta().x,
                              o[1] + drag_delta().y);
        }
        if (refusal_) error_text(refusal_->message);
    }

    // How far the dragged slot has moved, rounded to a tenth of a metre.
    Xy drag_delta() const {
        const Xy w = world(ImGui::GetIO().MousePos);
        return {std::round((w.x - drag_from_.x) * 10.0) / 10.0, std::round((w.y - drag_from_.y) * 10.0) / 10.0};
    }

    void grid(ImDrawList* dl, ImVec2 at, ImVec2 end) const {
        const Xy a = world(at), b = world(end);   // a: top-left (x max, y min)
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

    void links(ImDrawList* dl, const Snapshot& s, const ConsoleState& state, Xy leader,
               const std::vector<Xy>& followers) const {
        const Mission& m = state.mission;
        const int n = static_cast<int>(followers.size());
        auto position = [&](int v) { return v < 0 ? leader : followers[v]; };
        auto arrow = [&](int from, int to, ImU32 colour, float thickness) {
            const ImVec2 a = screen(position(from)), b = screen(position(to));
            const float len = std::hypot(b.x - a.x, b.y - a.y);
            if (len < 1.0f) return;
            const ImVec2 u((b.x - a.x) / len, (b.y - a.y) / len);
            const ImVec2 tip(b.x - u.x * 9.0f, b.y - u.y * 9.0f);   // stop short of the receiver's glyph
            dl->AddLine(a, tip, colour, thickness);
            dl->AddTriangleFilled(tip, ImVec2(tip.x - u.x * 6 - u.y * 3, tip.y - u.y * 6 + u.x * 3),
                                  ImVec2(tip.x - u.x * 6 + u.y * 3, tip.y - u.y * 6 - u.x * 3), colour);
        };
        for (const TopologyEdge& e : m.topology.edges) {
            if (e.to < n && e.from < n) arrow(e.from, e.to, link_colour(), 1.0f);
        }
        // Message 3 of each recent event, on every link that carries it, while it is in flight.
        for (const TriggerEvent& e : state.events) {
            const int j = e.follower;
            if (j < 0 || j >= n) continue;
            for (const TopologyEdge& link : m.topology.edges) {
                if (link.from != j || link.to >= n) continue;
                const int i = link.to;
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

    static void vehicle(ImDrawList* dl, ImVec2 at, double psi, float size, ImU32 colour, const char* label) {
        // Heading psi from north, clockwise: on screen north is up and east is right.
        const float sx = static_cast<float>(std::sin(psi)), sy = static_cast<float>(-std::cos(psi));
        const ImVec2 nose(at.x + sx * size, at.y + sy * size);
        const ImVec2 left(at.x - sx * size * 0.6f + sy * size * 0.55f, at.y - sy * size * 0.6f - sx * size * 0.55f);
        const ImVec2 right(at.x - sx * size * 0.6f - sy * size * 0.55f, at.y - sy * size * 0.6f + sx * size * 0.55f);
        dl->AddTriangleFilled(nose, left, right, colour);
        dl->AddTriangle(nose, left, right, IM_COL32(0, 0, 0, 160), 1.0f);
        dl->AddText(ImVec2(at.x + size * 0.8f, at.y - size * 1.3f), colour, label);
    }

    static void legend(ImDrawList* dl, ImVec2 at) {
        const float x = at.x + 6, y = at.y + 4, lh = ImGui::GetTextLineHeight();
        dl->AddRectFilled(ImVec2(x - 3, y - 2), ImVec2(x + 170, y + lh * 4 + 2), IM_COL32(0, 0, 0, 120), 3.0f);
        vehicle(dl, ImVec2(x + 6, y + lh * 0.5f), 0.0, 6.0f, leader_colour(), "");
        dl->AddText(ImVec2(x + 16, y), leader_colour(), "leader, followers");
        dl->AddCircle(ImVec2(x + 6, y + lh * 1.5f), 5.0f, slot_colour(), 16, 1.5f);
        dl->AddText(ImVec2(x + 16, y + lh), leader_colour(), "slot p0 + o_i");
        dl->AddLine(ImVec2(x + 2, y + lh * 2.5f), ImVec2(x + 10, y + lh * 2.5f), leader_colour(), 1.5f);
        dl->AddLine(ImVec2(x + 6, y + lh * 2.1f), ImVec2(x + 6, y + lh * 2.9f), leader_colour(), 1.5f);
        dl->AddText(ImVec2(x + 16, y + lh * 2), leader_colour(), "estimate of the leader");
        dl->AddLine(ImVec2(x, y + lh * 3.5f), ImVec2(x + 12, y + lh * 3.5f), flash_colour(), 2.0f);
        dl->AddText(ImVec2(x + 16, y + lh * 3), leader_colour(), "event message in flight");
    }

    void depth_profile(const Snapshot& s, const ConsoleState& state) {
        const HistoryCache& h = state.history;
        depth_window_.span = std::max(trail_, 1.0);
        depth_window_.track(s.t);
        std::vector<PlotLine> lines;
        lines.push_back({"leader", leader_colour(), h.t(), h.leader(2)});
        for (int i = 0; i < h.followers(); ++i) {
            lines.push_back({i < static_cast<int>(s.names.size()) ? std::string_view(s.names[i]) : "",
                             follower_colour(i), h.t(), h.follower("eta", i, 2)});
        }
        PlotOptions options;
        options.title = "depth z (m, down)";
        options.invert_y = true;
        plot("depth", ImVec2(0, kDepthHeight), depth_window_, lines, options);
    }

    LinkDelays delays_;
    std::uint64_t serial_ = 0;
    bool show_links_ = true, show_estimates_ = true, fitted_ = true;
    double trail_ = 120.0;
    Xy centre_{0, 0};
    double scale_ = 1.0;
    ImVec2 origin_{0, 0};
    int dragged_slot_ = -1;
    Xy drag_from_{0, 0};   // where the drag of a slot began, in the world
    std::optional<Refusal> refusal_;
    TimeWindow depth_window_;
};

}  // namespace

std::unique_ptr<Panel> make_formation_panel() { return std::make_unique<FormationPanel>(); }

}  // namespace shoal
