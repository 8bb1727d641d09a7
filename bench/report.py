#!/usr/bin/python3
"""Write doc/performance.md (and its plots in doc/performance/) from bench/results/*.csv.

    bench/report.py [--quick]     (--quick reads the *_quick.csv smoke-test results)
"""

import argparse
import csv
import math
import sys
import os
import re
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
RESULTS = Path(os.environ.get("LUBROUGH_BENCH_RESULTS", HERE / "results"))


def read(name):
    path = RESULTS / f"{name}.csv"
    if not path.exists():
        return None, []
    with open(path) as fh:
        lines = fh.read().splitlines()
    first = lines[0].strip('"') if lines else ""
    machine = first.lstrip("# ").strip() if first.startswith("#") else ""
    rows = list(csv.DictReader(lines[1:] if machine else lines))
    return machine, rows


def f(x, digits=3):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(v):
        return "n/a"
    return f"{v:.{digits}g}"


def section_effects(suffix, out):
    machine, rows = read("effects" + suffix)
    if not rows:
        return ["(no effects results)"]
    full = float(rows[0]["pair_min_s_per_particle_step"])
    lines = ["## Cost of each effect", "", f"Machine and date: {machine}.", "",
             f"Same dense sheared packing (N = {rows[0]['N']}, phi = 0.50, {rows[0]['steps']} steps, "
             f"{rows[0]['repeats']} repeats), one core; Pair time of the LAMMPS timing breakdown per "
             "particle-step, minimum (median) over the repeats, and its ratio to the full model.", "",
             "| effects | pair_style | ns per particle-step, min (median) | ratio to full |", "|---|---|---|---|"]
    for r in rows:
        p = float(r["pair_min_s_per_particle_step"])
        lines.append(f"| {r['effects']} | `{r['pair_style']}` | {p * 1e9:.1f} ({float(r['pair_median']) * 1e9:.1f}) | {p / full:.2f} |")
    rmin = off_over_plain(rows, "pair_min_s_per_particle_step")
    rmed = off_over_plain(rows, "pair_median")
    if rmin is not None:
        lines += ["", f"Extras off against the plain kernel (`kernel plain`, no code of the other effects, the "
                  f"same forces to the last bit): Pair time ratio {rmin:.3f} (min) and {rmed:.3f} (median)"
                  + (": " + BELOW_PLAIN + "." if rmed < 0.98 else
                     ". The timings of one setting spread by more than the 2 % in question on this "
                     "shared machine, so the instruction counts below decide.")]
    return lines + [""]


# why the batched generic kernel with the extras off can be below the one-pair plain kernel
BELOW_PLAIN = ("the generic kernel is batched, the plain kernel evaluates one pair at a time, so the "
               "switched-off effects cost nothing (the target: not more than 2 % above the plain "
               "kernel)")


def off_over_plain(rows, column):
    """The generic kernel with the extras off over the plain kernel (no code of the extras), in
    ``column`` of an effects table; None if either row is missing."""
    off = [r for r in rows if r["effects"].startswith("extras off")]
    plain = [r for r in rows if r["effects"].startswith("plain kernel")]
    if not off or not plain:
        return None
    return float(off[0][column]) / float(plain[0][column])


def all_off_versus_plain(rows, column, what):
    """The sentence of the report on off_over_plain."""
    ratio = off_over_plain(rows, column)
    if ratio is None:
        return []
    # the target bounds what the switched-off effects may cost: at most 2 % above the plain kernel
    if abs(ratio - 1.0) <= 0.02:
        verdict = "within 2 %"
    elif ratio < 1.0:
        verdict = "below it: " + BELOW_PLAIN
    else:
        verdict = "more than 2 % above it"
    return [f"All effects but normal lubrication and contact off, against the plain kernel that has "
            f"no code of the other effects (`kernel plain`, same forces to the last bit): {what} "
            f"ratio {ratio:.3f}, {verdict}."]


def section_effects_ir(suffix):
    machine, rows = read("effects_ir" + suffix)
    if not rows:
        return ["(no instruction-count results)"]
    full = float(rows[0]["pair_instructions_per_particle_step"])
    lines = ["Instruction counts of the same runs (valgrind callgrind, N = " + rows[0]["N"] + ", "
             + rows[0]["steps"] + " steps including set-up): deterministic, so they show what each "
             "effect costs where the wall-clock noise of a shared machine hides it.", "",
             "| effects | instructions per particle-step (all) | in the pair style | ratio to full |",
             "|---|---|---|---|"]
    for r in rows:
        p = float(r["pair_instructions_per_particle_step"])
        lines.append(f"| {r['effects']} | {float(r['instructions_per_particle_step']):.0f} | {p:.0f} | {p / full:.2f} |")
    lines += ["", *all_off_versus_plain(rows, "pair_instructions_per_particle_step",
                                        "instructions in the pair style")]
    return lines + [""]


def simd_note(rows):
    """What vector width the instruction counts of a results table were taken at."""
    width = {r.get("simd") or "unknown" for r in rows}
    if width == {"AVX2"}:
        return ("the default build, counted on its AVX2 path: valgrind 3.19 does not decode "
                "AVX-512 and hides it from the program, so pair lubrough does not take its AVX-512 "
                "path there, which executes fewer instructions still")
    return "the default build (vector width " + ", ".join(sorted(width)) + ")"


