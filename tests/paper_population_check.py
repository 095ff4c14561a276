#!/usr/bin/python3
"""scripts/paper_population.py, run small (ctest: paper_population): its chain, not its verdict.

On 8 devices and one source removed (4 devices): exit 0; population.json has the six figures,
each with the paper's percentile in [0, 100] and ordered quantiles, and ordering probabilities
inside their 95 % intervals; population.csv has a row per device and method; population.png is
a PNG; the variant scenario differs from the population's in the removed source's key alone.
Bad input exits 2 naming what was wrong: a negative width (spmtwin's message, the key named),
an unknown source. Usage: paper_population_check.py SPMTWIN
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "paper_population.py")
SCENARIO = os.path.join(ROOT, "sim", "scenarios", "paper_population.yaml")


def run(args, env):
    return subprocess.run([sys.executable, SCRIPT, *args], env=env, capture_output=True, text=True)


def main():
    env = dict(os.environ, SPMTWIN=sys.argv[1])
    failures = []
    with tempfile.TemporaryDirectory(prefix="spmtwin_population_check_") as work:
        out = os.path.join(work, "population")
        done = run(["--out", out, "--devices", "8", "--source-devices", "4", "--sources", "fixture"], env)
        if done.returncode != 0:
            sys.exit(f"paper_population: FAILED: exit {done.returncode}: {done.stderr[-2000:]}")
        with open(os.path.join(out, "population.json")) as f:
            report = json.load(f)
        figures = report["population"]["figures"]
        if len(figures) != 6:
            failures.append(f"{len(figures)} figures, not 6")
        for name, figure in figures.items():
            if not 0.0 <= figure["percentile_of_paper"] <= 100.0:
                failures.append(f"{name}: percentile {figure['percentile_of_paper']}")
            q = [figure["quantiles_deg"][k] for k in ("p05", "p25", "p50", "p75", "p95")]
            if q != sorted(q) or q[0] < 0:
                failures.append(f"{name}: quantiles {q}")
        for label, summary in [("all", report["population"]), ("without fixture", report["sources_removed"]["fixture"])]:
            for key, o in summary["ordering"].items():
                if not o["ci95"][0] <= o["probability"] <= o["ci95"][1]:
                    failures.append(f"{label} {key}: {o['probability']} outside {o['ci95']}")
        with open(os.path.join(out, "population.csv")) as f:
            rows = list(csv.DictReader(f))
        if len(rows) != 8 * 3:
            failures.append(f"population.csv has {len(rows)} rows, not 24")
        with open(os.path.join(out, "population.png"), "rb") as f:
            if f.read(8) != b"\x89PNG\r\n\x1a\n":
                failures.append("population.png is not a PNG")
        with open(SCENARIO) as f:
            base = yaml.safe_load(f)
        with open(os.path.join(out, "variants", "without_fixture.yaml")) as f:
            removed = yaml.safe_load(f)
        if removed["calibration"]["fixture_error_std_deg"] != 0:
            failures.append("the fixture variant keeps its fixture error")
        removed["calibration"]["fixture_error_std_deg"] = base["calibration"]["fixture_error_std_deg"]
        removed["name"] = base["name"]
        if removed != base:
            failures.append("the fixture variant differs from the population in more than its fixture")
        negative = os.path.join(work, "negative.yaml")
        with open(SCENARIO) as f, open(negative, "w") as g:
            g.write(f.read().replace("fixture_error_std_deg: 0.1 ", "fixture_error_std_deg: -0.1 "))
        bad = run(["--out", os.path.join(work, "bad"), "--scenario", negative, "--devices", "2", "--sources", ""], env)
        if bad.returncode != 2 or "calibration.fixture_error_std_deg" not in bad.stderr:
            failures.append(f"a negative fixture width: exit {bad.returncode}, {bad.stderr.strip()[-300:]}")
        bad = run(["--out", os.path.join(work, "bad"), "--sources", "gravity"], env)
        if bad.returncode != 2 or "gravity" not in bad.stderr:
            failures.append(f"an unknown source: exit {bad.returncode}, {bad.stderr.strip()[-300:]}")
    for failure in failures:
        print(f"paper_population: FAILED: {failure}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
