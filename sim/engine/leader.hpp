// The leader's planned path p_0(t), v_0 = p_0' and U_0 = p_0'' for all five DOF (docs/scenario.md
// section 1; docs/modelling.md, "Leader paths"). The leader is ideal: it flies the path exactly.
// The article's spiral is evaluated in closed form; every other kind is sampled at model build
// and flown on a quintic spline through the samples (sim/engine/path_spline.hpp), so that a step
// costs about as much as the spiral's.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "control/types.hpp"
#include "sim/engine/path_route.hpp"
#include "sim/engine/path_spline.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

struct LeaderState {
    Vec5 p, v, U;
};

// The article's spiral dive; ideal: p_0'' = U_0 exactly. The heading is w t + pi/2 for the
// article's counter-clockwise circle (w > 0) and w t - pi/2 for a clockwise one, so that it always
// points along the horizontal velocity.
inline LeaderState spiral_state(const LeaderSpec& s, double t) {
    const double R = s.radius, w = s.omega, c = s.climb;
    const double cw = std::cos(w * t), sw = std::sin(w * t);
    LeaderState l;
    l.p << R * cw, R * sw, c * t, -std::atan(c / (R * w)), w * t + std::copysign(M_PI / 2.0, w);
    l.v << -R * w * sw, R * w * cw, c, 0.0, w;
    l.U << -R * w * w * cw, -R * w * w * sw, 0.0, 0.0, 0.0;
    return l;
}

// A path that cannot be flown: `field` is the key under leader.path that is wrong
// ("waypoints[3]", "lane_spacing", "x", "samples[12]"), what() says why.
struct PathError : std::invalid_argument {
    PathError(std::string key, const std::string& why)
        : std::invalid_argument(why), field(std::move(key)) {}
    std::string field;
};

// The largest |U_0| component over the path (one period of a closed one) and what sets it.
struct PathPeak {
    double value = 0;   // m/s^2 (x, y, z) or rad/s^2 (theta, psi)
    int dof = 0;        // 0..4: x y z theta psi
    double t = 0;       // s
    std::string where;  // "the turn at waypoints[2]", "t = 12.5 s", "the whole spiral"
};
// Of the position (x, y, z) and of the angles (theta, psi) apart: their units differ, and the
// angles' peak sits where a turn begins or ends (its rate changes), the position's in the turn.
struct PathPeaks {
    PathPeak position, angle;
};

class LeaderPath {
  public:
    LeaderPath() = default;  // the default spiral
    // `duration`: the run's length, how far an expression is sampled. Throws PathError.
    LeaderPath(const LeaderSpec& spec, double duration);

    LeaderState at(double t) const { return spline_ ? sampled_at(t) : spiral_state(spec_, t); }

    PathKind kind() const { return spec_.path.kind; }
    // Where the samples are (one period of a closed path), for drawing and the bounds.
    double span() const;
    double sample_step() const { return spline_ ? spline_->step() : 0.0; }
    PathPeaks peak_accelerations() const;
    // What is flown at t: a leg or turn of a route, else the time (or the sample) itself.
    std::string name_at(double t) const;

  private:
    LeaderState sampled_at(double t) const;

    LeaderSpec spec_;
    std::optional<PathSpline> spline_;
    std::optional<LegRoute> route_;
    double period_ = 0;          // > 0: the path repeats after it
    double yaw_per_period_ = 0;  // psi gained per period (a whole number of turns)
};

// One evaluation of a mission's leader (a fleet's start, a test): the spiral directly, any other
// path sampled for it. Throws PathError. The engine evaluates the Model's LeaderPath instead.
inline LeaderState leader_state(const LeaderSpec& s, double t) {
    if (s.path.kind == PathKind::spiral) return spiral_state(s, t);
    return LeaderPath(s, std::max(t, 0.0)).at(t);
}

}  // namespace shoal
