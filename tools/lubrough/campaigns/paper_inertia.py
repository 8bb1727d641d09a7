"""Inertia and stiffness with several packings (part paper-shear-inertia): the N = 1000 rolling-on
points of the paper-scale shear again with St = Re_p or k~ changed, on the campaign's packings and
on more packings run at both settings, and the report section with its paired tests."""

import math
import re
from pathlib import Path

import numpy as np
from scipy.stats import t as student_t

from .. import sweep
from .common import (CHECKPOINT, REPO, SEEDS, SHEAR_UNKEYED, STEADY, STRAIN, _fmt, _sci, combine,
                     paper_file, points, run_shear_points)

#: the inertia and stiffness check of the paper-scale shear (issue 10 part 4 with several
#: packings): N = 1000, rolling on, the paper's setting with one of St = Re_p or k~ changed, the
#: campaign's 3 packings; (axis, value) or (axis, value, settings), the axis "St" (examples/in.shear's
#: Rep) or "k~" (kappa), the settings more variables of the example that the change names (BOUNDED:
#: the automatic step capped at 0.8 x 2.5 x the bound for 12 fully engaged springs, in.shear's
#: dtbound, which the campaign's points and the changes without it run without)
BOUNDED = {"dtbound": 2.5}
INERTIA_VARIATIONS = (("St", 1e-2), ("St", 3e-2), ("St", 1e-1), ("k~", 3e6), ("St", 3e-2, BOUNDED),
                      ("St", 1e-1, BOUNDED), ("St", 3e-1, BOUNDED))
INERTIA_PHIS = (0.45, 0.50, 0.55)
#: packings beyond the campaign's for every change: with 3 packings a
#: pass bounds its paired change only to 19-66 % (t(0.975, 2) = 4.3); these run both at the
#: campaign's setting (naming its Re_p, 3e-3, so that no default of examples/in.shear decides
#: it) and at each change, so that both sides of every pair are the same packing
INERTIA_EXTRA_SEEDS = (1201, 2333, 3571, 5003, 6151, 8089)
INERTIA_BASE_REP = SHEAR_UNKEYED["Rep"]


def _variation(v):
    """(axis, value, settings) of an entry of INERTIA_VARIATIONS."""
    return v[0], v[1], dict(v[2]) if len(v) > 2 else {}


def _setting(name):
    """How the report and the file names call a variable of in.shear that a change names."""
    return "bound" if name == "dtbound" else name


def _axis_label(axis, extra):
    """The axis of the report's summary: a change with settings of its own is an axis of its own,
    'St (bound 2.5)'."""
    return axis + "".join(f" ({_setting(k)} {val:g})"
                          for k, val in sorted(extra.items()))


def _row_name(label, value):
    """'St 0.03', 'St 0.03 (bound 2.5)'."""
    axis, _, rest = label.partition(" (")
    return f"{axis} {_sci(value)}" + (f" ({rest}" if rest else "")


def inertia_file(outdir, axis, value, extra=None):
    tag = f"rep{value:g}" if axis == "St" else f"kappa{_sci(value)}"
    tag += "".join(f"_{_setting(k)}{val:g}"
                   for k, val in sorted((extra or {}).items()))
    return Path(outdir) / f"paper_shear_{tag}_rolling_yes.csv"


def inertia_base_file(outdir):
    """The campaign's setting on the extra packings (INERTIA_EXTRA_SEEDS)."""
    return Path(outdir) / "paper_shear_inertia_base_rolling_yes.csv"


def inertia_points(axis, value, phis=INERTIA_PHIS, seeds=SEEDS, strain=STRAIN, N=1000, extra=None):
    change = {"Rep": value} if axis == "St" else {"kappa": value}
    change.update(extra or {})
    return [dict(p, **change) for p in points(N, "yes", phis, seeds, strain)]


def run_inertia(outdir, phis=INERTIA_PHIS, seeds=SEEDS, strain=STRAIN, checkpoint=CHECKPOINT,
                N=1000, jobs=1, variations=INERTIA_VARIATIONS, extra_seeds=INERTIA_EXTRA_SEEDS):
    """The paper-scale points of N = 1000, rolling on, with each change of ``variations`` (one
    rank each; checkpointed and resumable as the others); then, on the ``extra_seeds``, the
    campaign's setting (Re_p named) and each change again, packing by packing so that every
    finished packing adds a pair."""
    for v in variations:
        axis, value, extra = _variation(v)
        run_shear_points(inertia_points(axis, value, phis, seeds, strain, N, extra),
                         inertia_file(outdir, axis, value, extra), checkpoint, jobs=jobs)
    for seed in extra_seeds:
        run_shear_points(inertia_points("St", INERTIA_BASE_REP, phis, (seed,), strain, N),
                         inertia_base_file(outdir), checkpoint, jobs=jobs)
        for v in variations:
            axis, value, extra = _variation(v)
            run_shear_points(inertia_points(axis, value, phis, (seed,), strain, N, extra),
                             inertia_file(outdir, axis, value, extra), checkpoint, jobs=jobs)


