// Sweep specs: expansion (grid order, samplers reproducible and stratified), merge patches, rows,
// and refusals that name the axis, the point and the JSON path. The byte-for-byte
// determinism over jobs, shards and MPI ranks and the resume after kill -9 run the real binary
// (tests/scripts/sweep-determinism.sh, CTest sweep_determinism).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "sim/engine/leader.hpp"
#include "study/sweep_cluster.hpp"
#include "study/sweep_journal.hpp"
#include "study/sweep_progress.hpp"
#include "study/sweep_row.hpp"
#include "study/sweep_run.hpp"
#include "study/sweep_spec.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace shoal;

const std::string kSpecFile =
    SHOAL_SOURCE_DIR "/missions/sweeps/inline.json";  // base resolves next to it

json spec_with(json axes, json extra = json::object()) {
    json j = {{"base", "../paper.json"}, {"t_end", 20.0}, {"axes", std::move(axes)}};
    j.update(extra);
    return j;
}

std::string sweep_refusal(const json& j) {
    try {
        const SweepSpec s = sweep_spec_from_json(j, kSpecFile);
        for (const auto& p : expand_points(s)) point_mission(s, p);
    } catch (const SweepError& e) {
        return e.what();
    }
    return "";
}

TEST(SweepSpec, GridVariesTheFirstAxisSlowestAndPatchesOnlyWhatItSets) {
    const SweepSpec s =
        sweep_spec_from_json(spec_with({{{"path", "trigger.kappa4"}, {"values", {0.1, 0.2}}},
                                        {{"path", "trigger.kappa5"}, {"values", {0.1, 0.2, 0.3}}}}),
                             kSpecFile);
    const auto points = expand_points(s);
    ASSERT_EQ(points.size(), 6u);
    EXPECT_EQ(points[1].values[0], 0.1);
    EXPECT_EQ(points[1].values[1], 0.2);
    EXPECT_EQ(points[3].values[0], 0.2);
    EXPECT_EQ(points[5].values[1], 0.3);
    // kappa5 = 0.2 is the base's own value: the patch leaves it out.
    EXPECT_EQ(points[4].patch, json::parse(R"({"time":{"end":20.0},"trigger":{"kappa4":0.2}})"));
    const Mission m = point_mission(s, points[4]);
    EXPECT_EQ(m.trigger.kappa4, 0.2);
    EXPECT_EQ(m.time.end, 20.0);
}

TEST(SweepSpec, ArrayElementsTemplatesAndIntegerRanges) {
    const SweepSpec s = sweep_spec_from_json(
        spec_with({{{"name", "x0"}, {"path", "vehicles.followers[1].eta[0]"}, {"values", {100.0}}},
                   {{"name", "c"}, {"logspace", {{"from", 1.0}, {"to", 4.0}, {"count", 3}}}},
                   {{"path", "seed"}, {"range", {{"from", 3}, {"to", 7}, {"step", 2}}}}},
                  {{"set", {{"channel.delay.expression", "{c} + 0.5*sin(0.1*pi*t)"}}}}),
        kSpecFile);
    const auto points = expand_points(s);
    ASSERT_EQ(points.size(), 9u);
    EXPECT_EQ(s.axes[2].name, "seed");
    EXPECT_EQ(points[2].values[2], 7);
    EXPECT_NEAR(points[3].values[1].get<double>(), 2.0, 1e-12);  // geometric middle of 1 and 4
    EXPECT_EQ(points[6].values[1], 4.0);                         // the interval's end exactly
    const Mission m = point_mission(s, points[0]);
    EXPECT_EQ(m.channel.delay.expression, "1.0 + 0.5*sin(0.1*pi*t)");
    EXPECT_EQ(m.seed, 3u);
    EXPECT_EQ(m.vehicles.followers[1].eta[0], 100.0);
    EXPECT_EQ(m.vehicles.followers[0].eta[0], 60.0);  // the rest of the array is the base's
}

TEST(SweepSpec, RandomAndLatinHypercubeAreSeededAndLatinHypercubeIsStratified) {
    auto make = [](const char* kind, int seed) {
        return sweep_spec_from_json(
            spec_with({{{"path", "trigger.kappa4"},
                        {"linspace", {{"from", 0.0}, {"to", 1.0}, {"count", 2}}}},
                       {{"path", "seed"}, {"range", {{"from", 1}, {"to", 1000}}}}},
                      {{"sampler", {{"kind", kind}, {"count", 50}, {"seed", seed}}}}),
            kSpecFile);
    };
    for (const char* kind : {"random", "latin-hypercube"}) {
        const auto a = expand_points(make(kind, 5)), b = expand_points(make(kind, 5)),
                   c = expand_points(make(kind, 6));
        ASSERT_EQ(a.size(), 50u);
        for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].values, b[k].values) << kind;
        EXPECT_NE(a[0].values, c[0].values) << kind;
    }
    // One point in each of the 50 strata of [0, 1) on every axis.
    std::set<int> strata;
    for (const auto& p : expand_points(make("latin-hypercube", 5))) {
        const double x = p.values[0].get<double>();
        ASSERT_GE(x, 0.0);
        ASSERT_LT(x, 1.0);
        strata.insert(static_cast<int>(x * 50));
    }
    EXPECT_EQ(strata.size(), 50u);
}

