// Metrics: the run's live report (snapshot->metrics, docs/scenario.md section 7): events and saving
// rates per follower (the article's Table 3), RMSEs, and each settling time beside the bound
// of its theorem, "never" shown as such. The followers' table holds any fleet: clipped,
// sortable, the worst first.
#include "sim/report/metrics.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "sim/report/fleet_summary.hpp"
#include "ui/panels.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr const char* kQuantityLabels[kQuantities] = {
    "FxTDO \u2016d^ - d\u2016\u221E", "FxTSO \u2016p^ - p0\u2016\u221E",
    "FxTSO \u2016v^ - v0\u2016\u221E", "formation xyz", "formation \u03B8\u03C8"};

constexpr int kColumns = 10;
constexpr const char* kColumnNames[kColumns] = {
    "follower",  "events",   "saving", "min \u0394t", "mean \u0394t",
    "RMSE e1 z", "RMSE xyz", "RMSE x", "RMSE y",      "RMSE z"};
constexpr int kWorstColumn = 6;        // the default order: the largest formation RMSE first
constexpr int kTooltipFollowers = 10;  // a tooltip lists every follower of a fleet this small

std::string figure_text(double v, const char* format) {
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
        ImGui::Text("%s at t = %.1f s, T = %.2f s", status_name(r.status).c_str(), r.t_end,
                    r.sampling_period);
        followers(r, state);

        // Each quantity's tolerance, the bound of its theorem, and when the worst follower settled.
        const double tolerance[kQuantities] = {
            spec.disturbance_tolerance, spec.leader_position_tolerance,
            spec.leader_velocity_tolerance, spec.formation_position_tolerance,
            spec.formation_angle_tolerance};
        const double bound[kQuantities] = {r.bounds.T_d, r.bounds.T_e, r.bounds.T_e, r.bounds.T_s,
                                           r.bounds.T_s};
        const char* theorem[kQuantities] = {"T_d", "T_e", "T_e", "T_s", "T_s"};
        ImGui::Text("settling in [0, %.0f) s (worst follower)", spec.window_end);
        const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                      ImGuiTableFlags_SizingStretchProp;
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
                ImGui::TextColored(
                    as_vec4(std::isfinite(settled) ? (within ? ok_colour() : error_colour())
                                                   : muted_colour()),
                    "%s", figure_text(settled, "%.1f s").c_str());
                ImGui::TableNextColumn();
                ImGui::Text("%s %s", theorem[q], figure_text(bound[q], "%.1f s").c_str());
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(figure_text(r.steady[q], "%.4f").c_str());
            }
            ImGui::EndTable();
        }
        for (const std::string& w : r.warnings)
            ImGui::TextColored(as_vec4(error_colour()), "warning: %s", w.c_str());
        if (r.status == RunStatus::diverged)
            ImGui::TextColored(as_vec4(error_colour()), "%s", r.divergence.c_str());
    }

  private:
    // One row per follower, clipped (only the visible rows are drawn), sortable by any column,
    // worst first (largest formation RMSE) until a header is clicked; a click on a name picks it.
    void followers(const RunMetrics& r, const ConsoleState& state) {
        const ImGuiTableFlags flags = ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV |
                                      ImGuiTableFlags_SizingStretchProp | ImGuiTableFlags_ScrollY |
                                      ImGuiTableFlags_Sortable;
        const int n = static_cast<int>(r.followers.size());
        const float rows = static_cast<float>(std::min(n, 8) + 1);
        if (!ImGui::BeginTable("##followers", kColumns, flags,
                               ImVec2(0, rows * ImGui::GetTextLineHeightWithSpacing() + 6.0f)))
            return;
        ImGui::TableSetupScrollFreeze(0, 1);
        for (int c = 0; c < kColumns; ++c) {
            ImGuiTableColumnFlags f =
                c == kWorstColumn
                    ? ImGuiTableColumnFlags_DefaultSort | ImGuiTableColumnFlags_PreferSortDescending
                    : ImGuiTableColumnFlags_None;
            if (c == 0) f |= ImGuiTableColumnFlags_PreferSortAscending;
            ImGui::TableSetupColumn(kColumnNames[c], f, 0.0f, static_cast<ImGuiID>(c));
        }
        ImGui::TableHeadersRow();
        if (ImGuiTableSortSpecs* specs = ImGui::TableGetSortSpecs();
            specs && specs->SpecsCount > 0) {
            sort_column_ = static_cast<int>(specs->Specs[0].ColumnUserID);
            descending_ = specs->Specs[0].SortDirection == ImGuiSortDirection_Descending;
        }
        order_.resize(static_cast<std::size_t>(n));
        std::iota(order_.begin(), order_.end(), 0);
        std::stable_sort(order_.begin(), order_.end(), [&](int a, int b) {
            const double x = sort_key(r.followers[a], a), y = sort_key(r.followers[b], b);
            // NaN ("-") last either way.
            if (std::isnan(x) != std::isnan(y)) return std::isnan(y);
            return descending_ ? x > y : x < y;
        });
        ImGuiListClipper clipper;
        clipper.Begin(n);
        while (clipper.Step()) {
            for (int row = clipper.DisplayStart; row < clipper.DisplayEnd; ++row) {
                const int i = order_[static_cast<std::size_t>(row)];
                const FollowerMetrics& f = r.followers[static_cast<std::size_t>(i)];
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::PushID(i);
                ImGui::PushStyleColor(ImGuiCol_Text,
                                      follower_colour(i, n, state.selection.place(i)));
                if (ImGui::Selectable(f.name.c_str(), state.selection.contains(i),
                                      ImGuiSelectableFlags_SpanAllColumns)) {
                    if (ImGui::GetIO().KeyCtrl) {
                        state.selection.toggle(i);
                    } else {
                        state.selection.only(i);
                    }
                }
                ImGui::PopStyleColor();
                ImGui::PopID();
                ImGui::TableNextColumn();
                ImGui::Text("%ld/%ld", f.events, f.samples);
                ImGui::TableNextColumn();
                ImGui::Text("%.1f %%", 100.0 * f.saving_rate);
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(figure_text(f.min_interval, "%.1f s").c_str());
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(figure_text(f.mean_interval, "%.2f s").c_str());
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(figure_text(f.rmse_e1_z, "%.4f").c_str());
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(figure_text(rmse_xyz(f), "%.3f").c_str());
                for (const double rmse : f.rmse_formation) {
                    ImGui::TableNextColumn();
                    ImGui::TextUnformatted(figure_text(rmse, "%.3f").c_str());
                }
            }
        }
        ImGui::EndTable();
    }

    static double rmse_xyz(const FollowerMetrics& f) {
        return std::sqrt(f.rmse_formation[0] * f.rmse_formation[0] +
                         f.rmse_formation[1] * f.rmse_formation[1] +
                         f.rmse_formation[2] * f.rmse_formation[2]);
    }

    double sort_key(const FollowerMetrics& f, int i) const {
        switch (sort_column_) {
            case 0:
                return i;
            case 1:
                return static_cast<double>(f.events);
            case 2:
                return f.saving_rate;
            case 3:
                return f.min_interval;
            case 4:
                return f.mean_interval;
            case 5:
                return f.rmse_e1_z;
            case 6:
                return rmse_xyz(f);
            default:
                return f.rmse_formation[static_cast<std::size_t>(sort_column_ - 7)];
        }
    }

    // Each follower's settling and steady state of a quantity: every one of a few, else the
    // fleet's summary and the worst kTooltipFollowers.
    static void per_follower_tooltip(const RunMetrics& r, int q) {
        const int n = static_cast<int>(r.followers.size());
        ImGui::BeginTooltip();
        std::vector<int> order(static_cast<std::size_t>(n));
        std::iota(order.begin(), order.end(), 0);
        if (n > kTooltipFollowers) {
            std::vector<double> settled;
            for (const FollowerMetrics& f : r.followers) settled.push_back(f.settling[q]);
            const FleetSummary s = summarize(settled);
            ImGui::Text("%d followers settled: median %s, p95 %s, last %s", n,
                        figure_text(s.median, "%.1f s").c_str(),
                        figure_text(s.p95, "%.1f s").c_str(), figure_text(s.max, "%.1f s").c_str());
            ImGui::TextColored(as_vec4(muted_colour()),
                               "the %d last to settle:", kTooltipFollowers);
            std::partial_sort(
                order.begin(), order.begin() + kTooltipFollowers, order.end(), [&](int a, int b) {
                    const double x = r.followers[a].settling[q], y = r.followers[b].settling[q];
                    return std::isnan(x) ? false : std::isnan(y) ? true : x > y;
                });
            order.resize(kTooltipFollowers);
        }
        for (const int i : order) {
            ImGui::TextColored(as_vec4(follower_colour(i)), "%s settled %s, steady %s",
                               r.followers[i].name.c_str(),
                               figure_text(r.followers[i].settling[q], "%.1f s").c_str(),
                               figure_text(r.followers[i].steady[q], "%.4f").c_str());
        }
        ImGui::EndTooltip();
    }

    std::vector<int> order_;
    int sort_column_ = kWorstColumn;
    bool descending_ = true;
};

}  // namespace

std::unique_ptr<Panel> make_metrics_panel() {
    return std::make_unique<MetricsPanel>();
}

}  // namespace shoal
