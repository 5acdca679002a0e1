// Comparing runs (docs/console.md, "Compare runs"): a second run read from a recording or from a
// `shoal run --out` folder holds the values of its source; what cannot be compared with is
// refused with its reason and changes nothing; a plot's CSV holds what GET /history holds; the
// plots panel draws the compared run, dashed.
#include <gtest/gtest.h>
#include <imgui.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "record/recorder.hpp"
#include "record/recording_overlay.hpp"
#include "sim/live/compare_slot.hpp"
#include "sim/live/run.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/report/plot_table.hpp"
#include "sim/report/run_overlay.hpp"
#include "tests/support/console_fixture.hpp"
#include "tests/support/missions.hpp"
#include "tests/support/temp_dir.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/offscreen.hpp"
#include "web/api.hpp"

namespace shoal {
namespace {

using nlohmann::json;

constexpr long kSamples = 60;  // 30 s of the paper mission

// A paper run of kSamples samples recorded to `path`, its runner still holding the history the
// recording must reproduce (the recorder, which the runner observes, outlives it).
struct Recorded {
    std::unique_ptr<Recorder> recorder;
    std::unique_ptr<Runner> runner;
};

Recorded recorded_run(const std::string& path) {
    RecorderOptions ro;
    ro.path = path;
    ro.when_full = RecorderOptions::WhenFull::block;
    Recorded out;
    out.recorder = std::make_unique<Recorder>(ro);
    RunnerOptions o;
    o.observer = out.recorder.get();
    o.start_paused = true;
    out.runner = std::make_unique<Runner>(paper_mission(), o);
    EXPECT_TRUE(out.runner->run_command(command::Step{true, kSamples}).ok());
    EXPECT_TRUE(out.recorder->finish().error.empty());
    return out;
}

std::vector<std::vector<std::string>> read_csv(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream cell(line);
        std::string c;
        while (std::getline(cell, c, ',')) cells.push_back(c);
        rows.push_back(cells);
    }
    return rows;
}

double number(const std::string& s) {
    if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
    double v = 0;
    std::from_chars(s.data(), s.data() + s.size(), v);
    return v;
}

bool same(double a, double b) {
    return a == b || (std::isnan(a) && std::isnan(b));
}

TEST(RecordCompare, ARecordingsOverlayHoldsTheHistoryTheRunKept) {
    TempDir dir;
    const Recorded run = recorded_run(dir / "run.mcap");
    const Runner* runner = run.runner.get();
    const RunOverlay o = read_recording_overlay(dir / "run.mcap", "run");
    const auto rows = runner->history({}, -std::numeric_limits<double>::infinity());
    ASSERT_EQ(o.t.size(), rows.size());
    ASSERT_GE(o.t.size(), static_cast<std::size_t>(kSamples));
    EXPECT_EQ(o.vehicles, runner->snapshot()->names);
    EXPECT_TRUE(o.notes.empty()) << o.notes.front();
    // Every column of every history series, value for value.
    std::size_t at = 0, compared = 0;
    for (const std::string& series : RunSource::series_names()) {
        ASSERT_TRUE(o.holds(series)) << series;
        for (const auto& column : o.series.at(series)) {
            for (std::size_t r = 0; r < rows.size(); ++r) {
                ASSERT_TRUE(same(column[r], rows[r].values[at]))
                    << series << " column " << at << " sample " << r;
                ++compared;
            }
            ++at;
        }
    }
    EXPECT_EQ(at, rows.front().values.size());
    EXPECT_GT(compared, 10000u);
    for (std::size_t r = 0; r < rows.size(); ++r) EXPECT_EQ(o.t[r], rows[r].t);
    // The accessors find a vehicle's component by name.
    EXPECT_EQ(o.follower("formation_error", "AUV2", 1)[5], o.series.at("formation_error")[6][5]);
    EXPECT_TRUE(o.follower("formation_error", "nobody", 0).empty());
}

TEST(RecordCompare, AnOutFoldersOverlayHoldsItsTableAndWhatFollowsFromIt) {
    TempDir dir;
    std::filesystem::create_directories(dir.path() / "out");
    Mission m = paper_mission();
    m.time.end = 30.0;
    {
        std::ofstream csv(dir / "out/timeseries.csv");
        RunOptions o;
        o.timeseries = &csv;
        run_mission(m, o);
    }
    const RunOverlay o = read_results_overlay(dir / "out", "out");
    std::ifstream in(dir / "out/timeseries.csv");
    std::stringstream text;
    text << in.rdbuf();
    const auto table = read_csv(text.str());
    ASSERT_GT(table.size(), 50u);
    const auto& header = table.front();
    const auto column = [&](const std::string& name) {
        const auto it = std::find(header.begin(), header.end(), name);
        EXPECT_NE(it, header.end()) << name;
        return static_cast<std::size_t>(it - header.begin());
    };
    ASSERT_EQ(o.t.size(), table.size() - 1);
    EXPECT_EQ(o.vehicles, (std::vector<std::string>{"AUV1", "AUV2", "AUV3", "AUV4", "AUV5"}));
    const std::size_t eta = column("AUV3_eta_y"), d_hat = column("AUV1_d_hat_psi"),
                      v = column("AUV2_v_x"), v0 = column("v0_x"), p0 = column("p0_z"),
                      event = column("AUV4_event");
    for (std::size_t r = 1; r < table.size(); ++r) {
        const auto& row = table[r];
        ASSERT_EQ(o.t[r - 1], number(row[0]));
        ASSERT_TRUE(same(o.follower("eta", "AUV3", 1)[r - 1], number(row[eta])));
        ASSERT_TRUE(same(o.follower("d_hat", "AUV1", 4)[r - 1], number(row[d_hat])));
        ASSERT_TRUE(same(o.leader("leader", 2)[r - 1], number(row[p0])));
        ASSERT_TRUE(same(o.follower("events", "AUV4", 0)[r - 1], number(row[event])));
        ASSERT_TRUE(
            same(o.follower("velocity_error", "AUV2", 0)[r - 1], number(row[v]) - number(row[v0])));
    }
    // No offsets in the table: no formation error, and the note says so.
    EXPECT_FALSE(o.holds("formation_error"));
    ASSERT_FALSE(o.notes.empty());
    EXPECT_NE(o.notes.front().find("formation_error"), std::string::npos) << o.notes.front();
}

class RecordCompareRefusals : public ::testing::Test {
  protected:
    void SetUp() override {
        recorded_run(dir_ / "good.mcap");  // made and closed
        fleet_ = {"AUV1", "AUV2", "AUV3", "AUV4"};
        slot_.load("good.mcap", fleet_);
        before_ = slot_.current();
        serial_ = slot_.serial();
        ASSERT_NE(before_, nullptr);
    }

