#!/usr/bin/env bash
# Configures build-fuzz/ (clang-14, AddressSanitizer + UndefinedBehaviorSanitizer, libFuzzer's
# coverage, fuzz/coverage-ignorelist.txt) and builds the targets named: the fuzzers
# (scripts/fuzz.sh) and the tests of threads and parsing under ASan + UBSan
# (scripts/sanitize.sh address) share this one tree, so the libraries compile once for both.
#   scripts/fuzz-tree.sh TARGET...
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/deps.sh"
build="$root/build-fuzz"
# No ccache, as in scripts/build.sh.
launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=)
# Debug keeps assertions (Eigen's bounds checks) on; -O2 for speed, -g1 for the reports' stacks.
# clang's -fsanitize=undefined (CMakeLists.txt, SHOAL_FUZZ) includes float-cast-overflow, which
# GCC's leaves out. The tests are configured too, so that shoal_sanitizer_tests can be built here.
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O2 -g1" "${launcher[@]}" -DSHOAL_FUZZ=ON -DSHOAL_NATIVE=OFF \
  -DSHOAL_BUILD_TESTS=ON -DSHOAL_BUILD_BENCH=OFF >/dev/null
cmake --build "$build" -j "$(nproc)" --target "$@"
