// What the HTTP API needs of a web-served console: encoded frames, a way to send it
// input, and where its widgets are. The console itself lives in ui/ (ui/remote_console.hpp),
// which web/ does not depend on; the app hands the server an implementation of this interface.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace shoal {

// One rendered console frame, as sent to a browser.
struct ConsoleFrame {
    std::uint64_t seq = 0;        // 1, 2, ...: bumps when the picture changed or input_seq did
    std::uint64_t input_seq = 0;  // the newest input event applied before it was drawn
    int width = 0, height = 0;
    std::shared_ptr<const std::string> jpeg;  // the console's own buffer, shared, not copied
    double t = 0;                             // the simulated time it shows
};

// An input batch that is not what POST /console/input accepts; `path` is the JSON path of the
// offending field ("events[2].type").
struct ConsoleInputError : std::runtime_error {
    ConsoleInputError(const std::string& path_, const std::string& message)
        : std::runtime_error(message), path(path_) {}
    std::string path;
};

class ConsoleService {
  public:
    virtual ~ConsoleService() = default;

    // Empty when the console cannot be served, with why (no OSMesa, a desktop window has it).
    virtual std::string unavailable_reason() const = 0;
    // Waits up to `timeout` for a frame newer than `after` and returns it, or nullptr when none
    // came. `viewer` names the asking page: a console renders only while some viewer asks.
    virtual std::shared_ptr<const ConsoleFrame> wait_frame(std::uint64_t after,
                                                           std::chrono::milliseconds timeout,
                                                           const std::string& viewer) = 0;
    // Queues {"events": [...]} (docs/api.md); returns the seq of its last event. Throws
    // ConsoleInputError, having queued nothing, when any event is malformed.
    virtual std::uint64_t push_input(const nlohmann::json& batch) = 0;
    // {"frame_seq", "width", "height", "widgets": {name: {x, y, w, h}}}: where the named widgets
    // (ui/locate.hpp) were drawn in the newest frame.
    virtual nlohmann::json widgets() const = 0;
    // {"available", "reason", "viewers", "frames", "fps", "width", "height", "render_ms"}.
    virtual nlohmann::json status() const = 0;
};

}  // namespace shoal