def section_before_after(suffix):
    """Instruction counts of the pair style before and after this round's kernel changes
    (effects_ir_kernel_before.csv: bench/run.py effects-ir --tag kernel_before with
    LUBROUGH_LMP pointing to a build of the previous kernel)."""
    _, before = read("effects_ir_kernel_before" + suffix)
    _, after = read("effects_ir" + suffix)
    if not before or not after:
        return []
    col = "pair_inclusive_instructions_per_particle_step"
    old = {r["effects"]: r for r in before}
    lines = ["### The kernel: before (the issue's kernel) and after", "",
             "The changes against the kernel the issue measured (commit b74b1a0), round by round. Round 5: "
             "the law of one pair is `LubRough::PairLaw` (lubrough_pair_law.h); the force loop "
             "tallies the four 3x3 split virials and the pvector counters only on steps that tally "
             "energy or virial (LAMMPS' eflag/vflag: thermo, compute pair, compute lubrough/stress), "
             "rolling and twisting share one ln(a/u), the viscous prefactors and the per type pair "
             "coefficients are derived once. Round 6: `kernel batch` (the default) gathers the pairs "
             "in range into batches of 64 and evaluates the law of a batch in structure-of-arrays "
             "form (`LubRough::BatchLaw`, lubrough_batch_law.h), 4 pairs per instruction with AVX2 "
             "(both sides of each branch computed and selected per pair). Round 7: the two "
             "logarithms (tangential and rotational resistances) by the package's branch-free "
             "`LubRough::log_pos` (within 1.25 ulp), in a vector pass of their own instead of two "
             "libm calls per pair; kernel batch stays bitwise kernel generic, the trajectories differ "
             "from the issue's kernel in the last bits (below). Round 8: the range test of the "
             "batch's neighbor loop in a branch-free pass of its own (the neighbors within the "
             "skin fail it, a large share in a dense packing, so as a branch its outcome was "
             "unpredictable; the pairs that pass are then read a second time: more instructions, in "
             "the table, for less time, below), their "
             "distances in a vector pass; bitwise the round-7 kernel. Round 9: the batched loop "
             "has a second instance compiled for AVX-512, 8 pairs per instruction, which pair "
             "lubrough calls where the processor it runs on has AVX-512 (CMake option "
             "`LUBROUGH_SIMD`, default AUTO; LUBROUGH_SIMD=avx2 in the environment keeps the AVX2 "
             "path; every operation rounded as written, no contraction into fused multiply-adds, so "
             "all widths give the same bits: the comparison with the build tagged 'round8' below "
             "sets this build's AVX-512 path against round 8's AVX2 build, the test suite the two "
             "paths of one build); a gap step "
             "that changes the contact status, which the batch solved twice in every lane, is left "
             "to the one-pair law (rare); the force and torque rows of each batched pair are "
             "prefetched for writing when it is gathered. Round 12: with one atom type the "
             "coefficients of a pair (k_n, k_t, mu, h_c) are derived per batch in vector lanes (the "
             "same expressions) instead of looked up and computed per pair, and the range tests "
             "skip the type lookup; i's force and torque sums stay in registers over its run of "
             "batched pairs (no other store reaches them, so the same sums in the same order); "
             "bitwise the round-9 kernel (the comparison with the build tagged 'round11' below). "
             "Round 16: after each build of the neighbor list the batch kernel keeps per atom the "
             "neighbors within their pair's range plus the skin (and those with history), and "
             "between builds tests only those (the list, built with the largest pair's range, "
             "holds more neighbors of the smaller spheres; every neighbor where that does not hold: "
             "check no, changed radii or types); the range test writes the neighbors straight into "
             "the batch's lanes (a lane that fails is overwritten) against the pair's limit of r^2 "
             "kept in the sub-list, the batch is filled exactly, the history layout is known to the "
             "compiler and the history of 4 lanes moves between the pairs' rows and the batch's "
             "columns as a 4x4 transpose in vector registers, i's run of lanes is kept per run "
             "instead of per lane, and on steps that tally nothing a batch without slow lanes takes "
             "its counters (smallest u/h_c, collapsed gaps) in vector lanes; the smallest u/h_c is now "
             "the smallest of the ratios in every kernel (the plain kernel divides for each pair, "
             "which it did only for a new minimum before); bitwise the round-15 kernel otherwise "
             "(the comparison with the build tagged 'round15' below). "
             "Instructions per particle-step of the pair style's compute(), libm "
             "calls included (inclusive), and of the pair style's own functions (exclusive), same "
             "command and packing (the before build is commit b74b1a0; the after build is "
             + simd_note(after) + "):", "",
             "| effects | inclusive before | inclusive after | after / before | exclusive before | exclusive after | after / before |",
             "|---|---|---|---|---|---|---|"]
    for r in after:
        o = old.get(r["effects"])
        if not o or col not in o or not o[col]:
            continue
        ib, ia = float(o[col]), float(r[col])
        eb, ea = float(o["pair_instructions_per_particle_step"]), float(r["pair_instructions_per_particle_step"])
        lines.append(f"| {r['effects']} | {ib:.0f} | {ia:.0f} | {ia / ib:.3f} | {eb:.0f} | {ea:.0f} | {ea / eb:.3f} |")
    machine, ab = read("kernel_ab" + suffix)
    if ab:
        t = {r["build"]: r for r in ab}
        b, a = t["before"], t["after"]
        lines += ["", f"Pair time of the full model, the two builds alternating in one run "
                  f"(bench/run.py kernel-ab, N = {a['N']}, {a['repeats']} repeats; {machine}): before {1e9 * float(b['pair_min_s_per_particle_step']):.0f} ns, after "
                  f"{1e9 * float(a['pair_min_s_per_particle_step']):.0f} ns per particle-step"
                  + (f" ({a['simd']})" if a.get("simd") else "") + " (min; after/before "
                  f"{float(a['pair_min_s_per_particle_step']) / float(b['pair_min_s_per_particle_step']):.2f}, "
                  f"median {float(a['pair_median']) / float(b['pair_median']):.2f})."]
    # the same comparison against other builds (bench/run.py kernel-ab --tag TAG, e.g. the
    # previous round's kernel); why a build's final states differ where that is by design
    differs_by_design = {
        "issue32": "by design: bench/in.bench runs a warm-up and then the timed run, and the "
                   "compared build gave the second run's setup the spring kick that this one "
                   "removes; single runs are bitwise the same",
    }
    for path in sorted(RESULTS.glob("kernel_ab_*.csv")):
        tag = path.stem[len("kernel_ab_"):]
        if tag.startswith("bitwise") or tag.endswith("quick"):
            continue
        machine_t, ab_t = read(path.stem)
        _, bit_t = read(f"kernel_ab_bitwise_{tag}")
        t = {r["build"]: r for r in ab_t}
        if set(t) != {"before", "after"}:
            continue
        b, a = (float(t[k]["pair_min_s_per_particle_step"]) for k in ("before", "after"))
        bm, am = (float(t[k]["pair_median"]) for k in ("before", "after"))
        same = sum(r["identical"] == "True" for r in bit_t)
        wb, wa = (t[k].get("simd") for k in ("before", "after"))
        lines += ["", f"Against the build tagged '{tag}' (bench/run.py kernel-ab --tag {tag}, "
                  f"{machine_t}): before {1e9 * b:.0f} ns"
                  + (f" ({wb})" if wb and wb != "unknown" else "")
                  + f", after {1e9 * a:.0f} ns" + (f" ({wa})" if wa else "")
                  + " per particle-step "
                  f"(min; after/before {a / b:.2f}, median {am / bm:.2f}); final states identical for "
                  f"{same} of {len(bit_t)} effect sets"
                  + (f" ({differs_by_design[tag]})" if tag in differs_by_design else "") + "."]
    _, bit = read("kernel_ab_bitwise" + suffix)
    if bit:
        same = [r["effects"] for r in bit if r["identical"] == "True"]
        lines += ["", f"Final states (x, v, omega, f, torque at 17 digits) of the two builds after 200 sheared "
                  f"steps, same command: identical for {len(same)} of {len(bit)} effect sets"
                  + ("" if len(same) == len(bit) else
                     " (different: " + ", ".join(r["effects"] for r in bit if r["identical"] != "True") + ")")
                  + "."]
        if "dev_f" in bit[0]:
            lines += ["", "| effects | identical | x | v | omega | f | torque |", "|---|---|---|---|---|---|---|"]
            lines += [f"| {r['effects']} | {r['identical']} | {r['dev_x']} | {r['dev_v']} | {r['dev_omega']} | "
                      f"{r['dev_f']} | {r['dev_torque']} |" for r in bit]
            lines += ["", "The largest difference of each quantity between the two builds over its largest "
                      "magnitude (positions over the largest coordinate). The law of a pair differs in the "
                      "last bit of its logarithms; what grows over the 200 steps is the packing's own "
                      "sensitivity (a position difference dx changes a stiff element's force by k_n dx)."]
    return lines + [""]


