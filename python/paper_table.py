"""The table "paper vs granpack" of the report.

PAPER below holds the numbers the paper reports (Makse, Gland, Johnson,
Schwartz, PRE 70, 061302 (2004); listed in docs/physics.md "What the paper
reports"), with where in the paper
each stands. These are the only typed-in numbers of the report; every
granpack value is read from the run's own JSON by the functions further down.

kind:
  value   paper value +- sigma (sigma None: the paper quotes none; the
          comparison then uses granpack's uncertainty alone)
  range   the paper gives an interval
  greater the paper says "larger than" the value
"""
import math

from reproduce_data import alpha_key

# ---------------------------------------------------------------------------
# THE PAPER'S REPORTED NUMBERS (docs/physics.md "What the paper reports").
# key: (quantity, value, sigma, kind, where)
# ---------------------------------------------------------------------------
PAPER = {
    "Z_c_3d": ("Z_c of Z(p) = Z_c + (p/p0)^a, 3D frictionless", 6.0, None, "value", "Eq. (29), Fig. 3a"),
    "p0_3d": ("p0 of Z(p), 3D [Pa]", 10e6, None, "value", "Eq. (29)"),
    "a_3d": ("exponent a of Z(p), 3D", 0.30, 0.05, "value", "Eq. (29)"),
    "phi_c_3d": ("phi_c of phi(p) = phi_c + (p/p1)^b, 3D", (0.63, 0.64), None, "range", "Eq. (30), Sec. IV B"),
    "p1_3d": ("p1 of phi(p), 3D [Pa]", 14e9, None, "value", "Eq. (30)"),
    "b_3d": ("exponent b of phi(p), 3D", 0.62, 0.06, "value", "Eq. (30)"),
    "Z_c_2d": ("Z_c of Z(p), 2D frictionless", 4.0, None, "value", "Eq. (E1), Fig. 3c"),
    "p0_2d": ("p0 of Z(p), 2D [N/m]", 18e3, None, "value", "Eq. (E1) (18 kPa m)"),
    "a_2d": ("exponent a of Z(p), 2D", 0.28, 0.07, "value", "Eq. (E1)"),
    "phi_c_2d": ("phi_c of phi(p), 2D", 0.835, None, "value", "Eq. (E2)"),
    "p1_2d": ("p1 of phi(p), 2D [N/m]", 32e6, None, "value", "Eq. (E2) (32 MPa m)"),
    "b_2d": ("exponent b of phi(p), 2D", 0.4, 0.1, "value", "Eq. (E2)"),
    "Z_100kPa": ("Z (without rattlers) at 100 kPa", 6.14, None, "value", "Sec. IV E"),
    "Z_min_100kPa": ("fewest contacts of a grain with contacts at 100 kPa (rattlers included)", 3, None, "value", "Sec. IV E"),
    "Z_max_100kPa": ("most contacts of a grain at 100 kPa", 10, None, "value", "Sec. IV E"),
    "mu_alpha1_100kPa": ("mu(alpha = 1) at 100 kPa [Pa]", 200e6, 10e6, "value", "Sec. V, Fig. 7"),
    "mu_alpha0_100kPa": ("mu(alpha = 0) at 100 kPa [Pa]", 8e6, 3e6, "value", "Sec. V, Fig. 7"),
    "K_alpha_ratio": ("K(alpha = 0) / K(alpha = 1) at 100 kPa ('K nearly independent of alpha')", 1.0, None, "value",
                      "Fig. 7"),
    "K_over_mu_md": ("K/mu of the simulations (alpha = 1)", 1.05, 0.05, "value", "Fig. 6"),
    "K_over_mu_emt": ("K/mu of EMT (alpha = 1)", 0.714, None, "value", "Eq. (17) (0.714 for nu_g = 0.2)"),
    "poisson_md_standard": ("Poisson ratio of the simulations, nu = (3K - 2mu)/(2(3K + mu))", 0.27, None, "value",
                            "Sec. IV D"),
    "poisson_md_printed": ("Poisson ratio of the simulations, the paper's printed formula (K - mu/3 in the denominator)",
                           0.27, None, "value", "Sec. IV D; Eq. (18) misprint"),
    "nu_e": ("EMT Poisson ratio nu_e = nu_g / (2(5 - 3 nu_g))", 0.0227, None, "value", "Eq. (18) (0.02 in the text)"),
    "affine_vs_emt": ("abs(mu_affine - mu_EMT) / mu_EMT at alpha = 1, 100 kPa ('MD AM' vs EMT)", 0.10, None, "value",
                      "Sec. IV F"),
    "single_particle_mu0": ("single-particle relaxation, mu(alpha = 0) at 100 kPa [Pa]", 100e6, None, "value",
                            "Sec. V, Fig. 12"),
    "emt_K_prefactor_alpha0": ("EMT K / (-eps*)^(1/2) at alpha = 0, 100 kPa [Pa]", 16.2e9, None, "value",
                               "Eq. (46) (read ^(1/2), not ^(3/2))"),
    "emt_mu_prefactor_alpha0": ("EMT mu / (-eps*)^(1/2) at alpha = 0, 100 kPa [Pa]", 9.7e9, None, "value", "Eq. (46)"),
    "scema_K_change": ("sc-EMA K* / K_EMT - 1 at alpha = 0, same strain", 15.8 / 16.2 - 1, None, "value",
                       "Eqs. (46), (48) (15.8 vs 16.2)"),
    "scema_mu_change": ("sc-EMA mu* / mu_EMT - 1 at alpha = 0, same strain", 9.5 / 9.7 - 1, None, "value",
                        "Eqs. (46), (48) (9.5 vs 9.7)"),
    "mu_exponent_alpha0": ("low-pressure exponent of mu(p) at alpha = 0", 2.0 / 3.0, None, "value", "Fig. 9"),
    "K_exponent": ("exponent of K(p) at alpha = 1 over the run's pressures ('rising faster than p^(1/3)')", 1.0 / 3.0,
                   None, "greater", "Eq. (34), Fig. 5"),
    "emt_over_md_mu_low_p": ("mu_EMT / mu_MD at the lowest pressure, alpha = 1 ('EMT overestimates mu at low p')", 1.0,
                             None, "greater", "Fig. 5b"),
    # Beyond the paper: the experiments the paper compares with (Sec. IV D) against granpack's frictional packings.
    "K_over_mu_friction": ("beyond the paper: K/mu of frictional packings (own springs) at 100 kPa, against the "
                           "experiments on glass beads (Domenico; Yin)", (1.1, 1.3), None, "range", "Sec. IV D"),
    "poisson_friction": ("beyond the paper: Poisson ratio (standard formula) of frictional packings at 100 kPa, against "
                         "the experiments' K/mu turned into nu", (0.151, 0.194), None, "range", "Sec. IV D"),
    "K_over_corrected_emt": ("K_MD / K_corrected-EMT at 100 kPa, alpha = 1 ('corrected EMT matches K')", 1.0, None,
                             "value", "Fig. 5a"),
}


