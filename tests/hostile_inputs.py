#!/usr/bin/env python3
"""Replays the hostile-input corpus (tests/data/hostile/cases.json) against spmtwin.

Usage: tests/hostile_inputs.py SPMTWIN [--table]

Each case runs `SPMTWIN ARGS` in a fresh temporary folder with a time limit (60 s; 600 s under
the sanitizers) and must exit with its `exit` code, print every text of `says` on stderr and
none of `never_says`, and leave its `files`. --table prints each case's exit code, wall time
and peak memory (MB). Exit code 1 and one line per case that did not hold.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "data", "hostile")
MODELS = os.path.join(HERE, "..", "models")
SANITIZED = "ASAN_OPTIONS" in os.environ or "UBSAN_OPTIONS" in os.environ
TIME_LIMIT_S = 600 if SANITIZED else 60


SPMTWIN = [None]  # the program under test, set by main (a generator may run it)


def scenario_text(extra=""):
    return (f"name: hostile\nduration_s: 0.1\nmodel: {os.path.join(MODELS, 'master.xml')}\n"
            f"hand: {{kind: random, seed: 1, segment_s: 1}}\nlog_solve_time: false\n{extra}")


# Files too large, too odd or too path-dependent to keep in the repository: name -> writer.
def big_yaml(path):
    with open(path, "w") as f:
        f.write(scenario_text("padding:\n"))
        line = "  - 0.123456789\n"
        f.write(line * (3 * 1024 * 1024 // len(line) + 1))


def wide_csv(columns):
    def write(path):
        with open(path, "w") as f:
            f.write(",".join(f"c{k}" for k in range(columns)) + "\n")
    return write


def long_line_csv(path):
    with open(path, "w") as f:
        f.write("t1A,t1B,t1C\n" + "1" * (2 * 1024 * 1024) + ",0,0\n")


def hand_scenario(hand_file):
    def write(path):
        with open(path, "w") as f:
            f.write(scenario_text().replace("hand: {kind: random, seed: 1, segment_s: 1}",
                                            f"hand: {{kind: csv, file: {hand_file}}}"))
    return write


def bomb_sweep(path):
    with open(path, "w") as f:
        f.write(f"name: bomb\nscenario: {os.path.join(DATA, 'alias_bomb_9.yaml')}\nseeds: 1\n"
                "grid:\n  duration_s: [0.1]\n")


def video_scenario(path):
    with open(path, "w") as f:
        f.write(scenario_text("video: {fps: 20, size: [64, 48]}\n"))


def plugin_scenario(plugin_file):
    def write(path):
        with open(path, "w") as f:
            f.write(scenario_text(f"controllers:\n  - plugin: {plugin_file}\n"))
    return write


def plugin_sweep(path):
    scenario = os.path.join(os.path.dirname(path), "text_plugin.yaml")
    plugin_scenario(os.path.join(DATA, "shadow_like.csv"))(scenario)
    with open(path, "w") as f:
        f.write(f"name: plugin_check\nscenario: {scenario}\nseeds: 1\n"
                "grid:\n  duration_s: [0.1]\n")


def sweep_shard(path):
    # A real shard, written by the program under test: a small sweep's only shard.
    folder = os.path.dirname(path)
    subprocess.run([SPMTWIN[0], "sweep", os.path.join(DATA, "..", "sweep_small.yaml"), "--out", folder,
                    "--overwrite"], check=True, stderr=subprocess.DEVNULL)


def copy_of(source):
    def write(path):
        shutil.copyfile(source, path)
    return write


GENERATORS = {
    "big_yaml": ("big.yaml", big_yaml),
    "wide_csv": ("wide.csv", wide_csv(20000)),
    "very_wide_csv": ("very_wide.csv", wide_csv(200000)),
    "long_line_csv": ("long_line.csv", long_line_csv),
    "shadow_hand": ("shadow_hand.yaml", hand_scenario(os.path.join(DATA, "shadow_like.csv"))),
    "urandom_hand": ("urandom_hand.yaml", hand_scenario("/dev/urandom")),
    "bomb_sweep": ("bomb_sweep.yaml", bomb_sweep),
    "video_scenario": ("video.yaml", video_scenario),
    "text_plugin": ("text_plugin.yaml", plugin_scenario(os.path.join(DATA, "shadow_like.csv"))),
    "text_plugin_sweep": ("text_plugin_sweep.yaml", plugin_sweep),
    "sweep_shard": ("sweep_0_of_1.csv", sweep_shard),
    "fkm_input_copy": ("fkm_input.csv", copy_of(os.path.join(DATA, "fkm_nan_reading.csv"))),
}


def expand(text, work):
    text = text.replace("{data}", DATA).replace("{work}", work)
    while "{generated:" in text:
        start = text.index("{generated:")
        end = text.index("}", start)
        name = text[start + len("{generated:"):end]
        file_name, writer = GENERATORS[name]
        path = os.path.join(work, file_name)
        if not os.path.exists(path):
            writer(path)
        text = text[:start] + path + text[end + 1:]
    return text


def run_with_usage(argv, cwd, err_path):
    """Runs argv; returns its exit code ("timeout" past the limit), wall time and peak RSS (MB)
    from its own resource usage (wait4)."""
    start = time.monotonic()
    with open(err_path, "w") as err, open(os.devnull, "w") as out:
        child = subprocess.Popen(argv, cwd=cwd, stdout=out, stderr=err)
    while True:
        pid, status, usage = os.wait4(child.pid, os.WNOHANG)
        if pid != 0:
            code = os.waitstatus_to_exitcode(status)
            code = 128 - code if code < 0 else code  # killed by signal n: 128 + n, as a shell says
            child.returncode = code
            return code, time.monotonic() - start, usage.ru_maxrss / 1024.0
        if time.monotonic() - start > TIME_LIMIT_S:
            child.kill()
            _, _, usage = os.wait4(child.pid, 0)
            child.returncode = -9
            return "timeout", time.monotonic() - start, usage.ru_maxrss / 1024.0
        time.sleep(0.01)


def run_case(spmtwin, case):
    with tempfile.TemporaryDirectory(prefix="spmtwin_hostile_") as work:
        args = expand(case["args"], work).split(" ")
        code, wall_s, peak_mb = run_with_usage([spmtwin] + args, work, os.path.join(work, "stderr"))
        with open(os.path.join(work, "stderr"), errors="replace") as f:
            err = f.read()
        problems = []
        if code != case["exit"]:
            problems.append(f"exit {code}, expected {case['exit']}")
        for text in case.get("says", []):
            if text not in err:
                problems.append(f"stderr lacks '{text}'")
        for text in case.get("never_says", []):
            if text in err:
                problems.append(f"stderr echoes '{text}'")
        for path in case.get("files", []):
            if not os.path.isfile(expand(path, work)):
                problems.append(f"no file {path}")
        if problems and err:
            problems.append("stderr: " + err.strip().replace("\n", " | ")[:300])
        return code, wall_s, peak_mb, problems


def main(argv):
    if not argv:
        print(__doc__, file=sys.stderr)
        return 2
    spmtwin, table = os.path.abspath(argv[0]), "--table" in argv[1:]
    SPMTWIN[0] = spmtwin
    with open(os.path.join(DATA, "cases.json")) as f:
        cases = json.load(f)["cases"]
    failed = 0
    if table:
        print(f"{'case':<50} {'exit':>7} {'wall s':>7} {'peak MB':>8}")
    for case in cases:
        code, wall_s, peak_mb, problems = run_case(spmtwin, case)
        if table:
            print(f"{case['name']:<50} {str(code):>7} {wall_s:7.2f} {peak_mb:8.1f}")
        for problem in problems:
            print(f"hostile_inputs: {case['name']}: {problem}")
        failed += bool(problems)
    print(f"hostile_inputs: {len(cases) - failed} of {len(cases)} cases held")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