TEST(SweepSpec, ScatterAxisStartsEveryFollowerNearItsSlotDrawnFromItsSeed) {
    const SweepSpec s =
        sweep_spec_from_json(spec_with({{{"name", "scatter"},
                                         {"scatter", {{"position", 3.0}, {"angle", 0.1}}},
                                         {"values", {1, 1, 2}}}}),
                             kSpecFile);
    const auto points = expand_points(s);
    const Mission a = point_mission(s, points[0]), b = point_mission(s, points[1]),
                  c = point_mission(s, points[2]);
    const Vec5 p0 = leader_state(a.leader, 0.0).p;
    for (std::size_t i = 0; i < a.vehicles.followers.size(); ++i) {
        const auto& f = a.vehicles.followers[i];
        for (int k = 0; k < 5; ++k) {
            EXPECT_LE(std::abs(f.eta[k] - p0[k] - f.offset[k]), k < 3 ? 3.0 : 0.1)
                << f.name << " " << k;
            EXPECT_EQ(f.eta[k], b.vehicles.followers[i].eta[k]);  // same seed, same start
        }
        EXPECT_NE(f.eta[0], c.vehicles.followers[i].eta[0]);
    }
    EXPECT_NE(
        sweep_refusal(
            spec_with({{{"path", "seed"}, {"scatter", {{"position", 1.0}}}, {"values", {1}}}}))
            .find("takes no path"),
        std::string::npos);
}

TEST(SweepSpec, RefusesAnUnknownPathNamingTheAxisAndThePath) {
    const std::string e =
        sweep_refusal(spec_with({{{"path", "trigger.kapa4"}, {"values", {0.1}}}}));
    EXPECT_NE(e.find("axes[0].path"), std::string::npos) << e;
    EXPECT_NE(e.find("'trigger.kapa4' is not a field"), std::string::npos) << e;
}

TEST(SweepSpec, RefusesAnOutOfRangeValueNamingAxisPointAndPath) {
    const std::string e =
        sweep_refusal(spec_with({{{"path", "trigger.kappa4"}, {"values", {0.1}}},
                                 {{"path", "trigger.kappa5"}, {"values", {0.2, -1.0}}}}));
    EXPECT_NE(e.find("point 1 (kappa4 = 0.1, kappa5 = -1.0)"), std::string::npos) << e;
    EXPECT_NE(e.find("axis kappa5, trigger.kappa5: "), std::string::npos) << e;
}

TEST(SweepSpec, RefusesEmptyAxes) {
    EXPECT_NE(sweep_refusal(spec_with({{{"path", "seed"}, {"values", json::array()}}}))
                  .find("axes[0].values: an empty axis"),
              std::string::npos);
    EXPECT_NE(sweep_refusal(spec_with({{{"path", "seed"}, {"range", {{"from", 5}, {"to", 4}}}}}))
                  .find("an empty axis"),
              std::string::npos);
    EXPECT_NE(sweep_refusal(spec_with({{{"path", "trigger.kappa5"},
                                        {"linspace", {{"from", 0.1}, {"to", 0.2}, {"count", 0}}}}}))
                  .find("axes[0].linspace.count: an empty axis"),
              std::string::npos);
    EXPECT_NE(sweep_refusal(spec_with(json::array())).find("axes: missing or empty"),
              std::string::npos);
}

TEST(SweepSpec, RefusesMalformedSpecs) {
    EXPECT_NE(
        sweep_refusal(
            spec_with({{{"path", "seed"}, {"values", {1}}, {"range", {{"from", 1}, {"to", 2}}}}}))
            .find("exactly one of"),
        std::string::npos);
    EXPECT_NE(sweep_refusal(spec_with({{{"path", "seed"}, {"values", {1}}}}, {{"samplr", "grid"}}))
                  .find("spec.samplr: unknown key"),
              std::string::npos);
    EXPECT_NE(sweep_refusal(spec_with({{{"path", "seed"}, {"values", {1}}}},
                                      {{"sampler", {{"kind", "sobol"}, {"count", 4}}}}))
                  .find("sampler.kind: 'sobol'"),
              std::string::npos);
    EXPECT_NE(sweep_refusal(spec_with({{{"name", "c"}, {"values", {1}}}}))
                  .find("no \"set\" template uses it"),
              std::string::npos);
    EXPECT_NE(sweep_refusal(spec_with({{{"path", "seed"}, {"values", {1}}}},
                                      {{"set", {{"channel.delay.expression", "{d}"}}}}))
                  .find("{d} names no axis"),
              std::string::npos);
    EXPECT_NE(sweep_refusal(spec_with({{{"name", "status"}, {"path", "seed"}, {"values", {1}}}}))
                  .find("runs.csv column"),
              std::string::npos);
    EXPECT_NE(
        sweep_refusal(json{{"axes", {{{"path", "seed"}, {"values", {1}}}}}}).find("base: missing"),
        std::string::npos);
}

