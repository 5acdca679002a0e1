// Where console panels write. A panel reads a snapshot and sends commands, never touching the
// runner: the app's sink forwards them to Runner::submit, a test's records them.
#pragma once

#include <future>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/io/missions_folder.hpp"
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
    // The named mission file, read as this sink allows. Throws MissionError (its content) or
    // FileRefused (sim/io/file_rules.hpp: a name or file it may not read).
    virtual Mission load_mission(const std::string& file) = 0;
    // Saves durably (write_file_durably): a crash mid-save leaves the old file whole.
    virtual void save_mission(const Mission& mission, const std::string& file) = 0;
    // Outcomes that completed since the last call, oldest first.
    virtual std::vector<Outcome> take_outcomes() = 0;
    // A command the console refused itself before sending it (an edit validate_mission refused):
    // the console shows it as it shows the runner's refusals.
    virtual void refused(const std::string& /*what*/, const std::string& /*reason*/) {}
    // The run the plots compare with (sim/live/compare_slot.hpp): loaded by name, or none.
    virtual void compare_with(const std::string& /*run*/) {}
    virtual void clear_compare() {}
    // A plot's CSV (sim/report/plot_table.hpp) saved as `file`, as save_mission saves.
    virtual void export_plot(const std::string& /*plot*/, const std::string& /*file*/) {}
    // Writes a table durably, where this sink may (a served console: its missions folder).
    virtual void save_table(const std::string& /*file*/, const std::string& /*text*/) {}
};

// The app's sink. Without a folder, Open and Save take any path (the desktop window: the local
// user's own files); with one, only names inside it (a served console, sim/io/missions_folder.hpp).
class RunnerCommands final : public Commands {
  public:
    explicit RunnerCommands(RunSource& runner, std::optional<MissionsFolder> folder = std::nullopt)
        : runner_(runner), folder_(std::move(folder)) {}
    void submit(Command command) override;
    Mission load_mission(const std::string& file) override;
    void save_mission(const Mission& mission, const std::string& file) override;
    void save_table(const std::string& file, const std::string& text) override;
    std::vector<Outcome> take_outcomes() override;

  private:
    RunSource& runner_;
    std::optional<MissionsFolder> folder_;
    std::vector<std::pair<std::string, std::future<CommandResult>>> pending_;
    std::vector<Outcome> done_;
};

// "start", "edit", ... for messages and logs.
std::string command_name(const Command& command);

}  // namespace shoal
