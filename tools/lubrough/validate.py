"""The reduced validation campaign of the 2021 paper's study, run on this machine, and its report.

    tools/lubrough-validate [--out doc] [--quick] [--skip-resuspension]

1. Homogeneous simple shear (examples/in.shear, mu = 0.5, rolling lubrication on and off) at a few
   volume fractions: eta_r, eta_22, eta_33, lambda_3 against the paper's expressions for
   eta_22(phi), eta_33(phi), lambda_3(phi) (lubrough.correlations, phi_m = 0.58 for mu = 0.5).
2. Viscous resuspension in the gradient and vorticity directions (examples/in.resusp.*) at one
   Shields number each: the phi(y) profile, eta_22 and eta_33 from it by the suspension balance
   (lubrough.sbm.eta_from_profile), h/h0 and the Acrivos number.
3. Stress-controlled shear (examples/in.shear.stress, fix lubrough/shearstress) at the stresses the
   rate-controlled runs of part 1 measured (so the rate should come out 1), and a packing above
   phi_m under a small stress (the rate must vanish): eta_r both ways, phi_m from both.
4. The paper at its scale (lubrough.paper): homogeneous shear at the paper's settings, N = 1000
   (3 packings), 4000 and 10^4 (2 MPI ranks), rolling on and off, checkpointed points that resume
   where a cut left them, the extrapolation in 1/N (parts paper-shear-rolling-yes/-no); and the
   stress series of pair lubrough and Yade 2023.02a on the same packings side by side (part
   yade-crosscheck: installs Debian's yade, so it runs only when named in --parts).
5. One setting for every scene (part shear-resusp-setting): homogeneous shear at the resuspension
   scenes' interaction setting (cutoff 1, k~ 1e6), so that the headline compares the resuspension
   profiles with shear of the same suspension as well as with the paper-setting shear; and the
   other way round, the resuspension scenes at the paper-scale setting (cutoff 2, k~ 1e7, N = 400):
   the gradient scene in part gradient-forcing, the vorticity scene in part resusp-paper-setting.
6. Inertia and stiffness with several packings (part paper-shear-inertia): the N = 1000
   rolling-on points of part 4 at phi 0.45, 0.50, 0.55 again at St = Re_p = 1e-2 and 3e-2 and at
   k~ = 3e6, against the campaign's St 3e-3, k~ 1e7; St 1e-2 and 3e-2 also on 6 more packings,
   each run at both settings, so that their verdicts rest on 9 pairs.
Writes <out>/validation.md, the plots under <out>/validation/ and the raw tables (CSV) there;
the sweeps resume (a re-run skips finished points). Prints the time it took.
"""

import argparse
import math
import sys
import time
from pathlib import Path

import numpy as np

from . import correlations as corr
from . import dumps, paper, plots, sbm, sweep

REPO = Path(__file__).resolve().parents[2]
PHIM = 0.58   # the paper's jamming fraction for mu = 0.5


PARTS = ("shear-rolling-yes", "shear-rolling-no", "shear-stress", "resusp-gradient", "resusp-vorticity",
         "inertia", "paper-shear-rolling-yes", "paper-shear-rolling-no", "shear-resusp-setting",
         "yade-crosscheck", "gradient-forcing", "resusp-paper-setting", "paper-shear-inertia")
#: parts that run only when named (they install Debian's yade)
OPT_IN = ("yade-crosscheck",)


#: strain units of the vorticity scene (the gradient scene: --resusp-strain, 16)
VORTICITY_STRAIN = 32.0


