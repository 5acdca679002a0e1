#!/usr/bin/env bash
# The soak: `shoal serve --headless` on loopback under mixed load for a fixed time (SSE streams,
# /state polling, random valid live edits, the web console's frame polling and input, resets;
# scripts/soak_load.py), sampling the server's memory, file descriptors and threads from /proc.
# Fails on any 5xx or transport error, on memory, descriptors or threads that keep growing, and
# on a server that does not stop cleanly on SIGTERM. Figures: docs/reliability.md.
#   scripts/soak.sh [-d SECONDS] [-b SHOAL] [-o OUT]
#     -d  duration (default 600; SOAK_SECONDS)   -b  the shoal binary (default build/shoal)
#     -o  where samples.csv, summary.json and the server's log go (default build/soak)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${SOAK_SECONDS:-600}"
shoal="$root/build/shoal"
out="$root/build/soak"
while getopts "d:b:o:" opt; do
  case "$opt" in
    d) seconds="$OPTARG" ;;
    b) shoal="$OPTARG" ;;
    o) out="$OPTARG" ;;
    *) echo "usage: scripts/soak.sh [-d SECONDS] [-b SHOAL] [-o OUT]" >&2; exit 2 ;;
  esac
done
[ -x "$shoal" ] || { echo "scripts/soak.sh: no shoal binary at $shoal (bash scripts/build.sh)" >&2; exit 2; }
mkdir -p "$out"
pid=""
trap '[ -n "$pid" ] && kill "$pid" 2>/dev/null || true' EXIT

# A small console (800x450) keeps the software renderer's share of the CPU modest.
"$shoal" serve "$root/missions/paper.json" --headless --port 0 --size 800x450 --rtf 50 \
  > "$out/serve.stdout" 2> "$out/serve.stderr" &
pid=$!
for _ in $(seq 100); do
  grep -q "listening on" "$out/serve.stdout" && break
  sleep 0.1
done
url="$(sed -n 's/^listening on //p' "$out/serve.stdout")"
[ -n "$url" ] || { echo "scripts/soak.sh: the server printed no URL:" >&2; cat "$out/serve.stderr" >&2; exit 1; }
echo "soak: $url (pid $pid) for $seconds s" >&2

rc=0
python3 "$root/scripts/soak_load.py" "$url" "$pid" "$seconds" "$out" || rc=$?
kill -TERM "$pid"
serve_rc=0
wait "$pid" || serve_rc=$?
pid=""
if [ "$serve_rc" -ne 0 ]; then
  echo "scripts/soak.sh: shoal serve ended with $serve_rc after SIGTERM:" >&2
  tail -20 "$out/serve.stderr" >&2
  rc=1
fi
exit "$rc"
