#!/usr/bin/env bash
# Regenerates the console's golden images (tests/golden/*.png) from the current build, the only
# way they change: look at every image it writes before committing them. The web console's
# (web-console-*.png) are screenshots of its page in headless Chromium (tests/browser/).
# Usage: scripts/update-golden.sh [build dir, default build]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
cmake --build "$build" --target shoal_tests shoal_browser_tests
cd "$build"
SHOAL_UPDATE_GOLDEN=1 ./shoal_tests --gtest_filter='ConsoleSnapshot.*'
SHOAL_UPDATE_GOLDEN=1 ./shoal_browser_tests --gtest_filter='WebConsole.PausedConsoleMatchesGolden'
echo "updated: $(ls "$root"/tests/golden/*.png | wc -l) images in tests/golden/; review them, then commit"
