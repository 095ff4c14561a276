#!/usr/bin/python3
"""scripts/verdict_over_operators.py on a small sweep (ctest: verdict_over_operators).

The palpation with the wave layer, tissue 500 N/m, no delay, for the relaxed and the tense
operator (sweeps/haptic_operator_sweep.yaml's cell): the tense hand holds it stable and the
relaxed one does not, so the cell is not stable for every operator; a sweep without the
operator key, and one with a single operator, are refused with exit 2.
Usage: verdict_over_operators_check.py SPMTWIN
"""
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "verdict_over_operators.py")
SWEEP = """name: operator_check
scenario: {root}/sim/scenarios/haptic_palpation.yaml
seeds: 1
set:
  snapshots.times_s: []
  controllers[1].params.passivity: {{method: wave}}
grid:
  hand.operator: [relaxed, tense]
  tissue.stiffness_N_per_m: [500]
"""


def main():
    spmtwin = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory(prefix="spmtwin_operator_check_") as work:
        sweep = os.path.join(work, "sweep.yaml")
        with open(sweep, "w") as f:
            f.write(SWEEP.format(root=ROOT))
        merged = os.path.join(work, "merged.json")
        for args in (["sweep", sweep, "--jobs", "2", "--out", os.path.join(work, "runs")],
                     ["merge", os.path.join(work, "runs", "sweep_0_of_1.csv"), "--out", merged]):
            done = subprocess.run([spmtwin, *args], capture_output=True, text=True)
            if done.returncode != 0:
                sys.exit(f"verdict_over_operators: FAILED: {args[0]}: exit {done.returncode}: "
                         f"{done.stderr.strip()[-1500:]}")
        out = os.path.join(work, "verdict")
        done = subprocess.run([sys.executable, SCRIPT, merged, out], capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"verdict_over_operators: FAILED: exit {done.returncode}: {done.stderr}")
        with open(out + ".json") as f:
            report = json.load(f)
        cells = report["cells"]
        if len(cells) != 1 or report["operators"] != ["relaxed", "tense"]:
            failures.append(f"{len(cells)} cells, operators {report['operators']}")
        else:
            by = cells[0]["by_operator"]
            if not by["tense"]["stable"] or by["relaxed"]["stable"]:
                failures.append(f"tense stable {by['tense']['stable']}, relaxed stable "
                                f"{by['relaxed']['stable']}: not the sweep's verdicts")
            if cells[0]["stable_for_every_operator"]:
                failures.append("a cell one operator makes oscillate is called stable")
        with open(out + ".md") as f:
            if "0 of 1 cells stable for every operator" not in f.read():
                failures.append("the table does not say 0 of 1 cells")
        with open(merged) as f:
            sweep_json = json.load(f)
        for label, edit, expected in [
                ("no operator key", lambda s: s["keys"].remove("hand.operator"), "no 'hand.operator'"),
                ("one operator", lambda s: s["points"].pop(), "only one operator")]:
            bad = json.loads(json.dumps(sweep_json))
            edit(bad)
            bad_path = os.path.join(work, "bad.json")
            with open(bad_path, "w") as f:
                json.dump(bad, f)
            done = subprocess.run([sys.executable, SCRIPT, bad_path, os.path.join(work, "bad")],
                                  capture_output=True, text=True)
            if done.returncode != 2 or expected not in done.stderr:
                failures.append(f"{label}: exit {done.returncode}, {done.stderr.strip()[-300:]}")
    for failure in failures:
        print(f"verdict_over_operators: FAILED: {failure}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
