#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (clang-14, ASan + UBSan, build-fuzz/) and runs each for a
# bounded time from its seed corpus (fuzz/make_seeds.py) with the generated dictionary
# (fuzz/make_dictionary.cpp). A finding stops its target; the input is left in
# build-fuzz/findings/<target>/ and the script fails. docs/reliability.md has the figures.
#   scripts/fuzz.sh [-t SECONDS] [-r RUNS] [-p] [TARGET...]
#     -t  seconds per target (default 30; FUZZ_TIME)    -r  stop each after RUNS executions
#     -p  run all the targets at the same time (the long runs); without it, as many at once as
#         there are cores (each target has a core to itself for its time, as one after the other)
#     TARGET: mission patch api console expression recording (default: all)
# The corpus each run grows is kept in build-fuzz/corpus/<target>/ and seeds the next run.
# An input that runs longer than FUZZ_TIMEOUT seconds (default 60, wall clock) is a finding;
# raise it for runs that are niced on a busy machine.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
seconds="${FUZZ_TIME:-30}"
runs=""
parallel=0
while getopts "t:r:p" opt; do
  case "$opt" in
    t) seconds="$OPTARG" ;;
    r) runs="$OPTARG" ;;
    p) parallel=1 ;;
    *) echo "usage: scripts/fuzz.sh [-t SECONDS] [-r RUNS] [-p] [TARGET...]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
all=(mission patch api console expression recording)
targets=("${@:-${all[@]}}")
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "scripts/fuzz.sh: unknown target '$t'; one of ${all[*]}" >&2; exit 2; }
done

build="$root/build-fuzz"
bash "$root/scripts/fuzz-tree.sh" shoal_fuzzers

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=0:allocator_may_return_null=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
shopt -s globstar nullglob
"$build/fuzz/fuzz_make_dictionary" "$root"/missions/**/*.json > "$build/shoal.dict"
rm -rf "$build/seeds"
python3 "$root/fuzz/make_seeds.py" "$root" "$build/seeds"
"$build/fuzz/fuzz_make_recordings" "$build/seeds/recording"

# The longest input each target takes: a mission with a few hundred followers, a session of
# requests, a batch of about a hundred events, an expression of a line, a few seconds' recording.
declare -A max_len=([mission]=16384 [patch]=8192 [api]=16384 [console]=8192 [expression]=512
                    [recording]=65536)

# Runs one target; its log and summary line go to $FUZZ_LOGS (default build-fuzz/logs).
logs="${FUZZ_LOGS:-$build/logs}"
mkdir -p "$logs"
fuzz_target() {
  local t="$1" corpus="$build/corpus/$1" findings="$build/findings/$1" log="$logs/fuzz-$1.log"
  mkdir -p "$corpus" "$findings"
  # -entropic_scale_per_exec_time: inputs that take long (a 10 000-follower mission) are picked
  # for mutation less often, so that the fast ones get most of the time.
  local args=(-dict="$build/shoal.dict" -max_len="${max_len[$t]}" -timeout="${FUZZ_TIMEOUT:-60}" -rss_limit_mb=4096
              -entropic_scale_per_exec_time=1
              -max_total_time="$seconds" -print_final_stats=1 -artifact_prefix="$findings/")
  [ -n "$runs" ] && args+=(-runs="$runs")
  echo "fuzz $t: ${seconds} s" >&2
  local rc=0
  "$build/fuzz/fuzz_$t" "${args[@]}" "$corpus" "$build/seeds/$t" >"$log" 2>&1 || rc=$?
  local execs line cov ft corp
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  line=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.* cov: \([0-9]*\).*/\1/p' <<<"$line")
  ft=$(sed -n 's/.* ft: \([0-9]*\).*/\1/p' <<<"$line")
  corp=$(sed -n 's/.* corp: \([0-9]*\).*/\1/p' <<<"$line")
  printf '%-11s execs %-10s cov %-6s ft %-6s corpus %-6s %s\n' "$t" "${execs:-?}" "${cov:-?}" \
    "${ft:-?}" "${corp:-?}" "$([ "$rc" -eq 0 ] && echo ok || echo "FINDING (exit $rc)")" \
    > "$logs/fuzz-$t.summary"
  if [ "$rc" -ne 0 ]; then
    echo "fuzz $t found something (exit $rc); input in $findings/, log $log:" >&2
    grep -E 'ERROR|finding|SUMMARY|runtime error|Test unit written' "$log" | head -20 >&2 || true
  fi
  return "$rc"
}

status=0
at_once=$(nproc)
[ "$parallel" -eq 1 ] && at_once=${#targets[@]}
running=0
for t in "${targets[@]}"; do
  if [ "$running" -ge "$at_once" ]; then
    wait -n || status=1
    running=$((running - 1))
  fi
  fuzz_target "$t" &
  running=$((running + 1))
done
while [ "$running" -gt 0 ]; do
  wait -n || status=1
  running=$((running - 1))
done
for t in "${targets[@]}"; do cat "$logs/fuzz-$t.summary"; done
exit "$status"
