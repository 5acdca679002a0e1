#include "control/consensus_controller.hpp"

namespace shoal {

namespace {
using FlatMap = Eigen::Map<const Eigen::ArrayXd>;
FlatMap flat(const Mat5X& m) { return FlatMap(m.data(), m.size()); }
Eigen::Map<Eigen::ArrayXd> flat(Mat5X& m) { return Eigen::Map<Eigen::ArrayXd>(m.data(), m.size()); }
}  // namespace

Mat5X calc_consensus_error(const Eigen::VectorXd& self_weight, double gamma, const NeighbourLinks& links,
                           const Mat5X& own, const Mat5X& received) {
    Mat5X e = own * self_weight.asDiagonal();
    for (Eigen::Index l = 0; l < received.cols(); ++l) {
        e.col(links.receiver[l]) -= gamma * links.weight(l) * received.col(l);
    }
    return e;
}

SurfaceTerms calc_surface_terms(const ControllerGains& k, const Mat5X& e1, const Mat5X& e2, const Mat5X& F) {
    const Eigen::Index n = e1.cols();
    Mat5X e2_low(5, n), e2_high(5, n), e1_low(5, n), e1_high(5, n);
    sig_pair(flat(e2), k.rho2 / k.rho1, k.beta2 / k.beta1, flat(e2_low), flat(e2_high), k.shape);
    sig_pair(flat(e1), k.rho4 / k.rho3, k.beta4 / k.beta3, flat(e1_low), flat(e1_high), k.shape);
    SurfaceTerms t;
    t.F_dot = k.b1 * e2_low + k.b2 * e2_high + k.b3 * e1_low + k.b4 * e1_high;
    t.s = e2 + F;
    Mat5X s_alpha(5, n), s_beta(5, n);
    sig_pair(flat(t.s), k.alpha, k.beta, flat(s_alpha), flat(s_beta), k.shape);
    t.g = t.F_dot + k.kappa1 * s_alpha + k.kappa2 * s_beta;
    // tanh(y) = 1 - 2 / (exp(2y) + 1): vectorised, where Eigen's double tanh is scalar.
    const Eigen::ArrayXXd e = (2.0 * k.kappa3 / k.chi * t.s.array()).exp();
    t.g.array() += k.kappa3 * (1.0 - 2.0 / (e + 1.0));
    return t;
}

Mat5X calc_control_local(const Vec5& U0, const Mat5X& d_hat, const Mat5X& g, const Eigen::VectorXd& self_weight) {
    Mat5X U = -d_hat - g * self_weight.cwiseInverse().asDiagonal();
    U.colwise() += U0;
    return U;
}

Mat5X calc_control_paper(const Vec5& U0, const Mat5X& d_hat, const Mat5X& g, const std::vector<Mat5X>& g_seen,
                         const Eigen::MatrixXd& LR_inverse) {
    const Eigen::Index n = g.cols();
    Mat5X U(5, n);
    for (Eigen::Index i = 0; i < n; ++i) {
        Vec5 mix = g_seen[i] * LR_inverse.row(i).transpose();
        mix += LR_inverse(i, i) * (g.col(i) - g_seen[i].col(i));   // own g_i is current
        U.col(i) = U0 - d_hat.col(i) - mix;
    }
    return U;
}

}  // namespace shoal
