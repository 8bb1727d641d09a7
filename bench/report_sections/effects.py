"""doc/performance.md: what each effect costs, in time and instructions, and the kernel before and after (bench/report.py)."""

import csv
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

from .common import RESULTS, f, read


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
