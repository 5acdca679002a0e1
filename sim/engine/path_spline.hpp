// A uniform quintic B-spline through samples of the leader's five DOF (docs/modelling.md,
// "Leader paths"): the samples are its control points (Schoenberg's quasi-interpolant), so a
// straight line at constant speed is reproduced exactly, a turn of acceleration a is off by about
// a step^2 / 4, and p, p', p'', p''' and p'''' are continuous. Each piece's polynomial is
// precomputed, so that one evaluation costs a few dozen multiply-adds.
#pragma once

#include <array>
#include <vector>

#include "control/types.hpp"

namespace shoal {

struct SplineValue {
    Vec5 p, v, a;
};

class PathSpline {
  public:
    PathSpline() = default;
    // samples[m] is the value at time (m - 2) step, m = 0..size-1: two samples before t = 0 and
    // three after the last piece's end, which the end pieces need. The spline covers
    // [0, (size - 5) step). At least 6 samples.
    PathSpline(double step, const std::vector<Vec5>& samples);

    double step() const { return step_; }
    double end() const { return step_ * static_cast<double>(pieces_); }
    long pieces() const { return pieces_; }

    // For t outside [0, end()) the nearest end piece's polynomial continues.
    SplineValue at(double t) const;
    // The third derivative (the jerk), for the bounds; not needed per step.
    Vec5 third(double t) const;

  private:
    static constexpr int kCoefficients = 6;  // u^0..u^5 of one DOF on one piece
    double step_ = 1.0, inv_step_ = 1.0;
    long pieces_ = 0;
    std::vector<std::array<double, kCoefficients>> poly_;  // pieces x 5 DOF
};

}  // namespace shoal
