"""Reads what `granpack reproduce` wrote into DIR (docs/reproduce.md lists the
files). Nothing here computes physics or statistics: the values come from
the stages' JSON and CSV, and the means and standard errors over the seeds
from DIR/tables/seeds.json, which granpack writes before the figures
(workflow/seed_tables.h names the quantities).
"""
import csv
import json
import math
import os


def read_json(path):
    """The parsed file, or None when it does not exist."""
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def read_csv(path):
    """Rows of a CSV file as dicts of strings, or None when it does not exist."""
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def alpha_key(alpha):
    """The key granpack moduli uses for an alpha ("0", "0.2", "1")."""
    return "%g" % alpha


class Run:
    """One reproduction directory."""

    def __init__(self, root):
        self.root = root
        self.plan = read_json(self.path("plan.json"))
        if self.plan is None:
            raise SystemExit(f"figures.py: {root}/plan.json is missing: not a granpack reproduce directory")
        self.scale = self.plan["scale"]
        self.sweeps = {s: read_json(self.path(s, "sweep.json")) for s in ("sweep3d", "sweep2d", "finite_size", "sweep_friction")}
        self.stages = {s: read_json(self.path("stages", s + ".json")) for s in self.plan["stages"]}
        self.uniaxial = read_json(self.path("uniaxial", "summary.json"))  # prepare's summary (Fig. 11a), or None
        self.tables = read_json(self.path("tables", "seeds.json"))
        if self.tables is None:
            raise SystemExit(f"figures.py: {root}/tables/seeds.json is missing: `granpack reproduce --resume {root}` writes "
                             "it (the statistics over seeds) and redraws the figures")

    def path(self, *parts):
        return os.path.join(self.root, *parts)

    # --- packings -----------------------------------------------------------
    def runs(self, sweep):
        """The converged runs of a sweep (dicts from sweep.json)."""
        s = self.sweeps.get(sweep)
        return [r for r in s["runs"] if r["converged"]] if s else []

    def prepare_summary(self, sweep, name):
        return read_json(self.path(sweep, "runs", name, "summary.json"))

    def reference_runs(self, sweep="sweep3d"):
        p_ref = self.scale["reference_pressure_Pa"]
        return [r for r in self.runs(sweep) if math.isclose(r["p_target"], p_ref, rel_tol=1e-9)]

    def reference_run(self, sweep="sweep3d", p_ref=None):
        """The seed-1 run at the reference pressure (the packing of Figs. 7, 8, 10)."""
        p_ref = self.scale["reference_pressure_Pa"] if p_ref is None else p_ref
        for r in self.runs(sweep):
            if r["seed"] == 1 and math.isclose(r["p_target"], p_ref, rel_tol=1e-9):
                return r
        return None

    # --- per-packing results ------------------------------------------------
    def linear_moduli(self, sweep, name, alpha):
        """The linear-response moduli of one packing at alpha (dict), or None."""
        s = read_json(self.path("moduli", sweep, name, "summary.json"))
        if s is None or "linear" not in s:
            return None
        return s["linear"].get(alpha_key(alpha))  # keyed by alpha

    def theory(self, sweep, name, file):
        return read_json(self.path("theory", sweep, name, file))

    def emt(self, sweep, name, alpha):
        return self.theory(sweep, name, "emt_alpha%s.json" % alpha_key(alpha))

    def theory_series(self, folder, prefix):
        """The theory results in theory/<folder> whose file names start with prefix, sorted by their input p."""
        folder = self.path("theory", folder)
        if not os.path.isdir(folder):
            return []
        found = [read_json(os.path.join(folder, f)) for f in os.listdir(folder)
                 if f.startswith(prefix) and f.endswith(".json")]
        return sorted(found, key=lambda j: j["inputs"]["p"])

    def corrected_curve(self, dim, source, alpha):
        """[(p, K, mu)] of the corrected EMT with the run's own fits (source "own_fit") or the paper's ("paper_fit")."""
        series = self.theory_series(os.path.join("corrected_%dd" % dim, source), "alpha%s_p" % alpha_key(alpha))
        return [(j["inputs"]["p"], j["moduli"]["K"], j["moduli"]["mu"]) for j in series]

    def gap_curve(self):
        """The gap-EMT results along p (theory/gap_3d, Eqs. (36), (37)); each carries the fit of a_1 R to the
        run's K(p) ("fit") and the model's Z at its p."""
        return self.theory_series("gap_3d", "p")

    def sound_pulses(self):
        """[(p, polarisation, peak speed, linear response along the pulse, linear)] of the sound stage's pulses
        (sound/<p>/summary.json), sorted by p; empty when the stage did not run."""
        folder = self.path("sound")
        if not os.path.isdir(folder):
            return []
        rows = []
        for name in sorted(os.listdir(folder)):
            s = read_json(os.path.join(folder, name, "summary.json"))
            if s is None:
                continue
            for pulse in s["pulses"]:
                rows.append((s["pressure"], pulse["polarisation"], pulse["speed_peak_m_s"], pulse["predicted_along_m_s"],
                             pulse["linear"]))
        return sorted(rows)

    # --- statistics over seeds (tables/seeds.json) --------------------------
    @staticmethod
    def _stat(quantities, quantity):
        """(mean, standard error, n) of a quantity in a table entry; (None, None, 0) where it has none."""
        q = quantities.get(quantity)
        return (q["mean"], q["standard_error"], q["n"]) if q else (None, None, 0)

    def _groups(self, sweep):
        return (self.tables.get(sweep) or {}).get("by_p_target", [])

    def stat(self, sweep, quantity, p_target=None):
        """(mean, standard error, n) of a quantity over the converged seeds at p_target, or over the whole sweep."""
        if p_target is None:
            return self._stat((self.tables.get(sweep) or {}).get("all", {}).get("quantities", {}), quantity)
        for g in self._groups(sweep):
            if math.isclose(g["p_target"], p_target, rel_tol=1e-9):
                return self._stat(g["quantities"], quantity)
        return None, None, 0

    def by_pressure(self, sweep, quantity):
        """[(p_target, p_mean, p_se, mean, se, n)] of a quantity over the seeds, by target pressure (where n > 0)."""
        rows = []
        for g in self._groups(sweep):
            m, se, n = self._stat(g["quantities"], quantity)
            if n > 0:
                pm, pse, _ = self._stat(g["quantities"], "p")
                rows.append((g["p_target"], pm, pse, m, se, n))
        return rows

    def moduli_by_pressure(self, sweep, alpha, field):
        return self.by_pressure(sweep, f"linear/{alpha_key(alpha)}/{field}")

    def emt_by_pressure(self, sweep, alpha, field):
        return self.by_pressure(sweep, f"emt/{alpha_key(alpha)}/{field}")

    def at_reference(self, quantity, sweep="sweep3d"):
        """(mean, se, n) of a quantity over the seeds at the reference pressure."""
        return self.stat(sweep, quantity, self.scale["reference_pressure_Pa"])

    # --- settings for captions ----------------------------------------------
    def sweep_caption(self, sweep):
        s = self.sweeps.get(sweep)
        if not s:
            return "not run"
        st = s["settings"]
        unit = "N/m" if st["dims"] == [2] else "Pa"
        first = next((r for r in s["runs"]), None)
        tol = ""
        if first:
            ps = self.prepare_summary(sweep, first["name"])
            if ps:
                tol = (f"; equilibrium: |p - p_t|/p_t < {ps['pressure_tolerance']:g}, unbalanced-force ratio "
                       f"< {ps['force_tolerance']:g}")
        conv = sum(1 for r in s["runs"] if r["converged"])
        return (f"N = {st['N']}, {st['dims'][0]}D, friction {','.join(st['friction'])}, seeds 1..{st['seeds']}, "
                f"p_t = {', '.join('%g' % p for p in st['pressures'])} {unit}, protocol {st['protocol']} with the "
                f"{st['relaxer']} relaxer{tol}; {conv} of {len(s['runs'])} packings converged")
