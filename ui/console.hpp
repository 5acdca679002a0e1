// The mission console: every panel of ui/panels/, laid out by ui/layout.hpp, drawn into the
// current ImGui frame by Console::frame. The same object serves the GLFW window, the OSMesa
// off-screen renderer and the tests; it reads the runner (snapshots, history, events, mission)
// and writes only through a Commands sink.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "control/bounds.hpp"
#include "sim/live/compare_slot.hpp"
#include "sim/live/runner.hpp"
#include "sim/live/timeline.hpp"
#include "sim/mission/mission.hpp"
#include "ui/commands.hpp"
#include "ui/history.hpp"
#include "ui/layout.hpp"
#include "ui/locate.hpp"
#include "ui/selection.hpp"

namespace shoal {

struct ConsoleMessage {
    std::string text;
    bool ok = true;
};

// What the console knows beyond the snapshot. Panels read it; only the console writes it.
struct ConsoleState {
    Mission mission;                   // the runner's, or the console's own edit on its way there
    std::uint64_t revision = 0;        // the runner's revision `mission` was last read at
    std::uint64_t mission_serial = 0;  // bumps whenever `mission` changes: panels drop their drafts
    Bounds bounds;                     // calc_mission_bounds(mission), or the run's (large fleets)
    bool bounds_from_run = false;      // `bounds` are the run's: the console's edit is not in them
    std::vector<std::string> warnings;  // theorem_warnings(mission)
    std::string mission_path;           // the file the console was started with
    // A recording played back: its timeline drives time, so the run's buttons and keys are gone.
    bool replay = false;
    HistoryCache history;
    // The scenario timeline's planned actions and the edits received (RunSource::timeline()),
    // read again whenever the runner's revision changes (every action applied makes one).
    std::vector<TimelineEntry> timeline;
    std::shared_ptr<const RunOverlay> compare;  // the run the plots compare with, or none
    std::vector<TriggerEvent> events;      // the last kRecentEvents seconds, for the link flashes
    std::vector<ConsoleMessage> messages;  // outcomes of commands, newest last
    std::string panel_error;               // the newest exception a panel threw while drawing
    std::uint64_t panel_errors = 0;        // how many frames' panels threw so far
    // The followers picked out of the fleet: view state that any panel may change.
    mutable Selection selection;
};

// Fleets up to this size get their theorem bounds from the console (dense eigenvalues of the
// Laplacian at every edit); larger ones show the run's.
inline constexpr int kConsoleBoundsFollowers = 200;

inline constexpr double kRecentEvents = 10.0;  // s of simulated time

// A console panel: reads a snapshot and the console's state, writes only commands.
class Panel {
  public:
    virtual ~Panel() = default;
    virtual void draw(const Snapshot& snapshot, const ConsoleState& state, Commands& commands) = 0;
};

struct ConsoleOptions {
    std::string mission_path;     // shown and used by the mission panel's open/save
    std::optional<PanelId> only;  // draw this panel alone over the whole display
    // A recording played back: its timeline bar along the bottom (ui/timeline_bar.hpp). Not
    // owned; outlives the console.
    Timeline* timeline = nullptr;
    // The run the plots compare with: loaded and cleared from the plots panel. Not owned;
    // outlives the console. None: the panel offers no comparison.
    CompareSlot* compare = nullptr;
};

class Console {
  public:
    Console(RunSource& runner, Commands& commands, ConsoleOptions options = {});
    ~Console();
    Console(const Console&) = delete;
    Console& operator=(const Console&) = delete;

    // Draws the console into the current ImGui frame (between ImGui::NewFrame and ImGui::Render).
    void frame();
    const ConsoleState& state() const { return state_; }
    // The simulated time of the snapshot the last frame drew (0 before the first).
    double shown_time() const;
    // Where the named widgets were drawn in the last frame (ui/locate.hpp).
    const WidgetLocator& widgets() const { return widgets_; }

  private:
    class Sink;
    void refresh();
    void shortcuts();
    void adopt(const Mission& mission);
    void draw_window(const WindowInfo& window, const Rect& rect);
    void draw_panel(PanelId id);

    RunSource& runner_;
    Commands& commands_;
    ConsoleOptions options_;
    ConsoleState state_;
    std::unique_ptr<Sink> sink_;
    std::array<std::unique_ptr<Panel>, kPanelCount> panels_;
    std::shared_ptr<const Snapshot> snapshot_;
    WidgetLocator widgets_;
    std::uint64_t expected_revision_ = 0;  // the runner's revision once every edit sent is applied
    std::uint64_t last_event_seq_ = 0;
    std::optional<std::uint64_t> timeline_revision_;  // state_.timeline was read at
    double timeline_t_ = 0.0;                         // the run's time at the last frame
    bool history_reset_ = false;
};

}  // namespace shoal