# What the report says about a row when it disagrees (text only; the numbers are the run's).
NOTES = {
    "poisson_md_standard": "the paper's nu ~ 0.27 goes with K/mu ~ 1.05 only through its misprinted formula (Eq. (18)); "
                           "compare the printed-formula row",
    "poisson_md_printed": "same formula as the paper; the gap follows the gap in K/mu",
    "K_alpha_ratio": "the paper gives no number ('nearly independent'); at alpha = 0 the non-affine relaxation also "
                     "lowers K here",
    "Z_100kPa": "the paper quotes 6.14 without an uncertainty; sigma is granpack's seed-to-seed error only",
    "p0_3d": "the fit's scale is strongly correlated with its offset and exponent and depends on the pressure range of "
             "the run; the exponent a is the comparable number",
    "p1_3d": "the fit's scale is strongly correlated with its offset and exponent and depends on the pressure range of "
             "the run; the exponent b is the comparable number",
    "phi_c_3d": "the grains are the paper's (docs/physics.md \"Grains\"), the preparation is not (enthalpy "
                "minimisation against its damped servo), and phi_c depends on the preparation; not explained further",
    "p0_2d": "the 2D fit's scale and offset are strongly correlated and depend on the pressure range of the run",
    "p1_2d": "the 2D fit's scale and offset are strongly correlated and depend on the pressure range of the run",
    "phi_c_2d": "granpack's 2D grains are a 50:50 mixture of diameter ratio 1.4, whose jamming point O'Hern et al. "
                "(2003) put at phi about 0.84; the paper does not state its 2D size distribution (docs/physics.md "
                "\"Grains\"), and phi_c depends on it",
    "b_2d": "the exponent of phi(p) rests on the same distribution and on the run's pressure range (docs/physics.md "
            "\"Grains\"); not explained further",
    "a_2d": "fitted over the run's pressure range on the 1.4 mixture (docs/physics.md \"Grains\"); not explained further",
    "affine_vs_emt": "the paper says 'about 10 %'; granpack's sigma alone is compared",
    "K_over_mu_friction": "granpack's frictional packings are assembled from a gas with mu_f = 0.3 and keep few contacts "
                          "(Z_nr about 4.7 against 6 without friction); with fewer contacts the shear modulus falls "
                          "further than the bulk one, so K/mu lies above the experiments' band and rises as p falls, "
                          "while the frictionless packings lie below it (the K/mu row above); which preparation the "
                          "experiments' beads resemble is not settled here",
    "poisson_friction": "follows the K/mu of the frictional packings (the row above)",
    "single_particle_mu0": "the paper reads about 100 MPa off its Fig. 12",
    "emt_K_prefactor_alpha0": "EMT prefactors depend on the packing's phi and Z, which differ slightly from the paper's",
    "emt_mu_prefactor_alpha0": "EMT prefactors depend on the packing's phi and Z, which differ slightly from the paper's",
    "scema_K_change": "depends on the measured contact-number distribution; the point (a few percent) holds",
    "scema_mu_change": "depends on the measured contact-number distribution; the point (a few percent) holds",
}


