// The routes of /api/v1 (docs/api.md) and the one error wrapper. Every live edit is a copy of
// the current mission, changed through its JSON document so that it is validated exactly as a
// mission file is, then sent to the runner as one EditMission command.
#include "web/api.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <functional>
#include <future>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <thread>
#include <utility>

#include "sim/metrics.hpp"
#include "sim/mission_json.hpp"
#include "sim/topology.hpp"
#include "web/console_page.hpp"

namespace shoal {

namespace {

using nlohmann::json;
using Params = std::map<std::string, std::string>;
using Clock = std::chrono::steady_clock;

// A command the runner has not taken by then means its thread is stuck; the client hears so
// rather than waiting with it.
constexpr auto kCommandTimeout = std::chrono::seconds(10);
// An edit without If-Match that loses a race with another edit is re-applied on the newer
// mission (the client asked for this change, whatever came before), this many times at most.
constexpr int kEditAttempts = 5;
constexpr double kMinEventRate = 0.1, kMaxEventRate = 100.0, kDefaultEventRate = 10.0;

// A refusal with its status; Api::handle turns it into the error body.
struct ApiError : std::runtime_error {
    ApiError(int status_, std::string type_, const std::string& message, std::string path_ = "")
        : std::runtime_error(message),
          status(status_),
          type(std::move(type_)),
          path(std::move(path_)) {}
    int status;
    std::string type;
    std::string path;
    std::map<std::string, std::string> headers;
};

// ---- small text helpers -------------------------------------------------------------------

bool iequals(std::string_view a, std::string_view b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
               return std::tolower(static_cast<unsigned char>(x)) ==
                      std::tolower(static_cast<unsigned char>(y));
           });
}

