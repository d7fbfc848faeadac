"""The `granpack` console script of an installed package: runs the binary
that ships inside it (granpack/bin/granpack), telling it which Python and
which package directory its sweeps' executors use (this interpreter, this
installation: Dask and MPI workers on the same environment need no
PYTHONPATH) and where the scripts that draw its figures are
(granpack/scripts)."""
import os
import sys


def main():
    from . import _build

    os.environ.setdefault("GRANPACK_MODULE_PYTHON", sys.executable)
    here = os.path.dirname(os.path.abspath(__file__))
    os.environ.setdefault("GRANPACK_PYTHON_PACKAGE_DIR", os.path.dirname(here))
    os.environ.setdefault("GRANPACK_SCRIPTS_DIR", os.path.join(here, "scripts"))
    os.execv(_build.BINARY, [_build.BINARY] + sys.argv[1:])
