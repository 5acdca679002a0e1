// The ocean current (docs/modelling.md, "Ocean current"): the water's earth-frame (NED) velocity
// v_c(t, p) from a mission's environment.current, sampled by the plant at each vehicle's position
// at every RK4 stage, and by the samples for the report and the plots.
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/mission/mission.hpp"

namespace shoal {

using Vec3 = Eigen::Vector3d;

class CurrentField {
  public:
    CurrentField() = default;                        // still water
    explicit CurrentField(const CurrentSpec& spec);  // throws std::invalid_argument
    // Whether there is any current at all (else the plant takes its still-water path, bit for
    // bit the one before currents existed).
    bool active() const { return active_; }
    // v_c at time t and place p (m, NED); safe from several threads at once.
    Vec3 operator()(double t, const Vec3& p) const;

    // v_c in two parts, for a caller that samples many places at one time: the tide is a function
    // of t alone, so it is evaluated once for them all. base(t, p) + tide_factor(t) * tide_axis()
    // is operator()(t, p) bit for bit, if tidal(); without a tide, v_c is base(t, p).
    bool tidal() const { return spec_.tidal_amplitude > 0.0; }
    double tide_factor(double t) const;
    const Vec3& tide_axis() const { return tidal_axis_; }
    Vec3 base(double t, const Vec3& p) const;

  private:
    Vec3 gridded(double t, const Vec3& p) const;
    Vec3 expressed(double t, const Vec3& p) const;

    bool active_ = false;
    CurrentSpec spec_;
    Vec3 tidal_axis_ = Vec3::Zero();
    std::uint64_t id_ = 0;  // expression: which compiled parsers each thread keeps
};

}  // namespace shoal
