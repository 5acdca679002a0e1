// The web console's input on its own (ui/remote_input.hpp): the parser refuses what the route
// does not accept, with the JSON path, non-finite numbers among it; the feed applies every event
// to an ImGui context within RemoteInputFeed::kFramesPerEvent frames whatever its coordinates
// (fractional, outside the canvas, negative), types the space bar's space, and lets modifiers go.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cfloat>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "ui/platform/offscreen.hpp"
#include "ui/remote_input.hpp"

namespace shoal {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

// ---- the parser -------------------------------------------------------------------------------

void expect_batch_refused(const json& batch, const std::string& path, const std::string& words) {
    try {
        parse_remote_input(batch);
        ADD_FAILURE() << batch.dump() << " was accepted";
    } catch (const RemoteInputError& e) {
        EXPECT_EQ(e.path, path) << batch.dump();
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
}

TEST(RemoteInputParse, AcceptsEveryEventType) {
    const auto events = parse_remote_input(json::parse(R"({"events": [
        {"type": "mouse_move", "x": 10, "y": 20.5},
        {"type": "mouse_down", "x": 10, "y": 20.5, "button": 1, "ctrl": true},
        {"type": "mouse_up", "x": 10, "y": 20.5, "button": 1},
        {"type": "wheel", "dx": 0, "dy": -3},
        {"type": "key_down", "key": "Enter"}, {"type": "key_up", "key": "F7", "shift": true},
        {"type": "text", "text": "3.5"}, {"type": "resize", "width": 800, "height": 600}, {"type": "leave"}]})"));
    ASSERT_EQ(events.size(), 9u);
    EXPECT_EQ(events[1].kind, RemoteInput::Kind::mouse_down);
    EXPECT_EQ(events[1].button, 1);
    EXPECT_TRUE(events[1].ctrl);
    EXPECT_FLOAT_EQ(events[0].y, 20.5f);
    EXPECT_GE(events[4].key, 0) << "Enter is a key ImGui knows";
    EXPECT_EQ(events[5].key, -1) << "F7 is not: it only carries its modifiers";
    EXPECT_EQ(events[6].text, "3.5");
    EXPECT_EQ(events[7].width, 800);
}

TEST(RemoteInputParse, RefusesWithThePath) {
    expect_batch_refused(json::array(), "", "object");
    expect_batch_refused({{"events", 3}}, "events", "array");
    expect_batch_refused({{"events", json::array()}, {"extra", 1}}, "extra", "unknown field");
    expect_batch_refused({{"events", {{{"type", "jump"}}}}}, "events[0].type",
                         "unknown event type 'jump'");
    expect_batch_refused({{"events", {{{"x", 1}}}}}, "events[0].type", "missing type");
    expect_batch_refused({{"events", {{{"type", "mouse_move"}, {"x", 1}}}}}, "events[0].y",
                         "missing y");
    expect_batch_refused(
        {{"events",
          {{{"type", "leave"}}, {{"type", "mouse_down"}, {"x", 1}, {"y", 1}, {"button", 7}}}}},
        "events[1].button", "button must be");
    expect_batch_refused({{"events", {{{"type", "resize"}, {"width", 100}, {"height", 600}}}}},
                         "events[0].width", "[320, 3840]");
    expect_batch_refused({{"events", {{{"type", "wheel"}, {"dx", 0}, {"dy", "up"}}}}},
                         "events[0].dy", "number");
    expect_batch_refused({{"events", {{{"type", "key_down"}, {"key", "a"}, {"ctrl", 1}}}}},
                         "events[0].ctrl", "true or false");
    expect_batch_refused({{"events", {{{"type", "text"}, {"text", std::string(300, 'a')}}}}},
                         "events[0].text", "256");
    expect_batch_refused({{"events", {{{"type", "leave"}, {"x", 1}}}}}, "events[0].x",
                         "unknown field");
}

TEST(RemoteInputParse, RefusesNonFiniteNumbers) {
    // JSON text cannot spell them; a batch built in C++ (the fuzz target's, a test's) can.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    expect_batch_refused({{"events", {{{"type", "mouse_move"}, {"x", nan}, {"y", 1}}}}},
                         "events[0].x", "number in");
    expect_batch_refused(
        {{"events", {{{"type", "mouse_down"}, {"x", 1}, {"y", -inf}, {"button", 0}}}}},
        "events[0].y", "number in");
    expect_batch_refused({{"events", {{{"type", "wheel"}, {"dx", inf}, {"dy", 0}}}}},
                         "events[0].dx", "number in");
    expect_batch_refused(json::parse(R"({"events": [{"type": "mouse_move", "x": 1e300, "y": 0}]})"),
                         "events[0].x", "number in");
}

