"""Draws the figures of `granpack sound` into its output directory: for each
pulse, the waveforms (each plane's mean displacement against time, offset by
its distance from the source: the arrival-time diagram) with the picked
first breaks and peaks and the line of the linear response's speed, and the
phase velocity against frequency (dispersion.csv).

Run by Debian's interpreter (CMake's GRANPACK_PYTHON): matplotlib, numpy.
Usage: plot_sound.py DIR   (DIR holds summary.json, waveforms_*.csv, arrivals.csv)
"""
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def waveforms(dir_, pulse, arrivals):
    data = np.genfromtxt(dir_ / pulse["waveforms"], delimiter=",", skip_header=1, ndmin=2)
    t = data[:, 0] * 1e6
    signals = data[:, 1:]
    name = Path(pulse["waveforms"]).stem.removeprefix("waveforms_")
    rows = [r for r in arrivals if r[0] == name]
    x = np.array([float(r[1]) for r in rows]) * 1e3
    spacing = (x[-1] - x[0]) / max(len(x) - 1, 1)
    scale = 0.8 * spacing / max(np.abs(signals).max(), 1e-300)
    fig, ax = plt.subplots(figsize=(6.4, 5.0))
    for k in range(signals.shape[1]):
        ax.plot(t, x[k] + scale * signals[:, k], color="0.2", lw=0.7)
    ax.plot([float(r[3]) * 1e6 for r in rows], x, "o", ms=3, color="C3", label="peak")
    ax.plot([float(r[2]) * 1e6 for r in rows], x, "s", ms=3, color="C0", label="first break")
    v = pulse["predicted_along_m_s"]
    t0 = float(rows[0][3]) * 1e6 - x[0] * 1e-3 / v * 1e6
    ax.plot(t0 + x * 1e-3 / v * 1e6, x, "--", color="C2", label=f"linear response, {v:.4g} m/s")
    ax.set_xlabel("time [us]")
    ax.set_ylabel("distance from the source [mm]")
    ax.set_title(f"{pulse['polarisation']} pulse, strain {pulse['strain']:.1e}: "
                 f"v = {pulse['speed_peak_m_s']:.4g} m/s (peak)")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(dir_ / f"waveforms_{name}.png", dpi=130)
    plt.close(fig)


def dispersion(dir_, summary):
    fig, ax = plt.subplots(figsize=(5.2, 3.8))
    for k, pulse in enumerate(summary["pulses"]):
        d = pulse["dispersion"]
        f = np.array([p["frequency_Hz"] for p in d]) * 1e-3
        v = np.array([p["phase_velocity_m_s"] for p in d])
        ax.plot(f, v, "o-", ms=3, color=f"C{k}", label=f"{pulse['polarisation']} {pulse['strain']:.0e}")
        ax.axhline(pulse["predicted_along_m_s"], color=f"C{k}", ls=":", lw=0.8)
    ax.set_xlabel("frequency [kHz]")
    ax.set_ylabel("phase velocity [m/s]")
    ax.set_title("dispersion (dotted: linear response)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(dir_ / "dispersion.png", dpi=130)
    plt.close(fig)


def main():
    dir_ = Path(sys.argv[1])
    summary = json.loads((dir_ / "summary.json").read_text())
    lines = (dir_ / "arrivals.csv").read_text().splitlines()[1:]
    arrivals = [line.split(",") for line in lines]
    for pulse in summary["pulses"]:
        waveforms(dir_, pulse, arrivals)
    dispersion(dir_, summary)


if __name__ == "__main__":
    main()
