"""Viscous resuspension (parts resusp-gradient, resusp-vorticity, inertia, resusp-paper-setting):
examples/in.resusp.gradient and in.resusp.vorticity at one Shields number each, the vorticity
scene at raised Re_p (part inertia) and at the paper-scale shear's setting; the phi(y) profiles,
eta_22 and eta_33 from them by the suspension balance, h/h0, the steady-state tests, and the
report section of them all."""

import math
from pathlib import Path

import numpy as np

from .. import correlations as corr
from .. import dumps, plots, sbm, sweep
from .common import (KAPPA, PHIM, REPO, RESUSP_SERIES, _profile_steady, agreement, bed_key,
                     finite_number, nominal_h0, read_beds, setting_tag)

RESUSP_OUTPUTS = {"ytop_end": "v_ytop", "h0": "v_h0", "Sh_used": "v_Sh"}


def resusp_file(outdir, name, N, strain):
    """The results of a resuspension scene, one file per N and strain (the statistics columns of
    the series grew between the campaigns, and one file holds one header): the rule of the
    inertia study's files too."""
    return Path(outdir) / f"resusp_{name}_N{N}_s{float(strain):g}.csv"


def run_resusp(outdir, name, points, out, jobs):
    example = REPO / "examples" / f"in.resusp.{name}"
    sweep.run_points(example, points, out, outputs=RESUSP_OUTPUTS, series=RESUSP_SERIES,
                     series_every="${every}", files=(), progress=False, jobs=jobs)


#: the vorticity scene at the paper-scale shear's interaction setting (cutoff 2, k~ 1e7: part 3 of
#: the issue, one setting for every scene; the gradient scene's is in the forcing study), at N = 400
#: in the resuspension table's h0 (a stiffer spring: a smaller step; twice the range: more pairs)
#: (32 strain units, as the vorticity scene of the resuspension table: at 16 its mean height still
#: drifted; the 16-strain run stays in the results file and is shown until the longer one lands)
RESUSP_PAPER = dict(N=400, strain=32.0, Sh=0.5, cutlub=2.0, kappa=KAPPA)
RESUSP_PAPER_FIRST_STRAIN = 16.0
RESUSP_PAPER_TAG = setting_tag(RESUSP_PAPER["cutlub"], RESUSP_PAPER["kappa"])


def resusp_paper_file(outdir):
    return outdir / "resusp_vorticity_paper_setting.csv"


def resusp_paper_points(c):
    if c.quick:
        return [dict(RESUSP_PAPER, N=150, strain=0.02, Lxz=round(c.lxz(150), 6))]
    return [dict(RESUSP_PAPER, Lxz=round(c.lxz(RESUSP_PAPER["N"]), 6))]


def profile_file(outdir, name, N, tag):
    """The time-averaged profile a resuspension row is kept as (the headline reads it)."""
    return outdir / f"profile_{name}_N{N}_{tag}.csv"


def resusp_points(c, name):
    N = c.resusp_N
    return [{"Sh": sh, "N": N, "strain": c.strain_of[name], "kappa": 1e6, "Lxz": round(c.lxz(N), 6)}
            for sh in c.shields[name]]


def inertia_file(outdir, c):
    """The inertia study's results, one file per N and strain (the series statistics gained
    columns between the campaigns, and one file holds one header)."""
    return outdir / f"inertia_vorticity_N{c.inertia_N}_s{c.inertia_strain:g}.csv"


def inertia_points(c):
    h0 = nominal_h0(c.inertia_N, c.lxz(c.inertia_N))
    A = sbm.acrivos(0.5, 1.0, h0)
    return [{"A": round(A, 6), "Rep": rep, "N": c.inertia_N, "strain": c.inertia_strain,
             "kappa": 1e6, "Lxz": round(c.lxz(c.inertia_N), 6)} for rep in c.inertia_rep]


