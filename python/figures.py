#!/usr/bin/env python3
"""Figures and report of a `granpack reproduce` directory (docs/reproduce.md).

    /usr/bin/python3 python/figures.py DIR

Reads only DIR's CSV and JSON (docs/reproduce.md lists them) and writes
DIR/figures/<name>.png with the data behind each as DIR/figures/<name>.csv,
DIR/report.md (the PNGs by relative path) and DIR/report.html (one
self-contained file: the PNGs embedded, a table of contents).
A figure whose data the run does not have is left out, and the report says
why. The paper's numbers are in paper_table.PAPER; every other number comes
from the run's files.
"""
import base64
import csv
import html
import math
import os
import re
import shutil
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from paper_table import PAPER, table_rows  # noqa: E402
from reproduce_data import Run, alpha_key, read_csv, read_json  # noqa: E402
from paper_scale_estimate import paper_estimate  # noqa: E402


class Report:
    def __init__(self, run):
        self.run = run
        self.dir = run.path("figures")
        os.makedirs(self.dir, exist_ok=True)
        self.figures = []  # (name, caption)
        self.absent = []   # (name, why)

    def save(self, fig, name, caption, header, rows):
        fig.tight_layout()
        fig.savefig(os.path.join(self.dir, name + ".png"), dpi=110)
        plt.close(fig)
        with open(os.path.join(self.dir, name + ".csv"), "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(header)
            w.writerows(rows)
        self.figures.append((name, caption))

    def skip(self, name, why):
        self.absent.append((name, why))


def errorbar(ax, rows, label, **kw):
    """rows: (p_target, p_mean, p_se, mean, se, n)."""
    x = [r[1] for r in rows]
    y = [r[3] for r in rows]
    e = [r[4] or 0.0 for r in rows]
    ax.errorbar(x, y, yerr=e, fmt=kw.pop("fmt", "o"), capsize=3, label=label, **kw)


def guide(ax, xs, exponent, y0, label):
    """A power-law guide p^exponent through (xs[0], y0)."""
    if not xs or not y0:
        return
    lo, hi = min(xs), max(xs)
    ax.plot([lo, hi], [y0, y0 * (hi / lo) ** exponent], ":", color="gray")
    ax.annotate(label, (hi, y0 * (hi / lo) ** exponent), fontsize=8, color="gray")


def stat_rows(rows):
    return [[r[0], r[1], r[2], r[3], r[4], r[5]] for r in rows]


STAT_HEADER = ["p_target", "p_mean", "p_se", "mean", "se", "n_seeds"]


# --- coordination and packing fraction (Fig. 3a, b, c) -----------------
def fig_coord(rep, name, sweep, paper_keys, unit):
    run = rep.run
    s = run.sweeps.get(sweep)
    if not s:
        rep.skip(name, f"{sweep} was not run at scale {run.scale['name']}: {run.scale['note']}")
        return
    z = run.by_pressure(sweep, "Z_nonrattler")
    zall = run.by_pressure(sweep, "Z")
    phi = run.by_pressure(sweep, "phi")
    if not z:
        rep.skip(name, f"no converged packing in {sweep}")
        return
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    errorbar(a1, z, "Z without rattlers")
    errorbar(a1, zall, "Z (all grains)", fmt="s", alpha=0.6)
    errorbar(a2, phi, "phi")
    fit = next((f for f in s["fits"]), None)
    xs = [r[1] for r in z]
    grid = [min(xs) * (max(xs) / min(xs)) ** (k / 40) for k in range(41)] if len(xs) > 1 else xs
    for ax, curve, (off, sc, ex) in ((a1, "Z_nonrattler", ("Z_c", "p0", "a")), (a2, "phi", ("phi_c", "p1", "b"))):
        c = fit[curve] if fit else None
        if c and c.get("fitted"):
            ax.plot(grid, [c[off] + (p / c[sc]) ** c[ex] for p in grid], "-",
                    label=f"fit: {c[off]:.3f} + (p/{c[sc]:.3g})^{c[ex]:.2f}")
        if c and c.get("paper"):
            pp = c["paper"]
            ax.plot(grid, [pp[off] + (p / pp[sc]) ** pp[ex] for p in grid], "--",
                    label=f"paper: {pp[off]:g} + (p/{pp[sc]:.3g})^{pp[ex]:g}")
    # the compression path of the highest-pressure seed-1 run (dashed in Fig. 3a)
    top = max((r for r in run.runs(sweep) if r["seed"] == 1), key=lambda r: r["p_target"], default=None)
    traj = read_csv(run.path(sweep, "runs", top["name"], "trajectory.csv")) if top else None
    if traj:
        lo = min(xs) / 10  # the gas end of the path (p -> 0) would squeeze the measured range
        pts = [(float(t["p"]), float(t["Z_nonrattler"])) for t in traj if float(t["p"]) > lo]
        if pts:
            a1.plot([p for p, _ in pts], [q for _, q in pts], "-", lw=0.6, color="gray", alpha=0.6,
                    label=f"preparation path ({top['name']})")
    for ax, lab in ((a1, "Z"), (a2, "phi")):
        ax.set_xscale("log")
        ax.set_xlabel(f"p [{unit}]")
        ax.set_ylabel(lab)
        ax.legend(fontsize=7)
    a1.set_ylim(bottom=max(0.0, min(r[3] for r in z) - 1.0))
    rows = [[a[0], a[1], a[2], a[3], a[4], b[3], b[4], c[3], c[4], a[5]] for a, b, c in zip(z, zall, phi)]
    rep.save(fig, name, f"Z and phi versus p ({', '.join(paper_keys)}). {run.sweep_caption(sweep)}. "
             "Error bars: standard error over the seeds. Rattler rule: grains with fewer than D+1 contacts removed "
             "repeatedly (frictionless).",
             ["p_target", "p_mean", "p_se", "Z_nonrattler", "Z_nonrattler_se", "Z", "Z_se", "phi", "phi_se", "n_seeds"],
             rows)


# --- moduli versus pressure (Figs. 4, 5, 6, 9; velocities) -----
def moduli_caption(run, sweep="sweep3d"):
    return (f"{run.sweep_caption(sweep)}. Moduli: exact static linear response (granpack moduli --method linear, "
            "stress-strain B moduli, rattlers removed); error bars: standard error over the seeds")


def fig_exp(rep):
    run = rep.run
    for panel, field, label in (("exp_a", "K", "K"), ("exp_b", "mu", "mu")):
        md = run.moduli_by_pressure("sweep3d", 1.0, field)
        if not md:
            rep.skip(panel, "no linear-response moduli (stage moduli)")
            continue
        emt = run.emt_by_pressure("sweep3d", 1.0, field)
        corr = run.corrected_curve(3, "own_fit", 1.0)
        corr_p = run.corrected_curve(3, "paper_fit", 1.0)
        idx = 1 if field == "K" else 2
        fig, ax = plt.subplots(figsize=(6, 4.5))
        errorbar(ax, md, "MD (linear response), alpha = 1")
        if emt:
            ax.plot([r[1] for r in emt], [r[3] for r in emt], "^--", label="EMT (packing's p, phi, Z)")
        if corr:
            ax.plot([c[0] for c in corr], [c[idx] for c in corr], "-", label="corrected EMT (run's Z(p), phi(p))")
        if corr_p:
            ax.plot([c[0] for c in corr_p], [c[idx] for c in corr_p], "-.", label="corrected EMT (paper's fits)")
        gap_text = draw_gap_emt(rep, ax, md) if field == "K" else ""
        xs = [r[1] for r in md]
        guide(ax, xs, 1 / 3, md[0][3] * 0.5, "p^(1/3)")
        guide(ax, xs, 5 / 9, md[0][3] * 0.25, "p^(5/9)")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("p [Pa]")
        ax.set_ylabel(f"{label} [Pa]")
        ax.legend(fontsize=7)
        rows = [r + [e[3] if e else ""] for r, e in zip(stat_rows(md), emt + [None] * (len(md) - len(emt)))]
        rep.save(fig, panel, f"{'Bulk' if field == 'K' else 'Shear'} modulus versus pressure (Fig. 4"
                 f"{'a' if field == 'K' else 'b'}), alpha = 1, with EMT (Eqs. (12), (14)) and corrected EMT. "
                 + gap_text + "The paper's experimental points are not part of this reproduction. " + moduli_caption(run),
                 STAT_HEADER + ["emt"], rows)


def loglog_interpolate(points, x):
    """y at x on the polyline through points [(x, y)] (sorted by x) in ln-ln, clamped to its ends."""
    x = min(max(x, points[0][0]), points[-1][0])
    for (x0, y0), (x1, y1) in zip(points, points[1:]):
        if x <= x1:
            t = math.log(x / x0) / math.log(x1 / x0) if x1 > x0 else 0.0
            return y0 * (y1 / y0) ** t
    return points[-1][1]


def gap_side(curve, md):
    """Where the gap-EMT curve lies against the MD K: 'above' or 'below' at every pressure, else 'on both sides'."""
    pts = [(j["inputs"]["p"], j["moduli"]["K"]) for j in curve]
    above = [loglog_interpolate(pts, r[1]) > r[3] for r in md]
    return "above" if all(above) else ("below" if not any(above) else "on both sides of")


def draw_gap_emt(rep, ax, md):
    """The gap EMT's K(p) (Eqs. (36), (37)) with a_1 R fitted to the MD K of md (rows of moduli_by_pressure), and
    the caption's sentence on it: how well the one-parameter fit follows the MD points and the Z it implies."""
    run = rep.run
    curve = run.gap_curve()
    if not curve:
        few = len(md) < 2
        rep.skip("exp_a (gap EMT curve)",
                 f"the fit of a_1 R needs linear-response K at two pressures or more; this run has it at {len(md)}"
                 if few else "the theory stage has no gap-EMT result (theory/gap_3d)")
        return ""
    fit, top = curve[0]["fit"], curve[-1]
    ax.plot([j["inputs"]["p"] for j in curve], [j["moduli"]["K"] for j in curve], "--", color="C5",
            label=f"gap EMT, a_1 R = {fit['a1R']:.3g} (fitted to MD K)")
    packings = sum(r[5] for r in md)
    rms = math.sqrt(fit["chi2_relative"] / packings)
    sigma = fit["sigma_a1"] * top["inputs"]["radius"]
    # a_1 >= 0: an MD K below the Z_c curve leaves the fit at the bound, where it has no 1-sigma
    value = f"{fit['a1R']:.3g} ± {sigma:.2g}" if sigma > 0 else f"{fit['a1R']:.3g} (no 1-sigma: at the bound a_1 R >= 0)"
    text = (f"Gap EMT (Eqs. (35)-(37); Z_c = {top['inputs']['Z_c']:g} and phi_nr = {top['inputs']['phi']:.4f}, the non-rattlers' solid fraction, held "
            f"fixed): a_1 R = {value} fitted to the MD K of {packings} packings"
            f"{'' if fit['converged'] else ' (the fit did not converge)'}; rms relative deviation {100 * rms:.1f} %, "
            f"the curve lies {gap_side(curve, md)} the MD K at the {len(md)} pressures")
    z_md = run.by_pressure("sweep3d", "Z_nonrattler")
    if z_md and math.isclose(z_md[-1][0], top["inputs"]["p"], rel_tol=1e-6):  # the model's Z against the packings'
        text += (f"; the fitted gaps imply Z = {top['Z']:.2f} at {top['inputs']['p']:g} Pa, where the packings have "
                 f"Z = {z_md[-1][3]:.2f} (without rattlers)")
    return text + ". "


def fig_mu13(rep, name, sweep, dim, field, unit):
    run = rep.run
    md = run.moduli_by_pressure(sweep, 1.0, field)
    if not md:
        rep.skip(name, f"no linear-response moduli for {sweep}")
        return
    emt = run.emt_by_pressure(sweep, 1.0, field)
    idx = 1 if field == "K" else 2
    fig, ax = plt.subplots(figsize=(6, 4.5))
    scaled = [(r[0], r[1], r[2], r[3] / r[1] ** (1 / 3), (r[4] or 0) / r[1] ** (1 / 3), r[5]) for r in md]
    errorbar(ax, scaled, "MD (linear response), alpha = 1")
    if emt:
        ax.plot([r[1] for r in emt], [r[3] / r[1] ** (1 / 3) for r in emt], "^--", label="EMT")
    for src, style, lab in (("own_fit", "-", "corrected EMT (run's fits)"), ("paper_fit", "-.", "corrected EMT (paper's fits)")):
        c = run.corrected_curve(dim, src, 1.0)
        if c:
            ax.plot([x[0] for x in c], [x[idx] / x[0] ** (1 / 3) for x in c], style, label=lab)
    xs = [r[1] for r in md]
    guide(ax, xs, 5 / 9 - 1 / 3, scaled[0][3] * 0.8, "p^(5/9) / p^(1/3)")
    ax.set_xscale("log")
    ax.set_xlabel(f"p [{unit}]")
    ax.set_ylabel(f"{field} / p^(1/3) [{unit}^(2/3)]")
    ax.legend(fontsize=7)
    paper_figure = ("Fig. 5" if dim == 3 else "Fig. 13") + ("a" if field == "K" else "b")
    rep.save(fig, name, f"{field} / p^(1/3) versus p ({dim}D, {paper_figure}), alpha = 1: EMT is a horizontal line; the "
             "corrected EMT uses Z(p), phi(p). " + moduli_caption(run, sweep), STAT_HEADER, stat_rows(scaled))


def fig_kovermu(rep):
    run = rep.run
    km = run.moduli_by_pressure("sweep3d", 1.0, "K_over_mu")
    if not km:
        rep.skip("kovermu", "no linear-response moduli")
        return
    r1 = run.reference_run()
    e = run.emt("sweep3d", r1["name"], 1.0) if r1 else None
    fig, ax = plt.subplots(figsize=(6, 4))
    errorbar(ax, km, "MD (linear response), alpha = 1")
    xs = [r[1] for r in km]
    if e:
        ax.axhline(e["closed_form"]["K_over_mu"], ls="--", color="C1",
                   label=f"EMT {e['closed_form']['K_over_mu']:.3f} (Eq. (17))")
    pk = PAPER["K_over_mu_md"]
    ax.axhspan(pk[1] - pk[2], pk[1] + pk[2], color="gray", alpha=0.2, label="paper's MD: 1.05 +- 0.05")
    ax.set_xscale("log")
    ax.set_xlim(min(xs) / 2, max(xs) * 2)
    ax.set_xlabel("p [Pa]")
    ax.set_ylabel("K / mu")
    ax.legend(fontsize=7)
    rep.save(fig, "kovermu", "K/mu versus p (Fig. 6). " + moduli_caption(run), STAT_HEADER, stat_rows(km))


# --- beyond the paper: frictional packings measured as they are ---------
# The experiments' K/mu on glass beads (Domenico; Yin), Sec. IV D; the
# standard isotropic formula turns it into nu (docs/physics.md).
EXPERIMENT_K_OVER_MU = (1.1, 1.3)


def poisson_standard(k_over_mu):
    return (3 * k_over_mu - 2) / (2 * (3 * k_over_mu + 1))


def friction_panel(ax, frictional, frictionless, ylabel, band, band_label):
    """One ratio against p: the frictional packings, the frictionless ones, the experiments' band."""
    errorbar(ax, frictional, "frictional (own springs)", color="C0")
    if frictionless:
        errorbar(ax, frictionless, "frictionless (alpha = 1)", color="C1", fmt="s", mfc="none")
    ax.axhspan(*band, color="green", alpha=0.15, label=band_label)
    ax.set_xscale("log")
    ax.set_xlabel("p [Pa]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7)


def fig_friction(rep):
    run = rep.run
    fields = ("K", "mu", "K_over_mu", "poisson")
    fr = {f: run.moduli_by_pressure("sweep_friction", 1.0, f) for f in fields}
    if not fr["K"]:
        rep.skip("friction_moduli", "no linear-response moduli of frictional packings (the frictional sweep, or its "
                 "moduli, did not run)")
        return
    fl = {f: run.moduli_by_pressure("sweep3d", 1.0, f) for f in fields}
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(13, 4))
    errorbar(a, fr["K"], "K, frictional (own springs)", color="C0")
    errorbar(a, fr["mu"], "mu, frictional (own springs)", color="C3")
    if fl["K"]:
        errorbar(a, fl["K"], "K, frictionless (alpha = 1)", color="C0", fmt="s", mfc="none")
        errorbar(a, fl["mu"], "mu, frictionless (alpha = 1)", color="C3", fmt="s", mfc="none")
    a.set_xscale("log")
    a.set_yscale("log")
    a.set_xlabel("p [Pa]")
    a.set_ylabel("modulus [Pa]")
    a.legend(fontsize=7)
    lo, hi = EXPERIMENT_K_OVER_MU
    pk = PAPER["K_over_mu_md"]
    b.axhspan(pk[1] - pk[2], pk[1] + pk[2], color="gray", alpha=0.2, label="paper's MD: 1.05 +- 0.05")
    friction_panel(b, fr["K_over_mu"], fl["K_over_mu"], "K / mu", (lo, hi), f"experiments (glass beads): {lo} - {hi}")
    band = (poisson_standard(lo), poisson_standard(hi))
    friction_panel(c, fr["poisson"], fl["poisson"], "Poisson ratio (3K - 2mu) / (2(3K + mu))", band,
                   f"experiments: {band[0]:.2f} - {band[1]:.2f}")
    rows = [[r[0], r[1], r[2]] + [x for f in fields for x in next(((q[3], q[4]) for q in fr[f] if q[0] == r[0]), (None, None))]
            + [r[5]] for r in fr["K"]]
    header = ["p_target", "p_mean", "p_se"] + [x for f in fields for x in (f, f + "_se")] + ["n_seeds"]
    rep.save(fig, "friction_moduli",
             "Beyond the paper (Sec. IV D): the moduli of frictional packings measured as they are, with their own tangential "
             "forces and springs (docs/linear_response.md \"Frictional packings\"; stick response), against pressure, "
             "beside the frictionless ones at alpha = 1. The paper's open problem: its simulations give "
             "K/mu about 1.05, the experiments on glass beads 1.1 - 1.3 (Domenico; Yin), nu about 0.15 - 0.19 by the "
             "standard formula (the paper's 0.28 comes from its misprinted Eq. (18), docs/physics.md). "
             + moduli_caption(run, "sweep_friction"), header, rows)


def fig_gamma(rep):
    run = rep.run
    mu1 = run.moduli_by_pressure("sweep3d", 1.0, "mu")
    mu0 = run.moduli_by_pressure("sweep3d", 0.0, "mu")
    if not mu1:
        rep.skip("gamma", "no linear-response moduli")
        return
    fig, ax = plt.subplots(figsize=(6, 4.5))
    errorbar(ax, mu1, "alpha = 1")
    pos0 = [r for r in mu0 if r[3] > 0]
    if pos0:
        errorbar(ax, pos0, "alpha = 0", fmt="s")
    xs = [r[1] for r in mu1]
    guide(ax, xs, 1 / 3, mu1[0][3] * 0.5, "p^(1/3)")
    if pos0:
        guide(ax, xs, 2 / 3, pos0[0][3] * 2, "p^(2/3)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("p [Pa]")
    ax.set_ylabel("mu [Pa]")
    ax.legend(fontsize=7)
    dropped = len(mu0) - len(pos0)
    rows = [r + ["1"] for r in stat_rows(mu1)] + [r + ["0"] for r in stat_rows(mu0)]
    rep.save(fig, "gamma", "Shear modulus versus p at alpha = 1 and alpha = 0 (Fig. 9) with p^(1/3) and p^(2/3) "
             f"guides{'; %d alpha = 0 point(s) with mean mu <= 0 not drawn on the log axis (in the CSV)' % dropped if dropped else ''}. "
             + moduli_caption(run), STAT_HEADER + ["alpha"], rows)


def fig_velocities(rep):
    run = rep.run
    vp = run.moduli_by_pressure("sweep3d", 1.0, "v_p")
    vs = run.moduli_by_pressure("sweep3d", 1.0, "v_s")
    if not vp:
        rep.skip("velocities", "no linear-response moduli")
        return
    evp = run.emt_by_pressure("sweep3d", 1.0, "v_p")
    evs = run.emt_by_pressure("sweep3d", 1.0, "v_s")
    pulses = run.sound_pulses()
    fig, ax = plt.subplots(figsize=(6, 4.5))
    errorbar(ax, vp, "v_p, MD")
    errorbar(ax, vs, "v_s, MD", fmt="s")
    if evp:
        ax.plot([r[1] for r in evp], [r[3] for r in evp], "--", label="v_p, EMT")
        ax.plot([r[1] for r in evs], [r[3] for r in evs], "-.", label="v_s, EMT")
    for pol, marker, label in (("longitudinal", "^", "v_p, pulse"), ("transverse", "v", "v_s, pulse")):
        pts = [r for r in pulses if r[1] == pol]
        if pts:
            ax.plot([r[0] for r in pts], [r[2] for r in pts], marker, ms=8, mfc="none", label=label)
    guide(ax, [r[1] for r in vp], 0.25, vp[0][3] * 0.6, "p^(1/4), experiments")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("p [Pa]")
    ax.set_ylabel("wave speed [m/s]")
    ax.legend(fontsize=7)
    rows = [r + ["v_p", "moduli"] for r in stat_rows(vp)] + [r + ["v_s", "moduli"] for r in stat_rows(vs)]
    rows += [[r[0], r[0], None, r[2], None, 1, "v_p" if r[1] == "longitudinal" else "v_s",
              "pulse (linear response along it %.6g)" % r[3]] for r in pulses]
    sound = run.scale.get("N_sound", 0)
    pulse_caption = (f" Pulses (docs/sound.md): N = {sound}, a {run.scale['sound_aspect']:g} x 1 x 1 cell, alpha = 1, "
                     f"wavelength {run.scale['sound_wavelength_diameters']:g} diameters, peak arrival times; their "
                     "speeds are those along the pulse of a finite sample." if pulses else " No sound pulses were run.")
    rep.save(fig, "velocities", "Sound speeds v_p = sqrt((K + 4mu/3)/rho), v_s = sqrt(mu/rho), rho = phi rho_g "
             "(Eqs. (1), (2)) from the moduli at alpha = 1, from EMT, and from pulses through long packings; the "
             "dotted line is the slope p^(1/4) of the experiments on glass beads (Fig. 2)." + pulse_caption + " "
             + moduli_caption(run), STAT_HEADER + ["speed", "source"], rows)


# --- alpha dependence at the reference pressure (Figs. 7, 12) --------
def fig_alpha(rep):
    run = rep.run
    ref = run.reference_runs()
    alphas = run.scale["reference_alphas"]
    if not ref:
        rep.skip("alpha", "no converged packing at the reference pressure")
        return
    dyn = read_json(run.path("moduli_dynamic", "summary.json"))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    rows = []
    for ax, field in zip(axes, ("K", "mu")):
        series = {"MD (linear response)": field, "MD AM (affine)": field + "_affine"}
        for k, (label, f) in enumerate(series.items()):
            pts = []
            for a in alphas:
                m, se, n = run.at_reference(f"linear/{alpha_key(a)}/{f}")
                if m is not None:
                    pts.append((a, m, se or 0.0, n))
                    rows.append([field, label, a, m, se, n])
            ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt="os"[k] + "-",
                        capsize=3, label=label)
        pts = []
        for a in alphas:
            m, se, n = run.at_reference(f"emt/{alpha_key(a)}/{field}")
            if m is not None:
                pts.append((a, m))
                rows.append([field, "EMT", a, m, se, n])
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "^--", label="EMT")
        if dyn and "dynamic" in dyn:
            d = dyn["dynamic"]
            xs = [(float(a), v[field], v[field + "_affine"]) for a, v in d.items() if isinstance(v.get(field), (int, float))]
            ax.plot([x[0] for x in xs], [x[1] for x in xs], "D", ms=8, mfc="none", label="MD (strain steps, seed 1)")
            ax.plot([x[0] for x in xs], [x[2] for x in xs], "x", ms=8, label="MD AM (strain steps, seed 1)")
            rows += [[field, "strain steps", x[0], x[1], "", 1] for x in xs]
            rows += [[field, "strain steps affine", x[0], x[2], "", 1] for x in xs]
        ax.set_xlabel("alpha")
        ax.set_ylabel(f"{field} [Pa]")
        ax.legend(fontsize=7)
    p = run.scale["reference_pressure_Pa"]
    rep.save(fig, "alpha", f"K(alpha) and mu(alpha) at p = {p:g} Pa (Fig. 7): MD (relaxed), MD AM (affine, before "
             f"relaxation) and EMT with k_t -> alpha k_t; {len(ref)} seed(s). " + moduli_caption(run),
             ["modulus", "series", "alpha", "mean", "se", "n_seeds"], rows)


