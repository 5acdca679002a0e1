// Plots: time series from Runner history, one colour per follower, all on one shared time
// window (drag or wheel in any plot pauses and zooms them all; double-click or Follow resumes):
// position, angle and velocity errors, d vs its estimate d^, the leader vs the followers'
// estimates, the control inputs, and the event raster with the inter-event intervals.
#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <imgui.h>

#include "ui/panels.hpp"
#include "ui/plot.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

constexpr const char* kAxes[] = {"\u2016xyz\u2016\u221E", "x", "y", "z"};
constexpr const char* kAngles[] = {"\u03B8", "\u03C8"};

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
        toolbar(s, n);
        window_.track(h.size() > 0 ? h.t().back() : s.t);
        scratch_.clear();

        const float raster_h = 14.0f * static_cast<float>(std::max(n, 1)) + 2.0f * ImGui::GetTextLineHeight() + 6.0f;
        const float intervals_h = 84.0f;
        const float spacing = ImGui::GetStyle().ItemSpacing.y;
        const float avail = ImGui::GetContentRegionAvail().y;
        const float plot_h = std::max(86.0f, (avail - raster_h - intervals_h - 8.0f * spacing) / 6.0f);
        const ImVec2 size(0, plot_h);
        const int axis = axis_ - 1;   // -1: the infinity norm over x, y, z
        const std::string a = kAxes[axis_];

        std::vector<PlotLine> lines;
        // position error
        for (int i = 0; i < n; ++i) {
            if (shown(i)) lines.push_back({name(s, i), follower_colour(i), h.t(), component(h, "formation_error", i, axis)});
        }
        plot("position", size, window_, lines, titled("position error p - p0 - o, " + a + " (m)"));
        lines.clear();
        for (int i = 0; i < n; ++i) {
            if (shown(i)) lines.push_back({name(s, i), follower_colour(i), h.t(), h.follower("formation_error", i, 3 + angle_)});
        }
        const std::string angle_title = std::string("angle error ") + kAngles[angle_] + " (rad)";
        plot("angle", size, window_, lines, titled(angle_title));
        lines.clear();
        for (int i = 0; i < n; ++i) {
            if (shown(i)) lines.push_back({name(s, i), follower_colour(i), h.t(), component(h, "velocity_error", i, axis)});
        }
        plot("velocity", size, window_, lines, titled("velocity error v - v0, " + a + " (m/s)"));
        lines.clear();
        for (int i = 0; i < n; ++i) {
            if (!shown(i)) continue;
            lines.push_back({name(s, i), follower_colour(i), h.t(), component(h, "d", i, axis)});
            lines.push_back({name(s, i), follower_colour(i), h.t(), component(h, "d_hat", i, axis), true});
        }
        plot("disturbance", size, window_, lines, titled("disturbance d, " + a + " (m/s\u00B2)", "solid d, dashed d^"));
        lines.clear();
        if (axis < 0) {
            for (int i = 0; i < n; ++i) {
                if (shown(i)) lines.push_back({name(s, i), follower_colour(i), h.t(), component(h, "p_hat_error", i, axis)});
            }
            plot("leader", size, window_, lines, titled("leader estimate error p^ - p0, " + a + " (m)"));
        } else {
            lines.push_back({"leader", leader_colour(), h.t(), h.leader(axis)});
            for (int i = 0; i < n; ++i) {
                if (shown(i)) lines.push_back({name(s, i), follower_colour(i), h.t(), h.follower("p_hat", i, axis), true});
            }
            plot("leader", size, window_, lines, titled("leader p0 vs estimates p^, " + a + " (m)", "dashed: estimates"));
        }
        lines.clear();
        for (int i = 0; i < n; ++i) {
            if (shown(i)) lines.push_back({name(s, i), follower_colour(i), h.t(), component(h, "U", i, axis)});
        }
        plot("control", size, window_, lines, titled("control input U, " + a + " (m/s\u00B2)"));

        std::vector<RasterRow> rows;
        intervals_t_.resize(static_cast<std::size_t>(n));
        intervals_.resize(static_cast<std::size_t>(n));
        lines.clear();
        for (int i = 0; i < n; ++i) {
            if (!shown(i)) continue;
            const auto times = h.event_times(i);
            rows.push_back({name(s, i), follower_colour(i), times});
            intervals_t_[i].assign(times.begin() + (times.empty() ? 0 : 1), times.end());
            intervals_[i].clear();
            for (std::size_t k = 1; k < times.size(); ++k) intervals_[i].push_back(times[k] - times[k - 1]);
            lines.push_back({name(s, i), follower_colour(i), intervals_t_[i], intervals_[i]});
        }
        event_raster("events", ImVec2(0, raster_h), window_, rows, "events (a tick per trigger)");
        PlotOptions intervals;
        intervals.title = "inter-event interval (s)";
        intervals.markers = true;
        plot("intervals", ImVec2(0, intervals_h), window_, lines, intervals);
    }

