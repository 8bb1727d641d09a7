"""The friction sweep (part friction-sweep; issue 30, items 1 to 4): homogeneous shear at N = 1000
for the contact friction coefficients mu = 0.1, 0.2, 0.3, 0.5 and 0, from phi 0.35 to
0.995 phi_m(mu), three packings, at a rigid-rough stiffness (fewer than 1 % of the contacts with a
collapsed gap).

The points run examples/in.shear as the convention grid does (St 3e-2, in.shear's capped step,
4.5 strain units, pymbar's transient cut) at the package's default convention (c2_on): the
convention study found none that reproduces the paper, and issue 30 asks for the default then.
The mu = 0.5 points the grid has already run (same settings) are read from its table, not run
again.

Each mu runs in stages, each decided from the finished points (so the sweep resumes):
1. phi 0.35, 0.40, 0.45, 0.50, 0.53, 0.55 on the first packing;
2. phi = 0.95, 0.98, 0.995 x phi_m, phi_m the Maron-Pierce fit of stage 1's eta_r;
3. the rigid-rough search: a first-packing point with 1 % or more of its contacts collapsed runs
   again one step up the stiffness ladder (3e7, 1e8, 3e8, 1e9), until it is rigid-rough, the
   least dense such phi of a mu first (rigid_limit). A phi still collapsed at 1e9, or whose last
   step up was stiffness-bound (its collapsed fraction stays while eta_r grows as k~: it would
   stay collapsed at 1e9; stiffness_bound), lies beyond the rigid-rough phi_m: it and the denser
   phi stop, and the sweep bisects between it and the
   densest rigid-rough phi below it until that bracket is BRACKET wide, each new phi up its own
   ladder (while a midpoint climbs, a core that would wait runs the next midpoint below it,
   rigid_limit's "ahead"; near phi_m the Maron-Pierce phi_m of stage 1 can lie beyond where the contacts stay
   rigid: at mu 0.1 the first packing stays 62 % collapsed at phi 0.6225 and k~ 1e9);
4. the other two packings of every rigid-rough phi, starting at the first packing's rigid-rough
   k~ of each phi (alongside stage 3 of the other phi); a packing with 1 % or more collapsed
   there climbs the ladder on its own (not beyond a stiffness-bound step), so that every packing
   of a point ends at its own rigid-rough k~ (the regime's viscosities do not depend on k~; a
   point is rigid-rough when all its packings are).
The starting k~ of a point comes from phi/phi_m by the ladder the convention grid's rigid-rough
search measured at mu 0.5 (k~ 1e7 rigid at phi/phi_m 0.91, 3e7 at 0.95, 3e8 at 0.98), with the
paper's phi_m 0.58 in stage 1 (a lower bound of phi_m for mu <= 0.5: the stiffer choice).
"""

import concurrent.futures
import math
import threading

import numpy as np

from .. import correlations as corr
from .. import plots, sweep
from . import convention, packing
from .common import (CHECKPOINT, SEEDS, SERIES, STEADY, STRAIN, TRUNCATION, WINDOW, _fmt, _sci,
                     collapsed_fraction, phim_fit, read_ratios, row_solid_phi)

MUS = (0.1, 0.2, 0.3, 0.5)
#: frictionless: it jams densest, so its points near phi_m are the slowest; it runs in the same
#: batches as the others (cheapest first), after them within one stage and k~
MU_ZERO = 0.0
ALL_MUS = MUS + (MU_ZERO,)
PHIS_FIRST = (0.35, 0.40, 0.45, 0.50, 0.53, 0.55)
NEAR = (0.95, 0.98, 0.995)
LADDER = (1e7, 3e7, 1e8, 3e8, 1e9)
CONVENTION = "c2_on"
MAX_COLLAPSED = convention.RIGID_MAX_COLLAPSED
#: phi/phi_m at which eta_22 counts as distinguishable from zero: |mean| > 2 standard errors
NONZERO_SIGMAS = 2.0


def sweep_file(outdir):
    return outdir / "friction_sweep.csv"


def start_kappa(x):
    """The first k~ of a point at phi/phi_m = x (the grid's rigid-rough search at mu 0.5)."""
    return 1e7 if x < 0.93 else 3e7 if x < 0.96 else 1e8 if x < 0.975 else 3e8


