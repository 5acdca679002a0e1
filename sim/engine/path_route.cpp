#include "sim/engine/path_route.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace shoal {

namespace {

// Legs closer to a straight line than this need no arc; closer to a reversal they cannot have one.
constexpr double kStraight = 1e-9;
constexpr double kReversal = 1e-3;

std::string metres(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g m", x);
    return text;
}

// The turnaround laid after `end` when the route reverses there (docs/modelling.md): a square of
// side 2 rho beyond it, to the left of the arrival direction, whose rounded corners are quarter
// circles of radius rho; the leader comes back through `end` onto the reversed legs.
void add_turnaround(std::vector<RoutePoint>& out, const RoutePoint& end, const Vec3& arrival,
                    double rho, double speed) {
    Vec3 d(arrival.x(), arrival.y(), 0.0);
    if (d.norm() < kStraight) {
        throw RouteError{end.index, "the route cannot turn around after a vertical leg"};
    }
    d.normalize();
    const Vec3 n(-d.y(), d.x(), 0.0);
    const std::string name =
        "the turnaround after waypoints[" + std::to_string(std::max(end.index, 0)) + "]";
    RoutePoint p = end;
    p.speed = speed;
    p.leg = name;
    out.push_back(p);
    const Vec3 corners[] = {end.at + 2 * rho * d, end.at + 2 * rho * (d + n), end.at + 2 * rho * n};
    for (const Vec3& corner : corners) {
        out.push_back({corner, -1, speed, name, name});
    }
}

}  // namespace

LegRoute::LegRoute(std::vector<RoutePoint> points, RouteCorners corners, RouteEnd end) : end_(end) {
    if (points.size() < 2) throw RouteError{-1, "a route needs at least two waypoints"};
    if (end == RouteEnd::loop && points.size() < 3) {
        throw RouteError{-1, "a loop needs at least three waypoints"};
    }
    if (end == RouteEnd::reverse) {
        // Out, the turnaround, back through the last waypoint on the reversed legs, the
        // turnaround at the first, and round again: a closed route.
        const double rho = corners.radius > 0 ? corners.radius : corners.smoothing;
        const std::size_t last = points.size() - 1;
        std::vector<RoutePoint> laid(points.begin(), points.end() - 1);
        add_turnaround(laid, points[last], points[last].at - points[last - 1].at, rho,
                       points[last - 1].speed);
        for (std::size_t k = last; k >= 1; --k) {
            RoutePoint back = points[k];
            back.speed = points[k - 1].speed;
            back.leg = "leg waypoints[" + std::to_string(k) + "] -> waypoints[" +
                       std::to_string(k - 1) + "]";
            laid.push_back(back);
        }
        add_turnaround(laid, points[0], points[0].at - points[1].at, rho, points[0].speed);
        points = std::move(laid);
    }
    lay(points, corners, end != RouteEnd::hold);
}

