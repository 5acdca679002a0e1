// The mission a command names and its one-off changes: `MISSION [--set PATH=VALUE]...`
// (docs/missions.md, "Missions built on missions"), the same for run, bounds, validate, serve,
// snapshot and console.
#pragma once

#include <string>
#include <vector>

#include "sim/mission/mission_json.hpp"

namespace CLI {
class App;
}

namespace shoal {

struct MissionArgument {
    std::string path;
    std::vector<std::string> sets;  // PATH=VALUE, in the order given
    // Throws MissionError: for a malformed --set at "--set", else as load_mission_file.
    Mission load() const;
    std::vector<MissionOverride> overrides() const;
};

// Adds the positional MISSION (described as `what`) and the repeatable --set to `command`.
void add_mission_argument(CLI::App& command, MissionArgument& argument, const std::string& what);

}  // namespace shoal
