#!/usr/bin/env python3
"""Force against time at the slave and at the master, from a haptic run's log.csv.

  plot_haptics.py LOG.csv OUT.png [--title TEXT]

Top: the force along the instrument - the environment's (MuJoCo's contact force), the F/T
sensor's, and what the master's slider motor renders scaled back to the slave. Middle: the
moment about the RCM (norm), environment against rendered. Bottom: the grip's slider motor
force and the motor torques on the master (what the surgeon's hand feels).
"""
import argparse
import csv
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("log")
    parser.add_argument("out")
    parser.add_argument("--title", default="Haptic palpation: force at the slave and at the master")
    args = parser.parse_args()
    try:
        with open(args.log, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as error:
        sys.exit(f"plot_haptics: {error}")
    need = ["time_s", "environment_axial_N", "rendered_axial_N", "fb_slider_N", "environment_mx_Nm",
            "rendered_mx_Nm", "fb_tau_1A_Nm", "ft_fx_N"]
    missing = [c for c in need if rows and c not in rows[0]]
    if not rows or missing:
        sys.exit(f"plot_haptics: {args.log}: not a haptic run's log (missing columns {missing or 'all'})")
    col = lambda name: [float(r[name]) for r in rows]  # noqa: E731
    t = col("time_s")
    norm = lambda prefix: [math.sqrt(sum(float(r[f"{prefix}_{a}_Nm"]) ** 2 for a in "mx my mz".split()))  # noqa: E731
                           for r in rows]
    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ax[0].plot(t, col("environment_axial_N"), label="environment (contact), along the instrument")
    ax[0].plot(t, col("rendered_axial_N"), "--", label="rendered by the master, scaled back")
    ax[0].set_ylabel("axial force (N)")
    ax[1].plot(t, norm("environment"), label="environment, |moment about the RCM|")
    ax[1].plot(t, norm("rendered"), "--", label="rendered, scaled back")
    ax[1].set_ylabel("moment (N m)")
    ax[2].plot(t, col("fb_slider_N"), label="grip slider motor (N)")
    for joint in ["1A", "1B", "1C"]:
        ax[2].plot(t, [10 * v for v in col(f"fb_tau_{joint}_Nm")], label=f"motor theta{joint} (x10 N m)")
    ax[2].set_ylabel("at the master")
    ax[2].set_xlabel("time (s)")
    for a in ax:
        a.legend(fontsize=8)
        a.grid(alpha=0.3)
    ax[0].set_title(args.title)
    fig.tight_layout()
    try:
        fig.savefig(args.out, dpi=90)
    except OSError as error:
        sys.exit(f"plot_haptics: cannot write {args.out}: {error}")
    print(args.out)


if __name__ == "__main__":
    main()
