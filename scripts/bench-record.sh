#!/usr/bin/env bash
# Recording costs (docs/recordings.md): the paper mission's 800 s run with and without
# --record (wall and CPU time, alternated, twice each), the file's size, and seeking to 200
# random times from a cold cache, in the 800 s file and in one ten times as long.
# Usage: scripts/bench-record.sh [build folder]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
shoal="$build/shoal"
mission="$root/missions/paper.json"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

timed() {   # prints "wall cpu" in seconds for the command
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err"; exit 1; }
  awk '{printf "%.3f %.3f", $1, $2 + $3}' "$work/time"
}

echo "machine: $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2)"
for round in 1 2; do
  read -r plain_wall plain_cpu <<<"$(timed "$shoal" run "$mission" --bench)"
  read -r rec_wall rec_cpu <<<"$(timed "$shoal" run "$mission" --bench --record "$work/paper.mcap")"
  echo "round $round: run $plain_wall s wall / $plain_cpu s CPU; with --record $rec_wall s wall / $rec_cpu s CPU;" \
       "ratio wall $(awk -v a="$rec_wall" -v b="$plain_wall" 'BEGIN{printf "%.3f", a/b}')," \
       "CPU $(awk -v a="$rec_cpu" -v b="$plain_cpu" 'BEGIN{printf "%.3f", a/b}')"
done
echo "800 s file: $(stat -c %s "$work/paper.mcap") bytes"
"$shoal" replay "$work/paper.mcap" --bench-seek 200
sed 's/"end": *[0-9.]*/"end": 8000/' "$mission" >"$work/long.json"
"$shoal" run "$work/long.json" --bench --record "$work/long.mcap" >/dev/null
echo "8000 s file: $(stat -c %s "$work/long.mcap") bytes"
"$shoal" replay "$work/long.mcap" --bench-seek 200
