#!/usr/bin/python3
"""Runs `granpack prepare` over a grid of sizes x pressures x laws x seeds and
prints one row per cell of the grid: how many seeds converged, the wall
time (median and slowest), phi and Z_nonrattler (mean over the converged
seeds), the structure (the largest crystal-like fraction and how many
packings are amorphous) and the largest half overlap.

    bench/prepare_grid.py [--dim 2] [--N 500,5000] [--pressures 1,20,2e4]
                          [--friction off,on] [--seeds 1-5] [--granpack PATH] [--out DIR]

Every run is `granpack prepare --dim D --N N --p P --friction F --seed S
--out DIR/<cell>/S`, one after the other (the machine's cores go to the
run's own threads). Records: bench/results/.
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import sys


def seed_list(text):
    if "-" in text:
        first, last = (int(x) for x in text.split("-"))
        return list(range(first, last + 1))
    return [int(x) for x in text.split(",")]


def run(granpack, dim, n, p, friction, seed, out):
    cmd = [granpack, "prepare", "--dim", str(dim), "--N", str(n), "--p", p, "--friction", friction, "--seed", str(seed),
           "--out", str(out)]
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode not in (0, 1):  # 1: no equilibrium, a result; anything else is an error
        return {"error": done.stderr.strip().splitlines()[-1] if done.stderr.strip() else f"exit {done.returncode}"}
    s = json.loads((out / "summary.json").read_text())
    return {"converged": s["converged"], "wall_s": s["wall_s"], "phi": s["phi"], "Z_nonrattler": s["Z_nonrattler"],
            "structure": s["structure"], "crystal": s["order"]["crystal_like_fraction"], "overlap": s["max_overlap_ratio"]}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dim", type=int, default=2)
    ap.add_argument("--N", default="500,5000")
    ap.add_argument("--pressures", default="1,20,2e4")
    ap.add_argument("--friction", default="off,on")
    ap.add_argument("--seeds", type=seed_list, default=seed_list("1-5"))
    ap.add_argument("--granpack", default=str(pathlib.Path(__file__).resolve().parent.parent / "build" / "granpack"))
    ap.add_argument("--out", default="/tmp/granpack-prepare-grid")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    print(f"| N | p | friction | converged | wall median / max (s) | phi | Z_nr | amorphous | largest crystal-like | largest overlap |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for n in a.N.split(","):
        for p in a.pressures.split(","):
            for friction in a.friction.split(","):
                rows = [run(a.granpack, a.dim, n, p, friction, s, out / f"{n}_{p}_{friction}" / str(s)) for s in a.seeds]
                errors = [r["error"] for r in rows if "error" in r]
                if errors:
                    print(f"| {n} | {p} | {friction} | error: {errors[0]} |", flush=True)
                    continue
                ok = [r for r in rows if r["converged"]]
                walls = [r["wall_s"] for r in rows]
                mean = lambda k: statistics.fmean(r[k] for r in ok) if ok else float("nan")
                print(f"| {n} | {p} | {friction} | {len(ok)}/{len(rows)} | {statistics.median(walls):.1f} / {max(walls):.1f} | "
                      f"{mean('phi'):.4f} | {mean('Z_nonrattler'):.3f} | {sum(r['structure'] == 'amorphous' for r in rows)}/{len(rows)} | "
                      f"{max(r['crystal'] for r in rows):.3f} | {max(r['overlap'] for r in rows):.3g} |", flush=True)


if __name__ == "__main__":
    sys.exit(main())
