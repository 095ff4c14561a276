#!/usr/bin/env bash
# sweep_array.sh: one task of a Slurm job array running a sweep's shard: task i of an array
# of K runs `spmtwin sweep SWEEP --shard i/K --out OUT`, with --jobs the task's CPUs.
# Submitted by submit_sweep.sh (which also queues the merge); by hand:
#   sbatch --array=0-7 --cpus-per-task=2 scripts/slurm/sweep_array.sh SPMTWIN SWEEP OUT
# A task that is run again (requeued, or resubmitted) goes on with --resume: its finished
# runs are not redone.
#SBATCH --job-name=spmtwin-sweep
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
if (($# != 3)); then
  echo "usage: sbatch --array=0-(K-1) sweep_array.sh SPMTWIN SWEEP OUT" >&2
  exit 2
fi
spmtwin=$1 sweep=$2 out=$3
: "${SLURM_ARRAY_TASK_ID:?not a job-array task (submit with sbatch --array=0-(K-1))}"
: "${SLURM_ARRAY_TASK_COUNT:?not a job-array task}"
shard="$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT"
jobs=${SLURM_CPUS_PER_TASK:-1}
resume=()
[[ -f "$out/sweep_${SLURM_ARRAY_TASK_ID}_of_${SLURM_ARRAY_TASK_COUNT}.csv" ]] && resume=(--resume)
echo "sweep_array: task $shard on $(hostname), $jobs job(s): $spmtwin sweep $sweep --shard $shard --out $out ${resume[*]}"
exec "$spmtwin" sweep "$sweep" --shard "$shard" --jobs "$jobs" --out "$out" "${resume[@]}"
