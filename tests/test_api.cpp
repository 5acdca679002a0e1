// The HTTP API without sockets: Api::handle on plain requests, for every route and every error
// status (400, 401, 404 route and follower, 405, 409, 413, 415, 422 with its JSON path), the
// event stream pumped by hand, and the OpenAPI document checked against the route table.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "sim/mission/number_text.hpp"
#include "sim/report/metrics.hpp"
#include "tests/support/missions.hpp"
#include "web/api.hpp"

namespace shoal {
namespace {

using nlohmann::json;

ApiRequest request(std::string method, std::string path, std::string body = "",
                   std::string content_type = "application/json") {
    ApiRequest r;
    r.method = std::move(method);
    r.path = std::move(path);
    r.body = std::move(body);
    if (!r.body.empty() && !content_type.empty()) r.headers["Content-Type"] = content_type;
    return r;
}

json body_of(const ApiResponse& r) {
    return json::parse(r.body);
}

// Checks the error body's shape and its status, type and path (empty: null).
void expect_error(const ApiResponse& r, int status, const std::string& type,
                  const std::string& path) {
    EXPECT_EQ(r.status, status) << r.body;
    EXPECT_EQ(r.content_type, "application/json");
    const json e = body_of(r).at("error");
    EXPECT_EQ(e.at("code"), status);
    EXPECT_EQ(e.at("type"), type) << r.body;
    EXPECT_TRUE(e.at("message").is_string());
    if (path.empty()) {
        EXPECT_TRUE(e.at("path").is_null()) << r.body;
    } else {
        EXPECT_EQ(e.at("path"), path) << r.body;
    }
}

class ApiTest : public ::testing::Test {
  protected:
    ApiTest() : runner_(paper_mission(), RunnerOptions{}), api_(runner_) {}

    ApiResponse call(const std::string& method, const std::string& path,
                     const std::string& body = "",
                     const std::string& content_type = "application/json") {
        return api_.handle(request(method, path, body, content_type));
    }
    ApiResponse control(const json& body) { return call("POST", "/api/v1/control", body.dump()); }
    json mission() { return body_of(call("GET", "/api/v1/mission")); }

