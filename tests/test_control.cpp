// The article's algorithms (control/): fractional powers, FxTDO, FxTSO, graph tools, the
// fixed-time bounds, the event trigger and the consensus controller. Every expected value is
// derived here from the mathematics of docs/scenario.md sections 2-5, not from the code's output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "control/bounds.hpp"
#include "control/consensus_controller.hpp"
#include "control/event_trigger.hpp"
#include "control/fxtdo.hpp"
#include "control/graph.hpp"
#include "control/leader_observer.hpp"
#include "control/reachability.hpp"
#include "control/sig.hpp"
#include "sim/engine/leader.hpp"
#include "tests/support/floats.hpp"

namespace shoal {
namespace {

// ---------------------------------------------------------------------------------------------
// Helpers

// Symmetric log-spaced grid: 0, +-10^e for e in [lo, hi] with `per_decade` points a decade.
std::vector<double> log_grid(double lo_exp, double hi_exp, int per_decade) {
    std::vector<double> g;
    const int count = static_cast<int>((hi_exp - lo_exp) * per_decade);
    for (int k = 0; k <= count; ++k)
        g.push_back(std::pow(10.0, lo_exp + static_cast<double>(k) / per_decade));
    return g;
}

// Largest |entry| of a dynamic-size matrix, by a plain loop: Eigen's vectorised reductions of
// dynamic sizes trip a GCC 12 -Wmaybe-uninitialized false positive under -march=native (AVX-512).
double max_abs(const Eigen::Ref<const Eigen::MatrixXd>& m) {
    double worst = 0.0;
    for (Eigen::Index c = 0; c < m.cols(); ++c)
        for (Eigen::Index r = 0; r < m.rows(); ++r) worst = std::max(worst, std::abs(m(r, c)));
    return worst;
}

double rel_err(double a, double b) {
    const double scale = std::max(std::abs(a), std::abs(b));
    return scale == 0.0 ? 0.0 : std::abs(a - b) / scale;
}

// Directed graph from 1-based undirected edges (both ways) and 1-based leader receivers.
Graph make_graph(int n, const std::vector<std::pair<int, int>>& both_ways,
                 const std::vector<int>& hears_leader) {
    Graph g;
    g.adjacency = Eigen::MatrixXd::Zero(n, n);
    g.leader = Eigen::VectorXd::Zero(n);
    for (const auto& [i, j] : both_ways) {
        g.adjacency(i - 1, j - 1) = 1.0;
        g.adjacency(j - 1, i - 1) = 1.0;
    }
    for (int i : hears_leader) g.leader(i - 1) = 1.0;
    return g;
}

// The graph's links as edges, for the one reachability function (control/reachability.hpp).
std::vector<int> unreachable_followers(const Graph& g) {
    std::vector<TopologyEdge> edges;
    const int n = static_cast<int>(g.leader.size());
    for (int i = 0; i < n; ++i) {
        if (g.leader(i) > 0.0) edges.push_back({i, kLeaderSender, g.leader(i)});
        for (int j = 0; j < n; ++j) {
            if (g.adjacency(i, j) > 0.0) edges.push_back({i, j, g.adjacency(i, j)});
        }
    }
    return unreachable_followers(n, edges);
}

// docs/scenario.md section 2, topology A: ring 1-2-4-5-3-1 both ways, leader to 1 and 2.
Graph topology_a() {
    return make_graph(5, {{1, 2}, {2, 4}, {4, 5}, {5, 3}, {3, 1}}, {1, 2});
}
// Topology B: path 1-2-3-4-5 both ways, leader to 3.
Graph topology_b() {
    return make_graph(5, {{1, 2}, {2, 3}, {3, 4}, {4, 5}}, {3});
}

// Cyclic Jacobi eigenvalue iteration for a small symmetric matrix: an algorithm independent of
// Eigen's tridiagonal QR, so that the graph eigenvalues are checked against a second method.
std::vector<double> jacobi_eigenvalues(Eigen::MatrixXd S) {
    const Eigen::Index n = S.rows();
    for (int sweep = 0; sweep < 100; ++sweep) {
        double off = 0.0;
        for (Eigen::Index p = 0; p < n; ++p)
            for (Eigen::Index q = p + 1; q < n; ++q) off += S(p, q) * S(p, q);
        if (off < 1e-30) break;
        for (Eigen::Index p = 0; p < n; ++p) {
            for (Eigen::Index q = p + 1; q < n; ++q) {
                if (std::abs(S(p, q)) < 1e-300) continue;
                const double theta = (S(q, q) - S(p, p)) / (2.0 * S(p, q));
                const double t =
                    (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
                const double c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
                for (Eigen::Index k = 0; k < n; ++k) {  // S := S G (columns p, q)
                    const double skp = S(k, p), skq = S(k, q);
                    S(k, p) = c * skp - s * skq;
                    S(k, q) = s * skp + c * skq;
                }
                for (Eigen::Index k = 0; k < n; ++k) {  // S := G^T S (rows p, q)
                    const double spk = S(p, k), sqk = S(q, k);
                    S(p, k) = c * spk - s * sqk;
                    S(q, k) = s * spk + c * sqk;
                }
            }
        }
    }
    std::vector<double> ev(static_cast<std::size_t>(n));
    for (Eigen::Index k = 0; k < n; ++k) ev[static_cast<std::size_t>(k)] = S(k, k);
    std::sort(ev.begin(), ev.end());
    return ev;
}

// Plain Gauss-Jordan inverse with partial pivoting (small matrices only).
Eigen::MatrixXd gauss_jordan_inverse(Eigen::MatrixXd A) {
    const Eigen::Index n = A.rows();
    Eigen::MatrixXd inv = Eigen::MatrixXd::Identity(n, n);
    for (Eigen::Index c = 0; c < n; ++c) {
        Eigen::Index p = c;
        for (Eigen::Index r = c + 1; r < n; ++r)
            if (std::abs(A(r, c)) > std::abs(A(p, c))) p = r;
        A.row(c).swap(A.row(p));
        inv.row(c).swap(inv.row(p));
        const double pivot = A(c, c);
        A.row(c) /= pivot;
        inv.row(c) /= pivot;
        for (Eigen::Index r = 0; r < n; ++r) {
            if (r == c) continue;
            const double f = A(r, c);
            A.row(r) -= f * A.row(c);
            inv.row(r) -= f * inv.row(c);
        }
    }
    return inv;
}

Eigen::MatrixXd sym(const Eigen::MatrixXd& M) {
    return 0.5 * (M + M.transpose());
}

// ---------------------------------------------------------------------------------------------
// sig^a(x) = |x|^a sign(x)

const double kPowers[] = {0.6, 1.2, 0.5, 1.4, 1.0 / 3.0, 7.0 / 3.0};

TEST(Sig, OddSymmetryAndExactZero) {
    for (double a : kPowers) {
        EXPECT_EQ(sig(0.0, a), 0.0) << "a=" << a;
        EXPECT_EQ(sig(-0.0, a), 0.0) << "a=" << a;
        EXPECT_FALSE(std::isnan(sig(0.0, a)));
        for (double x : log_grid(-12, 6, 7)) {
            EXPECT_EQ(sig(-x, a), -sig(x, a)) << "a=" << a << " x=" << x;
            EXPECT_GT(sig(x, a), 0.0);
        }
    }
}

TEST(Sig, MagnitudeIsPowerOnLogGrid) {
    for (double a : kPowers) {
        for (double x : log_grid(-12, 6, 10)) {
            const double expected = std::pow(x, a);
            EXPECT_LE(rel_err(std::abs(sig(x, a)), expected), 1e-15) << "a=" << a << " x=" << x;
            EXPECT_LE(rel_err(std::abs(sig(-x, a)), expected), 1e-15) << "a=" << a << " x=" << -x;
        }
    }
}

TEST(Sig, BatchedFormsEqualScalar) {
    std::vector<double> xs = {0.0};
    for (double x : log_grid(-12, 6, 10)) {
        xs.push_back(x);
        xs.push_back(-x);
    }
    const Eigen::Index m = static_cast<Eigen::Index>(xs.size());
    const Eigen::ArrayXd x = Eigen::Map<const Eigen::ArrayXd>(xs.data(), m);
    const std::pair<double, double> pairs[] = {{0.6, 1.2}, {0.5, 1.4}, {1.0 / 3.0, 7.0 / 3.0}};
    const PowerShape shapes[] = {PowerShape{}, PowerShape{0.1, 0.0}, PowerShape{kInf, 0.01},
                                 PowerShape{0.1, 0.01}};
    for (const auto& [a, b] : pairs) {
        for (const PowerShape& shape : shapes) {
            Eigen::ArrayXd out_a(m), out_b(m);
            sig_pair(x, a, b, out_a, out_b, shape);
            for (Eigen::Index k = 0; k < m; ++k) {
                EXPECT_LE(rel_err(out_a(k), sig(x(k), a, shape)), 1e-13)
                    << "a=" << a << " x=" << x(k);
                EXPECT_LE(rel_err(out_b(k), sig(x(k), b, shape)), 1e-13)
                    << "b=" << b << " x=" << x(k);
            }
        }
        Eigen::ArrayXd sum(m);
        sig_sum(x, a, b, sum);
        for (Eigen::Index k = 0; k < m; ++k) {
            EXPECT_LE(rel_err(sum(k), sig(x(k), a) + sig(x(k), b)), 1e-13) << "a+b x=" << x(k);
        }
    }
}

// Every entry of a batch is made by the same packet code whatever its position and the batch's
// length (no scalar peel or tail through libm), so a value's power is the same bits in a
// batch of 1 as in a batch of 1000, at any offset: what keeps a parallel partition's bits.
TEST(Sig, BatchedPowerDoesNotDependOnPositionOrLength) {
    const Eigen::ArrayXd x = Eigen::ArrayXd::LinSpaced(101, -3.0, 3.0) * 0.37;
    const PowerShape shape{0.1, 0.0};
    Eigen::ArrayXd whole_a(101), whole_b(101), whole_sum(101);
    sig_pair(x, 0.5, 1.4, whole_a, whole_b, shape);
    sig_sum(x, 0.6, 1.2, whole_sum);
    for (Eigen::Index begin : {0, 1, 3, 7, 50}) {
        for (Eigen::Index n = 1; begin + n <= 101; n += 7) {
            Eigen::ArrayXd a(n), b(n), sum(n);
            sig_pair(x.segment(begin, n), 0.5, 1.4, a, b, shape);
            sig_sum(x.segment(begin, n), 0.6, 1.2, sum);
            for (Eigen::Index k = 0; k < n; ++k) {
                ASSERT_EQ(a(k), whole_a(begin + k)) << begin << "+" << k << " of " << n;
                ASSERT_EQ(b(k), whole_b(begin + k)) << begin << "+" << k << " of " << n;
                ASSERT_EQ(sum(k), whole_sum(begin + k)) << begin << "+" << k << " of " << n;
            }
        }
    }
}

// The batched powers (control/sig.cpp's own log and exp) against libm's pow over the whole
// double range, at 0.2 decades: within 3e-13 where pow's result is a normal number (the error
// of exp(a ln|x|) grows with |a ln|x||, 1600 at most here; within 2e-14 for |x| in 1e-12..1e6),
// below the normal range below it too, and infinity above it; infinity and NaN come out as
// themselves.
TEST(Sig, BatchedPowersFollowPowOverTheWholeRange) {
    std::vector<double> xs;
    for (double x : log_grid(-307, 308, 5)) {
        xs.push_back(x);
        xs.push_back(-x);
    }
    const Eigen::Index m = static_cast<Eigen::Index>(xs.size());
    const Eigen::ArrayXd x = Eigen::Map<const Eigen::ArrayXd>(xs.data(), m);
    const std::pair<double, double> pairs[] = {
        {0.6, 1.2}, {0.5, 1.4}, {1.0 / 3.0, 7.0 / 3.0}, {0.7, 1.3}, {2.5, 0.3}};
    int underflows = 0, overflows = 0;
    for (const auto& [a, b] : pairs) {
        Eigen::ArrayXd out_a(m), out_b(m);
        sig_pair(x, a, b, out_a, out_b);
        for (Eigen::Index k = 0; k < m; ++k) {
            for (const auto& [power, got] : {std::pair{a, out_a(k)}, std::pair{b, out_b(k)}}) {
                const double expected = std::copysign(std::pow(std::abs(x(k)), power), x(k));
                const double mag = std::abs(expected);
                if (mag < std::numeric_limits<double>::min()) {
                    // 0 from exp; a subnormal where the power is a product of powers.
                    EXPECT_LT(std::abs(got), std::numeric_limits<double>::min())
                        << "a=" << power << " x=" << x(k);
                    underflows += 1;
                } else if (mag > std::numeric_limits<double>::max()) {
                    EXPECT_EQ(got, expected) << "a=" << power << " x=" << x(k);
                    overflows += 1;
                } else {
                    EXPECT_LE(rel_err(got, expected), 3e-13) << "a=" << power << " x=" << x(k);
                    if (std::abs(x(k)) >= 1e-12 && std::abs(x(k)) <= 1e6)
                        EXPECT_LE(rel_err(got, expected), 2e-14) << "a=" << power << " x=" << x(k);
                }
            }
        }
    }
    EXPECT_GT(underflows, 0);
    EXPECT_GT(overflows, 0);
    const double specials[] = {kInf, -kInf, std::numeric_limits<double>::quiet_NaN(), 1e-310};
    const Eigen::Map<const Eigen::ArrayXd> s(specials, 4);
    Eigen::ArrayXd out_a(4), out_b(4), sum(4);
    sig_pair(s, 0.6, 1.2, out_a, out_b);
    sig_sum(s, 0.6, 1.2, sum);
    EXPECT_EQ(out_a(0), kInf);
    EXPECT_EQ(out_b(1), -kInf);
    EXPECT_EQ(sum(1), -kInf);
    EXPECT_TRUE(std::isnan(out_a(2)) && std::isnan(out_b(2)) && std::isnan(sum(2)));
    // A subnormal is taken as the smallest normal, as Eigen's plog did: a tiny positive power.
    EXPECT_GT(out_a(3), 0.0);
    EXPECT_LT(out_a(3), 1e-180);
}

TEST(Sig, BatchedExactZeroAtZero) {
    const Eigen::ArrayXd x = Eigen::ArrayXd::Zero(7);
    for (const PowerShape& shape : {PowerShape{}, PowerShape{0.1, 0.01}}) {
        Eigen::ArrayXd out_a(7), out_b(7), sum(7);
        sig_pair(x, 0.6, 1.2, out_a, out_b, shape);
        sig_sum(x, 0.6, 1.2, sum);
        for (Eigen::Index k = 0; k < 7; ++k) {
            EXPECT_EQ(out_a(k), 0.0);
            EXPECT_EQ(out_b(k), 0.0);
            EXPECT_EQ(sum(k), 0.0);
        }
    }
}

TEST(Sig, MonotoneIncreasing) {
    std::vector<double> xs;
    for (double x : log_grid(-12, 6, 10)) xs.push_back(-x);
    std::reverse(xs.begin(), xs.end());
    xs.push_back(0.0);
    for (double x : log_grid(-12, 6, 10)) xs.push_back(x);
    for (const PowerShape& shape : {PowerShape{}, PowerShape{0.1, 0.01}}) {
        for (double a : kPowers) {
            for (std::size_t k = 1; k < xs.size(); ++k) {
                EXPECT_LT(sig(xs[k - 1], a, shape), sig(xs[k], a, shape))
                    << "a=" << a << " x=" << xs[k];
            }
        }
    }
}

TEST(Sig, PowerCapContinuesLinearly) {
    const double X = 0.1;
    const PowerShape shape{X, 0.0};
    for (double a : {1.2, 1.4, 7.0 / 3.0}) {
        const double value = std::pow(X, a), slope = a * std::pow(X, a - 1.0);
        // Beyond the cap: the tangent line at X.
        for (double x : {0.1000001, 0.2, 1.0, 25.0, 1e4}) {
            EXPECT_LE(rel_err(sig(x, a, shape), value + slope * (x - X)), 1e-14)
                << "a=" << a << " x=" << x;
            EXPECT_LE(rel_err(sig(-x, a, shape), -(value + slope * (x - X))), 1e-14) << "a=" << a;
        }
        // Inside the cap: the plain power.
        for (double x : {1e-6, 0.05, 0.099})
            EXPECT_LE(rel_err(sig(x, a, shape), std::pow(x, a)), 1e-15);
        // Continuous at X: both one-sided limits agree with X^a.
        const double d = 1e-13;
        EXPECT_NEAR(sig(X - d, a, shape), value, 1e-12);
        EXPECT_NEAR(sig(X + d, a, shape), value, 1e-12);
        EXPECT_NEAR(sig(-X - d, a, shape), -value, 1e-12);
        // Continuous slope: the one-sided difference quotients differ only by the power side's
        // curvature, |f''| h / 2 with f'' = a (a-1) X^(a-2), plus round-off eps |f| / h.
        const double h = 1e-6;
        const double right = (sig(X + h, a, shape) - sig(X, a, shape)) / h;
        const double left = (sig(X, a, shape) - sig(X - h, a, shape)) / h;
        const double curvature = a * (a - 1.0) * std::pow(X, a - 2.0);
        EXPECT_NEAR(right, slope, 1e-9) << "linear side, a=" << a;
        EXPECT_NEAR(left, right, 0.6 * curvature * h + 1e-9) << "a=" << a;
    }
    // Powers below 1 are never capped.
    EXPECT_DOUBLE_EQ(sig(5.0, 0.6, shape), std::pow(5.0, 0.6));
}

TEST(Sig, LinearZoneForFractionalPowers) {
    const double eps = 0.01;
    const PowerShape shape{kInf, eps};
    for (double a : {0.6, 0.5, 1.0 / 3.0}) {
        const double slope = std::pow(eps, a - 1.0);
        for (double x : {0.9 * eps, 0.5 * eps, 1e-3 * eps, 1e-9 * eps, -0.3 * eps}) {
            EXPECT_LE(rel_err(sig(x, a, shape), slope * x), 1e-15) << "a=" << a << " x=" << x;
        }
        // Outside the zone: the plain power.
        EXPECT_LE(rel_err(sig(0.5, a, shape), std::pow(0.5, a)), 1e-15);
        // Continuous at eps, from both sides, to eps^a.
        const double value = std::pow(eps, a);
        EXPECT_NEAR(sig(eps * (1.0 - 1e-13), a, shape), value, 1e-12) << "a=" << a;
        EXPECT_NEAR(sig(eps * (1.0 + 1e-13), a, shape), value, 1e-12) << "a=" << a;
        EXPECT_NEAR(sig(-eps * (1.0 - 1e-13), a, shape), -value, 1e-12) << "a=" << a;
    }
    // Powers above 1 have no linear zone.
    EXPECT_DOUBLE_EQ(sig(0.005, 1.2, shape), std::pow(0.005, 1.2));
}

// ---------------------------------------------------------------------------------------------
// FxTDO (docs/scenario.md section 3, Theorem 1)

TEST(Fxtdo, SettlingBoundClosedForm) {
    const double closed = std::pow(2.0, (1.0 - 0.6) / 2.0) / (0.2 * 0.4) +
                          std::pow(2.0, (1.0 - 1.2) / 2.0) / (0.3 * 0.2);
    EXPECT_NEAR(closed, 29.9, 0.05);
    EXPECT_NEAR(fxtdo_settling_bound(FxtdoGains{}), closed, 1e-12);
    FxtdoGains faster;
    faster.k1 = 0.4;
    faster.k2 = 0.6;
    EXPECT_NEAR(fxtdo_settling_bound(faster), closed / 2.0, 1e-12);
}

// The discrete double integrator f_{k+1} = f_k + h d(t_k), d = 3 + 2 sin(0.3 t) (|d| <= 5 < k3),
// observed from f^_0 = f_0 + e0 for e0 over nine orders of magnitude, both signs, all in one
// batched observer (one component per e0).
TEST(Fxtdo, FixedTimeConvergenceFromAnyInitialError) {
    const FxtdoGains gains;
    const double h = 0.01;
    const double T_d = fxtdo_settling_bound(gains);
    auto d = [](double t) { return 3.0 + 2.0 * std::sin(0.3 * t); };

    std::vector<double> e0;
    for (double m : {1e-3, 1e-2, 1e-1, 1.0, 1e1, 1e2, 1e3, 1e6}) {
        e0.push_back(m);
        e0.push_back(-m);
    }
    const Eigen::Index m = static_cast<Eigen::Index>(e0.size());
    double f = 0.0;
    FxtdoState st = make_fxtdo_state(Eigen::ArrayXd::Constant(m, f));
    for (Eigen::Index c = 0; c < m; ++c) st.f_hat(c) += e0[static_cast<std::size_t>(c)];

    const double tol = 0.02;
    std::vector<double> entry(static_cast<std::size_t>(m),
                              kInf);  // last time outside the tolerance
    std::vector<double> worst_after_Td(static_cast<std::size_t>(m), 0.0);
    double worst_sliding = 0.0;
    const long steps = static_cast<long>(std::ceil(2.0 * T_d / h));
    for (long k = 0; k < steps; ++k) {
        const double t = k * h;
        const double f_next = f + h * d(t);
        fxtdo_step(gains, h, Eigen::ArrayXd::Constant(m, f_next), st);
        // fxtdo_step consumed f_{k+1}: its d^_{k+1} estimates (f_{k+1} - f_k) / h = d(t_k).
        const double t_next = (k + 1) * h;
        for (Eigen::Index c = 0; c < m; ++c) {
            const auto cc = static_cast<std::size_t>(c);
            const double err = std::abs(st.d_hat(c) - d(t));
            if (err > tol || std::isinf(entry[cc])) {
                if (err > tol)
                    entry[cc] = kInf;
                else
                    entry[cc] = t_next;
            }
            if (t_next >= T_d) {
                worst_after_Td[cc] = std::max(worst_after_Td[cc], err);
                // On the sliding set the implicit step is exact: d^ is the measured difference.
                worst_sliding = std::max(worst_sliding, std::abs(st.d_hat(c) - (f_next - f) / h));
            }
        }
        f = f_next;
    }
    for (std::size_t c = 0; c < e0.size(); ++c) {
        EXPECT_LE(worst_after_Td[c], tol) << "e0=" << e0[c];
        EXPECT_LT(entry[c], T_d) << "e0=" << e0[c];
    }
    EXPECT_LT(worst_sliding, 1e-9);
    // Fixed time: the entry time is bounded whatever e0 is (an exponential observer needs
    // log(e0 / tol) / lambda, without bound). Away from the sliding band, |f~| shrinks at least
    // at the rate k1 |f~|^alpha + k2 |f~|^beta + k3 - sup|d|, so it reaches 0 before
    //   T(e) = int_0^e df / (k1 f^alpha + k2 f^beta + k3 - sup|d|),
    // and an Euler step, which uses the rate at its start (the largest on the step), is no
    // slower. T(infinity) is finite: that is the fixed-time property, and T(1e6) < T_d.
    const double d_sup = 5.0;
    auto reach_bound = [&](double e) {  // Simpson in u = log f; the part below 1e-9 is < 1e-9 / 8
        const int N = 4000;
        const double u0 = std::log(1e-9), u1 = std::log(e), du = (u1 - u0) / N;
        auto w = [&](double u) {
            const double x = std::exp(u);
            return x / (gains.k1 * std::pow(x, gains.alpha) + gains.k2 * std::pow(x, gains.beta) +
                        gains.k3 - d_sup);
        };
        double sum = w(u0) + w(u1);
        for (int k = 1; k < N; ++k) sum += (k % 2 ? 4.0 : 2.0) * w(u0 + k * du);
        return sum * du / 3.0 + 1e-9;
    };
    for (std::size_t c = 0; c < e0.size(); ++c) {
        EXPECT_LE(entry[c], reach_bound(std::abs(e0[c])) + 2.0 * h) << "e0=" << e0[c];
    }
    EXPECT_LT(reach_bound(1e6), T_d);
    EXPECT_LE(std::max(entry[0], entry[1]), 2.0 * h);  // |e0| = 1e-3 is inside the band h k3
    EXPECT_LT(std::max(entry[12], entry[13]), T_d);    // |e0| = 1e3
}

TEST(Fxtdo, SlidingStepIsExactDifference) {
    // Already converged (f~ = 0): the first step must return (f_1 - f_0) / h exactly (up to
    // round-off), for any increment within h k3.
    const FxtdoGains gains;
    const double h = 0.01;
    Eigen::ArrayXd f0(3), f1(3);
    f0 << 1.0, -2.0, 50.0;
    f1 << 1.0 + h * 12.9, -2.0 - h * 4.0, 50.0;
    FxtdoState st = make_fxtdo_state(f0);
    fxtdo_step(gains, h, f1, st);
    for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(st.d_hat(c), (f1(c) - f0(c)) / h, 1e-11);
        EXPECT_NEAR(st.f_hat(c), f1(c), 1e-13);
    }
    // Beyond h k3 the sign term saturates: d^ = -k3 sign(z) (a = 0 on f~ = 0).
    Eigen::ArrayXd f2 = f1;
    f2(0) += h * 20.0;
    fxtdo_step(gains, h, f2, st);
    EXPECT_NEAR(st.d_hat(0), gains.k3, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Graph tools (docs/scenario.md section 2)

TEST(Graph, LaplacianOfTopologyA) {
    const Graph g = topology_a();
    const Eigen::MatrixXd L = laplacian(g);
    const Eigen::VectorXd c = in_degree(g);
    for (int i = 0; i < 5; ++i) {
        EXPECT_DOUBLE_EQ(c(i), 2.0);  // a ring: every follower hears two neighbours
        EXPECT_NEAR(L.row(i).sum(), 0.0, 1e-15);
        for (int j = 0; j < 5; ++j) {
            EXPECT_DOUBLE_EQ(L(i, j), (i == j ? c(i) : 0.0) - g.adjacency(i, j));
        }
    }
    EXPECT_DOUBLE_EQ(L(0, 1), -1.0);
    EXPECT_DOUBLE_EQ(L(0, 2), -1.0);
    EXPECT_DOUBLE_EQ(L(0, 3), 0.0);  // 1 and 4 are not neighbours on 1-2-4-5-3-1
    const Eigen::MatrixXd LR = leader_laplacian(g);
    Eigen::MatrixXd expected = L;
    expected(0, 0) += 1.0;
    expected(1, 1) += 1.0;
    EXPECT_EQ(max_abs(LR - expected), 0.0);
}

TEST(Graph, TopologyBPath) {
    const Graph g = topology_b();
    const Eigen::MatrixXd LR = leader_laplacian(g);
    Eigen::MatrixXd expected(5, 5);
    expected << 1, -1, 0, 0, 0,  //
        -1, 2, -1, 0, 0,         //
        0, -1, 3, -1, 0,         // follower 3 also hears the leader
        0, 0, -1, 2, -1,         //
        0, 0, 0, -1, 1;
    EXPECT_EQ(max_abs(LR - expected), 0.0);
    EXPECT_TRUE(unreachable_followers(g).empty());
    EXPECT_TRUE(unreachable_followers(topology_a()).empty());
}

TEST(Graph, UnreachableFollowersAndDirection) {
    // 1-2-3 chain hearing the leader through 1; 4 and 5 only hear each other.
    Graph g = make_graph(5, {{1, 2}, {2, 3}, {4, 5}}, {1});
    EXPECT_EQ(unreachable_followers(g), (std::vector<int>{3, 4}));
    // Follower 4 *sends* to 3 (3 hears 4): information still does not reach 4 or 5.
    g.adjacency(2, 3) = 1.0;
    EXPECT_EQ(unreachable_followers(g), (std::vector<int>{3, 4}));
    // Follower 4 hears 3: now 4, and through it 5, are reachable.
    g.adjacency(3, 2) = 1.0;
    EXPECT_TRUE(unreachable_followers(g).empty());
    // Nobody hears the leader: everyone is unreachable.
    Graph lost = topology_a();
    lost.leader.setZero();
    EXPECT_EQ(unreachable_followers(lost), (std::vector<int>{0, 1, 2, 3, 4}));
    // A leader heard only by a follower that nobody listens to.
    Graph one_way = make_graph(3, {}, {1});
    one_way.adjacency(0, 1) = 1.0;  // 1 hears 2, but 2 and 3 hear nobody
    EXPECT_EQ(unreachable_followers(one_way), (std::vector<int>{1, 2}));
}

TEST(Graph, Eigenvalues) {
    const double ring = 2.0 - 2.0 * std::cos(2.0 * std::numbers::pi / 5.0);
    const Graph plain_ring = make_graph(5, {{1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 1}}, {1});
    EXPECT_NEAR(lambda2_sym(plain_ring), ring, 1e-12);
    EXPECT_NEAR(lambda2_sym(topology_a()), ring, 1e-12);  // A is a relabelled 5-ring
    // A path of 5: lambda2 = 2 - 2 cos(pi / 5).
    EXPECT_NEAR(lambda2_sym(topology_b()), 2.0 - 2.0 * std::cos(std::numbers::pi / 5.0), 1e-12);

    for (const Graph& g : {topology_a(), topology_b()}) {
        const std::vector<double> ev = jacobi_eigenvalues(sym(leader_laplacian(g)));
        EXPECT_GT(lambda_min_sym(g), 0.0);
        EXPECT_NEAR(lambda_min_sym(g), ev.front(), 1e-12);
    }
    // Directed graph: the symmetric part is what counts. 1 hears the leader, 2 hears 1 only.
    Graph chain = make_graph(2, {}, {1});
    chain.adjacency(1, 0) = 1.0;  // L + R = [[1, 0], [-1, 1]], sym = [[1, -1/2], [-1/2, 1]]
    EXPECT_NEAR(lambda_min_sym(chain), 0.5, 1e-14);
}

TEST(Graph, MinLeaderWeight) {
    Graph g = topology_a();
    EXPECT_DOUBLE_EQ(min_leader_weight(g), 1.0);
    g.leader << 0.0, 0.5, 2.0, 0.0, 1.0;
    EXPECT_DOUBLE_EQ(min_leader_weight(g), 0.5);
    g.leader.setZero();
    EXPECT_DOUBLE_EQ(min_leader_weight(g), 0.0);
}

// ---------------------------------------------------------------------------------------------
// Bounds (Theorems 1-3)

// Theorem 2's T_e, written out from docs/scenario.md section 4 and the article.
double theorem2_Te(double a, double b, double k4, double k5, double k6, double k7, double lambda2,
                   double amin, double n) {
    auto varpi = [&](double p, double kn, double kl) {
        return std::pow(2.0, (p + 1.0) / 2.0) *
               std::min(kn * std::pow(2.0 * lambda2, (p + 1.0) / 2.0),
                        kl * amin * std::pow(n, (1.0 - p) / 2.0));
    };
    return 2.0 / (varpi(a, k6, k7) * (1.0 - a)) + 2.0 / (varpi(b, k6, k7) * (b - 1.0)) +
           2.0 / (varpi(a, k4, k5) * (1.0 - a)) + 2.0 / (varpi(b, k4, k5) * (b - 1.0));
}

TEST(Bounds, TopologyA) {
    const Graph g = topology_a();
    const BoundInputs in;
    const Bounds b = calc_bounds(in, g);
    const double lambda2 = 2.0 - 2.0 * std::cos(2.0 * std::numbers::pi / 5.0);
    const double T_e = theorem2_Te(0.6, 1.2, 1, 1, 1, 1, lambda2, 1.0, 5.0);
    EXPECT_NEAR(T_e, 15.0, 0.5);  // the article: about 15 s
    EXPECT_NEAR(b.T_e, T_e, 1e-9);
    EXPECT_EQ(b.n, 5);
    EXPECT_NEAR(b.lambda2, lambda2, 1e-12);
    EXPECT_DOUBLE_EQ(b.leader_weight_min, 1.0);

    // Theorem 3, from an independently computed lambda_min.
    const double lmin = jacobi_eigenvalues(sym(leader_laplacian(g))).front();
    const double a = 0.6, be = 1.2, omega = 0.5;
    const double varpi5 = std::pow(2.0, (a + 1.0) / 2.0) * lmin * 0.1;
    const double varpi6 = std::pow(2.0, (be + 1.0) / 2.0) * lmin * 0.1;
    const double T_d = std::pow(2.0, 0.2) / (0.2 * 0.4) + std::pow(2.0, -0.1) / (0.3 * 0.2);
    EXPECT_NEAR(b.T_d, T_d, 1e-12);
    const double T_s =
        T_d + T_e + 2.0 / (varpi5 * omega * (1.0 - a)) + 2.0 / (varpi6 * omega * (be - 1.0));
    EXPECT_NEAR(b.T_s, T_s, 1e-9 * T_s);
    EXPECT_GT(b.T_s, b.T_d + b.T_e);

    // A weaker reaching gain can only lengthen the bound.
    BoundInputs slow = in;
    slow.kappa1 = 0.05;
    EXPECT_GT(calc_bounds(slow, g).T_s, b.T_s);
    BoundInputs fast = in;
    fast.kappa1 = 0.2;
    EXPECT_LT(calc_bounds(fast, g).T_s, b.T_s);
    // T_e and T_d do not depend on kappa1.
    EXPECT_DOUBLE_EQ(calc_bounds(slow, g).T_e, b.T_e);
}

TEST(Bounds, TopologyBUsesItsOwnGraphQuantities) {
    const Graph g = topology_b();
    const Bounds b = calc_bounds(BoundInputs{}, g);
    const double lambda2 = 2.0 - 2.0 * std::cos(std::numbers::pi / 5.0);
    EXPECT_NEAR(b.T_e, theorem2_Te(0.6, 1.2, 1, 1, 1, 1, lambda2, 1.0, 5.0), 1e-9);
}

// ---------------------------------------------------------------------------------------------
// FxTSO (docs/scenario.md section 4, Theorem 2) on topology A, undelayed messages

TEST(LeaderObserver, ConvergesWithinTheorem2Bound) {
    const Graph g = topology_a();
    const int n = 5;
    const LeaderObserverGains gains;
    ObserverLinks links;
    std::vector<int> source;  // follower index, or -1 for the leader
    std::vector<double> gp, gv;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            if (g.adjacency(i, j) > 0.0) {
                links.receiver.push_back(i);
                source.push_back(j);
                gp.push_back(gains.k4 * g.adjacency(i, j));
                gv.push_back(gains.k6 * g.adjacency(i, j));
            }
        }
        if (g.leader(i) > 0.0) {
            links.receiver.push_back(i);
            source.push_back(-1);
            gp.push_back(gains.k5 * g.leader(i));
            gv.push_back(gains.k7 * g.leader(i));
        }
    }
    const Eigen::Index m = static_cast<Eigen::Index>(source.size());
    links.gain_p = Eigen::Map<Eigen::ArrayXd>(gp.data(), m);
    links.gain_v = Eigen::Map<Eigen::ArrayXd>(gv.data(), m);

    const LeaderSpec spec;
    const double h = 0.01;
    const double T_e = calc_bounds(BoundInputs{}, g).T_e;
    ASSERT_NEAR(T_e, 15.0, 0.5);
    Mat5X p_hat = Mat5X::Zero(5, n), v_hat = Mat5X::Zero(5, n);
    Mat5X rp(5, m), rv(5, m);
    ASSERT_GT(leader_state(spec, 0.0).p.norm(), 50.0);  // starts ~60 m from the estimates

    const double tol = 1e-3;
    double last_outside = 0.0, worst_late = 0.0;
    const long steps = static_cast<long>(std::ceil((T_e + 10.0) / h));
    for (long k = 0; k < steps; ++k) {
        const LeaderState l = leader_state(spec, k * h);
        for (Eigen::Index c = 0; c < m; ++c) {
            const int s = source[static_cast<std::size_t>(c)];
            rp.col(c) = s < 0 ? l.p : Vec5(p_hat.col(s));
            rv.col(c) = s < 0 ? l.v : Vec5(v_hat.col(s));
        }
        leader_observer_step(gains, links, h, l.U, rp, rv, p_hat, v_hat);
        const double t = (k + 1) * h;
        const LeaderState l1 = leader_state(spec, t);
        const double err =
            std::max(max_abs(p_hat.colwise() - l1.p), max_abs(v_hat.colwise() - l1.v));
        ASSERT_TRUE(std::isfinite(err)) << "t=" << t;
        if (err > tol) last_outside = t;
        if (t >= T_e) worst_late = std::max(worst_late, err);
    }
    EXPECT_LT(last_outside, T_e);
    EXPECT_LE(worst_late, tol);
}

TEST(LeaderObserver, ExactLeaderIsAFixedPoint) {
    // Every estimate equal to the leader's state: corrections vanish and the estimates move with
    // the leader model (p^ += h v^, v^ += h U0).
    ObserverLinks links;
    links.receiver = {0, 1, 1};
    links.gain_p = Eigen::ArrayXd::Constant(3, 1.0);
    links.gain_v = Eigen::ArrayXd::Constant(3, 1.0);
    Vec5 p, v, U;
    p << 1, 2, 3, 0.1, 0.2;
    v << 0.5, -0.25, 0.03, 0, 0.01;
    U << 0.01, 0.02, 0, 0, 0;
    Mat5X p_hat = p.replicate(1, 2), v_hat = v.replicate(1, 2);
    leader_observer_step(LeaderObserverGains{}, links, 0.01, U, p.replicate(1, 3),
                         v.replicate(1, 3), p_hat, v_hat);
    for (int i = 0; i < 2; ++i) {
        EXPECT_LT((p_hat.col(i) - (p + 0.01 * v)).norm(), 1e-15);
        EXPECT_LT((v_hat.col(i) - (v + 0.01 * U)).norm(), 1e-15);
    }
    // A leader ahead pulls the estimate forward: sign of the correction.
    Mat5X rp = p.replicate(1, 3);
    rp(0, 0) += 1.0;  // link 0 (receiver 0) reports x one metre larger
    Mat5X ph = p.replicate(1, 2), vh = v.replicate(1, 2);
    leader_observer_step(LeaderObserverGains{}, links, 0.01, U, rp, v.replicate(1, 3), ph, vh);
    EXPECT_NEAR(ph(0, 0) - (p(0) + 0.01 * v(0)), 0.01 * 2.0, 1e-14);  // h (sig^a(1) + sig^b(1))
    EXPECT_NEAR(ph(0, 1), p(0) + 0.01 * v(0), 1e-14);
    // Position corrections use gain_p, velocity corrections gain_v (k4/k5 vs k6/k7).
    ObserverLinks weighted = links;
    weighted.gain_p << 2.0, 1.0, 1.0;
    weighted.gain_v << 5.0, 1.0, 1.0;
    Mat5X rv = v.replicate(1, 3);
    rv(1, 0) -= 1.0;  // link 0 reports v_y one m/s smaller
    Mat5X pw = p.replicate(1, 2), vw = v.replicate(1, 2);
    leader_observer_step(LeaderObserverGains{}, weighted, 0.01, U, rp, rv, pw, vw);
    EXPECT_NEAR(pw(0, 0) - (p(0) + 0.01 * v(0)), 0.01 * 2.0 * 2.0, 1e-14);
    EXPECT_NEAR(vw(1, 0) - (v(1) + 0.01 * U(1)), -0.01 * 5.0 * 2.0, 1e-14);
    EXPECT_NEAR(vw(1, 1), v(1) + 0.01 * U(1), 1e-14);
    // The powers are alpha and beta: a 4 m gap gives 4^0.6 + 4^1.2.
    Mat5X rp4 = p.replicate(1, 3);
    rp4(2, 0) += 4.0;
    Mat5X p4 = p.replicate(1, 2), v4 = v.replicate(1, 2);
    leader_observer_step(LeaderObserverGains{}, links, 0.01, U, rp4, v.replicate(1, 3), p4, v4);
    EXPECT_NEAR(p4(2, 0) - (p(2) + 0.01 * v(2)), 0.01 * (std::pow(4.0, 0.6) + std::pow(4.0, 1.2)),
                1e-13);
}

// ---------------------------------------------------------------------------------------------
// Event trigger (article eqs. 31-34)

TEST(EventTrigger, ZeroJumpIsBelowThreshold) {
    const TriggerGains g;
    Vec5 U;
    U << 0.3, -1.2, 0.5, 0.01, -0.02;
    EXPECT_DOUBLE_EQ(trigger_function(g, U, U), -g.kappa4 * std::tanh(U.norm()) - g.kappa5);
    EXPECT_LT(trigger_function(g, U, U), 0.0);
    EXPECT_FALSE(is_event(g, U, U));
    const Vec5 zero = Vec5::Zero();
    EXPECT_DOUBLE_EQ(trigger_function(g, zero, zero), -g.kappa5);
}

TEST(EventTrigger, ThresholdIsInclusive) {
    // Held 0: tanh(0) = 0, the threshold is kappa5 exactly, and W = 0 exactly is an event.
    const TriggerGains g;
    Vec5 jump = Vec5::Zero();
    jump(2) = g.kappa5;
    EXPECT_EQ(trigger_function(g, jump, Vec5::Zero()), 0.0);
    EXPECT_TRUE(is_event(g, jump, Vec5::Zero()));
    jump(2) = g.kappa5 - 1e-12;
    EXPECT_FALSE(is_event(g, jump, Vec5::Zero()));

    // Held with |U_h| = 30: tanh = 1 in double; with binary gains the arithmetic is exact.
    const TriggerGains binary{0.125, 0.25};
    Vec5 held = Vec5::Zero();
    held(0) = 30.0;
    ASSERT_EQ(std::tanh(30.0), 1.0);
    Vec5 cand = held;
    cand(1) = 0.375;  // orthogonal jump of kappa4 * 1 + kappa5
    EXPECT_EQ(trigger_function(binary, cand, held), 0.0);
    EXPECT_TRUE(is_event(binary, cand, held));
    cand(1) = 0.375 - 1e-12;
    EXPECT_FALSE(is_event(binary, cand, held));

    // General held value: the boundary sits at kappa4 tanh(|U_h|) + kappa5 (to round-off).
    Vec5 h2;
    h2 << 0.0, 0.7, -0.4, 0.2, 0.1;
    const double thr = g.kappa4 * std::tanh(h2.norm()) + g.kappa5;
    Vec5 c2 = h2;
    c2(0) = thr * (1.0 + 1e-12);
    EXPECT_TRUE(is_event(g, c2, h2));
    c2(0) = thr * (1.0 - 1e-12);
    EXPECT_FALSE(is_event(g, c2, h2));
    c2(0) = thr;
    EXPECT_NEAR(trigger_function(g, c2, h2), 0.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Consensus controller (article eqs. 27-30)

TEST(Consensus, ZeroErrorsGiveZeroSurface) {
    for (const PowerShape& shape : {PowerShape{}, PowerShape{0.1, 0.01}}) {
        ControllerGains k;
        k.shape = shape;
        const Mat5X z = Mat5X::Zero(5, 4);
        const SurfaceTerms t = calc_surface_terms(k, z, z, z);
        EXPECT_EQ(max_abs(t.F_dot), 0.0);
        EXPECT_EQ(max_abs(t.s), 0.0);
        EXPECT_EQ(max_abs(t.g), 0.0);
    }
}

// g for scalar e1, e2, F, written out from docs/scenario.md section 5.
double expected_g(const ControllerGains& k, double e1, double e2, double F) {
    auto sg = [](double x, double a) {
        return x == 0 ? 0.0 : std::copysign(std::pow(std::abs(x), a), x);
    };
    const double F_dot = k.b1 * sg(e2, k.rho2 / k.rho1) + k.b2 * sg(e2, k.beta2 / k.beta1) +
                         k.b3 * sg(e1, k.rho4 / k.rho3) + k.b4 * sg(e1, k.beta4 / k.beta3);
    const double s = e2 + F;
    return F_dot + k.kappa1 * sg(s, k.alpha) + k.kappa2 * sg(s, k.beta) +
           k.kappa3 * std::tanh(k.kappa3 * s / k.chi);
}

TEST(Consensus, SurfaceTermsMatchFormulaAndSign) {
    const ControllerGains k;
    const double values[] = {1e-10, 1e-4, 0.01, 0.3, 1.0, 4.0, 50.0};
    const Eigen::Index n = 7;
    Mat5X e1 = Mat5X::Zero(5, n), e2 = Mat5X::Zero(5, n), F = Mat5X::Zero(5, n);
    for (Eigen::Index c = 0; c < n; ++c) {
        const double x = values[c];
        e2(0, c) = x;   // row 0: only e2
        e2(1, c) = -x;  // row 1: only -e2 (odd)
        e1(2, c) = x;   // row 2: only e1
        e2(3, c) = x;   // row 3: e2 with an integral part
        F(3, c) = -0.5 * x;
        e1(4, c) = -0.2 * x;  // row 4: mixed
        e2(4, c) = x;
        F(4, c) = 0.1;
    }
    const SurfaceTerms t = calc_surface_terms(k, e1, e2, F);
    for (Eigen::Index c = 0; c < n; ++c) {
        for (int r = 0; r < 5; ++r) {
            const double ref = expected_g(k, e1(r, c), e2(r, c), F(r, c));
            EXPECT_NEAR(t.g(r, c), ref, 1e-13 * std::abs(ref) + 1e-14)
                << "row " << r << " x=" << values[c];
            EXPECT_NEAR(t.s(r, c), e2(r, c) + F(r, c), 1e-15 * std::abs(e2(r, c)) + 1e-16);
        }
        // Sign convention: positive consensus error -> positive g (U = ... - g pushes back).
        EXPECT_GT(t.g(0, c), 0.0);
        EXPECT_LT(t.g(1, c), 0.0);
        EXPECT_NEAR(t.g(1, c), -t.g(0, c), 1e-13 * std::abs(t.g(0, c)) + 1e-14);
        EXPECT_GT(t.g(2, c), 0.0);
        EXPECT_GT(t.F_dot(0, c), 0.0);
    }
    // Large surfaces saturate the tanh term without overflow: kappa3 tanh -> +-kappa3.
    Mat5X big = Mat5X::Zero(5, 2), zero = Mat5X::Zero(5, 2);
    big(0, 0) = 1e3;
    big(0, 1) = -1e3;
    const SurfaceTerms tb = calc_surface_terms(k, zero, zero, big);
    EXPECT_TRUE(tb.g.allFinite());
    const double expect_big =
        k.kappa1 * std::pow(1e3, k.alpha) + k.kappa2 * std::pow(1e3, k.beta) + k.kappa3;
    EXPECT_NEAR(tb.g(0, 0), expect_big, 1e-12 * expect_big);
    EXPECT_NEAR(tb.g(0, 1), -expect_big, 1e-12 * expect_big);
}

TEST(Consensus, LocalControlWithZeroG) {
    Vec5 U0;
    U0 << 0.1, -0.2, 0.0, 0.01, 0.0;
    Mat5X d_hat(5, 3);
    d_hat.setRandom();
    const Mat5X g = Mat5X::Zero(5, 3);
    const Eigen::Vector3d w(3.0, 2.0, 1.0);
    const Mat5X U = calc_control_local(U0, d_hat, g, w);
    for (int i = 0; i < 3; ++i) EXPECT_EQ((U.col(i) - (U0 - d_hat.col(i))).norm(), 0.0);
    // g_i / (c_i + a_i0).
    Mat5X g2(5, 3);
    g2.setRandom();
    const Mat5X U2 = calc_control_local(U0, d_hat, g2, w);
    for (int i = 0; i < 3; ++i)
        EXPECT_LT((U2.col(i) - (U0 - d_hat.col(i) - g2.col(i) / w(i))).norm(), 1e-15);
}

TEST(Consensus, PaperControlEqualsKroneckerInverse) {
    const Graph graph = topology_a();
    const int n = 5;
    const Eigen::MatrixXd LR = leader_laplacian(graph);
    const Eigen::MatrixXd LRinv = gauss_jordan_inverse(LR);
    Vec5 U0;
    U0 << 0.02, -0.03, 0.001, 0.0, 0.0;
    Mat5X d_hat(5, n), g(5, n);
    d_hat.setRandom();
    g.setRandom();
    std::vector<Mat5X> g_seen(n, g);
    // (LR^-1 kron I5) stacked g, built explicitly.
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(5 * n, 5 * n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            K.block(5 * i, 5 * j, 5, 5) = LRinv(i, j) * Eigen::MatrixXd::Identity(5, 5);
    const Eigen::VectorXd mix = K * Eigen::Map<const Eigen::VectorXd>(g.data(), 5 * n);
    const Mat5X U = calc_control_paper(U0, d_hat, g, g_seen, LRinv);
    for (int i = 0; i < n; ++i) {
        const Vec5 expected = U0 - d_hat.col(i) - mix.segment<5>(5 * i);
        EXPECT_LT((U.col(i) - expected).norm(), 1e-13 * (1.0 + expected.norm()))
            << "follower " << i;
    }
    // Follower i uses its own current g_i, whatever it once received about itself.
    for (int i = 0; i < n; ++i) g_seen[static_cast<std::size_t>(i)].col(i).setConstant(1e3);
    const Mat5X U_own = calc_control_paper(U0, d_hat, g, g_seen, LRinv);
    EXPECT_LT(max_abs(U_own - U), 1e-11);
    // ... and the g_j it received for the others: a stale g_1 seen by follower 2 changes U_2.
    std::vector<Mat5X> stale(n, g);
    stale[1].col(0) += Vec5::Ones();
    const Mat5X U_stale = calc_control_paper(U0, d_hat, g, stale, LRinv);
    EXPECT_LT((U_stale.col(1) - (U.col(1) - LRinv(1, 0) * Vec5::Ones())).norm(), 1e-13);
    EXPECT_EQ((U_stale.col(0) - U.col(0)).norm(), 0.0);
}

TEST(Consensus, ConsensusErrorIsKroneckerLaplacian) {
    for (const Graph& graph : {topology_a(), topology_b()}) {
        const int n = 5;
        const Eigen::MatrixXd LR = leader_laplacian(graph);
        const Eigen::VectorXd self_weight = in_degree(graph) + graph.leader;
        NeighbourLinks links;
        std::vector<int> source;
        std::vector<double> w;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                if (graph.adjacency(i, j) > 0.0) {
                    links.receiver.push_back(i);
                    source.push_back(j);
                    w.push_back(graph.adjacency(i, j));
                }
        const Eigen::Index m = static_cast<Eigen::Index>(w.size());
        links.weight = Eigen::Map<Eigen::ArrayXd>(w.data(), m);
        Mat5X own(5, n);
        own.setRandom();
        Mat5X received(5, m);
        for (Eigen::Index l = 0; l < m; ++l)
            received.col(l) = own.col(source[static_cast<std::size_t>(l)]);

        Eigen::MatrixXd K = Eigen::MatrixXd::Zero(5 * n, 5 * n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                K.block(5 * i, 5 * j, 5, 5) = LR(i, j) * Eigen::MatrixXd::Identity(5, 5);
        const Eigen::VectorXd expected = K * Eigen::Map<const Eigen::VectorXd>(own.data(), 5 * n);
        const Mat5X e = calc_consensus_error(self_weight, 1.0, links, own, received);
        EXPECT_LT(max_abs(Eigen::Map<const Eigen::VectorXd>(e.data(), 5 * n) - expected), 1e-14);

        // gamma: the neighbours' values count gamma, the follower's own fully.
        const Mat5X e_half = calc_consensus_error(self_weight, 0.5, links, own, received);
        Mat5X e_ref = own * self_weight.asDiagonal();
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) e_ref.col(i) -= 0.5 * graph.adjacency(i, j) * own.col(j);
        EXPECT_LT(max_abs(e_half - e_ref), 1e-14);
    }
}

}  // namespace
}  // namespace shoal
