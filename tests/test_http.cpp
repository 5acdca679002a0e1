// The API over real HTTP: httplib::Client against HttpServer on a loopback ephemeral port, for
// every route and every error status, the SSE stream, a live edit seen in /state, concurrent
// readers and editors while the runner runs fast, the start-up security rule and a clean stop.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/topology.hpp"
#include "web/api.hpp"
#include "web/limits.hpp"
#include "web/server.hpp"

// After Eigen (through the headers above): httplib.h pulls in <resolv.h>, whose `_res` macro
// would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace shoal {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string mission_file() {
    return std::string(SHOAL_SOURCE_DIR) + "/missions/paper.json";
}

ServerOptions loopback(std::string token = "") {
    ServerOptions o;
    o.host = "127.0.0.1";
    o.port = 0;
    o.token = std::move(token);
    return o;
}

httplib::Client client_for(const HttpServer& server) {
    httplib::Client c("127.0.0.1", server.bound_port());
    c.set_connection_timeout(2, 0);
    c.set_read_timeout(3, 0);
    return c;
}

// Checks the status and that the body is the API's JSON (an error object when >= 400).
json expect_json(const httplib::Result& r, int status, const std::string& what) {
    EXPECT_TRUE(r) << what << ": " << httplib::to_string(r.error());
    if (!r) return nullptr;
    EXPECT_EQ(r->status, status) << what << ": " << r->body;
    EXPECT_EQ(r->get_header_value("Content-Type"), "application/json") << what;
    const json body = json::parse(r->body, nullptr, false);
    EXPECT_FALSE(body.is_discarded()) << what << ": " << r->body;
    if (status >= 400 && !body.is_discarded()) {
        EXPECT_EQ(body["error"]["code"], status) << what;
        EXPECT_TRUE(body["error"]["message"].is_string()) << what;
    }
    return body;
}

// Reads an SSE stream until `count` state events have arrived, for 3 s at most (a stream that
// sends something else forever must fail the test, not hang it).
std::vector<json> read_states(httplib::Client& client, const std::string& path, std::size_t count) {
    std::string buffer;
    std::vector<json> states;
    const std::string marker = "event: state\ndata: ";
    const auto deadline = Clock::now() + std::chrono::seconds(3);
    client.Get(path, [&](const char* data, std::size_t length) {
        buffer.append(data, length);
        for (std::size_t at; (at = buffer.find(marker)) != std::string::npos;) {
            const std::size_t start = at + marker.size(), end = buffer.find("\n\n", start);
            if (end == std::string::npos) break;
            states.push_back(json::parse(buffer.substr(start, end - start), nullptr, false));
            buffer.erase(0, end + 2);
        }
        return states.size() < count && Clock::now() < deadline;
    });
    return states;
}

class HttpTest : public ::testing::Test {
  protected:
    HttpTest()
        : runner_(load_mission_file(mission_file()), RunnerOptions{}),
          server_(runner_, loopback()),
          client_(client_for(server_)) {}

    httplib::Result put(const std::string& path, const json& body,
                        const httplib::Headers& headers = {}) {
        return client_.Put(path, headers, body.dump(), "application/json");
    }
    httplib::Result patch(const std::string& path, const json& body,
                          const httplib::Headers& headers = {}) {
        return client_.Patch(path, headers, body.dump(), "application/merge-patch+json");
    }
    httplib::Result control(const json& body) {
        return client_.Post("/api/v1/control", body.dump(), "application/json");
    }

    Runner runner_;
    HttpServer server_;
    httplib::Client client_;
};

