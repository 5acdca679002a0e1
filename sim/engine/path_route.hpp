// A waypoint route laid as straight legs joined by circular arcs, flown at the legs' speeds
// (docs/modelling.md, "Leader paths"). Each corner is an arc tangent to both legs: of the turn
// radius, or of the radius that takes the smoothing length from either leg. What happens after
// the last waypoint (hold, loop, reverse) is laid here too, so that the position is a function of
// time alone: the leader path samples it and smooths it (sim/engine/path_spline.hpp).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace shoal {

using Vec3 = Eigen::Vector3d;

// A corner of the polyline and the leg that starts there (its speed and its name).
struct RoutePoint {
    Vec3 at;
    int index = -1;      // the waypoint it is in the mission, -1 for a laid one (a turnaround)
    double speed = 1.0;  // of the leg from this point to the next, m/s
    std::string leg;     // "leg waypoints[0] -> waypoints[1]", for the bounds
    std::string corner;  // "turn at waypoints[1]"
};

enum class RouteEnd { hold, loop, reverse };

struct RouteCorners {
    double radius = 0;     // > 0: every corner's arc has this radius
    double smoothing = 0;  // > 0 instead: every arc takes this length from either leg
};

// A route failure at one of the points (index into the given points), or -1 for the route.
struct RouteError {
    int point = -1;
    std::string what;
};

class LegRoute {
  public:
    // Throws RouteError: fewer than two points, a zero-length leg, an arc that does not fit
    // its legs, a leg that turns back on itself.
    LegRoute(std::vector<RoutePoint> points, RouteCorners corners, RouteEnd end);

    double duration() const { return duration_; }  // one period when periodic, else to the stop
    bool periodic() const { return end_ != RouteEnd::hold; }
    // Position at t: before 0 along the first leg, after the stop at the last point (hold), or
    // t modulo the period.
    Vec3 at(double t) const;
    // The name of what is flown at t (a leg, a turn, the stop, a turnaround).
    const std::string& name_at(double t) const;

  private:
    struct Piece {
        enum Kind { line, arc, stop } kind = line;
        Vec3 a;       // start
        Vec3 dir;     // line, stop: unit direction; arc: the start tangent u1
        Vec3 normal;  // arc: unit, towards the centre
        double radius = 0, angle = 0;
        double length = 0, speed = 1, t0 = 0, duration = 0;
        std::string name;
    };
    const Piece& piece_at(double t) const;
    void lay(const std::vector<RoutePoint>& points, RouteCorners corners, bool closed);

    std::vector<Piece> pieces_;
    RouteEnd end_;
    double duration_ = 0;
};

}  // namespace shoal
