"""One setting for every scene (part shear-resusp-setting): homogeneous shear at the resuspension
scenes' interaction setting (cutoff 1, k~ 1e6), one packing per phi, and its report section, which
writes the table of means the headline compares the resuspension profiles with."""

from pathlib import Path

from .. import correlations as corr
from .. import sweep
from .common import (CHECKPOINT, PHIM, PHIS, SEEDS, STRAIN, _fmt, _sci, collapsed_fraction, combine,
                     paper_file, phim_fit, read_ratios, row_solid_phi, run_shear_points, steady_window,
                     write_means)

#: the interaction setting of examples/in.resusp.gradient and in.resusp.vorticity (their defaults):
#: lubrication cutoff 1 mean radius, k~ 1e6, mu 0.5, rolling (and twisting) lubrication on; they
#: default to St = Re_p = 3e-3, which the shear points run with too (SHEAR_UNKEYED)
RESUSP_SETTING = dict(cutlub=1.0, kappa=1e6, mu=0.5, rolling="yes")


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
             "phi); '/ cutoff 2' divides by the paper-setting point of the same phi and N. 'phi' is "
             "in.shear's nominal phi, 'solid phi' the packing's solid volume fraction (section 'The "
             "volume fraction of the shear packings'): '/ paper', phi_m and the table of means the "
             "headline reads are at the solid phi, as the profiles' phi is.", ""]
    rows = sweep.read_results(resusp_setting_file(figs), numeric=True) \
        if resusp_setting_file(figs).exists() else []
    if not rows:
        return lines + ["(no point has finished yet)", ""]
    ref = {}
    if paper_file(figs, "yes").exists():
        for r in sweep.read_results(paper_file(figs, "yes"), numeric=True):
            ref.setdefault((int(r["N"]), round(float(r["phi"]), 4)), []).append(r)
    lines += ["| N | phi | solid phi | eta_r | eta_22 | / paper | / cutoff 2 | eta_33 | / paper | / cutoff 2 | "
              "lambda_3 | steady (strain) | contacts | collapsed |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    ratios = read_ratios(figs)
    means, walls = [], []
    for r in sorted(rows, key=lambda r: (int(r["N"]), float(r["phi"]))):
        N, phi = int(r["N"]), round(float(r["phi"]), 4)
        er, ee, _ = combine([r], "etar")
        e22, e22e, _ = combine([r], "eta22")
        e33, e33e, _ = combine([r], "eta33")
        solid = row_solid_phi(r, ratios)
        x = phi if solid is None else solid
        p22 = float(corr.chevremont_eta22(x, phim=PHIM))
        p33 = float(corr.chevremont_eta33(x, phim=PHIM))
        other = ref.get((N, phi))
        r22 = r33 = "—"
        if other:
            r22 = f"{e22 / combine(other, 'eta22')[0]:.2f}"
            r33 = f"{e33 / combine(other, 'eta33')[0]:.2f}"
        cont = 2.0 * float(r["ncontact"]) / float(r["N"])
        coll = collapsed_fraction(r)
        cell = "—" if solid is None else f"{solid:.4f}"
        lines.append(f"| {N} | {phi:.2f} | {cell} | {_fmt(er, ee, 4)} | {_fmt(e22, e22e)} | {e22 / p22:.2f} | "
                     f"{r22} | {_fmt(e33, e33e)} | {e33 / p33:.2f} | {r33} | {e33 / e22:.3g} | "
                     f"{steady_window(r):.2f} | {cont:.2f} | {coll:.2g} |")
        means.append({"phi": x, "phi_nominal": phi, "N": N, "rolling": "yes", "etar": er, "eta22": e22, "eta33": e33,
                      "etar_err": ee, "eta22_err": e22e, "eta33_err": e33e, "eta11": float("nan")})
        walls.append(float(r["wall_s"]))
    fit = phim_fit([m["phi"] for m in means], [m["etar"] for m in means])
    lines += ["", f"Cost: {sum(walls) / 3600:.2f} core-hours over {len(walls)} points"
              + (f"; phi_m from a Maron-Pierce fit of eta_r: {fit:.3f} (the paper: 0.58)." if fit else "."),
              ""]
    write_means(resusp_setting_mean(figs), means)
    return lines