    Runner runner_;
    Api api_;
};

TEST_F(ApiTest, GetMissionCarriesItsRevision) {
    const ApiResponse r = call("GET", "/api/v1/mission");
    ASSERT_EQ(r.status, 200);
    EXPECT_EQ(body_of(r).at("name"), "paper");
    EXPECT_EQ(r.headers.at("ETag"), "\"1\"");
    EXPECT_EQ(r.headers.at("X-Revision"), "1");
}

TEST_F(ApiTest, PutMissionReplacesAndResets) {
    ASSERT_EQ(control({{"action", "step"}, {"count", 5}}).status, 200);
    json m = mission();
    m["name"] = "replaced";
    const ApiResponse r = call("PUT", "/api/v1/mission", m.dump());
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(body_of(r).at("revision"), 2);
    EXPECT_EQ(r.headers.at("X-Revision"), "2");
    const json state = body_of(call("GET", "/api/v1/state"));
    EXPECT_EQ(state.at("mission"), "replaced");
    EXPECT_EQ(state.at("step"), 0);
}

TEST_F(ApiTest, PutMissionHonoursIfMatch) {
    ASSERT_EQ(control({{"action", "step"}, {"count", 5}}).status, 200);
    json m = mission();
    m["name"] = "replaced";
    ApiRequest r = request("PUT", "/api/v1/mission", m.dump());
    r.headers["If-Match"] = "\"2\"";  // the mission is at 1
    expect_error(api_.handle(r), 409, "stale_revision", "If-Match");
    const json unchanged = body_of(call("GET", "/api/v1/state"));
    EXPECT_EQ(unchanged.at("mission"), "paper");
    EXPECT_EQ(unchanged.at("step"), 5) << "a refused replacement does not reset the world";

    r.headers["If-Match"] = "W/\"1\"";
    const ApiResponse ok = api_.handle(r);
    ASSERT_EQ(ok.status, 200) << ok.body;
    EXPECT_EQ(body_of(ok).at("revision"), 2);
    EXPECT_EQ(body_of(call("GET", "/api/v1/state")).at("mission"), "replaced");
    expect_error(api_.handle(r), 409, "stale_revision", "If-Match");  // revision 1 is gone
    EXPECT_EQ(runner_.revision(), 2u);
}

TEST_F(ApiTest, PatchMissionIsAMergePatchWithIfMatch) {
    ApiRequest r = request("PATCH", "/api/v1/mission", R"({"controller": {"kappa1": 0.2}})",
                           "application/merge-patch+json");
    r.headers["if-match"] = "\"1\"";  // header names match whatever their case
    const ApiResponse ok = api_.handle(r);
    ASSERT_EQ(ok.status, 200) << ok.body;
    EXPECT_EQ(body_of(ok).at("revision"), 2);
    EXPECT_DOUBLE_EQ(mission()["controller"]["kappa1"].get<double>(), 0.2);
    // The same request again is against revision 1, which is gone.
    expect_error(api_.handle(r), 409, "stale_revision", "If-Match");
    EXPECT_DOUBLE_EQ(mission()["controller"]["kappa1"].get<double>(), 0.2);
    // Plain application/json is accepted too, and no If-Match means "whatever the revision".
    EXPECT_EQ(call("PATCH", "/api/v1/mission", R"({"controller": {"kappa2": 0.3}})").status, 200);
    EXPECT_EQ(runner_.revision(), 3u);
}

TEST_F(ApiTest, MalformedJsonIs400) {
    expect_error(call("PATCH", "/api/v1/mission", "{\"controller\": "), 400, "malformed_json", "");
    // A number beyond a double (the parser's out_of_range, not a parse_error) is the same 400,
    // and the mission is untouched (the api fuzz target found it answered 500).
    const std::uint64_t revision = runner_.revision();
    expect_error(call("PUT", "/api/v1/mission", R"({"name": "x", "seed": 1e400})"), 400,
                 "malformed_json", "");
    EXPECT_EQ(runner_.revision(), revision);
    expect_error(call("POST", "/api/v1/control", "", ""), 415, "unsupported_media_type",
                 "Content-Type");
    ApiRequest empty = request("POST", "/api/v1/control");
    empty.headers["Content-Type"] = "application/json";
    expect_error(api_.handle(empty), 400, "malformed_json", "");
    ApiRequest bad_match = request("PATCH", "/api/v1/mission", "{}");
    bad_match.headers["If-Match"] = "yesterday";
    expect_error(api_.handle(bad_match), 400, "bad_header", "If-Match");
}

TEST_F(ApiTest, UnknownRouteAndUnknownFollowerAre404) {
    expect_error(call("GET", "/api/v1/nothing"), 404, "unknown_route", "");
    expect_error(call("GET", "/api/v2/state"), 404, "unknown_route", "");
    // A route matches segment for segment: one more, one fewer, or an empty one is another path.
    for (const char* path : {"/api/v1/state/", "/api/v1//state", "/api/v1", "api/v1/state",
                             "/api/v1/followers//offset", "/api/v1/topology/links/1/0/2"}) {
        expect_error(call("GET", path), 404, "unknown_route", "");
    }
    std::string deep = "/api/v1/state";
    for (int k = 0; k < 4000; ++k) deep += "/x";
    expect_error(call("GET", deep), 404, "unknown_route", "");
    expect_error(call("PUT", "/api/v1/followers/AUV9/offset", "[0, 0, 0, 0, 0]"), 404,
                 "unknown_follower", "name");
    expect_error(call("PUT", "/api/v1/topology/links/6/0"), 404, "unknown_follower", "to");
    expect_error(call("PUT", "/api/v1/topology/links/1/x"), 404, "unknown_follower", "from");
    expect_error(call("PUT", "/api/v1/channel/links/0/1", R"({"loss": 0.1})"), 404,
                 "unknown_follower", "to");
    EXPECT_EQ(runner_.revision(), 1u);
}

TEST_F(ApiTest, KnownRouteWrongMethodIs405WithAllow) {
    const ApiResponse r = call("DELETE", "/api/v1/mission");
    expect_error(r, 405, "method_not_allowed", "");
    EXPECT_EQ(r.headers.at("Allow"), "GET, PUT, PATCH, HEAD, OPTIONS");
    const ApiResponse options = call("OPTIONS", "/api/v1/topology/links/1/0");
    EXPECT_EQ(options.status, 204);
    EXPECT_EQ(options.headers.at("Allow"), "PUT, DELETE, OPTIONS");
    EXPECT_EQ(call("HEAD", "/api/v1/state").status, 200);
}

TEST_F(ApiTest, BodyOverOneMebibyteIs413) {
    const std::string big(kMaxBodyBytes + 1, ' ');
    expect_error(call("PUT", "/api/v1/mission", big), 413, "payload_too_large", "");
    const std::string padded = std::string(kMaxBodyBytes - 2, ' ') + "{}";
    EXPECT_NE(call("PATCH", "/api/v1/mission", padded).status, 413);
}

TEST_F(ApiTest, NonJsonBodyIs415) {
    expect_error(call("PUT", "/api/v1/mission", "name: x", "text/plain"), 415,
                 "unsupported_media_type", "Content-Type");
    expect_error(call("PUT", "/api/v1/channel/delay", "{}", "application/merge-patch+json"), 415,
                 "unsupported_media_type", "Content-Type");
    EXPECT_EQ(call("PATCH", "/api/v1/gains", R"({"trigger": {"kappa4": 0.05}})",
                   "application/json; charset=utf-8")
                  .status,
              200);
}

TEST_F(ApiTest, InvalidMissionIs422WithItsPath) {
    expect_error(call("PATCH", "/api/v1/mission", R"({"controller": {"kappa1": "high"}})"), 422,
                 "invalid_mission", "controller.kappa1");
    json m = mission();
    m["sampling"]["period"] = -1;
    expect_error(call("PUT", "/api/v1/mission", m.dump()), 422, "invalid_mission",
                 "sampling.period");
    expect_error(call("PUT", "/api/v1/followers/AUV1/offset", "[0, 1, 2]"), 422, "invalid_mission",
                 "vehicles.followers[0].offset");
    // Topology A: only followers 1 and 2 hear the leader; without both nobody does.
    ASSERT_EQ(call("DELETE", "/api/v1/topology/links/1/0").status, 200);
    const ApiResponse unreachable = call("DELETE", "/api/v1/topology/links/2/0");
    EXPECT_EQ(unreachable.status, 422) << unreachable.body;
    EXPECT_EQ(body_of(unreachable)["error"]["path"].get<std::string>().rfind("topology", 0), 0u)
        << unreachable.body;
    EXPECT_EQ(runner_.revision(), 2u);
}

// With a token every /api/v1 route needs it, reads included (a network peer
// must not see the mission); the page and the API's description stay public.
TEST(ApiToken, EveryApiRouteNeedsTheBearerTokenButThePageAndOpenApi) {
    Runner runner(paper_mission(), RunnerOptions{});
    ApiOptions options;
    options.token = "s3cret";
    Api api(runner, options);
    const std::string patch = R"({"trigger": {"kappa5": 0.25}})";
    ApiRequest r = request("PATCH", "/api/v1/gains", patch);
    const ApiResponse missing = api.handle(r);
    expect_error(missing, 401, "unauthorized", "Authorization");
    EXPECT_EQ(missing.headers.at("WWW-Authenticate"), "Bearer");
    EXPECT_FALSE(missing.headers.contains("X-Revision")) << "not even the revision leaks";
    r.headers["Authorization"] = "Bearer s3cre";
    expect_error(api.handle(r), 401, "unauthorized", "Authorization");
    r.headers["Authorization"] = "Basic s3cret";
    expect_error(api.handle(r), 401, "unauthorized", "Authorization");
    r.headers["Authorization"] = "Bearer s3cret";
    EXPECT_EQ(api.handle(r).status, 200);

    for (const RouteInfo& route : Api::routes()) {
        std::string path = route.pattern;
        for (const auto& [from, to] : {std::pair<std::string, std::string>{"{to}", "1"},
                                       {"{from}", "0"},
                                       {"{name}", "AUV1"}}) {
            if (const auto at = path.find(from); at != std::string::npos)
                path.replace(at, from.size(), to);
        }
        const ApiResponse anonymous = api.handle(request(route.method, path));
        if (route.access == Access::open) {
            EXPECT_EQ(anonymous.status, 200) << route.method << " " << path;
            EXPECT_TRUE(route.pattern == "/" || route.pattern == "/console" ||
                        route.pattern == "/api/v1/openapi.json")
                << route.pattern << " is open";
        } else {
            expect_error(anonymous, 401, "unauthorized", "Authorization");
            EXPECT_TRUE(route.pattern.starts_with(kApiPrefix)) << route.pattern;
        }
    }
    ApiRequest state = request("GET", "/api/v1/state");
    expect_error(api.handle(state), 401, "unauthorized", "Authorization");
    state.headers["authorization"] = "bearer s3cret";  // header and scheme case-insensitive
    EXPECT_EQ(api.handle(state).status, 200);
}

// DNS rebinding shows as a foreign Host; a cross-site page as a foreign Origin.
TEST(ApiHosts, OnlyLoopbackListenedAndAllowedHostsAreAnswered) {
    Runner runner(paper_mission(), RunnerOptions{});
    ApiOptions options;
    options.allowed_hosts = {"shoal.lab", "10.1.2.3"};
    Api api(runner, options);
    ApiRequest r = request("GET", "/api/v1/state");
    for (const char* host :
         {"127.0.0.1:8080", "localhost", "LOCALHOST:1", "[::1]:8080", "127.7.7.7", "shoal.lab:8080",
          "Shoal.Lab", "10.1.2.3:80", "app.localhost:3000"}) {
        r.headers["Host"] = host;
        EXPECT_EQ(api.handle(r).status, 200) << host;
    }
    for (const char* host : {"evil.example:8080", "127.0.0.1.evil.example", "shoal.lab.evil",
                             "[::2]:8080", "", "[::1", "0.0.0.0:8080"}) {
        r.headers["Host"] = host;
        const ApiResponse refused = api.handle(r);
        expect_error(refused, 403, "forbidden_host", "Host");
    }
    // The page too: a rebinding page must not even read it.
    ApiRequest page = request("GET", "/");
    page.headers["Host"] = "evil.example";
    expect_error(api.handle(page), 403, "forbidden_host", "Host");
}

TEST(ApiHosts, MutatingRequestsFromAnotherOriginAreRefused) {
    Runner runner(paper_mission(), RunnerOptions{});
    ApiOptions options;
    options.allowed_hosts = {"console.lab"};
    Api api(runner, options);
    const std::uint64_t revision = runner.revision();
    ApiRequest edit = request("PATCH", "/api/v1/gains", R"({"trigger": {"kappa5": 0.25}})");
    edit.headers["Host"] = "127.0.0.1:8080";
    for (const char* origin : {"http://evil.example", "null", "http://127.0.0.1:9999",
                               "http://localhost:8080", "garbage"}) {
        edit.headers["Origin"] = origin;
        expect_error(api.handle(edit), 403, "forbidden_origin", "Origin");
    }
    EXPECT_EQ(runner.revision(), revision) << "a refused request changes nothing";
    ApiRequest control = request("POST", "/api/v1/control", R"({"action": "start"})");
    control.headers["Host"] = "localhost:8080";
    control.headers["Origin"] = "http://evil.example";
    expect_error(api.handle(control), 403, "forbidden_origin", "Origin");
    EXPECT_TRUE(runner.snapshot()->paused);
    // Reads from another origin are not refused here (the browser keeps their answers from the
    // page, as no CORS header allows it); the same origin and allowed names may change the run.
    ApiRequest read = request("GET", "/api/v1/state");
    read.headers["Host"] = "127.0.0.1:8080";
    read.headers["Origin"] = "http://evil.example";
    EXPECT_EQ(api.handle(read).status, 200);
    for (const char* origin : {"http://127.0.0.1:8080", "https://console.lab"}) {
        edit.headers["Origin"] = origin;
        EXPECT_EQ(api.handle(edit).status, 200) << origin << ": " << api.handle(edit).body;
    }
    edit.headers.erase("Origin");  // curl and scripts send none
    EXPECT_EQ(api.handle(edit).status, 200);
}

TEST_F(ApiTest, TopologyLinksAreAddedAndRemoved) {
    ASSERT_EQ(call("PUT", "/api/v1/topology/links/3/0").status, 200);
    EXPECT_EQ(mission()["topology"]["leader"][2], 1.0);
    ASSERT_EQ(call("PUT", "/api/v1/topology/links/1/4", R"({"weight": 0.5})").status, 200);
    EXPECT_EQ(mission()["topology"]["adjacency"][0][3], 0.5);
    expect_error(call("PUT", "/api/v1/topology/links/1/4", R"({"weight": 0})"), 422, "invalid_body",
                 "weight");
    expect_error(call("PUT", "/api/v1/topology/links/1/4", R"({"weigth": 2})"), 422, "invalid_body",
                 "weigth");
    ASSERT_EQ(call("DELETE", "/api/v1/topology/links/1/4").status, 200);
    EXPECT_EQ(mission()["topology"]["adjacency"][0][3], 0.0);
    expect_error(call("DELETE", "/api/v1/topology/links/1/4"), 404, "unknown_link", "");
}

TEST_F(ApiTest, DeletingALinkRemovesItsChannelOverride) {
    ASSERT_EQ(call("PUT", "/api/v1/channel/links/1/0", R"({"loss": 0.5})").status, 200);
    ASSERT_EQ(mission()["channel"]["links"].size(), 1u);
    ASSERT_EQ(call("DELETE", "/api/v1/topology/links/1/0").status, 200);
    EXPECT_TRUE(mission()["channel"]["links"].empty());
}

TEST_F(ApiTest, FollowerOffsetTakesAnArrayOrAnObject) {
    ASSERT_EQ(call("PUT", "/api/v1/followers/AUV2/offset", "[30, 1, 0, 0, 0]").status, 200);
    EXPECT_EQ(mission()["vehicles"]["followers"][1]["offset"], json({30.0, 1.0, 0.0, 0.0, 0.0}));
    ASSERT_EQ(
        call("PUT", "/api/v1/followers/AUV2/offset", R"({"offset": [31, 2, 0, 0, 0]})").status,
        200);
    EXPECT_EQ(mission()["vehicles"]["followers"][1]["offset"], json({31.0, 2.0, 0.0, 0.0, 0.0}));
    expect_error(call("PUT", "/api/v1/followers/AUV2/offset", R"("north")"), 422, "invalid_body",
                 "offset");
}

TEST_F(ApiTest, ChannelDelayAndLinkOverrides) {
    const ApiResponse delay =
        call("PUT", "/api/v1/channel/delay", R"({"model": "constant", "value": 0.5})");
    ASSERT_EQ(delay.status, 200) << delay.body;
    EXPECT_EQ(mission()["channel"]["delay"]["model"], "constant");
    EXPECT_EQ(mission()["channel"]["delay"]["value"], 0.5);
    expect_error(call("PUT", "/api/v1/channel/delay", R"({"model": "warp"})"), 422,
                 "invalid_mission", "channel.delay.model");
    expect_error(call("PUT", "/api/v1/channel/delay", "[1]"), 422, "invalid_body", "channel.delay");

    const std::string link = R"({"delay": {"model": "constant", "value": 1.5}, "loss": 0.1})";
    ASSERT_EQ(call("PUT", "/api/v1/channel/links/2/4", link).status, 200);
    ASSERT_EQ(call("PUT", "/api/v1/channel/links/2/4", R"({"loss": 0.2})").status,
              200);  // replaces
    const json links = mission()["channel"]["links"];
    ASSERT_EQ(links.size(), 1u);
    EXPECT_EQ(links[0]["to"], 2);
    EXPECT_EQ(links[0]["from"], 4);
    EXPECT_EQ(links[0]["loss"], 0.2);
    EXPECT_TRUE(links[0]["delay"].is_null());
    // Follower 1 does not hear follower 4 in topology A.
    expect_error(call("PUT", "/api/v1/channel/links/1/4", R"({"loss": 0.1})"), 422,
                 "invalid_mission", "channel.links[1]");
    expect_error(call("PUT", "/api/v1/channel/links/2/4", R"({"loss": 2})"), 422, "invalid_mission",
                 "channel.links[0].loss");
    ASSERT_EQ(call("DELETE", "/api/v1/channel/links/2/4").status, 200);
    EXPECT_TRUE(mission()["channel"]["links"].empty());
    expect_error(call("DELETE", "/api/v1/channel/links/2/4"), 404, "unknown_override", "");
}

TEST_F(ApiTest, DisturbanceIsReplaced) {
    const std::string d =
        R"({"frame": "body-acceleration", "dofs": {"u": [{"until": null, "expression": "1"}]},
                              "noise_std": 0.01})";
    ASSERT_EQ(call("PUT", "/api/v1/disturbance", d).status, 200);
    const json got = mission()["disturbance"];
    EXPECT_EQ(got["dofs"]["u"][0]["expression"], "1");
    EXPECT_TRUE(got["dofs"]["q"].empty());
    EXPECT_EQ(got["noise_std"], 0.01);
    expect_error(call("PUT", "/api/v1/disturbance", R"({"dofs": {"u": [{"expression": "1 +"}]}})"),
                 422, "invalid_mission", "disturbance.dofs.u[0].expression");
}

