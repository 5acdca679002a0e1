#include "ui/remote_console.hpp"

#include <imgui.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <filesystem>
#include <optional>
#include <set>
#include <utility>

#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/offscreen.hpp"

namespace shoal {

namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

// A paused console that shows the same picture frame after frame is still drawn (hover, a
// blinking caret, a reply from the runner can change it), but this slowly; input wakes it at once.
constexpr auto kIdlePeriod = std::chrono::milliseconds(200);
constexpr int kUnchangedBeforeIdle = 10;

// The keys ImGui 1.86 knows, by their DOM KeyboardEvent.key names; other keys reach the console
// as typed text (a "text" event) or not at all.
int imgui_key(const std::string& dom) {
    static const std::map<std::string, int, std::less<>> keys = {
        {"Tab", ImGuiKey_Tab},
        {"ArrowLeft", ImGuiKey_LeftArrow},
        {"ArrowRight", ImGuiKey_RightArrow},
        {"ArrowUp", ImGuiKey_UpArrow},
        {"ArrowDown", ImGuiKey_DownArrow},
        {"PageUp", ImGuiKey_PageUp},
        {"PageDown", ImGuiKey_PageDown},
        {"Home", ImGuiKey_Home},
        {"End", ImGuiKey_End},
        {"Insert", ImGuiKey_Insert},
        {"Delete", ImGuiKey_Delete},
        {"Backspace", ImGuiKey_Backspace},
        {" ", ImGuiKey_Space},
        {"Enter", ImGuiKey_Enter},
        {"Escape", ImGuiKey_Escape},
        {"a", ImGuiKey_A},
        {"c", ImGuiKey_C},
        {"v", ImGuiKey_V},
        {"x", ImGuiKey_X},
        {"y", ImGuiKey_Y},
        {"z", ImGuiKey_Z},
    };
    std::string name = dom;
    if (name.size() == 1)
        name[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(name[0])));
    const auto it = keys.find(name);
    return it == keys.end() ? -1 : it->second;
}

const json& field(const json& event, const std::string& at, const char* name) {
    const auto it = event.find(name);
    if (it == event.end()) throw RemoteInputError(at + "." + name, std::string("missing ") + name);
    return *it;
}

float number(const json& event, const std::string& at, const char* name, double lo, double hi) {
    const json& v = field(event, at, name);
    if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() < lo ||
        v.get<double>() > hi) {
        throw RemoteInputError(at + "." + name, std::string(name) + " must be a number in [" +
                                                    std::to_string(lo) + ", " + std::to_string(hi) +
                                                    "]");
    }
    return v.get<float>();
}

bool flag(const json& event, const std::string& at, const char* name) {
    const auto it = event.find(name);
    if (it == event.end()) return false;
    if (!it->is_boolean())
        throw RemoteInputError(at + "." + name, std::string(name) + " must be true or false");
    return it->get<bool>();
}

void only_keys(const json& event, const std::string& at,
               std::initializer_list<const char*> allowed) {
    for (const auto& item : event.items()) {
        const std::string& key = item.key();  // clang 14 cannot capture a structured binding
        if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
            throw RemoteInputError(at + "." + key,
                                   "unknown field '" + key + "' for this event type");
        }
    }
}

