"""bench/run.py hardcase: cost and gap-solver sub-stepping near phi_m."""

import re
import tempfile

import numpy as np

from .common import BASE, shear_point, write_csv


# hard cases: near phi_m

def bench_hardcase(args):
    phim = 0.58
    fracs = [0.9, 0.95] if args.quick else [0.9, 0.95, 0.99, 0.995]
    n, strain = (250, 0.02) if args.quick else (500, 0.3)
    rows = []
    for f in fracs:
        params = dict(BASE, N=n, strain=strain, phi=round(f * phim, 4))
        with tempfile.TemporaryDirectory() as d:
            series, loop, steps, atoms, log = shear_point(params, d)
        sub = re.findall(r"^\s*\d+\s+\S+\s+\S+\s+\S+\s+\S+\s+\S+\s+(\S+)\s*$", log, re.M)
        m = re.search(r"smallest gap u/h_c = (\S+) this run; (\d+) pair-steps with a collapsed gap.*?, (\d+) held", log)
        umin, ncoll, nfloor = (float(m.group(1)), int(m.group(2)), int(m.group(3))) if m else (np.nan, 0, 0)
        substeps = float(np.nanmean(series[:, 5])) if len(series) else float("nan")
        fallbacks = float(np.nanmean(series[:, 6])) if len(series) else float("nan")
        rows.append([f, params["phi"], n, loop / (steps * atoms), loop / strain, ncoll / steps, nfloor / steps,
                     umin, substeps, fallbacks])
        print(f"phi/phi_m {f}: {loop / (steps * atoms) * 1e9:.0f} ns/particle-step, "
              f"collapsed {ncoll / steps:.1f} pairs/step, floor {nfloor / steps:.2f} pairs/step")
    write_csv("hardcase" + ("_quick" if args.quick else ""),
              ["phi_over_phim", "phi", "N", "s_per_particle_step", "s_per_unit_strain",
               "collapsed_pairs_per_step", "floor_pairs_per_step", "smallest_u_over_hc",
               "extra_substeps_per_step", "fallbacks_per_step"], rows)
