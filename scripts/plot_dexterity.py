#!/usr/bin/python3
"""Figure 7 of the paper: dexterity maps from `spmtwin dexterity` CSV files.

Each map shows 1/cond(J) over (psi, theta) at one phi: unreachable cells grey, cells where
det A has the other sign than at home hatched (across a parallel singularity), and the
workspace of docs/CONVENTIONS.md outlined (tilt <= 30 deg, |torsion| = |psi + phi| <= 50 deg).

Usage: plot_dexterity.py OUT.png CSV [CSV ...]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    psi = sorted({float(r["psi_deg"]) for r in rows})
    theta = sorted({float(r["theta_deg"]) for r in rows})
    dex = np.full((len(theta), len(psi)), np.nan)
    flipped = np.zeros_like(dex, dtype=bool)
    unreachable = np.zeros_like(dex, dtype=bool)
    index_psi = {p: i for i, p in enumerate(psi)}
    index_theta = {t: j for j, t in enumerate(theta)}
    for r in rows:
        i, j = index_psi[float(r["psi_deg"])], index_theta[float(r["theta_deg"])]
        if r["status"] == "unreachable":
            unreachable[j, i] = True
        else:
            dex[j, i] = float(r["dexterity"])
            flipped[j, i] = r["det_A_sign_changed"] == "1"
    return np.array(psi), np.array(theta), dex, flipped, unreachable, float(rows[0]["phi_deg"])


def main(out, paths):
    fig, axes = plt.subplots(1, len(paths), figsize=(5.2 * len(paths), 4.4), squeeze=False)
    for ax, path in zip(axes[0], paths):
        psi, theta, dex, flipped, unreachable, phi = load(path)
        ax.set_facecolor("0.75")  # unreachable cells stay grey
        mesh = ax.pcolormesh(psi, theta, np.ma.masked_invalid(dex), cmap="viridis", vmin=0.0, vmax=0.6, shading="nearest")
        if flipped.any():
            ax.contourf(psi, theta, flipped.astype(float), levels=[0.5, 1.5], hatches=["////"], colors="none")
            ax.contour(psi, theta, flipped.astype(float), levels=[0.5], colors="red", linewidths=0.8)
        # The workspace: theta <= 30 deg and |psi + phi| <= 50 deg.
        ax.plot([-50 - phi, -50 - phi, 50 - phi, 50 - phi], [0, 30, 30, 0], color="white", lw=1.2, ls="--")
        ax.set_xlim(psi[0], psi[-1])
        ax.set_xlabel("psi (deg)")
        ax.set_ylabel("theta (deg)")
        ax.set_title(f"phi = {phi:+.0f} deg  (grey: unreachable, hatched: det A flipped)", fontsize=9)
        fig.colorbar(mesh, ax=ax, label="dexterity 1/cond(J)")
    fig.suptitle("Dexterity distributions for three values of phi (Figure 7); dashed: workspace")
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2:])
