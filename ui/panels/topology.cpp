// Topology editor, for any fleet size: the links as an edit list (filter, add, change a weight,
// remove; clipped, sortable), a zoomable adjacency heat map (row i hears column j, the leader's
// column a_i0 at the right; a click toggles a link), and for small fleets the adjacency matrix
// as checkboxes with the graph drawn beside it; under them lambda2, lambda_min and the bounds
// T_d, T_e, T_s. An edit that would leave a follower unreachable (or is otherwise refused by
// validate_mission) is not sent: it is shown refused in place, with the reason.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "sim/report/metrics.hpp"
#include "ui/edit.hpp"
#include "ui/graph_edges.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/panels/bound_text.hpp"
#include "ui/panels/topology_views.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

// The checkbox matrix is n + 2 table columns (ImGui allows 64) and n^2 checkboxes: kept for
// fleets this small, where it still reads.
constexpr int kMatrixFollowers = 12;
constexpr int kGraphFollowers = 64;  // the circle drawing of the graph, beside the matrix

enum class View { matrix, links, heat_map };

// A link the operator asked for and could not have, with the bounds the edit would have given.
struct RefusedLink {
    int to = 0, from = 0;  // from = -1: the leader
    std::string reason;
    std::optional<Bounds> bounds;  // small fleets only (dense eigenvalues)
};

class TopologyPanel final : public Panel {
  public:
    void draw(const Snapshot&, const ConsoleState& state, Commands& out) override {
        const Mission& m = state.mission;
        const int n = static_cast<int>(m.vehicles.followers.size());
        if (serial_ != state.mission_serial) {
            refused_.reset();  // the mission moved on: the refusal is stale
            edges_ = graph_edges(m);
            serial_ = state.mission_serial;
        }
        if (!view_) view_ = n <= kMatrixFollowers ? View::matrix : View::links;
        if (*view_ == View::matrix && n > kMatrixFollowers) view_ = View::links;

        view_bar(n);
        const float bottom = 3.0f * ImGui::GetTextLineHeightWithSpacing() +
                             (refused_ ? 2.0f * ImGui::GetTextLineHeightWithSpacing() : 0.0f);
        const float body_h = std::max(120.0f, ImGui::GetContentRegionAvail().y - bottom);
        switch (*view_) {
            case View::matrix: {
                ImGui::TextColored(
                    as_vec4(muted_colour()),
                    "row i receives from column j (a_ij), L: from the leader (a_i0)");
                const float graph_w = std::min(190.0f, ImGui::GetContentRegionAvail().x * 0.4f);
                ImGui::BeginGroup();
                matrix(m, n, out);
                ImGui::EndGroup();
                ImGui::SameLine(0.0f, 12.0f);
                graph(n, ImVec2(graph_w, std::max(150.0f, 22.0f * static_cast<float>(n + 1))));
                break;
            }
            case View::links:
                links_.draw(m, edges_, state, setter(m, out), body_h);
                break;
            case View::heat_map:
                heat_map_.draw(m, edges_, state, setter(m, out),
                               ImVec2(ImGui::GetContentRegionAvail().x, body_h));
                break;
        }

        if (refused_) {
            error_text(
                "refused, not sent: " + m.vehicles.followers[refused_->to].name + " hearing " +
                (refused_->from < 0 ? std::string("the leader") : sender_name(m, refused_->from)) +
                ": " + refused_->reason);
            locate("topology.refusal");
            if (refused_->bounds) {
                ImGui::TextColored(
                    as_vec4(error_colour()), "that graph would give lambda_min = %.4g, T_s = %s",
                    refused_->bounds->lambda_min, bound_seconds(refused_->bounds->T_s).c_str());
            }
        }
        ImGui::Separator();
        const Bounds& b = state.bounds;
        ImGui::Text(
            "\u03BB\u2082(sym L) = %.4f    \u03BB_min(sym(L+R)) = %.4f    a_i0,min = %.3g%s",
            b.lambda2, b.lambda_min, b.leader_weight_min,
            state.bounds_from_run ? "    (the run's)" : "");
        ImGui::Text("T_d = %s (Thm 1)    T_e = %s (Thm 2)    T_s = %s (Thm 3)",
                    bound_seconds(b.T_d).c_str(), bound_seconds(b.T_e).c_str(),
                    bound_seconds(b.T_s).c_str());
    }

