#!/usr/bin/env bash
# The 3-D view's frame time (docs/performance.md, "The 3-D view's frame"): the 3-D panel alone
# over a 1600 x 900 off-screen image (OSMesa, llvmpipe), the mission running in real time while
# the frames are drawn, as `shoal snapshot --bench` times the console: the paper mission at 30 s,
# fleet-1000 at 10 s and fleet-10000 at 1 s. Goal: fleet-10000 at 20 frames/s or more, i.e. a
# median frame (draw + rasterise + read back) of at most 50 ms.
#   bash scripts/bench-view3d.sh [build dir] [frames, default 100]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
frames="${2:-100}"
echo "machine: $(nproc) cores; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for point in paper:30 scale/fleet-1000:10 scale/fleet-10000:1; do
    mission="${point%%:*}"
    at="${point##*:}"
    echo "== $mission at $at s: shoal snapshot missions/$mission.json --at $at --bench --frames $frames --panel view3d --size 1600x900"
    "$build/shoal" snapshot "$root/missions/$mission.json" --at "$at" --bench --frames "$frames" \
        --panel view3d --size 1600x900
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