TEST_F(ApiTest, GainsPatchIsLimitedToGainSections) {
    const ApiResponse ok =
        call("PATCH", "/api/v1/gains", R"({"fxtdo": {"k3": 25}, "trigger": {"kappa4": 0.05}})");
    ASSERT_EQ(ok.status, 200) << ok.body;
    EXPECT_EQ(mission()["fxtdo"]["k3"], 25.0);
    expect_error(call("PATCH", "/api/v1/gains", R"({"time": {"end": 10}})"), 422, "invalid_body",
                 "time");
    expect_error(call("PATCH", "/api/v1/gains", "[]"), 422, "invalid_body", "");
}

TEST_F(ApiTest, StateHasEveryVehicle) {
    ASSERT_EQ(control({{"action", "step"}, {"unit", "sample"}}).status, 200);
    const ApiResponse r = call("GET", "/api/v1/state");
    ASSERT_EQ(r.status, 200);
    const json s = body_of(r);
    for (const char* key :
         {"t", "status", "divergence", "paused", "rtf", "measured_rtf", "revision", "leader"}) {
        EXPECT_TRUE(s.contains(key)) << key;
    }
    EXPECT_DOUBLE_EQ(s["t"].get<double>(), 0.5);
    EXPECT_EQ(s["leader"]["p"].size(), 5u);
    ASSERT_EQ(s["vehicles"].size(), 5u);
    for (const json& v : s["vehicles"]) {
        for (const char* key :
             {"eta", "v", "p_hat", "v_hat", "d_hat", "d_true", "U", "U_event", "formation_error"}) {
            ASSERT_EQ(v.at(key).size(), 5u) << key;
            EXPECT_TRUE(v[key][0].is_number()) << key;
        }
        EXPECT_GE(v.at("events").get<long>(), 0);
    }
    EXPECT_EQ(s["vehicles"][0]["name"], "AUV1");
}

