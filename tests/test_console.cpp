// The console: golden snapshots of the paper mission rendered off-screen through
// OSMesa, simple facts about where each panel is, input driven through the real ImGui widgets
// turned into exactly the commands expected, and the history the plots read.
//
// Golden images live in tests/golden/ and are regenerated only on request:
//     SHOAL_UPDATE_GOLDEN=1 build/shoal_tests --gtest_filter='Console*'   (or
//     scripts/update-golden.sh)
// A mismatch writes the image it got beside the test binary's working directory. The comparison
// (tests/support/golden.cpp) is the browser tests' too.
#include <gtest/gtest.h>
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"
#include "tests/support/console_fixture.hpp"
#include "tests/support/golden.hpp"
#include "tests/support/missions.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/layout.hpp"
#include "ui/platform/image.hpp"
#include "ui/platform/offscreen.hpp"
#include "ui/theme.hpp"

using namespace shoal;

namespace {

struct Stats {
    double mean[3] = {}, variance = 0;  // variance: of the luminance
};

Stats stats(const Image& image, Rect r) {
    Stats s;
    double sum = 0, sum_sq = 0;
    int count = 0;
    for (int y = static_cast<int>(r.min.y); y < static_cast<int>(r.max.y); ++y) {
        for (int x = static_cast<int>(r.min.x); x < static_cast<int>(r.max.x); ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            for (int c = 0; c < 3; ++c) s.mean[c] += p[c];
            const double l = 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2];
            sum += l, sum_sq += l * l, ++count;
        }
    }
    for (double& m : s.mean) m /= count;
    s.variance = sum_sq / count - (sum / count) * (sum / count);
    return s;
}

// Pixels within `tolerance` of `colour` in each channel.
int count_colour(const Image& image, Rect r, ImU32 colour, int tolerance) {
    const ImVec4 c = as_vec4(colour);
    const int rgb[3] = {static_cast<int>(c.x * 255 + 0.5f), static_cast<int>(c.y * 255 + 0.5f),
                        static_cast<int>(c.z * 255 + 0.5f)};
    int count = 0;
    for (int y = static_cast<int>(r.min.y); y < static_cast<int>(r.max.y); ++y) {
        for (int x = static_cast<int>(r.min.x); x < static_cast<int>(r.max.x); ++x) {
            const std::uint8_t* p = image.pixel(x, y);
            if (std::abs(p[0] - rgb[0]) <= tolerance && std::abs(p[1] - rgb[1]) <= tolerance &&
                std::abs(p[2] - rgb[2]) <= tolerance) {
                ++count;
            }
        }
    }
    return count;
}

// Every window's title bar is where the layout puts it (title colour, with text on it), nothing
// else is drawn just above it, and its content is not blank.
void expect_layout(const Image& image) {
    const ImVec2 display(static_cast<float>(image.width), static_cast<float>(image.height));
    const float title_h = 14.0f + 2 * 2.0f;  // font size + frame padding (ui/theme.cpp)
    for (const WindowInfo& w : windows()) {
        const Rect r = window_rect(w.id, display);
        const Rect title{{r.min.x + 1, r.min.y + 1}, {r.max.x - 1, r.min.y + title_h - 1}};
        const Stats t = stats(image, title);
        EXPECT_NEAR(t.mean[2], 77, 25)
            << w.title << ": no title bar colour at the top of its rectangle";
        EXPECT_GT(t.variance, 20.0) << w.title << ": no title text in its title bar";
        if (r.min.y > 4) {
            const Stats above =
                stats(image, Rect{{r.min.x + 4, r.min.y - 4}, {r.max.x - 4, r.min.y - 2}});
            EXPECT_LT(above.mean[2], 60)
                << w.title << ": a title bar above where the layout puts it";
        }
        const Rect content{{r.min.x + 4, r.min.y + title_h + 4}, {r.max.x - 4, r.max.y - 4}};
        EXPECT_GT(stats(image, content).variance, 50.0) << w.title << ": its content is blank";
    }
}

Image render(Console& console, int width = kConsoleWidth, int height = kConsoleHeight) {
    return render_offscreen(console, width, height);
}

}  // namespace

TEST(ConsoleSnapshot, PaperAtStart) {
    const Mission m = paper_mission();
    auto runner = runner_at(m, 0.0);
    RecordingCommands sink;
    Console console(*runner, sink, {"paper.json", std::nullopt});
    const Image image = render(console);
    ASSERT_EQ(image.width, kConsoleWidth);
    EXPECT_GT(stats(image, Rect{{0, 0}, {kConsoleWidth, kConsoleHeight}}).variance, 100.0)
        << "the image is uniform";
    expect_layout(image);
    expect_matches_golden(image, "console-paper-t0");
    EXPECT_TRUE(sink.commands.empty()) << "drawing alone sends nothing";
}

