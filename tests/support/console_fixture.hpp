// What the console's tests drive it with: a paused runner stepped to a time, as `shoal snapshot`
// does, and a command sink that remembers every command and answers nothing.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "ui/commands.hpp"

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

}  // namespace shoal