def fig_theory(rep):
    run = rep.run
    ref = run.reference_runs()
    js = [run.theory("sweep3d", r["name"], "single_particle.json") for r in ref]
    js = [j for j in js if j]
    if not js:
        rep.skip("theory", "no single-particle result (stage theory)")
        return
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    rows = []
    alphas = [x["alpha"] for x in js[0]["results"]]
    for ax, field in zip(axes, ("K", "mu")):
        for key, label, style in ((field, "single-particle relaxation", "o-"), (field + "_affine", "affine", "s--"),
                                  (field + "_emt", "EMT", "^:")):
            pts = []
            for a in alphas:
                m, se, n = run.at_reference(f"single_particle/{alpha_key(a)}/{key}")
                pts.append((a, m, se or 0.0))
                rows.append([field, label, a, m, se, n])
            ax.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts], fmt=style, capsize=3,
                        label=label)
        ax.set_xlabel("alpha")
        ax.set_ylabel(f"{field} [Pa]")
        ax.legend(fontsize=7)
    rep.save(fig, "theory", "Single-particle relaxation theory (Eqs. (53)-(60), Fig. 12) on the non-rattler grains "
             f"and contacts of the {len(js)} packing(s) at p = {run.scale['reference_pressure_Pa']:g} Pa, with its "
             "affine limit and EMT; compare with Fig. 7.", ["modulus", "series", "alpha", "mean", "se", "n"], rows)


