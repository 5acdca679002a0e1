#!/usr/bin/env bash
# Builds the tests that exercise threads and parsing (the runner, the HTTP API and its
# concurrency test, mission loading: the shoal_sanitizer_tests target) with a sanitizer, and runs
# them. Only that target is built: the console, the command line and the benchmarks are not.
#   scripts/sanitize.sh thread|address
set -euo pipefail
kind="${1:?usage: scripts/sanitize.sh thread|address}"
case "$kind" in
  thread | address) ;;
  *) echo "scripts/sanitize.sh: unknown sanitizer '$kind'; thread or address" >&2; exit 2 ;;
esac
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/deps.sh"
build="$root/build-$kind"
# -O1 as the sanitizers' manuals advise; -g1 (line tables) is all a report's stack needs and
# halves the compile time of -g. Debug keeps assertions (Eigen's bounds checks among them) on.
flags="-fsanitize=$kind -fno-omit-frame-pointer -O1 -g1"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG="$flags" \
  -DSHOAL_NATIVE=OFF -DSHOAL_BUILD_BENCH=OFF -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=$kind" >/dev/null
cmake --build "$build" -j "$(nproc)" --target shoal_sanitizer_tests
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
export ASAN_OPTIONS="halt_on_error=1 detect_leaks=1"
"$build/shoal_sanitizer_tests"
