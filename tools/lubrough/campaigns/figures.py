"""Every figure of the paper beside ours (issue 30, item 7): one row per figure with its claim in
one line, our plot, our number and agree / disagree by the issue's criteria (25 % on the
viscosities within 0.6 < phi/phi_m < 0.95, 0.01 on phi_m, 0.05 on lambda_3). The rows read the
tables of the other campaigns; a row whose runs have not been made says which are missing.

No convention reproduces the paper (section "Which convention reproduces the paper"), so the rows
use the package's default (c2_on) and say so, with the examples' paper convention beside it where
it has run.
"""

import csv
import math

import numpy as np

from .. import correlations as corr
from .. import sbm
from . import convention, friction, packing, predicted, resusp_large
from . import friction_stats as fstats
from .common import BED_PHI0, PHIM, WINDOW, collapsed_fraction, finite_number, phim_fit, read_ratios

TOL_VISC, TOL_PHIM, TOL_L3 = 0.25, 0.01, 0.05


def _phi(p):
    """A volume fraction as the table writes it: two decimals where that is exact (0.40), else
    four significant digits (0.5453), so that two nearby points never print alike."""
    two = f"{p:.2f}"
    return two if abs(float(two) - p) < 1e-9 else f"{p:.4g}"


def _in_window(phi, phim=PHIM):
    return WINDOW[0] < phi / phim < WINDOW[1]


def rigid_rough(row):
    """Whether a point is rigid-rough (the issue's setting): its "rigid" flag where the caller
    has one (friction_stats.means: every packing), else fewer than 1 % of its contacts collapsed."""
    if "rigid" in row:
        return bool(row["rigid"])
    return "ncontact" not in row or collapsed_fraction(row) < convention.RIGID_MAX_COLLAPSED


def viscosity_row(rows, label, phim=PHIM):
    """Largest |ours/paper - 1| of eta_22 and eta_33 over the window (the paper's fits at phi_m),
    over the rigid-rough points (one whose contacts collapse is not at the paper's setting). A row
    with "vs_paper" (convention.vs_paper: each packing over the fit at its own solid phi, at phi_m
    "vs_paper_phim", 0.58 where absent) gives its ratios where that phi_m is ``phim``."""
    dev, soft = [], sorted(p for p, r in rows.items() if _in_window(p, phim) and not rigid_rough(r))
    rows = {p: r for p, r in rows.items() if p not in soft}
    for phi, r in rows.items():
        if _in_window(phi, phim):
            vs = r.get("vs_paper") if r.get("vs_paper_phim", PHIM) == phim else None
            dev += [abs((vs[q][0] if vs else float(r[q]) / float(fit(phi, phim=phim))) - 1.0)
                    for q, fit in (("eta22", corr.chevremont_eta22), ("eta33", corr.chevremont_eta33))]
    if not dev:
        return None
    worst = max(dev)
    return (f"{label}: largest deviation {worst:.0%} over phi "
            f"{', '.join(_phi(p) for p in sorted(rows) if _in_window(p, phim))}"
            + (f" (not rigid-rough, left out: phi {', '.join(_phi(p) for p in soft)})" if soft else ""),
            "agree" if worst <= TOL_VISC else "disagree")


def ordering_row(rows, label):
    """eta_11 > eta_22 > eta_33 at every phi with 0.5 < phi/phi_m < 0.95 (closer to phi_m the paper
    has them approximately equal)."""
    use = {p: r for p, r in rows.items() if 0.5 < p / PHIM < WINDOW[1]}
    if not use:
        return None
    l1 = [float(r["eta11"]) / float(r["eta22"]) for r in use.values()]
    l3 = [float(r["eta33"]) / float(r["eta22"]) for r in use.values()]
    ok = min(l1) > 1.0 and max(l3) < 1.0
    return (f"{label}: eta_11/eta_22 {min(l1):.2f} to {max(l1):.2f}, eta_33/eta_22 {min(l3):.2f} to "
            f"{max(l3):.2f} over phi {', '.join(_phi(p) for p in sorted(use))}",
            "agree" if ok else "disagree")


