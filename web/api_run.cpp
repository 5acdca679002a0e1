// The run (docs/api.md, "State, metrics, bounds, history", "Control", "Events"): snapshots and
// the runner's history turned into JSON or CSV, and the controls turned into runner commands.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "sim/mission/mission_json.hpp"
#include "sim/mission/number_text.hpp"
#include "sim/report/metrics.hpp"
#include "web/event_stream.hpp"
#include "web/handlers.hpp"
#include "web/limits.hpp"
#include "web/state_json.hpp"

namespace shoal {

using nlohmann::json;

namespace {

// GET /state?wait=finished|diverged|ended&until=T&timeout=S (docs/api.md, "Waiting"): what the
// long poll waits for. Any end of the run answers it, the one asked for or not, since a run that
// ended does not go on by itself.
struct StateWait {
    std::optional<RunStatus> status;  // finished or diverged; none with "ended" (either)
    bool any = false;                 // a wait was asked at all
    std::optional<double> until;      // simulated time
    std::chrono::milliseconds timeout = limits::kDefaultStateWait;

    bool ended(const Snapshot& s) const { return s.status != RunStatus::running; }
    bool met(const Snapshot& s) const {
        if (until) return s.t >= *until;
        return ended(s) && (!status || s.status == *status);
    }
    bool done(const Snapshot& s) const { return ended(s) || (until && s.t >= *until); }
};

StateWait state_wait_query(const ApiRequest& req) {
    StateWait w;
    if (const std::string* s = find_query(req, "wait")) {
        const std::string_view v = trim(*s);
        if (v == "finished") {
            w.status = RunStatus::finished;
        } else if (v == "diverged") {
            w.status = RunStatus::diverged;
        } else if (v != "ended") {
            throw ApiError(400, "bad_query", "wait must be finished, diverged or ended", "wait");
        }
        w.any = true;
    }
    if (const std::string* s = find_query(req, "until")) {
        if (w.any) throw ApiError(400, "bad_query", "ask for wait= or until=, not both", "until");
        const auto value = parse_number<double>(trim(*s));
        if (!value || !std::isfinite(*value)) {
            throw ApiError(400, "bad_query", "until must be a simulated time in seconds", "until");
        }
        w.until = *value;
        w.any = true;
    }
    if (const std::string* s = find_query(req, "timeout")) {
        const auto value = parse_number<double>(trim(*s));
        const double most = double(limits::kMaxStateWait.count());
        if (!value || !(*value >= 0 && *value <= most)) {
            throw ApiError(
                400, "bad_query",
                "timeout must be a number of seconds in [0, " + format_number(most) + "]",
                "timeout");
        }
        if (!w.any) {
            throw ApiError(400, "bad_query", "timeout needs wait= or until= to wait for",
                           "timeout");
        }
        w.timeout = std::chrono::milliseconds(std::lround(*value * 1000));
    }
    return w;
}

// Waits in slices (a stopping server ends the wait at the next one) for a snapshot that
// answers `w`, or until its timeout; the newest snapshot either way.
std::shared_ptr<const Snapshot> wait_for_state(const ApiContext& ctx, const StateWait& w) {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + w.timeout;
    auto snapshot = ctx.runner.snapshot();
    while (!w.done(*snapshot) && !(ctx.stopping != nullptr && ctx.stopping->load())) {
        const auto now = Clock::now();
        if (now >= deadline) break;
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
        snapshot = ctx.runner.wait_snapshot(
            snapshot->sequence, std::min<std::chrono::milliseconds>(
                                    left + std::chrono::milliseconds(1), limits::kStateWaitSlice));
    }
    return snapshot;
}

}  // namespace

ApiResponse get_state(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    auto snapshot = ctx.runner.snapshot();
    StateSelection selection;
    selection.vehicles = vehicles_query(req, snapshot->names);
    selection.fields = fields_query(req);
    const StateWait wait = state_wait_query(req);
    std::string outcome;
    if (wait.any) {
        // Waiting holds this worker: it takes a hold from the budget the event streams and the
        // frame long polls share (web/worker_holds.hpp). Beyond it a poll whose answer is not
        // ready yet is refused at once, with Retry-After.
        WorkerHolds::Hold hold;
        if (!wait.done(*snapshot) && wait.timeout.count() > 0 && ctx.holds != nullptr &&
            !(hold = ctx.holds->try_take())) {
            ApiError e(503, "too_many_long_polls",
                       ctx.holds->full() + "; retry in a moment, or ask with timeout=0");
            e.headers["Retry-After"] = "1";
            throw e;
        }
        snapshot = wait_for_state(ctx, wait);
        outcome = wait.met(*snapshot) ? "met" : wait.ended(*snapshot) ? "ended" : "timeout";
    }
    const auto fleet = ctx.fleet.get(snapshot);
    ApiResponse r = json_response(state_json(*snapshot, selection, fleet.get()));
    r.headers["X-Revision"] = std::to_string(snapshot->revision);
    if (!outcome.empty()) r.headers["X-Wait"] = outcome;
    return r;
}

ApiResponse get_metrics(const ApiContext& ctx, const ApiRequest&, const Params&) {
    const auto snapshot = ctx.runner.snapshot();
    json body = metrics_to_json(*snapshot->metrics);
    body["revision"] = snapshot->revision;
    ApiResponse r = json_response(body);
    r.headers["X-Revision"] = std::to_string(snapshot->revision);
    return r;
}

ApiResponse get_channel_stats(const ApiContext& ctx, const ApiRequest&, const Params&) {
    const auto snapshot = ctx.runner.snapshot();
    json body = channel_stats_json(*snapshot->metrics);
    body["t"] = snapshot->metrics->t_end;
    body["revision"] = snapshot->revision;
    ApiResponse r = json_response(body);
    r.headers["X-Revision"] = std::to_string(snapshot->revision);
    return r;
}

ApiResponse get_bounds(const ApiContext& ctx, const ApiRequest&, const Params&) {
    const VersionedMission v = current_mission(ctx.runner);
    const Bounds b = calc_mission_bounds(v.mission);
    ApiResponse r = json_response({{"n", b.n},
                                   {"lambda2", b.lambda2},
                                   {"lambda_min", b.lambda_min},
                                   {"leader_weight_min", b.leader_weight_min},
                                   {"varpi", b.varpi},
                                   {"T_d", b.T_d},
                                   {"T_e", b.T_e},
                                   {"T_s", b.T_s},
                                   {"omega", v.mission.bounds.omega},
                                   {"warnings", theorem_warnings(v.mission)},
                                   {"revision", v.revision}});
    tag_revision(r, v.revision);
    return r;
}

ApiResponse get_history(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    std::vector<std::string> series;
    if (const std::string* s = find_query(req, "series")) {
        for (const auto part : split(*s, ',')) {
            if (!trim(part).empty()) series.emplace_back(trim(part));
        }
    }
    const auto& known = Runner::series_names();
    for (const auto& s : series) {
        if (std::find(known.begin(), known.end(), s) == known.end()) {
            throw ApiError(400, "unknown_series",
                           "unknown series '" + s + "'; known: " + join(known, ", "), "series");
        }
    }
    if (series.empty()) series = known;
    double since = -std::numeric_limits<double>::infinity();
    if (const std::string* s = find_query(req, "since")) {
        const auto value = parse_number<double>(trim(*s));
        if (!value || std::isnan(*value)) {
            throw ApiError(400, "bad_query", "since must be a time in seconds", "since");
        }
        since = *value;
    }
    const std::optional<std::vector<int>> vehicles =
        vehicles_query(req, ctx.runner.snapshot()->names);
    const std::vector<int>* followers = vehicles ? &*vehicles : nullptr;
    std::vector<std::string> columns{"t"};
    for (const auto& s : series) {
        for (auto& c : ctx.runner.columns(s, followers)) columns.push_back(std::move(c));
    }
    const std::vector<HistoryRow> rows = ctx.runner.history(series, since, followers);

    const std::string* accept = find_header(req, "Accept");
    if (accept != nullptr && accept->find("text/csv") != std::string::npos) {
        ApiResponse r;
        r.content_type = "text/csv";
        r.body = join(columns, ",") + "\n";
        for (const auto& row : rows) {
            append_number(r.body, row.t);
            for (const double x : row.values) {
                r.body += ',';
                append_number(r.body, x);
            }
            r.body += '\n';
        }
        return r;
    }
    json out_rows = json::array();
    for (const auto& row : rows) {
        json line = json::array({row.t});
        for (const double x : row.values) line.push_back(x);
        out_rows.push_back(std::move(line));
    }
    // How a row's values split into arrays, so a client reshapes them without parsing column
    // names: each series' shape, [vehicles, width] per follower or [width] for the leader, in
    // the order of `series`, over the selected followers' `vehicles`.
    const auto names = ctx.runner.snapshot()->names;
    json vehicle_names = json::array();
    if (followers == nullptr) {
        vehicle_names = names;
    } else {
        for (const int i : *followers) vehicle_names.push_back(names[static_cast<std::size_t>(i)]);
    }
    json shapes = json::object();
    for (const auto& name : series) {
        const SampleSeries& s = *find_series(name);
        shapes[name] = s.scope == SeriesScope::leader
                           ? json::array({s.width})
                           : json::array({vehicle_names.size(), s.width});
    }
    return json_response({{"series", series},
                          {"columns", columns},
                          {"vehicles", std::move(vehicle_names)},
                          {"shapes", std::move(shapes)},
                          {"rows", std::move(out_rows)}});
}

namespace {

// The count of a step: a whole number; the runner bounds it (against the steps it means).
long step_count(const json& count) {
    const bool whole = count.is_number_integer();
    if (!whole || (count.is_number_unsigned() &&
                   count.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<long>::max()))) {
        throw ApiError(422, "invalid_body",
                       std::string("must be a whole number of steps or samples, at most ") +
                           std::to_string(kMaxStepsPerCommand) + " integration steps",
                       "count");
    }
    return count.get<long>();
}

}  // namespace

