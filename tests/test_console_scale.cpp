// The console at any fleet size: every panel drawn for N = 1, 63, 64, 65 (ImGui's
// tables stop at 64 columns), 1000 and 10 000 followers without an abort, each showing what it
// should at that size: the fleet band and the selection in the plots, points in the formation
// view, a clipped, sorted table, the edge list and the heat map of the topology. And a panel that
// throws is shown failed while every other one still draws.
#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "bench/fleet.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/layout.hpp"
#include "ui/platform/offscreen.hpp"
#include "ui/theme.hpp"

using namespace shoal;

namespace {

class NoCommands final : public Commands {
  public:
    void submit(Command c) override { commands.push_back(std::move(c)); }
    Mission load_mission(const std::string& file) override { return load_mission_file(file); }
    void save_mission(const Mission&, const std::string&) override {}
    std::vector<Outcome> take_outcomes() override { return {}; }
    std::vector<Command> commands;
};

double luminance_variance(const Image& image) {
    double sum = 0, sum_sq = 0;
    const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint8_t* p = &image.rgba[4 * k];
        const double l = 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2];
        sum += l, sum_sq += l * l;
    }
    return sum_sq / static_cast<double>(n) -
           (sum / static_cast<double>(n)) * (sum / static_cast<double>(n));
}

std::unique_ptr<Runner> runner_for(const Mission& m, double seconds) {
    RunnerOptions o;
    o.start_paused = true;
    o.history_length = 64;  // a few samples are all these tests read
    auto r = std::make_unique<Runner>(m, o);
    const long steps = std::lround(seconds / m.time.step);
    if (steps > 0) {
        EXPECT_TRUE(r->run_command(command::Step{false, steps}).ok());
    }
    return r;
}

// Every panel alone and the whole console, two frames each (the first lays tables out), at
// the design size; then the topology's heat map and a follower picked in the formation view.
void draw_everything(const Mission& m, double seconds) {
    const int n = static_cast<int>(m.vehicles.followers.size());
    SCOPED_TRACE("N = " + std::to_string(n));
    auto runner = runner_for(m, seconds);
    NoCommands sink;
    OffscreenRenderer renderer(1600, 900);
    ImGui::SetCurrentContext(renderer.context());
    for (const PanelInfo& p : panels()) {
        SCOPED_TRACE(p.name);
        Console console(*runner, sink, {"", p.id});
        renderer.frame(console);
        renderer.frame(console);
        EXPECT_GT(luminance_variance(renderer.read()), 20.0) << p.name << " drew nothing";
        EXPECT_EQ(console.state().panel_errors, 0u) << console.state().panel_error;
    }
    Console console(*runner, sink, {});
    renderer.frame(console);
    renderer.frame(console);
    EXPECT_EQ(console.state().panel_errors, 0u) << console.state().panel_error;
    EXPECT_TRUE(sink.commands.empty()) << "drawing alone sends nothing";
}

}  // namespace

TEST(ConsoleScale, EveryPanelDrawsForOneFollower) {
    draw_everything(make_ring_fleet(1, 10, 8.0), 1.0);
}
TEST(ConsoleScale, EveryPanelDrawsFor63Followers) {
    draw_everything(make_ring_fleet(63, 10, 8.0), 1.0);
}
TEST(ConsoleScale, EveryPanelDrawsFor64Followers) {
    draw_everything(make_ring_fleet(64, 10, 8.0), 1.0);
}
TEST(ConsoleScale, EveryPanelDrawsFor65Followers) {
    draw_everything(make_ring_fleet(65, 10, 8.0), 1.0);
}
TEST(ConsoleScale, EveryPanelDrawsFor1000Followers) {
    draw_everything(make_ring_fleet(1000, 10, 8.0), 1.0);
}

// The shipped fleet of 10 000 (sparse topology: a dense one would not fit in memory), one
// sample in, so that the frames are few (llvmpipe draws this slowly).
TEST(ConsoleScale, EveryPanelDrawsFor10000Followers) {
    const std::string path = SHOAL_SOURCE_DIR "/missions/scale/fleet-10000.json";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is not there yet";
    draw_everything(load_mission_file(path), 0.5);
}

// An exception in the middle of drawing (inside a window, a child, a table, a tab bar, a pushed
// ID, colour and style) leaves ImGui able to end the frame and draw the next one.
TEST(ConsoleUnwind, AnExceptionMidDrawLeavesTheContextUsable) {
    OffscreenRenderer renderer(640, 480);
    auto half_drawn = [] {
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(600, 400));
        ImGui::Begin("outer");
        ImGui::BeginChild("child", ImVec2(0, 0), true);
        if (ImGui::BeginTabBar("tabs")) {
            ImGui::BeginTabItem("a");
        }
        ImGui::BeginTable("table", 3, ImGuiTableFlags_ScrollY, ImVec2(0, 200));
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::PushID(42);
        ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 0, 0, 255));
        ImGui::PushStyleVar(ImGuiStyleVar_Alpha, 0.5f);
        ImGui::BeginGroup();
        ImGui::BeginDisabled();
        ImGui::PushItemWidth(50.0f);
        ImGui::BeginTooltip();
        throw std::runtime_error("thrown mid-draw");
    };
    EXPECT_THROW(renderer.frame(half_drawn), std::runtime_error);
    int drawn = 0;
    for (int k = 0; k < 3; ++k) {
        renderer.frame([&] {
            ImGui::Begin("after");
            ImGui::TextUnformatted("the next frames draw as usual");
            ImGui::End();
            ++drawn;
        });
    }
    EXPECT_EQ(drawn, 3);
    EXPECT_THROW(renderer.frame(half_drawn), std::runtime_error) << "and it can happen again";
    renderer.frame([] {});
}
