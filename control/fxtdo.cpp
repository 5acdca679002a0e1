#include "control/fxtdo.hpp"

#include <cmath>

#include "control/sig.hpp"

namespace shoal {

FxtdoState make_fxtdo_state(const Eigen::Ref<const Eigen::ArrayXd>& f0) {
    return FxtdoState{f0, f0, Eigen::ArrayXd::Zero(f0.size())};
}

void fxtdo_step(const FxtdoGains& gains, double h, const Eigen::Ref<const Eigen::ArrayXd>& f_next,
                FxtdoState& state) {
    const Eigen::ArrayXd f_err = state.f_hat - state.f_prev;
    Eigen::ArrayXd pow_alpha(f_err.size()), pow_beta(f_err.size());
    sig_pair(f_err, gains.alpha, gains.beta, pow_alpha, pow_beta);
    const Eigen::ArrayXd a = -gains.k1 * pow_alpha - gains.k2 * pow_beta;
    const Eigen::ArrayXd z = state.f_hat + h * a - f_next;
    const Eigen::ArrayXd sigma = (z / (h * gains.k3)).cwiseMax(-1.0).cwiseMin(1.0);
    state.d_hat = a - gains.k3 * sigma;
    state.f_hat += h * state.d_hat;
    state.f_prev = f_next;
}

double fxtdo_settling_bound(const FxtdoGains& g) {
    return std::pow(2.0, (1.0 - g.alpha) / 2.0) / (g.k1 * (1.0 - g.alpha)) +
           std::pow(2.0, (1.0 - g.beta) / 2.0) / (g.k2 * (g.beta - 1.0));
}

}  // namespace shoal
