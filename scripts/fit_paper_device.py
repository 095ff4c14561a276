#!/usr/bin/python3
"""Chooses the paper_device preset's free parameters by a fit to the paper's Table 2.

Each evaluation is a 20-seed Monte Carlo of the pinned self-rotation experiment on a
device with the candidate parameters (`spmtwin montecarlo`, then `spmtwin merge`); the fit
(Nelder-Mead, scipy, bounded to each parameter's physical range) minimises the squared
relative misses of the six figures (mean over seeds of |phi mean| and of phi std, per
method) with penalties when serial is not the largest or classic is more than 0.03 deg
from improved. Deterministic: the same spmtwin gives the same evaluations and the same fit.

Writes sim/scenarios/paper_table2.yaml (from the template below, the fitted values in it),
the calibration scenarios (the same with a bench procedure: calibration_redundancy.yaml,
calibration_fixture.yaml) and sim/scenarios/data/paper_device_fit.json (every evaluation,
the result, the machine). Takes ~15-25 minutes on 2 cores.
Usage: scripts/fit_paper_device.py [--max-evaluations N] [--rewrite]
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SPMTWIN = os.path.join(ROOT, "build", "apps", "spmtwin")
SCENARIO = os.path.join(ROOT, "sim", "scenarios", "paper_table2.yaml")
FIT_OUTPUT = os.path.join(ROOT, "sim", "scenarios", "data", "paper_device_fit.json")
SEEDS = 20

# Saafi et al. 2020, Table 2 (deg): (mean, standard deviation) of phi per method.
PAPER = {"classic": (0.182, 0.193), "improved": (0.178, 0.196), "serial": (0.276, 0.229)}

# The free parameters: name, unit, lower and upper bound (the physical range of its docs/ page
# line, "The as-built device"), start value.
PARAMETERS = [
    ("base_harmonic_deg", 0.0, 0.36, 0.20),      # capstan transmission error (ISO 2768-2 run-out)
    ("theta2B_backlash_deg", 0.0, 0.7, 0.25),    # play of the elbow sensor's coupling (ISO 286 fit)
    ("theta2B_harmonic_deg", 0.0, 1.4, 0.6),     # elbow encoder's magnet off centre (AS5050/AS5045)
    ("residual_offset_std_deg", 0.0, 0.11, 0.03),  # each joint's zero left by calibration
    ("fixture_error_std_deg", 0.0, 0.15, 0.06),  # the calibration fixture's hold on the platform
    ("link_angle_std_deg", 0.0, 0.17, 0.03),     # link and cone angles (ISO 2768-1 m)
]
PIN_STIFFNESS_NM_PER_RAD = 1000.0  # fixed, not fitted (docs/as_built.md: a steel spring pin)

TEMPLATE = """\
# The paper's device (Saafi et al. 2020, section 5, Table 2): the pinned self-rotation
# experiment on a master as built, its joints and sensors with the errors of docs/as_built.md ("The
# as-built device". Table 2 is the mean over 20 seeds of |phi mean| and of phi std:
#   spmtwin montecarlo sim/scenarios/paper_table2.yaml --seeds 20 --jobs 2 --out mc
#   spmtwin merge mc/montecarlo_*_of_*.csv --out table2.json
# The values marked `fit` were chosen by scripts/fit_paper_device.py (its output and every
# evaluation: sim/scenarios/data/paper_device_fit.json). Do not tune them by hand: rerun it.
name: paper_table2
duration_s: 20
physics_timestep_s: 0.0005
control_rate_hz: 1000
device:
  model: master_pinned           # Z5A sealed: phi = 0 by construction
  pin_stiffness_Nm_per_rad: {pin}  # the elastic pin, a steel spring pin in its hub (docs/as_built.md)
  tolerances: {{link_angle_std_deg: {link_angle_std_deg}}}  # fit: every link and cone angle
hand:
  kind: random
  seed: 1
  segment_s: 1.5
  zero_self_rotation: true       # psi and theta move, phi stays 0 all the way
  max_tilt_deg: 30
  max_torsion_deg: 50
controllers:
  - builtin: fkm_monitor
    params:
      methods: [classic, improved, serial, fused]
      phi_reference: zero        # the paper's measure: phi should be 0, any phi is error
      phi_min_theta_deg: 5       # phi is undefined at theta = 0 (docs/paper.md)
