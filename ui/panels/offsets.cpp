// Offsets editor: each follower's formation offset o_i (target p0 + o_i) as drag fields, one
// live edit per gesture; beside them the follower's distance to its slot now. Slots can also be
// dragged in the formation view. Clipped: only the visible rows are drawn.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "ui/edit.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr const char* kComponents[5] = {"x (m)", "y (m)", "z (m)", "\u03B8 (rad)", "\u03C8 (rad)"};

class OffsetsPanel final : public Panel {
  public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands& out) override {
        const Mission& m = state.mission;
        const int n = static_cast<int>(m.vehicles.followers.size());
        ImGui::TextColored(as_vec4(muted_colour()),
                           "o_i in the earth frame (NED); drag, or double-click to type");
        const ImGuiTableFlags flags = ImGuiTableFlags_SizingStretchSame | ImGuiTableFlags_RowBg |
                                      ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_ScrollY |
                                      ImGuiTableFlags_Sortable;
        const float height = std::min(ImGui::GetContentRegionAvail().y - 40.0f,
                                      ImGui::GetFrameHeightWithSpacing() * (n + 1.5f));
        if (ImGui::BeginTable("##offsets", 7, flags, ImVec2(0, std::max(height, 60.0f)))) {
            ImGui::TableSetupScrollFreeze(0, 1);
            ImGui::TableSetupColumn(
                "follower", ImGuiTableColumnFlags_WidthFixed | ImGuiTableColumnFlags_DefaultSort,
                60.0f);
            for (const char* c : kComponents)
                ImGui::TableSetupColumn(c, ImGuiTableColumnFlags_NoSort);
            ImGui::TableSetupColumn(
                "to slot",
                ImGuiTableColumnFlags_WidthFixed | ImGuiTableColumnFlags_PreferSortDescending,
                62.0f);
            ImGui::TableHeadersRow();
            order(s, n);
            // Only the visible rows are drawn: a fleet of any size costs a screenful of fields.
            ImGuiListClipper clipper;
            clipper.Begin(n);
            while (clipper.Step()) {
                for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
                    this->row(s, state, order_[static_cast<std::size_t>(row)], out);
                }
            }
            ImGui::EndTable();
        }
        if (refusal_) error_text(refusal_->message);
    }

  private:
    // Rows by follower (the default) or by distance to the slot, as the header asks.
    void order(const Snapshot& s, int n) {
        if (ImGuiTableSortSpecs* specs = ImGui::TableGetSortSpecs();
            specs && specs->SpecsCount > 0) {
            by_distance_ = specs->Specs[0].ColumnIndex == 6;
            descending_ = specs->Specs[0].SortDirection == ImGuiSortDirection_Descending;
        }
        order_.resize(static_cast<std::size_t>(n));
        std::iota(order_.begin(), order_.end(), 0);
        auto key = [&](int i) {
            if (!by_distance_) return static_cast<double>(i);
            return i < s.formation_error.cols() ? s.formation_error.col(i).head<3>().norm() : 0.0;
        };
        std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
            return descending_ ? key(a) > key(b) : key(a) < key(b);
        });
    }

    void row(const Snapshot& s, const ConsoleState& state, int i, Commands& out) {
        const Mission& m = state.mission;
        const int n = static_cast<int>(m.vehicles.followers.size());
        const FollowerSpec& f = m.vehicles.followers[i];
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextColored(as_vec4(follower_colour(i, n, state.selection.place(i))), "%s",
                           f.name.c_str());
        for (int k = 0; k < 5; ++k) {
            ImGui::TableNextColumn();
            ImGui::SetNextItemWidth(-1.0f);
            const std::string label = "##o" + std::to_string(i) + "_" + std::to_string(k);
            const float speed = k < 3 ? 0.1f : 0.005f;
            const auto v =
                drafts_.drag(label.c_str(), f.offset[k], speed, -1e4, 1e4, k < 3 ? "%.2f" : "%.3f");
            locate("offsets.o[" + std::to_string(i) + "][" + std::to_string(k) + "]");
            if (v) {
                Mission edited = m;
                edited.vehicles.followers[i].offset[k] = *v;
                refusal_ = drafts_.sent(send_edit(out, edited));
            }
        }
        ImGui::TableNextColumn();
        if (i < s.formation_error.cols()) {
            const double d = s.formation_error.col(i).head<3>().norm();
            ImGui::TextColored(
                as_vec4(d <= m.metrics.formation_position_tolerance ? ok_colour() : muted_colour()),
                "%.2f m", d);
        }
    }

    std::vector<int> order_;
    bool by_distance_ = false, descending_ = false;
    FieldDrafts drafts_;
    std::optional<Refusal> refusal_;
};

}  // namespace

std::unique_ptr<Panel> make_offsets_panel() {
    return std::make_unique<OffsetsPanel>();
}

}  // namespace shoal