def lambda3_row(rows, label):
    dev = {p: float(r["eta33"]) / float(r["eta22"]) - float(corr.chevremont_lambda3(p)) for p, r in rows.items()}
    if not dev:
        return None
    worst = max(dev.values(), key=abs)
    return (f"{label}: lambda_3 - fit from {min(dev.values()):+.3f} to {max(dev.values()):+.3f} over phi "
            f"{', '.join(_phi(p) for p in sorted(dev))}", "agree" if abs(worst) <= TOL_L3 else "disagree")


def phim_row(rows, label):
    """phi_m of Maron-Pierce over the rigid-rough points (as the friction sweep's phi_m)."""
    soft = sorted(p for p, r in rows.items() if not rigid_rough(r))
    ph = sorted(p for p in rows if p not in soft)
    fit = phim_fit(ph, [float(rows[p]["etar"]) for p in ph])
    if fit is None:
        return None
    return (f"{label}: phi_m {fit:.3f} (Maron-Pierce of eta_r over phi {_phi(ph[0])} ... {_phi(ph[-1])}"
            + (f"; not rigid-rough, left out: phi {', '.join(_phi(p) for p in soft)})" if soft else ")"),
            "agree" if abs(fit - PHIM) <= TOL_PHIM else "disagree")


def split_row(rows, label, phim=PHIM):
    """Signs of lambda_i^L (1: +, 2 and 3: -) and contacts above lubrication in every component,
    over the rigid-rough points (as viscosity_row; the others are named)."""
    soft = [f"{_phi(p)} ({collapsed_fraction(r):.0%})" for p, r in sorted(rows.items())
            if not rigid_rough(r) and "ncontact" in r]
    rows = {p: r for p, r in rows.items() if rigid_rough(r)}
    if not rows:
        return None
    signs, dominate = [], []
    for phi, r in sorted(rows.items()):
        s22 = float(r["syyC"]) + float(r["syyL"])
        lam = {k: float(r[k]) / s22 for k in ("sxxC", "sxxL", "syyC", "syyL", "szzC", "szzL")}
        signs.append(lam["sxxL"] > 0 and lam["syyL"] < 0 and lam["szzL"] < 0)
        dominate.append(all(abs(lam[c + "C"]) > abs(lam[c + "L"]) for c in ("sxx", "syy", "szz")))
    ph = sorted(rows)
    # each point where the signs differ with its fraction of contacts collapsed: below the 1 % of
    # rigid-rough, the regularised lubrication of a few collapsed gaps (compressive in every
    # direction) can outweigh the small lubrication part of the others
    wrong = [_phi(p) + (f" ({collapsed_fraction(rows[p]):.2%} collapsed)" if "ncontact" in rows[p] else "")
             for p, ok in zip(ph, signs) if not ok]
    return (f"{label}: contacts above lubrication in every normal component at "
            f"{sum(dominate)} of {len(ph)} phi ({_phi(ph[0])} ... {_phi(ph[-1])}, the lowest phi/phi_m "
            f"{ph[0] / phim:.2f}); signs +, -, - of lambda^L " +
            ("at every phi" if not wrong else f"except at phi {', '.join(wrong)}") +
            (f" (not rigid-rough, left out: phi {', '.join(soft)}, the mean fraction of contacts collapsed)"
             if soft else ""),
            "agree" if all(dominate) and not wrong else "disagree")


def friction_rows(fr, fn):
    """fn(rows, label, phim) per friction coefficient of the friction sweep."""
    return [fn(rows, f"mu {mu:g} (N 1000)", pm) for mu, (pm, rows) in sorted(fr.items())]


#: the verdict of a row for a friction coefficient outside the paper's range
NOT_JUDGED = "not judged (mu outside the paper's 0.1 ... 0.5)"


def extension(results):
    """Rows for the friction coefficients the paper did not run (mu 0): shown, not judged."""
    return [None if r is None else (r[0] + " [extension]", NOT_JUDGED) for r in results]


