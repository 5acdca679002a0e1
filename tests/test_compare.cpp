// `shoal compare` end to end: the real binary runs every shipped variant and draws the figures;
// the test checks the report holds every file it promises and that the runs show the physics
// the comparisons rest on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "study/compare.hpp"
#include "study/process.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One compare run (about 35 s of CPU) shared by every test of this file. Under CTest,
// where each test is a process of its own, the fixture test compare_report writes it once and
// names it in SHOAL_COMPARE_REPORT (CMakeLists.txt), its exit status being that test's verdict;
// run directly, the suite makes its own in a temporary folder.
class CompareReport : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        if (const char* shared = std::getenv("SHOAL_COMPARE_REPORT")) {
            out_ = new fs::path(shared);
            owned_ = false;
            exit_code_ = fs::exists(*out_) ? 0 : -1;
        } else {
            out_ = new fs::path(fs::temp_directory_path() /
                                ("shoal-compare-" + std::to_string(::getpid())));
            owned_ = true;
            fs::remove_all(*out_);
            const std::string cmd = std::string(SHOAL_BINARY) + " compare --out '" +
                                    out_->string() + "' > '" + out_->string() + ".log' 2>&1";
            exit_code_ = std::system(cmd.c_str());
        }
        std::ifstream in(*out_ / "summary.json");
        if (in) summary_ = new json(json::parse(in));
    }
    static void TearDownTestSuite() {
        if (owned_) {
            fs::remove_all(*out_);
            fs::remove(out_->string() + ".log");
        }
        delete out_;
        delete summary_;
    }
    static const json& summary() {
        EXPECT_NE(summary_, nullptr) << "compare wrote no summary.json";
        static const json empty = json::object();
        return summary_ ? *summary_ : empty;
    }
    static const json& run(const std::string& id) {
        const json& s = summary();
        EXPECT_TRUE(s.contains(id)) << id << " was not run";
        static const json empty = json::object();
        return s.contains(id) ? s.at(id) : empty;
    }
    static std::string read(const fs::path& p) {
        std::ifstream in(p);
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    static fs::path* out_;
    static bool owned_;  // made by this process, removed at the end
    static json* summary_;
    static int exit_code_;
};
fs::path* CompareReport::out_ = nullptr;
bool CompareReport::owned_ = false;
json* CompareReport::summary_ = nullptr;
int CompareReport::exit_code_ = -1;

// Mean of |d^ - d|inf over AUV1's samples with t in [t0, t1), read from the run's time series.
double mean_estimation_error(const fs::path& csv, double t0, double t1) {
    std::ifstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string cell; std::getline(hs, cell, ',');) header.push_back(cell);
    auto index = [&](const std::string& name) {
        for (std::size_t k = 0; k < header.size(); ++k) {
            if (header[k] == name) return k;
        }
        ADD_FAILURE() << "no column " << name;
        return std::size_t{0};
    };
    std::vector<std::size_t> d, d_hat;
    for (const char* a : {"x", "y", "z", "theta", "psi"}) {
        d.push_back(index(std::string("AUV1_d_") + a));
        d_hat.push_back(index(std::string("AUV1_d_hat_") + a));
    }
    double sum = 0;
    long count = 0;
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::stringstream rs(line);
        for (std::string cell; std::getline(rs, cell, ',');)
            row.push_back(std::strtod(cell.c_str(), nullptr));
        if (row[0] < t0 || row[0] >= t1 || std::isnan(row[d[0]])) continue;
        double worst = 0;
        for (std::size_t k = 0; k < d.size(); ++k)
            worst = std::max(worst, std::abs(row[d_hat[k]] - row[d[k]]));
        sum += worst;
        ++count;
    }
    return count ? sum / double(count) : NAN;
}

}  // namespace

TEST_F(CompareReport, ExitsCleanlyAndWritesEveryPromisedFile) {
    EXPECT_EQ(exit_code_, 0) << (owned_ ? read(out_->string() + ".log")
                                        : "no report in " + out_->string());
    std::vector<std::string> promised = shoal::figure_files();
    for (const char* t :
         {"table3_events", "table4_topology_b_noise", "observers", "leader_observer",
          "formation_settling", "tradeoff", "compensation", "ablation", "literal", "timeline"}) {
        promised.push_back(std::string("tables/") + t + ".md");
    }
    promised.push_back("report.md");
    promised.push_back("summary.json");
    for (const auto& f : promised) {
        const fs::path p = *out_ / f;
        ASSERT_TRUE(fs::exists(p)) << f;
        EXPECT_GT(fs::file_size(p), 200u) << f << " is nearly empty";
        if (p.extension() == ".png") {
            std::ifstream png(p, std::ios::binary);
            char magic[8] = {};
            png.read(magic, 8);
            EXPECT_EQ(std::string(magic + 1, 3), "PNG") << f;
        }
    }
    // Every shipped variant has its metrics; the report links each table and figure.
    const std::string report = read(*out_ / "report.md");
    for (const auto& v : shoal::find_variants(SHOAL_SOURCE_DIR "/missions")) {
        EXPECT_TRUE(fs::exists(*out_ / "runs" / v.id / "metrics.json")) << v.id;
        EXPECT_NE(report.find("`" + v.id + "`"), std::string::npos)
            << v.id << " missing from report.md";
    }
    for (const auto& f : promised) {
        if (f != "report.md" && f != "summary.json") {
            EXPECT_NE(report.find(f), std::string::npos) << f << " not linked from report.md";
        }
    }
}

