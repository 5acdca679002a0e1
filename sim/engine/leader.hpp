// The leader's planned spiral dive (docs/scenario.md section 1); ideal: p_0'' = U_0 exactly.
// The heading is w t + pi/2 for the article's counter-clockwise circle (w > 0) and w t - pi/2
// for a clockwise one, so that it always points along the horizontal velocity.
#pragma once

#include <cmath>

#include "control/types.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

struct LeaderState {
    Vec5 p, v, U;
};

inline LeaderState leader_state(const LeaderSpec& s, double t) {
    const double R = s.radius, w = s.omega, c = s.climb;
    const double cw = std::cos(w * t), sw = std::sin(w * t);
    LeaderState l;
    l.p << R * cw, R * sw, c * t, -std::atan(c / (R * w)), w * t + std::copysign(M_PI / 2.0, w);
    l.v << -R * w * sw, R * w * cw, c, 0.0, w;
    l.U << -R * w * w * cw, -R * w * w * sw, 0.0, 0.0, 0.0;
    return l;
}

}  // namespace shoal
