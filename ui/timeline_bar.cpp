#include "ui/timeline_bar.hpp"

#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "ui/locate.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

// The marks drawn over the slider's frame: a tick per revision, its label when hovered.
void draw_marks(const Timeline& timeline, const Rect& slider) {
    const double span = timeline.end() - timeline.start();
    if (!(span > 0)) return;
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    int k = 0;
    for (const TimelineMark& m : timeline.marks()) {
        const float x =
            slider.min.x + static_cast<float>((m.t - timeline.start()) / span) * slider.width();
        draw->AddTriangleFilled({x - 5, slider.min.y - 1}, {x + 5, slider.min.y - 1},
                                {x, slider.min.y + 7}, flash_colour());
        draw->AddLine({x, slider.min.y}, {x, slider.max.y}, flash_colour(), 2.0f);
        locate("timeline.mark[" + std::to_string(k++) + "]",
               Rect{{x - 5, slider.min.y}, {x + 5, slider.max.y}});
        if (std::abs(mouse.x - x) <= 5 && mouse.y >= slider.min.y && mouse.y <= slider.max.y) {
            ImGui::SetTooltip("%s", m.label.c_str());
        }
    }
}

}  // namespace

void draw_timeline_bar(Timeline& timeline, const Snapshot& snapshot, Commands& commands,
                       const Rect& rect) {
    ImGui::SetNextWindowPos(rect.min);
    ImGui::SetNextWindowSize(ImVec2(rect.width(), rect.height()));
    constexpr ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                       ImGuiWindowFlags_NoSavedSettings |
                                       ImGuiWindowFlags_NoBringToFrontOnFocus;
    if (ImGui::Begin("###timeline", nullptr, flags)) {
        if (ImGui::Button("<")) timeline.step(-1);
        locate("timeline.back");
        ImGui::SameLine();
        if (ImGui::Button(snapshot.paused ? "Play" : "Pause", ImVec2(56, 0))) {
            if (snapshot.paused) {
                commands.submit(command::Start{});
            } else {
                commands.submit(command::Pause{});
            }
        }
        locate("timeline.play");
        ImGui::SameLine();
        if (ImGui::Button(">")) timeline.step(1);
        locate("timeline.forward");
        ImGui::SameLine();
        char speed[32];
        std::snprintf(speed, sizeof speed, "x %g", snapshot.rtf);
        ImGui::SetNextItemWidth(80);
        if (ImGui::BeginCombo("##speed", speed)) {
            for (const double s : kPlaybackSpeeds) {
                std::snprintf(speed, sizeof speed, "x %g", s);
                if (ImGui::Selectable(speed, s == snapshot.rtf)) commands.submit(command::Speed{s});
            }
            ImGui::EndCombo();
        }
        locate("timeline.speed");
        ImGui::SameLine();
        ImGui::Text("t = %8.2f s  sample %zu of %zu", timeline.cursor(),
                    timeline.cursor_sample() + 1, timeline.samples());
        ImGui::SameLine();
        // Dragged in session seconds; each change seeks (an indexed read of one sample).
        float at = static_cast<float>(timeline.cursor());
        ImGui::SetNextItemWidth(-1);
        if (ImGui::SliderFloat("##cursor", &at, static_cast<float>(timeline.start()),
                               static_cast<float>(timeline.end()), "%.1f s")) {
            timeline.seek(at);
        }
        const Rect slider{ImGui::GetItemRectMin(), ImGui::GetItemRectMax()};
        locate("timeline.slider");
        draw_marks(timeline, slider);
    }
    ImGui::End();
}

}  // namespace shoal
