#include "app/web_console.hpp"

#include <utility>

namespace shoal {

using nlohmann::json;

WebConsole::WebConsole(std::string reason) : reason_(std::move(reason)) {}

WebConsole::~WebConsole() {
    stop();
}

void WebConsole::start(RunSource& runner, RemoteConsoleOptions options) {
    auto console = std::make_shared<RemoteConsole>(runner, std::move(options));
    const std::lock_guard lock(mutex_);
    console_ = std::move(console);
}

void WebConsole::stop() {
    std::shared_ptr<RemoteConsole> console;
    {
        const std::lock_guard lock(mutex_);
        console = std::move(console_);
    }
    // Requests still waiting on it hold their own reference; the last one out joins the thread.
}

std::shared_ptr<RemoteConsole> WebConsole::console() const {
    const std::lock_guard lock(mutex_);
    return console_;
}

std::string WebConsole::unavailable_reason() const {
    const auto c = console();
    if (!c) {
        const std::lock_guard lock(mutex_);
        return reason_;
    }
    return c->status().unavailable;
}

std::shared_ptr<const ConsoleFrame> WebConsole::wait_frame(std::uint64_t after,
                                                           std::chrono::milliseconds timeout,
                                                           const std::string& viewer) {
    const auto c = console();
    if (!c) return nullptr;
    const auto frame = c->wait_frame(after, timeout, viewer);
    if (!frame) return nullptr;
    return std::make_shared<const ConsoleFrame>(ConsoleFrame{
        frame->seq, frame->input_seq, frame->width, frame->height, frame->jpeg, frame->t});
}

std::uint64_t WebConsole::push_input(const json& batch) {
    const auto c = console();
    if (!c) throw ConsoleInputError("", unavailable_reason());
    try {
        return c->push_input(parse_remote_input(batch));
    } catch (const RemoteInputError& e) {
        throw ConsoleInputError(e.path, e.what());
    }
}

json WebConsole::widgets() const {
    const auto c = console();
    // Drawn on demand: a script may ask where the widgets are before any page has looked, or
    // after every page has gone (a frame from then is not current). The asker counts as a
    // viewer for as long as a page would.
    auto frame = c ? c->wait_frame(0, kWidgetsWait, "widgets") : nullptr;
    if (!frame && c) frame = c->newest_frame();
    json out = {{"frame_seq", 0}, {"width", 0}, {"height", 0}, {"widgets", json::object()}};
    if (!frame) return out;
    out["frame_seq"] = frame->seq;
    out["width"] = frame->width;
    out["height"] = frame->height;
    for (const auto& [name, r] : frame->widgets) {
        out["widgets"][name] = {
            {"x", r.min.x}, {"y", r.min.y}, {"w", r.width()}, {"h", r.height()}};
    }
    return out;
}

json WebConsole::status() const {
    const auto c = console();
    if (!c) return {{"available", false}, {"reason", unavailable_reason()}};
    const RemoteConsoleStatus s = c->status();
    return {{"available", s.unavailable.empty()},
            {"reason", s.unavailable.empty() ? json(nullptr) : json(s.unavailable)},
            {"viewers", s.viewers},
            {"frames_drawn", s.frames_drawn},
            {"frames_sent", s.frames_sent},
            {"input_seq", s.input_seq},
            {"fps", s.fps},
            {"render_ms", s.render_ms},
            {"modifiers", s.modifiers},
            {"width", s.width},
            {"height", s.height},
            {"errors", s.errors},
            {"last_error", s.last_error.empty() ? json(nullptr) : json(s.last_error)}};
}

}  // namespace shoal
