// The scenario timeline: its actions read, written and refused with their path; what each does
// to the running mission; a lost follower drifting; the blend; the report's cut-off and
// recovery; a live Runner and a headless run giving the same bits; and a live session saved as
// a mission reproducing it bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "sim/engine/model.hpp"
#include "sim/engine/world.hpp"
#include "sim/live/run.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/timeline_actions.hpp"
#include "tests/support/refusal.hpp"

namespace shoal {
namespace {

using nlohmann::json;

json paper_json() {
    return mission_to_json(load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json"));
}

Mission with_timeline(json timeline, double t_end = 60) {
    json j = paper_json();
    j["timeline"] = std::move(timeline);
    j["time"]["end"] = t_end;
    return mission_from_json(j);
}

TEST(Timeline, EveryKindReadsBackAsWritten) {
    const json timeline = json::parse(R"json([
        {"at": 1, "action": "link_down", "to": 2, "from": 0},
        {"at": 2, "action": "link_up", "to": 2, "from": 0},
        {"at": 3, "action": "links_down", "followers": [3]},
        {"at": 4, "action": "links_up", "followers": [3]},
        {"at": 5, "action": "vehicle_lost", "followers": [5]},
        {"at": 6, "action": "vehicle_rejoin", "followers": [5]},
        {"at": 7, "action": "formation", "offsets": [[0,30,0,0,0],[30,0,0,0,0],[-30,0,0,0,0],
                                                    [30,30,0,0,0],[-30,30,0,0,0]],
         "transition": 10},
        {"at": 8, "action": "formation", "pattern": {"pattern": "line", "spacing": 12},
         "transition": 0},
        {"at": 9, "action": "channel", "channel": {"loss": 0.1}},
        {"at": 10, "action": "gust", "dof": "u", "expression": "3*sin(t)", "duration": 5},
        {"at": 11, "action": "gains", "gains": {"trigger": {"kappa5": 0.3}}},
        {"at": 12, "action": "edit", "patch": {"fxtso": {"k4": 1, "k5": 2, "k6": 1, "k7": 1}}}
    ])json");
    const Mission m = with_timeline(timeline);
    ASSERT_EQ(m.timeline.size(), 12u);
    EXPECT_EQ(mission_from_json(mission_to_json(m)), m);
    EXPECT_EQ(m.timeline[6].offsets[0][1], 30.0);
    EXPECT_EQ(m.timeline[9].dof, 0);
}

TEST(Timeline, BadActionsAreRefusedWithTheirPath) {
    expect_refused(
        [] {
            with_timeline({{{"at", 1}, {"action", "explode"}}});
        },
        "timeline[0].action", "expected one of");
    expect_refused(
        [] {
            with_timeline({{{"at", 1}, {"action", "link_down"}, {"followers", {1}}}});
        },
        "timeline[0].followers", "unknown key");
    expect_refused(
        [] {
            with_timeline({{{"action", "link_down"}, {"to", 1}, {"from", 0}}});
        },
        "timeline[0].at", "missing");
    expect_refused(
        [] {
            with_timeline({{{"at", 5}, {"action", "links_down"}, {"followers", {1}}},
                           {{"at", 4}, {"action", "links_up"}, {"followers", {1}}}});
        },
        "timeline[1].at", "time order");
    expect_refused(
        [] {
            with_timeline({{{"at", 1}, {"action", "link_down"}, {"to", 3}, {"from", 0}}});
        },
        "timeline[0]", "is not a link of the topology");
    expect_refused(
        [] {
            with_timeline({{{"at", 1}, {"action", "vehicle_lost"}, {"followers", {6}}}});
        },
        "timeline[0].followers[0]", "does not exist");
    expect_refused(
        [] {
            with_timeline(
                {{{"at", 1}, {"action", "gains"}, {"gains", {{"channel", json::object()}}}}});
        },
        "timeline[0].gains.channel", "not a gain section");
    expect_refused(
        [] {
            with_timeline(
                {{{"at", 1}, {"action", "gains"}, {"gains", {{"controller", {{"rho1", -1}}}}}}});
        },
        "timeline[0]", "controller.rho1");
    expect_refused(
        [] {
            with_timeline({{{"at", 1},
                            {"action", "gust"},
                            {"dof", "u"},
                            {"expression", "1/"},
                            {"duration", 2}}});
        },
        "timeline[0].expression", "");
    // Under the paper coupling a cut-off follower leaves (L+R) without an inverse.
    json j = paper_json();
    j["controller"]["coupling"] = "paper";
    j["timeline"] = {{{"at", 1}, {"action", "links_down"}, {"followers", {3}}}};
    expect_json_refused(j, "timeline[0]", "paper coupling");
}

TEST(Timeline, CutOffFollowersAreWarnedAboutNotRefused) {
    const Mission m =
        with_timeline({{{"at", 10}, {"action", "links_down"}, {"followers", {1, 2}}}});
    const auto warnings = validate_timeline(m);
    ASSERT_EQ(warnings.size(), 1u);
    // Topology A: the leader talks to AUV1 and AUV2 only; without them nobody hears it.
    EXPECT_EQ(warnings[0],
              "t = 10 s (timeline[0], links_down): AUV1, AUV2, AUV3, AUV4, AUV5 are cut off from "
              "the leader");
}

TEST(Timeline, TheBlendIsSmoothAndEndsOnTheNewOffsets) {
    Mission m = with_timeline(json::array());
    FormationBlend b{{{0, 0, 0, 0, 0}}, {{10, 0, 0, 0, 0}}, 100.0, 110.0};
    m.vehicles.followers.resize(1);
    const auto x = [&](double t) {
        blend_offsets(m, b, t);
        return m.vehicles.followers[0].offset[0];
    };
    EXPECT_EQ(x(100.0), 0.0);
    EXPECT_EQ(x(105.0), 5.0);
    EXPECT_EQ(x(110.0), 10.0);
    EXPECT_EQ(x(200.0), 10.0);
    const double e = 1e-4;  // velocity and acceleration vanish at both ends (C2 in time)
    EXPECT_NEAR((x(100.0 + e) - x(100.0)) / e, 0.0, 1e-6);
    EXPECT_NEAR((x(110.0) - x(110.0 - e)) / e, 0.0, 1e-6);
    EXPECT_GT((x(105.0 + e) - x(105.0)) / e, 1.0);  // 15/8 of the mean rate in the middle
}

// A blend builds a model at every step (sim/live/run.cpp): what it does not change, the leader's
// sampled path and the compiled disturbance, is taken over from the model before, not built again.
TEST(Timeline, ABlendsModelsShareTheLeadersPathAndTheDisturbance) {
    const Mission survey = load_mission_file(SHOAL_SOURCE_DIR "/missions/survey/lawnmower-8.json");
    const auto first = make_model(survey);
    Mission moved = survey;
    moved.vehicles.followers[0].offset[1] += 0.5;  // one step of a blend
    const auto next = remake_model(*first, moved, 1);
    EXPECT_EQ(next->sw.leader.get(), first->sw.leader.get());
    EXPECT_EQ(next->disturbance.get(), first->disturbance.get());
    EXPECT_EQ(next->mission.vehicles.followers[0].offset[1],
              survey.vehicles.followers[0].offset[1] + 0.5);

    // A changed leader, run length or disturbance is built anew, and flies as a fresh model does.
    Mission faster = survey;
    faster.leader.path.speed *= 1.5;
    const auto flown = remake_model(*first, faster, 1);
    EXPECT_NE(flown->sw.leader.get(), first->sw.leader.get());
    const LeaderState a = flown->sw.leader->at(300.0), b = make_model(faster)->sw.leader->at(300.0);
    EXPECT_EQ(a.p, b.p);
    EXPECT_EQ(a.U, b.U);
    Mission longer = survey;
    longer.time.end += 100.0;
    EXPECT_NE(remake_model(*first, longer, 1)->sw.leader.get(), first->sw.leader.get());
    Mission gusty = survey;
    gusty.disturbance.dofs[0].front().expression = "0.2 * sin(0.1 * t)";
    const auto disturbed = remake_model(*first, gusty, 1);
    EXPECT_NE(disturbed->disturbance.get(), first->disturbance.get());
    EXPECT_DOUBLE_EQ((*disturbed->disturbance)(10.0)[0], 0.2 * std::sin(1.0));
}

TEST(Timeline, ALostFollowerDriftsAndTheReportSaysHowLongItWasCutOff) {
    const Mission m =
        with_timeline({{{"at", 20}, {"action", "vehicle_lost"}, {"followers", {5}}},
                       {{"at", 40}, {"action", "vehicle_rejoin"}, {"followers", {5}}}},
                      80);
    const RunResult r = run_mission(m);
    ASSERT_EQ(r.metrics.status, RunStatus::finished);
    ASSERT_EQ(r.metrics.actions.size(), 2u);
    const ActionReport& lost = r.metrics.actions[0];
    EXPECT_EQ(lost.cut_off, std::vector<std::string>{"AUV5"});
    EXPECT_DOUBLE_EQ(lost.cut_off_for[0], 20.0);
    // Coasting to rest while the leader flies on: far out of its slot within 20 s.
    EXPECT_GT(lost.peak_error, 0.2);
    const json written = metrics_to_json(r.metrics).at("actions");  // as /metrics gives it
    EXPECT_EQ(written.at(0).at("peak_error").get<double>(), lost.peak_error);
    EXPECT_EQ(written.at(0).at("cut_off").at(0).at("seconds").get<double>(), 20.0);
    EXPECT_TRUE(written.at(0).at("recovered").is_null());  // a loss brings no link back
    const ActionReport& rejoin = r.metrics.actions[1];
    EXPECT_EQ(rejoin.restored, std::vector<std::string>{"AUV5"});
    ASSERT_TRUE(rejoin.recovery.has_value()) << "AUV5 did not come back within tolerance";
    EXPECT_GT(*rejoin.recovery, 1.0);
    EXPECT_LT(*rejoin.recovery, 40.0);
}

// Records the state hash after a given step.
class HashAt final : public RunObserver {
  public:
    explicit HashAt(long step) : step_(step) {}
    void on_mission(MissionChange, const Mission&, std::uint64_t, const WorldState&) override {}
    void on_step(const Model&, const WorldState& w) override {
        if (w.step == step_) hash = state_hash(w);
    }
    std::uint64_t hash = 0;

