"""An ESTIMATE of the wall time of `granpack reproduce --scale paper`,
extrapolated from the per-run wall times this run measured (nothing at
N = 10000 is run). Cost per run is taken to grow as N^x, with x measured
from the finite-size runs (N_finite_size against N at the reference
pressure) where the sizes differ by at least 2x and x comes out in
[0.5, 3]; otherwise x = 1.5 for preparation and 2 for the linear response
(docs/performance.md: the factorisation grows about as dofs^2).
"""
import math

from reproduce_data import read_json

PAPER_N = 10000
PAPER_PRESSURES = 8
PAPER_SEEDS = 3
PAPER_ALPHAS = 6
PAPER_DYNAMIC_ALPHAS = 3
PAPER_FRICTION_PRESSURES = 4


def _exponent(run, quantity):
    """x in t ~ N^x of a wall time from the reference-pressure runs of sweep3d and finite_size, or None."""
    a = run.at_reference(quantity, "sweep3d")[0]
    b = run.at_reference(quantity, "finite_size")[0]
    n_a, n_b = run.scale["N"], run.scale["N_finite_size"]
    if not a or not b or a <= 0 or b <= 0 or n_a < 2 * n_b:
        return None  # sizes too close: the exponent would be noise
    x = math.log(a / b) / math.log(n_a / n_b)
    return x if 0.5 <= x <= 3.0 else None  # outside: timing noise on a shared machine, not a scaling law


def paper_estimate(run):
    sc = run.scale
    if sc["name"] == "paper":
        return "This run is the paper scale: its wall times are in the stage table above."
    s3 = run.sweeps.get("sweep3d")
    if not s3 or not run.runs("sweep3d"):
        return "No estimate: this run has no finished 3D sweep to extrapolate from."
    cores = s3["settings"]["jobs"]
    prep_x = _exponent(run, "wall_s")
    x_prep = prep_x if prep_x is not None else 1.5
    t_prep = run.stat("sweep3d", "wall_s")[0]
    ratio = PAPER_N / sc["N"]
    prep = PAPER_PRESSURES * PAPER_SEEDS * t_prep * ratio ** x_prep / cores
    t2d = run.stat("sweep2d", "wall_s")[0] or 0.0
    prep2d = PAPER_PRESSURES * PAPER_SEEDS * t2d * (PAPER_N / max(sc["N_2d"], 1)) ** x_prep / cores
    t_fric = run.stat("sweep_friction", "wall_s")[0] if run.sweeps.get("sweep_friction") else None
    prep_fric = (PAPER_FRICTION_PRESSURES * PAPER_SEEDS * t_fric * (PAPER_N / max(sc["N_friction"], 1)) ** x_prep / cores
                 if t_fric else 0.0)
    u = run.uniaxial
    t_uni = u["wall_s"] if u and u.get("converged") else None
    prep_uni = t_uni * (PAPER_N / u["N"]) ** x_prep if t_uni else 0.0

    lin_x = _exponent(run, "linear/mean_wall_s")
    x_lin = lin_x if lin_x is not None else 2.0
    t_lin = run.stat("sweep3d", "linear/mean_wall_s")[0] or 0.0
    lin = 2 * PAPER_PRESSURES * PAPER_SEEDS * PAPER_ALPHAS * t_lin * ratio ** x_lin / cores
    dyn = read_json(run.path("moduli_dynamic", "summary.json"))
    t_dyn = 0.0
    if dyn and "dynamic" in dyn:
        d = dyn["dynamic"]
        vals = [v["wall_s"] for v in d.values()]
        t_dyn = sum(vals) / len(vals)
    dynamic = PAPER_DYNAMIC_ALPHAS * t_dyn * ratio ** x_prep
    total = prep + prep2d + prep_fric + prep_uni + lin + dynamic
    left_out = [what for what, t in (("frictional sweep", t_fric), ("uniaxial packing", t_uni)) if not t]
    def how(x, measured):
        source = f"measured from N = {sc['N_finite_size']} vs {sc['N']}" if measured else "assumed"
        return f"x = {x:.2f} ({source})"
    fric_text = (f", frictional {prep_fric / 3600:.1f} h ({t_fric:.1f} s per run at N = {sc['N_friction']})" if t_fric else "")
    uni_text = f", the uniaxial packing {prep_uni / 3600:.2f} h" if t_uni else ""
    missing = f" This run has no {' and no '.join(left_out)} to scale, so the total leaves {'them' if len(left_out) > 1 else 'it'} out." if left_out else ""
    return (f"**Estimate** (extrapolated, not run): --scale paper prepares {PAPER_PRESSURES} pressures x {PAPER_SEEDS} seeds "
            f"at N = {PAPER_N} in 3D and in 2D, {PAPER_FRICTION_PRESSURES} frictional pressures x {PAPER_SEEDS} seeds and "
            f"one uniaxial frictional packing, {PAPER_ALPHAS} alphas of linear response per packing, and strain steps at "
            f"{PAPER_DYNAMIC_ALPHAS} alphas. From this run's mean wall times per run "
            f"(3D prepare {t_prep:.1f} s at N = {sc['N']}, 2D {t2d:.1f} s, linear response {t_lin:.2f} s per alpha, "
            f"strain steps {t_dyn:.0f} s per alpha) scaled as N^x, prepare {how(x_prep, prep_x is not None)}, linear "
            f"response {how(x_lin, lin_x is not None)}, on {cores} cores: 3D preparation {prep / 3600:.1f} h, 2D "
            f"{prep2d / 3600:.1f} h{fric_text}{uni_text}, linear response {lin / 3600:.1f} h, strain steps "
            f"{dynamic / 3600:.1f} h (alpha = 0 relaxes about 10x slower than alpha = 1, docs/performance.md, so this part "
            f"is a lower bound); total about {total / 3600:.1f} h.{missing} The same caveats as for any extrapolation over "
            "a factor of ten in N apply: treat this as an order of magnitude; docs/performance.md has preparations "
            "measured at N = 10000.")
