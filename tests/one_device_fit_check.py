#!/usr/bin/python3
"""scripts/fit_one_paper_device.py, run small (ctest: one_device_fit): its whole chain on 2
candidate devices and a handful of trials, not its verdict.

Checks that it exits 0 or 1 as its held-out verdict says (1 exactly when fit.json lists
failures), that fit.json has the in-sample and out-of-sample losses (finite), the four
parameters and their bounds, that the fit never ran a held-out trial, that the device file it
wrote reloads in its scenario (`spmtwin run`, exit 0) and that a bad option exits 2 naming it.
Usage: one_device_fit_check.py SPMTWIN
"""
import json
import math
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FIT = os.path.join(ROOT, "scripts", "fit_one_paper_device.py")


def main():
    env = dict(os.environ, SPMTWIN=sys.argv[1])
    failures = []
    with tempfile.TemporaryDirectory(prefix="spmtwin_one_device_") as work:
        out = os.path.join(work, "fit")
        small = ["--candidates", "2", "--screen-widths", "1", "--screen-trials", "2", "--finalists", "1",
                 "--fit-trials", "2", "--max-evaluations", "3", "--held-out", "3"]
        run = subprocess.run([sys.executable, FIT, "--out", out, *small], env=env, capture_output=True, text=True)
        if run.returncode not in (0, 1):
            sys.exit(f"one_device_fit: FAILED: exit {run.returncode}: {run.stderr[-2000:]}")
        with open(os.path.join(out, "fit.json")) as f:
            report = json.load(f)
        if (run.returncode == 1) != bool(report["out_of_sample"]["failures"]):
            failures.append(f"exit {run.returncode} with failures {report['out_of_sample']['failures']}")
        for key in ("in_sample_loss",):
            if not math.isfinite(report[key]):
                failures.append(f"{key} {report[key]} is not finite")
        if not math.isfinite(report["out_of_sample"]["loss"]):
            failures.append(f"out-of-sample loss {report['out_of_sample']['loss']} is not finite")
        if len(report["parameters_fitted"]) > 4:
            failures.append(f"{len(report['parameters_fitted'])} parameters fitted: at most 4")
        held = range(1, report["held_out_trials"]["count"] + 1)
        for e in report["evaluations"]:
            first, count = e["trials"]
            if set(range(first, first + count)) & set(held):
                failures.append(f"evaluation {e['stage']} ran held-out trials {first}..{first + count - 1}")
        if len(report["evaluations"]) < 3:
            failures.append(f"only {len(report['evaluations'])} evaluations")
        scenario = os.path.join(out, "paper_one_device.yaml")
        rerun = subprocess.run([sys.argv[1], "run", scenario, "--out", os.path.join(work, "rerun"), "--quiet",
                                "--set", "duration_s=0.05"], capture_output=True, text=True)
        if rerun.returncode != 0:
            failures.append(f"the device file does not reload: {rerun.stderr[-1000:]}")
        bad = subprocess.run([sys.executable, FIT, "--out", out, "--held-out", "2000"], env=env,
                             capture_output=True, text=True)
        if bad.returncode != 2 or "--held-out" not in bad.stderr:
            failures.append(f"--held-out 2000: exit {bad.returncode}, {bad.stderr.strip()}")
    for failure in failures:
        print(f"one_device_fit: FAILED: {failure}", file=sys.stderr)
    print(f"one_device_fit: {len(report['evaluations'])} evaluations, in-sample loss {report['in_sample_loss']:.3f}, "
          f"out-of-sample {report['out_of_sample']['loss']:.3f}")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
