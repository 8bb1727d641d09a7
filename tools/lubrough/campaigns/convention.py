"""Which convention the paper's numbers come from (part convention-grid): homogeneous shear at
N = 1000 over a grid of the settings in which the paper's code may have differed from today's.

A convention is a setting of pair lubrough that one state of Yade's LubricationPhys integrates
(doc/validation/yade-history.md gives the commits): the lubrication range (MaxDist: 1 mean radius
before July 2019 and in the authors' resuspension script, 2 since) and whether the near-contact
rolling and twisting torques act (every scheme before July 2019 and scheme 0 since October 2021:
yes; scheme 2, the default from August 2019 to October 2021 and the setting of every author
script: no, its far-band torque being the one that cannot run at the paper's St). The stiffness
is the grid's third axis from phi 0.50 on. No value is fitted to the paper's curves: each
convention is compared with them as it is.

The points run examples/in.shear as the paper-scale shear does (paper_shear: 4.5 strain units,
checkpointed series, pymbar's transient cut), at St = Re_p = 3e-2 with in.shear's capped step
(the inertia section shows it equal to St 3e-3 within errors at phi 0.45 ... 0.55); the two
conventions the paper-scale shear ran at St 3e-3 run again at 3e-2, so that every convention
shares St and the St change is checked at all six phi. Everything resumes.
"""

import math

import numpy as np

from .. import correlations as corr
from .. import plots, sweep
from . import yade_authors
from .common import (CHECKPOINT, PHIM, PHIS, SEEDS, SERIES, STEADY, STRAIN, TRUNCATION, WINDOW, _fmt,
                     collapsed_fraction, combine, paper_file, phim_fit, read_ratios, row_solid_phi, solid_phi,
                     steady_window)

#: the conventions: name -> (pair settings, what it is in Yade's history)
CONVENTIONS = {
    "c2_on": (dict(cutlub=2.0, rolling="yes", twisting="yes"),
              "Yade 2023.02a defaults (resolution 0, MaxDist 2; 52f0c5a72, 2021-10): our default"),
    "c2_rolloff": (dict(cutlub=2.0, rolling="no", twisting="yes"),
                   "grid member: rolling torque off, twisting on (no single Yade state)"),
    "c2_off": (dict(cutlub=2.0, rolling="no", twisting="no"),
               "scheme 2 with MaxDist 2 (the default 2019-08 to 2021-10, ae4a68d88; the shear "
               "example SimpleShear_lubrication.py) without its far-band torque"),
    "c1_on": (dict(cutlub=1.0, rolling="yes", twisting="yes"),
              "before MaxDist (cf620677a, 2019-07): cutoff 1 mean radius, torques unguarded"),
    "c1_rolloff": (dict(cutlub=1.0, rolling="no", twisting="yes"),
                   "grid member: cutoff 1, rolling torque off, twisting on"),
    "c1_off": (dict(cutlub=1.0, rolling="no", twisting="no"),
               "scheme 2 with MaxDist 1: the authors' Resuspension.py"),
}
#: the order in which the conventions run (the new ones first, the St check after)
ORDER = ("c1_off", "c2_off", "c1_on", "c1_rolloff", "c2_on", "c2_rolloff")
#: the default and the two conventions without torques: their packings run first
MAIN = ("c2_off", "c1_off", "c2_on")
REP = 3e-2
KAPPA_GRID = 1e7
#: the stiffness axis, from phi 0.50 on (k~ 1e6: the authors' examples)
KAPPA_AXIS = (1e6,)
KAPPA_PHIS = (0.50, 0.53, 0.55, 0.57)
#: the rigid-rough search (item 2 of issue 28): stiffer k~ for the (convention, phi) where k~ 1e7
#: keeps more than 1 % of the contacts collapsed on the first packing (the default and the two
#: conventions without torques)
RIGID_CASES = (("c2_on", 0.55), ("c2_on", 0.57), ("c2_off", 0.57), ("c1_off", 0.57))
RIGID_KAPPAS = (3e7, 1e8, 3e8)
RIGID_MAX_COLLAPSED = 0.01
#: in.shear's settings that the points do not name, fixed at the values they ran with
UNKEYED = {"dtfactor": 0.8, "dtbound": 2.5, "dtfrac": 0.0, "theta": 0.55, "phidef": "nominal"}
#: where the figure of merit is taken (phi / phi_m, phi_m the paper's 0.58)
MERIT_RANGE = WINDOW
MERIT_TOL = 0.25


