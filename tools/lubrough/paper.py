"""The paper at its scale: homogeneous shear at the paper's settings (N up to 10^4, MPI, checkpointed
points), the finite-size extrapolation in 1/N, and the cross-check with Yade 2023.02a.

Used by tools/lubrough-validate (parts ``paper-shear-rolling-yes``, ``paper-shear-rolling-no`` and
``yade-crosscheck``); everything here resumes: a finished point is skipped, a cut point continues
from its newest restart file (lubrough.sweep's checkpoints), a finished Yade series is kept.

Settings (the paper's: section 2 of the paper, doc/validation.md): examples/in.shear with cutoff 2
mean radii, eps = 1e-3, mu = 0.5, k~ = 1e7 (rigid-rough; the collapsed-gap count of every point is
reported), St = Re_p = 3e-3 (the examples' default after bench/run.py inertia), rolling lubrication
on (the reference) or off; 4.5 strain units per point so that at least 3 remain after the MSER cut of
the transient (the report gives each point's steady window); N = 1000 from 3 independent packings
(seeds), then 4000 and 10^4 on 2 MPI ranks.
"""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

from . import correlations as corr
from . import plots, sweep

REPO = Path(__file__).resolve().parents[2]
PHIM = 0.58

PHIS = (0.40, 0.45, 0.50, 0.53, 0.55, 0.57)
SEEDS = (4928, 7411, 9157)
SIZES = (1000, 4000, 10000)
STRAIN = 4.5
STEADY_MIN = 3.0
CHECKPOINT = 0.25
KAPPA = 1e7
#: in.shear's stress parts, plus the pair counts of compute pair lubrough (contacts, collapsed gaps)
SERIES = dict(sweep.SHEAR_SERIES, npairs="c_W[37]", ncontact="c_W[38]", ncollapsed="c_W[41]")
STEADY = ("etar", "eta22", "eta33")
#: the transient cut: pymbar's detectEquilibration (the MSER-5 cut, kept as n_discarded_mser, is
#: more conservative on these series: 1.65 of 4.5 strain units at phi 0.40, pymbar's 0.43)
TRUNCATION = "pymbar"


#: the settings of examples/in.shear that the campaign's points do not name, at the values every
#: point of doc/validation/ ran with (in.shear's defaults when they ran): passed to every run of
#: the campaign outside the points' keys (sweep.run_points' unkeyed), so that a changed default of
#: the example cannot change what a resumed or rerun point computes (tests/python/test_paper.py)
SHEAR_UNKEYED = {"Rep": 3e-3, "dtfactor": 0.8, "dtbound": 0.0, "dtfrac": 0.0, "theta": 0.55}


def paper_file(outdir, rolling):
    return Path(outdir) / f"paper_shear_rolling_{rolling}.csv"


def points(N, rolling, phis=PHIS, seeds=SEEDS, strain=STRAIN):
    """The points of one size, in the order they run: every phi of the first packing, then the
    next packing (only N = 1000 has several)."""
    use = seeds if N == 1000 else seeds[:1]
    return [{"phi": phi, "mu": 0.5, "N": N, "strain": strain, "kappa": KAPPA, "seed": s,
             "rolling": rolling, "cutlub": 2.0} for s in use for phi in phis]


def restat(outdir, rolling):
    """Recompute the statistics of the finished points from their series (the campaign's rule)."""
    return sweep.recompute_statistics(paper_file(outdir, rolling), SERIES, sweep.shear_derive,
                                      STEADY, truncation=TRUNCATION)


def run_shear_points(pts, out, checkpoint=CHECKPOINT, nprocs=1, jobs=1):
    """examples/in.shear at the points ``pts`` into the table ``out``: checkpointed series, the
    campaign's statistics; resumes (finished points are skipped, cut ones continue)."""
    sweep.run_points(sweep.SHEAR_INPUT, pts, out, outputs=sweep.SHEAR_OUTPUTS, series=SERIES,
                     series_every=sweep.SHEAR_SERIES_EVERY, derive=sweep.shear_derive,
                     steady=STEADY, checkpoint=checkpoint, truncation=TRUNCATION, nprocs=nprocs,
                     jobs=jobs if nprocs == 1 else 1, runner="subprocess", progress=False,
                     unkeyed=SHEAR_UNKEYED)


def write_means(path, rows):
    """The table of mean viscosities per phi that plots.read_table reads (plots, headline)."""
    cols = list(rows[0])
    Path(path).write_text(",".join(cols) + "\n" + "".join(
        ",".join(r[c] if c == "rolling" else repr(float(r[c])) for c in cols) + "\n" for r in rows))


def run(outdir, rolling, sizes=SIZES, phis=PHIS, seeds=SEEDS, strain=STRAIN, checkpoint=CHECKPOINT,
        jobs=1):
    """Run (or resume) the points of every size in ``sizes``: N = 1000 on one rank, larger N on 2."""
    for N in sizes:
        run_shear_points(points(N, rolling, phis, seeds, strain), paper_file(outdir, rolling),
                         checkpoint, nprocs=1 if N <= 1000 else 2, jobs=jobs)


# ------------------------------------------------------------------------------------------------
# analysis


def combine(rows, name):
    """Mean of ``name`` over independent runs and its standard error: the spread of the runs when
    there are 2 or more (err = std / sqrt(n)), else the run's own block error. Returns (mean, err,
    n)."""
    x = np.array([float(r[name]) for r in rows])
    if x.size >= 2:
        return float(x.mean()), float(x.std(ddof=1) / math.sqrt(x.size)), x.size
    e = float(rows[0].get(name + "_err") or float("nan"))
    return float(x[0]), e, 1


def lambda3_error(l3, eta22, eta33):
    """lambda_3 = eta_33 / eta_22 of one (rolling, N, phi) and its error: over several packings the
    standard error of their ratios, for one packing the two viscosities' errors propagated as if
    independent (their fluctuations are positively correlated, so this overstates the error)."""
    l3 = np.asarray(l3, dtype=float)
    if l3.size > 1:
        return float(l3.mean()), float(l3.std(ddof=1) / math.sqrt(l3.size))
    (m22, e22), (m33, e33) = eta22, eta33
    lam = m33 / m22
    return float(lam), float(abs(lam) * math.hypot(e22 / m22, e33 / m33))


def extrapolate(Ns, means, errs):
    """Weighted least-squares line value(1/N) = v_inf + b/N through the sizes; (v_inf, its error,
    b). Two sizes: the line through both (error from theirs); fewer: None."""
    Ns, m, e = (np.asarray(v, float) for v in (Ns, means, errs))
    ok = np.isfinite(m) & np.isfinite(e) & (e > 0)
    if ok.sum() < 2:
        return None
    x, y, w = 1.0 / Ns[ok], m[ok], 1.0 / e[ok] ** 2
    A = np.vstack([np.ones_like(x), x]).T
    cov = np.linalg.inv(A.T @ (A * w[:, None]))
    coef = cov @ (A.T @ (w * y))
    return float(coef[0]), float(math.sqrt(cov[0, 0])), float(coef[1])


def phim_fit(phi, eta):
    """phi_m of Maron-Pierce eta_r = (1 - phi/phi_m)^-2 fitted to eta_r(phi) (1/sqrt(eta_r) is
    linear in phi and vanishes at phi_m). None with fewer than 2 points."""
    phi, eta = np.asarray(phi, float), np.asarray(eta, float)
    ok = np.isfinite(eta) & (eta > 1.0)
    if ok.sum() < 2:
        return None
    slope, icpt = np.polyfit(phi[ok], 1.0 / np.sqrt(eta[ok]), 1)
    return -icpt / slope if slope < 0 else None


def steady_window(row):
    """Strain of the retained part of a point's series (the MSER cut removed the rest)."""
    n, cut = float(row["n_samples"]), float(row["n_discarded"])
    return float(row["strain"]) * (n - cut) / n if n > 0 else float("nan")


def _fmt(m, e, digits=3):
    return f"{m:.{digits}g} ± {e:.2g}" if math.isfinite(e) else f"{m:.{digits}g}"


