#!/usr/bin/python3
"""scripts/verdict_over_operators.py on a small sweep (ctest: verdict_over_operators).

The palpation with the wave layer, tissue 500 N/m, no delay, for the relaxed and the tense
operator (sweeps/haptic_operator_sweep.yaml's cell): the table's verdicts are the runs', the
cell's is every operator's; on a made-up sweep (one cell stable for both operators, one for one
only) 1 of 2 cells hold; a sweep without the operator key, and one with a single operator, are
refused with exit 2.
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
            with open(merged) as f:
                points = json.load(f)["points"]
            for point in points:  # each operator's verdict is its run's
                operator = point["keys"]["hand.operator"]
                run_stable = point["figures"]["teleop.stability.stable"]["mean"] == 1.0
                if cells[0]["by_operator"][operator]["stable"] != run_stable:
                    failures.append(f"{operator}: the table's verdict is not its run's")
            every = all(r["stable"] for r in cells[0]["by_operator"].values())
            if cells[0]["stable_for_every_operator"] != every:
                failures.append("the cell's verdict is not every operator's")
        # The logic on a sweep made up: one cell stable for both operators, one for one only.
        def point(n, operator, k, stable):
            figures = {name: {"n": 1, "mean": value} for name, value in [
                ("teleop.stability.stable", 1.0 if stable else 0.0),
                ("teleop.stability.oscillation_percent", 1.0), ("hand_port.work_J", 0.01),
                ("hand_port.received_max_J", 0.0)]}
            return {"point": n, "keys": {"hand.operator": operator, "tissue.stiffness_N_per_m": k},
                    "runs": 1, "runs_not_ok": 0, "figures": figures}
        made_up = {"sweep": "made_up", "keys": ["hand.operator", "tissue.stiffness_N_per_m"],
                   "points": [point(0, "relaxed", "500", True), point(1, "tense", "500", True),
                              point(2, "relaxed", "2000", False), point(3, "tense", "2000", True)]}
        made_up_path = os.path.join(work, "made_up.json")
        with open(made_up_path, "w") as f:
            json.dump(made_up, f)
        done = subprocess.run([sys.executable, SCRIPT, made_up_path, os.path.join(work, "made_up_verdict")],
                              capture_output=True, text=True)
        verdicts = {}
        if done.returncode == 0:
            with open(os.path.join(work, "made_up_verdict.json")) as f:
                verdicts = {c["keys"]["tissue.stiffness_N_per_m"]: c["stable_for_every_operator"]
                            for c in json.load(f)["cells"]}
        if verdicts != {"500": True, "2000": False} or "1 of 2 cells" not in done.stdout:
            failures.append(f"made-up sweep: exit {done.returncode}, {verdicts}, {done.stdout.strip()}")
        with open(out + ".md") as f:
            if "of 1 cells stable for every operator" not in f.read():
                failures.append("the table does not say how many of its 1 cell hold")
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
            done = subprocess.run([sys.executable, SCRIPT, bad_path, os.path.join(work, "bad_verdict")],
                                  capture_output=True, text=True)
            if done.returncode != 2 or expected not in done.stderr:
                failures.append(f"{label}: exit {done.returncode}, {done.stderr.strip()[-300:]}")
    for failure in failures:
        print(f"verdict_over_operators: FAILED: {failure}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
