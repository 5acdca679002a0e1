#include "ui/selection_bar.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "ui/theme.hpp"

namespace shoal {

std::vector<int> worst_followers(const Snapshot& s, int count) {
    const int n = static_cast<int>(s.formation_error.cols());
    std::vector<double> error(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
        const double e = s.formation_error.col(i).head<3>().norm();
        error[static_cast<std::size_t>(i)] =
            std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
    }
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    const auto k = static_cast<std::ptrdiff_t>(std::min(count, n));
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
        return error[static_cast<std::size_t>(a)] > error[static_cast<std::size_t>(b)];
    });
    order.resize(static_cast<std::size_t>(k));
    return order;
}

void SelectionBar::draw(const char* id, const Snapshot& s, Selection& selection) {
    ImGui::PushID(id);
    const int n = static_cast<int>(s.names.size());
    ImGui::SetNextItemWidth(90.0f);
    if (ImGui::BeginCombo("##pick", "select...", ImGuiComboFlags_HeightLarge)) {
        ImGui::SetNextItemWidth(-1.0f);
        if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
        ImGui::InputTextWithHint("##filter", "name contains", &filter_);
        // The filtered followers as indices, then only the visible rows drawn (any fleet size).
        std::vector<int> shown;
        for (int i = 0; i < n; ++i) {
            if (filter_.empty() ||
                s.names[static_cast<std::size_t>(i)].find(filter_) != std::string::npos)
                shown.push_back(i);
        }
        ImGuiListClipper clipper;
        clipper.Begin(static_cast<int>(shown.size()));
        while (clipper.Step()) {
            for (int r = clipper.DisplayStart; r < clipper.DisplayEnd; ++r) {
                const int i = shown[static_cast<std::size_t>(r)];
                ImGui::PushID(i);
                if (ImGui::Selectable(s.names[static_cast<std::size_t>(i)].c_str(),
                                      selection.contains(i),
                                      ImGuiSelectableFlags_DontClosePopups)) {
                    selection.toggle(i);
                }
                ImGui::PopID();
            }
        }
        ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("pick up to %d followers to draw one by one", kMaxSelected);
    ImGui::SameLine();
    if (ImGui::SmallButton("worst")) selection.set(worst_followers(s));
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("the %d followers farthest from their slots now", kMaxSelected);
    ImGui::SameLine();
    if (ImGui::SmallButton("clear")) selection.clear();
    for (int k = 0; k < static_cast<int>(selection.followers().size()); ++k) {
        const int i = selection.followers()[static_cast<std::size_t>(k)];
        if (i >= n) continue;
        ImGui::SameLine();
        ImGui::TextColored(as_vec4(follower_colour(i, n, k)), "%s",
                           s.names[static_cast<std::size_t>(i)].c_str());
    }
    if (selection.empty()) {
        ImGui::SameLine();
        ImGui::TextColored(as_vec4(muted_colour()), "none selected: the fleet band only");
    }
    ImGui::PopID();
}

}  // namespace shoal
