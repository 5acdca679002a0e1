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

#include "sim/live/runner.hpp"
#include "sim/live/timeline.hpp"
#include "ui/layout.hpp"

namespace shoal {

// One input event from a browser, in the console's pixels.
struct RemoteInput {
    enum class Kind {
        mouse_move,
        mouse_down,
        mouse_up,
        wheel,
        key_down,
        key_up,
        text,
        resize,
        leave
    };
    Kind kind = Kind::mouse_move;
    float x = 0, y = 0;    // mouse_move, mouse_down, mouse_up
    int button = 0;        // 0 left, 1 right, 2 middle (ImGui's order; the page maps DOM's)
    float dx = 0, dy = 0;  // wheel, in lines (positive: right, up)
    int key = -1;          // key_down/up: an ImGuiKey_ (only keys ImGui 1.86 names)
    bool ctrl = false, shift = false, alt = false, super = false;  // key_down/up
    std::string text;                                              // text: UTF-8 as typed
    int width = 0, height = 0;                                     // resize
};

// A batch that is not what the input route accepts: `path` names the field ("events[2].type").
struct RemoteInputError : std::runtime_error {
    RemoteInputError(std::string path_, const std::string& message)
        : std::runtime_error(message), path(std::move(path_)) {}
    std::string path;
};

inline constexpr int kMinConsoleWidth = 320, kMinConsoleHeight = 240;
inline constexpr int kMaxConsoleWidth = 3840, kMaxConsoleHeight = 2160;

// Parses {"events": [...]} (docs/api.md, POST /api/v1/console/input) whole, or throws.
std::vector<RemoteInput> parse_remote_input(const nlohmann::json& batch);

class OffscreenRenderer;
// Feeds queued events (seq, event) into the renderer's ImGui context for one frame, as the render
// thread does before drawing; returns the seq of the last event applied (fuzz/ calls it too).
std::uint64_t apply_remote_input(std::deque<std::pair<std::uint64_t, RemoteInput>>& pending,
                                 OffscreenRenderer& renderer, std::uint64_t applied);

struct RemoteFrame {
    std::uint64_t seq = 0, input_seq = 0;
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
    Timeline* timeline = nullptr;  // a recording played back (ConsoleOptions::timeline)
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
    int width = 0, height = 0;
    // Frames that failed (an exception while drawing, reading back or encoding: the frame is
    // dropped, the render thread goes on) or in which a panel failed to draw (shown in its place).
    std::uint64_t errors = 0;
    std::string last_error;  // the newest such failure, empty when none
};

class RemoteConsole {
  public:
    // Starts the render thread; it makes its OSMesa context there (GL contexts belong to one
    // thread) and waits for a viewer.
    RemoteConsole(RunSource& runner, RemoteConsoleOptions options);
    ~RemoteConsole();  // stops and joins the render thread
    RemoteConsole(const RemoteConsole&) = delete;
    RemoteConsole& operator=(const RemoteConsole&) = delete;

    // Counts `viewer` as watching, then waits up to `timeout` for a frame newer than `after`;
    // nullptr when none came (or frames cannot be made: see status().unavailable).
    std::shared_ptr<const RemoteFrame> wait_frame(std::uint64_t after,
                                                  std::chrono::milliseconds timeout,
                                                  const std::string& viewer);
    // Queues the events for the next frames; returns the seq of the last one.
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
    RemoteConsoleStatus status_;
    std::deque<std::chrono::steady_clock::time_point> drawn_;  // the last second's frames, for fps
    std::thread thread_;
};

}  // namespace shoal
