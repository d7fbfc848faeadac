#!/usr/bin/env bash
# The demo of `make demo` until `granpack reproduce` exists: prepare a small
# jammed packing at 100 kPa, measure its forces, stress and coordination,
# export it for OVITO/ParaView and LAMMPS, compute its elastic moduli, and
# run the theories on it.
set -euo pipefail
granpack="$1"
out="$2"
rm -rf "$out"
mkdir -p "$out"
echo "demo: 1. preparing a jammed packing of 1000 frictionless glass grains at p = 100 kPa (FIRE relaxation)"
"$granpack" prepare --N 1000 --p 1e5 --relaxer fire --out "$out/packing"
echo "demo: 2. static forces, stress and Z of that packing"
"$granpack" forces --in "$out/packing/packing.h5" --out "$out/forces"
echo "demo: 3. exporting it as a LAMMPS dump and a VTK file"
"$granpack" convert --in "$out/packing/packing.h5" --out "$out/packing.dump"
"$granpack" convert --in "$out/packing/packing.h5" --out "$out/packing.vtk"
echo "demo: 4. elastic moduli by exact linear response (CHOLMOD), alpha = 0 and 1"
"$granpack" moduli --in "$out/packing/packing.h5" --method linear --alpha 0,1 --out "$out/moduli"
echo "demo: 5. effective-medium and single-particle theory on the packing's p, phi, Z and contacts"
"$granpack" theory emt --in "$out/packing/packing.h5" > "$out/emt.json"
"$granpack" theory single-particle --alpha 0 1 --in "$out/packing/packing.h5" > "$out/single_particle.json"
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
e = json.load(open(f"{out}/emt.json"))
s = json.load(open(f"{out}/single_particle.json"))
m = e["moduli"]
print(f"   EMT at p = {e['inputs']['p']:.4g} Pa, phi = {e['inputs']['phi']:.4f}, Z = {e['inputs']['Z']:.3f}: "
      f"K = {m['K']:.4g} Pa, mu = {m['mu']:.4g} Pa, v_p = {m['v_p']:.4g} m/s, v_s = {m['v_s']:.4g} m/s")
lin = json.load(open(f"{out}/moduli/summary.json"))["linear"]
for a, r in lin.items():
    print(f"   packing, linear response, alpha = {a}: K = {r['K']:.4g} Pa, mu = {r['mu']:.4g} Pa")
for r in s["results"]:
    print(f"   single-particle, alpha = {r['alpha']}: K = {r['K']:.4g} Pa, mu = {r['mu']:.4g} Pa "
          f"(affine {r['mu_affine']:.4g} Pa, EMT {r['mu_emt']:.4g} Pa)")
PY
echo "demo: done. Files in $out: packing/ (packing.h5, summary.json, trajectory.csv, log.jsonl),"
echo "      forces/ (summary.json, grains.csv, contacts.csv), moduli/, packing.dump, packing.vtk, emt.json,"
echo "      single_particle.json. The full reproduction (granpack reproduce -> report.html) is not built yet."