private:
    void toolbar(const Snapshot& s, int n) {
        ImGui::SetNextItemWidth(80.0f);
        const std::string current(follower_ < 0 || follower_ >= n ? std::string_view("all") : name(s, follower_));
        if (ImGui::BeginCombo("##follower", current.c_str())) {
            if (ImGui::Selectable("all", follower_ < 0)) follower_ = -1;
            for (int i = 0; i < n; ++i) {
                if (ImGui::Selectable(name(s, i).data(), follower_ == i)) follower_ = i;
            }
            ImGui::EndCombo();
        }
        ImGui::SameLine();
        ImGui::SetNextItemWidth(70.0f);
        ImGui::Combo("##axis", &axis_, kAxes, IM_ARRAYSIZE(kAxes));
        ImGui::SameLine();
        ImGui::SetNextItemWidth(45.0f);
        ImGui::Combo("##angle", &angle_, kAngles, IM_ARRAYSIZE(kAngles));
        ImGui::SameLine();
        ImGui::SetNextItemWidth(80.0f);
        float span = static_cast<float>(window_.span);
        if (ImGui::DragFloat("##span", &span, 1.0f, 1.0f, 1e5f, "%.0f s shown")) window_.span = span;
        ImGui::SameLine();
        if (window_.follow) {
            if (ImGui::Button("Pause")) window_.follow = false;
        } else if (ImGui::Button("Follow")) {
            window_.follow = true;
        }
        ImGui::SameLine();
        ImGui::TextColored(as_vec4(muted_colour()), "wheel zoom, drag pan");
    }

    bool shown(int i) const { return follower_ < 0 || follower_ == i; }

    static std::string_view name(const Snapshot& s, int i) {
        return i < static_cast<int>(s.names.size()) ? std::string_view(s.names[i]) : std::string_view();
    }

    // Component k of a follower's series, or (k < 0) the largest |x|, |y|, |z|, kept for this frame
    // (a vector's buffer survives the outer vector growing, so earlier spans stay valid).
    std::span<const double> component(const HistoryCache& h, const char* series, int i, int k) {
        if (k >= 0) return h.follower(series, i, k);
        const auto x = h.follower(series, i, 0), y = h.follower(series, i, 1), z = h.follower(series, i, 2);
        std::vector<double>& out = scratch_.emplace_back(x.size());
        for (std::size_t r = 0; r < x.size(); ++r) out[r] = std::max({std::abs(x[r]), std::abs(y[r]), std::abs(z[r])});
        return out;
    }

    TimeWindow window_;
    int follower_ = -1, axis_ = 0, angle_ = 1;
    std::vector<std::vector<double>> scratch_;
    std::vector<std::vector<double>> intervals_t_, intervals_;
};

}  // namespace

std::unique_ptr<Panel> make_plots_panel() { return std::make_unique<PlotsPanel>(); }

}  // namespace shoal
