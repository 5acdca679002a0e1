#include "tests/browser/chromium.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stb_image.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace shoal::browser {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string chromium_path() {
    const char* path = std::getenv("SHOAL_CHROMIUM");
    return path && *path ? path : "/usr/bin/chromium";
}

namespace {

constexpr std::size_t kLogLines = 200;

std::vector<unsigned char> decode_base64(const std::string& text) {
    std::vector<unsigned char> bytes;
    bytes.reserve(text.size() / 4 * 3);
    unsigned value = 0;
    int bits = 0;
    for (const char c : text) {
        int digit;
        if (c >= 'A' && c <= 'Z')
            digit = c - 'A';
        else if (c >= 'a' && c <= 'z')
            digit = c - 'a' + 26;
        else if (c >= '0' && c <= '9')
            digit = c - '0' + 52;
        else if (c == '+')
            digit = 62;
        else if (c == '/')
            digit = 63;
        else
            continue;  // '=' padding, line breaks
        value = (value << 6) | static_cast<unsigned>(digit);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            bytes.push_back(static_cast<unsigned char>((value >> bits) & 0xFF));
        }
    }
    return bytes;
}

// The last `limit` characters, from a line start.
std::string tail(const std::string& text, std::size_t limit) {
    if (text.size() <= limit) return text;
    const std::size_t from = text.find('\n', text.size() - limit);
    return from == std::string::npos ? text.substr(text.size() - limit) : text.substr(from + 1);
}

// One console message's arguments as the DevTools console would print them, roughly.
std::string describe_arguments(const json& args) {
    std::string line;
    for (const json& a : args) {
        if (!line.empty()) line += ' ';
        if (a.contains("value"))
            line += a["value"].is_string() ? a["value"].get<std::string>() : a["value"].dump();
        else
            line += a.value("description", a.value("type", std::string("?")));
    }
    return line;
}

struct KeyCode {
    std::string code;
    int virtual_key;
    std::string text;
    int modifiers;  // CDP's bit field: 8 is Shift
};

KeyCode key_code(const std::string& key) {
    static const std::map<std::string, KeyCode> named = {
        {"Enter", {"Enter", 13, "\r", 0}},
        {"Tab", {"Tab", 9, "", 0}},
        {"Backspace", {"Backspace", 8, "", 0}},
        {"Escape", {"Escape", 27, "", 0}},
        {"Delete", {"Delete", 46, "", 0}},
        {"Home", {"Home", 36, "", 0}},
        {"End", {"End", 35, "", 0}},
        {"ArrowLeft", {"ArrowLeft", 37, "", 0}},
        {"ArrowUp", {"ArrowUp", 38, "", 0}},
        {"ArrowRight", {"ArrowRight", 39, "", 0}},
        {"ArrowDown", {"ArrowDown", 40, "", 0}},
    };
    if (const auto it = named.find(key); it != named.end()) return it->second;
    if (key.size() != 1 || !std::isprint(static_cast<unsigned char>(key[0]))) {
        throw std::invalid_argument("press_key: not a key this client knows: " + key);
    }
    const char c = key[0];
    if (std::isalpha(static_cast<unsigned char>(c))) {
        const char upper = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        return {std::string("Key") + upper, upper, key,
                std::isupper(static_cast<unsigned char>(c)) ? 8 : 0};
    }
    if (std::isdigit(static_cast<unsigned char>(c))) return {std::string("Digit") + c, c, key, 0};
    static const std::map<char, std::pair<std::string, int>> punctuation = {
        {' ', {"Space", 32}},  {'.', {"Period", 190}}, {',', {"Comma", 188}},
        {'-', {"Minus", 189}}, {'/', {"Slash", 191}},  {';', {"Semicolon", 186}},
        {'=', {"Equal", 187}},
    };
    if (const auto it = punctuation.find(c); it != punctuation.end())
        return {it->second.first, it->second.second, key, 0};
    return {"", 0, key, 0};  // typed text without a key of its own on a US layout
}

}  // namespace

