// The article's fixed-time settling bounds: Theorem 1 (T_d), Theorem 2 (T_e), Theorem 3 (T_s),
// with the graph quantities they use.
#pragma once

#include "control/fxtdo.hpp"
#include "control/graph.hpp"

namespace shoal {

struct BoundInputs {
    FxtdoGains fxtdo;                       // k1, k2, alpha, beta
    double k4 = 1, k5 = 1, k6 = 1, k7 = 1;  // FxTSO
    double kappa1 = 0.1, kappa2 = 0.1;      // controller
    double omega = 0.5;                     // Omega of Theorem 3
};

struct Bounds {
    int n = 0;
    double lambda2 = 0;     // of sym(L)
    double lambda_min = 0;  // of sym(L + R)
    double leader_weight_min = 0;
    double varpi[6] = {};  // varpi_1 .. varpi_6
    double T_d = 0, T_e = 0, T_s = 0;
};

// Theorem 2: varpi_1 = 2^((a+1)/2) min{k6 (2 lambda2)^((a+1)/2), k7 a_i0,min n^((1-a)/2)},
// varpi_2 the same with beta, varpi_3/4 with k4/k5;
// T_e = 2/(varpi1 (1-a)) + 2/(varpi2 (b-1)) + 2/(varpi3 (1-a)) + 2/(varpi4 (b-1)).
// Theorem 3: varpi_5 = 2^((a+1)/2) lambda_min kappa1, varpi_6 = 2^((b+1)/2) lambda_min kappa2,
// T_s = T_d + T_e + 2/(varpi5 Omega (1-a)) + 2/(varpi6 Omega (b-1)).
Bounds calc_bounds(const BoundInputs& in, const Graph& g);
Bounds calc_bounds(const BoundInputs& in, const SparseGraph& g);

}  // namespace shoal
