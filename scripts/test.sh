#!/usr/bin/env bash
# Builds shoal with its tests and runs the whole suite through CTest, then the tests of threads
# and parsing again under ThreadSanitizer and AddressSanitizer (scripts/sanitize.sh, each in its
# own build folder: build-thread, build-address).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh" -DSHOAL_BUILD_TESTS=ON
(cd "$root/build" && ctest --output-on-failure -j "$(nproc)" --timeout 600)
bash "$root/scripts/sanitize.sh" thread
bash "$root/scripts/sanitize.sh" address
