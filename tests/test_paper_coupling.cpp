// `coupling = paper` (eq. 30) at any fleet size: the sparse LDL^T of L+R against the dense
// inverse, the broadcast form of message 3 against the all-pairs one on one mission, and the
// conditions under which a fleet beyond kMaxDenseFollowers may use it (docs/modelling.md).
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "bench/fleet.hpp"
#include "control/consensus_controller.hpp"
#include "control/sparse_coupling.hpp"
#include "sim/engine/world.hpp"
#include "tests/support/refusal.hpp"

namespace shoal {
namespace {

// An undirected graph on n followers: a ring plus random chords with random weights, the
// leader heard by every seventh follower. L+R as sparse and dense.
SparseGraph random_undirected_graph(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> weight(0.2, 3.0);
    std::uniform_int_distribution<int> pick(0, n - 1);
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int i = 0; i < n; ++i) a(i, (i + 1) % n) = a((i + 1) % n, i) = weight(rng);
    for (int k = 0; k < n; ++k) {
        const int i = pick(rng), j = pick(rng);
        if (i != j) a(i, j) = a(j, i) = weight(rng);
    }
    std::vector<GraphEdge> edges;
    for (int i = 0; i < n; ++i) {
        if (i % 7 == 0) edges.push_back({i, -1, weight(rng)});
        for (int j = 0; j < n; ++j) {
            if (a(i, j) > 0) edges.push_back({i, j, a(i, j)});
        }
    }
    return make_sparse_graph(n, edges);
}

TEST(SparseCoupling, MixAndDiagonalEqualTheDenseInverse) {
    for (const int n : {1, 2, 9, 64, 300}) {
        const SparseGraph g = random_undirected_graph(n, 7u + unsigned(n));
        std::string why;
        const auto sparse = SparseCoupling::factor(leader_laplacian(g), why);
        ASSERT_TRUE(sparse) << why;
        const Eigen::MatrixXd inverse = leader_laplacian(to_dense(g)).inverse();
        const double scale = inverse.cwiseAbs().maxCoeff();
        EXPECT_LT((sparse->inverse_diagonal() - inverse.diagonal()).cwiseAbs().maxCoeff(),
                  1e-12 * scale)
            << "n = " << n;
        const Mat5X x = Mat5X::Random(5, n);
        Mat5X out(5, n), work(5, n);
        sparse->mix(x, out, work);
        const Mat5X dense = x * inverse.transpose();
        EXPECT_LT((out - dense).cwiseAbs().maxCoeff(), 1e-12 * scale * x.cwiseAbs().sum())
            << "n = " << n;
    }
}

TEST(SparseCoupling, RefusesDirectedAndIndefinite) {
    std::string why;
    // 1 hears 0, 0 does not hear 1: a directed path.
    const SparseGraph directed = make_sparse_graph(2, {{0, -1, 1.0}, {1, 0, 1.0}});
    EXPECT_FALSE(SparseCoupling::factor(leader_laplacian(directed), why));
    EXPECT_NE(why.find("not symmetric"), std::string::npos) << why;
    const SparseGraph g = random_undirected_graph(20, 3);
    EXPECT_FALSE(SparseCoupling::factor(-leader_laplacian(g), why));
    EXPECT_NE(why.find("not positive definite"), std::string::npos) << why;
}

TEST(SparseCoupling, BroadcastRowEqualsTheDenseRow) {
    // With one g_seen for everybody, eq. (30)'s broadcast form is the dense row of each follower.
    const int n = 12;
    const SparseGraph g = random_undirected_graph(n, 11);
    std::string why;
    const auto sparse = SparseCoupling::factor(leader_laplacian(g), why);
    ASSERT_TRUE(sparse) << why;
    const Eigen::MatrixXd inverse = leader_laplacian(to_dense(g)).inverse();
    const Vec5 U0 = Vec5::Random();
    const Mat5X d_hat = Mat5X::Random(5, n), g_now = Mat5X::Random(5, n),
                g_seen = Mat5X::Random(5, n);
    Mat5X mixed(5, n), work(5, n), U(5, n);
    sparse->mix(g_seen, mixed, work);
    calc_control_paper_broadcast(U0, d_hat, g_now, g_seen, mixed, sparse->inverse_diagonal(), U, 0,
                                 n);
    for (int i = 0; i < n; ++i) {
        Mat5X view = g_seen;
        view.col(i) = g_now.col(i);  // the dense form's view: its own g_i current
        const Vec5 row = calc_control_paper_row(U0, d_hat, g_now, view, inverse, i);
        EXPECT_LT((U.col(i) - row).cwiseAbs().maxCoeff(), 1e-12) << "follower " << i;
    }
}

// The practical mission on a ring fleet, with paper coupling and a delay short enough for the
// delayed (L+R)^-1 mixing to stay stable (docs/scenario.md section 9).
Mission paper_coupled_fleet(int n) {
    Mission m = make_ring_fleet(n, 1);
    m.controller.coupling = Coupling::paper;
    m.consensus.neighbour_weight = 1.0;
    m.channel.delay.model = DelaySpec::Model::constant;
    m.channel.delay.value = 0.0;
    return m;
}

TEST(PaperCoupling, BroadcastFormFollowsTheAllPairsForm) {
    // Every link has the channel's delay, so each follower hears j's message 3 at the same step:
    // the two forms differ only by the order of the sums (rounding), step after step.
    Mission m = paper_coupled_fleet(40);
    m.time.end = 20.0;
    const auto dense = make_model(m, 1);
    const auto broadcast = make_model(m, 1, 0);
    ASSERT_FALSE(dense->LR_sparse);
    ASSERT_TRUE(broadcast->LR_sparse);
    EXPECT_EQ(dense->event_links.size(), 40u * 39u);
    EXPECT_EQ(broadcast->event_links.size(), 40u);
    WorldState a = make_world(*dense), b = make_world(*broadcast);
    double worst_eta = 0, worst_U = 0, largest_U = 0;
    while (a.status == RunStatus::running && b.status == RunStatus::running) {
        step(*dense, a);
        step(*broadcast, b);
        worst_eta = std::max(worst_eta, (a.eta - b.eta).cwiseAbs().maxCoeff());
        worst_U = std::max(worst_U, (a.U_applied - b.U_applied).cwiseAbs().maxCoeff());
        largest_U = std::max(largest_U, a.U_applied.cwiseAbs().maxCoeff());
    }
    EXPECT_EQ(a.status, RunStatus::finished) << a.divergence.describe(*dense);
    EXPECT_EQ(b.status, RunStatus::finished) << b.divergence.describe(*broadcast);
    std::printf("largest difference: eta %.3g, U %.3g (of |U| up to %.3g)\n", worst_eta, worst_U,
                largest_U);
    // U holds fractional powers of errors near zero (infinite gain there): a rounding of 1e-16
    // in g comes out about 1e-7 in U, and where the errors pass near zero together the two runs
    // draw apart for a few tenths of a second (measured: U from 4e-8 to 2e-4 between t = 17.2 and
    // 17.5 s, eta to 1e-8) before they settle. A message a step late, or a wrong own term, is
    // O(0.1) in U.
    EXPECT_LT(worst_eta, 1e-7);
    EXPECT_LT(worst_U, 1e-4 * largest_U);
    EXPECT_GT(worst_U, 0.0) << "the sums run in another order, so some bits differ";
    EXPECT_EQ(a.events, b.events);
}

TEST(PaperCoupling, BroadcastThreadsGiveOneHash) {
    Mission m = paper_coupled_fleet(300);
    m.time.end = 3.0;
    std::uint64_t hashes[2] = {};
    for (int threads : {1, 2}) {
        const auto model = make_model(m, threads, 0);
        WorldState s = make_world(*model);
        while (s.status == RunStatus::running) step(*model, s);
        EXPECT_EQ(s.status, RunStatus::finished) << s.divergence.describe(*model);
        hashes[threads - 1] = state_hash(s);
    }
    EXPECT_EQ(hashes[0], hashes[1]);
}

TEST(PaperCoupling, FleetBeyondTheDenseLimitRuns) {
    const int n = kMaxDenseFollowers + 500;
    Mission m = paper_coupled_fleet(n);
    m.time.end = 1.0;
    validate_mission(m);
    const auto model = make_model(m, 2);
    ASSERT_TRUE(model->LR_sparse);
    EXPECT_EQ(model->event_links.size(), std::size_t(n));
    WorldState s = make_world(*model);
    while (s.status == RunStatus::running) step(*model, s);
    EXPECT_EQ(s.status, RunStatus::finished) << s.divergence.describe(*model);
    EXPECT_TRUE(s.eta.allFinite());
}

TEST(PaperCoupling, BeyondTheDenseLimitRefusesWhatBroadcastCannotModel) {
    const Mission fleet = paper_coupled_fleet(kMaxDenseFollowers + 1);
    Mission acoustic = fleet;
    acoustic.channel.delay.model = DelaySpec::Model::acoustic;
    expect_mission_refused(acoustic, "channel.delay.model", "range");
    Mission lossy = fleet;
    lossy.channel.loss = 0.1;
    expect_mission_refused(lossy, "channel.loss", "no link may lose messages");
    Mission override = fleet;
    override.channel.links.push_back({2, 1, DelaySpec{}, std::nullopt});
    expect_mission_refused(override, "channel.links[0]", "delay or loss of its own");
    Mission directed = fleet;
    auto& edges = directed.topology.edges;
    const auto it = std::find_if(edges.begin(), edges.end(),
                                 [](const TopologyEdge& e) { return e.to == 1 && e.from == 0; });
    ASSERT_NE(it, edges.end());
    edges.erase(it);
    expect_mission_refused(directed, "topology",
                           "AUV1 hears AUV2 with weight 1, but AUV2 does not "
                           "hear AUV1");
    Mission weighted = fleet;
    for (TopologyEdge& e : weighted.topology.edges) {
        if (e.to == 1 && e.from == 0) e.weight = 2.0;
    }
    expect_mission_refused(weighted, "topology", "but AUV2 hears AUV1 with weight 2");
    // Local coupling needs none of it.
    acoustic.controller.coupling = Coupling::local;
    EXPECT_NO_THROW(validate_mission(acoustic));
}

}  // namespace
}  // namespace shoal
