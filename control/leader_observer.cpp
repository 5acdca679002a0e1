#include "control/leader_observer.hpp"

#include "control/scratch.hpp"
#include "control/sig.hpp"

namespace shoal {

namespace {
struct Scratch {
    Mat5X diff, powers, corr_p, corr_v;
};

// corrections.col(receiver) += gain * [sig^a + sig^b](own.col(receiver) - received.col(l))
void calc_corrections(const LeaderObserverGains& g, const ObserverLinks& links, const Eigen::ArrayXd& gain,
                      const Mat5X& own, const Mat5X& received, Scratch& w, Mat5X& corrections) {
    const Eigen::Index m = received.cols();
    w.diff.resize(5, m);
    w.powers.resize(5, m);
    for (Eigen::Index l = 0; l < m; ++l) w.diff.col(l) = own.col(links.receiver[l]) - received.col(l);
    Eigen::Map<const Eigen::ArrayXd> diff_flat(w.diff.data(), 5 * m);
    Eigen::Map<Eigen::ArrayXd> powers_flat(w.powers.data(), 5 * m);
    sig_sum(diff_flat, g.alpha, g.beta, powers_flat);
    corrections.setZero(5, own.cols());
    for (Eigen::Index l = 0; l < m; ++l) corrections.col(links.receiver[l]) += gain(l) * w.powers.col(l);
}
}  // namespace

void leader_observer_step(const LeaderObserverGains& gains, const ObserverLinks& links, double h, const Vec5& U0,
                          const Mat5X& received_p, const Mat5X& received_v, Mat5X& p_hat, Mat5X& v_hat) {
    Scratch& w = scratch_buffers<Scratch>();
    calc_corrections(gains, links, links.gain_p, p_hat, received_p, w, w.corr_p);
    calc_corrections(gains, links, links.gain_v, v_hat, received_v, w, w.corr_v);
    p_hat += h * (v_hat - w.corr_p);
    v_hat -= h * w.corr_v;
    v_hat.colwise() += h * U0;
}

}  // namespace shoal
