// The `shoal` command line, run as a real process: exit codes (0 ok, 2 refused mission,
// 3 diverged), the report, and the files `run --out` writes.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_shoal.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using shoal::quote;
using shoal::read_text;
using shoal::Result;
using shoal::TempDir;

namespace fs = std::filesystem;
using nlohmann::json;

std::string mission_path(const std::string& name) {
    return std::string(SHOAL_SOURCE_DIR) + "/missions/" + name + ".json";
}

bool contains(const std::string& text, const std::string& what) {
    return text.find(what) != std::string::npos;
}

std::vector<std::string> split(const std::string& line, char sep) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream in(line);
    while (std::getline(in, field, sep)) fields.push_back(field);
    if (!line.empty() && line.back() == sep) fields.emplace_back();
    return fields;
}

TEST(Cli, ValidateAcceptsThePaperMission) {
    TempDir dir("shoal-cli");
    const Result r = shoal::run_shoal(dir, "validate " + quote(mission_path("paper")));
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_TRUE(contains(r.out, "valid")) << r.out;
}

TEST(Cli, ValidateRefusesAnUnknownKeyNamingItsPath) {
    TempDir dir("shoal-cli");
    json j;
    std::ifstream(mission_path("paper")) >> j;
    j["controller"]["kappa_typo"] = 1.0;
    const fs::path file = dir.path() / "typo.json";
    std::ofstream(file) << j.dump(2) << '\n';

    const Result r = shoal::run_shoal(dir, "validate " + quote(file.string()));
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_TRUE(contains(r.err, "controller.kappa_typo")) << r.err;
    EXPECT_TRUE(contains(r.err, "unknown key")) << r.err;

    // `run` refuses the same mission the same way.
    const Result run = shoal::run_shoal(dir, "run " + quote(file.string()));
    EXPECT_EQ(run.exit_code, 2) << run.out << run.err;
    EXPECT_TRUE(contains(run.err, "controller.kappa_typo")) << run.err;
}

TEST(Cli, LiteralMissionExitsDivergedQuickly) {
    TempDir dir("shoal-cli");
    const auto start = std::chrono::steady_clock::now();
    const Result r = shoal::run_shoal(dir, "run " + quote(mission_path("paper-literal")));
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(r.exit_code, 3) << r.out << r.err;  // diverged: distinct from 0, 1 and 2
    EXPECT_TRUE(contains(r.out, "diverged")) << r.out;
    EXPECT_TRUE(contains(r.out, "AUV")) << r.out;  // names the vehicle
    EXPECT_LT(wall, 30.0);                         // it stops at the divergence, it does not run on
}

