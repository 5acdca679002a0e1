// The web-served console as a person meets it: `shoal serve missions/paper.json
// --headless` on loopback, its page in headless Chromium, input sent as trusted DOM events
// (DevTools protocol) and every effect checked through the REST API, never through the page's
// own word for it. The page's protocol is docs/api.md (console routes); the page itself is
// assets/console/index.html.
//
// Golden image: tests/golden/web-console-paused-t0.png, the whole viewport (canvas and status
// bar), compared as tests/test_console.cpp compares its images (tests/support/golden.hpp);
//     SHOAL_UPDATE_GOLDEN=1 build/shoal_browser_tests --gtest_filter='WebConsole.Paused*'
// rewrites it (scripts/update-golden.sh does every golden image).
//
// The measurement (frames per second in the page, input-to-frame latency) is a disabled test:
// scripts/bench-web-console.sh builds and runs it.
#include <httplib.h>
#include <turbojpeg.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/browser/console_page_test.hpp"
#include "tests/browser/shoal_server.hpp"
#include "tests/support/golden.hpp"

namespace shoal::browser {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

constexpr int kViewportWidth = 1600, kViewportHeight = 924, kStatusBarHeight = 24;
constexpr int kCanvasHeight = kViewportHeight - kStatusBarHeight;

const ServeOptions kPaused{.paused = true}, kRunning{.paused = false},
    kPausedWithToken{.paused = true, .token = "secret"}, kWithoutConsole{.console = "none"};

// Variance of the luminance over [x0, x1) x [y0, y1).
double luminance_variance(const Image& image, int x0, int y0, int x1, int y1) {
    double sum = 0, sum_sq = 0;
    long count = 0;
    for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            const double l = 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2];
            sum += l, sum_sq += l * l, ++count;
        }
    }
    return sum_sq / count - (sum / count) * (sum / count);
}

// Nearest-rank percentile, p in (0, 1].
double percentile(std::vector<double> values, double p) {
    std::sort(values.begin(), values.end());
    const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
    return values[std::max<std::size_t>(rank, 1) - 1];
}

using WebConsole = ConsolePageTest;

TEST_F(WebConsole, PausedConsoleMatchesGolden) {
    open(kPaused);
    ASSERT_TRUE(wait_for_still_picture())
        << "frames drawn: " << frames() << "; status: " << status();
    EXPECT_TRUE(status().starts_with("connected")) << status();

    const json canvas = browser_->evaluate(R"((() => {
        const c = document.getElementById('console'), r = c.getBoundingClientRect();
        return [r.left, r.top, r.width, r.height, c.width, c.height];
    })())");
    EXPECT_EQ(canvas, json({0, 0, kViewportWidth, kCanvasHeight, kViewportWidth, kCanvasHeight}))
        << "the canvas fills the window above the status bar, one frame pixel per CSS px";
    EXPECT_EQ(browser_->evaluate("document.getElementById('api-link').getAttribute('href')"),
              "/api/v1/openapi.json");

    const Image shot = browser_->screenshot();
    ASSERT_EQ(shot.width, kViewportWidth);
    ASSERT_EQ(shot.height, kViewportHeight);
    EXPECT_GT(luminance_variance(shot, 0, 0, kViewportWidth, kViewportHeight), 100.0)
        << "the page is uniform";
    EXPECT_GT(luminance_variance(shot, 0, 0, kViewportWidth, kCanvasHeight), 100.0)
        << "the canvas is blank";
    expect_matches_golden(shot, "web-console-paused-t0");

    // The canvas is the console itself: the picture tests/test_console.cpp gets in-process, by
    // the same rules, JPEG and all.
    Image canvas_area{kViewportWidth, kCanvasHeight, {}};
    canvas_area.rgba.assign(shot.rgba.begin(),
                            shot.rgba.begin() + std::ptrdiff_t{kViewportWidth} * kCanvasHeight * 4);
    const Image snapshot = read_png(SHOAL_SOURCE_DIR "/tests/golden/console-paper-t0.png");
    ASSERT_EQ(snapshot.width, canvas_area.width);
    ASSERT_EQ(snapshot.height, canvas_area.height);
    const TileDifference d = compare_tiles(canvas_area, snapshot, kGoldenTile);
    EXPECT_LE(d.worst, kGoldenTolerance)
        << "the canvas differs from tests/golden/console-paper-t0.png by " << d.worst
        << " in the tile at (" << d.x << ", " << d.y << ")";
}

