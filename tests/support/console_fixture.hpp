// What the console's tests drive it with: a paused runner stepped to a time, as `shoal snapshot`
// does; a command sink that remembers every command and answers nothing; and a fixture that
// drives the whole console off-screen through ImGui's input, as the window does.
#pragma once

#include <gtest/gtest.h>
#include <imgui.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/offscreen.hpp"

namespace shoal {

// The console's size in the snapshot tests and their goldens (px).
inline constexpr int kConsoleWidth = 1600, kConsoleHeight = 900;

class RecordingCommands final : public Commands {
  public:
    void submit(Command c) override { commands.push_back(std::move(c)); }
    Mission load_mission(const std::string& file) override { return load_mission_file(file); }
    void save_mission(const Mission& m, const std::string& path) override {
        saved.emplace_back(m, path);
    }
    std::vector<Outcome> take_outcomes() override { return {}; }

    std::vector<Command> commands;
    std::vector<std::pair<Mission, std::string>> saved;
};

inline std::unique_ptr<Runner> runner_at(const Mission& m, double seconds) {
    RunnerOptions o;
    o.start_paused = true;
    auto r = std::make_unique<Runner>(m, o);
    const long steps = std::lround(seconds / m.time.step);
    if (steps > 0) {
        EXPECT_TRUE(r->run_command(command::Step{false, steps}).ok());
    }
    return r;
}

class ConsoleDriver : public ::testing::Test {
  protected:
    // The console of `m` at `seconds`, kConsoleWidth x kConsoleHeight, laid out.
    void start(const Mission& m, double seconds) {
        runner_ = runner_at(m, seconds);
        console_ = std::make_unique<Console>(*runner_, sink_, ConsoleOptions{});
        drive(*console_);
    }

    // Drives a console the test made itself (its own runner, commands or options) instead,
    // kConsoleWidth x kConsoleHeight, laid out. It must outlive the test's frames.
    void drive(Console& console) {
        driven_ = &console;
        renderer_ = std::make_unique<OffscreenRenderer>(kConsoleWidth, kConsoleHeight);
        ImGui::SetCurrentContext(renderer_->context());
        frames(2);  // windows and tables laid out
    }

    void frames(int n) {
        for (int k = 0; k < n; ++k) renderer_->frame(*driven_);
    }

    // The centre of a widget the last frame drew (Console::widgets), if it drew it.
    std::optional<ImVec2> where(const std::string& widget) const {
        const auto r = driven_->widgets().find(widget);
        if (!r) return std::nullopt;
        return ImVec2((r->min.x + r->max.x) * 0.5f, (r->min.y + r->max.y) * 0.5f);
    }

    ImVec2 centre(const std::string& widget) const {
        const auto at = where(widget);
        EXPECT_TRUE(at.has_value()) << widget << " was not drawn";
        return at.value_or(ImVec2(-1, -1));
    }

    // A left click at `at` (with Ctrl held if `ctrl`): move, press and release, a frame each.
    void click(ImVec2 at, bool ctrl = false) {
        ImGuiIO& io = ImGui::GetIO();
        io.KeyCtrl = ctrl;
        io.MousePos = at;
        frames(1);
        io.MouseDown[0] = true;
        frames(1);
        io.MouseDown[0] = false;
        frames(1);
        io.KeyCtrl = false;
    }

    RecordingCommands sink_;
    std::unique_ptr<Runner> runner_;
    std::unique_ptr<Console> console_;
    Console* driven_ = nullptr;  // console_, or the test's own (drive)
    std::unique_ptr<OffscreenRenderer> renderer_;
};

}  // namespace shoal