def verdict(kind, paper, paper_sigma, ours, ours_sigma):
    """(agree/disagree text, deviation in units of the combined uncertainty or None)."""
    if ours is None:
        return "not measured", None
    if kind == "range":
        lo, hi = paper
        if lo <= ours <= hi:
            return "agree (inside the range)", 0.0
        gap = lo - ours if ours < lo else ours - hi
        if not ours_sigma:
            return f"disagree (outside the range by {gap:.3g}; no uncertainty)", None
        dev = gap / ours_sigma
        return ("agree" if dev <= 2 else "disagree") + f" ({dev:.1f} sigma outside)", dev
    if kind == "greater":
        if ours_sigma:
            dev = (ours - paper) / ours_sigma
            return ("agree" if dev > -2 else "disagree") + f" ({dev:+.1f} sigma above {paper:.3g})", dev
        return ("agree" if ours > paper else "disagree") + f" (no uncertainty; {ours - paper:+.3g})", None
    combined = math.hypot(paper_sigma or 0.0, ours_sigma or 0.0)
    rel = (ours - paper) / abs(paper) if paper else float("nan")
    if combined == 0:
        return f"no uncertainty: differs by {100 * rel:+.1f} %", None
    dev = (ours - paper) / combined
    only = "" if paper_sigma else ", granpack's sigma only"
    return ("agree" if abs(dev) <= 2 else "disagree") + f" ({dev:+.1f} sigma{only}; {100 * rel:+.1f} %)", dev


def log_slope(rows):
    """Weighted least-squares slope of ln y vs ln p over rows (p, y, se); (slope, se) or (None, None)."""
    pts = [(math.log(p), math.log(y), (se / y if se else None)) for p, y, se in rows if p and y and y > 0]
    if len(pts) < 2:
        return None, None
    have_se = all(s for _, _, s in pts)
    w = [1.0 / s ** 2 if have_se else 1.0 for _, _, s in pts]
    sw = sum(w)
    xm = sum(wi * x for wi, (x, _, _) in zip(w, pts)) / sw
    ym = sum(wi * y for wi, (_, y, _) in zip(w, pts)) / sw
    sxx = sum(wi * (x - xm) ** 2 for wi, (x, _, _) in zip(w, pts))
    if sxx == 0:
        return None, None
    slope = sum(wi * (x - xm) * (y - ym) for wi, (x, y, _) in zip(w, pts)) / sxx
    if have_se:
        return slope, math.sqrt(1.0 / sxx)
    if len(pts) > 2:  # unweighted: the residual scatter
        res = sum((y - ym - slope * (x - xm)) ** 2 for x, y, _ in pts) / (len(pts) - 2)
        return slope, math.sqrt(res / sxx)
    return slope, None