TEST_F(WebConsole, StartAndPauseButtonsDriveTheRun) {
    open(kPaused);
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    const json before = get("/api/v1/state");
    ASSERT_TRUE(before.is_object());
    ASSERT_EQ(before["paused"], true) << "--paused";

    click_widget("mission.start");
    EXPECT_TRUE(wait_for_state([](const json& s) { return s["paused"] == false; }, 10s))
        << "a click on Start in the page must start the run";
    EXPECT_TRUE(wait_for_state([](const json& s) { return s["t"].get<double>() > 0.0; }, 10s))
        << "and time runs";
    EXPECT_EQ(get("/api/v1/state")["status"], "running");

    click_widget("mission.pause");
    EXPECT_TRUE(wait_for_state([](const json& s) { return s["paused"] == true; }, 10s))
        << "a click on Pause in the page must pause the run";
}

TEST_F(WebConsole, OffsetTypedIntoThePageReachesTheMission) {
    open(kPaused);
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    const json original = get("/api/v1/mission");
    ASSERT_TRUE(original.is_object());
    ASSERT_EQ(original["vehicles"]["followers"][1]["offset"][0], 25.0)
        << "the test expects AUV2 at x = 25 m in paper.json";

    click_widget("tab.offsets");
    const Point field = widget_centre("offsets.o[1][0]");  // AUV2, x
    browser_->double_click(field.x, field.y);              // the drag field becomes a text field
    browser_->type("31.5");
    browser_->press_key("Enter");

    json mission;
    const auto deadline = Clock::now() + 10s;
    do {
        std::this_thread::sleep_for(50ms);
        mission = get("/api/v1/mission");
    } while (mission.is_object() && mission["vehicles"]["followers"][1]["offset"][0] != 31.5 &&
             Clock::now() < deadline);
    ASSERT_TRUE(mission.is_object());
    EXPECT_EQ(mission["vehicles"]["followers"][1]["offset"][0], 31.5)
        << mission["vehicles"]["followers"][1].dump();
    json expected = original;
    expected["vehicles"]["followers"][1]["offset"][0] = 31.5;
    EXPECT_EQ(mission, expected) << "only that offset changes";
}

// The 3-D view is the Formation window's second tab in the served console too: opened from the
// page, it turns under the arrow keys sent from the page (the pointer over it).
TEST_F(WebConsole, The3dViewOpensAndTurnsInThePage) {
    open(kPaused);
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    click_widget("tab.view3d");
    const Point view = widget_centre("view3d.view");
    browser_->move_mouse(view.x, view.y);
    auto vehicle = [&] {
        widget_centre("view3d.vehicle[0]");  // waits until a frame has drawn it
        return get("/api/v1/console/widgets")["widgets"]["view3d.vehicle[0]"];
    };
    const json before = vehicle();
    ASSERT_TRUE(before.is_object());
    for (int k = 0; k < 3; ++k) browser_->press_key("ArrowLeft");
    const auto deadline = Clock::now() + 10s;
    json after = vehicle();
    while (after == before && Clock::now() < deadline) {
        std::this_thread::sleep_for(50ms);
        after = vehicle();
    }
    EXPECT_NE(after, before) << "three arrow presses turn the view by 30 degrees";
    EXPECT_EQ(get("/api/v1/state")["paused"], true) << "the view's keys are not the run's";
}

