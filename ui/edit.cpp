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
        commands.refused("edit", e.what());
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

namespace {

// A field in the red of a refusal: its frame while drawn (pushed before, popped after).
void push_refused_frame() {
    const ImVec4 red = ImGui::ColorConvertU32ToFloat4(error_colour());
    ImGui::PushStyleColor(ImGuiCol_FrameBg, ImVec4(red.x * 0.45f, red.y * 0.3f, red.z * 0.3f, 1));
    ImGui::PushStyleColor(ImGuiCol_FrameBgHovered,
                          ImVec4(red.x * 0.55f, red.y * 0.35f, red.z * 0.35f, 1));
    ImGui::PushStyleColor(ImGuiCol_Border, red);
    ImGui::PushStyleVar(ImGuiStyleVar_FrameBorderSize, 1.0f);
}
void pop_refused_frame() {
    ImGui::PopStyleVar();
    ImGui::PopStyleColor(3);
}

// The reason beside the field just drawn, and as its tooltip; a named field's reason is
// located as NAME.refusal (ui/locate.hpp).
void reason_beside(const std::string& reason, bool hovered, std::string_view name = {}) {
    if (hovered) ImGui::SetTooltip("%s", reason.c_str());
    ImGui::SameLine();
    error_text(reason);
    if (!name.empty()) locate(std::string(name) + ".refusal");
}

bool escape_pressed() {
    return ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape), false);
}

}  // namespace

std::optional<double> FieldDrafts::drag(const char* label, double value, float speed, double lo,
                                        double hi, const char* format) {
    const ImGuiID id = ImGui::GetID(label);
    auto refused = refused_values_.find(id);
    if (refused != refused_values_.end() && escape_pressed()) {
        refused_values_.erase(refused);
        refused = refused_values_.end();
    }
    const bool red = refused != refused_values_.end();
    double v = active_ == id ? active_value_ : red ? refused->second.value : value;
    // Unbounded fields are not clamped, so a typed "inf" stays infinite (a segment that never
    // ends).
    const bool bounded = lo > -DBL_MAX || hi < DBL_MAX;
    if (red) push_refused_frame();
    ImGui::DragScalar(label, ImGuiDataType_Double, &v, speed, &lo, &hi, format,
                      bounded ? ImGuiSliderFlags_AlwaysClamp : ImGuiSliderFlags_None);
    if (red) pop_refused_frame();
    const bool hovered = ImGui::IsItemHovered();
    const bool deactivated = ImGui::IsItemDeactivated();
    const bool edited = ImGui::IsItemDeactivatedAfterEdit();
    if (ImGui::IsItemActive()) {
        active_ = id;
        active_value_ = v;
    }
    std::optional<double> committed;
    if (deactivated) {
        if (edited && v != value) {
            committed = v;
            committed_ = id, committed_frame_ = ImGui::GetFrameCount();
            committed_value_ = v, committed_is_text_ = false;
        }
        if (edited) refused_values_.erase(id);  // changed: the old refusal no longer applies
        if (active_ == id) active_ = 0;
    }
    if (const auto it = refused_values_.find(id); it != refused_values_.end())
        reason_beside(it->second.reason, hovered);
    return committed;
}

std::optional<std::string> FieldDrafts::expression(const char* label, const std::string& value,
                                                   std::string_view name) {
    const ImGuiID id = ImGui::GetID(label);
    auto it = texts_.find(id);
    if (it != texts_.end() && !it->second.error.empty() && escape_pressed()) {
        texts_.erase(it);
        it = texts_.end();
    }
    std::string text = it != texts_.end() ? it->second.text : value;
    const bool red = it != texts_.end() && !it->second.error.empty();
    if (red) push_refused_frame();
    const bool changed = ImGui::InputText(label, &text);
    if (red) pop_refused_frame();
    if (!name.empty()) locate(name);
    const bool hovered = ImGui::IsItemHovered();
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
            if (it->second.text != value) {
                committed = it->second.text;
                committed_ = id, committed_frame_ = ImGui::GetFrameCount();
                committed_text_ = it->second.text, committed_is_text_ = true;
            }
            texts_.erase(it);
        }
    }
    it = texts_.find(id);
    if (it != texts_.end() && !it->second.error.empty())
        reason_beside(it->second.error, hovered, name);
    return committed;
}

std::optional<Refusal> FieldDrafts::sent(std::optional<Refusal> refusal) {
    const bool taken = refusal && committed_frame_ == ImGui::GetFrameCount();
    if (taken) {
        if (committed_is_text_) {
            texts_[committed_] = Text{committed_text_, refusal->message};
        } else {
            refused_values_[committed_] = Value{committed_value_, refusal->message};
        }
    }
    committed_frame_ = -1;
    return taken ? std::nullopt : refusal;
}

}  // namespace shoal
