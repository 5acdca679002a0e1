// Every number of a mission has a physical range (sim/mission/mission_fields.hpp, docs/missions.md)
// and is refused outside it at its path; the run length is bounded, and validation evaluates the
// expressions at a bounded number of times whatever the run's length.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/engine/model.hpp"
#include "sim/live/run.hpp"
#include "sim/mission/field_lookup.hpp"
#include "sim/mission/mission_docs.hpp"
#include "sim/mission/mission_fields.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/missions.hpp"
#include "tests/support/refusal.hpp"

namespace shoal {
namespace {

using nlohmann::json;

json with(const std::string& pointer, const json& value) {
    json j = literal_mission_json();
    j[json::json_pointer(pointer)] = value;
    return j;
}

// Absurd but finite numbers are refused too.
TEST(MissionRanges, AbsurdButFiniteNumbersAreRefused) {
    json delay = literal_mission_json();
    delay["channel"]["delay"] = {{"model", "constant"}, {"value", 1e12}};
    expect_json_refused(delay, "channel.delay.value", "at most 1000 s, got 1e+12");
    expect_json_refused(with("/vehicles/followers/2/offset/0", 1e308),
                        "vehicles.followers[2].offset[0]", "in [-100000, 100000] m, rad");
    expect_json_refused(with("/vehicles/followers/0/eta/1", -1e9), "vehicles.followers[0].eta[1]",
                        "in [-1000000, 1000000]");
    expect_json_refused(with("/controller/kappa1", 1e300), "controller.kappa1", "at most 1000000");
    expect_json_refused(with("/leader/omega", 1e5), "leader.omega", "in [-10, 10] rad/s");
    expect_json_refused(with("/channel/measurement_noise_variance", 1e9),
                        "channel.measurement_noise_variance", "at most 10000");
    expect_json_refused(with("/sampling/period", 1e6), "sampling.period", "at most 100 s");
    json link = literal_mission_json();
    link["channel"]["links"] = {
        {{"to", 1}, {"from", 0}, {"delay", {{"model", "constant"}, {"value", 5e3}}}}};
    expect_json_refused(link, "channel.links[0].delay.value", "at most 1000 s");
    json weight = literal_mission_json();
    weight["topology"]["adjacency"][0][1] = 1e9;
    expect_json_refused(weight, "topology.edges[1]", "at most 1000000");
}

// The run length is bounded.
TEST(MissionRanges, RunLengthIsBounded) {
    expect_json_refused(with("/time/end", 1e308), "time.end", "at most 1000000 s");
    expect_json_refused(with("/time/end", 8e7), "time.end", "at most 1000000 s");
    json steps = literal_mission_json();
    steps["time"]["step"] = 1e-4;
    steps["sampling"]["period"] = 0.01;
    steps["time"]["end"] = 1e5;  // 1e9 steps
    expect_json_refused(steps, "time.end", "at most 1e+08 are allowed");
    EXPECT_NO_THROW(mission_from_json(with("/time/end", kMaxRunSeconds)));
}

// Validation evaluates the expressions at a bounded number of times, so that
// the longest allowed run validates as fast as a short one; a value refused at a checked time is
// named with its time.
TEST(MissionRanges, ExpressionsAreCheckedAtABoundedNumberOfTimes) {
    Mission m = make_paper_literal_mission();
    EXPECT_EQ(expression_check_times(m).size(), 1601u) << "800 s at T = 0.5 s: every sample";
    m.time.end = kMaxRunSeconds;
    const std::vector<double> times = expression_check_times(m);
    EXPECT_LE(times.size(), static_cast<std::size_t>(kExpressionChecks));
    EXPECT_EQ(times.front(), 0.0);
    EXPECT_EQ(times.back(), kMaxRunSeconds) << "the spread reaches the end";
    EXPECT_TRUE(std::is_sorted(times.begin(), times.end()));
    EXPECT_NO_THROW(validate_mission(m));

    json late = with("/time/end", kMaxRunSeconds);
    late["channel"]["delay"]["expression"] = "t < 900000 ? 2 : -1";
    expect_json_refused(late, "channel.delay.expression", "at t = ");
    json huge = literal_mission_json();
    huge["disturbance"]["dofs"]["u"][0]["expression"] = "1e12";
    expect_json_refused(huge, "disturbance.dofs.u[0].expression", "evaluates to 1e+12 at t = 0 s");
}

// The same bound at run time: an expression that leaves its range only between the times
// validation checks is accepted, and the engine ends the run where it does, reported as a
// divergence naming the input, its value and its time (not a NaN state steps later, and no
// undefined conversion of the delay to a step count).
TEST(MissionRanges, AnExpressionLeavingItsRangeBetweenCheckedTimesEndsTheRun) {
    const json practical = [] {
        std::ifstream in(std::string(SHOAL_SOURCE_DIR) + "/missions/paper.json");
        return json::parse(in);
    }();
    {
        // Validation checks sample times (10.0, 10.5); the plant's RK4 also evaluates mid-step.
        json spike = practical;
        spike["disturbance"]["dofs"]["u"][0]["expression"] =
            "10 - 2*cos(0.05*t) + sin(0.01*t) + 1e7*(abs(t - 10.005) < 1e-6)";
        const Mission m = mission_from_json(spike);
        RunOptions o;
        o.t_end = 20.0;
        const RunResult r = run_mission(m, o);
        ASSERT_EQ(r.metrics.status, RunStatus::diverged);
        EXPECT_EQ(r.divergence.quantity, "disturbance");
        EXPECT_NEAR(r.divergence.time, 10.0, 1e-9) << "the step whose midpoint is 10.005 s";
        EXPECT_GT(r.divergence.value, kDisturbanceRange.max);
        EXPECT_NE(r.divergence.describe(*make_model(m)).find("a disturbance must be"),
                  std::string::npos);
    }
    {
        // Past kExpressionChecks samples, validation spreads its checks: a sample between two
        // checked times is not evaluated, and a delay spike there passes validation.
        json longer = practical;
        longer["time"]["end"] = 4000.0;
        const Mission base = mission_from_json(longer);
        const std::vector<double> checked = expression_check_times(base);
        double spike_at = -1;
        for (double t = 1500.0; t < 4000.0; t += base.sampling.period) {
            if (!std::binary_search(checked.begin(), checked.end(), t)) {
                spike_at = t;
                break;
            }
        }
        ASSERT_GT(spike_at, 0.0) << "every sample checked: the test needs a longer run";
        longer["channel"]["delay"]["expression"] =
            "2 + sin(0.1*pi*t) + 5000*(abs(t - " + std::to_string(spike_at) + ") < 0.01)";
        const Mission m = mission_from_json(longer);
        RunOptions o;
        o.t_end = spike_at + 1.0;
        const RunResult r = run_mission(m, o);
        ASSERT_EQ(r.metrics.status, RunStatus::diverged);
        EXPECT_EQ(r.divergence.quantity, "delay");
        EXPECT_DOUBLE_EQ(r.divergence.time, spike_at);
        EXPECT_GT(r.divergence.value, kDelayRange.max);
        EXPECT_NE(r.divergence.describe(*make_model(m)).find("a delay must be"), std::string::npos);
    }
}

// The field table of docs/missions.md is generated (`shoal mission-docs`).
TEST(MissionDocs, CheckedInFieldTableIsTheGeneratedOne) {
    std::ifstream in(std::string(SHOAL_SOURCE_DIR) + "/docs/missions.md");
    std::stringstream text;
    text << in.rdbuf();
    const std::string doc = text.str();
    const std::string begin = kFieldTableBegin;
    const std::string end = kFieldTableEnd;
    const auto a = doc.find(begin), b = doc.find(end);
    ASSERT_NE(a, std::string::npos) << "docs/missions.md lacks the generated table's markers";
    ASSERT_NE(b, std::string::npos);
    EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), mission_field_table())
        << "run: build/shoal mission-docs --write docs/missions.md";
}

