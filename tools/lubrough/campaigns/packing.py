"""The volume fraction of examples/in.shear's packings (part packing-phi).

With -var phidef nominal, as every shear point of doc/validation/ ran (common.SHEAR_UNKEYED,
convention.UNKEYED), in.shear sizes its box for phi with the mean radius a, N 4/3 pi a^3 / V = phi,
after drawing the diameters 2a (1 + 0.05 X), X standard normal. The spheres therefore fill phi times the packing's
sample mean of (r/a)^3: on average E[(1 + 0.05 X)^3] = 1 + 3 (0.05)^2 = 1.0075, with a scatter of
about 3 x 0.05 / sqrt(N) between packings. The ratio depends on the packing (seed, N and the MPI
ranks, whose random streams draw the radii), not on phi, so one short run per packing gives it:
the run prints its solid volume fraction (the line "solid volume fraction of the drawn radii").
"""

import csv
import math
import subprocess
import tempfile

from .. import correlations as corr
from .. import sweep
from ..sweep import runners
from . import convention
from .common import PHIM, REPO, SEEDS, bed_file, bed_key, nominal_h0, packing_file, read_beds, read_ratios

#: (N, MPI ranks, seeds) of the campaigns' packings: the sweeps at N = 1000 run one rank; the
#: paper-scale shear at N = 4000 and 10^4 ran on 2 ranks (paper_shear.ranks), the convention
#: study's N = 10^4 on one
PACKINGS = ((1000, 1, SEEDS), (10000, 1, SEEDS[:1]), (10000, 2, SEEDS[:1]), (4000, 2, SEEDS[:1]))
#: the polydispersity of in.shear's diameters (relative standard deviation)
SPREAD = 0.05
MARK = "solid volume fraction of the drawn radii ="
FIELDS = ("seed", "N", "nprocs", "phi", "phi_solid", "ratio")


def expected_ratio(spread=SPREAD):
    """E[(1 + s X)^3] for X standard normal: 1 + 3 s^2."""
    return 1.0 + 3.0 * spread ** 2


def ratio_scatter(N, spread=SPREAD):
    """The standard deviation of one packing's sample mean of (1 + s X)^3 over N spheres."""
    var = 15.0 * spread ** 6 + 36.0 * spread ** 4 + 9.0 * spread ** 2   # Var[(1 + s X)^3]
    return math.sqrt(var / N)


def printed(text, mark):
    """The number an example prints after ``mark``, None if it printed none."""
    for line in text.splitlines():
        if mark in line:
            return float(line.split(mark)[1].split()[0])
    return None


def parse(text):
    """The solid volume fraction that in.shear prints, None if the run printed none."""
    return printed(text, MARK)


def parse_bed(text):
    """The h0 of the drawn radii that the resuspension examples print, None if none."""
    return printed(text, BED_MARK)


def run_example(example, variables, nprocs, mark):
    """Run examples/<example> with ``variables`` (-var) in a scratch directory and return the
    number it prints after ``mark``."""
    cmd = [str(runners.lmp_binary()), "-in", str(REPO / "examples" / example), "-log", "none", "-nocite"]
    for k, v in variables.items():
        cmd += ["-var", k, str(v)]
    with tempfile.TemporaryDirectory() as d:
        res = subprocess.run(runners.mpi_command(cmd, nprocs), cwd=d, capture_output=True, text=True,
                             timeout=3600, env=runners.launch_env())
    val = printed(res.stdout, mark)
    if res.returncode != 0 or val is None:
        raise sweep.SweepError(f"{example} {variables} ({nprocs} ranks) printed no '{mark}': "
                               f"{res.stdout[-2000:]}{res.stderr[-2000:]}")
    return val


def measure(seed, N, nprocs, phi=0.5):
    """The solid volume fraction of one packing at the nominal ``phi`` (a 0.01-strain shear)."""
    return run_example("in.shear", {"N": N, "seed": seed, "phi": phi, "strain": 0.01, "phidef": "nominal"},
                       nprocs, MARK)


def measure_missing(path, fields, todo, have, row_of):
    """Append row_of(key) to the table ``path`` for every key of ``todo`` not in ``have``, the table
    rewritten after each (so a cut part resumes)."""
    rows = []
    if path.exists():
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
    for key in todo:
        if key in have:
            continue
        rows.append(row_of(key))
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fields)
            w.writeheader()
            w.writerows(rows)


