// The HTTP API without the HTTP (llama.cpp's server layout): requests and responses as plain
// data (web/http_message.hpp), one flat route table, one error wrapper. Handlers, one file per
// resource (web/api_mission.cpp, web/api_run.cpp, web/api_console.cpp), turn requests into
// Runner commands and snapshots into JSON; they know no sockets, so tests and the fuzzer call
// Api::handle directly and web/server.* only carries bytes.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "sim/live/compare_slot.hpp"
#include "sim/live/runner.hpp"
#include "web/console_service.hpp"
#include "web/event_stream.hpp"
#include "web/http_message.hpp"
#include "web/limits.hpp"
#include "web/state_json.hpp"
#include "web/worker_holds.hpp"

namespace shoal {

inline constexpr const char* kApiPrefix = "/api/v1";
inline constexpr std::size_t kMaxBodyBytes = limits::kMaxBodyBytes;

struct ApiOptions {
    // Non-empty: every route of the table declared Access::token (all of /api/v1 but
    // openapi.json) needs "Authorization: Bearer <token>".
    std::string token;
    // The web console behind / and /api/v1/console/*; null: those routes answer 503.
    ConsoleService* console = nullptr;
    // Host names accepted besides loopback ones (localhost, 127.0.0.0/8, ::1): the --listen
    // address and each --allow-host. "*" accepts any Host (no DNS-rebinding defence).
    std::vector<std::string> allowed_hosts;
    // Non-empty: every route that edits the mission answers 409 with this message (a recording
    // played back: "replay is read-only"); reads and the playback's controls still work.
    std::string read_only;
    // The budget of workers held for long (web/worker_holds.hpp), shared with the event streams
    // the transport pumps: a console frame long poll takes a hold while it waits. Null: no
    // bound (an Api called directly, without a pool of workers to keep free).
    WorkerHolds* holds = nullptr;
    // Set when the server stops: a GET /state long poll ends at its next slice. Null: never.
    const std::atomic<bool>* stopping = nullptr;
    // The run the console's plots compare with (GET/PUT/DELETE /compare); null: 503 there.
    CompareSlot* compare = nullptr;
};

// Who may call a route when the server has a token.
enum class Access { open, token };

struct RouteInfo {
    std::string method, pattern;  // pattern segments "{name}" match one path segment
    Access access;
    bool edits = false;  // changes the mission: takes If-Match, answers with the new revision
};

// 127.0.0.0/8, ::1, "localhost" and names under .localhost (RFC 6761).
bool is_loopback_host(std::string_view host);
// True when `host` (a Host header's name, without its port) is one the server answers to.
bool host_allowed(std::string_view host, const std::vector<std::string>& allowed);

class Api {
  public:
    explicit Api(RunSource& runner, ApiOptions options = {});
    // Never throws: every failure becomes an error response.
    ApiResponse handle(const ApiRequest& request);
    // Every served route, in table order (the OpenAPI test walks it).
    static std::vector<RouteInfo> routes();

  private:
    ApiResponse dispatch(const ApiRequest& request);

    RunSource& runner_;
    ApiOptions options_;
    FleetJsonCache fleet_;
};

// The OpenAPI 3.0 description of every route in the table (web/openapi.cpp).
nlohmann::json openapi_document();

}  // namespace shoal
