// Pinned results of the shipped article missions: what every refactor of the engine, the mission
// format or the report must leave as it is. A change that moves a pin says why in its commit.
//
// Two hashes: `state_hash` (every number of the WorldState, layout included) and the trajectory
// hash (every sample's logged quantities, independent of how the state is laid out), so that a
// change of layout can show it moved no physics. Bit-exact values hold only in a portable build
// (SHOAL_PORTABLE: no -march=native, where FMA contraction changes the last bits from one CPU to
// another); elsewhere the metrics are checked with tolerances and the hashes are printed.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>

#include "sim/engine/world.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/report/metrics.hpp"
#include "tests/support/missions.hpp"

namespace shoal {
namespace {

struct Pinned {
    RunMetrics metrics;
    std::uint64_t state = 0, trajectory = 0;
};

void fnv(std::uint64_t& h, const void* data, std::size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < bytes; ++k) h = (h ^ p[k]) * 1099511628211ull;
}
void fnv(std::uint64_t& h, const Mat5X& x) {
    fnv(h, x.data(), sizeof(double) * x.size());
}

// Runs to the end, hashing what every sample logs (SampleRecord), in a fixed order.
Pinned run_pinned(const Mission& mission) {
    const auto model = make_model(mission);
    WorldState s = make_world(*model);
    MetricsAccumulator acc(*model);
    Pinned p;
    p.trajectory = 1469598103934665603ull;
    while (s.status == RunStatus::running) {
        step(*model, s);
        if (!s.sampled) continue;
        const SampleRecord& r = s.sample;
        acc.add(r);
        fnv(p.trajectory, &r.t, sizeof r.t);
        for (const Mat5X* x : {&r.eta, &r.v, &r.p_hat, &r.v_hat, &r.d_true, &r.d_hat, &r.U_applied,
                               &r.U_event, &r.e1, &r.e2, &r.s}) {
            fnv(p.trajectory, *x);
        }
        fnv(p.trajectory, r.event.data(), r.event.size());
    }
    p.metrics = acc.finish(s);
    p.state = state_hash(s);
    return p;
}

#ifdef SHOAL_PORTABLE
constexpr bool kBitExact = true;
#else
constexpr bool kBitExact = false;
#endif

// Event counts may move by a few on another CPU (FMA); settling times by a few samples.
void expect_events(const RunMetrics& m, const std::array<long, 5>& events) {
    ASSERT_EQ(m.followers.size(), events.size());
    for (std::size_t i = 0; i < events.size(); ++i) {
        if (kBitExact) {
            EXPECT_EQ(m.followers[i].events, events[i]) << m.followers[i].name;
        } else {
            EXPECT_NEAR(double(m.followers[i].events), double(events[i]), 0.03 * events[i] + 2)
                << m.followers[i].name;
        }
    }
}

void expect_settling(const RunMetrics& m, const std::array<double, kQuantities>& settling) {
    for (int k = 0; k < kQuantities; ++k) {
        if (std::isinf(settling[k])) {
            EXPECT_TRUE(std::isinf(m.settling[k])) << kQuantityNames[k];
        } else if (kBitExact) {
            EXPECT_DOUBLE_EQ(m.settling[k], settling[k]) << kQuantityNames[k];
        } else {
            EXPECT_NEAR(m.settling[k], settling[k], 2.0) << kQuantityNames[k];
        }
    }
}

void expect_steady(const RunMetrics& m, const std::array<double, kQuantities>& steady) {
    for (int k = 0; k < kQuantities; ++k) {
        EXPECT_NEAR(m.steady[k], steady[k], kBitExact ? 1e-12 : 0.05 * steady[k] + 1e-4)
            << kQuantityNames[k];
    }
}

// Prints what is pinned, at full precision: the figures a commit that moves a pin quotes.
void print_pinned(const Pinned& p) {
    std::printf("events");
    for (const auto& f : p.metrics.followers) std::printf(" %ld", f.events);
    std::printf("\nsettling");
    for (double v : p.metrics.settling) std::printf(" %.17g", v);
    std::printf("\nsteady");
    for (double v : p.metrics.steady) std::printf(" %.17g", v);
    std::printf("\n");
}

void expect_hashes(const Pinned& p, std::uint64_t state, std::uint64_t trajectory) {
    print_pinned(p);
    ::testing::Test::RecordProperty("state_hash", std::to_string(p.state));
    ::testing::Test::RecordProperty("trajectory_hash", std::to_string(p.trajectory));
    std::printf("state hash %llu, trajectory hash %llu\n", (unsigned long long)p.state,
                (unsigned long long)p.trajectory);
    if (!kBitExact) {
        // Said, not passed: a build for this CPU cannot check bits that depend on it.
        GTEST_SKIP() << "state and trajectory hashes not compared: this build is not portable "
                        "(-march=native moves the last bits between CPUs); the portable build "
                        "(scripts/sanitize.sh, or cmake -DSHOAL_NATIVE=OFF) pins them. The events, "
                        "settling and steady checks above held within their tolerances.";
    }
    EXPECT_EQ(p.state, state);
    EXPECT_EQ(p.trajectory, trajectory);
}

TEST(PaperPins, PracticalMission) {
    const Pinned p = run_pinned(shipped_mission("paper.json"));
    ASSERT_EQ(p.metrics.status, RunStatus::finished) << p.metrics.divergence;
    expect_events(p.metrics, {369, 390, 386, 396, 403});
    expect_settling(p.metrics, {11.5, 0, 0, 22, 15.5});
    expect_steady(p.metrics, {0.0081176314713426491, 0.0088737185500839463, 0.00043382373717118175,
                              0.0089504057442957793, 0.00045337132335291594});
    expect_hashes(p, 6321149379859229974ull, 14252709466037947221ull);
}

TEST(PaperPins, TopologyBWithNoise) {
    const Pinned p = run_pinned(shipped_mission("paper-topology-b-noise.json"));
    ASSERT_EQ(p.metrics.status, RunStatus::finished) << p.metrics.divergence;
    // With noise the 0.02 tolerances on d and on the angles are never held: "never" is pinned.
    const double never = std::numeric_limits<double>::infinity();
    expect_events(p.metrics, {921, 888, 733, 876, 997});
    expect_settling(p.metrics, {never, 37.5, 0, 20, never});
    expect_steady(p.metrics, {1.3612249998820913, 0.040154715465209101, 0.0028929303565299251,
                              0.03026773048479937, 0.027882465186480885});
    expect_hashes(p, 3119600791607565047ull, 2254400261354203548ull);
}

// docs/scenario.md section 9: the literal scheme leaves the rails at t = 0.02 s.
TEST(PaperPins, LiteralMissionDiverges) {
    const Pinned p = run_pinned(shipped_mission("paper-literal.json"));
    ASSERT_EQ(p.metrics.status, RunStatus::diverged);
    EXPECT_EQ(
        p.metrics.divergence,
        "diverged at t = 0.02 s: AUV1 theta = 2.2661 rad (pitch beyond +-85 deg, J(eta) singular)");
    for (const auto& f : p.metrics.followers) EXPECT_EQ(f.events, 1) << f.name;  // the t = 0 event
    expect_hashes(p, 14524899213613564062ull, 8380824994648534165ull);
}

}  // namespace
}  // namespace shoal
