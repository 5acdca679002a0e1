// The acoustic channel (SCENARIO.md section 2): per-link delay evaluated at the send time,
// delivery at the first integration step at or after t_send + delay (never in the step it was
// sent), newest-sent-wins at the receiver, optional loss.
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "sim/expression.hpp"
#include "sim/mission.hpp"

namespace shoal {

class DelayModel {
public:
    explicit DelayModel(const DelaySpec& spec);   // throws std::invalid_argument
    // Delay of a message sent at t_send between two vehicles `range` metres apart.
    double operator()(double t_send, double range) const;

private:
    DelaySpec spec_;
    std::optional<TimeExpression> expression_;
};

template <int N>
struct Message {
    double t_send = -1.0;    // when it left; orders messages (newest-sent wins)
    double t_stamp = -1.0;   // the time its content refers to (differs under interval averaging)
    long arrival_step = 0;
    std::array<double, N> payload{};
};

template <int N>
struct LinkState {
    std::vector<Message<N>> in_flight;
    Message<N> current;      // newest-sent message that has arrived
};

// Moves every message due by `step` out of flight; the receiver keeps the newest-sent one,
// so a message overtaken by a later-sent one that arrived first is discarded.
template <int N>
void deliver(LinkState<N>& link, long step) {
    auto& q = link.in_flight;
    for (std::size_t m = 0; m < q.size();) {
        if (q[m].arrival_step <= step) {
            if (q[m].t_send > link.current.t_send) link.current = q[m];
            q[m] = q.back();
            q.pop_back();
        } else {
            ++m;
        }
    }
}

// First step index at or after t_send + delay, and strictly after the sending step.
inline long arrival_step(long send_step, double t_send, double delay, double h) {
    const double due = (t_send + delay) / h;
    long k = static_cast<long>(std::ceil(due - 1e-9));
    return k > send_step ? k : send_step + 1;
}

}  // namespace shoal
