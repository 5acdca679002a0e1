// Every non-spiral path as positions at a uniform time step, their direction as theta and psi,
// and a quintic spline through the five (docs/modelling.md, "Leader paths").
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <vector>

#include "sim/engine/expression.hpp"
#include "sim/engine/leader.hpp"
#include "sim/mission/limits.hpp"

namespace shoal {

namespace {

// The sample step: corners are rounded over about three steps, a turn of acceleration a is off
// by a step^2 / 4 (3 mm for 0.2 m/s^2). A long path takes a longer step so that its table stays
// within kMaxPieces pieces (240 bytes each).
constexpr double kStep = 0.25;
constexpr double kMaxPieces = 200000;
constexpr double kMaxSpan = 1e7;  // s: ten times the longest run

std::string seconds(double t) {
    char text[40];
    std::snprintf(text, sizeof text, "t = %.6g s", t);
    return text;
}

std::vector<RoutePoint> waypoint_points(const LeaderPathSpec& s) {
    std::vector<RoutePoint> points;
    const std::size_t n = s.waypoints.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Waypoint& w = s.waypoints[k];
        const std::size_t next = k + 1 < n ? k + 1 : 0;
        points.push_back(
            {Vec3(w.x, w.y, w.z), int(k), w.speed.value_or(s.speed),
             "leg waypoints[" + std::to_string(k) + "] -> waypoints[" + std::to_string(next) + "]",
             "the turn at waypoints[" + std::to_string(k) + "]"});
    }
    return points;
}

// The lanes as waypoints: lane j starts at origin + j spacing (at +90 deg of the heading) and
// runs along the heading (even j) or back (odd j).
std::vector<RoutePoint> lawnmower_points(const LeaderPathSpec& s) {
    const double rho = s.turn_radius > 0 && s.smoothing <= 0 ? s.turn_radius : s.smoothing;
    if (s.lanes > 1 && std::abs(s.lane_spacing) < 2 * rho * (1 - 1e-12)) {
        throw PathError("lane_spacing",
                        "the two quarter turns between lanes need a spacing of "
                        "at least 2 x " +
                            std::to_string(rho) + " m (the turn radius), got " +
                            std::to_string(s.lane_spacing) + " m");
    }
    const double needed = s.lanes > 2 ? 2 * rho : s.lanes == 2 ? rho : 0.0;
    if (s.lane_length < needed * (1 - 1e-12)) {
        throw PathError("lane_length", "the turns at a lane's ends take " + std::to_string(needed) +
                                           " m of it, longer than the lane (" +
                                           std::to_string(s.lane_length) + " m)");
    }
    const Vec3 along(std::cos(s.heading), std::sin(s.heading), 0.0);
    const Vec3 across(-along.y(), along.x(), 0.0);
    const Vec3 origin(s.origin[0], s.origin[1], s.depth);
    std::vector<RoutePoint> points;
    for (int j = 0; j < s.lanes; ++j) {
        const Vec3 start = origin + j * s.lane_spacing * across;
        const Vec3 a = j % 2 == 0 ? start : start + s.lane_length * along;
        const Vec3 b = j % 2 == 0 ? start + s.lane_length * along : start;
        const std::string lane = "lane " + std::to_string(j + 1);
        points.push_back({a, -1, s.speed, lane, "the turn into " + lane});
        points.push_back({b, -1, s.speed,
                          "the crossing from " + lane + " to lane " + std::to_string(j + 2),
                          "the turn at the end of " + lane});
    }
    return points;
}

LegRoute make_route(const LeaderPathSpec& s, std::vector<RoutePoint> points) {
    const RouteEnd end = s.end == PathEnd::hold   ? RouteEnd::hold
                         : s.end == PathEnd::loop ? RouteEnd::loop
                                                  : RouteEnd::reverse;
    RouteCorners corners;
    if (s.smoothing > 0) {
        corners.smoothing = s.smoothing;
    } else {
        corners.radius = s.turn_radius;
    }
    const bool lawnmower = s.kind == PathKind::lawnmower;
    try {
        return LegRoute(std::move(points), corners, end);
    } catch (const RouteError& e) {
        if (lawnmower) throw PathError(s.smoothing > 0 ? "smoothing" : "turn_radius", e.what);
        if (e.point < 0) throw PathError("waypoints", e.what);
        throw PathError("waypoints[" + std::to_string(e.point) + "]", e.what);
    }
}

// Linear between the samples, along the first segment before the first and at rest at the last
// after it; times counted from the first sample.
Vec3 sampled_position(const std::vector<PathSample>& s, double t) {
    const double at = s.front().t + t;
    const auto it = std::upper_bound(s.begin(), s.end(), at,
                                     [](double x, const PathSample& p) { return x < p.t; });
    if (it == s.end()) return Vec3(s.back().x, s.back().y, s.back().z);
    const std::size_t k = it == s.begin() ? 0 : std::size_t(it - s.begin()) - 1;
    const PathSample& a = s[k];
    const PathSample& b = s[k + 1];
    const double f = (at - a.t) / (b.t - a.t);
    return Vec3(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.z + f * (b.z - a.z));
}

double unwrap(double angle, double previous) {
    return previous + std::remainder(angle - previous, 2 * M_PI);
}

}  // namespace

