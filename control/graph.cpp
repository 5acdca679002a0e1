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

Graph graph_from_edges(int n, std::span<const TopologyEdge> edges) {
    Graph g{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n)};
    for (const TopologyEdge& e : edges) {
        if (e.from == kLeaderSender) {
            g.leader(e.to) = e.weight;
        } else {
            g.adjacency(e.to, e.from) = e.weight;
        }
    }
    return g;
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