ApiResponse post_control(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    const json body = parse_body(req);
    require_object(body, "", "an object {\"action\": start|pause|step|reset|speed, ...}");
    const auto action_it = body.find("action");
    if (action_it == body.end() || !action_it->is_string()) {
        throw ApiError(422, "invalid_body", "must be one of start, pause, step, reset, speed",
                       "action");
    }
    const std::string action = action_it->get<std::string>();
    Command c;
    if (action == "start") {
        only_keys(body, {"action"});
        c = command::Start{};
    } else if (action == "pause") {
        only_keys(body, {"action"});
        c = command::Pause{};
    } else if (action == "reset") {
        only_keys(body, {"action"});
        c = command::Reset{};
    } else if (action == "step") {
        only_keys(body, {"action", "count", "unit"});
        command::Step step;
        if (const auto it = body.find("count"); it != body.end()) step.count = step_count(*it);
        if (const auto it = body.find("unit"); it != body.end()) {
            if (*it != "step" && *it != "sample") {
                throw ApiError(422, "invalid_body", "must be step or sample", "unit");
            }
            step.sample = *it == "sample";
        }
        c = step;
    } else if (action == "speed") {
        only_keys(body, {"action", "rtf"});
        const auto it = body.find("rtf");
        if (it == body.end() || !it->is_number()) {
            throw ApiError(422, "invalid_body", "speed needs rtf: " + real_time_factor_range(),
                           "rtf");
        }
        c = command::Speed{it->get<double>()};
    } else {
        throw ApiError(422, "invalid_body",
                       "unknown action '" + action + "'; one of start, pause, step, reset, speed",
                       "action");
    }
    const CommandResult r = run_command(ctx.runner, std::move(c));
    check(r, "invalid_body");
    const auto snapshot = ctx.runner.snapshot();
    ApiResponse out = json_response({{"action", action},
                                     {"revision", r.revision},
                                     {"paused", snapshot->paused},
                                     {"t", snapshot->t},
                                     {"step", snapshot->step},
                                     {"status", status_name(snapshot->status)}});
    out.headers["X-Revision"] = std::to_string(r.revision);
    return out;
}

