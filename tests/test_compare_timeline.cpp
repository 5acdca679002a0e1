// The compare report's timeline section (study/compare_timeline.cpp) from made-up metrics: one
// row per action with its peak error, who it cut off and for how long, and its recovery.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "study/compare_report.hpp"

namespace shoal {
namespace {

ActionReport action(std::size_t index, double t, const char* kind, double peak) {
    ActionReport a;
    a.index = index;
    a.t = t;
    a.action = kind;
    a.peak_error = peak;
    return a;
}

std::string section_body(const std::vector<VariantRun>& runs) {
    const compare::Suite suite(runs);
    compare::Report report;
    compare::timeline(suite, report);
    EXPECT_EQ(report.sections.size(), 1u);
    return report.sections.empty() ? "" : report.sections[0].body;
}

TEST(CompareTimeline, ListsEachActionWithItsPeakCutOffAndRecovery) {
    VariantRun faults;
    faults.id = "faults/link-loss";
    faults.metrics.status = RunStatus::finished;
    faults.metrics.steady[kFormationPosition] = 0.0123;
    ActionReport down = action(0, 150, "link_down", 0.25);
    down.cut_off = {"AUV2"};
    down.cut_off_for = {150};
    ActionReport up = action(1, 300, "link_up", 0.5);
    up.watched = true;
    up.recovery = 12.34;
    faults.metrics.actions = {down, up};

    VariantRun lost;
    lost.id = "faults/vehicle-lost";
    lost.metrics.status = RunStatus::finished;
    ActionReport gone = action(0, 200, "vehicle_lost", 0.04);
    for (int k = 0; k < 10; ++k) {
        gone.cut_off.push_back("AUV" + std::to_string(10 * k + 5));
        gone.cut_off_for.push_back(600);
    }
    ActionReport back = action(1, 700, "vehicle_rejoin", NAN);
    back.watched = true;  // and never recovered
    lost.metrics.actions = {gone, back};

    VariantRun plain;  // no timeline: no table of its own
    plain.id = "paper";

    const std::string body = section_body({faults, lost, plain});
    EXPECT_NE(body.find("### `faults/link-loss` (finished; steady formation error, worst follower, "
                        "cut-off ones "
                        "included: 0.012 m)"),
              std::string::npos)
        << body;
    EXPECT_NE(body.find("| timeline[0] | 150.0 s | link_down | 0.250 m | AUV2 (150.0 s) | - |"),
              std::string::npos)
        << body;
    EXPECT_NE(body.find("| timeline[1] | 300.0 s | link_up | 0.500 m | - | 12.3 s |"),
              std::string::npos)
        << body;
    EXPECT_NE(body.find("AUV5, AUV15, AUV25, AUV35 and 6 more (600.0 s each)"), std::string::npos)
        << body;
    EXPECT_NE(body.find("| vehicle_rejoin | - | - | not by the end |"), std::string::npos) << body;
    EXPECT_EQ(body.find("`paper`"), std::string::npos) << body;
}

TEST(CompareTimeline, CutOffTimesThatDifferAreGivenEach) {
    VariantRun run;
    run.id = "faults/x";
    ActionReport a = action(0, 10, "links_down", 1.0);
    a.cut_off = {"AUV1", "AUV2"};
    a.cut_off_for = {5, 7.5};
    run.metrics.actions = {a};
    const std::string body = section_body({run});
    EXPECT_NE(body.find("| AUV1 5.0 s, AUV2 7.5 s |"), std::string::npos) << body;
}

TEST(CompareTimeline, SaysSoWhenNoRunHadATimeline) {
    VariantRun run;
    run.id = "paper";
    EXPECT_NE(section_body({run}).find("No run had a timeline."), std::string::npos);
}

}  // namespace
}  // namespace shoal
