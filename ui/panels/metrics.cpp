// Metrics: the run's live report (snapshot->metrics, SCENARIO.md section 7): events and saving
// rates per follower (the article's Table 3), RMSEs, and each settling time beside the bound
// of its theorem, "never" shown as such.
#include <cmath>
#include <string>

#include <imgui.h>

#include "sim/metrics.hpp"
#include "ui/panels.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr const char* kQuantityLabels[kQuantities] = {"FxTDO \u2016d^ - d\u2016\u221E", "FxTSO \u2016p^ - p0\u2016\u221E",
                                                       "FxTSO \u2016v^ - v0\u2016\u221E", "formation xyz",
                                                       "formation \u03B8\u03C8"};

std::string number(double v, const char* format) {
    if (std::isnan(v)) return "-";
    if (std::isinf(v)) return "never";
    char text[32];
    std::snprintf(text, sizeof text, format, v);
    return text;
}

class MetricsPanel final : public Panel {
public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands&) override {
        if (!s.metrics) {
            ImGui::TextColored(as_vec4(muted_colour()), "no report yet");
            return;
        }
        const RunMetrics& r = *s.metrics;
        const MetricsSpec& spec = state.mission.metrics;
        ImGui::Text("%s at t = %.1f s, T = %.2f s", status_name(r.status).c_str(), r.t_end, r.sampling_period);
        followers(r);

        // Each quantity's tolerance, the bound of its theorem, and when the worst follower settled.
        const double tolerance[kQuantities] = {spec.disturbance_tolerance, spec.leader_position_tolerance,
                                               spec.leader_velocity_tolerance, spec.formation_position_tolerance,
                                               spec.formation_angle_tolerance};
        const double bound[kQuantities] = {r.bounds.T_d, r.bounds.T_e, r.bounds.T_e, r.bounds.T_s, r.bounds.T_s};
        const char* theorem[kQuantities] = {"T_d", "T_e", "T_e", "T_s", "T_s"};
        ImGui::Text("settling in [0, %.0f) s (worst follower)", spec.window_end);
        const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp;
        if (ImGui::BeginTable("##settling", 5, flags)) {
            ImGui::TableSetupColumn("quantity", ImGuiTableColumnFlags_WidthStretch, 2.2f);
            ImGui::TableSetupColumn("tolerance", ImGuiTableColumnFlags_WidthStretch, 1.0f);
            ImGui::TableSetupColumn("settled", ImGuiTableColumnFlags_WidthStretch, 1.0f);
            ImGui::TableSetupColumn("bound", ImGuiTableColumnFlags_WidthStretch, 1.3f);
            ImGui::TableSetupColumn("steady state", ImGuiTableColumnFlags_WidthStretch, 1.1f);
            ImGui::TableHeadersRow();
            for (int q = 0; q < kQuantities; ++q) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(kQuantityLabels[q]);
                if (ImGui::IsItemHovered()) per_follower_tooltip(r, q);
                ImGui::TableNextColumn();
                ImGui::Text("%g", tolerance[q]);
                ImGui::TableNextColumn();
                const double settled = r.settling[q];
                const bool within = std::isfinite(settled) && settled <= bound[q];
                ImGui::TextColored(as_vec4(std::isfinite(settled) ? (within ? ok_colour() : error_colour()) : muted_colour()),
                                   "%s", number(settled, "%.1f s").c_str());
                ImGui::TableNextColumn();
                ImGui::Text("%s %s", theorem[q], number(bound[q], "%.1f s").c_str());
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(number(r.steady[q], "%.4f").c_str());
            }
            ImGui::EndTable();
        }
        for (const std::string& w : r.warnings) ImGui::TextColored(as_vec4(error_colour()), "warning: %s", w.c_str());
        if (r.status == RunStatus::diverged) ImGui::TextColored(as_vec4(error_colour()), "%s", r.divergence.c_str());
    }

private:
    static void followers(const RunMetrics& r) {
        const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV | ImGuiTableFlags_SizingStretchProp |
                                      ImGuiTableFlags_ScrollY;
        const float rows = static_cast<float>(std::min<std::size_t>(r.followers.size(), 8) + 1);
        if (!ImGui::BeginTable("##followers", 9, flags, ImVec2(0, rows * ImGui::GetTextLineHeightWithSpacing() + 6.0f))) return;
        ImGui::TableSetupScrollFreeze(0, 1);
        for (const char* c : {"follower", "events", "saving", "min \u0394t", "mean \u0394t", "RMSE e1 z", "RMSE x", "RMSE y", "RMSE z"}) {
            ImGui::TableSetupColumn(c);
        }
        ImGui::TableHeadersRow();
        for (std::size_t i = 0; i < r.followers.size(); ++i) {
            const FollowerMetrics& f = r.followers[i];
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::TextColored(as_vec4(follower_colour(static_cast<int>(i))), "%s", f.name.c_str());
            ImGui::TableNextColumn();
            ImGui::Text("%ld/%ld", f.events, f.samples);
            ImGui::TableNextColumn();
            ImGui::Text("%.1f %%", 100.0 * f.saving_rate);
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(number(f.min_interval, "%.1f s").c_str());
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(number(f.mean_interval, "%.2f s").c_str());
            ImGui::TableNextColumn();
            ImGui::TextUnformatted(number(f.rmse_e1_z, "%.4f").c_str());
            for (const double rmse : f.rmse_formation) {
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(number(rmse, "%.3f").c_str());
            }
        }
        ImGui::EndTable();
    }

    static void per_follower_tooltip(const RunMetrics& r, int q) {
        ImGui::BeginTooltip();
        for (std::size_t i = 0; i < r.followers.size(); ++i) {
            ImGui::TextColored(as_vec4(follower_colour(static_cast<int>(i))), "%s settled %s, steady %s",
                               r.followers[i].name.c_str(), number(r.followers[i].settling[q], "%.1f s").c_str(),
                               number(r.followers[i].steady[q], "%.4f").c_str());
        }
        ImGui::EndTooltip();
    }
};

}  // namespace

std::unique_ptr<Panel> make_metrics_panel() { return std::make_unique<MetricsPanel>(); }

}  // namespace shoal
