// The live runner: pause/step/reset/speed semantics, edits applied between two steps (or not at
// all), live topology edits, divergence, history and events, and the pacer.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sim/live/live_edit.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"
#include "tests/support/missions.hpp"

using namespace shoal;
using namespace std::chrono_literals;

namespace {

RunnerOptions paused_options() {
    RunnerOptions o;
    o.start_paused = true;
    return o;
}

// Polls snapshots until `done` holds or the timeout passes (the runner works on its own thread).
template <class Pred>
std::shared_ptr<const Snapshot> wait_until(const Runner& r, Pred done,
                                           std::chrono::milliseconds timeout = 10s) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    auto s = r.snapshot();
    while (!done(*s) && std::chrono::steady_clock::now() < end)
        s = r.wait_snapshot(s->sequence, 50ms);
    return s;
}

}  // namespace

TEST(Pacer, StepsDueFollowTheRealTimeFactor) {
    Pacer p;
    const auto t0 = std::chrono::steady_clock::now();
    p.set_rtf(2.0, 10.0, t0);
    EXPECT_EQ(p.steps_due(10.0, 0.01, t0, 1000), 0);
    EXPECT_EQ(p.steps_due(10.0, 0.01, t0 + 100ms, 1000), 20);   // 0.1 s wall x 2 = 0.2 s = 20 steps
    EXPECT_EQ(p.steps_due(10.1, 0.01, t0 + 100ms, 1000), 10);   // half of it already simulated
    EXPECT_EQ(p.steps_due(10.3, 0.01, t0 + 100ms, 1000), 0);    // ahead of the clock: wait
    EXPECT_EQ(p.steps_due(10.0, 0.01, t0 + 100s, 1000), 1000);  // capped
    p.set_rtf(0.0, 10.0, t0);
    EXPECT_EQ(p.steps_due(10.0, 0.01, t0, 77), 77);  // as fast as possible
}

TEST(Runner, StartsPausedAndSingleSteps) {
    Runner r(paper_mission(), paused_options());
    auto s = r.snapshot();
    EXPECT_TRUE(s->paused);
    EXPECT_EQ(s->step, 0);
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(r.snapshot()->step, 0) << "a paused runner must not step";

    ASSERT_TRUE(r.run_command(command::Step{false, 1}).ok());
    EXPECT_EQ(r.snapshot()->step, 1);
    EXPECT_NEAR(r.snapshot()->t, 0.01, 1e-12);
    ASSERT_TRUE(r.run_command(command::Step{true, 1}).ok());  // to the next sample: t = 0.5
    EXPECT_EQ(r.snapshot()->step, 50);
    ASSERT_TRUE(r.run_command(command::Step{true, 2}).ok());  // two more sampling periods
    EXPECT_EQ(r.snapshot()->step, 150);
    EXPECT_EQ(r.snapshot()->samples, 3);  // t = 0, 0.5, 1.0 logged (t = 1.5 is the next step's)
    EXPECT_FALSE(r.run_command(command::Step{false, 0}).ok());
}

TEST(Runner, StartPauseResetAndSpeed) {
    Runner r(paper_mission(), paused_options());
    ASSERT_TRUE(r.run_command(command::Speed{0.0}).ok());  // as fast as possible
    ASSERT_TRUE(r.run_command(command::Start{}).ok());
    auto s = wait_until(r, [](const Snapshot& x) { return x.t > 20.0; });
    EXPECT_GT(s->t, 20.0);
    EXPECT_FALSE(s->paused);
    ASSERT_TRUE(r.run_command(command::Pause{}).ok());
    const double t_paused = r.snapshot()->t;
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(r.snapshot()->t, t_paused);
    EXPECT_TRUE(r.snapshot()->paused);

    ASSERT_TRUE(r.run_command(command::Reset{}).ok());
    EXPECT_EQ(r.snapshot()->step, 0);
    EXPECT_TRUE(r.history({}, -1.0).empty());

    const CommandResult bad = r.run_command(command::Speed{0.05});
    EXPECT_FALSE(bad.ok());
    EXPECT_EQ(bad.refusal, RefusalKind::invalid);
    EXPECT_EQ(bad.path, "rtf");
    EXPECT_TRUE(r.run_command(command::Speed{10.0}).ok());
    EXPECT_EQ(r.snapshot()->rtf, 10.0);
}