    // The load is refused with `code`, a message containing `says`, and nothing changed.
    void expect_refused(const std::string& run, const std::string& code, const std::string& says) {
        SCOPED_TRACE(run);
        try {
            slot_.load(run, fleet_);
            ADD_FAILURE() << "loaded";
        } catch (const OverlayRefused& e) {
            EXPECT_EQ(std::string(e.code), code) << e.what();
            EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
        }
        EXPECT_EQ(slot_.current(), before_);
        EXPECT_EQ(slot_.serial(), serial_);
    }

    TempDir dir_;
    CompareSlot slot_{read_recording_overlay, MissionsFolder(dir_.path().string())};
    std::vector<std::string> fleet_;
    std::shared_ptr<const RunOverlay> before_;
    std::uint64_t serial_ = 0;
};

TEST_F(RecordCompareRefusals, EveryRefusalSaysWhyAndKeepsTheRunComparedWith) {
    EXPECT_EQ(before_->name, "good");
    expect_refused("missing.mcap", "not_found", "no such file");
    expect_refused("../good.mcap", "forbidden_path", "may not contain '/'");
    expect_refused("..", "forbidden_path", "may not start with '.'");
    expect_refused("/etc/passwd", "forbidden_path", "may not contain '/'");
    std::filesystem::create_symlink(dir_ / "good.mcap", dir_ / "link.mcap");
    expect_refused("link.mcap", "forbidden_path", "symbolic link");
    std::ofstream(dir_ / "notes.txt") << "not a run\n";
    expect_refused("notes.txt", "wrong_format", "neither a recording");
    std::ofstream(dir_ / "bad.mcap") << "not MCAP at all\n";
    expect_refused("bad.mcap", "wrong_format", "not a shoal recording");
    std::filesystem::create_directories(dir_.path() / "empty");
    expect_refused("empty", "not_found", "no timeseries.csv");
    std::filesystem::create_directories(dir_.path() / "tidy");
    std::ofstream(dir_ / "tidy/timeseries.csv")
        << "t,vehicle,quantity,component,value\n0,AUV1,eta,x,1\n";
    expect_refused("tidy", "wrong_format", "tidy layout");
    std::filesystem::create_directories(dir_.path() / "torn");
    std::ofstream(dir_ / "torn/timeseries.csv") << "t,p0_x,AUV1_eta_x\n0,1,2\n0.5,1\n";
    expect_refused("torn", "wrong_format", "2 cells, the header has 3");
    std::filesystem::create_directories(dir_.path() / "others");
    std::ofstream(dir_ / "others/timeseries.csv") << "t,X1_eta_x,X2_eta_x\n0,1,2\n0.5,1,2\n";
    expect_refused("others", "no_vehicle_in_common", "none of its followers (X1, X2)");
    // A fleet that shares one vehicle loads, and says what it lacks.
    std::filesystem::create_directories(dir_.path() / "one");
    std::ofstream(dir_ / "one/timeseries.csv") << "t,AUV2_eta_x,X9_eta_x\n0,1,2\n0.5,1,2\n";
    const auto one = slot_.load("one", fleet_);
    EXPECT_EQ(slot_.current(), one);
    EXPECT_EQ(one->vehicles, (std::vector<std::string>{"AUV2", "X9"}));
    const std::string notes = json(one->notes).dump();
    EXPECT_NE(notes.find("not in one: AUV1, AUV3, AUV4"), std::string::npos) << notes;
    EXPECT_NE(notes.find("not in this run, not shown: X9"), std::string::npos) << notes;
    slot_.clear();
    EXPECT_EQ(slot_.current(), nullptr);
}

TEST(RunnerPlotCsv, APlotsCsvHoldsTheHistorysValues) {
    RunnerOptions o;
    o.start_paused = true;
    Runner runner(paper_mission(), o);
    ASSERT_TRUE(runner.run_command(command::Step{true, 20}).ok());
    const auto table = read_csv(plot_csv(runner, *find_plot("disturbance")));
    const auto rows = runner.history({"d", "d_hat"}, -std::numeric_limits<double>::infinity());
    ASSERT_EQ(table.size(), rows.size() + 1);
    const auto& header = table.front();
    ASSERT_EQ(header.size(), 1u + 2 * 5 * 3);  // t, then d and d_hat's x y z of five followers
    EXPECT_EQ(header[0], "t");
    EXPECT_EQ(header[1], "AUV1_d_x");
    EXPECT_EQ(header[3], "AUV1_d_z");
    EXPECT_EQ(header[4], "AUV2_d_x");
    EXPECT_EQ(header[16], "AUV1_d_hat_x");
    for (std::size_t r = 0; r < rows.size(); ++r) {
        const auto& cells = table[r + 1];
        ASSERT_EQ(number(cells[0]), rows[r].t);
        for (int block = 0; block < 10; ++block) {  // d of AUV1..5, then d_hat of AUV1..5
            for (int k = 0; k < 3; ++k) {
                ASSERT_TRUE(same(number(cells[static_cast<std::size_t>(1 + block * 3 + k)]),
                                 rows[r].values[static_cast<std::size_t>(block * 5 + k)]))
                    << "row " << r << " block " << block << " k " << k;
            }
        }
    }
    // The leader plot's leader columns, and a selection of followers.
    const std::vector<int> second{1};
    const auto leader = read_csv(plot_csv(runner, *find_plot("leader"), &second));
    EXPECT_EQ(leader.front(),
              (std::vector<std::string>{"t", "leader_x", "leader_y", "leader_z", "AUV2_p_hat_x",
                                        "AUV2_p_hat_y", "AUV2_p_hat_z", "AUV2_p_hat_error_x",
                                        "AUV2_p_hat_error_y", "AUV2_p_hat_error_z"}));
    EXPECT_EQ(read_csv(plot_csv(runner, *find_plot("events"))).front().back(), "AUV5_events");
}

ApiRequest compare_request(std::string method, std::string path, std::string body = "") {
    ApiRequest r;
    r.method = std::move(method);
    r.path = std::move(path);
    r.body = std::move(body);
    if (!r.body.empty()) r.headers["Content-Type"] = "application/json";
    return r;
}

TEST(ApiCompare, PlotsAreServedAsCsvAndTheComparedRunIsLoadedAndCleared) {
    TempDir dir;
    recorded_run(dir / "other.mcap");
    RunnerOptions ro;
    ro.start_paused = true;
    Runner runner(paper_mission(), ro);
    ASSERT_TRUE(runner.run_command(command::Step{true, 10}).ok());
    CompareSlot slot(read_recording_overlay, MissionsFolder(dir.path().string()));
    ApiOptions options;
    options.compare = &slot;
    Api api(runner, options);

    ApiResponse r = api.handle(compare_request("GET", "/api/v1/plots/position"));
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.content_type, "text/csv");
    EXPECT_EQ(r.body, plot_csv(runner, *find_plot("position")));
    EXPECT_EQ(read_csv(r.body).size(), 11u);  // the header and ten samples
    r = api.handle(compare_request("GET", "/api/v1/plots/nothing"));
    EXPECT_EQ(r.status, 404);
    EXPECT_NE(r.body.find("unknown_plot"), std::string::npos) << r.body;