TEST_F(HttpTest, EveryRouteAnswersOverHttp) {
    const json mission = json::parse(client_.Get("/api/v1/mission")->body);
    // In an order where each request is valid after the previous ones.
    const std::vector<std::pair<std::string, std::function<httplib::Result()>>> calls = {
        {"GET /", [&] { return client_.Get("/"); }},
        {"GET /api/v1/openapi.json", [&] { return client_.Get("/api/v1/openapi.json"); }},
        {"GET /api/v1/mission", [&] { return client_.Get("/api/v1/mission"); }},
        {"PUT /api/v1/mission", [&] { return put("/api/v1/mission", mission); }},
        {"PATCH /api/v1/mission",
         [&] {
             return patch("/api/v1/mission", {{"controller", {{"kappa1", 0.12}}}});
         }},
        {"POST /api/v1/mission/timeline",
         [&] {
             return client_.Post("/api/v1/mission/timeline",
                                 R"({"at": 500, "action": "link_down", "to": 2, "from": 0})",
                                 "application/json");
         }},
        {"GET /api/v1/mission/timeline", [&] { return client_.Get("/api/v1/mission/timeline"); }},
        {"DELETE /api/v1/mission/timeline/{index}",
         [&] { return client_.Delete("/api/v1/mission/timeline/0"); }},
        {"GET /api/v1/mission/session", [&] { return client_.Get("/api/v1/mission/session"); }},
        {"PUT /api/v1/topology/links/{to}/{from}",
         [&] { return client_.Put("/api/v1/topology/links/3/0"); }},
        {"DELETE /api/v1/topology/links/{to}/{from}",
         [&] { return client_.Delete("/api/v1/topology/links/3/0"); }},
        {"PUT /api/v1/followers/{name}/offset",
         [&] {
             return put("/api/v1/followers/AUV1/offset", {0.0, 26.0, 0.0, 0.0, 0.0});
         }},
        {"PUT /api/v1/channel/delay",
         [&] {
             return put("/api/v1/channel/delay", {{"model", "constant"}, {"value", 1}});
         }},
        {"PUT /api/v1/channel/links/{to}/{from}",
         [&] {
             return put("/api/v1/channel/links/1/0", {{"loss", 0.1}});
         }},
        {"DELETE /api/v1/channel/links/{to}/{from}",
         [&] { return client_.Delete("/api/v1/channel/links/1/0"); }},
        {"PUT /api/v1/disturbance",
         [&] { return put("/api/v1/disturbance", mission["disturbance"]); }},
        {"PATCH /api/v1/gains",
         [&] {
             return patch("/api/v1/gains", {{"trigger", {{"kappa4", 0.11}}}});
         }},
        {"GET /api/v1/state", [&] { return client_.Get("/api/v1/state"); }},
        {"GET /api/v1/metrics", [&] { return client_.Get("/api/v1/metrics"); }},
        {"GET /api/v1/channel/stats", [&] { return client_.Get("/api/v1/channel/stats"); }},
        {"GET /api/v1/bounds", [&] { return client_.Get("/api/v1/bounds"); }},
        {"GET /api/v1/history",
         [&] { return client_.Get("/api/v1/history?series=d_hat&since=0"); }},
        {"POST /api/v1/control",
         [&] {
             return control({{"action", "step"}, {"unit", "sample"}, {"count", 2}});
         }},
    };
    // EventsStreamStatesAndParse; the console's routes against a console: test_web_console.cpp.
    std::vector<std::string> covered{"GET /api/v1/events",         "GET /console",
                                     "GET /api/v1/console",        "GET /api/v1/console/frame",
                                     "POST /api/v1/console/input", "GET /api/v1/console/widgets"};
    for (const auto& [name, call] : calls) {
        SCOPED_TRACE(name);
        covered.push_back(name);
        const httplib::Result r = call();
        ASSERT_TRUE(r) << httplib::to_string(r.error());
        EXPECT_EQ(r->status, 200) << r->body;
        EXPECT_FALSE(r->get_header_value("X-Revision").empty());
        if (name != "GET /") {
            EXPECT_FALSE(json::parse(r->body, nullptr, false).is_discarded()) << r->body;
        }
    }
    // A route added to the table without a case here fails this test.
    for (const RouteInfo& route : Api::routes()) {
        const std::string name = route.method + " " + route.pattern;
        EXPECT_NE(std::find(covered.begin(), covered.end(), name), covered.end())
            << name << " untested over HTTP";
    }
    EXPECT_EQ(runner_.revision(), 13u);  // one PUT and eleven live edits

    const auto csv = client_.Get("/api/v1/history?series=events", {{"Accept", "text/csv"}});
    ASSERT_TRUE(csv);
    EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv");
    EXPECT_EQ(csv->body.substr(0, 22), "t,AUV1,AUV2,AUV3,AUV4,");
    const auto head = client_.Head("/api/v1/state");
    ASSERT_TRUE(head);
    EXPECT_EQ(head->status, 200);
}

