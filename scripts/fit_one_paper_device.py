#!/usr/bin/python3
"""One master as built for the paper's Table 2, fitted to Table 2 on trials it is not judged on.

The paper measured one device (Saafi et al. 2020, section 5). This fit chooses one too: a
device seed (its draws: each link's angle errors, each joint's residual offset, each
encoder's harmonic phase, where each drive sits in its play, the fixture's error) and three
widths, four parameters in all:

  device_seed            which device, of DEVICE_CANDIDATES drawn from the same widths
  base_harmonic_deg      the capstans' transmission error on the three base motors alike
  passive_harmonic_deg   the magnetic encoders' once-per-revolution error, theta2B and theta3B
                         alike (the same part: both read a magnet on a passive joint of leg B)
  build_quality          one fraction of each static error's upper physical bound: link and cone
                         angles, the joints' residual offsets, the fixture, the passive couplings'
                         play (docs/as_built.md, "What real parts have": the same workshop made all)

Each evaluation runs the candidate device (held: `spmtwin montecarlo --hold-device`) on the
FIT trials (hand and noise seeds FIT_FIRST_TRIAL..); the loss is the six figures' squared
relative misses (|signed mean of phi| and std of phi per method, averaged over the trials)
plus penalties when serial is not the largest or classic is more than 0.03 deg from improved.
Stage 1 screens each candidate device with random widths (uniform in their bounds, a fixed
random seed) on SCREEN_TRIALS trials; stage 2 fits the three widths (Nelder-Mead, scipy,
bounded) for the best few, from their screen's widths. The chosen
device is then judged on the HELD-OUT trials 1..HELD_OUT_TRIALS, which the fit never ran.

It tests the paper_table2 preset's design rather than replacing it: with the passive sensors
treated alike, can any one device meet Table 2 on trials it was not fitted to? Exit 0 when
the chosen device's held-out figures meet the paper's bands (each figure with its 95 %
interval within 15 %, serial the largest mean and std, classic within 0.03 deg of improved,
signed), 1 when they do not (fit.json says which), 2 on a bad option.
Writes to OUT: paper_device.yaml (the chosen device, as `spmtwin run` writes it),
paper_one_device.yaml (the scenario that runs it) and fit.json (every evaluation, the
in-sample and out-of-sample losses side by side, the machine, the wall times). The defaults
take ~10 minutes on 2 cores.
Usage: SPMTWIN=build/apps/spmtwin scripts/fit_one_paper_device.py --out OUT [options]
"""
import argparse
import json
import math
import os
import random
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fit_paper_device as preset  # noqa: E402  (paper_table2.yaml's template)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SPMTWIN = os.environ.get("SPMTWIN", os.path.join(ROOT, "build", "apps", "spmtwin"))  # the binary; SPMTWIN=... overrides
SCENARIO_NAME = "paper_one_device.yaml"  # in the output folder, beside its device file
DEVICE_FILE_NAME = "paper_device.yaml"
FIT_OUTPUT_NAME = "fit.json"

# Saafi et al. 2020, Table 2 (deg): (mean, standard deviation) of phi per method.
PAPER = preset.PAPER

DEVICE_CANDIDATES = 40     # device seeds 1..40 screened
SCREEN_TRIALS = 4          # trials per candidate in the screen
SCREEN_WIDTHS_PER_DEVICE = 4  # random widths (uniform in their bounds) tried per device in the screen
SCREEN_RANDOM_SEED = 2020
FINALISTS = 3              # candidates whose widths stage 2 fits
FIT_FIRST_TRIAL = 1001     # the fit's trials: 1001.. (never judged on)
FIT_TRIALS = 10
HELD_OUT_TRIALS = 200      # the judgement's trials: 1..200 (never fitted on)

