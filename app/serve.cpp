// `shoal serve`: loads the mission, starts the Runner, the console and the HTTP server, prints
// "listening on URL" on stdout (scripts and tests read the port from it when --port 0), and
// waits for SIGINT or SIGTERM (or the console window closing) to stop them all cleanly.
#include "app/serve.hpp"

#include <signal.h>

#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <stdexcept>

#include "app/present.hpp"
#include "app/size.hpp"
#include "foxglove/bridge.hpp"
#include "record/recorder.hpp"
#include "sim/io/durable_file.hpp"
#include "sim/io/file_rules.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "web/limits.hpp"

namespace shoal {

namespace {

// The bearer token: --token (or SHOAL_TOKEN), or the first line of --token-file. Never printed.
std::string read_token(const ServeOptions& o) {
    if (o.token_file.empty()) return o.token;
    if (!o.token.empty())
        throw std::runtime_error("give --token (or SHOAL_TOKEN) or --token-file, not both");
    const std::string text = read_regular_file(o.token_file, 4096, "token file");
    std::string token = text.substr(0, text.find('\n'));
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
    std::string autosave = o.autosave;
    if (!autosave.empty()) {
        const std::filesystem::path parent = std::filesystem::path(autosave).parent_path();
        if (!parent.empty()) std::filesystem::create_directories(parent);
    } else {
        const std::filesystem::path folder = state_folder(o.mission.path);
        std::filesystem::create_directories(folder);
        if (!o.resume) {
            write_file_durably((folder / "mission.json").string(),
                               read_regular_file(o.mission.path, kMaxMissionFileBytes, "mission"));
        }
        autosave = (folder / "autosave.json").string();
    }
    check_write_target(autosave);
    if (const int removed = remove_leftover_temporaries(autosave); removed > 0) {
        std::fprintf(stderr,
                     "shoal serve: removed %d temporary file(s) beside %s left by a killed serve\n",
                     removed, autosave.c_str());
    }
    return autosave;
}

// The mission to start from: the autosave when resuming, else the mission file. An autosave
// that does not load is named as such, with the way to start from the mission instead.
Mission starting_mission(const ServeOptions& o, const std::string& autosave, bool resumed) {
    if (!resumed) return o.mission.load();
    try {
        return load_mission_file(autosave);
    } catch (const MissionError& e) {
        throw MissionError(e.path(), e.reason() + "\n  in the autosave " + autosave +
                                         " that --resume reads; to start from " + o.mission.path +
                                         " instead, serve it without --resume (the next accepted "
                                         "edit then replaces the autosave)");
    }
}

}  // namespace

std::map<std::string, ConsoleMode> console_mode_names() {
    return {{"auto", ConsoleMode::automatic},
            {"headless", ConsoleMode::headless},
            {"window", ConsoleMode::window},
            {"none", ConsoleMode::none}};
}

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
    const Mission mission = starting_mission(options, autosave, resumed);
    if (options.resume && !resumed) {
        std::fprintf(stderr, "shoal serve: nothing to resume (%s), starting from %s\n",
                     autosave.empty() ? "autosave is off" : ("no " + autosave).c_str(),
                     options.mission.path.c_str());
    }
    const std::string token = read_token(options);
    if (options.allow_hosts.size() > limits::kMaxAllowedHosts) {
        throw std::runtime_error("at most " + std::to_string(limits::kMaxAllowedHosts) +
                                 " --allow-host names");
    }
    const Size size = parse_size(options.size);

    // Blocked before any thread starts, so every thread inherits the mask and the signals wait
    // for present() instead of killing the process mid-step.
    const sigset_t signals = block_stop_signals();

    // Declared before the runner, so that it outlives the runner's thread, which calls it.
    std::optional<Recorder> recorder;
    if (!options.record.empty()) {
        RecorderOptions record;
        record.path = options.record;
        record.messages = options.record_messages;
        record.when_full = RecorderOptions::WhenFull::drop;  // never block the simulation
        recorder.emplace(record);
    }
    // Foxglove's bridge listens on loopback only: the WebSocket protocol has no token (tunnel
    // the port to reach it from elsewhere, docs/console.md).
    std::optional<FoxgloveBridge> foxglove;
    if (options.foxglove_port >= 0) {
        FoxgloveOptions f;
        f.port = options.foxglove_port;
        foxglove.emplace(f);
        std::printf("foxglove on ws://127.0.0.1:%d\n", foxglove->port());
        std::fflush(stdout);
    }
    RunObservers observers;
    if (recorder) observers.add(&*recorder);
    if (foxglove) observers.add(&*foxglove);
    RunnerOptions runner_options;
    runner_options.observer = observers.empty() ? nullptr : &observers;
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
    if (foxglove) foxglove->attach(runner);

    PresentOptions present_options;
    present_options.command = "shoal serve";
    present_options.console = options.console;
    present_options.listen = options.listen;
    present_options.port = options.port;
    present_options.token = token;
    present_options.allow_hosts = options.allow_hosts;
    present_options.size = size;
    present_options.mission_path = options.mission.path;
    present_options.missions_dir =
        options.missions_dir.empty()
            ? std::filesystem::absolute(options.mission.path).parent_path().string()
            : options.missions_dir;
    present_options.window_title = "shoal console: " + mission.name;
    present_options.compare_with = options.compare_with;
    present_options.started = [&](const char* where) {
        std::fprintf(stderr,
                     "shoal serve: mission '%s' (%zu followers), %s, rtf %g%s; console %s\n",
                     mission.name.c_str(), mission.vehicles.followers.size(),
                     options.paused ? "paused" : "running", options.rtf,
                     token.empty() ? "" : ", bearer token required for every API route", where);
        if (resumed)
            std::fprintf(stderr, "shoal serve: resumed the mission autosaved in %s\n",
                         autosave.c_str());
        if (!autosave.empty())
            std::fprintf(stderr, "shoal serve: every accepted edit is saved to %s\n",
                         autosave.c_str());
    };
    const std::string stopped = present(runner, present_options, signals);
    std::fprintf(stderr, "shoal serve: %s, stopping\n", stopped.c_str());
    if (foxglove) foxglove->detach();  // no more live edits from Foxglove once stopping
    if (recorder) {
        const RecorderStats r = recorder->finish();
        if (!r.error.empty())
            std::fprintf(stderr, "shoal serve: recording %s stopped early: %s\n",
                         options.record.c_str(), r.error.c_str());
        std::fprintf(
            stderr, "shoal serve: recorded %ld samples, %ld mission changes to %s (%.2f MB)%s\n",
            r.samples, r.mission_changes, options.record.c_str(),
            static_cast<double>(r.bytes) / 1e6,
            r.dropped > 0 ? (", " + std::to_string(r.dropped) + " samples dropped").c_str() : "");
    }
    return 0;
}

}  // namespace shoal
