// Event-triggered fixed-time sliding-mode consensus controller (article eqs. 27-30):
// consensus errors, the integral sliding surface with its F integrator, the reaching term g,
// and the two couplings (`paper`: (L+R)^-1 mixing of every g_j; `local`: g_i / (c_i + a_i0)).
#pragma once

#include <vector>

#include "control/sig.hpp"
#include "control/types.hpp"

namespace shoal {

struct ControllerGains {
    double rho1 = 10, rho2 = 5, rho3 = 9, rho4 = 3;
    double beta1 = 5, beta2 = 7, beta3 = 3, beta4 = 7;
    double b1 = 1, b2 = 1, b3 = 0.9, b4 = 0.9;
    double kappa1 = 0.1, kappa2 = 0.1, kappa3 = 2.0, chi = 1.0;
    double alpha = 0.6, beta = 1.2;
    PowerShape shape;  // docs/scenario.md section 9 power cap / linear zone, controller only
};

// Neighbour links (a_ij > 0) fixed between topology edits, sorted by receiver; `first` (n + 1,
// CSR) is what the block forms below need: links [first[i], first[i + 1]) feed follower i.
struct NeighbourLinks {
    std::vector<int> receiver;
    Eigen::ArrayXd weight;  // a_ij
    std::vector<int> first;
};

// e_i = self_weight_i own_i - gamma sum_l weight_l received_l   (eq. 27 with the gamma of
// docs/scenario.md section 9; gamma = 1 is the article's sum_j a_ij (x_i - x_j) + a_i0 x_i,
// self_weight_i = c_i + a_i0).
Mat5X calc_consensus_error(const Eigen::VectorXd& self_weight, double gamma,
                           const NeighbourLinks& links, const Mat5X& own, const Mat5X& received);

struct SurfaceTerms {
    Mat5X F_dot;  // b1 sig^(rho2/rho1)(e2) + b2 sig^(beta2/beta1)(e2) + b3 sig^(rho4/rho3)(e1) + b4
                  // sig^(beta4/beta3)(e1)
    Mat5X s;      // e2 + F
    Mat5X g;      // F' + kappa1 sig^alpha(s) + kappa2 sig^beta(s) + kappa3 tanh(kappa3 s / chi)
};

// Eq. (28) and the bracket of eq. (30).
SurfaceTerms calc_surface_terms(const ControllerGains& gains, const Mat5X& e1, const Mat5X& e2,
                                const Mat5X& F);

// Block forms, used by the world's step: they fill followers [begin, begin + count) of `out`,
// preallocated by the caller, and allocate nothing once their scratch has grown. Every
// follower's value depends on its own entries (and its links) only, so blocks may run on
// different threads; for begin = 0 and count = n they give the bits of the forms above.
void calc_consensus_error(const Eigen::VectorXd& self_weight, double gamma,
                          const NeighbourLinks& links, const Mat5X& own, const Mat5X& received,
                          Mat5X& e, Eigen::Index begin, Eigen::Index count);
void calc_surface_terms(const ControllerGains& gains, const Mat5X& e1, const Mat5X& e2,
                        const Mat5X& F, SurfaceTerms& out, Eigen::Index begin, Eigen::Index count);
void calc_control_local(const Vec5& U0, const Eigen::Ref<const Mat5X>& d_hat, const Mat5X& g,
                        const Eigen::VectorXd& self_weight, Mat5X& U, Eigen::Index begin,
                        Eigen::Index count);
// Follower i's row of eq. (30) with `g_view` = g as i sees it (its own current g_i, the g_j it
// last received for the others).
Vec5 calc_control_paper_row(const Vec5& U0, const Eigen::Ref<const Mat5X>& d_hat, const Mat5X& g,
                            const Mat5X& g_view, const Eigen::MatrixXd& LR_inverse, Eigen::Index i);

// Eq. (30) when message 3 is broadcast (SparseCoupling): every follower sees the same g_seen
// (the g_j last received; docs/modelling.md), so the fleet's mix is one product,
// mixed = (L+R)^-1 g_seen by column, and follower i swaps in its own current g_i:
// U_i = U0 - d^_i - mixed_i - [(L+R)^-1]_ii (g_i - g_seen_i). Block form, as above.
void calc_control_paper_broadcast(const Vec5& U0, const Eigen::Ref<const Mat5X>& d_hat,
                                  const Mat5X& g, const Mat5X& g_seen, const Mat5X& mixed,
                                  const Eigen::VectorXd& inverse_diagonal, Mat5X& U,
                                  Eigen::Index begin, Eigen::Index count);

// Local coupling: U_i = U0 - d^_i - g_i / (c_i + a_i0).
Mat5X calc_control_local(const Vec5& U0, const Mat5X& d_hat, const Mat5X& g,
                         const Eigen::VectorXd& self_weight);

// Paper coupling (eq. 30): U_i = U0 - d^_i - sum_j [(L+R)^-1]_ij g_j, where follower i uses its
// own current g_i and, for j != i, the g_j it last received: g_seen[i].col(j).
Mat5X calc_control_paper(const Vec5& U0, const Mat5X& d_hat, const Mat5X& g,
                         const std::vector<Mat5X>& g_seen, const Eigen::MatrixXd& LR_inverse);

}  // namespace shoal
