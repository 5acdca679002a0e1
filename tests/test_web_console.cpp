// The web console's server side: RemoteConsole draws the real console off-screen only
// while a viewer asks, sends a picture only when it changed, applies browser input to the real
// widgets (a click on Start starts the run, a press at a fractional place lands) and follows a
// resize; every input is acknowledged by a frame; the /console routes over real HTTP, with their
// errors and the token rule (the parser and the feed alone: tests/test_remote_input.cpp; the
// browser itself: tests/browser/).
#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/missions.hpp"
#include "ui/remote_console.hpp"
#include "web/api.hpp"
#include "web/server.hpp"

// After Eigen (through the headers above): httplib.h's <resolv.h> defines `_res`.
#include <httplib.h>

namespace shoal {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

struct Decoded {
    int width = 0, height = 0;
    std::vector<unsigned char> rgb;
};

Decoded decode_jpeg(const std::string& jpeg) {
    Decoded d;
    tjhandle h = tjInitDecompress();
    int subsampling = 0, colourspace = 0;
    const auto* data = reinterpret_cast<const unsigned char*>(jpeg.data());
    if (tjDecompressHeader3(h, data, jpeg.size(), &d.width, &d.height, &subsampling,
                            &colourspace) == 0) {
        d.rgb.resize(static_cast<std::size_t>(d.width) * d.height * 3);
        if (tjDecompress2(h, data, jpeg.size(), d.rgb.data(), d.width, 0, d.height, TJPF_RGB, 0) !=
            0)
            d = {};
    }
    tjDestroy(h);
    return d;
}

// ---- the console, drawn for a viewer ----------------------------------------------------------

class RemoteConsoleTest : public ::testing::Test {
  protected:
    RemoteConsoleTest() : runner_(paper_mission(), paused()) {}

    static RunnerOptions paused() {
        RunnerOptions o;
        o.start_paused = true;
        return o;
    }
    static RemoteConsoleOptions small() {
        RemoteConsoleOptions o;
        o.width = 1280;
        o.height = 720;
        return o;
    }

    // Asks, as a page does, until a frame passes `ok` or `limit` is over.
    template <class Ok>
    std::shared_ptr<const RemoteFrame> frame_where(RemoteConsole& console, Ok ok,
                                                   std::chrono::seconds limit = 10s) {
        std::uint64_t after = 0;
        const auto end = Clock::now() + limit;
        while (Clock::now() < end) {
            auto f = console.wait_frame(after, 500ms, "test");
            if (!f) continue;
            if (ok(*f)) return f;
            after = f->seq;
        }
        return nullptr;
    }

