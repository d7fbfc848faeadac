#!/usr/bin/env bash
# Rebuilds the reference packings of tests/data (README.md there) with the
# granpack binary given (default build/granpack): for each, packing.h5 from
# `granpack prepare`, forces.json (`granpack forces`: stress, phi, Z, force
# and torque ratios) and moduli.json (`granpack moduli`: the tensors).
# Run from anywhere; it overwrites the files in place.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
granpack="$(realpath "${1:-$here/../../build/granpack}")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

make_one() {
  local name="$1" moduli_args="$2"
  shift 2
  "$granpack" prepare "$@" --seed 1 --out "$work/$name/prepare" > /dev/null
  mkdir -p "$here/$name"
  cp "$work/$name/prepare/packing.h5" "$here/$name/packing.h5"
  "$granpack" forces --in "$here/$name/packing.h5" --out "$work/$name/forces" > /dev/null
  # shellcheck disable=SC2086  # moduli_args is a list of options
  "$granpack" moduli --in "$here/$name/packing.h5" $moduli_args --out "$work/$name/moduli" > /dev/null
  # Paths and versions vary from machine to machine: keep the numbers.
  python3 - "$work/$name" "$here/$name" <<'PY'
import json, sys
src, dst = sys.argv[1], sys.argv[2]
for part in ("forces", "moduli"):
    d = json.load(open(f"{src}/{part}/summary.json"))
    for key in ("input", "program_version"):
        d.pop(key, None)
    json.dump(d, open(f"{dst}/{part}.json", "w"), indent=1, sort_keys=True)
PY
  echo "tests/data/$name: $("$granpack" --version 2>/dev/null || echo granpack)"
}

# The linear response of the state as stored (--no-polish): frictionless
# at alpha 0 and 1 (fresh springs); frictional with its own springs (its
# stored tangential forces, the default for a packing held by friction).
make_one 3d_frictionless "--method linear --alpha 0,1 --no-polish" --N 150 --p 1e6
make_one 2d_frictionless "--method linear --alpha 0,1 --no-polish" --dim 2 --N 150 --p 200
make_one 3d_frictional "--method linear --no-polish" --N 150 --p 1e6 --friction on
make_one 2d_frictional "--method linear --no-polish" --dim 2 --N 150 --p 200 --friction on

# The long sample of the sound-pulse test (tests/test_sound.cpp): the
# packing only; the test measures its linear response itself (about 60 s).
"$granpack" prepare --N 4000 --p 1e6 --aspect 48,1,1 --seed 1 --out "$work/3d_sound_1MPa" > /dev/null
mkdir -p "$here/3d_sound_1MPa"
cp "$work/3d_sound_1MPa/packing.h5" "$here/3d_sound_1MPa/packing.h5"
echo "tests/data/3d_sound_1MPa: $("$granpack" --version 2>/dev/null || echo granpack)"