def packing_row(key, phi=0.5):
    seed, N, nprocs = key
    solid = measure(seed, N, nprocs, phi)
    return {"seed": seed, "N": N, "nprocs": nprocs, "phi": phi, "phi_solid": solid, "ratio": solid / phi}


def run_packing(outdir, quick=False):
    """Measure every packing of the plan that the table does not hold yet, then the resuspension
    beds (run_beds); both resume."""
    plan = ((150, 1, SEEDS[:1]),) if quick else PACKINGS
    todo = [(seed, N, nprocs) for N, nprocs, seeds in plan for seed in seeds]
    measure_missing(packing_file(outdir), FIELDS, todo, read_ratios(outdir), packing_row)
    run_beds(outdir)


#: the resuspension examples print the height of a bed at phi0 0.50 holding their drawn spheres
BED_MARK = "h0 of the drawn radii ="
BED_FIELDS = ("scene", "N", "Lxz", "nprocs", "start", "phis", "h0", "h0_drawn")
#: the resuspension tables (their rows' beds are measured)
BED_TABLES = ("resusp_*.csv", "inertia_*.csv")


def measure_bed(key):
    """h0 of the drawn radii of one resuspension bed (bed_key), from a 1e-4-strain run."""
    scene, N, Lxz, nprocs, start, phis = key
    variables = {"N": N, "Lxz": repr(Lxz), "strain": "1e-4"}
    if scene == "gradient":
        variables.update(start=start, phis=repr(phis))
    return run_example(f"in.resusp.{scene}", variables, nprocs, BED_MARK)


def bed_keys(outdir):
    """The beds of every row of the resuspension tables (BED_TABLES), sorted."""
    keys = set()
    for pattern in BED_TABLES:
        for path in outdir.glob(pattern):
            keys.update(k for k in (bed_key(r) for r in sweep.read_results(path)) if k is not None)
    return sorted(keys)


def run_beds(outdir):
    """Measure every bed of the resuspension tables that bed_h0.csv does not hold (resumes)."""
    def row_of(key):
        return dict(zip(BED_FIELDS, key + (nominal_h0(key[1], key[2]), measure_bed(key))))
    measure_missing(bed_file(outdir), BED_FIELDS, bed_keys(outdir), read_beds(outdir), row_of)


def beds_lines(outdir):
    beds = read_beds(outdir)
    if not beds:
        return []
    lines = ["### The resuspension beds", "",
             "The resuspension examples size their scene with h0 = N 4/3 pi a^3 / (0.50 Lxz^2), a bed at phi0 "
             "0.50 of N spheres of the mean radius; their drawn spheres (5 % spread, cut at 10 %) fill a bed of "
             "height 'h0 of the drawn radii' (part packing-phi, from the examples' own line). The "
             "resuspension tables' h0, h/h0 and A are taken with it.", "",
             "| scene | N | Lxz | MPI ranks | start | h0 | h0 of the drawn radii | ratio |",
             "|---|---|---|---|---|---|---|---|"]
    for (scene, N, Lxz, nprocs, start, phis), h in sorted(beds.items()):
        h0 = nominal_h0(N, Lxz)
        lines.append(f"| {scene} | {N} | {Lxz:g} | {nprocs} | {start}{'' if start == 'bed' else f' (phis {phis:g})'} | "
                     f"{h0:.4f} | {h:.4f} | {h / h0:.5f} |")
    return lines + [""]


def packing_section(outdir):
    ratios = read_ratios(outdir)
    lines = ["## The volume fraction of the shear packings", "",
             "The shear points ran examples/in.shear with -var phidef nominal (its default is now the "
             "solid phi): it sizes its box with the mean radius (phi = N 4/3 pi a^3 / V) and draws "
             f"the diameters with a {100 * SPREAD:g} % spread, so its spheres fill phi times the packing's "
             f"mean of (r/a)^3: {expected_ratio():.4f} on average, with a scatter of "
             f"{ratio_scatter(1000):.4f} between packings at N = 1000 and {ratio_scatter(10000):.4f} at "
             "N = 10^4 (lubrough.campaigns.packing). The shear points ran under that nominal phi, and "
             "the tables list it as 'phi'; the solid volume fraction of a point is its phi times its "
             "packing's ratio below (part packing-phi; the ratio does not depend on phi), the mean over "
             "its packings where several ran. The paper's phi is the solid fraction, so every comparison "
             "with the paper (its fits, phi_m, lambda_3's fit, phi/phi_m, the profiles' phi) is taken at "
             "the solid phi.", ""]
    if not ratios:
        return lines + ["(not measured: tools/lubrough-validate --parts packing-phi)", ""]
    lines += ["| packing (seed) | N | MPI ranks | solid / nominal phi | (ratio - mean) / scatter |",
              "|---|---|---|---|---|"]
    for (seed, N, nprocs), r in sorted(ratios.items(), key=lambda kv: (kv[0][1], kv[0][2], kv[0][0])):
        z = (r - expected_ratio()) / ratio_scatter(N)
        lines.append(f"| {seed} | {N} | {nprocs} | {r:.5f} | {z:+.1f} |")
    at1000 = [r for (_s, N, _p), r in ratios.items() if N == 1000]
    if len(at1000) >= 2:
        lines += ["", f"The packings at N = 1000 differ by {100 * (max(at1000) - min(at1000)):.2f} % in solid "
                  "volume fraction at the same phi. Near phi_m, where eta grows as (1 - phi/phi_m)^-2, that "
                  "separates a packing that flows rigid-rough from one that jams (section 'The rigid-rough "
                  "search')."]
    lines.append("")
    return lines + solid_lines(outdir) + beds_lines(outdir)