    Runner runner_;
};

TEST_F(RemoteConsoleTest, DrawsNothingUntilAViewerAsks) {
    RemoteConsole console(runner_, small());
    std::this_thread::sleep_for(400ms);
    EXPECT_EQ(console.status().frames_drawn, 0u) << "nobody watches: nothing is drawn";
    EXPECT_EQ(console.newest_frame(), nullptr);

    const auto frame = console.wait_frame(0, 10s, "test");
    ASSERT_NE(frame, nullptr) << console.status().unavailable;
    EXPECT_EQ(frame->seq, 1u);
    EXPECT_EQ(frame->width, 1280);
    EXPECT_EQ(frame->height, 720);
    const Decoded d = decode_jpeg(*frame->jpeg);
    ASSERT_EQ(d.width, 1280) << "the frame is a JPEG of the console's size";
    ASSERT_EQ(d.height, 720);
    int lo = 255, hi = 0;
    for (const unsigned char c : d.rgb) lo = std::min<int>(lo, c), hi = std::max<int>(hi, c);
    EXPECT_GT(hi - lo, 100) << "the console is drawn, not a blank picture";
    EXPECT_TRUE(frame->widgets.contains("mission.start")) << "the paused run offers Start";
    EXPECT_EQ(console.status().viewers, 1);
}

TEST_F(RemoteConsoleTest, DrawsOnlyWhileSomeoneWaitsForAFrame) {
    runner_.run_command(command::Start{});  // a running console changes every frame
    RemoteConsole console(runner_, small());
    ASSERT_NE(console.wait_frame(0, 10s, "test"), nullptr);
    const std::uint64_t drawn = console.status().frames_drawn;
    std::this_thread::sleep_for(500ms);
    // At most the frame that was being drawn as the wait ended (it may take long on a busy
    // machine); a console drawing for nobody would have drawn about thirty.
    EXPECT_LE(console.status().frames_drawn, drawn + 1)
        << "a viewer busy decoding its frame gets no frames made for nobody";
    ASSERT_NE(console.wait_frame(console.newest_frame()->seq, 5s, "test"), nullptr)
        << "asking again draws again";
}

TEST_F(RemoteConsoleTest, AStillPictureIsNotSentAgain) {
    RemoteConsole console(runner_, small());
    // A paused run with no input settles on one picture (the first frames still lay out).
    std::uint64_t newest = 0;
    // Until 600 ms pass without a new one (at most ten frames): waiting out the other timeouts
    // once the picture is still only cost the test its time.
    for (int k = 0; k < 10; ++k) {
        const auto f = console.wait_frame(newest, 600ms, "test");
        if (!f) break;
        newest = f->seq;
    }
    ASSERT_GT(newest, 0u);
    EXPECT_EQ(console.wait_frame(newest, 800ms, "test"), nullptr)
        << "nothing changed, so no new frame";
    EXPECT_GT(console.status().frames_drawn, newest)
        << "it kept drawing (slowly) to notice a change";
}

TEST_F(RemoteConsoleTest, AClickOnStartStartsTheRun) {
    RemoteConsole console(runner_, small());
    const auto first = frame_where(
        console, [](const RemoteFrame& f) { return f.widgets.contains("mission.start"); });
    ASSERT_NE(first, nullptr);
    const Rect r = first->widgets.at("mission.start");
    const float x = (r.min.x + r.max.x) / 2, y = (r.min.y + r.max.y) / 2;
    RemoteInput down, up;
    down.kind = RemoteInput::Kind::mouse_down;
    up.kind = RemoteInput::Kind::mouse_up;
    down.x = up.x = x;
    down.y = up.y = y;
    // A press and its release in one batch: the console spreads them over frames.
    const std::uint64_t seq = console.push_input({down, up});
    EXPECT_EQ(seq, 2u);
    const auto after =
        frame_where(console, [&](const RemoteFrame& f) { return f.input_seq >= seq; });
    ASSERT_NE(after, nullptr) << "a frame shows the click";
    const auto end = Clock::now() + 5s;
    while (runner_.snapshot()->paused && Clock::now() < end) std::this_thread::sleep_for(20ms);
    EXPECT_FALSE(runner_.snapshot()->paused) << "the click reached the Start button";
    EXPECT_NE(frame_where(console,
                          [](const RemoteFrame& f) { return f.widgets.contains("mission.pause"); }),
              nullptr)
        << "the running console offers Pause";
}

TEST_F(RemoteConsoleTest, FollowsAResize) {
    RemoteConsole console(runner_, small());
    ASSERT_NE(console.wait_frame(0, 10s, "test"), nullptr);
    RemoteInput resize;
    resize.kind = RemoteInput::Kind::resize;
    resize.width = 900;
    resize.height = 500;
    console.push_input({resize});
    const auto f = frame_where(console, [](const RemoteFrame& f) { return f.width == 900; });
    ASSERT_NE(f, nullptr);
    EXPECT_EQ(f->height, 500);
    EXPECT_EQ(decode_jpeg(*f->jpeg).width, 900);
    EXPECT_EQ(console.status().width, 900);
}

// The freeze a served console had: with a viewer fetching frames, a move to (414.5, 32), half a
// second, then a press and a release there in requests of their own. ImGui floors the pointer
// each frame, and the press waited for the pointer to be exactly where it was: X-Input-Seq
// stopped at the move for good. Now the press lands and every later input is applied.
TEST_F(RemoteConsoleTest, APressAtAFractionalPlaceIsApplied) {
    RemoteConsoleOptions o;  // 1600x900, as `shoal serve` draws it
    RemoteConsole console(runner_, o);
    std::atomic<bool> watching{true};
    std::thread viewer([&] {
        std::uint64_t after = 0;
        while (watching) {
            if (const auto f = console.wait_frame(after, 200ms, "page")) after = f->seq;
        }
    });
    const auto seq_shown = [&](std::uint64_t seq) {
        return frame_where(console, [&](const RemoteFrame& f) { return f.input_seq >= seq; });
    };
    RemoteInput move, down, up;
    move.kind = RemoteInput::Kind::mouse_move;
    down.kind = RemoteInput::Kind::mouse_down;
    up.kind = RemoteInput::Kind::mouse_up;
    move.x = down.x = up.x = 414.5f;
    move.y = down.y = up.y = 32.0f;
    EXPECT_NE(seq_shown(console.push_input({move})), nullptr);
    std::this_thread::sleep_for(500ms);
    console.push_input({down});
    const std::uint64_t last = console.push_input({up});
    EXPECT_NE(seq_shown(last), nullptr) << "the press and release were never applied";
    // (414.5, 32) is on Start at 1600x900: the run starts, as it stayed paused before.
    const auto started = Clock::now() + 5s;
    while (runner_.snapshot()->paused && Clock::now() < started) std::this_thread::sleep_for(20ms);
    EXPECT_FALSE(runner_.snapshot()->paused) << "the fractional click reached Start";

    // And later input still lands: Pause, pressed at another fractional place, pauses.
    const auto running = frame_where(
        console, [](const RemoteFrame& f) { return f.widgets.contains("mission.pause"); });
    ASSERT_NE(running, nullptr);
    const Rect r = running->widgets.at("mission.pause");
    down.x = up.x = move.x = (r.min.x + r.max.x) / 2 + 0.75f;
    down.y = up.y = move.y = (r.min.y + r.max.y) / 2 + 0.25f;
    console.push_input({move});
    std::this_thread::sleep_for(300ms);
    console.push_input({down});
    EXPECT_NE(seq_shown(console.push_input({up})), nullptr);
    const auto paused = Clock::now() + 5s;
    while (!runner_.snapshot()->paused && Clock::now() < paused) std::this_thread::sleep_for(20ms);
    EXPECT_TRUE(runner_.snapshot()->paused) << "the fractional click reached Pause";
    watching = false;
    viewer.join();
}

// Every input is acknowledged by a frame's input_seq, also when it changes nothing on screen;
// the sender of input counts as a viewer, so a script needs no page.
TEST_F(RemoteConsoleTest, InputIsAcknowledgedEvenWhenThePictureStaysTheSame) {
    RemoteConsole console(runner_, small());
    RemoteInput away;
    away.kind = RemoteInput::Kind::leave;
    const std::uint64_t seq = console.push_input({away});
    const auto shown =
        frame_where(console, [&](const RemoteFrame& f) { return f.input_seq >= seq; });
    ASSERT_NE(shown, nullptr);
    const std::uint64_t again = console.push_input({away});
    const auto acknowledged = console.wait_frame(shown->seq, 3s, "test");
    ASSERT_NE(acknowledged, nullptr) << "the same picture, but newer input: a frame says so";
    EXPECT_EQ(acknowledged->input_seq, again);
    EXPECT_EQ(acknowledged->jpeg, shown->jpeg) << "the picture is shared, not encoded again";
}

TEST_F(RemoteConsoleTest, TheSpaceBarStartsTheRunWithoutAViewer) {
    RemoteConsole console(runner_, small());
    console.push_input(parse_remote_input(json::parse(R"({"events": [
        {"type": "key_down", "key": " "}, {"type": "key_up", "key": " "}]})")));
    const auto end = Clock::now() + 10s;
    while (runner_.snapshot()->paused && Clock::now() < end) std::this_thread::sleep_for(20ms);
    EXPECT_FALSE(runner_.snapshot()->paused) << "a key_down of space is the space bar";
}

// A frame from before the viewers went is not an answer to `after=0`: it is drawn anew.
TEST(RemoteConsoleFreshness, AFrameAfterZeroShowsTheRunNow) {
    RunnerOptions running;
    running.start_paused = false;
    running.rtf = 4.0;
    Runner runner(paper_mission(), running);
    RemoteConsoleOptions o;
    o.width = 640;
    o.height = 360;
    o.viewer_timeout = 200ms;
    RemoteConsole console(runner, o);
    const auto first = console.wait_frame(0, 10s, "test");
    ASSERT_NE(first, nullptr);
    std::this_thread::sleep_for(1500ms);  // nobody watches: nothing is drawn
    const auto later = console.wait_frame(0, 10s, "test");
    ASSERT_NE(later, nullptr);
    const double now = runner.snapshot()->t;
    EXPECT_GT(later->t, first->t + 3.0) << "the run went on by 6 s; the frame must show that";
    EXPECT_NEAR(later->t, now, 1.0) << "within a frame or two of the run";
}

TEST(RemoteConsoleOptionsCheck, RefusesASizeOutOfRange) {
    Runner runner(paper_mission(), RunnerOptions{});
    RemoteConsoleOptions o;
    o.width = 100;
    EXPECT_THROW(RemoteConsole(runner, o), std::invalid_argument);
}

// ---- the routes over HTTP, against a stand-in console -----------------------------------------

class FakeConsole final : public ConsoleService {
  public:
    std::string unavailable_reason() const override { return reason; }
    std::shared_ptr<const ConsoleFrame> wait_frame(std::uint64_t after, std::chrono::milliseconds,
                                                   const std::string& viewer) override {
        viewers.push_back(viewer);
        return after < frame->seq ? frame : nullptr;
    }
    std::uint64_t push_input(const json& batch) override {
        if (batch.at("events").empty()) throw ConsoleInputError("events", "no events");
        batches.push_back(batch);
        return 41 + batch.at("events").size();
    }
    json widgets() const override {
        return {{"frame_seq", 7}, {"widgets", {{"mission.start", {{"x", 1}}}}}};
    }
    json status() const override { return {{"available", true}, {"viewers", 1}}; }

