// The article's theorem conditions a mission breaks, each with an identifier, so that the
// console can tell them apart without reading their English (sim/mission/mission_theorems.cpp).
#pragma once

#include <string>
#include <vector>

#include "sim/engine/leader.hpp"
#include "sim/mission/mission.hpp"

namespace shoal {

// The conditions of the article's theorems a mission may break (accepted, but reported).
enum class TheoremCondition {
    odd_powers,                 // Theorem 4: rho1..4, beta1..4 positive odd integers
    rho2_below_rho1,            // Theorem 4
    rho4_below_rho3,            // Theorem 4
    beta2_above_beta1,          // Theorem 4
    beta4_above_beta3,          // Theorem 4
    rho_ratio,                  // Theorem 4: rho4/rho3 = rho2/(2 rho1 - rho2)
    beta_ratio,                 // Theorem 4: beta4/beta3 = beta2/(2 beta1 - beta2)
    trigger_below_robust_gain,  // Theorem 3: kappa3 > kappa4 + kappa5
    k3_below_path_mismatch,     // Theorem 1: k3 > mu >= variation / (1 - variation) sup|U_0|
};

struct TheoremWarning {
    TheoremCondition condition;
    std::string text;  // e.g. "Theorem 4: rho4/rho3 = 0.3 != rho2/(2 rho1 - rho2) = 0.333"
};

// Each broken condition once per offending value, in a fixed order.
std::vector<TheoremWarning> broken_theorem_conditions(const Mission& m);

// The leader path's sup |U_0| and what sets it (docs/modelling.md, "Leader paths").
PathPeaks leader_peak_accelerations(const Mission& m);
// "x at t = 12.5 s: the turn at waypoints[2]".
std::string describe_peak(const PathPeak& p);

}  // namespace shoal
