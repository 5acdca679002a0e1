// The `paper` coupling of eq. 30, U = 1 (x) U_0 - d^ - ((L+R)^-1 (x) I5) g, without forming the
// dense (L+R)^-1: one sparse LDL^T factorisation of L+R per topology, then one solve per change
// of g (cost linear in the factor's entries, not n^2). Follower i uses its own current g_i, so it
// also needs [(L+R)^-1]_ii: the diagonal of the inverse, from Takahashi's recurrence on the
// factor (only the entries of the inverse on the factor's pattern are ever formed).
// L+R must be symmetric (an undirected topology, a_ij = a_ji): then, with every follower
// reachable from the leader, it is positive definite, and LDL^T needs no pivoting.
#pragma once

#include <Eigen/SparseCore>
#include <optional>
#include <string>
#include <vector>

#include "control/types.hpp"

namespace shoal {

class SparseCoupling {
  public:
    // Factors L+R (n x n, symmetric); nullopt with the reason in `why` when it is not symmetric
    // or not positive definite.
    static std::optional<SparseCoupling> factor(const Eigen::SparseMatrix<double>& LR,
                                                std::string& why);

    // Every column of g mixed through the inverse: out.col(i) = sum_j [(L+R)^-1]_ij g.col(j).
    // `work` is scratch; out and work must already be 5 x n (nothing is allocated).
    void mix(const Mat5X& g, Mat5X& out, Mat5X& work) const;

    // [(L+R)^-1]_ii, one per follower.
    const Eigen::VectorXd& inverse_diagonal() const { return inverse_diagonal_; }

  private:
    // P (L+R) P^T = F D F^T with F unit lower, kept as plain arrays (Eigen's solver objects
    // cannot be copied, and their solve allocates): F's strictly lower part by column (CSC,
    // rows ascending), D, and the position of each follower in the factor's order.
    std::vector<int> column_first_, row_;
    std::vector<double> value_;
    Eigen::VectorXd d_;
    std::vector<int> position_;
    Eigen::VectorXd inverse_diagonal_;
};

// True when the square sparse matrix equals its transpose exactly.
bool is_symmetric(const Eigen::SparseMatrix<double>& A);

}  // namespace shoal