def point(mu, phi, kappa, seed, quick=False):
    if quick:
        return {"phi": 0.45, "mu": mu, "N": 150, "strain": 0.06, "kappa": 1e7, "seed": seed,
                "Rep": convention.REP, **convention.CONVENTIONS[CONVENTION][0]}
    return {"phi": phi, "mu": mu, "N": 1000, "strain": STRAIN, "kappa": kappa, "seed": seed,
            "Rep": convention.REP, **convention.CONVENTIONS[CONVENTION][0]}


def collect(outdir):
    """{(mu, phi): {kappa: {seed: row}}} of the default convention at N = 1000 and St 3e-2: this
    sweep's table and the convention grid's mu 0.5 points."""
    rows = sweep.read_results(sweep_file(outdir)) + sweep.read_results(convention.grid_file(outdir))
    out = {}
    for r in rows:
        if (int(float(r["N"])) != 1000 or convention.convention_of(r) != CONVENTION
                or float(r["Rep"]) != convention.REP):
            continue
        key = (round(float(r["mu"]), 4), round(float(r["phi"]), 4))
        out.setdefault(key, {}).setdefault(float(r["kappa"]), {})[int(float(r["seed"]))] = r
    return out


def rigid_kappa(bykappa, seed=SEEDS[0]):
    """The smallest k~ whose run of packing ``seed`` is rigid-rough; None if none is (yet)."""
    ok = [k for k, seeds in sorted(bykappa.items()) if seed in seeds
          and collapsed_fraction(seeds[seed]) < MAX_COLLAPSED]
    return ok[0] if ok else None


def packing_kappa(bykappa, seed):
    """(k~, rigid) of one packing of a point: its smallest rigid-rough k~, else its stiffest run;
    None if that packing has not run."""
    ran = sorted(k for k, seeds in bykappa.items() if seed in seeds)
    if not ran:
        return None
    k = rigid_kappa(bykappa, seed)
    return (ran[-1], False) if k is None else (k, True)


def first_phim(found, mu):
    """phi_m of stage 1 (the first packing's eta_r over PHIS_FIRST at each phi's smallest k~ run),
    None until every stage-1 point has run."""
    eta = []
    for phi in PHIS_FIRST:
        bykappa = found.get((mu, phi), {})
        k = start_kappa(phi / convention.PHIM)
        row = bykappa.get(k, {}).get(SEEDS[0])
        if row is None:
            return None
        eta.append(float(row["etar"]))
    return phim_fit(PHIS_FIRST, eta)


#: the bracket of the rigid-rough limit is narrowed until it is this narrow (nominal phi)
BRACKET = 0.01
#: a packing's step up the ladder is stiffness-bound when over it the collapsed fraction f and
#: eta_r follow d ln f / d ln k~ > -STALL_FRACTION and d ln eta_r / d ln k~ > STALL_ETA
STALL_FRACTION = 0.1
STALL_ETA = 0.8


def last_step(runs):
    """(d ln f / d ln k~, d ln eta_r / d ln k~) over the last step up of one packing's runs
    ``runs`` {k~: row} (its two stiffest), f its fraction of collapsed contacts; each None where
    a value is not positive (no collapsed contact left), both None with fewer than two runs."""
    if len(runs) < 2:
        return None, None
    (k0, r0), (k1, r1) = sorted(runs.items())[-2:]
    dk = math.log(k1 / k0)
    f0, f1 = collapsed_fraction(r0), collapsed_fraction(r1)
    e0, e1 = float(r0["etar"]), float(r1["etar"])
    return (math.log(f1 / f0) / dk if f0 > 0.0 and f1 > 0.0 else None,
            math.log(e1 / e0) / dk if e0 > 0.0 and e1 > 0.0 else None)


def stiffness_bound(bykappa, seed=SEEDS[0]):
    """Whether the last step up the ladder of packing ``seed`` shows the contacts' stiffness
    carrying the stress: 1 % or more of its contacts still collapsed, a fraction that hardly falls
    (d ln f / d ln k~ > -STALL_FRACTION: less than 10 % over a 3x stiffer k~) and an eta_r that
    grows nearly as k~ does (d ln eta_r / d ln k~ > STALL_ETA). Such a phi does not reach
    rigid-rough higher up the ladder. In the rigid-rough regime the forces are set by the flow,
    so a stiffer contact deflects less and fewer gaps collapse (the fraction falls, eta_r
    settles); beyond the rigid-rough phi_m the packing is held by its contacts, whose forces grow
    with k~, so their deflection and the collapsed fraction stay whatever k~.

    The thresholds lie between what the sweep's ladders showed before the rule existed (the
    section's ladder table): every step of a packing that went on to rigid-rough had
    d ln f / d ln k~ <= -0.17 and d ln eta_r / d ln k~ <= 0.64; the steps of the four first
    packings that stayed 34 to 97 % collapsed up to 3e8 or 1e9 had -0.09 to -0.01 and 0.82 to
    0.99. A packing collapsed at 1e9 whose fraction still fell (mu 0.2, phi 0.5989: -0.38) is
    not stiffness-bound: it climbs the whole ladder as before."""
    runs = {k: s[seed] for k, s in bykappa.items() if seed in s}
    if not runs or collapsed_fraction(runs[max(runs)]) < MAX_COLLAPSED:
        return False
    fe, ee = last_step(runs)
    return fe is not None and ee is not None and fe > -STALL_FRACTION and ee > STALL_ETA


