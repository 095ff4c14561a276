#!/usr/bin/python3
"""Table 2 predicted: where the paper's six figures fall in a population of devices as built.

Runs sim/scenarios/paper_population.yaml (every error source a distribution whose width comes
from a datasheet or a standard; nothing fitted to Table 2) over DEVICES seeds, each another
device and another trial (`spmtwin montecarlo`), and reports, per method, the per-device
distribution of |phi's mean| and of phi's std (deg), the paper's value's percentile in each,
whether it lies in the central 90 % band, and the probability of the paper's ordering (serial
the largest mean and std, classic within 0.03 deg of improved in signed mean and in std), with
its 95 % interval. Then each error source removed in turn (its width set to 0), the same over
SOURCE_DEVICES seeds: which sources decide the ordering.

Writes to OUT: population.json (everything), population.csv (one row per device and method),
README.md (the tables), population.png (each figure's distribution, the paper's value
marked) and the variant scenarios it ran (variants/). Exit 0 when every run succeeded, 1 when
some failed (population.json says how many; their rows are left out, never read as 0), 2 on
a bad option or a scenario spmtwin refuses (its message passed on).
Usage: paper_population.py --out OUT [--devices 400] [--source-devices 200] [--sources a,b]
  (SPMTWIN=... picks the binary; default build/apps/spmtwin)
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SPMTWIN = os.environ.get("SPMTWIN", os.path.join(ROOT, "build", "apps", "spmtwin"))
SCENARIO = os.path.join(ROOT, "sim", "scenarios", "paper_population.yaml")
PAPER = {"classic": (0.182, 0.193), "improved": (0.178, 0.196), "serial": (0.276, 0.229)}  # Table 2, deg
METHODS = list(PAPER)
DEG = 180.0 / math.pi


def _zero(path):
    """A source removed: the keys at `path` (dotted) set to 0."""
    def edit(scenario):
        node = scenario
        *parents, last = path.split(".")
        for key in parents:
            node = node[key]
        node[last] = 0
    return edit


# Each error source and the keys that give it.
SOURCES = {
    "link_angles": [_zero("device.tolerances.link_angle_std_deg")],
    "axis_offsets_and_lengths": [_zero("device.tolerances.axis_offset_std_m"),
                                 _zero("device.tolerances.leg_A_length_std_m")],
    "residual_offsets": [_zero("sensors.base.residual_offset_std_deg"),
                         _zero("sensors.passive.residual_offset_std_deg")],
    "fixture": [_zero("calibration.fixture_error_std_deg")],
    "base_harmonic": [_zero("sensors.base.harmonic_deg")],
    "base_play": [_zero("sensors.base.backlash_deg")],
    "passive_harmonic": [_zero("sensors.passive.harmonic_deg")],
    "passive_play": [_zero("sensors.passive.backlash_deg")],
}


def refuse(message):
    print(f"paper_population: {message}", file=sys.stderr)
    sys.exit(2)


def run_population(scenario_path, devices, work, jobs):
    """Per device (seed), per method, (signed phi mean, phi std) in deg; the failed runs."""
    out = os.path.join(work, "mc")
    run = subprocess.run([SPMTWIN, "montecarlo", scenario_path, "--seeds", str(devices), "--jobs", str(jobs),
                          "--out", out, "--overwrite"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if run.returncode == 2:
        refuse(run.stderr.strip())
    rows, failed = {}, []
    shards = sorted(f for f in os.listdir(out) if f.startswith("montecarlo_") and f.endswith(".csv"))
    if not shards:
        raise RuntimeError(f"spmtwin montecarlo wrote no table (exit {run.returncode}): {run.stderr.strip()}")
    for shard in shards:
        with open(os.path.join(out, shard)) as f:
            for row in csv.DictReader(f):
                if row["method"] not in PAPER:
                    continue
                if row["status"] != "ok":
                    failed.append({"seed": int(row["seed"]), "method": row["method"], "status": row["status"]})
                    continue
                rows.setdefault(int(row["seed"]), {})[row["method"]] = (
                    float(row["phi_mean_rad"]) * DEG, float(row["phi_std_rad"]) * DEG)
    complete = {seed: r for seed, r in rows.items() if len(r) == len(METHODS)}
    return complete, failed


def quantile(sorted_values, q):
    position = q * (len(sorted_values) - 1)
    low = math.floor(position)
    high = min(low + 1, len(sorted_values) - 1)
    return sorted_values[low] + (sorted_values[high] - sorted_values[low]) * (position - low)


def wilson(successes, n):
    """The 95 % Wilson interval of a proportion."""
    if n == 0:
        return [0.0, 1.0]
    z, p = 1.96, successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return [max(0.0, centre - half), min(1.0, centre + half)]


def ordering(device):
    """The paper's ordering on one device: serial the largest |mean| and std; classic within
    0.03 deg of improved, signed mean and std."""
    mean = {m: abs(device[m][0]) for m in METHODS}
    std = {m: device[m][1] for m in METHODS}
    serial_largest = all(mean["serial"] > mean[m] and std["serial"] > std[m] for m in ("classic", "improved"))
    close = (abs(device["classic"][0] - device["improved"][0]) <= 0.03
             and abs(device["classic"][1] - device["improved"][1]) <= 0.03)
    return serial_largest, close


def summarise(devices):
    """The figures' distributions, the paper's percentiles and the ordering's probability."""
    n = len(devices)
    figures = {}
    for m in METHODS:
        for i, label in ((0, "mean"), (1, "std")):
            values = sorted(abs(d[m][i]) if i == 0 else d[m][i] for d in devices.values())
            paper = PAPER[m][i]
            percentile = 100.0 * sum(v < paper for v in values) / n if n else float("nan")
            figures[f"{m}.{label}"] = {
                "paper_deg": paper, "percentile_of_paper": percentile,
                "inside_central_90": bool(5.0 <= percentile <= 95.0),
                "quantiles_deg": {f"p{int(q * 100):02d}": quantile(values, q) for q in (0.05, 0.25, 0.5, 0.75, 0.95)}
                if n else {}}
    verdicts = [ordering(d) for d in devices.values()]
    count = {"serial_largest": sum(a for a, _ in verdicts), "classic_close_to_improved": sum(b for _, b in verdicts),
             "both": sum(a and b for a, b in verdicts)}
    return {"devices": n, "figures": figures,
            "ordering": {k: {"probability": v / n if n else float("nan"), "ci95": wilson(v, n)} for k, v in count.items()}}


