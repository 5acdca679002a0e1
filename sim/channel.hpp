// The acoustic channel's delay (SCENARIO.md section 2): per-link delay evaluated at the send
// time, delivery at the first integration step at or after t_send + delay (never in the step it
// was sent). The messages themselves are in sim/messages.hpp.
#pragma once

#include <cmath>
#include <optional>

#include "sim/expression.hpp"
#include "sim/mission.hpp"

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

// First step index at or after t_send + delay, and strictly after the sending step.
inline long arrival_step(long send_step, double t_send, double delay, double h) {
    const double due = (t_send + delay) / h;
    long k = static_cast<long>(std::ceil(due - 1e-9));
    return k > send_step ? k : send_step + 1;
}

}  // namespace shoal
