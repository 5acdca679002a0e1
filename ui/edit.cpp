#include "ui/edit.hpp"

#include <imgui_stdlib.h>

#include <stdexcept>

#include "sim/engine/expression.hpp"
#include "sim/mission/mission_json.hpp"
#include "ui/locate.hpp"
#include "ui/theme.hpp"

namespace shoal {

std::optional<Refusal> send_edit(Commands& commands, const Mission& edited) {
    try {
        validate_mission(edited);
    } catch (const MissionError& e) {
        return Refusal{e.what()};
    }
    commands.submit(command::EditMission{edited, std::nullopt});
    return std::nullopt;
}

void error_text(const std::string& text) {
    ImGui::PushStyleColor(ImGuiCol_Text, error_colour());
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextUnformatted(text.c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopStyleColor();
}

std::optional<double> FieldDrafts::drag(const char* label, double value, float speed, double lo,
                                        double hi, const char* format) {
    const ImGuiID id = ImGui::GetID(label);
    double v = active_ == id ? active_value_ : value;
    // Unbounded fields are not clamped, so a typed "inf" stays infinite (a segment that never
    // ends).
    const bool bounded = lo > -DBL_MAX || hi < DBL_MAX;
    ImGui::DragScalar(label, ImGuiDataType_Double, &v, speed, &lo, &hi, format,
                      bounded ? ImGuiSliderFlags_AlwaysClamp : ImGuiSliderFlags_None);
    if (ImGui::IsItemActive()) {
        active_ = id;
        active_value_ = v;
    }
    std::optional<double> committed;
    if (ImGui::IsItemDeactivated()) {
        if (ImGui::IsItemDeactivatedAfterEdit() && v != value) committed = v;
        if (active_ == id) active_ = 0;
    }
    return committed;
}

std::optional<std::string> FieldDrafts::expression(const char* label, const std::string& value,
                                                   std::string_view name) {
    const ImGuiID id = ImGui::GetID(label);
    auto it = texts_.find(id);
    std::string text = it != texts_.end() ? it->second.text : value;
    const bool changed = ImGui::InputText(label, &text);
    if (!name.empty()) locate(name);
    if (changed) {
        Text& draft = texts_[id];
        draft.text = text;
        draft.error.clear();
        try {
            const TimeExpression parsed(text);
        } catch (const std::invalid_argument& e) {
            draft.error = e.what();
        }
    }
    std::optional<std::string> committed;
    if (ImGui::IsItemDeactivated()) {
        it = texts_.find(id);
        if (it != texts_.end() && it->second.error.empty()) {
            if (it->second.text != value) committed = it->second.text;
            texts_.erase(it);
        }
    }
    it = texts_.find(id);
    if (it != texts_.end() && !it->second.error.empty()) error_text(it->second.error);
    return committed;
}

}  // namespace shoal