TEST_F(ApiTest, MetricsAndBounds) {
    ASSERT_EQ(control({{"action", "step"}, {"unit", "sample"}, {"count", 4}}).status, 200);
    const json metrics = body_of(call("GET", "/api/v1/metrics"));
    EXPECT_EQ(metrics.at("mission"), "paper");
    EXPECT_EQ(metrics.at("followers").size(), 5u);
    EXPECT_EQ(metrics.at("followers")[0].at("samples"), 4);
    const json bounds = body_of(call("GET", "/api/v1/bounds"));
    for (const char* key : {"T_d", "T_e", "T_s", "lambda2", "lambda_min"}) {
        EXPECT_GT(bounds.at(key).get<double>(), 0) << key;
    }
    EXPECT_EQ(bounds.at("varpi").size(), 6u);
    EXPECT_TRUE(bounds.at("warnings").is_array());
    EXPECT_GT(bounds["T_s"].get<double>(), bounds["T_d"].get<double>());
}

TEST_F(ApiTest, HistoryAsJsonAndCsv) {
    ASSERT_EQ(control({{"action", "step"}, {"unit", "sample"}, {"count", 4}}).status, 200);
    const json all = body_of(call("GET", "/api/v1/history"));
    EXPECT_EQ(all.at("series").size(), Runner::series_names().size());
    ASSERT_EQ(all.at("rows").size(), 4u);  // one row per sample
    const double third = all["rows"][2][0].get<double>();

    ApiRequest r = request("GET", "/api/v1/history");
    r.query["series"] = "formation_error,events";
    r.query["since"] = std::to_string(third - 0.01);
    const json some = body_of(api_.handle(r));
    ASSERT_EQ(some.at("columns").size(), 1u + 25u + 5u);
    EXPECT_EQ(some["columns"][0], "t");
    EXPECT_EQ(some["columns"][1], "AUV1_x");
    EXPECT_EQ(some["columns"][26], "AUV1");
    ASSERT_EQ(some.at("rows").size(), 2u);  // the third and the fourth sample
    EXPECT_DOUBLE_EQ(some["rows"][0][0].get<double>(), third);
    EXPECT_EQ(some["rows"][0].size(), some["columns"].size());

    // How a row splits: [vehicles, width] per follower series, in the order of the series.
    EXPECT_EQ(some.at("shapes").at("formation_error"), json::array({5, 5}));
    EXPECT_EQ(some.at("shapes").at("events"), json::array({5, 1}));
    EXPECT_EQ(some.at("vehicles").size(), 5u);
    r.query["vehicles"] = "AUV2";
    r.query["series"] = "events,leader";
    const json two = body_of(api_.handle(r));
    EXPECT_EQ(two.at("shapes").at("leader"), json::array({5}));
    EXPECT_EQ(two.at("vehicles"), json::array({"AUV2"}));
    EXPECT_EQ(two.at("columns").size(), 1u + 1u + 5u);
    r.query.erase("vehicles");
    r.query["series"] = "formation_error,events";

    r.headers["Accept"] = "text/csv";
    const ApiResponse csv = api_.handle(r);
    EXPECT_EQ(csv.content_type, "text/csv");
    EXPECT_EQ(csv.body.substr(0, 14), "t,AUV1_x,AUV1_");
    EXPECT_EQ(std::count(csv.body.begin(), csv.body.end(), '\n'), 3);

    r.query["series"] = "formation_error,nonsense";
    expect_error(api_.handle(r), 400, "unknown_series", "series");
    r.query["series"] = "events";
    r.query["since"] = "soon";
    expect_error(api_.handle(r), 400, "bad_query", "since");
}

