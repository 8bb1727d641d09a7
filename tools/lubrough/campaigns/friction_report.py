"""The friction sweep's section of doc/validation.md: the table of its points, what the sweep
covers and still runs, the rigid-rough search of every packing that climbed, phi_m(mu), the
collapse on phi/phi_m, where eta_22 and eta_33 vanish, and the plots (the sweep:
lubrough.campaigns.friction; the analysis: lubrough.campaigns.friction_stats)."""

from .. import correlations as corr
from .. import plots
from . import convention, packing
from .common import SEEDS, _fmt, _sci, collapsed_fraction
from .friction import (BRACKET, MUS, STALL_ETA, STALL_FRACTION, collect, last_step, next_batch, phis_of,
                       rigid_limit, stiffness_bound)
from .friction_stats import (NONZERO_SIGMAS, _curves, collapse_rms, contact_dominance_limit, decreasing,
                             densest_phim, mean_parts, phim_of, reference_mu, solid_of, sweep_stats,
                             vanishing_phi)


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
        todo = next_batch(outdir, (mu,), found=found)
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
