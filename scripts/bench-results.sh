#!/usr/bin/env bash
# Results files at scale (docs/performance.md, "Results files"): a fleet's run with no series
# file, with --out (timeseries.csv, wide) and with --out --format h5, alternated, wall and CPU
# time of each, the ratios to the run without, and the files' sizes; then the HDF5 file read by
# h5py. Usage: scripts/bench-results.sh [build folder] [mission] [t_end] [rounds]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
mission="${2:-$root/missions/scale/fleet-1000.json}"
t_end="${3:-800}"
rounds="${4:-1}"
shoal="$build/shoal"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

timed() {   # prints "wall cpu" in seconds for the command
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err"; exit 1; }
  awk '{printf "%.2f %.2f", $1, $2 + $3}' "$work/time"
}
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }

echo "machine: $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg); $mission to t = $t_end s"
for round in $(seq 1 "$rounds"); do
  rm -rf "$work/csv" "$work/h5"
  read -r none_wall none_cpu <<<"$(timed "$shoal" run "$mission" --t-end "$t_end")"
  read -r csv_wall csv_cpu <<<"$(timed "$shoal" run "$mission" --t-end "$t_end" --out "$work/csv")"
  read -r h5_wall h5_cpu <<<"$(timed "$shoal" run "$mission" --t-end "$t_end" --out "$work/h5" --format h5)"
  echo "round $round: no file $none_wall s wall / $none_cpu s CPU;" \
       "csv $csv_wall / $csv_cpu (x$(ratio "$csv_wall" "$none_wall") wall, x$(ratio "$csv_cpu" "$none_cpu") CPU);" \
       "h5 $h5_wall / $h5_cpu (x$(ratio "$h5_wall" "$none_wall") wall, x$(ratio "$h5_cpu" "$none_cpu") CPU)"
done
echo "timeseries.csv: $(stat -c %s "$work/csv/timeseries.csv") bytes; timeseries.h5: $(stat -c %s "$work/h5/timeseries.h5") bytes"
/usr/bin/python3 - "$work/h5/timeseries.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    eta = f["eta"]
    print(f"h5py: {len(f) - 2} series; eta {eta.shape} {eta.dtype}, chunks {eta.chunks},"
          f" {eta.compression} + shuffle {eta.shuffle}, units '{eta.attrs['units']}';"
          f" t {f['t'][0]}..{f['t'][-1]} s; {len(f['vehicles'])} vehicles")
PY
