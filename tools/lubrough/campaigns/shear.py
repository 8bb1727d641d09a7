"""Homogeneous simple shear (parts shear-rolling-yes, shear-rolling-no): examples/in.shear,
mu = 0.5, rolling lubrication on and off, at a few volume fractions, and its report section
against the paper's eta_22(phi), eta_33(phi), lambda_3(phi)."""

import math

from .. import correlations as corr
from .. import plots, sweep
from .common import PHIM, SHEAR_UNKEYED, shear_file


def run_shear(outdir, c, rolling):
    sweep.phi_sweep(c.phis, [0.5], c.N, c.strain_for(rolling), out=shear_file(outdir, rolling),
                    kappa=1e7, mode="series", extra={"rolling": rolling}, progress=False,
                    jobs=c.jobs, unkeyed=SHEAR_UNKEYED)


def _shear_groups(table):
    """(rolling, N, strain) -> rows, in a stable order."""
    groups = {}
    for r in table:
        groups.setdefault((str(r["rolling"]), int(float(r["N"])), float(r["strain"])), []).append(r)
    return {k: sorted(v, key=lambda r: float(r["phi"])) for k, v in sorted(groups.items(),
            key=lambda kv: (kv[0][0] != "yes", -kv[0][1], kv[0][2]))}


def _write_rows(path, rows):
    cols = list(rows[0])
    with open(path, "w") as fh:
        fh.write(",".join(cols) + "\n")
        for r in rows:
            fh.write(",".join(sweep._csv_text(r.get(c, "")) for c in cols) + "\n")
    return path


def _pm(row, name):
    x = float(row[name])
    e = float(row.get(name + "_err", float("nan")) or float("nan"))
    return f"{x:.3g} ± {e:.2g}" if math.isfinite(e) else f"{x:.3g}"


def shear_section(outdir, c):
    figs = outdir / "validation"
    lines = ["## Homogeneous simple shear", "",
             "examples/in.shear: 5 % polydisperse spheres, eps = 1e-3, mu = 0.5, k_n = 1e7 eta gdot a "
             "(rigid-rough), Re_p = 3e-3; means after the MSER transient cut with block-averaged "
             "standard errors (lubrough.sweep series mode). "
             f"This campaign: N = {c.N}, strain {c.strain:g} (rolling lubrication on) and "
             f"{c.strain_norolling:g} (off); the rows of other N are earlier, smaller runs kept in "
             "the same tables for the finite-size comparison. phi is in.shear's nominal phi here (the "
             "solid fraction is about 0.75 % larger: section 'The volume fraction of the shear packings'), "
             "so the ratios to the paper are nominal too; the later sections compare at the solid phi.", "",
             "| rolling | N | strain | phi | eta_r | eta_22 | eta_22 paper | ratio | eta_33 | "
             "eta_33 paper | ratio | lambda_3 | lambda_3 paper |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    campaign = {}
    allrows = {}
    for rolling in ("yes", "no"):
        f = shear_file(figs, rolling)
        if not f.exists():
            continue
        for (rol, N, strain), rows in _shear_groups(sweep.read_results(f, numeric=True)).items():
            rows = [r for r in rows if float(r["mu"]) == 0.5]
            allrows[(rol, N)] = rows
            # plotted: the campaign's N, else the largest N run (the groups come largest N first)
            if (N == c.N and strain == c.strain_for(rol)) or rol not in campaign:
                campaign[rol] = rows
            for r in rows:
                phi = float(r["phi"])
                e22, e33 = float(r["eta22"]), float(r["eta33"])
                p22 = float(corr.chevremont_eta22(phi, phim=PHIM))
                p33 = float(corr.chevremont_eta33(phi, phim=PHIM))
                pl3 = float(corr.chevremont_lambda3(phi))
                lines.append(f"| {rol} | {N} | {strain:g} | {phi:.2f} | {_pm(r, 'etar')} | "
                             f"{_pm(r, 'eta22')} | {p22:.3g} | {e22 / p22:.2f} | {_pm(r, 'eta33')} | "
                             f"{p33:.3g} | {e33 / p33:.2f} | {e33 / e22:.3g} | {pl3:.3g} |")
    # the finite-size effect, measured: eta_r at the campaign's N over eta_r of the smallest N
    fs = []
    for rol in ("yes", "no"):
        sizes = sorted(N for (r, N) in allrows if r == rol)
        if len(sizes) < 2 or c.N not in sizes:
            continue
        small = {float(r["phi"]): r for r in allrows[(rol, sizes[0])]}
        for r in allrows[(rol, c.N)]:
            phi = float(r["phi"])
            if phi in small:
                fs.append(f"rolling {rol}, phi {phi:.2f}: eta_r {float(r['etar']) / float(small[phi]['etar']):.2f}, "
                          f"eta_22 {float(r['eta22']) / float(small[phi]['eta22']):.2f}")
    lines += [""]
    if fs:
        lines += [f"Finite size, measured (N = {c.N} over the smallest N of the table, same phi): "
                  + "; ".join(fs) + ".", ""]
    lines += ["Where the results differ from the paper, and why (read with the table): the paper "
              "used N = 10 000 spheres and long steady-state windows, this campaign "
              f"N = {c.N} and {c.strain:g} strain units, so the error bars are the block-averaged "
              "standard errors of a short window and the finite-size effect (the line above) is not "
              "removed; near phi_m both grow. The rolling-lubrication convention matters most: the "
              "near-contact rolling resistance of the reference implementation, (3/2) pi eta a^3 "
              "ln(a/u), is 2.5 times the Jeffrey-Onishi value (model.md section 4), and the table "
              "shows how far the viscosities move with it on and off. The ratio lambda_3 = "
              "eta_33/eta_22 does not depend on the magnitude and is the cleanest comparison.", ""]
    for rolling, rows in campaign.items():
        N = int(float(rows[0]["N"]))
        src = _write_rows(figs / f"shear_rolling_{rolling}_N{N}.csv", rows)
        plots.plot_viscosities(src, figs / f"viscosities_rolling_{rolling}.png", phim=PHIM)
        plots.plot_ratios(src, figs / f"ratios_rolling_{rolling}.png", phim=PHIM)
        plots.plot_split(src, figs / f"split_rolling_{rolling}.png", phim=PHIM)
        lines += [f"![normal viscosities, rolling {rolling}, N = {N}](validation/viscosities_rolling_{rolling}.png)",
                  f"![lambda ratios, rolling {rolling}, N = {N}](validation/ratios_rolling_{rolling}.png)",
                  f"![contact and lubrication parts, rolling {rolling}, N = {N}](validation/split_rolling_{rolling}.png)", ""]
    return lines, campaign
