#!/usr/bin/env bash
# Measures the web-served console in headless Chromium: frames per second drawn in the page and
# input-to-frame latency (median, p95), the paper mission at real time on a 1600x900 canvas for
# 10 s, the mouse moved every 100 ms (tests/browser/test_web_console.cpp, the disabled
# WebConsole.DISABLED_MeasureFrameRateAndInputLatency). Prints the figures; asserts no speed.
# Usage: scripts/bench-web-console.sh [build dir, default build]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
bash "$root/scripts/deps.sh"
[ -f "$build/CMakeCache.txt" ] || cmake -S "$root" -B "$build" -G Ninja -DSHOAL_BUILD_TESTS=ON \
  -DCMAKE_CXX_COMPILER=clang++-14
cmake --build "$build" --target shoal shoal_browser_tests
(cd "$build" && ./shoal_browser_tests --gtest_also_run_disabled_tests \
  --gtest_filter='WebConsole.DISABLED_MeasureFrameRateAndInputLatency')

# The server's share of that latency, without a browser.
out="$(mktemp -d)"
"$build/shoal" serve "$root/missions/paper.json" --headless --port 0 > "$out/stdout" 2> "$out/stderr" &
pid=$!
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$out"' EXIT
for _ in $(seq 100); do grep -q "listening on" "$out/stdout" && break; sleep 0.1; done
python3 "$root/scripts/console-input-latency.py" "$(sed -n 's/^listening on //p' "$out/stdout")"