TEST_F(CompareReport, EveryComparisonVariantRunsToTheEnd) {
    for (const auto& [id, m] : summary().items()) {
        if (id == "paper-literal" || id.rfind("ablation/", 0) == 0)
            continue;  // meant to show failures
        EXPECT_EQ(m.at("status"), "finished") << id << ": " << m.at("divergence");
    }
    EXPECT_EQ(run("paper-literal").at("status"), "diverged");
}

TEST_F(CompareReport, EachObserversEstimationErrorShrinks) {
    for (const char* id : {"paper", "variants/paper-do", "variants/paper-eso"}) {
        const fs::path csv = *out_ / "runs" / id / "timeseries.csv";
        const double early = mean_estimation_error(csv, 0.0, 5.0);
        const double late = mean_estimation_error(csv, 300.0, 400.0);
        EXPECT_LT(late, 0.2 * early) << id << ": early " << early << ", late " << late;
        EXPECT_LT(late, 0.1) << id;
    }
}

TEST_F(CompareReport, TimeTriggeredHasOneEventPerSample) {
    for (const auto& f : run("variants/paper-time-triggered").at("followers")) {
        EXPECT_EQ(f.at("events"), f.at("samples")) << f.at("name");
        EXPECT_EQ(f.at("samples").get<long>(), 1600);
    }
}

// docs/scenario.md section 9: each practical switch turned back shows its own failure (a
// divergence, or a clearly worse error or saving); the last three switches matter on topology B
// with noise.
TEST_F(CompareReport, AblationShowsWhatEverySwitchIsFor) {
    auto worse = [](const json& m, const json& base) {
        if (m.at("status") == "diverged") return true;
        for (const char* q : {"formation_position", "disturbance", "leader_position"}) {
            const double x = m.at("steady").at(q).get<double>(),
                         y = base.at("steady").at(q).get<double>();
            if (x > 2.0 * y && x - y > 1e-3) return true;
        }
        double saving = 0, base_saving = 0;
        for (const auto& f : m.at("followers")) saving += f.at("saving_rate").get<double>();
        for (const auto& f : base.at("followers")) base_saving += f.at("saving_rate").get<double>();
        if (saving < base_saving - 0.5) return true;  // 10 points per follower on average
        const json& ts = m.at("settling").at("formation_position");
        const json& tb = base.at("settling").at("formation_position");
        return ts.is_string() || (tb.is_number() && ts.get<double>() > tb.get<double>() + 5.0);
    };
    const json& a = run("paper");
    const json& b = run("paper-topology-b-noise");
    for (const char* s : {"holds-control", "coupling-paper", "compensation-none", "no-power-cap",
                          "initial-zero", "k3-13", "gamma-1"}) {
        EXPECT_TRUE(worse(run(std::string("ablation/paper-") + s), a)) << s;
    }
    for (const char* s : {"gamma-1", "no-input-filter", "no-average"}) {
        EXPECT_TRUE(worse(run(std::string("ablation/b-noise-") + s), b)) << s;
    }
    // The first three of section 9's failure modes diverge outright, as docs/scenario.md predicts.
    for (const char* s : {"holds-control", "coupling-paper", "no-power-cap"}) {
        EXPECT_EQ(run(std::string("ablation/paper-") + s).at("status"), "diverged") << s;
    }
}

TEST_F(CompareReport, ReportGivesAVerdictPerClaim) {
    const std::string report = read(*out_ / "report.md");
    EXPECT_NE(report.find("## Verdicts, claim by claim"), std::string::npos);
    for (const char* claim : {"Table 3", "Table 4", "Theorem 1", "Theorem 2", "Theorem 3",
                              "Fig. 14", "FSMC", "DO and ESO", "scheme as printed"}) {
        EXPECT_NE(report.find(claim), std::string::npos) << claim;
    }
    // The literal scheme's failure is stated, not hidden.
    EXPECT_NE(report.find("**does not reproduce** | diverged at t ="), std::string::npos);
}

