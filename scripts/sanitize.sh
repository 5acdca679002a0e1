#!/usr/bin/env bash
# Builds the test suite with a sanitizer and runs the tests that exercise threads and parsing:
# the runner, the HTTP API and its concurrency test, mission loading.
#   scripts/sanitize.sh thread|address
set -euo pipefail
kind="${1:?usage: scripts/sanitize.sh thread|address}"
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/deps.sh"
build="$root/build-$kind"
flags="-fsanitize=$kind -fno-omit-frame-pointer -g -O1"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSHOAL_NATIVE=OFF \
  -DSHOAL_BUILD_BENCH=OFF -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=$kind" >/dev/null
cmake --build "$build" -j "$(nproc)" --target shoal_tests shoal
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
export ASAN_OPTIONS="halt_on_error=1 detect_leaks=1"
"$build/shoal_tests" --gtest_filter='*Runner*:*Pacer*:*Http*:*Api*:*Concurren*:MissionJson*'