def rigid_limit(found, mu, phis):
    """Where the first packing of one mu stops being rigid-rough, from its runs at ``phis``:

    - "jammed": the least dense phi still collapsed (1 % or more) at the ladder's top, or whose
      last step up was stiffness-bound (it would stay collapsed at the top): the denser phi lie
      beyond the rigid-rough phi_m too, so they neither climb nor run other packings, and neither
      does it;
    - "climbing": the least dense phi not rigid-rough yet below the top: the denser ones wait
      for it (near phi_m most ladders end collapsed, and each rung above 1e8 costs 10-20 min);
    - "next": the midpoint of the bracket between the densest rigid-rough phi below "jammed" and
      "jammed", while it is wider than BRACKET and that midpoint has not run (None otherwise): the
      sweep narrows the rigid-rough limit by bisection, each new phi up its own ladder;
    - "below": the densest rigid-rough phi below "jammed" (None without both);
    - "ahead": while "climbing" lies inside that bracket, the midpoint between "below" and it,
      where it is wider than BRACKET and that midpoint has not run (None otherwise): the bisection's
      next phi should the climb end collapsed. next_batch offers it after every other point, so it
      only takes a core that would otherwise wait for the climb (one rung near phi_m costs
      10-45 min); should the climb end rigid-rough instead, the point is one more rigid-rough phi
      of that mu, not a wasted one."""
    rigid, jammed, climbing = [], [], []
    for phi in phis:
        bykappa = found.get((mu, phi), {})
        ran = [k for k, s in bykappa.items() if SEEDS[0] in s]
        if not ran:
            continue
        if rigid_kappa(bykappa) is not None:
            rigid.append(phi)
        elif max(ran) >= LADDER[-1] or stiffness_bound(bykappa):
            jammed.append(phi)
        else:
            climbing.append(phi)
    hi = min(jammed) if jammed else None
    below = [p for p in rigid if hi is not None and p < hi]
    out = {"jammed": hi, "climbing": min(climbing) if climbing else None, "next": None,
           "below": max(below) if below else None, "ahead": None}
    if not below:
        return out
    lo, c = max(below), out["climbing"]
    if hi - lo > BRACKET and not [p for p in climbing if lo < p < hi]:
        mid = round(0.5 * (lo + hi), 4)
        if mid not in phis:
            out["next"] = mid
    if c is not None and lo < c < hi and c - lo > BRACKET:
        mid = round(0.5 * (lo + c), 4)
        if mid not in phis:
            out["ahead"] = mid
    return out


def near_of(pm):
    return [] if pm is None else [round(f * pm, 4) for f in NEAR]


def phis_of(found, mu):
    """The phi of one mu: stage 1's and, once its phi_m is known, the ones near phi_m, and any other
    phi a first packing has run at (the convention grid's mu 0.5 points, whose other packings the
    sweep takes to their rigid-rough k~ too)."""
    pm = first_phim(found, mu)
    known = list(PHIS_FIRST) + near_of(pm)
    more = sorted(phi for (m, phi), runs in found.items()
                  if m == mu and phi not in known and any(SEEDS[0] in s for s in runs.values()))
    return known + more, pm


