// Missions as JSON files: strict loading (every refusal names the JSON path and the reason),
// canonical saving (load then save gives the same mission).
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "sim/mission/mission.hpp"
#include "sim/mission/mission_document.hpp"

namespace shoal {

// A refused mission: `path` is a JSON pointer-like path such as "controller.kappa1" or
// "topology.adjacency[2][3]"; `reason` says what is wrong with the value there.
class MissionError : public std::runtime_error {
  public:
    MissionError(std::string path, std::string reason)
        : std::runtime_error(path + ": " + reason),
          path_(std::move(path)),
          reason_(std::move(reason)) {}
    const std::string& path() const { return path_; }
    const std::string& reason() const { return reason_; }

  private:
    std::string path_;
    std::string reason_;
};

// Parses and validates; throws MissionError. Keys absent from the JSON take the defaults of
// `Mission` (the practical scheme), or the article's for the nine switches of a mission that
// says `"scheme": "literal"`; unknown keys are refused, and so is `extends`, which only a
// mission read from a file can resolve. `folder` is where a gridded current's file is read from
// (a mission file's folder; empty: no file is read).
Mission mission_from_json(const nlohmann::json& j, const std::string& folder = {});
// Also MissionError for I/O and syntax, and for a file that is not regular or is over
// kMaxMissionFileBytes (sim/io/file_rules.hpp). Resolves the file's `extends` chain, then
// applies `overrides` (sim/mission/mission_document.hpp).
Mission load_mission_file(const std::string& path,
                          const std::vector<MissionOverride>& overrides = {});
// A mission's JSON text, as from a file named `source` (refusals of its syntax name it); its
// `extends` is read with `read`, and refused when there is none.
Mission mission_from_text(std::string_view text, const std::string& source,
                          const MissionSourceReader& read = {});

// One follower's fields edited as JSON (any of name, eta, nu, offset, e.g. {"offset": [...]}),
// read as the loader reads them (refusals at vehicles.followers[i].KEY), then validated. Works
// the same for a listed and a generated fleet (whose file then records the follower as an
// override). Throws MissionError; std::out_of_range for an index past the fleet.
Mission edit_follower(const Mission& base, std::size_t index, const nlohmann::json& fields);

// Every field, in a fixed order.
nlohmann::json mission_to_json(const Mission& m);
// Writes durably (write_file_durably, sim/io/durable_file.hpp); throws MissionError naming the
// file, for a target that is not a regular file too.
std::string mission_file_text(const Mission& m);
void save_mission_file(const Mission& m, const std::string& path);

// Whole-mission checks that do not depend on JSON (topology reachable, T/h whole, ...);
// mission_from_json calls it. Throws MissionError with the path of the offending field.
void validate_mission(const Mission& m);

// Conditions of the article's theorems that the mission breaks (accepted, but reported):
// e.g. "Theorem 4: rho4/rho3 = 0.333 != rho2/(2 rho1 - rho2) = 0.333".
std::vector<std::string> theorem_warnings(const Mission& m);

}  // namespace shoal