sensors:
  preset: realistic              # 2^17-count optical encoders on the base motors, 12-bit magnetic ones on the passive joints
  seed: 1
  base: {{harmonic_deg: {base_harmonic_deg}, residual_offset_std_deg: {residual_offset_std_deg}}}  # fit: the capstans' transmission error; fit: calibration's residual
  passive: {{residual_offset_std_deg: {residual_offset_std_deg}}}  # fit: the same residual on every joint
  joints:
    theta2B: {{backlash_deg: {theta2B_backlash_deg}, harmonic_deg: {theta2B_harmonic_deg}}}  # fit: leg B's elbow sensor, play and magnet off centre
calibration:
  reference: {{psi_deg: 0, theta_deg: 0, phi_deg: 0}}  # the platform blocked at home
  fixture_error_std_deg: {fixture_error_std_deg}  # fit
  samples: 200
  # After the zeroing, a bench procedure can identify each sensed joint's zero offset (and
  # more), taken off every reading afterwards (docs/calibration.md, "Calibration by identification";
  # sweeps/calibration_table2.yaml runs the three side by side):
  identification:
    procedure: none              # none: the paper's one-pose calibration alone | redundancy | fixture
    poses: 1000                  # redundancy: poses the hand visits (the free platform: the pin set after)
    jig_poses: 40                # fixture: the jig's known poses
    jig_std_deg: 0.005           # fixture: the jig's accuracy per axis
    samples_per_pose: 10         # readings averaged at each pose
    leg_tolerance_deg: {link_angle_std_deg}  # the prior on the leg errors: the tolerance they were built to (device.tolerances)
    # each sensed joint's zero offset and its encoder's once-per-revolution harmonic, the
    # elbow sensor's play, every leg angle error
    parameters: [offset_t1A, offset_t1B, offset_t2B, offset_t3B, offset_t1C,
                 harmonic_t1A.cos, harmonic_t1A.sin, harmonic_t1B.cos, harmonic_t1B.sin,
                 harmonic_t2B.cos, harmonic_t2B.sin, harmonic_t3B.cos, harmonic_t3B.sin,
                 harmonic_t1C.cos, harmonic_t1C.sin, backlash_t2B,
                 B.alpha, B.beta, B.gamma, B.beta1, B.eta, B.zeta,
                 C.alpha, C.beta, C.gamma, C.beta1, C.eta, C.zeta, A.gamma, A.zeta]
