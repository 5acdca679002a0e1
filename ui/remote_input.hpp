// Browser input for the web console (POST /api/v1/console/input, docs/api.md): parsed whole
// into plain events, then fed into an ImGui context frame by frame. Separate from the render
// thread (ui/remote_console.hpp) so that both halves are tested, and fuzzed, on their own.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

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
    float x = 0, y = 0;    // mouse_move, mouse_down, mouse_up: finite, any value (fractions too)
    int button = 0;        // 0 left, 1 right, 2 middle (ImGui's order; the page maps DOM's)
    float dx = 0, dy = 0;  // wheel, in lines (positive: right, up)
    int key = -1;          // key_down/up: an ImGuiKey_ (only keys ImGui 1.86 names)
    char32_t typed = 0;    // key_down: the character the key types (space), 0 for none
    bool ctrl = false, shift = false, alt = false, super = false;  // key_down/up, mouse_down/up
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
// Coordinates must be finite numbers within 1e5 px of the canvas's origin; NaN and infinities
// never get past here (nlohmann's parser refuses them in JSON text, and a json value built in
// C++ may still hold one).
std::vector<RemoteInput> parse_remote_input(const nlohmann::json& batch);

class OffscreenRenderer;

// Queued events on their way into one ImGui context. ImGui 1.86 reads input as the state at each
// NewFrame, so a press and its release in one frame would be a click nobody saw: each button and
// key changes at most once a frame and the rest waits. A press away from the pointer first moves
// the pointer there for one frame (so the widget under it is hovered when it lands) and is then
// applied whatever ImGui made of the position (it floors it each frame): every event is applied
// within kFramesPerEvent frames of reaching the front of the queue.
class RemoteInputFeed {
  public:
    using Clock = std::chrono::steady_clock;
    static constexpr int kFramesPerEvent = 2;
    // A modifier no key or mouse event has repeated for this long is let go: a page that lost
    // the key_up (focus moved away, the tab closed) does not hold Ctrl for good.
    static constexpr std::chrono::seconds kModifierTimeout{5};

    void push(std::uint64_t seq, RemoteInput input);
    bool empty() const { return pending_.empty(); }
    std::size_t size() const { return pending_.size(); }

    // Feeds what this frame may take into the renderer's ImGui context (current), before the
    // frame's NewFrame; returns the seq of the newest event applied so far (0 before any).
    std::uint64_t apply(OffscreenRenderer& renderer, Clock::time_point now = Clock::now());
    std::uint64_t applied() const { return applied_; }

  private:
    struct Pending {
        std::uint64_t seq;
        RemoteInput input;
        bool pointer_placed = false;  // a press whose move to its place was a frame of its own
    };
    std::deque<Pending> pending_;
    std::uint64_t applied_ = 0;
    Clock::time_point modifiers_set_{};  // when an event last set a modifier down
};

}  // namespace shoal
