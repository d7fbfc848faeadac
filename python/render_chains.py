"""Draws a force network or force chains (Fig. 11) from the segment table
that `granpack analyze --chains` writes (chains.csv, network.csv: path,
x0_m..z1_m, force_N): each contact a line from centre to centre, its width
proportional to the contact force. The view looks along an axis
perpendicular to the chain axis, which runs upwards in the picture.

Run by Debian's interpreter (CMake's GRANPACK_PYTHON): matplotlib, numpy.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

MAX_WIDTH = 4.0  # points, for the largest force


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--in", dest="inp", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--axis", choices="xyz", default="z")
    ap.add_argument("--dim", type=int, choices=(2, 3), default=3)
    ap.add_argument("--title", default="")
    a = ap.parse_args()

    data = np.genfromtxt(a.inp, delimiter=",", names=True, ndmin=1)
    up = "xyz".index(a.axis)
    across = [k for k in range(a.dim) if k != up][0]  # the view is along the remaining axis
    fig, ax = plt.subplots(figsize=(6, 6))
    if data.size:
        start = np.column_stack([data["xyz"[across] + "0_m"], data["xyz"[up] + "0_m"]])
        end = np.column_stack([data["xyz"[across] + "1_m"], data["xyz"[up] + "1_m"]])
        force = np.atleast_1d(data["force_N"])
        scale = force / force.max()
        lines = LineCollection(np.stack([start, end], axis=1) * 1e3, linewidths=MAX_WIDTH * scale,
                               cmap="viridis", array=force)
        ax.add_collection(lines)
        fig.colorbar(lines, ax=ax, label="|F| [N]", shrink=0.8)
        ax.autoscale()
    else:
        ax.text(0.5, 0.5, "no contacts to draw", ha="center", transform=ax.transAxes)
    ax.set_aspect("equal")
    ax.set_xlabel(f"{'xyz'[across]} [mm]")
    ax.set_ylabel(f"{'xyz'[up]} [mm]")
    ax.set_title(a.title)
    fig.tight_layout()
    fig.savefig(a.out, dpi=150)


if __name__ == "__main__":
    main()