def granpack_values(run):
    """key -> (value, sigma, where it comes from, note) for every key of PAPER."""
    out = {}

    def put(key, value, sigma, source, note="", comment=""):
        out[key] = (value, sigma, source, note, comment)

    # Fits of Z(p), phi(p) (granpack sweep, GSL, weighted by the seeds' SEs).
    for dim, sweep in ((3, "sweep3d"), (2, "sweep2d")):
        s = run.sweeps.get(sweep)
        fit = next((f for f in (s or {}).get("fits", []) if f["friction"] == "off"), None)
        for curve, names in (("Z_nonrattler", ("Z_c", "p0", "a")), ("phi", ("phi_c", "p1", "b"))):
            c = fit[curve] if fit else None
            for n in names:
                key = f"{n}_{dim}d"
                if c and c.get("fitted"):
                    put(key, c[n], c.get("sigma_" + n), f"{sweep}/sweep.json fits.{curve}")
                else:
                    why = c["note"] if c else "sweep not run"
                    put(key, None, None, f"{sweep}/sweep.json", f"no fit: {why}")

    src = "sweep3d runs at the reference pressure"
    m, se, n = run.at_reference("Z_nonrattler")
    put("Z_100kPa", m, se, src + " (Z_nonrattler)")
    put("Z_min_100kPa", *run.at_reference("contacts_per_grain_min")[:2],
        "prepare summary.json contacts_per_grain_histogram (k > 0, all grains)")
    put("Z_max_100kPa", *run.at_reference("contacts_per_grain_max")[:2], "prepare summary.json contacts_per_grain_histogram")

    def lin(alpha, field):
        return f"linear/{alpha_key(alpha)}/{field}"

    msrc = "moduli/sweep3d/*/summary.json (linear response, B moduli)"
    put("mu_alpha1_100kPa", *run.at_reference(lin(1.0, "mu"))[:2], msrc)
    put("mu_alpha0_100kPa", *run.at_reference(lin(0.0, "mu"))[:2], msrc)
    put("K_alpha_ratio", *run.at_reference("linear/K_alpha0_over_alpha1")[:2], msrc)
    put("K_over_mu_md", *run.at_reference(lin(1.0, "K_over_mu"))[:2], msrc + " at 100 kPa")
    put("poisson_md_standard", *run.at_reference(lin(1.0, "poisson"))[:2], msrc + " field poisson")
    put("poisson_md_printed", *run.at_reference(lin(1.0, "poisson_as_printed_in_paper"))[:2],
        msrc + " field poisson_as_printed_in_paper")

    fsrc = "moduli/sweep_friction/*/summary.json (linear response, own springs)"
    put("K_over_mu_friction", *run.at_reference(lin(1.0, "K_over_mu"), "sweep_friction")[:2], fsrc)
    put("poisson_friction", *run.at_reference(lin(1.0, "poisson"), "sweep_friction")[:2], fsrc + " field poisson")

    r1 = run.reference_run()
    e1 = run.emt("sweep3d", r1["name"], 1.0) if r1 else None
    if e1:
        put("K_over_mu_emt", e1["closed_form"]["K_over_mu"], None, "theory emt closed_form.K_over_mu")
        put("nu_e", e1["closed_form"]["poisson_alpha_1"], None, "theory emt closed_form.poisson_alpha_1")
    else:
        put("K_over_mu_emt", None, None, "theory emt", "no EMT result")
        put("nu_e", None, None, "theory emt", "no EMT result")

    put("affine_vs_emt", *run.at_reference("affine_vs_emt/1")[:2], "linear mu_affine vs theory emt --in (same packing)")
    put("single_particle_mu0", *run.at_reference("single_particle/0/mu")[:2], "theory single-particle --in (reference packings)")
    ssrc = "theory scema --in --alpha 0 prefactors_of_sqrt_strain"
    put("emt_K_prefactor_alpha0", *run.at_reference("scema/0/K_emt")[:2], ssrc)
    put("emt_mu_prefactor_alpha0", *run.at_reference("scema/0/mu_emt")[:2], ssrc)
    put("scema_K_change", *run.at_reference("scema/0/K_change")[:2], ssrc)
    put("scema_mu_change", *run.at_reference("scema/0/mu_change")[:2], ssrc)

    # Exponents from the seed-averaged moduli (weighted by the SEs where there are seeds).
    mu0 = [(pm, m_, se_) for _, pm, _, m_, se_, _ in run.moduli_by_pressure("sweep3d", 0.0, "mu")]
    low = [x for x in mu0 if x[0] <= 1.01e6] if len([x for x in mu0 if x[0] <= 1.01e6]) >= 2 else mu0
    slope, sslope = log_slope(low)
    put("mu_exponent_alpha0", slope, sslope, "slope of ln mu(alpha=0) vs ln p, p <= 1 MPa (moduli, linear)",
        "" if slope is not None else "needs two pressures with mu > 0")
    K1 = [(pm, m_, se_) for _, pm, _, m_, se_, _ in run.moduli_by_pressure("sweep3d", 1.0, "K")]
    slope, sslope = log_slope(K1)
    put("K_exponent", slope, sslope, "slope of ln K(alpha=1) vs ln p over all pressures")
    mu1 = run.moduli_by_pressure("sweep3d", 1.0, "mu")
    emt_mu1 = run.emt_by_pressure("sweep3d", 1.0, "mu")
    if mu1 and emt_mu1:
        (_, _, _, m_md, se_md, _), (_, _, _, m_e, _, _) = mu1[0], emt_mu1[0]
        put("emt_over_md_mu_low_p", m_e / m_md, (m_e * se_md / m_md ** 2) if se_md else None,
            f"theory emt / moduli at p_t = {mu1[0][0]:g} Pa")
    else:
        put("emt_over_md_mu_low_p", None, None, "moduli, theory emt", "no moduli")
    corr = run.corrected_curve(3, "own_fit", 1.0)
    if corr:
        k_md = run.at_reference(lin(1.0, "K"))
        p_md = run.at_reference("p")[0]
        # the corrected-EMT curve at the measured reference pressure (log interpolation)
        kc = interpolate_log(corr, p_md)
        k_affine = run.at_reference(lin(1.0, "K_affine"))[0]
        # K_MD / K_cEMT = (K_MD / K_affine) (K_affine / K_cEMT): the relaxation, and the affine modulus against EMT's.
        why = (f"EMT is an affine theory: the packings' own affine K (MD AM) lies {100 * (1 - k_affine / kc):.0f} % below "
               f"the corrected EMT here, and the relaxation lowers K by a further {100 * (1 - k_md[0] / k_affine):.0f} % "
               f"(K_MD / K_MD AM = {k_md[0] / k_affine:.3f}); the paper states the agreement from its Fig. 5a without a number"
               if k_md[0] and k_affine and kc else "")
        put("K_over_corrected_emt", k_md[0] / kc if k_md[0] and kc else None,
            k_md[1] / kc if k_md[1] and kc else None, "moduli vs theory emt --corrected with the run's fits", comment=why)
    else:
        put("K_over_corrected_emt", None, None, "theory emt --corrected", "no own fit of Z(p), phi(p)")
    return out


