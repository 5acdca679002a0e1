#!/usr/bin/env bash
# The sweep's determinism and resume contract, on the real binary: the same spec run
# with --jobs 1, --jobs 2, as shards 0/3 1/3 2/3 (run by GNU parallel, as docs/sweeps.md's
# one-liner does) merged, under `mpirun -np 2 --mpi`, and killed with SIGKILL after three
# committed runs then resumed (with a torn journal line added), must all give byte-identical
# runs.csv; `--only INDEX` must give that index's row; a non-empty --out is refused unchanged.
#   usage: sweep-determinism.sh SHOAL SPEC
set -euo pipefail
shoal="$1"
spec="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
q=(--no-report)

"$shoal" sweep "$spec" --out "$tmp/jobs1" --jobs 1 "${q[@]}" 2>"$tmp/jobs1.log"
"$shoal" sweep "$spec" --out "$tmp/jobs2" --jobs 2 2>"$tmp/jobs2.log"    # with report.md and figures

parallel --halt now,fail=1 "$shoal" sweep "$spec" --out "$tmp/shard-{}" --shard {}/3 --jobs 1 "${q[@]}" ::: 0 1 2 \
  2>"$tmp/parallel.log"
"$shoal" sweep merge "$tmp/shard-0" "$tmp/shard-1" "$tmp/shard-2" --out "$tmp/merged" "${q[@]}"

mpirun --allow-run-as-root --oversubscribe -np 2 "$shoal" sweep "$spec" --out "$tmp/mpi" --mpi "${q[@]}" \
  2>"$tmp/mpi.log"

status=0
SHOAL_SWEEP_KILL_AFTER=3 "$shoal" sweep "$spec" --out "$tmp/killed" --jobs 2 "${q[@]}" 2>/dev/null || status=$?
[ "$status" -eq 137 ] || { echo "expected the sweep to be killed (137), got $status"; exit 1; }
[ ! -e "$tmp/killed/runs.csv" ] || { echo "the killed sweep wrote runs.csv"; exit 1; }
committed=$(cat "$tmp"/killed/journal/*.log | wc -l)
printf '7,finished,torn' >>"$tmp/killed/journal/main.0.log"    # a line cut by the kill
"$shoal" sweep "$spec" --out "$tmp/killed" --resume --jobs 2 "${q[@]}" 2>"$tmp/resume.log" >"$tmp/resume.out"
grep -q "run now" "$tmp/resume.out"
echo "resume: $committed runs were committed before the kill; the rest ran after --resume"

for d in jobs2 merged mpi killed; do
  cmp "$tmp/jobs1/runs.csv" "$tmp/$d/runs.csv" || { echo "runs.csv of $d differs from --jobs 1"; exit 1; }
done
echo "runs.csv identical for --jobs 1, --jobs 2, shards 0/3 1/3 2/3 merged, mpirun -np 2, kill -9 + --resume:"
sha256sum "$tmp"/{jobs1,jobs2,merged,mpi,killed}/runs.csv | sed "s|$tmp/||"

for f in report.md figures/success_by_axis.png figures/stability_map.png figures/distributions.png; do
  [ -s "$tmp/jobs2/$f" ] || { echo "the report lacks $f"; exit 1; }
done

status=0
"$shoal" sweep "$spec" --out "$tmp/only" --only 5 >/dev/null || status=$?
[ "$status" -eq 0 ] || [ "$status" -eq 3 ] || { echo "--only failed with $status"; exit 1; }
diff <(sed -n 2p "$tmp/only/point-5/row.csv") <(grep '^5,' "$tmp/jobs1/runs.csv")
[ -s "$tmp/only/point-5/mission.json" ] && "$shoal" validate "$tmp/only/point-5/mission.json" >/dev/null

before=$(sha256sum "$tmp/jobs1/runs.csv")
status=0
"$shoal" sweep "$spec" --out "$tmp/jobs1" "${q[@]}" 2>"$tmp/refused.log" || status=$?
[ "$status" -eq 2 ] && grep -q "not empty" "$tmp/refused.log" || { echo "a non-empty --out was not refused"; exit 1; }
[ "$before" = "$(sha256sum "$tmp/jobs1/runs.csv")" ]

status=0
"$shoal" sweep merge "$tmp/shard-0" "$tmp/shard-1" --out "$tmp/partial" "${q[@]}" 2>"$tmp/partial.log" || status=$?
[ "$status" -eq 2 ] && grep -q "is in none of the folders" "$tmp/partial.log" || { echo "a partial merge was not refused"; exit 1; }
echo "sweep determinism: ok"
