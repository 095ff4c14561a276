#!/usr/bin/python3
"""Plots of a merged sweep (spmtwin merge sweep_*_of_*.csv --out MERGED.json): one figure of
the summary against each swept key, the mean over the point's seeds with its 95 % interval,
one line per value of the other keys.

Usage: plot_sweep.py MERGED.json OUTDIR [--figures NAME ...] [--mark KEY=VALUE ...]
         [--scale NAME=FACTOR] [--label TEXT]
  --figures   summary figures to plot (default: every methods.*.rms_error_rad and
              methods.*.phi_error_std_rad the sweep has)
  --mark      a point to mark (e.g. the paper's device), as the swept keys' values
  --scale     multiply a figure by a factor (e.g. 57.29578 for rad -> deg) with --label its unit
Writes OUTDIR/<figure>__vs__<key>.png and prints the files it wrote.
"""
import argparse
import re
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    try:
        return float(text)
    except ValueError:
        return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("merged")
    parser.add_argument("outdir")
    parser.add_argument("--figures", nargs="*", default=None)
    parser.add_argument("--mark", nargs="*", default=[])
    parser.add_argument("--scale", default="")
    parser.add_argument("--label", default="")
    args = parser.parse_args()
    with open(args.merged) as f:
        merged = json.load(f)
    keys, points = merged["keys"], merged["points"]
    if not points:
        sys.exit(f"{args.merged}: no points")
    names = sorted({n for p in points for n in p["figures"]})
    figures = args.figures or [n for n in names if n.endswith(".rms_error_rad") or n.endswith(".phi_error_std_rad")]
    missing = [f for f in figures if f not in names]
    if missing:
        sys.exit(f"{args.merged}: no figure {', '.join(missing)} (it has {', '.join(names[:12])}, ...)")
    factor = 1.0
    if args.scale:
        name, _, value = args.scale.partition("=")
        factor = float(value)
    mark = dict(m.split("=", 1) for m in args.mark)
    os.makedirs(args.outdir, exist_ok=True)
    for figure in figures:
        for key in keys:
            others = [k for k in keys if k != key]
            lines = {}
            for p in points:
                label = ", ".join(f"{k} = {p['keys'][k]}" for k in others)
                x = number(p["keys"][key])
                stats = p["figures"].get(figure)
                if x is None or stats is None:
                    continue
                ci = stats["ci95_half_width"]
                lines.setdefault(label, []).append((x, stats["mean"] * factor, (ci or 0.0) * factor, p))
            fig, ax = plt.subplots(figsize=(7, 4.2))
            for label, series in sorted(lines.items()):
                series.sort(key=lambda s: s[0])
                ax.errorbar([s[0] for s in series], [s[1] for s in series], yerr=[s[2] for s in series],
                            marker="o", capsize=3, label=label or None)
                for s in series:
                    if mark and all(s[3]["keys"].get(k) == v for k, v in mark.items()):
                        ax.plot([s[0]], [s[1]], marker="*", markersize=16, color="red", zorder=5,
                                label="marked: " + ", ".join(f"{k} = {v}" for k, v in mark.items()))
            xs = [number(p["keys"][key]) for p in points if number(p["keys"][key])]
            if xs and min(xs) > 0 and max(xs) / min(xs) > 20:
                ax.set_xscale("log")
            ax.set_xlabel(key)
            # A scaled figure loses its unit suffix (phi_error_std_rad -> phi_error_std (deg)).
            name = re.sub(r"_(rad|m|s)$", "", figure) if args.label else figure
            ax.set_ylabel(name + (f" ({args.label})" if args.label else ""))
            ax.set_title(f"{merged['sweep']}: {figure}, mean over seeds with its 95 % interval", fontsize=9)
            if any(lines) or mark:
                ax.legend(fontsize=7)
            fig.tight_layout()
            out = os.path.join(args.outdir, f"{figure}__vs__{key}.png".replace("/", "_"))
            fig.savefig(out, dpi=110)
            plt.close(fig)
            print(out)


if __name__ == "__main__":
    main()
