// `shoal serve`: loads the mission, starts the Runner, the console and the HTTP server, prints
// "listening on URL" on stdout (scripts and tests read the port from it when --port 0), and
// waits for SIGINT or SIGTERM (or the console window closing) to stop them all cleanly.
#include "app/serve.hpp"

#include <signal.h>

#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>
#include <thread>

#include "app/size.hpp"
#include "app/web_console.hpp"
#include "sim/durable_file.hpp"
#include "record/recorder.hpp"
#include "sim/mission_json.hpp"
#include "sim/runner.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/window.hpp"
#include "web/limits.hpp"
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

// The bearer token: --token (or SHOAL_TOKEN), or the first line of --token-file. Never printed.
std::string read_token(const ServeOptions& o) {
    if (o.token_file.empty()) return o.token;
    if (!o.token.empty())
        throw std::runtime_error("give --token (or SHOAL_TOKEN) or --token-file, not both");
    std::ifstream in(o.token_file);
    if (!in) throw std::runtime_error("cannot read the token file " + o.token_file);
    std::string token;
    std::getline(in, token);
    while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back())))
        token.pop_back();
    if (token.empty())
        throw std::runtime_error("the token file " + o.token_file + " has an empty first line");
    return token;
}

// The autosave file, made ready: its folder exists, and a copy of the mission file as started
// lies beside it (the default folder only). Empty when autosave is off.
std::string prepare_autosave(const ServeOptions& o) {
    if (o.autosave == "off") return "";
    if (!o.autosave.empty()) {
        const std::filesystem::path parent = std::filesystem::path(o.autosave).parent_path();
        if (!parent.empty()) std::filesystem::create_directories(parent);
        return o.autosave;
    }
    const std::filesystem::path folder = state_folder(o.mission);
    std::filesystem::create_directories(folder);
    if (!o.resume) {
        std::filesystem::copy_file(o.mission, folder / "mission.json",
                                   std::filesystem::copy_options::overwrite_existing);
    }
    return (folder / "autosave.json").string();
}

}  // namespace

std::string state_folder(const std::string& mission_path) {
    std::filesystem::path base;
    if (const char* dir = std::getenv("SHOAL_STATE_DIR"); dir != nullptr && *dir != '\0') {
        base = dir;
    } else if (const char* xdg = std::getenv("XDG_STATE_HOME"); xdg != nullptr && *xdg != '\0') {
        base = std::filesystem::path(xdg) / "shoal";
    } else {
        const char* home = std::getenv("HOME");
        base = std::filesystem::path(home != nullptr ? home : ".") / ".local" / "state" / "shoal";
    }
    const std::string absolute =
        std::filesystem::absolute(mission_path).lexically_normal().string();
    char hash[17];
    std::snprintf(hash, sizeof hash, "%08zx", std::hash<std::string>{}(absolute)&0xffffffffu);
    return (base / (std::filesystem::path(mission_path).stem().string() + "-" + hash)).string();
}