def at_solid(rows_by_phi, ratio):
    """{solid phi: row} of {nominal phi: row}, one packing of that solid/nominal ratio."""
    return {phi * ratio: r for phi, r in rows_by_phi.items()}


def large_sets(outdir):
    """{"default" | "paper": (label, {nominal phi: row}, ratio or None)} of the N = 10^4 shear
    points, one packing each: the default (paper-scale shear, 2 ranks) and the paper convention
    (convention study, 1 rank)."""
    ratios = read_ratios(outdir)
    paper = {round(float(r["phi"]), 4): r for r in sweep.read_results(convention.large_file(outdir))}
    return {"default": ("default c2_on (St 3e-3, 2 ranks)", convention.default_at(outdir, convention.LARGE_N),
                        ratios.get((SEEDS[0], convention.LARGE_N, 2))),
            "paper": (f"paper convention {convention.PAPER} (St 3e-2, 1 rank)", paper,
                      ratios.get((SEEDS[0], convention.LARGE_N, 1)))}


def _merit_at(rows_by_phi, ratio):
    """convention.merit of eta_22 and eta_33 against the paper's fits with each row's phi scaled by
    ``ratio`` (1: the nominal phi)."""
    return convention.merit({phi: {q: (float(r[q]),) for q in ("eta22", "eta33")}
                             for phi, r in at_solid(rows_by_phi, ratio).items()})


def solid_lines(outdir):
    """The paper's phi is the solid fraction of its spheres (the authors' protocol compresses until
    1 - porosity() passes the target: bench/yade_authors_shear.py): the N = 10^4 points (one packing
    each, so one exact ratio) against the paper's fits at their nominal and at their solid phi."""
    rows = []
    for label, pts, ratio in large_sets(outdir).values():
        if not pts or ratio is None:
            continue
        for phi in sorted(pts):
            r = pts[phi]
            cells = [f"{float(r[q]) / float(fit(x, phim=PHIM)):.2f}"
                     for q, fit in (("eta22", corr.chevremont_eta22), ("eta33", corr.chevremont_eta33))
                     for x in (phi, phi * ratio)]
            rows.append(f"| {label} | {phi:g} | {phi * ratio:.4f} | " + " | ".join(cells) + " |")
        m0, m1 = _merit_at(pts, 1.0), _merit_at(pts, ratio)
        if m0 is not None and m1 is not None:
            rows.append(f"| {label}: RMS of ln(ours / fit) over 0.6 < phi/{PHIM:g} < 0.95 | | | {m0[0]:.3f} | "
                        f"{m1[0]:.3f} | | |")
    if not rows:
        return []
    return (["### The N = 10^4 points at their solid volume fraction", "",
             "The paper's phi is the solid fraction of its spheres: the authors' protocol compresses until "
             "1 - porosity() passes the target (bench/yade_authors_shear.py). Each N = 10^4 point is one "
             "packing, so its solid phi is exact: eta_22 and eta_33 over the paper's fits (phi_m "
             f"{PHIM:g}) at the nominal and at the solid phi. The figure table and the convention and "
             "friction sections compare every point with the paper at its solid phi.", "",
             "| set | phi | solid phi | eta_22 / fit (nominal) | eta_22 / fit (solid) | eta_33 / fit (nominal) | "
             "eta_33 / fit (solid) |", "|---|---|---|---|---|---|---|"] + rows + [""])