    r = api.handle(compare_request("GET", "/api/v1/compare"));
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(json::parse(r.body).at("loaded"), false);
    r = api.handle(compare_request("PUT", "/api/v1/compare", R"({"run": "other.mcap"})"));
    ASSERT_EQ(r.status, 200) << r.body;
    const json loaded = json::parse(r.body);
    EXPECT_EQ(loaded.at("name"), "other");
    EXPECT_EQ(loaded.at("samples"), read_recording_overlay(dir / "other.mcap", "").t.size());
    EXPECT_GE(loaded.at("samples"), kSamples);
    EXPECT_EQ(loaded.at("vehicles").size(), 5u);
    // Refusals: each with its status and reason, the run compared with kept.
    for (const auto& [body, status, type] : std::vector<std::tuple<std::string, int, std::string>>{
             {R"({"run": "gone.mcap"})", 404, "not_found"},
             {R"({"run": "../other.mcap"})", 403, "forbidden_path"},
             {R"({"run": 7})", 422, "invalid_body"},
             {R"({"run": "other.mcap", "extra": 1})", 422, "invalid_body"}}) {
        r = api.handle(compare_request("PUT", "/api/v1/compare", body));
        EXPECT_EQ(r.status, status) << body << ": " << r.body;
        EXPECT_EQ(json::parse(r.body).at("error").at("type"), type) << body;
        EXPECT_EQ(
            json::parse(api.handle(compare_request("GET", "/api/v1/compare")).body).at("name"),
            "other");
    }
    r = api.handle(compare_request("DELETE", "/api/v1/compare"));
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(json::parse(r.body).at("loaded"), false);
    EXPECT_EQ(slot.current(), nullptr);
    // A server without a slot says so.
    Api bare(runner);
    EXPECT_EQ(bare.handle(compare_request("GET", "/api/v1/compare")).status, 503);
}

