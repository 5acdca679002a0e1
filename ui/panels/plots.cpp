// Plots: time series from Runner history, all on one shared time window (drag or wheel in any
// plot pauses and zooms them all; double-click or Follow resumes): position, angle and velocity
// errors, d vs its estimate d^, the leader vs the followers' estimates, the control inputs, and
// the event raster with the inter-event intervals. A fleet of kFewFollowers or fewer is drawn
// one line per follower; a larger one as its fleet band (min, median, max across followers)
// plus the selected followers (at most kMaxSelected), and the legends name only those. A run
// compared with (docs/console.md, "Compare runs") adds its lines, long-dashed, for the followers
// drawn, matched by name, on its own time axis; the toolbar loads and clears it and saves a plot
// as CSV (sim/report/plot_table.hpp).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sim/report/plot_table.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/plot.hpp"
#include "ui/selection_bar.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr const char* kAxes[] = {"\u2016xyz\u2016\u221E", "x", "y", "z"};
constexpr const char* kAngles[] = {"\u03B8", "\u03C8"};
constexpr float kRasterRow = 14.0f;
constexpr std::size_t kOverlayPlots = 6;  // the plots a compared run is drawn in

PlotOptions titled(std::string_view title, std::string_view note = {}) {
    PlotOptions o;
    o.title = title;
    o.note = note;
    return o;
}

