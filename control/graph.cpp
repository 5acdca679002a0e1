#include "control/graph.hpp"

#include <limits>

namespace shoal {

Eigen::VectorXd in_degree(const Graph& g) { return g.adjacency.rowwise().sum(); }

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

std::vector<int> unreachable_followers(const Graph& g) {
    const int n = static_cast<int>(g.leader.size());
    std::vector<char> reached(n, 0);
    std::vector<int> frontier;
    for (int i = 0; i < n; ++i) {
        if (g.leader(i) > 0.0) {
            reached[i] = 1;
            frontier.push_back(i);
        }
    }
    // Information flows from j to i when a_ij > 0.
    while (!frontier.empty()) {
        const int j = frontier.back();
        frontier.pop_back();
        for (int i = 0; i < n; ++i) {
            if (!reached[i] && g.adjacency(i, j) > 0.0) {
                reached[i] = 1;
                frontier.push_back(i);
            }
        }
    }
    std::vector<int> missing;
    for (int i = 0; i < n; ++i) {
        if (!reached[i]) missing.push_back(i);
    }
    return missing;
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

double lambda_min_sym(const Graph& g) { return sym_eigenvalues(leader_laplacian(g))(0); }

double min_leader_weight(const Graph& g) {
    double best = std::numeric_limits<double>::infinity();
    for (int i = 0; i < g.leader.size(); ++i) {
        if (g.leader(i) > 0.0 && g.leader(i) < best) best = g.leader(i);
    }
    return std::isinf(best) ? 0.0 : best;
}

}  // namespace shoal
