#include "ui/timeline_strip.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "sim/mission/mission_json.hpp"
#include "sim/mission/timeline_json.hpp"
#include "sim/mission/timeline_plan.hpp"
#include "ui/edit.hpp"
#include "ui/locate.hpp"
#include "ui/theme.hpp"

namespace shoal {

namespace {

using nlohmann::json;

constexpr float kMarkRadius = 4.5f;
constexpr std::size_t kTooltipActions = 8;     // a merged mark's tooltip lists this many
constexpr std::size_t kPickerActions = 200;    // and its picker this many
constexpr std::size_t kDescriptionChars = 96;  // of an action's JSON in a tooltip line

// Faults warm, restorations green, changes of plan cool (docs/console.md, "Timeline strip").
ImU32 kind_colour(int kind) {
    switch (static_cast<ActionKind>(kind)) {
        case ActionKind::link_down:
        case ActionKind::links_down:
            return IM_COL32(240, 150, 60, 255);
        case ActionKind::vehicle_lost:
            return IM_COL32(235, 75, 75, 255);
        case ActionKind::link_up:
        case ActionKind::links_up:
        case ActionKind::vehicle_rejoin:
            return IM_COL32(95, 205, 120, 255);
        case ActionKind::formation:
            return IM_COL32(95, 160, 255, 255);
        case ActionKind::channel:
            return IM_COL32(185, 125, 255, 255);
        case ActionKind::gust:
            return IM_COL32(240, 210, 80, 255);
        case ActionKind::gains:
            return IM_COL32(80, 210, 220, 255);
        case ActionKind::topology:
            return IM_COL32(60, 180, 160, 255);
        case ActionKind::edit:
            return IM_COL32(175, 175, 175, 255);
    }
    return IM_COL32(230, 230, 230, 255);
}

std::string kind_name(ActionKind kind) {
    return name_of(kActionKinds, kind);
}

// The action's own keys, compact (without "at" and "action").
std::string keys_text(const TimelineAction& a, int indent) {
    json j = action_json<json>(a);
    j.erase("at");
    return j.dump(indent);
}

std::string describe(const TimelineEntry& e) {
    std::string keys = keys_text(e.action, -1);
    if (keys.size() > kDescriptionChars) keys = keys.substr(0, kDescriptionChars) + "...";
    char head[160];
    if (e.applied) {
        std::snprintf(head, sizeof head, "%s at %.2f s (applied, revision %llu)",
                      e.plan_index ? ("timeline[" + std::to_string(*e.plan_index) + "]").c_str()
                                   : "edit received",
                      e.applied_t, static_cast<unsigned long long>(e.revision));
    } else {
        std::snprintf(head, sizeof head, "timeline[%zu] at %.2f s (planned)",
                      e.plan_index.value_or(0), e.action.at);
    }
    return std::string(head) + "  " + keys;
}

// A new action's JSON: its kind's keys with values that fit the mission, to be changed.
json template_for(ActionKind kind, const Mission& m) {
    json j = {{"action", kind_name(kind)}};
    switch (kind) {
        case ActionKind::link_down:
        case ActionKind::link_up:
            j["to"] = 1;
            j["from"] = 0;
            break;
        case ActionKind::links_down:
        case ActionKind::links_up:
        case ActionKind::vehicle_lost:
        case ActionKind::vehicle_rejoin:
            j["followers"] = {1};
            break;
        case ActionKind::formation:
            j["pattern"] = {{"pattern", "line"}, {"spacing", 10}};
            j["transition"] = 20;
            break;
        case ActionKind::channel:
            j["channel"] = {{"loss", m.channel.loss}};
            break;
        case ActionKind::gust:
            j["dof"] = "u";
            j["expression"] = "5";
            j["duration"] = 10;
            break;
        case ActionKind::gains:
            j["gains"] = {{"controller", {{"rho1", m.controller.rho1}}}};
            break;
        case ActionKind::topology:
            j["topology"] = mission_to_json(m).at("topology");
            break;
        case ActionKind::edit:
            j["patch"] = json::object();
            break;
    }
    return j;
}

// As DELETE refuses it: the planned action `index` has taken effect since the editor opened.
std::optional<std::string> taken_effect(const ConsoleState& state, std::size_t index) {
    for (const TimelineEntry& e : state.timeline) {
        if (e.plan_index == index && e.applied) {
            char text[160];
            std::snprintf(text, sizeof text,
                          "timeline[%zu] took effect at t = %.2f s; only a planned action can be "
                          "changed or taken back",
                          index, e.applied_t);
            return text;
        }
    }
    if (index >= state.mission.timeline.size()) return "this action is no longer in the timeline";
    return std::nullopt;
}

}  // namespace

void TimelineStrip::draw(const Snapshot& s, const ConsoleState& state, Commands& out) {
    const bool live = !state.replay;
    ImGui::BeginDisabled(!live);
    if (ImGui::Button("+ action at now")) open_new(s, state);
    locate("strip.add");
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
        ImGui::SetTooltip("plan an action of the kind picked at the run's time (t = %.2f s)", s.t);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(120.0f);
    const std::string current = kind_name(static_cast<ActionKind>(kind_));
    if (ImGui::BeginCombo("##kind", current.c_str())) {
        for (const auto& k : kActionKinds) {
            if (ImGui::Selectable(std::string(k.name).c_str(), int(k.value) == kind_))
                kind_ = int(k.value);
        }
        ImGui::EndCombo();
    }
    locate("strip.kind");
    ImGui::EndDisabled();
    ImGui::SameLine();
    draw_track(s, state);
    draw_picker(state);
    draw_editor(s, state, out);
}

void TimelineStrip::draw_track(const Snapshot& s, const ConsoleState& state) {
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float width = std::max(ImGui::GetContentRegionAvail().x, 40.0f);
    ImGui::InvisibleButton("##strip", ImVec2(width, kStripHeight));
    const bool hovered = ImGui::IsItemHovered();
    const bool clicked = ImGui::IsItemClicked(ImGuiMouseButton_Left);
    const Rect track{origin, {origin.x + width, origin.y + kStripHeight}};
    locate("strip.track", track);

    ImDrawList* dl = ImGui::GetWindowDrawList();
    dl->AddRectFilled(track.min, track.max, ImGui::GetColorU32(ImGuiCol_FrameBg), 3.0f);
    const float mid = origin.y + kStripHeight * 0.5f;
    // The marks keep clear of the ends by a radius, so that one at t = 0 is whole.
    const StripScale scale{0.0, std::max(state.mission.time.end, 1e-9),
                           track.min.x + kMarkRadius + 2, track.max.x - kMarkRadius - 2};
    dl->AddLine({scale.x0, mid}, {scale.x1, mid}, muted_colour(), 1.0f);

    std::vector<MarkItem> items;
    items.reserve(state.timeline.size());
    for (std::size_t k = 0; k < state.timeline.size(); ++k) {
        const TimelineEntry& e = state.timeline[k];
        items.push_back(
            {e.applied ? e.applied_t : e.action.at, int(e.action.action), e.applied, k});
    }
    marks_ = cluster_marks(std::move(items), scale, kStripMarkGap);
    for (std::size_t k = 0; k < marks_.size(); ++k) {
        const StripMark& m = marks_[k];
        const ImU32 colour = m.kind >= 0 ? kind_colour(m.kind) : IM_COL32(235, 235, 235, 255);
        // A dot, or a bar over a long run of actions.
        const ImVec2 lo{m.x_min - kMarkRadius, mid - kMarkRadius};
        const ImVec2 hi{m.x_max + kMarkRadius, mid + kMarkRadius};
        if (m.fill != MarkFill::hollow) dl->AddRectFilled(lo, hi, colour, kMarkRadius);
        dl->AddRect(lo, hi, colour, kMarkRadius, 0, 1.6f);
        if (m.fill == MarkFill::mixed) {
            dl->AddRect({lo.x - 2, lo.y - 2}, {hi.x + 2, hi.y + 2}, colour, kMarkRadius + 2, 0,
                        1.0f);
        }
        // The count beside it where it fits before the next mark (else the tooltip says it).
        if (m.entries.size() > 1) {
            const std::string count = std::to_string(m.entries.size());
            const float room = k + 1 < marks_.size() ? marks_[k + 1].x_min - hi.x - kMarkRadius
                                                     : track.max.x - hi.x;
            if (ImGui::CalcTextSize(count.c_str()).x + 2 <= room)
                dl->AddText({hi.x + 1, origin.y - 1}, colour, count.c_str());
        }
        locate("strip.mark[" + std::to_string(k) + "]",
               Rect{{lo.x, track.min.y}, {hi.x, track.max.y}});
    }
    // The run's time.
    const float now = scale.x(s.t);
    dl->AddLine({now, track.min.y}, {now, track.max.y}, leader_colour(), 2.0f);
    locate("strip.now", Rect{{now - 1, track.min.y}, {now + 1, track.max.y}});

    if (!hovered) return;
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    const int at = mark_at(marks_, mouse.x, kMarkRadius + 2.0f);
    if (at < 0) {
        ImGui::SetTooltip("t = %.1f s", scale.t(mouse.x));
        return;
    }
    const StripMark& m = marks_[std::size_t(at)];
    ImGui::BeginTooltip();
    if (m.entries.size() > 1) ImGui::Text("%zu actions (click to pick one)", m.entries.size());
    for (std::size_t k = 0; k < std::min(m.entries.size(), kTooltipActions); ++k)
        ImGui::TextUnformatted(describe(state.timeline[m.entries[k]]).c_str());
    if (m.entries.size() > kTooltipActions)
        ImGui::TextDisabled("and %zu more", m.entries.size() - kTooltipActions);
    ImGui::EndTooltip();
    if (clicked) {
        if (m.entries.size() == 1) {
            open_entry(state, m.entries[0]);
        } else {
            picked_ = m.entries;
            open_picker_ = true;
        }
    }
}

void TimelineStrip::open_entry(const ConsoleState& state, std::size_t entry) {
    const TimelineEntry& e = state.timeline[entry];
    editor_ = Editor{};
    editor_.entry = entry;
    editor_.read_only = e.applied || !e.plan_index;
    if (!editor_.read_only) editor_.plan_index = e.plan_index;
    editor_.at = e.action.at;
    editor_.text = keys_text(e.action, 2);
    char title[160];
    if (e.applied) {
        std::snprintf(title, sizeof title, "%s, applied at t = %.2f s: read-only",
                      e.plan_index ? ("timeline[" + std::to_string(*e.plan_index) + "]").c_str()
                                   : "an edit received",
                      e.applied_t);
    } else {
        std::snprintf(title, sizeof title, "timeline[%zu], planned", e.plan_index.value_or(0));
    }
    editor_.title = title;
    open_editor_ = true;
}

void TimelineStrip::open_new(const Snapshot& s, const ConsoleState& state) {
    editor_ = Editor{};
    editor_.at = s.t;
    editor_.at_now = true;
    editor_.text = template_for(static_cast<ActionKind>(kind_), state.mission).dump(2);
    editor_.title = "a new action";
    open_editor_ = true;
}

void TimelineStrip::draw_picker(const ConsoleState& state) {
    if (open_picker_) ImGui::OpenPopup("##strip_picker");
    open_picker_ = false;
    if (!ImGui::BeginPopup("##strip_picker")) return;
    for (std::size_t k = 0; k < std::min(picked_.size(), kPickerActions); ++k) {
        const std::size_t entry = picked_[k];
        if (entry >= state.timeline.size()) continue;
        ImGui::PushID(int(k));
        if (ImGui::Selectable(describe(state.timeline[entry]).c_str())) {
            open_entry(state, entry);
            ImGui::CloseCurrentPopup();
        }
        locate("strip.pick[" + std::to_string(k) + "]");
        ImGui::PopID();
    }
    if (picked_.size() > kPickerActions)
        ImGui::TextDisabled("and %zu more", picked_.size() - kPickerActions);
    ImGui::EndPopup();
}

void TimelineStrip::draw_editor(const Snapshot& s, const ConsoleState& state, Commands& out) {
    if (open_editor_) ImGui::OpenPopup("##strip_editor");
    open_editor_ = false;
    if (!ImGui::BeginPopup("##strip_editor")) return;
    ImGui::TextUnformatted(editor_.title.c_str());
    ImGui::BeginDisabled(editor_.read_only);
    ImGui::SetNextItemWidth(140.0f);
    if (editor_.at_now) editor_.at = s.t;
    ImGui::InputDouble("at (s)", &editor_.at, 0.0, 0.0, "%.2f");
    if (ImGui::IsItemEdited()) editor_.at_now = false;
    locate("strip.editor.at");
    ImGui::EndDisabled();
    const ImGuiInputTextFlags flags = editor_.read_only ? ImGuiInputTextFlags_ReadOnly : 0;
    ImGui::InputTextMultiline("##action", &editor_.text, ImVec2(460.0f, 150.0f), flags);
    locate("strip.editor.json");
    if (!editor_.error.empty()) {
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 460.0f);
        error_text(editor_.error);
        locate("strip.editor.refusal");
        ImGui::PopTextWrapPos();
    }
    if (!editor_.read_only) {
        if (ImGui::Button(editor_.plan_index ? "Apply" : "Plan")) apply(s, state, out);
        locate("strip.editor.apply");
        if (editor_.plan_index) {
            ImGui::SameLine();
            if (ImGui::Button("Take back")) take_back(state, out);
            locate("strip.editor.delete");
        }
        ImGui::SameLine();
    }
    if (ImGui::Button("Close")) ImGui::CloseCurrentPopup();
    locate("strip.editor.close");
    ImGui::EndPopup();
}