TEST_F(HttpTest, EveryErrorStatusOverHttp) {
    expect_json(client_.Patch("/api/v1/mission", "{\"time\": ", "application/json"), 400,
                "malformed JSON");
    expect_json(client_.Get("/api/v1/nowhere"), 404, "unknown route");
    const json follower =
        expect_json(put("/api/v1/followers/Nemo/offset", {1, 2, 3, 4, 5}), 404, "unknown follower");
    EXPECT_EQ(follower["error"]["path"], "name");
    const auto not_allowed = client_.Post("/api/v1/state", "{}", "application/json");
    expect_json(not_allowed, 405, "wrong method");
    EXPECT_EQ(not_allowed->get_header_value("Allow"), "GET, HEAD, OPTIONS");
    const json stale =
        expect_json(patch("/api/v1/gains", {{"fxtso", {{"k4", 1.5}}}}, {{"If-Match", "\"7\""}}),
                    409, "stale revision");
    EXPECT_EQ(stale["error"]["path"], "If-Match");
    // Over the limit httplib refuses the body itself; the error still has the API's shape.
    const std::string big(kMaxBodyBytes + 1, ' ');
    expect_json(client_.Put("/api/v1/mission", big, "application/json"), 413, "too large");
    expect_json(client_.Put("/api/v1/mission", "name = 'x'", "text/plain"), 415, "not JSON");
    const json invalid =
        expect_json(patch("/api/v1/gains", {{"controller", {{"kappa2", -1}}}}), 422, "invalid");
    EXPECT_EQ(invalid["error"]["path"], "controller.kappa2");
    EXPECT_EQ(runner_.revision(), 1u);

    Runner runner(load_mission_file(mission_file()), RunnerOptions{});
    HttpServer guarded(runner, loopback("tide"));
    httplib::Client c = client_for(guarded);
    expect_json(c.Post("/api/v1/control", R"({"action": "start"})", "application/json"), 401,
                "no token");
    c.set_bearer_token_auth("tide");
    expect_json(c.Post("/api/v1/control", R"({"action": "step"})", "application/json"), 200,
                "with the token");
}

TEST_F(HttpTest, EventsStreamStatesAndParse) {
    ASSERT_TRUE(control({{"action", "speed"}, {"rtf", 100}}));
    ASSERT_TRUE(control({{"action", "start"}}));
    const auto start = Clock::now();
    const std::vector<json> states = read_states(client_, "/api/v1/events?rate=20", 2);
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    ASSERT_EQ(states.size(), 2u);
    EXPECT_LT(elapsed, 2.0);
    for (const json& s : states) {
        ASSERT_FALSE(s.is_discarded());
        EXPECT_EQ(s.at("vehicles").size(), 5u);
        EXPECT_FALSE(s.at("paused").get<bool>());
    }
    EXPECT_GT(states[1]["t"].get<double>(), states[0]["t"].get<double>());  // running: time moved
    const auto bad = client_.Get("/api/v1/events?rate=0");
    expect_json(bad, 400, "rate out of range");
}