class Campaign:
    """The sizes of one campaign (full or quick) and what each part runs."""

    def __init__(self, quick=False, N=1000, strain=2.0, strain_norolling=1.5, resusp_N=1000,
                 resusp_strain=16.0, shields=(0.5, 1.0), shields_gradient=(0.5,), jobs=1,
                 paper_sizes=paper.SIZES, paper_phis=paper.PHIS, paper_seeds=len(paper.SEEDS),
                 resusp_strain_vorticity=VORTICITY_STRAIN):
        self.quick = quick
        if quick:
            N, strain, strain_norolling = 150, 0.05, 0.05
            resusp_N, resusp_strain, shields, shields_gradient = 150, 0.02, (0.5,), (0.5,)
            resusp_strain_vorticity = 0.02
        self.N, self.strain, self.strain_norolling = int(N), float(strain), float(strain_norolling)
        self.phis = [0.45, 0.50] if quick else [0.40, 0.45, 0.50, 0.55]
        self.resusp_N, self.resusp_strain = int(resusp_N), float(resusp_strain)
        # the vorticity scene runs longer: its profile is still developing after 16 strain units
        # at N = 1000 (the steady-profile test decides)
        self.strain_of = {"gradient": self.resusp_strain, "vorticity": float(resusp_strain_vorticity)}
        self.shields = {"gradient": tuple(shields_gradient), "vorticity": tuple(shields)}
        # the inertia study: the vorticity scene at the Acrivos number of Sh = 0.5 and the
        # campaign's h0, Re_p raised from the viscous 3e-3 to 2e-2 and 5e-2 (small N: cheap)
        self.inertia_N = 150 if quick else 300
        self.inertia_strain = 0.02 if quick else 12.0
        self.inertia_rep = (3e-3, 2e-2) if quick else (3e-3, 2e-2, 5e-2)
        self.jobs = int(jobs)
        # the paper-scale campaign (lubrough.paper); quick: one tiny checkpointed point
        self.paper_sizes = (150,) if quick else tuple(int(n) for n in paper_sizes)
        self.paper_phis = (0.45,) if quick else tuple(float(p) for p in paper_phis)
        self.paper_seeds = paper.SEEDS[:1] if quick else paper.SEEDS[:int(paper_seeds)]
        self.paper_strain = 0.06 if quick else paper.STRAIN
        self.paper_checkpoint = 0.02 if quick else paper.CHECKPOINT

    @staticmethod
    def lxz(N):
        """Periodic box side of the resuspension scenes: the bed height h0 = 12.8 a of N = 300 in a
        14 a box, whatever N (so that a Shields number gives the same Acrivos number)."""
        return 14.0 * math.sqrt(N / 300.0)

    def strain_for(self, rolling):
        return self.strain if rolling == "yes" else self.strain_norolling


def shear_file(outdir, rolling):
    return outdir / f"shear_rolling_{rolling}.csv"


def run_shear(outdir, c, rolling):
    sweep.phi_sweep(c.phis, [0.5], c.N, c.strain_for(rolling), out=shear_file(outdir, rolling),
                    kappa=1e7, mode="series", extra={"rolling": rolling}, progress=False,
                    jobs=c.jobs, unkeyed=paper.SHEAR_UNKEYED)


#: the resuspension series: the mean height of the mobile spheres, for the steady-state check
RESUSP_SERIES = {"ycm": "xcm(mobile,y)", "ytop": "v_ytop"}
RESUSP_OUTPUTS = {"ytop_end": "v_ytop", "h0": "v_h0", "Sh_used": "v_Sh"}


def resusp_file(outdir, name, N, strain=16.0):
    """The results of a resuspension scene; runs of another strain than the first campaign's 16
    have their own file (the statistics columns of the series grew since the 16-strain rows were
    written)."""
    return outdir / (f"resusp_{name}_N{N}.csv" if float(strain) == 16.0 else
                     f"resusp_{name}_N{N}_s{float(strain):g}.csv")


def run_resusp(outdir, name, points, out, jobs):
    example = REPO / "examples" / f"in.resusp.{name}"
    sweep.run_points(example, points, out, outputs=RESUSP_OUTPUTS, series=RESUSP_SERIES,
                     series_every="${every}", files=(), progress=False, jobs=jobs)


#: the vorticity scene at the paper-scale shear's interaction setting (cutoff 2, k~ 1e7: part 3 of
#: the issue, one setting for every scene; the gradient scene's is in the forcing study), at N = 400
#: in the resuspension table's h0 (a stiffer spring: a smaller step; twice the range: more pairs)
#: (32 strain units, as the vorticity scene of the resuspension table: at 16 its mean height still
#: drifted; the 16-strain run stays in the results file and is shown until the longer one lands)
RESUSP_PAPER = dict(N=400, strain=32.0, Sh=0.5, cutlub=2.0, kappa=paper.KAPPA)
RESUSP_PAPER_FIRST_STRAIN = 16.0
RESUSP_PAPER_TAG = paper.setting_tag(RESUSP_PAPER["cutlub"], RESUSP_PAPER["kappa"])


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