// Strongly different pixels (some channel by more than 80 of 255).
bool differs(const Image& a, const Image& b, int x, int y) {
    const std::uint8_t *p = a.pixel(x, y), *q = b.pixel(x, y);
    for (int c = 0; c < 3; ++c) {
        if (std::abs(p[c] - q[c]) > 80) return true;
    }
    return false;
}

class ConsoleCompare : public ConsoleDriver {};

// A compared run whose velocity error is 100 m/s in x from t = 0 to 30 s: far above the live
// errors, so its line lies alone along the top of the velocity plot.
TEST_F(ConsoleCompare, TheComparedRunIsDrawnDashedInThePlots) {
    TempDir dir;
    std::filesystem::create_directories(dir.path() / "fast");
    {
        std::ofstream csv(dir / "fast/timeseries.csv");
        csv << "t,v0_x,v0_y,v0_z,v0_theta,v0_psi,AUV1_v_x,AUV1_v_y,AUV1_v_z,AUV1_v_theta,"
               "AUV1_v_psi\n";
        for (int k = 0; k <= 60; ++k) csv << k * 0.5 << ",0,0,0,0,0,100,0,0,0,0\n";
    }
    RunnerOptions ro;
    ro.start_paused = true;
    Runner runner(paper_mission(), ro);
    ASSERT_TRUE(runner.run_command(command::Step{true, 60}).ok());
    CompareSlot slot(read_recording_overlay, std::nullopt);
    class Sink final : public Commands {
      public:
        void submit(Command) override {}
        Mission load_mission(const std::string& f) override { return load_mission_file(f); }
        void save_mission(const Mission&, const std::string&) override {}
        std::vector<Outcome> take_outcomes() override { return {}; }
    } sink;
    ConsoleOptions options;
    options.only = PanelId::plots;
    options.compare = &slot;
    Console console(runner, sink, options);
    const Image without = render_offscreen(console, 800, 900);
    slot.load_path(dir / "fast", runner.snapshot()->names);
    const Image with = render_offscreen(console, 800, 900);

    int changed = 0, best_row = -1, best = 0;
    for (int y = 0; y < with.height; ++y) {
        int row = 0;
        for (int x = 0; x < with.width; ++x) row += differs(with, without, x, y);
        changed += row;
        if (row > best) best = row, best_row = y;
    }
    EXPECT_GT(changed, 500) << "the compared run changed nothing on screen";
    // Along the row the flat line lies on: many dashes with gaps between them, not one line.
    ASSERT_GE(best_row, 0);
    int dashes = 0, first = -1, last = -1;
    for (int x = 1; x < with.width; ++x) {
        const bool on = differs(with, without, x, best_row);
        if (on && !differs(with, without, x - 1, best_row)) ++dashes;
        if (on) last = x, first = first < 0 ? x : first;
    }
    EXPECT_GT(last - first, 400) << "the line spans the plot";
    EXPECT_GE(dashes, 20) << "row " << best_row;
    EXPECT_LT(static_cast<double>(best) / (last - first + 1), 0.85) << "gaps between dashes";
}

