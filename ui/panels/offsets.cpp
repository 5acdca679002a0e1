// Offsets editor: each follower's formation offset o_i (target p0 + o_i) as drag fields, one
// live edit per gesture; beside them the follower's distance to its slot now. Slots can also be
// dragged in the formation view.
#include <cmath>
#include <string>

#include <imgui.h>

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
        ImGui::TextColored(as_vec4(muted_colour()), "o_i in the earth frame (NED); drag, or double-click to type");
        const ImGuiTableFlags flags = ImGuiTableFlags_SizingStretchSame | ImGuiTableFlags_RowBg |
                                      ImGuiTableFlags_BordersInnerH | ImGuiTableFlags_ScrollY;
        const float height = std::min(ImGui::GetContentRegionAvail().y - 40.0f, ImGui::GetFrameHeightWithSpacing() * (n + 1.5f));
        if (ImGui::BeginTable("##offsets", 7, flags, ImVec2(0, std::max(height, 60.0f)))) {
            ImGui::TableSetupScrollFreeze(0, 1);
            ImGui::TableSetupColumn("follower", ImGuiTableColumnFlags_WidthFixed, 60.0f);
            for (const char* c : kComponents) ImGui::TableSetupColumn(c);
            ImGui::TableSetupColumn("to slot", ImGuiTableColumnFlags_WidthFixed, 62.0f);
            ImGui::TableHeadersRow();
            for (int i = 0; i < n; ++i) {
                const FollowerSpec& f = m.vehicles.followers[i];
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextColored(as_vec4(follower_colour(i)), "%s", f.name.c_str());
                for (int k = 0; k < 5; ++k) {
                    ImGui::TableNextColumn();
                    ImGui::SetNextItemWidth(-1.0f);
                    const std::string label = "##o" + std::to_string(i) + "_" + std::to_string(k);
                    const float speed = k < 3 ? 0.1f : 0.005f;
                    const auto v = drafts_.drag(label.c_str(), f.offset[k], speed, -1e4, 1e4, k < 3 ? "%.2f" : "%.3f");
                    locate("offsets.o[" + std::to_string(i) + "][" + std::to_string(k) + "]");
                    if (v) {
                        Mission edited = m;
                        edited.vehicles.followers[i].offset[k] = *v;
                        refusal_ = send_edit(out, edited);
                    }
                }
                ImGui::TableNextColumn();
                if (i < s.formation_error.cols()) {
                    const double d = s.formation_error.col(i).head<3>().norm();
                    ImGui::TextColored(as_vec4(d <= m.metrics.formation_position_tolerance ? ok_colour() : muted_colour()),
                                       "%.2f m", d);
                }
            }
            ImGui::EndTable();
        }
        if (refusal_) error_text(refusal_->message);
    }

private:
    FieldDrafts drafts_;
    std::optional<Refusal> refusal_;
};

}  // namespace

std::unique_ptr<Panel> make_offsets_panel() { return std::make_unique<OffsetsPanel>(); }

}  // namespace shoal
