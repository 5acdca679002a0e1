// Where console panels write. A panel reads a snapshot and sends commands, never touching the
// runner: the app's sink forwards them to Runner::submit, a test's records them.
#pragma once

#include <future>
#include <string>
#include <utility>
#include <vector>

#include "sim/live/runner.hpp"

namespace shoal {

// What became of one command, for the console to show.
struct Outcome {
    std::string what;  // "edit", "start", "save missions/x.json", ...
    CommandResult result;
};

class Commands {
  public:
    virtual ~Commands() = default;
    virtual void submit(Command command) = 0;
    // Saves atomically (save_mission_file): a crash mid-save leaves the old file whole.
    virtual void save_mission(const Mission& mission, const std::string& path) = 0;
    // Outcomes that completed since the last call, oldest first.
    virtual std::vector<Outcome> take_outcomes() = 0;
};

// The app's sink.
class RunnerCommands final : public Commands {
  public:
    explicit RunnerCommands(RunSource& runner) : runner_(runner) {}
    void submit(Command command) override;
    void save_mission(const Mission& mission, const std::string& path) override;
    std::vector<Outcome> take_outcomes() override;

  private:
    RunSource& runner_;
    std::vector<std::pair<std::string, std::future<CommandResult>>> pending_;
    std::vector<Outcome> done_;
};

// "start", "edit", ... for messages and logs.
std::string command_name(const Command& command);

}  // namespace shoal
