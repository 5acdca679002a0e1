// A recording played back as a run (`shoal replay FILE --headless | --console MODE`): the same
// RunSource the console and the HTTP API read from a live Runner, fed from the recorded samples
// instead of a simulation, with a Timeline to move through them. The snapshot at the cursor is
// one sample found through the MCAP message indexes (Recording::sample: one chunk decompressed,
// whatever the file's length); the history, trigger events and metrics up to each sample are
// derived once, when the file is opened. Read-only: an edit is refused ("replay is read-only").
#pragma once

#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "record/recording.hpp"
#include "sim/live/runner.hpp"
#include "sim/live/timeline.hpp"

namespace shoal {

// What a recording played back answers to every edit, from the console or the API (409).
inline constexpr const char* kReplayReadOnly = "replay is read-only";

class Playback final : public RunSource, public Timeline {
  public:
    // Opens `path` (throws as Recording does, and std::invalid_argument for a file without
    // samples), paused at its first sample, at real-time factor 1.
    explicit Playback(const std::string& path);
    ~Playback() override;
    Playback(const Playback&) = delete;
    Playback& operator=(const Playback&) = delete;

    const Recording& recording() const { return rec_; }

    // RunSource. Start plays from the cursor (from the start when at the end), Pause stops,
    // Step{_, n} moves n samples forward, Reset goes back to the first sample, Speed sets the
    // real-time factor (0: kMaxRealTimeFactor); edits and replacements are refused (conflict).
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

    // Timeline.
    double start() const override;
    double end() const override;
    double cursor() const override;
    std::size_t samples() const override { return rec_.size(); }
    std::size_t cursor_sample() const override;
    void seek(double session_seconds) override;
    void step(long count) override;
    std::vector<TimelineMark> marks() const override;

  private:
    // What the open pass derives for each sample.
    struct Derived {
        std::size_t mission = 0;        // index into rec_.missions(): the revision in force
        std::size_t segment_start = 0;  // first sample since the last reset or replaced mission
        HistoryRow row;                 // history_row, with that revision's offsets
        std::vector<int> fired;         // followers whose trigger fired
        std::vector<long> events;       // trigger events per follower since segment_start
        std::shared_ptr<const RunMetrics> metrics;  // the report up to this sample
    };
    void derive();
    // Shows sample k (clamped): builds and publishes its snapshot. Holds mutex_.
    void show(std::size_t k, bool jumped);
    void publish();  // the snapshot of cursor_, with the playback's state. Holds mutex_.
    void loop();

    Recording rec_;
    std::vector<std::unique_ptr<Model>> models_;  // per mission revision
    std::vector<Derived> derived_;

    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;  // a new snapshot, a command, or stop
    std::size_t cursor_ = 0;
    recording::Sample sample_;  // the one at the cursor
    bool playing_ = false;
    double rtf_ = 1.0;
    // While playing: the session time at `play_wall_`, from which the cursor follows rtf_.
    double play_from_ = 0;
    std::chrono::steady_clock::time_point play_wall_{};
    std::uint64_t generation_ = 0;  // bumps when the cursor jumps: event seqs start over above
    std::uint64_t sequence_ = 0;
    std::shared_ptr<const Snapshot> snapshot_;
    bool stop_ = false;
    std::thread thread_;
};

}  // namespace shoal
