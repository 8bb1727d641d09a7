"""The friction sweep's analysis (issue 30, items 1 to 4), from its finished points
(lubrough.campaigns.friction): per mu and phi the statistics of the packings, each at its own
rigid-rough k~; phi_m(mu); the collapse of the normal viscosities on phi/phi_m; where eta_22 and
eta_33 vanish and where contacts stop dominating; and the means the figure table reads."""

import math

import numpy as np

from . import convention
from .common import WINDOW, phim_fit, read_ratios, row_solid_phi
from .friction import PHIS_FIRST, collect, packing_kappa

#: a mean counts as distinguishable from zero when |mean| > NONZERO_SIGMAS standard errors
NONZERO_SIGMAS = 2.0


def sweep_stats(outdir):
    """{mu: {phi: (point statistics over the packings, k~, rigid, rows)}}: each packing's run at
    its own rigid-rough k~ (packing_kappa; its stiffest run where none is), k~ the stiffest of
    those, rigid whether every packing is rigid-rough. phi is in.shear's nominal phi (the key the
    points ran under); the statistics' "phi_solid" is the point's solid volume fraction, the
    paper's phi, at which the analysis below places it (convention.phi_of)."""
    ratios = read_ratios(outdir)
    out = {}
    for (mu, phi), bykappa in collect(outdir).items():
        seeds = sorted({s for runs in bykappa.values() for s in runs})
        per = {s: packing_kappa(bykappa, s) for s in seeds}
        rows = [bykappa[k][s] for s, (k, _ok) in per.items()]
        for r in rows:
            r["phi_solid"] = row_solid_phi(r, ratios)
        rigid = all(ok for _k, ok in per.values())
        k = max(k for k, _ok in per.values())
        out.setdefault(mu, {})[phi] = (convention.point_stats(rows, ratios), k, rigid, rows)
    return out


def mean_parts(rows):
    return {q: float(np.mean([float(r[q]) for r in rows]))
            for q in ("sxxC", "sxxL", "syyC", "syyL", "szzC", "szzL")}


def solid_of(phi, entry):
    """The solid phi of one sweep_stats entry (its nominal ``phi`` where a packing is not measured)."""
    return convention.phi_of(phi, entry[0])


def phim_of(stats):
    """phi_m of one mu: the Maron-Pierce fit of eta_r over its rigid-rough points (a point whose
    contacts collapse flows as a softer suspension, so its eta_r would push phi_m up), each packing
    at its own solid phi (sweep_stats' rows; the nominal phi where a packing is not measured), since
    near phi_m a mean over packings of different solid phi is not eta_r at their mean phi; None
    with fewer rigid-rough phi than stage 1 has (a mu whose first stage is still running has no
    phi_m yet, as for the sweep's own first_phim)."""
    ph = sorted(p for p, (_s, _k, rigid, _rows) in stats.items() if rigid)
    if len(ph) < len(PHIS_FIRST):
        return None
    rows = [(p, r) for p in ph for r in stats[p][3]]
    return phim_fit([p if r.get("phi_solid") is None else r["phi_solid"] for p, r in rows],
                    [float(r["etar"]) for _p, r in rows])


def _collapse_logs(curves, ref_mu, name, reduced):
    """[(ln(eta_mu / eta_ref), its variance)] over the other mu, eta_ref interpolated (log-linear)
    at the same x = phi/phi_m (reduced) or phi, over the issue's window of phi/phi_m; the variance
    from the means' standard errors (curves' "<name>_err", 0 where absent), the reference's
    interpolated alike."""
    if ref_mu not in curves:
        return []
    xr, yr = curves[ref_mu][0 if reduced else 1], curves[ref_mu][2][name]
    er = curves[ref_mu][2].get(name + "_err", np.zeros_like(yr))
    pos = yr > 0
    rel_r = np.where(np.isfinite(er[pos]), er[pos], 0.0) / yr[pos]
    out = []
    for mu, (xs, ps, ys, pm) in curves.items():
        if mu == ref_mu:
            continue
        x = xs if reduced else ps
        es = ys.get(name + "_err", np.zeros_like(ys[name]))
        for xi, yi, ei, ri in zip(x, ys[name], es, xs):
            if WINDOW[0] < ri < WINDOW[1] and xr.min() <= xi <= xr.max() and yi > 0:
                rel = (ei if math.isfinite(ei) else 0.0) / yi
                out.append((math.log(yi) - float(np.interp(xi, xr[pos], np.log(yr[pos]))),
                            rel ** 2 + float(np.interp(xi, xr[pos], rel_r)) ** 2))
    return out


def collapse_rms(curves, ref_mu, name, reduced):
    """RMS over the other mu of ln(eta_mu / eta_ref) (_collapse_logs); None without overlap."""
    logs = [v for v, _ in _collapse_logs(curves, ref_mu, name, reduced)]
    return float(np.sqrt(np.mean(np.square(logs)))) if logs else None


def collapse_rms_err(curves, ref_mu, name, reduced):
    """The standard error of collapse_rms from the means' errors (first order: d RMS / d l_i =
    l_i / (n RMS)); None without overlap."""
    pairs = _collapse_logs(curves, ref_mu, name, reduced)
    rms = collapse_rms(curves, ref_mu, name, reduced)
    if not pairs or not rms:
        return None
    n = len(pairs)
    return float(math.sqrt(sum((v / (n * rms)) ** 2 * var for v, var in pairs)))