TEST(RemoteInputParse, AcceptsFractionsAndPlacesOutsideTheCanvas) {
    const auto events = parse_remote_input(json::parse(R"({"events": [
        {"type": "mouse_move", "x": 414.5, "y": 32.25},
        {"type": "mouse_down", "x": -12.75, "y": 99999, "button": 0},
        {"type": "mouse_up", "x": -100000, "y": -0.5, "button": 0}]})"));
    ASSERT_EQ(events.size(), 3u);
    EXPECT_FLOAT_EQ(events[0].x, 414.5f);
    EXPECT_FLOAT_EQ(events[1].x, -12.75f);
    EXPECT_FLOAT_EQ(events[2].x, -100000.0f);
}

TEST(RemoteInputParse, TheSpaceBarTypesItsSpace) {
    const auto events = parse_remote_input(json::parse(R"({"events": [
        {"type": "key_down", "key": " "}, {"type": "key_up", "key": " "},
        {"type": "key_down", "key": "Enter"}]})"));
    EXPECT_EQ(events[0].key, ImGuiKey_Space);
    EXPECT_EQ(static_cast<int>(events[0].typed), ' ') << "a key_down of space types it";
    EXPECT_EQ(static_cast<int>(events[1].typed), 0) << "its release types nothing";
    EXPECT_EQ(events[2].key, ImGuiKey_Enter);
    EXPECT_EQ(static_cast<int>(events[2].typed), 0) << "Enter acts as a key, never as text";
}

// ---- the feed ---------------------------------------------------------------------------------

// An ImGui context with nothing in it: each frame records what ImGui saw at its NewFrame.
class RemoteInputFeedTest : public ::testing::Test {
  protected:
    struct Seen {
        ImVec2 pointer;
        bool left_down = false, space_down = false, ctrl = false;
        std::u32string typed;
    };

    RemoteInputFeedTest() : renderer_(800, 450) {}

    void push(RemoteInput e) { feed_.push(++seq_, std::move(e)); }
    static RemoteInput mouse(RemoteInput::Kind kind, float x, float y) {
        RemoteInput e;
        e.kind = kind;
        e.x = x, e.y = y;
        return e;
    }

    // One frame: the feed's input for it, then the frame; returns the newest seq applied.
    std::uint64_t frame(RemoteInputFeed::Clock::time_point now = RemoteInputFeed::Clock::now()) {
        ImGui::SetCurrentContext(renderer_.context());
        const std::uint64_t applied = feed_.apply(renderer_, now);
        renderer_.frame([&] {
            const ImGuiIO& io = ImGui::GetIO();
            Seen s;
            s.pointer = io.MousePos;
            s.left_down = io.MouseDown[0];
            s.space_down = io.KeysDown[io.KeyMap[ImGuiKey_Space]];
            s.ctrl = io.KeyCtrl;
            for (const ImWchar c : io.InputQueueCharacters) s.typed.push_back(c);
            seen_.push_back(s);
        });
        return applied;
    }

    // Frames until the feed is empty; fails when an event takes longer than the feed promises.
    void drain() {
        const std::uint64_t first = feed_.applied() + 1, last = seq_;
        for (std::uint64_t frames = 1; !feed_.empty(); ++frames) {
            const std::uint64_t applied = frame();
            const std::uint64_t due =
                std::min(last, first - 1 + frames / RemoteInputFeed::kFramesPerEvent);
            ASSERT_GE(applied, due)
                << "event " << applied + 1 << " not applied after " << frames << " frames";
        }
        frame();
    }

    OffscreenRenderer renderer_;
    RemoteInputFeed feed_;
    std::uint64_t seq_ = 0;
    std::vector<Seen> seen_;
};