  private:
    void view_bar(int n) {
        int v = static_cast<int>(*view_);
        ImGui::BeginDisabled(n > kMatrixFollowers);
        ImGui::RadioButton("matrix", &v, static_cast<int>(View::matrix));
        ImGui::EndDisabled();
        if (n > kMatrixFollowers && ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) {
            ImGui::SetTooltip("the checkbox matrix is for fleets of up to %d", kMatrixFollowers);
        }
        ImGui::SameLine();
        ImGui::RadioButton("links", &v, static_cast<int>(View::links));
        locate("topology.view.links");
        ImGui::SameLine();
        ImGui::RadioButton("heat map", &v, static_cast<int>(View::heat_map));
        locate("topology.view.heat_map");
        ImGui::SameLine();
        ImGui::TextColored(as_vec4(muted_colour()), "%d followers, %zu links", n, edges_.size());
        view_ = static_cast<View>(v);
    }

    // Sends the mission with link (to, from) at `weight` (0: removed), or shows why not.
    void set_link(const Mission& m, int to, int from, double weight, Commands& out) {
        const Mission edited = with_link(m, to, from, weight);
        if (const auto refusal = send_edit(out, edited)) {
            std::optional<Bounds> bounds;
            if (static_cast<int>(m.vehicles.followers.size()) <= kConsoleBoundsFollowers)
                bounds = calc_mission_bounds(edited);
            refused_ = RefusedLink{to, from, refusal->message, bounds};
        } else {
            refused_.reset();
        }
    }

    double weight_of(int to, int from) const {
        const auto it = std::lower_bound(
            edges_.begin(), edges_.end(), std::pair(to, from),
            [](const GraphEdge& e, std::pair<int, int> k) { return std::pair(e.to, e.from) < k; });
        return it != edges_.end() && it->to == to && it->from == from ? it->weight : 0.0;
    }