void LegRoute::lay(const std::vector<RoutePoint>& points, RouteCorners corners, bool closed) {
    const std::size_t k_points = points.size();
    const std::size_t legs = closed ? k_points : k_points - 1;
    std::vector<Vec3> dir(legs);
    std::vector<double> length(legs);
    for (std::size_t i = 0; i < legs; ++i) {
        const Vec3 step = points[(i + 1) % k_points].at - points[i].at;
        length[i] = step.norm();
        if (!(length[i] > kStraight)) {
            throw RouteError{points[(i + 1) % k_points].index,
                             "is the same point as the waypoint before it (" + points[i].leg +
                                 " has no length)"};
        }
        dir[i] = step / length[i];
    }
    // tangent[i]: how much of each leg the arc at point i takes; radius[i], angle[i] its arc.
    std::vector<double> tangent(k_points, 0.0), radius(k_points, 0.0), angle(k_points, 0.0);
    for (std::size_t i = 0; i < k_points; ++i) {
        if (!closed && (i == 0 || i + 1 == k_points)) continue;
        const Vec3& in = dir[(i + legs - 1) % legs];
        const Vec3& out = dir[i % legs];
        const double phi = std::acos(std::clamp(in.dot(out), -1.0, 1.0));
        if (phi < kStraight) continue;
        if (phi > M_PI - kReversal) {
            throw RouteError{points[i].index,
                             "the route turns back on itself here; a turn needs room "
                             "(use end \"reverse\" to fly a route back)"};
        }
        angle[i] = phi;
        if (corners.radius > 0) {
            radius[i] = corners.radius;
            tangent[i] = corners.radius * std::tan(phi / 2);
        } else {
            tangent[i] = corners.smoothing;
            radius[i] = corners.smoothing / std::tan(phi / 2);
        }
    }
    for (std::size_t i = 0; i < legs; ++i) {
        const std::size_t next = (i + 1) % k_points;
        const double needed = tangent[i] + tangent[next];
        if (needed > length[i] * (1 + 1e-9)) {
            throw RouteError{points[next].index,
                             points[i].leg + " is " + metres(length[i]) +
                                 " long, but the turns at its ends take " + metres(needed) +
                                 " of it: the turn radius is too large for this leg"};
        }
    }
    double t = 0;
    const auto add = [&](Piece p) {
        if (!(p.length > 0)) return;
        p.t0 = t;
        p.duration = p.length / p.speed;
        t += p.duration;
        pieces_.push_back(std::move(p));
    };
    for (std::size_t i = 0; i < legs; ++i) {
        const std::size_t next = (i + 1) % k_points;
        Piece line;
        line.kind = Piece::line;
        line.a = points[i].at + tangent[i] * dir[i];
        line.dir = dir[i];
        line.length = std::max(0.0, length[i] - tangent[i] - tangent[next]);
        line.speed = points[i].speed;
        line.name = points[i].leg;
        add(line);
        if (tangent[next] > 0) {
            const Vec3& out = dir[next % legs];
            Piece arc;
            arc.kind = Piece::arc;
            arc.a = points[next].at - tangent[next] * dir[i];
            arc.dir = dir[i];
            arc.normal = (out - dir[i].dot(out) * dir[i]).normalized();
            arc.radius = radius[next];
            arc.angle = angle[next];
            arc.length = radius[next] * angle[next];
            arc.speed = points[next].speed;
            arc.name = points[next].corner;
            add(arc);
        }
    }
    if (!closed) {
        // The stop at the last waypoint: the last stretch of the last leg flown at a constant
        // deceleration v^2 / (2 rho) (half a turn's centripetal acceleration), over rho.
        Piece& last = pieces_.back();
        const double rho = corners.radius > 0 ? corners.radius : corners.smoothing;
        const double reach = last.kind == Piece::line ? std::min(rho, last.length) : 0.0;
        if (reach > 0) {
            Piece stop = last;
            stop.kind = Piece::stop;
            last.length -= reach;
            last.duration = last.length / last.speed;
            t = last.t0 + last.duration;
            stop.a = last.a + last.length * last.dir;
            stop.length = reach;
            stop.t0 = t;
            stop.duration = 2 * reach / stop.speed;
            stop.name = "the stop at the last waypoint";
            t += stop.duration;
            pieces_.push_back(stop);
        }
    }
    duration_ = t;
}

const LegRoute::Piece& LegRoute::piece_at(double t) const {
    const auto it = std::upper_bound(pieces_.begin(), pieces_.end(), t,
                                     [](double x, const Piece& p) { return x < p.t0; });
    return it == pieces_.begin() ? pieces_.front() : *(it - 1);
}

const std::string& LegRoute::name_at(double t) const {
    if (periodic()) t -= duration_ * std::floor(t / duration_);
    return piece_at(t).name;
}

Vec3 LegRoute::at(double t) const {
    if (periodic()) {
        t -= duration_ * std::floor(t / duration_);
    } else if (t < 0) {
        const Piece& first = pieces_.front();
        return first.a + first.speed * t * first.dir;
    }
    const Piece& p = piece_at(t);
    const double tau = std::min(t - p.t0, p.duration);
    switch (p.kind) {
        case Piece::line:
            return p.a + p.speed * tau * p.dir;
        case Piece::arc: {
            const double alpha = p.speed * tau / p.radius;
            return p.a + p.radius * std::sin(alpha) * p.dir +
                   p.radius * (1 - std::cos(alpha)) * p.normal;
        }
        case Piece::stop:
            return p.a + (p.speed * tau - p.speed * p.speed * tau * tau / (4 * p.length)) * p.dir;
    }
    return p.a;
}

}  // namespace shoal