def vanishing_phi(stats, name):
    """The largest phi up to which, from the most dilute phi run, every mean of ``name`` is within
    NONZERO_SIGMAS standard errors of zero (None if the most dilute one is distinguishable from
    zero). The paper's claim is about the dilute end: a mean near phi_m whose packings scatter
    widely is not a vanishing one."""
    last = None
    for p in sorted(stats):
        m, e = stats[p][0][name][:2]
        if abs(m) > NONZERO_SIGMAS * (e if math.isfinite(e) else 0.0):
            break
        last = p
    return last


def contact_dominance_limit(stats, pm):
    """The largest phi/phi_m of a rigid-rough point at which lubrication is at least as large as
    contacts in some normal component (below it contacts no longer dominate every one); None if
    contacts dominate at every rigid-rough phi run. A point whose gaps collapse is left out, as in
    the figure table's split row: there the regularised lubrication of the collapsed gaps, not
    the rigid-rough contacts, carries the stress."""
    lost = []
    for phi, entry in stats.items():
        if not entry[2]:
            continue
        m = mean_parts(entry[3])
        if any(abs(m[c + "C"]) <= abs(m[c + "L"]) for c in ("sxx", "syy", "szz")):
            lost.append(solid_of(phi, entry) / pm)
    return max(lost) if lost else None


def reference_mu(curves):
    """The mu the others are compared with: 0.5 (the paper's), else the largest run."""
    return 0.5 if 0.5 in curves else (max(curves) if curves else None)


def decreasing(known):
    """Whether phi_m falls with mu over the sorted (mu, phi_m) pairs ``known``."""
    return all(b[1] < a[1] for a, b in zip(known, known[1:]))


def densest_phim(stats):
    """(solid phi, eta_r, phi_m) of one mu's densest rigid-rough point, phi_m the Maron-Pierce law
    through that point alone, phi / (1 - eta_r^-1/2): how far the fit over every rigid-rough phi
    (phim_of, weighted by the dilute points' number) is from the divergence the densest one
    implies; None without a rigid-rough point."""
    rigid = [p for p, e in stats.items() if e[2]]
    if not rigid:
        return None
    p = max(rigid)
    x, eta = solid_of(p, stats[p]), stats[p][0]["etar"][0]
    return (x, eta, x / (1.0 - eta ** -0.5)) if eta > 1.0 else None


def _curves(allstats, phims):
    """{mu: (phi/phi_m, phi, {eta_ii: means}, phi_m)} over the rigid-rough points of each mu, at their
    solid phi: the claim is the rigid-rough one (a point whose contacts collapse flows with its
    stiffness, by another law, and is not at the issue's setting)."""
    out = {}
    for mu, everything in allstats.items():
        pm = phims.get(mu)
        st = {p: e for p, e in everything.items() if e[2]}
        if pm is None or len(st) < 2:
            continue
        keys = sorted(st, key=lambda p: solid_of(p, st[p]))
        ph = np.array([solid_of(p, st[p]) for p in keys])
        ys = {q: np.array([st[p][0][q][0] for p in keys]) for q in ("eta11", "eta22", "eta33")}
        ys.update({q + "_err": np.array([st[p][0][q][1] for p in keys]) for q in ("eta11", "eta22", "eta33")})
        out[mu] = (ph / pm, ph, ys, pm)
    return out


def means(allstats):
    """{mu: (phi_m, {solid phi: {quantity: mean over the packings}})} of sweep_stats for the figure
    table (the rows of lubrough.campaigns.figures read the same names as a result row; the
    nominal phi is "phi_nominal")."""
    out = {}
    for mu, st in allstats.items():
        pm = phim_of(st)
        if pm is None:
            continue
        rows = {}
        for phi, (s, _k, rigid, raw) in st.items():
            r = {q: s[q][0] for q in ("etar", "eta11", "eta22", "eta33")}
            r["phi_nominal"], r["rigid"] = phi, rigid
            # each packing over the paper's fits at its own solid phi, phi_m this mu's
            r["vs_paper"], r["vs_paper_phim"] = convention.vs_fit(raw, [x.get("phi_solid") for x in raw], pm), pm
            r.update({q + "_err": s[q][1] for q in ("eta22", "eta33")})
            r.update(mean_parts(raw))
            r["ncollapsed"] = float(np.mean([float(x["ncollapsed"]) for x in raw]))
            r["ncontact"] = float(np.mean([float(x["ncontact"]) for x in raw]))
            rows[convention.phi_of(phi, s)] = r
        out[mu] = (pm, rows)
    return out


def collapse_summary(allstats):
    """(RMS at the same phi/phi_m, RMS at the same phi, reference mu, number of mu, standard error
    of the first) of eta_22 and eta_33 together, from sweep_stats; None with fewer than two mu.
    The error takes the two components' errors as fully correlated (eta_33 follows eta_22)."""
    phims = {mu: phim_of(st) for mu, st in allstats.items()}
    curves = _curves(allstats, phims)
    if len(curves) < 2:
        return None
    ref = reference_mu(curves)
    red = [collapse_rms(curves, ref, q, True) for q in ("eta22", "eta33")]
    raw = [collapse_rms(curves, ref, q, False) for q in ("eta22", "eta33")]
    if None in red or None in raw:
        return None
    both = float(np.sqrt(np.mean(np.square(red))))
    errs = [collapse_rms_err(curves, ref, q, True) or 0.0 for q in ("eta22", "eta33")]
    err = sum(r * e for r, e in zip(red, errs)) / (2.0 * both) if both > 0 else float("nan")
    return both, float(np.sqrt(np.mean(np.square(raw)))), ref, len(curves), err