def next_batch(outdir, mus, quick=False):
    """The points to run next for the friction coefficients ``mus`` (in priority order), from
    the finished ones, the softest k~ first (the cheapest: more points land in a session that is
    cut; within one k~ the points closest to rigid-rough first, by the collapsed fraction of the
    packing's run one step down the ladder, or for a packing's first run that of the first
    packing at the same k~, then mu order); [] when the sweep of those mu is
    complete. Stages 3 and 4 run together: a phi whose rigid-rough k~ is known runs its other
    packings while the ladder of another phi climbs, so cheap packings do not wait behind the
    stiffest ladder points. A bisection's "ahead" point (rigid_limit) comes after all of them."""
    if quick:
        return [point(mus[0], 0.45, 1e7, SEEDS[0], quick=True)]
    found = collect(outdir)
    stage, ahead = {1: [], 2: [], 3: [], 4: []}, []
    for mu in mus:
        phis, pm = phis_of(found, mu)
        planned = set(PHIS_FIRST) | set(near_of(pm))
        limit = rigid_limit(found, mu, phis)
        for phi in phis:
            if limit["jammed"] is not None and phi >= limit["jammed"]:
                continue         # at or beyond a phi that stays collapsed at the ladder's top
            if limit["climbing"] is not None and phi > limit["climbing"]:
                continue         # waits for the less dense ladder below it
            bykappa = found.get((mu, phi), {})
            first = phi in PHIS_FIRST
            k0 = start_kappa(phi / (convention.PHIM if first else pm))
            seed1 = {k: s[SEEDS[0]] for k, s in bykappa.items() if SEEDS[0] in s}
            if phi not in planned:
                k0 = min(seed1)      # a phi the sweep did not plan (phis_of): its first packing's runs stand
            if k0 not in seed1:
                stage[1 if first else 2].append(point(mu, phi, k0, SEEDS[0]))
                continue
            rigid = rigid_kappa(bykappa)
            if rigid is None:
                top = max(seed1)
                up = [k for k in LADDER if k > top]
                if up:
                    stage[3].append(point(mu, phi, up[0], SEEDS[0]))
                continue
            for s in SEEDS[1:]:
                pk = packing_kappa(bykappa, s)
                if pk is None:
                    stage[4].append(point(mu, phi, rigid, s))
                elif not pk[1] and not stiffness_bound(bykappa, s):
                    # collapsed where the first packing was not: up its own ladder,
                    # not below the first packing's rigid-rough k~
                    up = [k for k in LADDER if k > pk[0] and k >= rigid]
                    if up:
                        stage[4].append(point(mu, phi, up[0], s))
        mid = limit["next"]
        if mid is not None and pm is not None:
            stage[3].append(point(mu, mid, start_kappa(mid / pm), SEEDS[0]))
        if limit["ahead"] is not None and pm is not None:
            ahead.append(point(mu, limit["ahead"], start_kappa(limit["ahead"] / pm), SEEDS[0]))

    def below(p):    # how far from rigid-rough the point is likely to be (0: no run to tell)
        runs = found.get((p["mu"], p["phi"]), {})
        down = [k for k in runs if k < p["kappa"] and p["seed"] in runs[k]]
        if down:
            return collapsed_fraction(runs[max(down)][p["seed"]])
        first = runs.get(p["kappa"], {}).get(SEEDS[0])
        return collapsed_fraction(first) if first is not None else 0.0

    if stage[1] or stage[2]:
        return sorted(stage[1] or stage[2], key=lambda p: (p["kappa"], below(p)))
    return sorted(stage[3] + stage[4], key=lambda p: (p["kappa"], below(p))) + ahead


def run_sweep(outdir, quick=False, jobs=1, runner="subprocess"):
    """Run the sweep to its end (or to a failed point) with ``jobs`` points at a time.

    Each worker takes, as soon as it is free, the first point of :func:`next_batch` that has not
    run and that no other worker is running; a worker with nothing to take waits until a running
    point ends (its result may open the next rung, packing or stage), and the sweep ends when no
    point runs and none is left. So a core never idles while a point is waiting, as it did when a
    whole batch had to end before the next one was decided (its last stiff point ran alone).
    A point runs once per call: a failed one is not taken again, and after a failure no new point
    starts (the running ones end). ``runner`` is run_points' runner (a callable in the tests)."""
    done = {r.get("key") for r in sweep.read_results(convention.grid_file(outdir), numeric=False)}
    running, stop = set(), []      # stop: a point failed (or the quick check's one point ran)
    cond = threading.Condition()

    def take():            # under cond: the next point to run, None when there is none (yet)
        for p in next_batch(outdir, ALL_MUS, quick):
            k = sweep.point_key(p)
            if k not in done and k not in running:
                return p, k
        return None

    def worker():
        while True:
            with cond:
                got = None if stop else take()
                while got is None and running and not stop:
                    cond.wait()
                    got = take()
                if got is None or stop:
                    return
                p, k = got
                running.add(k)
            ended = False
            try:
                res = sweep.run_points(sweep.SHEAR_INPUT, [p], sweep_file(outdir), outputs=sweep.SHEAR_OUTPUTS,
                                       series=SERIES, series_every=sweep.SHEAR_SERIES_EVERY,
                                       derive=sweep.shear_derive, steady=STEADY,
                                       checkpoint=0.02 if quick else CHECKPOINT, truncation=TRUNCATION,
                                       nprocs=1, jobs=1, runner=runner, progress=False,
                                       unkeyed=convention.UNKEYED)
                ended = res.ok and not quick
            finally:
                with cond:
                    running.discard(k)
                    done.add(k)
                    if not ended:
                        stop.append(k)
                    cond.notify_all()

    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, int(jobs))) as pool:
        for fut in [pool.submit(worker) for _ in range(max(1, int(jobs)))]:
            fut.result()         # a worker's exception (a SweepError) is raised here