// GET /state?wait=...: a long poll that answers when the run has ended (any end), when its
// time reaches until=, or after timeout=, saying which in X-Wait.
TEST(ApiStateWait, AnswersAtTheEndAtATimeOrAfterTheTimeout) {
    Mission m = paper_mission();
    m.time.end = 3.0;
    Runner runner(m, RunnerOptions{});
    Api api(runner);
    const auto get = [&](std::map<std::string, std::string> query) {
        ApiRequest r = request("GET", "/api/v1/state");
        for (auto& [k, v] : query) r.query[k] = v;
        return api.handle(r);
    };
    // Paused: the time does not move, so the wait ends by its timeout, with the state.
    const ApiResponse paused = get({{"wait", "finished"}, {"timeout", "0.2"}});
    ASSERT_EQ(paused.status, 200) << paused.body;
    EXPECT_EQ(paused.headers.at("X-Wait"), "timeout");
    EXPECT_EQ(body_of(paused).at("status"), "running");
    EXPECT_FALSE(get({}).headers.contains("X-Wait")) << "no wait asked, no X-Wait";

    runner.run_command(command::Speed{0});
    runner.run_command(command::Start{});
    const ApiResponse at_one = get({{"until", "1"}, {"timeout", "30"}, {"vehicles", "none"}});
    EXPECT_EQ(at_one.headers.at("X-Wait"), "met");
    EXPECT_GE(body_of(at_one).at("t").get<double>(), 1.0);
    const ApiResponse done = get({{"wait", "finished"}, {"timeout", "30"}});
    EXPECT_EQ(done.headers.at("X-Wait"), "met");
    EXPECT_EQ(body_of(done).at("status"), "finished");
    // Ended, but not as asked: answered at once, and said so.
    const ApiResponse other = get({{"wait", "diverged"}});
    EXPECT_EQ(other.headers.at("X-Wait"), "ended");
    EXPECT_EQ(get({{"until", "100"}}).headers.at("X-Wait"), "ended");

    expect_error(get({{"wait", "soon"}}), 400, "bad_query", "wait");
    expect_error(get({{"wait", "finished"}, {"timeout", "61"}}), 400, "bad_query", "timeout");
    expect_error(get({{"timeout", "5"}}), 400, "bad_query", "timeout");
    expect_error(get({{"wait", "ended"}, {"until", "2"}}), 400, "bad_query", "until");
    expect_error(get({{"until", "nan"}}), 400, "bad_query", "until");
}

// A wait takes a slot from the budget of waiting requests; with none left it is refused at
// once (503 with Retry-After) unless its answer is ready.
TEST(ApiStateWait, RefusedAtOnceWhenEverySlotIsTaken) {
    Runner runner(paper_mission(), RunnerOptions{});
    WorkerHolds holds(1);
    ApiOptions options;
    options.holds = &holds;
    Api api(runner, options);
    const WorkerHolds::Hold taken = holds.try_take();
    ASSERT_TRUE(taken);
    ApiRequest r = request("GET", "/api/v1/state");
    r.query["wait"] = "finished";
    const ApiResponse refused = api.handle(r);
    expect_error(refused, 503, "too_many_long_polls", "");
    EXPECT_EQ(refused.headers.at("Retry-After"), "1");
    r.query["timeout"] = "0";  // asks for no wait: answered
    EXPECT_EQ(api.handle(r).status, 200);
}

TEST_F(ApiTest, ControlActions) {
    const ApiResponse step = control({{"action", "step"}, {"count", 3}});
    ASSERT_EQ(step.status, 200) << step.body;
    EXPECT_EQ(body_of(step).at("step"), 3);
    EXPECT_EQ(control({{"action", "step"}, {"unit", "sample"}}).status, 200);
    EXPECT_DOUBLE_EQ(body_of(call("GET", "/api/v1/state"))["t"].get<double>(), 0.5);
    EXPECT_EQ(control({{"action", "speed"}, {"rtf", 0}}).status, 200);
    EXPECT_EQ(control({{"action", "speed"}, {"rtf", 50}}).status, 200);
    EXPECT_EQ(body_of(call("GET", "/api/v1/state"))["rtf"], 50.0);
    const ApiResponse start = control({{"action", "start"}});
    ASSERT_EQ(start.status, 200);
    EXPECT_FALSE(body_of(start).at("paused").get<bool>());
    EXPECT_TRUE(body_of(control({{"action", "pause"}})).at("paused").get<bool>());
    EXPECT_EQ(control({{"action", "reset"}}).status, 200);
    EXPECT_EQ(body_of(call("GET", "/api/v1/state"))["step"], 0);

    expect_error(control({{"action", "speed"}, {"rtf", 5000}}), 422, "invalid_body", "rtf");
    expect_error(control({{"action", "speed"}, {"rtf", 0.05}}), 422, "invalid_body", "rtf");
    expect_error(control({{"action", "speed"}}), 422, "invalid_body", "rtf");
    expect_error(control({{"action", "fly"}}), 422, "invalid_body", "action");
    expect_error(control({{"count", 2}}), 422, "invalid_body", "action");
    expect_error(control({{"action", "step"}, {"count", 0}}), 422, "invalid_body", "count");
    expect_error(control({{"action", "step"}, {"count", 1.5}}), 422, "invalid_body", "count");
    expect_error(control({{"action", "step"}, {"unit", "hour"}}), 422, "invalid_body", "unit");
    expect_error(control({{"action", "start"}, {"rtf", 2}}), 422, "invalid_body", "rtf");
}

