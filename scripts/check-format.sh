#!/usr/bin/env bash
# Checks that every C++ file git tracks is formatted as .clang-format asks:
# clang-format-14 --dry-run -Werror names each file and line that differs and fails.
#   scripts/check-format.sh          check (CI: scripts/test.sh)
#   scripts/check-format.sh --fix    rewrite the files in place
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/deps.sh" clang-format-14
cd "$root"
mapfile -t files < <(git ls-files '*.cpp' '*.hpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format-14 -i "${files[@]}"
  exit 0
fi
if ! clang-format-14 --dry-run -Werror "${files[@]}"; then
  echo "shoal: the files above are not formatted; run scripts/check-format.sh --fix" >&2
  exit 1
fi
echo "shoal: ${#files[@]} C++ files formatted as .clang-format asks"
