#!/usr/bin/env bash
# The demo of `make demo` until `granpack reproduce` exists: build a small
# dense frictional packing, measure its forces, stress and coordination,
# export it for OVITO/ParaView and LAMMPS, and compare with EMT.
set -euo pipefail
granpack="$1"
out="$2"
rm -rf "$out"
mkdir -p "$out"
echo "demo: 1. building a dense, loaded packing of 2000 glass grains (about 1 MPa) and timing 200 steps"
"$granpack" bench --N 2000 --p 1e6 --steps 200 --threads 1,2 --out "$out/packing"
echo "demo: 2. static forces, stress and Z of that packing"
"$granpack" forces --in "$out/packing/packing.h5" --out "$out/forces"
echo "demo: 3. exporting it as a LAMMPS dump and a VTK file"
"$granpack" convert --in "$out/packing/packing.h5" --out "$out/packing.dump"
"$granpack" convert --in "$out/packing/packing.h5" --out "$out/packing.vtk"
read -r p phi Z < <(/usr/bin/python3 -c "import json; s = json.load(open('$out/forces/summary.json')); print(s['p'], s['phi'], s['Z_nonrattler'])")
echo "demo: 4. effective-medium theory at the packing's p = $p Pa, phi = $phi, Z = $Z"
"$granpack" theory emt --p "$p" --phi "$phi" --Z "$Z" > "$out/emt.json"
/usr/bin/python3 -c "import json; e = json.load(open('$out/emt.json')); m = e['moduli']; print('   EMT: K = %.4g Pa, mu = %.4g Pa, v_p = %.4g m/s, v_s = %.4g m/s' % (m['K'], m['mu'], m['v_p'], m['v_s']))" || cat "$out/emt.json"
echo "demo: done. Files in $out: packing/ (packing.h5, packing.data, summary.json), forces/ (summary.json,"
echo "      grains.csv, contacts.csv), packing.dump, packing.vtk, emt.json. The full reproduction"
echo "      (granpack reproduce -> report.html) is not built yet."
