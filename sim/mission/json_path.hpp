// The mission path syntax shared by sweeps (docs/sweeps.md) and `--set` (docs/missions.md):
// keys joined by dots, array indices in brackets, e.g. "vehicles.followers[0].eta[2]".
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace shoal {

// "a.b[2].c" -> "/a/b/2/c"; throws std::invalid_argument naming what is malformed.
nlohmann::json::json_pointer json_path_pointer(const std::string& path);

}  // namespace shoal