TEST(Runner, PacedRunKeepsNearItsRealTimeFactor) {
    Runner r(paper_mission(), paused_options());
    ASSERT_TRUE(r.run_command(command::Speed{20.0}).ok());
    ASSERT_TRUE(r.run_command(command::Start{}).ok());
    std::this_thread::sleep_for(300ms);
    const double t = r.snapshot()->t;
    // 0.3 s at 20x is 6 s simulated; a shared machine may lag, but pacing must never run ahead
    // (0.5 s of wall time covers the sleep's overshoot and the commands' own latency).
    EXPECT_LE(t, 20.0 * 0.5);
    EXPECT_GT(t, 0.0);
}

TEST(Runner, EditIsVisibleInTheNextSnapshotAndInvalidEditChangesNothing) {
    Runner r(paper_mission(), paused_options());
    ASSERT_TRUE(r.run_command(command::Step{true, 4}).ok());
    const auto before = r.snapshot();
    const std::uint64_t rev = before->revision;

    Mission m = r.mission();
    m.vehicles.followers[2].offset = {-30, 0, 0, 0, 0};
    const CommandResult ok = r.run_command(command::EditMission{m, rev});
    ASSERT_TRUE(ok.ok()) << ok.message;
    EXPECT_EQ(ok.revision, rev + 1);
    const auto after = r.snapshot();
    EXPECT_EQ(after->revision, rev + 1);
    EXPECT_EQ(after->step, before->step) << "an edit does not step the world";
    // The formation error is measured against the new slot: x error shifts by the 5 m change.
    EXPECT_NEAR(after->formation_error(0, 2) - before->formation_error(0, 2), 5.0, 1e-9);
    EXPECT_EQ(r.mission().vehicles.followers[2].offset[0], -30.0);

    // A stale revision is refused (409) and changes nothing.
    const CommandResult stale = r.run_command(command::EditMission{m, rev});
    EXPECT_FALSE(stale.ok());
    EXPECT_EQ(stale.refusal, RefusalKind::stale);

    // An unreachable follower is refused with its name, and nothing changes.
    Mission bad = r.mission();
    for (int i = 0; i < 5; ++i) set_link_weight(bad.topology, i, kLeaderSender, 0.0);
    const CommandResult refused = r.run_command(command::EditMission{bad, std::nullopt});
    EXPECT_FALSE(refused.ok());
    EXPECT_EQ(refused.refusal, RefusalKind::invalid);
    EXPECT_EQ(refused.path, "topology");
    EXPECT_NE(refused.message.find("AUV1"), std::string::npos) << refused.message;
    EXPECT_EQ(r.revision(), rev + 1);
    EXPECT_EQ(mission_to_json(r.mission()), mission_to_json(m));

    // The number of followers and the step size change only with a reset.
    Mission fewer = r.mission();
    fewer.vehicles.followers.pop_back();
    EXPECT_EQ(r.run_command(command::EditMission{fewer, std::nullopt}).path, "vehicles.followers");
    Mission finer = r.mission();
    finer.time.step = 0.005;
    EXPECT_EQ(r.run_command(command::EditMission{finer, std::nullopt}).path, "time.step");
}

TEST(Runner, MergePatchIsValidatedWithItsPath) {
    const Mission base = paper_mission();
    const Mission m = apply_merge_patch(base, {{"controller", {{"kappa1", 0.2}}}});
    EXPECT_EQ(m.controller.kappa1, 0.2);
    EXPECT_EQ(m.controller.kappa2, base.controller.kappa2);
    try {
        apply_merge_patch(base, {{"controller", {{"kappa1", -1}}}});
        FAIL() << "a negative gain must be refused";
    } catch (const MissionError& e) {
        EXPECT_EQ(e.path(), "controller.kappa1");
    }
}

// A live topology edit that keeps every follower reachable keeps the formation converging.
TEST(Runner, LiveTopologyEditKeepsTheFormationConverging) {
    Runner r(paper_mission(), paused_options());
    ASSERT_TRUE(r.run_command(command::Step{true, 120}).ok());  // 60 s: converged
    Mission m = r.mission();
    // Drop the ring link 4-5 both ways and let the leader talk to 3 as well.
    set_link_weight(m.topology, 3, 4, 0.0);
    set_link_weight(m.topology, 4, 3, 0.0);
    set_link_weight(m.topology, 2, kLeaderSender, 1.0);
    ASSERT_TRUE(r.run_command(command::EditMission{m, std::nullopt}).ok());
    ASSERT_TRUE(r.run_command(command::Step{true, 240}).ok());  // 120 s more
    const auto s = r.snapshot();
    EXPECT_EQ(s->status, RunStatus::running);
    for (int i = 0; i < 5; ++i) {
        EXPECT_LT(s->formation_error.col(i).head<3>().cwiseAbs().maxCoeff(), 0.2) << s->names[i];
    }
}

