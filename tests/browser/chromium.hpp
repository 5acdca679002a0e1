// Headless Chromium driven over the Chrome DevTools Protocol on --remote-debugging-pipe: the
// browser reads JSON commands, each ended by '\0', from its descriptor 3 and writes answers and
// events the same way on 4. One page, attached with flatten: true, so every page command is
// the same message with a "sessionId".
//
// The browser is /usr/bin/chromium, or $SHOAL_CHROMIUM. Its viewport is fixed (device metrics
// override, scale 1 unless asked otherwise) and everything that makes a picture depend on the
// machine or on timing is turned off (colour profile, font hinting, LCD text, background
// throttling).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "tests/browser/process.hpp"
#include "ui/platform/image.hpp"

namespace shoal::browser {

// A command the browser refused or did not answer in time, or a browser that went away.
struct CdpError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// $SHOAL_CHROMIUM, else /usr/bin/chromium.
std::string chromium_path();

struct ChromiumOptions {
    int width = 1600, height = 924;  // the page's viewport, in CSS px
    double device_scale = 1;         // device px per CSS px (window.devicePixelRatio)
};

class Chromium {
  public:
    using Milliseconds = std::chrono::milliseconds;
    static constexpr Milliseconds kCommandTimeout{15000};

    // Starts the browser and attaches to its page; throws CdpError when either fails.
    explicit Chromium(ChromiumOptions options = {});
    ~Chromium();  // kills the browser and every process it started
    Chromium(const Chromium&) = delete;
    Chromium& operator=(const Chromium&) = delete;

    // A command to the page's session; its "result". Throws CdpError.
    nlohmann::json call(const std::string& method,
                        const nlohmann::json& params = nlohmann::json::object(),
                        Milliseconds timeout = kCommandTimeout);

    // Navigates and waits for the load event.
    void navigate(const std::string& url, Milliseconds timeout = kCommandTimeout);
    // The expression's value (promises awaited); throws CdpError with the page's exception.
    nlohmann::json evaluate(const std::string& expression);
    // Evaluates `condition` every 50 ms until it is truthy; false when `timeout` passed first.
    // An expression that throws counts as false (the page may still be setting itself up).
    bool wait_until(const std::string& condition, Milliseconds timeout);

    // Input as the page sees a person's: trusted DOM events, at CSS px of the viewport.
    void move_mouse(double x, double y);
    void click(double x, double y);
    void double_click(double x, double y);
    // A DOM key name ("Enter", "Tab", "Backspace", "Escape", arrows) or one printable ASCII
    // character, pressed and released; printable ones also type their text.
    void press_key(const std::string& key);
    // Each character as a key press.
    void type(const std::string& text);

    pid_t pid() const { return process_->pid(); }
    // Where the profile, the browser's home and its output are; removed with the browser.
    const std::filesystem::path& directory() const { return directory_.path(); }

    // The viewport as PNG, decoded.
    Image screenshot();

    // The page's console messages and exceptions so far, and the browser's stderr: for failures.
    std::string diagnostics() const;

  private:
    nlohmann::json send(const std::optional<std::string>& session, const std::string& method,
                        const nlohmann::json& params, Milliseconds timeout);
    void read_messages();
    void dispatch(const nlohmann::json& message);
    // Waits until the page has sent more than `seen` events of `method`.
    bool wait_event(const std::string& method, std::size_t seen, Milliseconds timeout);
    void mouse(const std::string& type, double x, double y, int click_count);
    void shut_down();

    ChromiumOptions options_;
    TemporaryDirectory directory_;
    int to_browser_ = -1, from_browser_ = -1;
    std::unique_ptr<ChildProcess> process_;
    std::thread reader_;
    std::atomic<bool> stopping_{false};
    std::string session_;

    mutable std::mutex mutex_;
    std::condition_variable changed_;
    int next_id_ = 1;
    std::map<int, nlohmann::json> answers_;
    std::map<std::string, std::size_t> page_event_counts_;  // by method, ever received
    std::deque<std::string> page_log_;                      // the newest console lines
    bool closed_ = false;                                   // the browser's end of the pipe is gone
};

}  // namespace shoal::browser
