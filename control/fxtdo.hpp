// Fixed-time disturbance observer (article eq. 16, Theorem 1), discretised with the implicit
// sign step of docs/scenario.md section 3. One instance covers every component of every follower:
// the state arrays hold 5 n entries, column-major as the 5 x n follower blocks.
#pragma once

#include <Eigen/Dense>

namespace shoal {

struct FxtdoGains {
    double k1 = 0.2, k2 = 0.3, k3 = 13.0;
    double alpha = 0.6, beta = 1.2;
};

struct FxtdoState {
    Eigen::ArrayXd f_hat;   // estimate of f = v - E (eq. 15)
    Eigen::ArrayXd f_prev;  // the measurement f_k the estimate was last compared with
    Eigen::ArrayXd d_hat;   // d^ = f^' (eq. 16)
};

// Starts with zero estimation error: f^_0 = f_0, d^_0 = 0.
FxtdoState make_fxtdo_state(const Eigen::Ref<const Eigen::ArrayXd>& f0);

// One step of length h with the new measurement f_{k+1}:
//   a = -k1 sig^alpha(f~_k) - k2 sig^beta(f~_k),   z = f^_k + h a - f_{k+1}
//   sigma = z / (h k3) if |z| <= h k3, else sign(z)   (implicit sign: exact on the sliding set)
//   d^_{k+1} = a - k3 sigma,   f^_{k+1} = f^_k + h d^_{k+1}
void fxtdo_step(const FxtdoGains& gains, double h, const Eigen::Ref<const Eigen::ArrayXd>& f_next,
                FxtdoState& state);

// The same step on the entries [begin, begin + count) only (a block of followers): every entry
// is independent of the others, so blocks may run on different threads.
void fxtdo_step(const FxtdoGains& gains, double h, const Eigen::Ref<const Eigen::ArrayXd>& f_next,
                FxtdoState& state, Eigen::Index begin, Eigen::Index count);

// Theorem 1: T_d = 2^((1-alpha)/2) / (k1 (1-alpha)) + 2^((1-beta)/2) / (k2 (beta-1)).
double fxtdo_settling_bound(const FxtdoGains& gains);

}  // namespace shoal