def drift(series_file, dt, gdot=1.0, nblocks=10):
    """Steady-state check of a resuspension run: the slope d(ycm)/d(strain) of the mean height of the
    mobile spheres over the averaging window (the second half of the run), fitted to nblocks block
    means (so that the error allows for correlated samples), with its standard error. The strain of
    a sample is its time step x dt x gdot."""
    data = np.loadtxt(series_file, comments="#", ndmin=2)
    n = data.shape[0]
    half = data[n // 2:]
    nb = min(nblocks, half.shape[0])
    if nb < 3:
        return float("nan"), float("nan"), data
    blocks = np.array_split(half, nb)
    t = np.array([b[:, 0].mean() for b in blocks]) * dt * gdot
    m = np.array([b[:, 1].mean() for b in blocks])
    A = np.vstack([t, np.ones_like(t)]).T
    coef, res, *_ = np.linalg.lstsq(A, m, rcond=None)
    resid = m - A @ coef
    s2 = resid @ resid / max(1, nb - 2)
    err = math.sqrt(s2 / np.sum((t - t.mean()) ** 2))
    return float(coef[0]), float(err), data


def resusp_results(outdir, name, N, strain, shields, comp, out=None, match=None, tag_suffix="",
                   label_extra=""):
    """Rows of a resuspension table with their time-averaged profiles, written as profile CSVs
    (``tag_suffix`` in the names of the files kept for a row: rows of another setting)."""
    out = out or resusp_file(outdir, name, N, strain)
    res = {}
    for row in sweep.read_results(out, numeric=True) if out.exists() else []:
        sweep.plain_outputs(row, RESUSP_OUTPUTS)
        if float(row["N"]) != N or float(row["strain"]) != strain:
            continue
        if match is not None and not match(row):
            continue
        sh = float(row["Sh_used"]) if "Sh_used" in row else float(row["Sh"])
        if match is None and float(row["Sh"]) not in shields:
            continue
        wd = Path(row["workdir"])
        if not wd.is_absolute():
            wd = REPO / wd
        tag = (f"Sh{sh:g}" if match is None else f"Rep{float(row['Rep']):g}") + tag_suffix
        csv = profile_file(outdir, name, N, tag)
        windows = wd / f"phi.{name}.windows.txt"
        if (wd / f"phi.{name}.txt").exists():
            if float(row.get("resumes") or 0) > 0 and windows.exists():
                # a resumed run's phi.<scene>.txt averages only what it ran: the second half's
                # windows instead (the last window ends the run, the second half starts at half of it)
                last = max(s for s, _ in dumps.read_ave_time_vector(windows))
                y, phi = dumps.profile_from_windows(windows, after=last // 2)
            else:
                y, phi = dumps.profile_from_ave_time(wd / f"phi.{name}.txt")
            dumps.write_profile_csv(csv, y, phi, Sh=sh, a=1.0, y_floor=2.0, component=comp,
                                    label=f"{name}, Sh = {sh:.3g}" + (f", Re_p = {float(row['Rep']):g}"
                                                                     if match is not None else "")
                                    + label_extra)
        elif csv.exists():   # a checkout without the runs' work directories: the committed profile
            prof = plots.read_profile(csv)
            y, phi = np.asarray(prof.y), np.asarray(prof.phi)
        else:
            continue
        # the mean-height series, kept beside the profile so that the report can be rewritten from
        # a checkout without the runs' work directories
        kept = outdir / f"series_{name}_N{N}_{tag}.txt"
        if (wd / "series.txt").exists():
            kept.write_text((wd / "series.txt").read_text())
        slope, slope_err, series = (drift(kept, float(row["dt"])) if kept.exists()
                                    else (float("nan"), float("nan"), None))
        # the profile of every window (examples' phi.<scene>.windows.txt), kept the same way
        wkept = outdir / f"windows_{name}_N{N}_{tag}.txt"
        if (wd / f"phi.{name}.windows.txt").exists():
            wkept.write_text((wd / f"phi.{name}.windows.txt").read_text())
        key = sh if match is None else float(row["Rep"])
        res[key] = {"row": row, "y": y, "phi": phi, "csv": csv, "comp": comp, "slope": slope,
                    "slope_err": slope_err, "series": series, "Sh": sh,
                    "windows": wkept if wkept.exists() else None}
    return res


def _mean_height(row):
    """The mean height of the mobile spheres over the run's steady part (the series statistics)
    and its standard error, the larger of the block-average and pymbar estimates; (None, None)
    for a row without them."""
    y = finite_number(row.get("ycm"))
    errs = [e for e in (finite_number(row.get(k)) for k in ("ycm_err", "ycm_err_si")) if e is not None]
    return (y, max(errs)) if y is not None and errs else (None, None)


def _height(entry, beds=None):
    """h (interface of the time-averaged profile above the floor top y = 2 a), h/h0 and h0: the
    height of a bed at phi0 0.50 holding the run's drawn spheres where it has been measured
    (``beds``: common.read_beds), else the example's h0 of N spheres of the mean radius."""
    drawn = (beds or {}).get(bed_key(entry["row"]))
    h0 = float(entry["row"]["h0"]) if drawn is None else drawn
    h = sbm.interface_height(entry["y"], entry["phi"]) - 2.0
    return h, h / h0, h0


def _against_paper(entry):
    ph, eta = sbm.eta_from_profile(entry["y"] - 2.0, entry["phi"], entry["Sh"])
    if not len(ph):
        return "n/a", "n/a", ph, eta
    law = corr.chevremont_eta22 if entry["comp"] == 2 else corr.chevremont_eta33
    ref = law(ph, phim=PHIM)
    ok = (ph > 0.05) & (ph < PHIM) & (ref > 0)
    ratio = np.median(eta[ok] / ref[ok]) if np.any(ok) else float("nan")
    rng = f"{eta.min():.3g} … {eta.max():.3g} (phi {ph.min():.2f} … {ph.max():.2f})"
    return rng, f"{ratio:.2f}", ph, eta


def _shear_ratio(ph, eta, shear_rows, comp):
    """Median ratio of the resuspension eta_ii to the homogeneous-shear eta_ii of the same campaign,
    interpolated in log eta between the shear volume fractions (only inside their range;
    common.agreement over every phi): (median, (phi lo, phi hi)), or the reason there is none."""
    if not shear_rows or not len(ph):
        return "n/a"
    name = f"eta{comp}{comp}"
    sp = [float(r["phi"]) for r in shear_rows]
    se = [float(r[name]) for r in shear_rows]
    if sum(1 for v in se if v > 0) < 2:
        return "n/a (fewer than two shear points)"
    res = agreement(ph, eta, sp, se, rng=(0.0, np.inf))
    if res is None:
        return "n/a (no overlap in phi)"
    _, _, med, rng = res
    return med, rng


def _against_shear(ph, eta, shear_rows, comp, ratio=None):
    """_shear_ratio as the tables write it (``ratio``: its result, if the caller has it)."""
    ratio = _shear_ratio(ph, eta, shear_rows, comp) if ratio is None else ratio
    if isinstance(ratio, str):
        return ratio
    med, (lo, hi) = ratio
    return f"{med:.2f} (phi {lo:.2f} … {hi:.2f})"


def _bed_velocity(entry, h):
    """vx / U per 2 a slab from the floor top to the interface (gradient scene, from its dump)."""
    wd = Path(entry["row"]["workdir"])
    wd = wd if wd.is_absolute() else REPO / wd
    dump = wd / "resusp.gradient.dump"
    if not dump.exists():
        return "no dump"
    nb = max(1, int(h // 2.0))
    try:
        yc, v, n = dumps.velocity_profile(dump, axis=1, component=0, nbins=nb, lo=2.0,
                                          hi=2.0 + 2.0 * nb, types=[1], last_fraction=0.5)
    except ValueError as exc:
        return f"n/a ({exc})"
    return ", ".join(f"{yc[k] - 2.0:.0f} a: {v[k]:.3g}/{yc[k] - 2.0:.0f}" for k in range(nb)
                     if math.isfinite(v[k]))


def _steady(entry, h0):
    s, e = entry["slope"], entry["slope_err"]
    if entry["series"] is None:
        return "not recorded"
    if not math.isfinite(s):
        return "series too short to tell"
    # the drift of the mean height over the averaging window, relative to h0, per 10 strain units
    rel = 10.0 * s / h0
    verdict = "steady" if abs(s) <= 2.0 * e or abs(rel) < 0.01 else "drifting"
    return f"{rel * 100:+.1f} ± {10.0 * e / h0 * 100:.1f} % h0 per 10 strain ({verdict})"


def resusp_section(outdir, c, shear_campaign):
    figs = outdir / "validation"
    beds = read_beds(figs)
    lines = ["## Viscous resuspension", "",
             f"examples/in.resusp.gradient and in.resusp.vorticity: N = {c.resusp_N} mobile spheres on a "
             f"floor, box {c.lxz(c.resusp_N):.1f} a wide (h0 = 12.8 a as for N = 300 in 14 a), "
             f"k_n = 1e6 eta gdot a, strain {c.strain_of['gradient']:g} (gradient) and "
             f"{c.strain_of['vorticity']:g} (vorticity; where those have not run yet, the "
             f"{c.resusp_strain:g} of the earlier runs); phi(y) of compute lubrough/phi "
             "averaged over the second half; h is where that profile falls to 1e-3 (sbm.interface_"
             "height) above the floor top; h0 the height of a bed at phi0 0.50 holding the run's drawn "
             "spheres (section 'The resuspension beds'; the example's own h0 where a bed is not measured), "
             "A = (9/2) a Sh / h0 with it; eta_ii = (1/Sh) int_y^inf phi dy' with the top 6 a "
             "removed. Steady state: the slope of the mean height of the mobile spheres over the "
             "averaging window (a line fitted to 10 block means; 'steady' when it is within two "
             "standard errors of zero or below 1 % of h0 per 10 strain units). Steady profile: the "
             "phi(y) of the windows of the averaging half (one per strain unit), early half against "
             "late half, bin by bin (sbm.profile_steady: Welch t tests combined into a chi^2, "
             "'steady' for p >= 0.01), successive windows counted as correlated by g, the windows "
             "that make one independent sample: the larger of pymbar's statistical inefficiency of "
             "the detrended mean-height series of the averaging half (validate.window_inefficiency; "
             "where a run recorded that series) and its pooled inefficiency of the bins' detrended "
             "series over the windows (validate.bins_inefficiency); runs made before the windows "
             "were recorded say so.", "",
             "| N | strain | direction | Sh | A | Re_p | h0 | h | h/h0 | drift of the mean height | "
             "steady profile | eta_ii range (phi range) | / paper's eta_ii(phi) | / homogeneous shear (same N) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    heights, profiles = [], {2: [], 3: []}
    shear_checks = []
    bulk = []
    series_plots = []
    tables = []
    for name, comp in (("gradient", 2), ("vorticity", 3)):
        strain = c.strain_of[name]
        res = resusp_results(figs, name, c.resusp_N, strain, c.shields[name], comp)
        missing = tuple(sh for sh in c.shields[name] if sh not in res)
        if missing and strain != c.resusp_strain:     # longer runs that have not landed yet
            tables.append((name, comp, c.resusp_N, c.resusp_strain,
                           resusp_results(figs, name, c.resusp_N, c.resusp_strain, missing, comp),
                           f"N = {c.resusp_N}", True, name))
        tables.append((name, comp, c.resusp_N, strain, res, f"N = {c.resusp_N}", True, name))
    inertia = resusp_results(figs, "vorticity", c.inertia_N, c.inertia_strain, (), 3,
                             out=inertia_file(figs, c), match=lambda r: True)
    tables.append(("vorticity", 3, c.inertia_N, c.inertia_strain, inertia,
                   f"inertia, N = {c.inertia_N}", False, "vorticity"))
    # the vorticity scene at the paper-scale setting (cutoff 2, k~ 1e7), when it has run
    rp = resusp_paper_points(c)[0]
    setting = f"cutoff {rp['cutlub']:g}, k~ {rp['kappa']:g}"
    paper_strain = rp["strain"]
    at_paper = resusp_results(figs, "vorticity", rp["N"], paper_strain, (rp["Sh"],), 3,
                              out=resusp_paper_file(figs), tag_suffix=RESUSP_PAPER_TAG,
                              label_extra=", " + setting)
    if not at_paper and not c.quick:     # the longer run has not landed: the first one's row
        paper_strain = RESUSP_PAPER_FIRST_STRAIN
        at_paper = resusp_results(figs, "vorticity", rp["N"], paper_strain, (rp["Sh"],), 3,
                                  out=resusp_paper_file(figs), tag_suffix=RESUSP_PAPER_TAG,
                                  label_extra=", " + setting)
    tables.append(("vorticity", 3, rp["N"], paper_strain, at_paper,
                   f"N = {rp['N']}; {setting.replace(', ', '; ')}", True, f"vorticity ({setting})"))
    for name, comp, N, strain, res, source, main, shown in tables:
        for key, entry in sorted(res.items()):
            h, hh, h0 = _height(entry, beds)
            sh = entry["Sh"]
            A = float(sbm.acrivos(sh, 1.0, h0))
            rep = float(entry["row"].get("Rep", 3e-3) or 3e-3)
            rng, vs_paper, ph, eta = _against_paper(entry)
            vs = _against_shear(ph, eta, shear_campaign.get("yes"), comp) if main else "—"
            lines.append(f"| {N} | {strain:g} | {shown} | {sh:.3g} | {A:.3g} | {rep:g} | {h0:.2f} | "
                         f"{h:.2f} | {hh:.3f} | {_steady(entry, h0)} | {_profile_steady(entry)} | "
                         f"{rng} | {vs_paper} | {vs} |")
            heights.append((A, hh, rep, *_mean_height(entry["row"]),
                            f"{name} direction ({source})".replace(",", ";")))
            if name == "gradient":
                shear_checks.append((sh, N, _bed_velocity(entry, h)))
            yy, pp = entry["y"] - 2.0, entry["phi"]
            core = (yy >= 3.0) & (yy <= h - 6.0)
            if np.count_nonzero(core) >= 2:
                bulk.append(f"{name} Sh = {sh:.3g}, N = {N}, Re_p = {rep:g}: {pp[core].mean():.3f} "
                            f"({pp[core].min():.3f} … {pp[core].max():.3f}) over "
                            f"{yy[core].max() - yy[core].min():.1f} a")
            if main:
                profiles[comp].append(str(entry["csv"]))
            if entry["series"] is not None:
                series_plots.append((f"{name}, Sh = {sh:.3g}, Re_p = {rep:g}, N = {N}", entry["series"], h0))
    for sh, N, text in shear_checks:
        lines += ["", f"Is the gradient-direction bed sheared at gdot (Sh = {sh:g}, N = {N})? Mean vx of the "
                  "mobile spheres in slabs of 2 a above the floor top, over the second half of the dump "
                  "frames, against U = gdot (y - 2 a) at the slab centre: " + text + "."]
    if bulk:
        lines += ["", "Is there a gradient to analyse? phi between 3 a above the floor (below: layering at "
                  "the floor) and 6 a below the interface, mean (range): " + "; ".join(bulk) + ". A "
                  "steady suspension balance needs phi to fall with height wherever eta_ii(phi) is "
                  "monotonic; a flat bulk with a sharp top means the profile is still developing (or the "
                  "normal stress is not a function of phi alone there), even where the mean height has "
                  "stopped rising, and the eta_ii(phi) of such a profile is mostly its top and floor "
                  "layers."]
    lines += ["", "Reading the table: the resuspension scenes run with the settings of the reference "
              "implementation's resuspension example (lubrication cutoff 1 mean radius, k_n = 1e6 eta gdot "
              "a) unless the direction column names another, the homogeneous shear with the paper's "
              "(cutoff 2, k_n = 1e7); doc/performance.md "
              "measures what the cutoff and k_n change in eta_r at phi = 0.50 and 0.55, so the last column "
              "compares two settings as well as two scenes, except in the rows at cutoff 2, k~ 1e7 "
              "(part resusp-paper-setting), which compare one setting. The gradient-direction scene shears its bed "
              "only through the mean-field drag toward U = gdot y e_x: where the bed stays dense (phi "
              "near or above phi_m, h/h0 near 1) it is not sheared at gdot and the suspension balance, "
              "which assumes it is, does not apply there; the velocity profile of the bed is what to "
              "check next. The inertia rows keep A fixed and raise Re_p.", ""]
    htable = figs / "height.csv"
    htable.write_text("A,h_h0,Rep,ycm,ycm_err,source\n" + "".join(
        f"{A!r},{hh!r},{rep!r},{'' if y is None else repr(y)},{'' if e is None else repr(e)},{src}\n"
        for A, hh, rep, y, e, src in heights))
    lines.append("")
    try:
        plots.plot_height(htable, figs / "height.png",
                          inset_A=float(inertia_points(c)[0]["A"]) if inertia else None)
        lines += ["![h/h0 versus A, inset: versus Re_p at fixed A](validation/height.png)", ""]
    except Exception as exc:
        lines += [f"(height plot not made: {exc})", ""]
    allprof = profiles[2] + profiles[3]
    if allprof:
        try:
            plots.plot_profiles(allprof, figs / "profiles.png")
            lines += ["![phi profiles, raw and collapsed in y/(a Sh)](validation/profiles.png)", ""]
        except Exception as exc:
            lines += [f"(profile plot not made: {exc})", ""]
    shear_src = figs / f"shear_rolling_yes_N{c.N}.csv"
    for comp in (2, 3):
        if not profiles[comp]:
            continue
        try:
            plots.plot_resuspension_vs_shear(profiles[comp], figs / f"resusp_vs_shear_{comp}{comp}.png",
                                             shear=shear_src if shear_src.exists() else None,
                                             component=comp, phim=PHIM)
            lines += [f"![eta_{comp}{comp} from resuspension versus homogeneous shear]"
                      f"(validation/resusp_vs_shear_{comp}{comp}.png)", ""]
        except Exception as exc:
            lines += [f"(eta_{comp}{comp} plot not made: {exc})", ""]
    if series_plots:
        plt = plots._pyplot()
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        for label, data, h0 in series_plots:
            ax.plot(data[:, 0] / data[-1, 0] if data[-1, 0] else data[:, 0], 2.0 * (data[:, 1] - 2.0) / h0,
                    lw=0.8, label=label)
        ax.set_xlabel("time step / last step of the run (averaging: second half)")
        ax.set_ylabel(r"$2(\bar y - 2a)/h_0$")
        ax.legend(fontsize=6)
        fig.tight_layout()
        plots._save(fig, figs / "height_series.png")
        lines += ["![mean height of the mobile spheres during the runs](validation/height_series.png)", ""]
    return lines