// A served console's Open takes a name in its missions folder, never a path of the server's; the
// page itself downloads the live mission and uploads one as a PUT /api/v1/mission.
TEST_F(WebConsole, FilesGoThroughTheMissionsFolderAndThePageAlone) {
    open(kPaused);
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    const json before = get("/api/v1/state");
    ASSERT_TRUE(before.is_object());

    click_widget("mission.path");
    browser_->press_key("End");
    for (int k = 0; k < 16; ++k) browser_->press_key("Backspace");
    // A valid mission, but a path: in a subfolder, so outside the missions folder.
    const std::string elsewhere = SHOAL_SOURCE_DIR "/missions/variants/paper-do.json";
    ASSERT_TRUE(std::filesystem::exists(elsewhere));
    browser_->type(elsewhere);
    click_widget("mission.open");
    std::this_thread::sleep_for(1s);
    const json after = get("/api/v1/state");
    ASSERT_TRUE(after.is_object());
    EXPECT_EQ(after["revision"], before["revision"]) << "a path outside the folder opens nothing";
    EXPECT_EQ(get("/api/v1/mission")["name"], "paper");

    browser_->evaluate("document.getElementById('mission-download').click()");
    ASSERT_TRUE(browser_->wait_until(
        "document.getElementById('mission-result').textContent.startsWith('downloaded paper.json')",
        10s))
        << browser_->evaluate("document.getElementById('mission-result').textContent").dump();

    // An upload of an invalid mission is refused with the API's path and reason; a valid one
    // becomes the live mission.
    const auto upload = [&](const std::string& name, const json& mission) {
        browser_->evaluate("(() => { const t = new DataTransfer(); t.items.add(new File([" +
                           json(mission.dump()).dump() + "], " + json(name).dump() +
                           ")); const i = document.getElementById('mission-upload'); i.files = "
                           "t.files; i.dispatchEvent(new Event('change')); })()");
    };
    json bad = get("/api/v1/mission");
    bad["time"]["step"] = -1;
    upload("bad.json", bad);
    ASSERT_TRUE(browser_->wait_until(
        "document.getElementById('mission-result').textContent.startsWith('bad.json refused: "
        "time.step')",
        10s))
        << browser_->evaluate("document.getElementById('mission-result').textContent").dump();
    json good = get("/api/v1/mission");
    good["name"] = "uploaded";
    upload("good.json", good);
    ASSERT_TRUE(browser_->wait_until(
        "document.getElementById('mission-result').textContent.startsWith('uploaded good.json')",
        10s))
        << browser_->evaluate("document.getElementById('mission-result').textContent").dump();
    EXPECT_EQ(get("/api/v1/mission")["name"], "uploaded");
}

TEST_F(WebConsole, CanvasFollowsTheWindowsSize) {
    open(kPaused);
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    // A smaller browser window: the page asks for a console its size (less the status bar),
    // and the server draws it so.
    browser_->call("Emulation.setDeviceMetricsOverride",
                   {{"width", 1200}, {"height", 724}, {"deviceScaleFactor", 1}, {"mobile", false}});
    EXPECT_TRUE(
        browser_->wait_until("document.getElementById('console').width === 1200 && "
                             "document.getElementById('console').height === 700",
                             20s))
        << "canvas "
        << browser_->evaluate(
               "document.getElementById('console').width + 'x' + "
               "document.getElementById('console').height");
    const json console = get("/api/v1/console");
    EXPECT_EQ(console["width"], 1200) << console.dump();
    EXPECT_EQ(console["height"], 700) << console.dump();
    const json widgets = get("/api/v1/console/widgets");
    EXPECT_EQ(widgets["width"], 1200);
    const json start = widgets["widgets"]["mission.start"];
    ASSERT_TRUE(start.is_object()) << widgets.dump();
    EXPECT_LT(start["x"].get<double>() + start["w"].get<double>(), 1200.0)
        << "the layout fits the new size";
}

