// What `shoal serve` and `shoal replay --headless | --console MODE` share: a run (a live Runner
// or a recording played back) shown in a desktop window or to browsers, behind the HTTP API,
// until SIGINT or SIGTERM (or the window closing).
#pragma once

#include <signal.h>

#include <functional>
#include <string>
#include <vector>

#include "app/serve.hpp"
#include "app/size.hpp"
#include "sim/live/runner.hpp"
#include "sim/live/timeline.hpp"

namespace shoal {

// Blocks SIGINT and SIGTERM in the calling thread, and so in every thread started after it: they
// wait for present() instead of killing the process mid-step. Call it before any thread starts.
sigset_t block_stop_signals();

struct PresentOptions {
    std::string command;  // "shoal serve", for messages
    ConsoleMode console = ConsoleMode::automatic;
    std::string listen = "127.0.0.1";
    int port = 8080;
    std::string token;
    std::vector<std::string> allow_hosts;
    Size size;
    std::string mission_path;  // the console's mission panel opens and saves here
    // A served console opens and saves only names in this folder (sim/io/missions_folder.hpp);
    // its mission panel shows mission_path's name when the file is in it. The window keeps paths.
    std::string missions_dir;
    std::string window_title;
    Timeline* timeline = nullptr;  // a recording played back: its timeline bar
    // --compare-with PATH: a recording or `shoal run --out` folder the plots compare with from
    // the start (sim/live/compare_slot.hpp); the console and PUT /compare then take names in
    // missions_dir.
    std::string compare_with;
    std::string read_only;  // ServerOptions::read_only
    // Told where the console went (in a window, to browsers, nowhere) before the URL is printed.
    std::function<void(const char* where)> started;
};

// Serves `run` and its console as asked; prints "listening on URL" on stdout once the server
// listens. Returns what stopped it: "SIGINT", "SIGTERM" or "window closed".
std::string present(RunSource& run, const PresentOptions& options, const sigset_t& signals);

}  // namespace shoal
