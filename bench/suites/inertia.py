"""bench/run.py inertia: eta_r, eta_22, eta_33 versus St and k~, and the cost."""

import re
import tempfile
from pathlib import Path

import numpy as np

from .common import add_row_locked, block_average, read_csv_rows, shear_point


# inertia and stiffness: examples/in.shear at its automatic step, St and k~ varied one at a time

INERTIA_BASE = {"N": 1000, "strain": 1.5, "kappa": 1e7, "Rep": 3e-3, "mu": 0.5, "cutlub": 2.0}
INERTIA_AXES = {"Rep": [3e-2, 1e-2, 3e-3, 1e-3], "kappa": [3e6, 3e7, 1e8]}
INERTIA_PHIS = [0.50, 0.45, 0.55]
INERTIA_HEADER = ["phi", "axis", "value", "N", "strain", "Rep", "kappa", "dt", "eta_r", "eta_r_err",
                  "eta_22", "eta_22_err", "eta_33", "eta_33_err", "loop_s", "s_per_unit_strain",
                  "s_per_particle_step"]


def bench_inertia(args):
    """eta_r, eta_22, eta_33 against the cost of a unit of strain when the Stokes number St = Re_p
    and the stiffness k~ = k_n/(eta gdot a) change one at a time around (St 3e-3, k~ 1e7), at
    examples/in.shear's automatic step (fix lubrough/timestep 0.8), N = 1000, the last half of 1.5
    strain units averaged (block-averaged errors). Cheapest points first, one phi after the other
    (phi 0.50, the examples' default, first); resumable, and safe to run side by side (one phi per
    process): rows already in inertia.csv are kept."""
    base = dict(INERTIA_BASE)
    axes, phis = INERTIA_AXES, args.phi_inertia
    if args.quick:
        base.update({"N": 250, "strain": 0.02})
        axes, phis = {"Rep": [1e-2, 3e-3]}, phis[:1]
    name = "inertia" + ("_quick" if args.quick else "")
    for phi in phis:
        points = {}
        for axis, values in axes.items():
            for val in values:
                p = dict(base, phi=phi)
                p[axis] = val
                points[(axis, val)] = p
        # cost per unit strain ~ N sqrt(k~/St): the cheap points first (or only those asked for)
        order = sorted(points, key=lambda k: np.sqrt(points[k]["kappa"] / points[k]["Rep"]))
        if args.inertia_only:
            wanted = {(a, float(v)) for a, v in (w.split("=") for w in args.inertia_only)}
            order = [k for k in order if (k[0], float(k[1])) in wanted]
        for axis, val in order:
            p = points[(axis, val)]
            rows = read_csv_rows(name, INERTIA_HEADER)    # another process may have added rows
            have = [r for r in rows if float(r[0]) == phi and float(r[5]) == p["Rep"]
                    and float(r[6]) == p["kappa"] and int(r[3]) == p["N"]]
            if have:
                if not any(r[1] == axis and float(r[2]) == val for r in have):
                    add_row_locked(name, INERTIA_HEADER, [str(phi), axis, str(val)] + have[0][3:])
                continue
            with tempfile.TemporaryDirectory() as d:
                _, loop, steps, atoms, log = shear_point(p, d)
                raw = np.loadtxt(Path(d) / "series.txt", comments="#", ndmin=2)
            dt = float(re.findall(r"Fix lubrough/timestep: time step ([0-9.eE+-]+)", log)[-1])
            # columns: step strain sxyC sxyL sxxC sxxL syyC syyL szzC szzL ...
            series = np.column_stack([raw[:, 1], 1.0 + raw[:, 2] + raw[:, 3], -(raw[:, 6] + raw[:, 7]),
                                      -(raw[:, 8] + raw[:, 9])])
            stats = []
            sel = series[series[:, 0] >= 0.5 * p["strain"]]
            for col in (1, 2, 3):
                if len(sel) >= 10:
                    stats += list(block_average(sel[:, col], 5))
                else:
                    stats += [float(np.mean(sel[:, col])), float("nan")]
            row = [phi, axis, val, p["N"], p["strain"], p["Rep"], p["kappa"], dt] + stats + \
                  [loop, loop / p["strain"], loop / (steps * atoms)]
            add_row_locked(name, INERTIA_HEADER, [str(x) for x in row])
            print(f"phi {phi} {axis}={val}: dt {dt:.3g}, eta_r {stats[0]:.4g} +- {stats[1]:.2g}, eta_22 "
                  f"{stats[2]:.4g} +- {stats[3]:.2g}, eta_33 {stats[4]:.4g} +- {stats[5]:.2g}, "
                  f"{loop / p['strain']:.0f} s per unit strain", flush=True)
