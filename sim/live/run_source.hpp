// A run as its readers see it: the snapshots they are published, the mission, the history of
// the plotted series and the trigger events, and the commands they send. The live Runner is one
// (sim/live/runner.hpp); a recording played back (record/playback.hpp) is another, so the
// console and the HTTP API show either without knowing which.
#pragma once

#include <chrono>
#include <cstdint>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/engine/world.hpp"
#include "sim/live/command.hpp"
#include "sim/live/sample_series.hpp"
#include "sim/mission/mission.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {

// Trigger events kept for the event stream (GET /events); older ones are dropped.
inline constexpr std::size_t kMaxEventsKept = 100'000;
// The history's memory: fewer rows than RunnerOptions::history_length are kept when a row is
// big (a large fleet), never fewer than two.
inline constexpr std::size_t kMaxHistoryBytes = std::size_t{512} << 20;

// What every reader sees; never changes once published.
struct Snapshot {
    std::uint64_t revision = 0;  // mission revision: bumps at every accepted edit
    std::uint64_t sequence = 0;  // bumps at every publish
    std::string mission_name;
    double t = 0;
    long step = 0;
    RunStatus status = RunStatus::running;
    std::string divergence;
    bool paused = true;
    double rtf = 1.0;         // requested real-time factor; 0 = as fast as possible
    double measured_rtf = 0;  // simulated / wall seconds over the last second
    std::vector<std::string> names;
    LeaderState leader;
    Mat5X eta, v, p_hat, v_hat, d_hat, d_true, U, U_event, formation_error;
    Mat5X offsets;  // the formation offsets in force
    std::vector<long> events;
    long samples = 0;
    std::shared_ptr<const RunMetrics> metrics;  // the run's report so far
};

// The snapshot as a frame of the sample series (the series with a `state` name read from it).
SeriesFrame snapshot_frame(const Snapshot& s);

// A trigger event, for the event stream.
struct TriggerEvent {
    std::uint64_t seq = 0;
    double t = 0;
    int follower = 0;
};

// One sample of the plotted series, kept in bounded ring buffers.
struct HistoryRow {
    double t = 0;
    std::vector<double> values;  // laid out as History::columns()
};

// The history row of a sample: every history series of sim/live/sample_series.hpp, in table order,
// read with the offsets in force. The one layout of HistoryRow::values as stored.
HistoryRow history_row(const SampleRecord& r, const Mat5X& offsets);
// The column names of one history series in a row of followers `names` (all, or only those of
// `followers`, 0-based, in that order); throws std::out_of_range for an unknown series.
std::vector<std::string> history_columns(const std::string& series,
                                         const std::vector<std::string>& names,
                                         const std::vector<int>* followers);
// The values of a stored row (history_row, n followers) that a request wants: the named series
// (all when empty) and followers (all when null). Throws std::out_of_range for an unknown series.
class HistorySelection {
  public:
    HistorySelection(const std::vector<std::string>& series, Eigen::Index n,
                     const std::vector<int>* followers);
    HistoryRow operator()(const HistoryRow& stored) const;

  private:
    std::vector<std::pair<Eigen::Index, Eigen::Index>> ranges_;  // (offset, width) in a row
};

// One entry of a run's scenario timeline (docs/missions.md, "Timeline"): a planned action, or
// a live edit the run received (which a saved session replays as an `edit` action).
struct TimelineEntry {
    TimelineAction action;
    std::optional<std::size_t> plan_index;  // its place in mission().timeline; none: an edit
    bool applied = false;
    double applied_t = 0.0;      // when it took effect, s
    std::uint64_t revision = 0;  // the mission revision it made
};

// A run as its readers see it: snapshots, the mission, the history, trigger events, and
// commands. The live Runner is one; a recording played back (record/playback.hpp) is another,
// so the console and the HTTP API show either without knowing which.
class RunSource {
  public:
    virtual ~RunSource() = default;

    // Applied between two steps (or two samples played); the future resolves then.
    virtual std::future<CommandResult> submit(Command c) = 0;
    CommandResult run_command(Command c) { return submit(std::move(c)).get(); }

    virtual std::shared_ptr<const Snapshot> snapshot() const = 0;
    virtual Mission mission() const = 0;
    virtual std::uint64_t revision() const = 0;
    // The timeline's planned actions and the live edits received, in the order they act.
    virtual std::vector<TimelineEntry> timeline() const { return {}; }
    // The session so far as a mission: the mission it started from, its timeline holding the
    // planned actions and every live edit received, so that running it gives the session's
    // bits. A recording played back is its first mission.
    virtual Mission session_mission() const { return mission(); }

    // The history's series (sim/live/sample_series.hpp) and their column layout in
    // HistoryRow::values, for every follower or only those of `followers` (0-based, in that order).
    static const std::vector<std::string>& series_names();  // e.g. "formation_error", "d_hat"
    virtual std::vector<std::string> columns(
        const std::string& series,
        const std::vector<int>* followers = nullptr) const = 0;  // "AUV1_x", ...
    // Rows with t > since for the named series (all when empty) and followers (all when null);
    // throws std::out_of_range for an unknown series name.
    virtual std::vector<HistoryRow> history(const std::vector<std::string>& series, double since,
                                            const std::vector<int>* followers = nullptr) const = 0;

    // Trigger events with seq > after (at most `limit`), oldest first.
    virtual std::vector<TriggerEvent> events_since(std::uint64_t after,
                                                   std::size_t limit = 10000) const = 0;
    // The seq of the newest trigger event so far (0 before the first); it keeps growing across
    // resets, so "events after this" never repeats an old one.
    virtual std::uint64_t newest_event_seq() const = 0;

    // Blocks until a snapshot newer than `sequence` is published or the timeout passes.
    virtual std::shared_ptr<const Snapshot> wait_snapshot(
        std::uint64_t sequence, std::chrono::milliseconds timeout) const = 0;
};

}  // namespace shoal