// The plots panel's second row, driven through its widgets: a name typed and Compare loads that
// run from the missions folder (a refused one says why in the mission bar and loads nothing),
// Clear drops it, and CSV saves the chosen plot into the folder.
TEST_F(ConsoleCompare, ThePanelLoadsARunByNameAndSavesAPlotAsCsv) {
    TempDir dir;
    recorded_run(dir / "other.mcap");
    RunnerOptions ro;
    ro.start_paused = true;
    Runner runner(paper_mission(), ro);
    ASSERT_TRUE(runner.run_command(command::Step{true, 10}).ok());
    CompareSlot slot(read_recording_overlay, MissionsFolder(dir.path().string()));
    RunnerCommands commands(runner, MissionsFolder(dir.path().string()));
    ConsoleOptions options;
    options.compare = &slot;
    Console console(runner, commands, options);
    drive(console);
    ImGuiIO& io = ImGui::GetIO();
    const auto press = [&](const std::string& widget) {
        const auto at = where(widget);
        ASSERT_TRUE(at.has_value()) << widget << " was not drawn";
        click(*at);
    };
    const auto type = [&](const std::string& text) {
        for (const char c : text) io.AddInputCharacter(static_cast<unsigned>(c));
        frames(1);
    };
    const auto last_message = [&] {
        const auto& m = console.state().messages;
        return m.empty() ? ConsoleMessage{} : m.back();
    };

    press("plots.compare.name");
    type("gone.mcap");
    press("plots.compare.load");
    EXPECT_EQ(slot.current(), nullptr);
    EXPECT_FALSE(last_message().ok);
    EXPECT_NE(last_message().text.find("compare refused: run gone.mcap: there is no such file"),
              std::string::npos)
        << last_message().text;

    press("plots.compare.name");
    for (int k = 0; k < 12; ++k) {  // the cursor is after the text: erase it
        io.KeysDown[io.KeyMap[ImGuiKey_Backspace]] = true;
        frames(1);
        io.KeysDown[io.KeyMap[ImGuiKey_Backspace]] = false;
        frames(1);
    }
    type("other.mcap");
    press("plots.compare.load");
    ASSERT_NE(slot.current(), nullptr);
    EXPECT_EQ(slot.current()->name, "other");
    EXPECT_EQ(console.state().compare, slot.current());

    press("plots.compare.clear");
    EXPECT_EQ(slot.current(), nullptr);

    press("plots.export.csv");  // the menu shows position first
    frames(2);                  // the save's outcome is taken at the next frame
    std::ifstream in(dir / "paper-position.csv");
    ASSERT_TRUE(in) << last_message().text;
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str(), plot_csv(runner, *find_plot("position")));
    EXPECT_NE(last_message().text.find("saved paper-position.csv"), std::string::npos)
        << last_message().text;
}

}  // namespace
}  // namespace shoal