def fig_nonaffine(rep):
    run = rep.run
    traces = read_csv(run.path("moduli_dynamic", "traces.csv"))
    dyn = read_json(run.path("moduli_dynamic", "summary.json"))
    if not traces or not dyn:
        rep.skip("nonaffine", "the strain-step stage (moduli_dynamic) has no result")
        return
    shear = [t for t in traces if t["test"].startswith("simple") and t["sign"] == "1" and t["G"]]
    if not shear:
        rep.skip("nonaffine", "traces.csv has no simple-shear trace")
        return
    fig, ax = plt.subplots(figsize=(6, 4.5))
    rows = []
    for key in sorted({(t["alpha"], t["strain"], t["test"]) for t in shear}):
        pts = [(float(t["time_s"]), float(t["G"])) for t in shear if (t["alpha"], t["strain"], t["test"]) == key]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "-", label=f"alpha {key[0]}, {key[2]}, d = {float(key[1]):g}")
        rows += [[key[0], key[1], key[2], p[0], p[1]] for p in pts]
    ax.set_xscale("symlog", linthresh=max(1e-9, min(p[0] for p in pts if p[0] > 0) if any(p[0] > 0 for p in pts) else 1e-9))
    ax.set_xlabel("t after the step [s]")
    ax.set_ylabel("G(t) = sigma_12(t) / (2 d) [Pa]")
    ax.legend(fontsize=6)
    rep.save(fig, "nonaffine", "Relaxation of the shear stress after an affine simple-shear step (Fig. 8): "
             "A->B the affine step, B->C the relaxation at fixed cell; G(t) = sigma_12(t)/(2d). Seed-1 packing at "
             f"p = {run.scale['reference_pressure_Pa']:g} Pa, strain d = {dyn['strains']}, relaxation to "
             f"{dyn['relative_tolerance']:g} of the unbalanced force right after the step (granpack moduli --method "
             "dynamic).", ["alpha", "strain", "test", "time_s", "G_Pa"], rows)


