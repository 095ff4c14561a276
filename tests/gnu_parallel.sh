#!/usr/bin/env bash
# The README's GNU parallel commands (ctest: gnu_parallel), on local jobs: a sweep and a Monte
# Carlo campaign, each spread over 4 shards by `parallel -j2 ... --shard {}/4 ::: 0 1 2 3` and
# merged, give the same tables, bit for bit, as the same study in one process.
# Usage: tests/gnu_parallel.sh SPMTWIN
set -euo pipefail
spmtwin=$(realpath "${1:?usage: gnu_parallel.sh SPMTWIN}")
src=$(cd "$(dirname "$0")/.." && pwd)
fail() { [[ -f "${work:-}/log.txt" ]] && tail -20 "$work/log.txt" >&2; echo "gnu_parallel: FAILED: $*" >&2; exit 1; }
command -v parallel >/dev/null || fail "GNU parallel is not installed: run scripts/setup.sh"
work=$(mktemp -d /tmp/spmtwin_parallel.XXXXXX)
trap 'rm -rf "$work"' EXIT
cd "$work"
sweep=$src/tests/data/sweep_small.yaml
"$spmtwin" sweep "$sweep" --out whole 2> log.txt
"$spmtwin" merge whole/sweep_0_of_1.csv --out whole.json 2>> log.txt
parallel --will-cite -j2 "$spmtwin" sweep "$sweep" --shard {}/4 --out sharded ::: 0 1 2 3 2>> log.txt
"$spmtwin" merge sharded/sweep_*_of_4.csv --out sharded.json 2>> log.txt
cmp whole.json sharded.json || fail "the sweep's merged JSON differs"
cmp whole.csv sharded.csv || fail "the sweep's merged CSV differs"
scenario=$src/tests/data/sweep_small_scenario.yaml
"$spmtwin" montecarlo "$scenario" --seeds 8 --out mc_whole 2>> log.txt
"$spmtwin" merge mc_whole/montecarlo_0_of_1.csv --out mc_whole.json 2>> log.txt
parallel --will-cite -j2 "$spmtwin" montecarlo "$scenario" --seeds 8 --shard {}/4 --out mc ::: 0 1 2 3 2>> log.txt
"$spmtwin" merge mc/montecarlo_*_of_4.csv --out mc.json 2>> log.txt
cmp mc_whole.json mc.json || fail "the Monte Carlo's merged JSON differs"
echo "gnu_parallel: passed: parallel -j2 over 4 shards = one process, bit for bit ($(parallel --will-cite --version | head -1))"