def inertia_points(c):
    h0 = c.inertia_N * 4.0 / 3.0 * math.pi / (0.5 * c.lxz(c.inertia_N) ** 2)
    A = sbm.acrivos(0.5, 1.0, h0)
    return [{"A": round(A, 6), "Rep": rep, "N": c.inertia_N, "strain": c.inertia_strain,
             "kappa": 1e6, "Lxz": round(c.lxz(c.inertia_N), 6)} for rep in c.inertia_rep]


#: stress control: the rate and the stress of fix lubrough/shearstress, sampled during the averaging
STRESS_SERIES = {"rate": "f_ctl[3]", "sxy": "f_ctl[4]"}
STRESS_OUTPUTS = {"rate_window": "f_avg[1]", "sxy_window": "f_avg[2]", "strain_end": "v_strainnow",
                  "rate_end": "v_gdotnow"}
#: the packing above phi_m (mu = 0.5: phi_m ~ 0.58) and the small stress it gets
JAMMED = {"phi": 0.60, "sigma": 100.0, "rate0": 0.1, "tau": 0.05, "tmax": 1.5}


def stress_file(outdir):
    return outdir / "shear_stress.csv"


def stress_points(outdir, c):
    """At each phi of the rate-controlled campaign (rolling on, N = c.N): the particle shear stress
    it measured at gdot = 1, sigma = eta_r - 1, so that the rate should come out 1; then the jammed
    packing."""
    rows = [r for r in sweep.read_results(shear_file(outdir, "yes"), numeric=True)
            if int(r["N"]) == c.N and float(r["strain"]) == c.strain and float(r["mu"]) == 0.5]
    sig = {round(float(r["phi"]), 4): float(r["etar"]) - 1.0 for r in rows}
    phis = [0.45] if c.quick else [0.45, 0.50, 0.55]
    pts = []
    for phi in phis:
        # without a rate-controlled run at this phi: Maron-Pierce's eta_r - 1 at phi_m = PHIM
        sigma = sig.get(phi, float(corr.maron_pierce(phi, PHIM)) - 1.0)
        pts.append({"phi": phi, "sigma": round(sigma, 4), "N": c.N, "strain": c.strain, "tau": 0.1,
                    "rate0": 1.0, "tmax": 10.0 * c.strain})
    j = dict(JAMMED)
    if c.quick:
        j["tmax"] = 0.01
    # (a box of N = 150 at phi 0.60 is narrower than twice the neighbor cutoff)
    pts.append(dict(j, N=max(c.N, 300), strain=c.strain))
    return pts


#: examples/in.shear.stress's automatic step as its stored points ran it: without the cap of fix
#: lubrough/timestep bound (in.shear.stress's dtbound), which came after them
STRESS_UNKEYED = {"dtbound": 0.0}


def run_stress(outdir, c):
    sweep.run_points(REPO / "examples" / "in.shear.stress", stress_points(outdir, c), stress_file(outdir),
                     outputs=STRESS_OUTPUTS, series=STRESS_SERIES, series_every="100", files=(),
                     progress=False, jobs=c.jobs, unkeyed=STRESS_UNKEYED)


def run_part(outdir, c, part):
    if part == "shear-stress":
        run_stress(outdir, c)
    elif part.startswith("shear-rolling-"):
        run_shear(outdir, c, part.rsplit("-", 1)[1])
    elif part == "resusp-paper-setting":
        run_resusp(outdir, "vorticity", resusp_paper_points(c), resusp_paper_file(outdir), c.jobs)
    elif part.startswith("resusp-"):
        name = part.split("-", 1)[1]
        run_resusp(outdir, name, resusp_points(c, name),
                   resusp_file(outdir, name, c.resusp_N, c.strain_of[name]), c.jobs)
    elif part.startswith("paper-shear-rolling-"):
        paper.run(outdir, part.rsplit("-", 1)[1], c.paper_sizes, c.paper_phis, c.paper_seeds,
                  c.paper_strain, c.paper_checkpoint, c.jobs)
    elif part == "shear-resusp-setting":
        paper.run_resusp_setting(outdir, 150 if c.quick else 1000, c.paper_phis, c.paper_strain,
                                 c.paper_checkpoint, c.jobs)
    elif part == "paper-shear-inertia":
        paper.run_inertia(outdir, (0.45,) if c.quick else paper.INERTIA_PHIS, c.paper_seeds,
                          c.paper_strain, c.paper_checkpoint, N=150 if c.quick else 1000,
                          jobs=c.jobs, extra_seeds=() if c.quick else paper.INERTIA_EXTRA_SEEDS)
    elif part == "gradient-forcing":
        paper.run_forcing(outdir, c.quick)
    elif part == "yade-crosscheck":
        paper.run_yade(outdir, strain=0.002 if c.quick else paper.YADE_STRAIN,
                       N=300 if c.quick else 1000)
    elif part == "inertia":
        run_resusp(outdir, "vorticity", inertia_points(c), outdir / "inertia_vorticity.csv", c.jobs)
    else:
        raise ValueError(f"unknown part {part!r}; the parts are {', '.join(PARTS)}")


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
        if (wd / f"phi.{name}.txt").exists():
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


