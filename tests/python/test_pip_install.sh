#!/usr/bin/env bash
# pip install . into a virtual environment that sees Debian's packages
# (docs/python.md "Installing"), reusing this build tree (it is up to date,
# so nothing compiles); then, with PYTHONPATH unset, the installed package,
# the installed command, and a sweep on Dask workers running the venv's
# Python against them.
#   test_pip_install.sh SOURCE_DIR BUILD_DIR SCRATCH_DIR
set -euo pipefail
src="$1" build="$2" scratch="$3"
rm -rf "$scratch"
mkdir -p "$scratch"
/usr/bin/python3 -m venv --system-site-packages "$scratch/v"
GRANPACK_BUILD_DIR="$build" "$scratch/v/bin/pip" install --no-build-isolation --no-index --quiet "$src"
unset PYTHONPATH
cd "$scratch"
v/bin/python - "$scratch/v/" <<'PY'
import sys
import granpack
assert granpack.__file__.startswith(sys.argv[1]), f"imported {granpack.__file__}, not the installed package"
from granpack import _build
assert _build.BINARY.startswith(sys.argv[1]), _build.BINARY
r = granpack.prepare(N=100, p=1e6, seed=1)
assert r["converged"], r
print("installed:", granpack.__file__, "phi", r["phi"])
PY
v/bin/granpack --help | head -1
v/bin/granpack prepare --N 100 --p 1e6 --out prep > /dev/null
v/bin/granpack modes --in prep/packing.h5 --out modes > /dev/null  # its figure by the package's own plot_modes.py
test -s modes/dos.png
GRANPACK_BIN="$scratch/v/bin/granpack" v/bin/python -m pytest -q -p no:cacheprovider -k dask "$src/tests/python/test_sweep_executors.py"
