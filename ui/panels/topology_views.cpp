#include "ui/panels/topology_views.hpp"

#include <imgui_internal.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>

#include "ui/locate.hpp"
#include "ui/plot.hpp"
#include "ui/theme.hpp"

namespace shoal {

std::optional<int> find_follower(const Mission& m, const std::string& text, bool leader_ok) {
    if (leader_ok && (text == "L" || text == "l" || text == "leader")) return -1;
    const auto& f = m.vehicles.followers;
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (f[i].name == text) return static_cast<int>(i);
    }
    char* end = nullptr;
    const long k = std::strtol(text.c_str(), &end, 10);
    if (!text.empty() && end && *end == '\0' && k >= 1 && k <= static_cast<long>(f.size()))
        return static_cast<int>(k - 1);
    return std::nullopt;
}

std::string sender_name(const Mission& m, int from) {
    return from < 0 ? std::string("leader")
                    : m.vehicles.followers[static_cast<std::size_t>(from)].name;
}

// ---- the list of links -------------------------------------------------------------------------

void LinkList::add_row(const Mission& m, const SetLink& set_link) {
    ImGui::TextUnformatted("add");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80.0f);
    ImGui::InputTextWithHint("##to", "receiver", &add_to_);
    locate("topology.add.to");
    ImGui::SameLine();
    ImGui::TextUnformatted("hears");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(80.0f);
    ImGui::InputTextWithHint("##from", "sender or L", &add_from_);
    locate("topology.add.from");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(60.0f);
    ImGui::InputDouble("##weight", &add_weight_, 0.0, 0.0, "%.3g");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("the link's weight a_ij (> 0)");
    ImGui::SameLine();
    if (ImGui::Button("Add")) {
        const auto to = find_follower(m, add_to_, false);
        const auto from = find_follower(m, add_from_, true);
        if (!to) {
            add_error_ = "no follower '" + add_to_ + "' (a name or a number from 1 to " +
                         std::to_string(m.vehicles.followers.size()) + ")";
        } else if (!from) {
            add_error_ =
                "no sender '" + add_from_ + "' (a follower's name or number, or L for the leader)";
        } else if (*to == *from) {
            add_error_ = "a follower does not hear itself";
        } else if (!(add_weight_ > 0) || !std::isfinite(add_weight_)) {
            add_error_ = "the weight must be a positive number";
        } else {
            add_error_.clear();
            set_link(*to, *from, add_weight_);
        }
    }
    locate("topology.add");
    if (!add_error_.empty()) error_text(add_error_);
}

void LinkList::filter(const Mission& m, const std::vector<GraphEdge>& edges,
                      const ConsoleState& state) {
    shown_.clear();
    // A number matches that follower; other text, any name that contains it.
    const auto exact = find_follower(m, filter_, true);
    auto matches = [&](int v) {
        if (filter_.empty()) return true;
        if (exact) return v == *exact;
        return sender_name(m, v).find(filter_) != std::string::npos;
    };
    for (int k = 0; k < static_cast<int>(edges.size()); ++k) {
        const GraphEdge& e = edges[static_cast<std::size_t>(k)];
        if (selected_only_ && !state.selection.contains(e.to) && !state.selection.contains(e.from))
            continue;
        if (matches(e.to) || matches(e.from)) shown_.push_back(k);
    }
    auto key = [&](int k) {
        const GraphEdge& e = edges[static_cast<std::size_t>(k)];
        return sort_column_ == 1   ? static_cast<double>(e.from)
               : sort_column_ == 2 ? e.weight
                                   : static_cast<double>(e.to);
    };
    std::stable_sort(shown_.begin(), shown_.end(),
                     [&](int a, int b) { return descending_ ? key(a) > key(b) : key(a) < key(b); });
}