    std::string reason;
    std::shared_ptr<const ConsoleFrame> frame = std::make_shared<const ConsoleFrame>(ConsoleFrame{
        7, 3, 640, 480, std::make_shared<const std::string>("\xff\xd8 jpeg bytes", 13), 12.5});
    std::vector<std::string> viewers;
    std::vector<json> batches;
};

class ConsoleRoutes : public ::testing::Test {
  protected:
    explicit ConsoleRoutes(std::string token = "", bool with_console = true)
        : runner_(paper_mission(), RunnerOptions{}),
          server_(runner_, options(token, with_console)),
          client_("127.0.0.1", server_.bound_port()) {
        client_.set_read_timeout(5, 0);
    }
    ServerOptions options(const std::string& token, bool with_console) {
        ServerOptions o;
        o.port = 0;
        o.token = token;
        o.console = with_console ? &console_ : nullptr;
        return o;
    }
    static json error_of(const httplib::Result& r) { return json::parse(r->body).at("error"); }

    FakeConsole console_;
    Runner runner_;
    HttpServer server_;
    httplib::Client client_;
};

TEST_F(ConsoleRoutes, PageFramesInputWidgetsAndStatus) {
    const auto page = client_.Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_EQ(page->get_header_value("Content-Type"), "text/html; charset=utf-8");
    for (const char* part :
         {"<canvas id=\"console\"", "id=\"status\"", "/api/v1/openapi.json",
          "/api/v1/console/frame", "/api/v1/console/input", "id=\"token-form\""}) {
        EXPECT_NE(page->body.find(part), std::string::npos) << part;
    }
    EXPECT_EQ(client_.Get("/console")->body, page->body);

    const auto frame = client_.Get("/api/v1/console/frame?after=0&viewer=page1");
    ASSERT_TRUE(frame);
    EXPECT_EQ(frame->status, 200);
    EXPECT_EQ(frame->get_header_value("Content-Type"), "image/jpeg");
    EXPECT_EQ(frame->body, *console_.frame->jpeg);
    EXPECT_EQ(frame->get_header_value("X-Frame-Seq"), "7");
    EXPECT_EQ(frame->get_header_value("X-Input-Seq"), "3");
    EXPECT_EQ(frame->get_header_value("X-Frame-Time"), "12.5");
    EXPECT_EQ(frame->get_header_value("X-Frame-Width"), "640");
    EXPECT_EQ(frame->get_header_value("X-Frame-Height"), "480");
    EXPECT_EQ(frame->get_header_value("Cache-Control"), "no-store");
    EXPECT_EQ(console_.viewers.back(), "page1");

    const auto none = client_.Get("/api/v1/console/frame?after=7&wait_ms=0");
    ASSERT_TRUE(none);
    EXPECT_EQ(none->status, 204) << "nothing newer than the frame the page has";

    const auto input = client_.Post("/api/v1/console/input", R"({"events":[{"type":"leave"}]})",
                                    "application/json");
    ASSERT_TRUE(input);
    EXPECT_EQ(input->status, 200) << input->body;
    EXPECT_EQ(json::parse(input->body).at("input_seq"), 42);
    ASSERT_EQ(console_.batches.size(), 1u);

    const auto widgets = client_.Get("/api/v1/console/widgets");
    ASSERT_TRUE(widgets);
    EXPECT_EQ(json::parse(widgets->body).at("frame_seq"), 7);
    EXPECT_EQ(json::parse(client_.Get("/api/v1/console")->body).at("available"), true);
}

TEST_F(ConsoleRoutes, RefusalsSayWhatAndWhere) {
    auto r = client_.Get("/api/v1/console/frame?after=seven");
    EXPECT_EQ(r->status, 400);
    EXPECT_EQ(error_of(r).at("path"), "after");
    r = client_.Get("/api/v1/console/frame?wait_ms=60000");
    EXPECT_EQ(r->status, 400);
    EXPECT_EQ(error_of(r).at("path"), "wait_ms");
    r = client_.Get("/api/v1/console/frame?viewer=" + std::string(80, 'v'));
    EXPECT_EQ(r->status, 400);
    EXPECT_EQ(error_of(r).at("path"), "viewer");
    r = client_.Post("/api/v1/console/input", R"({"events":[]})", "application/json");
    EXPECT_EQ(r->status, 422);
    EXPECT_EQ(error_of(r).at("type"), "invalid_input");
    EXPECT_EQ(error_of(r).at("path"), "events");
    r = client_.Post("/api/v1/console/input", "{\"events\":", "application/json");
    EXPECT_EQ(r->status, 400);
    r = client_.Post("/api/v1/console/input", "events", "text/plain");
    EXPECT_EQ(r->status, 415);
    EXPECT_TRUE(console_.batches.empty()) << "nothing refused reached the console";

    console_.reason = "OSMesa is missing";
    r = client_.Get("/api/v1/console/frame");
    EXPECT_EQ(r->status, 503);
    EXPECT_EQ(error_of(r).at("type"), "console_unavailable");
    EXPECT_EQ(error_of(r).at("message"), "OSMesa is missing");
}

class ConsoleRoutesWithToken : public ConsoleRoutes {
  protected:
    ConsoleRoutesWithToken() : ConsoleRoutes("s3cret") {}
};

TEST_F(ConsoleRoutesWithToken, EveryConsoleRouteNeedsTheTokenButThePage) {
    EXPECT_EQ(client_.Get("/")->status, 200) << "the page itself asks for the token";
    for (const char* path :
         {"/api/v1/console", "/api/v1/console/frame", "/api/v1/console/widgets"}) {
        const auto r = client_.Get(path);
        EXPECT_EQ(r->status, 401) << path;
        EXPECT_EQ(error_of(r).at("path"), "Authorization") << path;
    }
    EXPECT_EQ(
        client_
            .Post("/api/v1/console/input", R"({"events":[{"type":"leave"}]})", "application/json")
            ->status,
        401);
    EXPECT_TRUE(console_.viewers.empty() && console_.batches.empty())
        << "nothing unauthorised reached the console";

    const httplib::Headers bearer = {{"Authorization", "Bearer s3cret"}};
    EXPECT_EQ(client_.Get("/api/v1/console/frame", bearer)->status, 200);
    EXPECT_EQ(client_
                  .Post("/api/v1/console/input", bearer, R"({"events":[{"type":"leave"}]})",
                        "application/json")
                  ->status,
              200);
}

class ConsoleRoutesWithoutConsole : public ConsoleRoutes {
  protected:
    ConsoleRoutesWithoutConsole() : ConsoleRoutes("", false) {}
};

TEST_F(ConsoleRoutesWithoutConsole, SayThereIsNone) {
    EXPECT_EQ(client_.Get("/")->status, 200) << "the page still loads, and says so itself";
    EXPECT_EQ(json::parse(client_.Get("/api/v1/console")->body).at("available"), false);
    for (const auto& r :
         {client_.Get("/api/v1/console/frame"), client_.Get("/api/v1/console/widgets"),
          client_.Post("/api/v1/console/input", R"({"events":[]})", "application/json")}) {
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 503);
        EXPECT_EQ(error_of(r).at("type"), "console_unavailable");
    }
}

}  // namespace
}  // namespace shoal