int cmd_serve(const ServeOptions& options) {
    const std::string autosave = prepare_autosave(options);
    const bool resumed = options.resume && !autosave.empty() && std::filesystem::exists(autosave);
    const Mission mission = load_mission_file(resumed ? autosave : options.mission);
    if (options.resume && !resumed) {
        std::fprintf(stderr, "shoal serve: nothing to resume (%s), starting from %s\n",
                     autosave.empty() ? "autosave is off" : ("no " + autosave).c_str(),
                     options.mission.c_str());
    }
    const std::string token = read_token(options);
    if (options.allow_hosts.size() > limits::kMaxAllowedHosts) {
        throw std::runtime_error("at most " + std::to_string(limits::kMaxAllowedHosts) +
                                 " --allow-host names");
    }
    const Size size = parse_size(options.size);

    // Blocked before any thread starts, so every thread inherits the mask and the signals wait
    // for sigwait below instead of killing the process mid-step.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    if (pthread_sigmask(SIG_BLOCK, &signals, nullptr) != 0) {
        throw std::runtime_error("cannot block SIGINT/SIGTERM");
    }

    // Declared before the runner, so that it outlives the runner's thread, which calls it.
    std::optional<Recorder> recorder;
    if (!options.record.empty()) {
        RecorderOptions record;
        record.path = options.record;
        record.messages = options.record_messages;
        record.when_full = RecorderOptions::WhenFull::drop;   // never block the simulation
        recorder.emplace(record);
    }
    RunnerOptions runner_options;
    runner_options.observer = recorder ? &*recorder : nullptr;
    runner_options.history_length = options.history;
    runner_options.rtf = options.rtf;
    runner_options.start_paused = options.paused;
    if (!autosave.empty()) {
        runner_options.persist = [autosave](const Mission& m, std::uint64_t) {
            write_file_durably(autosave, mission_to_json(m).dump(2) + "\n");
        };
    }
    runner_options.threads = options.threads;
    Runner runner(mission, runner_options);

    const bool window = options.console == ConsoleMode::window ||
                        (options.console == ConsoleMode::automatic && has_display());
    WebConsole web_console(
        options.console == ConsoleMode::none
            ? "this server was started with --console none"
            : "the console is in a desktop window on the server; start shoal serve with "
              "--headless to use it from a browser");
    RemoteConsoleOptions remote;
    remote.mission_path = options.mission;
    remote.width = size.width;
    remote.height = size.height;
    const bool headless = options.console == ConsoleMode::headless ||
                          (options.console == ConsoleMode::automatic && !window);
    if (headless) web_console.start(runner, remote);

    ServerOptions server_options;
    server_options.host = options.listen;
    server_options.port = options.port;
    server_options.token = token;
    server_options.allow_hosts = options.allow_hosts;
    server_options.console = &web_console;
    HttpServer server(runner, server_options);

    std::fprintf(stderr, "shoal serve: mission '%s' (%zu followers), %s, rtf %g%s; console %s\n",
                 mission.name.c_str(), mission.vehicles.followers.size(),
                 options.paused ? "paused" : "running", options.rtf,
                 token.empty() ? "" : ", bearer token required for every API route",
                 window     ? "in a window"
                 : headless ? "in the browser at the URL below"
                            : "off");
    if (resumed)
        std::fprintf(stderr, "shoal serve: resumed the mission autosaved in %s\n",
                     autosave.c_str());
    if (!autosave.empty())
        std::fprintf(stderr, "shoal serve: every accepted edit is saved to %s\n", autosave.c_str());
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
        RunnerCommands commands(runner);
        ConsoleOptions console_options;
        console_options.mission_path = options.mission;
        Console console(runner, commands, console_options);
        WindowOptions window_options;
        window_options.title = "shoal console: " + mission.name;
        window_options.width = size.width;
        window_options.height = size.height;
        window_options.close = &close;
        try {
            run_window(console, window_options);
            if (!close) {  // closed by hand: stop too
                window_closed = true;
                pthread_kill(waiter.native_handle(), SIGTERM);
            }
        } catch (const NoDisplay& e) {
            std::fprintf(stderr,
                         "shoal serve: no window (%s); serving the console to browsers instead\n",
                         e.what());
            web_console.start(runner, remote);
        }
        waiter.join();
    } else {
        sigwait(&signals, &received);
    }
    std::fprintf(stderr, "shoal serve: %s, stopping\n",
                 window_closed        ? "window closed"
                 : received == SIGINT ? "SIGINT"
                                      : "SIGTERM");
    server.stop();
    web_console.stop();
    if (recorder) {
        const RecorderStats r = recorder->finish();
        if (!r.error.empty()) std::fprintf(stderr, "shoal serve: recording %s stopped early: %s\n", options.record.c_str(), r.error.c_str());
        std::fprintf(stderr, "shoal serve: recorded %ld samples, %ld mission changes to %s (%.2f MB)%s\n", r.samples,
                     r.mission_changes, options.record.c_str(), static_cast<double>(r.bytes) / 1e6,
                     r.dropped > 0 ? (", " + std::to_string(r.dropped) + " samples dropped").c_str() : "");
    }
    return 0;
}

}  // namespace shoal