def _relativize(path):
    """Tables committed with the report name files relative to the repository."""
    text = Path(path).read_text()
    Path(path).write_text(text.replace(str(REPO) + "/", ""))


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
             "the same tables for the finite-size comparison.", "",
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


def _height(entry):
    """h (interface of the time-averaged profile above the floor top y = 2 a) and h/h0."""
    h0 = float(entry["row"]["h0"])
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


def _against_shear(ph, eta, shear_rows, comp):
    """Median ratio of the resuspension eta_ii to the homogeneous-shear eta_ii of the same campaign,
    interpolated in log eta between the shear volume fractions (only inside their range;
    paper.agreement over every phi)."""
    if not shear_rows or not len(ph):
        return "n/a"
    name = f"eta{comp}{comp}"
    sp = [float(r["phi"]) for r in shear_rows]
    se = [float(r[name]) for r in shear_rows]
    if sum(1 for v in se if v > 0) < 2:
        return "n/a (fewer than two shear points)"
    res = paper.agreement(ph, eta, sp, se, rng=(0.0, np.inf))
    if res is None:
        return "n/a (no overlap in phi)"
    _, _, med, (lo, hi) = res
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


def window_inefficiency(series, window_steps):
    """The statistical inefficiency of successive profile windows of ``window_steps`` time steps
    each, from the run's finely sampled mean-height series (rows: time step, mean height, ...;
    its second half, the averaging half): pymbar's statistical inefficiency of the height after a
    fitted line is removed (a drift is the mean-height test's business and would otherwise inflate
    the correlation time and hide itself), converted from samples to windows. The slowest
    fluctuation of a sedimented profile is its collective rise and fall, which the mean height
    follows. Since a window mean correlates less than the samples inside it, g_samples x spacing /
    window is a lower bound of the windows' inefficiency: the correction errs on the strict side.
    At least 1."""
    data = np.asarray(series, dtype=float)
    half = data[data.shape[0] // 2:]
    if half.shape[0] < 10:
        return 1.0
    t, h = half[:, 0], half[:, 1]
    resid = h - np.polyval(np.polyfit(t, h, 1), t)
    if not np.any(resid):
        return 1.0
    g = float(sweep._timeseries().statisticalInefficiency(resid))
    spacing = float(np.median(np.diff(t)))
    return max(1.0, g * spacing / float(window_steps))


def bins_inefficiency(windows):
    """The statistical inefficiency of successive profile windows from the windows themselves:
    ``windows`` (K windows x nbins, oldest first), each bin's series over the windows with a
    fitted line removed (a drift is what the profile test looks for) and scaled to unit variance
    (the test weighs every bin alike), pooled over the bins that vary by pymbar's
    statisticalInefficiencyMultiple (one correlation function averaged over the bins). It sees a
    correlation of single bins that the mean height does not carry (window_inefficiency). Short
    series bias the estimate low, so like the height's it errs on the strict side. At least 1."""
    w = np.asarray(windows, dtype=float)
    if w.shape[0] < 4:
        return 1.0
    t = np.arange(w.shape[0], dtype=float)
    resid = []
    for col in w.T:
        r = col - np.polyval(np.polyfit(t, col, 1), t)
        sd = float(np.std(r))
        if sd > 1e-12 * max(float(np.max(np.abs(col))), 1e-300):
            resid.append(r / sd)
    if not resid:
        return 1.0
    return max(1.0, float(sweep._timeseries().statisticalInefficiencyMultiple(resid)))


def _profile_steady(entry):
    """The steady-state test on the profile itself (sbm.profile_steady) over the windows of the
    second half of the run, the windows' correlation g the larger of the one the mean-height
    series shows, where the run recorded one (window_inefficiency), and the one the bins' own
    series over the windows show (bins_inefficiency)."""
    if entry.get("windows") is None:
        return "not recorded"
    blocks = dumps.read_ave_time_vector(entry["windows"])
    half = blocks[len(blocks) // 2:]
    if len(half) < 4:
        return f"too few windows ({len(half)})"
    profiles = np.array([b[:, 1] for _, b in half])
    g_bins = bins_inefficiency(profiles)
    g, gtext = g_bins, f"g {g_bins:.2f} windows from the bins (no height series)"
    if entry.get("series") is not None and len(blocks) >= 2:
        g_height = window_inefficiency(entry["series"], blocks[1][0] - blocks[0][0])
        g = max(g_height, g_bins)
        gtext = f"g {g:.2f} windows (height series {g_height:.2f}, bins {g_bins:.2f})"
    try:
        res = sbm.profile_steady(profiles, g=g)
    except ValueError as exc:
        return f"not testable ({exc})"
    verdict = "steady" if res["steady"] else "developing"
    where = ""
    if not res["steady"]:     # where it moves most: that bin's height above the floor top (y = 2 a)
        y = half[0][1][res["worst"], 0] - 2.0
        where = f"; largest change {res['worst_change']:+.3f} at {y:.1f} a above the floor"
    return (f"{verdict} (chi2 {res['chi2']:.1f} over {res['dof']} bins, p {res['p']:.2g}, "
            f"{len(half)} windows, {gtext}{where})")


def resusp_section(outdir, c, shear_campaign):
    figs = outdir / "validation"
    lines = ["## Viscous resuspension", "",
             f"examples/in.resusp.gradient and in.resusp.vorticity: N = {c.resusp_N} mobile spheres on a "
             f"floor, box {c.lxz(c.resusp_N):.1f} a wide (h0 = 12.8 a as for N = 300 in 14 a), "
             f"k_n = 1e6 eta gdot a, strain {c.strain_of['gradient']:g} (gradient) and "
             f"{c.strain_of['vorticity']:g} (vorticity; where those have not run yet, the "
             f"{c.resusp_strain:g} of the earlier runs); phi(y) of compute lubrough/phi "
             "averaged over the second half; h is where that profile falls to 1e-3 (sbm.interface_"
             "height) above the floor top; eta_ii = (1/Sh) int_y^inf phi dy' with the top 6 a "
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
                             out=figs / "inertia_vorticity.csv", match=lambda r: True)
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
            h, hh, h0 = _height(entry)
            sh = entry["Sh"]
            A = float(sbm.acrivos(sh, 1.0, h0))
            rep = float(entry["row"].get("Rep", 3e-3) or 3e-3)
            rng, vs_paper, ph, eta = _against_paper(entry)
            vs = _against_shear(ph, eta, shear_campaign.get("yes"), comp) if main else "—"
            lines.append(f"| {N} | {strain:g} | {shown} | {sh:.3g} | {A:.3g} | {rep:g} | {h0:.2f} | "
                         f"{h:.2f} | {hh:.3f} | {_steady(entry, h0)} | {_profile_steady(entry)} | "
                         f"{rng} | {vs_paper} | {vs} |")
            heights.append((A, hh, rep, f"{name} direction ({source})".replace(",", ";")))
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
    htable.write_text("A,h_h0,Rep,source\n" + "".join(f"{A!r},{hh!r},{rep!r},{src}\n"
                                                      for A, hh, rep, src in heights))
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


def stress_section(outdir, c):
    figs = outdir / "validation"
    rows = sweep.read_results(stress_file(figs), numeric=True)
    if not rows:
        return []
    rate_rows = {round(float(r["phi"]), 4): r for r in sweep.read_results(shear_file(figs, "yes"), numeric=True)
                 if int(r["N"]) == c.N and float(r["strain"]) == c.strain and float(r["mu"]) == 0.5}
    lines = ["## Stress-controlled shear", "",
             "examples/in.shear.stress (fix lubrough/shearstress, tau = 0.1, the settings of the "
             "homogeneous shear above): the particle shear stress is imposed, the rate measured; "
             "means over the series of the second half of the strain (MSER cut, block-averaged "
             "errors), eta_r = 1 + <sigma_xy>/<gdot>. Each stress is the one the rate-controlled run "
             f"(N = {c.N}, rolling on) measured at gdot = 1, so the rate should come out 1 and both "
             "eta_r agree.", "",
             "| phi | N | imposed sigma_xy | mean sigma_xy | mean rate | eta_r (stress control) | eta_r (rate control) | ratio | strain reached |",
             "|---|---|---|---|---|---|---|---|---|"]
    st_phi, st_eta = [], []
    jammed = []
    for r in sorted(rows, key=lambda r: float(r["phi"])):
        phi, n = float(r["phi"]), int(r["N"])
        rate, drate = float(r["rate"]), float(r.get("rate_err") or "nan")
        sxy, dsxy = float(r["sxy"]), float(r.get("sxy_err") or "nan")
        # (outputs read after the run carry the prefix window_ in the series mode)
        strain_end, rate_end = float(r["window_strain_end"]), float(r["window_rate_end"])
        reached = strain_end >= 0.999 * float(r["strain"])
        if not reached:
            stopped = rate_end < 1e-3 * abs(float(r["rate0"]))
            if stopped:
                jammed.append(r)
            lines.append(f"| {phi} | {n} | {float(r['sigma']):.4g} | {sxy:.4g} | rate at the end "
                         f"{rate_end:.2g} | {'jammed (the rate vanished)' if stopped else 'time limit'} "
                         f"| — | — | {strain_end:.3g} of {float(r['strain']):g} |")
            continue
        eta = 1.0 + sxy / rate
        deta = (eta - 1.0) * math.hypot(dsxy / sxy, drate / rate)
        st_phi.append(phi)
        st_eta.append(eta)
        rr = rate_rows.get(round(phi, 4))
        ref = f"{float(rr['etar']):.4g} ± {float(rr['etar_err']):.2g}" if rr else "—"
        ratio = f"{eta / float(rr['etar']):.3f}" if rr else "—"
        lines.append(f"| {phi} | {n} | {float(r['sigma']):.4g} | {sxy:.4g} ± {dsxy:.2g} | {rate:.4g} ± "
                     f"{drate:.2g} | {eta:.4g} ± {deta:.2g} | {ref} | {ratio} | {strain_end:.3g} |")
    fit_s = paper.phim_fit(st_phi, st_eta)
    rphi = sorted(rate_rows)
    fit_r = paper.phim_fit(rphi, [float(rate_rows[p]["etar"]) for p in rphi])
    lines.append("")
    txt = "phi_m from Maron-Pierce fits, eta_r = (1 - phi/phi_m)^-2: "
    txt += f"stress control {fit_s:.3f}" if fit_s else "stress control: too few points"
    txt += f", rate control {fit_r:.3f} (its phi = {', '.join(str(p) for p in rphi)})" if fit_r else ""
    for r in jammed:
        txt += (f". At phi = {float(r['phi'])} under sigma_xy = {float(r['sigma']):g} the rate fell from "
                f"{float(r['rate0']):g} to {float(r['window_rate_end']):.2g} within t = "
                f"{float(r['tmax']):g} (strain {float(r['window_strain_end']):.3g}): the packing is "
                f"jammed, phi_m < {float(r['phi'])}")
    lines += [txt + ".", ""]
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
             "that ran at the same time shared the machine's cores; this invocation "
             f"{elapsed / 60:.1f} min; a re-run skips finished points)"
             f"{' (quick mode: a smoke test, not physics)' if c.quick else ''}.",
             "", "Reference: the 2021 paper's new expressions (lubrough.correlations: `chevremont_eta22`, "
             f"`chevremont_eta33`, `chevremont_lambda3`) with phi_m = {PHIM} for mu = 0.5.", ""]
    shear_lines, campaign = shear_section(outdir, c)
    lines += shear_lines
    lines += stress_section(outdir, c)
    lines += paper.shear_section(figs)
    lines += paper.yade_section(figs)
    lines += paper.resusp_setting_section(figs)
    lines += paper.inertia_section(figs)
    if not skip_resuspension:
        lines += resusp_section(outdir, c, campaign)
        # the forcing section writes the profiles of its runs first: the headline takes the
        # largest of them
        forcing = paper.forcing_section(figs)
        profs = {comp: sorted(str(f) for f in figs.glob(f"profile_{name}_N{c.resusp_N}_Sh*.csv"))
                 for comp, name in ((2, "gradient"), (3, "vorticity"))}
        for fp in (paper.forcing_profile(figs), paper.forcing_profile(figs, paper_setting=True)):
            if fp.exists():      # the gradient scene with a sheared bed (both settings)
                profs[2].append(str(fp))
        rp = resusp_paper_points(c)[0]     # the vorticity scene at the paper-scale setting
        fp = profile_file(figs, "vorticity", rp["N"], f"Sh{rp['Sh']:g}{RESUSP_PAPER_TAG}")
        if fp.exists():
            profs[3].append(str(fp))
        lines += forcing
        lines += paper.headline_section(figs, profs)
    (outdir / "validation.md").write_text("\n".join(lines) + "\n")
    return outdir / "validation.md"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default=str(REPO / "doc"))
    ap.add_argument("--quick", action="store_true", help="tiny and short: checks the pipeline only")
    ap.add_argument("--skip-resuspension", action="store_true")
    ap.add_argument("--parts", default=",".join(p for p in PARTS if p not in OPT_IN),
                    help="comma-separated parts to run (default all but " + ", ".join(OPT_IN)
                    + "): " + ", ".join(PARTS))
    ap.add_argument("--paper-N", type=int, nargs="+", default=list(paper.SIZES),
                    help="sizes of the paper-scale shear (default 1000 4000 10000)")
    ap.add_argument("--paper-phi", type=float, nargs="+", default=list(paper.PHIS))
    ap.add_argument("--paper-seeds", type=int, default=len(paper.SEEDS),
                    help="independent packings at N = 1000 (1 to 3)")
    ap.add_argument("--no-run", action="store_true", help="only write the report from the tables")
    ap.add_argument("--no-report", action="store_true", help="only run (e.g. parts in parallel)")
    ap.add_argument("--jobs", type=int, default=1, help="points run at a time (subprocess runner)")
    ap.add_argument("--N", type=int, default=1000, help="spheres of the homogeneous shear")
    ap.add_argument("--strain", type=float, default=2.0, help="shear strain, rolling lubrication on")
    ap.add_argument("--strain-norolling", type=float, default=1.5, help="shear strain, rolling off")
    ap.add_argument("--resusp-N", type=int, default=1000)
    ap.add_argument("--resusp-strain", type=float, default=16.0)
    ap.add_argument("--resusp-strain-vorticity", type=float, default=VORTICITY_STRAIN,
                    help="strain of the vorticity scene (default %(default)s)")
    ap.add_argument("--shields", type=float, nargs="+", default=[0.5, 1.0],
                    help="Shields numbers of the vorticity scene")
    ap.add_argument("--shields-gradient", type=float, nargs="+", default=[0.5])
    args = ap.parse_args(argv)
    c = Campaign(args.quick, args.N, args.strain, args.strain_norolling, args.resusp_N,
                 args.resusp_strain, args.shields, args.shields_gradient, args.jobs,
                 args.paper_N, args.paper_phi, args.paper_seeds, args.resusp_strain_vorticity)
    outdir = Path(args.out)
    (outdir / "validation").mkdir(parents=True, exist_ok=True)
    parts = [p for p in args.parts.split(",") if p]
    for p in parts:
        if p not in PARTS:
            ap.error(f"unknown part {p!r}; the parts are {', '.join(PARTS)}")
    if args.skip_resuspension:
        parts = [p for p in parts if "shear" in p or p == "yade-crosscheck"]   # (not resusp-*, gradient-forcing)
    t0 = time.time()
    if not args.no_run:
        for p in parts:
            run_part(outdir / "validation", c, p)
            print(f"lubrough-validate: {p} done after {(time.time() - t0) / 60:.1f} min", flush=True)
    if not args.no_report:
        path = write_report(outdir, c, time.time() - t0, args.skip_resuspension)
        print(f"wrote {path} in {(time.time() - t0) / 60:.1f} min")


if __name__ == "__main__":
    sys.exit(main())