void LinkList::draw(const Mission& m, const std::vector<GraphEdge>& edges,
                    const ConsoleState& state, const SetLink& set_link, float height) {
    add_row(m, set_link);
    ImGui::SetNextItemWidth(160.0f);
    ImGui::InputTextWithHint("##filter", "filter: name or number", &filter_);
    locate("topology.filter");
    ImGui::SameLine();
    ImGui::Checkbox("selected only", &selected_only_);
    const int n = static_cast<int>(m.vehicles.followers.size());

    const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_ScrollY |
                                  ImGuiTableFlags_BordersInnerV |
                                  ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_Sortable;
    const float table_h = std::max(80.0f, height - 2.0f * ImGui::GetFrameHeightWithSpacing());
    if (!ImGui::BeginTable("##links", 4, flags, ImVec2(0, table_h))) return;
    ImGui::TableSetupScrollFreeze(0, 1);
    ImGui::TableSetupColumn("receiver", ImGuiTableColumnFlags_DefaultSort, 1.0f);
    ImGui::TableSetupColumn("hears", ImGuiTableColumnFlags_None, 1.0f);
    ImGui::TableSetupColumn("weight a_ij", ImGuiTableColumnFlags_None, 1.0f);
    ImGui::TableSetupColumn("", ImGuiTableColumnFlags_NoSort | ImGuiTableColumnFlags_WidthFixed,
                            20.0f);
    ImGui::TableHeadersRow();
    if (ImGuiTableSortSpecs* specs = ImGui::TableGetSortSpecs(); specs && specs->SpecsCount > 0) {
        sort_column_ = specs->Specs[0].ColumnIndex;
        descending_ = specs->Specs[0].SortDirection == ImGuiSortDirection_Descending;
    }
    filter(m, edges, state);
    ImGuiListClipper clipper;
    clipper.Begin(static_cast<int>(shown_.size()));
    while (clipper.Step()) {
        for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
            const GraphEdge& e =
                edges[static_cast<std::size_t>(shown_[static_cast<std::size_t>(row)])];
            ImGui::PushID(shown_[static_cast<std::size_t>(row)]);
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextColored(as_vec4(follower_colour(e.to, n, state.selection.place(e.to))), "%s",
                               m.vehicles.followers[static_cast<std::size_t>(e.to)].name.c_str());
            ImGui::TableNextColumn();
            const ImU32 c = e.from < 0 ? leader_colour()
                                       : follower_colour(e.from, n, state.selection.place(e.from));
            ImGui::TextColored(as_vec4(c), "%s", sender_name(m, e.from).c_str());
            ImGui::TableNextColumn();
            ImGui::SetNextItemWidth(-1.0f);
            if (const auto v = drafts_.drag("##weight", e.weight, 0.01f, 1e-6, 1e6, "%.3g"))
                set_link(e.to, e.from, *v);
            ImGui::TableNextColumn();
            if (ImGui::SmallButton("\u2715")) set_link(e.to, e.from, 0.0);
            locate("topology.remove[" + std::to_string(e.to) + "][" + std::to_string(e.from) + "]");
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("remove this link");
            ImGui::PopID();
        }
    }
    ImGui::EndTable();
    ImGui::TextColored(as_vec4(muted_colour()), "%zu of %zu links shown", shown_.size(),
                       edges.size());
}

// ---- the heat map ------------------------------------------------------------------------------

