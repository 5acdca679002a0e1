// `shoal serve`: the live simulation behind the HTTP API and its console until SIGINT or SIGTERM.
#pragma once

#include <cstddef>
#include <string>

namespace shoal {

// Where the console is drawn. `automatic`: in a desktop window when there is a display
// ($DISPLAY or $WAYLAND_DISPLAY), else off-screen for browsers, as `headless`.
enum class ConsoleMode { automatic, headless, window, none };

struct ServeOptions {
    std::string mission;  // mission file
    std::string listen = "127.0.0.1";
    int port = 8080;    // 0: any free port (printed)
    int threads = 1;    // the simulation's parallel stages
    std::string token;  // --token or SHOAL_TOKEN
    double rtf = 1.0;   // 0: as fast as possible
    bool paused = false;
    std::size_t history = 4000;  // samples kept for GET /history
    ConsoleMode console = ConsoleMode::automatic;
    std::string size = "1600x900";   // the console's first size (the browser's window then sets it)
    std::string record;              // --record FILE: the session to MCAP (record/recorder.hpp)
    bool record_messages = false;
};

// Returns the exit code; throws MissionError for a refused mission (main turns it into exit 2).
int cmd_serve(const ServeOptions& options);

}  // namespace shoal