TEST_F(WebConsole, TokenIsAskedForAndThenUnlocksFrames) {
    open(kPausedWithToken);
    ASSERT_TRUE(wait_for_status("token required", 15s)) << status();
    EXPECT_EQ(frames(), 0) << "no frame without the token";

    const auto refused = server_->client()->Get("/api/v1/console/frame?after=0");
    ASSERT_TRUE(refused) << httplib::to_string(refused.error());
    EXPECT_EQ(refused->status, 401);
    const auto frame = server_->client("secret")->Get("/api/v1/console/frame?after=0");
    ASSERT_TRUE(frame) << httplib::to_string(frame.error());
    ASSERT_EQ(frame->status, 200);
    EXPECT_EQ(frame->get_header_value("Content-Type"), "image/jpeg");
    EXPECT_FALSE(frame->get_header_value("X-Frame-Seq").empty());
    EXPECT_FALSE(frame->get_header_value("X-Input-Seq").empty());
    {
        const std::unique_ptr<void, decltype(&tjDestroy)> jpeg(tjInitDecompress(), &tjDestroy);
        int width = 0, height = 0, subsampling = 0, colourspace = 0;
        ASSERT_EQ(tjDecompressHeader3(
                      jpeg.get(), reinterpret_cast<const unsigned char*>(frame->body.data()),
                      frame->body.size(), &width, &height, &subsampling, &colourspace),
                  0)
            << "the frame is not a JPEG: " << tjGetErrorStr2(jpeg.get());
        EXPECT_EQ(std::to_string(width), frame->get_header_value("X-Frame-Width"));
        EXPECT_EQ(std::to_string(height), frame->get_header_value("X-Frame-Height"));
    }

    const json input = browser_->evaluate(R"((() => {
        const form = document.getElementById('token-form'), r = document.getElementById('token-input').getBoundingClientRect();
        return [getComputedStyle(form).display !== 'none' && r.width > 0 && r.height > 0,
                document.getElementById('token-input').type, r.left + r.width / 2, r.top + r.height / 2];
    })())");
    ASSERT_EQ(input[0], true) << "the token form is not shown";
    EXPECT_EQ(input[1], "password");
    browser_->click(input[2].get<double>(), input[3].get<double>());
    browser_->type("secret");
    browser_->press_key("Enter");
    ASSERT_TRUE(wait_for_frames(1)) << "no frame once the token was typed; status: " << status();
    EXPECT_TRUE(status().starts_with("connected")) << status();
    EXPECT_EQ(browser_->evaluate("window.shoal.token"), "secret");
    EXPECT_EQ(browser_->evaluate(
                  "Object.keys(sessionStorage).some(k => sessionStorage.getItem(k) === 'secret')"),
              true)
        << "the token is kept in sessionStorage";
}

TEST_F(WebConsole, StatusSaysUnreachableWhenTheServerDies) {
    open(kPaused);
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    ASSERT_TRUE(status().starts_with("connected")) << status();
    server_->kill();
    const auto killed = Clock::now();
    ASSERT_TRUE(wait_for_status("server unreachable", 10s)) << status();
    const auto seconds = std::chrono::duration<double>(Clock::now() - killed).count();
    EXPECT_LT(seconds, 5.0) << "the page took " << seconds << " s to notice";
}

TEST_F(WebConsole, StatusSaysNoConsoleWhenTheServerHasNone) {
    open(kWithoutConsole);
    ASSERT_TRUE(wait_for_status("no console", 15s)) << status();
    EXPECT_EQ(frames(), 0);
    const auto frame = server_->client()->Get("/api/v1/console/frame?after=0");
    ASSERT_TRUE(frame) << httplib::to_string(frame.error());
    EXPECT_EQ(frame->status, 503);
    EXPECT_EQ(json::parse(frame->body, nullptr, false)["error"]["type"], "console_unavailable")
        << frame->body;
    EXPECT_TRUE(get("/api/v1/state").is_object()) << "the REST API still answers";
}