Chromium::Chromium(ChromiumOptions options) : options_(options), directory_("shoal-chromium") {
    // Writing to the pipe of a browser that just died must be an error, not a fatal signal.
    ::signal(SIGPIPE, SIG_IGN);
    int to[2], from[2];
    if (::pipe2(to, O_CLOEXEC) != 0) throw CdpError(std::string("pipe2: ") + std::strerror(errno));
    if (::pipe2(from, O_CLOEXEC) != 0) {
        ::close(to[0]), ::close(to[1]);
        throw CdpError(std::string("pipe2: ") + std::strerror(errno));
    }
    to_browser_ = to[1];
    from_browser_ = from[0];
    const std::string size = std::to_string(options_.width) + "," + std::to_string(options_.height);
    ChildOptions child;
    child.argv = {
        chromium_path(),
        "--headless",
        "--no-sandbox",  // CI runs as root, where Chromium's sandbox refuses to start
        "--disable-gpu",
        "--remote-debugging-pipe",
        "--user-data-dir=" + (directory_.path() / "profile").string(),
        "--window-size=" + size,
        "--hide-scrollbars",
        "--force-device-scale-factor=1",
        "--force-color-profile=srgb",
        "--font-render-hinting=none",
        "--disable-lcd-text",
        "--disable-extensions",
        "--disable-component-update",
        "--disable-background-networking",
        "--disable-sync",
        "--disable-default-apps",
        "--disable-features=Translate,MediaRouter",
        "--no-first-run",
        "--no-default-browser-check",
        "--password-store=basic",   // the token form is a password field: no keyring over D-Bus
        "--disable-dev-shm-usage",  // containers' /dev/shm is often too small for a renderer
        // A headless page counts as hidden; frames and timers must run as in a visible tab.
        "--disable-background-timer-throttling",
        "--disable-backgrounding-occluded-windows",
        "--disable-renderer-backgrounding",
        "--mute-audio",
        "about:blank",
    };
    child.stdout_path = directory_.path() / "chromium.stdout";
    child.stderr_path = directory_.path() / "chromium.stderr";
    child.descriptors = {{to[0], 3}, {from[1], 4}};
    // Whatever the browser keeps beside its profile (the crash handler's database, caches) goes
    // into the temporary directory too, not into the home of whoever runs the tests.
    const std::string home = (directory_.path() / "home").string();
    std::filesystem::create_directory(home);
    child.environment = {{"HOME", home},
                         {"XDG_CONFIG_HOME", home + "/.config"},
                         {"XDG_CACHE_HOME", home + "/.cache"}};
    try {
        process_ = std::make_unique<ChildProcess>(child);
    } catch (const std::exception& e) {
        ::close(to[0]), ::close(from[1]);
        ::close(to_browser_), ::close(from_browser_);
        throw CdpError(e.what());
    }
    ::close(to[0]), ::close(from[1]);
    reader_ = std::thread([this] { read_messages(); });

    try {
        // The first page target appears once the browser has opened about:blank.
        const auto deadline = Clock::now() + std::chrono::seconds(30);
        std::string target;
        while (target.empty()) {
            const json targets =
                send(std::nullopt, "Target.getTargets", json::object(), std::chrono::seconds(30));
            for (const json& t : targets["targetInfos"]) {
                if (t.value("type", "") == "page") target = t["targetId"];
            }
            if (target.empty()) {
                if (Clock::now() > deadline) throw CdpError("Chromium opened no page");
                std::this_thread::sleep_for(std::chrono::milliseconds(50));
            }
        }
        const json attached = send(std::nullopt, "Target.attachToTarget",
                                   {{"targetId", target}, {"flatten", true}}, kCommandTimeout);
        session_ = attached["sessionId"];
        call("Page.enable");
        call("Runtime.enable");
        call("Log.enable");
        call("Emulation.setDeviceMetricsOverride", {{"width", options_.width},
                                                    {"height", options_.height},
                                                    {"deviceScaleFactor", options_.device_scale},
                                                    {"mobile", false}});
        // Headless windows never have the focus; the page must act as a focused tab does.
        call("Emulation.setFocusEmulationEnabled", {{"enabled", true}});
    } catch (...) {
        shut_down();
        throw;
    }
}

Chromium::~Chromium() {
    shut_down();
}

void Chromium::shut_down() {
    stopping_ = true;
    if (process_) process_->kill();
    if (reader_.joinable()) reader_.join();
    if (to_browser_ >= 0) ::close(to_browser_);
    if (from_browser_ >= 0) ::close(from_browser_);
    to_browser_ = from_browser_ = -1;
}

