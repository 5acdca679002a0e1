#include "sim/engine/separation.hpp"

#include <algorithm>
#include <cmath>

namespace shoal {

namespace {

constexpr Eigen::Index kBruteForceBelow = 48;  // vehicles; fewer: every pair beats a grid
constexpr double kMaxCellsPerAxis = 1 << 20;   // cell coordinates fit 21 bits each

struct Pair {
    double d = std::numeric_limits<double>::infinity();
    Eigen::Index i = -1, j = -1;  // columns of the gathered positions
};

void consider(const Eigen::Matrix3Xd& P, Eigen::Index i, Eigen::Index j, Pair& best) {
    const double d = (P.col(i) - P.col(j)).norm();
    if (d < best.d) best = {d, i, j};
}

// Followers 0..n-1, then the leader (column n); only finite positions.
Eigen::Index gather(const Mat5X& eta, const Vec5& leader_p, Eigen::Matrix3Xd& P,
                    std::vector<int>& column) {
    const Eigen::Index n = eta.cols();
    if (P.cols() < n + 1) P.resize(3, n + 1);
    column.clear();
    Eigen::Index count = 0;
    for (Eigen::Index i = 0; i <= n; ++i) {
        const Eigen::Vector3d p =
            i < n ? Eigen::Vector3d(eta.col(i).head<3>()) : Eigen::Vector3d(leader_p.head<3>());
        if (!p.allFinite()) continue;
        P.col(count++) = p;
        column.push_back(int(i));
    }
    return count;
}

// The leader first, then followers in ascending order.
Separation to_separation(const Pair& p, const std::vector<int>& column, Eigen::Index n, double t) {
    if (p.i < 0) return {};
    int a = column[p.i] == n ? -1 : column[p.i], b = column[p.j] == n ? -1 : column[p.j];
    if (b < a) std::swap(a, b);
    return {p.d, a, b, t};
}

}  // namespace

namespace {
Pair every_pair(const Eigen::Matrix3Xd& P, Eigen::Index m) {
    Pair best;
    for (Eigen::Index i = 0; i < m; ++i) {
        for (Eigen::Index j = i + 1; j < m; ++j) consider(P, i, j, best);
    }
    return best;
}
}  // namespace

Separation closest_pair_brute_force(const Mat5X& eta, const Vec5& leader_p, double t) {
    Eigen::Matrix3Xd P;
    std::vector<int> column;
    const Eigen::Index m = gather(eta, leader_p, P, column);
    return to_separation(every_pair(P, m), column, eta.cols(), t);
}

Separation closest_pair(const Mat5X& eta, const Vec5& leader_p, double t, SeparationGrid& g) {
    const Eigen::Index n = eta.cols();
    const Eigen::Index m = gather(eta, leader_p, g.points, g.column);
    if (m < 2) return {};
    if (m < kBruteForceBelow) return to_separation(every_pair(g.points, m), g.column, n, t);
    const Eigen::Matrix3Xd& P = g.points;
    const Eigen::Vector3d lo = P.leftCols(m).rowwise().minCoeff(),
                          hi = P.leftCols(m).rowwise().maxCoeff();
    const double extent = (hi - lo).maxCoeff();
    if (extent == 0.0) return to_separation(Pair{0.0, 0, 1}, g.column, n, t);  // all at one point
    // A cell about the spacing of a planar formation, or near the last sample's answer.
    const double spacing = extent / std::sqrt(double(m));
    double cell = g.cell_hint > 0.0 ? g.cell_hint : spacing;
    for (;;) {
        cell = std::max(cell, extent / (kMaxCellsPerAxis - 4.0));
        auto coord = [&](Eigen::Index i, int axis) {
            return std::uint64_t((P(axis, i) - lo(axis)) / cell) + 1;
        };
        auto key = [](std::uint64_t x, std::uint64_t y, std::uint64_t z) {
            return (x << 42) | (y << 21) | z;
        };
        g.cells.clear();
        for (Eigen::Index i = 0; i < m; ++i)
            g.cells.emplace_back(key(coord(i, 0), coord(i, 1), coord(i, 2)), int(i));
        std::sort(g.cells.begin(), g.cells.end());
        Pair best;
        for (Eigen::Index i = 0; i < m; ++i) {
            const std::uint64_t x = coord(i, 0), y = coord(i, 1), z = coord(i, 2);
            for (std::uint64_t cx = x - 1; cx <= x + 1; ++cx) {
                for (std::uint64_t cy = y - 1; cy <= y + 1; ++cy) {
                    // The cells z - 1, z, z + 1 of this column are consecutive keys: one search
                    // and one scan. Each pair once: only partners of a higher column.
                    const std::uint64_t first = key(cx, cy, z - 1), last = key(cx, cy, z + 1);
                    auto it = std::lower_bound(g.cells.begin(), g.cells.end(),
                                               std::make_pair(first, int(i) + 1));
                    for (; it != g.cells.end() && it->first <= last; ++it)
                        if (it->second > int(i)) consider(P, i, it->second, best);
                }
            }
        }
        // Every pair closer than one cell was compared: the answer is exact if it is that close.
        if (best.i >= 0 && best.d <= cell) {
            g.cell_hint = std::max(2.0 * best.d, 1e-3 * spacing);
            return to_separation(best, g.column, n, t);
        }
        cell = best.i >= 0 ? best.d : 2.0 * cell;
    }
}

}  // namespace shoal
