// Plots: time series from Runner history, all on one shared time window (drag or wheel in any
// plot pauses and zooms them all; double-click or Follow resumes): position, angle and velocity
// errors, d vs its estimate d^, the leader vs the followers' estimates, the control inputs, and
// the event raster with the inter-event intervals. A fleet of kFewFollowers or fewer is drawn
// one line per follower; a larger one as its fleet band (min, median, max across followers)
// plus the selected followers (at most kMaxSelected), and the legends name only those.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "ui/panels.hpp"
#include "ui/plot.hpp"
#include "ui/selection_bar.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr const char* kAxes[] = {"\u2016xyz\u2016\u221E", "x", "y", "z"};
constexpr const char* kAngles[] = {"\u03B8", "\u03C8"};
constexpr float kRasterRow = 14.0f;

PlotOptions titled(std::string_view title, std::string_view note = {}) {
    PlotOptions o;
    o.title = title;
    o.note = note;
    return o;
}

class PlotsPanel final : public Panel {
  public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands&) override {
        const HistoryCache& h = state.history;
        const int n = h.followers();
        const bool few = n <= kFewFollowers;
        n_ = n;
        selection_ = &state.selection;
        toolbar(s, state, n);
        window_.track(h.size() > 0 ? h.t().back() : s.t);
        scratch_.clear();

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
        plot(id, size, window_, lines, options);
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