def variant(text, edits, path):
    scenario = yaml.safe_load(text)
    for edit in edits:
        edit(scenario)
    scenario["name"] = os.path.splitext(os.path.basename(path))[0]
    with open(path, "w") as f:
        f.write("# scripts/paper_population.py: sim/scenarios/paper_population.yaml with one source removed\n")
        yaml.safe_dump(scenario, f, sort_keys=False)


def plot(devices, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    for j, m in enumerate(METHODS):
        for i, label in ((0, "|mean of phi|"), (1, "std of phi")):
            values = [abs(d[m][i]) if i == 0 else d[m][i] for d in devices.values()]
            ax = axes[i][j]
            ax.hist(values, bins=40, color="#7a9cc6")
            ax.axvline(PAPER[m][i], color="#c0392b", lw=2, label=f"paper {PAPER[m][i]}")
            ax.set_title(f"{m}: {label} (deg)", fontsize=10)
            ax.legend(fontsize=8)
    figure.suptitle(f"Table 2 predicted: {len(devices)} devices as the parts allow (paper_population.yaml)")
    figure.tight_layout()
    figure.savefig(path + ".tmp.png", dpi=110)
    os.replace(path + ".tmp.png", path)


def readme(report):
    lines = ["# Table 2 predicted (scripts/paper_population.py)\n",
             f"{report['population']['devices']} devices of `sim/scenarios/paper_population.yaml`, each its own "
             f"device and trial; {report['machine']}; {report['wall_s']['population']:.0f} s.\n",
             "| figure (deg) | paper | p05 | p25 | median | p75 | p95 | paper's percentile | in the central 90 % |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for name, f in report["population"]["figures"].items():
        q = f["quantiles_deg"]
        lines.append(f"| {name} | {f['paper_deg']} | " + " | ".join(f"{q[k]:.3f}" for k in ("p05", "p25", "p50", "p75", "p95"))
                     + f" | {f['percentile_of_paper']:.1f} | {'yes' if f['inside_central_90'] else 'no'} |")
    lines += ["", "| sources | devices | P(serial largest) | P(classic within 0.03 of improved) | P(the paper's ordering) |",
              "| --- | --- | --- | --- | --- |"]
    for name, s in [("all", report["population"])] + [(f"without {k}", v) for k, v in report["sources_removed"].items()]:
        o = s["ordering"]
        lines.append(f"| {name} | {s['devices']} | " + " | ".join(
            f"{o[k]['probability']:.3f} [{o[k]['ci95'][0]:.3f}, {o[k]['ci95'][1]:.3f}]"
            for k in ("serial_largest", "classic_close_to_improved", "both")) + " |")
    return "\n".join(lines) + "\n"


def machine():
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        model = "unknown processor"
    return f"{model}, {os.cpu_count()} cores"


def write(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--scenario", default=SCENARIO)
    parser.add_argument("--devices", type=int, default=400)
    parser.add_argument("--source-devices", type=int, default=200, help="devices per source removed")
    parser.add_argument("--sources", default=",".join(SOURCES), help=f"comma-separated, of {', '.join(SOURCES)}; '' for none")
    parser.add_argument("--jobs", type=int, default=os.cpu_count())
    args = parser.parse_args()
    sources = [s for s in args.sources.split(",") if s]
    for s in sources:
        if s not in SOURCES:
            refuse(f"--sources: no source '{s}' (the sources: {', '.join(SOURCES)})")
    if args.devices < 2 or args.source_devices < 2 or args.jobs < 1:
        refuse("--devices and --source-devices must be >= 2, --jobs >= 1")
    if not os.access(SPMTWIN, os.X_OK):
        refuse(f"{SPMTWIN} is missing: build first (or set SPMTWIN)")
    os.makedirs(os.path.join(args.out, "variants"), exist_ok=True)
    status = os.path.join(args.out, "population.json")
    if os.path.exists(status):
        os.remove(status)  # no stale result beside a run that fails
    with open(args.scenario) as f:
        text = f.read()
    report = {"scenario": os.path.relpath(args.scenario, ROOT), "paper_deg": PAPER, "machine": machine(),
              "wall_s": {}, "failed_runs": {}, "sources_removed": {}}
    with tempfile.TemporaryDirectory(prefix="spmtwin_population_") as work:
        started = time.time()
        devices, failed = run_population(args.scenario, args.devices, work, args.jobs)
        report["wall_s"]["population"] = time.time() - started
        report["failed_runs"]["population"] = failed
        report["population"] = summarise(devices)
        print(f"paper_population: {len(devices)} devices in {report['wall_s']['population']:.0f} s", file=sys.stderr)
        with open(os.path.join(args.out, "population.csv.tmp"), "w", newline="") as f:
            table = csv.writer(f)
            table.writerow(["seed", "method", "phi_mean_deg", "phi_std_deg"])
            for seed in sorted(devices):
                for m in METHODS:
                    table.writerow([seed, m, repr(devices[seed][m][0]), repr(devices[seed][m][1])])
        os.replace(os.path.join(args.out, "population.csv.tmp"), os.path.join(args.out, "population.csv"))
        plot(devices, os.path.join(args.out, "population.png"))
        for source in sources:
            path = os.path.join(args.out, "variants", f"without_{source}.yaml")
            variant(text, SOURCES[source], path)
            started = time.time()
            removed, failed = run_population(path, args.source_devices, work, args.jobs)
            report["wall_s"][f"without_{source}"] = time.time() - started
            report["failed_runs"][f"without_{source}"] = failed
            report["sources_removed"][source] = summarise(removed)
            both = report["sources_removed"][source]["ordering"]["both"]["probability"]
            print(f"paper_population: without {source}: P(ordering) {both:.3f} "
                  f"({report['wall_s'][f'without_{source}']:.0f} s)", file=sys.stderr)
    failures = sum(len(v) for v in report["failed_runs"].values())
    report["status"] = "ok" if failures == 0 else f"{failures} runs failed (left out)"
    write(os.path.join(args.out, "README.md"), readme(report))
    write(status, json.dumps(report, indent=1) + "\n")
    print(f"paper_population: wrote {args.out} ({report['status']})", file=sys.stderr)
    sys.exit(0 if failures == 0 else 1)


if __name__ == "__main__":
    main()
