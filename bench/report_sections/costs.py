"""doc/performance.md: the baselines (LAMMPS pair granular and others), scaling with N and ranks, near jamming (bench/report.py)."""

import csv
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

from .common import f, read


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
