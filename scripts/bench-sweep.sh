#!/usr/bin/env bash
# The sweep's performance figures (docs/sweeps.md "Performance"):
#   1. the robustness sweep (200 x 800 s) with --jobs 2: wall time and CPU time;
#   2. per-run overhead of `shoal sweep` over `shoal run`: CPU time of a 20-point sweep against
#      the CPU time of `shoal run` on the same 20 point missions, one process each;
#   3. `mpirun -np 2` against `-np 1` on 24 points of 800 s: wall times and their ratio;
#   4. memory over a 10 000-run sweep (t_end 2 s): resident set size sampled every second.
# Usage: scripts/bench-sweep.sh [BUILD_DIR] [robustness|overhead|mpi|memory ...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
shift || true
parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(robustness overhead mpi memory)
bash "$root/scripts/deps.sh" time bc
shoal="$build/shoal"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"

cpu() { # command... -> prints "wall user sys" seconds
  /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$@" >/dev/null 2>"$tmp/stderr" || { cat "$tmp/stderr"; return 1; }
  cat "$tmp/time"
}

spec() { # name t_end count -> a spec of COUNT seeds of the paper mission
  cat >"$tmp/$1.json" <<JSON
{"name": "$1", "base": "$root/missions/paper.json", "t_end": $2,
 "axes": [{"name": "seed", "path": "seed", "range": {"from": 1, "to": $3}}]}
JSON
  echo "$tmp/$1.json"
}

for part in "${parts[@]}"; do
  case "$part" in
    robustness)
      read -r wall user sys < <(cpu "$shoal" sweep "$root/missions/sweeps/robustness.json" --out "$tmp/rob" --jobs 2 --no-report)
      echo "robustness: 200 x 800 s, --jobs 2: wall $wall s, CPU $(echo "$user + $sys" | bc) s (goal: wall <= 40 s)"
      echo "paper mission alone: $("$shoal" run "$root/missions/paper.json" --bench)"
      ;;
    overhead)
      s="$(spec overhead 800 20)"
      read -r wall user sys < <(cpu "$shoal" sweep "$s" --out "$tmp/over" --jobs 1 --no-report)
      sweep_cpu=$(echo "$user + $sys" | bc)
      run_cpu=0
      for k in $(seq 0 19); do
        "$shoal" sweep "$s" --out "$tmp/only" --only "$k" >/dev/null
        read -r w u y < <(cpu "$shoal" run "$tmp/only/point-$k/mission.json" --bench)
        run_cpu=$(echo "$run_cpu + $u + $y" | bc)
      done
      echo "overhead: sweep of 20 runs CPU $sweep_cpu s; 20 x shoal run CPU $run_cpu s;" \
        "overhead $(echo "scale=2; 100 * ($sweep_cpu - $run_cpu) / $run_cpu" | bc) % (goal <= 5 %)"
      ;;
    mpi)
      s="$(spec mpi 800 24)"
      read -r w1 u1 s1 < <(cpu mpirun --allow-run-as-root --oversubscribe -np 1 "$shoal" sweep "$s" --out "$tmp/mpi1" --mpi --no-report)
      read -r w2 u2 s2 < <(cpu mpirun --allow-run-as-root --oversubscribe -np 2 "$shoal" sweep "$s" --out "$tmp/mpi2" --mpi --no-report)
      cmp "$tmp/mpi1/runs.csv" "$tmp/mpi2/runs.csv"
      echo "mpi: 24 x 800 s: -np 1 wall $w1 s, -np 2 wall $w2 s: speed-up $(echo "scale=2; $w1 / $w2" | bc) (goal >= 1.8); runs.csv identical"
      ;;
    memory)
      s="$(spec memory 2 10000)"
      "$shoal" sweep "$s" --out "$tmp/mem" --jobs 2 --no-report 2>/dev/null &
      pid=$!
      samples=()
      while kill -0 "$pid" 2>/dev/null; do
        rss=$(awk '/VmRSS/ {print $2}' "/proc/$pid/status" 2>/dev/null || true)
        done_runs=$(cat "$tmp"/mem/journal/*.log 2>/dev/null | wc -l || true)
        [ -n "$rss" ] && samples+=("$done_runs:$rss")
        sleep 1
      done
      wait "$pid"
      echo "memory: 10 000 runs of 2 s, --jobs 2: RSS (runs done: KiB) ${samples[*]}"
      ;;
  esac
done
