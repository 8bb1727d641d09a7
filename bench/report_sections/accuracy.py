"""doc/performance.md: accuracy against cost, and the recommended setting (bench/report.py)."""

import csv
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

from .common import f, read
from .effects import off_over_plain

import run as benchrun  # bench/run.py: the dt-limit table and the example settings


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
