// The web console's input path (POST /api/v1/console/input): the batch is parsed whole
// (parse_remote_input: a RemoteInputError is its refusal), then its events are fed into the
// console frame by frame (RemoteInputFeed), each frame drawn off-screen, as RemoteConsole's
// render thread does; every event must be applied within a bounded number of frames. An ImGui
// assertion, an exception out of a frame or a sanitizer report is a finding. The console's commands
// go to a Runner (the same edits the window makes); saving a mission writes nothing: the fuzzer
// types file names.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <string>
#include <utility>
#include <vector>

#include "fuzz/support.hpp"
#include "fuzz/targets.hpp"
#include "ui/commands.hpp"
#include "ui/console.hpp"
#include "ui/platform/offscreen.hpp"
#include "ui/remote_input.hpp"

namespace shoal::fuzz {

namespace {

// Commands applied at once (so an input's effects all happen within it); no file is read or
// written.
class DirectCommands final : public Commands {
  public:
    explicit DirectCommands(Runner& runner) : runner_(runner) {}
    void submit(Command command) override {
        const std::string what = command_name(command);
        outcomes_.push_back({what, runner_.run_command(std::move(command))});
    }
    Mission load_mission(const std::string& file) override {
        throw FileRefused("mission " + file + ": the fuzz target opens no file");
    }
    void save_mission(const Mission&, const std::string& path) override {
        outcomes_.push_back({"save " + path, CommandResult{}});
    }
    std::vector<Outcome> take_outcomes() override { return std::exchange(outcomes_, {}); }

  private:
    Runner& runner_;
    std::vector<Outcome> outcomes_;
};

constexpr int kWidth = 800, kHeight = 450;

struct Station {
    Runner runner{paper_mission(), RunnerOptions{}};
    DirectCommands commands{runner};
    OffscreenRenderer renderer{kWidth, kHeight};
};

Station& shared_station() {
    static Station station;
    return station;
}

// Nothing held from the previous input: buttons and keys up, the pointer away, the first size.
void release_all(OffscreenRenderer& renderer) {
    ImGui::SetCurrentContext(renderer.context());
    ImGuiIO& io = ImGui::GetIO();
    for (bool& down : io.MouseDown) down = false;
    for (bool& down : io.KeysDown) down = false;
    io.KeyCtrl = io.KeyShift = io.KeyAlt = io.KeySuper = false;
    io.MousePos = ImVec2(-FLT_MAX, -FLT_MAX);
    if (renderer.width() != kWidth || renderer.height() != kHeight)
        renderer.resize(kWidth, kHeight);
}

}  // namespace

std::string console_input(std::string_view data) {
    return guarded([&]() -> std::string {
        const nlohmann::json batch = parse_json(data);
        if (batch.is_discarded()) return "";
        std::vector<RemoteInput> events;
        try {
            events = parse_remote_input(batch);
        } catch (const RemoteInputError&) {
            return "";
        }
        Station& station = shared_station();
        station.runner.run_command(command::ReplaceMission{paper_mission()});
        release_all(station.renderer);
        ConsoleOptions options;
        options.mission_path = "fuzz.json";
        Console console(station.runner, station.commands, options);
        RemoteInputFeed pending;
        std::uint64_t seq = 0;
        for (RemoteInput& e : events) pending.push(++seq, std::move(e));
        station.renderer.frame(console);
        // The feed's contract: the k-th event is applied, and so acknowledged by the frame drawn
        // next, within k * kFramesPerEvent frames, whatever its coordinates or keys. A broken
        // contract is a finding rather than a hang or a console that ignores its operator.
        for (std::size_t frames = 1; !pending.empty(); ++frames) {
            ImGui::SetCurrentContext(station.renderer.context());
            const std::uint64_t applied = pending.apply(station.renderer);
            const std::uint64_t due = frames / RemoteInputFeed::kFramesPerEvent;
            if (applied < std::min<std::uint64_t>(due, seq)) {
                return "input event " + std::to_string(applied + 1) + " was not applied within " +
                       std::to_string(frames) + " frames";
            }
            station.renderer.frame(console);
        }
        station.renderer.frame(console);
        station.commands.take_outcomes();
        return "";
    });
}

}  // namespace shoal::fuzz