    void matrix(const Mission& m, int n, Commands& out) {
        if (n > kMatrixFollowers) return;  // n + 2 columns stay far below ImGui's 64
        const ImGuiTableFlags flags =
            ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_BordersInnerV;
        if (!ImGui::BeginTable("##adjacency", n + 2, flags)) return;
        ImGui::TableSetupColumn("");
        for (int j = 0; j < n; ++j) ImGui::TableSetupColumn(std::to_string(j + 1).c_str());
        ImGui::TableSetupColumn("L");
        ImGui::TableNextRow(ImGuiTableRowFlags_Headers);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted("i \\ j");
        for (int j = 0; j <= n; ++j) {
            ImGui::TableNextColumn();
            if (j < n) {
                ImGui::TextColored(as_vec4(follower_colour(j)), " %d", j + 1);
            } else {
                ImGui::TextColored(as_vec4(leader_colour()), " L");
            }
        }
        for (int i = 0; i < n; ++i) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextColored(as_vec4(follower_colour(i)), "%s",
                               m.vehicles.followers[i].name.c_str());
            for (int j = 0; j <= n; ++j) {
                ImGui::TableNextColumn();
                const bool leader = j == n;
                if (!leader && i == j) {
                    ImGui::TextColored(as_vec4(muted_colour()), "  \u2013");
                    continue;
                }
                const int from = leader ? -1 : j;
                const double weight = weight_of(i, from);
                bool on = weight > 0;
                const bool refused = refused_ && refused_->to == i && refused_->from == from;
                ImGui::PushID(i * (n + 1) + j);
                if (refused) ImGui::PushStyleColor(ImGuiCol_FrameBg, as_vec4(error_colour()));
                if (ImGui::Checkbox("##link", &on)) set_link(m, i, from, on ? 1.0 : 0.0, out);
                locate(leader ? "topology.leader[" + std::to_string(i) + "]"
                              : "topology.a[" + std::to_string(i) + "][" + std::to_string(j) + "]");
                if (refused) ImGui::PopStyleColor();
                if (ImGui::IsItemHovered()) {
                    ImGui::SetTooltip("%s %s %s (weight %g)", m.vehicles.followers[i].name.c_str(),
                                      on ? "hears" : "does not hear",
                                      leader ? "the leader" : m.vehicles.followers[j].name.c_str(),
                                      weight);
                }
                ImGui::PopID();
            }
        }
        ImGui::EndTable();
    }

    // Followers on a circle, the leader in the middle; an arrow from sender to receiver.
    void graph(int n, ImVec2 size) const {
        const ImVec2 at = ImGui::GetCursorScreenPos();
        ImGui::Dummy(size);
        if (n == 0 || n > kGraphFollowers) return;
        ImDrawList* dl = ImGui::GetWindowDrawList();
        const ImVec2 centre(at.x + size.x * 0.5f, at.y + size.y * 0.5f);
        const float radius = std::min(size.x, size.y) * 0.5f - 14.0f;
        std::vector<ImVec2> p(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            const double a = -std::numbers::pi / 2 + 2 * std::numbers::pi * i / n;
            p[i] = ImVec2(centre.x + radius * static_cast<float>(std::cos(a)),
                          centre.y + radius * static_cast<float>(std::sin(a)));
        }
        const float node = n > 30 ? 2.5f : 8.0f;
        auto arrow = [&](ImVec2 a, ImVec2 b, ImU32 colour) {
            const float len = std::hypot(b.x - a.x, b.y - a.y);
            if (len < 2 * node) return;
            const ImVec2 u((b.x - a.x) / len, (b.y - a.y) / len);
            const ImVec2 from(a.x + u.x * node, a.y + u.y * node),
                tip(b.x - u.x * node, b.y - u.y * node);
            dl->AddLine(from, tip, colour, 1.2f);
            dl->AddTriangleFilled(tip, ImVec2(tip.x - u.x * 6 - u.y * 3, tip.y - u.y * 6 + u.x * 3),
                                  ImVec2(tip.x - u.x * 6 + u.y * 3, tip.y - u.y * 6 - u.x * 3),
                                  colour);
        };
        // Follower links first, then the leader's over them (the order the matrix lists them).
        for (const GraphEdge& e : edges_) {
            if (e.from >= 0 && e.from < n && e.to < n)
                arrow(p[e.from], p[e.to], IM_COL32(170, 180, 195, 200));
        }
        for (const GraphEdge& e : edges_) {
            if (e.from < 0 && e.to < n) arrow(centre, p[e.to], leader_colour());
        }
        if (refused_) {
            const ImVec2 from = refused_->from < 0 ? centre : p[refused_->from];
            dl->AddLine(from, p[refused_->to], error_colour(), 2.0f);
        }
        for (int i = 0; i < n; ++i) {
            dl->AddCircleFilled(p[i], node, follower_colour(i), 16);
            if (n <= 30) {
                const std::string label = std::to_string(i + 1);
                const ImVec2 ts = ImGui::CalcTextSize(label.c_str());
                dl->AddText(ImVec2(p[i].x - ts.x * 0.5f, p[i].y - ts.y * 0.5f),
                            IM_COL32(0, 0, 0, 255), label.c_str());
            }
        }
        dl->AddCircleFilled(centre, node + 1.0f, leader_colour(), 16);
        dl->AddText(ImVec2(centre.x - 3.5f, centre.y - 7.0f), IM_COL32(0, 0, 0, 255), "L");
    }

    SetLink setter(const Mission& m, Commands& out) {
        return [this, &m, &out](int to, int from, double weight) {
            set_link(m, to, from, weight, out);
        };
    }

    std::optional<View> view_;
    std::vector<GraphEdge> edges_;  // of the mission as the console shows it
    std::optional<RefusedLink> refused_;
    std::uint64_t serial_ = 0;
    LinkList links_;
    HeatMap heat_map_;
};

}  // namespace

std::unique_ptr<Panel> make_topology_panel() {
    return std::make_unique<TopologyPanel>();
}

}  // namespace shoal
