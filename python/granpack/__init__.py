"""granpack: DEM packings of elastic grains, their elasticity and sound.

    import granpack
    p = granpack.read("out/prep/packing.h5")
    m = granpack.moduli(p, alpha=[0, 1])
    print(m["linear"]["1"]["K"], m["linear"]["1"]["B"])

SI units throughout (m, kg, s, N, Pa; 2D: N/m). See docs/python.md.
"""
from ._granpack import (  # noqa: F401
    ConvergenceError,
    analyze,
    Packing,
    __version__,
    modes,
    moduli,
    prepare,
    read,
    set_threads,
    sound,
)

__all__ = ["ConvergenceError", "analyze", "Packing", "modes", "moduli", "prepare", "read", "set_threads", "sound", "__version__"]
