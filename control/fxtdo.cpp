#include "control/fxtdo.hpp"

#include <cmath>

#include "control/scratch.hpp"
#include "control/sig.hpp"

namespace shoal {

FxtdoState make_fxtdo_state(const Eigen::Ref<const Eigen::ArrayXd>& f0) {
    return FxtdoState{f0, f0, Eigen::ArrayXd::Zero(f0.size())};
}

namespace {
struct Scratch {
    Eigen::ArrayXd f_err, a, sigma;
};
}  // namespace

void fxtdo_step(const FxtdoGains& gains, double h, const Eigen::Ref<const Eigen::ArrayXd>& f_next,
                FxtdoState& state) {
    Scratch& w = scratch_buffers<Scratch>();
    w.f_err = state.f_hat - state.f_prev;
    w.a.resize(w.f_err.size());
    w.sigma.resize(w.f_err.size());
    sig_pair(w.f_err, gains.alpha, gains.beta, w.a, w.sigma);   // sig^alpha, sig^beta for now
    w.a = -gains.k1 * w.a - gains.k2 * w.sigma;
    w.sigma = ((state.f_hat + h * w.a - f_next) / (h * gains.k3)).cwiseMax(-1.0).cwiseMin(1.0);
    state.d_hat = w.a - gains.k3 * w.sigma;
    state.f_hat += h * state.d_hat;
    state.f_prev = f_next;
}

double fxtdo_settling_bound(const FxtdoGains& g) {
    return std::pow(2.0, (1.0 - g.alpha) / 2.0) / (g.k1 * (1.0 - g.alpha)) +
           std::pow(2.0, (1.0 - g.beta) / 2.0) / (g.k2 * (g.beta - 1.0));
}

}  // namespace shoal