TEST(Runner, DivergenceStopsTheRunnerAndKeepsItUp) {
    Runner r(load_mission_file(SHOAL_SOURCE_DIR "/missions/paper-literal.json"), paused_options());
    ASSERT_TRUE(r.run_command(command::Speed{0.0}).ok());
    ASSERT_TRUE(r.run_command(command::Start{}).ok());
    const auto s = wait_until(r, [](const Snapshot& x) { return x.status != RunStatus::running; });
    EXPECT_EQ(s->status, RunStatus::diverged);
    EXPECT_NE(s->divergence.find("AUV"), std::string::npos);
    EXPECT_LT(s->t, 1.0);
    const CommandResult step = r.run_command(command::Step{false, 1});
    EXPECT_FALSE(step.ok());
    EXPECT_EQ(step.refusal, RefusalKind::conflict);
    ASSERT_TRUE(r.run_command(command::Reset{}).ok());  // and it can start over
    EXPECT_EQ(r.snapshot()->status, RunStatus::running);
    EXPECT_EQ(r.snapshot()->t, 0.0);
}

TEST(Runner, HistoryAndEventsAreBoundedAndOrdered) {
    RunnerOptions o = paused_options();
    o.history_length = 30;
    Runner r(paper_mission(), o);
    ASSERT_TRUE(r.run_command(command::Step{true, 100}).ok());  // 100 samples
    const auto rows = r.history({"formation_error", "events"}, -1.0);
    ASSERT_EQ(rows.size(), 30u);
    EXPECT_EQ(rows.front().values.size(), 5u * 5u + 5u);
    for (std::size_t k = 1; k < rows.size(); ++k) EXPECT_GT(rows[k].t, rows[k - 1].t);
    EXPECT_EQ(r.columns("formation_error").front(), "AUV1_x");
    EXPECT_EQ(r.columns("events").size(), 5u);
    EXPECT_EQ(r.history({"formation_error"}, rows.back().t).size(), 0u);
    EXPECT_THROW(r.history({"no_such_series"}, 0.0), std::out_of_range);

    const auto events = r.events_since(0);
    ASSERT_FALSE(events.empty());
    long total = 0;
    for (long e : r.snapshot()->events) total += e;
    EXPECT_EQ(static_cast<long>(events.size()), total);  // every trigger event, in order
    for (std::size_t k = 1; k < events.size(); ++k) EXPECT_GT(events[k].seq, events[k - 1].seq);
    EXPECT_TRUE(r.events_since(events.back().seq).empty());
}

TEST(Runner, ReplaceMissionWithARevisionIsRefusedOnceTheMissionMoved) {
    Runner r(paper_mission(), paused_options());
    ASSERT_TRUE(r.run_command(command::Step{false, 5}).ok());
    const std::uint64_t rev = r.revision();
    Mission other = paper_mission();
    other.name = "replaced";

    const CommandResult stale = r.run_command(command::ReplaceMission{other, rev + 1});
    EXPECT_FALSE(stale.ok());
    EXPECT_EQ(stale.refusal, RefusalKind::stale);
    EXPECT_EQ(stale.revision, rev);
    EXPECT_EQ(r.revision(), rev) << "a refused replacement changes nothing";
    EXPECT_EQ(r.snapshot()->mission_name, "paper");
    EXPECT_EQ(r.snapshot()->step, 5) << "nor resets the world";

    const CommandResult ok = r.run_command(command::ReplaceMission{other, rev});
    ASSERT_TRUE(ok.ok()) << ok.message;
    EXPECT_EQ(ok.revision, rev + 1);
    EXPECT_EQ(r.snapshot()->mission_name, "replaced");
    EXPECT_EQ(r.snapshot()->step, 0);
    EXPECT_EQ(r.run_command(command::ReplaceMission{paper_mission(), rev}).refusal,
              RefusalKind::stale)
        << "the revision it named is gone";
    EXPECT_TRUE(r.run_command(command::ReplaceMission{paper_mission()}).ok())
        << "without a revision: whatever it is";
}

