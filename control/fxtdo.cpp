#include "control/fxtdo.hpp"

#include <algorithm>
#include <cmath>

#include "control/scratch.hpp"
#include "control/sig.hpp"

namespace shoal {

FxtdoState make_fxtdo_state(const Eigen::Ref<const Eigen::ArrayXd>& f0) {
    return FxtdoState{f0, f0, Eigen::ArrayXd::Zero(f0.size())};
}

namespace {
// Grown to the largest block seen, never shrunk: steady stepping allocates nothing.
struct FxtdoScratch {
    Eigen::ArrayXd f_err, a, sigma;
    void reserve(Eigen::Index n) {
        if (f_err.size() >= n) return;
        for (Eigen::ArrayXd* x : {&f_err, &a, &sigma})
            x->resize(std::max(n, Eigen::Index(kScratchDoubles)));
    }
};
[[maybe_unused]] const bool kFxtdoScratchWarmed =
    register_scratch_warmer([] { scratch_buffers<FxtdoScratch>().reserve(1); });
}  // namespace

void fxtdo_step(const FxtdoGains& gains, double h, const Eigen::Ref<const Eigen::ArrayXd>& f_next,
                FxtdoState& state) {
    fxtdo_step(gains, h, f_next, state, 0, f_next.size());
}

void fxtdo_step(const FxtdoGains& gains, double h,
                const Eigen::Ref<const Eigen::ArrayXd>& f_next_all, FxtdoState& state,
                Eigen::Index begin, Eigen::Index count) {
    FxtdoScratch& w = scratch_buffers<FxtdoScratch>();
    w.reserve(count);
    auto f_err = w.f_err.head(count), a = w.a.head(count), sigma = w.sigma.head(count);
    auto f_hat = state.f_hat.segment(begin, count), f_prev = state.f_prev.segment(begin, count);
    auto d_hat = state.d_hat.segment(begin, count);
    const auto f_next = f_next_all.segment(begin, count);
    f_err = f_hat - f_prev;
    sig_pair(f_err, gains.alpha, gains.beta, a, sigma);  // sig^alpha, sig^beta for now
    a = -gains.k1 * a - gains.k2 * sigma;
    sigma = ((f_hat + h * a - f_next) / (h * gains.k3)).cwiseMax(-1.0).cwiseMin(1.0);
    d_hat = a - gains.k3 * sigma;
    f_hat += h * d_hat;
    f_prev = f_next;
}

double fxtdo_settling_bound(const FxtdoGains& g) {
    return std::pow(2.0, (1.0 - g.alpha) / 2.0) / (g.k1 * (1.0 - g.alpha)) +
           std::pow(2.0, (1.0 - g.beta) / 2.0) / (g.k2 * (g.beta - 1.0));
}

}  // namespace shoal
