// A mission document before it is read (docs/missions.md, "Missions built on missions"): a
// file's JSON with its `extends` chain resolved, each child applied to its parent as a JSON
// merge patch (RFC 7386), then the command line's `--set PATH=VALUE` overrides.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace shoal {

// Longest `extends` chain: deep enough for any layering of missions, short enough that a
// hostile chain is refused before it costs anything.
inline constexpr std::size_t kMaxExtendsDepth = 16;

// What an `extends` names, read: its JSON text, and an identity that tells two spellings of one
// file from two files (a canonical path, or a name in a missions folder). Throws
// std::exception naming the reason when the file may not or cannot be read.
struct MissionSource {
    std::string identity;
    std::string text;
};
using MissionSourceReader =
    std::function<MissionSource(const std::string& name, const std::string& from_identity)>;

// Files relative to the folder of the mission that names them (read_regular_file's rules).
MissionSourceReader file_source_reader();

// Resolves `doc`'s `extends` chain; `identity` is doc's own. Throws MissionError at "extends"
// for a name that is not a string, a file that cannot be read or parsed, a cycle (naming the
// files around it) or a chain deeper than kMaxExtendsDepth.
nlohmann::json resolve_extends(nlohmann::json doc, const std::string& identity,
                               const MissionSourceReader& read);

// One `--set PATH=VALUE`: the path in the sweeps' syntax (sim/mission/json_path.hpp), the value
// as JSON, or as a string when it is not JSON (`--set trigger.holds=control`).
struct MissionOverride {
    std::string path;
    nlohmann::json value;
};
// Throws MissionError at "--set" for a missing '=' or a malformed path.
MissionOverride parse_mission_override(const std::string& argument);
// Sets each value at its path, creating the objects on the way, as if the file had said so.
// Throws MissionError at "--set PATH" when the path runs through a value that is not an
// object or an array, or past an array's end.
void apply_overrides(nlohmann::json& doc, const std::vector<MissionOverride>& overrides);

}  // namespace shoal
