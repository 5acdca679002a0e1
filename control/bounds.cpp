#include "control/bounds.hpp"

#include <algorithm>
#include <cmath>

namespace shoal {

namespace {
Bounds calc_bounds_from(const BoundInputs& in, Bounds b);
}  // namespace

Bounds calc_bounds(const BoundInputs& in, const Graph& g) {
    Bounds b;
    b.n = static_cast<int>(g.leader.size());
    b.lambda2 = lambda2_sym(g);
    b.lambda_min = lambda_min_sym(g);
    b.leader_weight_min = min_leader_weight(g);
    return calc_bounds_from(in, b);
}

Bounds calc_bounds(const BoundInputs& in, const SparseGraph& g) {
    if (g.n <= kDenseSpectrumFollowers) return calc_bounds(in, to_dense(g));
    Bounds b;
    b.n = g.n;
    b.lambda2 = lambda2_sym(g);
    b.lambda_min = lambda_min_sym(g);
    b.leader_weight_min = min_leader_weight(g);
    return calc_bounds_from(in, b);
}

namespace {
Bounds calc_bounds_from(const BoundInputs& in, Bounds b) {
    const double a = in.fxtdo.alpha, be = in.fxtdo.beta, n = b.n;
    auto varpi = [&](double p, double k_neigh, double k_lead) {
        return std::pow(2.0, (p + 1.0) / 2.0) *
               std::min(k_neigh * std::pow(2.0 * b.lambda2, (p + 1.0) / 2.0),
                        k_lead * b.leader_weight_min * std::pow(n, (1.0 - p) / 2.0));
    };
    b.varpi[0] = varpi(a, in.k6, in.k7);
    b.varpi[1] = varpi(be, in.k6, in.k7);
    b.varpi[2] = varpi(a, in.k4, in.k5);
    b.varpi[3] = varpi(be, in.k4, in.k5);
    b.varpi[4] = std::pow(2.0, (a + 1.0) / 2.0) * b.lambda_min * in.kappa1;
    b.varpi[5] = std::pow(2.0, (be + 1.0) / 2.0) * b.lambda_min * in.kappa2;
    b.T_d = fxtdo_settling_bound(in.fxtdo);
    b.T_e = 2.0 / (b.varpi[0] * (1.0 - a)) + 2.0 / (b.varpi[1] * (be - 1.0)) +
            2.0 / (b.varpi[2] * (1.0 - a)) + 2.0 / (b.varpi[3] * (be - 1.0));
    b.T_s = b.T_d + b.T_e + 2.0 / (b.varpi[4] * in.omega * (1.0 - a)) +
            2.0 / (b.varpi[5] * in.omega * (be - 1.0));
    return b;
}
}  // namespace

}  // namespace shoal