# The fitted widths: name, lower and upper bound (docs/as_built.md, "What real parts have"),
# start value.
WIDTHS = [
    ("base_harmonic_deg", 0.0, 0.36, 0.20),     # ISO 2768-2 run-out on a 40 mm drum
    ("passive_harmonic_deg", 0.0, 1.4, 0.6),    # AS5045/AS5050 integral non-linearity
    ("build_quality", 0.0, 1.0, 0.3),           # a fraction of each static error's upper bound
]
# build_quality scales these upper bounds (deg), each from its line in docs/as_built.md.
STATIC_UPPER_DEG = {
    "link_angle_std_deg": 0.17,       # ISO 2768-1 m: +-20' as 2 sigma
    "residual_offset_std_deg": 0.11,  # ISO 5753-1 group N clearance across a bearing pair
    "fixture_error_std_deg": 0.15,    # a block held by hand
    "passive_backlash_deg": 0.7,      # ISO 286 H7/g6 at a set screw on a flat
}
PIN_STIFFNESS_NM_PER_RAD = preset.PIN_STIFFNESS_NM_PER_RAD  # fixed, not fitted


def static_errors(build_quality):
    return {k: build_quality * upper for k, upper in STATIC_UPPER_DEG.items()}


HEADER = """\
# The paper's device (Saafi et al. 2020, section 5, Table 2): the pinned self-rotation
# experiment on one master as built, {device_line}
# Table 2 is that device's mean over trials (hand and noise per seed) of phi's signed mean and
# std; the judgement runs trials 1..{held_out}, which the fit never saw:
#   spmtwin montecarlo paper_one_device.yaml --seeds {held_out} --jobs 2 --out mc
#   spmtwin merge mc/montecarlo_*_of_*.csv --out table2.json
# The device and the values marked `fit` were chosen by scripts/fit_one_paper_device.py (its
# fit.json beside this file: every evaluation, the in- and out-of-sample losses).
"""

def _body_template():
    """paper_table2.yaml's template (scripts/fit_paper_device.py), the same experiment, with this
    fit's device keys and sensor widths in place of the preset's: the two cannot drift apart."""
    text = preset.TEMPLATE[preset.TEMPLATE.index("name: paper_table2"):]
    edits = [
        (r"  tolerances: \{\{link_angle_std_deg: \{link_angle_std_deg\}\}\}[^\n]*\n", "{device_keys}\n"),
        (r"  base: [^\n]*\n  passive: [^\n]*\n  joints:\n    theta2B: [^\n]*\n",
         "  base: {{harmonic_deg: {base_harmonic_deg}, residual_offset_std_deg: {residual_offset_std_deg}}}"
         "  # fit: the capstans' transmission error; build quality: calibration's residual\n"
         "  passive: {{harmonic_deg: {passive_harmonic_deg}, backlash_deg: {passive_backlash_deg}, "
         "residual_offset_std_deg: {residual_offset_std_deg}}}  # fit: every magnetic encoder alike; "
         "build quality: the coupling's play, the residual\n"),
        (r"(fixture_error_std_deg: \{fixture_error_std_deg\}  # )fit", r"\1build quality"),
        (r"name: paper_table2\n", "name: paper_one_device\n"),
        (r"output: out/paper_table2\n", "output: out/paper_one_device\n"),
    ]
    for pattern, replacement in edits:
        text, count = re.subn(pattern, replacement, text, count=1)
        if count != 1:
            raise RuntimeError(f"scripts/fit_paper_device.py's template has changed: no '{pattern}' in it")
    return text


BODY = _body_template()


def _filled(values, device_keys, device_line, pin=None):
    widths = {k: values[k] for k, *_ in WIDTHS}
    numbers = {**widths, **static_errors(widths["build_quality"])}
    body = BODY.format(pin=f"{PIN_STIFFNESS_NM_PER_RAD if pin is None else pin:g}", device_keys=device_keys,
                       **{k: f"{v:.4g}" for k, v in numbers.items() if k != "build_quality"})
    return HEADER.format(device_line=device_line, held_out=HELD_OUT_TRIALS) + body


def candidate_text(values, pin=None):
    """A candidate: its device drawn from `device_seed` and the widths."""
    link = static_errors(values["build_quality"])["link_angle_std_deg"]
    keys = (f"  seed: {int(values['device_seed'])}                        # fit: which device\n"
            f"  tolerances: {{link_angle_std_deg: {link:.4g}}}  # build quality: every link and cone angle")
    return _filled(values, keys, f"drawn from device seed {int(values['device_seed'])} and the widths below.", pin)


