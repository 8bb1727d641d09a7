"""Profiles predicted from the paper's fits (issue 30, item 6): each resuspension profile of the
report against the steady profile that the suspension balance predicts with the 2021 paper's
eta_22(phi) (gradient scene) or eta_33(phi) (vorticity scene), phi_m 0.58, at the run's Shields
number and particle volume (lubrough.sbm.predict_profile). Nothing is fitted: the prediction has
no free parameter once Sh and the volume are those of the run."""

import numpy as np

from .. import correlations as corr
from .. import plots, sbm
from .common import PHIM

#: the criterion of the figure table: the predicted mean height of the spheres within this of the
#: run's (the mean height, not the interface: the paper notes that the steep interface is not
#: continuum-like, and the prediction's tail is far sharper than a run's)
H_TOL = 0.10
#: the bulk where phi is compared: below the run's interface less this many radii (as the
#: profile analysis drops the top 6 a)
DROP_TOP = 6.0
LAW = {2: "eta22", 3: "eta33"}


def _law(comp):
    return ((lambda p: corr.chevremont_eta22(p, phim=PHIM)) if comp == 2
            else (lambda p: corr.chevremont_eta33(p, phim=PHIM)))


def mean_height(y, phi):
    """The mean height of the spheres, int y phi dy / int phi dy."""
    return sbm.particle_volume(y, y * phi) / sbm.particle_volume(y, phi)


def compare(prof, comp):
    """(h run, h predicted, mean height run, predicted, RMS of phi_run - phi_predicted in the bulk,
    phi near the floor run and predicted) of one profile; heights above the floor top, h at sbm's
    interface threshold."""
    y = np.asarray(prof.y, float) - prof.y_floor
    phi = np.asarray(prof.phi, float)
    keep = y >= 0.0
    y, phi = y[keep], phi[keep]
    vol = sbm.particle_volume(y, phi)
    yp, pp = sbm.predict_profile(_law(comp), prof.Sh, vol, a=prof.a, npoints=2000)
    h_run, h_pred = sbm.interface_height(y, phi), sbm.interface_height(yp, pp)
    pred = np.interp(y, yp, pp, right=0.0)
    bulk = y <= h_run - DROP_TOP * prof.a
    rms = float(np.sqrt(np.mean((phi[bulk] - pred[bulk]) ** 2))) if bulk.any() else float("nan")
    low = y <= y.min() + 4.0 * prof.a      # the lowest 4 a above the floor top
    return (h_run, h_pred, mean_height(y, phi), mean_height(yp, pp), rms, float(phi[low].mean()),
            float(pred[low].mean()))


def predicted_section(figs, profiles):
    """``profiles``: {2: [gradient profile CSVs], 3: [vorticity profile CSVs]} (the headline's)."""
    lines = ["## Profiles predicted from the paper's fits", "",
             "Each resuspension profile of the report (the headline's: N = 1000 or less, and the "
             "paper's N = 10^4 where part resusp-large has run) against the suspension balance integrated with the paper's eta_22 (gradient "
             "scene) or eta_33 (vorticity scene), phi_m 0.58, at the run's Sh and particle volume "
             "(lubrough.sbm.predict_profile; no free parameter). h: the interface (phi 1e-3) above the "
             "floor top; y-bar: the mean height of the spheres (int y phi dy / int phi dy); RMS: of "
             f"phi_run - phi_predicted below the run's interface less {DROP_TOP:g} a; phi low: the mean "
             "over the lowest 4 a.", "",
             "| profile | Sh | h run | h predicted | y-bar run | y-bar predicted | predicted / run | RMS phi "
             "(bulk) | phi low run | phi low predicted |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    results, made = [], {}
    for comp in (2, 3):
        for path in profiles.get(comp, []):
            prof = plots.read_profile(path)
            try:
                h, hp, yb, ybp, rms, lo, lop = compare(prof, comp)
            except (ValueError, RuntimeError) as exc:
                lines.append(f"| {prof.label} | {prof.Sh:.3g} | — | no prediction: {exc} | | | | | | |")
                continue
            results.append((prof.label, comp, ybp / yb))
            made.setdefault(comp, []).append(path)
            lines.append(f"| {prof.label} | {prof.Sh:.3g} | {h:.1f} | {hp:.1f} | {yb:.2f} | {ybp:.2f} | "
                         f"{ybp / yb:.2f} | {rms:.3f} | {lo:.3f} | {lop:.3f} |")
    if not results:
        return lines + ["(no resuspension profile yet)", ""], []
    lines.append("")
    for comp, paths in made.items():
        out = f"profiles_predicted_{comp}{comp}.png"
        try:
            plots.plot_profiles(paths, figs / out, law=LAW[comp], phim=PHIM)
            lines += [f"![the {'gradient' if comp == 2 else 'vorticity'} profiles with the paper's "
                      f"eta_{comp}{comp} prediction (lines)](validation/{out})", ""]
        except Exception as exc:  # noqa: BLE001 - a plot must not lose the table
            lines += [f"(plot not made: {exc})", ""]
    return lines, results


def figure_row(results):
    """The figure table's row: predicted / run mean heights, agree within H_TOL."""
    if not results:
        return None
    ratios = [r for _, _, r in results]
    ok = sum(abs(r - 1.0) <= H_TOL for r in ratios)
    return (f"mean height predicted / run {min(ratios):.2f} to {max(ratios):.2f} over {len(ratios)} profiles, "
            f"{ok} within {H_TOL:.0%}", "agree" if ok == len(ratios) else "disagree")