TEST(Runner, RealTimeFactorOutOfRangeIsRefusedAtConstruction) {
    for (const double rtf : {0.05, 5000.0, -1.0, std::nan(""), HUGE_VAL}) {
        RunnerOptions o = paused_options();
        o.rtf = rtf;
        try {
            Runner r(paper_mission(), o);
            ADD_FAILURE() << "rtf " << rtf << " was taken";
        } catch (const std::invalid_argument& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find("rtf"), std::string::npos) << message;
            EXPECT_NE(message.find("[0.1, 1000]"), std::string::npos) << message;
        }
    }
    for (const double rtf : {0.0, kMinRealTimeFactor, 1.0, kMaxRealTimeFactor}) {
        RunnerOptions o = paused_options();
        o.rtf = rtf;
        EXPECT_EQ(Runner(paper_mission(), o).snapshot()->rtf, rtf);
    }
    // The Speed command takes exactly the same range.
    Runner r(paper_mission(), paused_options());
    EXPECT_TRUE(r.run_command(command::Speed{kMaxRealTimeFactor}).ok());
    EXPECT_EQ(r.run_command(command::Speed{std::nextafter(kMaxRealTimeFactor, 2e3)}).refusal,
              RefusalKind::invalid);
    EXPECT_EQ(r.run_command(command::Speed{std::nextafter(kMinRealTimeFactor, 0.0)}).refusal,
              RefusalKind::invalid);
}

TEST(Runner, NewestEventSeqIsTheLastEventsAndSurvivesAReset) {
    Runner r(paper_mission(), paused_options());
    EXPECT_EQ(r.newest_event_seq(), 0u) << "no event before the first step";
    ASSERT_TRUE(r.run_command(command::Step{true, 20}).ok());
    const auto events = r.events_since(0);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(r.newest_event_seq(), events.back().seq);

    const std::uint64_t before_reset = r.newest_event_seq();
    ASSERT_TRUE(r.run_command(command::Reset{}).ok());
    EXPECT_TRUE(r.events_since(0).empty());
    EXPECT_EQ(r.newest_event_seq(), before_reset)
        << "seq keeps growing: a stream never sees one twice";
    ASSERT_TRUE(r.run_command(command::Step{true, 20}).ok());
    const auto fresh = r.events_since(before_reset);
    ASSERT_FALSE(fresh.empty());
    EXPECT_EQ(fresh.front().seq, before_reset + 1);
    EXPECT_EQ(r.newest_event_seq(), fresh.back().seq);
}

TEST(Runner, EtaSeriesIsTheTruePoseAndDoesNotMoveWithAnOffsetEdit) {
    Runner r(paper_mission(), paused_options());
    ASSERT_TRUE(r.run_command(command::Step{true, 4})
                    .ok());  // t = 2.0: the sample at 2.0 is the next step's
    const auto at_two = r.snapshot();
    ASSERT_TRUE(r.run_command(command::Step{false, 1}).ok());

    const std::vector<std::string> cols = r.columns("eta");
    ASSERT_EQ(cols.size(), 25u);
    EXPECT_EQ(cols.front(), "AUV1_x");
    EXPECT_EQ(cols.back(), "AUV5_psi");
    const auto rows = r.history({"eta", "formation_error", "leader"}, -1.0);
    ASSERT_EQ(rows.size(), 5u);
    ASSERT_EQ(rows.back().values.size(), 25u + 25u + 5u);
    EXPECT_DOUBLE_EQ(rows.back().t, 2.0);
    const Mission m = r.mission();
    for (const auto& row : rows) {
        for (int i = 0; i < 5; ++i) {
            for (int k = 0; k < 5; ++k) {
                const double eta = row.values[5 * i + k], error = row.values[25 + 5 * i + k],
                             leader = row.values[50 + k];
                EXPECT_NEAR(eta, error + m.vehicles.followers[i].offset[k] + leader, 1e-9)
                    << "t " << row.t;
            }
        }
    }
    for (int i = 0; i < 5; ++i) {
        for (int k = 0; k < 5; ++k)
            EXPECT_EQ(rows.back().values[5 * i + k], at_two->eta(k, i)) << i << " " << k;
    }

    // An offset edit moves the formation error of the samples to come, never the poses kept.
    Mission edited = m;
    edited.vehicles.followers[0].offset[0] += 20.0;
    ASSERT_TRUE(r.run_command(command::EditMission{edited, std::nullopt}).ok());
    ASSERT_TRUE(r.run_command(command::Step{true, 1}).ok());  // to t = 2.5, and its sample
    ASSERT_TRUE(r.run_command(command::Step{false, 1}).ok());
    const auto later = r.history({"eta"}, -1.0);
    ASSERT_EQ(later.size(), 6u);
    for (std::size_t k = 0; k < rows.size(); ++k) {
        EXPECT_EQ(std::vector<double>(rows[k].values.begin(), rows[k].values.begin() + 25),
                  later[k].values);
    }
    EXPECT_NEAR(later.back().values[0], later[4].values[0], 2.0)
        << "AUV1 does not jump 20 m in half a second";
}