def grid_file(outdir):
    return outdir / "convention_grid.csv"


def convention_of(row):
    """The name of the convention a result row ran (None if none)."""
    twisting = row.get("twisting") or "yes"
    for name, (s, _) in CONVENTIONS.items():
        if (float(row["cutlub"]) == s["cutlub"] and row["rolling"] == s["rolling"]
                and twisting == s["twisting"]):
            return name
    return None


def grid_points(conventions=ORDER, phis=PHIS, seeds=SEEDS, kappa=KAPPA_GRID, N=1000, strain=STRAIN):
    """The points of one stage, in the order they run: per packing, per convention, every phi."""
    return [{"phi": phi, "mu": 0.5, "N": N, "strain": strain, "kappa": kappa, "seed": s, "Rep": REP,
             **CONVENTIONS[c][0]} for s in seeds for c in conventions for phi in phis]


def stages(quick=False):
    """The grid in the order it runs: the first packing of every convention and its stiffness
    axis, the other two packings of the main conventions, the rigid-rough search, the other two
    packings of the rest, then their stiffness axis for the main conventions."""
    if quick:
        return [grid_points(("c1_off",), (0.45,), SEEDS[:1], N=150, strain=0.06)]
    first, rest = SEEDS[:1], SEEDS[1:]
    others = tuple(c for c in ORDER if c not in MAIN)
    return ([grid_points(seeds=first)]
            + [grid_points(phis=KAPPA_PHIS, seeds=first, kappa=k) for k in KAPPA_AXIS]
            + [grid_points(MAIN, seeds=rest)]
            + [[p for k in RIGID_KAPPAS for c, phi in RIGID_CASES
                for p in grid_points((c,), (phi,), first, kappa=k)]]
            + [grid_points(others, seeds=rest)]
            + [grid_points(MAIN, KAPPA_PHIS, rest, kappa=k) for k in KAPPA_AXIS])


#: the examples' -var convention paper (examples/in.shear): the paper's stated range (2 mean radii)
#: with the torques of the scheme Yade ran by default while the paper's runs were made
PAPER = "c2_off"
LARGE_N = 10000


def large_file(outdir):
    return outdir / f"convention_{PAPER}_N{LARGE_N}.csv"


def large_points(quick=False):
    """The examples' paper convention at the paper's N, one packing, the six phi."""
    if quick:
        return grid_points((PAPER,), (0.45,), SEEDS[:1], N=150, strain=0.06)
    return grid_points((PAPER,), PHIS, SEEDS[:1], N=LARGE_N)


def run_grid(outdir, quick=False, jobs=1):
    todo = stages(quick)
    # the paper convention at N = 10^4 after the main conventions' three packings at N = 1000 and
    # the rigid-rough search
    plan = [(pts, grid_file(outdir)) for pts in todo[:4]] + [(large_points(quick), large_file(outdir))]
    plan += [(pts, grid_file(outdir)) for pts in todo[4:]]
    for pts, out in plan:
        sweep.run_points(sweep.SHEAR_INPUT, pts, out, outputs=sweep.SHEAR_OUTPUTS,
                         series=SERIES, series_every=sweep.SHEAR_SERIES_EVERY,
                         derive=sweep.shear_derive, steady=STEADY,
                         checkpoint=0.02 if quick else CHECKPOINT, truncation=TRUNCATION,
                         nprocs=1, jobs=jobs, runner="subprocess", progress=False, unkeyed=UNKEYED)


# ------------------------------------------------------------------------------------------------
# analysis


def collect(outdir):
    """{(convention, St, kappa, phi): [rows]} of every N = 1000 point: the grid's table and the
    paper-scale shear's (St 3e-3, k~ 1e7, cutoff 2, twisting on)."""
    groups = {}
    rows = [(r, REP) for r in sweep.read_results(grid_file(outdir))]
    for rolling in ("yes", "no"):
        rows += [(r, 3e-3) for r in sweep.read_results(paper_file(outdir, rolling))]
    for r, st in rows:
        if int(float(r["N"])) != 1000:
            continue
        name = convention_of(r)
        if name is not None:
            key = (name, st, float(r["kappa"]), round(float(r["phi"]), 4))
            groups.setdefault(key, []).append(r)
    return groups