void HeatMap::draw(const Mission& m, const std::vector<GraphEdge>& edges, const ConsoleState& state,
                   const SetLink& set_link, ImVec2 size) {
    const int n = static_cast<int>(m.vehicles.followers.size());
    const int columns = n + 1;  // the followers, then the leader
    const float axis = 40.0f, top = ImGui::GetTextLineHeight() + 4.0f;
    const ImVec2 at = ImGui::GetCursorScreenPos();
    const ImRect body(ImVec2(at.x + axis, at.y + top),
                      ImVec2(at.x + size.x - 4.0f, at.y + size.y - 2.0f));
    ImGui::SetCursorScreenPos(body.Min);
    ImGui::InvisibleButton(
        "##heat", ImVec2(std::max(body.GetWidth(), 1.0f), std::max(body.GetHeight(), 1.0f)));
    ImGui::SetItemUsingMouseWheel();
    locate("topology.heat_map");
    const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive(),
               released = ImGui::IsItemDeactivated();
    ImGui::SetCursorScreenPos(at);
    ImGui::Dummy(size);
    if (n == 0) return;

    const float fit = std::min(body.GetWidth() / static_cast<float>(columns),
                               body.GetHeight() / static_cast<float>(n));
    const ImGuiIO& io = ImGui::GetIO();
    if (cell_ <= 0.0f || (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)))
        cell_ = fit, corner_ = ImVec2(0, 0);
    auto cell_at = [&](ImVec2 p) {
        return ImVec2(corner_.x + (p.x - body.Min.x) / cell_,
                      corner_.y + (p.y - body.Min.y) / cell_);
    };
    if (hovered &&
        io.MouseWheel != 0.0f) {  // zoom about the mouse, from the whole map to 40 px a cell
        const ImVec2 before = cell_at(io.MousePos);
        cell_ = std::clamp(cell_ * std::pow(1.25f, io.MouseWheel), std::min(fit, 40.0f), 40.0f);
        const ImVec2 after = cell_at(io.MousePos);
        corner_ = ImVec2(corner_.x + before.x - after.x, corner_.y + before.y - after.y);
    }
    if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) press_ = io.MousePos;
    if (active && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 2.0f)) {
        corner_ = ImVec2(corner_.x - io.MouseDelta.x / cell_, corner_.y - io.MouseDelta.y / cell_);
    }
    corner_.x = std::clamp(corner_.x, 0.0f, std::max(0.0f, columns - body.GetWidth() / cell_));
    corner_.y = std::clamp(corner_.y, 0.0f, std::max(0.0f, n - body.GetHeight() / cell_));

    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(body.Min, body.Max, IM_COL32(0, 0, 0, 70));
    auto x_of = [&](float column) { return body.Min.x + (column - corner_.x) * cell_; };
    auto y_of = [&](float row) { return body.Min.y + (row - corner_.y) * cell_; };
    // Row and column numbers (1-based), about every 60 px.
    const double step = std::max(
        1.0,
        nice_step(body.GetWidth() / cell_, std::max(2, static_cast<int>(body.GetWidth() / 60.0f))));
    char label[32];
    for (double c = std::ceil(corner_.x / step) * step;
         c < columns && x_of(static_cast<float>(c)) < body.Max.x; c += step) {
        if (c >= n) break;
        std::snprintf(label, sizeof label, "%d", static_cast<int>(c) + 1);
        dl->AddText(ImVec2(x_of(static_cast<float>(c)), at.y), muted_colour(), label);
    }
    const double row_step =
        std::max(1.0, nice_step(body.GetHeight() / cell_,
                                std::max(2, static_cast<int>(body.GetHeight() / 40.0f))));
    for (double r = std::ceil(corner_.y / row_step) * row_step;
         r < n && y_of(static_cast<float>(r)) < body.Max.y; r += row_step) {
        std::snprintf(label, sizeof label, "%d", static_cast<int>(r) + 1);
        const ImVec2 ts = ImGui::CalcTextSize(label);
        dl->AddText(ImVec2(body.Min.x - ts.x - 4.0f, y_of(static_cast<float>(r))), muted_colour(),
                    label);
    }
    dl->AddText(ImVec2(x_of(static_cast<float>(n)), at.y), leader_colour(), "L");

    // One cell per link (at least a pixel), shaded by its weight; the leader's column apart.
    double max_weight = 0;
    for (const GraphEdge& e : edges) max_weight = std::max(max_weight, e.weight);
    dl->PushClipRect(body.Min, body.Max, true);
    const float size_px = std::max(cell_, 1.0f);
    for (const GraphEdge& e : edges) {
        const float column = static_cast<float>(e.from < 0 ? n : e.from);
        const float x = x_of(column), y = y_of(static_cast<float>(e.to));
        if (x > body.Max.x || y > body.Max.y || x + size_px < body.Min.x ||
            y + size_px < body.Min.y)
            continue;
        const float w = static_cast<float>(max_weight > 0 ? e.weight / max_weight : 1.0);
        const ImU32 base = e.from < 0 ? leader_colour() : link_colour();
        const ImU32 c =
            (base & ~IM_COL32_A_MASK) | (static_cast<ImU32>(110 + 145 * w) << IM_COL32_A_SHIFT);
        dl->AddRectFilled(ImVec2(x, y), ImVec2(x + size_px, y + size_px), c);
    }
    const float leader_x = x_of(static_cast<float>(n));
    dl->AddLine(ImVec2(leader_x, body.Min.y), ImVec2(leader_x, body.Max.y),
                IM_COL32(255, 255, 255, 60));
    for (const int i : state.selection.followers()) {  // the selection's rows, marked
        if (i >= n) continue;
        const float y = y_of(static_cast<float>(i));
        dl->AddRect(ImVec2(body.Min.x, y), ImVec2(body.Max.x, y + size_px),
                    follower_colour(i, n, state.selection.place(i)));
    }
    dl->PopClipRect();
    dl->AddRect(body.Min, body.Max, IM_COL32(255, 255, 255, 60));

    if (hovered) {
        const ImVec2 c = cell_at(io.MousePos);
        const int row = static_cast<int>(std::floor(c.y)),
                  column = static_cast<int>(std::floor(c.x));
        if (row >= 0 && row < n && column >= 0 && column <= n && column != row) {
            const int from = column == n ? -1 : column;
            const auto it = std::lower_bound(edges.begin(), edges.end(), std::pair(row, from),
                                             [](const GraphEdge& e, std::pair<int, int> k) {
                                                 return std::pair(e.to, e.from) < k;
                                             });
            const double weight =
                it != edges.end() && it->to == row && it->from == from ? it->weight : 0.0;
            ImGui::SetTooltip(
                "%s %s %s%s\nclick to %s it; wheel zooms, drag pans, double-click fits",
                m.vehicles.followers[static_cast<std::size_t>(row)].name.c_str(),
                weight > 0 ? "hears" : "does not hear", sender_name(m, from).c_str(),
                weight > 0 ? (" (weight " + std::to_string(weight) + ")").c_str() : "",
                weight > 0 ? "remove" : "add");
            const bool click =
                released && std::hypot(io.MousePos.x - press_.x, io.MousePos.y - press_.y) < 3.0f;
            if (click) set_link(row, from, weight > 0 ? 0.0 : 1.0);
        }
    }
    ImGui::TextColored(as_vec4(muted_colour()),
                       "row i hears column j; L: the leader; %d x %d, %zu links", n, n,
                       edges.size());
}

}  // namespace shoal
