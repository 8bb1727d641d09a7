"""doc/validation.md from the campaigns' tables: every campaign's section in order, and the paper's
headline (eta_22 and eta_33 from homogeneous shear and from resuspension), which compares
campaigns."""

from pathlib import Path

from .. import plots, sbm, sweep
from . import (convention, figures, forcing, friction_report, hardest, packing, paper_inertia, paper_shear, predicted,
               resusp, resusp_large, resusp_setting, shear, stress, yade, yade_authors)
from . import friction_stats as fstats
from .common import HEADLINE_TOL, PHIM, REPO, agreement


def _relativize(path):
    """Tables committed with the report name files relative to the repository (under the
    results file's lock: a campaign may be appending to it while the report runs)."""
    sweep.rewrite_results(path, lambda text: text.replace(str(REPO) + "/", ""))


def headline_section(outdir, profiles):
    """eta_22, eta_33 from the paper-scale homogeneous shear (of each rolling convention the N
    with the most phi, the largest of a tie) and from the resuspension profiles ({2: [csv, ...], 3: [...]}) on one plot each
    with the paper's fits, and whether the two methods agree within 25 % for 0.6 < phi/phi_m <
    0.95 (measured)."""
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
    if resusp_setting.resusp_setting_mean(figs).exists():
        means["resusp_setting"] = (resusp_setting.resusp_setting_mean(figs),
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


def write_report(outdir, c, elapsed, skip_resuspension=False):
    figs = outdir / "validation"
    for csvfile in figs.glob("*.csv"):
        _relativize(csvfile)
    point_time = 0.0
    for csvfile in figs.glob("*.csv"):
        if csvfile.name.startswith("shear_rolling_") and "_N" in csvfile.name:
            continue   # the report's own per-N extracts of the shear tables
        try:
            point_time += sum(float(r.get("wall_s") or 0.0) for r in sweep.read_results(csvfile))
        except Exception:
            pass
    lines = ["# Validation: the paper's normal viscosities, reproduced on a 2-core machine", "",
             "Generated by `tools/lubrough-validate` (this file, its tables and plots); the LAMMPS runs "
             f"of its tables took {point_time / 60:.1f} min of wall time summed over the points (points "
             "that ran at the same time shared the machine's cores; a point resumed after a cut counts "
             "the work its segments kept, and only its last segment where it was cut before "
             "2026-12-25, when that record began; this invocation "
             f"{elapsed / 60:.1f} min; a re-run skips finished points)"
             f"{' (quick mode: a smoke test, not physics)' if c.quick else ''}.",
             "", "Reference: the 2021 paper's new expressions (lubrough.correlations: `chevremont_eta22`, "
             f"`chevremont_eta33`, `chevremont_lambda3`) with phi_m = {PHIM} for mu = 0.5.", ""]
    at_table = len(lines)     # the figure table goes here once the sections have made their results
    predicted_results, resusp10k = [], None
    shear_lines, campaign = shear.shear_section(outdir, c)
    lines += shear_lines
    lines += stress.stress_section(outdir, c)
    lines += paper_shear.shear_section(figs)
    lines += convention.convention_section(figs)
    lines += hardest.hardest_section(figs)
    friction_stats = fstats.sweep_stats(figs)
    lines += friction_report.friction_section(figs, friction_stats)
    lines += packing.packing_section(figs)
    lines += yade_authors.authors_section(figs)
    lines += yade.yade_section(figs)
    lines += resusp_setting.resusp_setting_section(figs)
    lines += paper_inertia.inertia_section(figs)
    if not skip_resuspension:
        lines += resusp.resusp_section(outdir, c, campaign)
        # the forcing section writes the profiles of its runs first: the headline takes the
        # largest of them
        forcing_lines = forcing.forcing_section(figs)
        profs = {comp: sorted(str(f) for f in figs.glob(f"profile_{name}_N{c.resusp_N}_Sh*.csv"))
                 for comp, name in ((2, "gradient"), (3, "vorticity"))}
        for fp in (forcing.forcing_profile(figs), forcing.forcing_profile(figs, paper_setting=True)):
            if fp.exists():      # the gradient scene with a sheared bed (both settings)
                profs[2].append(str(fp))
        rp = resusp.resusp_paper_points(c)[0]     # the vorticity scene at the paper-scale setting
        fp = resusp.profile_file(figs, "vorticity", rp["N"], f"Sh{rp['Sh']:g}{resusp.RESUSP_PAPER_TAG}")
        if fp.exists():
            profs[3].append(str(fp))
        # the paper-scale resuspension points that have finished join the headline and the
        # predicted profiles
        resusp10k = resusp_large.large_results(figs)
        for r in resusp10k:
            if r.get("profile_file") is not None and Path(r["profile_file"]).exists():
                profs[r["comp"]].append(str(r["profile_file"]))
        lines += forcing_lines
        lines += headline_section(figs, profs)
        lines += resusp_large.large_section(figs, resusp10k)
        pred_lines, predicted_results = predicted.predicted_section(figs, profs)
        lines += pred_lines
    lines[at_table:at_table] = figures.figure_table(figs, predicted_results, resusp10k, friction_stats)
    (outdir / "validation.md").write_text("\n".join(lines) + "\n")
    return outdir / "validation.md"