def interpolate_log(curve, p):
    """K of a corrected-EMT curve [(p, K, mu)] at p, by linear interpolation in ln p, ln K."""
    for k, ((pa, ka, _), (pb, kb, _)) in enumerate(zip(curve, curve[1:])):
        # inside a segment, or within 5 % beyond an end (the measured p scatters about p_t)
        first, last = k == 0, k == len(curve) - 2
        if (pa <= p or (first and p >= pa / 1.05)) and (p <= pb or (last and p <= pb * 1.05)):
            t = math.log(p / pa) / math.log(pb / pa)
            return math.exp(math.log(ka) + t * math.log(kb / ka))
    return None


def table_rows(run):
    """Every row of the table: quantity, paper, granpack, verdict."""
    values = granpack_values(run)
    rows = []
    for key, (quantity, paper, psig, kind, where) in PAPER.items():
        ours, osig, source, note, computed_comment = values[key]
        text, dev = verdict(kind, paper, psig, ours, osig)
        rows.append({"key": key, "quantity": quantity, "where": where, "kind": kind, "paper": paper,
                     "paper_sigma": psig, "granpack": ours, "granpack_sigma": osig, "source": source,
                     "note": note, "verdict": text, "deviation_sigma": dev,
                     "comment": computed_comment or NOTES.get(key, "")})
    return rows