// The scenario missions' timeline section: the link restored at 300 s in link-loss has a
// recovery, the ten followers vehicle-lost loses are cut off to the end, and lawnmower-8's
// formation changes at its turns are listed with their peaks (docs/missions.md, "Timeline").
TEST_F(CompareReport, TimelineSectionGivesEachFaultsRecoveryAndEachTurnsPeak) {
    const std::string report = read(*out_ / "report.md");
    for (const char* id : {"faults/link-loss", "faults/vehicle-lost", "survey/lawnmower-8"})
        EXPECT_NE(report.find(std::string("### `") + id + "`"), std::string::npos) << id;
    const json& restored = run("faults/link-loss").at("actions").at(1);
    EXPECT_EQ(restored.at("action"), "link_up");
    ASSERT_TRUE(restored.at("recovery").is_number()) << restored.dump();
    // AUV2 kept hearing the leader through AUV1 and AUV4: the formation was never far off, so
    // it is back within 0.2 m well before the run's end.
    EXPECT_LT(restored.at("recovery").get<double>(), 200.0);
    const json& lost = run("faults/vehicle-lost").at("actions").at(0);
    ASSERT_EQ(lost.at("cut_off").size(), 10u);
    EXPECT_NEAR(lost.at("cut_off").at(0).at("seconds").get<double>(), 600.0, 1e-6);
    EXPECT_NE(report.find("and 6 more (600.0 s each)"), std::string::npos);
    const json& turns = run("survey/lawnmower-8").at("actions");
    ASSERT_EQ(turns.size(), 10u) << "a line for each of the five turns and the wedge after it";
    for (const auto& a : turns) {
        EXPECT_EQ(a.at("action"), "formation");
        // A blended change keeps every follower within metres of its moving slot; a step of
        // 45 m would not.
        EXPECT_LT(a.at("peak_error").get<double>(), 5.0) << a.dump();
    }
}

namespace {
// "a.b.c" -> value for every leaf, so two missions can be compared field by field.
void flatten(const json& j, const std::string& prefix, std::map<std::string, json>& out) {
    if (j.is_object()) {
        for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
    } else {
        out[prefix] = j;
    }
}

std::set<std::string> changed_fields(const std::string& file, const std::string& base) {
    auto load = [](const std::string& f) {
        std::ifstream in(std::string(SHOAL_SOURCE_DIR "/missions/") + f);
        return json::parse(in);
    };
    std::map<std::string, json> a, b;
    flatten(load(file), "", a);
    flatten(load(base), "", b);
    std::set<std::string> changed;
    for (const auto& [k, v] : a) {
        if (!b.count(k) || b.at(k) != v) changed.insert(k);
    }
    for (const auto& [k, v] : b) {
        if (!a.count(k)) changed.insert(k);
    }
    changed.erase("name");
    changed.erase("description");
    return changed;
}
}  // namespace

// Each shipped variant differs from its base in exactly the switch it is named for.
TEST(ShippedVariants, DifferFromTheirBaseInTheirOwnFieldsOnly) {
    using S = std::set<std::string>;
    EXPECT_EQ(changed_fields("variants/paper-do.json", "paper.json"), S({"observers.disturbance"}));
    EXPECT_EQ(changed_fields("variants/paper-eso.json", "paper.json"),
              S({"observers.disturbance"}));
    EXPECT_EQ(changed_fields("variants/paper-fsmc.json", "paper.json"), S({"controller.law"}));
    EXPECT_EQ(changed_fields("variants/paper-time-triggered.json", "paper.json"),
              S({"trigger.mode"}));
    EXPECT_EQ(changed_fields("variants/paper-no-predict.json", "paper.json"),
              S({"channel.compensation"}));
    EXPECT_EQ(
        changed_fields("variants/paper-fxetc-topology-b-noise.json", "paper-topology-b-noise.json"),
        S({"controller.law"}));
    EXPECT_EQ(changed_fields("paper-topology-b-noise.json", "paper.json"),
              S({"topology.adjacency", "topology.leader", "channel.measurement_noise_variance"}));
    EXPECT_EQ(changed_fields("ablation/paper-k3-13.json", "paper.json"), S({"fxtdo.k3"}));
    EXPECT_EQ(changed_fields("ablation/paper-gamma-1.json", "paper.json"),
              S({"consensus.neighbour_weight"}));
    EXPECT_EQ(changed_fields("ablation/b-noise-no-average.json", "paper-topology-b-noise.json"),
              S({"sampling.average"}));
    // The practical mission is the literal one plus exactly the nine switches of section 9
    // (and the literal one says which scheme it is).
    EXPECT_EQ(changed_fields("paper.json", "paper-literal.json"),
              S({"scheme", "trigger.holds", "controller.coupling", "channel.compensation",
                 "controller.power_cap", "observers.initial_estimate", "fxtdo.k3",
                 "consensus.neighbour_weight", "fxtdo.input_filter_tau", "sampling.average"}));
}

// The figure script is spawned with an argument vector, never through a shell,
// so an --out path holding a quote and a command substitution is just a folder name. Through
// `sh -c` with the path in single quotes, the quote ends the quoting and `$(touch ...)` runs.
TEST(CompareCommand, OutPathWithAQuoteIsAFolderNotAShellCommand) {
    const fs::path root =
        fs::temp_directory_path() / ("shoal-compare-quote-" + std::to_string(::getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    const fs::path pwned = root / "pwned";
    const fs::path out = root / ("q'$(touch " + pwned.string() + ")'q");
    const int code =
        shoal::run_process({SHOAL_BINARY, "compare", "--t-end", "3", "--out", out.string()});
    EXPECT_EQ(code, 0);
    EXPECT_FALSE(fs::exists(pwned)) << "the --out path was run as a shell command";
    for (const auto& f : shoal::figure_files()) EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_TRUE(fs::exists(out / "report.md"));
    fs::remove_all(root);
}
