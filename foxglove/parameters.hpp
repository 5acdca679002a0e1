// The mission's live parameters as Foxglove's parameters capability shows them: the controller's
// gains and powers and the trigger's thresholds, named by their JSON paths ("controller.kappa1",
// "trigger.kappa4"), the fields of sim/mission/mission_fields.hpp that are plain numbers.
// Setting them is a live edit like any other: the edited mission is checked by validate_mission
// and sent to the runner, which applies it between two steps or refuses it.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

struct LiveParameter {
    std::string name;  // "controller.kappa1"
    double value = 0;
};

// A setParameters that names no live parameter, or sets one to something other than a number.
struct ParameterError : std::runtime_error {
    ParameterError(std::string name_, const std::string& message)
        : std::runtime_error(message), name(std::move(name_)) {}
    std::string name;
};

// Every live parameter of `m`, in the order of mission_fields.hpp.
std::vector<LiveParameter> live_parameters(const Mission& m);
// Those of `names` (all of them when empty); unknown names are left out, as the protocol asks.
std::vector<LiveParameter> live_parameters(const Mission& m, const std::vector<std::string>& names);
// `m` with the parameters set; throws ParameterError for an unknown name or a non-finite value
// (the mission's own ranges are validate_mission's to check).
Mission with_parameters(Mission m, const std::vector<LiveParameter>& set);

}  // namespace shoal
