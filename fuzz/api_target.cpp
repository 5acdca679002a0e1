// The HTTP API without sockets: each request of the input (fuzz/request_text.hpp) goes through
// Api::handle, the function web/server.cpp calls for every request. The server's promise is an
// answer for every request: a 5xx other than 503 (no console here) is a finding, and so is a
// response that says it is JSON and does not parse. One Runner and one Api (with a token, so
// both the refusal and the authorised paths are reached) serve every input; each input starts
// from the paper mission, reset, paused and at real-time speed. Putting the mission back is most
// of an input's cost (its expressions compiled and checked under ASan, about 60 %), so it is done
// only when the last input changed the mission; a world that only moved is reset, and one
// nothing touched is used as it is (the Api itself keeps no state between requests but a cache
// of the current snapshot's summaries).
#include <atomic>

#include "fuzz/request_text.hpp"
#include "fuzz/support.hpp"
#include "fuzz/targets.hpp"
#include "sim/live/runner.hpp"
#include "web/api.hpp"

namespace shoal::fuzz {

namespace {

struct Server {
    Runner runner{paper_mission(), RunnerOptions{}};
    Api api{runner, [] {
                ApiOptions o;
                o.token = "fuzz-token";
                return o;
            }()};
};

Server& shared_server() {
    static Server server;
    return server;
}

// The runner back at the start state (above) with as little work as the last input left.
void restore_start(Server& server) {
    static std::uint64_t start_revision = 0;  // 0: the paper mission not yet put
    const auto s = server.runner.snapshot();
    if (start_revision == 0 || server.runner.revision() != start_revision) {
        server.runner.run_command(command::ReplaceMission{paper_mission()});
        start_revision = server.runner.revision();
    } else if (s->step != 0 || !s->paused) {
        server.runner.run_command(command::Reset{});
    }
    if (server.runner.snapshot()->rtf != 1.0) server.runner.run_command(command::Speed{1.0});
}

std::string check_response(const ApiRequest& q, const ApiResponse& r) {
    const std::string what = q.method + " " + q.path;
    if (r.status >= 500 && r.status != 503) {
        return what + " answered " + std::to_string(r.status) + ": " + r.body;
    }
    if (r.status < 100 || r.status > 599)
        return what + " answered status " + std::to_string(r.status);
    if (r.content_type.starts_with("application/json") && !r.body.empty() &&
        nlohmann::json::parse(r.body, nullptr, false).is_discarded()) {
        return what + " answered JSON that does not parse: " + r.body.substr(0, 200);
    }
    return "";
}

}  // namespace

std::string api_input(std::string_view data) {
    return guarded([&]() -> std::string {
        Server& server = shared_server();
        restore_start(server);
        for (const ApiRequest& q : parse_request_text(data)) {
            const ApiResponse r = server.api.handle(q);
            if (std::string bad = check_response(q, r); !bad.empty()) return bad;
            if (r.stream) {
                const std::atomic<bool> stop{false};
                r.stream->next(stop);  // the first event is due at once
            }
        }
        server.runner.run_command(command::Pause{});
        return "";
    });
}

}  // namespace shoal::fuzz
