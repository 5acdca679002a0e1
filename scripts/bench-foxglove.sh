#!/usr/bin/env bash
# The Foxglove bridge's cost to the simulation (docs/performance.md): one `shoal serve` of a
# mission at full speed (--rtf 0), its measured real-time factor (GET /api/v1/state, the mean of
# one reading a second) over ROUNDS rounds of SECONDS without a client, then with one Foxglove
# client subscribed to the 3-D scene and the transforms (tests/foxglove/bench-client.js, on
# @foxglove/ws-protocol), alternating. Prints each round and the ratio of the means.
# Usage: scripts/bench-foxglove.sh [build] [mission] [seconds] [rounds] [serve options...]
#   e.g. ... build missions/scale/fleet-1000.json 10 3 --set sampling.period=0.1: samples ten times
#   a simulated second, so that a slow machine still has 10 a wall second to send
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
mission="${2:-$root/missions/scale/fleet-1000.json}"
seconds="${3:-10}"
rounds="${4:-3}"
shift $(( $# < 4 ? $# : 4 ))
here="$root/tests/foxglove"
source "$root/tests/support/node_session.sh"
install_node_client "$here"

"$build/shoal" serve "$mission" --port 0 --console none --rtf 0 --autosave off --foxglove 0 "$@" \
  >"$work/serve.out" 2>"$work/serve.err" &
server=$!
for _ in $(seq 200); do grep -q "listening on" "$work/serve.out" && break; sleep 0.1; done
url="$(sed -n 's/^listening on //p' "$work/serve.out")"
ws="$(sed -n 's/^foxglove on //p' "$work/serve.out")"
[ -n "$url" ] && [ -n "$ws" ] || { cat "$work/serve.err"; exit 1; }
sleep 3  # past the first samples

# The mean of one measured_rtf reading a second for $1 s. A run that stops (finished, diverged)
# during a round has no rate to measure: the bench says so and fails rather than average it in.
mean_rtf() {
  python3 - "$url" "$1" <<'PY'
import json, sys, time, urllib.request
url, seconds = sys.argv[1], int(sys.argv[2])
values = []
for _ in range(seconds):
    time.sleep(1)
    with urllib.request.urlopen(url + "/api/v1/state?vehicles=none") as r:
        state = json.load(r)
    if state["status"] != "running":
        sys.exit(f"scripts/bench-foxglove.sh: the run {state['status']} at t = {state['t']:.1f} s "
                 "during a round; give it a longer run (e.g. --set time.end=5000)")
    values.append(state["measured_rtf"])
print(f"{sum(values) / len(values):.3f}")
PY
}

echo "mission $(basename "$mission"), --rtf 0 $*, $seconds s a round"
without=()
with=()
for round in $(seq "$rounds"); do
  w0="$(mean_rtf "$seconds")"
  without+=("$w0")
  node "$here/bench-client.js" "$ws" "$((seconds + 1))" /shoal/scene /shoal/tf >"$work/client.json" &
  client=$!
  sleep 1
  w1="$(mean_rtf "$((seconds - 1))")"
  wait "$client"
  with+=("$w1")
  echo "round $round: RTF without a client $w0, with one $w1; client received $(cat "$work/client.json")"
done
python3 - "${without[*]}" "${with[*]}" <<'PY'
import sys
a = [float(x) for x in sys.argv[1].split()]
b = [float(x) for x in sys.argv[2].split()]
ma, mb = sum(a) / len(a), sum(b) / len(b)
print(f"mean RTF without a client {ma:.3f}, with one {mb:.3f}: ratio {mb / ma:.3f} (goal >= 0.90)")
PY
