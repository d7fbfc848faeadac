"""The paper's theories, on numbers or on a packing (docs/theory.md), as
`granpack theory ...` prints them: each function returns that JSON as a dict.

SI units: moduli and pressures in Pa (2D: N/m, the line stress), radii in m,
densities in kg/m^3. None means the command's default: glass for mu_g, nu_g
and rho_g (docs/physics.md "Grains"), the default grains' mean radius, for
p, phi, Z and Z_c the dimension's (3D 1e5 Pa, 0.64, 6; 2D 20 N/m, 0.84, 4),
for the corrected-EMT fits the paper's. With `packing` (a granpack.Packing) the
material, the dimension, p, phi and Z of the non-rattlers (and for sc-EMA
and single-particle, their contacts) come from it. Bad values raise
ValueError naming the parameter and its allowed range.

    from granpack import theory
    theory.emt(p=1e5, phi=0.64, Z=6.0, alpha=1.0)["moduli"]["K"]
"""
from ._granpack import _theory

def emt(p=None, phi=None, Z=None, alpha=1.0, dim=None, radius=None, mu_g=None, nu_g=None, rho_g=None,
        corrected=False, Zc=None, p0=None, a=None, phic=None, p1=None, b=None, packing=None):
    """Effective-medium theory, Eqs. (12), (14) (3D) or the 2D form: K, mu and
    what follows (K/mu, Poisson ratios, v_p, v_s) under 'moduli'. corrected:
    with Z(p) = Z_c + (p/p0)^a and phi(p) = phi_c + (p/p1)^b (default the
    paper's fits), its local exponent dlnK/dlnp and crossover pressure."""
    return _theory("emt", dict(p=p, phi=phi, Z=Z, alpha=alpha, dim=dim, radius=radius, mu_g=mu_g, nu_g=nu_g, rho_g=rho_g,
                               corrected=corrected, Zc=Zc, p0=p0, a=a, phic=phic, p1=p1, b=b), packing)


def gap(p=None, phi=None, alpha=1.0, Zc=None, a1=0.0, dim=None, radius=None, mu_g=None, nu_g=None, rho_g=None, fit=None):
    """Gap-distribution EMT, Eqs. (35)-(37): the moduli with Z(eps) grown from
    Z_c by the gap density a1 [1/m]; fit: measured (p, K) pairs [Pa, Pa] to fit
    a1 to (its value and uncertainty under 'fit')."""
    return _theory("gap", dict(p=p, phi=phi, alpha=alpha, Zc=Zc, a1=a1, dim=dim, radius=radius, mu_g=mu_g, nu_g=nu_g,
                               rho_g=rho_g, fit=fit), None)


def scema(p=None, phi=None, alpha=1.0, contacts=((6.0, 1.0),), dim=None, radius=None, mu_g=None, nu_g=None, rho_g=None,
          packing=None):
    """Self-consistent EMA over the contacts per grain, Eqs. (39)-(44):
    contacts is the distribution as (Z, fraction) pairs (normalised), or the
    packing's."""
    return _theory("scema", dict(p=p, phi=phi, alpha=alpha, contacts=contacts, dim=dim, radius=radius,
                                 mu_g=mu_g, nu_g=nu_g, rho_g=rho_g), packing)


def single_particle(p=None, phi=None, alphas=(0.0, 0.25, 0.5, 0.75, 1.0), contacts_per_grain=6, grains=1000,
                    directions="random", seed=1, dim=None, radius=None, mu_g=None, nu_g=None, rho_g=None, packing=None):
    """Single-particle relaxation, Eqs. (53)-(60), at each alpha: on a seeded
    synthetic contact set (grains x contacts_per_grain, directions 'random'
    or 'spread') or on the packing's non-rattlers, beside EMT."""
    return _theory("single_particle", dict(p=p, phi=phi, alphas=alphas, contacts_per_grain=contacts_per_grain,
                                           grains=grains, directions=directions, seed=seed, dim=dim, radius=radius,
                                           mu_g=mu_g, nu_g=nu_g, rho_g=rho_g), packing)


def acoustics(phi=None, rho_g=None, K=None, mu=None, v_p=None, v_s=None):
    """Eqs. (1), (2): v_p, v_s [m/s] from K and mu [Pa], or K and mu from v_p
    and v_s, for the packing fraction phi of all grains (rho = phi rho_g)."""
    return _theory("acoustics", dict(phi=phi, rho_g=rho_g, K=K, mu=mu, v_p=v_p, v_s=v_s), None)


__all__ = ["acoustics", "emt", "gap", "scema", "single_particle"]