LeaderPath::LeaderPath(const LeaderSpec& spec, double duration) : spec_(spec) {
    const LeaderPathSpec& s = spec.path;
    if (s.kind == PathKind::spiral) return;

    std::function<Vec3(double)> position;
    double span = 0;  // the time the samples must cover
    std::array<std::optional<TimeExpression>, 3> axes;
    switch (s.kind) {
        case PathKind::spiral:
            return;
        case PathKind::waypoints:
        case PathKind::lawnmower:
            route_ = make_route(
                s, s.kind == PathKind::waypoints ? waypoint_points(s) : lawnmower_points(s));
            span = route_->duration();
            if (!(span <= kMaxSpan)) {
                throw PathError("speed", "the route takes " + std::to_string(span) +
                                             " s to fly; at most 1e7 s (raise the speed)");
            }
            if (route_->periodic()) period_ = span;
            position = [this](double t) { return route_->at(t); };
            break;
        case PathKind::expression: {
            const std::string* text[3] = {&s.x, &s.y, &s.z};
            const char* keys[3] = {"x", "y", "z"};
            for (int k = 0; k < 3; ++k) {
                try {
                    axes[std::size_t(k)].emplace(*text[k]);
                } catch (const std::invalid_argument& e) {
                    throw PathError(keys[k], e.what());
                }
            }
            const auto eval = [&axes, keys](double t) {
                Vec3 p;
                for (int k = 0; k < 3; ++k) {
                    double v = 0;
                    try {
                        v = (*axes[std::size_t(k)])(t);
                    } catch (const std::runtime_error& e) {
                        throw PathError(keys[k],
                                        "cannot be evaluated at " + seconds(t) + ": " + e.what());
                    }
                    if (!std::isfinite(v) || std::abs(v) > 1e6) {
                        throw PathError(keys[k], "evaluates to " + std::to_string(v) + " at " +
                                                     seconds(t) +
                                                     "; a position must be finite, within 1e6 m");
                    }
                    p(k) = v;
                }
                return p;
            };
            // Before t = 0 the path goes on along its starting velocity (an expression need
            // not be defined there).
            const Vec3 p0 = eval(0.0), p1 = eval(kStep);
            position = [eval, p0, p1](double t) {
                return t >= 0 ? eval(t) : Vec3(p0 + (p1 - p0) * (t / kStep));
            };
            span = std::max(duration, kStep);
            break;
        }
        case PathKind::samples:
            if (s.samples.size() < 2) throw PathError("samples", "at least two samples are needed");
            position = [&s](double t) {
                if (t >= 0) return sampled_position(s.samples, t);
                const Vec3 a = sampled_position(s.samples, 0.0);
                const double dt = s.samples[1].t - s.samples[0].t;
                return Vec3(a + (sampled_position(s.samples, dt) - a) * (t / dt));
            };
            span = s.samples.back().t - s.samples.front().t;
            break;
    }

    // The pieces: a whole number of them per period, else the span and three steps beyond it
    // (past a stop the samples are at rest, so the spline comes to rest too).
    double step = std::max(kStep, span / kMaxPieces);
    long pieces = 0;
    if (period_ > 0) {
        pieces = std::max(1L, long(std::ceil(period_ / step)));
        step = period_ / double(pieces);
    } else {
        pieces = long(std::ceil(span / step)) + 3;
    }
    // Positions at (m - 3) step, m = 0 .. pieces + 6: the spline's samples with one more on
    // either side for the direction's central differences.
    const long count = pieces + 7;
    std::vector<Vec3> at(static_cast<std::size_t>(count));
    for (long m = 0; m < count; ++m) at[std::size_t(m)] = position(double(m - 3) * step);

    std::vector<Vec5> samples(static_cast<std::size_t>(count - 2));
    double theta = 0, psi = 0;
    bool known = false;
    long first_known = -1;
    for (long m = 1; m + 1 < count; ++m) {
        const Vec3 d = at[std::size_t(m + 1)] - at[std::size_t(m - 1)];
        const double horizontal = std::hypot(d.x(), d.y());
        // At rest (a stop, a hold) the direction is kept.
        if (d.norm() > 1e-9 * (1.0 + at[std::size_t(m)].norm())) {
            theta = -std::atan2(d.z(), horizontal);
            if (horizontal > 1e-12)
                psi = known ? unwrap(std::atan2(d.y(), d.x()), psi) : std::atan2(d.y(), d.x());
            if (!known) first_known = m;
            known = true;
        }
        if (std::abs(theta) >= kMaxInitialPitch) {
            const double t = double(m - 3) * step;
            throw PathError(s.kind == PathKind::expression ? "z"
                            : s.kind == PathKind::samples  ? "samples"
                                                           : "waypoints",
                            "the path's pitch reaches " + std::to_string(theta) + " rad at " +
                                seconds(t) + (route_ ? " (" + route_->name_at(t) + ")" : "") +
                                "; |theta| < 1.4 rad is needed (J is singular at pi/2)");
        }
        Vec5& x = samples[std::size_t(m - 1)];
        x << at[std::size_t(m)], theta, psi;
    }
    // A path that starts at rest keeps the direction it first takes.
    for (long m = 1; m < first_known; ++m) {
        samples[std::size_t(m - 1)].tail<2>() = samples[std::size_t(first_known - 1)].tail<2>();
    }
    if (period_ > 0) {
        const double gained = samples[std::size_t(pieces + 2)](4) - samples[2](4);
        yaw_per_period_ = 2 * M_PI * std::round(gained / (2 * M_PI));
    }
    spline_.emplace(step, samples);
}

