// Communication graph tools (article Section 2.3): a_ij = weight with which follower i hears
// follower j, a_i0 = weight with which i hears the leader; L = C - A, R = diag(a_i0).
#pragma once

#include <Eigen/Dense>
#include <span>
#include <vector>

#include "control/topology_edge.hpp"

namespace shoal {

struct Graph {
    Eigen::MatrixXd adjacency;   // n x n, zero diagonal
    Eigen::VectorXd leader;      // n
};

Eigen::MatrixXd laplacian(const Graph& g);        // L = C - A
Eigen::MatrixXd leader_laplacian(const Graph& g); // L + R
Eigen::VectorXd in_degree(const Graph& g);        // c_i

// The dense matrices of a topology's edges (control/topology_edge.hpp) for n followers.
Graph graph_from_edges(int n, std::span<const TopologyEdge> edges);

// lambda2 of the symmetric part of the follower Laplacian (Theorem 2's varpi_1..4).
double lambda2_sym(const Graph& g);
// Smallest eigenvalue of the symmetric part of L + R (Theorem 3's varpi_5, varpi_6).
double lambda_min_sym(const Graph& g);
// Smallest positive a_i0 (Theorem 2); 0 if no follower hears the leader.
double min_leader_weight(const Graph& g);

}  // namespace shoal
