#!/usr/bin/env bash
# Results files at scale (docs/performance.md, "Results files"): a fleet's run without --out (no
# file), with --out (timeseries.csv, wide, and metrics.json) and with --out --format h5,
# interleaved round after round; each run's wall and CPU time (user + system, every thread),
# peak memory and the load average when it started; then per configuration the median over the
# rounds and its ratio to the run without, the files' sizes, and the HDF5 file read by h5py.
# Usage: scripts/bench-results.sh [build folder] [mission] [t_end] [rounds]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build}"
mission="${2:-$root/missions/scale/fleet-1000.json}"
t_end="${3:-800}"
rounds="${4:-3}"
shoal="$build/shoal"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

load() { cut -d' ' -f1 /proc/loadavg; }
timed() {   # appends "wall cpu KB load" of the command to the configuration's list
  local list="$1"
  shift
  local at
  at="$(load)"
  /usr/bin/time -f "%e %U %S %M" -o "$work/time" "$@" >/dev/null 2>"$work/err" || { cat "$work/err"; exit 1; }
  awk -v at="$at" '{printf "%.2f %.2f %d %s\n", $1, $2 + $3, $4, at}' "$work/time" | tee -a "$work/times-$list"
}
median() { sort -n | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", a/b}'; }

echo "machine: $(nproc) cores; $mission to t = $t_end s, $rounds rounds"
echo "columns: wall s, CPU s, peak KB, load at start"
for round in $(seq 1 "$rounds"); do
  rm -rf "$work/csv" "$work/h5"
  echo "round $round, no output:"; timed none "$shoal" run "$mission" --t-end "$t_end"
  echo "round $round, csv:"; timed csv "$shoal" run "$mission" --t-end "$t_end" --out "$work/csv"
  echo "round $round, h5:"; timed h5 "$shoal" run "$mission" --t-end "$t_end" --out "$work/h5" --format h5
done
none_wall="$(cut -d' ' -f1 "$work/times-none" | median)"
none_cpu="$(cut -d' ' -f2 "$work/times-none" | median)"
echo "median no output: $none_wall s wall, $none_cpu s CPU"
for c in csv h5; do
  wall="$(cut -d' ' -f1 "$work/times-$c" | median)"
  cpu="$(cut -d' ' -f2 "$work/times-$c" | median)"
  echo "median $c: $wall s wall (x$(ratio "$wall" "$none_wall")), $cpu s CPU (x$(ratio "$cpu" "$none_cpu"))"
done
echo "timeseries.csv: $(stat -c %s "$work/csv/timeseries.csv") bytes; timeseries.h5: $(stat -c %s "$work/h5/timeseries.h5") bytes"
/usr/bin/python3 - "$work/h5/timeseries.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    print(f"h5py: file attributes {sorted(f.attrs)}; mission {len(f.attrs['mission'])} characters")
    for name, d in f.items():
        attrs = {k: v for k, v in d.attrs.items() if k in ("units", "components")}
        print(f"  {name:16s} {str(d.shape):18s} {d.dtype}, chunks {d.chunks}, {d.compression}"
              f"{' + shuffle' if d.shuffle else ''} {attrs}")
    print(f"  t {f['t'][0]}..{f['t'][-1]} s; vehicles {f['vehicles'][0].decode()}..{f['vehicles'][-1].decode()}")
PY
