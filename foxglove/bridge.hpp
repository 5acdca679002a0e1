// `shoal serve --foxglove [PORT]`: the live run for Foxglove (or Lichtblick) over the
// foxglove.websocket.v1 protocol, on the channels and schemas of the MCAP recording
// (record/channels.hpp): the mission and its revisions, samples, the log, transforms and the 3-D
// scene. A RunObserver: the simulation thread only copies the newest sample at the publish rate
// (and only while someone is subscribed) and returns; a sender thread of its own encodes and
// sends, and skips a client that cannot keep up. The parameters capability shows the live
// parameters (foxglove/parameters.hpp); a setParameters is a live edit, refused with a status
// message when validate_mission or the runner refuses it (docs/console.md, "Foxglove").
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "foxglove/protocol.hpp"
#include "foxglove/websocket_server.hpp"
#include "record/channels.hpp"
#include "sim/live/run_observer.hpp"
#include "sim/live/run_source.hpp"

namespace shoal {

struct FoxgloveOptions {
    std::string host = "127.0.0.1";
    int port = 8765;   // 0: any free port
    double rate = 10;  // samples a second sent at most (the scene, transforms, samples)
    std::size_t max_buffered = 16u << 20;  // a client with more unsent bytes skips samples
};

struct FoxgloveStats {
    int clients = 0;
    std::uint64_t samples_sent = 0, samples_skipped = 0, bytes_sent = 0;
};

class FoxgloveBridge final : public RunObserver {
  public:
    // Listens at once (port() is known before the runner starts); throws std::runtime_error
    // when it cannot. Requests wait for attach().
    explicit FoxgloveBridge(FoxgloveOptions options);
    ~FoxgloveBridge() override;
    FoxgloveBridge(const FoxgloveBridge&) = delete;
    FoxgloveBridge& operator=(const FoxgloveBridge&) = delete;

    // The run whose parameters it shows and edits; it must outlive the bridge's use of it
    // (detach() or the destructor).
    void attach(RunSource& runner);
    void detach();
    int port() const { return server_->port(); }
    FoxgloveStats stats() const;

    void on_mission(MissionChange change, const Mission& mission, std::uint64_t revision,
                    const WorldState& world) override;
    void on_step(const Model& model, const WorldState& world) override;

  private:
    struct Client {
        std::map<std::uint32_t, std::uint32_t> subscriptions;  // id -> channel id
        bool needs_scene = false, needs_mission = false;       // what a new subscriber is owed
    };
    void opened(std::uint64_t connection);
    void request(std::uint64_t connection, const std::string& text);
    void set_parameters(std::uint64_t connection, const foxglove::SetParameters& set);
    void sender_loop();
    // Sends `payload` on `channel` to each of its subscribers with room for it.
    void publish(std::uint32_t channel, std::uint64_t log_time, const std::string& payload,
                 bool skippable);

    FoxgloveOptions options_;
    std::vector<foxglove::Channel> channels_;
    std::uint32_t ch_mission_ = 0, ch_sample_ = 0, ch_divergence_ = 0, ch_log_ = 0, ch_tf_ = 0,
                  ch_scene_ = 0;
    std::atomic<RunSource*> runner_{nullptr};
    std::atomic<int> subscribers_{0};  // subscriptions, over all clients
    // Subscriptions to /shoal/sample: only they need the state hash (a pass over the world).
    std::atomic<int> sample_subscribers_{0};

    // Simulation thread only.
    double segment_base_ = 0, session_now_ = 0;
    bool layout_due_ = true, ended_ = false;
    std::chrono::steady_clock::time_point next_copy_{};  // the publish schedule, 1/rate apart

    mutable std::mutex mutex_;
    std::condition_variable wake_;
    bool stopping_ = false;
    std::map<std::uint64_t, Client> clients_;
    // What the sender has to send: the newest sample (overwritten, never queued), the newest
    // layout and mission, and log lines and the divergence (bounded).
    bool sample_ready_ = false, layout_ready_ = false, mission_ready_ = false;
    SampleRecord sample_;
    long sample_step_ = 0;
    std::uint64_t sample_hash_ = 0;
    RunStatus sample_status_ = RunStatus::running;
    double sample_session_ = 0;
    recording::Layout layout_;
    double layout_session_ = 0;
    std::string mission_text_;  // encode_mission of the newest change
    double mission_session_ = 0;
    struct Line {  // a message of its own: a foxglove.Log line, the divergence
        std::uint32_t channel;
        double session;
        std::string json;
    };
    std::deque<Line> lines_;
    FoxgloveStats stats_;

    std::unique_ptr<WebSocketServer> server_;
    std::thread sender_;
};

}  // namespace shoal