# ------------------------------------------------------------------------------------------------
# analysis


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


def write_table(path, allstats, phims):
    cols = ["mu", "phi", "phi_nominal", "phim", "kappa", "etar", "etar_err", "eta11", "eta11_err", "eta22", "eta22_err",
            "eta33", "eta33_err", "sxxC", "sxxL", "syyC", "syyL", "szzC", "szzL"]
    lines = [",".join(cols)]
    for mu in sorted(allstats):
        if phims.get(mu) is None:
            continue
        for phi, (s, k, _, rows) in sorted(allstats[mu].items()):
            m = mean_parts(rows)
            vals = [mu, convention.phi_of(phi, s), phi, phims[mu], k] + [v for q in ("etar", "eta11", "eta22", "eta33")
                                              for v in s[q][:2]] + [m[q] for q in cols[-6:]]
            lines.append(",".join(repr(float(v)) for v in vals))
    path.write_text("\n".join(lines) + "\n")
    return len(lines) - 1


def reference_mu(curves):
    """The mu the others are compared with: 0.5 (the paper's), else the largest run."""
    return 0.5 if 0.5 in curves else (max(curves) if curves else None)


def decreasing(known):
    """Whether phi_m falls with mu over the sorted (mu, phi_m) pairs ``known``."""
    return all(b[1] < a[1] for a, b in zip(known, known[1:]))


