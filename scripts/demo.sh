#!/usr/bin/env bash
# The demo of `make demo`: the quick reproduction of the paper
# (granpack reproduce --scale quick, docs/reproduce.md): 3D and 2D sweeps of
# frictionless packings (N = 1000, five pressures, two seeds), a finite-size
# check at N = 432, elastic moduli by linear response and by the paper's
# strain steps, EMT, corrected EMT, sc-EMA and single-particle theory,
# the microstructure analysis where granpack has it, then the figures and
# the report -> out/demo/report.html. Rerunning resumes: finished stages
# are skipped (remove the directory to start again).
set -euo pipefail
granpack="$1"
out="$2"
# An output of the older demo (no plan.json) is not a reproduction to resume.
if [ -d "$out" ] && [ ! -f "$out/plan.json" ]; then rm -rf "$out"; fi
echo "demo: granpack reproduce --scale quick --out $out (progress on stderr; about 10 minutes on 2 cores)"
"$granpack" reproduce --scale quick --out "$out"
echo "demo: done. Open $out/report.html (also report.md; figures and their data in $out/figures/)."
