#!/usr/bin/env bash
# The scale benchmark: N in {10, 100, 1000, 10000} x threads in {1, 2}, with the paper
# mission in the same run so that ratios hold on a noisy machine. Each point is its own process
# (build/shoal_bench_scale, bench/scale_run.cpp), which prints its own peak memory; each is run
# REPEATS times (default 3) and the fastest kept, the usual estimate on a shared machine (the
# other runs were slowed by someone else's work, not by less of ours).
#   bash scripts/bench-scale.sh [build dir]     (SECONDS_SCALE=0.5 halves every fleet's run)
# Fleets: missions/scale/fleet-N.json where shipped, else the C++ ring fleet (bench/fleet.hpp).
# Then the paper mission and fleet-1000 with a lawnmower leader (missions/survey/), each beside
# its spiral base.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
bin="$build/shoal_bench_scale"
# The test build leaves the benchmarks out (scripts/test.sh): turned on here.
[ -x "$bin" ] || { cmake "$build" -DSHOAL_BUILD_BENCH=ON >/dev/null &&
                   cmake --build "$build" --target shoal_bench_scale -j 2 >/dev/null; }
scale="${SECONDS_SCALE:-1}"
repeats="${REPEATS:-3}"
seconds() { awk -v s="$1" -v k="$scale" 'BEGIN { printf "%g", s * k }'; }

best() {   # what threads seconds: the fastest of $repeats runs (its whole output line)
    for _ in $(seq "$repeats"); do "$bin" "$1" "$2" "$3"; done | sort -g -k4 | head -1
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')"
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg); best of $repeats runs per point"
paper=$(best paper 1 800)
paper_wall=$(echo "$paper" | awk '{print $4}')
echo "paper mission (800 s, 1 thread): $(echo "$paper" |
    awk '{printf "%.3f s wall (%.3f s CPU), RTF %.0f, %.3f us per follower-step, %.0f MiB", $4, $8, $5, $6, $7}')"
# CPU s: all threads' user + system time; with one thread, CPU below wall is time spent waiting
# for a core (someone else's build had it).
printf '\n| followers | threads | simulated s | wall s | CPU s | RTF | us per follower-step | peak MiB | wall / paper |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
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
        line=$(best "$what" "$threads" "$(seconds "$secs")")
        [ "$n" = 1000 ] && eval "fleet1000_wall_$threads=$(echo "$line" | awk '{print $4}')"
        echo "$line" | awk -v p="$paper_wall" \
            '{printf "| %d | %d | %g | %.3f | %.3f | %.1f | %.3f | %.0f | %.2f |\n", $1, $2, $3, $4, $8, $5, $6, $7, $4 / p}'
    done
done
# The ocean and the modem at scale: fleet-1000 in a sheared tidal current over the acoustic
# modem (missions/scale/fleet-1000-ocean.json), against plain fleet-1000 of the same run (goal:
# at most 1.15, docs/performance.md).
printf '\n| fleet-1000 with current + modem | threads | simulated s | wall s | CPU s | RTF | us per follower-step | peak MiB | wall / fleet-1000 |\n'
printf '|---|---|---|---|---|---|---|---|---|\n'
for threads in 1 2; do
    eval "plain=\$fleet1000_wall_$threads"
    best "$root/missions/scale/fleet-1000-ocean.json" "$threads" "$(seconds 10)" | awk -v p="$plain" \
        '{printf "| %d | %d | %g | %.3f | %.3f | %.1f | %.3f | %.0f | %.3f |\n", $1, $2, $3, $4, $8, $5, $6, $7, $4 / p}'
done
# Leader paths (docs/modelling.md, "Leader paths"): the same missions with a lawnmower leader
# instead of the spiral, each beside its spiral base in the same run (the goal: at most 5 % more).
printf '\n| mission | leader | threads | simulated s | wall s | CPU s | us per follower-step | path / spiral |\n'
printf '|---|---|---|---|---|---|---|---|\n'
path_rows() {  # base path threads seconds
    local base what spiral
    base=$(best "$1" "$3" "$4")
    what=$(best "$2" "$3" "$4")
    spiral=$(echo "$base" | awk '{print $4}')
    echo "$base" | awk -v m="$(basename "$1" .json)" -v t="$3" \
        '{printf "| %s | spiral | %d | %g | %.3f | %.3f | %.3f | |\n", m, t, $3, $4, $8, $6}'
    echo "$what" | awk -v m="$(basename "$2" .json)" -v t="$3" -v s="$spiral" \
        '{printf "| %s | lawnmower | %d | %g | %.3f | %.3f | %.3f | %.3f |\n", m, t, $3, $4, $8, $6, $4 / s}'
}
path_rows "$root/missions/paper.json" "$root/missions/survey/paper-lawnmower.json" 1 800
for threads in 1 2; do
    path_rows "$root/missions/scale/fleet-1000.json" "$root/missions/survey/fleet-1000-survey.json" \
        "$threads" "$(seconds 10)"
done
echo
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
