"""bench/run.py accuracy and accuracy-cost: accuracy versus cost of the settings of examples/in.shear."""

import statistics
import sys
import tempfile
import time

import numpy as np

from .common import BASE, block_average, packing, read_csv_rows, shear_point, time_point, write_csv


# accuracy versus cost: examples/in.shear with one setting changed at a time

AXES = {
    "dtfrac": [0.4, 0.8, 1.0],
    "kappa": [1e6, 1e7, 3e7],
    "theta": [0.5, 0.55, 1.0],
    "cutlub": [1.0, 2.0],
    "N": [300, 600],
}
# the converged end of each axis (smallest dt, stiffest, largest N ...)
REFERENCE_END = {"dtfrac": 0.4, "kappa": 3e7, "theta": 1.0, "cutlub": 2.0, "N": 600}


def window_stats(series, strain, frac=0.5, nblocks=5):
    """Means and block-average errors of eta_r and eta_22 over the last frac of the strain."""
    sel = series[series[:, 0] >= (1.0 - frac) * strain]
    out = []
    for col in (1, 2):
        if len(sel) >= 2 * nblocks:
            out += list(block_average(sel[:, col], nblocks))
        else:   # too short for error bars (quick mode)
            out += [float(np.mean(sel[:, col])), float("nan")]
    return out + [float(np.mean(sel[:, 3]))]


def bench_accuracy(args):
    base = dict(BASE)
    phis = args.phi
    axes = AXES
    if args.quick:
        base.update({"N": 250, "strain": 0.02})
        axes = {"dtfrac": [0.5, 0.8], "theta": [0.55, 1.0]}
        phis = phis[:1]
    rows = []
    done = {}
    for phi in phis:
        for axis, values in axes.items():
            for val in values:
                params = dict(base, phi=phi)
                params[axis] = val
                key = tuple(sorted(params.items()))
                if key not in done:   # the base point is shared by every axis: run it once
                    with tempfile.TemporaryDirectory() as d:
                        t0 = time.time()
                        done[key] = shear_point(params, d) + (time.time() - t0,)
                series, loop, steps, atoms, log, wall = done[key]
                etar, detar, eta22, deta22, ncoll = window_stats(series, params["strain"])
                strain_time = loop / params["strain"]
                rows.append([phi, axis, val, params["N"], params["strain"], etar, detar, eta22, deta22,
                             ncoll, loop, strain_time, loop / (steps * atoms), wall])
                print(f"phi {phi} {axis}={val}: eta_r {etar:.3g} +- {detar:.2g}, eta_22 {eta22:.3g} "
                      f"+- {deta22:.2g}, {strain_time:.1f} s per strain")
                # the averaging window: from the base run, windows of 1/4, 1/2, 3/4 of the strain
                if axis == "dtfrac" and val == base["dtfrac"]:
                    for frac in (0.25, 0.5, 0.75):
                        e1, de1, e2, de2, nc = window_stats(series, params["strain"], frac)
                        rows.append([phi, "window", frac, params["N"], params["strain"], e1, de1, e2, de2,
                                     nc, loop * frac, strain_time, loop / (steps * atoms), wall])
    header = ["phi", "axis", "value", "N", "strain", "eta_r", "eta_r_err", "eta_22", "eta_22_err",
              "collapsed_pairs_mean", "loop_s", "s_per_unit_strain", "s_per_particle_step", "wall_s"]
    name = "accuracy" + ("_quick" if args.quick else "")
    # the rows of the other volume fractions stay (each phi is its own campaign of runs)
    kept = [r for r in read_csv_rows(name, header) if float(r[0]) not in [float(p) for p in phis]]
    write_csv(name, header, kept + rows)


def shear_dt(dtfrac, kappa, rep=3e-3):
    """examples/in.shear's time step (dtfrac x its stable-step estimate) for eta = gdot = a = 1."""
    m = 4.0 / 3.0 * np.pi * rep * 0.85 ** 3
    return dtfrac * 0.4 * np.sqrt(m / (3.5 * 0.5 * kappa + 2.5 * 0.5 * kappa))


def bench_accuracy_cost(args):
    """The cost of every accuracy setting, timed with repeats: short sheared runs of in.bench on a
    packing at the setting's phi and N with the setting's pair style, coefficients and time step
    (the long accuracy runs give the answers; their single loop times are not the cost figures)."""
    name = "accuracy" + ("_quick" if args.quick else "")
    header = ["phi", "axis", "value", "N", "strain", "eta_r", "eta_r_err", "eta_22", "eta_22_err",
              "collapsed_pairs_mean", "loop_s", "s_per_unit_strain", "s_per_particle_step", "wall_s"]
    rows = read_csv_rows(name, header)
    if not rows:
        sys.exit(f"no {name}.csv: run bench/run.py accuracy first")
    steps, warm = (100, 50) if args.quick else (1000, 300)
    out, seen = [], {}
    for r in rows:
        phi, axis, val = float(r[0]), r[1], float(r[2])
        if axis == "window":
            continue
        p = dict(BASE, phi=phi)
        p[axis] = int(val) if axis == "N" else val
        if args.quick:
            p["N"] = min(int(p["N"]), 250)
        key = tuple(sorted(p.items()))
        if key in seen:
            out.append([phi, axis, r[2]] + seen[key])
            continue
        data = packing(int(p["N"]), round(phi, 3))
        dt = shear_dt(p["dtfrac"], p["kappa"])
        style = f"lubrough 1.0 theta {p['theta']} cutoff {p['cutlub']}"
        coeff = f"1 1 kn {p['kappa']} ktratio 0.5 mu {p['mu']} eps 1e-3"
        t = time_point(data, style, coeff, steps, warm, dt, args.repeats)
        loops = [a for a, _ in t]
        mn, md = min(loops), statistics.median(loops)
        seen[key] = [int(p["N"]), dt, args.repeats, mn, md, mn * int(p["N"]) / dt, md * int(p["N"]) / dt]
        out.append([phi, axis, r[2]] + seen[key])
        print(f"phi {phi} {axis}={r[2]}: {mn * 1e9:.0f} ns per particle-step (median {md * 1e9:.0f}), "
              f"{mn * int(p['N']) / dt:.1f} s per unit strain")
    write_csv("accuracy_cost" + ("_quick" if args.quick else ""), ["phi", "axis", "value", "N", "dt", "repeats",
                               "loop_min_s_per_particle_step", "loop_median_s_per_particle_step",
                               "s_per_unit_strain_min", "s_per_unit_strain_median"], out)
