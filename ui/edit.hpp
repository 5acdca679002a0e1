// What every editor panel does with the mission: edit a copy, check it with validate_mission
// and send it as one live edit, or show the refusal where the user is typing. Fields commit
// when the user lets go (release of a drag, Enter or focus leaving a text field), so a gesture
// is one edit, and the value being dragged is held here until then.
#pragma once

#include <imgui.h>

#include <array>
#include <cfloat>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "sim/mission/mission.hpp"
#include "sim/mission/mission_names.hpp"
#include "ui/commands.hpp"

namespace shoal {

// A refused edit: validate_mission's message, "JSON path: reason".
struct Refusal {
    std::string message;
};

// Sends `edited` as an EditMission when validate_mission accepts it; otherwise returns the reason.
std::optional<Refusal> send_edit(Commands& commands, const Mission& edited);

// A combo of an enumeration's values in its names table's order, each labelled as the table says
// (Named::label, else the JSON name): true, with `value` set, when the user picks one.
template <class E, std::size_t N>
bool enum_combo(const char* id, E& value, const std::array<Named<E>, N>& table) {
    std::string items;
    int k = 0;
    for (std::size_t i = 0; i < N; ++i) {
        items.append(shown_name(table[i])).push_back('\0');
        if (table[i].value == value) k = static_cast<int>(i);
    }
    if (!ImGui::Combo(id, &k, items.c_str())) return false;
    value = table[static_cast<std::size_t>(k)].value;
    return true;
}

// Red, wrapped text: a refusal or a parse error, right where the edit was made.
void error_text(const std::string& text);

// The fields of one panel and their drafts. A field whose edit is refused keeps what was typed
// or dragged, turns red and shows the reason beside it (and as its tooltip) until the user
// changes it or presses Escape (docs/console.md, "Editing").
class FieldDrafts {
  public:
    // A drag field (double-click or Ctrl+click types a value); the new value once the user lets go.
    std::optional<double> drag(const char* label, double value, float speed, double lo = -DBL_MAX,
                               double hi = DBL_MAX, const char* format = "%.4g");
    // An expression of t (muparser, sim/engine/expression.hpp): the parse error shows under the
    // field as you type; the text is returned when the field is left with a text that parses.
    // `name` names the field for ui/locate.hpp.
    std::optional<std::string> expression(const char* label, const std::string& value,
                                          std::string_view name = {});
    // The outcome of sending what a field of this frame committed: a refusal stays on that field.
    // Returns the refusal no field took (a checkbox's, a choice's) for the panel to show, so that
    // a panel writes `refusal_ = drafts_.sent(send_edit(...))`.
    std::optional<Refusal> sent(std::optional<Refusal> refusal);

  private:
    unsigned int active_ = 0;  // the drag field being dragged or typed into
    double active_value_ = 0;
    struct Text {
        std::string text, error;
    };
    std::map<unsigned int, Text> texts_;  // expression fields being typed, unparsed or refused
    struct Value {
        double value;
        std::string reason;
    };
    std::map<unsigned int, Value> refused_values_;  // drag fields whose value was refused
    // The field that committed in frame `committed_frame_`, and what it committed.
    unsigned int committed_ = 0;
    int committed_frame_ = -1;
    double committed_value_ = 0;
    std::string committed_text_;
    bool committed_is_text_ = false;
};

}  // namespace shoal
