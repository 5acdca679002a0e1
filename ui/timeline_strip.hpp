// The scenario timeline strip under the mission bar (docs/console.md, "Timeline strip"): the
// planned and the applied actions as marks over the mission's time (hollow: planned; filled:
// applied; coloured by kind; marks a few pixels apart merged into one with a count), the run's
// time as a cursor, the actions of a mark as its tooltip. Clicking a mark opens its editor: a
// planned action's time and JSON, applied as one live edit that takes it back and plans the new
// one (the rule of POST and DELETE /api/v1/mission/timeline, sim/mission/timeline_plan.hpp),
// checked by validate_mission, a refusal shown in red under the text as typed; an applied one is
// shown read-only. "+ action at now" opens the editor on a new action of the kind picked.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ui/console.hpp"
#include "ui/timeline_marks.hpp"

namespace shoal {

// Marks closer than this are one mark, px.
inline constexpr float kStripMarkGap = 6.0f;
inline constexpr float kStripHeight = 22.0f;

class TimelineStrip {
  public:
    void draw(const Snapshot& snapshot, const ConsoleState& state, Commands& out);

  private:
    struct Editor {
        std::optional<std::size_t> entry;       // in state.timeline; none: a new action
        std::optional<std::size_t> plan_index;  // the planned action it replaces
        bool read_only = false;
        std::string title;
        double at = 0.0;
        // A new action keeps to the run's time until its time is typed, so that planning one
        // "at now" in a running mission is not refused for the second spent filling it in.
        bool at_now = false;
        std::string text;  // the action's JSON, without "at"
        std::string error;
    };
    void draw_track(const Snapshot& snapshot, const ConsoleState& state);
    void open_entry(const ConsoleState& state, std::size_t entry);
    void open_new(const Snapshot& snapshot, const ConsoleState& state);
    void draw_picker(const ConsoleState& state);
    void draw_editor(const Snapshot& snapshot, const ConsoleState& state, Commands& out);
    void apply(const Snapshot& snapshot, const ConsoleState& state, Commands& out);
    void take_back(const ConsoleState& state, Commands& out);

    std::vector<StripMark> marks_;
    std::vector<std::size_t> picked_;  // a merged mark's entries, to choose one from
    Editor editor_;
    bool open_editor_ = false, open_picker_ = false;  // open the popup this frame
    int kind_ = 0;                                    // the new action's kind (ActionKind)
};

}  // namespace shoal
