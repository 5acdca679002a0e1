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
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "sim/engine/world.hpp"
#include "sim/live/command.hpp"
#include "sim/live/pacer.hpp"
#include "sim/live/run_observer.hpp"
#include "sim/live/run_source.hpp"
#include "sim/live/sample_series.hpp"
#include "sim/live/timeline_player.hpp"
#include "sim/mission/mission.hpp"
#include "sim/report/metrics.hpp"

namespace shoal {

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
    std::vector<TimelineEntry> timeline() const override;
    Mission session_mission() const override;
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
    // One per command; `rev` is the revision the command found.
    CommandResult apply_command(command::Start&, std::uint64_t rev);
    CommandResult apply_command(command::Pause&, std::uint64_t rev);
    CommandResult apply_command(command::Step& cmd, std::uint64_t rev);
    CommandResult apply_command(command::Reset&, std::uint64_t rev);
    CommandResult apply_command(command::Speed& cmd, std::uint64_t rev);
    CommandResult apply_command(command::ReplaceMission& cmd, std::uint64_t rev);
    CommandResult apply_command(command::EditMission& cmd, std::uint64_t rev);
    std::optional<CommandResult> load_validated(const Mission& m, bool keep_world,
                                                std::uint64_t rev);
    void load(const Mission& m, bool keep_world);
    void advance(long steps);
    // Applies the timeline's due actions (and a formation blend under way) before a step.
    void play_timeline();
    // Rebuilds what timeline() and session_mission() return (the simulation thread's state
    // copied for readers).
    void publish_timeline();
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
    std::unique_ptr<TimelinePlayer> player_;
    // The session as a mission (docs/missions.md, "Timeline"): the mission it started from (or
    // was last replaced by) and the live edits received since, each as an `edit` action with
    // the count of planned actions applied before it.
    Mission session_start_;
    struct Received {
        std::size_t after_applied;
        TimelineAction action;
        std::uint64_t revision = 0;
    };
    std::vector<Received> received_;
    std::vector<std::uint64_t> applied_revisions_;  // the revision each applied action made
    Pacer pacer_;
    bool paused_ = true;
    double measured_rtf_ = 0;
    std::chrono::steady_clock::time_point rate_wall_{};
    double rate_sim_ = 0;
    std::chrono::steady_clock::time_point last_metrics_{};
    std::shared_ptr<const RunMetrics> metrics_snapshot_;

    mutable std::mutex mission_mutex_;  // guards mission_, revision_ and the two below
    Mission mission_;
    std::vector<TimelineEntry> timeline_view_;
    Mission session_view_;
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
