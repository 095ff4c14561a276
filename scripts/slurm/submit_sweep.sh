#!/usr/bin/env bash
# submit_sweep.sh: spreads a sweep over a Slurm job array and queues the merge after it.
#   scripts/slurm/submit_sweep.sh SWEEP OUT SHARDS [sbatch options for the array...]
# e.g. scripts/slurm/submit_sweep.sh sweeps/theta2B_encoder.yaml /shared/theta2B 8 --cpus-per-task=2
# The array's K = SHARDS tasks run `spmtwin sweep SWEEP --shard i/K --out OUT`
# (sweep_array.sh); a job depending on the whole array (afterok) then runs
# `spmtwin merge OUT/sweep_*_of_K.csv --out OUT/merged.json` (and merged.csv). OUT must be on
# a file system every node sees. Prints the two job ids: ARRAY_ID MERGE_ID. Checks the
# sweep and that a Slurm controller answers before it creates anything. Paths reach the jobs
# as arguments (sweep_array.sh, merge_job.sh), never inside a shell string.
# Environment: SPMTWIN (default: build/apps/spmtwin of this checkout, made absolute).
set -euo pipefail
if (($# < 3)); then
  sed -n '2,11p' "$0" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
sweep=$(realpath "$1") out=$2 shards=$3
shift 3
spmtwin=$(realpath "${SPMTWIN:-$here/../../build/apps/spmtwin}")
[[ -x "$spmtwin" ]] || { echo "submit_sweep: no spmtwin at $spmtwin (build it, or set SPMTWIN)" >&2; exit 2; }
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit_sweep: SHARDS must be a positive integer, got '$shards'" >&2; exit 2; }
command -v sbatch >/dev/null || { echo "submit_sweep: sbatch not found (is this a Slurm login node?)" >&2; exit 2; }
# A controller that answers, before anything is created (sinfo says why when none does).
# sinfo can wait a long time for one that is not there (it retries the configuration's
# sources), so it gets SPMTWIN_SINFO_TIMEOUT_S (default 20 s).
sinfo_timeout_s=${SPMTWIN_SINFO_TIMEOUT_S:-20}
if ! answer=$(timeout "$sinfo_timeout_s" sinfo --noheader --format=%P 2>&1); then
  [[ -n "$answer" ]] || answer="no answer within $sinfo_timeout_s s"
  echo "submit_sweep: no Slurm cluster answers from this machine (sinfo: ${answer//$'\n'/ }); nothing was created or queued" >&2
  exit 2
fi
"$spmtwin" sweep "$sweep" --check >&2  # every point, before anything is queued
mkdir -p "$out"
out=$(realpath "$out")
array=$(sbatch --parsable --array="0-$((shards - 1))" --chdir="$out" --output="$out/slurm-%A_%a.out" "$@" \
  "$here/sweep_array.sh" "$spmtwin" "$sweep" "$out")
array=${array%%;*}
merge=$(sbatch --parsable --dependency="afterok:$array" --job-name=spmtwin-merge --chdir="$out" \
  --output="$out/slurm-merge-%j.out" "$here/merge_job.sh" "$spmtwin" "$shards")
merge=${merge%%;*}
echo "submit_sweep: array job $array ($shards tasks), merge job $merge after it; results: $out/merged.json" >&2
echo "$array $merge"
