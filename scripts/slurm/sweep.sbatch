#!/usr/bin/env bash
# A shoal sweep on Slurm: an array job with one shard per task, then a merge step that starts
# when every shard has finished (docs/sweeps.md). Each shard writes a self-contained, idempotent
# folder, so a failed or pre-empted task is simply resubmitted: --resume completes what it began.
#
#   SPEC=missions/sweeps/robustness.json OUT=$SCRATCH/robustness SHARDS=16 \
#     sbatch --array=0-15 scripts/slurm/sweep.sbatch
#
# The script submits the merge itself (afterok on the whole array) from task 0.
#SBATCH --job-name=shoal-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=02:00:00
#SBATCH --output=shoal-sweep-%A_%a.log
set -euo pipefail

: "${SPEC:?set SPEC to the sweep spec}"
: "${OUT:?set OUT to the output folder}"
SHARDS="${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?run as an array job or set SHARDS}}"
SHOAL="${SHOAL:-build/shoal}"
task="${SLURM_ARRAY_TASK_ID:?run as an array job: sbatch --array=0-$((SHARDS - 1))}"
shard_dir="$OUT/shard-$task"

if [ -e "$shard_dir/sweep.json" ]; then resume=(--resume); else resume=(); fi
"$SHOAL" sweep "$SPEC" --out "$shard_dir" --shard "$task/$SHARDS" --jobs "${SLURM_CPUS_PER_TASK:-1}" \
  --no-report "${resume[@]}"

if [ "$task" = 0 ] && [ -z "${SHOAL_MERGE_SUBMITTED:-}" ]; then
  dirs=()
  for ((k = 0; k < SHARDS; ++k)); do dirs+=("$OUT/shard-$k"); done
  sbatch --dependency=afterok:"$SLURM_ARRAY_JOB_ID" --job-name=shoal-sweep-merge \
    --output="shoal-sweep-merge-%j.log" --wrap="$SHOAL sweep merge ${dirs[*]} --out $OUT/merged"
fi
