// Disturbances: per DOF the time segments, each an expression of t (muparser) up to its end
// time, with the frame they act in and the noise; parse errors show under the expression as it
// is typed, and a preview plots every DOF over the run (the one being edited highlighted).
#include <imgui.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "sim/engine/disturbance.hpp"
#include "ui/edit.hpp"
#include "ui/panels.hpp"
#include "ui/plot.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr const char* kDofs[5] = {"u", "v", "w", "q", "r"};
constexpr const char* kDofNames[5] = {"u surge", "v sway", "w heave", "q pitch", "r yaw"};
constexpr int kDisturbancePreviewPoints = 800;

class DisturbancesPanel final : public Panel {
  public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands& out) override {
        const Mission& m = state.mission;
        if (serial_ != state.mission_serial) {
            rebuild_preview(m);
            serial_ = state.mission_serial;
        }
        const DisturbanceSpec& d = m.disturbance;
        ImGui::PushItemWidth(170.0f);
        DisturbanceFrame frame = d.frame;
        if (enum_combo("frame", frame, kFrames)) {
            Mission edited = m;
            edited.disturbance.frame = frame;
            refusal_ = drafts_.sent(send_edit(out, edited));
        }
        ImGui::SameLine();
        ImGui::SetNextItemWidth(80.0f);
        if (const auto v = drafts_.drag("noise std", d.noise_std, 0.01f, 0.0, 1e4, "%.3f")) {
            Mission edited = m;
            edited.disturbance.noise_std = *v;
            refusal_ = drafts_.sent(send_edit(out, edited));
        }
        ImGui::PopItemWidth();

        for (int k = 0; k < 5; ++k) {
            if (k > 0) ImGui::SameLine();
            const std::string label =
                std::string(kDofNames[k]) + " (" + std::to_string(d.dofs[k].size()) + ")";
            if (ImGui::RadioButton(label.c_str(), dof_ == k)) dof_ = k;
        }
        segments(s, m, out);
        if (refusal_) error_text(refusal_->message);

        std::vector<PlotLine> lines;
        for (int k = 0; k < 5; ++k) {
            const ImU32 colour = k == dof_ ? leader_colour() : IM_COL32(120, 135, 150, 150);
            lines.push_back({kDofs[k], colour, preview_t_, preview_[k]});
        }
        PlotOptions options;
        options.title = "preview over the run";
        options.note = "(the edited DOF in white)";
        options.cursor_t = s.t;
        if (preview_window_.follow) preview_window_.span = m.time.end;
        preview_window_.track(m.time.end);
        plot("preview", ImVec2(0, std::max(110.0f, ImGui::GetContentRegionAvail().y - 4.0f)),
             preview_window_, lines, options);
    }

  private:
    void segments(const Snapshot& s, const Mission& m, Commands& out) {
        const auto& list = m.disturbance.dofs[dof_];
        const ImGuiTableFlags flags =
            ImGuiTableFlags_SizingFixedFit | ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV;
        if (ImGui::BeginTable("##segments", 4, flags)) {
            ImGui::TableSetupColumn("from");
            ImGui::TableSetupColumn("until (s)", ImGuiTableColumnFlags_WidthFixed, 70.0f);
            ImGui::TableSetupColumn("expression of t", ImGuiTableColumnFlags_WidthStretch);
            ImGui::TableSetupColumn("");
            ImGui::TableHeadersRow();
            double from = 0.0;
            for (std::size_t k = 0; k < list.size(); ++k) {
                const DisturbanceSegment& seg = list[k];
                ImGui::PushID(static_cast<int>(k) + 100 * dof_);
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::Text("%.0f", from);
                ImGui::TableNextColumn();
                ImGui::SetNextItemWidth(-1.0f);
                if (const auto v =
                        drafts_.drag("##until", seg.until, 1.0f, -DBL_MAX, DBL_MAX, "%.1f")) {
                    edit(m, out, [&](auto& l) { l[k].until = *v; });
                }
                if (ImGui::IsItemHovered())
                    ImGui::SetTooltip("end of this segment; type inf for forever");
                ImGui::TableNextColumn();
                ImGui::SetNextItemWidth(-1.0f);
                const std::string name =
                    std::string("disturbances.") + kDofs[dof_] + "[" + std::to_string(k) + "]";
                if (const auto text = drafts_.expression("##expression", seg.expression, name)) {
                    edit(m, out, [&](auto& l) { l[k].expression = *text; });
                }
                ImGui::TableNextColumn();
                if (ImGui::SmallButton("\u2715"))
                    edit(m, out,
                         [&](auto& l) { l.erase(l.begin() + static_cast<std::ptrdiff_t>(k)); });
                if (ImGui::IsItemHovered()) ImGui::SetTooltip("remove this segment");
                ImGui::PopID();
                from = seg.until;
            }
            ImGui::EndTable();
        }
        if (list.empty())
            ImGui::TextColored(as_vec4(muted_colour()), "no disturbance on %s", kDofNames[dof_]);
        if (ImGui::SmallButton("+ segment")) {
            // A new last segment runs forever; the one it follows now ends here (or 100 s on).
            edit(m, out, [&](auto& l) {
                std::string expression = "0";
                if (!l.empty()) {
                    expression = l.back().expression;
                    if (std::isinf(l.back().until)) {
                        const double before = l.size() > 1 ? l[l.size() - 2].until : 0.0;
                        l.back().until = std::max(std::ceil(s.t), before + 100.0);
                    }
                }
                l.push_back({std::numeric_limits<double>::infinity(), expression});
            });
        }
        ImGui::SameLine();
        ImGui::TextColored(
            as_vec4(muted_colour()),
            "muparser: sin cos exp abs ... pi, t in s; a DOF is 0 after its last segment");
    }

    template <class Change>
    void edit(const Mission& m, Commands& out, Change change) {
        Mission edited = m;
        change(edited.disturbance.dofs[dof_]);
        refusal_ = drafts_.sent(send_edit(out, edited));
    }

    void rebuild_preview(const Mission& m) {
        preview_t_.clear();
        for (auto& p : preview_) p.clear();
        try {
            const DisturbanceProfile profile(m.disturbance);
            for (int k = 0; k <= kDisturbancePreviewPoints; ++k) {
                const double t = m.time.end * k / kDisturbancePreviewPoints;
                const Vec5 d = profile(t);
                preview_t_.push_back(t);
                for (int j = 0; j < 5; ++j) preview_[j].push_back(d(j));
            }
        } catch (const std::exception&) {
            // A profile that cannot be evaluated has no preview; the field that broke it says why.
            preview_t_.clear();
            for (auto& p : preview_) p.clear();
        }
    }

    FieldDrafts drafts_;
    std::optional<Refusal> refusal_;
    int dof_ = 0;
    std::uint64_t serial_ = 0;
    TimeWindow preview_window_;
    std::vector<double> preview_t_;
    std::array<std::vector<double>, 5> preview_;
};

}  // namespace

std::unique_ptr<Panel> make_disturbances_panel() {
    return std::make_unique<DisturbancesPanel>();
}

}  // namespace shoal