  private:
    long step_;
};

TEST(Timeline, TheLiveRunnerPlaysItWithTheHeadlessRunsBits) {
    const Mission m = with_timeline(
        {{{"at", 5}, {"action", "link_down"}, {"to", 2}, {"from", 0}},
         {{"at", 10},
          {"action", "formation"},
          {"pattern", {{"pattern", "line"}, {"spacing", 15}}},
          {"transition", 8}},
         {{"at", 12}, {"action", "gust"}, {"dof", "r"}, {"expression", "0.5"}, {"duration", 3}},
         {{"at", 20}, {"action", "link_up"}, {"to", 2}, {"from", 0}}},
        30);
    const RunResult headless = run_mission(m);
    HashAt at_end(3000);
    RunnerOptions o;
    o.observer = &at_end;
    Runner runner(m, o);
    ASSERT_TRUE(runner.run_command(command::Step{false, 3000}).ok());
    EXPECT_EQ(at_end.hash, headless.hash);
    const auto entries = runner.timeline();
    ASSERT_EQ(entries.size(), 4u);
    for (const auto& e : entries) EXPECT_TRUE(e.applied);
    EXPECT_EQ(entries[1].applied_t, 10.0);
    EXPECT_GT(entries[3].revision, entries[0].revision);
}

TEST(Timeline, ALiveSessionSavedAsAMissionReproducesItBitForBit) {
    const Mission m = with_timeline({{{"at", 5}, {"action", "link_down"}, {"to", 2}, {"from", 0}},
                                     {{"at", 15}, {"action", "link_up"}, {"to", 2}, {"from", 0}}},
                                    30);
    HashAt at_end(3000);
    RunnerOptions o;
    o.observer = &at_end;
    Runner runner(m, o);
    ASSERT_TRUE(runner.run_command(command::Step{false, 700}).ok());
    Mission edited = runner.mission();
    edited.controller.kappa1 = 0.3;  // a live edit between the two planned actions
    edited.vehicles.followers[2].offset[0] += 5.0;
    ASSERT_TRUE(runner.run_command(command::EditMission{edited, std::nullopt}).ok());
    ASSERT_TRUE(runner.run_command(command::Step{false, 1000}).ok());
    Mission planned = runner.mission();  // and an action planned live
    TimelineAction gust;
    gust.at = 20;
    gust.action = ActionKind::gust;
    gust.dof = 1;
    gust.expression = "2";
    gust.duration = 4;
    planned.timeline.push_back(gust);
    ASSERT_TRUE(runner.run_command(command::EditMission{planned, std::nullopt}).ok());
    ASSERT_TRUE(runner.run_command(command::Step{false, 1300}).ok());

    const Mission session = runner.session_mission();
    ASSERT_EQ(session.timeline.size(), 4u);  // link_down, the edit, link_up, the gust
    EXPECT_EQ(session.timeline[1].action, ActionKind::edit);
    EXPECT_EQ(session.timeline[1].at, 7.0);
    // Written and read back, as a saved file would be.
    const RunResult replayed = run_mission(mission_from_json(mission_to_json(session)));
    EXPECT_EQ(replayed.hash, at_end.hash);
    EXPECT_NE(replayed.hash, run_mission(m).hash);  // the edits did change the run
}

TEST(Timeline, AnAppliedActionCannotBeEditedAway) {
    const Mission m =
        with_timeline({{{"at", 1}, {"action", "link_down"}, {"to", 2}, {"from", 0}}}, 30);
    Runner runner(m);
    ASSERT_TRUE(runner.run_command(command::Step{false, 200}).ok());
    Mission edited = runner.mission();
    edited.timeline.clear();
    const CommandResult r = runner.run_command(command::EditMission{edited, std::nullopt});
    EXPECT_EQ(r.refusal, RefusalKind::invalid);
    EXPECT_EQ(r.path, "timeline[0]");
}

}  // namespace
}  // namespace shoal