def friction_section(outdir, allstats=None):
    """Report lines; ``allstats``: sweep_stats(outdir), if the caller has them."""
    allstats = sweep_stats(outdir) if allstats is None else allstats
    lines = ["## The friction sweep: normal viscosities for mu 0.1 ... 0.5", "",
             "Homogeneous shear (examples/in.shear, N = 1000, eps 1e-3, 4.5 strain units, St 3e-2, "
             "pymbar's transient cut) at the package's default convention (c2_on; no convention "
             "reproduces the paper, section below), per friction coefficient mu from phi 0.35 to "
             "0.995 phi_m(mu), each packing at its rigid-rough k~ (the smallest of the ladder 1e7, "
             "3e7, 1e8, 3e8, 1e9 with fewer than 1 % of its contacts collapsed; k~ lists the "
             "packings' values, 'rigid' says whether every packing reached one; a phi whose first "
             "packing stays collapsed at 1e9 (or climbs a stiffness-bound step: section 'The rigid-rough "
             "search') lies beyond the rigid-rough phi_m: the denser phi stop "
             "there and the sweep bisects between it and the densest rigid-rough phi, to 0.01), errors the spread "
             "of the packings (part friction-sweep, lubrough.campaigns.friction). 'phi' is in.shear's "
             "nominal phi, under which the points ran; 'solid phi' is the mean solid volume fraction "
             "of the point's packings (section 'The volume fraction of the shear packings'), the "
             "paper's phi, at which phi/phi_m, lambda_3 - fit and everything below are taken. "
             "phi_m(mu): Maron-Pierce fit of eta_r over the rigid-rough phi of that mu, each packing at "
             "its own solid phi. The mu 0.5 points at phi <= 0.55 are the convention grid's c2_on "
             "points.", ""]
    if not allstats:
        return lines + ["(no point has finished yet: tools/lubrough-validate --parts friction-sweep)", ""]
    phims = {mu: phim_of(st) for mu, st in allstats.items()}
    lines += ["| mu | phi | solid phi | phi/phi_m | k~ | rigid | packings | eta_r | eta_11 | eta_22 | eta_33 | "
              "lambda_1 | "
              "lambda_3 | lambda_3 - fit | collapsed | steady (strain) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    walls = 0.0
    for mu in sorted(allstats):
        pm = phims[mu]
        for phi, (s, _k, rigid, rows) in sorted(allstats[mu].items()):
            walls += s["wall_s"]
            xs = convention.phi_of(phi, s)
            x = "—" if pm is None else f"{xs / pm:.3f}"
            kk = ", ".join(_sci(k) for k in sorted({float(r["kappa"]) for r in rows}))
            lines.append(f"| {mu:g} | {phi:.4g} | {convention.solid_cell(s)} | {x} | {kk} | "
                         f"{'yes' if rigid else 'no'} | "
                         f"{s['n']} | "
                         f"{_fmt(*s['etar'][:2], 4)} | {_fmt(*s['eta11'][:2])} | {_fmt(*s['eta22'][:2])} | "
                         f"{_fmt(*s['eta33'][:2])} | {s['lambda1']:.3g} | {s['lambda3']:.3g} | "
                         f"{s['lambda3'] - float(corr.chevremont_lambda3(xs)):+.3f} | {s['collapsed']:.2g} | "
                         f"{s['steady']:.2f} |")
    lines += ["", f"Cost: {walls / 3600:.2f} h of wall time summed over the points shown (one core each).", ""]
    found = collect(outdir)
    lines += coverage_lines(outdir, allstats, phims, found)
    lines += ladder_lines(found, packing.read_ratios(outdir))
    lines += phim_lines(allstats, phims)
    lines += collapse_lines(allstats, phims)
    lines += vanish_lines(allstats, phims)
    lines += plot_lines(outdir, allstats, phims)
    return lines


#: what issue 30 asks of each mu: this many phi rigid-rough with every packing
MIN_RIGID_PHI = 7


def coverage_lines(outdir, allstats, phims, found=None):
    """Per mu: its rigid-rough phi with every packing, the bracket of the first packing's
    rigid-rough limit (rigid_limit) and what the sweep still has to run (next_batch of that mu
    alone); ``found``: collect(outdir), if the caller has it."""
    found = collect(outdir) if found is None else found
    rows, short = [], []
    for mu in sorted(allstats):
        st, pm = allstats[mu], phims[mu]
        full = sorted(p for p, e in st.items() if e[2] and e[0]["n"] == len(SEEDS))
        if len(full) < MIN_RIGID_PHI:
            short.append(f"{mu:g}")
        top = "—"
        if full:
            xs = solid_of(full[-1], st[full[-1]])
            top = f"{xs:.4f}" + ("" if pm is None else f" ({xs / pm:.3f})")
        phis, _pm = phis_of(found, mu)
        lim = rigid_limit(found, mu, phis)
        if lim["jammed"] is None:
            ran = [p for p in phis if any(SEEDS[0] in r for r in found.get((mu, p), {}).values())]
            bracket = ("no phi run yet" if not ran else
                       f"none found: rigid-rough or still climbing up to phi {max(ran):g}")
        else:
            lo = lim["below"]
            bracket = (f"below {lim['jammed']:g}" if lo is None else
                       f"{lo:g} to {lim['jammed']:g} ({lim['jammed'] - lo:.4f} wide)")
        todo = next_batch(outdir, (mu,))
        left = ("none: complete" if not todo else f"{len(todo)} point{'s' if len(todo) > 1 else ''}, first phi "
                f"{todo[0]['phi']:g} at k~ {_sci(todo[0]['kappa'])} (packing {todo[0]['seed']})")
        rows.append(f"| {mu:g} | {len(full)} | {top} | {bracket} | {left} |")
    verdict = (f"Every mu has at least {MIN_RIGID_PHI} rigid-rough phi with its {len(SEEDS)} packings."
               if not short else f"Fewer than {MIN_RIGID_PHI} rigid-rough phi with every packing: mu "
               + ", ".join(short) + ".")
    return (["### What the sweep covers", "",
             f"Issue 30 asks for at least {MIN_RIGID_PHI} phi per mu, rigid-rough with {len(SEEDS)} packings, up "
             "to 0.995 phi_m. Per mu: how many phi are rigid-rough with every packing, the densest of them "
             "(solid phi, and phi/phi_m), the bracket of nominal phi in which the first packing stops being "
             "rigid-rough (still collapsed at the ladder's top, or stiffness-bound; narrowed to "
             f"{BRACKET:g}), and what the sweep still runs "
             "(tools/lubrough-validate --parts friction-sweep resumes it). " + verdict, "",
             "| mu | rigid-rough phi, every packing | densest: solid phi (phi/phi_m) | "
             "rigid-rough limit, first packing | still to run |", "|---|---|---|---|---|"] + rows + [""])


def ladder_lines(found, ratios=None):
    """The rigid-rough search of every packing that climbed: its solid phi (``ratios``:
    packing.read_ratios), its collapsed fraction (and eta_r) at each k~ it ran, and how much the
    last step reduced the fraction."""
    ratios = ratios or {}
    climbed = []
    for (mu, phi), bykappa in sorted(found.items()):
        for seed in sorted({s for runs in bykappa.values() for s in runs}):
            ks = sorted(k for k in bykappa if seed in bykappa[k])
            if len(ks) >= 2:
                climbed.append((mu, phi, seed, {k: bykappa[k][seed] for k in ks}))
    if not climbed:
        return []
    cols = sorted({k for *_, runs in climbed for k in runs})
    rows = []
    for mu, phi, seed, runs in climbed:
        frac = {k: collapsed_fraction(r) for k, r in runs.items()}
        cells = [f"{frac[k]:.2g} ({float(runs[k]['etar']):.3g})" if k in runs else "—" for k in cols]
        fe, ee = last_step(runs)
        last = ("—" if fe is None else f"{fe:+.2f}") + ", " + ("—" if ee is None else f"{ee:+.2f}")
        if stiffness_bound({k: {seed: r} for k, r in runs.items()}, seed):
            last += " (stiffness-bound)"
        ratio = ratios.get((int(seed), 1000, 1))
        solid = "—" if ratio is None else f"{phi * ratio:.4f}"
        rows.append(f"| {mu:g} | {phi:.4g} | {seed} | {solid} | " + " | ".join(cells) + f" | {last} |")
    head = " | ".join(f"k~ {_sci(k)}" for k in cols)
    return (["### The rigid-rough search", "",
             "Each packing that ran at more than one k~: the fraction f of its contacts collapsed (eta_r in "
             "brackets) at each k~ it ran, and over its last step up d ln f / d ln k~ and "
             "d ln eta_r / d ln k~ (stiffness-bound: 1 % or more collapsed, the first above "
             f"-{STALL_FRACTION:g} and the second above {STALL_ETA:g}; such a packing climbs no further, "
             "and a first packing so is beyond the rigid-rough limit as one collapsed at 1e9 is); 'solid phi' "
             "is the packing's solid volume fraction at that phi (section 'The volume fraction of the "
             "shear packings'). Where a "
             "soft k~ is what lets the gaps collapse, the fraction falls with k~ and eta_r settles (the "
             "rigid-rough regime); where the fraction stays and eta_r grows with k~, the contacts' "
             "stiffness carries the stress: that phi does not flow without collapsed contacts at that "
             "mu (it lies beyond the rigid-rough phi_m), whatever k~.", "",
             f"| mu | phi | packing | solid phi | {head} | last step: f, eta_r |",
             "|---|---|---|---|" + "---|" * len(cols) + "---|"] + rows + [""])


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


def phim_lines(allstats, phims):
    rows = []
    for mu in sorted(allstats):
        d = densest_phim(allstats[mu])
        fitted = sum(1 for e in allstats[mu].values() if e[2])
        rows.append(f"| {mu:g} | {fitted} | {'—' if phims[mu] is None else f'{phims[mu]:.3f}'} | "
                    + ("— | — | —" if d is None else f"{d[0]:.4f} | {d[1]:.4g} | {d[2]:.3f}") + " |")
    known = sorted((mu, pm) for mu, pm in phims.items() if pm is not None)
    order = ""
    if len(known) >= 2:
        trend = "decreases" if decreasing(known) else "does not decrease monotonically"
        order = f" phi_m {trend} with mu over " + ", ".join(f"{mu:g}" for mu, _ in known) + "."
    anchor = corr.chevremont2019_phim(0.5)
    at05 = phims.get(0.5)
    cmp = ("" if at05 is None else f" At mu 0.5 ours is {at05:.3f} against the paper's {anchor:g} "
           f"({'within' if abs(at05 - anchor) <= 0.01 else 'beyond'} 0.01).")
    return (["### phi_m(mu) (the paper's inset)", "",
             "phi_m: the Maron-Pierce fit over the rigid-rough points; beside it the densest rigid-rough "
             "point (solid phi, eta_r) and the phi_m of the Maron-Pierce law through it alone.", "",
             "| mu | rigid-rough phi fitted | phi_m | densest rigid-rough phi | its eta_r | its phi_m |",
             "|---|---|---|---|---|---|"]
            + rows + ["", "The expression of Chevremont et al. 2019 that the paper's inset draws is not available "
               "here (lubrough.correlations.chevremont2019_phim holds the one value the 2021 paper states, "
               f"phi_m {anchor:g} at mu 0.5)." + cmp + order, ""])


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


def collapse_lines(allstats, phims):
    paper = {mu: st for mu, st in allstats.items() if mu in MUS}
    curves = _curves(paper, phims)
    ref = reference_mu(curves)
    if len(curves) < 2:
        return []
    # the same with each mu's phi_m from its densest rigid-rough point (densest_phim)
    dense = {mu: d[2] for mu, d in ((mu, densest_phim(st)) for mu, st in paper.items()) if d is not None}
    alt = _curves({mu: st for mu, st in paper.items() if mu in dense and phims.get(mu) is not None}, dense)
    cells = []
    for q in ("eta11", "eta22", "eta33"):
        a, b = collapse_rms(curves, ref, q, True), collapse_rms(curves, ref, q, False)
        c = collapse_rms(alt, ref, q, True) if ref in alt else None
        cells.append(f"| {q} | {'—' if a is None else f'{a:.3f}'} | {'—' if b is None else f'{b:.3f}'} | "
                     f"{'—' if c is None else f'{c:.3f}'} |")
    return (["### Does it collapse on phi/phi_m?", "",
             f"RMS over the other mu of ln(eta_ii(mu) / eta_ii(mu {ref:g})), the reference interpolated "
             "(linear in ln eta) at the same phi/phi_m, or at the same phi, over 0.6 < phi/phi_m < 0.95, "
             "rigid-rough points only, at their solid phi, over the paper's mu 0.1 ... 0.5 (the paper: a "
             "collapse on phi/phi_m, none on phi). The last column takes each mu's phi_m from its densest "
             "rigid-rough point instead (section above): the collapse depends on where phi_m is put.", "",
             "| component | at the same phi/phi_m | at the same phi | at the same phi/phi_m, phi_m of the "
             "densest point |",
             "|---|---|---|---|"] + cells + [""])


def vanish_lines(allstats, phims):
    rows = []
    for mu in sorted(allstats):
        st, pm = allstats[mu], phims[mu]
        cells = []
        for q in ("eta22", "eta33"):
            v = vanishing_phi(st, q)
            v = None if v is None else solid_of(v, st[v])
            cells.append("distinguishable at every phi run" if v is None else
                         f"solid phi {v:.3g}" + ("" if pm is None else f" (phi/phi_m {v / pm:.2f})"))
        lim = None if pm is None else contact_dominance_limit(st, pm)
        cells.append("every rigid-rough phi run" if lim is None else f"above phi/phi_m {lim:.2f}")
        rows.append(f"| {mu:g} | " + " | ".join(cells) + " |")
    return (["### Where eta_22 and eta_33 vanish, and where contacts dominate", "",
             "The largest phi up to which every mean, from the most dilute phi run, is within "
             f"{NONZERO_SIGMAS:g} standard errors of zero (the paper draws those points by their standard "
             "deviation), and the phi/phi_m above which "
             "the contact part exceeds the lubrication part in every normal component (rigid-rough points "
             "only, as in the figure table).", "",
             "| mu | eta_22 indistinguishable from 0 up to | eta_33 indistinguishable from 0 up to | "
             "contacts dominate |", "|---|---|---|---|"] + rows + [""])


def plot_lines(outdir, allstats, phims):
    table = outdir / "friction_means.csv"
    if write_table(table, allstats, phims) == 0:
        return []
    lines = []
    for fn, out, kw, what in ((plots.plot_viscosities, "friction_viscosities.png", {},
                               "eta_11, eta_22, eta_33 against phi/phi_m for every mu"),
                              (plots.plot_ratios, "friction_lambdas.png", {}, "lambda_1 and lambda_3 against phi"),
                              (plots.plot_split, "friction_split.png", {"reduced": True},
                               "contact and lubrication parts against phi/phi_m"),
                              (plots.plot_phim, "friction_phim.png", {}, "phi_m against mu")):
        try:
            fn(table, outdir / out, **kw)
            lines.append(f"![{what}](validation/{out})")
        except Exception as exc:  # noqa: BLE001 - a plot must not lose the tables
            lines.append(f"({what}: plot not made: {exc})")
    return lines + [""]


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
