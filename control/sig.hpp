// sig^a(x) = |x|^a sign(x), componentwise and safe at 0 (the article's eq. notation, Section 2),
// with the optional shaping of docs/scenario.md section 9: a power cap (powers a > 1 continue
// linearly beyond |x| > X) and a linear zone (powers a < 1 are linear inside |x| < eps).
#pragma once

#include <Eigen/Dense>
#include <limits>

namespace shoal {

struct PowerShape {
    double cap = std::numeric_limits<double>::infinity();  // X; infinity: no cap
    double linear_zone = 0.0;                              // eps; 0: no linear zone
};

// Scalar form, for tests and for the few places that handle one value.
double sig(double x, double a, const PowerShape& shape = {});

// Batched form: out_a = sig^a(x), out_b = sig^b(x), sharing one log|x| per element
// (exp(a log|x|) with log 0 = -inf gives exactly 0 at x = 0).
void sig_pair(const Eigen::Ref<const Eigen::ArrayXd>& x, double a, double b,
              Eigen::Ref<Eigen::ArrayXd> out_a, Eigen::Ref<Eigen::ArrayXd> out_b,
              const PowerShape& shape = {});

// out = sig^a(x) + sig^b(x): the pair the FxTSO (eqs. 19-20) always adds.
void sig_sum(const Eigen::Ref<const Eigen::ArrayXd>& x, double a, double b,
             Eigen::Ref<Eigen::ArrayXd> out);

}  // namespace shoal