TEST_F(HttpTest, LiveOffsetEditShowsInTheNextState) {
    const json before = json::parse(client_.Get("/api/v1/state")->body);
    const double y_error = before["vehicles"][0]["formation_error"][1].get<double>();
    const double y_offset =
        json::parse(client_.Get("/api/v1/mission")->body)["vehicles"]["followers"][0]["offset"][1];

    const json edit = expect_json(
        put("/api/v1/followers/AUV1/offset", {0.0, y_offset + 5.0, 0.0, 0.0, 0.0}), 200, "edit");
    ASSERT_EQ(edit["revision"], 2);
    expect_json(control({{"action", "step"}}), 200, "step");

    const json after = json::parse(client_.Get("/api/v1/state")->body);
    EXPECT_EQ(after["revision"], 2);
    EXPECT_EQ(after["step"], 1);
    EXPECT_TRUE(after["paused"].get<bool>());
    // The target moved 5 m in y, so the formation error did (one 10 ms step barely moves the
    // vehicle).
    EXPECT_NEAR(after["vehicles"][0]["formation_error"][1].get<double>(), y_error - 5.0, 0.05);
    EXPECT_EQ(
        json::parse(client_.Get("/api/v1/mission")->body)["vehicles"]["followers"][0]["offset"][1],
        y_offset + 5.0);
}

TEST_F(HttpTest, ConcurrentReadsAndEditsWhileRunningFast) {
    ASSERT_TRUE(control({{"action", "speed"}, {"rtf", 1000}}));
    ASSERT_TRUE(control({{"action", "start"}}));
    std::atomic<int> responses{0}, edits_applied{0}, malformed{0};
    // A fixed number of rounds, not a time window: on a loaded machine a window counts the
    // machine's load, not the server's behaviour.
    constexpr int kRounds = 12;
    const auto work = [&](int id) {
        httplib::Client c = client_for(server_);
        for (int k = 0; k < kRounds; ++k) {
            std::vector<httplib::Result> results;
            results.push_back(c.Get("/api/v1/state"));
            auto mission = c.Get("/api/v1/mission");
            const std::string etag = mission ? mission->get_header_value("ETag") : "";
            results.push_back(std::move(mission));
            // Conditional edits race each other: 200 for the winner, 409 for the rest.
            const json gains = {{"trigger", {{"kappa4", 0.05 + 0.001 * ((id + k) % 20)}}}};
            results.push_back(
                c.Patch("/api/v1/gains", {{"If-Match", etag}}, gains.dump(), "application/json"));
            results.push_back(c.Put("/api/v1/followers/AUV" + std::to_string(id + 1) + "/offset",
                                    json::array({0.0, 20.0 + k % 10, 0.0, 0.0, 0.0}).dump(),
                                    "application/json"));
            results.push_back(
                c.Patch("/api/v1/gains", R"({"fxtdo": {"k1": -1}})", "application/json"));  // 422
            for (const auto& r : results) {
                ++responses;
                const bool ok_status =
                    r && (r->status == 200 || r->status == 409 || r->status == 422);
                const json body = r ? json::parse(r->body, nullptr, false) : json();
                const bool well_formed = ok_status && !body.is_discarded() &&
                                         (r->status == 200 || body["error"]["code"] == r->status);
                if (!well_formed) ++malformed;
                if (r && r->status == 200 && body.contains("revision") &&
                    r->get_header_value("X-Revision") != "") {
                    ++edits_applied;
                }
            }
        }
    };
    std::vector<std::thread> clients;
    for (int id = 0; id < 4; ++id) clients.emplace_back(work, id);
    for (auto& t : clients) t.join();

    EXPECT_EQ(malformed.load(), 0);
    EXPECT_EQ(responses.load(), 4 * kRounds * 5);
    EXPECT_GT(edits_applied.load(), 0);
    const json state = json::parse(client_.Get("/api/v1/state")->body);
    EXPECT_NE(state["status"], "diverged") << state["divergence"];
    EXPECT_GT(state["t"].get<double>(), 1.0);
    EXPECT_EQ(state["revision"].get<std::uint64_t>(), runner_.revision());
}

