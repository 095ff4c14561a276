#!/usr/bin/env python3
"""The Python bindings' cost per pose against C++'s, side by side on this machine.

  PYTHONPATH=build/python /usr/bin/python3 python/bench_fkm.py [--benchmark build/bench/fkm_benchmark]

Times spmtwin.fkm over 100,000 poses (each method without tracking: classic solves the full
polynomial, fused starts from leg B's serial chain) as the median of 5 repetitions, runs the Google Benchmark of the same
entry point in C++ (BM_FkmSolver: FkmSolver::Solve and the quaternion, 4096 random workspace
poses; --benchmark_repetitions=5, medians) and prints the ratio per method. The issue's
target: the vectorised call costs less than 2x the C++ per-pose time.
"""
import argparse
import json
import subprocess
import sys
import tempfile
import time

import numpy as np

import spmtwin

# The C++ benchmark of the same entry point (FkmSolver, quaternion out), per method.
CPP = {"classic": "BM_FkmSolver/0", "improved": "BM_FkmSolver/1", "serial": "BM_FkmSolver/2",
       "fused": "BM_FkmSolver/3"}


def poses(n, seed=1):
    """n orientations in the workspace (tilt <= 30 deg, torsion <= 50 deg), with their joints."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(-np.pi, np.pi, n)
    t = np.radians(30.0) * np.sqrt(rng.uniform(0.0, 1.0, n))
    s = rng.uniform(-np.radians(50.0), np.radians(50.0), n)
    # R = Rz(a) Ry(t) Rz(s - a) as quaternions (w, x, y, z).
    def qz(angle):
        return np.stack([np.cos(angle / 2), 0 * angle, 0 * angle, np.sin(angle / 2)], axis=1)
    def qy(angle):
        return np.stack([np.cos(angle / 2), 0 * angle, np.sin(angle / 2), 0 * angle], axis=1)
    def mul(p, q):
        w1, x1, y1, z1 = p.T
        w2, x2, y2, z2 = q.T
        return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=1)
    quats = mul(mul(qz(a), qy(t)), qz(s - a))
    joints, status = spmtwin.ikm(spmtwin.Geometry(), quats)
    ok = status == spmtwin.STATUS.index("ok")
    return joints[ok]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--benchmark", default="build/bench/fkm_benchmark")
    parser.add_argument("--poses", type=int, default=100000)
    args = parser.parse_args()
    joints = poses(args.poses)
    geometry = spmtwin.Geometry()
    python_ns = {}
    for method in CPP:
        times = []
        for _ in range(5):
            start = time.perf_counter()
            spmtwin.fkm(geometry, method, joints)
            times.append((time.perf_counter() - start) / len(joints) * 1e9)
        python_ns[method] = float(np.median(times))
    with tempfile.NamedTemporaryFile(suffix=".json") as result:
        try:
            subprocess.run([args.benchmark, "--benchmark_filter=BM_FkmSolver",
                            "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true",
                            f"--benchmark_out={result.name}", "--benchmark_out_format=json"],
                           capture_output=True, text=True, check=True)
        except (OSError, subprocess.CalledProcessError) as error:
            sys.exit(f"bench_fkm: cannot run {args.benchmark}: {error}")
        benchmarks = json.load(open(result.name))["benchmarks"]
    medians = {b["run_name"]: b["real_time"] for b in benchmarks
               if b.get("aggregate_name") == "median" and b["time_unit"] == "ns"}
    model = open("/proc/cpuinfo").read().split("model name")[1].split("\n")[0].strip(": \t")
    print(f"machine: {model}; {len(joints)} poses; medians of 5")
    print("method    python ns/pose   C++ ns/pose   ratio")
    worst = 0.0
    for method, bench in CPP.items():
        ratio = python_ns[method] / medians[bench]
        worst = max(worst, ratio)
        print(f"{method:9s} {python_ns[method]:14.1f} {medians[bench]:13.1f} {ratio:7.2f}")
    print(f"worst ratio {worst:.2f} (target < 2)")


if __name__ == "__main__":
    main()