RemoteInput parse_event(const json& e, const std::string& at) {
    if (!e.is_object()) throw RemoteInputError(at, "an event must be an object");
    const json& type = field(e, at, "type");
    if (!type.is_string()) throw RemoteInputError(at + ".type", "type must be a string");
    const std::string t = type.get<std::string>();
    constexpr double kFar = 1e5;  // beyond any console, still finite
    RemoteInput in;
    if (t == "mouse_move") {
        only_keys(e, at, {"type", "x", "y"});
        in.kind = RemoteInput::Kind::mouse_move;
        in.x = number(e, at, "x", -kFar, kFar);
        in.y = number(e, at, "y", -kFar, kFar);
    } else if (t == "mouse_down" || t == "mouse_up") {
        only_keys(e, at, {"type", "x", "y", "button", "ctrl", "shift", "alt", "super"});
        in.kind = t == "mouse_down" ? RemoteInput::Kind::mouse_down : RemoteInput::Kind::mouse_up;
        in.x = number(e, at, "x", -kFar, kFar);
        in.y = number(e, at, "y", -kFar, kFar);
        const json& b = field(e, at, "button");
        if (!b.is_number_integer() || b.get<int>() < 0 || b.get<int>() > 4) {
            throw RemoteInputError(at + ".button",
                                   "button must be 0 (left), 1 (right), 2 (middle), 3 or 4");
        }
        in.button = b.get<int>();
    } else if (t == "wheel") {
        only_keys(e, at, {"type", "dx", "dy"});
        in.kind = RemoteInput::Kind::wheel;
        in.dx = number(e, at, "dx", -100, 100);
        in.dy = number(e, at, "dy", -100, 100);
    } else if (t == "key_down" || t == "key_up") {
        only_keys(e, at, {"type", "key", "ctrl", "shift", "alt", "super"});
        in.kind = t == "key_down" ? RemoteInput::Kind::key_down : RemoteInput::Kind::key_up;
        const json& k = field(e, at, "key");
        if (!k.is_string() || k.get<std::string>().empty()) {
            throw RemoteInputError(at + ".key",
                                   "key must be a DOM key name such as \"Enter\" or \"a\"");
        }
        in.key = imgui_key(k.get<std::string>());
    } else if (t == "text") {
        only_keys(e, at, {"type", "text"});
        in.kind = RemoteInput::Kind::text;
        const json& s = field(e, at, "text");
        if (!s.is_string() || s.get<std::string>().size() > 256) {
            throw RemoteInputError(at + ".text", "text must be a string of at most 256 bytes");
        }
        in.text = s.get<std::string>();
    } else if (t == "resize") {
        only_keys(e, at, {"type", "width", "height"});
        in.kind = RemoteInput::Kind::resize;
        const json& w = field(e, at, "width");
        const json& h = field(e, at, "height");
        const auto in_range = [](const json& v, int lo, int hi) {
            return v.is_number_integer() && v.get<long>() >= lo && v.get<long>() <= hi;
        };
        if (!in_range(w, kMinConsoleWidth, kMaxConsoleWidth)) {
            throw RemoteInputError(at + ".width", "width must be a whole number of pixels in [" +
                                                      std::to_string(kMinConsoleWidth) + ", " +
                                                      std::to_string(kMaxConsoleWidth) + "]");
        }
        if (!in_range(h, kMinConsoleHeight, kMaxConsoleHeight)) {
            throw RemoteInputError(at + ".height", "height must be a whole number of pixels in [" +
                                                       std::to_string(kMinConsoleHeight) + ", " +
                                                       std::to_string(kMaxConsoleHeight) + "]");
        }
        in.width = w.get<int>();
        in.height = h.get<int>();
    } else if (t == "leave") {
        only_keys(e, at, {"type"});
        in.kind = RemoteInput::Kind::leave;
    } else {
        throw RemoteInputError(at + ".type",
                               "unknown event type '" + t +
                                   "'; one of mouse_move, mouse_down, mouse_up, wheel, key_down, "
                                   "key_up, text, resize, leave");
    }
    if (in.kind == RemoteInput::Kind::mouse_down || in.kind == RemoteInput::Kind::mouse_up ||
        in.kind == RemoteInput::Kind::key_down || in.kind == RemoteInput::Kind::key_up) {
        in.ctrl = flag(e, at, "ctrl");
        in.shift = flag(e, at, "shift");
        in.alt = flag(e, at, "alt");
        in.super = flag(e, at, "super");
    }
    return in;
}

void set_modifiers(ImGuiIO& io, const RemoteInput& e) {
    io.KeyCtrl = e.ctrl;
    io.KeyShift = e.shift;
    io.KeyAlt = e.alt;
    io.KeySuper = e.super;
}

}  // namespace

