#!/usr/bin/env bash
# Builds shoal with its tests and runs the whole suite through CTest.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh" -DSHOAL_BUILD_TESTS=ON
cd "$root/build"
ctest --output-on-failure -j "$(nproc)" --timeout 600