TEST(Cli, RunWritesMetricsAndTimeseries) {
    TempDir dir("shoal-cli");
    const fs::path out = dir.path() / "out";
    const Result r = shoal::run_shoal(
        dir, "run " + quote(mission_path("paper")) + " --t-end 20 --out " + quote(out.string()));
    ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_TRUE(contains(r.out, "finished")) << r.out;

    // metrics.json
    ASSERT_TRUE(fs::exists(out / "metrics.json"));
    const json m = json::parse(read_text(out / "metrics.json"));
    EXPECT_EQ(m.at("status"), "finished");
    EXPECT_NEAR(m.at("t_end").get<double>(), 20.0, 1e-9);
    ASSERT_TRUE(m.at("followers").is_array());
    ASSERT_EQ(m.at("followers").size(), 5u);
    std::vector<long> events;
    for (const auto& f : m.at("followers")) {
        ASSERT_TRUE(f.contains("events")) << f.dump();
        ASSERT_TRUE(f.at("events").is_number_integer()) << f.dump();
        EXPECT_GE(f.at("events").get<long>(), 1);
        EXPECT_EQ(f.at("samples").get<long>(), 40);
        events.push_back(f.at("events").get<long>());
    }

    // timeseries.csv: one row per sample. Samples are taken at steps 0, 50, ..., 1950
    // (t = 0 .. 19.5): the run ends when step reaches t_end / h = 2000, which is not executed,
    // so t = 20 is not sampled: 20 / 0.5 = 40 rows.
    ASSERT_TRUE(fs::exists(out / "timeseries.csv"));
    std::ifstream csv(out / "timeseries.csv");
    std::string line;
    ASSERT_TRUE(std::getline(csv, line));
    const std::vector<std::string> header = split(line, ',');
    ASSERT_FALSE(header.empty());
    EXPECT_EQ(header.front(), "t");
    auto column = [&](const std::string& name) {
        for (std::size_t c = 0; c < header.size(); ++c) {
            if (header[c] == name) return static_cast<long>(c);
        }
        return -1L;
    };
    for (const char* name :
         {"p0_x", "v0_psi", "AUV1_eta_x", "AUV1_d_hat_x", "AUV1_p_hat_z", "AUV1_U_theta",
          "AUV3_e1_z", "AUV5_s_psi", "AUV5_event", "AUV2_current_x"}) {
        EXPECT_GE(column(name), 0) << "no column " << name << " in: " << line;
    }
    // t, leader p0 and v0 (5 each), per follower 12 blocks of 5 (the current's among them)
    // plus the event flag.
    EXPECT_EQ(header.size(), 1u + 10u + 5u * (12u * 5u + 1u));

    std::vector<long> event_sum(5, 0);
    long rows = 0;
    while (std::getline(csv, line)) {
        if (line.empty()) continue;
        const std::vector<std::string> fields = split(line, ',');
        ASSERT_EQ(fields.size(), header.size()) << "row " << rows;
        EXPECT_NEAR(std::stod(fields[0]), 0.5 * double(rows), 1e-9) << "row " << rows;
        for (int i = 0; i < 5; ++i) {
            const long c = column("AUV" + std::to_string(i + 1) + "_event");
            ASSERT_GE(c, 0);
            event_sum[i] += std::stol(fields[c]);
        }
        ++rows;
    }
    EXPECT_EQ(rows, 40);
    // The event flags in the time series add up to the event counts in metrics.json.
    for (int i = 0; i < 5; ++i) EXPECT_EQ(event_sum[i], events[i]) << "AUV" << i + 1;
}

TEST(Cli, BoundsPrintsTheoremOneBound) {
    TempDir dir("shoal-cli");
    const Result r = shoal::run_shoal(dir, "bounds " + quote(mission_path("paper")));
    EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
    EXPECT_TRUE(contains(r.out, "T_d")) << r.out;
    EXPECT_TRUE(contains(r.out, "29.9")) << r.out;
    EXPECT_TRUE(contains(r.out, "T_e")) << r.out;
    EXPECT_TRUE(contains(r.out, "T_s")) << r.out;
}

TEST(Cli, ServeRefusesARealTimeFactorOutOfRange) {
    TempDir dir("shoal-cli");
    // Under `timeout`: a server that took the value would run until killed (exit 124), not hang the
    // test.
    const Result r =
        shoal::run_shoal(dir, "serve " + quote(mission_path("paper")) + " --port 0 --rtf 5000", 10);
    EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
    EXPECT_TRUE(contains(r.err, "rtf")) << r.err;
    EXPECT_TRUE(contains(r.err, "[0.1, 1000]")) << r.err;
    EXPECT_TRUE(contains(r.err, "5000")) << r.err;
    EXPECT_FALSE(contains(r.out, "listening")) << r.out;
}

TEST(Cli, RunOnAMissingFileExitsTwoNamingIt) {
    TempDir dir("shoal-cli");
    const fs::path missing = dir.path() / "no-such-mission.json";
    const Result r = shoal::run_shoal(dir, "run " + quote(missing.string()));
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_TRUE(contains(r.err, missing.string())) << r.err;
}

}  // namespace