// Not a pass/fail check of speed: the figures, printed. The paper mission at real time, a
// 1600x900 canvas, the mouse moved over the plots every 100 ms for 10 s.
TEST_F(WebConsole, DISABLED_MeasureFrameRateAndInputLatency) {
    constexpr auto kDuration = 10s;
    constexpr auto kMoveEvery = 100ms;
    open(kRunning);
    ASSERT_TRUE(wait_for_frames(3)) << "status: " << status();
    ASSERT_TRUE(wait_for_state([](const json& s) { return s["paused"] == false; }, 5s));

    // Only this run's latencies: the page appends to the array it exposes.
    browser_->evaluate("window.shoal.stats.latencies_ms.length = 0");
    const json console_before = get("/api/v1/console");
    ASSERT_TRUE(console_before.is_object());
    const long frames_before = frames();
    const auto start = Clock::now();
    int moves = 0;
    for (auto next = start; Clock::now() - start < kDuration; next += kMoveEvery) {
        std::this_thread::sleep_until(next);
        // Back and forth over the plots (the middle column): a hover line that moves each time.
        browser_->move_mouse(760.0 + 8.0 * (moves % 10), 450.0);
        ++moves;
    }
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const json stats = browser_->evaluate("window.shoal.stats");
    const long drawn = stats["frames"].get<long>() - frames_before;
    const std::vector<double> latencies = stats["latencies_ms"].get<std::vector<double>>();
    const std::vector<double> decodes = stats["decode_ms"].get<std::vector<double>>();
    const json state = get("/api/v1/state"), console_after = get("/api/v1/console");
    ASSERT_TRUE(console_after.is_object());
    ASSERT_FALSE(latencies.empty())
        << "no input-to-frame latency was recorded for " << moves << " mouse moves";

    const double fps = static_cast<double>(drawn) / elapsed;
    const double median = percentile(latencies, 0.5), p95 = percentile(latencies, 0.95);
    std::ostringstream report;
    report << std::fixed << std::setprecision(1) << "web console, paper mission at real time, "
           << kViewportWidth << "x" << kCanvasHeight << " canvas, " << elapsed << " s:\n"
           << "  frames drawn in the page: " << drawn << " = " << fps
           << " fps (the page's own figure: " << stats["fps"].get<double>() << " fps)\n"
           << "  input-to-frame latency over " << latencies.size() << " of " << moves
           << " mouse moves: median " << median << " ms, p95 " << p95 << " ms, max "
           << percentile(latencies, 1.0) << " ms\n"
           << "  in the page, from a frame's headers to its picture drawn: median "
           << (decodes.empty() ? 0.0 : percentile(decodes, 0.5)) << " ms\n"
           << "  server: "
           << console_after["frames_drawn"].get<long>() - console_before["frames_drawn"].get<long>()
           << " frames drawn, "
           << console_after["frames_sent"].get<long>() - console_before["frames_sent"].get<long>()
           << " sent; last frame " << console_after["render_ms"].get<double>()
           << " ms to draw, read back and encode\n"
           << "  simulation: t = " << state["t"].get<double>() << " s, measured rtf "
           << state["measured_rtf"].get<double>() << "\n";
    std::cout << report.str();
    RecordProperty("fps", std::to_string(fps));
    RecordProperty("latency_median_ms", std::to_string(median));
    RecordProperty("latency_p95_ms", std::to_string(p95));
}