def shear_section(outdir):
    """Report lines of the paper-scale homogeneous shear (both rolling conventions)."""
    figs = Path(outdir)
    lines = ["## Homogeneous shear at the paper's settings", "",
             "examples/in.shear through `lubrough.paper` (parts paper-shear-rolling-yes/-no): cutoff 2 "
             f"mean radii, eps 1e-3, mu 0.5, k~ {KAPPA:g}, St = Re_p = 3e-3, {STRAIN:g} strain units per "
             "point written as checkpointed series (a restart file every "
             f"{CHECKPOINT:g} strain; cut points continue from there). Means after the transient "
             "(cut where pymbar's detectEquilibration puts the start of equilibrium, the latest of "
             "eta_r, eta_22, eta_33; 'MSER cut' gives the strain MSER-5 would have cut, for "
             "comparison); "
             "the errors of one run are block averages (10 blocks), with the error from pymbar's "
             "statistical inefficiency beside them (`si`); where several packings ran (N = 1000: up "
             "to 3 seeds) the error is the spread of the packings, std/sqrt(n). 'steady' is the strain "
             "kept after the cut (the target is >= 3); 'contacts' the mean number of asperity contacts "
             "per sphere, 'collapsed' the mean fraction of contacts with a collapsed gap "
             "(u < 0.01 h_c: rigid-rough holds while it is small).", ""]
    groups, walls = {}, []
    for rolling in ("yes", "no"):
        for r in sweep.read_results(paper_file(figs, rolling), numeric=True):
            groups.setdefault((rolling, int(r["N"])), {}).setdefault(round(float(r["phi"]), 4), []).append(r)
            nproc = 1 if int(r["N"]) <= 1000 else 2
            walls.append((float(r["wall_s"]), nproc))
    if not groups:
        return lines + ["(no point has finished yet)", ""]
    lines += ["| rolling | N | phi | packings | eta_r | si | eta_22 | / paper | eta_33 | / paper | "
              "lambda_3 | paper | steady (strain) | MSER cut (strain) | contacts | collapsed |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    table = {}
    for (rolling, N), byphi in sorted(groups.items(), key=lambda kv: (kv[0][0] != "yes", kv[0][1])):
        for phi, rows in sorted(byphi.items()):
            er, ee, n = combine(rows, "etar")
            e22, e22e, _ = combine(rows, "eta22")
            e33, e33e, _ = combine(rows, "eta33")
            l3 = np.array([float(r["eta33"]) / float(r["eta22"]) for r in rows])
            si = float(np.sqrt(np.mean([float(r["etar_err_si"]) ** 2 for r in rows]) / len(rows)))
            p22 = float(corr.chevremont_eta22(phi, phim=PHIM))
            p33 = float(corr.chevremont_eta33(phi, phim=PHIM))
            pl3 = float(corr.chevremont_lambda3(phi))
            steady = min(steady_window(r) for r in rows)
            mser = max(float(r["strain"]) * float(r.get("n_discarded_mser", r["n_discarded"]))
                       / float(r["n_samples"]) for r in rows)
            cont = np.mean([2.0 * float(r["ncontact"]) / float(r["N"]) for r in rows])
            coll = np.mean([float(r["ncollapsed"]) / max(float(r["ncontact"]), 1e-300) for r in rows])
            table[(rolling, N, phi)] = dict(etar=(er, ee), eta22=(e22, e22e), eta33=(e33, e33e),
                                            lambda3=lambda3_error(l3, (e22, e22e), (e33, e33e)), n=n)
            lines.append(f"| {rolling} | {N} | {phi:.2f} | {n} | {_fmt(er, ee, 4)} | {si:.2g} | "
                         f"{_fmt(e22, e22e)} | {e22 / p22:.2f} | {_fmt(e33, e33e)} | {e33 / p33:.2f} | "
                         f"{l3.mean():.3g} | {pl3:.3g} | {steady:.2f} | {mser:.2f} | {cont:.2f} | {coll:.2g} |")
    lines.append("")
    # the finite-size law: per (rolling, phi), the line in 1/N through the sizes run
    ext = []
    for rolling in ("yes", "no"):
        for phi in PHIS:
            sizes = sorted(N for (rol, N, p) in table if rol == rolling and p == round(phi, 4))
            if len(sizes) < 2:
                continue
            cells = []
            for q in ("etar", "eta22", "eta33", "lambda3"):
                vals = [table[(rolling, N, round(phi, 4))][q] for N in sizes]
                fit = extrapolate(sizes, [v[0] for v in vals], [v[1] for v in vals])
                cells.append("—" if fit is None else f"{_fmt(fit[0], fit[1])} (slope {fit[2]:.3g})")
            ext.append(f"| {rolling} | {phi:.2f} | {', '.join(str(N) for N in sizes)} | " + " | ".join(cells) + " |")
    if ext:
        lines += ["Finite size: value(N) = v_inf + b/N, weighted least squares through the sizes run "
                  "(b, the slope in 1/N, says how far N = 1000 is from N -> infinity: v(1000) - v_inf = "
                  "b/1000). lambda_3 = eta_33/eta_22 per size, its error the packings' standard error "
                  "where there are several, else the two viscosities' relative errors added in "
                  "quadrature (an upper bound: their fluctuations are positively correlated).", "",
                  "| rolling | phi | N | eta_r inf | eta_22 inf | eta_33 inf | lambda_3 inf |",
                  "|---|---|---|---|---|---|---|"] + ext + [""]
    else:
        lines += ["Finite size: only one N has finished per phi so far; the extrapolation in 1/N needs "
                  "two (the campaign resumes with N = 4000 and 10^4 on 2 ranks).", ""]
    for rolling in ("yes", "no"):
        Ns = sorted({N for (rol, N, _) in table if rol == rolling})
        for N in Ns:
            ph = [p for (rol, n, p) in table if rol == rolling and n == N]
            fit = phim_fit(ph, [table[(rolling, N, p)]["etar"][0] for p in ph])
            if fit:
                lines.append(f"phi_m from a Maron-Pierce fit of eta_r (rolling {rolling}, N = {N}, "
                             f"phi = {', '.join(f'{p:.2f}' for p in sorted(ph))}): {fit:.3f} (the paper: 0.58).")
    core = sum(w * n for w, n in walls)
    lines += ["", f"Cost of these runs: {sum(w for w, _ in walls) / 3600:.2f} h of wall time summed over "
              f"the points, {core / 3600:.2f} core-hours (points of N > 1000 ran on 2 ranks).", ""]
    # a plot of the campaign's largest N that has at least two phi, per rolling convention,
    # against the paper's fits
    for rolling in ("yes", "no"):
        Ns = sorted({N for (rol, N, _) in table if rol == rolling})
        nphi = {N: sum(1 for (rol, n, _) in table if rol == rolling and n == N) for N in Ns}
        Ns = [N for N in Ns if nphi[N] >= 2]
        if not Ns:
            continue
        # the means of every N with two phi or more (the headline reads the N that covers the
        # most phi, so every table must be this run's), the plot of that N (the larger of a tie)
        for N in Ns:
            rows = []
            for (rol, n, p), v in sorted(table.items()):
                if rol == rolling and n == N:
                    rows.append({"phi": p, "N": N, "rolling": rolling,
                                 **{q: v[q][0] for q in ("etar", "eta22", "eta33")},
                                 **{q + "_err": v[q][1] for q in ("etar", "eta22", "eta33")},
                                 "eta11": float("nan")})
            write_means(figs / f"paper_shear_rolling_{rolling}_N{N}_mean.csv", rows)
        N = max(Ns, key=lambda n: (nphi[n], n))
        src = figs / f"paper_shear_rolling_{rolling}_N{N}_mean.csv"
        try:
            plots.plot_viscosities(src, figs / f"paper_viscosities_rolling_{rolling}.png", phim=PHIM,
                                   components=(2, 3))
            lines += [f"![eta_22, eta_33 at the paper's settings, rolling {rolling}, N = {N}]"
                      f"(validation/paper_viscosities_rolling_{rolling}.png)", ""]
        except Exception as exc:   # noqa: BLE001 - a plot must not lose the tables
            lines += [f"(plot not made: {exc})", ""]
    return lines


# ------------------------------------------------------------------------------------------------
# one setting for every scene: homogeneous shear at the resuspension scenes' interaction setting

#: the interaction setting of examples/in.resusp.gradient and in.resusp.vorticity (their defaults):
#: lubrication cutoff 1 mean radius, k~ 1e6, mu 0.5, rolling (and twisting) lubrication on; they
#: default to St = Re_p = 3e-3, which the shear points run with too (SHEAR_UNKEYED)
RESUSP_SETTING = dict(cutlub=1.0, kappa=1e6, mu=0.5, rolling="yes")


def _sci(x):
    """1e6, not 1e+06."""
    return f"{x:g}".replace("e+0", "e").replace("e+", "e")


def resusp_setting_file(outdir):
    return Path(outdir) / "shear_resusp_setting.csv"


def resusp_setting_mean(outdir):
    return Path(outdir) / "shear_resusp_setting_mean.csv"


def resusp_setting_points(N=1000, phis=PHIS, strain=STRAIN, seed=SEEDS[0]):
    return [dict(phi=phi, N=N, strain=strain, seed=seed, **RESUSP_SETTING) for phi in phis]


def run_resusp_setting(outdir, N=1000, phis=PHIS, strain=STRAIN, checkpoint=CHECKPOINT, jobs=1):
    """examples/in.shear at the resuspension scenes' setting, one packing per phi (one rank each;
    checkpointed and resumable as the paper-scale points)."""
    run_shear_points(resusp_setting_points(N, phis, strain), resusp_setting_file(outdir),
                     checkpoint, jobs=jobs)


#: the inertia and stiffness check of the paper-scale shear (issue 10 part 4 with several
#: packings): N = 1000, rolling on, the paper's setting with one of St = Re_p or k~ changed, the
#: campaign's 3 packings; (axis, value) or (axis, value, settings), the axis "St" (examples/in.shear's
#: Rep) or "k~" (kappa), the settings more variables of the example that the change names (BOUNDED:
#: the automatic step capped at 0.8 x 2.5 x the bound for 12 fully engaged springs, in.shear's
#: dtbound, which the campaign's points and the changes without it run without)
BOUNDED = {"dtbound": 2.5}
INERTIA_VARIATIONS = (("St", 1e-2), ("St", 3e-2), ("St", 1e-1), ("k~", 3e6), ("St", 3e-2, BOUNDED),
                      ("St", 1e-1, BOUNDED), ("St", 3e-1, BOUNDED))
INERTIA_PHIS = (0.45, 0.50, 0.55)
#: packings beyond the campaign's for every change: with 3 packings a
#: pass bounds its paired change only to 19-66 % (t(0.975, 2) = 4.3); these run both at the
#: campaign's setting (naming its Re_p, 3e-3, so that no default of examples/in.shear decides
#: it) and at each change, so that both sides of every pair are the same packing
INERTIA_EXTRA_SEEDS = (1201, 2333, 3571, 5003, 6151, 8089)
INERTIA_BASE_REP = SHEAR_UNKEYED["Rep"]


def _variation(v):
    """(axis, value, settings) of an entry of INERTIA_VARIATIONS."""
    return v[0], v[1], dict(v[2]) if len(v) > 2 else {}


def _setting(name):
    """How the report and the file names call a variable of in.shear that a change names."""
    return "bound" if name == "dtbound" else name


def _axis_label(axis, extra):
    """The axis of the report's summary: a change with settings of its own is an axis of its own,
    'St (bound 2.5)'."""
    return axis + "".join(f" ({_setting(k)} {val:g})"
                          for k, val in sorted(extra.items()))


def _row_name(label, value):
    """'St 0.03', 'St 0.03 (bound 2.5)'."""
    axis, _, rest = label.partition(" (")
    return f"{axis} {_sci(value)}" + (f" ({rest}" if rest else "")


def inertia_file(outdir, axis, value, extra=None):
    tag = f"rep{value:g}" if axis == "St" else f"kappa{_sci(value)}"
    tag += "".join(f"_{_setting(k)}{val:g}"
                   for k, val in sorted((extra or {}).items()))
    return Path(outdir) / f"paper_shear_{tag}_rolling_yes.csv"


def inertia_base_file(outdir):
    """The campaign's setting on the extra packings (INERTIA_EXTRA_SEEDS)."""
    return Path(outdir) / "paper_shear_inertia_base_rolling_yes.csv"


def inertia_points(axis, value, phis=INERTIA_PHIS, seeds=SEEDS, strain=STRAIN, N=1000, extra=None):
    change = {"Rep": value} if axis == "St" else {"kappa": value}
    change.update(extra or {})
    return [dict(p, **change) for p in points(N, "yes", phis, seeds, strain)]


def run_inertia(outdir, phis=INERTIA_PHIS, seeds=SEEDS, strain=STRAIN, checkpoint=CHECKPOINT,
                N=1000, jobs=1, variations=INERTIA_VARIATIONS, extra_seeds=INERTIA_EXTRA_SEEDS):
    """The paper-scale points of N = 1000, rolling on, with each change of ``variations`` (one
    rank each; checkpointed and resumable as the others); then, on the ``extra_seeds``, the
    campaign's setting (Re_p named) and each change again, packing by packing so that every
    finished packing adds a pair."""
    for v in variations:
        axis, value, extra = _variation(v)
        run_shear_points(inertia_points(axis, value, phis, seeds, strain, N, extra),
                         inertia_file(outdir, axis, value, extra), checkpoint, jobs=jobs)
    for seed in extra_seeds:
        run_shear_points(inertia_points("St", INERTIA_BASE_REP, phis, (seed,), strain, N),
                         inertia_base_file(outdir), checkpoint, jobs=jobs)
        for v in variations:
            axis, value, extra = _variation(v)
            run_shear_points(inertia_points(axis, value, phis, (seed,), strain, N, extra),
                             inertia_file(outdir, axis, value, extra), checkpoint, jobs=jobs)


def _paired_verdict(new, by_seed, zs):
    """Student's t test at 95 % of the per-packing relative changes of STEADY (rows ``new``, their
    base runs ``by_seed``): (all within, the 'mean +- error %' texts, the largest 95 % half-width,
    the mean relative changes); with one packing, the unpaired differences ``zs`` (in combined
    errors) within 2."""
    paired, ts, ses, means = [], [], [], []
    for name in STEADY:
        rel = np.array([float(r[name]) / float(by_seed[r["seed"]][name]) - 1.0 for r in new])
        se = rel.std(ddof=1) / math.sqrt(rel.size) if rel.size > 1 else float("nan")
        paired.append(f"{100 * rel.mean():+.1f}"
                      + (f" ± {100 * se:.1f} %" if math.isfinite(se) else " %"))
        m = abs(rel.mean())
        ts.append(m / se if se > 0 else (0.0 if m == 0 else float("inf")))
        ses.append(se)
        means.append(float(rel.mean()))
    if len(new) > 1:
        from scipy.stats import t as student_t
        tcrit = student_t.ppf(0.975, len(new) - 1)
        return all(t <= tcrit for t in ts), paired, tcrit * max(ses), means
    return all(abs(z) <= 2.0 for z in zs), paired, float("nan"), means


def inertia_section(outdir):
    """Report lines: the same packings at the campaign's setting (St = Re_p = 3e-3, k~ 1e7) and with
    each change of INERTIA_VARIATIONS, per phi the mean over the packings of eta_r, eta_22, eta_33,
    their difference in combined standard errors, the paired relative change (Student's t test) and
    the cost of a unit of strain (steps per strain, 1/dt)."""
    runs = []
    for v in INERTIA_VARIATIONS:
        axis, value, extra = _variation(v)
        f = inertia_file(outdir, axis, value, extra)
        runs.append((_axis_label(axis, extra), value,
                     sweep.read_results(f, numeric=True) if f.exists() else []))
    runs = [r for r in runs if r[2]]
    if not runs:
        return []
    n = int(runs[0][2][0]["N"])
    base = [r for r in sweep.read_results(paper_file(outdir, "yes"), numeric=True)
            if int(r["N"]) == n]
    if inertia_base_file(outdir).exists():
        base += [r for r in sweep.read_results(inertia_base_file(outdir), numeric=True)
                 if int(r["N"]) == n]
    lines = ["", "## Inertia and stiffness with several packings: St = Re_p = 3e-3 and k~ 1e7 "
             "against " + ", ".join(_row_name(axis, value) for axis, value, _ in runs), "",
             f"The N = {n} rolling-on points above (the same packings) again with one setting "
             "changed, and more packings run at both settings (the "
             "campaign's Re_p named; paper_shear_inertia_base_rolling_yes.csv) "
             "(part paper-shear-inertia: the same packings, setting and statistics otherwise; "
             "the time step from fix lubrough/timestep 0.8 grows with St and falls with k~; "
             "capped at 0.8 x 2.5 x the bound for 12 fully engaged springs where the row says "
             "bound 2.5, uncapped elsewhere). "
             "'difference' is (changed - campaign) over the two standard errors (of the packings' "
             "means) combined; 'paired' the mean relative change of each packing's value and its "
             "standard error (the same packings in both, so the packing-to-packing spread cancels); "
             "'within' when the paired changes of all three pass Student's t test at 95 % (|mean| / "
             "error below t(0.975, packings - 1); with one packing: the difference within 2); "
             "'cost' the ratio of the steps per unit strain.", "",
             "| phi | setting | packings | eta_r (campaign) | eta_r | eta_22 (campaign) | eta_22 | "
             "eta_33 (campaign) | eta_33 | difference (eta_r, eta_22, eta_33) | within | "
             "paired (eta_r, eta_22, eta_33) | cost | within, the campaign's packings alone |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    verdicts, npack, stats = {}, {}, {}
    for phi in sorted({float(r["phi"]) for _, _, rows in runs for r in rows}):
        for axis, value, rows in runs:
            by_seed = {r["seed"]: r for r in base if math.isclose(float(r["phi"]), phi)}
            # only packings with both runs are compared (a change whose base run has not
            # finished yet waits for it)
            new = [r for r in rows if math.isclose(float(r["phi"]), phi) and r["seed"] in by_seed]
            if not new:
                continue
            old = [by_seed[r["seed"]] for r in new]
            cells, zs = [], []
            for name in STEADY:
                (m0, e0, _), (m1, e1, _) = combine(old, name), combine(new, name)
                zs.append((m1 - m0) / math.hypot(e0, e1))
                cells += [_fmt(m0, e0, 4), _fmt(m1, e1, 4)]
            within, paired, resolved, means = _paired_verdict(new, by_seed, zs)
            stats[(phi, axis, value)] = (means, resolved, len(new),
                                         {r["seed"]: float(r["dt"]) for r in new})
            # the same test on the campaign's packings alone, where more were run: what the
            # verdict was before them
            camp = [r for r in new if int(float(r["seed"])) in SEEDS]
            within_camp = (_paired_verdict(camp, by_seed, zs)[0]
                           if 1 < len(camp) < len(new) else None)
            cost = np.mean([float(r["dt"]) for r in old]) / np.mean([float(r["dt"]) for r in new])
            verdicts.setdefault((phi, axis), []).append((value, within, cost, resolved))
            npack[(axis, value)] = max(npack.get((axis, value), 0), len(new))
            lines.append(f"| {phi:.2f} | {_row_name(axis, value)} | {len(new)} | " + " | ".join(cells)
                         + f" | {', '.join(f'{z:+.1f}' for z in zs)} | {'yes' if within else 'no'} | "
                         f"{', '.join(paired)} | {cost:.2f} | "
                         + ("" if within_camp is None else ("yes" if within_camp else "no")) + " |")
    summary = []
    for (phi, axis), v in verdicts.items():
        v = sorted(v, key=lambda x: -x[2])    # the dearest first
        first_out = next((value for value, w, _, _ in v if not w), None)
        chain = []
        for value, w, cost, resolved in v:
            if not w:
                break
            chain.append((value, cost, resolved))
        # the cheapest first, then the dearer passing ones with their own resolution (a dearer
        # one may rest on more packings)
        best = ", then ".join(
            f"{_sci(value)} (cost {cost:.2f}" + (
                f", its changes resolved to ± {100 * resolved:.0f} %)" if math.isfinite(resolved)
                else ")") for value, cost, resolved in reversed(chain))
        summary.append(f"phi {phi:.2f}, {axis}: " + (best or "none")
                       + (f", not {_sci(first_out)}" if first_out is not None else ""))
    lines += ["", "The cheapest change whose viscosities pass (and every dearer one of the table on "
              "its axis, after it), with the 95 % half-width of its largest paired error: a pass "
              "says the change is smaller than that, not that it is zero: "
              + "; ".join(summary) + "."]
    counts = "; ".join(f"{_row_name(axis, value)}: {k}" for (axis, value), k in npack.items())
    text = (REPO / "examples" / "in.shear").read_text()
    ex = {name: float(re.search(rf"^variable\s+{name}\s+index\s+(\S+)", text, re.M).group(1))
          for name in ("Rep", "dtbound")}
    axis = _axis_label("St", {"dtbound": ex["dtbound"]} if ex["dtbound"] > 0 else {})
    at = {phi: w for (phi, a), v in verdicts.items() if a == axis
          for value, w, _, _ in v if math.isclose(value, ex["Rep"])}
    kv = {phi: w for (phi, a), v in verdicts.items() if a == "k~" for _, w, _, _ in v}
    kpass = [f"{phi:.2f}" for phi, w in sorted(kv.items()) if w]
    kfail = [f"{phi:.2f}" for phi, w in sorted(kv.items()) if not w]
    kline = ("k~ stays 1e7 in the examples: k~ 3e6 "
             + (f"fails at phi {', '.join(kfail)}" if kfail else "passes at every phi here")
             + (f" (passes at {', '.join(kpass)})" if kfail and kpass else "")
             + ", and its combination with the default's St is not measured")
    passes = ", ".join(f"{phi:.2f}" for phi, w in sorted(at.items()) if w) or "none"
    fails = ", ".join(f"{phi:.2f}" for phi, w in sorted(at.items()) if not w)
    phis = sorted({phi for phi, _ in verdicts})
    def holds(a, value):    # the row passes at every phi measured
        return all(w for phi in phis for val, w, _, _ in verdicts.get((phi, a), [])
                   if math.isclose(val, value)) and any((phi, a, value) in stats for phi in phis)
    # the cheaper St with the cap that hold too, and their resolution
    cheaper = sorted({val for (phi, a, val) in stats if a == axis and val > ex["Rep"]
                      and holds(a, val)})
    res = [stats[(phi, axis, val)][1] for val in cheaper for phi in phis if (phi, axis, val) in stats]
    cheaper_text = ""
    if cheaper:
        cheaper_text = (
            f" St {' and '.join(f'{v:g}' for v in cheaper)} with the cap pass too at this "
            f"resolution, cheaper still, but they lie {min(cheaper) / 5e-3:.0f} to "
            f"{max(cheaper) / 5e-3:.0f} times above the paper's criterion, where effects below "
            f"the resolution of {100 * min(res):.0f} to {100 * max(res):.0f} % are not excluded, so "
            f"they are not the default (`-var Rep {cheaper[0]:g}` is the measured choice within "
            "those bounds).")
    # the uncapped St whose rows fail where the capped twin holds: what the step did before the cap
    wrong = sorted({val for (phi, a, val) in stats if a == "St" and not holds(a, val)
                    and holds(axis, val)})
    wrong_text = ""
    for val in wrong:
        ch = [100 * m for phi in phis if (phi, "St", val) in stats
              for m in stats[(phi, "St", val)][0]]
        # the uncapped step over the capped one of the same packing: 0.8 E / (0.8 x 2.5 x B), so
        # the estimate E over the bound B is 2.5 times that ratio
        eb = [ex["dtbound"] * dt / stats[(phi, axis, val)][3][seed]
              for phi in phis if (phi, "St", val) in stats and (phi, axis, val) in stats
              for seed, dt in stats[(phi, "St", val)][3].items()
              if seed in stats[(phi, axis, val)][3]]
        npk = {phi: stats[(phi, "St", val)][2] for phi in phis if (phi, "St", val) in stats}
        short = [f"{phi:.2f} has {k}" for phi, k in npk.items() if k < max(npk.values())]
        wrong_text += (
            f" The rows without the cap at St {val:g} are what the automatic step did there before "
            "the cap: the estimate of a packing at rest counts the springs engaged there, the "
            "contacts the shear forms come later, and at large St the dashpots of the close pairs, "
            "soft over the long step, stand in for them less and less, so the step grew past what "
            f"the contacts allow (the estimate was {min(eb):.1f} to {max(eb):.1f} times the bound, "
            "from the steps of the same packings with and without the cap) and the viscosities "
            f"changed by {min(ch):+.0f} to {max(ch):+.0f} % without an error"
            + (f" (runs that lost atoms have no row: phi {', '.join(short)} packings)"
               if short else "") + ".")
    lines += ["", f"examples/in.shear runs at St = Re_p = {ex['Rep']:g} by default, its step "
              f"capped at 0.8 x {ex['dtbound']:g} x the bound for 12 fully engaged springs (fix "
              "lubrough/timestep bound, in.shear's dtbound): that setting's rows (St "
              f"{_sci(ex['Rep'])}, bound {ex['dtbound']:g}) pass at phi {passes}"
              + (f" and fail at {fails}" if fails else "") + ". It is the cheapest St of the "
              "range examined for the default (1e-3 ... 3e-2) whose rows pass." + cheaper_text
              + (f" With the cap, where the cheaper St stops holding lies beyond {max(cheaper):g}"
                 + (f"; without it, at {min(wrong):g} (below)." if wrong else ".")
                 if cheaper else "")
              + " The campaign's points (all the tables of this report) run at 3e-3 without the "
              "cap, which their runs pass to in.shear outside the points' keys "
              "(lubrough.paper.SHEAR_UNKEYED), and the resuspension examples keep 3e-3: the "
              "paper's criterion Re_p < 5e-3 comes from its finding that inertia enhances "
              "resuspension from Re_p ~ 5e-3 on, which this check of homogeneous shear does not "
              "cover." + wrong_text + " At St 0.3 the uncapped runs lost atoms (e.g. "
              "`examples/in.shear -var N 1000 -var phi 0.45 -var Rep 0.3 -var strain 4.5 "
              "-var dtbound 0`), so that setting has no rows. " + kline
              + f" (packings per setting: {counts}; 4.5 strain units each). The last column is the "
              "test on the campaign's packings alone where more were run: where it says no and "
              "the row yes, the spread of a few packings' paired changes understated their "
              "error.", ""]
    return lines


def resusp_setting_section(outdir):
    """Report lines of the shear at the resuspension setting, against the paper's fits and the
    shear at the paper's setting (N = 1000, rolling on, the same phi); writes the table of means
    that the headline compares the resuspension profiles with."""
    figs = Path(outdir)
    lines = ["## One setting for every scene: homogeneous shear at the resuspension setting", "",
             "The resuspension scenes (below) run at the reference example's interaction setting "
             f"(cutoff {RESUSP_SETTING['cutlub']:g} mean radius, k~ {_sci(RESUSP_SETTING['kappa'])}, mu "
             f"{RESUSP_SETTING['mu']:g}, rolling lubrication on, St = Re_p = 3e-3), the paper-scale "
             "shear above at the paper's (cutoff 2, k~ 1e7). So that the two measurements of eta_22 "
             "and eta_33 compare the same suspension, examples/in.shear runs at the resuspension "
             "setting too (part shear-resusp-setting: one packing per phi, "
             f"{STRAIN:g} strain units, the paper-scale points' statistics and checkpoints); the "
             "headline below compares the resuspension profiles with both. 'collapsed' is the mean "
             "fraction of contacts with a collapsed gap (k~ 1e6 is not rigid-rough at the larger "
             "phi); '/ cutoff 2' divides by the paper-setting point of the same phi and N.", ""]
    rows = sweep.read_results(resusp_setting_file(figs), numeric=True) \
        if resusp_setting_file(figs).exists() else []
    if not rows:
        return lines + ["(no point has finished yet)", ""]
    ref = {}
    if paper_file(figs, "yes").exists():
        for r in sweep.read_results(paper_file(figs, "yes"), numeric=True):
            ref.setdefault((int(r["N"]), round(float(r["phi"]), 4)), []).append(r)
    lines += ["| N | phi | eta_r | eta_22 | / paper | / cutoff 2 | eta_33 | / paper | / cutoff 2 | "
              "lambda_3 | steady (strain) | contacts | collapsed |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    means, walls = [], []
    for r in sorted(rows, key=lambda r: (int(r["N"]), float(r["phi"]))):
        N, phi = int(r["N"]), round(float(r["phi"]), 4)
        er, ee, _ = combine([r], "etar")
        e22, e22e, _ = combine([r], "eta22")
        e33, e33e, _ = combine([r], "eta33")
        p22 = float(corr.chevremont_eta22(phi, phim=PHIM))
        p33 = float(corr.chevremont_eta33(phi, phim=PHIM))
        other = ref.get((N, phi))
        r22 = r33 = "—"
        if other:
            r22 = f"{e22 / combine(other, 'eta22')[0]:.2f}"
            r33 = f"{e33 / combine(other, 'eta33')[0]:.2f}"
        cont = 2.0 * float(r["ncontact"]) / float(r["N"])
        coll = float(r["ncollapsed"]) / max(float(r["ncontact"]), 1e-300)
        lines.append(f"| {N} | {phi:.2f} | {_fmt(er, ee, 4)} | {_fmt(e22, e22e)} | {e22 / p22:.2f} | "
                     f"{r22} | {_fmt(e33, e33e)} | {e33 / p33:.2f} | {r33} | {e33 / e22:.3g} | "
                     f"{steady_window(r):.2f} | {cont:.2f} | {coll:.2g} |")
        means.append({"phi": phi, "N": N, "rolling": "yes", "etar": er, "eta22": e22, "eta33": e33,
                      "etar_err": ee, "eta22_err": e22e, "eta33_err": e33e, "eta11": float("nan")})
        walls.append(float(r["wall_s"]))
    fit = phim_fit([m["phi"] for m in means], [m["etar"] for m in means])
    lines += ["", f"Cost: {sum(walls) / 3600:.2f} core-hours over {len(walls)} points"
              + (f"; phi_m from a Maron-Pierce fit of eta_r: {fit:.3f} (the paper: 0.58)." if fit else "."),
              ""]
    write_means(resusp_setting_mean(figs), means)
    return lines


# ------------------------------------------------------------------------------------------------
# the cross-check with Yade 2023.02a (bench/run.py yade-series makes the series)

YADE_PHIS = (0.45, 0.50)
YADE_STRAIN = 3.0
#: the bench's packing seed (bench/run.py PACK_SEED): its series files carry no seed in their names
BENCH_PACK_SEED = 9127
#: the bench's packing at every phi, and more packings where a single one left the two codes'
#: means 1-2 combined errors apart (phi 0.50)
YADE_SEEDS = {0.45: (BENCH_PACK_SEED,), 0.50: (BENCH_PACK_SEED, 4711)}
PARTS = (("NC", "contact normal"), ("SC", "contact tangential"), ("NL", "lubrication normal"),
         ("SL", "lubrication tangential"))


def run_yade(outdir, phis=YADE_PHIS, strain=YADE_STRAIN, N=1000, seeds=None):
    """Both codes' stress series on the bench packings (bench/run.py yade-series; resumes): per
    phi the packings of ``seeds`` (phi -> seeds; default YADE_SEEDS, the bench's one elsewhere)."""
    seeds = YADE_SEEDS if seeds is None else seeds
    for phi in phis:
        for seed in seeds.get(phi, (BENCH_PACK_SEED,)):
            cmd = [sys.executable, str(REPO / "bench" / "run.py"), "yade-series", "--phi", str(phi),
                   "--series-n", str(N), "--series-strain", str(strain), "--series-dir", str(outdir),
                   "--series-seed", str(seed)]
            subprocess.run(cmd, check=True)


def read_series(path):
    """(strain, {column: array}) of a yade-series file (ours has a step column first)."""
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[1] == 18:
        data = data[:, 1:]
    names = [f"{p}_{c}" for p, _ in PARTS for c in ("xx", "yy", "zz", "xy")]
    return data[:, 0], {n: data[:, i + 1] for i, n in enumerate(names)}


def tracking_strain(s, a, b, scale, tol):
    """First strain at which |a - b| exceeds tol x scale (the series' mean magnitude); the end if
    never. The first sample is skipped (ours is the set-up's, before any force is tallied)."""
    bad = np.nonzero(np.abs(a[1:] - b[1:]) > tol * scale)[0]
    return float(s[bad[0] + 1]) if bad.size else float(s[-1])


def _series_file(figs, stem, who):
    """The series of one code ('ours' or 'yade') of a cross-check: the finished file, else a run
    cut before its end (the bench's ``.part``, copied once to a ``_cut.txt`` that the report keeps).
    Returns (path or None, cut)."""
    final = figs / f"{stem}_{who}.txt"
    kept = figs / f"{stem}_{who}_cut.txt"
    part = figs / f"{stem}_{who}.txt.part"
    if final.exists():
        if kept.exists():
            kept.unlink()                  # superseded by a finished run
        return final, False
    if part.exists():
        kept.write_text("".join(l for l in part.read_text().splitlines(keepends=True)
                                if l.endswith("\n")))
    return (kept, True) if kept.exists() else (None, False)


def yade_section(outdir):
    figs = Path(outdir)
    stems = sorted({f.name.split("_ours")[0] for f in figs.glob("yade_series_*_ours*")})
    lines = ["## Cross-check with Yade 2023.02a", "",
             "bench/run.py yade-series (part yade-crosscheck): the bench's packing (bench/in.pack) "
             "read into pair lubrough and into a fresh Yade scene (Yade's interaction count asserted "
             "equal to the geometric count of pairs in range first), the same physics (cutoff 2, "
             "E = 1e7, kt/kn 0.5, mu 0.5, eps 1e-3, theta 0.55, rolling and twisting on, density 3e-3 "
             "at a = eta = gdot = 1: St = Re_p = 3e-3, bench/in.pack), the same time step (ours from fix "
             "lubrough/timestep 0.8), one core each. The four parts of sigma_xy and of the normal "
             "stresses (Yade's getTotalStresses(): normal/shear contact, normal/shear lubrication), "
             "sampled every 0.01 strain; means after the MSER cut of the total sigma_xy of each "
             "code, errors by block averages (pymbar's statistical-inefficiency error beside, si).",
             ""]
    plt = plots._pyplot()
    shown = 0
    pooled = {}
    for stem in stems:
        ours, ours_cut = _series_file(figs, stem, "ours")
        theirs, cut_short = _series_file(figs, stem, "yade")
        if ours is None or theirs is None:
            continue
        shown += 1
        # the run's settings: the bench's record, else the file name (N, phi) and the series (dt)
        meta_path = figs / f"{stem}.json"
        meta = json.loads(meta_path.read_text()) if meta_path.exists() else {}
        if "N" not in meta:
            n_txt, phi_txt = stem.split("_")[2:4]
            meta.update(N=int(n_txt), phi=float(phi_txt))
            raw = np.loadtxt(ours, comments="#", ndmin=2)
            if raw.shape[1] == 18 and raw.shape[0] > 1 and raw[1, 0] > 0:
                meta["dt"] = float(raw[1, 1] / raw[1, 0])
        so, o = read_series(ours)
        sy, y = read_series(theirs)
        asked = float(meta.get("strain", YADE_STRAIN))
        ours_cut = ours_cut and so[-1] < asked - 0.015       # a .part that got to its end is whole
        cut_short = cut_short and sy[-1] < asked - 0.015
        n = min(so.size, sy.size)
        so, sy = so[:n], sy[:n]
        tot = {k: {c: sum(d[f"{p}_{c}"][:n] for p, _ in PARTS) for c in ("xx", "yy", "zz", "xy")}
               for k, d in (("ours", o), ("yade", y))}
        cut = max(sweep.mser_truncation(tot["ours"]["xy"]), sweep.mser_truncation(tot["yade"]["xy"]))
        cut = min(cut, n // 2)
        phi = meta.get("phi", float("nan"))
        m = re.search(r"_s(\d+)$", stem)
        seed = int(meta.get("seed", m.group(1) if m else BENCH_PACK_SEED))
        walls = ", ".join(f"{label} {meta[k] / 60:.0f} min" for k, label in
                          (("wall_s_ours", "ours"), ("wall_s_yade", "Yade")) if k in meta)
        lines += [f"### N = {meta.get('N', '?')}, phi = {phi}, packing {seed}: {so[-1]:.2f} strain units, mean over "
                  f"strain {so[cut]:.2f} … {so[-1]:.2f} (dt {meta.get('dt', float('nan')):.4g}"
                  + (f"; wall time {walls}, run side by side on a machine shared with other runs: the cost "
                     "per unit strain is the race's in doc/performance.md" if walls else "") + ")", "",
                  "| part | component | pair lubrough | si | Yade 2023.02a | si | ratio |",
                  "|---|---|---|---|---|---|---|"]
        if cut_short or ours_cut:
            who = "Yade's" if cut_short else "Our"
            lines[-2:-2] = [f"{who} run was cut at strain {min(sy[-1], so[-1]):.2f} of the {asked:g} "
                            "asked for (cut before its end): both codes are compared over the "
                            "strain it reached. A rerun of the part runs Yade's series again from the "
                            "start.", ""]
        for p, label in PARTS + (("total", "total"),):
            for c in ("xy", "yy", "zz", "xx"):
                vals = []
                for k, d in (("ours", o), ("yade", y)):
                    x = tot[k][c] if p == "total" else d[f"{p}_{c}"][:n]
                    m, e = sweep._block_stats(x[cut:], 10)
                    _, esi, _ = sweep.inefficiency_stats(x[cut:])
                    vals.append((m, e, esi))
                (mo, eo, so_i), (my, ey, sy_i) = vals
                if p == "total" and c in ("xy", "yy"):
                    pooled.setdefault((meta.get("N"), phi), {}).setdefault(c, []).append(
                        (seed, mo, eo, my, ey))
                ratio = mo / my if my != 0 else float("nan")
                lines.append(f"| {label} | {c} | {_fmt(mo, eo, 4)} | {so_i:.2g} | {_fmt(my, ey, 4)} | "
                             f"{sy_i:.2g} | {ratio:.3f} |")
        scale = abs(float(np.mean(tot["yade"]["xy"][cut:])))
        tr = {tol: tracking_strain(so, tot["ours"]["xy"], tot["yade"]["xy"], scale, tol)
              for tol in (1e-3, 1e-2, 1e-1)}
        lines += ["", "How long the two series track each other (the first strain at which the total "
                  "sigma_xy of the two codes differs by more than a fraction of its mean): "
                  + ", ".join(f"{tol:g}: strain {s:.2f}" if s < so[-1] else
                              f"{tol:g}: not within the run (strain {so[-1]:.2f})"
                              for tol, s in tr.items())
                  + ". After that the two trajectories are different realisations of the same "
                  "statistics: the means and their errors are what must agree.", ""]
        fig, axes = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True)
        for ax, c, lab in ((axes[0], "xy", r"$\sigma_{xy}/\eta\dot\gamma$"),
                           (axes[1], "yy", r"$\sigma_{yy}/\eta\dot\gamma$")):
            ax.plot(so, tot["ours"][c], lw=0.8, label="pair lubrough")
            ax.plot(sy, tot["yade"][c], lw=0.8, ls="--", label="Yade 2023.02a")
            ax.set_ylabel(lab)
        axes[0].legend(fontsize=7)
        axes[1].set_xlabel("strain")
        axes[0].set_title(f"N = {meta.get('N', '?')}, phi = {phi}", fontsize=9)
        fig.tight_layout()
        png = f"yade_series_{meta.get('N', 'N')}_{phi}" + ("" if seed == BENCH_PACK_SEED else f"_s{seed}") + ".png"
        plots._save(fig, figs / png)
        lines += [f"![stress series of both codes, phi = {phi}, packing {seed}](validation/{png})", ""]
    for (n_, phi), comps in sorted(pooled.items(), key=lambda kv: str(kv[0])):
        if len(comps.get("xy", [])) < 2:
            continue
        text = []
        for c, vals in sorted(comps.items()):
            k = len(vals)
            mo = float(np.mean([v[1] for v in vals]))
            my = float(np.mean([v[3] for v in vals]))
            eo = math.sqrt(sum(v[2] ** 2 for v in vals)) / k
            ey = math.sqrt(sum(v[4] ** 2 for v in vals)) / k
            z = abs(mo - my) / math.hypot(eo, ey) if eo > 0 or ey > 0 else float("nan")
            text.append(f"sigma_{c} {_fmt(mo, eo, 4)} (ours) against {_fmt(my, ey, 4)} (Yade), ratio "
                        f"{mo / my:.3f}, {z:.1f} combined errors apart")
        lines += [f"Over the {len(comps['xy'])} packings at N = {n_}, phi = {phi} (packings "
                  + ", ".join(str(v[0]) for v in comps["xy"]) + "; the mean of their means, the error "
                  "from their block errors): " + "; ".join(text) + ".", ""]
    if not shown:
        lines += ["(not run yet: tools/lubrough-validate --parts yade-crosscheck)", ""]
    return lines




# ------------------------------------------------------------------------------------------------
# the paper's headline figure: eta_22 and eta_33 from homogeneous shear and from resuspension

HEADLINE_RANGE = (0.6, 0.95)     # phi / phi_m where the two methods are compared
HEADLINE_TOL = 0.25


def agreement(ph, eta, shear_phi, shear_eta, phim=PHIM, rng=HEADLINE_RANGE, tol=HEADLINE_TOL):
    """Resuspension eta_ii(phi) points against homogeneous shear, interpolated in log eta between
    the shear volume fractions, where rng[0] < phi/phi_m < rng[1] and inside the shear points'
    range. Returns (n points compared, fraction within tol, median ratio, phi range compared) or
    None when nothing overlaps."""
    ph, eta = np.asarray(ph, float), np.asarray(eta, float)
    sp, se = np.asarray(shear_phi, float), np.asarray(shear_eta, float)
    ok = se > 0
    sp, se = sp[ok], se[ok]
    order = np.argsort(sp)
    sp, se = sp[order], se[order]
    if sp.size < 2:
        return None
    use = (ph / phim > rng[0]) & (ph / phim < rng[1]) & (ph >= sp[0]) & (ph <= sp[-1]) & (eta > 0)
    if not np.any(use):
        return None
    ratio = eta[use] / np.exp(np.interp(ph[use], sp, np.log(se)))
    return (int(use.sum()), float(np.mean(np.abs(ratio - 1.0) <= tol)), float(np.median(ratio)),
            (float(ph[use].min()), float(ph[use].max())))


def headline_section(outdir, profiles):
    """eta_22, eta_33 from the paper-scale homogeneous shear (of each rolling convention the N
    with the most phi, the largest of a tie) and from the resuspension profiles ({2: [csv, ...], 3: [...]}) on one plot each
    with the paper's fits, and whether the two methods agree within 25 % for 0.6 < phi/phi_m <
    0.95 (measured)."""
    from . import sbm
    figs = Path(outdir)
    lines = ["## The paper's headline: eta_22 and eta_33 by both methods", ""]
    means = {}
    for rolling in ("yes", "no"):
        # the N that covers the most phi (the larger N of a tie): a larger N with fewer phi would
        # leave the resuspension profiles' range without shear points
        found = sorted(figs.glob(f"paper_shear_rolling_{rolling}_N*_mean.csv"),
                       key=lambda f: (len(f.read_text().strip().splitlines()),
                                      int(f.stem.split("_N")[1].split("_")[0])))
        if found:
            n = found[-1].stem.split("_N")[1].split("_")[0]
            means[f"rolling_{rolling}"] = (found[-1], f"shear rolling {rolling} (N {n}, cutoff 2, k~ 1e7)")
    # the shear at the resuspension scenes' own setting (the same suspension as the profiles)
    if resusp_setting_mean(figs).exists():
        means["resusp_setting"] = (resusp_setting_mean(figs),
                                   "shear at the resuspension setting (cutoff 1, k~ 1e6, rolling on)")
    if not means or not (profiles.get(2) or profiles.get(3)):
        return lines + ["(needs the paper-scale shear and the resuspension profiles)", ""]
    sentences = []
    for comp in (2, 3):
        if not profiles.get(comp):
            continue
        for key, (src, label) in means.items():
            cols, _ = plots.read_table(src)
            name = f"eta{comp}{comp}"
            for csvp in profiles[comp]:
                prof = plots.read_profile(csvp)
                ph, eta = sbm.eta_from_profile(prof.y, prof.phi, prof.Sh, prof.a)
                res = agreement(ph, eta, cols["phi"], cols[name])
                where = f"eta_{comp}{comp}, {Path(csvp).stem.replace('profile_', '')} vs {label}"
                if res is None:
                    sentences.append(f"{where}: no overlap in 0.6 < phi/phi_m < 0.95 with the shear points")
                    continue
                n, frac, med, (lo, hi) = res
                verdict = "agree" if frac >= 0.5 and abs(med - 1.0) <= HEADLINE_TOL else "do not agree"
                sentences.append(f"{where}: {verdict} within 25 % (median ratio {med:.2f}, {frac * 100:.0f} % "
                                 f"of {n} profile points within 25 %, phi {lo:.2f} … {hi:.2f})")
            try:
                png = f"headline_{comp}{comp}_{key}.png"
                plots.plot_resuspension_vs_shear(profiles[comp], figs / png, shear=src, component=comp,
                                                 phim=PHIM)
                lines += [f"![eta_{comp}{comp}: resuspension and homogeneous {label}]"
                          f"(validation/{png})", ""]
            except Exception as exc:   # noqa: BLE001 - a plot must not lose the text
                lines += [f"(plot not made: {exc})", ""]
    lines += ["Measured, for 0.6 < phi/phi_m < 0.95: " + "; ".join(sentences) + ".", "",
              "Why they differ where they do (read with the sections above): most resuspension runs "
              "of this report use the reference example's settings (cutoff 1, k~ 1e6), the paper-scale "
              "shear the paper's (cutoff 2, k~ 1e7), and cutoff 2 raises eta_22 by ~1.5x at phi 0.45 "
              "(issue 11): the comparisons at one setting are those with the shear at the resuspension "
              "setting and, for the profiles named cutoff2_k1e+07, with the paper-setting shear rolling "
              "yes (the resuspension scenes keep rolling on); the gradient-direction bed is not sheared at the imposed rate (its velocity "
              "profile above), so the suspension balance does not hold there; and a profile that is "
              "still developing (the steady-profile column) gives the eta_ii(phi) of its transient.", ""]
    return lines


# ------------------------------------------------------------------------------------------------
# gradient-direction resuspension: which forcing shears the bed at the imposed rate?

FORCING_SHORT = dict(N=200, strain=8.0, Sh=0.5)
FORCING_LONG = dict(N=400, strain=20.0, Sh=0.5)
#: the chosen forcing at the resuspension part's size and box (h0 = 12.8 a), so that its row can
#: stand beside the paper's forcing in the resuspension table's geometry
FORCING_BIG = dict(N=1000, strain=16.0, Sh=0.5)
#: the chosen forcing at the paper-scale shear's interaction setting (cutoff 2, k~ 1e7; part 3 of
#: the issue: one setting for every scene), at N = 400 (a stiffer spring: a smaller step; twice the range: more pairs)
FORCING_PAPER = dict(N=400, strain=20.0, Sh=0.5, cutlub=2.0, kappa=KAPPA)
#: the same to 32 strain units (at 20 its profile was still developing), with the mean-height series
#: that the steady-profile test takes the windows' correlation from (its own results file: the series
#: adds columns)
FORCING_PAPER_LONG = dict(FORCING_PAPER, strain=32.0)
#: (start, eta_d / eta, dimensions of the drag): the paper's forcing from the lattice bed, the same
#: from a suspension, stronger drags, and drags on the flow component only
FORCINGS = (("bed", 1.0 / 30.0, "xyz"), ("suspension", 1.0 / 30.0, "xyz"), ("suspension", 1.0, "xyz"),
            ("suspension", 10.0, "xyz"), ("suspension", 1.0, "x"), ("suspension", 10.0, "x"))
FORCING_CHOSEN = ("suspension", 1.0, "x")


#: the forcing study's groups of points: the results file of each (a group has parameters that the
#: others lack: the box width of the resuspension table, the paper-scale interaction setting)
FORCING_FILES = {"": "gradient_forcing.csv", "big": "gradient_forcing_N%d.csv" % FORCING_BIG["N"],
                 "paper": "gradient_forcing_paper_setting.csv",
                 "paper-long": "gradient_forcing_paper_setting_s%g.csv" % FORCING_PAPER_LONG["strain"]}
#: what the forcing runs read after the run
FORCING_OUTPUTS = {"ytop": "v_ytop", "h0": "v_h0"}
#: the groups whose runs record the mean-height series (validate.RESUSP_SERIES)
FORCING_SERIES_GROUPS = ("paper-long",)


def setting_tag(cutlub, kappa):
    """What names the files of a run at another interaction setting than the resuspension one."""
    return f"_cutoff{float(cutlub):g}_k{float(kappa):g}"


def forcing_group(point):
    if "cutlub" in point:
        return "paper-long" if float(point["strain"]) == FORCING_PAPER_LONG["strain"] else "paper"
    return "big" if "Lxz" in point else ""


def forcing_file(outdir, group=""):
    return Path(outdir) / FORCING_FILES[group]


def forcing_profile(outdir, N=None, paper_setting=False):
    """The time-averaged phi(y) of a long run with the chosen forcing (a profile CSV): that of N,
    or (N None) of the largest N whose profile has been written (N = 400 if none has), at the
    resuspension setting, or (paper_setting) at the paper-scale shear's."""
    if paper_setting:
        return Path(outdir) / (f"profile_gradient_forcing_N{FORCING_PAPER['N']}_Sh{FORCING_PAPER['Sh']:g}"
                               + setting_tag(FORCING_PAPER["cutlub"], FORCING_PAPER["kappa"]) + ".csv")
    if N is None:
        have = [int(m.group(1)) for f in Path(outdir).glob("profile_gradient_forcing_N*_Sh*.csv")
                if (m := re.fullmatch(r"profile_gradient_forcing_N(\d+)_Sh[0-9.]+\.csv", f.name))]
        N = max(have) if have else FORCING_LONG["N"]
    return Path(outdir) / f"profile_gradient_forcing_N{N}_Sh{FORCING_LONG['Sh']:g}.csv"


def forcing_points():
    from .validate import Campaign
    pts = [dict(FORCING_SHORT, start=s, dragfrac=round(f, 10), dragdims=d) for s, f, d in FORCINGS]
    s, f, d = FORCING_CHOSEN
    pts.append(dict(FORCING_LONG, start=s, dragfrac=round(f, 10), dragdims=d))
    pts.append(dict(FORCING_BIG, start=s, dragfrac=round(f, 10), dragdims=d,
                    Lxz=round(Campaign.lxz(FORCING_BIG["N"]), 6)))
    pts.append(dict(FORCING_PAPER, start=s, dragfrac=round(f, 10), dragdims=d))
    pts.append(dict(FORCING_PAPER_LONG, start=s, dragfrac=round(f, 10), dragdims=d))
    return pts


def run_forcing(outdir, quick=False):
    pts = [(forcing_group(p), p) for p in forcing_points()]
    if quick:    # two tiny short points, and one of a group that records the mean-height series
        pts = ([(g, dict(p, N=200, strain=0.02)) for g, p in pts[:2]]
               + [(g, dict(p, N=150, strain=0.02)) for g, p in pts if g in FORCING_SERIES_GROUPS][:1])
    for group in FORCING_FILES:
        sel = [p for g, p in pts if g == group]
        if sel:
            extra = {}
            if group in FORCING_SERIES_GROUPS:
                from .validate import RESUSP_SERIES
                extra = dict(series=RESUSP_SERIES, series_every="${every}", files=())
            sweep.run_points(REPO / "examples" / "in.resusp.gradient", sel, forcing_file(outdir, group),
                             outputs=FORCING_OUTPUTS, runner="subprocess",
                             progress=False, **extra)


def bed_summary(workdir, h0):
    """h (interface above the floor top y = 2 a), the bulk phi (3 a above the floor to 3 a below
    the interface) and vx/U per slab of 2 a from the floor top to the interface (dump, second
    half of its frames)."""
    from . import dumps, sbm
    y, phi = dumps.profile_from_ave_time(Path(workdir) / "phi.gradient.txt")
    h = float(sbm.interface_height(y, phi)) - 2.0
    core = (y - 2.0 > 3.0) & (y - 2.0 < h - 3.0)
    nb = max(1, int(h // 2.0))
    yc, v, _ = dumps.velocity_profile(Path(workdir) / "resusp.gradient.dump", axis=1, component=0,
                                      nbins=nb, lo=2.0, hi=2.0 + 2.0 * nb, types=[1],
                                      last_fraction=0.5)
    ratio = [float(v[k] / (yc[k] - 2.0)) for k in range(nb)]
    out = {"h": h, "h_h0": h / h0, "phi_bulk": float(phi[core].mean()) if core.any() else float("nan"),
           "vx_over_U": ratio}
    windows = Path(workdir) / "phi.gradient.windows.txt"
    if windows.exists():    # the steady-state test on the profile itself, as in the resuspension table
        from .validate import _profile_steady
        series = Path(workdir) / "series.txt"   # the mean-height series, where the run recorded it
        out["steady"] = _profile_steady({"windows": windows, "series": np.loadtxt(series, ndmin=2)
                                         if series.exists() else None})
    return out


def forcing_section(outdir):
    figs = Path(outdir)
    rows = [r for group in FORCING_FILES for r in sweep.read_results(forcing_file(figs, group), numeric=True)]
    for r in rows:
        sweep.plain_outputs(r, FORCING_OUTPUTS)
    lines = ["## Gradient-direction resuspension: the forcing that shears the bed", "",
             "examples/in.resusp.gradient at Sh = 0.5 (part gradient-forcing): the start (the lattice "
             "bed at phi 0.50, or `-var start suspension`: the spheres at random at phi 0.20, the bed "
             "forming under shear), the drag viscosity eta_d / eta (`-var dragfrac`; the paper: 1/30) "
             "and the dimensions it acts along (`-var dragdims`; fix lubrough/drag dims). h: interface "
             "above the floor top; phi bulk: 3 a above the floor to 3 a below the interface; vx/U: the "
             "mean vx of the mobile spheres in slabs of 2 a from the floor up, over the second half of "
             "the dump frames, over U = gdot (y - 2 a) at the slab centre (1 = sheared at the imposed "
             "rate). Steady profile: the test of the resuspension table on the windows of the second half.", "",
             "Setting: cutoff and k~ (the resuspension scenes' 1 and 1e6 unless the row says otherwise).", "",
             "| N | strain | start | eta_d / eta | dims | setting | h / h0 | phi bulk | vx/U per slab (floor up) | steady profile | wall (s) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    if not rows:
        return lines[:-3] + ["(not run yet: tools/lubrough-validate --parts gradient-forcing)", ""]

    def is_paper_setting(r):
        return "cutlub" in r and r["cutlub"] not in ("", None)

    def is_chosen(r):
        return (r["start"], round(float(r["dragfrac"]), 6), r["dragdims"]) == \
            (FORCING_CHOSEN[0], round(FORCING_CHOSEN[1], 6), FORCING_CHOSEN[2])

    # the profile file of a size and setting holds its longest run with the chosen forcing
    longest = {}
    for r in rows:
        if is_chosen(r):
            key = (int(r["N"]), is_paper_setting(r))
            longest[key] = max(longest.get(key, 0.0), float(r["strain"]))
    for r in rows:
        paper_setting = is_paper_setting(r)
        tag = (f"N{int(r['N'])}_{r['start']}_{float(r['dragfrac']):g}_{r['dragdims']}_s{float(r['strain']):g}"
               + (setting_tag(r["cutlub"], r["kappa"]) if paper_setting else ""))
        setting = (f"{float(r['cutlub']):g}, {float(r['kappa']):g}" if paper_setting else "1, 1e6")
        kept = figs / f"forcing_{tag}.json"
        wd = Path(r["workdir"])
        wd = wd if wd.is_absolute() else REPO / wd
        if (wd / "resusp.gradient.dump").exists():
            kept.write_text(json.dumps(bed_summary(wd, float(r["h0"]))) + "\n")
        if (is_chosen(r) and int(r["N"]) >= FORCING_LONG["N"] and (wd / "phi.gradient.txt").exists()
                and float(r["strain"]) == longest[(int(r["N"]), paper_setting)]):
            # its profile, for eta_22 by the suspension balance (the headline section)
            from . import dumps
            y, phi = dumps.profile_from_ave_time(wd / "phi.gradient.txt")
            dumps.write_profile_csv(forcing_profile(figs, int(r["N"]), paper_setting), y, phi,
                                    Sh=float(r["Sh"]), a=1.0, y_floor=2.0, component=2,
                                    label=f"gradient, sheared bed (eta_d = eta on x), Sh = {float(r['Sh']):g}"
                                    + (f", cutoff {float(r['cutlub']):g}, k~ {float(r['kappa']):g}"
                                       if paper_setting else ""))
        if not kept.exists():
            continue
        s = json.loads(kept.read_text())
        lines.append(f"| {int(r['N'])} | {float(r['strain']):g} | {r['start']} | {float(r['dragfrac']):.3g} | "
                     f"{r['dragdims']} | {setting} | {s['h_h0']:.2f} | {s['phi_bulk']:.3f} | "
                     + " ".join(f"{x:.2f}" for x in s["vx_over_U"])
                     + f" | {s.get('steady', 'not recorded')} | {float(r['wall_s']):.0f} |")
    lines += ["", "Reading the table: a drag of eta/30 toward U carries too little shear stress to shear "
              "a dense bed. In a Brinkman picture the drag's reach into a bed of viscosity eta eta_r is "
              "the length sqrt(eta eta_r / (n 6 pi eta_d a)) (n the number density): at phi 0.5 "
              "(eta_r ~ 100, n = 0.12 / a^3) and eta_d = eta/30 about 36 a, three times the bed, so the "
              "bed barely moves, and from the lattice start it compacts above phi_m and jams. With "
              "eta_d = eta the length falls to ~7 a and the bed follows U within about 10 %; along all "
              "three dimensions such a drag also resists the settling (a lone sphere falls at "
              "W/(6 pi eta_d a)), so the suspended start has not formed its bed within the run; on the "
              "flow component only (dims x) the settling is left to the pair forces and gravity, as in "
              "the vorticity scene, and the bed forms sheared. That forcing (the long runs) is the one "
              f"whose profile (of the largest N run: {forcing_profile(figs).name}) gives eta_22 by the "
              "suspension balance in the headline section below; the resuspension table above holds "
              "the paper's forcing" + (f", and the N = {FORCING_BIG['N']} row here the chosen one in "
                                       "the same box (h0 = 12.8 a)." if forcing_profile(figs, FORCING_BIG["N"]).exists()
                                       else f" (the chosen one at N = {FORCING_BIG['N']} has not run yet)."), ""]
    for prof, which in ((forcing_profile(figs), "that profile"),
                        (forcing_profile(figs, paper_setting=True),
                         f"the profile at the paper-scale setting ({forcing_profile(figs, paper_setting=True).name})")):
        if not prof.exists():
            continue
        from . import sbm
        pr = plots.read_profile(prof)
        ph, eta = sbm.eta_from_profile(pr.y - 2.0, pr.phi, pr.Sh)
        if len(ph):
            ref = corr.chevremont_eta22(ph, phim=PHIM)
            ok = (ph > 0.05) & (ph < PHIM) & (ref > 0)
            lines += [f"eta_22 of {which} by the suspension balance: {eta.min():.3g} … {eta.max():.3g} "
                      f"over phi {ph.min():.2f} … {ph.max():.2f}; median ratio to the paper's eta_22(phi) "
                      f"{np.median(eta[ok] / ref[ok]):.2f}.", ""]
    return lines
