// `shoal serve`: the live simulation behind the HTTP API and its console until SIGINT or SIGTERM.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "app/mission_argument.hpp"

namespace shoal {

// Where the console is drawn. `automatic`: in a desktop window when there is a display
// ($DISPLAY or $WAYLAND_DISPLAY), else off-screen for browsers, as `headless`.
enum class ConsoleMode { automatic, headless, window, none };
// --console's names for them (serve and replay): auto, headless, window, none.
std::map<std::string, ConsoleMode> console_mode_names();
inline constexpr const char* kConsoleModeHelp =
    "where the console is drawn: auto (a window if there is a display, else headless), headless "
    "(off-screen, served to browsers at the printed URL), window, none";
inline constexpr const char* kCompareWithHelp =
    "a recording (.mcap) or a `shoal run --out` folder for the plots to compare with, drawn "
    "dashed (docs/console.md, \"Compare runs\")";

struct ServeOptions {
    MissionArgument mission;  // the mission file and its --set changes
    std::string listen = "127.0.0.1";
    int port = 8080;         // 0: any free port (printed)
    std::string token;       // --token or SHOAL_TOKEN
    std::string token_file;  // --token-file: the token is its first line (kept out of ps and logs)
    std::vector<std::string> allow_hosts;  // --allow-host: Host names answered besides loopback
    double rtf = 1.0;                      // 0: as fast as possible
    int threads = 1;  // --threads: the simulation's parallel stages (same bits for any count)
    bool paused = false;
    std::size_t history = 4000;  // samples kept for GET /history
    // The live mission, written durably at every accepted revision: empty for the default,
    // state_folder(mission)/autosave.json (beside a copy of the mission as started); "off": none.
    std::string autosave;
    bool resume = false;  // start from the autosaved mission when there is one
    // --missions-dir: where a served console opens and saves (names only); empty: the mission's
    // own folder.
    std::string missions_dir;
    ConsoleMode console = ConsoleMode::automatic;
    std::string size = "1600x900";  // the console's first size (the browser's window then sets it)
    std::string record;             // --record FILE: the session to MCAP (record/recorder.hpp)
    bool record_messages = false;
    int foxglove_port = -1;    // --foxglove [PORT]: the run over foxglove.websocket.v1; -1: off
    std::string compare_with;  // --compare-with PATH (PresentOptions::compare_with)
};

// Where `shoal serve MISSION` keeps its state by default: $SHOAL_STATE_DIR, else
// $XDG_STATE_HOME/shoal (~/.local/state/shoal), then a folder per mission file (its name and a
// hash of its absolute path).
std::string state_folder(const std::string& mission_path);

// Returns the exit code; throws MissionError for a refused mission (main turns it into exit 2).
int cmd_serve(const ServeOptions& options);

}  // namespace shoal
