// The route table, the dispatch (Host and Origin checks, authentication as each route
// declares it, body limits and media types) and the one error wrapper (Api::handle). The
// handlers live by resource in web/api_mission.cpp, web/api_run.cpp and web/api_console.cpp.
#include "web/api.hpp"

#include <arpa/inet.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <future>

#include "sim/mission/mission_json.hpp"
#include "web/handlers.hpp"

namespace shoal {

namespace {

using nlohmann::json;

// What a route's body must be: checked (415) before its handler runs.
enum class Body { none, optional_json, json, merge_patch };

struct Route {
    const char* method;
    const char* pattern;
    Body body;
    Access access;
    Handler handler;
    bool edits = false;  // changes the mission: refused as a whole when the API is read-only
};

ApiResponse get_openapi(const ApiContext&, const ApiRequest&, const Params&) {
    return json_response(openapi_document());
}

// The page and the API's description are public: they say nothing about the run. Everything
// else shows or changes the run, so a server with a token wants it for reads too.
constexpr Access kOpen = Access::open, kToken = Access::token;
constexpr bool kEdits = true;
const std::array kRoutes = {
    Route{"GET", "/", Body::none, kOpen, get_page},
    Route{"GET", "/console", Body::none, kOpen, get_page},
    Route{"GET", "/api/v1/openapi.json", Body::none, kOpen, get_openapi},
    Route{"GET", "/api/v1/console", Body::none, kToken, get_console},
    Route{"GET", "/api/v1/console/frame", Body::none, kToken, get_console_frame},
    Route{"POST", "/api/v1/console/input", Body::json, kToken, post_console_input},
    Route{"GET", "/api/v1/console/widgets", Body::none, kToken, get_console_widgets},
    Route{"GET", "/api/v1/mission", Body::none, kToken, get_mission},
    Route{"PUT", "/api/v1/mission", Body::json, kToken, put_mission, kEdits},
    Route{"PATCH", "/api/v1/mission", Body::merge_patch, kToken, patch_mission, kEdits},
    Route{"GET", "/api/v1/mission/timeline", Body::none, kToken, get_timeline},
    Route{"POST", "/api/v1/mission/timeline", Body::json, kToken, post_timeline, kEdits},
    Route{"DELETE", "/api/v1/mission/timeline/{index}", Body::none, kToken, delete_timeline_action,
          kEdits},
    Route{"GET", "/api/v1/mission/session", Body::none, kToken, get_session},
    Route{"PUT", "/api/v1/topology/links/{to}/{from}", Body::optional_json, kToken, put_link,
          kEdits},
    Route{"DELETE", "/api/v1/topology/links/{to}/{from}", Body::none, kToken, delete_link, kEdits},
    Route{"PUT", "/api/v1/followers/{name}/offset", Body::json, kToken, put_offset, kEdits},
    Route{"PUT", "/api/v1/channel/delay", Body::json, kToken, put_channel_delay, kEdits},
    Route{"PUT", "/api/v1/channel/links/{to}/{from}", Body::json, kToken, put_channel_link, kEdits},
    Route{"DELETE", "/api/v1/channel/links/{to}/{from}", Body::none, kToken, delete_channel_link,
          kEdits},
    Route{"PUT", "/api/v1/disturbance", Body::json, kToken, put_disturbance, kEdits},
    Route{"PATCH", "/api/v1/gains", Body::merge_patch, kToken, patch_gains, kEdits},
    Route{"GET", "/api/v1/state", Body::none, kToken, get_state},
    Route{"GET", "/api/v1/metrics", Body::none, kToken, get_metrics},
    Route{"GET", "/api/v1/channel/stats", Body::none, kToken, get_channel_stats},
    Route{"GET", "/api/v1/bounds", Body::none, kToken, get_bounds},
    Route{"GET", "/api/v1/history", Body::none, kToken, get_history},
    Route{"POST", "/api/v1/control", Body::json, kToken, post_control},
    Route{"GET", "/api/v1/events", Body::none, kToken, get_events},
};

// Segment by segment, stopping at the first that differs: every request is matched against
// every route, and splitting a long path into a vector for each of them was most of the cost of
// a request with a path of thousands of segments (the api fuzz target's inputs).
bool match(std::string_view pattern, std::string_view path, Params& params) {
    constexpr auto npos = std::string_view::npos;
    for (;;) {
        const std::size_t want_end = pattern.find('/'), got_end = path.find('/');
        const std::string_view want = pattern.substr(0, want_end), got = path.substr(0, got_end);
        if (want.starts_with('{') && want.ends_with('}')) {
            if (got.empty()) return false;
            params[std::string(want.substr(1, want.size() - 2))] = std::string(got);
        } else if (want != got) {
            return false;
        }
        if ((want_end == npos) != (got_end == npos)) return false;  // more segments on one side
        if (want_end == npos) return true;
        pattern.remove_prefix(want_end + 1);
        path.remove_prefix(got_end + 1);
    }
}

bool mutating(const std::string& method) {
    return method != "GET" && method != "HEAD" && method != "OPTIONS";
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

// The host name of an authority ("name", "name:port", "[v6]", "[v6]:port"), lower case, without
// brackets or a trailing dot; empty when it cannot be one.
std::string authority_host(std::string_view a) {
    std::string_view name;
    if (a.starts_with('[')) {
        const std::size_t close = a.find(']');
        if (close == std::string_view::npos) return "";
        name = a.substr(1, close - 1);
        const std::string_view rest = a.substr(close + 1);
        if (!rest.empty() && !rest.starts_with(':')) return "";
    } else {
        name = a.substr(0, a.find(':'));
    }
    if (name.ends_with('.')) name.remove_suffix(1);
    return lower(name);
}

// DNS rebinding (a page whose name resolves to 127.0.0.1) shows in the Host header, which the
// browser fills with the attacker's name; cross-site requests show in Origin. A request without
// Host comes from no browser (every browser sends it), so it is not what this defends against.
void check_host_and_origin(const ApiRequest& req, const ApiOptions& options) {
    const std::string* host = find_header(req, "Host");
    if (host != nullptr && !host_allowed(authority_host(trim(*host)), options.allowed_hosts)) {
        throw ApiError(403, "forbidden_host",
                       "this server does not answer to the name '" + std::string(trim(*host)) +
                           "'; start it with --allow-host NAME to accept it",
                       "Host");
    }
    if (!mutating(req.method)) return;
    const std::string* origin = find_header(req, "Origin");
    if (origin == nullptr) return;  // not sent by a browser (curl, scripts)
    const std::string_view o = trim(*origin);
    const std::size_t scheme = o.find("://");
    const std::string_view authority =
        scheme == std::string_view::npos ? std::string_view() : o.substr(scheme + 3);
    // Same origin (the page this server served), or a name the operator allowed by hand.
    const bool same = host != nullptr && !authority.empty() && iequals(authority, trim(*host));
    const std::string name = authority.empty() ? "" : authority_host(authority);
    const bool listed =
        !name.empty() && std::find(options.allowed_hosts.begin(), options.allowed_hosts.end(),
                                   name) != options.allowed_hosts.end();
    const bool any = std::find(options.allowed_hosts.begin(), options.allowed_hosts.end(), "*") !=
                     options.allowed_hosts.end();
    if (!same && !listed && !any) {
        throw ApiError(403, "forbidden_origin",
                       "a change from the page at " + std::string(o) +
                           " is refused: only this server's own page (or an --allow-host name) "
                           "may change the run",
                       "Origin");
    }
}

void check_token(const ApiRequest& req, const std::string& token) {
    const std::string* auth = find_header(req, "Authorization");
    const std::string_view given = auth == nullptr ? std::string_view() : trim(*auth);
    const bool bearer = given.size() > 7 && iequals(given.substr(0, 7), "Bearer ");
    if (bearer && same_secret(trim(given.substr(7)), token)) return;
    ApiError e(
        401, "unauthorized",
        auth == nullptr ? "this server needs Authorization: Bearer <token>" : "wrong bearer token",
        "Authorization");
    e.headers["WWW-Authenticate"] = "Bearer";
    throw e;
}

}  // namespace

bool is_loopback_host(std::string_view host) {
    const std::string name = lower(host);
    if (name == "localhost" || name.ends_with(".localhost")) return true;  // RFC 6761
    in_addr v4{};
    if (inet_pton(AF_INET, name.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
    in6_addr v6{};
    return inet_pton(AF_INET6, name.c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

bool host_allowed(std::string_view host, const std::vector<std::string>& allowed) {
    if (host.empty()) return false;
    if (is_loopback_host(host)) return true;
    const std::string name = lower(host);
    return std::any_of(allowed.begin(), allowed.end(),
                       [&](const std::string& a) { return a == "*" || lower(a) == name; });
}

VersionedMission current_mission(const RunSource& runner) {
    for (;;) {
        const std::uint64_t before = runner.revision();
        Mission m = runner.mission();
        if (runner.revision() == before) return {std::move(m), before};
    }
}

CommandResult run_command(RunSource& runner, Command c) {
    auto done = runner.submit(std::move(c));
    if (done.wait_for(limits::kCommandTimeout) != std::future_status::ready) {
        throw ApiError(503, "runner_busy",
                       "the simulation did not take the command within " +
                           std::to_string(limits::kCommandTimeout.count()) + " s");
    }
    return done.get();
}

void check(const CommandResult& r, const char* invalid_type) {
    switch (r.refusal) {
        case RefusalKind::none:
            return;
        case RefusalKind::invalid:
            throw ApiError(422, invalid_type, r.message, r.path);
        case RefusalKind::stale:
            throw ApiError(409, "stale_revision", r.message, r.path);
        case RefusalKind::conflict:
            throw ApiError(409, "conflict", r.message, r.path);
        case RefusalKind::stopped:
            throw ApiError(503, "runner_stopped", r.message, r.path);
        case RefusalKind::failed:
            break;
    }
    throw ApiError(500, "internal", r.message, r.path);
}

Api::Api(RunSource& runner, ApiOptions options) : runner_(runner), options_(std::move(options)) {}

std::vector<RouteInfo> Api::routes() {
    std::vector<RouteInfo> out;
    for (const Route& r : kRoutes) out.push_back({r.method, r.pattern, r.access, r.edits});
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
    } catch (const std::bad_alloc&) {
        // A request that needs more memory than is left is refused; the server goes on.
        r = error_response(503, "out_of_memory", "not enough memory to carry out this request");
    } catch (const std::exception& e) {
        r = error_response(500, "internal", e.what());
    }
    if (!r.headers.contains("X-Revision") && r.status != 401 && r.status != 403) {
        r.headers["X-Revision"] = std::to_string(runner_.revision());
    }
    return r;
}

ApiResponse Api::dispatch(const ApiRequest& request) {
    check_host_and_origin(request, options_);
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
    if (method == "OPTIONS") {  // the methods only, for anyone (a browser's preflight has no token)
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
    if (route->access == Access::token && !options_.token.empty()) {
        check_token(request, options_.token);
    }
    if (request.body.size() > kMaxBodyBytes) {
        throw ApiError(413, "payload_too_large",
                       "the body is " + std::to_string(request.body.size()) + " bytes; at most " +
                           std::to_string(kMaxBodyBytes) + " are accepted");
    }
    if (route->edits && !options_.read_only.empty()) {
        throw ApiError(409, "read_only", options_.read_only);
    }
    check_content_type(route->body, request);
    const ApiContext ctx{runner_, options_.console, fleet_, options_.holds, options_.stopping};
    return route->handler(ctx, request, params);
}

}  // namespace shoal