output: out/paper_table2
"""


def scenario_text(values):
    return TEMPLATE.format(pin=f"{PIN_STIFFNESS_NM_PER_RAD:g}", **{k: f"{v:.4g}" for k, v in values.items()})


# The same device after a bench procedure (docs/calibration.md, "Calibration by identification"): the
# preset with `procedure` set, so that the two can never drift apart.
CALIBRATION_SCENARIOS = {p: os.path.join(ROOT, "sim", "scenarios", f"calibration_{p}.yaml")
                         for p in ("redundancy", "fixture")}


def calibration_scenario_text(values, procedure):
    text = scenario_text(values)
    text = re.sub(r"procedure: none( +)#",
                  lambda m: f"procedure: {procedure}" + " " * max(1, len(m.group(1)) + 4 - len(procedure)) + "#",
                  text, count=1)
    text = text.replace("name: paper_table2", f"name: calibration_{procedure}", 1)
    text = text.replace("output: out/paper_table2", f"output: out/calibration_{procedure}", 1)
    header = (f"# Table 2 after the {procedure} procedure: sim/scenarios/paper_table2.yaml with\n"
              f"# calibration.identification.procedure: {procedure}, written with it by\n"
              "# scripts/fit_paper_device.py (--rewrite: from the fit's output, without fitting).\n")
    return header + text


def write_scenarios(values):
    """paper_table2.yaml and the calibration scenarios, from the fitted values."""
    for path, text in [(SCENARIO, scenario_text(values))] + [
            (path, calibration_scenario_text(values, p)) for p, path in CALIBRATION_SCENARIOS.items()]:
        with open(path + ".tmp", "w") as f:
            f.write(text)
        os.replace(path + ".tmp", path)


def merged_methods(spmtwin, scenario_path, work, campaign):
    """`spmtwin montecarlo scenario_path *campaign` merged: the merge's `methods`."""
    out = os.path.join(work, "mc")
    subprocess.run([spmtwin, "montecarlo", scenario_path, *campaign, "--jobs", str(os.cpu_count()),
                    "--out", out, "--overwrite"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    shards = [os.path.join(out, f) for f in sorted(os.listdir(out)) if f.startswith("montecarlo_") and f.endswith(".csv")]
    merged = os.path.join(work, "merged.json")
    subprocess.run([spmtwin, "merge", *shards, "--out", merged], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(merged) as f:
        return json.load(f)["methods"]


def figures(scenario_path, work):
    """The six figures (deg) of a 20-seed Monte Carlo of `scenario_path`."""
    methods = merged_methods(SPMTWIN, scenario_path, work, ["--seeds", str(SEEDS)])
    deg = 180.0 / np.pi
    return {m: (methods[m]["phi_mean_abs_rad"]["mean"] * deg, methods[m]["phi_std_rad"]["mean"] * deg) for m in PAPER}


def machine():
    model = platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            model = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return f"{model}, {os.cpu_count()} cores, {platform.platform()}"


def loss(result):
    miss = sum((result[m][i] / PAPER[m][i] - 1.0) ** 2 for m in PAPER for i in (0, 1))
    penalty = 0.0
    for i in (0, 1):  # serial the largest, classic within 0.03 deg of improved
        s, c, p = result["serial"][i], result["classic"][i], result["improved"][i]
        penalty += (max(0.0, max(c, p) - s) / s) ** 2
        penalty += (max(0.0, abs(c - p) - 0.03) / 0.03) ** 2
    return miss + 10.0 * penalty


def main():
    from scipy.optimize import minimize  # only the fit needs scipy (Debian: python3-scipy)

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-evaluations", type=int, default=90)
    parser.add_argument("--rewrite", action="store_true",
                        help="write the scenarios from the fit's output (after a change of the template), no fit")
    args = parser.parse_args()
    if args.rewrite:
        with open(FIT_OUTPUT) as f:
            write_scenarios(json.load(f)["result"]["parameters"])
        print(f"fit: wrote {SCENARIO} and {', '.join(CALIBRATION_SCENARIOS.values())}", file=sys.stderr)
        return
    if not os.access(SPMTWIN, os.X_OK):
        sys.exit(f"fit: {SPMTWIN} is missing: run scripts/build.sh first")
    names = [p[0] for p in PARAMETERS]
    upper = np.array([p[2] for p in PARAMETERS])
    start = np.array([p[3] for p in PARAMETERS]) / upper  # in units of each range
    evaluations = []
    started = time.time()
    with tempfile.TemporaryDirectory(prefix="spmtwin_fit_") as work:
        scenario_path = os.path.join(work, "candidate.yaml")

        def evaluate(x):
            values = dict(zip(names, np.clip(x, 0.0, 1.0) * upper))
            with open(scenario_path, "w") as f:
                f.write(scenario_text(values))
            result = figures(scenario_path, work)
            value = loss(result)
            evaluations.append({"parameters": values, "figures_deg": result, "loss": value})
            print(f"fit: {len(evaluations):3d}  loss {value:.4f}  " +
                  "  ".join(f"{m[:4]} {r[0]:.3f}/{r[1]:.3f}" for m, r in result.items()), file=sys.stderr, flush=True)
            return value

        fit = minimize(evaluate, start, method="Nelder-Mead", bounds=[(0.0, 1.0)] * len(names),
                       options={"maxfev": args.max_evaluations, "xatol": 0.01, "fatol": 1e-4})
    best = min(evaluations, key=lambda e: e["loss"])
    write_scenarios(best["parameters"])
    report = {
        "what": "scripts/fit_paper_device.py: the paper_device preset's free parameters fitted to Table 2",
        "paper_deg": PAPER,
        "seeds": SEEDS,
        "fixed": {"pin_stiffness_Nm_per_rad": PIN_STIFFNESS_NM_PER_RAD},
        "bounds": {p[0]: [p[1], p[2]] for p in PARAMETERS},
        "start": {p[0]: p[3] for p in PARAMETERS},
        "result": best,
        "optimizer": {"method": "Nelder-Mead (scipy)", "message": str(fit.message), "evaluations": len(evaluations)},
        "evaluations": evaluations,
        "machine": machine(),
        "wall_s": round(time.time() - started, 1),
    }
    with open(FIT_OUTPUT + ".tmp", "w") as f:
        json.dump(report, f, indent=1)
        f.write("\n")
    os.replace(FIT_OUTPUT + ".tmp", FIT_OUTPUT)
    print(f"fit: best loss {best['loss']:.4f} after {len(evaluations)} evaluations; wrote {SCENARIO} and {FIT_OUTPUT}",
          file=sys.stderr)


if __name__ == "__main__":
    main()