TEST(ConsoleSnapshot, PaperAtThirtySeconds) {
    const Mission m = paper_mission();
    auto runner = runner_at(m, 30.0);
    RecordingCommands sink;
    Console console(*runner, sink, {"missions/paper.json", std::nullopt});
    const Image image = render(console);
    expect_layout(image);
    // The plots have lines: every follower's colour shows in the plots panel, and in the view.
    const ImVec2 display(kConsoleWidth, kConsoleHeight);
    for (int i = 0; i < 5; ++i) {
        EXPECT_GT(
            count_colour(image, window_rect(WindowId::plots, display), follower_colour(i), 40), 300)
            << "no line of follower " << i + 1 << " in the plots";
        EXPECT_GT(
            count_colour(image, window_rect(WindowId::formation, display), follower_colour(i), 40),
            40)
            << "follower " << i + 1 << " missing from the formation view";
    }
    expect_matches_golden(image, "console-paper-t30");
}

// A fleet of a thousand ten seconds in: the fleet band in the plots, points in the
// formation view, the clipped tables, as an operator of a big fleet sees them.
TEST(ConsoleSnapshot, Fleet1000AtTenSeconds) {
    const Mission m = load_mission_file(SHOAL_SOURCE_DIR "/missions/scale/fleet-1000.json");
    auto runner = runner_at(m, 10.0);
    RecordingCommands sink;
    Console console(*runner, sink, {"missions/scale/fleet-1000.json", std::nullopt});
    const Image image = render(console);
    expect_layout(image);
    expect_matches_golden(image, "console-fleet-1000-t10");
    EXPECT_TRUE(sink.commands.empty()) << "drawing alone sends nothing";
}

TEST(ConsoleSnapshot, EveryPanelAlone) {
    const Mission m = paper_mission();
    auto runner = runner_at(m, 30.0);
    RecordingCommands sink;
    for (const PanelInfo& p : panels()) {
        SCOPED_TRACE(p.name);
        Console console(*runner, sink, {"missions/paper.json", p.id});
        const Image image = render(console, 800, 600);
        EXPECT_GT(stats(image, Rect{{4, 24}, {796, 596}}).variance, 50.0) << p.name << " is blank";
        expect_matches_golden(image, std::string("panel-") + p.name + "-t30");
    }
}

// Drives the real widgets: a click on a topology checkbox, then a double-click on an offset
// field, typing a value and Enter. The runner must get exactly those two edits.
class ConsoleInput : public ConsoleDriver {
  protected:
    void SetUp() override { start(paper_mission(), 0.0); }

    void press(int key) {
        ImGuiIO& io = ImGui::GetIO();
        io.KeysDown[io.KeyMap[key]] = true;
        frames(1);
        io.KeysDown[io.KeyMap[key]] = false;
        frames(1);
    }
};

TEST_F(ConsoleInput, LinkToggleAndOffsetEditBecomeExactlyTwoEdits) {
    const Mission original = paper_mission();
    ASSERT_EQ(link_weight(original.topology, 0, 2), 1.0)
        << "the test expects AUV1 to hear AUV3 in paper.json";

    click(centre("topology.a[0][2]"));
    ASSERT_EQ(sink_.commands.size(), 1u);
    const auto* link = std::get_if<command::EditMission>(&sink_.commands[0]);
    ASSERT_NE(link, nullptr) << "a checkbox click must send a live edit";
    Mission expected = original;
    set_link_weight(expected.topology, 0, 2, 0.0);
    EXPECT_EQ(mission_to_json(link->mission), mission_to_json(expected))
        << "the edit differs in that link only";
    EXPECT_EQ(link->if_revision, runner_->revision()) << "the edit names the revision it builds on";

    click(centre("tab.offsets"));
    const ImVec2 field = centre("offsets.o[1][0]");  // AUV2, x
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = field;
    frames(1);
    for (int k = 0; k < 2; ++k) {  // a double-click turns the drag field into a text field
        io.MouseDown[0] = true;
        frames(1);
        io.MouseDown[0] = false;
        frames(1);
    }
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
    for (const char c : std::string("31.5")) io.AddInputCharacter(static_cast<unsigned>(c));
    frames(1);
    ASSERT_EQ(sink_.commands.size(), 1u) << "typing alone sends nothing; Enter does";
    press(ImGuiKey_Enter);

    ASSERT_EQ(sink_.commands.size(), 2u);
    const auto* offset = std::get_if<command::EditMission>(&sink_.commands[1]);
    ASSERT_NE(offset, nullptr);
    expected.vehicles.followers[1].offset[0] = 31.5;
    EXPECT_EQ(mission_to_json(offset->mission), mission_to_json(expected))
        << "the second edit builds on the first and differs in that offset only";
}

