#include "control/consensus_controller.hpp"

#include "control/scratch.hpp"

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

namespace {
struct SurfaceScratch {
    Mat5X e2_low, e2_high, e1_low, e1_high, s_alpha, s_beta;
};
}  // namespace

SurfaceTerms calc_surface_terms(const ControllerGains& k, const Mat5X& e1, const Mat5X& e2, const Mat5X& F) {
    const Eigen::Index n = e1.cols();
    SurfaceScratch& w = scratch_buffers<SurfaceScratch>();
    for (Mat5X* m : {&w.e2_low, &w.e2_high, &w.e1_low, &w.e1_high, &w.s_alpha, &w.s_beta}) m->resize(5, n);
    sig_pair(flat(e2), k.rho2 / k.rho1, k.beta2 / k.beta1, flat(w.e2_low), flat(w.e2_high), k.shape);
    sig_pair(flat(e1), k.rho4 / k.rho3, k.beta4 / k.beta3, flat(w.e1_low), flat(w.e1_high), k.shape);
    SurfaceTerms t;
    t.F_dot = k.b1 * w.e2_low + k.b2 * w.e2_high + k.b3 * w.e1_low + k.b4 * w.e1_high;
    t.s = e2 + F;
    sig_pair(flat(t.s), k.alpha, k.beta, flat(w.s_alpha), flat(w.s_beta), k.shape);
    // tanh(y) = 1 - 2 / (exp(2y) + 1): vectorised, where Eigen's double tanh is scalar.
    t.g = t.F_dot + k.kappa1 * w.s_alpha + k.kappa2 * w.s_beta;
    t.g.array() += k.kappa3 * (1.0 - 2.0 / ((2.0 * k.kappa3 / k.chi * t.s.array()).exp() + 1.0));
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
