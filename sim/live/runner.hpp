// The live simulation: one thread owns the world and steps it, paced (a real-time factor) or
// as fast as possible; readers get immutable snapshots (a pointer swap, never a lock on the
// world); edits and controls arrive as commands, applied between two steps, all-or-nothing.
// Borrowed from MuJoCo's `simulate` (physics thread, published state, pacing apart).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "sim/engine/world.hpp"
#include "sim/live/run_observer.hpp"
#include "sim/live/sample_series.hpp"
#include "sim/mission/mission.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {

// The real-time factors a runner takes: 0 (as fast as possible) or one in this range, the same
// for the API, the command line and the console, so that all three refuse the same values.
inline constexpr double kMinRealTimeFactor = 0.1;
inline constexpr double kMaxRealTimeFactor = 1000.0;
// The most integration steps one Step command takes (the simulation thread is busy meanwhile).
inline constexpr long kMaxStepsPerCommand = 10'000'000;
// Trigger events kept for the event stream (GET /events); older ones are dropped.
inline constexpr std::size_t kMaxEventsKept = 100'000;
// The history's memory: fewer rows than RunnerOptions::history_length are kept when a row is
// big (a large fleet), never fewer than two.
inline constexpr std::size_t kMaxHistoryBytes = std::size_t{512} << 20;

bool valid_real_time_factor(double rtf);
// "0 (as fast as possible) or in [0.1, 1000]", for messages.
std::string real_time_factor_range();

// Real-time pacing, apart from the physics: how many steps are due after `wall` seconds of
// running at real-time factor `rtf` (0 = as fast as possible: no limit).
class Pacer {
  public:
    void reset(double sim_time, std::chrono::steady_clock::time_point wall);
    void set_rtf(double rtf, double sim_time, std::chrono::steady_clock::time_point wall);
    double rtf() const { return rtf_; }
    // Steps due so that simulated time keeps up with rtf x wall time (capped at max_steps).
    long steps_due(double sim_time, double h, std::chrono::steady_clock::time_point wall,
                   long max_steps) const;

  private:
    double rtf_ = 1.0;
    double sim_origin_ = 0.0;
    std::chrono::steady_clock::time_point wall_origin_{};
};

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

struct RunnerOptions {
    std::size_t history_length =
        4000;  // samples kept (4000 x T = 2000 s at T = 0.5), within kMaxHistoryBytes
    long publish_every = 10;  // steps between snapshots when running fast
    double rtf = 1.0;         // valid_real_time_factor, else the Runner throws
    bool start_paused = true;
    // Called on the simulation thread with the first mission and every accepted one (edit or
    // replacement) and its revision, before the command is answered: an edit a client has been
    // told about is already on disk (app/serve.cpp's autosave). A throw does not refuse the
    // edit (the run has it); its message is added to the answer's.
    std::function<void(const Mission&, std::uint64_t revision)> persist;
    int threads = 1;  // the world's parallel stages (same bits for any count)
    // Told of every mission change and step, from the simulation thread (a recorder); not owned,
    // must outlive the Runner.
    RunObserver* observer = nullptr;
};

// Why the runner refused a command; the web layer maps each kind to its HTTP status, the
// console to its message colour. The runner names no routes and knows no status codes.
enum class RefusalKind {
    none,      // accepted
    invalid,   // a value out of range, or an edited mission that does not validate (`path` says
               // where)
    stale,     // the command named a mission revision that is gone
    conflict,  // the run's state forbids it (a step after the run finished or diverged)
    stopped,   // the runner is shutting down
    failed,    // it could not be carried out (a save that hit an I/O error)
};

// The result of a command: accepted, or refused with its kind and reason.
struct CommandResult {
    RefusalKind refusal = RefusalKind::none;
    std::string path;  // JSON path of the offending field, when any
    std::string message;
    std::uint64_t revision = 0;  // mission revision after the command
    bool ok() const { return refusal == RefusalKind::none; }
};

namespace command {
struct Start {};
struct Pause {};
struct Step {
    bool sample = false;  // false: one integration step; true: up to the next sample
    long count = 1;
};
struct Reset {};
struct Speed {
    double rtf = 1.0;  // 0: as fast as possible
};
struct ReplaceMission {  // new mission, world reset
    Mission mission;
    std::optional<std::uint64_t> if_revision =
        std::nullopt;  // refused as stale unless the revision is still this
};
struct EditMission {  // live edit: validated, applied between two steps, world kept
    Mission mission;
    std::optional<std::uint64_t> if_revision;  // refused as stale unless the revision is still this
};
}  // namespace command

using Command = std::variant<command::Start, command::Pause, command::Step, command::Reset,
                             command::Speed, command::ReplaceMission, command::EditMission>;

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

class Runner final : public RunSource {
  public:
    // Throws MissionError for an invalid mission, std::invalid_argument for an invalid rtf.
    Runner(const Mission& mission, RunnerOptions options = {});
    ~Runner() override;
    Runner(const Runner&) = delete;
    Runner& operator=(const Runner&) = delete;

    std::future<CommandResult> submit(Command c) override;
    std::shared_ptr<const Snapshot> snapshot() const override;
    Mission mission() const override;
    std::uint64_t revision() const override;
    std::vector<std::string> columns(const std::string& series,
                                     const std::vector<int>* followers = nullptr) const override;
    std::vector<HistoryRow> history(const std::vector<std::string>& series, double since,
                                    const std::vector<int>* followers = nullptr) const override;
    std::vector<TriggerEvent> events_since(std::uint64_t after,
                                           std::size_t limit = 10000) const override;
    std::uint64_t newest_event_seq() const override;
    std::shared_ptr<const Snapshot> wait_snapshot(std::uint64_t sequence,
                                                  std::chrono::milliseconds timeout) const override;

  private:
    struct Pending {
        Command command;
        std::promise<CommandResult> done;
    };
    void loop();
    CommandResult apply(Command& c);
    void load(const Mission& m, bool keep_world);
    void advance(long steps);
    void record_sample();
    void publish();
    // The accepted mission: stored, persisted, observed; its new revision and message.
    CommandResult accept_mission(const Mission& m, MissionChange change, std::string message);
    void notify(MissionChange change, std::uint64_t revision);

    RunnerOptions options_;
    // Owned by the simulation thread (the constructor sets them up before it starts).
    std::unique_ptr<Model> model_;
    WorldState world_;
    std::unique_ptr<MetricsAccumulator> metrics_;
    Pacer pacer_;
    bool paused_ = true;
    double measured_rtf_ = 0;
    std::chrono::steady_clock::time_point rate_wall_{};
    double rate_sim_ = 0;
    std::chrono::steady_clock::time_point last_metrics_{};
    std::shared_ptr<const RunMetrics> metrics_snapshot_;

    mutable std::mutex mission_mutex_;  // guards mission_ and revision_ for readers
    Mission mission_;
    std::uint64_t revision_ = 1;

    mutable std::mutex queue_mutex_;
    std::condition_variable queue_cv_;
    std::deque<Pending> queue_;
    bool stop_ = false;

    mutable std::mutex snapshot_mutex_;  // held only for the pointer swap
    mutable std::condition_variable snapshot_cv_;
    std::shared_ptr<const Snapshot> snapshot_;
    std::uint64_t sequence_ = 0;

    mutable std::mutex history_mutex_;
    std::deque<HistoryRow> history_;
    std::vector<std::string> history_names_;  // follower names the columns were laid out for
    std::deque<TriggerEvent> events_;
    std::uint64_t event_seq_ = 0;

    std::thread thread_;
};

}  // namespace shoal