std::string_view trim(std::string_view s) {
    const auto space = [](char c) { return c == ' ' || c == '\t'; };
    while (!s.empty() && space(s.front())) s.remove_prefix(1);
    while (!s.empty() && space(s.back())) s.remove_suffix(1);
    return s;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
    std::vector<std::string_view> out;
    for (std::size_t start = 0;;) {
        const std::size_t end = s.find(sep, start);
        out.push_back(
            s.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
        if (end == std::string_view::npos) return out;
        start = end + 1;
    }
}

std::string join(const std::vector<std::string>& parts, const char* sep) {
    std::string out;
    for (std::size_t k = 0; k < parts.size(); ++k) {
        if (k > 0) out += sep;
        out += parts[k];
    }
    return out;
}

const std::string* find_header(const ApiRequest& r, std::string_view name) {
    for (const auto& [key, value] : r.headers) {
        if (iequals(key, name)) return &value;
    }
    return nullptr;
}

const std::string* find_query(const ApiRequest& r, const std::string& name) {
    const auto it = r.query.find(name);
    return it == r.query.end() ? nullptr : &it->second;
}

// The media type of a Content-Type header, lower case, parameters (charset) dropped.
std::string media_type(const ApiRequest& r) {
    const std::string* h = find_header(r, "Content-Type");
    if (h == nullptr) return "";
    std::string type(trim(split(*h, ';').front()));
    for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return type;
}

template <class T>
std::optional<T> parse_number(std::string_view s) {
    T value{};
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
    return value;
}

// Comparing every byte whatever the mismatch, so response timing does not reveal how much of
// the token a guess got right.
bool same_secret(std::string_view given, std::string_view token) {
    std::size_t diff = given.size() ^ token.size();
    for (std::size_t i = 0; i < given.size(); ++i) {
        diff |= static_cast<unsigned char>(given[i]) ^
                static_cast<unsigned char>(token[i % token.size()]);
    }
    return diff == 0;
}

// ---- responses ----------------------------------------------------------------------------

std::string dump(const json& j) {
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

ApiResponse json_response(const json& body, int status = 200) {
    ApiResponse r;
    r.status = status;
    r.body = dump(body);
    return r;
}

void tag_revision(ApiResponse& r, std::uint64_t revision) {
    r.headers["X-Revision"] = std::to_string(revision);
    // Appended piece by piece: GCC 12 misreports `"\"" + std::string` (-Wrestrict, PR 105329).
    std::string tag = "\"";
    tag += std::to_string(revision);
    tag += '"';
    r.headers["ETag"] = std::move(tag);
}

json vec5_json(const Vec5& x) {
    return json::array({x(0), x(1), x(2), x(3), x(4)});
}

// A column of a snapshot matrix; null when the snapshot has no such column (a matrix the
// runner left empty), so a reader never indexes past the data.
json column_json(const Mat5X& m, std::size_t i) {
    if (m.rows() != 5 || static_cast<Eigen::Index>(i) >= m.cols()) return nullptr;
    return vec5_json(m.col(static_cast<Eigen::Index>(i)));
}

// ---- requests -----------------------------------------------------------------------------

json parse_body(const ApiRequest& r) {
    if (r.body.empty()) throw ApiError(400, "malformed_json", "this request needs a JSON body");
    try {
        return json::parse(r.body);
    } catch (const json::parse_error& e) {
        throw ApiError(400, "malformed_json", std::string("malformed JSON: ") + e.what());
    }
}

// If-Match carries the mission revision the client saw: 7, "7" (an ETag) or W/"7"; * is no
// condition.
std::optional<std::uint64_t> if_match(const ApiRequest& r) {
    const std::string* h = find_header(r, "If-Match");
    if (h == nullptr) return std::nullopt;
    std::string_view v = trim(*h);
    if (v == "*") return std::nullopt;
    if (v.starts_with("W/")) v.remove_prefix(2);
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    const auto revision = parse_number<std::uint64_t>(v);
    if (!revision) {
        throw ApiError(400, "bad_header",
                       "If-Match must carry a mission revision number, got '" + *h + "'",
                       "If-Match");
    }
    return revision;
}

ApiError stale(std::uint64_t wanted, std::uint64_t current) {
    return ApiError(409, "stale_revision",
                    "the mission is at revision " + std::to_string(current) + ", not " +
                        std::to_string(wanted) + "; GET /api/v1/mission and retry",
                    "If-Match");
}

void require_object(const json& body, const std::string& path, const char* what) {
    if (!body.is_object()) {
        throw ApiError(422, "invalid_body", std::string("must be ") + what, path);
    }
}

// Refuses keys a body may not carry, as strictly as the mission loader does.
void only_keys(const json& body, std::initializer_list<std::string_view> allowed) {
    for (const auto& item : body.items()) {
        if (std::find(allowed.begin(), allowed.end(), item.key()) == allowed.end()) {
            throw ApiError(422, "invalid_body", "unknown key", item.key());
        }
    }
}

// ---- the runner ---------------------------------------------------------------------------

CommandResult run(Runner& runner, Command c) {
    auto done = runner.submit(std::move(c));
    if (done.wait_for(kCommandTimeout) != std::future_status::ready) {
        throw ApiError(503, "runner_busy", "the simulation did not take the command within 10 s");
    }
    return done.get();
}

// `invalid` names a 422: an invalid mission for edits, an invalid value for controls.
void check(const CommandResult& r, const char* invalid = "invalid_mission") {
    if (r.ok) return;
    const char* type = r.status == 404   ? "not_found"
                       : r.status == 409 ? "conflict"
                       : r.status == 422 ? invalid
                       : r.status == 503 ? "runner_stopped"
                                         : "refused";
    throw ApiError(r.status, type, r.message, r.path);
}

struct Versioned {
    Mission mission;
    std::uint64_t revision = 0;
};

// The mission and the revision it belongs to: read until no edit slipped in between (revisions
// only grow, so equal readings on both sides bracket one mission).
Versioned current(const Runner& runner) {
    for (;;) {
        const std::uint64_t before = runner.revision();
        Mission m = runner.mission();
        if (runner.revision() == before) return {std::move(m), before};
    }
}

ApiResponse edit_response(const CommandResult& r, const std::vector<std::string>& warnings) {
    ApiResponse out =
        json_response({{"revision", r.revision}, {"message", r.message}, {"warnings", warnings}});
    tag_revision(out, r.revision);
    return out;
}

// A live edit: `change` maps the current mission to the edited one (throwing ApiError or
// MissionError to refuse); the result goes to the runner as one EditMission.
ApiResponse apply_edit(Runner& runner, const ApiRequest& req,
                       const std::function<Mission(const Mission&)>& change) {
    const std::optional<std::uint64_t> wanted = if_match(req);
    for (int attempt = 1;; ++attempt) {
        Versioned base = current(runner);
        if (wanted && *wanted != base.revision) throw stale(*wanted, base.revision);
        Mission next = change(base.mission);
        const std::vector<std::string> warnings = theorem_warnings(next);
        const CommandResult r = run(runner, command::EditMission{std::move(next), base.revision});
        if (!r.ok && r.status == 409 && !wanted && attempt < kEditAttempts) continue;
        if (!r.ok && r.status == 409 && wanted) throw stale(*wanted, r.revision);
        check(r);
        return edit_response(r, warnings);
    }
}

// Edits the mission's JSON document and reads it back: the edited mission is validated (and
// its errors named by JSON path) exactly as a mission file.
Mission edit_json(const Mission& base, const std::function<void(json&)>& edit) {
    json doc = mission_to_json(base);
    edit(doc);
    return mission_from_json(doc);
}

int follower_count(const Mission& m) {
    return static_cast<int>(m.vehicles.followers.size());
}

// {to} 1..n and {from} 0..n (0 is the leader) of a link route; anything else is no resource.
std::pair<int, int> link_ends(const Params& params, const Mission& m) {
    const int n = follower_count(m);
    const auto to = parse_number<int>(params.at("to"));
    const auto from = parse_number<int>(params.at("from"));
    if (!to || *to < 1 || *to > n) {
        throw ApiError(
            404, "unknown_follower",
            "no follower " + params.at("to") + " (followers are 1.." + std::to_string(n) + ")",
            "to");
    }
    if (!from || *from < 0 || *from > n) {
        throw ApiError(404, "unknown_follower",
                       "no sender " + params.at("from") + " (0 is the leader, followers are 1.." +
                           std::to_string(n) + ")",
                       "from");
    }
    return {*to, *from};
}

// The index of the channel.links override for (to, from), or -1.
int override_index(const json& doc, int to, int from) {
    const json& links = doc.at("channel").at("links");
    for (std::size_t k = 0; k < links.size(); ++k) {
        if (links[k].at("to") == to && links[k].at("from") == from) return static_cast<int>(k);
    }
    return -1;
}

// ---- handlers -----------------------------------------------------------------------------

// The web console's page (web/console/index.html, compiled in): it shows the console's frames,
// forwards input, and links the API reference; without a console it says why.
ApiResponse get_page(Runner&, const ApiRequest&, const Params&) {
    ApiResponse r;
    r.content_type = "text/html; charset=utf-8";
    r.headers["Cache-Control"] = "no-cache";
    r.body = std::string(console_page());
    return r;
}

ApiResponse get_openapi(Runner&, const ApiRequest&, const Params&) {
    return json_response(openapi_document());
}

ApiResponse get_mission(Runner& runner, const ApiRequest&, const Params&) {
    const Versioned v = current(runner);
    ApiResponse r = json_response(mission_to_json(v.mission));
    tag_revision(r, v.revision);
    return r;
}

ApiResponse put_mission(Runner& runner, const ApiRequest& req, const Params&) {
    const json body = parse_body(req);
    const std::optional<std::uint64_t> wanted = if_match(req);
    Mission m = mission_from_json(body);
    const std::vector<std::string> warnings = theorem_warnings(m);
    // The revision is compared on the simulation thread, so no edit can slip in between.
    const CommandResult r = run(runner, command::ReplaceMission{std::move(m), wanted});
    if (!r.ok && r.status == 409 && wanted) throw stale(*wanted, r.revision);
    check(r);
    return edit_response(r, warnings);
}

ApiResponse patch_mission(Runner& runner, const ApiRequest& req, const Params&) {
    const json patch = parse_body(req);
    return apply_edit(runner, req,
                      [&](const Mission& base) { return Runner::apply_merge_patch(base, patch); });
}

ApiResponse patch_gains(Runner& runner, const ApiRequest& req, const Params&) {
    const json patch = parse_body(req);
    require_object(patch, "", "a JSON merge patch object of gain sections");
    for (const auto& item : patch.items()) {
        constexpr std::array<std::string_view, 6> kSections = {
            "fxtdo", "fxtso", "observers", "controller", "consensus", "trigger"};
        if (std::find(kSections.begin(), kSections.end(), item.key()) == kSections.end()) {
            throw ApiError(
                422, "invalid_body",
                "not a gain section (fxtdo, fxtso, observers, controller, consensus, trigger); "
                "PATCH /api/v1/mission edits the rest",
                item.key());
        }
    }
    return apply_edit(runner, req,
                      [&](const Mission& base) { return Runner::apply_merge_patch(base, patch); });
}

ApiResponse put_link(Runner& runner, const ApiRequest& req, const Params& params) {
    double weight = 1.0;
    if (!req.body.empty()) {
        const json body = parse_body(req);
        require_object(body, "", "an object {\"weight\": w}");
        only_keys(body, {"weight"});
        if (const auto it = body.find("weight"); it != body.end()) {
            if (!it->is_number() || !(it->get<double>() > 0) || !std::isfinite(it->get<double>())) {
                throw ApiError(422, "invalid_body",
                               "a link weight is a positive number; DELETE removes a link",
                               "weight");
            }
            weight = it->get<double>();
        }
    }
    return apply_edit(runner, req, [&](const Mission& base) {
        const auto [to, from] = link_ends(params, base);
        Mission edited = base;
        set_link_weight(edited.topology, to - 1, from - 1, weight);
        validate_mission(edited);
        return edited;
    });
}

ApiResponse delete_link(Runner& runner, const ApiRequest& req, const Params& params) {
    return apply_edit(runner, req, [&](const Mission& base) {
        const auto [to, from] = link_ends(params, base);
        if (!(link_weight(base.topology, to - 1, from - 1) > 0)) {
            throw ApiError(
                404, "unknown_link",
                "follower " + std::to_string(to) + " does not receive from " +
                    (from == 0 ? std::string("the leader") : "follower " + std::to_string(from)));
        }
        Mission edited = base;
        set_link_weight(edited.topology, to - 1, from - 1, 0.0);
        // The link's channel override goes with it (the loader refuses overrides of absent
        // links).
        std::erase_if(edited.channel.links,
                      [to = to, from = from](const LinkSpec& l) { return l.to == to && l.from == from; });
        validate_mission(edited);
        return edited;
    });
}

ApiResponse put_offset(Runner& runner, const ApiRequest& req, const Params& params) {
    json body = parse_body(req);
    json offset;
    if (body.is_array()) {
        offset = std::move(body);
    } else if (body.is_object() && body.contains("offset")) {
        only_keys(body, {"offset"});
        offset = std::move(body["offset"]);
    } else {
        throw ApiError(422, "invalid_body", "must be [x, y, z, theta, psi] or {\"offset\": [...]}",
                       "offset");
    }
    return apply_edit(runner, req, [&](const Mission& base) {
        const auto& followers = base.vehicles.followers;
        const auto it =
            std::find_if(followers.begin(), followers.end(),
                         [&](const FollowerSpec& f) { return f.name == params.at("name"); });
        if (it == followers.end()) {
            throw ApiError(404, "unknown_follower", "no follower named '" + params.at("name") + "'",
                           "name");
        }
        const auto i = static_cast<std::size_t>(it - followers.begin());
        return edit_follower(base, i, {{"offset", offset}});
    });
}

ApiResponse put_channel_delay(Runner& runner, const ApiRequest& req, const Params&) {
    const json body = parse_body(req);
    require_object(body, "channel.delay",
                   "a delay object {model, value, expression, sound_speed, processing}");
    return apply_edit(runner, req, [&](const Mission& base) {
        return edit_json(base, [&](json& doc) { doc["channel"]["delay"] = body; });
    });
}

ApiResponse put_channel_link(Runner& runner, const ApiRequest& req, const Params& params) {
    const json body = parse_body(req);
    require_object(body, "", "an object {\"delay\"?: {...}, \"loss\"?: p}");
    only_keys(body, {"delay", "loss"});
    return apply_edit(runner, req, [&](const Mission& base) {
        const auto [to, from] = link_ends(params, base);
        return edit_json(base, [&, to = to, from = from](json& doc) {
            const json link = {{"to", to},
                               {"from", from},
                               {"delay", body.value("delay", json(nullptr))},
                               {"loss", body.value("loss", json(nullptr))}};
            json& links = doc["channel"]["links"];
            if (const int k = override_index(doc, to, from); k >= 0) {
                links[static_cast<std::size_t>(k)] = link;
            } else {
                links.push_back(link);
            }
        });
    });
}

ApiResponse delete_channel_link(Runner& runner, const ApiRequest& req, const Params& params) {
    return apply_edit(runner, req, [&](const Mission& base) {
        const auto [to, from] = link_ends(params, base);
        return edit_json(base, [&, to = to, from = from](json& doc) {
            const int k = override_index(doc, to, from);
            if (k < 0) {
                throw ApiError(404, "unknown_override",
                               "no channel override for the link to " + std::to_string(to) +
                                   " from " + std::to_string(from));
            }
            doc["channel"]["links"].erase(static_cast<std::size_t>(k));
        });
    });
}

ApiResponse put_disturbance(Runner& runner, const ApiRequest& req, const Params&) {
    const json body = parse_body(req);
    require_object(body, "disturbance", "a disturbance object {frame, dofs, noise_std}");
    return apply_edit(runner, req, [&](const Mission& base) {
        return edit_json(base, [&](json& doc) { doc["disturbance"] = body; });
    });
}

ApiResponse get_state(Runner& runner, const ApiRequest&, const Params&) {
    const auto snapshot = runner.snapshot();
    ApiResponse r = json_response(state_json(*snapshot));
    r.headers["X-Revision"] = std::to_string(snapshot->revision);
    return r;
}

ApiResponse get_metrics(Runner& runner, const ApiRequest&, const Params&) {
    const auto snapshot = runner.snapshot();
    json body = metrics_to_json(*snapshot->metrics);
    body["revision"] = snapshot->revision;
    ApiResponse r = json_response(body);
    r.headers["X-Revision"] = std::to_string(snapshot->revision);
    return r;
}

ApiResponse get_bounds(Runner& runner, const ApiRequest&, const Params&) {
    const Versioned v = current(runner);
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

// Shortest text that reads back to the same double.
void append_number(std::string& out, double x) {
    char buf[32];
    const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, ec == std::errc() ? end : buf);
}

ApiResponse get_history(Runner& runner, const ApiRequest& req, const Params&) {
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
    std::vector<std::string> columns{"t"};
    for (const auto& s : series) {
        for (auto& c : runner.columns(s)) columns.push_back(std::move(c));
    }
    const std::vector<HistoryRow> rows = runner.history(series, since);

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
    return json_response({{"series", series}, {"columns", columns}, {"rows", std::move(out_rows)}});
}

ApiResponse post_control(Runner& runner, const ApiRequest& req, const Params&) {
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
        if (const auto it = body.find("count"); it != body.end()) {
            // The runner bounds the count; here only its type, so a huge number cannot wrap.
            if (!it->is_number_integer() ||
                (it->is_number_unsigned() &&
                 it->get<std::uint64_t>() > std::uint64_t(std::numeric_limits<long>::max()))) {
                throw ApiError(422, "invalid_body", "must be a whole number of steps or samples",
                               "count");
            }
            step.count = it->get<long>();
        }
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
    const CommandResult r = run(runner, std::move(c));
    check(r, "invalid_body");
    const auto snapshot = runner.snapshot();
    ApiResponse out = json_response({{"action", action},
                                     {"revision", r.revision},
                                     {"paused", snapshot->paused},
                                     {"t", snapshot->t},
                                     {"step", snapshot->step},
                                     {"status", status_name(snapshot->status)}});
    out.headers["X-Revision"] = std::to_string(r.revision);
    return out;
}

ApiResponse get_events(Runner& runner, const ApiRequest& req, const Params&) {
    double rate = kDefaultEventRate;
    if (const std::string* s = find_query(req, "rate")) {
        const auto value = parse_number<double>(trim(*s));
        if (!value || !(*value >= kMinEventRate && *value <= kMaxEventRate)) {
            throw ApiError(400, "bad_query", "rate must be a number of Hz in [0.1, 100]", "rate");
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
        after = runner.newest_event_seq();
    }
    ApiResponse r;
    r.content_type = "text/event-stream";
    r.headers["Cache-Control"] = "no-cache";
    r.stream = std::make_shared<EventStream>(runner, rate, after);
    return r;
}

// ---- the web console ----------------------------------------------------------------------

constexpr auto kMaxFrameWait = std::chrono::milliseconds(5000);
constexpr auto kDefaultFrameWait = std::chrono::milliseconds(1000);

// A server made without a console service (an API-only embedding, the tests').
constexpr const char* kNoConsole = "this server has no web console";

ConsoleService& available(ConsoleService* console) {
    if (console == nullptr) throw ApiError(503, "console_unavailable", kNoConsole);
    if (const std::string why = console->unavailable_reason(); !why.empty()) {
        throw ApiError(503, "console_unavailable", why);
    }
    return *console;
}

ApiResponse get_console(ConsoleService* console, const ApiRequest&, const Params&) {
    if (console == nullptr) {
        return json_response({{"available", false}, {"reason", kNoConsole}});
    }
    return json_response(console->status());
}

ApiResponse get_console_frame(ConsoleService* console, const ApiRequest& req, const Params&) {
    ConsoleService& c = available(console);
    std::uint64_t after = 0;
    if (const std::string* s = find_query(req, "after")) {
        const auto value = parse_number<std::uint64_t>(trim(*s));
        if (!value) throw ApiError(400, "bad_query", "after must be a frame seq (a whole number)", "after");
        after = *value;
    }
    auto wait = kDefaultFrameWait;
    if (const std::string* s = find_query(req, "wait_ms")) {
        const auto value = parse_number<long>(trim(*s));
        if (!value || *value < 0 || *value > kMaxFrameWait.count()) {
            throw ApiError(400, "bad_query", "wait_ms must be a whole number of ms in [0, 5000]", "wait_ms");
        }
        wait = std::chrono::milliseconds(*value);
    }
    const std::string* viewer = find_query(req, "viewer");
    if (viewer != nullptr && (viewer->empty() || viewer->size() > 64)) {
        throw ApiError(400, "bad_query", "viewer must be an id of 1 to 64 characters", "viewer");
    }
    const auto frame = c.wait_frame(after, wait, viewer != nullptr ? *viewer : "anonymous");
    available(console);   // it may have failed while we waited
    ApiResponse r;
    r.headers["Cache-Control"] = "no-store";
    if (!frame) {
        r.status = 204;
        r.content_type.clear();
        return r;
    }
    r.content_type = "image/jpeg";
    r.body = *frame->jpeg;
    r.headers["X-Frame-Seq"] = std::to_string(frame->seq);
    r.headers["X-Input-Seq"] = std::to_string(frame->input_seq);
    r.headers["X-Frame-Width"] = std::to_string(frame->width);
    r.headers["X-Frame-Height"] = std::to_string(frame->height);
    return r;
}

ApiResponse post_console_input(ConsoleService* console, const ApiRequest& req, const Params&) {
    ConsoleService& c = available(console);
    const json body = parse_body(req);
    try {
        return json_response({{"input_seq", c.push_input(body)}});
    } catch (const ConsoleInputError& e) {
        throw ApiError(422, "invalid_input", e.what(), e.path);
    }
}

ApiResponse get_console_widgets(ConsoleService* console, const ApiRequest&, const Params&) {
    return json_response(available(console).widgets());
}

// ---- the route table ----------------------------------------------------------------------

using Handler = ApiResponse (*)(Runner&, const ApiRequest&, const Params&);
using ConsoleHandler = ApiResponse (*)(ConsoleService*, const ApiRequest&, const Params&);

// What a route's body must be: checked (415) before its handler runs.
enum class Body { none, optional_json, json, merge_patch };

// A route has one handler: of the run (Runner) or of the web console (ConsoleService).
struct Route {
    const char* method;
    const char* pattern;
    Body body;
    Handler handler;
    ConsoleHandler console_handler = nullptr;
};

const std::array kRoutes = {
    Route{"GET", "/", Body::none, get_page},
    Route{"GET", "/console", Body::none, get_page},
    Route{"GET", "/api/v1/console", Body::none, nullptr, get_console},
    Route{"GET", "/api/v1/console/frame", Body::none, nullptr, get_console_frame},
    Route{"POST", "/api/v1/console/input", Body::json, nullptr, post_console_input},
    Route{"GET", "/api/v1/console/widgets", Body::none, nullptr, get_console_widgets},
    Route{"GET", "/api/v1/openapi.json", Body::none, get_openapi},
    Route{"GET", "/api/v1/mission", Body::none, get_mission},
    Route{"PUT", "/api/v1/mission", Body::json, put_mission},
    Route{"PATCH", "/api/v1/mission", Body::merge_patch, patch_mission},
    Route{"PUT", "/api/v1/topology/links/{to}/{from}", Body::optional_json, put_link},
    Route{"DELETE", "/api/v1/topology/links/{to}/{from}", Body::none, delete_link},
    Route{"PUT", "/api/v1/followers/{name}/offset", Body::json, put_offset},
    Route{"PUT", "/api/v1/channel/delay", Body::json, put_channel_delay},
    Route{"PUT", "/api/v1/channel/links/{to}/{from}", Body::json, put_channel_link},
    Route{"DELETE", "/api/v1/channel/links/{to}/{from}", Body::none, delete_channel_link},
    Route{"PUT", "/api/v1/disturbance", Body::json, put_disturbance},
    Route{"PATCH", "/api/v1/gains", Body::merge_patch, patch_gains},
    Route{"GET", "/api/v1/state", Body::none, get_state},
    Route{"GET", "/api/v1/metrics", Body::none, get_metrics},
    Route{"GET", "/api/v1/bounds", Body::none, get_bounds},
    Route{"GET", "/api/v1/history", Body::none, get_history},
    Route{"POST", "/api/v1/control", Body::json, post_control},
    Route{"GET", "/api/v1/events", Body::none, get_events},
};

bool match(std::string_view pattern, std::string_view path, Params& params) {
    const auto want = split(pattern, '/'), got = split(path, '/');
    if (want.size() != got.size()) return false;
    for (std::size_t k = 0; k < want.size(); ++k) {
        if (want[k].starts_with('{') && want[k].ends_with('}')) {
            if (got[k].empty()) return false;
            params[std::string(want[k].substr(1, want[k].size() - 2))] = std::string(got[k]);
        } else if (want[k] != got[k]) {
            return false;
        }
    }
    return true;
}

bool mutating(const std::string& method) {
    return method != "GET" && method != "OPTIONS";
}

void check_content_type(Body body, const ApiRequest& req) {
    if (body == Body::none || (body == Body::optional_json && req.body.empty())) return;
    const std::string type = media_type(req);
    if (type == "application/json" ||
        (body == Body::merge_patch && type == "application/merge-patch+json")) {
        return;
    }
    throw ApiError(
        415, "unsupported_media_type",
        std::string("the body must be ") +
            (body == Body::merge_patch ? "application/merge-patch+json or application/json"
                                       : "application/json") +
            (type.empty() ? ", and no Content-Type was given" : ", not " + type),
        "Content-Type");
}

std::string trigger_text(const TriggerEvent& e, const Snapshot& s) {
    const bool known = e.follower >= 0 && static_cast<std::size_t>(e.follower) < s.names.size();
    const json data = {
        {"seq", e.seq},
        {"t", e.t},
        {"follower", e.follower + 1},
        {"name", known ? json(s.names[static_cast<std::size_t>(e.follower)]) : json(nullptr)}};
    return "id: " + std::to_string(e.seq) + "\nevent: trigger\ndata: " + dump(data) + "\n\n";
}

}  // namespace

ApiResponse error_response(int status, const std::string& type, const std::string& message,
                           const std::string& path) {
    return json_response({{"error",
                           {{"code", status},
                            {"type", type},
                            {"message", message},
                            {"path", path.empty() ? json(nullptr) : json(path)}}}},
                         status);
}

json state_json(const Snapshot& s) {
    json vehicles = json::array();
    for (std::size_t i = 0; i < s.names.size(); ++i) {
        vehicles.push_back({{"name", s.names[i]},
                            {"eta", column_json(s.eta, i)},
                            {"v", column_json(s.v, i)},
                            {"p_hat", column_json(s.p_hat, i)},
                            {"v_hat", column_json(s.v_hat, i)},
                            {"d_hat", column_json(s.d_hat, i)},
                            {"d_true", column_json(s.d_true, i)},
                            {"U", column_json(s.U, i)},
                            {"U_event", column_json(s.U_event, i)},
                            {"formation_error", column_json(s.formation_error, i)},
                            {"events", i < s.events.size() ? json(s.events[i]) : json(nullptr)}});
    }
    return {{"mission", s.mission_name},
            {"revision", s.revision},
            {"sequence", s.sequence},
            {"t", s.t},
            {"step", s.step},
            {"samples", s.samples},
            {"status", status_name(s.status)},
            {"divergence", s.divergence.empty() ? json(nullptr) : json(s.divergence)},
            {"paused", s.paused},
            {"rtf", s.rtf},
            {"measured_rtf", s.measured_rtf},
            {"leader", {{"p", vec5_json(s.leader.p)}, {"v", vec5_json(s.leader.v)}}},
            {"vehicles", std::move(vehicles)}};
}

EventStream::EventStream(const Runner& runner, double rate_hz, std::uint64_t after_seq)
    : runner_(runner),
      period_(std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(1.0 / rate_hz))),
      due_(Clock::now()),
      last_seq_(after_seq) {}

std::string EventStream::next(const std::atomic<bool>& stop) {
    // Short sleeps, so a stopping server never waits a whole period (10 s at 0.1 Hz) for a stream.
    constexpr auto kSlice = std::chrono::milliseconds(20);
    for (auto now = Clock::now(); now < due_; now = Clock::now()) {
        if (stop.load()) return {};
        std::this_thread::sleep_for(std::min<Clock::duration>(due_ - now, kSlice));
    }
    if (stop.load()) return {};
    // Keep the cadence; a client that fell a whole period behind restarts it rather than bursting.
    const auto now = Clock::now();
    due_ = now - due_ > period_ ? now + period_ : due_ + period_;

    const auto snapshot = runner_.snapshot();
    std::string out;
    for (const TriggerEvent& e : runner_.events_since(last_seq_)) {
        out += trigger_text(e, *snapshot);
        last_seq_ = e.seq;
    }
    out += "event: state\ndata: " + dump(state_json(*snapshot)) + "\n\n";
    return out;
}

Api::Api(Runner& runner, ApiOptions options) : runner_(runner), options_(std::move(options)) {}

std::vector<RouteInfo> Api::routes() {
    std::vector<RouteInfo> out;
    for (const Route& r : kRoutes) out.push_back({r.method, r.pattern});
    return out;
}

ApiResponse Api::handle(const ApiRequest& request) {
    ApiResponse r;
    try {
        r = dispatch(request);
    } catch (const ApiError& e) {
        r = error_response(e.status, e.type, e.what(), e.path);
        for (const auto& [key, value] : e.headers) r.headers[key] = value;
    } catch (const MissionError& e) {
        r = error_response(422, "invalid_mission", e.reason(), e.path());
    } catch (const std::exception& e) {
        r = error_response(500, "internal", e.what());
    }
    if (!r.headers.contains("X-Revision")) {
        r.headers["X-Revision"] = std::to_string(runner_.revision());
    }
    return r;
}

ApiResponse Api::dispatch(const ApiRequest& request) {
    // HEAD is GET without the body, which the transport drops.
    const std::string method = request.method == "HEAD" ? "GET" : request.method;
    const Route* route = nullptr;
    Params params;
    std::vector<std::string> allowed;
    for (const Route& candidate : kRoutes) {
        Params p;
        if (!match(candidate.pattern, request.path, p)) continue;
        allowed.emplace_back(candidate.method);
        if (route == nullptr && method == candidate.method) {
            route = &candidate;
            params = std::move(p);
        }
    }
    if (allowed.empty()) {
        throw ApiError(404, "unknown_route",
                       "no route " + request.path + "; see /api/v1/openapi.json");
    }
    if (std::find(allowed.begin(), allowed.end(), "GET") != allowed.end()) {
        allowed.emplace_back("HEAD");
    }
    allowed.emplace_back("OPTIONS");
    const std::string allow = join(allowed, ", ");
    if (method == "OPTIONS") {
        ApiResponse r;
        r.status = 204;
        r.content_type.clear();
        r.headers["Allow"] = allow;
        return r;
    }
    if (route == nullptr) {
        ApiError e(405, "method_not_allowed",
                   request.method + " is not allowed on " + request.path + "; allowed: " + allow);
        e.headers["Allow"] = allow;
        throw e;
    }
    if ((mutating(method) || route->console_handler != nullptr) && !options_.token.empty()) {
        const std::string* auth = find_header(request, "Authorization");
        const std::string_view given = auth == nullptr ? std::string_view() : trim(*auth);
        const bool bearer = given.size() > 7 && iequals(given.substr(0, 7), "Bearer ");
        if (!bearer || !same_secret(trim(given.substr(7)), options_.token)) {
            ApiError e(401, "unauthorized",
                       auth == nullptr
                           ? "this server needs Authorization: Bearer <token> for changes and for its console"
                           : "wrong bearer token",
                       "Authorization");
            e.headers["WWW-Authenticate"] = "Bearer";
            throw e;
        }
    }
    if (request.body.size() > kMaxBodyBytes) {
        throw ApiError(413, "payload_too_large",
                       "the body is " + std::to_string(request.body.size()) + " bytes; at most " +
                           std::to_string(kMaxBodyBytes) + " are accepted");
    }
    check_content_type(route->body, request);
    return route->console_handler != nullptr ? route->console_handler(options_.console, request, params)
                                             : route->handler(runner_, request, params);
}

}  // namespace shoal
