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
   phi stop, and the sweep bisects between it and the densest rigid-rough phi below it until
   that bracket is BRACKET wide, each new phi up its own ladder (while a midpoint climbs, a core
   that would wait runs the next midpoint below it, rigid_limit's "ahead"). Near phi_m the
   Maron-Pierce phi_m of stage 1 can lie beyond where the contacts stay rigid: at mu 0.1 the
   first packing stays 62 % collapsed at phi 0.6225 and k~ 1e9;
4. the other two packings of every rigid-rough phi, starting at the first packing's rigid-rough
   k~ of each phi (alongside stage 3 of the other phi); a packing with 1 % or more collapsed
   there climbs the ladder on its own (not beyond a stiffness-bound step), so that every packing
   of a point ends at its own rigid-rough k~ (the regime's viscosities do not depend on k~; a
   point is rigid-rough when all its packings are).
The starting k~ of a point comes from phi/phi_m by the ladder the convention grid's rigid-rough
search measured at mu 0.5 (k~ 1e7 rigid at phi/phi_m 0.91, 3e7 at 0.95, 3e8 at 0.98), with the
paper's phi_m 0.58 in stage 1 (a lower bound of phi_m for mu <= 0.5: the stiffer choice).

This module decides and runs the points; lubrough.campaigns.friction_stats analyses them and
lubrough.campaigns.friction_report writes their section of the report.
"""

import concurrent.futures
import math
import threading

from .. import sweep
from . import convention
from .common import (CHECKPOINT, SEEDS, SERIES, STEADY, STRAIN, TRUNCATION, collapsed_fraction, phim_fit)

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


def next_batch(outdir, mus, quick=False, found=None):
    """The points to run next for the friction coefficients ``mus`` (in priority order), from
    the finished ones, the softest k~ first (the cheapest: more points land in a session that is
    cut; within one k~ the points closest to rigid-rough first, by the collapsed fraction of the
    packing's run one step down the ladder, or for a packing's first run that of the first
    packing at the same k~, then mu order); [] when the sweep of those mu is
    complete. Stages 3 and 4 run together: a phi whose rigid-rough k~ is known runs its other
    packings while the ladder of another phi climbs, so cheap packings do not wait behind the
    stiffest ladder points. A bisection's "ahead" point (rigid_limit) comes after all of them.
    ``found``: collect(outdir), if the caller has it."""
    if quick:
        return [point(mus[0], 0.45, 1e7, SEEDS[0], quick=True)]
    found = collect(outdir) if found is None else found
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
