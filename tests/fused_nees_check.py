#!/usr/bin/python3
"""The fused covariance stays honest on the paper device (ctest: fused_nees; issue 23, item 5).

For each calibration of the paper device (none: paper_table2.yaml; redundancy; fixture), a
Monte Carlo over held-out seeds (301..330: the seeds the prior was measured on during its
development were 1..80), each seed its own device, runs of 4 s (the NEES is set by the
device's constant errors: 20 s runs give the same means within their intervals), merged by
`spmtwin merge`: the fused method's mean NEES must be in [2, 4.5] (3 when the covariance is
honest). Then, on 5 seeds, the same device with the noise alone in the covariance must read far
above it (> 100), so that the check can tell an honest covariance from one that is not.
Usage: fused_nees_check.py SPMTWIN
"""
import json
import os
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCENARIOS = ["paper_table2", "calibration_redundancy", "calibration_fixture"]
BAND = (2.0, 4.5)
FIRST_SEED, SEEDS = 301, 30


def scenario_for(name, work, covariance):
    """The scenario, 4 s long, its fkm_monitor's covariance set, written in `work`."""
    with open(os.path.join(ROOT, "sim", "scenarios", f"{name}.yaml")) as f:
        scenario = yaml.safe_load(f)
    scenario["duration_s"] = 4
    scenario["output"] = os.path.join(work, f"{name}_{covariance}")
    monitors = [c for c in scenario["controllers"] if c.get("builtin") == "fkm_monitor"]
    if len(monitors) != 1:
        sys.exit(f"fused_nees: FAILED: {name}.yaml has {len(monitors)} fkm_monitor controllers, not 1")
    monitors[0].setdefault("params", {})["fused_covariance"] = covariance
    path = os.path.join(work, f"{name}_{covariance}.yaml")
    with open(path, "w") as f:
        yaml.safe_dump(scenario, f, sort_keys=False)
    return path


def fused_nees(spmtwin, scenario, work, first_seed, seeds):
    """The merged figure {n, mean, ci95_half_width, ...} of the fused method's mean NEES."""
    out = os.path.splitext(scenario)[0] + "_montecarlo"
    merged = out + ".json"
    for args in (["montecarlo", scenario, "--seeds", str(seeds), "--first-seed", str(first_seed),
                  "--jobs", "2", "--out", out],
                 ["merge", os.path.join(out, "montecarlo_0_of_1.csv"), "--out", merged]):
        done = subprocess.run([spmtwin, *args], capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"fused_nees: FAILED: {' '.join(args[:2])}: exit {done.returncode}: "
                     f"{done.stderr.strip()[-1500:]}")
    with open(merged) as f:
        return json.load(f)["methods"]["fused"]["nees_mean"]


def main():
    spmtwin = sys.argv[1]
    failures = []
    with tempfile.TemporaryDirectory(prefix="spmtwin_fused_nees_") as work:
        for name in SCENARIOS:
            figure = fused_nees(spmtwin, scenario_for(name, work, "calibration"), work, FIRST_SEED, SEEDS)
            half = figure["ci95_half_width"]
            line = (f"{name}: mean NEES {figure['mean']:.3f} [{figure['mean'] - half:.2f}, "
                    f"{figure['mean'] + half:.2f}] over {figure['n']} devices")
            print(line)
            if figure["n"] != SEEDS:
                failures.append(f"{name}: {figure['n']} of {SEEDS} seeds have a NEES")
            if not BAND[0] <= figure["mean"] <= BAND[1]:
                failures.append(f"{line}: outside {list(BAND)}")
        noise = fused_nees(spmtwin, scenario_for("paper_table2", work, "noise"), work, FIRST_SEED, 5)
        print(f"paper_table2, the noise alone: mean NEES {noise['mean']:.1f} over {noise['n']} devices")
        if not noise["mean"] > 100.0:
            failures.append(f"the noise alone reads {noise['mean']:.1f}, not > 100: the check cannot "
                            "tell an honest covariance from one that is not")
    for failure in failures:
        print(f"fused_nees: FAILED: {failure}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