def section_dt_limit(suffix):
    """The measured stability limit of the time step per phi and packing (bench/run.py dt-limit)
    against the bound and the engaged-spring estimate, by two criteria."""
    import run as benchrun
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


def section_inertia(suffix):
    """Inertia and stiffness (bench/run.py inertia): eta_r, eta_22, eta_33 against the cost of a
    unit of strain, St and k~ varied one at a time; the cheapest value of each within the
    statistical error of that axis' converged end (smallest St, stiffest k~)."""
    import run as benchrun
    machine, rows = read("inertia" + suffix)
    if not rows:
        return []
    lines = ["## Inertia and stiffness: what they cost and what they change", "",
             f"Machine and date: {machine}. `bench/run.py inertia`: examples/in.shear at its automatic "
             f"step (fix lubrough/timestep {benchrun.DT_FACTOR:g}"
             + (f", with the estimate of before its calibration against the measured limit "
                f"({benchrun.estimate_constant():g} instead of {benchrun.estimate_constant(machine):.3g} "
                "sqrt(m/K)): the dt column is the step each run took"
                if benchrun.estimate_constant(machine) != benchrun.estimate_constant() else "")
             + f"), N = {rows[0]['N']}, mu 0.5, cutoff 2, full model, "
             f"{rows[0]['strain']} strain units with the last half averaged (5 block averages), the "
             "Stokes number St = Re_p and the stiffness k~ = k_n/(eta gdot a) varied one at a time "
             "around (3e-3, 1e7). The cost of a unit of strain scales as N/dt and dt as "
             "sqrt(St/k~); 'relative cost' is dt(3e-3, 1e7)/dt from the steps the runs took, the "
             "wall time per unit strain is the single run's (the other core was busy, so it is noisy). "
             "A value is 'within' when eta_r, eta_22 and eta_33 are all within 2 combined standard "
             "errors of the axis' converged end (St 1e-3, k~ 1e8)."
             + (" These runs predate the cap of fix lubrough/timestep (bound 2.5, examples/in.shear's "
                "dtbound): their steps are 0.8 x the uncapped estimate, which at St 0.03 lies above "
                "the cap on the validation campaign's packings (doc/validation.md measures St "
                "0.03 with and without it)." if benchrun.before_bound(machine)
                else ""), "",
             "| phi | varied | St | k~ | dt | eta_r | eta_22 | eta_33 | relative cost | s per unit strain | within |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    ends = {"Rep": min, "kappa": max}
    summary = []
    for phi in sorted({float(r["phi"]) for r in rows}):
        sel = [r for r in rows if float(r["phi"]) == phi]
        base = [r for r in sel if float(r["Rep"]) == 3e-3 and float(r["kappa"]) == 1e7]
        dt0 = float(base[0]["dt"]) if base else float("nan")
        for axis in ("Rep", "kappa"):
            # the base point (St 3e-3, k~ 1e7) belongs to both axes; it was run once
            ax = [r for r in sel if r["axis"] == axis]
            if base and not any(float(r["Rep"]) == 3e-3 and float(r["kappa"]) == 1e7 for r in ax):
                ax.append(dict(base[0], axis=axis, value=base[0][axis]))
            ax = sorted(ax, key=lambda r: float(r["value"]))
            if not ax:
                continue
            endv = ends[axis](float(r["value"]) for r in ax)
            end = next(r for r in ax if float(r["value"]) == endv)
            converged = endv == (1e-3 if axis == "Rep" else 1e8)
            cheapest = None
            for r in ax:
                ok = all(abs(float(r[q]) - float(end[q])) <= 2.0 * math.hypot(float(r[q + "_err"]), float(end[q + "_err"]))
                         for q in ("eta_r", "eta_22", "eta_33"))
                rel = dt0 / float(r["dt"])
                if ok and (cheapest is None or rel < cheapest[1]):
                    cheapest = (float(r["value"]), rel)
                lines.append(f"| {phi} | {'St' if axis == 'Rep' else 'k~'} | {float(r['Rep']):g} | {float(r['kappa']):g} | "
                             f"{float(r['dt']):.3g} | {float(r['eta_r']):.4g} ± {float(r['eta_r_err']):.2g} | "
                             f"{float(r['eta_22']):.4g} ± {float(r['eta_22_err']):.2g} | "
                             f"{float(r['eta_33']):.4g} ± {float(r['eta_33_err']):.2g} | {rel:.2f} | "
                             f"{float(r['s_per_unit_strain']):.0f} | {'end' if r is end else ('yes' if ok else 'no')} |")
            name = "St" if axis == "Rep" else "k~"
            if not converged:
                summary.append(f"phi {phi}, {name}: the converged end ({'1e-3' if axis == 'Rep' else '1e8'}) "
                               f"is not run yet (campaign cut; resume with bench/run.py inertia)")
            elif cheapest:
                summary.append(f"phi {phi}, {name}: the cheapest value within the errors of {name} = "
                               f"{endv:g} is {cheapest[0]:g} (relative cost {cheapest[1]:.2f})")
    lines.append("")
    lines += [f"- {t}." for t in summary]
    errs = [float(r[q + "_err"]) / float(r[q]) for r in rows for q in ("eta_r", "eta_22", "eta_33")
            if float(r[q]) > 0]
    if errs:
        lines += ["", f"One run per setting: the relative errors are {100 * min(errs):.0f} to "
                  f"{100 * max(errs):.0f} %, so 'within' is a statement at that resolution (where an "
                  "axis is not monotonic, e.g. a middle value outside and a cheaper one inside, the "
                  "noise decides). The examples keep St = 3e-3 (the paper's criterion Re_p < 5e-3) and "
                  "k~ = 1e7 (rigid-rough at phi 0.5): a cheaper default would need differences "
                  "resolved below these errors, i.e. longer windows or several packings per setting. "
                  "doc/validation.md ('Inertia and stiffness with several packings', "
                  "tools/lubrough-validate part paper-shear-inertia) has that for St = 1e-2 and 3e-2 "
                  "and k~ = 3e6 at phi 0.45, 0.50, 0.55: "
                  "the paper-scale campaign's 3 packings of N = 1000 over 4.5 strain units each, "
                  "against its St = 3e-3 runs."]
    return lines + [""]


def section_yade(suffix):
    """The race with Yade 2023.02a (bench/run.py yade) and what a unit of strain costs."""
    machine, rows = read("yade" + suffix)
    if not rows:
        return []
    import run as benchrun
    lines = ["## What a unit of strain costs, and the race with Yade", "",
             f"Machine and date: {machine}. `bench/run.py yade`: the bench's packings (bench/in.pack, "
             "5 % polydisperse) sheared with the full model (all six effects, cutoff 2, theta 0.55, "
             f"k_n from E = {benchrun.RACE['E']:g} as Yade's FrictMat gives it, k_t/k_n "
             f"{benchrun.RACE['ktratio']}, mu {benchrun.RACE['mu']}, eps {benchrun.RACE['eps']}, "
             "St = 3e-3) by pair lubrough (bench/in.race) and by Yade 2023.02a's LubricationPhys "
             "(bench/yade_shear.py: the LAMMPS data file read into a fresh Yade scene; its interaction "
             "count asserted equal to the geometric count of pairs in range before timing), one core "
             "each, the runs of one packing alternating. Per particle-step: the timed 2000 steps after "
             "200, both codes at the same step. Per unit strain: each code at its own automatic step "
             f"(ours: fix lubrough/timestep {benchrun.DT_FACTOR}, the examples' setting; Yade: "
             "GlobalStiffnessTimeStepper with its default safety 0.8). sigma_xy after the timed run "
             "at the same step shows that the two codes integrate the same physics."
             + (" Our steps predate the cap of fix lubrough/timestep (bound 2.5, the examples' "
                "setting since): they are the uncapped estimate's; bench/run.py yade measures the "
                "capped one."
                if benchrun.before_bound(machine) else ""), "",
             "| N | phi | code | ranks | dt (source) | pairs in range | us per particle-step (min; median) | s per unit strain | sigma_xy at the end |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['N']} | {r['phi']} | {r['code']} | {r['ranks']} | {float(r['dt']):.3g} "
                     f"({r['dt_source']}) | {r['pairs_in_range']} | "
                     f"{1e6 * float(r['min_s_per_particle_step']):.2f}; "
                     f"{1e6 * float(r['median_s_per_particle_step']):.2f} | "
                     f"{float(r['min_s_per_strain']):.0f} | {float(r['sxy']):.5g} |")
    lines.append("")
    for n, phi in sorted({(int(r["N"]), float(r["phi"])) for r in rows}):
        sel = [r for r in rows if int(r["N"]) == n and float(r["phi"]) == phi]
        ours = {int(r["ranks"]): r for r in sel if r["code"] == "pair lubrough"}
        yade = {r["dt_source"]: r for r in sel if r["code"].startswith("Yade")}
        if 1 not in ours:
            continue
        o1 = float(ours[1]["min_s_per_strain"])
        text = f"N = {n}, phi = {phi}: a unit of strain costs {o1:.0f} s on one core"
        if 2 in ours:
            o2 = float(ours[2]["min_s_per_strain"])
            text += f", {o2:.0f} s on 2 ranks ({o1 / o2:.2f}x)"
        if yade:
            y_same = [r for k, r in yade.items() if k.startswith("the same")]
            y_auto = [r for k, r in yade.items() if k.startswith("Global")]
            if y_same:
                text += (f"; per particle-step at the same dt Yade takes "
                         f"{float(y_same[0]['min_s_per_particle_step']) / float(ours[1]['min_s_per_particle_step']):.2f}x ours")
            if y_auto:
                text += (f", and per unit strain at its own step {float(y_auto[0]['min_s_per_strain']) / o1:.2f}x "
                         "ours (target 10x)")
        lines.append(f"- {text}.")
    return lines + [""]


def section_baselines(suffix):
    machine, rows = read("baselines" + suffix)
    if not rows:
        return ["(no baseline results)"]
    gran = [r for r in rows if r["case"].startswith("granular")]
    ref = float(gran[0]["pair_min_s_per_particle_step"]) if gran else float("nan")
    lines = ["## Against the LAMMPS baselines", "", f"Machine and date: {machine}.", "",
             f"Same packing (N = {rows[0]['N']}, phi = 0.50, 5 % polydisperse, sheared) and neighbor "
             "skin; k_n = 1e6, k_t = 5e5, mu = 0.5. `pair granular` with a linear history contact is "
             "the floor cost of a history pair style; run again with lubrough's neighbor range "
             "(pair_coeff ... cutoff 4.6) it shows what the longer list alone costs. LAMMPS' own "
             "lubrication is `lubricate/poly` (Ball-Melrose squeeze and log terms, no FLD, no "
             "volume-fraction correction, inner cutoff 2.002, outer 4.6) overlaid on granular; it "
             "needs newton off, so lubrough is timed with newton off too. Each case runs at the "
             "benchmark's step 1e-5 where it stays finite, else at the largest of 1e-6, 1e-7, 3e-8, 1e-8 "
             "that does (column dt): the explicit lubrication needs dt below m h_in/(6 pi eta a^2), "
             "lubrough's implicit elements do not.", "",
             "| case | pair_style | dt | pair ns per particle-step (min) | median | ratio to pair granular | wall time per unit strain relative to lubrough (same newton) |",
             "|---|---|---|---|---|---|---|"]
    lub = {("off" if "newton off" in r["case"] else "on"): r for r in rows
           if r["case"].startswith("lubrough full model")}
    for r in rows:
        if r.get("dt") == "unstable":
            lines.append(f"| {r['case']} | `{r['pair_style']}` | unstable down to 1e-8 | n/a | n/a | n/a | n/a |")
            continue
        p = float(r["pair_min_s_per_particle_step"])
        dt = float(r.get("dt") or 1e-5)
        nw = "off" if "newton off" in r["case"] else "on"
        rel = ""
        if nw in lub:
            lp = float(lub[nw]["pair_min_s_per_particle_step"])
            ldt = float(lub[nw].get("dt") or 1e-5)
            rel = f"{(p / dt) / (lp / ldt):.3g}"
        lines.append(f"| {r['case']} | `{r['pair_style']}` | {dt:g} | {p * 1e9:.1f} | "
                     f"{float(r['pair_median']) * 1e9:.1f} | {p / ref:.2f} | {rel} |")
    return lines + [""]


def section_scaling(suffix):
    machine, rows = read("scaling" + suffix)
    if not rows:
        return ["(no scaling results)"]
    lines = ["## Scaling", "", f"Machine and date: {machine}.", "",
             "Loop time per particle-step (all of the run, min over the repeats) versus N on one rank, and "
             "1 versus 2 ranks at the largest N with the timing shares.", "",
             "| case | N | ns per particle-step (min) | median | Pair % | Neigh % | Comm % |", "|---|---|---|---|---|---|---|"]
    one = {}
    for r in rows:
        p = float(r["loop_min_s_per_particle_step"])
        lines.append(f"| {r['case']} | {r['N']} | {p * 1e9:.1f} | {float(r['loop_median']) * 1e9:.1f} | "
                     f"{r.get('pair_percent') or ''} | {r.get('neigh_percent') or ''} | {r.get('comm_percent') or ''} |")
        if r["case"].endswith("ranks"):
            one[r["case"]] = p
    if "1 ranks" in one and "2 ranks" in one:
        eff = one["1 ranks"] / (2.0 * one["2 ranks"])
        lines += ["", f"Parallel efficiency on 2 ranks: {eff * 100:.0f} % (time per particle-step on 1 rank / "
                  "(2 x that on 2 ranks))."]
    return lines + [""]


def section_hardcase(suffix):
    machine, rows = read("hardcase" + suffix)
    if not rows:
        return ["(no hard-case results)"]
    lines = ["## Near jamming", "", f"Machine and date: {machine}.", "",
             "examples/in.shear (mu = 0.5, phi_m ~ 0.58, k_n = 1e7) close to phi_m: cost, collapsed gaps "
             "(u < 0.01 h_c) and gaps at the floor per step, and the gap solver's extra sub-steps and "
             "backward-Euler fallbacks per step (summed over pairs).", "",
             "| phi/phi_m | phi | ns per particle-step | s per unit strain | collapsed pairs/step | floor pairs/step | extra sub-steps/step | fallbacks/step |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['phi_over_phim']} | {r['phi']} | {float(r['s_per_particle_step']) * 1e9:.0f} | "
                     f"{f(r['s_per_unit_strain'])} | {f(r['collapsed_pairs_per_step'])} | {f(r['floor_pairs_per_step'])} | "
                     f"{f(r.get('extra_substeps_per_step'))} | {f(r.get('fallbacks_per_step'))} |")
    return lines + [""]


def section_accuracy(suffix, figdir):
    machine, rows = read("accuracy" + suffix)
    if not rows:
        return ["(no accuracy results)"]
    phis = sorted({r["phi"] for r in rows}, key=float)
    lines = ["## Accuracy versus cost", "", f"Machine and date: {machine}.", "",
             f"examples/in.shear at mu = 0.5 and phi = {', '.join(phis)}, one setting changed at a "
             "time from the base (N = 300, strain "
             "1.5, k_n = 1e7 eta gdot a, dt = 0.8 x the printed stable step, theta = 0.55, cutoff 2); "
             "eta_r and eta_22 averaged over the last half of the strain, with block-averaged standard "
             "errors. The deviation is from the converged end of each axis (smallest dt, stiffest k_n, "
             "theta = 1, cutoff 2, largest N). The last column: pairs with a collapsed gap (u < 0.01 h_c), "
             "mean over the averaging window.", ""]
    ref_end = {"dtfrac": 0.4, "kappa": 3e7, "theta": 1.0, "cutlub": 2.0, "N": 600, "window": 0.5}
    _, costrows = read("accuracy_cost" + suffix)
    cost = {(c["phi"], c["axis"], c["value"]): c for c in costrows}
    if cost:
        lines += [f"Cost columns: {costrows[0]['repeats']} repeated short runs of every setting "
                  "(bench/run.py accuracy-cost: in.bench on a packing at the same phi and N, with the "
                  "setting's pair style, k_n and time step), minimum (median) of the LAMMPS loop time; "
                  "s per unit strain = that per particle-step x N / dt. The window rows reuse the base "
                  "run (same cost).", ""]
    lines += ["| phi | setting | value | eta_r | eta_22 | dev eta_r | dev eta_22 | s per unit strain, min (median) | ns per particle-step, min (median) | collapsed pairs (mean) |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    pts = []
    base_cost = {c["phi"]: c for c in costrows if c["axis"] == "dtfrac" and float(c["value"]) == 0.8}
    for r in rows:
        axis, val = r["axis"], float(r["value"])
        c = cost.get((r["phi"], axis, r["value"])) or (base_cost.get(r["phi"]) if axis == "window" else None)
        if c:
            spu = float(c["s_per_unit_strain_min"])
            cost_s = f"{spu:.3g} ({float(c['s_per_unit_strain_median']):.3g})"
            cost_p = (f"{float(c['loop_min_s_per_particle_step']) * 1e9:.0f} "
                      f"({float(c['loop_median_s_per_particle_step']) * 1e9:.0f})")
        else:
            spu = float(r["s_per_unit_strain"])
            cost_s = f(r["s_per_unit_strain"]) + " (single run)"
            cost_p = f"{float(r['s_per_particle_step']) * 1e9:.0f} (single run)"
        ref = [q for q in rows if q["axis"] == axis and q["phi"] == r["phi"] and float(q["value"]) == ref_end.get(axis)]
        dev_r = dev_22 = float("nan")
        if ref:
            dev_r = float(r["eta_r"]) / float(ref[0]["eta_r"]) - 1.0
            dev_22 = float(r["eta_22"]) / float(ref[0]["eta_22"]) - 1.0
        lines.append(f"| {r['phi']} | {axis} | {r['value']} | {f(r['eta_r'])} ± {f(r['eta_r_err'], 2)} | "
                     f"{f(r['eta_22'])} ± {f(r['eta_22_err'], 2)} | {dev_r * 100:+.1f} % | {dev_22 * 100:+.1f} % | "
                     f"{cost_s} | {cost_p} | {f(r['collapsed_pairs_mean'])} |")
        if axis != "window" and math.isfinite(dev_r):
            pts.append((spu, abs(dev_r), f"{axis}={r['value']}", r["phi"]))
    if pts:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        figdir.mkdir(parents=True, exist_ok=True)
        fig, ax = plt.subplots(figsize=(6, 4.5))
        markers = dict(zip(phis, "os^vD"))
        colors = dict(zip(phis, ("C0", "C3", "C2", "C1", "C4")))
        for phi in phis:
            ax.plot([], [], markers[phi], color=colors[phi], label=f"phi = {phi}")
        for cost, err, label, phi in pts:
            ax.plot(cost, max(err, 1e-4), markers[phi], color=colors[phi])
            ax.annotate(label, (cost, max(err, 1e-4)), fontsize=7)
        ax.legend(fontsize=8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("wall time per unit strain (s)")
        ax.set_ylabel("|relative deviation of eta_r| from the converged setting")
        ax.set_title("accuracy versus cost (in.shear)")
        fig.tight_layout()
        fig.savefig(figdir / f"pareto{suffix}.png", dpi=120)
        plt.close(fig)
        lines += ["", f"![Pareto plot](performance/pareto{suffix}.png)"]
    return lines + [""]


def section_recommendation(suffix):
    import run as benchrun
    _, acc = read("accuracy" + suffix)
    _, sc = read("scaling" + suffix)
    _, hc = read("hardcase" + suffix)
    _, bl = read("baselines" + suffix)
    _, ir = read("effects_ir" + suffix)
    if not acc:
        return []
    lines = ["## Recommended setting and findings", "",
             f"Recommended (the examples' default): dt = {benchrun.DT_FACTOR:g} x the stable step estimated "
             "from the springs engaged (fix lubrough/timestep; the accuracy study below varies dt as a "
             "fraction dtfrac of the fixed bound instead), k_n = 1e7 eta "
             "gdot a (3e7 from phi = 0.55 on, where 1e7 lets gaps collapse: below), theta = 0.55, "
             "lubrication cutoff 2 mean radii. All settings of one phi start from "
             "the same packing, so their trajectories are correlated and the deviations between settings "
             "can be smaller than the error bars suggest where the runs stay close.", ""]
    base = {}
    for phi in sorted({r["phi"] for r in acc}, key=float):
        rows = [r for r in acc if r["phi"] == phi]
        b = [r for r in rows if r["axis"] == "dtfrac" and float(r["value"]) == 0.8]
        if not b:
            continue
        b = base[phi] = dict(b[0])
        _, costrows = read("accuracy_cost" + suffix)
        c = [x for x in costrows if x["phi"] == phi and x["axis"] == "dtfrac" and float(x["value"]) == 0.8]
        if c:
            b["s_per_unit_strain"] = c[0]["s_per_unit_strain_min"]
            b["s_per_particle_step"] = c[0]["loop_min_s_per_particle_step"]
        ref = [r for r in rows if r["axis"] == "dtfrac" and float(r["value"]) == 0.4]
        dev = (f"; eta_r {float(b['eta_r']) / float(ref[0]['eta_r']) - 1.0:+.0%} from dt = 0.4 x stable "
               f"(error bars ±{float(b['eta_r_err']) / float(b['eta_r']):.0%})") if ref else ""
        lines.append(f"- phi = {phi}: {f(b['s_per_unit_strain'])} s per unit strain at N = {b['N']} "
                     f"({float(b['s_per_particle_step']) * 1e9:.0f} ns per particle-step), eta_r "
                     f"{f(b['eta_r'])} ± {f(b['eta_r_err'], 2)}{dev}.")
        stiff = [r for r in rows if r["axis"] == "kappa" and float(r["value"]) == 3e7]
        if stiff and float(b["collapsed_pairs_mean"]) > 1.0:
            sc_ = [x for x in costrows if x["phi"] == phi and x["axis"] == "kappa" and float(x["value"]) == 3e7]
            ratio = (f", at {float(sc_[0]['s_per_unit_strain_min']) / float(b['s_per_unit_strain']):.1f} x the cost"
                     if sc_ else "")
            lines.append(f"  k_n = 1e7 is not rigid-rough here: {f(b['collapsed_pairs_mean'])} collapsed gaps on "
                         f"average; k_n = 3e7 has {f(stiff[0]['collapsed_pairs_mean'])}{ratio} (eta_r "
                         f"{f(stiff[0]['eta_r'])} ± {f(stiff[0]['eta_r_err'], 2)}).")
        soft = [r for r in rows if r["axis"] == "kappa" and float(r["value"]) == 1e6]
        if soft:
            lines.append(f"  k_n = 1e6 eta gdot a (the reference implementation's example): "
                         f"{f(soft[0]['collapsed_pairs_mean'])} collapsed gaps on average (load beyond "
                         f"the asperities' capacity k h_c) and eta_r {f(soft[0]['eta_r'])} against "
                         f"{f(b['eta_r'])} at 1e7: not rigid-rough.")
        nn = [r for r in rows if r["axis"] == "N"]
        if len(nn) >= 2:
            lines.append(f"  System size: eta_r {f(nn[0]['eta_r'])} at N = {nn[0]['N']}, "
                         f"{f(nn[-1]['eta_r'])} at N = {nn[-1]['N']}.")
        cut = [r for r in rows if r["axis"] == "cutlub" and float(r["value"]) == 1.0]
        cc = [x for x in costrows if x["phi"] == phi and x["axis"] == "cutlub" and float(x["value"]) == 1.0]
        if cut and cc:
            cut = [dict(cut[0], s_per_unit_strain=cc[0]["s_per_unit_strain_min"])]
        if cut:
            lines.append(f"  Cutoff 1 mean radius: {f(float(cut[0]['s_per_unit_strain']) / float(b['s_per_unit_strain']), 2)} "
                         f"of the cost of cutoff 2, eta_r {f(cut[0]['eta_r'])}.")
    if ir:
        off = [r for r in ir if r["effects"].startswith("extras off")]
        ratio = off_over_plain(ir, "pair_instructions_per_particle_step")
        full = float(ir[0]["pair_instructions_per_particle_step"])
        if ratio is not None:
            lines.append(f"- Effects: the generic kernel with the extras off runs {ratio:.3f} "
                         "x the instructions of the plain kernel that has no code of them; tangential "
                         f"lubrication off {float([r for r in ir if r['effects'].startswith('tangential')][0]['pair_instructions_per_particle_step']) / full:.2f}, "
                         f"extras off {float(off[0]['pair_instructions_per_particle_step']) / full:.2f} of the full model.")
    _, irb = read("effects_ir_kernel_before")
    _, kab = read("kernel_ab")
    if ir and irb and kab:
        col = "pair_inclusive_instructions_per_particle_step"
        fb = [r for r in irb if r["effects"] == "full model"]
        t = {r["build"]: r for r in kab}
        if fb and col in ir[0] and "before" in t and "after" in t:
            ratio = float(ir[0][col]) / float(fb[0][col])
            tb, ta = t["before"], t["after"]
            lines.append(f"- Kernel (full model, against the issue's kernel, commit b74b1a0): "
                         f"{ratio:.3f} x the instructions per particle-step of the pair style's "
                         f"compute() ({1 / ratio:.2f} x fewer; AVX2 path, valgrind), "
                         f"{float(ta['pair_min_s_per_particle_step']) / float(tb['pair_min_s_per_particle_step']):.2f} x "
                         f"the pair time (min; median {float(ta['pair_median']) / float(tb['pair_median']):.2f}; "
                         "bench/run.py kernel-ab, the two builds alternating in one run).")
    if bl:
        g = [r for r in bl if r["case"] == "granular hooke + linear_history"]
        lub = [r for r in bl if r["case"] == "lubrough full model"]
        cf = [r for r in bl if r["case"] == "lubrough contact + friction only"]
        lp = [r for r in bl if r["case"].startswith("lubricate/poly")]
        lo = [r for r in bl if r["case"] == "lubrough full model, newton off"]
        if g and lub:
            gp = float(g[0]["pair_min_s_per_particle_step"])
            txt = (f"- Against pair granular (linear history): the full model costs "
                   f"{float(lub[0]['pair_min_s_per_particle_step']) / gp:.0f} x per particle-step (it "
                   "integrates lubrication over a 2-mean-radius range that granular does not compute)")
            if cf:
                txt += (f"; the same physics as granular (contact + friction only) costs "
                        f"{float(cf[0]['pair_min_s_per_particle_step']) / gp:.2f} x")
            if lp and lo and lp[0].get("dt") != "unstable":
                r1 = float(lp[0]["pair_min_s_per_particle_step"]) / float(lo[0]["pair_min_s_per_particle_step"])
                r2 = r1 * float(lo[0].get("dt") or 1e-5) / float(lp[0].get("dt") or 1e-5)
                txt += (f". LAMMPS' own lubricate/poly + granular costs {r1:.1f} x lubrough's full model per "
                        f"particle-step and, needing dt = {float(lp[0]['dt']):g} to stay finite, {r2:.0f} x "
                        "per unit strain")
            lines.append(txt + ".")
    one = [r for r in sc if r["case"] == "1 rank"]
    if len(one) >= 2:
        lines += [f"- Cost per particle-step grows from {float(one[0]['loop_min_s_per_particle_step']) * 1e9:.0f} ns "
                  f"(N = {one[0]['N']}) to {float(one[-1]['loop_min_s_per_particle_step']) * 1e9:.0f} ns "
                  f"(N = {one[-1]['N']}): O(N) work, but the per-pair history (up to 9 doubles for ~36 "
                  "neighbors per sphere) outgrows the caches; not fixed in this round."]
    ranks = {r["case"]: float(r["loop_min_s_per_particle_step"]) for r in sc if r["case"].endswith("ranks")}
    if "1 ranks" in ranks and "2 ranks" in ranks:
        nbig = [r["N"] for r in sc if r["case"] == "2 ranks"][0]
        lines += [f"- Two MPI ranks at N = {nbig}: {ranks['1 ranks'] / (2.0 * ranks['2 ranks']) * 100:.0f} % "
                  "parallel efficiency."]
    if hc:
        worst = hc[-1]
        lines += [f"- Near jamming even k_n = 1e7 is not rigid-rough: at phi/phi_m = {worst['phi_over_phim']} "
                  f"{f(worst['collapsed_pairs_per_step'])} pairs per step have collapsed gaps "
                  f"({f(worst['floor_pairs_per_step'])} at the gap floor); the gap solver's sub-stepping "
                  f"and fallbacks stay rare ({f(worst.get('extra_substeps_per_step'))} extra sub-steps and "
                  f"{f(worst.get('fallbacks_per_step'))} fallbacks per step there)."]
    return lines + [""]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--out", default=str(REPO / "doc" / "performance.md"))
    args = ap.parse_args()
    suffix = "_quick" if args.quick else ""
    out = Path(args.out)
    figdir = out.parent / "performance"
    lines = ["# Performance: what accuracy costs in time", "",
             "Generated by `bench/report.py` from the CSV files that `bench/run.py` writes in "
             "`bench/results/`; every number below comes from those runs. Build: Release (-O3), "
             "GCC 12, Open MPI 4.1, LAMMPS 4 Feb 2025 with USER-LUBROUGH, one OpenMP thread.", ""]
    lines += section_yade(suffix)
    lines += section_recommendation(suffix)
    lines += section_accuracy(suffix, figdir)
    lines += section_effects(suffix, out)
    lines += section_effects_ir(suffix)
    lines += section_before_after(suffix)
    lines += section_dt_limit(suffix)
    lines += section_inertia(suffix)
    lines += section_baselines(suffix)
    lines += section_scaling(suffix)
    lines += section_hardcase(suffix)
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