def scenario_text(values, pin=None):
    """paper_table2.yaml: the chosen device, from its device file."""
    keys = f"  file: {DEVICE_FILE_NAME}  # fit: the device (its errors and draws; docs/as_built.md)"
    return _filled(values, keys, f"the one in {DEVICE_FILE_NAME} (its errors and draws),\n"
                   "# with the sensors its draws were made for.", pin)


def _write_atomically(path, text):
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def device_file_of(values, work):
    """The device file of a candidate, as `spmtwin run` writes it (a 0.01 s run: the device is
    drawn before the first step)."""
    path = os.path.join(work, "device_candidate.yaml")
    _write_atomically(path, candidate_text(values).replace("duration_s: 20", "duration_s: 0.01"))
    out = os.path.join(work, "device_run")
    subprocess.run([SPMTWIN, "run", path, "--out", out, "--overwrite", "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "device.yaml")) as f:
        return f.read()


def without_provenance(device_text):
    """A device file without the lines that say which scenario file wrote it."""
    return "".join(line for line in device_text.splitlines(True)
                   if not line.startswith("# One master as") and not line.startswith("written_by:"))


def write_device(values, work, out):
    """The device file and its scenario in `out`, from the fitted values."""
    _write_atomically(os.path.join(out, DEVICE_FILE_NAME), device_file_of(values, work))
    _write_atomically(os.path.join(out, SCENARIO_NAME), scenario_text(values))


def figures(scenario_path, work, first_trial, trials):
    """The six figures (deg) of one device over `trials` trials from `first_trial`: per method,
    (|mean of phi's signed mean|, mean of phi's std) and each one's 95 % half-width."""
    methods = preset.merged_methods(SPMTWIN, scenario_path, work, ["--hold-device", "--seeds", str(trials),
                                                                   "--first-seed", str(first_trial)])
    deg = 180.0 / math.pi
    result = {}
    for m in PAPER:
        if methods[m]["runs_not_ok"]:
            raise RuntimeError(f"{methods[m]['runs_not_ok']} {m} runs failed in {scenario_path}")
        mean, std = methods[m]["phi_mean_rad"], methods[m]["phi_std_rad"]
        result[m] = {"mean_deg": abs(mean["mean"]) * deg, "mean_ci95_deg": mean["ci95_half_width"] * deg,
                     "mean_sign": 1 if mean["mean"] >= 0 else -1,
                     "std_deg": std["mean"] * deg, "std_ci95_deg": std["ci95_half_width"] * deg}
    return result


def signed_mean_deg(r):
    return r["mean_sign"] * r["mean_deg"]


def loss(result):
    pairs = {m: (result[m]["mean_deg"], result[m]["std_deg"]) for m in PAPER}
    miss = sum((pairs[m][i] / PAPER[m][i] - 1.0) ** 2 for m in PAPER for i in (0, 1))
    penalty = 0.0
    for i in (0, 1):  # serial the largest, classic within 0.03 deg of improved (signed means)
        s, c, p = pairs["serial"][i], pairs["classic"][i], pairs["improved"][i]
        if i == 0:
            c, p = signed_mean_deg(result["classic"]), signed_mean_deg(result["improved"])
        penalty += (max(0.0, max(abs(c), abs(p)) - s) / max(s, 1e-9)) ** 2
        penalty += (max(0.0, abs(c - p) - 0.03) / 0.03) ** 2
    return miss + 10.0 * penalty


def judged(result):
    """What fails the paper's bands: each figure with its 95 % interval within 15 % of the
    paper, serial the largest mean and std, classic within 0.03 deg of improved."""
    failures = []
    for m, r in result.items():
        for label, target in (("mean", PAPER[m][0]), ("std", PAPER[m][1])):
            value, half = r[f"{label}_deg"], r[f"{label}_ci95_deg"]
            if value - half < 0.85 * target or value + half > 1.15 * target:
                failures.append(f"{m} {label} {value:.4f} +- {half:.4f} deg is not within 15 % of the paper's "
                                f"{target} deg ([{0.85 * target:.4f}, {1.15 * target:.4f}])")
    for label in ("mean", "std"):
        by_method = {m: round(result[m][f"{label}_deg"], 4) for m in result}
        if max(by_method, key=by_method.get) != "serial":
            failures.append(f"serial does not have the largest {label}: {by_method}")
        if label == "mean":  # the signed means: one device's bias, the same for both
            by_method = {m: round(signed_mean_deg(result[m]), 4) for m in result}
        if abs(by_method["classic"] - by_method["improved"]) > 0.03:
            failures.append(f"classic and improved {label} differ by more than 0.03 deg: {by_method}")
    return failures


def fit(args, work, evaluations):
    """Stage 1 (screen the devices) and stage 2 (fit the widths of the best few); the best
    evaluation of stage 2."""
    from scipy.optimize import minimize  # only the fit needs scipy (Debian: python3-scipy)

    path = os.path.join(work, "candidate.yaml")

    def evaluate(values, stage, trials):
        _write_atomically(path, candidate_text(values))
        result = figures(path, work, FIT_FIRST_TRIAL, trials)
        entry = {"stage": stage, "parameters": values, "trials": [FIT_FIRST_TRIAL, trials],
                 "figures_deg": result, "loss": loss(result)}
        evaluations.append(entry)
        print(f"fit: {len(evaluations):3d} {stage} device {values['device_seed']:2d}  loss {entry['loss']:.4f}  " +
              "  ".join(f"{m[:4]} {r['mean_deg']:.3f}/{r['std_deg']:.3f}" for m, r in result.items()),
              file=sys.stderr, flush=True)
        return entry

    draws = random.Random(SCREEN_RANDOM_SEED)
    screen = [evaluate({"device_seed": seed, **{n: draws.uniform(lo, hi) for n, lo, hi, _ in WIDTHS}},
                       "screen", SCREEN_TRIALS)
              for seed in range(1, DEVICE_CANDIDATES + 1) for _ in range(SCREEN_WIDTHS_PER_DEVICE)]
    finalists = sorted(screen, key=lambda e: e["loss"])[:FINALISTS]
    upper = [u for _, _, u, _ in WIDTHS]
    best = []
    for finalist in finalists:
        seed = finalist["parameters"]["device_seed"]

        def objective(x):
            values = {"device_seed": seed, **{n: min(max(v, 0.0), 1.0) * u for (n, *_), v, u in zip(WIDTHS, x, upper)}}
            return evaluate(values, "widths", FIT_TRIALS)["loss"]

        start = [finalist["parameters"][n] / u for (n, *_), u in zip(WIDTHS, upper)]
        minimize(objective, start, method="Nelder-Mead",
                 bounds=[(0.0, 1.0)] * len(WIDTHS),
                 options={"maxfev": args.max_evaluations, "xatol": 0.01, "fatol": 1e-4})
        best.append(min((e for e in evaluations if e["stage"] == "widths" and e["parameters"]["device_seed"] == seed),
                        key=lambda e: e["loss"]))
    return min(best, key=lambda e: e["loss"])


def refuse(message):
    print(f"fit: {message}", file=sys.stderr)
    sys.exit(2)


def main():
    global DEVICE_CANDIDATES, SCREEN_WIDTHS_PER_DEVICE, SCREEN_TRIALS, FINALISTS, FIT_TRIALS, HELD_OUT_TRIALS
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True, help="output folder: the device, its scenario, fit.json")
    parser.add_argument("--candidates", type=int, default=DEVICE_CANDIDATES, help="device seeds 1..N screened")
    parser.add_argument("--screen-widths", type=int, default=SCREEN_WIDTHS_PER_DEVICE, help="random widths per device")
    parser.add_argument("--screen-trials", type=int, default=SCREEN_TRIALS, help="trials per screen evaluation")
    parser.add_argument("--finalists", type=int, default=FINALISTS, help="screened candidates whose widths are fitted")
    parser.add_argument("--fit-trials", type=int, default=FIT_TRIALS, help="trials per widths evaluation (from 1001)")
    parser.add_argument("--max-evaluations", type=int, default=30, help="Nelder-Mead evaluations per finalist")
    parser.add_argument("--held-out", type=int, default=HELD_OUT_TRIALS, help="held-out trials 1..N it is judged on")
    args = parser.parse_args()
    for name in ("candidates", "screen_widths", "screen_trials", "finalists", "fit_trials", "max_evaluations", "held_out"):
        if getattr(args, name) < (2 if name in ("screen_trials", "fit_trials", "held_out") else 1):
            refuse(f"--{name.replace('_', '-')} {getattr(args, name)}: too small")
    if args.held_out >= FIT_FIRST_TRIAL:
        refuse(f"--held-out {args.held_out}: the held-out trials 1..N must stay below the fit's ({FIT_FIRST_TRIAL}..)")
    if not os.access(SPMTWIN, os.X_OK):
        refuse(f"{SPMTWIN} is missing: run scripts/build.sh first (or set SPMTWIN)")
    DEVICE_CANDIDATES, SCREEN_WIDTHS_PER_DEVICE, SCREEN_TRIALS = args.candidates, args.screen_widths, args.screen_trials
    FINALISTS, FIT_TRIALS, HELD_OUT_TRIALS = args.finalists, args.fit_trials, args.held_out
    os.makedirs(args.out, exist_ok=True)
    status_path = os.path.join(args.out, FIT_OUTPUT_NAME)
    if os.path.exists(status_path):
        os.remove(status_path)  # no stale result beside a run that fails
    with tempfile.TemporaryDirectory(prefix="spmtwin_fit_") as work:
        evaluations = []
        started = time.time()
        best = fit(args, work, evaluations)
        fit_wall_s = time.time() - started
        write_device(best["parameters"], work, args.out)
        held_started = time.time()
        held_out = figures(os.path.join(args.out, SCENARIO_NAME), work, 1, HELD_OUT_TRIALS)
        held_out_wall_s = time.time() - held_started
    report = {
        "what": "scripts/fit_one_paper_device.py: one device fitted to Table 2 on trials it is not judged on",
        "paper_deg": PAPER,
        "parameters_fitted": ["device_seed"] + [w[0] for w in WIDTHS],
        "fixed": {"pin_stiffness_Nm_per_rad": PIN_STIFFNESS_NM_PER_RAD, "static_upper_deg": STATIC_UPPER_DEG},
        "bounds": {"device_seed": [1, DEVICE_CANDIDATES], **{w[0]: [w[1], w[2]] for w in WIDTHS}},
        "settings": vars(args),
        "fit_trials": {"first": FIT_FIRST_TRIAL, "screen": SCREEN_TRIALS, "widths": FIT_TRIALS},
        "held_out_trials": {"first": 1, "count": HELD_OUT_TRIALS},
        "result": {**best, "static_errors_deg": static_errors(best["parameters"]["build_quality"])},
        "in_sample_loss": best["loss"],
        "out_of_sample": {"figures_deg": held_out, "loss": loss(held_out), "failures": judged(held_out)},
        "evaluations": evaluations,
        "machine": preset.machine(),
        "fit_wall_s": round(fit_wall_s, 1),
        "held_out_wall_s": round(held_out_wall_s, 1),
    }
    _write_atomically(status_path, json.dumps(report, indent=1) + "\n")
    print(f"fit: device {best['parameters']['device_seed']}, in-sample loss {best['loss']:.4f}, out-of-sample "
          f"{report['out_of_sample']['loss']:.4f} over {HELD_OUT_TRIALS} held-out trials; wrote {args.out}",
          file=sys.stderr)
    for failure in report["out_of_sample"]["failures"]:
        print(f"fit: held out: {failure}", file=sys.stderr)
    sys.exit(1 if report["out_of_sample"]["failures"] else 0)


if __name__ == "__main__":
    main()