// The replay console (`shoal replay FILE --headless`) as a person scrubs it: a session recorded
// by `shoal serve --record` (150 samples, a live offset edit at t = 75 s, 250 more), its page
// opened, the timeline's slider grabbed at the start and dragged to the middle. While the button is
// still down the cursor is there, the page shows it, and the API serves that sample; the screenshot
// then is docs/images/replay-scrub.png (written as replay-scrub.png in the working directory).
TEST_F(WebConsole, ReplayScrubbedToTheMiddleServesTheSampleThere) {
    const std::string file = (std::filesystem::temp_directory_path() /
                              ("shoal-browser-replay-" + std::to_string(::getpid()) + ".mcap"))
                                 .string();
    {
        ServeOptions record = kPaused;
        record.record = file;
        ShoalServer live(record);
        const auto c = live.client();
        const auto step = [&](int samples) {
            return c
                ->Post("/api/v1/control",
                       R"({"action": "step", "unit": "sample", "count": )" +
                           std::to_string(samples) + "}",
                       "application/json")
                ->status;
        };
        ASSERT_EQ(step(150), 200);
        ASSERT_EQ(c->Put("/api/v1/followers/AUV1/offset", R"({"offset": [0, 35, 0, 0, 0]})",
                         "application/json")
                      ->status,
                  200);
        ASSERT_EQ(step(250), 200);
    }  // SIGTERM: the recording is closed
    ServeOptions replay = kPaused;
    replay.replay = file;
    server_ = std::make_unique<ShoalServer>(replay);
    browser_ = std::make_unique<Chromium>();
    browser_->navigate(server_->url() + "/");
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    ASSERT_EQ(get("/api/v1/state")["t"], 0.0) << "a replay opens at its first sample";

    const json widgets = get("/api/v1/console/widgets");
    ASSERT_TRUE(widgets["widgets"].contains("timeline.slider")) << widgets.dump();
    ASSERT_TRUE(widgets["widgets"].contains("timeline.mark[0]")) << "the edit is marked";
    for (const char* run_button : {"mission.start", "mission.pause", "mission.step",
                                   "mission.step_sample", "mission.reset"}) {
        EXPECT_FALSE(widgets["widgets"].contains(run_button))
            << run_button << ": a replay's time is its timeline's";
    }
    const json slider = widgets["widgets"]["timeline.slider"];
    const double y = slider["y"].get<double>() + slider["h"].get<double>() / 2;
    const double x0 = slider["x"].get<double>() + 4;
    const double middle = slider["x"].get<double>() + slider["w"].get<double>() / 2;
    const auto mouse = [&](const char* type, double x, int buttons) {
        browser_->call("Input.dispatchMouseEvent", {{"type", type},
                                                    {"x", x},
                                                    {"y", y},
                                                    {"button", "left"},
                                                    {"buttons", buttons},
                                                    {"clickCount", 1}});
    };
    mouse("mouseMoved", x0, 0);
    mouse("mousePressed", x0, 1);
    for (int k = 1; k <= 10; ++k) {
        mouse("mouseMoved", x0 + (middle - x0) * k / 10.0, 1);
        std::this_thread::sleep_for(50ms);
    }
    // 400 samples over 200 s: the middle of the slider is t = 100 s, give or take its grab.
    EXPECT_TRUE(wait_for_state(
        [](const json& s) { return std::abs(s["t"].get<double>() - 100.0) <= 3.0; }, 10s))
        << get("/api/v1/state")["t"];
    ASSERT_TRUE(wait_for_still_picture()) << "status: " << status();
    const Image shot = browser_->screenshot();
    write_png(shot, "replay-scrub.png");
    mouse("mouseReleased", middle, 0);
    const json state = get("/api/v1/state");
    EXPECT_EQ(state["revision"], 2) << "past the edit";
    EXPECT_EQ(state["paused"], true);
    const auto refused = server_->client()->Put(
        "/api/v1/followers/AUV1/offset", R"({"offset": [0, 0, 0, 0, 0]})", "application/json");
    ASSERT_TRUE(refused);
    EXPECT_EQ(refused->status, 409);
    EXPECT_EQ(json::parse(refused->body)["error"]["message"], "replay is read-only");
    std::filesystem::remove(file);
}

}  // namespace
}  // namespace shoal::browser