TEST_F(ConsoleInput, DraggingASlotMovesThatOffset) {
    const Mission original = paper_mission();
    const ImVec2 slot = centre("formation.slot[2]");  // AUV3, o = (-25, 0)
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = slot;
    frames(1);
    io.MouseDown[0] = true;
    frames(1);
    for (int k = 1; k <= 8; ++k) {  // 40 px to the right: east, +y
        io.MousePos = ImVec2(slot.x + 5.0f * k, slot.y);
        frames(1);
    }
    EXPECT_TRUE(sink_.commands.empty()) << "nothing is sent while dragging";
    io.MouseDown[0] = false;
    frames(1);
    ASSERT_EQ(sink_.commands.size(), 1u);
    const auto* edit = std::get_if<command::EditMission>(&sink_.commands[0]);
    ASSERT_NE(edit, nullptr);
    const auto& moved = edit->mission.vehicles.followers[2].offset;
    EXPECT_EQ(moved[0], original.vehicles.followers[2].offset[0])
        << "a drag to the east leaves x (north) alone";
    EXPECT_GT(moved[1], original.vehicles.followers[2].offset[1] + 1.0) << "and moves y (east)";
    Mission expected = original;
    expected.vehicles.followers[2].offset[1] = moved[1];
    EXPECT_EQ(mission_to_json(edit->mission), mission_to_json(expected))
        << "only that offset changes";
}

TEST_F(ConsoleInput, UnreachableTopologyIsRefusedInPlaceAndNotSent) {
    click(centre("topology.leader[0]"));  // AUV2 still hears the leader: fine
    ASSERT_EQ(sink_.commands.size(), 1u);
    click(centre("topology.leader[1]"));  // now nobody hears the leader
    EXPECT_EQ(sink_.commands.size(), 1u)
        << "an edit leaving followers unreachable must not be sent";
    EXPECT_TRUE(console_->widgets().find("topology.refusal").has_value())
        << "the reason is shown in place";
    EXPECT_EQ(link_weight(console_->state().mission.topology, 1, kLeaderSender), 1.0)
        << "the refused link stays as it was";
}

TEST_F(ConsoleInput, OpenReplacesTheMissionAndSaveWritesIt) {
    const std::string other = SHOAL_SOURCE_DIR "/missions/paper-topology-b-noise.json";
    click(centre("mission.path"));
    ImGuiIO& io = ImGui::GetIO();
    io.KeyCtrl = true;
    io.KeysDown[io.KeyMap[ImGuiKey_A]] = true;  // select the path there, then type over it
    frames(1);
    io.KeysDown[io.KeyMap[ImGuiKey_A]] = false;
    io.KeyCtrl = false;
    for (const char c : other) io.AddInputCharacter(static_cast<unsigned>(c));
    frames(1);
    click(centre("mission.open"));
    ASSERT_EQ(sink_.commands.size(), 1u);
    const auto* replace = std::get_if<command::ReplaceMission>(&sink_.commands[0]);
    ASSERT_NE(replace, nullptr) << "Open sends the file's mission as a replacement";
    EXPECT_EQ(mission_to_json(replace->mission), mission_to_json(load_mission_file(other)));

    click(centre("mission.save"));
    ASSERT_EQ(sink_.saved.size(), 1u);
    EXPECT_EQ(sink_.saved[0].second, other);
    EXPECT_EQ(mission_to_json(sink_.saved[0].first), mission_to_json(replace->mission))
        << "Save writes the mission the console now shows";
}

TEST_F(ConsoleInput, SpaceBarSendsStart) {
    ImGui::GetIO().AddInputCharacter(' ');
    frames(1);
    ASSERT_EQ(sink_.commands.size(), 1u);
    EXPECT_TRUE(std::holds_alternative<command::Start>(sink_.commands[0]));
}

