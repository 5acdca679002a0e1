#include "control/consensus_controller.hpp"

#include <algorithm>

#include "control/scratch.hpp"

namespace shoal {

Mat5X calc_consensus_error(const Eigen::VectorXd& self_weight, double gamma,
                           const NeighbourLinks& links, const Mat5X& own, const Mat5X& received) {
    Mat5X e = own * self_weight.asDiagonal();
    for (Eigen::Index l = 0; l < received.cols(); ++l) {
        e.col(links.receiver[l]) -= gamma * links.weight(l) * received.col(l);
    }
    return e;
}

void calc_consensus_error(const Eigen::VectorXd& self_weight, double gamma,
                          const NeighbourLinks& links, const Mat5X& own, const Mat5X& received,
                          Mat5X& e, Eigen::Index begin, Eigen::Index count) {
    e.middleCols(begin, count) =
        own.middleCols(begin, count) * self_weight.segment(begin, count).asDiagonal();
    for (Eigen::Index i = begin; i < begin + count; ++i) {
        for (int l = links.first[i]; l < links.first[i + 1]; ++l) {
            e.col(i) -= gamma * links.weight(l) * received.col(l);
        }
    }
}

namespace {

// A follower with no link at all (c_i + a_i0 = 0: a timeline took them down) has no consensus
// error to correct, and g_i / 0 would poison its command: it flies the leader's plan,
// U_i = U0 - d^_i, on its own estimates.
void keep_isolated_on_plan(const Vec5& U0, const Eigen::Ref<const Mat5X>& d_hat,
                           const Eigen::VectorXd& self_weight, Mat5X& U, Eigen::Index begin,
                           Eigen::Index count) {
    for (Eigen::Index i = begin; i < begin + count; ++i) {
        if (self_weight(i) == 0.0) U.col(i) = U0 - d_hat.col(i);
    }
}

// Grown to the largest block seen, never shrunk; a block uses the first columns.
struct SurfaceScratch {
    Mat5X e2_low, e2_high, e1_low, e1_high, s_alpha, s_beta;
    void reserve(Eigen::Index n) {
        if (e2_low.cols() >= n) return;
        for (Mat5X* m : {&e2_low, &e2_high, &e1_low, &e1_high, &s_alpha, &s_beta})
            m->resize(5, std::max(n, Eigen::Index(kScratchDoubles / 5)));
    }
};
[[maybe_unused]] const bool kConsensusScratchWarmed =
    register_scratch_warmer([] { scratch_buffers<SurfaceScratch>().reserve(1); });
using Flat = Eigen::Map<Eigen::ArrayXd>;
using ConstFlat = Eigen::Map<const Eigen::ArrayXd>;
}  // namespace

void calc_surface_terms(const ControllerGains& k, const Mat5X& e1_all, const Mat5X& e2_all,
                        const Mat5X& F_all, SurfaceTerms& t, Eigen::Index begin,
                        Eigen::Index count) {
    SurfaceScratch& w = scratch_buffers<SurfaceScratch>();
    w.reserve(count);
    const Eigen::Index len = 5 * count, at = 5 * begin;
    const ConstFlat e1(e1_all.data() + at, len), e2(e2_all.data() + at, len),
        F(F_all.data() + at, len);
    Flat F_dot(t.F_dot.data() + at, len), s(t.s.data() + at, len), g(t.g.data() + at, len);
    Flat e2_low(w.e2_low.data(), len), e2_high(w.e2_high.data(), len), e1_low(w.e1_low.data(), len),
        e1_high(w.e1_high.data(), len), s_alpha(w.s_alpha.data(), len),
        s_beta(w.s_beta.data(), len);
    sig_pair(e2, k.rho2 / k.rho1, k.beta2 / k.beta1, e2_low, e2_high, k.shape);
    sig_pair(e1, k.rho4 / k.rho3, k.beta4 / k.beta3, e1_low, e1_high, k.shape);
    F_dot = k.b1 * e2_low + k.b2 * e2_high + k.b3 * e1_low + k.b4 * e1_high;
    s = e2 + F;
    sig_pair(s, k.alpha, k.beta, s_alpha, s_beta, k.shape);
    // tanh(y) = 1 - 2 / (exp(2y) + 1): vectorised, where Eigen's double tanh is scalar.
    g = F_dot + k.kappa1 * s_alpha + k.kappa2 * s_beta;
    g += k.kappa3 * (1.0 - 2.0 / ((2.0 * k.kappa3 / k.chi * s).exp() + 1.0));
}

void calc_control_local(const Vec5& U0, const Eigen::Ref<const Mat5X>& d_hat, const Mat5X& g,
                        const Eigen::VectorXd& self_weight, Mat5X& U, Eigen::Index begin,
                        Eigen::Index count) {
    auto Ub = U.middleCols(begin, count);
    Ub = -d_hat.middleCols(begin, count) -
         g.middleCols(begin, count) * self_weight.segment(begin, count).cwiseInverse().asDiagonal();
    Ub.colwise() += U0;
    keep_isolated_on_plan(U0, d_hat, self_weight, U, begin, count);
}

void calc_control_paper_broadcast(const Vec5& U0, const Eigen::Ref<const Mat5X>& d_hat,
                                  const Mat5X& g, const Mat5X& g_seen, const Mat5X& mixed,
                                  const Eigen::VectorXd& inverse_diagonal, Mat5X& U,
                                  Eigen::Index begin, Eigen::Index count) {
    auto Ub = U.middleCols(begin, count);
    Ub = -d_hat.middleCols(begin, count) - mixed.middleCols(begin, count) -
         (g.middleCols(begin, count) - g_seen.middleCols(begin, count)) *
             inverse_diagonal.segment(begin, count).asDiagonal();  // own g_i is current
    Ub.colwise() += U0;
}

Vec5 calc_control_paper_row(const Vec5& U0, const Eigen::Ref<const Mat5X>& d_hat, const Mat5X& g,
                            const Mat5X& g_view, const Eigen::MatrixXd& LR_inverse,
                            Eigen::Index i) {
    Vec5 mix = g_view * LR_inverse.row(i).transpose();
    mix += LR_inverse(i, i) * (g.col(i) - g_view.col(i));  // own g_i is current
    return U0 - d_hat.col(i) - mix;
}

SurfaceTerms calc_surface_terms(const ControllerGains& k, const Mat5X& e1, const Mat5X& e2,
                                const Mat5X& F) {
    const Eigen::Index n = e1.cols();
    SurfaceTerms t{Mat5X(5, n), Mat5X(5, n), Mat5X(5, n)};
    calc_surface_terms(k, e1, e2, F, t, 0, n);
    return t;
}

Mat5X calc_control_local(const Vec5& U0, const Mat5X& d_hat, const Mat5X& g,
                         const Eigen::VectorXd& self_weight) {
    Mat5X U = -d_hat - g * self_weight.cwiseInverse().asDiagonal();
    U.colwise() += U0;
    keep_isolated_on_plan(U0, d_hat, self_weight, U, 0, U.cols());
    return U;
}

Mat5X calc_control_paper(const Vec5& U0, const Mat5X& d_hat, const Mat5X& g,
                         const std::vector<Mat5X>& g_seen, const Eigen::MatrixXd& LR_inverse) {
    const Eigen::Index n = g.cols();
    Mat5X U(5, n);
    for (Eigen::Index i = 0; i < n; ++i)
        U.col(i) = calc_control_paper_row(U0, d_hat, g, g_seen[i], LR_inverse, i);
    return U;
}

}  // namespace shoal