TEST(SweepSpec, InvalidPointsBecomeRowsWhenTheSpecSaysRecord) {
    const SweepSpec s = sweep_spec_from_json(
        spec_with({{{"path", "trigger.kappa5"}, {"values", {-1.0}}}}, {{"invalid", "record"}}),
        kSpecFile);
    const auto points = expand_points(s);
    PointOutcome invalid;
    invalid.invalid_reason = "point 0: kappa5: must be >= 0, really";
    const auto cells = split_csv_row(format_row(s, points[0], invalid));
    const auto names = split_csv_row(row_header(s));
    ASSERT_EQ(cells.size(), names.size());
    EXPECT_EQ(cells[3], "invalid");
    EXPECT_EQ(names[3], "status");
    EXPECT_EQ(cells[4], invalid.invalid_reason);  // quoted for its comma, read back whole
}

TEST(SweepRow, ARunsRowHoldsItsMetricsInShortestForm) {
    const SweepSpec s = sweep_spec_from_json(
        spec_with({{{"path", "trigger.holds"}, {"values", {"control"}}}}), kSpecFile);
    const auto points = expand_points(s);
    const Mission m = point_mission(s, points[0]);
    PointOutcome o;
    o.mission = &m;
    o.result = run_mission(m);
    ASSERT_EQ(o.result.metrics.status,
              RunStatus::diverged);  // the article's hold (docs/scenario.md section 9)
    const auto names = split_csv_row(row_header(s));
    const auto cells = split_csv_row(format_row(s, points[0], o));
    ASSERT_EQ(cells.size(), names.size());
    auto cell = [&](const std::string& name) {
        for (std::size_t k = 0; k < names.size(); ++k) {
            if (names[k] == name) return cells[k];
        }
        ADD_FAILURE() << "no column " << name;
        return std::string();
    };
    EXPECT_EQ(cell("status"), "diverged");
    EXPECT_EQ(std::stod(cell("diverged_t")), o.result.divergence.time);
    EXPECT_FALSE(cell("diverged_quantity").empty());
    EXPECT_EQ(cell("seed"), "1");
    EXPECT_EQ(std::stod(cell("t_end")), o.result.metrics.t_end);  // round-trips exactly
    // The closest approach up to the divergence: the engine's figure, its pair and its time.
    const RunMetrics& r = o.result.metrics;
    ASSERT_TRUE(r.min_separation.found());
    EXPECT_EQ(std::stod(cell("min_separation")), r.min_separation.distance);
    EXPECT_GT(r.min_separation.distance, 0.0);
    EXPECT_EQ(cell("min_separation_pair"), r.min_separation_a + " " + r.min_separation_b);
    EXPECT_EQ(std::stod(cell("min_separation_t")), r.min_separation.time);
    EXPECT_LE(r.min_separation.time, r.t_end);
}

TEST(SweepJournal, ATornLastLineIsIgnoredAndTheRunRedone) {
    const fs::path dir =
        fs::temp_directory_path() / ("shoal-journal-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    {
        JournalWriter w(dir, "main");
        w.append({0, "0,a,b", 0.5});
        w.append({1, "1,c,d", 0.25});
    }
    {
        std::ofstream torn(dir / "journal" / "main.0.log", std::ios::app);
        torn << "2,e,f\t0.1";  // killed in the middle of a line
    }
    {
        std::ofstream damaged(dir / "journal" / "main.9.log");
        damaged << "3,g,h\t0.1\t0000000000000000\n";  // whole line, wrong checksum
    }
    const auto rows = read_journals(dir);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows.at(1).row, "1,c,d");
    EXPECT_EQ(rows.at(1).wall_seconds, 0.25);
    JournalWriter again(dir, "main");  // a resumed sweep writes a new file, never after a torn line
    again.append({2, "2,e,f", 0.1});
    EXPECT_EQ(read_journals(dir).size(), 3u);
    EXPECT_TRUE(fs::exists(dir / "journal" / "main.1.log"));
    fs::remove_all(dir);
}