// A well-formed expression that validate_mission refuses (a delay below zero before t = 1 s):
// nothing is sent, the field keeps "t - 1" in red with the reason beside it, the mission bar says
// "refused"; Escape gives the field back its value.
TEST_F(ConsoleInput, ARefusedEditKeepsItsTextAndSaysWhyBesideIt) {
    ImGuiIO& io = ImGui::GetIO();
    click(centre("delays.global.expression"));
    io.KeyCtrl = true;
    press(ImGuiKey_A);  // select all, then type over it
    io.KeyCtrl = false;
    for (const char c : std::string("t - 1")) io.AddInputCharacter(static_cast<unsigned>(c));
    frames(1);
    press(ImGuiKey_Enter);
    frames(2);
    EXPECT_TRUE(sink_.commands.empty()) << "a refused edit is not sent";
    const auto reason = console_->widgets().find("delays.global.expression.refusal");
    ASSERT_TRUE(reason.has_value()) << "the reason is drawn beside the field";
    const auto field = console_->widgets().find("delays.global.expression");
    ASSERT_TRUE(field.has_value());
    EXPECT_GE(reason->min.x, field->max.x) << "beside it, not rows below";
    EXPECT_LT(std::abs(reason->min.y - field->min.y), field->height());
    const Image image = renderer_->read();
    const std::uint8_t* inside =
        image.pixel(static_cast<int>(field->min.x) + 3, static_cast<int>(field->min.y) + 3);
    EXPECT_GT(inside[0], inside[1] + 30) << "the field is red";
    ASSERT_FALSE(console_->state().messages.empty());
    const ConsoleMessage& bar = console_->state().messages.back();
    EXPECT_FALSE(bar.ok);
    EXPECT_NE(bar.text.find("edit refused: channel.delay.expression"), std::string::npos)
        << bar.text;

    press(ImGuiKey_Escape);
    frames(1);
    EXPECT_FALSE(console_->widgets().find("delays.global.expression.refusal").has_value())
        << "Escape drops the refusal";
    EXPECT_TRUE(sink_.commands.empty());
}

TEST(ConsoleHistory, ColumnsAreTheRunnersSeries) {
    const Mission m = paper_mission();
    auto runner = runner_at(m, 5.0);
    HistoryCache cache;
    cache.update(*runner, *runner->snapshot(), false, {});
    const auto rows = runner->history({"d_hat", "events"}, -1.0);
    ASSERT_EQ(cache.size(), rows.size());
    ASSERT_EQ(cache.followers(), 5);
    for (std::size_t r = 0; r < rows.size(); ++r) {
        EXPECT_EQ(cache.t()[r], rows[r].t);
        EXPECT_EQ(cache.follower("d_hat", 3, 4)[r], rows[r].values[5 * 3 + 4])
            << "AUV4 r component";
    }
    long events = 0;
    for (const auto& row : rows) events += static_cast<long>(row.values[25 + 2]);
    EXPECT_EQ(static_cast<long>(cache.event_times(2).size()), events);

    ASSERT_TRUE(runner->run_command(command::Step{false, 100}).ok());
    cache.update(*runner, *runner->snapshot(), false, {});
    EXPECT_EQ(cache.size(), rows.size() + 2) << "one more second: two more samples, appended";
    ASSERT_TRUE(runner->run_command(command::Reset{}).ok());
    cache.update(*runner, *runner->snapshot(), false, {});
    EXPECT_EQ(cache.size(), 0u) << "after a reset the cache starts over";
}

// The formation view's trails are the sampled true poses: an offset edit moves the slot, never
// the trail, whose newest point stays by its vehicle.
TEST(ConsoleFormation, TrailsStayWithTheirVehiclesAcrossAnOffsetEdit) {
    auto runner = runner_at(paper_mission(), 30.0);
    RecordingCommands sink;
    Console console(*runner, sink, {"", PanelId::formation});
    auto at = [&](const std::string& name) {
        const auto r = console.widgets().find(name);
        EXPECT_TRUE(r.has_value()) << name << " was not drawn";
        return r ? ImVec2((r->min.x + r->max.x) * 0.5f, (r->min.y + r->max.y) * 0.5f)
                 : ImVec2(0, 0);
    };
    auto distance = [&](const std::string& a, const std::string& b) {
        const ImVec2 p = at(a), q = at(b);
        return std::hypot(p.x - q.x, p.y - q.y);
    };
    // Pixels per metre of the fitted view, from two slots a known distance apart.
    auto pixels_per_metre = [&] {
        const auto& f = console.state().mission.vehicles.followers;
        return distance("formation.slot[0]", "formation.slot[1]") /
               std::hypot(f[0].offset[0] - f[1].offset[0], f[0].offset[1] - f[1].offset[1]);
    };

    render_offscreen(console, 800, 600);
    EXPECT_LT(distance("formation.trail[0]", "formation.vehicle[0]"), 2.0 * pixels_per_metre())
        << "the newest sample is at most half a second old";

    Mission edited = runner->mission();
    edited.vehicles.followers[0].offset[0] += 30.0;
    ASSERT_TRUE(runner->run_command(command::EditMission{edited, std::nullopt}).ok());
    render_offscreen(console, 800, 600);
    const double metre = pixels_per_metre();
    EXPECT_GT(distance("formation.slot[0]", "formation.vehicle[0]"), 20.0 * metre)
        << "the edit moved AUV1's slot";
    EXPECT_LT(distance("formation.trail[0]", "formation.vehicle[0]"), 2.0 * metre)
        << "and left its trail where AUV1 went";
}

