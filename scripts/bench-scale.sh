#!/usr/bin/env bash
# The scale benchmark (issue 10): N in {10, 100, 1000, 10000} x threads in {1, 2}, with the paper
# mission in the same run so that ratios hold on a noisy machine. Each point is its own process
# (build/shoal_bench_scale, bench/scale_run.cpp), which prints its own peak memory.
#   bash scripts/bench-scale.sh [build dir]        (SECONDS_SCALE=0.5 halves every run)
# Fleets: missions/scale/fleet-N.json where shipped, else the C++ ring fleet (bench/fleet.hpp).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
bin="$build/shoal_bench_scale"
[ -x "$bin" ] || cmake --build "$build" --target shoal_bench_scale -j "$(nproc)" >/dev/null
scale="${SECONDS_SCALE:-1}"
seconds() { awk -v s="$1" -v k="$scale" 'BEGIN { printf "%g", s * k }'; }

point() {   # what threads seconds
    local what="$1" threads="$2" secs
    secs="$(seconds "$3")"
    "$bin" "$what" "$threads" "$secs"
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//'), load $(cut -d' ' -f1-3 /proc/loadavg)"
paper=$(point paper 1 800)
paper_wall=$(echo "$paper" | awk '{print $4}')
echo "paper mission (800 s, 1 thread): $(echo "$paper" | awk '{printf "%.3f s wall, RTF %.0f, %.3f us per follower-step, %.0f MiB", $4, $5, $6, $7}')"
printf '\n| followers | threads | simulated s | wall s | RTF | us per follower-step | peak MiB | wall / paper |\n'
printf '|---|---|---|---|---|---|---|---|\n'
for n in 10 100 1000 10000; do
    case $n in
        10) secs=200 ;;
        100) secs=40 ;;
        1000) secs=10 ;;
        10000) secs=2 ;;
    esac
    what=$n
    [ -f "$root/missions/scale/fleet-$n.json" ] && what="$root/missions/scale/fleet-$n.json"
    for threads in 1 2; do
        point "$what" "$threads" "$secs" | awk -v p="$paper_wall" \
            '{printf "| %d | %d | %.0f | %.3f | %.1f | %.3f | %.0f | %.2f |\n", $1, $2, $3, $4, $5, $6, $7, $4 / p}'
    done
done
