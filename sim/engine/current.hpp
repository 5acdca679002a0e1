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
    // The field at one time: t and what depends on t alone (the tide's factor), taken once for
    // all the places sampled then rather than once per call.
    struct Instant {
        double t = 0.0;
        double tide = 0.0;
    };
    Instant at(double t) const { return {t, tidal() ? tide_factor(t) : 0.0}; }
    // v_c at `count` places at one time, place[0..2][l] -> v[0..2][l]: operator()(now.t, p) at
    // each bit for bit, for the plant's lanes. The uniform and profile kinds are read without a
    // call per place.
    void operator()(const Instant& now, int count, const double* const place[3],
                    double* const v[3]) const;

  private:
    // A profile's layer, its velocity as a vector once rather than from its array at each sample.
    struct Layer {
        double depth;
        Vec3 velocity;
    };

    bool tidal() const { return spec_.tidal_amplitude > 0.0; }
    double tide_factor(double t) const;  // v_c = base + tide_factor * tidal_axis_
    Vec3 base(double t, const Vec3& p) const;
    Vec3 layered(double z) const;
    Vec3 gridded(double t, const Vec3& p) const;
    Vec3 expressed(double t, const Vec3& p) const;

    bool active_ = false;
    CurrentSpec spec_;
    Vec3 tidal_axis_ = Vec3::Zero();
    std::vector<Layer> layers_;  // profile: spec_.profile
    std::uint64_t id_ = 0;       // expression: which compiled parsers each thread keeps
};

}  // namespace shoal
