// Mission panel: open and save the mission file, start/pause/step/reset, the real-time factor,
// and the run's status (running, paused, finished, diverged with its reason), time and speed;
// under them the scenario timeline strip (ui/timeline_strip.hpp).
#include <imgui.h>
#include <imgui_stdlib.h>

#include <cstdio>
#include <string>

#include "sim/report/metrics.hpp"
#include "ui/edit.hpp"
#include "ui/locate.hpp"
#include "ui/panels.hpp"
#include "ui/theme.hpp"
#include "ui/timeline_strip.hpp"

namespace shoal {

namespace {

// The next widgets on this line when `width` is left for them, else on the next line: a bar
// that wraps when the panel is narrow.
void same_line_if_fits(float width) {
    ImGui::SameLine(0.0f, 18.0f);
    if (ImGui::GetContentRegionAvail().x < width) ImGui::NewLine();
}

class MissionPanel final : public Panel {
  public:
    void draw(const Snapshot& s, const ConsoleState& state, Commands& out) override {
        if (!path_set_) {
            path_ = state.mission_path;
            path_set_ = true;
        }
        ImGui::SetNextItemWidth(260.0f);
        ImGui::InputTextWithHint("##path", "mission file (JSON)", &path_);
        locate("mission.path");
        ImGui::SameLine();
        if (ImGui::Button("Open")) open(out);
        locate("mission.open");
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("load the file and replace the mission (the world restarts)");
        ImGui::SameLine();
        ImGui::BeginDisabled(path_.empty());
        if (ImGui::Button("Save")) {
            error_.clear();
            out.save_mission(state.mission, path_);
        }
        locate("mission.save");
        ImGui::EndDisabled();
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip(
                "write the mission as it is now (atomic: a crash never leaves half a file)");

        // A replay's time is its timeline's (ui/timeline_bar.hpp): no run buttons beside it.
        if (!state.replay) run_controls(s, out);

        // Second row: status, time, speed; then the newest message or the divergence.
        ImVec4 colour = as_vec4(ok_colour());
        std::string status = status_name(s.status);
        if (s.status == RunStatus::running && s.paused)
            status = "paused", colour = as_vec4(muted_colour());
        if (s.status == RunStatus::diverged) colour = as_vec4(error_colour());
        ImGui::TextColored(colour, "\u25CF %s", status.c_str());
        ImGui::SameLine();
        char speed[32] = "fastest";
        if (s.rtf > 0.0) std::snprintf(speed, sizeof speed, "x%.3g", s.rtf);
        ImGui::Text("t = %.2f s of %.0f s   step %ld   speed %s (measured x%.2f)   revision %llu",
                    s.t, state.mission.time.end, s.step, speed, s.measured_rtf,
                    static_cast<unsigned long long>(s.revision));
        ImGui::SameLine(0.0f, 18.0f);
        if (s.status == RunStatus::diverged) {
            ImGui::TextColored(as_vec4(error_colour()), "%s",
                               s.divergence.c_str());  // "diverged at t = ..."
        } else if (!error_.empty()) {
            ImGui::TextColored(as_vec4(error_colour()), "%s", error_.c_str());
        } else if (!state.panel_error.empty()) {
            ImGui::TextColored(as_vec4(error_colour()), "%s", state.panel_error.c_str());
        } else if (!state.messages.empty()) {
            const ConsoleMessage& m = state.messages.back();
            ImGui::TextColored(as_vec4(m.ok ? muted_colour() : error_colour()), "%s",
                               m.text.c_str());
        } else {
            ImGui::NewLine();  // nothing beside the status: the strip goes below it
        }
        strip_.draw(s, state, out);
    }

  private:
    void run_controls(const Snapshot& s, Commands& out) {
        same_line_if_fits(320.0f);
        const bool running = s.status == RunStatus::running;
        ImGui::BeginDisabled(!running);
        if (s.paused) {
            if (ImGui::Button("\u25B6 Start", ImVec2(70, 0))) out.submit(command::Start{});
            locate("mission.start");
        } else {
            if (ImGui::Button("\u275A\u275A Pause", ImVec2(70, 0))) out.submit(command::Pause{});
            locate("mission.pause");
        }
        ImGui::SameLine();
        if (ImGui::Button("Step 0.5 s")) out.submit(command::Step{true, 1});
        locate("mission.step_sample");
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("to the next sample (key n)");
        ImGui::SameLine();
        if (ImGui::Button("Step h")) out.submit(command::Step{false, 1});
        locate("mission.step");
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("one integration step (key s)");
        ImGui::EndDisabled();
        ImGui::SameLine();
        if (ImGui::Button("Reset")) out.submit(command::Reset{});
        locate("mission.reset");
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("back to t = 0 with the current mission (key R)");

        same_line_if_fits(300.0f);
        bool fastest = s.rtf == 0.0;
        if (ImGui::Checkbox("fastest", &fastest)) out.submit(command::Speed{fastest ? 0.0 : 1.0});
        ImGui::SameLine();
        ImGui::BeginDisabled(fastest);
        float rtf = fastest ? 1.0f : static_cast<float>(s.rtf);
        if (!speed_active_) speed_ = rtf;
        ImGui::SetNextItemWidth(150.0f);
        ImGui::SliderFloat("real-time factor", &speed_, static_cast<float>(kMinRealTimeFactor),
                           static_cast<float>(kMaxRealTimeFactor), "x%.2g",
                           ImGuiSliderFlags_Logarithmic);
        speed_active_ = ImGui::IsItemActive();
        if (ImGui::IsItemDeactivatedAfterEdit()) out.submit(command::Speed{speed_});
        ImGui::EndDisabled();
    }

    void open(Commands& out) {
        try {
            out.submit(command::ReplaceMission{out.load_mission(path_)});
            error_.clear();
        } catch (const std::exception& e) {  // MissionError, FileRefused
            error_ = "cannot open: " + std::string(e.what());
        }
    }

    std::string path_;
    bool path_set_ = false;
    std::string error_;
    float speed_ = 1.0f;
    bool speed_active_ = false;
    TimelineStrip strip_;
};

}  // namespace

std::unique_ptr<Panel> make_mission_panel() {
    return std::make_unique<MissionPanel>();
}

}  // namespace shoal
