"""granpack: DEM packings of elastic grains, their elasticity and sound.

    import granpack
    r = granpack.prepare(N=1000, p=1e5, seed=1)
    m = granpack.moduli(r["packing"], alpha=[0, 1])
    print(m["linear"]["1"]["K"], m["linear"]["1"]["B"])
    print(granpack.theory.emt(packing=r["packing"])["moduli"]["K"])

SI units throughout (m, kg, s, N, Pa; 2D: N/m). See docs/python.md.
"""
from ._granpack import (  # noqa: F401
    ConvergenceError,
    Packing,
    __version__,
    analyze,
    modes,
    moduli,
    prepare,
    read,
    set_threads,
    sound,
)
from . import theory  # noqa: F401

__all__ = ["ConvergenceError", "Packing", "analyze", "modes", "moduli", "prepare", "read", "set_threads", "sound", "theory",
           "__version__"]
