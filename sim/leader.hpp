// The leader's planned spiral dive (SCENARIO.md section 1); ideal: p_0'' = U_0 exactly.
#pragma once

#include <cmath>

#include "control/types.hpp"
#include "sim/mission.hpp"

namespace shoal {

struct LeaderState {
    Vec5 p, v, U;
};

inline LeaderState leader_state(const LeaderSpec& s, double t) {
    const double R = s.radius, w = s.omega, c = s.climb;
    const double cw = std::cos(w * t), sw = std::sin(w * t);
    LeaderState l;
    l.p << R * cw, R * sw, c * t, -std::atan(c / (R * w)), w * t + M_PI / 2.0;
    l.v << -R * w * sw, R * w * cw, c, 0.0, w;
    l.U << -R * w * w * cw, -R * w * w * sw, 0.0, 0.0, 0.0;
    return l;
}

}  // namespace shoal
