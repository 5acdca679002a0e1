// The nine switches of docs/scenario.md section 9: a mission that names none gets the practical
// scheme and converges; "scheme": "literal" gives the article's values; a named switch wins.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "sim/live/run.hpp"
#include "sim/mission/json_path.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/scheme.hpp"
#include "tests/support/missions.hpp"
#include "tests/support/refusal.hpp"

namespace shoal {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

// A mission as a new user writes it from docs/missions.md: eight followers on a circle, a ring,
// a constant 2 s delay, started a few metres off their slots, and none of the switches.
json from_scratch() {
    return json::parse(R"({
        "name": "ring8",
        "vehicles": {"fleet": {"count": 8, "formation": {"pattern": "circle", "spacing": 10},
                               "scatter": {"position": 5, "angle": 0.2, "seed": 3}}},
        "topology": {"generator": {"pattern": "ring", "neighbours": 2},
                     "leader_links": {"every": 4}},
        "channel": {"delay": {"model": "constant", "value": 2}},
        "time": {"end": 60}})");
}

json switches_of(const Mission& m) {
    const json doc = mission_to_json(m);
    json out;
    for (const auto path : kSchemeSwitches) {
        out[std::string(path)] = doc.at(json_path_pointer(std::string(path)));
    }
    return out;
}

TEST(MissionScheme, AMissionNamingNoSwitchGetsThePracticalOnes) {
    EXPECT_EQ(switches_of(mission_from_json(from_scratch())),
              switches_of(shipped_mission("paper.json")));
}

TEST(MissionScheme, LiteralGivesTheArticlesValues) {
    json j = from_scratch();
    j["scheme"] = "literal";
    EXPECT_EQ(switches_of(mission_from_json(j)),
              switches_of(shipped_mission("paper-literal.json")));
    EXPECT_EQ(switches_of(make_paper_literal_mission()),
              switches_of(shipped_mission("paper-literal.json")));
    // The two schemes differ in every one of the nine.
    const json practical = switches_of(mission_from_json(from_scratch()));
    const json literal = switches_of(mission_from_json(j));
    for (const auto& [path, value] : practical.items()) EXPECT_NE(value, literal.at(path)) << path;
}

TEST(MissionScheme, ANamedSwitchWinsOverTheScheme) {
    json j = from_scratch();
    j["scheme"] = "literal";
    j["fxtdo"] = {{"k3", 25.0}};
    const Mission m = mission_from_json(j);
    EXPECT_EQ(m.fxtdo.k3, 25.0);
    EXPECT_EQ(m.fxtdo.input_filter_tau, 0.0);  // the literal scheme's, not named
}

TEST(MissionScheme, AnUnknownSchemeIsRefused) {
    json j = from_scratch();
    j["scheme"] = "tuned";
    expect_json_refused(j, "scheme", "\"practical\" or \"literal\"");
    j["scheme"] = 1;
    expect_json_refused(j, "scheme", "\"practical\" or \"literal\"");
}

TEST(MissionScheme, AMissionWrittenFromScratchConvergesAndItsLiteralReadingDoesNot) {
    const RunResult practical = run_mission(mission_from_json(from_scratch()), {});
    EXPECT_EQ(practical.metrics.status, RunStatus::finished);
    json j = from_scratch();
    j["scheme"] = "literal";
    const RunResult literal = run_mission(mission_from_json(j), {});
    EXPECT_EQ(literal.metrics.status, RunStatus::diverged);
    EXPECT_LT(literal.metrics.t_end, 1.0);
}

}  // namespace
}  // namespace shoal
