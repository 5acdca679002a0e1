#include "control/leader_observer.hpp"

#include "control/sig.hpp"

namespace shoal {

namespace {
// corrections.col(receiver) += gain * [sig^a + sig^b](own.col(receiver) - received.col(l))
Mat5X calc_corrections(const LeaderObserverGains& g, const ObserverLinks& links, const Eigen::ArrayXd& gain,
                       const Mat5X& own, const Mat5X& received) {
    const Eigen::Index m = received.cols();
    Mat5X diff(5, m);
    for (Eigen::Index l = 0; l < m; ++l) diff.col(l) = own.col(links.receiver[l]) - received.col(l);
    Mat5X powers(5, m);
    Eigen::Map<const Eigen::ArrayXd> diff_flat(diff.data(), 5 * m);
    Eigen::Map<Eigen::ArrayXd> powers_flat(powers.data(), 5 * m);
    sig_sum(diff_flat, g.alpha, g.beta, powers_flat);
    Mat5X corrections = Mat5X::Zero(5, own.cols());
    for (Eigen::Index l = 0; l < m; ++l) corrections.col(links.receiver[l]) += gain(l) * powers.col(l);
    return corrections;
}
}  // namespace

void leader_observer_step(const LeaderObserverGains& gains, const ObserverLinks& links, double h, const Vec5& U0,
                          const Mat5X& received_p, const Mat5X& received_v, Mat5X& p_hat, Mat5X& v_hat) {
    const Mat5X corr_p = calc_corrections(gains, links, links.gain_p, p_hat, received_p);
    const Mat5X corr_v = calc_corrections(gains, links, links.gain_v, v_hat, received_v);
    p_hat += h * (v_hat - corr_p);
    v_hat += h * (U0.replicate(1, v_hat.cols()) - corr_v);
}

}  // namespace shoal
