"""doc/performance.md: the race with Yade 2023.02a (bench/report.py)."""

import csv
import math
import os
import re
import sys
from pathlib import Path

import numpy as np

from .common import f, read

import run as benchrun  # bench/run.py: the dt-limit table and the example settings


def section_yade(suffix):
    """The race with Yade 2023.02a (bench/run.py yade) and what a unit of strain costs."""
    machine, rows = read("yade" + suffix)
    if not rows:
        return []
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
