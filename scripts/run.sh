#!/usr/bin/env bash
# Shoal's main job: build, then open the mission console on the paper's mission, running. With a
# display the console is a desktop window; without one (a server, CI) it is served to browsers:
# open the printed URL. Ctrl-C stops. Extra arguments go to `shoal serve` (e.g. --headless,
# --port 9000, --paused, --listen 0.0.0.0 --token SECRET).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
bash "$root/scripts/build.sh"
exec "$root/build/shoal" serve "$root/missions/paper.json" "$@"
