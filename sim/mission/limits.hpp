// The limits of a mission's values: the interval type the field declarations use
// (sim/mission/mission_fields.hpp) and the physical limits that the engine checks again while it
// runs (a delay or disturbance expression's value at a time validation did not sample). Plain
// data, so that the engine can name a limit without including the mission's format.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>

namespace shoal {

// The run-length limits (docs/missions.md): a run is at most kMaxRunSeconds long and at most
// kMaxSteps integration steps.
inline constexpr double kMaxRunSeconds = 1e6;
inline constexpr double kMaxSteps = 1e8;
// The followers' and the leader's pitch where a mission or a path starts them: J(eta) is singular
// at pi/2 (docs/scenario.md, section 1).
inline constexpr double kMaxInitialPitch = 1.4;
// A closed or half-open interval of allowed values.
struct Range {
    double min = -std::numeric_limits<double>::infinity();
    double max = std::numeric_limits<double>::infinity();
    bool min_open = false;
    bool max_open = false;

    bool contains(double x) const {
        return (min_open ? x > min : x >= min) && (max_open ? x < max : x <= max);
    }
};

inline constexpr Range positive_up_to(double max) {
    return {0.0, max, true, false};
}
inline constexpr Range non_negative_up_to(double max) {
    return {0.0, max, false, false};
}
inline constexpr Range within(double min, double max) {
    return {min, max, false, false};
}

// Every link weight a_ij, a_i0, however written.
inline constexpr Range kWeightRange = positive_up_to(1e6);
// Every delay however given (a constant, an expression's value, the acoustic processing time), s.
inline constexpr Range kDelayRange = non_negative_up_to(1000.0);
// What a disturbance expression may evaluate to, in its frame's unit.
inline constexpr Range kDisturbanceRange = within(-1e6, 1e6);

// The fastest water a current may give, m/s (the fastest tidal races run at about 8 m/s).
inline constexpr double kMaxCurrentSpeed = 20.0;

// Every string of a mission (a description, an expression) is at most kMaxStringBytes; a name
// (the mission's, a follower's, a fleet's prefix with its number) at most kMaxNameBytes. With at
// most kMaxFollowers followers, a mission then expands to a bounded size whatever its text.
inline constexpr std::size_t kMaxStringBytes = 4096;
inline constexpr std::size_t kMaxNameBytes = 64;

// "in (0, 1] s", "positive and at most 1 s", ...: the range as the refusals and the docs say it.
std::string describe_range(const Range& r, std::string_view unit);

}  // namespace shoal