// (count - 1) * steps_per_sample once overflowed here, and the run took 8 steps.
TEST_F(ApiTest, AStepCountThatWouldOverflowIsRefused) {
    const long before = runner_.snapshot()->step;
    for (const json& count : {json(9223372036854775807LL), json(9223372036854775807LL / 2),
                              json(kMaxStepsPerCommand)}) {
        const ApiResponse r = control({{"action", "step"}, {"count", count}, {"unit", "sample"}});
        expect_error(r, 422, "invalid_body", "count");
        EXPECT_NE(body_of(r)["error"]["message"].get<std::string>().find(
                      std::to_string(kMaxStepsPerCommand)),
                  std::string::npos)
            << r.body;
    }
    expect_error(control({{"action", "step"}, {"count", 18446744073709551615ULL}}), 422,
                 "invalid_body", "count");
    expect_error(control({{"action", "step"}, {"count", kMaxStepsPerCommand + 1}}), 422,
                 "invalid_body", "count");
    EXPECT_EQ(runner_.snapshot()->step, before) << "a refused step takes none";
    EXPECT_EQ(control({{"action", "step"}, {"count", 3}, {"unit", "sample"}}).status, 200);
    EXPECT_GT(runner_.snapshot()->step, before);
}

// The data lines of the events of `type` in an SSE text, parsed.
std::vector<json> events_of(const std::string& text, const std::string& type) {
    std::vector<json> out;
    const std::string marker = "event: " + type + "\ndata: ";
    for (std::size_t at = text.find(marker); at != std::string::npos;
         at = text.find(marker, at + 1)) {
        const std::size_t start = at + marker.size();
        out.push_back(json::parse(text.substr(start, text.find('\n', start) - start)));
    }
    return out;
}

TEST_F(ApiTest, EventStreamSendsStateAtTheRateAndEveryTrigger) {
    ASSERT_EQ(control({{"action", "step"}, {"unit", "sample"}, {"count", 6}}).status, 200);
    const auto triggers = runner_.events_since(0);
    ASSERT_FALSE(triggers.empty()) << "the paper mission triggers in its first samples";

    ApiRequest r = request("GET", "/api/v1/events");
    r.query["rate"] = "50";
    r.query["after"] = "0";
    const ApiResponse open = api_.handle(r);
    ASSERT_EQ(open.status, 200);
    EXPECT_EQ(open.content_type, "text/event-stream");
    ASSERT_NE(open.stream, nullptr);
    std::atomic<bool> stop{false};
    const auto start = std::chrono::steady_clock::now();
    const std::string first = open.stream->next(stop), second = open.stream->next(stop);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_GE(elapsed, 0.015);  // the second state waits one period (20 ms)
    EXPECT_LT(elapsed, 1.0);

    const auto sent = events_of(first, "trigger");
    ASSERT_EQ(sent.size(), triggers.size());
    EXPECT_EQ(sent.front().at("seq"), triggers.front().seq);
    EXPECT_EQ(sent.front().at("follower"), triggers.front().follower + 1);
    EXPECT_TRUE(sent.front().at("name").get<std::string>().starts_with("AUV"));
    EXPECT_NE(first.find("id: " + std::to_string(triggers.back().seq) + "\n"), std::string::npos);
    ASSERT_EQ(events_of(first, "state").size(), 1u);
    EXPECT_EQ(events_of(first, "state")[0].at("vehicles").size(), 5u);
    EXPECT_TRUE(events_of(second, "trigger").empty());  // nothing new while paused
    ASSERT_EQ(events_of(second, "state").size(), 1u);

    stop = true;
    EXPECT_TRUE(open.stream->next(stop).empty());

    // Without ?after= the stream starts from now: no old triggers, and every new one.
    const std::uint64_t newest = runner_.newest_event_seq();
    ASSERT_EQ(newest, triggers.back().seq);
    const ApiResponse fresh = call("GET", "/api/v1/events");
    stop = false;
    EXPECT_TRUE(events_of(fresh.stream->next(stop), "trigger").empty());
    ASSERT_EQ(control({{"action", "step"}, {"unit", "sample"}, {"count", 6}}).status, 200);
    const auto newer = runner_.events_since(newest);
    ASSERT_FALSE(newer.empty()) << "the paper mission keeps triggering in its first seconds";
    const auto streamed = events_of(fresh.stream->next(stop), "trigger");
    ASSERT_EQ(streamed.size(), newer.size());
    EXPECT_EQ(streamed.front().at("seq"), newest + 1);

    r.query["rate"] = "1000";
    expect_error(api_.handle(r), 400, "bad_query", "rate");
    r.query["rate"] = "fast";
    expect_error(api_.handle(r), 400, "bad_query", "rate");
}

// A fleet of n built from the paper mission (until the shipped missions/scale/ fleets land):
// every follower hears the leader, slots on a 10 m grid. The one place that writes a topology.
Mission fleet(int n) {
    Mission m = paper_mission();
    const FollowerSpec model = m.vehicles.followers.front();
    m.vehicles.followers.clear();
    for (int i = 0; i < n; ++i) {
        FollowerSpec f = model;
        f.name = "AUV" + std::to_string(i + 1);
        f.offset = {10.0 * (i % 10), 10.0 * (i / 10), 0, 0, 0};
        f.eta[0] += f.offset[0];
        f.eta[1] += f.offset[1];
        m.vehicles.followers.push_back(f);
    }
    m.topology = TopologySpec{};  // every follower hears the leader, and no one else
    for (int i = 0; i < n; ++i) m.topology.edges.push_back({i, kLeaderSender, 1.0});
    m.channel.links.clear();
    return m;
}

// Vehicle and field selections on /state, /history and /events; the fleet summary.
// The fleet summary is made once per snapshot, and made again for the next one: a request
// after a step does not see the old fleet.
TEST(ApiFleet, FleetSummaryIsMadeOncePerSnapshot) {
    Runner runner(fleet(60), RunnerOptions{});
    ASSERT_TRUE(runner.run_command(command::Step{true, 3}).ok());
    FleetJsonCache cache;
    const auto first = runner.snapshot();
    const auto a = cache.get(first), b = cache.get(runner.snapshot());
    EXPECT_EQ(a, b) << "the same snapshot's summary is made twice";
    EXPECT_EQ(*a, fleet_json(*first));
    ASSERT_TRUE(runner.run_command(command::Step{true, 50}).ok());
    const auto later = runner.snapshot();
    ASSERT_NE(later, first);
    const auto c = cache.get(later);
    EXPECT_NE(c, a);
    EXPECT_EQ(*c, fleet_json(*later));
    EXPECT_NE(*c, *a) << "50 steps on, the fleet's errors have moved";
    Api api(runner);
    const json state = body_of(api.handle(request("GET", "/api/v1/state")));
    EXPECT_EQ(state.at("fleet"), fleet_json(*later));
}