LeaderState LeaderPath::sampled_at(double t) const {
    double yaw = 0;
    if (period_ > 0) {
        const double turns = std::floor(t / period_);
        t -= turns * period_;
        yaw = turns * yaw_per_period_;
    } else if (t > spline_->end()) {
        // Past the samples (a run longer than its expression was sampled for): straight on,
        // the attitude held.
        const SplineValue e = spline_->at(spline_->end());
        LeaderState l{e.p + e.v * (t - spline_->end()), e.v, Vec5::Zero()};
        l.p.tail<2>() = e.p.tail<2>();
        l.v.tail<2>().setZero();
        return l;
    }
    const SplineValue s = spline_->at(t);
    LeaderState l{s.p, s.v, s.a};
    l.p(4) += yaw;
    return l;
}

double LeaderPath::span() const {
    if (!spline_) return std::abs(2 * M_PI / spec_.omega);
    return period_ > 0 ? period_ : spline_->end();
}

std::string LeaderPath::name_at(double t) const {
    if (!spline_) return "the whole spiral (|U_0| = R w^2)";
    if (route_) return route_->name_at(t);
    if (spec_.path.kind == PathKind::samples) {
        const auto& s = spec_.path.samples;
        const double at = s.front().t + t;
        const auto it = std::lower_bound(s.begin(), s.end(), at,
                                         [](const PathSample& p, double x) { return p.t < x; });
        std::size_t k = it == s.end() ? s.size() - 1 : std::size_t(it - s.begin());
        if (k > 0 && at - s[k - 1].t < s[k].t - at) --k;
        char text[64];
        std::snprintf(text, sizeof text, "samples[%zu] (t = %.6g s)", k, s[k].t);
        return text;
    }
    return seconds(t);
}

PathPeaks LeaderPath::peak_accelerations() const {
    PathPeaks peaks;
    if (!spline_) {
        peaks.position.value = std::abs(spec_.radius) * spec_.omega * spec_.omega;
        peaks.position.where = peaks.angle.where = name_at(0);
        peaks.angle.dof = 4;
        return peaks;
    }
    // Four points per piece: the spline's acceleration is a cubic on each.
    const double dt = spline_->step() / 4;
    const long points = long(std::ceil(span() / dt));
    for (long k = 0; k <= points; ++k) {
        const double t = double(k) * dt;
        const Vec5 a = at(t).U;
        for (int d = 0; d < 5; ++d) {
            PathPeak& peak = d < 3 ? peaks.position : peaks.angle;
            if (std::abs(a(d)) > peak.value) peak = {std::abs(a(d)), d, t, ""};
        }
    }
    peaks.position.where = name_at(peaks.position.t);
    peaks.angle.where = name_at(peaks.angle.t);
    return peaks;
}

}  // namespace shoal
