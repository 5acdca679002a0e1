// The console for a browser: the same Console, drawn off-screen (OSMesa) on a thread
// of its own while some viewer asks for frames, each frame JPEG-encoded (libturbojpeg) and
// published as an immutable buffer; input that viewers send is fed into ImGui between frames.
// Nothing is drawn while nobody watches or nobody waits for the next frame, and a picture that
// did not change is not re-sent.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sim/live/compare_slot.hpp"
#include "sim/live/runner.hpp"
#include "sim/live/timeline.hpp"
#include "ui/layout.hpp"
#include "ui/remote_input.hpp"

namespace shoal {

// A frame is published when its picture changed or when it shows newer input than the last one
// (the same JPEG, shared): every input event is acknowledged by a frame's input_seq.
struct RemoteFrame {
    std::uint64_t seq = 0, input_seq = 0;
    double t = 0;  // the simulated time it shows
    int width = 0, height = 0;
    std::shared_ptr<const std::string> jpeg;  // shared with whoever serves it, never copied
    std::map<std::string, Rect, std::less<>> widgets;  // ui/locate.hpp names, frame pixels
};

struct RemoteConsoleOptions {
    // Open and Save reach only names in this folder (sim/io/missions_folder.hpp): a browser
    // user's files are the missions, never the server's. Empty: mission_path's folder (the
    // working folder without one). mission_path's name is shown first when it is in the folder.
    std::string missions_dir;
    std::string mission_path;
    Timeline* timeline = nullptr;    // a recording played back (ConsoleOptions::timeline)
    CompareSlot* compare = nullptr;  // ConsoleOptions::compare
    int width = 1600, height = 900;
    double max_fps = 30;
    // A viewer who has not asked for a frame for this long has gone: nothing is drawn for it.
    std::chrono::milliseconds viewer_timeout{3000};
    int jpeg_quality = 85;
};

struct RemoteConsoleStatus {
    std::string unavailable;  // why frames cannot be made; empty when they can
    int viewers = 0;          // pages that asked for a frame within viewer_timeout
    std::uint64_t frames_drawn = 0, frames_sent = 0, input_seq = 0;
    double fps = 0;        // frames drawn per second over the last second
    double render_ms = 0;  // the last frame: draw, read back, compare, encode
    // Modifiers the console holds down ("ctrl", "shift", "alt", "super"): a script that sees one
    // here sends its key_up (held ones are let go after RemoteInputFeed::kModifierTimeout).
    std::vector<std::string> modifiers;
    int width = 0, height = 0;
    // Frames that failed (an exception while drawing, reading back or encoding: the frame is
    // dropped, the render thread goes on) or in which a panel failed to draw (shown in its place).
    std::uint64_t errors = 0;
    std::string last_error;  // the newest such failure, empty when none
};

class RemoteConsole {
  public:
    // The idle period (5 frames/s on a still picture) and a little more.
    static constexpr std::chrono::milliseconds kCurrentFrameAge{300};

    // Starts the render thread; it makes its OSMesa context there (GL contexts belong to one
    // thread) and waits for a viewer.
    RemoteConsole(RunSource& runner, RemoteConsoleOptions options);
    ~RemoteConsole();  // stops and joins the render thread
    RemoteConsole(const RemoteConsole&) = delete;
    RemoteConsole& operator=(const RemoteConsole&) = delete;

    // Counts `viewer` as watching, then waits up to `timeout` for a frame newer than `after` that
    // is current: drawn, or found unchanged, within the last kCurrentFrameAge. A frame from before
    // the console last stopped drawing (nobody watched) is not; the viewer's asking draws anew.
    // nullptr when none came (or frames cannot be made: see status().unavailable).
    std::shared_ptr<const RemoteFrame> wait_frame(std::uint64_t after,
                                                  std::chrono::milliseconds timeout,
                                                  const std::string& viewer);
    // Queues the events for the next frames; returns the seq of the last one. The sender counts
    // as a viewer (a script may drive the console without fetching frames), so they are applied.
    std::uint64_t push_input(std::vector<RemoteInput> events);
    std::shared_ptr<const RemoteFrame> newest_frame() const;
    RemoteConsoleStatus status() const;

  private:
    struct Queued {
        std::uint64_t seq;
        RemoteInput input;
    };
    void render_loop();
    bool watched(std::chrono::steady_clock::time_point now);  // prunes gone viewers; needs mutex_

    RunSource& runner_;
    RemoteConsoleOptions options_;
    mutable std::mutex mutex_;
    std::condition_variable wake_render_, frame_ready_;
    bool stop_ = false;
    std::map<std::string, std::chrono::steady_clock::time_point> viewers_;  // last request of each
    int waiting_ = 0;  // requests in wait_frame now
    std::deque<Queued> input_;
    std::uint64_t input_seq_ = 0;
    std::shared_ptr<const RemoteFrame> frame_;
    std::chrono::steady_clock::time_point
        checked_;  // when frame_ was last drawn or found unchanged
    RemoteConsoleStatus status_;
    std::deque<std::chrono::steady_clock::time_point> drawn_;  // the last second's frames, for fps
    std::thread thread_;
};

}  // namespace shoal
