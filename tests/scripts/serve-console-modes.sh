#!/usr/bin/env bash
# CTest serve_console_modes, run inside xvfb-run (usage: serve-console-modes.sh SHOAL MISSION).
# With a display `shoal serve` (console auto) opens the console in a desktop window, tells
# browsers so (GET /api/v1/console: not available, the reason names the window), keeps the API
# answering while the window draws, and stops cleanly (exit 0) on SIGTERM. Without a display the
# same command serves the console to browsers instead.
set -euo pipefail
shoal="$1" mission="$2"
out="$(mktemp -d)"
pid=""
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$out"' EXIT

# Starts `shoal serve` (through the command given, e.g. env) and sets pid and url.
start_serve() {
  "$@" "$shoal" serve "$mission" --port 0 > "$out/stdout" 2> "$out/stderr" &
  pid=$!
  for _ in $(seq 100); do
    grep -q "listening on" "$out/stdout" && break
    sleep 0.1
  done
  url="$(sed -n 's/^listening on //p' "$out/stdout")"
  [ -n "$url" ] || { echo "no URL printed:"; cat "$out/stderr"; exit 1; }
}

# SIGTERM must end it with exit code 0 and a clean stop.
stop_serve() {
  kill -TERM "$pid"
  local rc=0
  wait "$pid" || rc=$?
  [ "$rc" -eq 0 ] || { echo "exit code $rc after SIGTERM ($1):"; cat "$out/stderr"; exit 1; }
  grep -q "SIGTERM, stopping" "$out/stderr" || { echo "no clean stop ($1):"; cat "$out/stderr"; exit 1; }
}

start_serve env
status="$(curl -sf "$url/api/v1/console")"
echo "$status" | grep -q '"available":false' || { echo "console should be in the window: $status"; exit 1; }
echo "$status" | grep -q 'desktop window' || { echo "the reason should name the window: $status"; exit 1; }
grep -q "console in a window" "$out/stderr" || { echo "stderr should say the window is used:"; cat "$out/stderr"; exit 1; }
# The run advances beside the window: t past 0.3 s, asked every 0.1 s for up to 10 s (a fixed
# second's wait spent most of this test waiting).
advanced=0
for _ in $(seq 100); do
  t="$(curl -sf "$url/api/v1/state" | python3 -c 'import json,sys; print(json.load(sys.stdin)["t"])')"
  python3 -c "import sys; sys.exit(0 if float('$t') > 0.3 else 1)" && { advanced=1; break; }
  sleep 0.1
done
[ "$advanced" -eq 1 ] || { echo "the run should advance beside the window: t = $t after 10 s"; exit 1; }
stop_serve "window"
echo "with a display: window console, API answered (t = $t s), clean stop"

start_serve env -u DISPLAY -u WAYLAND_DISPLAY
status="$(curl -sf "$url/api/v1/console")"
echo "$status" | grep -q '"available":true' || { echo "without a display the console is served: $status"; exit 1; }
# stderr names the URL itself: "the URL below" read wrong wherever stderr and stdout interleave.
grep -q "console in the browser at $url" "$out/stderr" || { echo "stderr should name the URL $url:"; cat "$out/stderr"; exit 1; }
curl -sf -o "$out/frame.jpg" "$url/api/v1/console/frame?viewer=modes&wait_ms=5000" || { echo "no frame"; exit 1; }
[ "$(head -c 2 "$out/frame.jpg" | od -An -tx1 | tr -d ' ')" = "ffd8" ] || { echo "the frame is not a JPEG ($(stat -c %s "$out/frame.jpg") bytes: none within 5 s?)"; exit 1; }
stop_serve "headless"
echo "without a display: console served to browsers (a JPEG frame), clean stop"
