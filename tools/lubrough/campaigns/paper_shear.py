"""The paper at its scale (parts paper-shear-rolling-yes, paper-shear-rolling-no): homogeneous shear
at the paper's settings (N up to 10^4, MPI, checkpointed points) and the finite-size
extrapolation in 1/N.

Everything here resumes: a finished point is skipped, a cut point continues from its newest
restart file (lubrough.sweep's checkpoints).

Settings (the paper's: section 2 of the paper, doc/validation.md): examples/in.shear with cutoff 2
mean radii, eps = 1e-3, mu = 0.5, k~ = 1e7 (rigid-rough; the collapsed-gap count of every point is
reported), St = Re_p = 3e-3 (the examples' default after bench/run.py inertia), rolling lubrication
on (the reference) or off; 4.5 strain units per point so that at least 3 remain after the MSER cut of
the transient (the report gives each point's steady window); N = 1000 from 3 independent packings
(seeds), then 4000 and 10^4 on 2 MPI ranks (common: the settings, the points and their runner).
"""

import math
from pathlib import Path

import numpy as np

from .. import correlations as corr
from .. import plots, sweep
from .common import (CHECKPOINT, KAPPA, PHIM, PHIS, SEEDS, SERIES, SIZES, STEADY, STRAIN,
                     TRUNCATION, _fmt, collapsed_fraction, combine, paper_file, phim_fit, points,
                     read_ratios, run_shear_points, solid_phi, steady_window, write_means)


def ranks(N):
    """The MPI ranks a paper-scale point of size N runs on (its packing's radii depend on them)."""
    return 1 if N <= 1000 else 2


def restat(outdir, rolling):
    """Recompute the statistics of the finished points from their series (the campaign's rule)."""
    return sweep.recompute_statistics(paper_file(outdir, rolling), SERIES, sweep.shear_derive,
                                      STEADY, truncation=TRUNCATION)


def run(outdir, rolling, sizes=SIZES, phis=PHIS, seeds=SEEDS, strain=STRAIN, checkpoint=CHECKPOINT,
        jobs=1):
    """Run (or resume) the points of every size in ``sizes``: N = 1000 on one rank, larger N on 2."""
    for N in sizes:
        run_shear_points(points(N, rolling, phis, seeds, strain), paper_file(outdir, rolling),
                         checkpoint, nprocs=ranks(N), jobs=jobs)


# ------------------------------------------------------------------------------------------------
# analysis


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
             "to 3 seeds) the error is the spread of the packings, std/sqrt(n). 'phi' is in.shear's "
             "nominal phi, 'solid phi' the solid volume fraction of the packings (section 'The volume "
             "fraction of the shear packings'), the paper's phi, at which '/ paper', the paper's "
             "lambda_3, phi_m and the tables of means are taken ('—': a packing not measured, the "
             "nominal phi is used). 'steady' is the strain "
             "kept after the cut (the target is >= 3); 'contacts' the mean number of asperity contacts "
             "per sphere, 'collapsed' the mean fraction of contacts with a collapsed gap "
             "(u < 0.01 h_c: rigid-rough holds while it is small).", ""]
    groups, walls = {}, []
    for rolling in ("yes", "no"):
        for r in sweep.read_results(paper_file(figs, rolling), numeric=True):
            groups.setdefault((rolling, int(r["N"])), {}).setdefault(round(float(r["phi"]), 4), []).append(r)
            walls.append((float(r["wall_s"]), ranks(int(r["N"]))))
    if not groups:
        return lines + ["(no point has finished yet)", ""]
    lines += ["| rolling | N | phi | solid phi | packings | eta_r | si | eta_22 | / paper | eta_33 | / paper | "
              "lambda_3 | paper | steady (strain) | MSER cut (strain) | contacts | collapsed |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    ratios = read_ratios(figs)
    table = {}
    for (rolling, N), byphi in sorted(groups.items(), key=lambda kv: (kv[0][0] != "yes", kv[0][1])):
        for phi, rows in sorted(byphi.items()):
            er, ee, n = combine(rows, "etar")
            e22, e22e, _ = combine(rows, "eta22")
            e33, e33e, _ = combine(rows, "eta33")
            l3 = np.array([float(r["eta33"]) / float(r["eta22"]) for r in rows])
            si = float(np.sqrt(np.mean([float(r["etar_err_si"]) ** 2 for r in rows]) / len(rows)))
            solid = solid_phi(rows, ratios, ranks(N))
            x = phi if solid is None else solid
            p22 = float(corr.chevremont_eta22(x, phim=PHIM))
            p33 = float(corr.chevremont_eta33(x, phim=PHIM))
            pl3 = float(corr.chevremont_lambda3(x))
            steady = min(steady_window(r) for r in rows)
            mser = max(float(r["strain"]) * float(r.get("n_discarded_mser", r["n_discarded"]))
                       / float(r["n_samples"]) for r in rows)
            cont = np.mean([2.0 * float(r["ncontact"]) / float(r["N"]) for r in rows])
            coll = np.mean([collapsed_fraction(r) for r in rows])
            table[(rolling, N, phi)] = dict(etar=(er, ee), eta22=(e22, e22e), eta33=(e33, e33e),
                                            lambda3=lambda3_error(l3, (e22, e22e), (e33, e33e)), n=n, solid=x)
            cell = "—" if solid is None else f"{solid:.4f}"
            lines.append(f"| {rolling} | {N} | {phi:.2f} | {cell} | {n} | {_fmt(er, ee, 4)} | {si:.2g} | "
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
        lines += ["Finite size: value(N) = v_inf + b/N, weighted least squares through the sizes run at "
                  "the same nominal phi (their solid phi differ by the packings' ratios) "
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
            at = [table[(rolling, N, p)] for p in ph]
            fit = phim_fit([v["solid"] for v in at], [v["etar"][0] for v in at])
            if fit:
                lines.append(f"phi_m from a Maron-Pierce fit of eta_r over the solid phi (rolling {rolling}, "
                             f"N = {N}, phi = {', '.join(f'{p:.2f}' for p in sorted(ph))}): {fit:.3f} "
                             "(the paper: 0.58).")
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
                    rows.append({"phi": v["solid"], "phi_nominal": p, "N": N, "rolling": rolling,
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