// Feeds queued events into ImGui 1.86's state-based input for one frame. That API sees only the
// state at each NewFrame, so a press and its release in one frame would be a click nobody saw:
// each button and key changes at most once a frame, and the rest waits for the next. A press
// away from the pointer moves it first, so the widget under it is hovered when the press lands.
// A resize happens only at the start of a frame. Returns the seq of the last event applied.
std::uint64_t apply_remote_input(std::deque<std::pair<std::uint64_t, RemoteInput>>& pending,
                                 OffscreenRenderer& renderer, std::uint64_t applied) {
    ImGuiIO& io = ImGui::GetIO();
    bool button_changed[5] = {};
    std::set<int> keys_changed;
    bool any = false;
    while (!pending.empty()) {
        const RemoteInput& e = pending.front().second;
        using K = RemoteInput::Kind;
        switch (e.kind) {
            case K::mouse_move:
                io.MousePos = ImVec2(e.x, e.y);
                break;
            case K::mouse_down:
            case K::mouse_up:
                if (button_changed[e.button]) return applied;
                if (io.MousePos.x != e.x || io.MousePos.y != e.y) {
                    io.MousePos = ImVec2(e.x, e.y);
                    if (e.kind == K::mouse_down) return applied;
                }
                set_modifiers(io, e);
                io.MouseDown[e.button] = e.kind == K::mouse_down;
                button_changed[e.button] = true;
                break;
            case K::wheel:
                io.MouseWheel += e.dy;
                io.MouseWheelH += e.dx;
                break;
            case K::key_down:
            case K::key_up:
                if (e.key >= 0 && keys_changed.contains(e.key)) return applied;
                set_modifiers(io, e);
                if (e.key >= 0) {
                    io.KeysDown[io.KeyMap[e.key]] = e.kind == K::key_down;
                    keys_changed.insert(e.key);
                }
                break;
            case K::text:
                io.AddInputCharactersUTF8(e.text.c_str());
                break;
            case K::resize:
                if (e.width != renderer.width() || e.height != renderer.height()) {
                    if (any) return applied;
                    renderer.resize(e.width, e.height);
                }
                break;
            case K::leave:
                io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
                break;
        }
        any = true;
        applied = pending.front().first;
        pending.pop_front();
    }
    return applied;
}

namespace {

// libturbojpeg's compressor, kept for the render thread's life (it caches its tables).
class JpegEncoder {
  public:
    JpegEncoder() : handle_(tjInitCompress()) {
        if (!handle_) throw std::runtime_error(std::string("libturbojpeg: ") + tjGetErrorStr());
    }
    ~JpegEncoder() { tjDestroy(handle_); }
    JpegEncoder(const JpegEncoder&) = delete;
    JpegEncoder& operator=(const JpegEncoder&) = delete;

    // 4:2:0: at quality 85 the console's coloured text on its dark ground looks the same as
    // without subsampling, and a browser decodes it about 15 % faster (docs/performance.md).
    std::string encode(const Image& image, int quality) {
        unsigned char* out = nullptr;
        unsigned long size = 0;
        if (tjCompress2(handle_, image.rgba.data(), image.width, 0, image.height, TJPF_RGBA, &out,
                        &size, TJSAMP_420, quality, TJFLAG_FASTDCT) != 0) {
            throw std::runtime_error(std::string("libturbojpeg: ") + tjGetErrorStr2(handle_));
        }
        std::string bytes(reinterpret_cast<const char*>(out), size);
        tjFree(out);
        return bytes;
    }

  private:
    tjhandle handle_;
};

}  // namespace

std::vector<RemoteInput> parse_remote_input(const json& batch) {
    if (!batch.is_object())
        throw RemoteInputError("", "the body must be an object {\"events\": [...]}");
    for (const auto& [key, value] : batch.items()) {
        if (key != "events")
            throw RemoteInputError(key,
                                   "unknown field '" + key + "'; the body is {\"events\": [...]}");
    }
    const auto events = batch.find("events");
    if (events == batch.end() || !events->is_array())
        throw RemoteInputError("events", "events must be an array");
    constexpr std::size_t kMaxEvents = 1000;
    if (events->size() > kMaxEvents) {
        throw RemoteInputError("events",
                               "at most " + std::to_string(kMaxEvents) + " events a request");
    }
    std::vector<RemoteInput> out;
    for (std::size_t k = 0; k < events->size(); ++k) {
        out.push_back(parse_event((*events)[k], "events[" + std::to_string(k) + "]"));
    }
    return out;
}

