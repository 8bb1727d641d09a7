"""doc/performance.md: inertia and stiffness: the viscosities against St and k~, and their cost (bench/report.py)."""

import csv
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

from .common import f, read

import run as benchrun  # bench/run.py: the dt-limit table and the example settings


def section_inertia(suffix):
    """Inertia and stiffness (bench/run.py inertia): eta_r, eta_22, eta_33 against the cost of a
    unit of strain, St and k~ varied one at a time; the cheapest value of each within the
    statistical error of that axis' converged end (smallest St, stiffest k~)."""
    machine, rows = read("inertia" + suffix)
    if not rows:
        return []
    lines = ["## Inertia and stiffness: what they cost and what they change", "",
             f"Machine and date: {machine}. `bench/run.py inertia`: examples/in.shear at its automatic "
             f"step (fix lubrough/timestep {benchrun.DT_FACTOR:g}"
             + (f", with the estimate of before its calibration against the measured limit "
                f"({benchrun.estimate_constant():g} instead of {benchrun.estimate_constant(machine):.3g} "
                "sqrt(m/K)): the dt column is the step each run took"
                if benchrun.estimate_constant(machine) != benchrun.estimate_constant() else "")
             + f"), N = {rows[0]['N']}, mu 0.5, cutoff 2, full model, "
             f"{rows[0]['strain']} strain units with the last half averaged (5 block averages), the "
             "Stokes number St = Re_p and the stiffness k~ = k_n/(eta gdot a) varied one at a time "
             "around (3e-3, 1e7). The cost of a unit of strain scales as N/dt and dt as "
             "sqrt(St/k~); 'relative cost' is dt(3e-3, 1e7)/dt from the steps the runs took, the "
             "wall time per unit strain is the single run's (the other core was busy, so it is noisy). "
             "A value is 'within' when eta_r, eta_22 and eta_33 are all within 2 combined standard "
             "errors of the axis' converged end (St 1e-3, k~ 1e8)."
             + (" These runs predate the cap of fix lubrough/timestep (bound 2.5, examples/in.shear's "
                "dtbound): their steps are 0.8 x the uncapped estimate, which at St 0.03 lies above "
                "the cap on the validation campaign's packings (doc/validation.md measures St "
                "0.03 with and without it)." if benchrun.before_bound(machine)
                else ""), "",
             "| phi | varied | St | k~ | dt | eta_r | eta_22 | eta_33 | relative cost | s per unit strain | within |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    ends = {"Rep": min, "kappa": max}
    summary = []
    for phi in sorted({float(r["phi"]) for r in rows}):
        sel = [r for r in rows if float(r["phi"]) == phi]
        base = [r for r in sel if float(r["Rep"]) == 3e-3 and float(r["kappa"]) == 1e7]
        dt0 = float(base[0]["dt"]) if base else float("nan")
        for axis in ("Rep", "kappa"):
            # the base point (St 3e-3, k~ 1e7) belongs to both axes; it was run once
            ax = [r for r in sel if r["axis"] == axis]
            if base and not any(float(r["Rep"]) == 3e-3 and float(r["kappa"]) == 1e7 for r in ax):
                ax.append(dict(base[0], axis=axis, value=base[0][axis]))
            ax = sorted(ax, key=lambda r: float(r["value"]))
            if not ax:
                continue
            endv = ends[axis](float(r["value"]) for r in ax)
            end = next(r for r in ax if float(r["value"]) == endv)
            converged = endv == (1e-3 if axis == "Rep" else 1e8)
            cheapest = None
            for r in ax:
                ok = all(abs(float(r[q]) - float(end[q])) <= 2.0 * math.hypot(float(r[q + "_err"]), float(end[q + "_err"]))
                         for q in ("eta_r", "eta_22", "eta_33"))
                rel = dt0 / float(r["dt"])
                if ok and (cheapest is None or rel < cheapest[1]):
                    cheapest = (float(r["value"]), rel)
                lines.append(f"| {phi} | {'St' if axis == 'Rep' else 'k~'} | {float(r['Rep']):g} | {float(r['kappa']):g} | "
                             f"{float(r['dt']):.3g} | {float(r['eta_r']):.4g} ± {float(r['eta_r_err']):.2g} | "
                             f"{float(r['eta_22']):.4g} ± {float(r['eta_22_err']):.2g} | "
                             f"{float(r['eta_33']):.4g} ± {float(r['eta_33_err']):.2g} | {rel:.2f} | "
                             f"{float(r['s_per_unit_strain']):.0f} | {'end' if r is end else ('yes' if ok else 'no')} |")
            name = "St" if axis == "Rep" else "k~"
            if not converged:
                summary.append(f"phi {phi}, {name}: the converged end ({'1e-3' if axis == 'Rep' else '1e8'}) "
                               f"is not run yet (campaign cut; resume with bench/run.py inertia)")
            elif cheapest:
                summary.append(f"phi {phi}, {name}: the cheapest value within the errors of {name} = "
                               f"{endv:g} is {cheapest[0]:g} (relative cost {cheapest[1]:.2f})")
    lines.append("")
    lines += [f"- {t}." for t in summary]
    errs = [float(r[q + "_err"]) / float(r[q]) for r in rows for q in ("eta_r", "eta_22", "eta_33")
            if float(r[q]) > 0]
    if errs:
        lines += ["", f"One run per setting: the relative errors are {100 * min(errs):.0f} to "
                  f"{100 * max(errs):.0f} %, so 'within' is a statement at that resolution (where an "
                  "axis is not monotonic, e.g. a middle value outside and a cheaper one inside, the "
                  "noise decides). The examples keep St = 3e-3 (the paper's criterion Re_p < 5e-3) and "
                  "k~ = 1e7 (rigid-rough at phi 0.5): a cheaper default would need differences "
                  "resolved below these errors, i.e. longer windows or several packings per setting. "
                  "doc/validation.md ('Inertia and stiffness with several packings', "
                  "tools/lubrough-validate part paper-shear-inertia) has that for St = 1e-2 and 3e-2 "
                  "and k~ = 3e6 at phi 0.45, 0.50, 0.55: "
                  "the paper-scale campaign's 3 packings of N = 1000 over 4.5 strain units each, "
                  "against its St = 3e-3 runs."]
    return lines + [""]