ApiResponse get_events(const ApiContext& ctx, const ApiRequest& req, const Params&) {
    double rate = limits::kDefaultEventRate;
    if (const std::string* s = find_query(req, "rate")) {
        const auto value = parse_number<double>(trim(*s));
        if (!value || !(*value >= limits::kMinEventRate && *value <= limits::kMaxEventRate)) {
            throw ApiError(400, "bad_query",
                           "rate must be a number of Hz in [" +
                               format_number(limits::kMinEventRate) + ", " +
                               format_number(limits::kMaxEventRate) + "]",
                           "rate");
        }
        rate = *value;
    }
    // Where the trigger events start: after Last-Event-ID (a reconnecting EventSource), after
    // ?after=, or from now.
    std::uint64_t after = 0;
    const std::string* last = find_header(req, "Last-Event-ID");
    const std::string* query_after = find_query(req, "after");
    if (const std::string* given = last != nullptr ? last : query_after) {
        const auto value = parse_number<std::uint64_t>(trim(*given));
        if (!value) {
            throw ApiError(400, "bad_query", "must be a trigger event seq",
                           last != nullptr ? "Last-Event-ID" : "after");
        }
        after = *value;
    } else {
        after = ctx.runner.newest_event_seq();
    }
    // A big fleet's stream carries the summary and only the vehicles asked for.
    const auto snapshot = ctx.runner.snapshot();
    StateSelection selection;
    selection.vehicles = vehicles_query(req, snapshot->names);
    if (!selection.vehicles && snapshot->names.size() > kFleetSummaryAbove) {
        selection.vehicles.emplace();
    }
    selection.fields = fields_query(req);
    ApiResponse r;
    r.content_type = "text/event-stream";
    r.headers["Cache-Control"] = "no-cache";
    r.stream = std::make_shared<EventStream>(ctx.runner, rate, after, std::move(selection));
    return r;
}

}  // namespace shoal
