// Event trigger (article eqs. 31-34): W_i = |U_c - U_h| - kappa4 tanh(|U_h|) - kappa5,
// 2-norms over the five components; W_i >= 0 is an event.
#pragma once

#include <cmath>

#include "control/types.hpp"

namespace shoal {

struct TriggerGains {
    double kappa4 = 0.1, kappa5 = 0.2;
};

inline double trigger_function(const TriggerGains& g, const Vec5& candidate, const Vec5& held) {
    return (candidate - held).norm() - g.kappa4 * std::tanh(held.norm()) - g.kappa5;
}

inline bool is_event(const TriggerGains& g, const Vec5& candidate, const Vec5& held) {
    return trigger_function(g, candidate, held) >= 0.0;
}

// The FxETC baseline's static threshold (standing in for the article's ref. [5]):
// W_i = |U_c - U_h| - c.
inline bool is_static_event(double threshold, const Vec5& candidate, const Vec5& held) {
    return (candidate - held).norm() - threshold >= 0.0;
}

}  // namespace shoal