class PlotsPanel final : public Panel {
  public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands& out) override {
        const HistoryCache& h = state.history;
        const int n = h.followers();
        const bool few = n <= kFewFollowers;
        n_ = n;
        selection_ = &state.selection;
        toolbar(s, state, n);
        compare_bar(state, out);
        // Taken after the bar, whose buttons load or clear the compared run at once (dropping the
        // one drawn so far), and held until the next frame: the plots below point into it.
        compare_ = state.compare;
        window_.track(h.size() > 0 ? h.t().back() : s.t);
        scratch_.clear();
        overlay_.clear();
        // Reserved so that no push_back moves what earlier plots' spans point into.
        overlay_.reserve(kOverlayPlots * static_cast<std::size_t>(kFewFollowers + kMaxSelected));
        overlay_notes_.clear();
        overlay_notes_.reserve(kOverlayPlots);

        // The followers drawn one by one: all of a few (or the one picked), else the selection.
        shown_.clear();
        for (int i = 0; i < n; ++i) {
            if (few ? (follower_ < 0 || follower_ == i) : false) shown_.push_back(i);
        }
        if (!few) {
            for (const int i : state.selection.followers()) {
                if (h.holds(i)) shown_.push_back(i);
            }
        }
        fleet_label_ = "fleet of " + std::to_string(n);

        const int raster_rows = static_cast<int>(shown_.size()) + (few ? 0 : 1);
        const float raster_h = kRasterRow * static_cast<float>(std::max(raster_rows, 1)) +
                               2.0f * ImGui::GetTextLineHeight() + 6.0f;
        const float intervals_h = 84.0f;
        const float spacing = ImGui::GetStyle().ItemSpacing.y;
        const float avail = ImGui::GetContentRegionAvail().y;
        const float plot_h =
            std::max(86.0f, (avail - raster_h - intervals_h - 8.0f * spacing) / 6.0f);
        const ImVec2 size(0, plot_h);
        const int axis = axis_ - 1;  // -1: the infinity norm over x, y, z
        const std::string a = kAxes[axis_];

        series_plot("position", size, s, h, "formation_error", axis,
                    titled("position error p - p0 - o, " + a + " (m)"));
        const std::string angle_title = std::string("angle error ") + kAngles[angle_] + " (rad)";
        series_plot("angle", size, s, h, "formation_error", 3 + angle_, titled(angle_title));
        series_plot("velocity", size, s, h, "velocity_error", axis,
                    titled("velocity error v - v0, " + a + " (m/s)"));

        std::vector<PlotLine> lines;
        for (const int i : shown_) {
            lines.push_back({name(s, i), colour(i), h.t(), component(h, "d", i, axis)});
            lines.push_back({name(s, i), colour(i), h.t(), component(h, "d_hat", i, axis), true});
        }
        const std::string disturbance_title = "disturbance d, " + a + " (m/s\u00B2)";
        PlotOptions disturbance = titled(disturbance_title, "solid d, dashed d^");
        with_band(disturbance, h, "d", axis, few);
        with_overlay(disturbance, s, "d", axis);
        plot("disturbance", size, window_, lines, disturbance);
        lines.clear();
        if (axis < 0) {
            series_plot("leader", size, s, h, "p_hat_error", axis,
                        titled("leader estimate error p^ - p0, " + a + " (m)"));
        } else {
            lines.push_back({"leader", leader_colour(), h.t(), h.leader(axis)});
            for (const int i : shown_)
                lines.push_back({name(s, i), colour(i), h.t(), h.follower("p_hat", i, axis), true});
            const std::string leader_title = "leader p0 vs estimates p^, " + a + " (m)";
            PlotOptions leader = titled(leader_title, "dashed: estimates");
            with_band(leader, h, "p_hat", axis, few);
            with_overlay(leader, s, "leader", axis);
            plot("leader", size, window_, lines, leader);
        }
        series_plot("control", size, s, h, "U", axis,
                    titled("control input U, " + a + " (m/s\u00B2)"));

        std::vector<RasterRow> rows;
        if (!few) rows.push_back({"fleet", fleet_colour(), h.t(), h.triggered()});
        intervals_t_.resize(shown_.size());
        intervals_.resize(shown_.size());
        lines.clear();
        for (std::size_t k = 0; k < shown_.size(); ++k) {
            const int i = shown_[k];
            const auto times = h.event_times(i);
            rows.push_back({name(s, i), colour(i), times, {}});
            intervals_t_[k].assign(times.begin() + (times.empty() ? 0 : 1), times.end());
            intervals_[k].clear();
            for (std::size_t e = 1; e < times.size(); ++e)
                intervals_[k].push_back(times[e] - times[e - 1]);
            lines.push_back({name(s, i), colour(i), intervals_t_[k], intervals_[k]});
        }
        event_raster("events", ImVec2(0, raster_h), window_, rows,
                     few ? "events (a tick per trigger)"
                         : "events (fleet: share triggering, then the selection)");
        PlotOptions intervals;
        intervals.title = "inter-event interval (s)";
        intervals.markers = true;
        plot("intervals", ImVec2(0, intervals_h), window_, lines, intervals);
    }

  private:
    void toolbar(const Snapshot& s, const ConsoleState& state, int n) {
        if (n <= kFewFollowers) {
            ImGui::SetNextItemWidth(80.0f);
            const std::string current(follower_ < 0 || follower_ >= n ? std::string_view("all")
                                                                      : name(s, follower_));
            if (ImGui::BeginCombo("##follower", current.c_str())) {
                if (ImGui::Selectable("all", follower_ < 0)) follower_ = -1;
                for (int i = 0; i < n; ++i) {
                    if (ImGui::Selectable(name(s, i).data(), follower_ == i)) follower_ = i;
                }
                ImGui::EndCombo();
            }
            ImGui::SameLine();
        }
        ImGui::SetNextItemWidth(70.0f);
        ImGui::Combo("##axis", &axis_, kAxes, IM_ARRAYSIZE(kAxes));
        ImGui::SameLine();
        ImGui::SetNextItemWidth(45.0f);
        ImGui::Combo("##angle", &angle_, kAngles, IM_ARRAYSIZE(kAngles));
        ImGui::SameLine();
        ImGui::SetNextItemWidth(80.0f);
        float span = static_cast<float>(window_.span);
        if (ImGui::DragFloat("##span", &span, 1.0f, 1.0f, 1e5f, "%.0f s shown"))
            window_.span = span;
        ImGui::SameLine();
        if (window_.follow) {
            if (ImGui::Button("Pause")) window_.follow = false;
        } else if (ImGui::Button("Follow")) {
            window_.follow = true;
        }
        ImGui::SameLine();
        ImGui::TextColored(as_vec4(muted_colour()), "wheel zoom, drag pan");
        if (n > kFewFollowers) selection_bar_.draw("plots", s, state.selection);
    }

    // One quantity: the fleet band (large fleets) and a line per follower drawn alone.
    void series_plot(const char* id, ImVec2 size, const Snapshot& s, const HistoryCache& h,
                     const char* series, int k, PlotOptions options) {
        std::vector<PlotLine> lines;
        for (const int i : shown_)
            lines.push_back({name(s, i), colour(i), h.t(), component(h, series, i, k)});
        with_band(options, h, series, k, h.followers() <= kFewFollowers);
        with_overlay(options, s, series, k);
        plot(id, size, window_, lines, options);
    }

    // Load / clear the compared run (a name in the missions folder when served) and save a plot.
    void compare_bar(const ConsoleState& state, Commands& out) {
        ImGui::SetNextItemWidth(170.0f);
        const bool enter =
            ImGui::InputTextWithHint("##compare", "run: NAME.mcap or folder", &compare_name_,
                                     ImGuiInputTextFlags_EnterReturnsTrue);
        locate("plots.compare.name");
        ImGui::SameLine();
        ImGui::BeginDisabled(compare_name_.empty());
        if (ImGui::Button("Compare") || (enter && !compare_name_.empty()))
            out.compare_with(compare_name_);
        locate("plots.compare.load");
        ImGui::EndDisabled();
        if (ImGui::IsItemHovered()) {
            if (state.compare == nullptr) {
                ImGui::SetTooltip("draw this run's series dashed beside the live ones");
            } else {
                ImGui::SetTooltip("comparing with %s (%zu samples); load another instead",
                                  state.compare->name.c_str(), state.compare->t.size());
            }
        }
        ImGui::SameLine();
        ImGui::BeginDisabled(state.compare == nullptr);
        if (ImGui::Button("Clear")) out.clear_compare();
        locate("plots.compare.clear");
        ImGui::EndDisabled();
        ImGui::SameLine();
        ImGui::SetNextItemWidth(100.0f);
        const auto plots = plot_definitions();
        if (ImGui::BeginCombo("##export", plots[static_cast<std::size_t>(export_)].name)) {
            for (int k = 0; k < static_cast<int>(plots.size()); ++k) {
                if (ImGui::Selectable(plots[static_cast<std::size_t>(k)].name, export_ == k))
                    export_ = k;
            }
            ImGui::EndCombo();
        }
        locate("plots.export.plot");
        ImGui::SameLine();
        const std::string plot = plots[static_cast<std::size_t>(export_)].name;
        const std::string file = file_stem(state.mission.name) + "-" + plot + ".csv";
        if (ImGui::Button("CSV")) out.export_plot(plot, file);
        locate("plots.export.csv");
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("save what this plot shows, every follower, as %s", file.c_str());
    }

    // A name a missions folder takes: letters, digits, '-' and '_' of the mission's name.
    static std::string file_stem(const std::string& name) {
        std::string out;
        for (const char c : name)
            out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
        return out.empty() || out.front() == '.' ? "plot" : out;
    }

    // The compared run's lines of component k (k < 0: the largest |x|, |y|, |z|) of a series.
    void with_overlay(PlotOptions& options, const Snapshot& s, const char* series, int k) {
        if (compare_ == nullptr) return;
        const RunOverlay& o = *compare_;
        if (!o.holds(series)) {
            overlay_notes_.push_back(o.name + " (no " + series + ")");
            options.overlay_label = overlay_notes_.back();
            return;
        }
        const std::size_t first = overlay_.size();
        const bool leader = std::string_view(series) == "leader";
        const auto component = [&](std::string_view name, int c) {
            return leader ? o.leader(series, c) : o.follower(series, name, c);
        };
        const auto add = [&](std::string_view name, ImU32 colour) {
            std::span<const double> y;
            if (k >= 0) {
                y = component(name, k);
            } else {
                const auto x = component(name, 0), yy = component(name, 1), z = component(name, 2);
                std::vector<double>& out = scratch_.emplace_back(x.size());
                for (std::size_t r = 0; r < x.size() && r < yy.size() && r < z.size(); ++r)
                    out[r] = std::max({std::abs(x[r]), std::abs(yy[r]), std::abs(z[r])});
                y = out;
            }
            if (!y.empty()) overlay_.push_back({name, colour, o.t, y});
        };
        if (leader) {
            add("leader", leader_colour());
        } else {
            for (const int i : shown_) add(name(s, i), colour(i));
        }
        options.overlay = std::span(overlay_).subspan(first);
        options.overlay_label = o.name;
    }

    void with_band(PlotOptions& options, const HistoryCache& h, const char* series, int k,
                   bool few) {
        if (few) return;
        const FleetBand b = h.band(series, k);
        band_ = PlotBand{fleet_label_, fleet_colour(), h.t(), b.min, b.median, b.max};
        options.bands = std::span(&band_, 1);
    }

    ImU32 colour(int i) const { return follower_colour(i, n_, selection_->place(i)); }

    static std::string_view name(const Snapshot& s, int i) {
        return i < static_cast<int>(s.names.size()) ? std::string_view(s.names[i])
                                                    : std::string_view();
    }

    // Component k of a follower's series, or (k < 0) the largest |x|, |y|, |z|, kept for this frame
    // (a vector's buffer survives the outer vector growing, so earlier spans stay valid).
    std::span<const double> component(const HistoryCache& h, const char* series, int i, int k) {
        if (k >= 0) return h.follower(series, i, k);
        const auto x = h.follower(series, i, 0), y = h.follower(series, i, 1),
                   z = h.follower(series, i, 2);
        std::vector<double>& out = scratch_.emplace_back(x.size());
        for (std::size_t r = 0; r < x.size(); ++r)
            out[r] = std::max({std::abs(x[r]), std::abs(y[r]), std::abs(z[r])});
        return out;
    }

    int n_ = 0;  // this frame's fleet and selection, for colour()
    const Selection* selection_ = nullptr;
    std::shared_ptr<const RunOverlay> compare_;
    std::string compare_name_;
    int export_ = 0;
    // This frame's compared lines (reserved once a frame, so the spans into it stay valid) and
    // legend labels.
    std::vector<PlotLine> overlay_;
    std::vector<std::string> overlay_notes_;
    TimeWindow window_;
    int follower_ = -1, axis_ = 0, angle_ = 1;
    std::vector<int> shown_;
    std::string fleet_label_;
    PlotBand band_;
    SelectionBar selection_bar_;
    std::vector<std::vector<double>> scratch_;
    std::vector<std::vector<double>> intervals_t_, intervals_;
};

}  // namespace

std::unique_ptr<Panel> make_plots_panel() {
    return std::make_unique<PlotsPanel>();
}

}  // namespace shoal
