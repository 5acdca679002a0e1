// The scenario timeline strip under the mission bar (ui/timeline_strip.hpp): its layout alone
// (time to pixels, marks merged when they crowd), then the strip drawn on the link-loss mission
// 200 s in (the link taken down at 150 s applied, its restoration at 300 s planned) and driven
// through its real widgets: a planned action edited, a refusal shown in place, an applied one
// read-only, a new action planned at the run's time.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "tests/support/console_fixture.hpp"
#include "tests/support/golden.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/image.hpp"
#include "ui/platform/offscreen.hpp"
#include "ui/timeline_marks.hpp"
#include "ui/timeline_strip.hpp"

using namespace shoal;

namespace {

TEST(TimelineMarks, TimeMapsOntoTheStripAndBackClampedToItsEnds) {
    const StripScale s{0.0, 800.0, 100.0f, 900.0f};
    EXPECT_FLOAT_EQ(s.x(0.0), 100.0f);
    EXPECT_FLOAT_EQ(s.x(400.0), 500.0f);
    EXPECT_FLOAT_EQ(s.x(800.0), 900.0f);
    EXPECT_FLOAT_EQ(s.x(-5.0), 100.0f) << "before the start: at the left end";
    EXPECT_FLOAT_EQ(s.x(1e9), 900.0f) << "after the end: at the right end";
    EXPECT_DOUBLE_EQ(s.t(500.0f), 400.0);
    EXPECT_DOUBLE_EQ(s.t(0.0f), 0.0);
    const StripScale empty{0.0, 0.0, 10.0f, 10.0f};  // no span, no width: no division by zero
    EXPECT_FLOAT_EQ(empty.x(3.0), 10.0f);
    EXPECT_DOUBLE_EQ(empty.t(50.0f), 0.0);
}

TEST(TimelineMarks, MarksFewPixelsApartMergeIntoOneThatCountsThem) {
    const StripScale s{0.0, 1000.0, 0.0f, 500.0f};  // 2 s a pixel
    // Given out of time order: the marks come out left to right.
    const std::vector<MarkItem> items = {{300.0, 1, false, 0}, {2.0, 0, true, 1},
                                         {0.0, 0, true, 2},    {4.0, 0, true, 3},
                                         {301.0, 6, false, 4}, {990.0, 4, true, 5}};
    const auto marks = cluster_marks(items, s, 6.0f);
    ASSERT_EQ(marks.size(), 3u);
    EXPECT_EQ(marks[0].entries, (std::vector<std::size_t>{2, 1, 3})) << "in time order";
    EXPECT_FLOAT_EQ(marks[0].x, 1.0f) << "at the mean of 0, 1 and 2 px";
    EXPECT_FLOAT_EQ(marks[0].x_min, 0.0f);
    EXPECT_FLOAT_EQ(marks[0].x_max, 2.0f);
    EXPECT_EQ(marks[0].kind, 0) << "one kind: its colour";
    EXPECT_EQ(marks[0].fill, MarkFill::filled) << "all applied";
    EXPECT_EQ(marks[1].entries, (std::vector<std::size_t>{0, 4}));
    EXPECT_EQ(marks[1].kind, -1) << "two kinds: no single colour";
    EXPECT_EQ(marks[1].fill, MarkFill::hollow) << "all planned";
    EXPECT_EQ(marks[2].entries, (std::vector<std::size_t>{5}));
    EXPECT_FLOAT_EQ(marks[2].x, 495.0f);
}

TEST(TimelineMarks, AThousandActionsStayAFewLegibleMarks) {
    // Ten bursts of 100 actions (0.01 s apart) every 100 s on a 1000 px strip: ten marks of a
    // hundred each, more than the gap apart, every action in exactly one, the applied half (the
    // first 500) filled and the rest hollow.
    const StripScale s{0.0, 1000.0, 0.0f, 1000.0f};
    std::vector<MarkItem> items;
    for (std::size_t k = 0; k < 1000; ++k)
        items.push_back({100.0 * double(k / 100) + 0.01 * double(k % 100), int(k % 3), k < 500, k});
    const auto marks = cluster_marks(items, s, 6.0f);
    ASSERT_EQ(marks.size(), 10u);
    for (std::size_t k = 0; k < marks.size(); ++k) {
        EXPECT_EQ(marks[k].entries.size(), 100u) << "mark " << k;
        EXPECT_EQ(marks[k].kind, -1) << "three kinds in each burst";
        EXPECT_EQ(marks[k].fill, k < 5 ? MarkFill::filled : MarkFill::hollow) << "mark " << k;
        if (k > 0) EXPECT_GT(marks[k].x_min - marks[k - 1].x_max, 6.0f) << "mark " << k;
    }
}

TEST(TimelineMarks, ALongSeriesIsOneBarOverItsSpan) {
    // 200 actions 1.5 s apart from 500 s, 2.5 px apart on this strip: one mark from the first
    // to the last, not two hundred overlapping dots with their counts.
    const StripScale s{0.0, 800.0, 0.0f, 1333.0f};
    std::vector<MarkItem> items;
    for (std::size_t k = 0; k < 200; ++k) items.push_back({500.0 + 1.5 * double(k), 8, false, k});
    items.push_back({100.0, 6, true, 200});
    const auto marks = cluster_marks(items, s, 6.0f);
    ASSERT_EQ(marks.size(), 2u);
    EXPECT_EQ(marks[1].entries.size(), 200u);
    EXPECT_NEAR(marks[1].x_min, s.x(500.0), 1e-3);
    EXPECT_NEAR(marks[1].x_max, s.x(500.0 + 1.5 * 199), 1e-3);
    EXPECT_EQ(mark_at(marks, s.x(650.0), 5.0f), 1) << "anywhere over the bar is the bar";
}

TEST(TimelineMarks, TheMarkUnderTheMouseIsTheNearestWithinReach) {
    std::vector<StripMark> marks(3);
    marks[0].x = marks[0].x_min = marks[0].x_max = 10;
    marks[1].x = marks[1].x_min = marks[1].x_max = 30;
    marks[2].x = marks[2].x_min = marks[2].x_max = 37;
    EXPECT_EQ(mark_at(marks, 12, 5), 0);
    EXPECT_EQ(mark_at(marks, 35, 5), 2);
    EXPECT_EQ(mark_at(marks, 20, 5), -1);
    EXPECT_EQ(mark_at({}, 20, 5), -1);
}

// ---- the strip drawn ---------------------------------------------------------------------------

Mission link_loss() {
    return load_mission_file(SHOAL_SOURCE_DIR "/missions/faults/link-loss.json");
}

class TimelineStripInput : public ConsoleDriver {
  protected:
    void SetUp() override { start(link_loss(), 200.0); }
    std::optional<Rect> find(const std::string& name) const {
        return console_->widgets().find(name);
    }
    // A click, and one frame more: what the click did shows in the frame after it.
    void click(ImVec2 at) {
        ConsoleDriver::click(at);
        frames(1);
    }
    // Clicks the field, selects all it holds and types `text` over it.
    void type_over(const std::string& field, const std::string& text) {
        click(centre(field));
        ImGuiIO& io = ImGui::GetIO();
        io.KeyCtrl = true;
        io.KeysDown[io.KeyMap[ImGuiKey_A]] = true;
        frames(1);
        io.KeysDown[io.KeyMap[ImGuiKey_A]] = false;
        io.KeyCtrl = false;
        for (const char c : text) io.AddInputCharacter(static_cast<unsigned>(c));
        frames(2);
    }
    const command::EditMission* only_edit() const {
        EXPECT_EQ(sink_.commands.size(), 1u);
        return sink_.commands.size() == 1 ? std::get_if<command::EditMission>(&sink_.commands[0])
                                          : nullptr;
    }
};

TEST_F(TimelineStripInput, TheMarksSitAtTheirTimesAroundTheRunsTime) {
    const auto track = find("strip.track");
    ASSERT_TRUE(track.has_value());
    const auto down = find("strip.mark[0]"), up = find("strip.mark[1]"), now = find("strip.now");
    ASSERT_TRUE(down && up && now);
    EXPECT_FALSE(find("strip.mark[2]").has_value()) << "two actions, two marks";
    const auto mid = [](const Rect& r) { return 0.5f * (r.min.x + r.max.x); };
    // 150 s, 200 s and 300 s of 800 s along the track.
    const float u_down = (mid(*down) - track->min.x) / track->width();
    const float u_now = (mid(*now) - track->min.x) / track->width();
    const float u_up = (mid(*up) - track->min.x) / track->width();
    EXPECT_NEAR(u_down, 150.0 / 800.0, 0.01);
    EXPECT_NEAR(u_now, 200.0 / 800.0, 0.01);
    EXPECT_NEAR(u_up, 300.0 / 800.0, 0.01);
    // Applied: filled in its kind's colour (warm: a link down); planned: hollow.
    // Sampled 2 px above the centre: inside the ring, clear of the track's middle line.
    const Image image = renderer_->read();
    const int y = int(0.5f * (down->min.y + down->max.y)) - 2;
    const std::uint8_t* applied = image.pixel(int(mid(*down)), y);
    EXPECT_GT(applied[0], 180) << "the applied link_down is filled orange";
    const std::uint8_t* planned = image.pixel(int(mid(*up)), y);
    EXPECT_LT(planned[1], 120) << "the planned link_up is hollow";
}

TEST_F(TimelineStripInput, EditingAPlannedActionTakesItBackAndPlansTheNewOneInOneEdit) {
    click(centre("strip.mark[1]"));  // the planned link_up at 300 s
    ASSERT_TRUE(find("strip.editor.json").has_value()) << "a click opens the editor";
    ASSERT_TRUE(find("strip.editor.apply").has_value()) << "a planned action is editable";
    type_over("strip.editor.at", "350");
    click(centre("strip.editor.apply"));
    const auto* edit = only_edit();
    ASSERT_NE(edit, nullptr);
    const auto& timeline = edit->mission.timeline;
    ASSERT_EQ(timeline.size(), 2u) << "replaced, not added";
    EXPECT_EQ(timeline[1].action, ActionKind::link_up);
    EXPECT_DOUBLE_EQ(timeline[1].at, 350.0);
    EXPECT_EQ(timeline[1].to, 2);
    EXPECT_FALSE(find("strip.editor.json").has_value()) << "the editor closes once sent";
}

TEST_F(TimelineStripInput, ARefusalShowsItsReasonInPlaceAndSendsNothing) {
    click(centre("strip.mark[1]"));
    type_over("strip.editor.json", R"({"action": "link_up", "to": 9, "from": 0})");
    click(centre("strip.editor.apply"));
    EXPECT_TRUE(sink_.commands.empty()) << "a link AUV9 <- leader does not exist: refused";
    EXPECT_TRUE(find("strip.editor.refusal").has_value()) << "the reason is drawn in the editor";
    EXPECT_TRUE(find("strip.editor.json").has_value()) << "and the editor stays open";

    type_over("strip.editor.at", "120");  // before the run's time
    type_over("strip.editor.json", R"({"action": "link_up", "to": 2, "from": 0})");
    click(centre("strip.editor.apply"));
    EXPECT_TRUE(sink_.commands.empty()) << "an action cannot be planned in the past";
    EXPECT_TRUE(find("strip.editor.refusal").has_value());
}

TEST_F(TimelineStripInput, AnAppliedActionIsReadOnly) {
    click(centre("strip.mark[0]"));  // the link_down applied at 150 s
    EXPECT_TRUE(find("strip.editor.json").has_value());
    EXPECT_FALSE(find("strip.editor.apply").has_value());
    EXPECT_FALSE(find("strip.editor.delete").has_value());
}

TEST_F(TimelineStripInput, TakingBackAPlannedActionIsOneEdit) {
    click(centre("strip.mark[1]"));
    click(centre("strip.editor.delete"));
    const auto* edit = only_edit();
    ASSERT_NE(edit, nullptr);
    ASSERT_EQ(edit->mission.timeline.size(), 1u);
    EXPECT_EQ(edit->mission.timeline[0].action, ActionKind::link_down);
}

TEST_F(TimelineStripInput, TheAddButtonPlansAnActionOfTheKindPickedAtTheRunsTime) {
    click(centre("strip.add"));  // the first kind: link_down, AUV1 <- leader
    ASSERT_TRUE(find("strip.editor.json").has_value());
    click(centre("strip.editor.apply"));
    const auto* edit = only_edit();
    ASSERT_NE(edit, nullptr);
    const auto& timeline = edit->mission.timeline;
    ASSERT_EQ(timeline.size(), 3u);
    EXPECT_DOUBLE_EQ(timeline[1].at, runner_->snapshot()->t) << "between 150 s and 300 s";
    EXPECT_EQ(timeline[1].action, ActionKind::link_down);
    EXPECT_EQ(timeline[1].to, 1);
    EXPECT_EQ(timeline[2].action, ActionKind::link_up);
}

TEST_F(TimelineStripInput, ANewActionFollowsTheRunsTimeUntilItsTimeIsTyped) {
    click(centre("strip.add"));
    ASSERT_TRUE(runner_->run_command(command::Step{false, 150}).ok());  // the run goes on 1.5 s
    frames(2);
    click(centre("strip.editor.apply"));
    const auto* edit = only_edit();
    ASSERT_NE(edit, nullptr) << "planned at the run's time now, not refused as past";
    EXPECT_DOUBLE_EQ(edit->mission.timeline[1].at, runner_->snapshot()->t);
    EXPECT_NEAR(edit->mission.timeline[1].at, 201.5, 1e-9);
}

// The mission bar alone with its strip, 200 s into link-loss.
TEST(ConsoleSnapshot, MissionBarWithTheTimelineStripOnLinkLoss) {
    auto runner = runner_at(link_loss(), 200.0);
    RecordingCommands sink;
    Console console(*runner, sink, {"missions/faults/link-loss.json", PanelId::mission});
    const Image image = render_offscreen(console, 1000, 120);
    expect_matches_golden(image, "panel-mission-link-loss-t200");
    EXPECT_TRUE(sink.commands.empty()) << "drawing alone sends nothing";
}

}  // namespace
