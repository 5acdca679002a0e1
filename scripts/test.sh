#!/usr/bin/env bash
# The whole check, as CI runs it (.ci/run), every tree built with clang-14: the formatting of
# every C++ file (scripts/check-format.sh); shoal built with its tests (no benchmarks: none runs
# here) and the whole suite through CTest, the generated docs tables among it; the tests of
# threads and parsing again under ThreadSanitizer (scripts/sanitize.sh thread, build-thread/,
# compiled beside CTest's run); every fuzz target for
# 30 s (scripts/fuzz.sh, clang-14 with ASan + UBSan, build-fuzz/); and the tests of threads and
# parsing under ASan + UBSan in that same tree (scripts/sanitize.sh address), so the libraries
# compile once for both.
#   scripts/test.sh            all of it
#   scripts/test.sh --quick    for daily work: the build, then the unit and integration tests
#                              (CTest labels; no end-to-end scripts, browser, sanitizers or fuzzing)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
quick=0
case "${1:-}" in
  "") ;;
  --quick) quick=1 ;;
  *) echo "usage: scripts/test.sh [--quick]" >&2; exit 2 ;;
esac
phase() {  # the phases' times, for docs/performance.md ("CI time"); returns the command's status
  local name="$1" start=$SECONDS rc=0
  shift
  "$@" || rc=$?
  echo "shoal test phase: $name $((SECONDS - start)) s" >&2
  return "$rc"
}
total_start=$SECONDS
if [ "$quick" -eq 1 ]; then
  phase build bash "$root/scripts/build.sh" -DSHOAL_BUILD_TESTS=ON -DSHOAL_BUILD_BENCH=OFF
  (cd "$root/build" && phase ctest-quick ctest --output-on-failure -j "$(nproc)" --timeout 600 \
    -L 'unit|integration')
  exit 0
fi
phase format bash "$root/scripts/check-format.sh"
phase build bash "$root/scripts/build.sh" -DSHOAL_BUILD_TESTS=ON -DSHOAL_BUILD_BENCH=OFF
# The TSan tree compiles during CTest's run, niced: the suite leaves the cores idle about a sixth
# of its time (tests that wait on a browser, a server or a timeout), and a niced compile takes
# that time and little else. Its output is printed after the suite's.
tsan_log="$(mktemp)"
nice -n 19 bash "$root/scripts/thread-tree.sh" shoal_sanitizer_tests >"$tsan_log" 2>&1 &
tsan_build=$!
(cd "$root/build" && phase ctest ctest --output-on-failure -j "$(nproc)" --timeout 600) || {
  wait "$tsan_build" || true
  exit 1
}
tsan_rc=0
phase tsan-tree-wait wait "$tsan_build" || tsan_rc=$?
cat "$tsan_log"
rm -f "$tsan_log"
[ "$tsan_rc" -eq 0 ] || { echo "scripts/thread-tree.sh failed (exit $tsan_rc)" >&2; exit 1; }
phase tsan bash "$root/scripts/sanitize.sh" thread
# The clang tree of the fuzzers and of the ASan + UBSan tests, built in one go so that the tests'
# files compile beside the libraries' (the two scripts below then find it built).
phase fuzz-tree bash "$root/scripts/fuzz-tree.sh" shoal_fuzzers shoal_sanitizer_tests
# Every fuzz target of fuzz/ for 30 s from its seeds (docs/reliability.md); a finding fails CI.
phase fuzz bash "$root/scripts/fuzz.sh" -t 30
phase asan-ubsan bash "$root/scripts/sanitize.sh" address
echo "shoal test phase: total $((SECONDS - total_start)) s" >&2