# --- microstructure (Figs. 10, 11; distributions) ----------------------
def fig_zeta(rep):
    run = rep.run
    z = read_csv(run.path("analyze", "3d", "zeta.csv"))
    if not z:
        rep.skip("zeta", analyze_absent(run))
        return
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    x = [float(r["zeta_over_mean_f"]) for r in z]
    a1.plot(x, [float(r["mu"]) for r in z], "o-")
    a2.plot(x, [float(r["Z"]) for r in z], "o-")
    a1.set_xlabel("zeta / <F>")
    a1.set_ylabel("mu of the zeta-network [Pa]")
    a2.set_xlabel("zeta / <F>")
    a2.set_ylabel("Z of the zeta-network")
    rep.save(fig, "zeta", "Shear modulus and coordination of the zeta-network (forces below zeta; Eq. (52), Fig. 10) "
             f"of the seed-1 packing at p = {run.scale['reference_pressure_Pa']:g} Pa (granpack analyze --zeta).",
             ["zeta_over_mean_f", "Z", "mu"], [[r["zeta_over_mean_f"], r["Z"], r["mu"]] for r in z])


def analyze_absent(run):
    st = run.stages.get("analyze") or {}
    if st.get("unavailable"):
        return f"the analyze stage is not available: {st['unavailable']}"
    return "the analyze stage has no result for this packing"


