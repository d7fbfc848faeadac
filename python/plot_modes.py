"""Draws the density of states of `granpack modes` (dos.csv) beside the
Debye law from the packing's linear-response speeds, with omega* marked,
into DIR/dos.png; and the participation ratio of each mode (modes.csv).

Run by Debian's interpreter (CMake's GRANPACK_PYTHON): matplotlib, numpy.
Usage: plot_modes.py DIR
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    dir_ = Path(sys.argv[1])
    summary = json.loads((dir_ / "summary.json").read_text())
    dos = np.genfromtxt(dir_ / "dos.csv", delimiter=",", names=True, ndmin=1)
    modes = np.genfromtxt(dir_ / "modes.csv", delimiter=",", names=True, ndmin=1)
    mid = 0.5 * (dos["omega_low_rad_s"] + dos["omega_high_rad_s"])
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(5.6, 6.4), sharex=True)
    ax.step(mid, dos["density_s"], where="mid", color="0.2", label="D(omega), per degree of freedom")
    if summary["debye"] is not None:
        ax.plot(mid, dos["debye_density_s"], "--", color="C2",
                label=f"Debye, v_p {summary['debye']['v_p_m_s']:.4g}, v_s {summary['debye']['v_s_m_s']:.4g} m/s")
    top = dos["density_s"].max()
    ax.set_ylim(0, 1.3 * top if top > 0 else 1)
    star = summary["omega_star"]["omega_rad_s"]
    if star is not None:
        for a in (ax, bx):
            a.axvline(star, color="C3", ls=":", lw=1)
        ax.text(star, 1.15 * top, " omega*", color="C3")
    ax.set_ylabel("D(omega) [s/rad]")
    ax.set_title(f"{summary['method']}: {summary['modes_computed']} of {summary['dofs']} modes, "
                 f"p = {summary['pressure']:.3g} {summary['units']['pressure']}")
    ax.legend(fontsize=8)
    keep = modes["omega2_1_s2"] > summary["zero_tolerance_1_s2"]
    bx.semilogy(modes["omega_rad_s"][keep], modes["participation"][keep], ".", ms=2, color="C0")
    bx.set_xlabel("omega [rad/s]")
    bx.set_ylabel("participation ratio")
    fig.tight_layout()
    fig.savefig(dir_ / "dos.png", dpi=130)
    plt.close(fig)


if __name__ == "__main__":
    main()
