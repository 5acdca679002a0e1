// The console's input and its scripting contract against a real `shoal serve --headless`:
// the freeze of a press at a fractional place (with the page as the viewer fetching frames),
// clicks from pages at devicePixelRatio 1, 1.25 and 2 and on a canvas scaled by CSS, the space
// bar and Enter sent as key_down, modifiers let go when the page loses the focus, widgets and
// current frames for a script that has no page (docs/api.md, "Web console").
#include <httplib.h>

#include <chrono>
#include <string>
#include <thread>

#include "tests/browser/console_page_test.hpp"

namespace shoal::browser {
namespace {

const ServeOptions kInputPaused{.paused = true}, kInputRunning{.paused = false};

class ConsoleInput : public ConsolePageTest {
  protected:
    // POST /api/v1/console/input; the seq of its last event (0, and a failure, when refused).
    std::uint64_t post_input(const json& events) {
        const auto r = server_->client()->Post("/api/v1/console/input",
                                               json{{"events", events}}.dump(), "application/json");
        if (!r || r->status != 200) {
            ADD_FAILURE() << "input " << events.dump() << ": " << (r ? r->body : "no answer");
            return 0;
        }
        return json::parse(r->body)["input_seq"].get<std::uint64_t>();
    }
    // Frames until one acknowledges input `seq` (its X-Input-Seq), for `timeout` at most.
    bool acknowledged(std::uint64_t seq, Chromium::Milliseconds timeout = 5s) {
        const auto deadline = Clock::now() + timeout;
        while (Clock::now() < deadline) {
            const auto r = server_->client()->Get("/api/v1/console/frame?after=0&viewer=script");
            if (r && r->status == 200 && std::stoull(r->get_header_value("X-Input-Seq")) >= seq)
                return true;
            std::this_thread::sleep_for(50ms);
        }
        return false;
    }
    // The centre of a widget in frame pixels, from /console/widgets, once a frame has it.
    Point frame_centre(const std::string& name) {
        const auto deadline = Clock::now() + 5s;
        json widgets = get("/api/v1/console/widgets");
        while (!(widgets.is_object() && widgets["widgets"].contains(name))) {
            if (Clock::now() >= deadline) {
                ADD_FAILURE() << name << " not among " << widgets.dump();
                return {-1, -1};
            }
            std::this_thread::sleep_for(100ms);
            widgets = get("/api/v1/console/widgets");
        }
        const json r = widgets["widgets"][name];
        return {r["x"].get<double>() + r["w"].get<double>() / 2,
                r["y"].get<double>() + r["h"].get<double>() / 2};
    }
    bool paused_is(bool paused) {
        return wait_for_state([&](const json& s) { return s["paused"] == paused; }, 10s);
    }
};

// The repro, as it was: the page fetches frames; a move to (414.5, 32), half a second,
// then a press and a release there, each its own request. X-Input-Seq stopped at the move.
TEST_F(ConsoleInput, APressAtAFractionalPlaceIsAcknowledged) {
    open(kInputPaused);
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    const std::uint64_t moved = post_input({{{"type", "mouse_move"}, {"x", 414.5}, {"y", 32}}});
    EXPECT_TRUE(acknowledged(moved));
    std::this_thread::sleep_for(500ms);
    post_input({{{"type", "mouse_down"}, {"x", 414.5}, {"y", 32}, {"button", 0}}});
    const std::uint64_t up =
        post_input({{{"type", "mouse_up"}, {"x", 414.5}, {"y", 32}, {"button", 0}}});
    EXPECT_TRUE(acknowledged(up)) << "the press and the release were never applied";
    EXPECT_TRUE(paused_is(false)) << "(414.5, 32) is on Start: the run starts";
    // Later input still takes effect: Pause, pressed at another fractional place, pauses.
    const Point pause = frame_centre("mission.pause");
    const json at = {{"x", pause.x + 0.75}, {"y", pause.y + 0.25}, {"button", 0}};
    post_input({{{"type", "mouse_move"}, {"x", pause.x + 0.75}, {"y", pause.y + 0.25}}});
    std::this_thread::sleep_for(300ms);
    json down = at, release = at;
    down["type"] = "mouse_down", release["type"] = "mouse_up";
    post_input(json::array({down}));
    EXPECT_TRUE(acknowledged(post_input(json::array({release}))));
    EXPECT_TRUE(paused_is(true)) << "the click reached Pause";
}

// A page on a HiDPI screen or zoomed, or a canvas CSS scales, sends fractional coordinates.
struct PageScale {
    const char* name;
    double device_scale;
    const char* canvas_css;  // a style for the canvas, empty for none
};

class ConsoleInputAtScale : public ConsoleInput, public ::testing::WithParamInterface<PageScale> {};

TEST_P(ConsoleInputAtScale, ClicksOnStartAndPauseLand) {
    open(kInputPaused, ChromiumOptions{1600, 924, GetParam().device_scale});
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    EXPECT_EQ(browser_->evaluate("window.devicePixelRatio").get<double>(), GetParam().device_scale);
    if (*GetParam().canvas_css) {
        browser_->evaluate("document.getElementById('console').style.cssText += " +
                           json(GetParam().canvas_css).dump());
        const json width =
            browser_->evaluate("document.getElementById('console').getBoundingClientRect().width");
        ASSERT_NE(width.get<double>(), 1600.0) << "the canvas is scaled";
    }
    for (int round = 0; round < 2; ++round) {
        click_widget("mission.start");
        EXPECT_TRUE(paused_is(false)) << "round " << round << ": Start";
        click_widget("mission.pause");
        EXPECT_TRUE(paused_is(true)) << "round " << round << ": Pause";
    }
    const json console = get("/api/v1/console");
    EXPECT_TRUE(acknowledged(console["input_seq"].get<std::uint64_t>()))
        << "every event the page sent is acknowledged by a frame";
}

INSTANTIATE_TEST_SUITE_P(Pages, ConsoleInputAtScale,
                         ::testing::Values(PageScale{"dpr1", 1, ""}, PageScale{"dpr1_25", 1.25, ""},
                                           PageScale{"dpr2", 2, ""},
                                           PageScale{"css_scaled", 1,
                                                     "width: 1237px; height: 695.8px;"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST_F(ConsoleInput, TheSpaceBarAndEnterWorkAsKeyDown) {
    server_ = std::make_unique<ShoalServer>(kInputPaused);  // a script, no page
    post_input({{{"type", "key_down"}, {"key", " "}}, {{"type", "key_up"}, {"key", " "}}});
    EXPECT_TRUE(paused_is(false)) << "space starts";
    post_input({{{"type", "key_down"}, {"key", " "}}, {{"type", "key_up"}, {"key", " "}}});
    EXPECT_TRUE(paused_is(true)) << "and pauses";

    // Enter commits a typed offset: a double-click on AUV2's x, the text, Enter.
    const Point tab = frame_centre("tab.offsets");
    const auto click = [&](Point p) {
        return json::array({{{"type", "mouse_down"}, {"x", p.x}, {"y", p.y}, {"button", 0}},
                            {{"type", "mouse_up"}, {"x", p.x}, {"y", p.y}, {"button", 0}}});
    };
    EXPECT_TRUE(acknowledged(post_input(click(tab))));
    const Point field = frame_centre("offsets.o[1][0]");
    json events = click(field);
    for (const json& e : click(field)) events.push_back(e);
    events.push_back({{"type", "key_down"}, {"key", "a"}, {"ctrl", true}});
    events.push_back({{"type", "key_up"}, {"key", "a"}, {"ctrl", true}});
    events.push_back({{"type", "text"}, {"text", "31.5"}});
    events.push_back({{"type", "key_down"}, {"key", "Enter"}});
    events.push_back({{"type", "key_up"}, {"key", "Enter"}});
    EXPECT_TRUE(acknowledged(post_input(events)));
    const auto deadline = Clock::now() + 10s;
    json mission;
    do {
        mission = get("/api/v1/mission");
        std::this_thread::sleep_for(50ms);
    } while (mission["vehicles"]["followers"][1]["offset"][0] != 31.5 && Clock::now() < deadline);
    EXPECT_EQ(mission["vehicles"]["followers"][1]["offset"][0], 31.5) << "Enter committed it";
}

TEST_F(ConsoleInput, ModifiersAreLetGoWhenThePageLosesTheFocus) {
    open(kInputPaused);
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    browser_->call("Input.dispatchKeyEvent", {{"type", "rawKeyDown"},
                                              {"key", "Control"},
                                              {"code", "ControlLeft"},
                                              {"windowsVirtualKeyCode", 17},
                                              {"modifiers", 2}});
    const auto modifiers = [&] { return get("/api/v1/console")["modifiers"]; };
    const auto deadline = Clock::now() + 5s;
    while (modifiers() != json::array({"ctrl"}) && Clock::now() < deadline)
        std::this_thread::sleep_for(50ms);
    ASSERT_EQ(modifiers(), json::array({"ctrl"})) << "Ctrl is held";
    browser_->evaluate("window.dispatchEvent(new Event('blur'))");
    const auto released = Clock::now() + 5s;
    while (modifiers() != json::array() && Clock::now() < released)
        std::this_thread::sleep_for(50ms);
    EXPECT_EQ(modifiers(), json::array()) << "the page let Ctrl go when it lost the focus";
}

TEST_F(ConsoleInput, AHeldModifierIsLetGoAfterTheTimeout) {
    open(kInputPaused);  // the page keeps frames coming
    ASSERT_TRUE(wait_for_frames(1)) << "status: " << status();
    post_input({{{"type", "key_down"}, {"key", "Control"}, {"ctrl", true}}});
    std::this_thread::sleep_for(1s);
    EXPECT_EQ(get("/api/v1/console")["modifiers"], json::array({"ctrl"}));
    const auto deadline = Clock::now() + 10s;
    while (get("/api/v1/console")["modifiers"] != json::array() && Clock::now() < deadline)
        std::this_thread::sleep_for(100ms);
    EXPECT_EQ(get("/api/v1/console")["modifiers"], json::array())
        << "no key_up for longer than the timeout (5 s)";
}

TEST_F(ConsoleInput, WidgetsExistBeforeAnyViewerAsked) {
    server_ = std::make_unique<ShoalServer>(kInputPaused);
    const json widgets = get("/api/v1/console/widgets");
    ASSERT_TRUE(widgets.is_object());
    EXPECT_GT(widgets["frame_seq"].get<long>(), 0) << "drawn on demand";
    EXPECT_TRUE(widgets["widgets"].contains("mission.start")) << widgets.dump();
}

TEST_F(ConsoleInput, AFrameAfterZeroShowsTheRunNow) {
    server_ = std::make_unique<ShoalServer>(kInputRunning);
    const auto frame_time = [&] {
        const auto r = server_->client()->Get("/api/v1/console/frame?after=0&viewer=script");
        EXPECT_TRUE(r && r->status == 200);
        return r && r->status == 200 ? std::stod(r->get_header_value("X-Frame-Time")) : -1.0;
    };
    const double first = frame_time();
    std::this_thread::sleep_for(5s);  // longer than a viewer is remembered (3 s)
    const double later = frame_time();
    const double now = get("/api/v1/state")["t"].get<double>();
    EXPECT_GT(later, first + 3.0) << "the run went on; the frame must show it";
    EXPECT_NEAR(later, now, 1.0) << "a frame within a frame or two of the run";
}

}  // namespace
}  // namespace shoal::browser
