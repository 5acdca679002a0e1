#!/usr/bin/env bash
# Shoal's main job: build, then run the paper's mission headless and print its report.
# Extra arguments go to `shoal run` (e.g. --out out/paper).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh"
exec "$root/build/shoal" run "$root/missions/paper.json" "$@"
