#!/usr/bin/env bash
# Configures build-thread/ (clang-14, ThreadSanitizer) and builds the targets named:
# shoal_sanitizer_tests, which scripts/sanitize.sh thread runs. scripts/test.sh builds it here
# beside CTest's run, niced, before the tsan phase.
#   scripts/thread-tree.sh TARGET...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/deps.sh"
build="$root/build-thread"
# No ccache, as in scripts/build.sh.
launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
# -O1 as the sanitizers' manuals advise; -g1 (line tables) is all a report's stack needs and
# halves the compile time of -g. Debug keeps assertions (Eigen's bounds checks among them) on.
# -fno-sanitize-recover: a report fails the run instead of being printed and passed.
flags="-fsanitize=thread -fno-sanitize-recover=all -fno-omit-frame-pointer -O1 -g1"
# clang 14, as the other trees: it compiled the libraries here in about 20 % less time than GCC.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="$flags" "${launcher[@]}" -DSHOAL_NATIVE=OFF -DSHOAL_BUILD_BENCH=OFF \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
cmake --build "$build" -j "$(nproc)" --target "$@"
