// Benchmarks: the 800 s paper mission at h = 0.01 s (goal: < 0.25 s wall on one core), one
// world step, and the batched fractional power that dominates a step.
#include <benchmark/benchmark.h>

#include "control/sig.hpp"
#include "sim/live/run.hpp"
#include "sim/mission/mission_json.hpp"

namespace {

const shoal::Mission& paper_mission() {
    static const shoal::Mission m =
        shoal::load_mission_file(SHOAL_SOURCE_DIR "/missions/paper.json");
    return m;
}

void BM_PaperMission800s(benchmark::State& state) {
    for (auto _ : state) {
        const shoal::RunResult r = shoal::run_mission(paper_mission());
        benchmark::DoNotOptimize(r.hash);
        if (r.metrics.status != shoal::RunStatus::finished)
            state.SkipWithError("paper mission did not finish");
    }
    state.counters["steps"] = 80000;
}
BENCHMARK(BM_PaperMission800s)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_WorldStep(benchmark::State& state) {
    const auto model = shoal::make_model(paper_mission());
    shoal::WorldState world = shoal::make_world(*model);
    const shoal::WorldState start = world;
    for (auto _ : state) {
        shoal::step(*model, world);
        if (world.status != shoal::RunStatus::running) world = start;
    }
}
BENCHMARK(BM_WorldStep);

void BM_SigPair(benchmark::State& state) {
    const Eigen::Index n = state.range(0);
    const Eigen::ArrayXd x = Eigen::ArrayXd::LinSpaced(n, -3.0, 3.0);
    Eigen::ArrayXd a(n), b(n);
    for (auto _ : state) {
        shoal::sig_pair(x, 0.6, 1.2, a, b);
        benchmark::DoNotOptimize(a.data());
        benchmark::DoNotOptimize(b.data());
    }
    state.SetItemsProcessed(state.iterations() * n * 2);  // powers evaluated
}
BENCHMARK(BM_SigPair)->Arg(25)->Arg(300);

}  // namespace

BENCHMARK_MAIN();
