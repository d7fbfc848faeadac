#!/usr/bin/python3
"""Runs `granpack prepare` over seeds and summarises the spread.
Results: bench/results/2026-12-17-preparation.md "Seed spread" and
docs/preparation.md "Enthalpy path and damped servo: the states they give".

    bench/prepare_seeds.py [--seeds 1-10] [--granpack PATH] [--out DIR]
                           [--compare "--relaxer damped"] -- PREPARE_OPTIONS...

Every seed runs `granpack prepare PREPARE_OPTIONS --seed S --out DIR/<label>/S`
one after the other; the table reads each run's summary.json. Printed per
protocol: converged runs, wall time (median, slowest, slowest / median),
steps, and phi and Z_nonrattler as mean +- standard error over the converged
seeds. With --compare, a second protocol (the same options plus these) runs
on the same seeds, and the differences of the means are given in units of
their combined standard error sqrt(SE_1^2 + SE_2^2).
"""
import argparse
import json
import math
import pathlib
import shlex
import statistics
import subprocess
import sys


def seed_list(text):
    if "-" in text:
        first, last = (int(x) for x in text.split("-"))
        if last < first:
            raise argparse.ArgumentTypeError(f"--seeds {text}: the range is empty")
        return list(range(first, last + 1))
    return [int(x) for x in text.split(",")]


def run_seeds(granpack, options, seeds, out):
    rows = []
    for seed in seeds:
        run_dir = out / str(seed)
        cmd = [granpack, "prepare", *options, "--seed", str(seed), "--out", str(run_dir)]
        done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode not in (0, 1):  # 1: no equilibrium, a result; anything else is an error
            sys.exit(f"prepare_seeds: {shlex.join(cmd)} exited {done.returncode}:\n{done.stderr}")
        s = json.loads((run_dir / "summary.json").read_text())
        rows.append({"seed": seed, "converged": s["converged"], "wall_s": s["wall_s"], "steps": s["steps"],
                     "phi": s["phi"], "Z_nonrattler": s["Z_nonrattler"], "force_ratio": s["unbalanced_force_ratio"]})
        print(f"  seed {seed}: converged {s['converged']}, {s['wall_s']:.1f} s, {s['steps']} steps, "
              f"phi {s['phi']:.4f}, Z_nr {s['Z_nonrattler']:.4f}", flush=True)
    return rows


def mean_se(values):
    m = statistics.fmean(values)
    se = statistics.stdev(values) / math.sqrt(len(values)) if len(values) > 1 else math.nan
    return m, se


def summarise(label, rows):
    ok = [r for r in rows if r["converged"]]
    walls = [r["wall_s"] for r in rows]
    median = statistics.median(walls)
    print(f"{label}: {len(ok)}/{len(rows)} converged; wall median {median:.1f} s, slowest {max(walls):.1f} s "
          f"(slowest / median {max(walls) / median:.2f}); steps median {statistics.median(r['steps'] for r in rows):.0f}")
    stats = {}
    for key in ("phi", "Z_nonrattler"):
        if ok:
            stats[key] = mean_se([r[key] for r in ok])
            print(f"  {key} = {stats[key][0]:.4f} +- {stats[key][1]:.4f} (mean +- SE over {len(ok)} converged)")
    return stats


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], usage=__doc__.split("\n\n")[1])
    ap.add_argument("--seeds", type=seed_list, default=list(range(1, 11)))
    ap.add_argument("--granpack", default=str(pathlib.Path(__file__).resolve().parent.parent / "build" / "granpack"))
    ap.add_argument("--out", default="out/prepare-seeds", type=pathlib.Path)
    ap.add_argument("--compare", default="", help="extra prepare options of a second protocol")
    ap.add_argument("options", nargs=argparse.REMAINDER)
    a = ap.parse_args()
    options = a.options[1:] if a.options[:1] == ["--"] else a.options
    if not pathlib.Path(a.granpack).is_file():
        sys.exit(f"prepare_seeds: {a.granpack} not built (make build)")
    protocols = [("default", options)]
    if a.compare:
        protocols.append((a.compare, options + shlex.split(a.compare)))
    results = []
    for i, (label, opts) in enumerate(protocols):
        print(f"granpack prepare {shlex.join(opts)} over seeds {a.seeds[0]}..{a.seeds[-1]}:", flush=True)
        rows = run_seeds(a.granpack, opts, a.seeds, a.out / f"protocol{i}")
        results.append(summarise(label, rows))
    if len(results) == 2:
        for key in ("phi", "Z_nonrattler"):
            if key in results[0] and key in results[1]:
                (m0, s0), (m1, s1) = results[0][key], results[1][key]
                combined = math.hypot(s0, s1)
                print(f"{key}: default - compared = {m0 - m1:+.4f} = {(m0 - m1) / combined:+.1f} combined SE")


if __name__ == "__main__":
    main()