TEST(ConsoleCommands, RunnerCommandsForwardAndReport) {
    auto runner = runner_at(paper_mission(), 0.0);
    RunnerCommands commands(*runner);
    commands.submit(command::Speed{5000.0});  // out of range: refused by the runner
    commands.submit(command::Step{true, 2});
    std::vector<Outcome> outcomes;
    for (int k = 0; k < 400 && outcomes.size() < 2; ++k) {  // up to 2 s on a busy machine
        for (auto& o : commands.take_outcomes()) outcomes.push_back(std::move(o));
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_EQ(outcomes.size(), 2u);
    EXPECT_EQ(outcomes[0].what, "speed");
    EXPECT_FALSE(outcomes[0].result.ok());
    EXPECT_EQ(outcomes[1].what, "step");
    EXPECT_TRUE(outcomes[1].result.ok());
    EXPECT_NEAR(runner->snapshot()->t, 1.0, 1e-9);

    const std::string path =
        (std::filesystem::temp_directory_path() / "shoal-console-save.json").string();
    commands.save_mission(runner->mission(), path);
    outcomes = commands.take_outcomes();
    ASSERT_EQ(outcomes.size(), 1u);
    EXPECT_TRUE(outcomes[0].result.ok()) << outcomes[0].result.message;
    EXPECT_EQ(mission_to_json(load_mission_file(path)), mission_to_json(runner->mission()));
    std::filesystem::remove(path);
}

// The whole path a person takes: typing into the console of a running mission reaches the
// runner, and the console then shows the runner's mission at its new revision.
class ConsoleLive : public ConsoleDriver {};

TEST_F(ConsoleLive, TypedEditsReachTheRunningRunner) {
    RunnerOptions o;
    o.start_paused = false;
    o.rtf = 20.0;
    Runner runner(paper_mission(), o);
    RunnerCommands commands(runner);
    Console console(runner, commands, ConsoleOptions{});
    drive(console);
    ImGuiIO& io = ImGui::GetIO();
    auto key = [&](int k, bool ctrl = false) {
        io.KeyCtrl = ctrl;
        io.KeysDown[io.KeyMap[k]] = true;
        frames(1);
        io.KeysDown[io.KeyMap[k]] = false;
        io.KeyCtrl = false;
        frames(1);
    };
    auto type = [&](const std::string& field, const std::string& text) {
        click(centre(field));
        key(ImGuiKey_A, true);  // select all
        for (const char c : text) io.AddInputCharacter(static_cast<unsigned>(c));
        frames(1);
        key(ImGuiKey_Enter);
    };
    auto wait_for = [&](auto done) {
        for (int k = 0; k < 400 && !done(); ++k) {
            frames(1);
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        return done();
    };

    type("delays.global.expression", "1.5 + 0.5*sin(0.2*t)");
    EXPECT_TRUE(wait_for(
        [&] { return runner.mission().channel.delay.expression == "1.5 + 0.5*sin(0.2*t)"; }));

    click(centre("tab.disturbances"));
    type("disturbances.u[0]", "5 + sin(t)");
    EXPECT_TRUE(wait_for(
        [&] { return runner.mission().disturbance.dofs[0][0].expression == "5 + sin(t)"; }));
    EXPECT_TRUE(wait_for([&] { return console.state().revision == runner.revision(); }))
        << "the console follows the runner to the revision of its edits";
    EXPECT_EQ(console.state().revision, 3u);
    EXPECT_FALSE(runner.snapshot()->paused) << "live edits keep the run going";
}
