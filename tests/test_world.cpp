// The world end to end: determinism and checkpoints, and the behaviour docs/scenario.md section 9
// expects of the shipped missions (practical converges, literal diverges visibly, topology B with
// noise holds, time-triggered saves nothing, `none` leaves an FxTSO bias). Thresholds come from
// docs/scenario.md's stated expectations, not from printed output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "bench/fleet.hpp"
#include "control/event_trigger.hpp"
#include "sim/engine/world.hpp"
#include "sim/live/run.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/report/metrics.hpp"
#include "tests/support/missions.hpp"

namespace shoal {
namespace {

Mission topology_b_noise() {
    return shipped_mission("paper-topology-b-noise.json");
}
Mission literal() {
    return shipped_mission("paper-literal.json");
}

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

bool all_finite(const Mat5X& x) {
    return x.allFinite();
}

// ---------------------------------------------------------------------------------------------
// Determinism (docs/scenario.md section 6: same mission + seed -> same bits on the same build).

TEST(WorldDeterminism, SameMissionAndSeedGiveSameHash) {
    RunOptions o;
    o.t_end = 60.0;
    const RunResult a = run_mission(paper_mission(), o);
    const RunResult b = run_mission(paper_mission(), o);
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
    ASSERT_GT(m.channel.measurement_noise_variance, 0.0);  // this mission draws from the RNG
    const RunResult a = run_mission(m, o);
    const RunResult b = run_mission(m, o);
    EXPECT_EQ(a.metrics.status, RunStatus::finished);
    EXPECT_EQ(a.hash, b.hash);
}

TEST(WorldDeterminism, DifferentSeedGivesDifferentHash) {
    RunOptions o;
    o.t_end = 60.0;
    Mission m = paper_mission();
    const RunResult a = run_mission(m, o);
    m.seed += 1;  // different parameter draws (paper.json has no noise)
    const RunResult b = run_mission(m, o);
    EXPECT_NE(a.hash, b.hash);

    Mission n = topology_b_noise();
    const RunResult c = run_mission(n, o);
    n.seed += 1;  // different parameter draws and a different noise stream
    const RunResult d = run_mission(n, o);
    EXPECT_NE(c.hash, d.hash);
}

TEST(WorldDeterminism, ManualSteppingMatchesRunMission) {
    RunOptions o;
    o.t_end = 60.0;
    const RunResult r = run_mission(paper_mission(), o);
    EXPECT_EQ(hash_after(paper_mission(), 60.0), r.hash);
}

// state_hash takes the generator by its next draws (not its text): a world whose generator is
// one draw further on, everything else the same, hashes differently, and drawing for the hash
// leaves the world's generator where it was.
TEST(WorldDeterminism, StateHashSeesTheGeneratorAndLeavesItAlone) {
    const auto model = make_model(topology_b_noise());
    WorldState a = make_world(*model);
    WorldState b = a;
    EXPECT_EQ(state_hash(a), state_hash(b));
    EXPECT_TRUE(a.rng == b.rng) << "hashing drew from the world's own generator";
    b.rng.discard(1);
    EXPECT_NE(state_hash(a), state_hash(b));
    a.rng.discard(1);
    EXPECT_EQ(state_hash(a), state_hash(b));
}

TEST(WorldDeterminism, CopiedStateIsACheckpoint) {
    // The noisy mission: the copy must carry the RNG and the in-flight messages too.
    Mission mi = topology_b_noise();
    mi.time.end = 60.0;
    const auto model = make_model(mi);
    WorldState a = make_world(*model);
    while (a.t < 30.0 - 1e-9) step(*model, a);
    ASSERT_EQ(a.status, RunStatus::running);
    WorldState b = a;  // checkpoint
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
    Mission mi = paper_mission();
    ASSERT_TRUE(mi.sampling.average);
    mi.time.end = 60.0;
    const auto model = make_model(mi);
    WorldState a = make_world(*model);
    while (a.step < 1025) step(*model, a);  // half way between the samples at steps 1000 and 1050
    WorldState b = a;
    b.sum_U(0, 0) += 100.0;  // the interval mean of AUV1's U_x moves by 2 m/s^2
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
        const Mission mi = paper_mission();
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
                const double err = formation_error(*model, rec.eta, i, rec.leader.p)
                                       .head<3>()
                                       .cwiseAbs()
                                       .maxCoeff();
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
    // docs/scenario.md section 9: below the 0.2 m tolerance "within a few tens of seconds".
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
    for (const auto& f : r.metrics.followers)
        EXPECT_LT(f.steady[kFormationPosition], 0.01) << f.name;
}

TEST(PaperMission, EventTriggerSavesWellAboveTheArticle) {
    const PaperRun& r = paper_run();
    for (const auto& f : r.metrics.followers) {
        EXPECT_EQ(f.samples, 1600) << f.name;  // 800 s / 0.5 s, t = 0 included, t = 800 not run
        EXPECT_GT(f.events, 0) << f.name;
        EXPECT_LT(f.events, 800) << f.name;  // saving rate > 50 %
        EXPECT_NEAR(f.saving_rate, 1.0 - double(f.events) / double(f.samples), 1e-12) << f.name;
        // "well above the article's 38-68 %" (Table 3 maximum: 67.9 %).
        EXPECT_GT(f.saving_rate, 0.679) << f.name;
    }
}

// The trigger of eqs. 31-34 under integrate-and-dump (docs/scenario.md section 9), recomputed here
// from what the world applies: under `broadcast` the applied U is the candidate of every step, so
// the interval mean the trigger compares is the mean of the applied U over (t_m - T, t_m]. Every
// sample's event flag, every held U_event and every interval statistic must follow from it.
TEST(PaperMission, EventsAreExactlyTheTriggerOnIntervalMeans) {
    Mission mi = paper_mission();
    ASSERT_EQ(mi.trigger.holds, Holds::broadcast);
    ASSERT_TRUE(mi.sampling.average);
    mi.time.end = 200.0;
    const auto model = make_model(mi);
    WorldState s = make_world(*model);
    const int n = model->n;
    Mat5X sum = Mat5X::Zero(5, n), held = Mat5X::Zero(5, n);
    int count = 0;
    std::vector<double> last(n, -1.0), min_gap(n, std::numeric_limits<double>::infinity());
    std::vector<long> events(n, 0);
    long samples = 0, checked_events = 0, checked_quiet = 0;
    const TriggerGains g{mi.trigger.kappa4, mi.trigger.kappa5};
    while (s.status == RunStatus::running) {
        step(*model, s);
        if (s.step > 1) {  // the t = 0 sample is a point sample and always an event
            sum += s.U_applied;
            ++count;
        }
        if (!s.sampled) continue;
        const SampleRecord& r = s.sample;
        ++samples;
        EXPECT_NEAR(r.t, (s.step - 1) * model->h, 1e-12);
        EXPECT_NEAR(std::fmod(r.t + 1e-9, mi.sampling.period), 0.0, 1e-6)
            << "samples fall on the grid of T";
        ASSERT_EQ(r.U_event, held)
            << "U_event before the update is the one held since the last event";
        for (int i = 0; i < n; ++i) {
            bool expected = true;
            if (r.t > 0.0) {
                const Vec5 mean = sum.col(i) * (1.0 / count);
                expected = trigger_function(g, mean, held.col(i)) >= 0.0;
                if (expected) held.col(i) = mean;
            } else {
                held.col(i) = s.U_applied.col(i);
            }
            ASSERT_EQ(bool(r.event[i]), expected) << "follower " << i << " at t = " << r.t;
            (expected ? checked_events : checked_quiet) += 1;
            if (!expected) continue;
            if (last[i] >= 0.0) min_gap[i] = std::min(min_gap[i], r.t - last[i]);
            last[i] = r.t;
            ++events[i];
        }
        sum.setZero();
        count = 0;
    }
    ASSERT_EQ(s.status, RunStatus::finished);
    EXPECT_EQ(s.samples, samples);
    EXPECT_GT(checked_events, 5 * n) << "the trigger fired";
    EXPECT_GT(checked_quiet, checked_events) << "and held most of the time";
    for (int i = 0; i < n; ++i) {
        EXPECT_EQ(s.events[i], events[i]) << i;
        EXPECT_EQ(s.min_interval[i], min_gap[i]) << i;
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
    EXPECT_NEAR(r.metrics.bounds.T_d, 29.9, 0.05);  // Theorem 1 (article: ~30 s)
    const double settle = r.metrics.settling[kDisturbance];
    EXPECT_TRUE(std::isfinite(settle));
    EXPECT_LT(settle, r.metrics.bounds.T_d);
    for (const auto& f : r.metrics.followers)
        EXPECT_LT(f.settling[kDisturbance], r.metrics.bounds.T_d) << f.name;
}

// ---------------------------------------------------------------------------------------------
// The literal mission: a visible divergence, not a crash, not a hang, not a clamped run.

TEST(LiteralMission, DivergesWithinTheFirstSecond) {
    const Mission mi = literal();
    const auto model = make_model(mi);
    WorldState s = make_world(*model);
    const long limit = std::lround(1.0 / model->h);  // one simulated second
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
    for (int k = 0; k < kQuantities; ++k)
        EXPECT_TRUE(std::isinf(r.metrics.settling[k])) << kQuantityNames[k];
    // In JSON "never" is null beside settled: false, never a string (docs/api.md).
    const nlohmann::json j = metrics_to_json(r.metrics);
    for (int k = 0; k < kQuantities; ++k) {
        EXPECT_TRUE(j["settling"][kQuantityNames[k]].is_null()) << kQuantityNames[k];
        EXPECT_EQ(j["settled"][kQuantityNames[k]], false) << kQuantityNames[k];
        EXPECT_TRUE(j["followers"][0]["settling"][kQuantityNames[k]].is_null());
        EXPECT_EQ(j["followers"][0]["settled"][kQuantityNames[k]], false);
    }
}

TEST(PaperMission, SettlingTimesInJsonAreNumbersWithSettledTrue) {
    RunOptions o;
    o.t_end = 60.0;
    const RunResult r = run_mission(paper_mission(), o);
    ASSERT_EQ(r.metrics.status, RunStatus::finished) << r.metrics.divergence;
    const nlohmann::json j = metrics_to_json(r.metrics);
    EXPECT_EQ(j["settled"]["formation_position"], true) << "it settles at about 22 s";
    for (int k = 0; k < kQuantities; ++k) {
        const bool settled = std::isfinite(r.metrics.settling[k]);
        EXPECT_EQ(j["settled"][kQuantityNames[k]], settled) << kQuantityNames[k];
        if (settled) {
            EXPECT_EQ(j["settling"][kQuantityNames[k]].get<double>(), r.metrics.settling[k]);
        } else {
            EXPECT_TRUE(j["settling"][kQuantityNames[k]].is_null()) << kQuantityNames[k];
        }
    }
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
    Mission m = paper_mission();
    m.trigger.mode = TriggerMode::time;
    RunOptions o;
    o.t_end = 100.0;
    const RunResult r = run_mission(m, o);
    ASSERT_EQ(r.metrics.status, RunStatus::finished) << r.metrics.divergence;
    // The samples the world logged, counted as it steps: every one must be an event.
    Mission counted = m;
    counted.time.end = 100.0;
    const auto model = make_model(counted);
    WorldState s = make_world(*model);
    long expected_samples = 0;
    while (s.status == RunStatus::running) {
        step(*model, s);
        if (!s.sampled) continue;
        ++expected_samples;
        for (int i = 0; i < model->n; ++i) ASSERT_TRUE(s.sample.event[i]) << "t = " << s.sample.t;
    }
    EXPECT_EQ(s.samples, expected_samples);
    EXPECT_GT(expected_samples, 0);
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
    o.t_end = 200.0;  // steady window: the last 100 s, [100, 200)
    Mission m = paper_mission();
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
    for (const Mission& mi : {paper_mission(), literal(), topology_b_noise()}) {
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
        EXPECT_TRUE(all_finite(r.eta) && all_finite(r.v) && all_finite(r.p_hat) &&
                    all_finite(r.v_hat))
            << mi.name;
        EXPECT_TRUE(all_finite(r.d_hat) && all_finite(r.U_applied) && all_finite(r.e1) &&
                    all_finite(r.e2) && all_finite(r.s))
            << mi.name;
        EXPECT_TRUE(r.U_applied.isZero())
            << mi.name;  // the held control is 0 before the first event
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
    Mission mi = paper_mission();
    mi.channel.delay.model = DelaySpec::Model::constant;
    mi.channel.delay.value = 30.0;
    mi.time.end = 20.0;
    validate_mission(mi);
    const auto model = make_model(mi);
    WorldState s = make_world(*model);
    while (s.status == RunStatus::running) {
        step(*model, s);
        for (const Reception& l : s.messages.leader.links) {
            ASSERT_EQ(s.messages.leader.outbox.at(0, l.current).t_send, 0.0)
                << "a delayed message arrived early";
        }
    }
    EXPECT_EQ(s.status, RunStatus::finished) << s.divergence.describe(*model);
    expect_finite_state(s, "30 s delay");
}

// ---------------------------------------------------------------------------------------------
// Threads: the parallel stages run over fixed blocks, so any thread count gives the same bits.

struct Hashes {
    std::uint64_t state = 0, trajectory = 1469598103934665603ull;
    long events = 0;
};

Hashes run_hashed(const Mission& mission, int threads) {
    const auto model = make_model(mission, threads);
    WorldState s = make_world(*model);
    Hashes h;
    auto fnv = [&](const void* p, std::size_t n) {
        for (std::size_t k = 0; k < n; ++k)
            h.trajectory =
                (h.trajectory ^ static_cast<const unsigned char*>(p)[k]) * 1099511628211ull;
    };
    while (s.status == RunStatus::running) {
        step(*model, s);
        if (!s.sampled) continue;
        for (const Mat5X* x :
             {&s.sample.eta, &s.sample.p_hat, &s.sample.d_hat, &s.sample.e1, &s.sample.s})
            fnv(x->data(), sizeof(double) * std::size_t(x->size()));
    }
    EXPECT_EQ(s.status, RunStatus::finished) << s.divergence.describe(*model);
    for (long e : s.events) h.events += e;
    h.state = state_hash(s);
    return h;
}

TEST(WorldThreads, OneTwoThreeThreadsGiveOneHash) {
    // 300 followers: five blocks of 64 (the last one short), so two and three threads split
    // the blocks differently; measurement noise exercises the serial RNG draws.
    Mission fleet = make_ring_fleet(300, 10);
    fleet.time.end = 6.0;
    fleet.channel.measurement_noise_variance = 1e-4;
    const Hashes one = run_hashed(fleet, 1), two = run_hashed(fleet, 2),
                 three = run_hashed(fleet, 3);
    EXPECT_GT(one.events, 300) << "events beyond the t = 0 ones";
    EXPECT_EQ(one.trajectory, two.trajectory);
    EXPECT_EQ(one.trajectory, three.trajectory);
    EXPECT_EQ(one.state, two.state);
    EXPECT_EQ(one.state, three.state);
    // The paper mission fits one block: threads change nothing there either.
    Mission mi = paper_mission();
    mi.time.end = 30.0;
    EXPECT_EQ(run_hashed(mi, 1).state, run_hashed(mi, 2).state);
}

// The divergence bounds are checked block by block in the plant's pass, on whichever thread has
// the block; the report still names the first follower past a bound, whatever the thread count.
TEST(WorldThreads, DivergenceNamesTheFirstFollowerOnAnyThreads) {
    Mission fleet = make_ring_fleet(300, 10);
    for (int threads : {1, 2, 3}) {
        const auto model = make_model(fleet, threads);
        WorldState s = make_world(*model);
        s.eta(3, 260) = -1.55;  // pitched past 85 degrees in the fifth block of 64 ...
        s.eta(3, 130) = 1.5;    // ... and in the third: this one is first
        step(*model, s);
        ASSERT_EQ(s.status, RunStatus::diverged) << threads << " threads";
        EXPECT_EQ(s.divergence.vehicle, 130) << threads << " threads";
        EXPECT_EQ(s.divergence.quantity, "theta");
        EXPECT_DOUBLE_EQ(s.divergence.time, model->h);
    }
    // One follower in the last, short block alone.
    const auto model = make_model(fleet, 2);
    WorldState s = make_world(*model);
    s.nu(0, 299) = 2e4;  // past the body-rate bound
    step(*model, s);
    ASSERT_EQ(s.status, RunStatus::diverged);
    EXPECT_EQ(s.divergence.vehicle, 299);
    EXPECT_EQ(s.divergence.quantity, "nu");
}

// ---------------------------------------------------------------------------------------------
// Minimum separation (docs/scenario.md section 10) and the fleet report.

TEST(MinimumSeparation, GridAgreesWithEveryPair) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int trial = 0; trial < 40; ++trial) {
        const int n = 40 + 37 * trial;  // from below the grid's threshold to 1500 vehicles
        const double spread = trial % 3 == 0 ? 5.0 : 200.0;  // dense clusters and wide fleets
        Mat5X eta = Mat5X::Zero(5, n);
        for (int i = 0; i < n; ++i) {
            eta(0, i) = spread * u(rng);
            eta(1, i) = spread * u(rng);
            eta(2, i) = trial % 2 ? 0.0 : 10.0 * u(rng);  // planar and 3-D
        }
        const Vec5 p0 = (Vec5() << u(rng), u(rng), 0.0, 0.0, 0.0).finished();
        SeparationGrid grid;
        const Separation a = closest_pair(eta, p0, 1.5, grid),
                         b = closest_pair_brute_force(eta, p0, 1.5);
        ASSERT_TRUE(a.found());
        EXPECT_DOUBLE_EQ(a.distance, b.distance) << "trial " << trial;
        const Separation again = closest_pair(eta, p0, 1.5, grid);  // the hint from the last call
        EXPECT_DOUBLE_EQ(again.distance, b.distance) << "trial " << trial;
        EXPECT_EQ(a.time, 1.5);
    }
    // The leader counts: put it next to follower 3.
    Mat5X eta = Mat5X::Zero(5, 60);
    for (int i = 0; i < 60; ++i) eta(0, i) = 10.0 * i;
    const Vec5 p0 = (Vec5() << 30.0, 0.25, 0.0, 0.0, 0.0).finished();
    SeparationGrid grid;
    const Separation s = closest_pair(eta, p0, 0.0, grid);
    EXPECT_EQ(s.a, -1);
    EXPECT_EQ(s.b, 3);
    EXPECT_DOUBLE_EQ(s.distance, 0.25);
    // A non-finite vehicle (a diverged run) is skipped, not reported at distance NaN.
    eta(0, 10) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_DOUBLE_EQ(closest_pair(eta, p0, 0.0, grid).distance, 0.25);
}

TEST(MinimumSeparation, RunReportsTheClosestPairOverEverySample) {
    RunOptions o;
    o.t_end = 60.0;
    const Mission mi = paper_mission();
    const RunResult r = run_mission(mi, o);
    // Every sample by every pair, here.
    const auto model = make_model([&] {
        Mission m = mi;
        m.time.end = 60.0;
        return m;
    }());
    WorldState s = make_world(*model);
    Separation best;
    while (s.status == RunStatus::running) {
        step(*model, s);
        if (!s.sampled) continue;
        const Separation here =
            closest_pair_brute_force(s.sample.eta, s.sample.leader.p, s.sample.t);
        if (here.distance < best.distance) best = here;
    }
    const Separation& got = r.metrics.min_separation;
    ASSERT_TRUE(got.found());
    EXPECT_EQ(got.distance, best.distance);
    EXPECT_EQ(got.a, best.a);
    EXPECT_EQ(got.b, best.b);
    EXPECT_EQ(got.time, best.time);
    EXPECT_GT(got.distance, 1.0) << "the paper's slots are 25 m apart";
    const nlohmann::json j = metrics_to_json(r.metrics);
    EXPECT_EQ(j["min_separation"]["distance"].get<double>(), got.distance);
    EXPECT_EQ(j["min_separation"]["pair"][1].get<std::string>(), mi.vehicles.followers[got.b].name);
    EXPECT_EQ(j["min_separation"]["time"].get<double>(), got.time);
    EXPECT_NE(format_report(r.metrics).find("Minimum separation"), std::string::npos);
}

TEST(FleetReport, SummariesInsteadOfRowsBeyondTwentyFollowers) {
    Mission fleet = make_ring_fleet(40, 5);
    RunOptions o;
    o.t_end = 3.0;
    const RunResult r = run_mission(fleet, o);
    ASSERT_EQ(r.metrics.status, RunStatus::finished) << r.metrics.divergence;
    const std::string text = format_report(r.metrics);
    EXPECT_NE(text.find("Fleet of 40 followers"), std::string::npos) << text;
    for (const char* column :
         {"events", "saving rate", "RMSE x (m)", "settling formation_position"}) {
        EXPECT_NE(text.find(column), std::string::npos) << column;
    }
    EXPECT_NE(text.find("Worst 5 by formation error"), std::string::npos);
    EXPECT_NE(text.find("Minimum separation"), std::string::npos);
    EXPECT_EQ(text.find("AUV17 "), text.rfind("AUV17 ")) << "at most one line names a follower";
    EXPECT_EQ(text.find("per follower:"), std::string::npos);
    // metrics.json keeps every follower.
    EXPECT_EQ(metrics_to_json(r.metrics)["followers"].size(), 40u);
    // The article's five keep their rows.
    RunOptions quick;
    quick.t_end = 2.0;
    const std::string five = format_report(run_mission(paper_mission(), quick).metrics);
    EXPECT_EQ(five.find("Fleet of"), std::string::npos);
    EXPECT_NE(five.find("AUV5 "), std::string::npos);
}

// The report says the windows the run had, and quotes the article only where the article's
// mission was run (`shoal compare`), not above any mission's numbers.
TEST(RunReport, WindowsAreTheRunsOwnAndNoArticleTableIsNamed) {
    RunOptions o;
    o.t_end = 30.0;
    Mission m = paper_mission();
    m.metrics.steady_window = 12.5;
    const std::string text = format_report(run_mission(m, o).metrics);
    EXPECT_NE(text.find("Settling (window [0, 30] s;"), std::string::npos) << text;
    EXPECT_NE(text.find("Steady state (mean over [17.5, 30] s;"), std::string::npos) << text;
    EXPECT_EQ(text.find("Table 3"), std::string::npos) << text;
    EXPECT_EQ(text.find("last 100 s"), std::string::npos) << text;
    const std::string fleet = format_report(run_mission(make_ring_fleet(40, 5), o).metrics);
    EXPECT_EQ(fleet.find("Table 3"), std::string::npos) << fleet;
}

}  // namespace
}  // namespace shoal