def uniaxial_absent(run):
    """Why the run has no frictional packing under uniaxial compression."""
    if not run.scale.get("N_uniaxial"):
        return "this scale prepares no frictional packing under uniaxial compression"
    s = run.uniaxial
    if s is None:
        return "the uniaxial stage has not finished"
    if not s.get("converged"):
        return (f"the uniaxial preparation did not converge ({s.get('diagnosis') or 'see logs/uniaxial.log'}), "
                "so its chains are not drawn")
    return analyze_absent(run)


def fig_chains(rep):
    run = rep.run
    found = False
    uniaxial = ""
    u = run.uniaxial
    if u is not None:
        uniaxial = (f"N = {u['N']}, {u['contact_law']}, sigma_zz = {u['p_target']:g} Pa, phi = {u['phi']:.4f}, "
                    f"Z without rattlers = {u['Z_nonrattler']:.2f}; ")
    for sub, name, text in (("uniaxial", "chains_a", "frictional 3D packing under uniaxial compression near jamming, "
                             f"{uniaxial}maximum-force paths spanning it along z (Fig. 11a)"),
                            ("3d", "chains_b", "isotropic 3D packing, forces larger than the mean (Fig. 11b)"),
                            ("2d", "chains_c", "2D packing (Fig. 11c)")):
        src = run.path("analyze", sub, "chains.png")
        if os.path.exists(src):
            shutil.copyfile(src, os.path.join(rep.dir, name + ".png"))
            rep.figures.append((name, f"Force chains: {text}; rendered by granpack analyze --chains "
                                      f"(ParaView/OVITO files: analyze/{sub}/chains.vtk, network.vtk)."))
            found = True
        else:
            rep.skip(name, uniaxial_absent(run) if sub == "uniaxial" else analyze_absent(run))
    return found


