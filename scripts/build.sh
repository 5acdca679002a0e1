#!/usr/bin/env bash
# Configures and builds shoal (Release) into build/. Usage: scripts/build.sh [cmake args...]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/deps.sh"
# No ccache (an empty launcher, also over one left in an older build folder's cache): with the
# precompiled headers of CMakeLists.txt it hashes a 180 MB header for every file, and a cold build
# took longer with it than without.
launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${launcher[@]}" "$@" >/dev/null
cmake --build "$root/build" -j "$(nproc)"
