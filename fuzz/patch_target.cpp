// A live edit as PATCH /api/v1/mission makes it: a JSON Merge Patch on the current mission,
// validated (apply_merge_patch, sim/live/live_edit.hpp), then applied by the Runner between two
// steps of a world that has already run. One Runner serves every input; each starts from the paper
// mission reset.
#include "fuzz/support.hpp"
#include "fuzz/targets.hpp"
#include "sim/live/live_edit.hpp"
#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"

namespace shoal::fuzz {

namespace {

Runner& shared_runner() {
    static Runner runner(paper_mission(), RunnerOptions{});
    return runner;
}

std::string check_snapshot(const Snapshot& s) {
    if (s.status != RunStatus::running) return "";
    if (!s.eta.allFinite() || !s.v.allFinite() || !std::isfinite(s.t)) {
        return "a running world published a non-finite state at t = " + std::to_string(s.t);
    }
    return "";
}

}  // namespace

std::string patch_input(std::string_view data) {
    return guarded([&]() -> std::string {
        const nlohmann::json patch = parse_json(data);
        if (patch.is_discarded()) return "";
        Runner& runner = shared_runner();
        if (!runner.run_command(command::ReplaceMission{paper_mission()}).ok())
            return "the paper mission is refused";
        runner.run_command(command::Step{false, 10});
        Mission edited;
        try {
            edited = apply_merge_patch(runner.mission(), patch);
        } catch (const MissionError&) {
            return "";
        }
        const CommandResult r = runner.run_command(command::EditMission{edited, std::nullopt});
        if (!r.ok() && (r.refusal != RefusalKind::invalid || r.message.empty())) {
            return "edit refused without a clear reason: kind " +
                   std::to_string(static_cast<int>(r.refusal)) + " " + r.message;
        }
        runner.run_command(command::Step{false, 20});
        return check_snapshot(*runner.snapshot());
    });
}

}  // namespace shoal::fuzz
