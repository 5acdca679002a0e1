// The recorder: a RunObserver that copies what a run does into a bounded queue on the
// simulation thread, and a writer thread of its own that encodes it (record/channels.hpp) and
// writes it to MCAP (record/mcap_writer.hpp). The simulation thread never encodes, compresses
// or touches the file.
//
// When the queue is full (the writer cannot keep up, e.g. a slow disk or 10 000 followers at
// high speed): WhenFull::drop (`serve`) drops that sample, counts it and says so in the file
// (a foxglove.Log warning and the recording's metadata), so the simulation never waits;
// WhenFull::block (`run`) waits for room, so a headless run loses nothing. Mission changes are
// never dropped: replay and verify need every one.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "record/channels.hpp"
#include "record/mcap_writer.hpp"
#include "sim/live/run_observer.hpp"

namespace shoal {

struct RecorderOptions {
    std::string path;
    bool messages = false;  // --record-messages
    enum class WhenFull { block, drop } when_full = WhenFull::drop;
    std::size_t queue_bytes = 256u << 20;  // bound on what waits for the writer
    double flush_seconds = 1.0;  // an idle writer closes its chunk after this (crash safety)
    mcap::WriterOptions writer;
};

struct RecorderStats {
    long samples = 0;  // written
    long dropped = 0;  // lost to a full queue
    long mission_changes = 0;
    std::uint64_t messages = 0, bytes = 0;  // MCAP messages, file size
    std::string error;                      // why recording stopped early, if it did
};

class Recorder final : public RunObserver {
  public:
    // Creates the file and starts the writer. Throws std::runtime_error if it cannot.
    explicit Recorder(RecorderOptions options);
    ~Recorder() override;  // finish()
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    void on_mission(MissionChange change, const Mission& mission, std::uint64_t revision,
                    const WorldState& world) override;
    void on_step(const Model& model, const WorldState& world) override;

    // Writes what is queued, the summary and the footer; idempotent. After it the observer
    // ignores further calls.
    RecorderStats finish();
    RecorderStats stats() const;

  private:
    struct MissionItem {
        MissionChange change;
        Mission mission;
        std::uint64_t revision;
        double t, session;
        long step;
    };
    struct LayoutItem {
        recording::Layout layout;
        double session;
    };
    // The sample and its state_hash, taken on the simulation thread (a few microseconds at
    // n = 5: cheaper than copying the whole world for the writer to hash).
    struct SampleItem {
        SampleRecord record;
        long step;
        std::uint64_t hash;
        RunStatus status;
        double session;
    };
    struct EndItem {  // the run finished or diverged
        RunStatus status;
        Divergence divergence;
        std::string description;
        double t, session;
        long step;
    };
    struct LinkMessage {
        int kind;      // 0 leader, 1 state, 2 event (docs/scenario.md section 2's messages 1-3)
        int from, to;  // from == -1: the leader
        double t_send, t_stamp;
        long arrival_step;
        std::vector<double> payload;
    };
    struct MessagesItem {
        double t, session;
        long step;
        std::vector<LinkMessage> sent, delivered;
    };
    using Item = std::variant<MissionItem, LayoutItem, SampleItem, EndItem, MessagesItem>;

    void push(Item item, std::size_t bytes, bool droppable);
    void writer_loop();
    void write(Item& item);
    void track_messages(const Model& model, const WorldState& world);

    RecorderOptions options_;
    std::unique_ptr<mcap::Writer> writer_;
    std::uint16_t ch_mission_ = 0, ch_sample_ = 0, ch_divergence_ = 0, ch_log_ = 0, ch_tf_ = 0,
                  ch_scene_ = 0, ch_messages_ = 0;

    // Simulation thread only.
    double segment_base_ = 0;  // session time at which the current world's t = 0 lies
    double session_now_ = 0;
    double last_t_ = 0;  // the world's time and step after the last step seen
    long last_step_ = 0;
    bool layout_due_ = true;
    bool ended_ = false;
    std::vector<double> seen_send_;  // per link: t_send of the receiver's newest message

    // Writer thread only.
    recording::Layout layout_;
    JsonOut json_;
    long pending_drop_note_ = 0;
    long written_samples_ = 0, written_changes_ = 0;
    bool failed_ = false;

    mutable std::mutex mutex_;
    std::condition_variable wake_writer_, room_;
    std::deque<std::pair<Item, std::size_t>> queue_;
    bool urgent_ = false;  // a mission change, layout or end waits in the queue
    // Samples queued before the writer is woken (else its flush timeout takes them).
    static constexpr std::size_t kWakeBatch = 64;
    std::size_t queued_bytes_ = 0;
    bool stopping_ = false, finished_ = false;
    RecorderStats stats_;
    std::thread thread_;
};

}  // namespace shoal
