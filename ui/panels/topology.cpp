// Topology editor: the adjacency matrix as checkboxes (row i receives from column j) plus the
// leader column a_i0, the graph drawn, and lambda2, lambda_min and the bounds T_d, T_e, T_s of
// the mission as edited. An edit that would leave a follower unreachable (or is otherwise
// refused by validate_mission) is not sent: it is shown refused in place, with the reason.
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <imgui.h>

#include "sim/metrics.hpp"
#include "sim/topology.hpp"
#include "ui/edit.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

// A link the operator asked for and could not have, with the bounds the edit would have given.
struct RefusedLink {
    int to = 0, from = 0;   // from = -1: the leader
    std::string reason;
    Bounds bounds;
};

// Removing a link also drops its per-link channel override, which would otherwise name a link
// that no longer exists (validate_mission refuses that).
void drop_override(Mission& m, int to, int from) {
    auto& links = m.channel.links;
    std::erase_if(links, [&](const LinkSpec& l) { return l.to == to + 1 && l.from == from + 1; });
}

std::string seconds(double v) {
    if (!std::isfinite(v)) return "\u221E";
    char text[32];
    std::snprintf(text, sizeof text, "%.1f s", v);
    return text;
}

class TopologyPanel final : public Panel {
public:
    void draw(const Snapshot&, const ConsoleState& state, Commands& out) override {
        const Mission& m = state.mission;
        const int n = static_cast<int>(m.vehicles.followers.size());
        if (serial_ != state.mission_serial) refused_.reset();   // the mission moved on: the refusal is stale
        serial_ = state.mission_serial;

        ImGui::TextColored(as_vec4(muted_colour()), "row i receives from column j (a_ij), L: from the leader (a_i0)");
        const float graph_w = std::min(190.0f, ImGui::GetContentRegionAvail().x * 0.4f);
        ImGui::BeginGroup();
        matrix(m, n, out);
        ImGui::EndGroup();
        ImGui::SameLine(0.0f, 12.0f);
        graph(m, n, ImVec2(graph_w, std::max(150.0f, 22.0f * static_cast<float>(n + 1))));

        if (refused_) {
            const std::string sender = refused_->from < 0 ? "the leader" : m.vehicles.followers[refused_->from].name;
            error_text("refused, not sent: " + m.vehicles.followers[refused_->to].name + " hearing " + sender + ": " +
                       refused_->reason);
            locate("topology.refusal");
            ImGui::TextColored(as_vec4(error_colour()), "that graph would give lambda_min = %.4g, T_s = %s",
                               refused_->bounds.lambda_min, seconds(refused_->bounds.T_s).c_str());
        }
        ImGui::Separator();
        const Bounds& b = state.bounds;
        ImGui::Text("\u03BB\u2082(sym L) = %.4f    \u03BB_min(sym(L+R)) = %.4f    a_i0,min = %.3g", b.lambda2,
                    b.lambda_min, b.leader_weight_min);
        ImGui::Text("T_d = %s (Thm 1)    T_e = %s (Thm 2)    T_s = %s (Thm 3)", seconds(b.T_d).c_str(),
                    seconds(b.T_e).c_str(), seconds(b.T_s).c_str());
    }

private:
    void matrix(const Mission& m, int n, Commands& out) {
        const ImGuiTableFlags flags = ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_BordersInnerV;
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
            ImGui::TextColored(as_vec4(follower_colour(i)), "%s", m.vehicles.followers[i].name.c_str());
            for (int j = 0; j <= n; ++j) {
                ImGui::TableNextColumn();
                const bool leader = j == n;
                if (!leader && i == j) {
                    ImGui::TextColored(as_vec4(muted_colour()), "  \u2013");
                    continue;
                }
                const double weight = link_weight(m.topology, i, leader ? kLeaderSender : j);
                bool on = weight > 0;
                const bool refused = refused_ && refused_->to == i && refused_->from == (leader ? -1 : j);
                ImGui::PushID(i * (n + 1) + j);
                if (refused) ImGui::PushStyleColor(ImGuiCol_FrameBg, as_vec4(error_colour()));
                if (ImGui::Checkbox("##link", &on)) toggle(m, i, leader ? -1 : j, on, out);
                locate(leader ? "topology.leader[" + std::to_string(i) + "]"
                              : "topology.a[" + std::to_string(i) + "][" + std::to_string(j) + "]");
                if (refused) ImGui::PopStyleColor();
                if (ImGui::IsItemHovered()) {
                    ImGui::SetTooltip("%s %s %s (weight %g)", m.vehicles.followers[i].name.c_str(),
                                      on ? "hears" : "does not hear",
                                      leader ? "the leader" : m.vehicles.followers[j].name.c_str(), weight);
                }
                ImGui::PopID();
            }
        }
        ImGui::EndTable();
    }

    void toggle(const Mission& m, int i, int j, bool on, Commands& out) {
        Mission edited = m;
        set_link_weight(edited.topology, i, j < 0 ? kLeaderSender : j, on ? 1.0 : 0.0);
        if (!on) drop_override(edited, i, j);
        if (const auto refusal = send_edit(out, edited)) {
            refused_ = RefusedLink{i, j, refusal->message, calc_mission_bounds(edited)};
        } else {
            refused_.reset();
        }
    }

    // Followers on a circle, the leader in the middle; an arrow from sender to receiver.
    void graph(const Mission& m, int n, ImVec2 size) const {
        const ImVec2 at = ImGui::GetCursorScreenPos();
        ImGui::Dummy(size);
        if (n == 0) return;
        ImDrawList* dl = ImGui::GetWindowDrawList();
        const ImVec2 centre(at.x + size.x * 0.5f, at.y + size.y * 0.5f);
        const float radius = std::min(size.x, size.y) * 0.5f - 14.0f;
        std::vector<ImVec2> p(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            const double a = -std::numbers::pi / 2 + 2 * std::numbers::pi * i / n;
            p[i] = ImVec2(centre.x + radius * static_cast<float>(std::cos(a)), centre.y + radius * static_cast<float>(std::sin(a)));
        }
        const float node = n > 30 ? 2.5f : 8.0f;
        auto arrow = [&](ImVec2 a, ImVec2 b, ImU32 colour) {
            const float len = std::hypot(b.x - a.x, b.y - a.y);
            if (len < 2 * node) return;
            const ImVec2 u((b.x - a.x) / len, (b.y - a.y) / len);
            const ImVec2 from(a.x + u.x * node, a.y + u.y * node), tip(b.x - u.x * node, b.y - u.y * node);
            dl->AddLine(from, tip, colour, 1.2f);
            dl->AddTriangleFilled(tip, ImVec2(tip.x - u.x * 6 - u.y * 3, tip.y - u.y * 6 + u.x * 3),
                                  ImVec2(tip.x - u.x * 6 + u.y * 3, tip.y - u.y * 6 - u.x * 3), colour);
        };
        for (const TopologyEdge& e : m.topology.edges) {
            if (e.to >= n || e.from >= n) continue;
            if (e.from == kLeaderSender) {
                arrow(centre, p[e.to], leader_colour());
            } else {
                arrow(p[e.from], p[e.to], IM_COL32(170, 180, 195, 200));
            }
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
                dl->AddText(ImVec2(p[i].x - ts.x * 0.5f, p[i].y - ts.y * 0.5f), IM_COL32(0, 0, 0, 255), label.c_str());
            }
        }
        dl->AddCircleFilled(centre, node + 1.0f, leader_colour(), 16);
        dl->AddText(ImVec2(centre.x - 3.5f, centre.y - 7.0f), IM_COL32(0, 0, 0, 255), "L");
    }

    std::optional<RefusedLink> refused_;
    std::uint64_t serial_ = 0;
};

}  // namespace

std::unique_ptr<Panel> make_topology_panel() { return std::make_unique<TopologyPanel>(); }

}  // namespace shoal
