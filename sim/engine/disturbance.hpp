// External disturbances (article Section 4, docs/scenario.md section 1): per DOF, time segments of
// muparser expressions of t, in the mission's frame, plus optional Gaussian noise per step.
#pragma once

#include <array>
#include <vector>

#include "control/types.hpp"
#include "sim/engine/expression.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

class DisturbanceProfile {
  public:
    DisturbanceProfile() = default;                            // no disturbance
    explicit DisturbanceProfile(const DisturbanceSpec& spec);  // throws std::invalid_argument
    // The noise-free 5-vector at time t; a DOF past its last segment is 0.
    Vec5 operator()(double t) const;

  private:
    struct Segment {
        double until;
        TimeExpression expression;
    };
    std::array<std::vector<Segment>, 5> dofs_;
};

}  // namespace shoal
