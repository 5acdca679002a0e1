// Real-time pacing, apart from the physics: the real-time factors a run takes, and how many
// steps are due after so much wall time (MuJoCo's `simulate` keeps its pacing apart the same way).
#pragma once

#include <chrono>
#include <string>

namespace shoal {

// The real-time factors a runner takes: 0 (as fast as possible) or one in this range, the same
// for the API, the command line and the console, so that all three refuse the same values.
inline constexpr double kMinRealTimeFactor = 0.1;
inline constexpr double kMaxRealTimeFactor = 1000.0;
bool valid_real_time_factor(double rtf);
// "0 (as fast as possible) or in [0.1, 1000]", for messages.
std::string real_time_factor_range();

// Real-time pacing, apart from the physics: how many steps are due after `wall` seconds of
// running at real-time factor `rtf` (0 = as fast as possible: no limit).
class Pacer {
  public:
    void reset(double sim_time, std::chrono::steady_clock::time_point wall);
    void set_rtf(double rtf, double sim_time, std::chrono::steady_clock::time_point wall);
    double rtf() const { return rtf_; }
    // Steps due so that simulated time keeps up with rtf x wall time (capped at max_steps).
    long steps_due(double sim_time, double h, std::chrono::steady_clock::time_point wall,
                   long max_steps) const;

  private:
    double rtf_ = 1.0;
    double sim_origin_ = 0.0;
    std::chrono::steady_clock::time_point wall_origin_{};
};

}  // namespace shoal
