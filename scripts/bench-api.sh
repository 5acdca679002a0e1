#!/usr/bin/env bash
# GET /api/v1/state under load: `shoal serve` runs the paper mission at real time, wrk
# reads /state from a second process on loopback, and /state read before and after tells whether
# the runner kept its pace meanwhile (simulated seconds per wall second, first idle, then under
# the load). Prints the figures; asserts no speed.
# Usage: scripts/bench-api.sh [build dir, default build]
#   DURATION=10 THREADS=2 CONNECTIONS=16: wrk's -d (s), -t and -c
#   MISSION=missions/scale/fleet-10000.json QUERY='vehicles=1-50': another mission, and the query
#   of GET /state (the fleet goal: /state?vehicles=1-50 on fleet-10000 under 5 ms)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
duration="${DURATION:-10}"
threads="${THREADS:-2}"
connections="${CONNECTIONS:-16}"
mission="${MISSION:-$root/missions/paper.json}"
query="${QUERY:-}"
bash "$root/scripts/deps.sh" wrk
[ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
cmake --build "$build" --target shoal >/dev/null

work="$(mktemp -d)"
server=""
cleanup() {
  if [ -n "$server" ]; then
    kill "$server" 2>/dev/null || true
    wait "$server" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT
# No console: the figure is the API's, not the off-screen renderer's.
"$build/shoal" serve "$mission" --port 0 --console none --autosave off >"$work/stdout" 2>"$work/stderr" &
server=$!
for _ in $(seq 600); do
  grep -q '^listening on ' "$work/stdout" && break
  kill -0 "$server" 2>/dev/null || { cat "$work/stderr" >&2; exit 1; }
  sleep 0.1
done
url="$(sed -n 's/^listening on //p' "$work/stdout")"
[ -n "$url" ] || { echo "bench-api: the server printed no URL" >&2; cat "$work/stderr" >&2; exit 1; }
state="$url/api/v1/state${query:+?$query}"

# Simulated time and a wall clock read together, as "t wall".
sample() { python3 -c '
import json, sys, time, urllib.request
with urllib.request.urlopen(sys.argv[1]) as r:
    s = json.load(r)
print(s["t"], time.monotonic(), s["rtf"], s["measured_rtf"])' "$state"; }
# Simulated seconds per wall second between two samples.
pace() { python3 -c '
import sys
a, b = [list(map(float, x.split())) for x in sys.argv[1:3]]
print(f"{(b[0] - a[0]) / (b[1] - a[1]):.4f} (simulated {b[0] - a[0]:.2f} s in {b[1] - a[1]:.2f} s of wall time; measured_rtf at the end {b[3]:.3f}, requested {b[2]:g})")' "$1" "$2"; }

sleep 2   # past the start-up
idle0="$(sample)"
sleep "$duration"
idle1="$(sample)"
wrk -t"$threads" -c"$connections" -d"${duration}s" --latency "$state" >"$work/wrk" &
load=$!
sleep 0.5   # wrk connected
load0="$(sample)"
wait "$load"
load1="$(sample)"

echo "machine: $(nproc) CPUs, $(sed -n 's/^model name\s*: //p' /proc/cpuinfo | head -1); load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "mission: $mission"
echo "command: wrk -t$threads -c$connections -d${duration}s --latency $state"
sed -n '/Latency Distribution/,/Requests\/sec/p' "$work/wrk" | grep -v '^ *Socket' || cat "$work/wrk"
grep -E 'Socket errors|Non-2xx' "$work/wrk" || true
echo "pace idle:       $(pace "$idle0" "$idle1")"
echo "pace under load: $(pace "$load0" "$load1")"
