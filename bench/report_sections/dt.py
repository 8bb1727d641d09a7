"""doc/performance.md: the time step the physics allows and the estimate during the limit's run (bench/report.py)."""

import csv
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

from .common import REPO, f, read

import run as benchrun  # bench/run.py: the dt-limit table and the example settings


def section_dt_limit(suffix):
    """The measured stability limit of the time step per phi and packing (bench/run.py dt-limit)
    against the bound and the engaged-spring estimate, by two criteria."""
    table = benchrun.dt_limit_table("dt_limit" + suffix)
    machine, est = read("dt_estimate" + suffix)
    if not table:
        return []
    estm = {(float(r["phi"]), float(r["kappa"]), int(r["seed"])): float(r["engaged_fixed_point"])
            for r in est}
    seeds = sorted({seed for _, _, seed in table})
    nsph = sorted({r["N"] for v in table.values() for r in v["rows"].values()})
    lines = ["## The time step the physics allows", "",
             f"Machine and date of the estimates: {machine}. Sheared packings (bench/in.pack, "
             f"{len(seeds)} packings per phi (seeds {', '.join(map(str, seeds))}), N = "
             f"{', '.join(map(str, nsph))}, "
             "k_n = k~ eta gdot a, k_t/k_n = 0.5, mu 0.5, eps 1e-3, cutoff 2, St = Re_p = 3e-3, full "
             "model; k~ = 1e7 unless the column says otherwise) run 1 strain unit at time steps 2^(k/4) times the bound (rung k), each compared "
             "with the run at dt/2 (rung k-4; the ladder goes below rung 0 where that is needed). Two "
             "criteria: (A) the issue's: finite, and the mean sigma_xy and sigma_yy over the strain "
             "unit and their series over its first half within 1 % of the dt/2 run; (B) statistical: "
             "finite, the series over the first 0.1 strain within 1 % (there the two runs are still "
             "one trajectory, so the difference is the integration error) and the means over the "
             "strain unit within 3 combined block-average standard errors. Later the trajectories "
             "decorrelate: one contact event at a slightly different strain moves the series by a "
             "few percent, and at phi >= 0.55 the means of a run and its dt/2 run differ by several "
             "percent even at the smallest steps, so criterion A cannot be met there by any step; it "
             "measures chaos, not the step. The limit is the largest passing rung; the half rung "
             "above the first passing one (k + 1/2, against its dt/2 rung k - 7/2) resolves it to "
             "2^(1/8) = 1.09x (the true limit lies below the next rung tried). Estimates: the bound (12 fully "
             "engaged stiffest springs) and the estimate pair lubrough prints from the springs "
             "engaged at the start of the shear, at its fixed point dt = estimate(dt) (fix "
             "lubrough/timestep 1.0 reset no, this build), and how low it goes during the "
             "limit's run: its smallest value, refreshed every "
             f"{benchrun.DT_EVERY} steps at the run's step (fix lubrough/timestep ... every), over the "
             "fixed point at the start (both from the build that ran the ladder; the estimate grows "
             "with the step through the dashpots, and the run's step is above the fixed point, so "
             "the fall under shear is at least what the column shows), and the limit over the "
             "smallest refreshed value of this build's rerun of the limit's run (bench/run.py "
             "dt-track, below).", "",
             "| phi | k~ | seed | limit (A) | limit (B) | limit (B) / bound | first lost rung (dt) | A: deviation per rung k | B: early deviation, means in std. errors, per rung k | engaged estimate | smallest during the limit's run / at the start | limit (B) / estimate | limit (B) / smallest refreshed |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    # the smallest refreshed estimate of each limit run from dt-track (this build, at the limit's
    # step): the ladder's rows were written by builds whose constants differ, so their own
    # refreshed values are not comparable with each other (their ratio to the start value is)
    _, track = read("dt_track" + suffix)
    track_min = {(float(r["phi"]), float(r["kappa"]), int(r["seed"])): (float(r["limit"]),
                                                                     float(r["smallest"]))
                 for r in track}
    refreshed = {}
    ratios, ex_step, over_bound = {}, {}, {}
    for (phi, kappa, seed), v in table.items():
        rows = v["rows"]
        e = estm.get((phi, kappa, seed), float("nan"))
        dt_of = {k: r["dt"] for k, r in rows.items()}
        bound = next((r["estimate_bound"] for r in rows.values() if np.isfinite(r["estimate_bound"])),
                     float("nan"))
        la = f"{dt_of[v['limit']]:.3g} (rung {v['limit']})" if v["limit"] is not None else "none"
        lb = f"{dt_of[v['limit_stat']]:.3g} (rung {v['limit_stat']})" if v["limit_stat"] is not None else "none"
        lost = f"{v['lost']} ({dt_of[v['lost']]:.3g})" if v["lost"] is not None else "none yet"
        devs = ", ".join(f"{k}: {100 * d:.2g} %" for k, d in sorted(v["devs"].items()))
        stat = ", ".join(f"{k}: {100 * d:.2g} %, {z:.1f}" for k, (z, d) in sorted(v["stat"].items()))
        low = "n/a"
        if v["limit_stat"] is not None:
            lim = dt_of[v["limit_stat"]]
            ratio_b, ratio_e = f"{lim / bound:.2f}", f"{lim / e:.2f}"
            if np.isfinite(bound) and bound > 0.0:
                over_bound[(phi, kappa, seed)] = lim / bound
            if np.isfinite(e):
                ratios[(phi, kappa, seed)] = lim / e
                # examples/in.shear's step on this packing: the estimate's fraction, capped
                ex_step[(phi, kappa, seed)] = benchrun.DT_FACTOR * min(
                    e, benchrun.DT_BOUND * bound if benchrun.DT_BOUND > 0 else e) / lim
            r = rows[v["limit_stat"]]
            if np.isfinite(r["estimate_min"]) and np.isfinite(r["estimate_engaged"]):
                low = f"{r['estimate_min'] / r['estimate_engaged']:.2f}"
            tl, tmin = track_min.get((phi, kappa, seed), (float("nan"), float("nan")))
            if math.isclose(tl, lim, rel_tol=1e-9) and tmin > 0.0:
                refreshed[(phi, kappa, seed)] = lim / tmin
        else:
            ratio_b = ratio_e = "n/a"
        rr = refreshed.get((phi, kappa, seed))
        lines.append(f"| {phi} | {kappa:g} | {seed} | {la} | {lb} | {ratio_b} | {lost} | {devs or 'n/a'} | "
                     f"{stat or 'n/a'} | {e:.3g} | {low} | {ratio_e} | {'n/a' if rr is None else f'{rr:.2f}'} |")
    if ratios:
        lo, hi = min(ratios.values()), max(ratios.values())
        phis = sorted({(phi, kappa) for phi, kappa, _ in ratios})
        per_phi = {pk: min(r for (p, k, _), r in ratios.items() if (p, k) == pk) for pk in phis}
        tracks = lo >= 1.0 and hi <= 1.25
        lines += ["", f"By criterion B the limit is {lo:.2f} to {hi:.2f} times the engaged estimate over "
                  f"the {len(ratios)} runs (the smallest per phi and k~: "
                  + ", ".join(f"{phi} ({kappa:g}): {r:.2f}" for (phi, kappa), r in per_phi.items()) + "): "
                  + ("the estimate is on the safe side and within 1.25x of the limit at every "
                     "packing measured." if tracks else
                     ("the estimate is on the safe side at every packing measured, " if lo >= 1.0 else
                      "the estimate is above the limit at some packing, ")
                     + f"and the ratio spreads by {hi / lo:.2f}x (1.25x targeted).")
                  + f" examples/in.shear uses fix lubrough/timestep {benchrun.DT_FACTOR:g}, i.e. "
                  f"{benchrun.DT_FACTOR / hi:.2f} to {benchrun.DT_FACTOR / lo:.2f} of the limit B, "
                  f"and at most {benchrun.DT_FACTOR:g} x {benchrun.DT_BOUND:g} x the bound (bound "
                  f"{benchrun.DT_BOUND:g}, in.shear's dtbound): {min(ex_step.values()):.2f} to "
                  f"{max(ex_step.values()):.2f} of the limit B on these packings."]
        if over_bound:
            # where the default of fix lubrough/timestep bound comes from (the stiffest contacts
            # measured: there the engaged estimate of a shear from rest outgrows the cap)
            kstiff = max(k for _, k, _ in over_bound)
            stiff = {key: r for key, r in over_bound.items() if key[1] == kstiff}
            (sphi, _, _), smin = min(stiff.items(), key=lambda kv: kv[1])
            src = (REPO / "src/USER-LUBROUGH/fix_lubrough_timestep.cpp").read_text()
            bdef = float(re.search(r"BOUND_DEFAULT = ([0-9.eE+-]+);", src).group(1))
            lines += ["", f"The cap of fix lubrough/timestep (its default bound {bdef:g}; "
                      f"examples/in.shear's dtbound {benchrun.DT_BOUND:g}) "
                      + (("is the smallest limit (B) / bound of the stiffest contacts measured, "
                          f"{smin:.2f} (k~ = {kstiff:g}, phi {sphi}), rounded down"
                          if smin < bdef + 0.5 else
                          "lies below the smallest limit (B) / bound of the stiffest contacts "
                          f"measured, {smin:.2f} (k~ = {kstiff:g}, phi {sphi})")
                         + f", so that it lies below the limit of each of those {len(stiff)} packings."
                         if bdef <= smin else
                         f"lies above the smallest limit (B) / bound of the stiffest contacts measured, "
                         f"{smin:.2f} (k~ = {kstiff:g}, phi {sphi}).")]
        _, cal = read("dt_calibration" + suffix)
        if cal:
            vals = [float(r["limit_over_sqrt_m_K"]) for r in cal]
            lines += ["", f"The constant (bench/run.py dt-calibrate): per run, L / sqrt(m/K(L)), L the limit B "
                      f"and K the engaged stiffness at the start of its shear at the step L, is "
                      f"{min(vals):.3f} to {max(vals):.3f}; pair lubrough uses C = {float(cal[0]['C_build']):g} "
                      "(dt = C min_i sqrt(m_i/K_i)), at or below the smallest, so the fixed point of fix "
                      "lubrough/timestep is at or below every measured limit."]
        if refreshed:
            lines += ["", f"During a run the estimate falls as gaps close: the limit's runs had steps "
                      f"{min(refreshed.values()):.2f} to {max(refreshed.values()):.2f} times the smallest "
                      "refreshed estimate of the run, so a step above a refreshed estimate (the warning "
                      "of fix lubrough/timestep ... every) is not by itself a lost accuracy; the soft "
                      "packings have the least room."]
    lines += dt_track_lines(suffix, ratios)
    return lines + [""]


def dt_track_lines(suffix, start_ratios):
    """What the limit follows during a run (bench/run.py dt-track): the limit over the first,
    median and smallest refreshed estimate of each limit run, and their spreads, at the stiff
    packings (k~ 1e7, the examples' setting) and over all."""
    machine, rows = read("dt_track" + suffix)
    if not rows:
        return []
    lines = ["", f"### The estimate during the limit's run (bench/run.py dt-track; {machine})", "",
             "Each limit run (criterion B) again at its step L, the estimate refreshed every "
             "100 steps at that step and written each time (fix lubrough/timestep ... every): the "
             "limit over the first, the median and the smallest refreshed value. A contact that "
             "slips (its tangential force at the Coulomb cap) has no friction spring engaged and "
             "the estimate leaves it out; the last column is the median of the build before, which "
             "counted it (bench/results/dt_track_counting_slip.csv).", "",
             "| phi | k~ | seed | refreshes | L / first | L / median | L / smallest | L / median, slipping contacts counted |",
             "|---|---|---|---|---|---|---|---|"]
    _, before = read("dt_track_counting_slip" + suffix)
    med_before = {(float(r["phi"]), float(r["kappa"]), int(r["seed"])): float(r["limit"]) / float(r["median"])
                  for r in before}
    med = {}
    for r in rows:
        key = (float(r["phi"]), float(r["kappa"]), int(r["seed"]))
        lim = float(r["limit"])
        med[key] = lim / float(r["median"])
        mb = med_before.get(key)
        lines.append(f"| {key[0]} | {key[1]:g} | {key[2]} | {r['refreshes']} | "
                     f"{lim / float(r['first']):.2f} | {med[key]:.2f} | {lim / float(r['smallest']):.2f} | "
                     f"{'n/a' if mb is None else f'{mb:.2f}'} |")

    def spread(d):
        return max(d.values()) / min(d.values()) if d else float("nan")

    stiff = {k: v for k, v in med.items() if k[1] == 1e7}
    stiff_start = {k: v for k, v in start_ratios.items() if k[1] == 1e7 and k in med}
    soft = {k: v for k, v in med.items() if k[1] != 1e7}
    text = (f"At k~ = 1e7 ({len(stiff)} runs) the limit is {min(stiff.values()):.2f} to "
            f"{max(stiff.values()):.2f} times the median refreshed estimate, a spread of "
            f"{spread(stiff):.2f}x, where the estimate's fixed point at the start spreads by "
            f"{spread(stiff_start):.2f}x over the same runs" + (
                ": the limit follows the sheared state more closely than the state the shear "
                "starts from, whose stiffness relative to the sheared one differs between packings."
                if spread(stiff) < spread(stiff_start) else ".") if stiff else "")
    if soft:
        text += (" The softer packings (" + ", ".join(f"k~ {k[1]:g}: {v:.2f}" for k, v in soft.items())
                 + f") sit {'lower' if max(soft.values()) < min(stiff.values(), default=0) else 'elsewhere'}, "
                 f"so over all {len(med)} runs the median spreads by {spread(med):.2f}x")
        if spread(med) > 1.25 and spread(start_ratios) > 1.25:
            text += (" and the fixed point at the start by "
                     f"{spread(start_ratios):.2f}x: the ratio of limit to estimate depends on the "
                     "stiffness, and neither statistic tracks the limit within 1.25x at every k~ "
                     "measured.")
        else:
            text += "."
    if med_before and set(med_before) >= set(med):
        mb = {k: med_before[k] for k in med}
        text += (f" Counting the slipping contacts' friction springs (the build before) the median "
                 f"spread by {spread(mb):.2f}x over the same runs"
                 + (f" ({spread({k: v for k, v in mb.items() if k[1] == 1e7}):.2f}x at k~ = 1e7)."
                    if stiff else "."))
    return lines + ["", text]