// The freeze of a served console: a move to a fractional place, a pause, then a press and a
// release there. ImGui floors the pointer each frame, so "move the pointer to the press first"
// compared with io.MousePos waited for ever.
TEST_F(RemoteInputFeedTest, APressAtAFractionalPlaceLands) {
    using K = RemoteInput::Kind;
    push(mouse(K::mouse_move, 414.5f, 32));
    drain();
    for (int k = 0; k < 5; ++k) frame();  // the pointer rests, floored to (414, 32)
    EXPECT_EQ(seen_.back().pointer.x, 414.0f) << "ImGui floors the pointer";
    seen_.clear();
    push(mouse(K::mouse_down, 414.5f, 32));
    push(mouse(K::mouse_up, 414.5f, 32));
    drain();
    EXPECT_EQ(feed_.applied(), 3u);
    int pressed = 0;
    for (const Seen& s : seen_) {
        if (s.left_down) {
            ++pressed;
            EXPECT_EQ(s.pointer.x, 414.0f);
            EXPECT_EQ(s.pointer.y, 32.0f);
        }
    }
    EXPECT_EQ(pressed, 1) << "one frame saw the button down: a click ImGui sees";
}

TEST_F(RemoteInputFeedTest, EveryPlaceIsReachedWithinTheBound) {
    using K = RemoteInput::Kind;
    const ImVec2 places[] = {{0.5f, 0.5f},       {-3.75f, -100000},  {100000, 100000},
                             {799.999f, 449.5f}, {-0.25f, 10.0001f}, {800, 450},
                             {12, 12},           {12.5f, 12}};
    for (const ImVec2 p : places) {
        push(mouse(K::mouse_down, p.x, p.y));
        push(mouse(K::mouse_up, p.x, p.y));
        push(mouse(K::mouse_move, p.x + 0.5f, p.y - 0.5f));
        push(mouse(K::mouse_down, p.x + 0.5f, p.y - 0.5f));
        push(mouse(K::mouse_up, p.x + 0.5f, p.y - 0.5f));
    }
    RemoteInput leave;
    leave.kind = K::leave;
    push(leave);
    push(mouse(K::mouse_down, 3.5f, 4.5f));  // from outside: the pointer was taken away
    push(mouse(K::mouse_up, 3.5f, 4.5f));
    drain();
    EXPECT_EQ(feed_.applied(), seq_);
    int clicks = 0;
    for (std::size_t k = 1; k < seen_.size(); ++k)
        clicks += seen_[k].left_down && !seen_[k - 1].left_down;
    EXPECT_EQ(clicks, 2 * static_cast<int>(std::size(places)) + 1) << "every press was seen";
}

TEST_F(RemoteInputFeedTest, TheSpaceBarPressesSpaceAndTypesIt) {
    const auto events = parse_remote_input(json::parse(R"({"events": [
        {"type": "key_down", "key": " "}, {"type": "key_up", "key": " "}]})"));
    for (const RemoteInput& e : events) push(e);
    drain();
    ASSERT_GE(seen_.size(), 2u);
    EXPECT_TRUE(seen_[0].space_down);
    EXPECT_EQ(seen_[0].typed, U" ") << "the console's shortcuts read the character";
    EXPECT_FALSE(seen_[1].space_down);
    EXPECT_EQ(seen_[1].typed, U"") << "typed once";
}

TEST_F(RemoteInputFeedTest, TypedTextLetsCtrlGo) {
    const auto events = parse_remote_input(json::parse(R"({"events": [
        {"type": "key_down", "key": "Control", "ctrl": true}]})"));
    push(events[0]);
    drain();
    EXPECT_TRUE(seen_.back().ctrl) << "held until told otherwise";
    RemoteInput text;
    text.kind = RemoteInput::Kind::text;
    text.text = "7";
    push(text);
    drain();
    EXPECT_FALSE(seen_[seen_.size() - 2].ctrl)
        << "the page types text only without Ctrl: a lost key_up must not swallow it";
    EXPECT_EQ(seen_[seen_.size() - 2].typed, U"7");
}

TEST_F(RemoteInputFeedTest, AHeldModifierIsLetGoAfterTheTimeout) {
    const auto t0 = RemoteInputFeed::Clock::now();
    const auto events = parse_remote_input(json::parse(R"({"events": [
        {"type": "key_down", "key": "Control", "ctrl": true}]})"));
    push(events[0]);
    frame(t0);
    frame(t0 + RemoteInputFeed::kModifierTimeout - 1s);
    EXPECT_TRUE(seen_.back().ctrl) << "within the timeout it is held";
    frame(t0 + RemoteInputFeed::kModifierTimeout + 1s);
    EXPECT_FALSE(seen_.back().ctrl) << "no key_up came for longer than the timeout";
}

}  // namespace
}  // namespace shoal