void Chromium::read_messages() {
    std::string buffer;
    char chunk[65536];
    while (!stopping_) {
        pollfd p{from_browser_, POLLIN, 0};
        const int ready = ::poll(&p, 1, 100);
        if (ready < 0 && errno == EINTR) continue;
        if (ready == 0) continue;
        const ssize_t got = ready > 0 ? ::read(from_browser_, chunk, sizeof chunk) : -1;
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) break;
        buffer.append(chunk, static_cast<std::size_t>(got));
        std::size_t start = 0;
        for (std::size_t end; (end = buffer.find('\0', start)) != std::string::npos;
             start = end + 1) {
            json message =
                json::parse(buffer.begin() + static_cast<std::ptrdiff_t>(start),
                            buffer.begin() + static_cast<std::ptrdiff_t>(end), nullptr, false);
            if (!message.is_discarded()) dispatch(message);
        }
        buffer.erase(0, start);
    }
    const std::lock_guard lock(mutex_);
    closed_ = true;
    changed_.notify_all();
}

void Chromium::dispatch(const json& message) {
    const std::lock_guard lock(mutex_);
    if (message.contains("id")) {
        answers_[message["id"].get<int>()] = message;
    } else if (message.contains("method") && message.value("sessionId", "") == session_) {
        const std::string method = message["method"];
        ++page_event_counts_[method];
        const json& params = message.contains("params") ? message["params"] : json::object();
        std::string line;
        if (method == "Runtime.consoleAPICalled") {
            line = "console." + params.value("type", std::string("log")) + ": " +
                   describe_arguments(params["args"]);
        } else if (method == "Runtime.exceptionThrown") {
            const json& details = params["exceptionDetails"];
            line = "exception: " + details.value("text", std::string()) + " " +
                   (details.contains("exception")
                        ? details["exception"].value("description", std::string())
                        : "");
        } else if (method == "Log.entryAdded") {
            const json& entry = params["entry"];
            line = "log." + entry.value("level", std::string()) + ": " +
                   entry.value("text", std::string()) + " " + entry.value("url", std::string());
        }
        if (!line.empty()) {
            page_log_.push_back(line);
            if (page_log_.size() > kLogLines) page_log_.pop_front();
        }
    }
    changed_.notify_all();
}

json Chromium::send(const std::optional<std::string>& session, const std::string& method,
                    const json& params, Milliseconds timeout) {
    int id;
    bool closed;
    {
        const std::lock_guard lock(mutex_);
        closed = closed_;
        id = next_id_++;
    }
    if (closed) throw CdpError(method + ": the browser has exited\n" + diagnostics());
    json message = {{"id", id}, {"method", method}, {"params", params}};
    if (session) message["sessionId"] = *session;
    std::string bytes = message.dump();
    bytes.push_back('\0');
    for (std::size_t written = 0; written < bytes.size();) {
        const ssize_t n = ::write(to_browser_, bytes.data() + written, bytes.size() - written);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0)
            throw CdpError(method + ": cannot write to the browser: " + std::strerror(errno) +
                           "\n" + diagnostics());
        written += static_cast<std::size_t>(n);
    }
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, timeout, [&] { return closed_ || answers_.contains(id); })) {
        throw CdpError(method + ": no answer in " + std::to_string(timeout.count()) + " ms");
    }
    if (!answers_.contains(id)) {
        lock.unlock();
        throw CdpError(method + ": the browser has exited\n" + diagnostics());
    }
    const json answer = std::move(answers_[id]);
    answers_.erase(id);
    if (answer.contains("error")) {
        throw CdpError(method + ": " + answer["error"].value("message", answer["error"].dump()));
    }
    return answer.value("result", json::object());
}

json Chromium::call(const std::string& method, const json& params, Milliseconds timeout) {
    return send(session_, method, params, timeout);
}

bool Chromium::wait_event(const std::string& method, std::size_t seen, Milliseconds timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
        return closed_ || page_event_counts_[method] > seen;
    }) && page_event_counts_[method] > seen;
}