def split_by_paper_mu(fr):
    """({mu: ...} of the paper's friction coefficients (friction.MUS), {mu: ...} of the others)."""
    return ({mu: v for mu, v in fr.items() if mu in friction.MUS},
            {mu: v for mu, v in fr.items() if mu not in friction.MUS})


def collapse_row(summary):
    if summary is None:
        return None
    red, raw, ref, n, err = summary
    ok = red <= math.log(1.0 + TOL_VISC) and red < raw
    near = abs(red - math.log(1.0 + TOL_VISC)) <= 2.0 * err
    return (f"{n} mu, RMS of ln(eta_ii / eta_ii(mu {ref:g})) over 0.6 < phi/phi_m < 0.95: {red:.3f} ± {err:.3f} "
            f"(from the packings' errors) at the same phi/phi_m, {raw:.3f} at the same phi"
            + (f"; within 2 errors of the criterion {math.log(1.0 + TOL_VISC):.3f}: the verdict is not "
               "decided by these data" if near else ""), "agree" if ok else "disagree")


def phim_mu_row(fr):
    if len(fr) < 2:
        return None
    known = sorted((mu, pm) for mu, (pm, _) in fr.items())
    dec = fstats.decreasing(known)
    return ("phi_m(mu): " + ", ".join(f"{pm:.3f} at {mu:g}" for mu, pm in known)
            + (" (decreasing with mu)" if dec else " (not monotonic)"),
            "agree (decreasing; the 2019 curve is not available)" if dec else "disagree")


def lambda1_row(fr):
    """lambda_1 per mu at the phi the mu share with 0.6 < phi/phi_m < 0.95: does it depend on mu?"""
    if len(fr) < 2:
        return None
    shared = set.intersection(*[{p for p in rows if _in_window(p, pm)} for pm, rows in fr.values()])
    if not shared:
        return None
    lam = {mu: np.mean([rows[p]["eta11"] / rows[p]["eta22"] for p in shared]) for mu, (_, rows) in fr.items()}
    spread = max(lam.values()) - min(lam.values())
    # the paper: Zarraga's lambda_1 (lambda_1 / lambda_2 of their fit, as it quotes them) lies in
    # the range of its data; ours over every mu and phi of the window
    every = [r["eta11"] / r["eta22"] for pm, rows in fr.values() for p, r in rows.items() if _in_window(p, pm)]
    zarraga = corr.ZARRAGA_LAMBDA[1] / corr.ZARRAGA_LAMBDA[2]
    inside = min(every) <= zarraga <= max(every)
    return (f"mean lambda_1 over phi {', '.join(_phi(p) for p in sorted(shared))}: "
            + ", ".join(f"{v:.3f} at mu {mu:g}" for mu, v in sorted(lam.items()))
            + f" (spread {spread:.3f}); Zarraga's {zarraga:.3f} {'within' if inside else 'outside'} ours, "
            f"{min(every):.3f} to {max(every):.3f}", "agree" if spread > TOL_L3 else "disagree")


def profiles_row(done):
    """The steady-profile test of each finished N = 10^4 resuspension point."""
    if not done:
        return None
    steady = [r["profile"].startswith("steady") for r in done]
    return ("N 10^4: " + "; ".join(f"{r['scene']} Sh {r['Sh']:g} after {r['strain']:g} strain units: {r['profile']}"
                                   + (f" ({r['continuing']})" if r.get("continuing") else "") for r in done),
            "agree" if all(steady) else "disagree")


def profile_vs_shear_row(done):
    """eta_ii of the finished N = 10^4 profiles over the shear at the same setting (median ratio)."""
    ratios = [(r, r["shear_ratio"]) for r in done if r.get("shear_ratio") is not None]
    if not ratios:
        return None
    ok = all(abs(v - 1.0) <= TOL_VISC for _, v in ratios)
    return ("N 10^4, eta_ii from the profile / shear at the resuspension setting (N 1000): "
            + "; ".join(f"{r['scene']} (eta_{r['comp']}{r['comp']}) Sh {r['Sh']:g}: {r['vs_shear']}"
                        for r, _ in ratios), "agree" if ok else "disagree")


