// Communication graph tools (article Section 2.3): a_ij = weight with which follower i hears
// follower j, a_i0 = weight with which i hears the leader; L = C - A, R = diag(a_i0).
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <vector>

#include "control/topology_edge.hpp"

namespace shoal {

struct Graph {
    Eigen::MatrixXd adjacency;  // n x n, zero diagonal
    Eigen::VectorXd leader;     // n
};

// The same graph stored by receiver (CSR): follower i hears from[k] with weight[k] for k in
// [first[i], first[i + 1]), ascending in from; memory and cost linear in followers + links.
struct SparseGraph {
    int n = 0;
    std::vector<int> first{0};  // n + 1
    std::vector<int> from;
    std::vector<double> weight;  // a_ij > 0
    Eigen::VectorXd leader;      // a_i0, n
    std::size_t links() const { return from.size(); }
};

// A (to, from, weight) list, 0-based, sorted by (to, from), without duplicates or self loops
// (the mission's `topology.edges`); from == -1 is the leader.
struct GraphEdge {
    int to = 0, from = 0;
    double weight = 1.0;
};
SparseGraph make_sparse_graph(int n, const std::vector<GraphEdge>& sorted_edges);
Graph to_dense(const SparseGraph& g);
Eigen::VectorXd in_degree(const SparseGraph& g);                     // c_i
Eigen::SparseMatrix<double> leader_laplacian(const SparseGraph& g);  // L + R

Eigen::MatrixXd laplacian(const Graph& g);         // L = C - A
Eigen::MatrixXd leader_laplacian(const Graph& g);  // L + R
Eigen::VectorXd in_degree(const Graph& g);         // c_i

// Up to this many followers the spectra below are computed densely (exactly); beyond, by
// shift-invert Lanczos on the sparse matrices (cost about linear in followers + links).
inline constexpr int kDenseSpectrumFollowers = 400;
double lambda2_sym(const SparseGraph& g);
double lambda_min_sym(const SparseGraph& g);
double min_leader_weight(const SparseGraph& g);
// The `count` smallest eigenvalues of a sparse symmetric matrix, ascending (shift-invert
// Lanczos with full reorthogonalisation; a sparse LDL^T factorisation of S + delta I).
std::vector<double> smallest_eigenvalues(const Eigen::SparseMatrix<double>& S, int count);

// lambda2 of the symmetric part of the follower Laplacian (Theorem 2's varpi_1..4).
double lambda2_sym(const Graph& g);
// Smallest eigenvalue of the symmetric part of L + R (Theorem 3's varpi_5, varpi_6).
double lambda_min_sym(const Graph& g);
// Smallest positive a_i0 (Theorem 2); 0 if no follower hears the leader.
double min_leader_weight(const Graph& g);

}  // namespace shoal
