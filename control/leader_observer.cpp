#include "control/leader_observer.hpp"

#include <algorithm>

#include "control/scratch.hpp"
#include "control/sig.hpp"

namespace shoal {

namespace {
// Grown to the largest block seen, never shrunk; a block uses the first columns.
struct LeaderObserverScratch {
    Mat5X diff, powers, corr_p, corr_v;
};

void reserve(Mat5X& m, Eigen::Index cols) {
    if (m.cols() < cols) m.resize(5, std::max(cols, Eigen::Index(kScratchDoubles / 5)));
}
[[maybe_unused]] const bool kLeaderObserverScratchWarmed = register_scratch_warmer([] {
    LeaderObserverScratch& w = scratch_buffers<LeaderObserverScratch>();
    for (Mat5X* m : {&w.diff, &w.powers, &w.corr_p, &w.corr_v}) reserve(*m, 1);
});

// out.col(l - begin) = [sig^a + sig^b](own.col(receiver[l]) - received.col(l)), l in the block
void calc_powers(const LeaderObserverGains& g, const ObserverLinks& links, const Mat5X& own,
                 const Mat5X& received, LeaderObserverScratch& w, Eigen::Index begin,
                 Eigen::Index count, Mat5X& out) {
    reserve(w.diff, count);
    for (Eigen::Index l = 0; l < count; ++l)
        w.diff.col(l) = own.col(links.receiver[begin + l]) - received.col(begin + l);
    Eigen::Map<const Eigen::ArrayXd> diff_flat(w.diff.data(), 5 * count);
    Eigen::Map<Eigen::ArrayXd> powers_flat(out.data() + 5 * begin, 5 * count);
    sig_sum(diff_flat, g.alpha, g.beta, powers_flat);
}

// corrections.col(i - begin) = sum over i's links, in link order, of gain_l powers.col(l)
void sum_corrections(const ObserverLinks& links, const Eigen::ArrayXd& gain, const Mat5X& powers,
                     Eigen::Index begin, Eigen::Index count, Mat5X& corrections) {
    reserve(corrections, count);
    corrections.leftCols(count).setZero();
    for (Eigen::Index i = 0; i < count; ++i) {
        for (int k = links.first[begin + i]; k < links.first[begin + i + 1]; ++k) {
            const int l = links.order[k];
            corrections.col(i) += gain(l) * powers.col(l);
        }
    }
}

std::vector<int> rows_of(const std::vector<int>& receiver, Eigen::Index n,
                         std::vector<int>& order) {
    std::vector<int> first(static_cast<std::size_t>(n) + 1, 0);
    for (int r : receiver) ++first[r + 1];
    for (Eigen::Index i = 0; i < n; ++i) first[i + 1] += first[i];
    order.assign(receiver.size(), 0);
    std::vector<int> at(first.begin(), first.end() - 1);
    for (std::size_t l = 0; l < receiver.size(); ++l)
        order[at[receiver[l]]++] = static_cast<int>(l);
    return first;
}
}  // namespace

void calc_observer_powers(const LeaderObserverGains& gains, const ObserverLinks& links,
                          const Mat5X& received_p, const Mat5X& received_v, const Mat5X& p_hat,
                          const Mat5X& v_hat, Mat5X& powers_p, Mat5X& powers_v, Eigen::Index begin,
                          Eigen::Index count) {
    LeaderObserverScratch& w = scratch_buffers<LeaderObserverScratch>();
    calc_powers(gains, links, p_hat, received_p, w, begin, count, powers_p);
    calc_powers(gains, links, v_hat, received_v, w, begin, count, powers_v);
}

void leader_observer_update(const ObserverLinks& links, double h, const Vec5& U0,
                            const Mat5X& powers_p, const Mat5X& powers_v, Mat5X& p_hat,
                            Mat5X& v_hat, Eigen::Index begin, Eigen::Index count) {
    LeaderObserverScratch& w = scratch_buffers<LeaderObserverScratch>();
    sum_corrections(links, links.gain_p, powers_p, begin, count, w.corr_p);
    sum_corrections(links, links.gain_v, powers_v, begin, count, w.corr_v);
    auto p = p_hat.middleCols(begin, count);
    auto v = v_hat.middleCols(begin, count);
    p += h * (v - w.corr_p.leftCols(count));
    v -= h * w.corr_v.leftCols(count);
    v.colwise() += h * U0;
}

void leader_observer_step(const LeaderObserverGains& gains, const ObserverLinks& links, double h,
                          const Vec5& U0, const Mat5X& received_p, const Mat5X& received_v,
                          Mat5X& p_hat, Mat5X& v_hat) {
    ObserverLinks rows = links;
    if (rows.first.empty()) rows.first = rows_of(rows.receiver, p_hat.cols(), rows.order);
    const Eigen::Index m = received_p.cols();
    Mat5X powers_p(5, m), powers_v(5, m);
    calc_observer_powers(gains, rows, received_p, received_v, p_hat, v_hat, powers_p, powers_v, 0,
                         m);
    leader_observer_update(rows, h, U0, powers_p, powers_v, p_hat, v_hat, 0, p_hat.cols());
}

}  // namespace shoal