// Sends raw request bytes (httplib::Client always adds Content-Length) and returns the reply.
std::string raw_exchange(int port, const std::string& request) {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<std::uint16_t>(port));
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval timeout{2, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
    std::string reply;
    if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0 &&
        ::send(fd, request.data(), request.size(), 0) == static_cast<ssize_t>(request.size())) {
        char buffer[4096];
        for (ssize_t n; (n = ::recv(fd, buffer, sizeof buffer, 0)) > 0;)
            reply.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(fd);
    return reply;
}

TEST_F(HttpTest, PutWithoutContentLengthHasAnEmptyBody) {
    // What `curl -X PUT URL` sends: RFC 9112 reads it as an empty body, not a malformed request.
    const std::string reply = raw_exchange(
        server_.bound_port(),
        "PUT /api/v1/topology/links/3/0 HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(reply.substr(0, 15), "HTTP/1.1 200 OK") << reply;
    EXPECT_EQ(runner_.revision(), 2u);
    EXPECT_EQ(link_weight(runner_.mission().topology, 2, kLeaderSender), 1.0);
}

// Over real HTTP: a page on evil.example whose name resolves to 127.0.0.1 (DNS
// rebinding) sends Host: evil.example; a cross-site page sends its Origin.
TEST_F(HttpTest, ForeignHostAndCrossSiteChangesAre403) {
    const std::string rebound = raw_exchange(
        server_.bound_port(),
        "GET /api/v1/mission HTTP/1.1\r\nHost: evil.example:8080\r\nConnection: close\r\n\r\n");
    EXPECT_EQ(rebound.substr(0, 12), "HTTP/1.1 403") << rebound;
    EXPECT_NE(rebound.find("\"forbidden_host\""), std::string::npos) << rebound;
    EXPECT_EQ(rebound.find("\"vehicles\""), std::string::npos) << "the mission leaked";
    const json refused =
        expect_json(client_.Post("/api/v1/control", {{"Origin", "http://evil.example"}},
                                 R"({"action": "start"})", "application/json"),
                    403, "a cross-site control");
    EXPECT_EQ(refused["error"]["type"], "forbidden_origin");
    EXPECT_TRUE(runner_.snapshot()->paused);
    const std::string own = "http://127.0.0.1:" + std::to_string(server_.bound_port());
    expect_json(client_.Post("/api/v1/control", {{"Origin", own}}, R"({"action": "pause"})",
                             "application/json"),
                200, "the server's own page");
}

// Over real HTTP: with a token, every /api/v1 read needs it too.
TEST(HttpSecurity, ATokenGuardsReads) {
    Runner runner(load_mission_file(mission_file()), RunnerOptions{});
    HttpServer server(runner, loopback("kelp"));
    httplib::Client c = client_for(server);
    for (const char* path : {"/api/v1/mission", "/api/v1/state", "/api/v1/metrics",
                             "/api/v1/history", "/api/v1/bounds", "/api/v1/events"}) {
        expect_json(c.Get(path), 401, path);
    }
    const auto page = c.Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    expect_json(c.Get("/api/v1/openapi.json"), 200, "the API's description");
    expect_json(c.Get("/api/v1/state", {{"Authorization", "Bearer kelp"}}), 200, "with the token");
}

// Connections that send half a request, or nothing, wait in the gate and hold
// no worker, so a normal request is answered at once. The limits here are generous (a loaded
// machine must not fail it); before the gate, each of the 16 workers sat out a 5 s read
// timeout per slow connection and the answer came after about a minute.
TEST(HttpSlowClients, TwoHundredSlowOrIdleConnectionsDoNotStarveARequest) {
    Runner runner(load_mission_file(mission_file()), RunnerOptions{});
    HttpServer server(runner, loopback());
    std::vector<int> slow;
    for (int k = 0; k < 200; ++k) {
        const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
        sockaddr_in address{};
        address.sin_family = AF_INET;
        address.sin_port = htons(static_cast<std::uint16_t>(server.bound_port()));
        address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        ASSERT_EQ(::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
        // Half a request head, half a body, or nothing at all.
        const std::string part = k % 3 == 0 ? "GET /api/v1/state HTTP/1.1\r\nHost: 127.0"
                                 : k % 3 == 1
                                     ? "PUT /api/v1/mission HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                                       "Content-Type: application/json\r\n"
                                       "Content-Length: 1000\r\n\r\n{\"na"
                                     : "";
        if (!part.empty()) {
            ASSERT_EQ(::send(fd, part.data(), part.size(), 0), ssize_t(part.size()));
        }
        slow.push_back(fd);
    }
    httplib::Client c("127.0.0.1", server.bound_port());
    c.set_connection_timeout(5, 0);
    c.set_read_timeout(5, 0);
    const auto start = Clock::now();
    const auto r = c.Get("/api/v1/state");
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    ASSERT_TRUE(r) << httplib::to_string(r.error()) << " after " << seconds << " s";
    EXPECT_EQ(r->status, 200);
    std::printf("GET /state with 200 slow connections open: answered in %.1f ms\n", seconds * 1e3);
    for (const int fd : slow) ::close(fd);
}

// The status of the answer to GET `target` with `headers` (whole lines), and its error body
// as "type: message" (empty when it is not one).
std::pair<int, std::string> get_raw(int port, const std::string& target,
                                    const std::string& headers = "") {
    const std::string answer =
        raw_exchange(port, "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n" + headers +
                               "Connection: close\r\n\r\n");
    if (answer.size() < 12) return {-1, "no answer"};
    const int status = std::stoi(answer.substr(9, 3));
    const json body = json::parse(answer.substr(answer.find("\r\n\r\n") + 4), nullptr, false);
    const bool error = body.is_object() && body.contains("error");
    return {status, error ? body["error"]["type"].get<std::string>() + ": " +
                                body["error"]["message"].get<std::string>()
                          : ""};
}

// The head may be 16 KiB, but cpp-httplib reads no line of it longer than 8 KiB: the request
// line (a long vehicles= selection) is refused with 414 and a header line with 431, each
// saying which limit it passed, while a head of shorter lines may still reach 16 KiB.
TEST(HttpLimits, EachLineOfTheHeadIsBoundedAsDocumented) {
    Runner runner(load_mission_file(mission_file()), RunnerOptions{});
    HttpServer server(runner, loopback());
    const int port = server.bound_port();
    const std::string line = std::to_string(limits::kMaxLineBytes) + " bytes";
    // "GET " + target + " HTTP/1.1\r\n" of exactly `bytes`.
    const auto target = [](std::size_t bytes) {
        const std::string path = "/api/v1/state?pad=";
        return path + std::string(bytes - path.size() - 4 - 11, 'a');
    };
    EXPECT_EQ(get_raw(port, target(limits::kMaxLineBytes)).first, 200);
    const auto [status, error] = get_raw(port, target(limits::kMaxLineBytes + 1));
    EXPECT_EQ(status, 414);
    EXPECT_EQ(error.substr(0, 14), "uri_too_long: ") << error;
    EXPECT_NE(error.find(line), std::string::npos) << error;

    // The 14 KB selection of names (the limit is on bytes, not on its 256 items).
    std::string names = "AUV1";
    while (names.size() < 14'000) names += ",AUV1";
    const auto selection = get_raw(port, "/api/v1/state?vehicles=" + names);
    EXPECT_EQ(selection.first, 414);
    EXPECT_NE(selection.second.find(line), std::string::npos) << selection.second;

    // "X-Pad: " + value + "\r\n" of exactly `bytes`.
    const auto header = [](std::size_t bytes) {
        return "X-Pad: " + std::string(bytes - 7 - 2, 'h') + "\r\n";
    };
    EXPECT_EQ(get_raw(port, "/api/v1/state", header(limits::kMaxLineBytes)).first, 200);
    const auto [header_status, header_error] =
        get_raw(port, "/api/v1/state", header(limits::kMaxLineBytes + 1));
    EXPECT_EQ(header_status, 431);
    EXPECT_EQ(header_error.substr(0, 19), "headers_too_large: ") << header_error;
    EXPECT_NE(header_error.find(line), std::string::npos) << header_error;

    // Three lines of 5000 bytes: a 15 KB head, within kMaxHeadBytes; a fourth passes it.
    const std::string three = header(5000) + header(5000) + header(5000);
    EXPECT_EQ(get_raw(port, "/api/v1/state", three).first, 200);
    const auto whole = get_raw(port, "/api/v1/state", three + header(5000));
    EXPECT_EQ(whole.first, 431);
    EXPECT_NE(whole.second.find(std::to_string(limits::kMaxHeadBytes) + " bytes"),
              std::string::npos)
        << whole.second;
}

TEST(HttpSecurity, NonLoopbackNeedsAToken) {
    EXPECT_TRUE(is_loopback_host("127.0.0.1"));
    EXPECT_TRUE(is_loopback_host("127.1.2.3"));
    EXPECT_TRUE(is_loopback_host("::1"));
    EXPECT_TRUE(is_loopback_host("localhost"));
    EXPECT_FALSE(is_loopback_host("0.0.0.0"));
    EXPECT_FALSE(is_loopback_host("::"));
    EXPECT_FALSE(is_loopback_host("10.0.0.1"));
    EXPECT_FALSE(is_loopback_host("example.org"));

    Runner runner(load_mission_file(mission_file()), RunnerOptions{});
    ServerOptions open;
    open.host = "0.0.0.0";
    open.port = 0;
    try {
        HttpServer refused(runner, open);
        ADD_FAILURE() << "listened on 0.0.0.0 without a token";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("without a token"), std::string::npos) << e.what();
    }
    open.token = "kelp";
    HttpServer guarded(runner, open);
    EXPECT_GT(guarded.bound_port(), 0);
}

TEST(HttpSecurity, APortInUseIsRefused) {
    Runner runner(load_mission_file(mission_file()), RunnerOptions{});
    HttpServer first(runner, loopback());
    ServerOptions same = loopback();
    same.port = first.bound_port();
    EXPECT_THROW(HttpServer(runner, same), std::runtime_error);
}

TEST(HttpServerStop, StopEndsOpenStreamsPromptly) {
    Runner runner(load_mission_file(mission_file()), RunnerOptions{});
    HttpServer server(runner, loopback());
    std::atomic<bool> streaming{false};
    std::atomic<Clock::time_point> ended{Clock::time_point::max()};
    std::thread reader([&] {
        httplib::Client c = client_for(server);
        // 0.1 Hz: the second state would be 10 s away, so only stop() can end this read.
        c.Get("/api/v1/events?rate=0.1", [&](const char*, std::size_t) {
            streaming = true;
            return true;
        });
        ended = Clock::now();
    });
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    while (!streaming && Clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(streaming);
    const auto start = Clock::now();
    std::thread stopper([&] { server.stop(); });
    // Had stop() left the stream open, the reader would end only at the next state, 10 s on.
    reader.join();
    stopper.join();
    EXPECT_LT(std::chrono::duration<double>(ended.load() - start).count(), 1.0);
    server.stop();  // idempotent
    httplib::Client late = client_for(server);
    late.set_connection_timeout(0, 200'000);
    EXPECT_FALSE(late.Get("/api/v1/state"));
}

}  // namespace
}  // namespace shoal
