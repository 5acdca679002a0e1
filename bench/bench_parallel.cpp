// The cost of one parallel pass itself (sim/engine/parallel.hpp): 1000 followers in 16 blocks of
// 64, each follower's five values incremented, on one and on two threads. A step of fleet-1000
// makes about a dozen such passes; on two threads, what a pass costs beyond half the one-thread
// time is the hand-off between the cores (the ticket's claims, the finished count), which is what
// this measures (docs/performance.md).
#include <benchmark/benchmark.h>

#include <vector>

#include "sim/engine/parallel.hpp"

namespace {

void BM_ForBlocksPass(benchmark::State& state) {
    const int threads = static_cast<int>(state.range(0));
    constexpr long kFollowers = 1000;
    std::vector<double> values(5 * kFollowers, 1.0);
    for (auto _ : state) {
        shoal::for_blocks(threads, kFollowers, shoal::kFollowerBlock, [&](long b, long len) {
            for (long i = 5 * b; i < 5 * (b + len); ++i) values[std::size_t(i)] += 1.0;
        });
        benchmark::DoNotOptimize(values.data());
        benchmark::ClobberMemory();
    }
}
BENCHMARK(BM_ForBlocksPass)->Arg(1)->Arg(2)->UseRealTime();

}  // namespace