void Chromium::navigate(const std::string& url, Milliseconds timeout) {
    std::size_t loads;
    {
        const std::lock_guard lock(mutex_);
        loads = page_event_counts_["Page.loadEventFired"];
    }
    const json result = call("Page.navigate", {{"url", url}}, timeout);
    if (result.contains("errorText"))
        throw CdpError("cannot load " + url + ": " + result["errorText"].get<std::string>());
    if (!wait_event("Page.loadEventFired", loads, timeout)) throw CdpError(url + ": no load event");
}

json Chromium::evaluate(const std::string& expression) {
    const json result =
        call("Runtime.evaluate",
             {{"expression", expression}, {"returnByValue", true}, {"awaitPromise", true}});
    if (result.contains("exceptionDetails")) {
        const json& details = result["exceptionDetails"];
        const std::string description =
            details.contains("exception") ? details["exception"].value("description", std::string())
                                          : std::string();
        throw CdpError("`" + expression + "` threw: " +
                       (description.empty() ? details.value("text", "") : description));
    }
    return result["result"].value("value", json());
}

bool Chromium::wait_until(const std::string& condition, Milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
        try {
            if (evaluate("Boolean(" + condition + ")") == true) return true;
        } catch (const CdpError&) {
            const std::lock_guard lock(mutex_);
            if (closed_) throw;
        }
        if (Clock::now() >= deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
}

void Chromium::mouse(const std::string& type, double x, double y, int click_count) {
    const bool moving = type == "mouseMoved";
    call("Input.dispatchMouseEvent", {{"type", type},
                                      {"x", x},
                                      {"y", y},
                                      {"button", moving ? "none" : "left"},
                                      {"buttons", type == "mousePressed" ? 1 : 0},
                                      {"clickCount", click_count}});
}

void Chromium::move_mouse(double x, double y) {
    mouse("mouseMoved", x, y, 0);
}

void Chromium::click(double x, double y) {
    move_mouse(x, y);
    mouse("mousePressed", x, y, 1);
    mouse("mouseReleased", x, y, 1);
}

void Chromium::double_click(double x, double y) {
    click(x, y);
    mouse("mousePressed", x, y, 2);
    mouse("mouseReleased", x, y, 2);
}

void Chromium::press_key(const std::string& key) {
    const KeyCode k = key_code(key);
    json down = {{"type", k.text.empty() ? "rawKeyDown" : "keyDown"},
                 {"key", key},
                 {"code", k.code},
                 {"windowsVirtualKeyCode", k.virtual_key},
                 {"nativeVirtualKeyCode", k.virtual_key},
                 {"modifiers", k.modifiers}};
    if (!k.text.empty()) down["text"] = k.text, down["unmodifiedText"] = k.text;
    call("Input.dispatchKeyEvent", down);
    call("Input.dispatchKeyEvent", {{"type", "keyUp"},
                                    {"key", key},
                                    {"code", k.code},
                                    {"windowsVirtualKeyCode", k.virtual_key},
                                    {"nativeVirtualKeyCode", k.virtual_key},
                                    {"modifiers", k.modifiers}});
}

void Chromium::type(const std::string& text) {
    for (const char c : text) press_key(std::string(1, c));
}

Image Chromium::screenshot() {
    const json shot = call("Page.captureScreenshot", {{"format", "png"}});
    const std::vector<unsigned char> png = decode_base64(shot.value("data", ""));
    int width = 0, height = 0, channels = 0;
    const std::unique_ptr<unsigned char, decltype(&stbi_image_free)> pixels(
        stbi_load_from_memory(png.data(), static_cast<int>(png.size()), &width, &height, &channels,
                              4),
        &stbi_image_free);
    if (!pixels)
        throw CdpError(std::string("the screenshot is not a PNG: ") + stbi_failure_reason());
    Image image{width, height, {}};
    image.rgba.assign(pixels.get(), pixels.get() + static_cast<std::size_t>(width) * height * 4);
    return image;
}

std::string Chromium::diagnostics() const {
    std::string text = "page console (newest last):\n";
    {
        const std::lock_guard lock(mutex_);
        for (const std::string& line : page_log_) text += "  " + line + "\n";
    }
    text += "chromium stderr (end):\n" +
            tail(read_text_file(directory_.path() / "chromium.stderr"), 3000);
    return text;
}

}  // namespace shoal::browser