#: h/h0 of a vorticity-direction run against the Leighton & Acrivos model (a stand-in for the
#: Couette experiments, whose gravity lies along the vorticity): agree within this fraction
TOL_HEIGHT = 0.10


def _la_ratio(A, hh0):
    """h/h0 of a run over the Leighton & Acrivos model's at its A. The runs' h0 and A are those of
    a sediment at the bed's packing BED_PHI0, so the model holds that particle volume (phi0): its
    h is then the same whatever packing defines h0 (sbm.leighton_acrivos_height, tested)."""
    return hh0 / sbm.leighton_acrivos_height(A, phi0=BED_PHI0)[0]


def _la_verdict(ratios):
    if not ratios:
        return "— (no vorticity-direction run)"
    return "agree" if all(abs(r - 1.0) <= TOL_HEIGHT for r in ratios) else "disagree"


def large_height_row(done):
    """h/h0 of the finished N = 10^4 points, the vorticity ones against the Leighton & Acrivos model."""
    if not done:
        return None
    parts, ratios = [], []
    for r in done:
        text = f"h/h0 {r['hh0']:.3f} ({r['scene']}, Sh {r['Sh']:g}"
        if r["scene"] == "vorticity" and r.get("A"):
            ratios.append(_la_ratio(r["A"], r["hh0"]))
            text += f", A {r['A']:.3g}: {ratios[-1]:.3f} x the LA model"
        parts.append(text + ")")
    return "N 10^4: " + "; ".join(parts), _la_verdict(ratios)


#: the paper: inertia non-negligible from Re_p ~ 5e-3, its onset about 1e-2
INERTIA_ONSET_MAX = 1e-2
#: a raised Re_p changes the mean height when it differs by more than this many combined errors
INERTIA_SIGMAS = 2.0


def height_rows(outdir):
    """The row's results from the report's height.csv (N <= 1000), up to two (text, verdict):

    - h/h0 against A at Re_p 3e-3, each direction; the vorticity-direction runs (gravity along the
      vorticity, as in the Couette experiments) against the Leighton & Acrivos model
      (sbm.leighton_acrivos_height), which Acrivos, Mauri & Fan 1993 found in excellent agreement
      with their measurements. The measurements themselves are not available here, and the model's
      functions are [R, low confidence] (references.md §1.6).
    - the Re_p inset at one A, judged by the mean height of the spheres (ycm and its standard
      error): the smallest raised Re_p that lifts it by more than INERTIA_SIGMAS combined errors
      over the smallest Re_p's run, against the paper's onset (agree when at most INERTIA_ONSET_MAX).

    [] without the table."""
    path = outdir / "height.csv"
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        rows = [dict(r, A=float(r["A"]), h_h0=float(r["h_h0"]), Rep=float(r["Rep"]),
                     ycm=finite_number(r.get("ycm")), ycm_err=finite_number(r.get("ycm_err"))) for r in csv.DictReader(fh)]
    if not rows:
        return []
    viscous, ratios = [], []
    for r in rows:
        if r["Rep"] > 3e-3 or "inertia" in r["source"]:
            continue
        text = f"{r['h_h0']:.3f} at A {r['A']:.3g} ({r['source']}"
        if r["source"].startswith("vorticity"):
            ratios.append(_la_ratio(r["A"], r["h_h0"]))
            text += f"; {ratios[-1]:.3f} x the LA model"
        viscous.append(text + ")")
    out = [("h/h0 " + "; ".join(viscous), _la_verdict(ratios))] if viscous else []
    inertia = sorted((r for r in rows if "inertia" in r["source"]), key=lambda r: r["Rep"])
    if len(inertia) < 2:
        return out
    base = inertia[0]
    size = base["source"].split("; ")[-1].rstrip(")")
    change = ", ".join(f"{r['h_h0'] / base['h_h0'] - 1:+.1%}" for r in inertia[1:])
    text = (f"inset at A {base['A']:.3g}, Re_p " + ", ".join(f"{r['Rep']:g}" for r in inertia) + ": h/h0 "
            + ", ".join(f"{r['h_h0']:.3f}" for r in inertia) + f" ({change} against Re_p {base['Rep']:g}; {size})")
    if base["ycm"] is None or any(r["ycm"] is None for r in inertia[1:]):
        return out + [(text + "; no mean-height errors", "—")]
    lifts = []
    onset = None
    for r in inertia[1:]:
        z = (r["ycm"] - base["ycm"]) / math.hypot(r["ycm_err"], base["ycm_err"])
        lifts.append(f"{r['ycm'] / base['ycm'] - 1:+.1%} ({z:+.1f} sigma)")
        if onset is None and z > INERTIA_SIGMAS:
            onset = r["Rep"]
    text += "; mean height of the spheres " + ", ".join(lifts)
    text += (f": raised beyond {INERTIA_SIGMAS:g} sigma from Re_p {onset:g}" if onset is not None
             else f": no lift beyond {INERTIA_SIGMAS:g} sigma at any Re_p run")
    return out + [(text, "agree" if onset is not None and onset <= INERTIA_ONSET_MAX else "disagree")]


