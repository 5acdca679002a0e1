#include "app/present.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "app/web_console.hpp"
#include "record/recording_overlay.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/window.hpp"
#include "web/server.hpp"

namespace shoal {

namespace {

bool has_display() {
    for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
        const char* value = std::getenv(name);
        if (value != nullptr && *value != '\0') return true;
    }
    return false;
}

// The folder a served console keeps to (RemoteConsole's rule): missions_dir, else the mission's.
std::string compare_folder(const PresentOptions& o) {
    if (!o.missions_dir.empty()) return o.missions_dir;
    if (o.mission_path.empty()) return ".";
    return std::filesystem::absolute(o.mission_path).parent_path().string();
}

}  // namespace

sigset_t block_stop_signals() {
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    if (pthread_sigmask(SIG_BLOCK, &signals, nullptr) != 0) {
        throw std::runtime_error("cannot block SIGINT/SIGTERM");
    }
    return signals;
}

std::string present(RunSource& run, const PresentOptions& o, const sigset_t& signals) {
    const bool window =
        o.console == ConsoleMode::window || (o.console == ConsoleMode::automatic && has_display());
    // The run the plots compare with: names in the missions folder from the console and the API.
    // Made first, so that it outlives the consoles and the server that read it.
    CompareSlot compare(read_recording_overlay, MissionsFolder(compare_folder(o)));
    if (!o.compare_with.empty()) {
        try {
            compare.load_path(o.compare_with, run.snapshot()->names);
        } catch (const OverlayRefused& e) {
            throw std::runtime_error(std::string("--compare-with: ") + e.what());
        }
    }
    WebConsole web_console(o.console == ConsoleMode::none
                               ? "this server was started with --console none"
                               : "the console is in a desktop window on the server; start " +
                                     o.command + " with --headless to use it from a browser");
    RemoteConsoleOptions remote;
    remote.compare = &compare;
    remote.missions_dir = o.missions_dir;
    remote.mission_path = o.mission_path;
    remote.width = o.size.width;
    remote.height = o.size.height;
    remote.timeline = o.timeline;
    const bool headless =
        o.console == ConsoleMode::headless || (o.console == ConsoleMode::automatic && !window);
    if (headless) web_console.start(run, remote);

    ServerOptions server_options;
    server_options.host = o.listen;
    server_options.port = o.port;
    server_options.token = o.token;
    server_options.allow_hosts = o.allow_hosts;
    server_options.console = &web_console;
    server_options.read_only = o.read_only;
    server_options.compare = &compare;
    HttpServer server(run, server_options);

    if (o.started)
        // The URL itself, not "below": this line goes to stderr and the URL's to stdout, which
        // a terminal or a log may show in either order.
        o.started(window     ? "in a window"
                  : headless ? ("in the browser at " + server.url()).c_str()
                             : "off");
    std::printf("listening on %s\n", server.url().c_str());
    std::fflush(stdout);

    int received = 0;
    bool window_closed = false;
    if (window) {
        // GLFW wants the main thread; the signals are waited for beside it and close the window.
        std::atomic<bool> close{false};
        std::thread waiter([&] {
            sigwait(&signals, &received);
            close = true;
        });
        RunnerCommands commands(run);
        ConsoleOptions console_options;
        console_options.mission_path = o.mission_path;
        console_options.timeline = o.timeline;
        console_options.compare = &compare;
        Console console(run, commands, console_options);
        WindowOptions window_options;
        window_options.title = o.window_title;
        window_options.width = o.size.width;
        window_options.height = o.size.height;
        window_options.close = &close;
        try {
            run_window(console, window_options);
            if (!close) {  // closed by hand: stop too
                window_closed = true;
                pthread_kill(waiter.native_handle(), SIGTERM);
            }
        } catch (const NoDisplay& e) {
            std::fprintf(stderr, "%s: no window (%s); serving the console to browsers instead\n",
                         o.command.c_str(), e.what());
            web_console.start(run, remote);
        }
        waiter.join();
    } else {
        sigwait(&signals, &received);
    }
    server.stop();
    web_console.stop();
    return window_closed ? "window closed" : received == SIGINT ? "SIGINT" : "SIGTERM";
}

}  // namespace shoal
