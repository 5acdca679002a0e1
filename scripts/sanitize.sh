#!/usr/bin/env bash
# Builds the tests that exercise threads and parsing (the runner, the HTTP API and its
# concurrency test, mission loading: the shoal_sanitizer_tests target) with a sanitizer, and runs
# them. Only that target is built: the console, the command line and the benchmarks are not.
#   scripts/sanitize.sh thread|address
# `thread`: ThreadSanitizer (clang-14, build-thread/, made by scripts/thread-tree.sh). `address`: AddressSanitizer and
# UndefinedBehaviorSanitizer in one build, the fuzzers' (clang-14, build-fuzz/, made by
# scripts/fuzz-tree.sh), so that the libraries compile once for the fuzzers and these tests:
# signed overflow, shifts, out-of-range float-to-integer casts, misaligned or null accesses, bad
# enum and bool loads stop the run at the first report, as a memory error does.
set -euo pipefail
# The suite in as many processes at once as there are cores (GoogleTest's shards: each process
# runs every Nth test), since one process of these tests keeps one core busy; every shard's
# output is printed, and any shard's failure fails the run.
run_sharded() {
  local binary="$1" shards logs rc=0 i
  shards=$(nproc)
  logs=$(mktemp -d)
  for ((i = 0; i < shards; i++)); do
    GTEST_TOTAL_SHARDS=$shards GTEST_SHARD_INDEX=$i "$binary" >"$logs/$i.log" 2>&1 &
  done
  for ((i = 0; i < shards; i++)); do wait -n || rc=1; done
  for ((i = 0; i < shards; i++)); do echo "--- shard $i of $shards"; cat "$logs/$i.log"; done
  rm -rf "$logs"
  return "$rc"
}
kind="${1:?usage: scripts/sanitize.sh thread|address}"
root="$(cd "$(dirname "$0")/.." && pwd)"
case "$kind" in
  thread) ;;
  address)
    bash "$root/scripts/fuzz-tree.sh" shoal_sanitizer_tests
    export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
    run_sharded "$root/build-fuzz/shoal_sanitizer_tests"
    exit ;;
  *) echo "scripts/sanitize.sh: unknown sanitizer '$kind'; thread or address" >&2; exit 2 ;;
esac
bash "$root/scripts/thread-tree.sh" shoal_sanitizer_tests
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
run_sharded "$root/build-thread/shoal_sanitizer_tests"
