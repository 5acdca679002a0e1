// The shipped missions (missions/ of the source tree) as the tests load them, by their path under
// missions/.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "sim/mission/mission_json.hpp"

namespace shoal {

inline std::string shipped_mission_path(const std::string& relative) {
    return std::string(SHOAL_SOURCE_DIR) + "/missions/" + relative;
}

inline Mission shipped_mission(const std::string& relative) {
    return load_mission_file(shipped_mission_path(relative));
}

// The article's scenario as shipped (docs/scenario.md, section 9).
inline Mission paper_mission() {
    return shipped_mission("paper.json");
}

// The same, ending at t_end (s).
inline Mission paper_until(double t_end) {
    Mission m = paper_mission();
    m.time.end = t_end;
    return m;
}

// The article read literally (docs/scenario.md, section 9), as its JSON.
inline nlohmann::json literal_mission_json() {
    return mission_to_json(make_paper_literal_mission());
}

}  // namespace shoal
