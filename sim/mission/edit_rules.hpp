// What may change in a mission while its world keeps running: the rule every live edit and
// every timeline action is checked against.
#pragma once

#include <optional>
#include <string>

#include "sim/mission/mission.hpp"

namespace shoal {

// What a live edit may not change, since the world it is applied to keeps running: the number
// and names of the followers, the integration step and the sampling period (a new mission
// changes those). The path and the reason of the first such change, or nothing.
struct LiveEditRefusal {
    std::string path, reason;
};
std::optional<LiveEditRefusal> live_edit_refusal(const Mission& running, const Mission& edited);

}  // namespace shoal
