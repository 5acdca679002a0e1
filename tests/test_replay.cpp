// A recording played back (record/playback.hpp, `shoal replay FILE --headless`): the timeline
// steps and seeks through the recorded samples and marks the recorded mission revisions; the
// snapshot, history and GET /api/v1/state at the cursor are the recorded sample's; every edit
// route of the API answers 409 "replay is read-only"; the console draws the recorded session
// (a golden image) and `shoal snapshot FILE.mcap --at S` refuses times the file does not hold.
// The recording is made here: the paper mission run 60 s with a live offset edit at t = 20 s.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "record/playback.hpp"
#include "record/recorder.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/golden.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/offscreen.hpp"
#include "web/api.hpp"

namespace shoal {
namespace {

// The run ends at t = 60 s, after its last sample, at 59.5 s.
constexpr double kEditAt = 20.0, kEnd = 60.0, kLast = 59.5, kOffset = 35.0;

// The recording every test reads, made once: 40 samples, the edit, 80 more to the end.
const std::string& recording_path() {
    static const std::string path = [] {
        const std::string p = (std::filesystem::temp_directory_path() /
                               ("shoal-test-replay-" + std::to_string(::getpid()) + ".mcap"))
                                  .string();
        RecorderOptions ro;
        ro.path = p;
        ro.when_full = RecorderOptions::WhenFull::block;
        Recorder recorder(ro);
        Mission m = load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
        m.time.end = kEnd;
        RunnerOptions o;
        o.observer = &recorder;
        o.start_paused = true;
        {
            Runner runner(m, o);
            runner.run_command(command::Step{true, 40});
            Mission edit = runner.mission();
            edit.vehicles.followers[0].offset[1] = kOffset;
            if (!runner.run_command(command::EditMission{edit, std::nullopt}).ok()) std::abort();
            runner.run_command(command::Step{true, 80});
        }
        if (!recorder.finish().error.empty()) std::abort();
        return p;
    }();
    return path;
}

class Replay : public ::testing::Test {
  protected:
    Playback playback{recording_path()};
};

TEST_F(Replay, OpensPausedAtTheFirstSample) {
    ASSERT_EQ(playback.samples(), 120u);  // t = 0, 0.5, ..., 59.5
    const auto s = playback.snapshot();
    EXPECT_TRUE(s->paused);
    EXPECT_EQ(s->t, 0.0);
    EXPECT_EQ(playback.cursor_sample(), 0u);
    EXPECT_EQ(playback.start(), 0.0);
    EXPECT_EQ(playback.end(), kLast);
}

TEST_F(Replay, TimelineSeeksToTheSampleAtOrBeforeATimeAndStepsBySample) {
    playback.seek(25.3);
    EXPECT_EQ(playback.cursor_sample(), 50u);
    EXPECT_EQ(playback.snapshot()->t, 25.0);
    playback.step(1);
    EXPECT_EQ(playback.snapshot()->t, 25.5);
    playback.step(-3);
    EXPECT_EQ(playback.snapshot()->t, 24.0);
    playback.step(-1000);
    EXPECT_EQ(playback.cursor_sample(), 0u);
    playback.seek(1e9);
    EXPECT_EQ(playback.snapshot()->t, kLast);
    playback.seek(-5);
    EXPECT_EQ(playback.snapshot()->t, 0.0);
    // The console's commands: a step forward, a reset to the start.
    ASSERT_TRUE(playback.run_command(command::Step{true, 4}).ok());
    EXPECT_EQ(playback.snapshot()->t, 2.0);
    ASSERT_TRUE(playback.run_command(command::Reset{}).ok());
    EXPECT_EQ(playback.cursor_sample(), 0u);
}

TEST_F(Replay, PlayingMovesTheCursorAtTheSpeedAsked) {
    ASSERT_TRUE(playback.run_command(command::Speed{100}).ok());
    ASSERT_TRUE(playback.run_command(command::Start{}).ok());
    EXPECT_FALSE(playback.snapshot()->paused);
    // 60 s at x 100 is 0.6 s: the end is reached, and playing stops there.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!playback.snapshot()->paused && std::chrono::steady_clock::now() < deadline)
        playback.wait_snapshot(playback.snapshot()->sequence, std::chrono::milliseconds(100));
    EXPECT_TRUE(playback.snapshot()->paused);
    EXPECT_EQ(playback.snapshot()->t, kLast);
}

TEST_F(Replay, TheRecordedRevisionIsMarkedAndInForceFromItsTime) {
    const auto marks = playback.marks();
    ASSERT_EQ(marks.size(), 1u);
    EXPECT_EQ(marks[0].t, kEditAt);
    EXPECT_EQ(marks[0].revision, 2u);
    EXPECT_NE(marks[0].label.find("edit"), std::string::npos) << marks[0].label;
    playback.seek(kEditAt - 0.5);
    EXPECT_EQ(playback.revision(), 1u);
    EXPECT_NE(playback.mission().vehicles.followers[0].offset[1], kOffset);
    playback.seek(kEditAt);
    EXPECT_EQ(playback.revision(), 2u);
    EXPECT_EQ(playback.snapshot()->revision, 2u);
    EXPECT_EQ(playback.mission().vehicles.followers[0].offset[1], kOffset);
    EXPECT_EQ(playback.snapshot()->offsets(1, 0), kOffset);
}

TEST_F(Replay, TheSnapshotAndHistoryAtTheCursorAreTheRecordedSamples) {
    playback.seek(33.0);
    const recording::Sample recorded = playback.recording().sample(66);
    const auto s = playback.snapshot();
    EXPECT_EQ(s->t, recorded.record.t);
    EXPECT_EQ(s->step, recorded.step);
    EXPECT_EQ(s->eta, recorded.record.eta);
    EXPECT_EQ(s->d_hat, recorded.record.d_hat);
    EXPECT_EQ(s->U_event, recorded.record.U_event);
    // The history a live runner would hold then: every sample up to the cursor, none after.
    const auto rows = playback.history({"eta"}, -1.0);
    ASSERT_EQ(rows.size(), 67u);
    EXPECT_EQ(rows.back().t, 33.0);
    for (int i = 0; i < 5; ++i)
        EXPECT_EQ(rows.back().values[static_cast<std::size_t>(5 * i)], recorded.record.eta(0, i));
    long fired = 0;
    for (const TriggerEvent& e : playback.events_since(0)) {
        EXPECT_LE(e.t, 33.0);
        ++fired;
    }
    long counted = 0;
    for (const long e : s->events) counted += e;
    EXPECT_EQ(fired, counted);
    EXPECT_EQ(s->metrics->t_end, 33.0);
}

TEST_F(Replay, AnEditFromTheConsoleIsRefusedAsReadOnly) {
    const CommandResult r =
        playback.run_command(command::EditMission{playback.mission(), std::nullopt});
    EXPECT_EQ(r.refusal, RefusalKind::conflict);
    EXPECT_EQ(r.message, kReplayReadOnly);
    EXPECT_EQ(playback.run_command(command::ReplaceMission{playback.mission()}).message,
              kReplayReadOnly);
}

ApiResponse call(Api& api, const std::string& method, const std::string& path,
                 const std::string& body = "") {
    ApiRequest r;
    r.method = method;
    r.path = path;
    r.body = body;
    r.headers["Host"] = "127.0.0.1";
    if (!body.empty()) r.headers["Content-Type"] = "application/json";
    return api.handle(r);
}

TEST_F(Replay, EveryEditRouteAnswers409ReplayIsReadOnly) {
    ApiOptions options;
    options.read_only = kReplayReadOnly;
    Api api(playback, options);
    int edits = 0;
    for (const RouteInfo& route : Api::routes()) {
        // The controls, input, and the run compared with (no mission change) are not edits.
        if (route.method == "GET" || route.pattern == "/api/v1/control" ||
            route.pattern == "/api/v1/console/input" || route.pattern == "/api/v1/compare") {
            continue;
        }
        std::string path = route.pattern;
        for (const std::string name : {"{to}", "{from}", "{name}"}) {
            if (const auto at = path.find(name); at != std::string::npos)
                path.replace(at, name.size(), "AUV1");
        }
        const ApiResponse r = call(api, route.method, path, "{}");
        ASSERT_EQ(r.status, 409) << route.method << " " << path << ": " << r.body;
        const auto body = nlohmann::json::parse(r.body);
        EXPECT_EQ(body["error"]["message"], kReplayReadOnly) << route.method << " " << path;
        EXPECT_EQ(body["error"]["code"], 409);
        ++edits;
    }
    EXPECT_EQ(edits, 12);
    EXPECT_EQ(playback.revision(), 1u) << "nothing changed";
    // Reads and the playback's controls still answer.
    EXPECT_EQ(call(api, "GET", "/api/v1/mission").status, 200);
    EXPECT_EQ(call(api, "POST", "/api/v1/control", R"({"action": "step", "count": 3})").status,
              200);
    EXPECT_EQ(playback.cursor_sample(), 3u);
}

TEST_F(Replay, StateAtASeekedCursorIsTheRecordedSample) {
    Api api(playback, ApiOptions{});
    playback.seek(47.2);
    const recording::Sample recorded = playback.recording().sample(94);
    const ApiResponse r = call(api, "GET", "/api/v1/state");
    ASSERT_EQ(r.status, 200) << r.body;
    const auto state = nlohmann::json::parse(r.body);
    EXPECT_EQ(state["t"], 47.0);
    EXPECT_EQ(state["step"], recorded.step);
    EXPECT_EQ(state["revision"], 2);
    EXPECT_EQ(state["paused"], true);
    for (int i = 0; i < 5; ++i) {
        for (int k = 0; k < 5; ++k) {
            EXPECT_EQ(state["vehicles"][i]["eta"][k].get<double>(), recorded.record.eta(k, i))
                << "follower " << i << " component " << k;
            EXPECT_EQ(state["vehicles"][i]["d_hat"][k].get<double>(), recorded.record.d_hat(k, i));
        }
    }
    const auto history = nlohmann::json::parse(call(api, "GET", "/api/v1/history").body);
    EXPECT_EQ(history["rows"].size(), 95u) << "up to the cursor";
    const auto metrics = nlohmann::json::parse(call(api, "GET", "/api/v1/metrics").body);
    EXPECT_EQ(metrics["t_end"], 47.0);
}

// The recorded console at t = 30 s, 10 s after the edit moved AUV1's slot 35 m to the side,
// with the timeline bar and its one revision mark along the bottom.
TEST(ConsoleSnapshot, RecordedSessionTenSecondsAfterALiveEdit) {
    Playback playback(recording_path());
    playback.seek(30.0);
    RunnerCommands commands(playback);
    ConsoleOptions options;
    options.timeline = &playback;
    Console console(playback, commands, options);
    const Image image = render_offscreen(console, 1600, 900);
    ASSERT_TRUE(console.widgets().find("timeline.slider"));
    ASSERT_TRUE(console.widgets().find("timeline.mark[0]"));
    EXPECT_FALSE(console.widgets().find("timeline.mark[1]"));
    expect_matches_golden(image, "console-recorded-t30");
}

int run_replay_cli(const std::string& args, std::string& err) {
    const std::string err_file = recording_path() + ".err";
    const int status = std::system(
        (std::string(SHOAL_BINARY) + " " + args + " >/dev/null 2>" + err_file + " </dev/null")
            .c_str());
    std::ifstream in(err_file);
    std::stringstream text;
    text << in.rdbuf();
    err = text.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ReplayCommand, SnapshotAndReplayRefuseBadTimesAndFilesNamingWhatIsWrong) {
    std::string err;
    const std::string png = recording_path() + ".png";
    EXPECT_EQ(run_replay_cli("snapshot " + recording_path() + " --at 60 --out " + png, err), 1);
    EXPECT_NE(err.find("--at 60 s is beyond the recording's end, t = 59.5 s"), std::string::npos)
        << err;
    EXPECT_NE(run_replay_cli("snapshot " + recording_path() + " --at -1 --out " + png, err), 0);
    EXPECT_NE(err.find("--at: must be a time in s, 0 or more, got -1"), std::string::npos) << err;
    EXPECT_EQ(run_replay_cli("snapshot " + recording_path() + " --at 30 --out " + png, err), 0)
        << err;
    EXPECT_TRUE(std::filesystem::exists(png));
    EXPECT_EQ(run_replay_cli("replay /nonexistent.mcap --headless --port 0", err), 1);
    EXPECT_NE(err.find("/nonexistent.mcap"), std::string::npos) << err;
    const std::string junk = recording_path() + ".junk.mcap";
    std::ofstream(junk) << "not a recording";
    EXPECT_EQ(run_replay_cli("replay " + junk + " --headless --port 0", err), 1);
    EXPECT_NE(err.find(junk + " is not an MCAP file"), std::string::npos) << err;
    EXPECT_EQ(run_replay_cli(
                  "snapshot " + std::string(SHOAL_SOURCE_DIR) + "/missions/paper.json.mcap", err),
              1);
}

}  // namespace
}  // namespace shoal
