"""Gradient-direction resuspension (part gradient-forcing): which forcing shears the bed at the
imposed rate; the forcings compared, the chosen one at the resuspension part's box and at the
paper-scale shear's setting, and its report section (which writes the profiles the headline
reads)."""

import json
import re
from pathlib import Path

import numpy as np

from .. import correlations as corr
from .. import dumps, plots, sbm, sweep
from .common import KAPPA, PHIM, REPO, RESUSP_SERIES, Campaign, _profile_steady, setting_tag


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
#: the groups whose runs record the mean-height series (common.RESUSP_SERIES)
FORCING_SERIES_GROUPS = ("paper-long",)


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
                extra = dict(series=RESUSP_SERIES, series_every="${every}", files=())
            sweep.run_points(REPO / "examples" / "in.resusp.gradient", sel, forcing_file(outdir, group),
                             outputs=FORCING_OUTPUTS, runner="subprocess",
                             progress=False, **extra)


def bed_summary(workdir, h0):
    """h (interface above the floor top y = 2 a), the bulk phi (3 a above the floor to 3 a below
    the interface) and vx/U per slab of 2 a from the floor top to the interface (dump, second
    half of its frames)."""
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
        pr = plots.read_profile(prof)
        ph, eta = sbm.eta_from_profile(pr.y - 2.0, pr.phi, pr.Sh)
        if len(ph):
            ref = corr.chevremont_eta22(ph, phim=PHIM)
            ok = (ph > 0.05) & (ph < PHIM) & (ref > 0)
            lines += [f"eta_22 of {which} by the suspension balance: {eta.min():.3g} … {eta.max():.3g} "
                      f"over phi {ph.min():.2f} … {ph.max():.2f}; median ratio to the paper's eta_22(phi) "
                      f"{np.median(eta[ok] / ref[ok]):.2f}.", ""]
    return lines
