#include "sim/live/pacer.hpp"

#include <cmath>

#include "sim/mission/number_text.hpp"

namespace shoal {

bool valid_real_time_factor(double rtf) {
    return rtf == 0.0 || (rtf >= kMinRealTimeFactor && rtf <= kMaxRealTimeFactor);
}

std::string real_time_factor_range() {
    return "0 (as fast as possible) or in [" + format_number(kMinRealTimeFactor) + ", " +
           format_number(kMaxRealTimeFactor) + "]";
}

void Pacer::reset(double sim_time, std::chrono::steady_clock::time_point wall) {
    sim_origin_ = sim_time;
    wall_origin_ = wall;
}

void Pacer::set_rtf(double rtf, double sim_time, std::chrono::steady_clock::time_point wall) {
    rtf_ = rtf;
    reset(sim_time, wall);
}

long Pacer::steps_due(double sim_time, double h, std::chrono::steady_clock::time_point wall,
                      long max_steps) const {
    if (rtf_ <= 0.0) return max_steps;
    const double elapsed = std::chrono::duration<double>(wall - wall_origin_).count();
    const double target = sim_origin_ + rtf_ * elapsed;
    const double due = std::floor((target - sim_time) / h + 1e-9);
    if (due <= 0.0) return 0;
    return due > double(max_steps) ? max_steps : static_cast<long>(due);
}

}  // namespace shoal