RemoteConsole::RemoteConsole(RunSource& runner, RemoteConsoleOptions options)
    : runner_(runner), options_(std::move(options)) {
    if (options_.width < kMinConsoleWidth || options_.width > kMaxConsoleWidth ||
        options_.height < kMinConsoleHeight || options_.height > kMaxConsoleHeight) {
        throw std::invalid_argument(
            "the web console's size must be within " + std::to_string(kMinConsoleWidth) + "x" +
            std::to_string(kMinConsoleHeight) + " and " + std::to_string(kMaxConsoleWidth) + "x" +
            std::to_string(kMaxConsoleHeight));
    }
    if (!(options_.max_fps >= 1 && options_.max_fps <= 120)) {
        throw std::invalid_argument("the web console's frame rate must be within [1, 120] fps");
    }
    status_.width = options_.width;
    status_.height = options_.height;
    thread_ = std::thread([this] {
        try {
            render_loop();
        } catch (
            const std::exception& e) {  // outside any one frame (set-up, teardown): no more frames
            const std::lock_guard lock(mutex_);
            status_.unavailable = std::string("the console's render thread stopped: ") + e.what();
            frame_ready_.notify_all();
        }
    });
}

RemoteConsole::~RemoteConsole() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_render_.notify_all();
    frame_ready_.notify_all();
    thread_.join();
}

bool RemoteConsole::watched(Clock::time_point now) {
    std::erase_if(viewers_,
                  [&](const auto& v) { return now - v.second > options_.viewer_timeout; });
    return !viewers_.empty();
}

std::shared_ptr<const RemoteFrame> RemoteConsole::wait_frame(std::uint64_t after,
                                                             std::chrono::milliseconds timeout,
                                                             const std::string& viewer) {
    std::unique_lock lock(mutex_);
    viewers_[viewer] = Clock::now();
    ++waiting_;
    wake_render_.notify_all();
    frame_ready_.wait_for(lock, timeout, [&] {
        return stop_ || !status_.unavailable.empty() || (frame_ && frame_->seq > after);
    });
    --waiting_;
    viewers_[viewer] = Clock::now();  // a viewer waiting on a still picture is still watching
    if (!frame_ || frame_->seq <= after) return nullptr;
    ++status_.frames_sent;
    return frame_;
}

std::uint64_t RemoteConsole::push_input(std::vector<RemoteInput> events) {
    std::uint64_t last;
    {
        const std::lock_guard lock(mutex_);
        for (RemoteInput& e : events) input_.push_back({++input_seq_, std::move(e)});
        last = input_seq_;
    }
    wake_render_.notify_all();
    return last;
}

std::shared_ptr<const RemoteFrame> RemoteConsole::newest_frame() const {
    const std::lock_guard lock(mutex_);
    return frame_;
}

RemoteConsoleStatus RemoteConsole::status() const {
    const std::lock_guard lock(mutex_);
    RemoteConsoleStatus s = status_;
    s.input_seq = input_seq_;
    const auto now = Clock::now();
    s.viewers =
        static_cast<int>(std::count_if(viewers_.begin(), viewers_.end(), [&](const auto& v) {
            return now - v.second <= options_.viewer_timeout;
        }));
    return s;
}