// What a spec may ask is bounded before anything is expanded or started: 10^7 seeds would hold
// about 10 GB of points, --jobs 5000 as many threads.
TEST(SweepLimits, PointsAndJobsAreBoundedBeforeAnythingRuns) {
    EXPECT_NE(
        sweep_refusal(spec_with({{{"path", "seed"}, {"range", {{"from", 1}, {"to", 10000000}}}}}))
            .find("more than 100000 values"),
        std::string::npos);
    EXPECT_NE(
        sweep_refusal(spec_with({{{"path", "seed"}, {"range", {{"from", 1}, {"to", 1000}}}},
                                 {{"path", "trigger.kappa4"},
                                  {"linspace", {{"from", 0.1}, {"to", 0.2}, {"count", 1000}}}}}))
            .find("more than 100000 points"),
        std::string::npos);
    const SweepSpec s = sweep_spec_from_json(
        spec_with({{{"path", "trigger.kappa4"}, {"values", {0.1}}}}), kSpecFile);
    SweepOptions o;
    o.out_dir = (fs::temp_directory_path() / ("shoal-jobs-" + std::to_string(::getpid()))).string();
    o.jobs = 5000;
    o.progress = false;
    LocalCluster cluster;
    try {
        run_sweep(s, o, cluster);
        ADD_FAILURE() << "--jobs 5000 was accepted";
    } catch (const SweepError& e) {
        EXPECT_NE(std::string(e.what()).find("at most 256"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(o.out_dir)) << "nothing is written for a refused sweep";
}

// A damaged sweep folder is named, with the line and what to do, instead of a parser's word.
TEST(SweepLimits, ADamagedManifestOrTableNamesItsFileAndLine) {
    const SweepSpec s = sweep_spec_from_json(
        spec_with({{{"path", "trigger.kappa4"}, {"values", {0.1, 0.2}}}}, {{"t_end", 1.0}}),
        kSpecFile);
    const fs::path dir =
        fs::temp_directory_path() / ("shoal-damaged-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const auto sweep = [&](const fs::path& out, bool resume) {
        SweepOptions o;
        o.out_dir = out.string();
        o.progress = false;
        o.resume = resume;
        LocalCluster cluster;
        return run_sweep(s, o, cluster);
    };
    const auto refusal_of = [](const auto& f) -> std::string {
        try {
            f();
        } catch (const SweepError& e) {
            return e.what();
        }
        return "";
    };
    ASSERT_EQ(sweep(dir / "a", false).finished, 2);
    const std::string manifest = (dir / "a" / "sweep.json").string();
    fs::resize_file(manifest, fs::file_size(manifest) / 2);
    const std::string resumed = refusal_of([&] { sweep(dir / "a", true); });
    EXPECT_NE(resumed.find(manifest + ": not a whole sweep manifest"), std::string::npos)
        << resumed;
    EXPECT_NE(resumed.find("run it again into a new folder"), std::string::npos) << resumed;

    ASSERT_EQ(sweep(dir / "b", false).finished, 2);
    SweepOptions merged;
    merged.progress = false;
    merged.out_dir = (dir / "merged-blank").string();
    { std::ofstream(dir / "b" / "runs.csv", std::ios::app) << "\n"; }
    EXPECT_EQ(merge_sweeps({(dir / "b").string()}, merged).points, 2)
        << "a blank line is no row, and no harm";
    { std::ofstream(dir / "b" / "runs.csv", std::ios::app) << "garbage\n"; }
    merged.out_dir = (dir / "merged-garbage").string();
    const std::string garbage = refusal_of([&] { merge_sweeps({(dir / "b").string()}, merged); });
    EXPECT_NE(garbage.find((dir / "b" / "runs.csv").string() + " line 5: not a row of this sweep"),
              std::string::npos)
        << garbage;
    fs::remove_all(dir);
}

}  // namespace

namespace {

std::string progress_text(bool terminal, long total) {
    std::FILE* f = std::tmpfile();
    shoal::SweepProgress p(total, 0, terminal, f);
    for (long k = 1; k <= total; ++k) p.update(k, k / 10);
    p.finish(total, total / 10);
    std::rewind(f);
    std::string text;
    for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
    std::fclose(f);
    return text;
}

}  // namespace

// Not a terminal (a log, a batch job): a line at the first run, then one every 5 % of the points,
// the last one once.
TEST(SweepProgress, ALineEveryFivePercentOffATerminalAndABarOnOne) {
    const std::string log = progress_text(false, 200);
    EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 21);  // the first run, then every 10th
    EXPECT_NE(log.find("sweep:  50 %  100/200"), std::string::npos) << log;
    EXPECT_NE(log.find("200/200"), std::string::npos);
    EXPECT_NE(log.find("failures 20"), std::string::npos);
    const std::string bar = progress_text(true, 10);
    EXPECT_EQ(std::count(bar.begin(), bar.end(), '\n'),
              1);  // redrawn in place, one newline at the end
    EXPECT_NE(bar.find("[###############---------------]  50 %"), std::string::npos) << bar;
}
