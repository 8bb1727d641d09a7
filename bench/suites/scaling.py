"""bench/run.py scaling: cost per particle-step versus N, and 1 versus 2 ranks."""

import re
import statistics
import tempfile

import numpy as np

from .common import COEFF, bench_args, packing, parse_timing, run_mpi, time_point, write_csv


# scaling with N and with ranks

def bench_scaling(args):
    sizes = [250, 500] if args.quick else [500, 1000, 2000, 5000, 10000]
    steps, warm = (100, 50) if args.quick else (300, 100)
    rows = []
    for n in sizes:
        data = packing(n, 0.50)
        t = time_point(data, "lubrough 1.0", COEFF, steps, warm, 1e-5, args.repeats)
        loops = [a for a, _ in t]
        rows.append(["1 rank", n, min(loops), statistics.median(loops)])
        print(f"N {n}: {min(loops) * 1e9:.1f} ns per particle-step")
    nbig = sizes[-1]
    data = packing(nbig, 0.50)
    for nproc in (1, 2):
        times, shares = [], []
        for _ in range(args.repeats):
            with tempfile.TemporaryDirectory() as d:
                log = run_mpi(nproc, bench_args(data, "lubrough 1.0", COEFF, steps, warm, 1e-5), d)
            loop, pair, nsteps, natoms = parse_timing(log)
            times.append(loop)
            shares.append(timing_shares(log))
        best = int(np.argmin(times))
        sh = shares[best]
        rows.append([f"{nproc} ranks", nbig, min(times) / (steps * nbig), statistics.median(times) / (steps * nbig),
                     sh.get("Pair", 0), sh.get("Neigh", 0), sh.get("Comm", 0)])
        print(f"N {nbig} on {nproc} ranks: loop {min(times):.3f} s; shares {sh}")
    write_csv("scaling" + ("_quick" if args.quick else ""),
              ["case", "N", "loop_min_s_per_particle_step", "loop_median", "pair_percent", "neigh_percent",
               "comm_percent"], rows)


def timing_shares(log):
    """Percent of the loop time per section of the last LAMMPS timing breakdown."""
    out = {}
    block = log[log.rfind("MPI task timing breakdown"):]
    for name in ("Pair", "Neigh", "Comm", "Modify", "Output", "Other"):
        m = re.search(rf"^{name}\s+\|.*\|\s*([0-9.]+)\s*$", block, re.M)
        if m:
            out[name] = float(m.group(1))
    return out