TEST(ApiFleet, StateHistoryAndEventsTakeVehicleAndFieldSelections) {
    Runner runner(fleet(60), RunnerOptions{});
    Api api(runner);
    ASSERT_TRUE(runner.run_command(command::Step{true, 3}).ok());
    ApiRequest r = request("GET", "/api/v1/state");
    r.query["vehicles"] = "2-4,AUV10,3";
    r.query["fields"] = "eta,events";
    const ApiResponse state = api.handle(r);
    ASSERT_EQ(state.status, 200) << state.body;
    const json body = body_of(state);
    ASSERT_EQ(body.at("vehicles").size(), 4u);
    EXPECT_EQ(body["vehicles"][0]["index"], 2);
    EXPECT_EQ(body["vehicles"][3]["name"], "AUV10");
    EXPECT_EQ(body["vehicles"][0].size(), 4u)
        << body["vehicles"][0].dump() << ": index, name, eta, events";
    EXPECT_TRUE(body["vehicles"][0].contains("eta"));
    EXPECT_EQ(body["followers"], 60);
    const json& fleet_summary = body.at("fleet");
    EXPECT_EQ(fleet_summary["followers"], 60);
    EXPECT_EQ(fleet_summary["formation_error"]["count"], 60);
    EXPECT_LE(fleet_summary["formation_error"]["min"].get<double>(),
              fleet_summary["formation_error"]["median"].get<double>());
    EXPECT_LE(fleet_summary["formation_error"]["p95"].get<double>(),
              fleet_summary["formation_error"]["max"].get<double>());
    ASSERT_EQ(fleet_summary["worst"].size(), 5u);
    EXPECT_DOUBLE_EQ(fleet_summary["worst"][0]["formation_error"].get<double>(),
                     fleet_summary["formation_error"]["max"].get<double>());

    for (const char* bad : {"0-3", "AUV61", "5-2", "1-61", "2,,3", "x-y", "-"}) {
        r.query["vehicles"] = bad;
        expect_error(api.handle(r), 400, "bad_query", "vehicles");
    }
    r.query["vehicles"] = "1";
    r.query["fields"] = "eta,speed";
    expect_error(api.handle(r), 400, "bad_query", "fields");

    ApiRequest h = request("GET", "/api/v1/history");
    h.query["series"] = "eta,leader";
    h.query["vehicles"] = "3,1";
    const json history = body_of(api.handle(h));
    const std::vector<std::string> columns = history.at("columns");
    ASSERT_EQ(columns.size(), 1u + 10u + 5u);
    EXPECT_EQ(columns[1], "AUV3_x");
    EXPECT_EQ(columns[6], "AUV1_x");
    EXPECT_EQ(columns[11], "leader_x");
    const json full = body_of(api.handle(request("GET", "/api/v1/history")));
    ASSERT_GE(history.at("rows").size(), 2u);
    ASSERT_EQ(history.at("rows").size(), full.at("rows").size());
    EXPECT_EQ(history["rows"][0].size(), columns.size());
    const std::vector<std::string> all_columns = full.at("columns");
    const auto at = static_cast<std::size_t>(
        std::find(all_columns.begin(), all_columns.end(), "AUV3_y") - all_columns.begin());
    ASSERT_LT(at, all_columns.size());
    EXPECT_EQ(history["rows"][1][2], full["rows"][1][at]) << "the selection reads the same values";
    h.query["vehicles"] = "AUV0";
    expect_error(api.handle(h), 400, "bad_query", "vehicles");

    // A big fleet's event stream: the summary, and only the vehicles asked for.
    std::atomic<bool> stop{false};
    const ApiResponse events = api.handle(request("GET", "/api/v1/events"));
    ASSERT_NE(events.stream, nullptr);
    const json summary_only = events_of(events.stream->next(stop), "state").at(0);
    EXPECT_TRUE(summary_only.at("vehicles").empty());
    EXPECT_EQ(summary_only.at("fleet").at("followers"), 60);
    ApiRequest selected = request("GET", "/api/v1/events");
    selected.query["vehicles"] = "1-8";
    const ApiResponse some = api.handle(selected);
    ASSERT_NE(some.stream, nullptr);
    EXPECT_EQ(events_of(some.stream->next(stop), "state").at(0).at("vehicles").size(), 8u);
}

TEST(ApiRoutes, EveryRouteIsInTheOpenApiDocument) {
    const json doc = openapi_document();
    EXPECT_EQ(doc.at("openapi").get<std::string>().substr(0, 2), "3.");
    const json& paths = doc.at("paths");
    std::set<std::string> served;
    for (const RouteInfo& r : Api::routes()) {
        served.insert(r.pattern);
        ASSERT_TRUE(paths.contains(r.pattern)) << r.pattern;
        std::string method = r.method;
        for (char& c : method) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        EXPECT_TRUE(paths[r.pattern].contains(method)) << r.method << " " << r.pattern;
        const json& op = paths[r.pattern][method];
        EXPECT_TRUE(op.contains("responses") && op["responses"].contains("403"))
            << r.method << " " << r.pattern;
        const bool if_match =
            op.contains("parameters") &&
            op["parameters"].dump().find("parameters/IfMatch") != std::string::npos;
        EXPECT_EQ(if_match, r.edits) << r.method << " " << r.pattern << ": an edit takes If-Match";
        EXPECT_TRUE(r.pattern == "/" || r.pattern == "/console" ||
                    r.pattern.starts_with(kApiPrefix))
            << r.pattern;
    }
    // ...and the document describes nothing that is not served.
    for (const auto& item : paths.items()) EXPECT_TRUE(served.contains(item.key())) << item.key();
    EXPECT_GE(Api::routes().size(), 19u);
}