#: the paper's lowest volume fraction (its shear runs span 0.35 ... 0.995 phi_m)
PAPER_LOWEST_PHI = 0.35


def vanish_row(fr):
    """Where each mu's eta_22 and eta_33 become indistinguishable from zero (friction_stats.vanishing_phi).
    The paper shows them by their standard deviation at the dilute end of its range, whose lowest
    phi is PAPER_LOWEST_PHI: agree when some mean vanishes at or above that phi, disagree when
    every one is distinguishable from zero at every phi from it up."""
    if not fr:
        return None
    parts, vanished = [], False
    for mu, (pm, rows) in sorted(fr.items()):
        st = {p: ({q: (r[q], r.get(q + "_err", float("nan")), 0) for q in ("eta22", "eta33")},)
              for p, r in rows.items()}
        v = [fstats.vanishing_phi(st, q) for q in ("eta22", "eta33")]
        vanished = vanished or any(x is not None and x >= PAPER_LOWEST_PHI - 1e-9 for x in v)
        low = min(rows)
        parts.append(f"mu {mu:g}: " + ", ".join(
            f"{q} {f'nonzero at every phi run (from {_phi(low)}, phi/phi_m {low / pm:.2f})' if x is None else f'zero within 2 sigma up to phi {_phi(x)} (phi/phi_m {x / pm:.2f})'}"
            for q, x in zip(("eta_22", "eta_33"), v)))
    return "; ".join(parts), "agree" if vanished else "disagree"


class _Points(dict):
    """{phi: row} with ``solid``: whether phi is the solid volume fraction (else the nominal one)."""
    solid = True


def solid_points(pts, ratio):
    """{phi: row} of one packing's points {nominal phi: row} at their solid phi (``ratio``: the
    packing's solid/nominal ratio); at the nominal phi (``solid`` False) where it is None."""
    out = _Points(pts if ratio is None else packing.at_solid(pts, ratio))
    out.solid = ratio is not None or not pts
    return out


def _label(label, pts):
    return label if pts.solid else label + " (at its nominal phi: its packing is not measured)"


