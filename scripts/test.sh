#!/usr/bin/env bash
# Checks the formatting of every C++ file (scripts/check-format.sh), builds shoal with its tests
# and runs the whole suite through CTest (the generated docs tables among it), then the tests of threads
# and parsing again under ThreadSanitizer and under AddressSanitizer with UndefinedBehaviorSanitizer
# (scripts/sanitize.sh, each in its own build folder: build-thread, build-address), and a short
# run of every fuzz target (scripts/fuzz.sh).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/check-format.sh"
bash "$root/scripts/build.sh" -DSHOAL_BUILD_TESTS=ON
(cd "$root/build" && ctest --output-on-failure -j "$(nproc)" --timeout 600)
bash "$root/scripts/sanitize.sh" thread
bash "$root/scripts/sanitize.sh" address
# Every fuzz target of fuzz/ for 30 s from its seeds (clang-14, ASan + UBSan, build-fuzz/;
# docs/reliability.md); a finding fails CI.
bash "$root/scripts/fuzz.sh" -t 30
