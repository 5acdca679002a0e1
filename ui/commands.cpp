#include "ui/commands.hpp"

#include <chrono>
#include <exception>
#include <iterator>

#include "sim/io/durable_file.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal {

std::string command_name(const Command& command) {
    static constexpr const char* kNames[] = {"start", "pause", "step", "reset",
                                             "speed", "open",  "edit"};
    static_assert(std::size(kNames) == std::variant_size_v<Command>);
    return kNames[command.index()];
}

void RunnerCommands::submit(Command command) {
    std::string what = command_name(command);
    pending_.emplace_back(std::move(what), runner_.submit(std::move(command)));
}

Mission RunnerCommands::load_mission(const std::string& file) {
    if (!folder_) return load_mission_file(file);
    // A served console's `extends` names another file of its folder, under the folder's rules.
    const MissionsFolder& folder = *folder_;
    return mission_from_text(folder.read(file), file,
                             [&folder](const std::string& name, const std::string&) {
                                 return MissionSource{name, folder.read(name)};
                             });
}

void RunnerCommands::save_mission(const Mission& mission, const std::string& file) {
    const std::string what = "save " + file;
    try {
        if (folder_) {
            folder_->write(file, mission_file_text(mission));
        } else {
            save_mission_file(mission, file);
        }
        done_.push_back(
            {what, CommandResult{RefusalKind::none, "", "saved " + file, runner_.revision()}});
    } catch (const std::exception& e) {
        done_.push_back(
            {what, CommandResult{RefusalKind::failed, "", e.what(), runner_.revision()}});
    }
}

void RunnerCommands::save_table(const std::string& file, const std::string& text) {
    const std::string what = "save " + file;
    try {
        if (folder_) {
            folder_->write_table(file, text);
        } else {
            write_file_durably(file, text);
        }
        done_.push_back(
            {what, CommandResult{RefusalKind::none, "", "saved " + file, runner_.revision()}});
    } catch (const std::exception& e) {
        done_.push_back(
            {what, CommandResult{RefusalKind::failed, "", e.what(), runner_.revision()}});
    }
}

std::vector<Outcome> RunnerCommands::take_outcomes() {
    // Futures resolve on the simulation thread between two steps; only finished ones are taken,
    // in the order they were sent, so a frame never waits on the runner.
    std::size_t ready = 0;
    while (ready < pending_.size() &&
           pending_[ready].second.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
        ++ready;
    }
    for (std::size_t k = 0; k < ready; ++k)
        done_.push_back({pending_[k].first, pending_[k].second.get()});
    pending_.erase(pending_.begin(), pending_.begin() + static_cast<std::ptrdiff_t>(ready));
    std::vector<Outcome> out;
    out.swap(done_);
    return out;
}

}  // namespace shoal