void RemoteConsole::render_loop() {
    std::unique_ptr<OffscreenRenderer> renderer;
    std::unique_ptr<JpegEncoder> encoder;
    try {
        renderer = std::make_unique<OffscreenRenderer>(options_.width, options_.height);
        encoder = std::make_unique<JpegEncoder>();
    } catch (const std::exception& e) {
        const std::lock_guard lock(mutex_);
        status_.unavailable = e.what();
        frame_ready_.notify_all();
        return;
    }
    std::optional<MissionsFolder> folder;
    try {
        folder.emplace(
            !options_.missions_dir.empty() ? options_.missions_dir
            : options_.mission_path.empty()
                ? std::string(".")
                : std::filesystem::absolute(options_.mission_path).parent_path().string());
    } catch (const FileRefused& e) {
        const std::lock_guard lock(mutex_);
        status_.unavailable = std::string("the console could not start: ") + e.what();
        frame_ready_.notify_all();
        return;
    }
    RunnerCommands commands(runner_, folder);
    ConsoleOptions console_options;
    console_options.mission_path = folder->name_of(options_.mission_path);
    console_options.timeline = options_.timeline;
    std::unique_ptr<Console> made;
    try {
        made = std::make_unique<Console>(runner_, commands, console_options);
    } catch (const std::exception& e) {
        const std::lock_guard lock(mutex_);
        status_.unavailable = std::string("the console could not start: ") + e.what();
        frame_ready_.notify_all();
        return;
    }
    Console& console = *made;
    std::uint64_t panel_errors = 0;

    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / options_.max_fps));
    std::deque<std::pair<std::uint64_t, RemoteInput>>
        pending;  // taken from input_, not yet applied
    std::uint64_t applied = 0, seq = 0;
    Image image, previous;
    int unchanged = 0;
    Clock::time_point last_start{};
    for (;;) {
        {
            std::unique_lock lock(mutex_);
            for (;;) {
                if (stop_) return;
                const auto now = Clock::now();
                const bool input = !input_.empty() || !pending.empty();
                // A frame is drawn when a viewer waits for one (a page asks for the next while it
                // decodes the last), or to apply input at once; a frame nobody would fetch before
                // the next one is made would only take the cores from the browser.
                if (!watched(now) || (waiting_ == 0 && !input)) {
                    wake_render_.wait_for(lock, options_.viewer_timeout);
                    continue;
                }
                // Input is drawn at up to twice the frame rate: what the operator does shows
                // sooner, and a stream of mouse moves still leaves the cores some rest.
                const auto due =
                    last_start + (input ? period / 2
                                  : unchanged < kUnchangedBeforeIdle
                                      ? period
                                      : std::chrono::duration_cast<Clock::duration>(kIdlePeriod));
                if (now >= due) break;
                wake_render_.wait_until(lock, due);
            }
            for (Queued& q : input_) pending.emplace_back(q.seq, std::move(q.input));
            input_.clear();
        }
        last_start = Clock::now();
        const bool had_input = !pending.empty();
        // No exception of one frame ends the thread (and with it the server): the frame is
        // dropped, the failure counted and shown in GET /console, and the next frame drawn.
        std::shared_ptr<RemoteFrame> frame;
        bool changed = false;
        std::string failure;
        try {
            ImGui::SetCurrentContext(renderer->context());
            const int width = renderer->width(), height = renderer->height();
            applied = apply_remote_input(pending, *renderer, applied);
            // ImGui's tables and tab bars measure themselves in their first frame and settle in the
            // next: the first frame, and the first at a new size, is drawn twice and shown once.
            if (seq == 0 || renderer->width() != width || renderer->height() != height)
                renderer->frame(console);
            renderer->frame(console);
            renderer->read_into(image);
            changed = image.width != previous.width || image.height != previous.height ||
                      image.rgba != previous.rgba;
            if (changed) {
                frame = std::make_shared<RemoteFrame>();
                frame->seq = seq + 1;
                frame->input_seq = applied;
                frame->width = image.width;
                frame->height = image.height;
                frame->jpeg = std::make_shared<const std::string>(
                    encoder->encode(image, options_.jpeg_quality));
                frame->widgets = console.widgets().all();
                seq = frame->seq;
                std::swap(previous, image);  // two buffers, reused: no 6 MB allocation a frame
            }
        } catch (const std::exception& e) {
            failure = std::string("frame failed: ") + e.what();
        } catch (...) {
            failure = "frame failed: unknown exception";
        }
        if (!failure.empty()) frame.reset(), changed = false;
        const bool panel_failed = console.state().panel_errors != panel_errors;
        panel_errors = console.state().panel_errors;
        unchanged = changed || had_input ? 0 : unchanged + 1;
        const double ms =
            std::chrono::duration<double, std::milli>(Clock::now() - last_start).count();
        {
            const std::lock_guard lock(mutex_);
            ++status_.frames_drawn;
            status_.render_ms = ms;
            status_.width = renderer->width();
            status_.height = renderer->height();
            if (!failure.empty() || panel_failed) {
                ++status_.errors;
                status_.last_error = failure.empty()
                                         ? "a panel failed to draw: " + console.state().panel_error
                                         : failure;
            }
            drawn_.push_back(last_start);
            while (!drawn_.empty() && last_start - drawn_.front() > std::chrono::seconds(1))
                drawn_.pop_front();
            status_.fps = static_cast<double>(drawn_.size());
            if (frame) frame_ = std::move(frame);
        }
        if (changed) frame_ready_.notify_all();
    }
}

}  // namespace shoal
