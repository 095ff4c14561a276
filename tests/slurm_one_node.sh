#!/usr/bin/env bash
# The Slurm scripts on a real cluster (ctest: slurm_one_node): brings up a one-node cluster in
# a temporary folder (scripts/slurm/one_node_cluster.sh: munged, slurmctld and slurmd in the
# foreground, stopped by pid at the end), submits the small sweep (tests/data/sweep_small.yaml)
# as a 4-task job array with the merge as a dependent job (scripts/slurm/submit_sweep.sh),
# waits for it (at most 300 s), and checks the merged JSON and CSV equal, bit for bit, the same
# sweep run unsharded in one process. The output folder and the program's path hold a quote,
# a space and `$(...)`: they must reach the jobs as plain arguments (no file is made by the
# `$(touch ...)` in them). First, with no cluster, submit_sweep.sh must refuse before it
# creates anything. When the daemons cannot start the test fails, with why.
# Usage: tests/slurm_one_node.sh SPMTWIN
set -euo pipefail
spmtwin=$(realpath "${1:?usage: slurm_one_node.sh SPMTWIN}")
src=$(cd "$(dirname "$0")/.." && pwd)
cluster_sh=$src/scripts/slurm/one_node_cluster.sh
sweep=$src/tests/data/sweep_small.yaml
fail() { echo "slurm_one_node: FAILED: $*" >&2; exit 1; }
[[ $(id -u) == 0 ]] || fail "needs root (the one-node cluster runs its daemons as root; CI runs as root)"
for c in munged slurmctld slurmd sbatch scontrol; do
  command -v "$c" >/dev/null || fail "$c is not installed: run scripts/setup.sh (slurmctld slurmd slurm-client munge)"
done
work=$(mktemp -d /tmp/spmtwin_slurm.XXXXXX)
cluster=$work/cluster
cleanup() {
  "$cluster_sh" stop "$cluster" >/dev/null 2>&1 || echo "slurm_one_node: could not stop every daemon in $cluster" >&2
  rm -rf "$work"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# No cluster answers: refused, and nothing created.
if SLURM_CONF=$work/no_such_slurm.conf SPMTWIN_SINFO_TIMEOUT_S=10 SPMTWIN=$spmtwin "$src/scripts/slurm/submit_sweep.sh" \
  "$sweep" "$work/never" 1 2> "$work/no_cluster.log"; then
  fail "submit_sweep.sh without a cluster exited 0"
fi
grep -q "no Slurm cluster answers" "$work/no_cluster.log" || { cat "$work/no_cluster.log" >&2; fail "no clear message without a cluster"; }
[[ ! -e $work/never ]] || fail "submit_sweep.sh created its output folder with no cluster to run it"

# Paths a shell string would break or run: a quote, spaces, $(...).
odd=$work/"it's a \$(touch $work/pwned) dir"
mkdir -p "$odd"
cp "$spmtwin" "$odd/spmtwin"

# Two free ports for slurmctld and slurmd.
free_port() {
  local port
  for port in $(seq "$1" "$(($1 + 200))"); do
    (exec 3<>"/dev/tcp/127.0.0.1/$port") 2>/dev/null || { echo "$port"; return; }
  done
  fail "no free port from $1"
}
export SLURM_PROTO_CTLD_PORT=$(free_port 16817)
export SLURM_PROTO_SLURMD_PORT=$(free_port $((SLURM_PROTO_CTLD_PORT + 1)))
start=$SECONDS
"$cluster_sh" start "$cluster" 2> "$work/start.log" || { cat "$work/start.log" >&2; fail "the cluster did not start (above)"; }
eval "$("$cluster_sh" env "$cluster")"
echo "slurm_one_node: cluster up in $((SECONDS - start)) s ($(sinfo -V), ports $SLURM_PROTO_CTLD_PORT/$SLURM_PROTO_SLURMD_PORT)"

# The reference: the same sweep in one process.
"$spmtwin" sweep "$sweep" --jobs 2 --out "$work/whole" 2> "$work/whole.log" || { cat "$work/whole.log" >&2; fail "the unsharded sweep"; }
"$spmtwin" merge "$work/whole/sweep_0_of_1.csv" --out "$work/whole.json" 2>> "$work/whole.log"

read -r array merge < <(SPMTWIN=$odd/spmtwin "$src/scripts/slurm/submit_sweep.sh" "$sweep" "$odd/slurm" 4 2> "$work/submit.log") ||
  { cat "$work/submit.log" >&2; fail "submit_sweep.sh"; }
echo "slurm_one_node: submitted array $array (4 tasks) and merge $merge"
state() { scontrol show job -o "$1" 2>/dev/null | grep -o 'JobState=[A-Z_]*' | head -n1 | cut -d= -f2; }
deadline=$((SECONDS + 300))
while :; do
  s=$(state "$merge")
  [[ $s == COMPLETED ]] && break
  if [[ $s == FAILED || $s == CANCELLED || $s == TIMEOUT || $s == NODE_FAIL || $s == OUT_OF_MEMORY ]] ||
     scontrol show job -o "$merge" 2>/dev/null | grep -q 'Reason=DependencyNeverSatisfied'; then
    tail -n 20 "$odd"/slurm/slurm-*.out >&2 || true
    fail "the merge job $merge ended $s (the array's logs above)"
  fi
  ((SECONDS < deadline)) || { scontrol show job "$array" >&2 || true; fail "the jobs did not finish within 300 s"; }
  sleep 1
done
for task in 0 1 2 3; do
  [[ $(state "${array}_$task") == COMPLETED ]] || fail "array task $task ended $(state "${array}_$task")"
done
ls "$odd"/slurm/sweep_*_of_4.csv > /dev/null || fail "no shard files"
cmp "$work/whole.json" "$odd/slurm/merged.json" || fail "the merged JSON differs from the unsharded run's"
cmp "$work/whole.csv" "$odd/slurm/merged.csv" || fail "the merged CSV differs from the unsharded run's"
[[ ! -e $work/pwned ]] || fail "a path's \$(...) was run by a shell"
echo "slurm_one_node: passed: 4 array tasks + a dependent merge = the unsharded sweep, bit for bit ($((SECONDS - start)) s)"
