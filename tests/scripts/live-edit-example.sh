#!/usr/bin/env bash
# The CTest of examples/curl/live-edit.sh: starts `shoal serve missions/paper.json --port 0` with a
# bearer token, reads the URL from its "listening on" line, runs the script against it, and
# checks that SIGTERM stops the server cleanly (exit 0).
#
#   tests/scripts/live-edit-example.sh path/to/shoal
set -euo pipefail

SHOAL=${1:?usage: live-edit-example.sh path/to/shoal}
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
OUT=$(mktemp -d)
PID=""
cleanup() {
  if [ -n "$PID" ] && kill -0 "$PID" 2>/dev/null; then kill -KILL "$PID"; fi
  rm -rf "$OUT"
}
trap cleanup EXIT

# The server reads it from the environment, the script sends it: the token path is exercised too.
export SHOAL_TOKEN="live-edit-test-$$"
"$SHOAL" serve "$ROOT/missions/paper.json" --port 0 --paused --headless --autosave "$OUT/autosave.json" > "$OUT/stdout" 2> "$OUT/stderr" &
PID=$!

URL=""
for _ in $(seq 1 200); do
  URL=$(sed -n 's/^listening on //p' "$OUT/stdout")
  [ -n "$URL" ] && break
  if ! kill -0 "$PID" 2>/dev/null; then
    echo "live-edit-test: shoal serve exited early:" >&2
    cat "$OUT/stderr" >&2
    exit 1
  fi
  sleep 0.05
done
[ -n "$URL" ] || { echo "live-edit-test: no 'listening on' line from shoal serve" >&2; exit 1; }

bash "$ROOT/examples/curl/live-edit.sh" "$URL"

kill -TERM "$PID"
status=0
wait "$PID" || status=$?
PID=""
[ "$status" -eq 0 ] || { echo "live-edit-test: shoal serve exited $status after SIGTERM" >&2; cat "$OUT/stderr" >&2; exit 1; }
echo "live-edit-test: ok"