def point_stats(rows, ratios=None, nprocs=1):
    """The means over the packings of one point and its derived quantities; "phi_solid" its solid
    volume fraction (common.solid_phi of the packings' ``ratios``, read_ratios; None where a
    packing has not been measured) and "vs_paper" its eta_22, eta_33 over the paper's fits
    (vs_paper)."""
    out = {q: combine(rows, q) for q in ("etar", "eta11", "eta22", "eta33")}
    out["phi_solid"] = solid_phi(rows, ratios or {}, nprocs)
    out["vs_paper"] = vs_paper(rows, ratios or {}, nprocs)
    l1 = np.array([float(r["eta11"]) / float(r["eta22"]) for r in rows])
    l3 = np.array([float(r["eta33"]) / float(r["eta22"]) for r in rows])
    out["lambda1"], out["lambda3"] = float(l1.mean()), float(l3.mean())
    out["contacts"] = float(np.mean([2.0 * float(r["ncontact"]) / float(r["N"]) for r in rows]))
    out["collapsed"] = float(np.mean([collapsed_fraction(r) for r in rows]))
    out["steady"] = min(steady_window(r) for r in rows)
    out["n"] = len(rows)
    out["wall_s"] = sum(float(r["wall_s"]) for r in rows)
    return out


def vs_paper(rows, ratios, nprocs=1, phim=PHIM):
    """{eta22 | eta33: (mean, standard error)} over the packings ``rows`` of eta_ii over the paper's
    fit (phi_m ``phim``), each packing at its own solid phi: the packings of one nominal phi fill
    different solid fractions, and eta_ii follows its packing's (at phi 0.50 of c2_off the three
    packings' eta_22 rank as their solid phi). None unless every packing has been measured."""
    return vs_fit(rows, [row_solid_phi(r, ratios, nprocs) for r in rows], phim)


def vs_fit(rows, xs, phim=PHIM):
    """vs_paper of the packings ``rows`` at their solid phi ``xs`` (None if one is unknown)."""
    if not xs or None in xs:
        return None
    out = {}
    for q, fit in (("eta22", corr.chevremont_eta22), ("eta33", corr.chevremont_eta33)):
        v = np.array([float(r[q]) / float(fit(x, phim=phim)) for r, x in zip(rows, xs)])
        out[q] = (float(v.mean()), float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else float("nan"))
    return out


def to_paper(phi, s, q, phim=PHIM):
    """eta_ii (``q``) of one point over the paper's fit: per packing at its solid phi where every
    packing is measured (vs_paper), else the mean over the fit at phi_of."""
    if phim == PHIM and s.get("vs_paper"):
        return s["vs_paper"][q][0]
    fit = corr.chevremont_eta22 if q == "eta22" else corr.chevremont_eta33
    return s[q][0] / float(fit(phi_of(phi, s), phim=phim))


def phi_of(phi, s):
    """The volume fraction at which a point meets the paper's fits: its solid one (the paper's phi
    is the solid fraction of its spheres), its nominal ``phi`` where that is not known."""
    solid = s.get("phi_solid")
    return phi if solid is None else solid


def merit(stats, phim=PHIM, rng=MERIT_RANGE):
    """The figure of merit of one convention: RMS of ln(ours / paper's fit) of eta_22 and eta_33
    (to_paper: each packing at its solid phi) over the points whose mean solid phi (phi_of) has
    rng[0] < phi/phi_m < rng[1]; the largest |ratio - 1| there; the (solid) phi used."""
    logs, phis = [], []
    for key, s in sorted(stats.items()):
        phi = phi_of(key, s)
        if not rng[0] < phi / phim < rng[1]:
            continue
        phis.append(phi)
        for q in ("eta22", "eta33"):
            m = to_paper(key, s, q, phim)
            if m > 0:
                logs.append(math.log(m))
    if not logs:
        return None
    logs = np.array(logs)
    return (float(np.sqrt(np.mean(logs ** 2))), float(np.max(np.abs(np.exp(logs) - 1.0))), phis)