def fig_distributions(rep):
    run = rep.run
    r1 = run.reference_run()
    ps = run.prepare_summary("sweep3d", r1["name"]) if r1 else None
    if not ps:
        rep.skip("distributions", "no packing at the reference pressure")
        return
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    h = ps["contacts_per_grain_histogram"]
    total = sum(h)
    a1.bar(range(len(h)), [c / total for c in h])
    a1.set_xlabel("contacts per grain k")
    a1.set_ylabel("fraction of grains")
    fd = ps["force_distribution"]
    x = [(k + 0.5) * fd["bin_width"] for k in range(len(fd["density"]))]
    a2.semilogy(x, [d if d > 0 else float("nan") for d in fd["density"]], "o-")
    a2.set_xlabel("f / <f>")
    a2.set_ylabel("P(f / <f>)")
    rows = [["k", k, c / total] for k, c in enumerate(h)] + [["f_over_mean", xi, d] for xi, d in zip(x, fd["density"])]
    rep.save(fig, "distributions", f"Contacts per grain (all grains; the rattlers are the k < 4) and normal-force "
             f"distribution of the seed-1 packing at p = {run.scale['reference_pressure_Pa']:g} Pa "
             f"(N = {ps['N']}, Z without rattlers {ps['Z_nonrattler']:.3f}; prepare summary.json).",
             ["series", "x", "value"], rows)


# --- report ------------------------------------------------------------------
def fmt_num(v, s=None):
    if v is None:
        return "-"
    if isinstance(v, tuple):
        return f"{v[0]:g} - {v[1]:g}"
    text = f"{v:.4g}"
    if s:
        text += f" ± {s:.2g}"
    return text


def finite_size_rows(run):
    """Z, phi, K, mu at the reference pressure: N = N_finite_size against the main N."""
    out = []
    for label, quantity in (("Z without rattlers", "Z_nonrattler"), ("phi", "phi"), ("K (alpha = 1) [Pa]", "linear/1/K"),
                            ("mu (alpha = 1) [Pa]", "linear/1/mu"), ("mu (alpha = 0) [Pa]", "linear/0/mu")):
        a = run.at_reference(quantity, "sweep3d")
        b = run.at_reference(quantity, "finite_size")
        dev = None
        if a[0] is not None and b[0] is not None:
            comb = math.hypot(a[1] or 0, b[1] or 0)
            dev = (b[0] - a[0]) / comb if comb else None
        out.append((label, a, b, dev))
    return out


def structure_section(run):
    """Every packing's structure as prepare measured it (docs/analysis.md "Structure")."""
    rows = []
    for sweep in ("sweep3d", "sweep2d", "finite_size", "sweep_friction"):
        for r in (run.sweeps.get(sweep) or {}).get("runs", []):
            rows.append((sweep, r["name"], run.prepare_summary(sweep, r["name"])))
    rows.append(("uniaxial", "uniaxial", run.uniaxial))
    folder = run.path("sound_packings")
    for name in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        rows.append(("sound_packings", name, read_json(os.path.join(folder, name, "summary.json"))))
    rows = [(sweep, name, s) for sweep, name, s in rows if s and "order" in s]
    if not rows:
        return []
    crystalline = [name for _, name, s in rows if s["structure"] == "crystalline"]
    order = rows[0][2]["order"]
    md = ["", "## Structure of the packings", "",
          f"{len(rows)} packings, {len(rows) - len(crystalline)} amorphous"
          + (f", crystalline: {', '.join(crystalline)}" if crystalline else "") + ". A packing is crystalline above a "
          f"crystal-like fraction of {order['crystalline_above']:g} (ten Wolde's bond criterion on psi6 in 2D, q6 in 3D, "
          f"neighbours within {order['neighbour_reach']:g} (R_i + R_j); docs/analysis.md \"Structure\"); the global order is "
          "|<psi6>| in 2D, Q6 in 3D, of order N^(-1/2) without long-range order.", "",
          "| sweep | packing | structure | crystal-like fraction | global order | mean local order |",
          "| --- | --- | --- | --- | --- | --- |"]
    for sweep, name, s in rows:
        o = s["order"]
        md.append(f"| {sweep} | {name} | {s['structure']} | {o['crystal_like_fraction']:.3f} | {o['global_order']:.3f} | "
                  f"{o['mean_local_order']:.3f} |")
    return md


