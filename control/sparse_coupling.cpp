#include "control/sparse_coupling.hpp"

#include <Eigen/SparseCholesky>
#include <algorithm>

namespace shoal {

bool is_symmetric(const Eigen::SparseMatrix<double>& A) {
    if (A.rows() != A.cols()) return false;
    const Eigen::SparseMatrix<double> At = A.transpose();
    return (A - At).squaredNorm() == 0.0;
}

std::optional<SparseCoupling> SparseCoupling::factor(const Eigen::SparseMatrix<double>& LR,
                                                     std::string& why) {
    if (!is_symmetric(LR)) {
        why = "L+R is not symmetric (a directed topology or unequal weights a_ij != a_ji)";
        return std::nullopt;
    }
    // AMD keeps the factor's fill small on the grids and geometric graphs fleets use.
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>>
        ldlt(LR);
    if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0.0).any()) {
        why = "L+R is not positive definite";
        return std::nullopt;
    }
    SparseCoupling c;
    Eigen::SparseMatrix<double> F = ldlt.matrixL().nestedExpression();
    F.makeCompressed();
    const int n = static_cast<int>(LR.rows());
    c.column_first_.assign(F.outerIndexPtr(), F.outerIndexPtr() + n + 1);
    c.row_.assign(F.innerIndexPtr(), F.innerIndexPtr() + F.nonZeros());
    c.value_.assign(F.valuePtr(), F.valuePtr() + F.nonZeros());
    c.d_ = ldlt.vectorD();
    const auto& p = ldlt.permutationP().indices();
    c.position_.assign(p.data(), p.data() + n);

    // Takahashi's recurrence for Z = (F D F^T)^-1 on F's pattern, last column first:
    //   Z_rj = -sum_{k in col j} F_kj Z_rk  (r in col j),
    //   Z_jj = 1/D_j - sum_{k in col j} F_kj Z_kj.
    // Every Z_rk it reads lies on F's pattern (the pattern of a Cholesky factor is closed under
    // this recurrence) in a column after j, so already known.
    std::vector<double> z(c.value_.size(), 0.0);
    Eigen::VectorXd z_diag(n);
    const auto at = [&](int r, int col) -> double {  // Z_r,col with r > col, on the pattern
        const auto begin = c.row_.begin() + c.column_first_[col];
        const auto end = c.row_.begin() + c.column_first_[col + 1];
        return z[std::size_t(std::lower_bound(begin, end, r) - c.row_.begin())];
    };
    for (int j = n - 1; j >= 0; --j) {
        const int first = c.column_first_[j], last = c.column_first_[j + 1];
        for (int a = first; a < last; ++a) {
            const int r = c.row_[a];
            double sum = 0.0;
            for (int b = first; b < last; ++b) {
                const int k = c.row_[b];
                sum += c.value_[b] * (k == r ? z_diag(r) : at(std::max(r, k), std::min(r, k)));
            }
            z[a] = -sum;
        }
        double sum = 0.0;
        for (int a = first; a < last; ++a) sum += c.value_[a] * z[a];
        z_diag(j) = 1.0 / c.d_(j) - sum;
    }
    c.inverse_diagonal_.resize(n);
    for (int i = 0; i < n; ++i) c.inverse_diagonal_(i) = z_diag(c.position_[i]);
    return c;
}

void SparseCoupling::mix(const Mat5X& g, Mat5X& out, Mat5X& work) const {
    const int n = static_cast<int>(position_.size());
    for (int i = 0; i < n; ++i) work.col(position_[i]) = g.col(i);
    for (int j = 0; j < n; ++j) {  // F y = P g
        for (int p = column_first_[j]; p < column_first_[j + 1]; ++p)
            work.col(row_[p]) -= value_[p] * work.col(j);
    }
    for (int j = 0; j < n; ++j) work.col(j) /= d_(j);
    for (int j = n - 1; j >= 0; --j) {  // F^T x = D^-1 y
        for (int p = column_first_[j]; p < column_first_[j + 1]; ++p)
            work.col(j) -= value_[p] * work.col(row_[p]);
    }
    for (int i = 0; i < n; ++i) out.col(i) = work.col(position_[i]);
}

}  // namespace shoal