// As POST /api/v1/mission/timeline: read as a planned action, refused when its time has
// passed, planned after the actions at or before its time; a planned action edited is taken
// back in the same live edit.
void TimelineStrip::apply(const Snapshot& s, const ConsoleState& state, Commands& out) {
    try {
        json j = json::parse(editor_.text);
        if (!j.is_object()) {
            editor_.error = "the action is a JSON object: {\"action\": KIND, ...}";
            return;
        }
        j["at"] = editor_.at_now ? s.t : editor_.at;
        const TimelineAction action = read_timeline_action(j, "");
        if (const auto why = planned_too_late(action, s.t)) {
            editor_.error = "at: " + *why;
            return;
        }
        Mission m = state.mission;
        if (editor_.plan_index) {
            if (const auto why = taken_effect(state, *editor_.plan_index)) {
                editor_.error = *why;
                return;
            }
            m.timeline.erase(m.timeline.begin() + std::ptrdiff_t(*editor_.plan_index));
        }
        plan_action(m.timeline, action);
        if (const auto refusal = send_edit(out, m)) {
            editor_.error = refusal->message;
            return;
        }
        ImGui::CloseCurrentPopup();
    } catch (const json::exception& e) {
        editor_.error = std::string("not JSON: ") + e.what();
    } catch (const MissionError& e) {
        editor_.error = e.what();
    }
}

// As DELETE /api/v1/mission/timeline/{index}: only a planned action that has not taken effect.
void TimelineStrip::take_back(const ConsoleState& state, Commands& out) {
    Mission m = state.mission;
    const std::size_t index = *editor_.plan_index;
    if (const auto why = taken_effect(state, index)) {
        editor_.error = *why;
        return;
    }
    m.timeline.erase(m.timeline.begin() + std::ptrdiff_t(index));
    if (const auto refusal = send_edit(out, m)) {
        editor_.error = refusal->message;
        return;
    }
    ImGui::CloseCurrentPopup();
}

}  // namespace shoal