def write_report(rep, rows):
    run = rep.run
    sc = run.scale
    summary = read_json(run.path("summary.json"))
    md = [f"# granpack reproduction of Makse, Gland, Johnson, Schwartz, PRE 70, 061302 (2004)", "",
          f"Scale **{sc['name']}**: {sc['note']}.", "",
          f"- 3D: {run.sweep_caption('sweep3d')}", f"- 2D: {run.sweep_caption('sweep2d')}",
          f"- finite-size check: {run.sweep_caption('finite_size')}",
          f"- frictional (Fig. 3b): {run.sweep_caption('sweep_friction')}",
          f"- linear-response moduli at alpha = {sc['alphas']} (reference pressure: {sc['reference_alphas']}); "
          f"strain steps at alpha = {sc['dynamic_alphas']}, d = {sc['dynamic_strain']:g}; {sc['preparation']}.", ""]
    md += ["## Stages", "", "| stage | status | jobs | failed | wall time of its last run [s] |", "| --- | --- | --- | --- | --- |"]
    for sid in run.plan["stages"]:
        st = run.stages.get(sid) or {}
        if sid == "figures":  # this stage: the report is its last step
            md.append(f"| {sid} | completed (wrote this report) | 1 | 0 | - |")
            continue
        status = ("unavailable: " + st["unavailable"]) if st.get("unavailable") else (
            "completed" if st.get("completed") else "not finished")
        md.append(f"| {sid} | {status} | {st.get('jobs', '-')} | {len(st.get('failed_jobs', []))} | "
                  f"{st['wall_s']:.1f} |" if "wall_s" in st else f"| {sid} | {status} | - | - | - |")
    if summary and summary.get("scale", {}).get("name") == sc["name"]:
        md.append(f"\nWall time of the previous `granpack reproduce` invocation into this directory: "
                  f"{summary['wall_s']:.0f} s.")
    md += ["", "## Paper vs granpack", "",
           "Paper values: docs/physics.md \"What the paper reports\" (constants in python/paper_table.py). "
           "granpack values: read from this run's JSON "
           "(column 'from'); ± is the standard error over the seeds or the fit's 1-sigma. Deviation in units of the "
           "combined uncertainty; 'agree' means within 2 sigma. Rows without any uncertainty give the relative "
           "difference only.", "",
           "| quantity | paper | where | granpack | from | agree / disagree |", "| --- | --- | --- | --- | --- | --- |"]
    for r in rows:
        paper = fmt_num(r["paper"], r["paper_sigma"]) + (" (lower bound)" if r["kind"] == "greater" else "")
        ours = fmt_num(r["granpack"], r["granpack_sigma"]) if r["granpack"] is not None else f"- ({r['note'] or 'not measured'})"
        md.append(f"| {r['quantity']} | {paper} | {r['where']} | {ours} | {r['source']} | {r['verdict']} |")
    dis = [r for r in rows if r["verdict"].startswith("disagree")]
    md += ["", "### Disagreements", ""]
    md += [f"- **{r['quantity']}**: paper {fmt_num(r['paper'], r['paper_sigma'])}, granpack "
           f"{fmt_num(r['granpack'], r['granpack_sigma'])} -> {r['verdict']}. "
           + (f"{r['comment'][0].upper() + r['comment'][1:]}." if r["comment"] else "Not explained.") for r in dis] or [
               "- none at 2 sigma."]
    md += ["", f"How to read these: granpack's uncertainties are standard errors over {sc['seeds']} seed(s) (a two-seed "
           "standard error is itself uncertain by about 70 %) or fit sigmas, at N = " + str(sc["N"]) + "; where the paper "
           "quotes no uncertainty the deviation uses granpack's alone, so 'disagree' there means 'differs by more than "
           "granpack's statistical error', and the relative difference is the better guide. Systematic differences "
           "from the paper's runs (N = 10000, damped dynamics, its pressure range) are not in any sigma."]
    by_key = {r["key"]: r for r in rows}
    k_mu, nu_std, nu_pr = (by_key.get(k, {}).get("granpack") for k in ("K_over_mu_md", "poisson_md_standard",
                                                                       "poisson_md_printed"))
    measured = (f" granpack's packings have K/mu = {k_mu:.3f}, for which the standard relation gives nu = {nu_std:.3f} "
                f"and the printed one {nu_pr:.3f} (the rows above, both from `granpack moduli`)."
                if None not in (k_mu, nu_std, nu_pr) else "")
    md += ["", "The Poisson ratio is shown with both formulas (docs/physics.md \"The paper's misprints and how "
           "granpack reads them\"): the standard isotropic relation "
           "nu = (3K - 2mu)/(2(3K + mu)) and the paper's printed form with K - mu/3 in the denominator. The paper's "
           "nu ~ 0.27 at K/mu ~ 1.05 is consistent only with the printed (misprinted) form." + measured, ""]
    md += ["## Finite-size check", "", f"At p = {sc['reference_pressure_Pa']:g} Pa: N = {sc['N_finite_size']} against "
           f"N = {sc['N']} (mean ± SE over the seeds; deviation in combined standard errors).", "",
           f"| quantity | N = {sc['N']} | N = {sc['N_finite_size']} | difference [sigma] |", "| --- | --- | --- | --- |"]
    for label, a, b, dev in finite_size_rows(run):
        md.append(f"| {label} | {fmt_num(a[0], a[1])} | {fmt_num(b[0], b[1])} | "
                  f"{'%+.1f' % dev if dev is not None else '-'} |")
    md += structure_section(run)
    md += ["", "## Figures", "", "Each figure with the paper's figure and equations it stands for, and the rows of "
           "the table above that concern them.", ""]
    for name, cap in rep.figures:
        refs = paper_references(cap)
        md += [f"### {name}" + (f": {compact_references(refs)}" if refs else ""), "", f"![{name}](figures/{name}.png)", "", cap,
               f"Data: figures/{name}.csv" if os.path.exists(os.path.join(rep.dir, name + ".csv")) else "", ""]
        mine = [r for r in rows if set(refs) & set(paper_references(r["where"]))]
        if mine:
            md += ["| quantity | paper | granpack | agree / disagree |", "| --- | --- | --- | --- |"]
            md += [f"| {r['quantity']} | {fmt_num(r['paper'], r['paper_sigma'])} | "
                   f"{fmt_num(r['granpack'], r['granpack_sigma']) if r['granpack'] is not None else '-'} | {r['verdict']} |"
                   for r in mine] + [""]
    md += ["## Figures not produced", ""]
    md += [f"- {n}: {why}" for n, why in rep.absent] or ["- none"]
    est = paper_estimate(run)
    md += ["", "## Wall time of --scale paper (an estimate, not a measurement)", "", est, ""]
    md[1:1] = [""] + table_of_contents(md)
    with open(run.path("report.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    write_html(run, md)


def paper_references(text):
    """The paper's figures, equations and sections a text names: "Fig. 3a", "Figs. 4-7" (each), "Eq. (29)",
    "Eqs. (53)-(60)", "Sec. IV D"."""
    refs = []
    for first, last, panel in re.findall(r"Figs?\. (\d+)(?:-(\d+))?([a-c]?)", text):
        refs += [f"Fig. {n}{panel if not last else ''}" for n in range(int(first), int(last or first) + 1)]
    for group in re.findall(r"Eqs?\. ((?:\([A-E]?\d+\)(?:, |-)?)+)", text):
        numbers = re.findall(r"\(([A-E]?\d+)\)", group)
        if "-" in group and len(numbers) == 2 and numbers[0].isdigit() and numbers[1].isdigit():
            numbers = [str(n) for n in range(int(numbers[0]), int(numbers[1]) + 1)]
        refs += [f"Eq. ({n})" for n in numbers]
    refs += [f"Sec. {s}" for s in re.findall(r"Sec\. ([IVX]+(?: [A-H]\b)?)", text)]
    return list(dict.fromkeys(refs))


def compact_references(refs):
    """"Fig. 12, Eqs. (53)-(60)": the references with runs of equation numbers as ranges."""
    figures = [r for r in refs if r.startswith("Fig.")]
    numbers = [r[5:-1] for r in refs if r.startswith("Eq.")]
    runs = []
    for n in numbers:
        if runs and n.isdigit() and runs[-1][1].isdigit() and int(n) == int(runs[-1][1]) + 1:
            runs[-1][1] = n
        else:
            runs.append([n, n])
    equations = [f"({a})" if a == b else f"({a})-({b})" for a, b in runs]
    eq = ("Eq. " if len(numbers) == 1 else "Eqs. ") + ", ".join(equations) if equations else ""
    sections = [r for r in refs if r.startswith("Sec.")]
    return ", ".join(figures + ([eq] if eq else []) + sections)


def anchor(title):
    """The id of a heading: lower case, words joined by '-' (as the HTML's ids)."""
    return re.sub(r"[^a-z0-9]+", "-", title.lower()).strip("-")


def table_of_contents(md):
    """A list of links to the report's sections and figures."""
    toc = ["## Contents", ""]
    for line in md:
        level = len(line) - len(line.lstrip("#"))
        if line.startswith("#") and 2 <= level <= 3:
            title = line.lstrip("#").strip()
            toc.append(("  " if level == 3 else "") + f"- [{title}](#{anchor(title)})")
    return toc + [""]


def write_html(run, md_lines):
    """A plain HTML rendering of report.md (headings, tables, lists, images)."""
    out = ["<!DOCTYPE html><html><head><meta charset='utf-8'><title>granpack reproduction</title>",
           "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}table{border-collapse:collapse;font-size:90%}"
           "td,th{border:1px solid #ccc;padding:3px 6px}img{max-width:100%}</style></head><body>"]
    in_table = in_list = False
    for line in md_lines:
        if line.startswith("|"):
            cells = [c.strip() for c in line.strip("|").split("|")]
            if all(set(c) <= set("- ") for c in cells):
                continue
            if not in_table:
                out.append("<table>")
                in_table = True
                out.append("<tr>" + "".join(f"<th>{inline(c)}</th>" for c in cells) + "</tr>")
                continue
            out.append("<tr>" + "".join(f"<td>{inline(c)}</td>" for c in cells) + "</tr>")
            continue
        if in_table:
            out.append("</table>")
            in_table = False
        if line.lstrip().startswith("- "):
            line = line.lstrip()
            if not in_list:
                out.append("<ul>")
                in_list = True
            out.append(f"<li>{inline(line[2:])}</li>")
            continue
        if in_list:
            out.append("</ul>")
            in_list = False
        if line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            title = line.lstrip("#").strip()
            out.append(f"<h{level} id='{anchor(title)}'>{inline(title)}</h{level}>")
        elif line.startswith("!["):
            alt, src = line[2:].split("](")
            with open(run.path(src.rstrip(")")), "rb") as png:  # embedded: the page is one file
                data = base64.b64encode(png.read()).decode("ascii")
            out.append(f"<img src='data:image/png;base64,{data}' alt='{html.escape(alt)}'>")
        elif line:
            out.append(f"<p>{inline(line)}</p>")
    if in_table:
        out.append("</table>")
    if in_list:
        out.append("</ul>")
    out.append("</body></html>")
    with open(run.path("report.html"), "w") as f:
        f.write("\n".join(out) + "\n")


def inline(text):
    t = html.escape(text)
    t = re.sub(r"\[([^\]]+)\]\(#([a-z0-9-]+)\)", r"<a href='#\2'>\1</a>", t)  # the contents' links
    parts = t.split("**")
    return "".join(f"<b>{p}</b>" if k % 2 else p for k, p in enumerate(parts))


def main(argv):
    if len(argv) != 2:
        raise SystemExit("usage: figures.py DIR (a granpack reproduce directory)")
    run = Run(argv[1])
    rep = Report(run)
    fig_coord(rep, "coord_a", "sweep3d", ["Fig. 3a", "Eqs. (29), (30)"], "Pa")
    fig_coord(rep, "coord_b", "sweep_friction", ["Fig. 3b"], "Pa")
    fig_coord(rep, "coord_c", "sweep2d", ["Fig. 3c", "Eqs. (E1), (E2)"], "N/m")
    fig_exp(rep)
    fig_mu13(rep, "mu13_a", "sweep3d", 3, "K", "Pa")
    fig_mu13(rep, "mu13_b", "sweep3d", 3, "mu", "Pa")
    fig_kovermu(rep)
    fig_friction(rep)
    fig_alpha(rep)
    fig_nonaffine(rep)
    fig_gamma(rep)
    fig_zeta(rep)
    fig_chains(rep)
    fig_theory(rep)
    fig_mu13(rep, "fig2d_K", "sweep2d", 2, "K", "N/m")
    fig_mu13(rep, "fig2d_mu", "sweep2d", 2, "mu", "N/m")
    fig_velocities(rep)
    fig_distributions(rep)
    rows = table_rows(run)
    with open(os.path.join(rep.dir, "paper_vs_granpack.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["key", "quantity", "where", "paper", "paper_sigma", "granpack", "granpack_sigma", "from", "verdict",
                    "deviation_sigma"])
        for r in rows:
            w.writerow([r["key"], r["quantity"], r["where"], r["paper"], r["paper_sigma"], r["granpack"],
                        r["granpack_sigma"], r["source"], r["verdict"], r["deviation_sigma"]])
    write_report(rep, rows)
    print(f"figures.py: {len(rep.figures)} figures, {len(rep.absent)} not produced, {len(rows)} table rows -> "
          f"{run.path('report.html')}")


if __name__ == "__main__":
    main(sys.argv)
