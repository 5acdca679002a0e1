#include "control/graph.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace shoal {

Eigen::VectorXd in_degree(const Graph& g) {
    return g.adjacency.rowwise().sum();
}

SparseGraph make_sparse_graph(int n, const std::vector<GraphEdge>& edges) {
    SparseGraph g;
    g.n = n;
    g.leader = Eigen::VectorXd::Zero(n);
    g.first.assign(static_cast<std::size_t>(n) + 1, 0);
    for (const GraphEdge& e : edges) {
        if (e.from < 0) {
            g.leader(e.to) = e.weight;
        } else {
            ++g.first[static_cast<std::size_t>(e.to) + 1];
            g.from.push_back(e.from);
            g.weight.push_back(e.weight);
        }
    }
    for (int i = 0; i < n; ++i) g.first[i + 1] += g.first[i];
    return g;
}

Graph to_dense(const SparseGraph& g) {
    Graph d{Eigen::MatrixXd::Zero(g.n, g.n), g.leader};
    for (int i = 0; i < g.n; ++i) {
        for (int k = g.first[i]; k < g.first[i + 1]; ++k) d.adjacency(i, g.from[k]) = g.weight[k];
    }
    return d;
}

Eigen::VectorXd in_degree(const SparseGraph& g) {
    Eigen::VectorXd c = Eigen::VectorXd::Zero(g.n);
    for (int i = 0; i < g.n; ++i) {
        for (int k = g.first[i]; k < g.first[i + 1]; ++k) c(i) += g.weight[k];
    }
    return c;
}

Eigen::SparseMatrix<double> leader_laplacian(const SparseGraph& g) {
    const Eigen::VectorXd c = in_degree(g);
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(g.links() + static_cast<std::size_t>(g.n));
    for (int i = 0; i < g.n; ++i) {
        t.emplace_back(i, i, c(i) + g.leader(i));
        for (int k = g.first[i]; k < g.first[i + 1]; ++k)
            t.emplace_back(i, g.from[k], -g.weight[k]);
    }
    Eigen::SparseMatrix<double> LR(g.n, g.n);
    LR.setFromTriplets(t.begin(), t.end());
    return LR;
}

Eigen::MatrixXd laplacian(const Graph& g) {
    Eigen::MatrixXd L = -g.adjacency;
    L.diagonal() += in_degree(g);
    return L;
}

Eigen::MatrixXd leader_laplacian(const Graph& g) {
    Eigen::MatrixXd LR = laplacian(g);
    LR.diagonal() += g.leader;
    return LR;
}

namespace {
Eigen::VectorXd sym_eigenvalues(const Eigen::MatrixXd& M) {
    const Eigen::MatrixXd S = 0.5 * (M + M.transpose());
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
}
}  // namespace

double lambda2_sym(const Graph& g) {
    const Eigen::VectorXd ev = sym_eigenvalues(laplacian(g));
    return ev.size() >= 2 ? ev(1) : 0.0;
}

double lambda_min_sym(const Graph& g) {
    return sym_eigenvalues(leader_laplacian(g))(0);
}

namespace {
Eigen::SparseMatrix<double> sym_part(const Eigen::SparseMatrix<double>& M) {
    Eigen::SparseMatrix<double> T = M.transpose();
    return 0.5 * (M + T);
}
}  // namespace

std::vector<double> smallest_eigenvalues(const Eigen::SparseMatrix<double>& S, int count) {
    const Eigen::Index n = S.rows();
    double scale = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) scale = std::max(scale, std::abs(S.coeff(i, i)));
    // Shift just below the spectrum's low end, so that (S + delta I)^-1 has its largest
    // eigenvalues, well apart, at the smallest of S (Laplacians are singular: delta > 0 is needed).
    const double delta = 1e-6 * std::max(scale, 1e-12);
    Eigen::SparseMatrix<double> A = S;
    for (Eigen::Index i = 0; i < n; ++i) A.coeffRef(i, i) += delta;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    const int steps = static_cast<int>(std::min<Eigen::Index>(n, 80));
    Eigen::MatrixXd Q(n, steps + 1);
    Eigen::VectorXd alpha(steps), beta(steps);
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);  // deterministic, generic start
    q += Eigen::VectorXd::LinSpaced(n, 0.0, 37.0).array().sin().matrix();
    Q.col(0) = q.normalized();
    int m = 0;
    for (; m < steps; ++m) {
        Eigen::VectorXd w = ldlt.solve(Q.col(m));
        alpha(m) = Q.col(m).dot(w);
        for (int pass = 0; pass < 2; ++pass)
            w -= Q.leftCols(m + 1) * (Q.leftCols(m + 1).transpose() * w);
        beta(m) = w.norm();
        if (beta(m) < 1e-12 * std::abs(alpha(m))) {
            ++m;
            break;
        }
        Q.col(m + 1) = w / beta(m);
    }
    Eigen::MatrixXd Tm = Eigen::MatrixXd::Zero(m, m);
    for (int k = 0; k < m; ++k) {
        Tm(k, k) = alpha(k);
        if (k + 1 < m) Tm(k, k + 1) = Tm(k + 1, k) = beta(k);
    }
    const Eigen::VectorXd theta =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Tm, Eigen::EigenvaluesOnly).eigenvalues();
    std::vector<double> lambda;
    for (Eigen::Index k = 0; k < theta.size(); ++k) lambda.push_back(1.0 / theta(k) - delta);
    std::sort(lambda.begin(), lambda.end());
    lambda.resize(std::min<std::size_t>(lambda.size(), std::size_t(count)));
    return lambda;
}

double lambda2_sym(const SparseGraph& g) {
    if (g.n < 2) return 0.0;
    Eigen::SparseMatrix<double> L = leader_laplacian(g);
    for (int i = 0; i < g.n; ++i) L.coeffRef(i, i) -= g.leader(i);
    const std::vector<double> ev = smallest_eigenvalues(sym_part(L), 2);
    return ev.size() >= 2 ? ev[1] : 0.0;
}

double lambda_min_sym(const SparseGraph& g) {
    return smallest_eigenvalues(sym_part(leader_laplacian(g)), 1)[0];
}

double min_leader_weight(const SparseGraph& g) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < g.n; ++i) {
        if (g.leader(i) > 0.0 && g.leader(i) < best) best = g.leader(i);
    }
    return std::isinf(best) ? 0.0 : best;
}

double min_leader_weight(const Graph& g) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < g.leader.size(); ++i) {
        if (g.leader(i) > 0.0 && g.leader(i) < best) best = g.leader(i);
    }
    return std::isinf(best) ? 0.0 : best;
}

}  // namespace shoal
