// Fixed-time leader-state observer FxTSO (article eqs. 19-20, Theorem 2), explicit Euler.
// Every follower i estimates the leader's p_0, v_0 from what it has received: its neighbours'
// estimates (weight a_ij, gains k4/k6) and, where a_i0 > 0, the leader's own state (k5/k7).
#pragma once

#include <vector>

#include "control/types.hpp"

namespace shoal {

struct LeaderObserverGains {
    double k4 = 1, k5 = 1, k6 = 1, k7 = 1;
    double alpha = 0.6, beta = 1.2;
};

// The observer's links, fixed between topology edits: link l feeds follower receiver[l] with
// position gain gain_p[l] (k4 a_ij or k5 a_i0) and velocity gain gain_v[l] (k6 a_ij or k7 a_i0).
// For the block forms, `rows` lists each follower's links in link order: follower i's are
// order[first[i] .. first[i + 1]) (CSR over a permutation of the links).
struct ObserverLinks {
    std::vector<int> receiver;
    Eigen::ArrayXd gain_p, gain_v;
    std::vector<int> first, order;
};

// received_p/v: column l is what link l's receiver currently holds for that link's source.
// p_hat' = v_hat - sum_l gain_p [sig^a + sig^b](p_hat_i - received_p_l)
// v_hat' = U0    - sum_l gain_v [sig^a + sig^b](v_hat_i - received_v_l)
void leader_observer_step(const LeaderObserverGains& gains, const ObserverLinks& links, double h,
                          const Vec5& U0, const Mat5X& received_p, const Mat5X& received_v,
                          Mat5X& p_hat, Mat5X& v_hat);

// The same step in two block stages, so that both can run over blocks on several threads and
// give the bits of the whole step above whatever the blocks:
// 1. for links [begin, begin + count): powers.col(l) = [sig^a + sig^b](own_i - received_l), for p
// and v;
void calc_observer_powers(const LeaderObserverGains& gains, const ObserverLinks& links,
                          const Mat5X& received_p, const Mat5X& received_v, const Mat5X& p_hat,
                          const Mat5X& v_hat, Mat5X& powers_p, Mat5X& powers_v, Eigen::Index begin,
                          Eigen::Index count);
// 2. for followers [begin, begin + count): sums each follower's corrections in link order and
//    advances its p_hat, v_hat.
void leader_observer_update(const ObserverLinks& links, double h, const Vec5& U0,
                            const Mat5X& powers_p, const Mat5X& powers_v, Mat5X& p_hat,
                            Mat5X& v_hat, Eigen::Index begin, Eigen::Index count);

}  // namespace shoal
