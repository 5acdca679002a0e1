#!/usr/bin/env bash
# Configures and builds shoal (Release) into build/. Usage: scripts/build.sh [cmake args...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/deps.sh"
# No ccache (an empty launcher, also over one left in an older build folder's cache): with the
# precompiled headers of CMakeLists.txt it hashes a 180 MB header for every file, and a cold build
# took longer with it than without.
launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
# clang 14, the compiler of the fuzz tree too: it builds this tree in about 35 % less CPU than
# GCC 12 (the test code at -O0 in less than half), and its binary runs the scale missions as fast
# or faster, with the same reports (docs/performance.md, "CI time"). SHOAL_CXX picks another.
compiler=(-DCMAKE_CXX_COMPILER="${SHOAL_CXX:-clang++-14}")
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${compiler[@]}" "${launcher[@]}" \
  "$@" >/dev/null
cmake --build "$root/build" -j "$(nproc)"
