#include "app/mission_argument.hpp"

#include <CLI/CLI.hpp>

namespace shoal {

std::vector<MissionOverride> MissionArgument::overrides() const {
    std::vector<MissionOverride> out;
    out.reserve(sets.size());
    for (const auto& s : sets) out.push_back(parse_mission_override(s));
    return out;
}

Mission MissionArgument::load() const {
    return load_mission_file(path, overrides());
}

void add_mission_argument(CLI::App& command, MissionArgument& argument, const std::string& what) {
    command.add_option("mission", argument.path, what)->required();
    command
        .add_option("--set", argument.sets,
                    "PATH=VALUE: change one field of the mission for this command (repeatable; "
                    "the sweeps' path syntax, the value as JSON)")
        ->take_all()
        ->allow_extra_args(false);
}

}  // namespace shoal