def figure_table(outdir, predicted_results=(), resusp10k=None, friction_stats=None):
    """The table's lines; ``resusp10k``: resusp_large.large_results(outdir), ``friction_stats``:
    fstats.sweep_stats(outdir), if the caller has them."""
    sets = packing.large_sets(outdir)
    large = solid_points(*sets["default"][1:])
    paper_large = solid_points(*sets["paper"][1:])
    ratios = read_ratios(outdir)
    grid = convention.collect(outdir)
    paper_means = {}
    for k, rows in grid.items():
        if k[0] == convention.PAPER and k[1] == convention.REP and k[2] == convention.KAPPA_GRID:
            s = convention.point_stats(rows, ratios)
            paper_means[convention.phi_of(k[3], s)] = dict(
                {q: s[q][0] for q in ("etar", "eta11", "eta22", "eta33")}, vs_paper=s["vs_paper"],
                rigid=all(collapsed_fraction(r) < convention.RIGID_MAX_COLLAPSED for r in rows))
    friction_stats = fstats.sweep_stats(outdir) if friction_stats is None else friction_stats
    # the paper varies mu from 0.1 to 0.5: its claims are judged there, mu 0 is shown beside them
    fr, ext = split_by_paper_mu(fstats.means(friction_stats))
    paper_stats = {mu: st for mu, st in friction_stats.items() if mu in friction.MUS}
    resusp10k = resusp_large.large_results(outdir) if resusp10k is None else resusp10k
    dlabel = _label("default c2_on, N 10^4", large)
    plabel = f"paper convention {convention.PAPER}, N 1000"
    missing = "not run"
    rows = []

    def add(fig, claim, plot, results, criterion, note=""):
        results = [r for r in results if r is not None]
        if not results:
            rows.append(f"| {fig} | {claim} | {plot} | {note or missing} | — | {criterion} |")
            return
        ours = "; ".join(r[0] for r in results) + (f"; {note}" if note else "")
        verdict = " / ".join(r[1] for r in results)
        rows.append(f"| {fig} | {claim} | {plot} | {ours} | {verdict} | {criterion} |")

    add("normal viscosities vs phi/phi_m", "eta_22, eta_33 follow the new expressions (fits) at mu 0.5",
        "validation/paper_viscosities_rolling_yes.png, validation/convention_ratios.png",
        [viscosity_row(large, dlabel), viscosity_row(paper_means, plabel)] + friction_rows(fr, viscosity_row)
        + extension(friction_rows(ext, viscosity_row))
        + [viscosity_row(paper_large, _label(f"{sets['paper'][0]}, N 10^4", paper_large))],
        "25 % in 0.6 < phi/phi_m < 0.95 (each mu at its own phi_m)",
        "" if fr else "other mu: the friction sweep has not run")
    add("normal viscosities vs phi/phi_m", "the normal viscosities of every mu collapse on phi/phi_m, not on phi",
        "validation/friction_viscosities.png", [collapse_row(fstats.collapse_summary(paper_stats))],
        "RMS of ln ratios <= ln 1.25 at the same phi/phi_m, and below the one at the same phi",
        "" if fr else "the friction sweep has not run")
    add("normal viscosities vs phi/phi_m", "eta_11 > eta_22 > eta_33 for phi/phi_m > 0.5",
        "validation/paper_viscosities_rolling_yes.png", [ordering_row(large, dlabel)],
        "ordering at every phi with 0.5 < phi/phi_m < 0.95")
    add("inset: phi_m(mu)", "phi_m = 0.58 at mu 0.5; phi_m(mu) follows Chevremont et al. 2019",
        "validation/friction_phim.png" if fr else "—",
        [phim_row(large, dlabel), phim_row(paper_means, plabel), phim_mu_row(fr)]
        + extension([(f"phi_m {pm:.3f} at mu {mu:g}", "") for mu, (pm, _) in sorted(ext.items())]),
        "0.01 on phi_m at mu 0.5",
        "the 2019 expression is not available here" + ("" if fr else "; other mu not run"))
    add("lambda_1 vs phi", "lambda_1 depends on mu", "validation/friction_lambdas.png", [lambda1_row(fr)],
        "spread of lambda_1 over mu > 0.05 (Zarraga's value: stated only)", "" if fr else "one mu so far (lambda_1 of mu 0.5 in the convention table)")
    add("lambda_3 vs phi", "lambda_3 = 2.1 (phi - 0.64) + 1, whatever mu",
        "validation/ratios_rolling_yes.png, validation/friction_lambdas.png",
        [lambda3_row(large, dlabel), lambda3_row(paper_means, plabel)]
        + [lambda3_row(rows, f"mu {mu:g} (N 1000)") for mu, (_, rows) in sorted(fr.items())]
        + extension([lambda3_row(rows, f"mu {mu:g} (N 1000)") for mu, (_, rows) in sorted(ext.items())]),
        "0.05 on lambda_3")
    add("contact / lubrication parts", "contacts dominate every normal stress down to phi/phi_m ~ 0.5; "
        "lambda_1^L > 0, lambda_2^L and lambda_3^L < 0", "validation/split_rolling_yes.png, validation/friction_split.png",
        [split_row(large, dlabel)] + friction_rows(fr, split_row) + extension(friction_rows(ext, split_row)),
        "signs and dominance at every phi")
    add("where eta_22, eta_33 vanish", "in the dilute end of the range (from phi 0.35) eta_22 and eta_33 drop to "
        "zero, at different phi (shown by their std)", "validation/friction_viscosities.png" if fr else "—",
        [vanish_row(fr)] + extension([vanish_row(ext)]),
        f"some mean within {fstats.NONZERO_SIGMAS:g} standard errors of zero at a phi >= {PAPER_LOWEST_PHI:g}",
        "" if fr else "the friction sweep has not run")
    add("profiles predicted from the fits", "integrating the balance with the fits gives the profiles",
        "validation/profiles_predicted_22.png, validation/profiles_predicted_33.png",
        [predicted.figure_row(list(predicted_results))],
        f"mean height of the spheres within {predicted.H_TOL:.0%}")
    done = [r for r in resusp10k if "hh0" in r]
    not_yet = (f"at the paper's N = 10^4: {len(done)} of {len(resusp10k)} points finished (part resusp-large"
               + "".join(f"; {r['scene']} Sh {r['Sh']:g} {r['state']}" for r in resusp10k if "hh0" not in r)
               + ")")
    add("phi profiles (both directions)", "steady profiles at N = 10^4 over Shields numbers",
        "validation/profiles.png", [profiles_row(done)], "the report's steady-profile test (p >= 0.01)", not_yet)
    add("eta_ii from profiles vs shear", "resuspension and shear agree very well",
        "validation/headline_22_resusp_setting.png, validation/headline_33_resusp_setting.png",
        [profile_vs_shear_row(done)], "25 %: median ratio to the shear at the same setting", not_yet)
    add("h/h0 vs A, Re_p inset", "viscous runs agree with experiments; inertia from Re_p ~ 5e-3",
        "validation/height.png", height_rows(outdir) + [large_height_row(done)],
        f"h/h0 of the vorticity-direction runs within {TOL_HEIGHT:.0%} of the Leighton-Acrivos model (a "
        "stand-in for the experiments: their points are not available here; the model's functions "
        f"recalled, not checked, references.md §1.6), at the runs' A and h0, those of a bed at phi0 {BED_PHI0:g}; "
        "inset: the smallest Re_p whose mean height exceeds the Re_p 3e-3 run's by more than "
        f"{INERTIA_SIGMAS:g} combined standard errors is at most {INERTIA_ONSET_MAX:g}", not_yet)
    return (["## The paper's figures beside ours", "",
             "One row per figure of the 2021 paper: its claim, our plot, our number and the verdict by the "
             "criterion given. No convention reproduces the paper (section 'Which convention reproduces "
             "the paper'), so the rows use the package's default (c2_on, the paper-scale shear at "
             f"N = 10^4, St 3e-3) and, where it has run, the examples' paper convention "
             f"({convention.PAPER}, N = 1000, 3 packings, and N = 10^4, St {convention.REP:g}). Every phi "
             "here is the solid volume fraction of the packings, as the paper's (section 'The volume "
             "fraction of the shear packings'; the campaigns ran in.shear with phidef nominal, whose phi sizes "
             "the box with the mean radius).", "",
             "| figure | the paper's claim | our plot | our number | verdict | criterion |",
             "|---|---|---|---|---|---|"] + rows + [""])