// Every answer an operation documents has a complete schema: each media type of each response
// names a component schema (a $ref that resolves to a non-empty one), so that a client can
// validate what it gets (tests/scripts/openapi-responses.py does, against a live server).
TEST(ApiRoutes, EveryResponseHasAComponentSchema) {
    const json doc = openapi_document();
    const json& components = doc.at("components");
    const auto resolve = [&](const json& node) -> const json& {
        if (!node.is_object() || !node.contains("$ref")) return node;
        const std::string ref = node.at("$ref");
        const std::string prefix = "#/components/";
        EXPECT_TRUE(ref.starts_with(prefix)) << ref;
        const auto slash = ref.find('/', prefix.size());
        const json& kind = components.at(ref.substr(prefix.size(), slash - prefix.size()));
        EXPECT_TRUE(kind.contains(ref.substr(slash + 1))) << ref << " is not a component";
        return kind.at(ref.substr(slash + 1));
    };
    int checked = 0;
    std::set<std::string> ids;
    for (const auto& path : doc.at("paths").items()) {
        for (const auto& op : path.value().items()) {
            if (op.key() == "parameters") continue;
            const std::string where = op.key() + " " + path.key();
            ASSERT_TRUE(op.value().contains("responses")) << where;
            // The name a client's method has (python/shoal_client: one method per operationId).
            ASSERT_TRUE(op.value().contains("operationId")) << where;
            EXPECT_TRUE(ids.insert(op.value().at("operationId").get<std::string>()).second)
                << where << ": operationId used twice";
            bool has_success = false;
            for (const auto& answer : op.value().at("responses").items()) {
                const json& response = resolve(answer.value());
                has_success |= answer.key().starts_with('2');
                if (answer.key() == "204") {
                    EXPECT_FALSE(response.contains("content")) << where << ": 204 has no body";
                    continue;
                }
                ASSERT_TRUE(response.contains("content"))
                    << where << " " << answer.key() << " has no content";
                for (const auto& media : response.at("content").items()) {
                    const std::string what = where + " " + answer.key() + " " + media.key();
                    ASSERT_TRUE(media.value().contains("schema")) << what << ": no schema";
                    const json& schema = media.value().at("schema");
                    ASSERT_TRUE(schema.contains("$ref")) << what << ": not a component schema";
                    const json& target = resolve(schema);
                    EXPECT_TRUE(target.is_object() && target.contains("type"))
                        << what << ": the schema " << schema.dump() << " is empty";
                    ++checked;
                }
            }
            EXPECT_TRUE(has_success) << where << " documents no success";
        }
    }
    EXPECT_GE(checked, 40) << "responses checked";
    // The metrics' per-quantity objects name every quantity.
    for (const char* name : {"Settling", "Settled", "Steady"}) {
        EXPECT_EQ(components.at("schemas").at(name).at("required").size(), std::size_t{kQuantities})
            << name;
    }
}

// docs/api.md's GET /history paragraph and the OpenAPI `series` parameter name every series.
TEST(ApiRoutes, EveryHistorySeriesIsDocumented) {
    std::ifstream in(std::string(SHOAL_SOURCE_DIR) + "/docs/api.md");
    std::stringstream text;
    text << in.rdbuf();
    const std::string doc = text.str();
    const std::size_t start = doc.find("`GET /history");
    ASSERT_NE(start, std::string::npos) << "docs/api.md has no GET /history paragraph";
    const std::string history = doc.substr(start, doc.find("\n#", start) - start);
    // The OpenAPI text lists them after its colon, comma-separated.
    std::set<std::string> described;
    const json openapi = openapi_document();
    for (const json& p : openapi.at("paths").at("/api/v1/history").at("get").at("parameters")) {
        if (p.value("name", "") != "series") continue;  // a $ref parameter has no name
        const std::string text = p.at("description").get<std::string>();
        std::stringstream list(text.substr(text.find(": ") + 2));
        for (std::string name; std::getline(list >> std::ws, name, ',');) described.insert(name);
    }
    const auto& names = Runner::series_names();
    for (const std::string& name : names) {
        EXPECT_NE(history.find("`" + name + "`"), std::string::npos)
            << name << " is not in docs/api.md";
    }
    EXPECT_EQ(described, std::set<std::string>(names.begin(), names.end()))
        << "the OpenAPI series text";
}

// docs/security.md quotes every limit with the value of its constant.
TEST(ApiLimits, SecurityPageQuotesEveryLimit) {
    std::ifstream in(std::string(SHOAL_SOURCE_DIR) + "/docs/security.md");
    std::stringstream text;
    text << in.rdbuf();
    const std::string doc = text.str();
    namespace l = limits;
    const auto seconds = [](auto d) { return std::to_string(d.count()) + " s"; };
    const std::vector<std::pair<std::string, std::string>> quoted = {
        {"kMaxBodyBytes", std::to_string(l::kMaxBodyBytes) + " bytes"},
        {"kMaxHeadBytes", std::to_string(l::kMaxHeadBytes) + " bytes"},
        {"kMaxLineBytes", std::to_string(l::kMaxLineBytes) + " bytes"},
        {"kMaxConnections", std::to_string(l::kMaxConnections) + " connections"},
        {"kMaxBufferedBytes", std::to_string(l::kMaxBufferedBytes) + " bytes"},
        {"kHeadTimeout", seconds(l::kHeadTimeout)},
        {"kBodyTimeout", seconds(l::kBodyTimeout)},
        {"kIdleTimeout", seconds(l::kIdleTimeout)},
        {"kWriteTimeout", seconds(l::kWriteTimeout)},
        {"kCommandTimeout", seconds(l::kCommandTimeout)},
        {"kEditAttempts", std::to_string(l::kEditAttempts) + " "},
        {"kMinEventRate`, `kMaxEventRate",
         format_number(l::kMinEventRate) + " to " + format_number(l::kMaxEventRate)},
        {"kWorkersKeptFromStreams", std::to_string(l::kWorkersKeptFromStreams) + " workers"},
        {"kMaxFrameWait", std::to_string(l::kMaxFrameWait.count()) + " ms"},
        {"kMaxStateWait", seconds(l::kMaxStateWait)},
        {"kMaxViewerIdBytes", std::to_string(l::kMaxViewerIdBytes) + " bytes"},
        {"kMaxSelectionItems", std::to_string(l::kMaxSelectionItems) + " items"},
        {"kMaxAllowedHosts", std::to_string(l::kMaxAllowedHosts) + " "},
        {"kMaxStepsPerCommand", std::to_string(kMaxStepsPerCommand) + " "},
        {"kMaxHistoryBytes", std::to_string(kMaxHistoryBytes) + " bytes"},
        {"kMaxEventsKept", std::to_string(kMaxEventsKept) + " "},
    };
    for (const auto& [name, value] : quoted) {
        EXPECT_NE(doc.find("| `" + name + "` | " + value), std::string::npos)
            << "docs/security.md should have the row | `" << name << "` | " << value << "...";
    }
}

TEST_F(ApiTest, OpenApiAndIndexAreServed) {
    const ApiResponse openapi = call("GET", "/api/v1/openapi.json");
    ASSERT_EQ(openapi.status, 200);
    EXPECT_EQ(body_of(openapi), openapi_document());
    const ApiResponse index = call("GET", "/");
    EXPECT_EQ(index.status, 200);
    EXPECT_NE(index.body.find("/api/v1/openapi.json"), std::string::npos);
}

}  // namespace
}  // namespace shoal