TEST(MissionDocs, SchemaHoldsEveryDeclaredField) {
    const json schema = mission_schema();
    const json& p = schema["properties"];
    EXPECT_EQ(p["time"]["properties"]["end"]["maximum"], kMaxRunSeconds);
    EXPECT_EQ(p["time"]["properties"]["end"]["exclusiveMinimum"], true);
    EXPECT_EQ(p["controller"]["properties"]["coupling"]["enum"], json({"paper", "local"}));
    EXPECT_TRUE(p["vehicles"]["properties"].contains("fleet"));
    EXPECT_TRUE(p["topology"]["properties"].contains("generator"));
    EXPECT_FALSE(schema["additionalProperties"].get<bool>());
    // Every key the writer writes is in the schema.
    const json doc = mission_to_json(make_paper_literal_mission());
    for (auto it = doc.begin(); it != doc.end(); ++it) {
        EXPECT_TRUE(p.contains(it.key())) << it.key();
        if (!it->is_object()) continue;
        for (auto f = it->begin(); f != it->end(); ++f) {
            EXPECT_TRUE(p[it.key()]["properties"].contains(f.key())) << it.key() << "." << f.key();
        }
    }
}

}  // namespace
}  // namespace shoal

namespace shoal {
namespace {

// An editor finds a field by its JSON path and takes the declared range, so the console's gains
// panel and validation cannot disagree (the panel once let time.end reach 1e7, past
// kMaxRunSeconds).
TEST(FieldLookup, APathGivesTheDeclarationAndTheMember) {
    Mission m;
    const auto end = find_field(m, "time.end");
    ASSERT_TRUE(end.has_value());
    ASSERT_NE(end->number, nullptr);
    EXPECT_EQ(end->number, &m.time.end);
    EXPECT_EQ(end->info.range.max, kMaxRunSeconds);
    const auto bandwidth = find_field(m, "do.bandwidth");
    ASSERT_TRUE(bandwidth && bandwidth->number);
    EXPECT_EQ(bandwidth->number, &m.linear_do.bandwidth);
    const auto cap = find_field(m, "controller.power_cap");
    ASSERT_TRUE(cap && cap->optional);
    EXPECT_EQ(cap->optional, &m.controller.power_cap);
    const Mission& constant = m;
    const auto average = find_field(constant, "sampling.average");
    ASSERT_TRUE(average && average->flag);
    EXPECT_EQ(average->flag, &m.sampling.average);
    EXPECT_FALSE(find_field(m, "time.nothing").has_value());
    EXPECT_FALSE(find_field(m, "vehicles.count").has_value()) << "not a plain section";
    EXPECT_FALSE(find_field(m, "time").has_value());
}

}  // namespace
}  // namespace shoal
