// The article's theorem conditions a mission breaks: accepted, and reported as warnings.
#include "sim/mission/mission_theorems.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/mission/json_fields.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal {

namespace {

bool nearly_equal(double a, double b) {
    return std::abs(a - b) <= 1e-9 * std::max({1.0, std::abs(a), std::abs(b)});
}

bool is_odd_integer(double x) {
    const double r = std::round(x);
    return std::isfinite(x) && r > 0 && nearly_equal(x, r) && std::fmod(r, 2.0) == 1.0;
}

// Theorem 4's ratio p4/p3 = p2/(2 p1 - p2), for the rho and the beta families alike.
void check_ratio(std::vector<TheoremWarning>& out, TheoremCondition id, const char* family,
                 double p1, double p2, double p3, double p4) {
    const std::string f = family;
    const double lhs = p4 / p3;
    const double denominator = 2 * p1 - p2;
    if (denominator == 0) {
        out.push_back({id, "Theorem 4: " + f + "2/(2 " + f + "1 - " + f +
                               "2) is undefined because 2 " + f + "1 = " + f +
                               "2 = " + format_number(p2)});
        return;
    }
    const double rhs = p2 / denominator;
    if (!nearly_equal(lhs, rhs)) {
        out.push_back({id, "Theorem 4: " + f + "4/" + f + "3 = " + format_number(lhs) + " != " + f +
                               "2/(2 " + f + "1 - " + f + "2) = " + format_number(rhs)});
    }
}

}  // namespace

std::vector<TheoremWarning> broken_theorem_conditions(const Mission& m) {
    using C = TheoremCondition;
    std::vector<TheoremWarning> out;
    const ControllerSpec& c = m.controller;

    // Theorem 4 (and the sliding surface (29)): positive odd numbers with these orderings.
    const std::pair<double, const char*> powers[] = {
        {c.rho1, "rho1"},   {c.rho2, "rho2"},   {c.rho3, "rho3"},   {c.rho4, "rho4"},
        {c.beta1, "beta1"}, {c.beta2, "beta2"}, {c.beta3, "beta3"}, {c.beta4, "beta4"},
    };
    for (const auto& [value, name] : powers) {
        if (!is_odd_integer(value)) {
            out.push_back({C::odd_powers, std::string("Theorem 4: ") + name + " = " +
                                              format_number(value) +
                                              " is not a positive odd integer"});
        }
    }
    const auto order = [&](C id, bool holds, const std::string& relation) {
        if (!holds) out.push_back({id, "Theorem 4: " + relation + " is required"});
    };
    order(C::rho2_below_rho1, c.rho2 < c.rho1,
          "rho2 = " + format_number(c.rho2) + " < rho1 = " + format_number(c.rho1));
    order(C::rho4_below_rho3, c.rho4 < c.rho3,
          "rho4 = " + format_number(c.rho4) + " < rho3 = " + format_number(c.rho3));
    order(C::beta2_above_beta1, c.beta2 > c.beta1,
          "beta2 = " + format_number(c.beta2) + " > beta1 = " + format_number(c.beta1));
    order(C::beta4_above_beta3, c.beta4 > c.beta3,
          "beta4 = " + format_number(c.beta4) + " > beta3 = " + format_number(c.beta3));
    check_ratio(out, C::rho_ratio, "rho", c.rho1, c.rho2, c.rho3, c.rho4);
    check_ratio(out, C::beta_ratio, "beta", c.beta1, c.beta2, c.beta3, c.beta4);

    // Article, after eq. (33): the trigger threshold must stay below the robust gain.
    const double threshold = m.trigger.kappa4 + m.trigger.kappa5;
    if (!(c.kappa3 > threshold)) {
        out.push_back({C::trigger_below_robust_gain,
                       "Theorem 3: kappa3 = " + format_number(c.kappa3) +
                           " must exceed kappa4 + kappa5 = " + format_number(threshold)});
    }

    // Theorem 1's mu bounds |d|; flying the leader's path, the model mismatch alone gives a
    // follower |d| ~ variation / (1 - variation) |U_0| (docs/modelling.md, "Leader paths").
    const PathPeaks peaks = leader_peak_accelerations(m);
    const PathPeak& peak = peaks.angle.value > peaks.position.value ? peaks.angle : peaks.position;
    const double variation = m.vehicles.variation;
    const double share = variation / (1.0 - variation) * peak.value;
    if (!(m.fxtdo.k3 > share)) {
        out.push_back({C::k3_below_path_mismatch,
                       "Theorem 1: k3 = " + format_number(m.fxtdo.k3) +
                           " must exceed the model mismatch's share of sup |d|, variation / (1 - "
                           "variation) sup |U_0| = " +
                           format_number(share) + " (sup |U_0| = " + format_number(peak.value) +
                           ", " + describe_peak(peak) + ")"});
    }
    return out;
}

PathPeaks leader_peak_accelerations(const Mission& m) {
    return LeaderPath(m.leader, m.time.end).peak_accelerations();
}

std::string describe_peak(const PathPeak& p) {
    static constexpr const char* kDof[] = {"x", "y", "z", "theta", "psi"};
    char at[48];
    std::snprintf(at, sizeof at, " at t = %.6g s: ", p.t);
    return std::string(kDof[p.dof]) + at + p.where;
}

std::vector<std::string> theorem_warnings(const Mission& m) {
    std::vector<std::string> out;
    for (auto& w : broken_theorem_conditions(m)) out.push_back(std::move(w.text));
    return out;
}

}  // namespace shoal
