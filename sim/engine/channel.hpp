// The acoustic channel's delay (docs/scenario.md section 2): per-link delay evaluated at the send
// time, delivery at the first integration step at or after t_send + delay (never in the step it
// was sent). The messages themselves are in sim/engine/messages.hpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "sim/engine/expression.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

class DelayModel {
  public:
    explicit DelayModel(const DelaySpec& spec);  // throws std::invalid_argument
    // Delay of a message sent at t_send between two vehicles `range` metres apart.
    double operator()(double t_send, double range) const;

  private:
    DelaySpec spec_;
    std::optional<TimeExpression> expression_;
};

// First step index at or after t_send + delay, and strictly after the sending step. A delay
// that is not finite or beyond any run (the engine ends the run on it, world.hpp input_fault)
// gives the last step a long holds rather than an undefined conversion.
inline long arrival_step(long send_step, double t_send, double delay, double h) {
    const double due = (t_send + delay) / h;
    if (!(due < 9e18)) return std::numeric_limits<long>::max();
    if (!(due > double(send_step))) return send_step + 1;
    return std::max(static_cast<long>(std::ceil(due - 1e-9)), send_step + 1);
}

}  // namespace shoal