def _paired_verdict(new, by_seed, zs):
    """Student's t test at 95 % of the per-packing relative changes of STEADY (rows ``new``, their
    base runs ``by_seed``): (all within, the 'mean +- error %' texts, the largest 95 % half-width,
    the mean relative changes); with one packing, the unpaired differences ``zs`` (in combined
    errors) within 2."""
    paired, ts, ses, means = [], [], [], []
    for name in STEADY:
        rel = np.array([float(r[name]) / float(by_seed[r["seed"]][name]) - 1.0 for r in new])
        se = rel.std(ddof=1) / math.sqrt(rel.size) if rel.size > 1 else float("nan")
        paired.append(f"{100 * rel.mean():+.1f}"
                      + (f" ± {100 * se:.1f} %" if math.isfinite(se) else " %"))
        m = abs(rel.mean())
        ts.append(m / se if se > 0 else (0.0 if m == 0 else float("inf")))
        ses.append(se)
        means.append(float(rel.mean()))
    if len(new) > 1:
        tcrit = student_t.ppf(0.975, len(new) - 1)
        return all(t <= tcrit for t in ts), paired, tcrit * max(ses), means
    return all(abs(z) <= 2.0 for z in zs), paired, float("nan"), means


def inertia_section(outdir):
    """Report lines: the same packings at the campaign's setting (St = Re_p = 3e-3, k~ 1e7) and with
    each change of INERTIA_VARIATIONS, per phi the mean over the packings of eta_r, eta_22, eta_33,
    their difference in combined standard errors, the paired relative change (Student's t test) and
    the cost of a unit of strain (steps per strain, 1/dt)."""
    runs = []
    for v in INERTIA_VARIATIONS:
        axis, value, extra = _variation(v)
        f = inertia_file(outdir, axis, value, extra)
        runs.append((_axis_label(axis, extra), value,
                     sweep.read_results(f, numeric=True) if f.exists() else []))
    runs = [r for r in runs if r[2]]
    if not runs:
        return []
    n = int(runs[0][2][0]["N"])
    base = [r for r in sweep.read_results(paper_file(outdir, "yes"), numeric=True)
            if int(r["N"]) == n]
    if inertia_base_file(outdir).exists():
        base += [r for r in sweep.read_results(inertia_base_file(outdir), numeric=True)
                 if int(r["N"]) == n]
    lines = ["", "## Inertia and stiffness with several packings: St = Re_p = 3e-3 and k~ 1e7 "
             "against " + ", ".join(_row_name(axis, value) for axis, value, _ in runs), "",
             f"The N = {n} rolling-on points above (the same packings) again with one setting "
             "changed, and more packings run at both settings (the "
             "campaign's Re_p named; paper_shear_inertia_base_rolling_yes.csv) "
             "(part paper-shear-inertia: the same packings, setting and statistics otherwise; "
             "the time step from fix lubrough/timestep 0.8 grows with St and falls with k~; "
             "capped at 0.8 x 2.5 x the bound for 12 fully engaged springs where the row says "
             "bound 2.5, uncapped elsewhere). "
             "'difference' is (changed - campaign) over the two standard errors (of the packings' "
             "means) combined; 'paired' the mean relative change of each packing's value and its "
             "standard error (the same packings in both, so the packing-to-packing spread cancels); "
             "'within' when the paired changes of all three pass Student's t test at 95 % (|mean| / "
             "error below t(0.975, packings - 1); with one packing: the difference within 2); "
             "'cost' the ratio of the steps per unit strain.", "",
             "| phi | setting | packings | eta_r (campaign) | eta_r | eta_22 (campaign) | eta_22 | "
             "eta_33 (campaign) | eta_33 | difference (eta_r, eta_22, eta_33) | within | "
             "paired (eta_r, eta_22, eta_33) | cost | within, the campaign's packings alone |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    verdicts, npack, stats = {}, {}, {}
    for phi in sorted({float(r["phi"]) for _, _, rows in runs for r in rows}):
        for axis, value, rows in runs:
            by_seed = {r["seed"]: r for r in base if math.isclose(float(r["phi"]), phi)}
            # only packings with both runs are compared (a change whose base run has not
            # finished yet waits for it)
            new = [r for r in rows if math.isclose(float(r["phi"]), phi) and r["seed"] in by_seed]
            if not new:
                continue
            old = [by_seed[r["seed"]] for r in new]
            cells, zs = [], []
            for name in STEADY:
                (m0, e0, _), (m1, e1, _) = combine(old, name), combine(new, name)
                zs.append((m1 - m0) / math.hypot(e0, e1))
                cells += [_fmt(m0, e0, 4), _fmt(m1, e1, 4)]
            within, paired, resolved, means = _paired_verdict(new, by_seed, zs)
            stats[(phi, axis, value)] = (means, resolved, len(new),
                                         {r["seed"]: float(r["dt"]) for r in new})
            # the same test on the campaign's packings alone, where more were run: what the
            # verdict was before them
            camp = [r for r in new if int(float(r["seed"])) in SEEDS]
            within_camp = (_paired_verdict(camp, by_seed, zs)[0]
                           if 1 < len(camp) < len(new) else None)
            cost = np.mean([float(r["dt"]) for r in old]) / np.mean([float(r["dt"]) for r in new])
            verdicts.setdefault((phi, axis), []).append((value, within, cost, resolved))
            npack[(axis, value)] = max(npack.get((axis, value), 0), len(new))
            lines.append(f"| {phi:.2f} | {_row_name(axis, value)} | {len(new)} | " + " | ".join(cells)
                         + f" | {', '.join(f'{z:+.1f}' for z in zs)} | {'yes' if within else 'no'} | "
                         f"{', '.join(paired)} | {cost:.2f} | "
                         + ("" if within_camp is None else ("yes" if within_camp else "no")) + " |")
    summary = []
    for (phi, axis), v in verdicts.items():
        v = sorted(v, key=lambda x: -x[2])    # the dearest first
        first_out = next((value for value, w, _, _ in v if not w), None)
        chain = []
        for value, w, cost, resolved in v:
            if not w:
                break
            chain.append((value, cost, resolved))
        # the cheapest first, then the dearer passing ones with their own resolution (a dearer
        # one may rest on more packings)
        best = ", then ".join(
            f"{_sci(value)} (cost {cost:.2f}" + (
                f", its changes resolved to ± {100 * resolved:.0f} %)" if math.isfinite(resolved)
                else ")") for value, cost, resolved in reversed(chain))
        summary.append(f"phi {phi:.2f}, {axis}: " + (best or "none")
                       + (f", not {_sci(first_out)}" if first_out is not None else ""))
    lines += ["", "The cheapest change whose viscosities pass (and every dearer one of the table on "
              "its axis, after it), with the 95 % half-width of its largest paired error: a pass "
              "says the change is smaller than that, not that it is zero: "
              + "; ".join(summary) + "."]
    counts = "; ".join(f"{_row_name(axis, value)}: {k}" for (axis, value), k in npack.items())
    text = (REPO / "examples" / "in.shear").read_text()
    ex = {name: float(re.search(rf"^variable\s+{name}\s+index\s+(\S+)", text, re.M).group(1))
          for name in ("Rep", "dtbound")}
    axis = _axis_label("St", {"dtbound": ex["dtbound"]} if ex["dtbound"] > 0 else {})
    at = {phi: w for (phi, a), v in verdicts.items() if a == axis
          for value, w, _, _ in v if math.isclose(value, ex["Rep"])}
    kv = {phi: w for (phi, a), v in verdicts.items() if a == "k~" for _, w, _, _ in v}
    kpass = [f"{phi:.2f}" for phi, w in sorted(kv.items()) if w]
    kfail = [f"{phi:.2f}" for phi, w in sorted(kv.items()) if not w]
    kline = ("k~ stays 1e7 in the examples: k~ 3e6 "
             + (f"fails at phi {', '.join(kfail)}" if kfail else "passes at every phi here")
             + (f" (passes at {', '.join(kpass)})" if kfail and kpass else "")
             + ", and its combination with the default's St is not measured")
    passes = ", ".join(f"{phi:.2f}" for phi, w in sorted(at.items()) if w) or "none"
    fails = ", ".join(f"{phi:.2f}" for phi, w in sorted(at.items()) if not w)
    phis = sorted({phi for phi, _ in verdicts})
    def holds(a, value):    # the row passes at every phi measured
        return all(w for phi in phis for val, w, _, _ in verdicts.get((phi, a), [])
                   if math.isclose(val, value)) and any((phi, a, value) in stats for phi in phis)
    # the cheaper St with the cap that hold too, and their resolution
    cheaper = sorted({val for (phi, a, val) in stats if a == axis and val > ex["Rep"]
                      and holds(a, val)})
    res = [stats[(phi, axis, val)][1] for val in cheaper for phi in phis if (phi, axis, val) in stats]
    cheaper_text = ""
    if cheaper:
        cheaper_text = (
            f" St {' and '.join(f'{v:g}' for v in cheaper)} with the cap pass too at this "
            f"resolution, cheaper still, but they lie {min(cheaper) / 5e-3:.0f} to "
            f"{max(cheaper) / 5e-3:.0f} times above the paper's criterion, where effects below "
            f"the resolution of {100 * min(res):.0f} to {100 * max(res):.0f} % are not excluded, so "
            f"they are not the default (`-var Rep {cheaper[0]:g}` is the measured choice within "
            "those bounds).")
    # the uncapped St whose rows fail where the capped twin holds: what the step did before the cap
    wrong = sorted({val for (phi, a, val) in stats if a == "St" and not holds(a, val)
                    and holds(axis, val)})
    wrong_text = ""
    for val in wrong:
        ch = [100 * m for phi in phis if (phi, "St", val) in stats
              for m in stats[(phi, "St", val)][0]]
        # the uncapped step over the capped one of the same packing: 0.8 E / (0.8 x 2.5 x B), so
        # the estimate E over the bound B is 2.5 times that ratio
        eb = [ex["dtbound"] * dt / stats[(phi, axis, val)][3][seed]
              for phi in phis if (phi, "St", val) in stats and (phi, axis, val) in stats
              for seed, dt in stats[(phi, "St", val)][3].items()
              if seed in stats[(phi, axis, val)][3]]
        npk = {phi: stats[(phi, "St", val)][2] for phi in phis if (phi, "St", val) in stats}
        short = [f"{phi:.2f} has {k}" for phi, k in npk.items() if k < max(npk.values())]
        wrong_text += (
            f" The rows without the cap at St {val:g} are what the automatic step did there before "
            "the cap: the estimate of a packing at rest counts the springs engaged there, the "
            "contacts the shear forms come later, and at large St the dashpots of the close pairs, "
            "soft over the long step, stand in for them less and less, so the step grew past what "
            f"the contacts allow (the estimate was {min(eb):.1f} to {max(eb):.1f} times the bound, "
            "from the steps of the same packings with and without the cap) and the viscosities "
            f"changed by {min(ch):+.0f} to {max(ch):+.0f} % without an error"
            + (f" (runs that lost atoms have no row: phi {', '.join(short)} packings)"
               if short else "") + ".")
    lines += ["", f"examples/in.shear runs at St = Re_p = {ex['Rep']:g} by default, its step "
              f"capped at 0.8 x {ex['dtbound']:g} x the bound for 12 fully engaged springs (fix "
              "lubrough/timestep bound, in.shear's dtbound): that setting's rows (St "
              f"{_sci(ex['Rep'])}, bound {ex['dtbound']:g}) pass at phi {passes}"
              + (f" and fail at {fails}" if fails else "") + ". It is the cheapest St of the "
              "range examined for the default (1e-3 ... 3e-2) whose rows pass." + cheaper_text
              + (f" With the cap, where the cheaper St stops holding lies beyond {max(cheaper):g}"
                 + (f"; without it, at {min(wrong):g} (below)." if wrong else ".")
                 if cheaper else "")
              + " The campaign's points (all the tables of this report) run at 3e-3 without the "
              "cap, which their runs pass to in.shear outside the points' keys "
              "(lubrough.paper.SHEAR_UNKEYED), and the resuspension examples keep 3e-3: the "
              "paper's criterion Re_p < 5e-3 comes from its finding that inertia enhances "
              "resuspension from Re_p ~ 5e-3 on, which this check of homogeneous shear does not "
              "cover." + wrong_text + " At St 0.3 the uncapped runs lost atoms (e.g. "
              "`examples/in.shear -var N 1000 -var phi 0.45 -var Rep 0.3 -var strain 4.5 "
              "-var dtbound 0`), so that setting has no rows. " + kline
              + f" (packings per setting: {counts}; 4.5 strain units each). The last column is the "
              "test on the campaign's packings alone where more were run: where it says no and "
              "the row yes, the spread of a few packings' paired changes understated their "
              "error.", ""]
    return lines
