#include "fuzz/support.hpp"

#include "sim/mission/mission_json.hpp"

namespace shoal::fuzz {

const Mission& paper_mission() {
    static const Mission m =
        load_mission_file(std::string(SHOAL_SOURCE_DIR) + "/missions/paper.json");
    return m;
}

std::string check_world(const WorldState& s) {
    if (s.status != RunStatus::running) return "";
    if (!s.eta.allFinite() || !s.nu.allFinite() || !std::isfinite(s.t)) {
        return "a running world holds a non-finite state at t = " + std::to_string(s.t);
    }
    return "";
}

}  // namespace shoal::fuzz
