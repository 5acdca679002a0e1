// The HTTP API without the HTTP (llama.cpp's server layout): requests and responses as plain
// data, one flat route table, one error wrapper. Handlers turn requests into Runner commands and
// snapshots into JSON; they know no sockets, so tests call Api::handle directly and
// web/server.* only carries bytes.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/runner.hpp"
#include "web/console_service.hpp"

namespace shoal {

inline constexpr const char* kApiPrefix = "/api/v1";
inline constexpr std::size_t kMaxBodyBytes = std::size_t{1} << 20;  // 1 MiB; larger is 413

// Header names are matched case-insensitively (HTTP semantics), whatever their spelling here.
struct ApiRequest {
    std::string method, path;  // path without the query string, percent-decoded
    std::map<std::string, std::string> query, headers;
    std::string body;
};

class EventStream;

struct ApiResponse {
    int status = 200;
    std::string content_type = "application/json";
    std::string body;
    std::map<std::string, std::string> headers;
    // Set for GET /events only: the body is this stream, which the transport pumps until the
    // client leaves or the server stops.
    std::shared_ptr<EventStream> stream;
};

struct ApiOptions {
    std::string token;  // non-empty: every mutating request needs "Authorization: Bearer <token>"
    // The web console behind / and /api/v1/console/*; null: those routes answer 503. Its routes
    // need the token for reads too: a frame shows everything the API would.
    ConsoleService* console = nullptr;
};

struct RouteInfo {
    std::string method, pattern;  // pattern segments "{name}" match one path segment
};

// The error body every failure carries: {"error": {"code", "type", "message", "path"}}; `code`
// is the HTTP status (as llama.cpp's server does), `type` names the failure for scripts, `path`
// is the JSON path of the offending field or parameter (null when there is none).
ApiResponse error_response(int status, const std::string& type, const std::string& message,
                           const std::string& path = "");

// The /state document of one snapshot (also the `state` event of the stream).
nlohmann::json state_json(const Snapshot& s);

// Server-Sent Events for GET /events: a `state` event every 1/rate seconds and, before it, one
// `trigger` event (with `id: seq`, so a reconnecting client can send Last-Event-ID) for every
// trigger event since the previous call.
class EventStream {
  public:
    EventStream(const Runner& runner, double rate_hz, std::uint64_t after_seq);
    // Waits until the next state is due and returns the text to send; empty once `stop` is set.
    std::string next(const std::atomic<bool>& stop);

  private:
    const Runner& runner_;
    std::chrono::steady_clock::duration period_;
    std::chrono::steady_clock::time_point due_;
    std::uint64_t last_seq_;
};

class Api {
  public:
    explicit Api(Runner& runner, ApiOptions options = {});
    // Never throws: every failure becomes an error response.
    ApiResponse handle(const ApiRequest& request);
    // Every served route, in table order (the OpenAPI test walks it).
    static std::vector<RouteInfo> routes();

  private:
    ApiResponse dispatch(const ApiRequest& request);

    Runner& runner_;
    ApiOptions options_;
};

// The OpenAPI 3.0 description of every route in the table (web/openapi.cpp).
nlohmann::json openapi_document();

}  // namespace shoal
