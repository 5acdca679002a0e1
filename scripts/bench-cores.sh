#!/usr/bin/env bash
# Is the host in its slow mode for traffic between the two cores? (docs/performance.md, "Where
# the goals stand".) Each round, one after another: fleet-1000 on two threads; two one-thread
# runs at once, on cores 0 and 1; one one-thread run on core 0; one parallel pass of trivial
# blocks on two threads (BM_ForBlocksPass/2). In the slow minutes only the first and the last get
# slower: each core alone keeps its speed, and so do two processes that share nothing.
#   bash scripts/bench-cores.sh [rounds] [build dir]      (default 10 rounds, build/)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
rounds="${1:-10}"
build="${2:-$root/build}"
cmake "$build" -DSHOAL_BUILD_BENCH=ON >/dev/null  # the test build leaves them out
cmake --build "$build" --target shoal_bench_scale shoal_bench -j 2 >/dev/null
fleet="$root/missions/scale/fleet-1000.json"
rtf() { awk '{print $5}'; }
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "round | fleet-1000 RTF, 2 threads | two 1-thread runs at once | 1 thread alone | pass on 2 threads"
for r in $(seq "$rounds"); do
    two=$("$build/shoal_bench_scale" "$fleet" 2 20 | rtf)
    taskset -c 0 "$build/shoal_bench_scale" "$fleet" 1 20 >"$out/c0" &
    taskset -c 1 "$build/shoal_bench_scale" "$fleet" 1 20 >"$out/c1"
    wait
    solo=$(taskset -c 0 "$build/shoal_bench_scale" "$fleet" 1 20 | rtf)
    pass=$("$build/shoal_bench" --benchmark_filter='BM_ForBlocksPass/2' --benchmark_min_time=0.2 2>/dev/null |
        awk '/BM_ForBlocksPass/ {print $2, $3}')
    echo "$r | $two | $(rtf <"$out/c0") $(rtf <"$out/c1") | $solo | $pass"
done
