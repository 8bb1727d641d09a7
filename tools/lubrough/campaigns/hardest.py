"""The hardest case of the convention study (part hardest-case; issue 28, item 6): homogeneous
shear at phi = 0.995 phi_m, N = 10^4, at the rigid-rough stiffness, at least 3 strain units, on 2
MPI ranks, checkpointed (hours: it resumes where a cut left it). Recorded along the run besides the
stresses: the atoms (none may be lost), the gap solver's extra sub-steps and backward-Euler
fallbacks, the collapsed gaps and the gaps held at the floor (compute pair lubrough, W[39] ...
W[42]); the report says whether every sample is finite.

phi_m is the Maron-Pierce fit of the default convention (c2_on) at N = 1000 in the convention grid
(0.580, doc/validation.md); the stiffness is the one the grid's rigid-rough search (item 2) finds
at its densest phi, 0.57, for c2_on (3e8), as the issue asks. At 0.577 that k~ leaves contacts
collapsed (a first try at 1e9 still held 8 % of them collapsed after 0.2 strain and needed 2602 steps
per 0.01 strain, more than a session); the report gives the fraction.
"""

import math

import numpy as np

from .. import sweep
from .common import SERIES, STEADY, TRUNCATION, _fmt, collapsed_fraction
from .convention import CONVENTIONS, REP, UNKEYED

PHIM_DEFAULT = 0.580
PHI = round(0.995 * PHIM_DEFAULT, 4)
KAPPA = 3e8
N = 10000
STRAIN = 3.0
CHECKPOINT = 0.1
#: the counters recorded besides the stresses
HARD_SERIES = dict(SERIES, atoms="atoms", substeps="c_W[39]", fallbacks="c_W[40]", floor="c_W[42]")


def hardest_file(outdir):
    return outdir / "hardest_case.csv"


def point(quick=False):
    base = {"phi": PHI, "mu": 0.5, "N": N, "strain": STRAIN, "kappa": KAPPA, "seed": 4928,
            "Rep": REP, **CONVENTIONS["c2_on"][0]}
    return dict(base, N=300, strain=0.05, kappa=1e8) if quick else base


def run_hardest(outdir, quick=False):
    sweep.run_points(sweep.SHEAR_INPUT, [point(quick)], hardest_file(outdir), outputs=sweep.SHEAR_OUTPUTS,
                     series=HARD_SERIES, series_every=sweep.SHEAR_SERIES_EVERY, derive=sweep.shear_derive,
                     steady=STEADY, checkpoint=0.02 if quick else CHECKPOINT, truncation=TRUNCATION,
                     nprocs=1 if quick else 2, runner="subprocess", progress=False, unkeyed=UNKEYED)


def hardest_section(outdir):
    lines = ["### The hardest case: phi = 0.995 phi_m at N = 10^4", "",
             f"examples/in.shear at the default convention (c2_on), phi = {PHI} (0.995 x its phi_m "
             f"{PHIM_DEFAULT}), N = {N}, k~ {KAPPA:g}, St {REP:g}, {STRAIN:g} strain units on 2 ranks, "
             f"a restart file every {CHECKPOINT:g} strain (part hardest-case)."]
    rows = sweep.read_results(hardest_file(outdir))
    if not rows:
        work = sorted((outdir / "hardest_case.d").glob("*/series.txt")) if (outdir / "hardest_case.d").exists() else []
        if work:
            data = np.loadtxt(work[0], ndmin=2)
            lines += ["", f"Still running: {data.shape[0]} samples so far (the point resumes from its newest "
                      "restart file when the part is run again)."]
        return lines + ["(not finished yet: tools/lubrough-validate --parts hardest-case)", ""]
    r = rows[0]
    steps = float(r["strain"]) / float(r["dt"])
    lines += ["", f"Finished {float(r['strain']):g} strain units ({steps:.3g} steps of {float(r['dt']):.3g}, "
              f"{r.get('resumes', 0)} resumes, {float(r['wall_s']) / 3600:.2f} h): eta_r "
              f"{_fmt(float(r['etar']), float(r['etar_err']), 4)}, eta_22 "
              f"{_fmt(float(r['eta22']), float(r['eta22_err']))}, eta_33 "
              f"{_fmt(float(r['eta33']), float(r['eta33_err']))}; atoms {float(r['atoms']):.0f} of {int(float(r['N']))}; "
              f"per step {float(r['substeps']):.3g} extra gap sub-steps, {float(r['fallbacks']):.3g} "
              f"backward-Euler fallbacks, {collapsed_fraction(r):.2g} "
              f"of the contacts collapsed, {float(r['floor']):.3g} gaps at the floor (means after the "
              f"transient); every stress finite: {all(math.isfinite(float(r[q])) for q in ('etar', 'eta22', 'eta33'))}.",
              ""]
    return lines
