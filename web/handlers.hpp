// What the route table (web/api.cpp) is made of: one handler signature, and every handler,
// grouped by the resource file that defines it. Handlers know no sockets: they read an
// ApiRequest, send the runner commands or read its snapshots, and return an ApiResponse or throw
// ApiError / MissionError for the one error wrapper (Api::handle) to turn into the error body.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "sim/live/runner.hpp"
#include "web/console_service.hpp"
#include "web/http_message.hpp"
#include "web/state_json.hpp"
#include "web/worker_holds.hpp"

namespace shoal {

// What a handler may use: the run, the web console when the server has one (else null), the
// fleet summary of the newest snapshot, shared by the requests that read it, and the budget of
// workers a request may hold for long (null: unbounded), and whether the server is stopping
// (null: never), which a long poll checks between its slices.
struct ApiContext {
    RunSource& runner;
    ConsoleService* console;
    FleetJsonCache& fleet;
    WorkerHolds* holds;
    const std::atomic<bool>* stopping = nullptr;
};

using Params = std::map<std::string, std::string>;  // the route pattern's {name} segments
using Handler = ApiResponse (*)(const ApiContext&, const ApiRequest&, const Params&);

// ---- the runner, as the handlers call it (web/api.cpp) ----------------------------------

// The mission and the revision it belongs to, read consistently.
struct VersionedMission {
    Mission mission;
    std::uint64_t revision = 0;
};
VersionedMission current_mission(const RunSource& runner);

// Submits and waits up to limits::kCommandTimeout (else 503 runner_busy).
CommandResult run_command(RunSource& runner, Command c);
// Throws the ApiError of a refusal: stale 409, conflict 409, stopped 503, invalid 422 with
// `invalid_type` (invalid_mission for edits, invalid_body for controls).
void check(const CommandResult& r, const char* invalid_type = "invalid_mission");

// ---- web/api_mission.cpp: the mission and its live edits ----------------------------------
// A live edit: `change` maps the current mission to the edited one (throwing ApiError or
// MissionError to refuse); the result goes to the runner as one EditMission, retried on a
// revision that moved meanwhile unless the request named one (If-Match).
ApiResponse apply_edit(RunSource& runner, const ApiRequest& req,
                       const std::function<Mission(const Mission&)>& change);
ApiResponse get_mission(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse put_mission(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse patch_mission(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse patch_gains(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse put_link(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse delete_link(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse put_offset(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse put_channel_delay(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse put_channel_link(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse delete_channel_link(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse put_disturbance(const ApiContext&, const ApiRequest&, const Params&);

// ---- web/api_timeline.cpp: the scenario timeline and the session as a mission ------------
ApiResponse get_timeline(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse post_timeline(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse delete_timeline_action(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_session(const ApiContext&, const ApiRequest&, const Params&);

// ---- web/api_run.cpp: the run (state, metrics, bounds, history, control, events) ---------
ApiResponse get_state(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_metrics(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_channel_stats(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_bounds(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_history(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse post_control(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_events(const ApiContext&, const ApiRequest&, const Params&);

// ---- web/api_console.cpp: the web console and its page ----------------------------------
ApiResponse get_page(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_console(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_console_frame(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse post_console_input(const ApiContext&, const ApiRequest&, const Params&);
ApiResponse get_console_widgets(const ApiContext&, const ApiRequest&, const Params&);

}  // namespace shoal
