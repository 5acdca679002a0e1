// Benchmark: GET /api/v1/state?vehicles=1-50 on fleet-10000 (goal: under 5 ms), the
// whole API path short of the socket (routing, the selection, the JSON and its text), on a
// paused runner a few samples in, as a client polling a big fleet's first vehicles sees it:
// `repeat` the requests after the first on one snapshot (the fleet summary made once), `first`
// the first request on a snapshot (the summary made in the request).
#include <benchmark/benchmark.h>

#include <memory>

#include "sim/live/runner.hpp"
#include "sim/mission/mission_json.hpp"
#include "web/api.hpp"

namespace {

shoal::Runner& fleet_runner() {
    static const std::unique_ptr<shoal::Runner> runner = [] {
        shoal::RunnerOptions o;
        o.start_paused = true;
        auto r = std::make_unique<shoal::Runner>(
            shoal::load_mission_file(SHOAL_SOURCE_DIR "/missions/scale/fleet-10000.json"), o);
        r->run_command(shoal::command::Step{false, 100});  // two samples in
        return r;
    }();
    return *runner;
}

shoal::ApiRequest state_request(const char* vehicles) {
    shoal::ApiRequest req;
    req.method = "GET";
    req.path = "/api/v1/state";
    req.headers["Host"] = "127.0.0.1";
    if (vehicles != nullptr) req.query["vehicles"] = vehicles;
    return req;
}

void BM_ApiStateFleet10000(benchmark::State& state, const char* vehicles, bool first) {
    shoal::Runner& runner = fleet_runner();
    auto api = std::make_unique<shoal::Api>(runner);
    const shoal::ApiRequest req = state_request(vehicles);
    std::size_t bytes = 0;
    for (auto _ : state) {
        if (first) {  // a new API object: its fleet summary cache is empty
            state.PauseTiming();
            api = std::make_unique<shoal::Api>(runner);
            state.ResumeTiming();
        }
        const shoal::ApiResponse r = api->handle(req);
        if (r.status != 200) state.SkipWithError(r.body.c_str());
        bytes = r.body.size();
        benchmark::DoNotOptimize(r.body.data());
    }
    state.counters["body_bytes"] = double(bytes);
}
BENCHMARK_CAPTURE(BM_ApiStateFleet10000, vehicles_1_50_repeat, "1-50", false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ApiStateFleet10000, vehicles_1_50_first, "1-50", true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ApiStateFleet10000, vehicles_none_first, "none", true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
