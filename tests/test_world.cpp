// The world end to end: determinism and checkpoints, and the behaviour SCENARIO.md section 9
// expects of the shipped missions (practical converges, literal diverges visibly, topology B with
// noise holds, time-triggered saves nothing, `none` leaves an FxTSO bias). Thresholds come from
// SCENARIO.md's stated expectations, not from printed output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "sim/metrics.hpp"
#include "sim/mission_json.hpp"
#include "sim/run.hpp"
#include "sim/world.hpp"

namespace shoal {
namespace {

Mission load(const std::string& name) {
    return load_mission_file(std::string(SHOAL_SOURCE_DIR) + "/missions/" + name + ".json");
}

Mission paper() { return load("paper"); }
Mission topology_b_noise() { return load("paper-topology-b-noise"); }
Mission literal() { return load("paper-literal"); }

// Steps a mission to its end (or `t_end`) by hand, returning the final state's hash.
std::uint64_t hash_after(const Mission& mission, double t_end) {
    Mission mi = mission;
    mi.time.end = t_end;
    const auto model = make_model(mi);
    WorldState s = make_world(*model);
    while (s.status == RunStatus::running) step(*model, s);
    EXPECT_EQ(s.status, RunStatus::finished) << s.divergence.describe(*model);
    return state_hash(s);
}

bool all_finite(const Mat5X& x) { return x.allFinite(); }

// ---------------------------------------------------------------------------------------------
// Determinism (SCENARIO.md section 6: same mission + seed -> same bits on the same build).

TEST(WorldDeterminism, SameMissionAndSeedGiveSameHash) {
    RunOptions o;
    o.t_end = 60.0;
    const RunResult a = run_mission(paper(), o);
    const RunResult b = run_mission(paper(), o);
    EXPECT_EQ(a.metrics.status, RunStatus::finished);
    EXPECT_EQ(a.hash, b.hash);
    ASSERT_EQ(a.metrics.followers.size(), b.metrics.followers.size());
    for (std::size_t i = 0; i < a.metrics.followers.size(); ++i) {
        EXPECT_EQ(a.metrics.followers[i].events, b.metrics.followers[i].events);
    }
}

TEST(WorldDeterminism, NoisyMissionUsingTheRngIsReproducible) {
    RunOptions o;
    o.t_end = 60.0;
    const Mission m = topology_b_noise();
    ASSERT_GT(m.channel.measurement_noise_variance, 0.0);   // this mission draws from the RNG
    const RunResult a = run_mission(m, o);
    const RunResult b = run_mission(m, o);
    EXPECT_EQ(a.metrics.status, RunStatus::finished);
    EXPECT_EQ(a.hash, b.hash);
}

TEST(WorldDeterminism, DifferentSeedGivesDifferentHash) {
    RunOptions o;
    o.t_end = 60.0;
    Mission m = paper();
    const RunResult a = run_mission(m, o);
    m.seed += 1;   // different parameter draws (paper.json has no noise)
    const RunResult b = run_mission(m, o);
    EXPECT_NE(a.hash, b.hash);

    Mission n = topology_b_noise();
    const RunResult c = run_mission(n, o);
    n.seed += 1;   // different parameter draws and a different noise stream
    const RunResult d = run_mission(n, o);
    EXPECT_NE(c.hash, d.hash);
}

TEST(WorldDeterminism, ManualSteppingMatchesRunMission) {
    RunOptions o;
    o.t_end = 60.0;
    const RunResult r = run_mission(paper(), o);
    EXPECT_EQ(hash_after(paper(), 60.0), r.hash);
}

TEST(WorldDeterminism, CopiedStateIsACheckpoint) {
    // The noisy mission: the copy must carry the RNG and the in-flight messages too.
    Mission mi = topology_b_noise();
    mi.time.end = 60.0;
    const auto model = make_model(mi);
    WorldState a = make_world(*model);
    while (a.t < 30.0 - 1e-9) step(*model, a);
    ASSERT_EQ(a.status, RunStatus::running);
    WorldState b = a;   // checkpoint
    EXPECT_EQ(state_hash(a), state_hash(b));
    long n = 0;
    while (a.status == RunStatus::running) {
        step(*model, a);
        step(*model, b);
        ++n;
        if (n % 500 == 0) {
            ASSERT_EQ(state_hash(a), state_hash(b)) << "at t = " << a.t;
        }
    }
    EXPECT_EQ(b.status, RunStatus::finished);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(state_hash(a), state_hash(b));
    EXPECT_EQ(a.events, b.events);

    // Restoring the checkpoint and rerunning from it reproduces the same end as a fresh run.
    EXPECT_EQ(state_hash(a), hash_after(topology_b_noise(), 60.0));
}

// state_hash promises "every number of the state"; the integrate-and-dump sums (sampling.average,
// on in paper.json) decide the next sample's event and message 3, so two states that differ there
// are different states and must not hash alike.
TEST(WorldDeterminism, HashCoversIntegrateAndDumpSums) {
    Mission mi = paper();
    ASSERT_TRUE(mi.sampling.average);
    mi.time.end = 60.0;
    const auto model = make_model(mi);
    WorldState a = make_world(*model);
    while (a.step < 1025) step(*model, a);   // half way between the samples at steps 1000 and 1050
    WorldState b = a;
    b.sum_U(0, 0) += 100.0;                  // the interval mean of AUV1's U_x moves by 2 m/s^2
    const bool same_before = state_hash(a) == state_hash(b);
    while (a.step < 1051) {
        step(*model, a);
        step(*model, b);
    }
    ASSERT_NE(state_hash(a), state_hash(b)) << "the sums did change the trajectory";
    EXPECT_FALSE(same_before) << "states that evolve differently hashed alike";
}

// ---------------------------------------------------------------------------------------------
// The practical mission over its full 800 s, stepped by hand so that every sample can be read,
// with the same metrics accumulator `run_mission` uses. Computed once, shared by several tests.

struct PaperRun {
    RunMetrics metrics;
    RunStatus status = RunStatus::running;
    double max_formation_after_60 = std::numeric_limits<double>::quiet_NaN();   // [60, 800] s
    double max_formation_after_400 = std::numeric_limits<double>::quiet_NaN();  // (400, 800] s
    double end_time = 0;
};

const PaperRun& paper_run() {
    static const PaperRun run = [] {
        PaperRun r;
        const Mission mi = paper();
        const auto model = make_model(mi);
        WorldState s = make_world(*model);
        MetricsAccumulator acc(*model);
        double max60 = 0.0, max400 = 0.0;
        while (s.status == RunStatus::running) {
            step(*model, s);
            if (!s.sampled) continue;
            const SampleRecord& rec = s.sample;
            acc.add(rec);
            if (rec.t < 60.0) continue;
            for (int i = 0; i < model->n; ++i) {
                const Vec5 o = Eigen::Map<const Vec5>(mi.vehicles.followers[i].offset.data());
                const Vec5 e = rec.eta.col(i) - o - rec.leader.p;
                const double err = e.head<3>().cwiseAbs().maxCoeff();
                max60 = std::max(max60, err);
                if (rec.t > 400.0) max400 = std::max(max400, err);
            }
        }
        r.metrics = acc.finish(s);
        r.status = s.status;
        r.end_time = s.t;
        r.max_formation_after_60 = max60;
        r.max_formation_after_400 = max400;
        return r;
    }();
    return run;
}

TEST(PaperMission, FinishesWithoutDivergence) {
    const PaperRun& r = paper_run();
    EXPECT_EQ(r.status, RunStatus::finished) << r.metrics.divergence;
    EXPECT_EQ(r.metrics.status, RunStatus::finished);
    EXPECT_TRUE(r.metrics.divergence.empty());
    EXPECT_NEAR(r.metrics.t_end, 800.0, 1e-9);
    ASSERT_EQ(r.metrics.followers.size(), 5u);
}

TEST(PaperMission, FormationSettlesWithinAFewTensOfSeconds) {
    const PaperRun& r = paper_run();
    // SCENARIO.md section 9: below the 0.2 m tolerance "within a few tens of seconds".
    const double settle = r.metrics.settling[kFormationPosition];
    EXPECT_TRUE(std::isfinite(settle));
    EXPECT_LT(settle, 100.0);
    EXPECT_TRUE(std::isfinite(r.metrics.settling[kFormationAngle]));
    for (const auto& f : r.metrics.followers) {
        EXPECT_LT(f.settling[kFormationPosition], 100.0) << f.name;
    }
}

TEST(PaperMission, SteadyStateErrorsUnderACentimetre) {
    const PaperRun& r = paper_run();
    ASSERT_TRUE(std::isfinite(r.metrics.steady[kFormationPosition]));
    EXPECT_LT(r.metrics.steady[kFormationPosition], 0.01);
    for (const auto& f : r.metrics.followers) EXPECT_LT(f.steady[kFormationPosition], 0.01) << f.name;
}

TEST(PaperMission, EventTriggerSavesWellAboveTheArticle) {
    const PaperRun& r = paper_run();
    for (const auto& f : r.metrics.followers) {
        EXPECT_EQ(f.samples, 1600) << f.name;   // 800 s / 0.5 s, t = 0 included, t = 800 not run
        EXPECT_GT(f.events, 0) << f.name;
        EXPECT_LT(f.events, 800) << f.name;     // saving rate > 50 %
        EXPECT_NEAR(f.saving_rate, 1.0 - double(f.events) / double(f.samples), 1e-12) << f.name;
        // "well above the article's 38-68 %" (Table 3 maximum: 67.9 %).
        EXPECT_GT(f.saving_rate, 0.679) << f.name;
    }
}

TEST(PaperMission, NoZenoOnSamples) {
    const PaperRun& r = paper_run();
    for (const auto& f : r.metrics.followers) {
        ASSERT_GE(f.events, 2) << f.name;
        EXPECT_GE(f.min_interval, 0.5 - 1e-9) << f.name;   // Theorem 5: at least one period T
        EXPECT_GE(f.mean_interval, f.min_interval) << f.name;
    }
}

TEST(PaperMission, FormationHoldsAcrossTheDisturbanceSwitch) {
    const PaperRun& r = paper_run();
    // "stays within about a decimetre across the 400 s disturbance switch".
    EXPECT_LT(r.max_formation_after_60, 0.15);
    EXPECT_LT(r.max_formation_after_400, 0.15);
}

TEST(PaperMission, FxtdoSettlesBeforeItsBound) {
    const PaperRun& r = paper_run();
    EXPECT_NEAR(r.metrics.bounds.T_d, 29.9, 0.05);   // Theorem 1 (article: ~30 s)
    const double settle = r.metrics.settling[kDisturbance];
    EXPECT_TRUE(std::isfinite(settle));
    EXPECT_LT(settle, r.metrics.bounds.T_d);
    for (const auto& f : r.metrics.followers) EXPECT_LT(f.settling[kDisturbance], r.metrics.bounds.T_d) << f.name;
}

// ---------------------------------------------------------------------------------------------
// The literal mission: a visible divergence, not a crash, not a hang, not a clamped run.

TEST(LiteralMission, DivergesWithinTheFirstSecond) {
    const Mission mi = literal();
    const auto model = make_model(mi);
    WorldState s = make_world(*model);
    const long limit = std::lround(1.0 / model->h);   // one simulated second
    while (s.status == RunStatus::running && s.step < limit) step(*model, s);
    ASSERT_EQ(s.status, RunStatus::diverged);
    const Divergence& d = s.divergence;
    EXPECT_LT(d.time, 1.0);
    EXPECT_GE(d.time, 0.0);
    EXPECT_GE(d.vehicle, 0);
    EXPECT_LT(d.vehicle, 5);
    EXPECT_FALSE(d.quantity.empty());
    const std::string text = d.describe(*model);
    ASSERT_TRUE(d.vehicle >= 0 && d.vehicle < 5);
    EXPECT_NE(text.find(mi.vehicles.followers[d.vehicle].name), std::string::npos) << text;
    EXPECT_NE(text.find("AUV"), std::string::npos) << text;
    EXPECT_NE(text.find(d.quantity), std::string::npos) << text;
    EXPECT_NE(text.find("diverged"), std::string::npos) << text;

    // Once diverged, stepping is a no-op.
    const std::uint64_t h = state_hash(s);
    step(*model, s);
    EXPECT_EQ(state_hash(s), h);
    EXPECT_EQ(s.status, RunStatus::diverged);
}

TEST(LiteralMission, RunMissionReturnsTheDivergence) {
    const RunResult r = run_mission(literal());
    EXPECT_EQ(r.metrics.status, RunStatus::diverged);
    EXPECT_LT(r.metrics.t_end, 1.0);
    EXPECT_NE(r.metrics.divergence.find("AUV"), std::string::npos) << r.metrics.divergence;
    // A diverged run reports "never" (infinity), not a settling time.
    for (int k = 0; k < kQuantities; ++k) EXPECT_TRUE(std::isinf(r.metrics.settling[k])) << kQuantityNames[k];
}

// ---------------------------------------------------------------------------------------------
// Topology B with measurement noise (the article's robustness test).

TEST(TopologyBNoise, HoldsWithCentimetreErrorsAndSavesAboutHalf) {
    const RunResult r = run_mission(topology_b_noise());
    ASSERT_EQ(r.metrics.status, RunStatus::finished) << r.metrics.divergence;
    EXPECT_TRUE(r.metrics.divergence.empty());
    // "errors of a few centimetres".
    ASSERT_TRUE(std::isfinite(r.metrics.steady[kFormationPosition]));
    EXPECT_LT(r.metrics.steady[kFormationPosition], 0.1);
    // "savings still around half".
    ASSERT_EQ(r.metrics.followers.size(), 5u);
    for (const auto& f : r.metrics.followers) {
        EXPECT_GT(f.saving_rate, 0.2) << f.name;
        EXPECT_LT(f.saving_rate, 0.8) << f.name;
        EXPECT_GE(f.min_interval, 0.5 - 1e-9) << f.name;
    }
}

// ---------------------------------------------------------------------------------------------
// Time-triggered: every sample is an event.

TEST(TimeTriggered, EverySampleIsAnEvent) {
    Mission m = paper();
    m.trigger.mode = TriggerMode::time;
    RunOptions o;
    o.t_end = 100.0;
    const RunResult r = run_mission(m, o);
    ASSERT_EQ(r.metrics.status, RunStatus::finished) << r.metrics.divergence;
    // Samples at steps 0, 50, ..., 9950 (t = 0 .. 99.5): the run stops at step t_end / h = 10000
    // without executing it, so t = 100 is not sampled.
    const long expected_samples = std::lround(100.0 / m.sampling.period);
    ASSERT_EQ(expected_samples, 200);
    for (const auto& f : r.metrics.followers) {
        EXPECT_EQ(f.samples, expected_samples) << f.name;
        EXPECT_EQ(f.events, expected_samples) << f.name;
        EXPECT_DOUBLE_EQ(f.saving_rate, 0.0) << f.name;
        EXPECT_NEAR(f.min_interval, m.sampling.period, 1e-9) << f.name;
        EXPECT_NEAR(f.mean_interval, m.sampling.period, 1e-9) << f.name;
    }
}

// ---------------------------------------------------------------------------------------------
// Delay compensation: `none` leaves metres of FxTSO bias, `predict` removes it.

TEST(Compensation, NoneLeavesMetresOfFxtsoBiasPredictDoesNot) {
    RunOptions o;
    o.t_end = 200.0;   // steady window: the last 100 s, [100, 200)
    Mission m = paper();
    ASSERT_EQ(m.channel.compensation, Compensation::predict);
    const RunResult predict = run_mission(m, o);
    m.channel.compensation = Compensation::none;
    const RunResult none = run_mission(m, o);
    ASSERT_EQ(predict.metrics.status, RunStatus::finished) << predict.metrics.divergence;
    ASSERT_EQ(none.metrics.status, RunStatus::finished) << none.metrics.divergence;
    EXPECT_LT(predict.metrics.steady[kLeaderPosition], 0.1);
    EXPECT_GT(none.metrics.steady[kLeaderPosition], 0.5);
}

// ---------------------------------------------------------------------------------------------
// Before any message beyond the t = 0 ones has arrived, the state is finite.

void expect_finite_state(const WorldState& s, const char* what) {
    EXPECT_TRUE(all_finite(s.eta)) << what;
    EXPECT_TRUE(all_finite(s.nu)) << what;
    EXPECT_TRUE(all_finite(s.E)) << what;
    EXPECT_TRUE(all_finite(s.p_hat)) << what;
    EXPECT_TRUE(all_finite(s.v_hat)) << what;
    EXPECT_TRUE(all_finite(s.F)) << what;
    EXPECT_TRUE(all_finite(s.U_applied)) << what;
    EXPECT_TRUE(all_finite(s.U_held)) << what;
    EXPECT_TRUE(all_finite(s.U_event)) << what;
    EXPECT_TRUE(s.fxtdo.d_hat.allFinite()) << what;
    EXPECT_TRUE(s.fxtdo.f_hat.allFinite()) << what;
    EXPECT_TRUE(s.f_filtered.allFinite()) << what;
}

TEST(BeforeFirstMessage, OneStepLeavesFiniteState) {
    for (const Mission& mi : {paper(), literal(), topology_b_noise()}) {
        const auto model = make_model(mi);
        WorldState s = make_world(*model);
        step(*model, s);
        EXPECT_EQ(s.status, RunStatus::running) << mi.name << ": " << s.divergence.describe(*model);
        EXPECT_EQ(s.step, 1);
        EXPECT_NEAR(s.t, model->h, 1e-15);
        expect_finite_state(s, mi.name.c_str());

        // Step 0 is a sample: logged at t = 0, and every follower's t = 0 sample is an event.
        ASSERT_TRUE(s.sampled) << mi.name;
        const SampleRecord& r = s.sample;
        EXPECT_EQ(r.t, 0.0);
        EXPECT_TRUE(all_finite(r.eta) && all_finite(r.v) && all_finite(r.p_hat) && all_finite(r.v_hat)) << mi.name;
        EXPECT_TRUE(all_finite(r.d_hat) && all_finite(r.U_held) && all_finite(r.e1) && all_finite(r.e2) &&
                    all_finite(r.s))
            << mi.name;
        EXPECT_TRUE(r.U_held.isZero()) << mi.name;   // the held control is 0 before the first event
        ASSERT_EQ(r.event.size(), std::size_t(model->n));
        for (int i = 0; i < model->n; ++i) {
            EXPECT_EQ(r.event[i], 1) << mi.name << " follower " << i;
            EXPECT_EQ(s.events[i], 1) << mi.name << " follower " << i;
        }
        EXPECT_EQ(s.samples, 1);
    }
}

TEST(BeforeFirstMessage, LongDelayKeepsStateFinite) {
    // A 30 s constant delay: for the first 30 s only the t = 0 messages are known.
    Mission mi = paper();
    mi.channel.delay.model = DelaySpec::Model::constant;
    mi.channel.delay.value = 30.0;
    mi.time.end = 20.0;
    validate_mission(mi);
    const auto model = make_model(mi);
    WorldState s = make_world(*model);
    while (s.status == RunStatus::running) {
        step(*model, s);
        for (const Reception& l : s.messages.leader.links) {
            ASSERT_EQ(s.messages.leader.outbox.at(0, l.current).t_send, 0.0) << "a delayed message arrived early";
        }
    }
    EXPECT_EQ(s.status, RunStatus::finished) << s.divergence.describe(*model);
    expect_finite_state(s, "30 s delay");
}

}  // namespace
}  // namespace shoal
