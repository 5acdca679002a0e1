#include "ui/remote_console.hpp"

#include <imgui.h>
#include <turbojpeg.h>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <utility>

#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/offscreen.hpp"

namespace shoal {

namespace {

using Clock = std::chrono::steady_clock;

// A paused console that shows the same picture frame after frame is still drawn (hover, a
// blinking caret, a reply from the runner can change it), but this slowly; input wakes it at once.
constexpr auto kIdlePeriod = std::chrono::milliseconds(200);
constexpr int kUnchangedBeforeIdle = 10;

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
    const auto answer = [&] {
        return frame_ && frame_->seq > after && Clock::now() - checked_ <= kCurrentFrameAge;
    };
    frame_ready_.wait_for(lock, timeout,
                          [&] { return stop_ || !status_.unavailable.empty() || answer(); });
    --waiting_;
    viewers_[viewer] = Clock::now();  // a viewer waiting on a still picture is still watching
    if (!answer()) return nullptr;
    ++status_.frames_sent;
    return frame_;
}

std::uint64_t RemoteConsole::push_input(std::vector<RemoteInput> events) {
    std::uint64_t last;
    {
        const std::lock_guard lock(mutex_);
        for (RemoteInput& e : events) input_.push_back({++input_seq_, std::move(e)});
        last = input_seq_;
        viewers_["input"] = Clock::now();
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
    console_options.compare = options_.compare;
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
    RemoteInputFeed pending;                        // taken from input_, not yet applied
    std::uint64_t applied = 0, shown = 0, seq = 0;  // shown: the input_seq of the newest frame
    std::shared_ptr<const std::string> jpeg;        // the newest frame's picture
    Image image, previous;
    std::vector<std::string> held;  // modifiers down after the frame's input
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
            for (Queued& q : input_) pending.push(q.seq, std::move(q.input));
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
            applied = pending.apply(*renderer);
            // ImGui's tables and tab bars measure themselves in their first frame and settle in the
            // next: the first frame, and the first at a new size, is drawn twice and shown once.
            if (seq == 0 || renderer->width() != width || renderer->height() != height)
                renderer->frame(console);
            renderer->frame(console);
            renderer->read_into(image);
            const ImGuiIO& io = ImGui::GetIO();
            held.clear();
            if (io.KeyCtrl) held.emplace_back("ctrl");
            if (io.KeyShift) held.emplace_back("shift");
            if (io.KeyAlt) held.emplace_back("alt");
            if (io.KeySuper) held.emplace_back("super");
            changed = image.width != previous.width || image.height != previous.height ||
                      image.rgba != previous.rgba;
            if (changed) {
                jpeg = std::make_shared<const std::string>(
                    encoder->encode(image, options_.jpeg_quality));
                std::swap(previous, image);  // two buffers, reused: no 6 MB allocation a frame
            }
            // Input that changed nothing on screen is still acknowledged, by the same picture.
            if (changed || applied != shown) {
                frame = std::make_shared<RemoteFrame>();
                frame->seq = seq + 1;
                frame->input_seq = applied;
                frame->t = console.shown_time();
                frame->width = previous.width;
                frame->height = previous.height;
                frame->jpeg = jpeg;
                frame->widgets = console.widgets().all();
                seq = frame->seq;
                shown = applied;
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
            status_.modifiers = held;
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
            if (failure.empty()) checked_ = Clock::now();
        }
        // Also when nothing changed: a viewer may be waiting for a frame that is current.
        frame_ready_.notify_all();
    }
}

}  // namespace shoal
