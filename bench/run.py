#!/usr/bin/env python3
"""LubRough benchmarks: what each effect and each accuracy setting costs (not pass/fail tests).

    bench/run.py effects [--quick] [--repeats R]     cost of each effect of pair lubrough
    bench/run.py baselines [--quick]                 against LAMMPS' pair granular (history) etc.

Every point runs build/lmp on one core (OMP_NUM_THREADS=1) on the same dense sheared packing, R
times; the LAMMPS loop time and the Pair share of the timing breakdown are recorded, and min and
median are reported per particle-step. Raw results go to bench/results/<name>.csv.
"""

import argparse
import csv
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
LMP = Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp"))
CACHE = HERE / "cache"
RESULTS = HERE / "results"

EFFECTS = [
    ("full model", "lubrough 1.0"),
    ("rolling off", "lubrough 1.0 rolling no"),
    ("twisting off", "lubrough 1.0 twisting no"),
    ("tangential lubrication off", "lubrough 1.0 tangential no"),
    ("friction off", "lubrough 1.0 friction no"),
    ("extras off (normal lubrication + contact)",
     "lubrough 1.0 tangential no rolling no twisting no friction no"),
    ("contact only", "lubrough 1.0 normal no tangential no rolling no twisting no friction no"),
]
COEFF = "1 1 kn 1e6 ktratio 0.5 mu 0.5 eps 1e-3"


def run_lmp(args, cwd):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [str(LMP), "-log", "log.lammps", "-screen", "none", "-nocite"] + args
    res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    log = (Path(cwd) / "log.lammps").read_text() if (Path(cwd) / "log.lammps").exists() else ""
    if res.returncode != 0:
        sys.exit(f"lmp failed: {' '.join(cmd)}\n{res.stdout[-2000:]}{res.stderr[-2000:]}{log[-2000:]}")
    return log


def packing(n, phi):
    CACHE.mkdir(exist_ok=True)
    path = CACHE / f"pack_{n}_{phi:.3f}.data"
    if not path.exists():
        with tempfile.TemporaryDirectory() as d:
            run_lmp(["-in", str(HERE / "in.pack"), "-var", "N", str(n), "-var", "phi", str(phi),
                     "-var", "out", str(path)], d)
    return path


def parse_timing(log):
    """(loop seconds, pair seconds, steps, atoms) of the last run in a log."""
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", log)
    pairs = re.findall(r"^Pair\s+\|\s+([0-9.eE+-]+)", log, re.M)
    loop, steps, atoms = loops[-1]
    return float(loop), float(pairs[-1]), int(steps), int(atoms)


def time_point(data, pairstyle, paircoeff, steps, warm, dt, repeats):
    rows = []
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as d:
            log = run_lmp(["-in", str(HERE / "in.bench"), "-var", "data", str(data),
                           "-var", "pairstyle", pairstyle, "-var", "paircoeff", paircoeff,
                           "-var", "steps", str(steps), "-var", "warm", str(warm),
                           "-var", "dt", str(dt)], d)
        loop, pair, nsteps, natoms = parse_timing(log)
        rows.append((loop / (nsteps * natoms), pair / (nsteps * natoms)))
    return rows


def machine():
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def write_csv(name, header, rows):
    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{name}.csv"
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["# " + machine() + "; " + time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())])
        w.writerow(header)
        w.writerows(rows)
    print(f"wrote {path}")


def bench_effects(args):
    n, steps, warm = (500, 300, 100) if args.quick else (2000, 1500, 300)
    data = packing(n, 0.50)
    rows = []
    for label, style in EFFECTS:
        t = time_point(data, style, COEFF, steps, warm, 1e-5, args.repeats)
        loops = [a for a, _ in t]
        pairs = [b for _, b in t]
        rows.append([label, style, n, steps, args.repeats, min(loops), statistics.median(loops),
                     min(pairs), statistics.median(pairs)])
        print(f"{label:45s} pair {min(pairs) * 1e9:8.1f} ns/particle-step (median {statistics.median(pairs) * 1e9:8.1f})")
    write_csv("effects" + ("_quick" if args.quick else ""),
              ["effects", "pair_style", "N", "steps", "repeats", "loop_min_s_per_particle_step",
               "loop_median", "pair_min_s_per_particle_step", "pair_median"], rows)


def bench_baselines(args):
    n, steps, warm = (500, 300, 100) if args.quick else (2000, 1500, 300)
    data = packing(n, 0.50)
    cases = [
        ("lubrough full model", "lubrough 1.0", COEFF),
        ("lubrough contact + friction only",
         "lubrough 1.0 normal no tangential no rolling no twisting no", COEFF),
        ("granular hooke + linear_history", "granular",
         "* * hooke 1e6 0.0 tangential linear_history 5e5 0.0 0.5 damping mass_velocity"),
        ("gran/hooke/history", "gran/hooke/history 1e6 5e5 0.0 0.0 0.5 1", ""),
    ]
    rows = []
    for label, style, coeff in cases:
        if not coeff:
            coeff = "* *"
        t = time_point(data, style, coeff, steps, warm, 1e-5, args.repeats)
        pairs = [b for _, b in t]
        loops = [a for a, _ in t]
        rows.append([label, style, n, steps, args.repeats, min(loops), statistics.median(loops),
                     min(pairs), statistics.median(pairs)])
        print(f"{label:45s} pair {min(pairs) * 1e9:8.1f} ns/particle-step")
    write_csv("baselines" + ("_quick" if args.quick else ""),
              ["case", "pair_style", "N", "steps", "repeats", "loop_min_s_per_particle_step",
               "loop_median", "pair_min_s_per_particle_step", "pair_median"], rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["effects", "baselines", "all"])
    ap.add_argument("--quick", action="store_true", help="small and short (a smoke test, seconds)")
    ap.add_argument("--repeats", type=int, default=None)
    args = ap.parse_args()
    if args.repeats is None:
        args.repeats = 2 if args.quick else 5
    if not LMP.exists():
        sys.exit(f"{LMP} not found: build first (bash tools/build.sh)")
    if args.what in ("effects", "all"):
        bench_effects(args)
    if args.what in ("baselines", "all"):
        bench_baselines(args)


if __name__ == "__main__":
    main()