def boyer_etar(phi):
    return float(corr.boyer_eta_s(phi))


def convention_section(outdir):
    """The report section "Which convention reproduces the paper"."""
    groups = collect(outdir)
    ratios = read_ratios(outdir)
    lines = ["## Which convention reproduces the paper", "",
             "Homogeneous shear (examples/in.shear, N = 1000, mu 0.5, eps 1e-3, 4.5 strain units, "
             "pymbar's transient cut, errors the spread of the packings) at each convention: a "
             "setting of pair lubrough that one state of Yade's LubricationPhys integrates "
             "(doc/validation/yade-history.md). 'phi' is in.shear's nominal phi, 'solid phi' the "
             "solid volume fraction of the point's packings (section 'The volume fraction of the "
             "shear packings'), which is the paper's phi: '/ paper' is the mean over the packings of "
             "eta_ii over the paper's fits (lubrough.correlations.chevremont_eta22/33, phi_m 0.58) at "
             "each packing's own solid phi, '/ Boyer' the mean eta_r over Boyer 2011's law (phi_m "
             "0.585) at the mean solid phi; lambda_1 = eta_11/eta_22, lambda_3 = eta_33/eta_22; "
             "'contacts' per sphere, 'collapsed' the fraction of contacts with a collapsed gap. The "
             "grid runs at St = Re_p = 3e-2 (in.shear's capped step); the rows at St 3e-3 are the "
             "paper-scale shear's N = 1000 points (above), the check that St does not matter here.",
             "", "| convention | settings | source |", "|---|---|---|"]
    for name in ORDER:
        s, src = CONVENTIONS[name]
        lines.append(f"| {name} | cutoff {s['cutlub']:g}, rolling {s['rolling']}, twisting "
                     f"{s['twisting']} | {src} |")
    lines.append("")
    if not groups:
        return lines + ["(no point has finished yet)", ""]
    lines += ["| convention | St | k~ | phi | solid phi | packings | eta_r | / Boyer | eta_11 | eta_22 | / paper | "
              "eta_33 | / paper | lambda_1 | lambda_3 | contacts | collapsed | steady (strain) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    bysetting = {}
    for key in sorted(groups, key=lambda k: (ORDER.index(k[0]), -k[1], k[2], k[3])):
        name, st, kappa, phi = key
        s = point_stats(groups[key], ratios)
        bysetting.setdefault((name, st, kappa), {})[phi] = s
        x = phi_of(phi, s)
        lines.append(
            f"| {name} | {st:g} | {kappa:g} | {phi:.2f} | {solid_cell(s)} | {s['n']} | {_fmt(*s['etar'][:2], 4)} | "
            f"{s['etar'][0] / boyer_etar(x):.2f} | {_fmt(*s['eta11'][:2])} | {_fmt(*s['eta22'][:2])} | "
            f"{to_paper(phi, s, 'eta22'):.2f} | {_fmt(*s['eta33'][:2])} | {to_paper(phi, s, 'eta33'):.2f} | "
            f"{s['lambda1']:.3g} | {s['lambda3']:.3g} | {s['contacts']:.2f} | {s['collapsed']:.2g} | "
            f"{s['steady']:.2f} |")
    lines += ["", "Per convention: phi_m from a Maron-Pierce fit of eta_r over its solid phi, and the "
              "figure of merit, the RMS of ln(ours / paper's fit) of eta_22 and eta_33 over the points "
              "with 0.6 < solid phi/0.58 < 0.95, with the largest |ratio - 1| there ('phi' lists their "
              "solid phi). A convention reproduces "
              f"the paper when that largest deviation is below {MERIT_TOL:.0%} and |phi_m - 0.58| "
              "<= 0.01.", "",
              "| convention | St | k~ | phi | packings (fewest) | phi_m | RMS ln(ours/paper) | largest "
              "deviation | reproduces |", "|---|---|---|---|---|---|---|---|---|"]
    verdicts, walls = [], 0.0
    for (name, st, kappa), stats in sorted(bysetting.items(), key=lambda kv: (ORDER.index(kv[0][0]), -kv[0][1], kv[0][2])):
        walls += sum(s["wall_s"] for s in stats.values())
        ph = sorted(stats)
        fit = (phim_fit([phi_of(p, stats[p]) for p in ph], [stats[p]["etar"][0] for p in ph])
               if kappa == KAPPA_GRID else None)
        m = merit(stats)
        nmin = min(s["n"] for s in stats.values())
        ok = (m is not None and fit is not None and m[1] < MERIT_TOL and abs(fit - PHIM) <= 0.01
              and len(m[2]) >= 4)
        if ok:
            verdicts.append((name, st, kappa))
        if m is None:      # no phi in the window (the rigid-rough search's single phi)
            continue
        lines.append(f"| {name} | {st:g} | {kappa:g} | {', '.join(f'{p:.4f}' for p in m[2])} | {nmin} | "
                     f"{'—' if fit is None else f'{fit:.3f}'} | "
                     f"{'—' if m is None else f'{m[0]:.3f}'} | {'—' if m is None else f'{m[1]:.2f}'} | "
                     f"{'yes' if ok else 'no'} |")
    lines += ["", f"Cost of the grid's points: {walls / 3600:.2f} h of wall time summed over the points "
              "(one core each).", ""]
    try:
        plot_ratios(bysetting, outdir / "convention_ratios.png")
        lines += ["![eta_22 and eta_33 over the paper's fits and eta_r over Boyer's law, per convention]"
                  "(validation/convention_ratios.png)", ""]
    except Exception as exc:   # noqa: BLE001 - a plot must not lose the tables
        lines += [f"(plot not made: {exc})", ""]
    lines += axis_lines(bysetting)
    lines += rigid_lines(outdir)
    lines += verdict_lines(bysetting, verdicts)
    lines += far_band_lines(outdir, bysetting)
    lines += large_lines(outdir)
    return lines


def solid_cell(s):
    """A point's solid phi as the tables print it."""
    return "—" if s.get("phi_solid") is None else f"{s['phi_solid']:.4f}"


def default_at(outdir, N):
    """{phi: row} of the default (c2_on) at size N from the paper-scale shear (St 3e-3)."""
    return {round(float(r["phi"]), 4): r for r in sweep.read_results(paper_file(outdir, "yes"))
            if int(float(r["N"])) == N}


def large_lines(outdir):
    """eta_22 over the paper's fit at N = 10^4: the default (the paper-scale shear, St 3e-3) and the
    examples' paper convention (St 3e-2), one packing each."""
    after = {round(float(r["phi"]), 4): r for r in sweep.read_results(large_file(outdir))}
    if not after:
        return []
    before = default_at(outdir, LARGE_N)
    ratios = read_ratios(outdir)
    lines = [f"### N = 10^4: the default and the paper convention ({PAPER})", "",
             "eta_22 and eta_33 over the paper's fits at the paper's N (one packing each, so one solid "
             "phi each: the default ran on 2 MPI ranks, which draw other radii than 1): the default "
             "(c2_on) from the paper-scale shear above (St 3e-3), the examples' `-var convention paper` "
             f"({PAPER}) at St {REP:g}; '/ paper' and '/ Boyer' at each point's solid phi.", "",
             "| phi | solid phi c2_on | eta_22 c2_on | / paper | eta_33 c2_on | / paper | solid phi paper "
             "convention | eta_22 paper convention | / paper | eta_33 paper convention | / paper | eta_r paper "
             "convention | / Boyer |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for phi in sorted(after):
        cells = []
        for row, nprocs in ((before.get(phi), 2), (after[phi], 1)):
            if row is None:
                cells += ["—"] * 5
                continue
            x = row_solid_phi(row, ratios, nprocs)
            cells.append("—" if x is None else f"{x:.4f}")
            x = phi if x is None else x
            for q, fit in (("eta22", corr.chevremont_eta22), ("eta33", corr.chevremont_eta33)):
                cells += [_fmt(float(row[q]), float(row[q + "_err"])),
                          f"{float(row[q]) / float(fit(x, phim=PHIM)):.2f}"]
        a = after[phi]
        x = row_solid_phi(a, ratios, 1) or phi
        cells += [_fmt(float(a["etar"]), float(a["etar_err"]), 4), f"{float(a['etar']) / boyer_etar(x):.2f}"]
        lines.append(f"| {phi:.2f} | " + " | ".join(cells) + " |")
    return lines + [""]


def rigid_rows(outdir):
    """{(convention, phi): {kappa: row}} of the rigid-rough search: the first packing at St 3e-2."""
    found = {}
    for r in sweep.read_results(grid_file(outdir)):
        name = convention_of(r)
        phi = round(float(r["phi"]), 4)
        if (name in MAIN and phi in {p for _, p in RIGID_CASES} and int(float(r["seed"])) == SEEDS[0]
                and int(float(r["N"])) == 1000):
            found.setdefault((name, phi), {})[float(r["kappa"])] = r
    return found


def rigid_kappa(bykappa):
    """The smallest k~ whose contacts are < 1 % collapsed, and what the runs say of eta_22's
    convergence in k~ from there (two runs agree within two combined errors); (None, None) if no
    k~ is rigid-rough."""
    ks = sorted(bykappa)
    frac = {k: collapsed_fraction(bykappa[k]) for k in ks}
    rigid = [k for k in ks if frac[k] < RIGID_MAX_COLLAPSED]
    if not rigid:
        return None, None
    k0 = rigid[0]

    def agree(a, b):
        ra, rb = bykappa[a], bykappa[b]
        diff = abs(float(ra["eta22"]) - float(rb["eta22"]))
        return diff <= 2.0 * math.hypot(float(ra["eta22_err"]), float(rb["eta22_err"]))

    stiff = [k for k in ks if k >= k0]
    for a, b in zip(stiff, stiff[1:]):
        if agree(a, b):
            return k0, f"converged from k~ {a:g} (k~ {b:g} agrees)"
    if len(stiff) == 1:      # the stiffest run: does the softer one below it agree?
        below = [k for k in ks if k < k0]
        if below and agree(below[-1], k0):
            return k0, f"agrees with k~ {below[-1]:g} below it (no stiffer run)"
        return k0, "no stiffer run to confirm it"
    return k0, "not converged over the stiffer runs"


def rigid_lines(outdir):
    found = rigid_rows(outdir)
    if not found:
        return []
    lines = ["### Rigid-rough at phi >= 0.55", "",
             "One packing (seed %d), St 3e-2, k~ raised until fewer than 1 %% of the contacts have a "
             "collapsed gap (u < 0.01 h_c); eta_22 is converged from the first such k~ whose value "
             "the next stiffer run confirms within two combined block errors." % SEEDS[0], "",
             "| convention | phi | k~ | collapsed | contacts | eta_r | eta_22 | eta_33 |",
             "|---|---|---|---|---|---|---|---|"]
    summary = []
    for (name, phi), bykappa in sorted(found.items(), key=lambda kv: (ORDER.index(kv[0][0]), kv[0][1])):
        for k in sorted(bykappa):
            r = bykappa[k]
            lines.append(f"| {name} | {phi:.2f} | {k:g} | "
                         f"{collapsed_fraction(r):.2g} | "
                         f"{2.0 * float(r['ncontact']) / float(r['N']):.2f} | "
                         f"{_fmt(float(r['etar']), float(r['etar_err']), 4)} | "
                         f"{_fmt(float(r['eta22']), float(r['eta22_err']))} | "
                         f"{_fmt(float(r['eta33']), float(r['eta33_err']))} |")
        k0, conv = rigid_kappa(bykappa)
        summary.append(f"{name} phi {phi:.2f}: " + ("no k~ run is rigid-rough" if k0 is None else
                       f"k~ {k0:g}, eta_22 {conv}"))
    return lines + ["", "Rigid-rough k~ (the smallest with < 1 % collapsed): " + "; ".join(summary) + ".", ""]


#: the grid's axes: (label, numerator setting, denominator setting), settings (convention, kappa)
AXES = (("range 2 / 1 (no torques)", ("c2_off", KAPPA_GRID), ("c1_off", KAPPA_GRID)),
        ("rolling torque on / off (range 2)", ("c2_on", KAPPA_GRID), ("c2_rolloff", KAPPA_GRID)),
        ("twisting torque on / off (range 2)", ("c2_rolloff", KAPPA_GRID), ("c2_off", KAPPA_GRID)),
        ("rolling torque on / off (range 1)", ("c1_on", KAPPA_GRID), ("c1_rolloff", KAPPA_GRID)),
        ("k~ 1e6 / 1e7 (c2_off)", ("c2_off", 1e6), ("c2_off", KAPPA_GRID)))


def axis_lines(bysetting):
    """What each axis of the grid does to eta_22 (ratios of the means at St 3e-2), and where the
    paper's fit lies between the two ranges without torques: f = ln(paper/c1_off)/ln(c2_off/c1_off)
    (0: at c1_off, 1: at c2_off)."""
    at = {(k[0], k[2]): v for k, v in bysetting.items() if k[1] == REP}
    phis = sorted({phi for v in at.values() for phi in v})
    rows = []
    for phi in phis:
        cells = []
        for _, num, den in AXES:
            a, b = at.get(num, {}).get(phi), at.get(den, {}).get(phi)
            cells.append("—" if a is None or b is None else f"{a['eta22'][0] / b['eta22'][0]:.2f}")
        c1, c2 = at.get(("c1_off", KAPPA_GRID), {}).get(phi), at.get(("c2_off", KAPPA_GRID), {}).get(phi)
        pos = "—"
        if c1 and c2 and c2["eta22"][0] > c1["eta22"][0] > 0:
            paper = float(corr.chevremont_eta22(phi_of(phi, c2), phim=PHIM))
            pos = f"{math.log(paper / c1['eta22'][0]) / math.log(c2['eta22'][0] / c1['eta22'][0]):.2f}"
        rows.append(f"| {phi:.2f} | " + " | ".join(cells) + f" | {pos} |")
    if not rows:
        return []
    return (["What each axis does to eta_22 (ratio of the means, St 3e-2), and where the paper's fit "
             "lies between the two ranges: 0 at c1_off, 1 at c2_off (ln(paper/c1_off) / "
             "ln(c2_off/c1_off)).", "",
             "| phi | " + " | ".join(a[0] for a in AXES) + " | paper between c1_off and c2_off |",
             "|---|" + "---|" * (len(AXES) + 1)] + rows + [""])


BRACKET = (" The paper's fit lies between the conventions of range 1 without rolling torque (below "
           "it at most phi) and the others: one step of the grid (the range 1 -> 2, or the rolling torque at range 1) "
           "crosses it, each by a factor of order 2 (the axis table), and no state of the reference "
           "code lies between two steps. The paper states a range of 2 mean radii; the authors' "
           "resuspension script, on whose profiles the paper's fits also rest, uses 1.")


def verdict_lines(bysetting, verdicts):
    """The plain statement: the convention that reproduces the paper, or what is left."""
    grid = {k: v for k, v in bysetting.items() if k[1] == REP and k[2] == KAPPA_GRID}
    if not grid:
        return []
    scored = [(merit(v), k) for k, v in grid.items()]
    scored = sorted((m[0], k, m) for m, k in scored if m is not None)
    if not scored:
        return []
    rms, best, m = scored[0]
    text = ("**Verdict.** " + (f"{', '.join(v[0] for v in verdicts)} reproduces the paper by the "
                               "criterion above." if verdicts else
                               "No convention of the grid reproduces the paper by the criterion above."))
    ranking = "; ".join(f"{k[0]} {r:.2f}" for r, k, _ in scored)
    text += (f" Figure of merit at St {REP:g}, k~ {KAPPA_GRID:g} (RMS of ln(ours/paper), smaller is "
             f"closer): {ranking}. The closest, {best[0]}, deviates by up to {m[1]:.0%} over phi "
             f"{', '.join(f'{p:.4f}' for p in m[2])}.")
    out = [text, ""]
    if verdicts:
        return out
    # what is left: which conventions lie below the paper's fit and which above, over the window
    below, above, across, mostly_below = [], [], [], set()
    for (name, _, _), stats in sorted(grid.items(), key=lambda kv: ORDER.index(kv[0][0])):
        r = [to_paper(p, s, "eta22") for p, s in stats.items()
             if MERIT_RANGE[0] < phi_of(p, s) / PHIM < MERIT_RANGE[1]]
        if not r:
            continue
        desc = f"{name} ({min(r):.2f} to {max(r):.2f})"
        (below if max(r) < 1.0 else above if min(r) > 1.0 else across).append(desc)
        if sum(x < 1.0 for x in r) > len(r) / 2:
            mostly_below.add(name)
    out += ["**What is left.** eta_22 over the paper's fit in the window, per convention: below it at "
            "every phi: " + (", ".join(below) or "none") + "; above it at every phi: "
            + (", ".join(above) or "none") + "; on both sides: " + (", ".join(across) or "none")
            + "." + (BRACKET if above and mostly_below and mostly_below <= {"c1_off", "c1_rolloff"}
                     else ""), ""]
    return out


def far_band_lines(outdir, bysetting):
    """What the torque of scheme 2 beyond one mean radius, which pair lubrough does not have, does
    in Yade with the authors' protocol, and what it would do to c2_off if it acted alike."""
    eff = yade_authors.torque_effect(outdir)
    c2 = bysetting.get(("c2_off", REP, KAPPA_GRID))
    if eff is None or not c2:
        return []
    st, ratio, aborted = eff
    r = [to_paper(p, s, "eta22") * ratio for p, s in c2.items()
         if MERIT_RANGE[0] < phi_of(p, s) / PHIM < MERIT_RANGE[1]]
    return [f"**The far-band torque.** In Yade with the authors' protocol (section below) the rolling and "
            f"twisting torques of scheme 2 with MaxDist 2, which act only beyond one mean radius and "
            f"are anti-dissipative there, multiply eta_22 by {ratio:.2f} at St {st:g}. That factor would "
            f"put c2_off at {min(r):.2f} to {max(r):.2f} of the paper's fit over the window. But the "
            "scene with these torques aborts at St " + ", ".join(f"{x:g}" for x in aborted if x < st)
            + ", so at the paper's Re_p < 5e-3 they cannot have acted in the code as it is today; "
            "pair lubrough does not implement them (a keyword would), and no measurement here "
            "shows what they do at small St.", ""]


def plot_ratios(bysetting, out):
    """eta_22 and eta_33 over the paper's fits and eta_r over Boyer's law against phi, one line per
    convention (the grid's St and k~)."""
    plt = plots._pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), sharex=True)
    for i, name in enumerate(ORDER):
        stats = bysetting.get((name, REP, KAPPA_GRID))
        if not stats:
            continue
        keys = sorted(stats)
        ph = np.array([phi_of(p, stats[p]) for p in keys])
        mk = plots.MARKERS[i % len(plots.MARKERS)]
        for ax, q, ref in ((axes[0], "etar", boyer_etar),
                           (axes[1], "eta22", lambda p: float(corr.chevremont_eta22(p, phim=PHIM))),
                           (axes[2], "eta33", lambda p: float(corr.chevremont_eta33(p, phim=PHIM)))):
            if q == "etar":
                r = np.array([stats[p][q][0] / ref(x) for p, x in zip(keys, ph)])
                e = np.array([stats[p][q][1] / ref(x) for p, x in zip(keys, ph)])
            else:       # each packing at its solid phi (to_paper); the error the packings' spread
                r = np.array([to_paper(p, stats[p], q) for p in keys])
                e = np.array([stats[p]["vs_paper"][q][1] if stats[p].get("vs_paper") else stats[p][q][1] / ref(x)
                              for p, x in zip(keys, ph)])
            ax.errorbar(ph, r, yerr=np.where(np.isfinite(e), e, 0.0), marker=mk, capsize=2, label=name)
    for ax, title in zip(axes, ("eta_r / Boyer 2011", "eta_22 / paper's fit", "eta_33 / paper's fit")):
        ax.axhspan(1 - MERIT_TOL, 1 + MERIT_TOL, color="0.9")
        ax.axhline(1.0, color="k", lw=0.8)
        ax.set_yscale("log")
        ax.set_xlabel("solid phi")
        ax.set_title(title)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    return plots._save(fig, out)
