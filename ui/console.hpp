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
#include "sim/mission.hpp"
#include "sim/runner.hpp"
#include "ui/commands.hpp"
#include "ui/layout.hpp"
#include "ui/locate.hpp"

namespace shoal {

// Every history series as columns (one contiguous vector per column, as plots want them),
// pulled from Runner::history a frame at a time. Columns are laid out as Runner::columns:
// a per-follower series holds follower i's component k (x y z theta psi) at 5 i + k.
class HistoryCache {
public:
    // Appends the rows newer than the newest held; starts over after a reset or a new mission.
    void update(const Runner& runner, const Snapshot& snapshot, bool reset);

    std::span<const double> t() const { return t_; }
    std::span<const double> follower(std::string_view series, int i, int k) const;   // throws std::out_of_range
    std::span<const double> leader(int k) const;
    std::span<const double> event_times(int i) const;   // samples at which follower i's trigger fired
    int followers() const { return static_cast<int>(names_.size()); }
    std::size_t size() const { return t_.size(); }

private:
    int offset(std::string_view series) const;
    void clear(const Runner& runner, const Snapshot& snapshot);

    std::vector<std::string> names_;
    std::vector<std::pair<std::string, int>> offsets_;   // series -> first column
    std::vector<double> t_;
    std::vector<std::vector<double>> columns_;
    std::vector<std::vector<double>> events_;
};

struct ConsoleMessage {
    std::string text;
    bool ok = true;
};

// What the console knows beyond the snapshot. Panels read it; only the console writes it.
struct ConsoleState {
    Mission mission;                    // the runner's, or the console's own edit on its way there
    std::uint64_t revision = 0;         // the runner's revision `mission` was last read at
    std::uint64_t mission_serial = 0;   // bumps whenever `mission` changes: panels drop their drafts
    Bounds bounds;                      // calc_mission_bounds(mission)
    std::vector<std::string> warnings;  // theorem_warnings(mission)
    std::string mission_path;           // the file the console was started with
    HistoryCache history;
    std::vector<TriggerEvent> events;   // the last kRecentEvents seconds, for the link flashes
    std::vector<ConsoleMessage> messages;   // outcomes of commands, newest last
};

inline constexpr double kRecentEvents = 10.0;   // s of simulated time

// A console panel: reads a snapshot and the console's state, writes only commands.
class Panel {
public:
    virtual ~Panel() = default;
    virtual void draw(const Snapshot& snapshot, const ConsoleState& state, Commands& commands) = 0;
};

struct ConsoleOptions {
    std::string mission_path;       // shown and used by the mission panel's open/save
    std::optional<PanelId> only;    // draw this panel alone over the whole display
};

class Console {
public:
    Console(Runner& runner, Commands& commands, ConsoleOptions options = {});
    ~Console();
    Console(const Console&) = delete;
    Console& operator=(const Console&) = delete;

    // Draws the console into the current ImGui frame (between ImGui::NewFrame and ImGui::Render).
    void frame();
    const ConsoleState& state() const { return state_; }
    // Where the named widgets were drawn in the last frame (ui/locate.hpp).
    const WidgetLocator& widgets() const { return widgets_; }

private:
    class Sink;
    void refresh();
    void shortcuts();
    void adopt(const Mission& mission);
    void draw_window(const WindowInfo& window, const Rect& rect);

    Runner& runner_;
    Commands& commands_;
    ConsoleOptions options_;
    ConsoleState state_;
    std::unique_ptr<Sink> sink_;
    std::array<std::unique_ptr<Panel>, kPanelCount> panels_;
    std::shared_ptr<const Snapshot> snapshot_;
    WidgetLocator widgets_;
    std::uint64_t expected_revision_ = 0;   // the runner's revision once every edit sent is applied
    std::uint64_t last_event_seq_ = 0;
    bool history_reset_ = false;
};

}  // namespace shoal
