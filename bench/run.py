#!/usr/bin/python3
"""LubRough benchmarks: what each effect and each accuracy setting costs (not pass/fail tests).

    bench/run.py effects [--quick] [--repeats R]     cost of each effect of pair lubrough
    bench/run.py effects-ir [--quick]                the same as instruction counts (valgrind callgrind)
    bench/run.py baselines [--quick]                 against LAMMPS' pair granular (history) etc.
    bench/run.py accuracy [--quick] [--phi 0.50 0.55] accuracy versus cost of dt, k_n, theta,
                                                     cutoff, N, averaging window (examples/in.shear)
    bench/run.py accuracy-cost [--quick]             the cost of each accuracy setting, repeated
    bench/run.py scaling [--quick]                   cost per particle-step versus N; 1 vs 2 ranks
    bench/run.py hardcase [--quick]                  cost and gap-solver sub-stepping near phi_m
    bench/run.py dt-limit [--quick] [--phi-dt ..] [--dt-seeds ..]  the time step's stability limit
    bench/run.py dt-estimate [--quick]               the estimates for the dt-limit packings
    bench/run.py dt-calibrate [--quick]              the estimate's constant the dt-limit runs allow
    bench/run.py dt-track [--quick]                  the estimate refreshed during the limits' runs
    bench/run.py kernel-ab [--quick]                 full model: another build (LUBROUGH_LMP_BEFORE) vs this
    bench/run.py yade [--quick]                      the race with Yade 2023.02a (installs Debian's yade)
    bench/run.py yade-series [--phi ..]             stress series of both codes on one packing (validation)
    bench/run.py inertia [--quick] [--phi-inertia ..] eta_r, eta_22, eta_33 versus St and k~, and the cost
    bench/run.py all [--quick]                       all of them but kernel-ab and yade
    bench/report.py                                  writes doc/performance.md from bench/results

Every point runs build/lmp on one core (OMP_NUM_THREADS=1) on the same dense sheared packing, R
times; the LAMMPS loop time and the Pair share of the timing breakdown are recorded, and min and
median are reported per particle-step. Raw results go to bench/results/<name>.csv.
"""

import argparse
import csv
import io
import json
import math
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
LMP = Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp"))
CACHE = Path(os.environ.get("LUBROUGH_BENCH_CACHE", HERE / "cache"))
sys.path.insert(0, str(REPO / "tools"))
from lubrough.sbm import block_average  # noqa: E402
RESULTS = Path(os.environ.get("LUBROUGH_BENCH_RESULTS", HERE / "results"))

EFFECTS = [
    ("full model", "lubrough 1.0"),
    ("rolling off", "lubrough 1.0 rolling no"),
    ("twisting off", "lubrough 1.0 twisting no"),
    ("tangential lubrication off", "lubrough 1.0 tangential no"),
    ("friction off", "lubrough 1.0 friction no"),
    ("extras off (normal lubrication + contact)",
     "lubrough 1.0 tangential no rolling no twisting no friction no"),
    ("contact only", "lubrough 1.0 normal no tangential no rolling no twisting no friction no"),
    # the reference of the all-off kernel: the same physics written without any other effect's code
    ("plain kernel (normal lubrication + contact, no code of the other effects)",
     "lubrough 1.0 tangential no rolling no twisting no friction no kernel plain"),
]
ALL_OFF = "extras off (normal lubrication + contact)"
PLAIN = EFFECTS[-1][0]
COEFF = "1 1 kn 1e6 ktratio 0.5 mu 0.5 eps 1e-3"


class RunFailed(RuntimeError):
    pass


def run_lmp(args, cwd, fatal=True):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    cmd = [str(LMP), "-log", "log.lammps", "-screen", "none", "-nocite"] + args
    res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    log = (Path(cwd) / "log.lammps").read_text() if (Path(cwd) / "log.lammps").exists() else ""
    if res.returncode != 0:
        msg = f"lmp failed: {' '.join(cmd)}\n{res.stdout[-2000:]}{res.stderr[-2000:]}{log[-2000:]}"
        if not fatal:
            raise RunFailed(msg)
        sys.exit(msg)
    return log


PACK_SEED = 9127    # bench/in.pack's default


def packing(n, phi, seed=PACK_SEED):
    CACHE.mkdir(exist_ok=True)
    tag = "" if seed == PACK_SEED else f"_s{seed}"
    path = CACHE / f"pack_{n}_{phi:.3f}{tag}.data"
    if not path.exists():
        with tempfile.TemporaryDirectory() as d:
            run_lmp(["-in", str(HERE / "in.pack"), "-var", "N", str(n), "-var", "phi", str(phi),
                     "-var", "seed", str(seed), "-var", "out", str(path)], d)
    return path


def parse_timing(log):
    """(loop seconds, pair seconds, steps, atoms) of the last run in a log."""
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", log)
    pairs = re.findall(r"^Pair\s+\|\s+([0-9.eE+-]+)", log, re.M)
    loop, steps, atoms = loops[-1]
    return float(loop), float(pairs[-1]), int(steps), int(atoms)


def bench_args(data, pairstyle, paircoeff, steps, warm, dt, newton="on"):
    """in.bench's variables; paircoeff: the pair_coeff arguments, or a pair of them (hybrid)."""
    coeffs = [paircoeff] if isinstance(paircoeff, str) else list(paircoeff)
    return ["-in", str(HERE / "in.bench"), "-var", "data", str(data),
            "-var", "pairstyle", pairstyle, "-var", "paircoeff", coeffs[0],
            "-var", "ncoeff", str(len(coeffs)), "-var", "paircoeff2", coeffs[-1],
            "-var", "steps", str(steps), "-var", "warm", str(warm),
            "-var", "dt", str(dt), "-var", "newton", newton]


def stable_dt(data, pairstyle, paircoeff, steps, warm, dts, newton="on"):
    """The largest time step of ``dts`` over which the benchmark run stays finite."""
    for dt in sorted(dts, reverse=True):
        with tempfile.TemporaryDirectory() as d:
            try:
                run_lmp(bench_args(data, pairstyle, paircoeff, steps, warm, dt, newton), d,
                        fatal=False)
                return dt
            except RunFailed:
                continue
    return None


def time_point(data, pairstyle, paircoeff, steps, warm, dt, repeats, newton="on"):
    rows = []
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as d:
            log = run_lmp(bench_args(data, pairstyle, paircoeff, steps, warm, dt, newton), d)
        loop, pair, nsteps, natoms = parse_timing(log)
        rows.append((loop / (nsteps * natoms), pair / (nsteps * natoms)))
    return rows


def machine():
    cpu = "unknown CPU"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {platform.system()} {platform.release()}"


def cpu_has_avx512():
    """Does this processor report the AVX-512 subsets the wide path of pair lubrough needs?"""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                flags = set(line.split(":", 1)[1].split())
                return {"avx512f", "avx512dq", "avx512vl"} <= flags
    except OSError:
        pass
    return False


def simd_width(lmp, valgrind=False):
    """The vector width the batched law of a build runs at here: its LUBROUGH_SIMD_WIDTH (the
    CMakeCache.txt beside its lmp; builds before that entry: AVX2 where their configure detected
    it), with the AVX-512 path where the build has one and it is taken (the processor has it,
    LUBROUGH_SIMD is not avx2; valgrind hides AVX-512 from the program)."""
    cache = Path(lmp).resolve().parent / "CMakeCache.txt"
    try:
        text = cache.read_text()
    except OSError:
        return "unknown"
    m = re.search(r"^LUBROUGH_SIMD_WIDTH:INTERNAL=(\S+)", text, re.M)
    if not m:
        return "AVX2" if re.search(r"^LUBROUGH_HOST_AVX2:INTERNAL=1", text, re.M) else "unknown"
    base, _, wide = m.group(1).partition("+")
    if wide and not valgrind and cpu_has_avx512() and \
            os.environ.get("LUBROUGH_SIMD", "auto").lower() != "avx2":
        return "AVX512"
    return base


def write_csv(name, header, rows):
    RESULTS.mkdir(exist_ok=True)
    path = RESULTS / f"{name}.csv"
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["# " + machine() + "; " + time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())])
        w.writerow(header)
        w.writerows(rows)
    print(f"wrote {path}")


def bench_effects(args):
    n, steps, warm = (500, 300, 100) if args.quick else (2000, 1500, 300)
    data = packing(n, 0.50)
    rows = []
    for label, style in EFFECTS:
        t = time_point(data, style, COEFF, steps, warm, 1e-5, args.repeats)
        loops = [a for a, _ in t]
        pairs = [b for _, b in t]
        rows.append([label, style, n, steps, args.repeats, min(loops), statistics.median(loops),
                     min(pairs), statistics.median(pairs)])
        print(f"{label:45s} pair {min(pairs) * 1e9:8.1f} ns/particle-step (median {statistics.median(pairs) * 1e9:8.1f})")
    write_csv("effects" + ("_quick" if args.quick else ""),
              ["effects", "pair_style", "N", "steps", "repeats", "loop_min_s_per_particle_step",
               "loop_median", "pair_min_s_per_particle_step", "pair_median"], rows)


def bench_effects_ir(args):
    """Instruction counts (valgrind callgrind) of the same runs: deterministic, so the cost of an
    effect shows even where wall-clock noise hides it on a shared machine."""
    n, steps, warm = (250, 20, 10) if args.quick else (500, 100, 50)
    data = packing(n, 0.50)
    rows = []
    for label, style in EFFECTS:
        with tempfile.TemporaryDirectory() as d:
            env = dict(os.environ, OMP_NUM_THREADS="1")
            cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=cg.out", str(LMP),
                   "-log", "log.lammps", "-screen", "none", "-nocite", "-in", str(HERE / "in.bench"),
                   "-var", "data", str(data), "-var", "pairstyle", style, "-var", "paircoeff", COEFF,
                   "-var", "steps", str(steps), "-var", "warm", str(warm), "-var", "dt", "1e-5"]
            res = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True)
            if res.returncode != 0:
                if "Unrecognised instruction" in res.stderr:
                    sys.exit(f"effects-ir: valgrind cannot decode an instruction of {LMP} (valgrind "
                             "3.19 does not decode AVX-512: was it built with -march flags that "
                             "enable it everywhere?): count on a build without them")
                sys.exit(f"callgrind run failed: {res.stderr[-2000:]}")
            ann = subprocess.run(["callgrind_annotate", "cg.out"], cwd=d, capture_output=True, text=True).stdout
            # inclusive: the pair style's compute() with the libm calls it makes
            inc = subprocess.run(["callgrind_annotate", "--inclusive=yes", "cg.out"], cwd=d,
                                 capture_output=True, text=True).stdout
        m = re.search(r"^\s*([0-9,]+)\s+(?:\([^)]*\)\s+)?\S*PairLubrough::compute\(int, int\)", inc, re.M)
        pair_incl = int(m.group(1).replace(",", "")) if m else 0
        total = int(re.search(r"([0-9,]+)\s+(?:\([^)]*\)\s+)?PROGRAM TOTALS", ann).group(1).replace(",", ""))
        pair = 0
        for line in ann.splitlines():
            m = re.match(r"\s*([0-9,]+)\s+(?:\([^)]*\)\s+)?(.*)$", line)
            if m and ("PairLubrough" in m.group(2) or "pair_law" in m.group(2) or "LubRough::" in m.group(2)):
                pair += int(m.group(1).replace(",", ""))
        per = total / ((steps + warm) * n)
        rows.append([label, style, n, steps + warm, total, pair, per, pair / ((steps + warm) * n),
                     pair_incl / ((steps + warm) * n), simd_width(LMP, valgrind=True)])
        print(f"{label:45s} {per:10.0f} instructions per particle-step ({pair / ((steps + warm) * n):.0f} in the pair style)")
    write_csv("effects_ir" + (f"_{args.tag}" if args.tag else "") + ("_quick" if args.quick else ""),
              ["effects", "pair_style", "N", "steps", "instructions_total", "instructions_pair",
               "instructions_per_particle_step", "pair_instructions_per_particle_step",
               "pair_inclusive_instructions_per_particle_step", "simd"], rows)


def bench_kernel_ab(args):
    """The full model's pair time per particle-step of another build (LUBROUGH_LMP_BEFORE: its
    lmp, with its liblammps beside it) against this one, runs alternating in one bench run."""
    other = os.environ.get("LUBROUGH_LMP_BEFORE")
    if not other:
        sys.exit("kernel-ab: set LUBROUGH_LMP_BEFORE to the lmp of the build to compare with")
    global LMP
    n, steps, warm = (500, 100, 50) if args.quick else (2000, 1000, 200)
    data = packing(n, 0.50)
    mine = LMP
    builds = (("before", Path(other)), ("after", mine))

    def with_build(exe, fn):
        global LMP
        LMP = exe
        old = os.environ.get("LD_LIBRARY_PATH")
        os.environ["LD_LIBRARY_PATH"] = str(exe.parent)
        try:
            return fn()
        finally:
            LMP = mine
            if old is None:
                os.environ.pop("LD_LIBRARY_PATH")
            else:
                os.environ["LD_LIBRARY_PATH"] = old

    # the same trajectories: final states of every effect set, compared byte for byte
    same = []
    small = packing(500, 0.50)
    for label, style in EFFECTS:
        with tempfile.TemporaryDirectory() as d:
            texts = []
            for tag, exe in builds:
                args_ = bench_args(small, style, COEFF, 200 if not args.quick else 20, 10, 1e-5)
                with_build(exe, lambda: run_lmp(args_ + ["-var", "dump", f"{tag}_final"], d))
                texts.append((Path(d) / f"{tag}_final").read_text())
            # the largest difference of each quantity over its largest magnitude (x: over the box)
            a, b = (np.loadtxt(io.StringIO(t), skiprows=9, ndmin=2) for t in texts)
            devs = []
            for cols in ((1, 2, 3), (4, 5, 6), (7, 8, 9), (10, 11, 12), (13, 14, 15)):
                ref = b[:, list(cols)]
                scale = max(float(np.max(np.abs(ref))), 1e-300)
                devs.append(float(np.max(np.abs(a[:, list(cols)] - ref))) / scale)
            same.append([label, style, texts[0] == texts[1]] + [f"{d:.3g}" for d in devs])
            print(f"{label:45s} final state {'identical' if texts[0] == texts[1] else 'DIFFERS'}; "
                  f"largest relative difference x {devs[0]:.2g}, v {devs[1]:.2g}, omega {devs[2]:.2g}, "
                  f"f {devs[3]:.2g}, torque {devs[4]:.2g}")
    suffix = (f"_{args.tag}" if args.tag else "") + ("_quick" if args.quick else "")
    write_csv("kernel_ab_bitwise" + suffix,
              ["effects", "pair_style", "identical", "dev_x", "dev_v", "dev_omega", "dev_f", "dev_torque"],
              same)

    times = {"before": [], "after": []}
    for _ in range(args.repeats):
        for tag, exe in builds:
            times[tag] += [b for _, b in with_build(
                exe, lambda: time_point(data, "lubrough 1.0", COEFF, steps, warm, 1e-5, 1))]
    width = {tag: simd_width(exe) for tag, exe in builds}
    rows = [[tag, n, steps, args.repeats, min(t), statistics.median(t), width[tag]]
            for tag, t in times.items()]
    for r in rows:
        print(f"{r[0]}: pair {r[4] * 1e9:.0f} ns per particle-step (median {r[5] * 1e9:.0f})")
    print(f"after / before: {rows[1][4] / rows[0][4]:.3f} (min), {rows[1][5] / rows[0][5]:.3f} (median)")
    write_csv("kernel_ab" + suffix,
              ["build", "N", "steps", "repeats", "pair_min_s_per_particle_step", "pair_median", "simd"],
              rows)


def bench_baselines(args):
    n, steps, warm = (500, 300, 100) if args.quick else (2000, 1500, 300)
    data = packing(n, 0.50)
    gran = "hooke 1e6 0.0 tangential linear_history 5e5 0.0 0.5 damping mass_velocity"
    # lubrough's neighbor range: max(r_i + r_j)(1 + cutoff/2) with radii up to 1.15 (5 %
    # polydisperse, 3 sigma) and cutoff 2
    lub_range = 4.6
    # LAMMPS' own lubrication (Ball-Melrose squeeze, log terms; no FLD, no volume-fraction
    # correction) over granular contacts, up to the same gap as lubrough's cutoff 2 (centre
    # distance 4 for two unit spheres); lubricate/poly needs newton off
    lubricate = f"lubricate/poly 2.002 {lub_range}"
    cases = [
        ("lubrough full model", "lubrough 1.0", COEFF, "on"),
        ("lubrough contact + friction only",
         "lubrough 1.0 normal no tangential no rolling no twisting no", COEFF, "on"),
        ("granular hooke + linear_history", "granular", "* * " + gran, "on"),
        ("granular hooke + linear_history, lubrough's neighbor range", "granular",
         f"* * {gran} cutoff {lub_range}", "on"),
        ("gran/hooke/history", "gran/hooke/history 1e6 5e5 0.0 0.0 0.5 1", "* *", "on"),
        ("lubrough full model, newton off", "lubrough 1.0", COEFF, "off"),
        ("lubricate/poly + granular overlay, newton off",
         "hybrid/overlay lubricate/poly 1.0 1 0 2.002 4.6 1 0 granular",
         (f"* * {lubricate}", f"* * granular {gran}"), "off"),
    ]
    rows = []
    for label, style, coeff, newton in cases:
        # every case at the benchmark's step 1e-5 if it stays finite there, else at the largest
        # smaller step that does (explicit lubrication: dt < m h_in / (6 pi eta a^2) ~ 1e-6 for one
        # pair at the inner cutoff, less with a dozen such neighbours)
        dts = (1e-5, 1e-6, 1e-7, 3e-8, 1e-8)
        dt = stable_dt(data, style, coeff, steps, warm, dts, newton)
        if dt is None:
            print(f"{label:45s} unstable at every time step of {dts}")
            rows.append([label, style, n, steps, 0, "unstable"] + [float("nan")] * 4)
            continue
        t = time_point(data, style, coeff, steps, warm, dt, args.repeats, newton)
        pairs = [b for _, b in t]
        loops = [a for a, _ in t]
        rows.append([label, style, n, steps, args.repeats, dt, min(loops), statistics.median(loops),
                     min(pairs), statistics.median(pairs)])
        print(f"{label:45s} pair {min(pairs) * 1e9:8.1f} ns/particle-step at dt {dt:g}")
    write_csv("baselines" + ("_quick" if args.quick else ""),
              ["case", "pair_style", "N", "steps", "repeats", "dt", "loop_min_s_per_particle_step",
               "loop_median", "pair_min_s_per_particle_step", "pair_median"], rows)


# ---------------------------------------------------------------------------------------------
# accuracy versus cost: examples/in.shear with one setting changed at a time

BASE = {"N": 300, "strain": 1.5, "kappa": 1e7, "dtfrac": 0.8, "theta": 0.55, "cutlub": 2.0,
        "mu": 0.5, "Rep": 3e-3}
AXES = {
    "dtfrac": [0.4, 0.8, 1.0],
    "kappa": [1e6, 1e7, 3e7],
    "theta": [0.5, 0.55, 1.0],
    "cutlub": [1.0, 2.0],
    "N": [300, 600],
}
# the converged end of each axis (smallest dt, stiffest, largest N ...)
REFERENCE_END = {"dtfrac": 0.4, "kappa": 3e7, "theta": 1.0, "cutlub": 2.0, "N": 600}


def shear_point(params, workdir):
    """Run examples/in.shear; return the stress series (strain, eta_r, eta_22 per sample), the
    shear-phase loop time, steps, atoms and the collapse report."""
    # a private copy: LAMMPS reads its input while it runs, so the example may be edited meanwhile
    shutil.copy(REPO / "examples" / "in.shear", Path(workdir) / "in.shear")
    args = ["-in", "in.shear", "-var", "series", "yes", "-var", "seriesfile", "series.txt"]
    for k, v in params.items():
        args += ["-var", k, str(v)]
    log = run_lmp(args, workdir)
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms", log)
    loop, steps, atoms = loops[-1]
    data = []
    for line in (Path(workdir) / "series.txt").read_text().splitlines():
        if line.startswith("#"):
            continue
        v = [float(x) for x in line.split()]
        # columns: step strain sxyC sxyL sxxC sxxL syyC syyL szzC szzL collapsed floored
        #          extra-substeps fallbacks (per step, summed over pairs)
        extra = v[12:14] if len(v) >= 14 else [float("nan")] * 2
        data.append([v[1], 1.0 + v[2] + v[3], -(v[6] + v[7]), v[10], v[11]] + list(extra))
    m = re.findall(r"collapsed gap \(u < [0-9.e-]+ h_c\), (\d+) held", log)
    return np.array(data), float(loop), int(steps), int(atoms), log


def window_stats(series, strain, frac=0.5, nblocks=5):
    """Means and block-average errors of eta_r and eta_22 over the last frac of the strain."""
    sel = series[series[:, 0] >= (1.0 - frac) * strain]
    out = []
    for col in (1, 2):
        if len(sel) >= 2 * nblocks:
            out += list(block_average(sel[:, col], nblocks))
        else:   # too short for error bars (quick mode)
            out += [float(np.mean(sel[:, col])), float("nan")]
    return out + [float(np.mean(sel[:, 3]))]


def bench_accuracy(args):
    base = dict(BASE)
    phis = args.phi
    axes = AXES
    if args.quick:
        base.update({"N": 250, "strain": 0.02})
        axes = {"dtfrac": [0.5, 0.8], "theta": [0.55, 1.0]}
        phis = phis[:1]
    rows = []
    done = {}
    for phi in phis:
        for axis, values in axes.items():
            for val in values:
                params = dict(base, phi=phi)
                params[axis] = val
                key = tuple(sorted(params.items()))
                if key not in done:   # the base point is shared by every axis: run it once
                    with tempfile.TemporaryDirectory() as d:
                        t0 = time.time()
                        done[key] = shear_point(params, d) + (time.time() - t0,)
                series, loop, steps, atoms, log, wall = done[key]
                etar, detar, eta22, deta22, ncoll = window_stats(series, params["strain"])
                strain_time = loop / params["strain"]
                rows.append([phi, axis, val, params["N"], params["strain"], etar, detar, eta22, deta22,
                             ncoll, loop, strain_time, loop / (steps * atoms), wall])
                print(f"phi {phi} {axis}={val}: eta_r {etar:.3g} +- {detar:.2g}, eta_22 {eta22:.3g} "
                      f"+- {deta22:.2g}, {strain_time:.1f} s per strain")
                # the averaging window: from the base run, windows of 1/4, 1/2, 3/4 of the strain
                if axis == "dtfrac" and val == base["dtfrac"]:
                    for frac in (0.25, 0.5, 0.75):
                        e1, de1, e2, de2, nc = window_stats(series, params["strain"], frac)
                        rows.append([phi, "window", frac, params["N"], params["strain"], e1, de1, e2, de2,
                                     nc, loop * frac, strain_time, loop / (steps * atoms), wall])
    header = ["phi", "axis", "value", "N", "strain", "eta_r", "eta_r_err", "eta_22", "eta_22_err",
              "collapsed_pairs_mean", "loop_s", "s_per_unit_strain", "s_per_particle_step", "wall_s"]
    name = "accuracy" + ("_quick" if args.quick else "")
    # the rows of the other volume fractions stay (each phi is its own campaign of runs)
    kept = [r for r in read_csv_rows(name, header) if float(r[0]) not in [float(p) for p in phis]]
    write_csv(name, header, kept + rows)


# inertia and stiffness: examples/in.shear at its automatic step, St and k~ varied one at a time

INERTIA_BASE = {"N": 1000, "strain": 1.5, "kappa": 1e7, "Rep": 3e-3, "mu": 0.5, "cutlub": 2.0}
INERTIA_AXES = {"Rep": [3e-2, 1e-2, 3e-3, 1e-3], "kappa": [3e6, 3e7, 1e8]}
INERTIA_PHIS = [0.50, 0.45, 0.55]
INERTIA_HEADER = ["phi", "axis", "value", "N", "strain", "Rep", "kappa", "dt", "eta_r", "eta_r_err",
                  "eta_22", "eta_22_err", "eta_33", "eta_33_err", "loop_s", "s_per_unit_strain",
                  "s_per_particle_step"]


def bench_inertia(args):
    """eta_r, eta_22, eta_33 against the cost of a unit of strain when the Stokes number St = Re_p
    and the stiffness k~ = k_n/(eta gdot a) change one at a time around (St 3e-3, k~ 1e7), at
    examples/in.shear's automatic step (fix lubrough/timestep 0.8), N = 1000, the last half of 1.5
    strain units averaged (block-averaged errors). Cheapest points first, one phi after the other
    (phi 0.50, the examples' default, first); resumable, and safe to run side by side (one phi per
    process): rows already in inertia.csv are kept."""
    base = dict(INERTIA_BASE)
    axes, phis = INERTIA_AXES, args.phi_inertia
    if args.quick:
        base.update({"N": 250, "strain": 0.02})
        axes, phis = {"Rep": [1e-2, 3e-3]}, phis[:1]
    name = "inertia" + ("_quick" if args.quick else "")
    for phi in phis:
        points = {}
        for axis, values in axes.items():
            for val in values:
                p = dict(base, phi=phi)
                p[axis] = val
                points[(axis, val)] = p
        # cost per unit strain ~ N sqrt(k~/St): the cheap points first (or only those asked for)
        order = sorted(points, key=lambda k: np.sqrt(points[k]["kappa"] / points[k]["Rep"]))
        if args.inertia_only:
            wanted = {(a, float(v)) for a, v in (w.split("=") for w in args.inertia_only)}
            order = [k for k in order if (k[0], float(k[1])) in wanted]
        for axis, val in order:
            p = points[(axis, val)]
            rows = read_csv_rows(name, INERTIA_HEADER)    # another process may have added rows
            have = [r for r in rows if float(r[0]) == phi and float(r[5]) == p["Rep"]
                    and float(r[6]) == p["kappa"] and int(r[3]) == p["N"]]
            if have:
                if not any(r[1] == axis and float(r[2]) == val for r in have):
                    add_row_locked(name, INERTIA_HEADER, [str(phi), axis, str(val)] + have[0][3:])
                continue
            with tempfile.TemporaryDirectory() as d:
                _, loop, steps, atoms, log = shear_point(p, d)
                raw = np.loadtxt(Path(d) / "series.txt", comments="#", ndmin=2)
            dt = float(re.findall(r"Fix lubrough/timestep: time step ([0-9.eE+-]+)", log)[-1])
            # columns: step strain sxyC sxyL sxxC sxxL syyC syyL szzC szzL ...
            series = np.column_stack([raw[:, 1], 1.0 + raw[:, 2] + raw[:, 3], -(raw[:, 6] + raw[:, 7]),
                                      -(raw[:, 8] + raw[:, 9])])
            stats = []
            sel = series[series[:, 0] >= 0.5 * p["strain"]]
            for col in (1, 2, 3):
                if len(sel) >= 10:
                    stats += list(block_average(sel[:, col], 5))
                else:
                    stats += [float(np.mean(sel[:, col])), float("nan")]
            row = [phi, axis, val, p["N"], p["strain"], p["Rep"], p["kappa"], dt] + stats + \
                  [loop, loop / p["strain"], loop / (steps * atoms)]
            add_row_locked(name, INERTIA_HEADER, [str(x) for x in row])
            print(f"phi {phi} {axis}={val}: dt {dt:.3g}, eta_r {stats[0]:.4g} +- {stats[1]:.2g}, eta_22 "
                  f"{stats[2]:.4g} +- {stats[3]:.2g}, eta_33 {stats[4]:.4g} +- {stats[5]:.2g}, "
                  f"{loop / p['strain']:.0f} s per unit strain", flush=True)


def read_csv_rows(name, header):
    """Rows of an earlier results file with the same columns (none if absent or different)."""
    path = RESULTS / f"{name}.csv"
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    if not rows or rows[0] != header:
        return []
    return rows[1:]


def shear_dt(dtfrac, kappa, rep=3e-3):
    """examples/in.shear's time step (dtfrac x its stable-step estimate) for eta = gdot = a = 1."""
    m = 4.0 / 3.0 * np.pi * rep * 0.85 ** 3
    return dtfrac * 0.4 * np.sqrt(m / (3.5 * 0.5 * kappa + 2.5 * 0.5 * kappa))


def bench_accuracy_cost(args):
    """The cost of every accuracy setting, timed with repeats: short sheared runs of in.bench on a
    packing at the setting's phi and N with the setting's pair style, coefficients and time step
    (the long accuracy runs give the answers; their single loop times are not the cost figures)."""
    name = "accuracy" + ("_quick" if args.quick else "")
    header = ["phi", "axis", "value", "N", "strain", "eta_r", "eta_r_err", "eta_22", "eta_22_err",
              "collapsed_pairs_mean", "loop_s", "s_per_unit_strain", "s_per_particle_step", "wall_s"]
    rows = read_csv_rows(name, header)
    if not rows:
        sys.exit(f"no {name}.csv: run bench/run.py accuracy first")
    steps, warm = (100, 50) if args.quick else (1000, 300)
    out, seen = [], {}
    for r in rows:
        phi, axis, val = float(r[0]), r[1], float(r[2])
        if axis == "window":
            continue
        p = dict(BASE, phi=phi)
        p[axis] = int(val) if axis == "N" else val
        if args.quick:
            p["N"] = min(int(p["N"]), 250)
        key = tuple(sorted(p.items()))
        if key in seen:
            out.append([phi, axis, r[2]] + seen[key])
            continue
        data = packing(int(p["N"]), round(phi, 3))
        dt = shear_dt(p["dtfrac"], p["kappa"])
        style = f"lubrough 1.0 theta {p['theta']} cutoff {p['cutlub']}"
        coeff = f"1 1 kn {p['kappa']} ktratio 0.5 mu {p['mu']} eps 1e-3"
        t = time_point(data, style, coeff, steps, warm, dt, args.repeats)
        loops = [a for a, _ in t]
        mn, md = min(loops), statistics.median(loops)
        seen[key] = [int(p["N"]), dt, args.repeats, mn, md, mn * int(p["N"]) / dt, md * int(p["N"]) / dt]
        out.append([phi, axis, r[2]] + seen[key])
        print(f"phi {phi} {axis}={r[2]}: {mn * 1e9:.0f} ns per particle-step (median {md * 1e9:.0f}), "
              f"{mn * int(p['N']) / dt:.1f} s per unit strain")
    write_csv("accuracy_cost" + ("_quick" if args.quick else ""), ["phi", "axis", "value", "N", "dt", "repeats",
                               "loop_min_s_per_particle_step", "loop_median_s_per_particle_step",
                               "s_per_unit_strain_min", "s_per_unit_strain_median"], out)


# ---------------------------------------------------------------------------------------------
# the stability limit of the time step

DT_PHIS = [0.40, 0.45, 0.50, 0.55, round(0.995 * 0.58, 4)]
#: packings per phi (bench/in.pack's seed): the limit is set by rare events of a packing, so one
#: packing per phi cannot tell the estimate's error from the scatter of the limit
DT_SEEDS = [9127, 4711]
DT_HEADER = ["phi", "N", "kappa", "seed", "rung", "dt", "steps", "finite", "estimate_bound",
             "estimate_engaged", "estimate_min", "loop_s"]
DT_EVERY = 100    # steps between the refreshed estimates of fix lubrough/timestep ... every


def dt_rows(name):
    """The dt-limit results as dicts (numbers converted; finite a bool)."""
    out = []
    for r in read_csv_rows(name, DT_HEADER):
        d = dict(zip(DT_HEADER, r))
        for key in ("phi", "kappa", "dt", "estimate_bound", "estimate_engaged", "estimate_min", "loop_s"):
            d[key] = float(d[key]) if d[key] else float("nan")
        for key in ("N", "seed", "steps"):
            d[key] = int(d[key])
        # a rung k (dt = bound x 2^(k/4)) is an integer, or a half rung of the refinement
        k = float(d["rung"])
        d["rung"] = int(k) if k.is_integer() else k
        d["finite"] = d["finite"] == "True"
        out.append(d)
    return out


def add_row_locked(name, header, row):
    """Append one row to bench/results/<name>.csv under a lock, re-reading the file first, so that
    two bench processes (e.g. one phi each, side by side) do not lose each other's rows."""
    import fcntl
    RESULTS.mkdir(exist_ok=True)
    with open(RESULTS / f".{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        rows = read_csv_rows(name, header)
        rows.append(row)
        write_csv(name, header, rows)


def series_file(sdir, phi, kappa, seed, k):
    """The stress series of one rung (the stiffness in the name only where it is not 1e7)."""
    tag = "" if kappa == 1e7 else f"_kappa{kappa:g}"
    return Path(sdir) / f"phi{phi}{tag}_s{seed}_k{k}.txt"


def dtlimit_point(data, dt, kappa, strain, workdir, estimates=False):
    """One sheared run of bench/in.dtlimit; (finite, series array, log) where series columns are
    strain, sigma_xy, sigma_yy, sigma_zz, contacts (block averages over 0.01 strain). With
    ``estimates`` the refreshed estimate is written to <workdir>/estimates.txt as well."""
    args = ["-in", str(HERE / "in.dtlimit"), "-var", "data", str(data), "-var", "dt", repr(dt),
            "-var", "kappa", str(kappa), "-var", "strain", str(strain), "-var", "series", "series.txt",
            "-var", "fixevery", str(DT_EVERY), "-var", "estimates", "1" if estimates else "0"]
    try:
        log = run_lmp(args, workdir, fatal=False)
    except RunFailed as e:
        return False, None, str(e)
    series = np.loadtxt(Path(workdir) / "series.txt", comments="#", ndmin=2)
    finite = bool(np.all(np.isfinite(series)))
    return finite, series[:, 1:], log


def series_deviation(a, b, early=0.5):
    """How far run a is from run b (the dt/2 run), relative to the mean magnitude of b's series:
    the largest of (1) the mean sigma_xy and sigma_yy over the whole strain and (2) their series
    over the first ``early`` of it. Later, trajectories of a sheared suspension decorrelate (a
    single contact event at a slightly different strain moves the series by a few percent while
    the means agree to 0.1 %), so the series are compared only where they are still one
    trajectory; both sampled at the same strains."""
    n = min(len(a), len(b))
    ne = max(1, int(round(early * n)))
    out = 0.0
    for col in (1, 2):
        ref = b[:n, col]
        scale = np.mean(np.abs(ref))
        out = max(out, abs(np.mean(a[:n, col]) - np.mean(ref)) / scale,
                  float(np.max(np.abs(a[:ne, col] - ref[:ne]))) / scale)
    return out


def dtlimit_setup_log(data, kappa, dt):
    """The log of bench/in.dtlimit run for 0 strain at step dt: the estimates pair lubrough and
    fix lubrough/timestep print at the start of the shear."""
    with tempfile.TemporaryDirectory() as d:
        return run_lmp(["-in", str(HERE / "in.dtlimit"), "-var", "data", str(data), "-var", "dt",
                        repr(dt), "-var", "kappa", str(kappa), "-var", "strain", "0"], d)


#: the constant C of pair lubrough's estimate dt = C min_i sqrt(m_i/K_i): this build's (from its
#: source) and the one before its calibration against bench/run.py dt-limit, with the date from
#: which results files carry the calibrated one
C_BEFORE_CALIBRATION = 0.8 * math.sqrt(2.0)
CALIBRATED_FROM = "2026-12-17 08:30"


def estimate_constant(machine=None):
    """C of the build that wrote a results file (its machine-and-date line; None: this build)."""
    m = re.search(r"(\d{4}-\d\d-\d\d \d\d:\d\d) UTC", machine or "")
    if m and m.group(1) < CALIBRATED_FROM:
        return C_BEFORE_CALIBRATION
    src = (REPO / "src" / "USER-LUBROUGH" / "pair_lubrough.cpp").read_text()
    return float(re.search(r"DT_ENGAGED = ([0-9.]+);", src).group(1))


# the date from which fix lubrough/timestep caps the step (keyword bound, default 2.5)
BOUNDED_FROM = "2026-12-18 05:50"


def before_bound(machine):
    """Whether a results file (its machine-and-date line) was written before the cap of fix
    lubrough/timestep existed: its automatic steps are the uncapped estimate's."""
    m = re.search(r"(\d{4}-\d\d-\d\d \d\d:\d\d) UTC", machine or "")
    return bool(m) and m.group(1) < BOUNDED_FROM


def log_number(pattern, log):
    m = re.findall(pattern, log)
    return m[0] if m else ""


ENGAGED_RE = r"Fix lubrough/timestep: estimated stable step ([0-9.eE+-]+)"
MIN_RE = r"smallest estimated stable step of this run ([0-9.eE+-]+)"
BOUND_RE = r"bound for 12 fully engaged springs: ([0-9.eE+-]+)"


def bench_dt_limit(args):
    """Time steps 2^(k/4) times the bound estimate (k = 0, 1, ...) on sheared packings (DT_SEEDS
    per phi), until a run is lost or non-finite; the stability limit is the largest dt whose run is
    finite with stress series within 1 % of the run at dt/2 (4 rungs lower). Then, from the
    largest finite rung down, the dt/2 rungs the comparison needs are run too (negative k where
    the limit is below twice the bound) until a rung passes, and then the half rung above the
    one that passed (k + 1/2, with its dt/2 rung k - 7/2), so that the limit is resolved to
    2^(1/8) = 1.09x. Every run records the engaged-spring
    estimate at the start of the shear (its fixed point) and the smallest estimate of the run,
    refreshed every DT_EVERY steps at the run's step. Resumable, and safe to run side by side
    (e.g. --phi-dt split over two processes): rows already in bench/results/dt_limit.csv are
    kept."""
    n, strain = (250, 0.05) if args.quick else (300, 1.0)
    name = "dt_limit" + ("_quick" if args.quick else "")
    sdir = RESULTS / (name + "_series")
    sdir.mkdir(parents=True, exist_ok=True)
    phis = [0.50] if args.quick else args.phi_dt
    seeds = DT_SEEDS[:1] if args.quick else args.dt_seeds
    for phi, kappa, seed in ((p, k, s) for p in phis for k in args.dt_kappa for s in seeds):
        data = packing(n, phi, seed)
        done = {r["rung"]: r for r in dt_rows(name)
                if r["phi"] == phi and r["N"] == n and r["seed"] == seed and r["kappa"] == kappa}
        base = None
        for k, r in done.items():
            base = r["dt"] / 2.0 ** (k / 4.0)

        def rung(k):
            nonlocal base
            if base is None:
                # the bound estimate the pair prints, from a run 0 at a nominal step
                base = float(re.search(BOUND_RE, dtlimit_setup_log(data, kappa, 1e-6)).group(1))
            with tempfile.TemporaryDirectory() as d:
                dt = base * 2.0 ** (k / 4.0)
                t0 = time.time()
                finite, series, log = dtlimit_point(data, dt, kappa, strain, d)
                wall = time.time() - t0
                if finite:
                    np.savetxt(series_file(sdir, phi, kappa, seed, k), series,
                               header="strain sigma_xy sigma_yy sigma_zz contacts")
            row = [str(x) for x in (phi, n, kappa, seed, k, dt, round(strain / dt), finite,
                                    log_number(BOUND_RE, log), log_number(ENGAGED_RE, log),
                                    log_number(MIN_RE, log), round(wall, 1))]
            add_row_locked(name, DT_HEADER, row)
            done[k] = dict(zip(DT_HEADER, row), finite=finite, dt=dt)
            print(f"phi {phi} kappa {kappa:g} seed {seed} rung {k}: dt {dt:.4g} finite {finite} ({wall:.0f} s)", flush=True)

        # up the ladder to the first lost rung
        for k in range(0, 17):
            if k not in done:
                rung(k)
            if not done[k]["finite"]:
                break
        # down from the largest finite rung: each needs its dt/2 rung; stop at the first pass
        # of the statistical criterion (the 1 % of the means cannot pass at phi >= 0.55)
        finite_k = sorted((kk for kk, r in done.items() if r["finite"]), reverse=True)
        for k in finite_k:
            if k - 4 not in done:
                rung(k - 4)
            if not done[k - 4]["finite"]:
                continue
            a = np.loadtxt(series_file(sdir, phi, kappa, seed, k), ndmin=2)
            b = np.loadtxt(series_file(sdir, phi, kappa, seed, k - 4), ndmin=2)
            z, early = statistical_deviation(a, b)
            if early <= 0.01 and not (z >= 3.0):    # criterion B (z is nan in quick runs)
                print(f"phi {phi} kappa {kappa:g} seed {seed}: limit at rung {k} (dt {done[k]['dt']:.4g})", flush=True)
                # the half rung above it (2^(1/8) = 1.09x) and its dt/2 rung: the limit to that
                # resolution (dt_limit_table takes the largest passing rung)
                if k + 1 in done and isinstance(k, int):
                    for kk in (k + 0.5, k - 3.5):
                        if kk not in done:
                            rung(kk)
                        if not done[kk]["finite"]:
                            break
                break


def bench_dt_estimate(args):
    """The engaged-spring estimate at its fixed point (fix lubrough/timestep 1.0 reset no) and the
    bound, at the start of the shear of each dt-limit packing."""
    name = "dt_limit" + ("_quick" if args.quick else "")
    out = []
    for phi, n, kappa, seed in sorted({(r["phi"], r["N"], r["kappa"], r["seed"]) for r in dt_rows(name)}):
        log = dtlimit_setup_log(packing(n, phi, seed), kappa, 1e-6)
        eng = float(re.search(ENGAGED_RE, log).group(1))
        bound = float(re.search(BOUND_RE, log).group(1))
        out.append([phi, n, kappa, seed, bound, eng])
        print(f"phi {phi} seed {seed}: bound {bound:.4g}, engaged estimate {eng:.4g}")
    write_csv("dt_estimate" + ("_quick" if args.quick else ""),
              ["phi", "N", "kappa", "seed", "bound", "engaged_fixed_point"], out)


def bench_dt_calibrate(args):
    """The constant of pair lubrough's estimate, dt = C sqrt(m/K(dt)), that the dt-limit runs
    allow: per run, L / sqrt(m/K(L)) with L its limit (criterion B) and K the engaged stiffness at
    the start of its shear at the step L (from the estimate E the pair prints at time step L and the
    build's own C: sqrt(m/K) = E/C). C at or below the smallest keeps the fixed point of fix
    lubrough/timestep at or below every measured limit."""
    name = "dt_limit" + ("_quick" if args.quick else "")
    c_build = estimate_constant()
    out = []
    for (phi, kappa, seed), v in dt_limit_table(name).items():
        if v["limit_stat"] is None:
            continue
        n = next(iter(v["rows"].values()))["N"]
        lim = v["rows"][v["limit_stat"]]["dt"]
        log = dtlimit_setup_log(packing(n, phi, seed), kappa, lim)
        est = float(re.search(r"from the springs engaged: ([0-9.eE+-]+) \(at time step", log).group(1))
        ratio = lim / (est / c_build)
        out.append([phi, n, kappa, seed, lim, est, c_build, ratio])
        print(f"phi {phi} kappa {kappa:g} seed {seed}: L {lim:.4g}, L / sqrt(m/K(L)) = {ratio:.3f}")
    write_csv("dt_calibration" + ("_quick" if args.quick else ""),
              ["phi", "N", "kappa", "seed", "limit", "estimate_at_limit", "C_build", "limit_over_sqrt_m_K"],
              out)


DT_TRACK_HEADER = ["phi", "N", "kappa", "seed", "limit", "refreshes", "first", "median", "mean",
                   "smallest"]


def bench_dt_track(args):
    """How the estimate tracks the limit during a run: each dt-limit packing's limit run (criterion
    B) again at its step L, with the estimate refreshed every DT_EVERY steps and written each time
    (fix lubrough/timestep ... every, its 4th value); per run the first, median, mean and smallest
    refreshed estimate. The limit over each of them, and their spread over the packings, say
    which statistic of the sheared state the limit follows."""
    name = "dt_limit" + ("_quick" if args.quick else "")
    strain = 0.05 if args.quick else 1.0    # as the dt-limit runs
    out = []
    for (phi, kappa, seed), v in dt_limit_table(name).items():
        if v["limit_stat"] is None:
            continue
        r = v["rows"][v["limit_stat"]]
        lim, n = r["dt"], r["N"]
        with tempfile.TemporaryDirectory() as d:
            finite, _, log = dtlimit_point(packing(n, phi, seed), lim, kappa, strain, d, estimates=True)
            if not finite:
                sys.exit(f"bench dt-track: the limit run of phi {phi} kappa {kappa:g} seed {seed} is "
                         f"not finite this time:\n{log[-2000:]}")
            est = np.loadtxt(Path(d) / "estimates.txt", comments="#", ndmin=2)[:, 1]
        est = est[est > 0.0]    # before the first refresh the value is 0
        if not len(est):
            continue
        row = [phi, n, kappa, seed, lim, len(est), est[0], float(np.median(est)), float(np.mean(est)),
               float(est.min())]
        out.append(row)
        print(f"phi {phi} kappa {kappa:g} seed {seed}: L {lim:.4g}, L / median refreshed "
              f"{lim / row[7]:.3f} ({len(est)} refreshes)", flush=True)
    write_csv("dt_track" + ("_quick" if args.quick else ""), DT_TRACK_HEADER, out)


def statistical_deviation(a, b, early=0.1, nblocks=5):
    """The statistical criterion of the dt-limit: (largest |mean_a - mean_b| over the combined
    block-average error of sigma_xy and sigma_yy over the whole strain, largest deviation of
    their series over its first ``early``, relative to b's mean magnitude). Within its first
    0.1 strain unit a run is still one trajectory with its dt/2 run, so the early series measure
    the integration error; the means are compared within their statistical errors, since later
    the trajectories decorrelate (at phi >= 0.55 and N = 300 the means of two runs then differ
    by a few percent whatever the step)."""
    n = min(len(a), len(b))
    ne = max(1, int(round(early * n)))
    z = dev = 0.0
    for col in (1, 2):
        dev = max(dev, float(np.max(np.abs(a[:ne, col] - b[:ne, col]))) / np.mean(np.abs(b[:n, col])))
        if n < 2 * nblocks:    # too short for error bars (quick mode): the means are not compared
            z = float("nan")
            continue
        ma, ea = block_average(a[:n, col], nblocks)
        mb, eb = block_average(b[:n, col], nblocks)
        z = max(z, abs(ma - mb) / max(math.hypot(ea, eb), 1e-300))
    return z, dev


def dt_limit_table(name="dt_limit"):
    """Per (phi, kappa, seed), from bench/results/<name>.csv and its series: the limit by the issue's
    criterion (largest finite rung whose series are within 1 % of its dt/2 rung,
    series_deviation) and by the statistical one (statistical_deviation: means within 3 combined
    standard errors, the first 0.1 strain within 1 %), with the deviations, the first lost rung,
    the estimate at the start of the shear and the smallest refreshed estimate of the limit's
    run."""
    rows = dt_rows(name)
    sdir = RESULTS / (name + "_series")
    out = {}
    for phi, kappa, seed in sorted({(r["phi"], r["kappa"], r["seed"]) for r in rows}):
        rr = {r["rung"]: r for r in rows if r["phi"] == phi and r["seed"] == seed and r["kappa"] == kappa}
        devs, stat, limit, limit_stat = {}, {}, None, None
        for k, r in sorted(rr.items()):
            if not r["finite"] or (k - 4) not in rr or not rr[k - 4]["finite"]:
                continue
            a = np.loadtxt(series_file(sdir, phi, kappa, seed, k), ndmin=2)
            b = np.loadtxt(series_file(sdir, phi, kappa, seed, k - 4), ndmin=2)
            devs[k] = series_deviation(a, b)
            stat[k] = statistical_deviation(a, b)
            if devs[k] <= 0.01:
                limit = k
            if not (stat[k][0] >= 3.0) and stat[k][1] <= 0.01:    # nan: too short for errors
                limit_stat = k
        lost = [k for k, r in rr.items() if not r["finite"]]
        eng = [r["estimate_engaged"] for r in rr.values() if np.isfinite(r["estimate_engaged"])]
        out[(phi, kappa, seed)] = dict(rows=rr, devs=devs, stat=stat, limit=limit, limit_stat=limit_stat,
                                lost=min(lost) if lost else None,
                                engaged=eng[0] if eng else float("nan"))
    return out


# ---------------------------------------------------------------------------------------------
# scaling with N and with ranks

def bench_scaling(args):
    sizes = [250, 500] if args.quick else [500, 1000, 2000, 5000, 10000]
    steps, warm = (100, 50) if args.quick else (300, 100)
    rows = []
    for n in sizes:
        data = packing(n, 0.50)
        t = time_point(data, "lubrough 1.0", COEFF, steps, warm, 1e-5, args.repeats)
        loops = [a for a, _ in t]
        rows.append(["1 rank", n, min(loops), statistics.median(loops)])
        print(f"N {n}: {min(loops) * 1e9:.1f} ns per particle-step")
    nbig = sizes[-1]
    data = packing(nbig, 0.50)
    for nproc in (1, 2):
        times, shares = [], []
        for _ in range(args.repeats):
            with tempfile.TemporaryDirectory() as d:
                log = run_mpi(nproc, bench_args(data, "lubrough 1.0", COEFF, steps, warm, 1e-5), d)
            loop, pair, nsteps, natoms = parse_timing(log)
            times.append(loop)
            shares.append(timing_shares(log))
        best = int(np.argmin(times))
        sh = shares[best]
        rows.append([f"{nproc} ranks", nbig, min(times) / (steps * nbig), statistics.median(times) / (steps * nbig),
                     sh.get("Pair", 0), sh.get("Neigh", 0), sh.get("Comm", 0)])
        print(f"N {nbig} on {nproc} ranks: loop {min(times):.3f} s; shares {sh}")
    write_csv("scaling" + ("_quick" if args.quick else ""),
              ["case", "N", "loop_min_s_per_particle_step", "loop_median", "pair_percent", "neigh_percent",
               "comm_percent"], rows)


def run_mpi(nproc, args, cwd):
    if nproc == 1:
        return run_lmp(args, cwd)
    env = dict(os.environ, OMP_NUM_THREADS="1", OMPI_ALLOW_RUN_AS_ROOT="1",
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
    cmd = ["mpirun", "-np", str(nproc), str(LMP), "-log", "log.lammps", "-screen", "none", "-nocite"] + args
    res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True)
    log = (Path(cwd) / "log.lammps").read_text()
    if res.returncode != 0:
        sys.exit(f"mpirun failed:\n{res.stderr[-2000:]}{log[-2000:]}")
    return log


def timing_shares(log):
    """Percent of the loop time per section of the last LAMMPS timing breakdown."""
    out = {}
    block = log[log.rfind("MPI task timing breakdown"):]
    for name in ("Pair", "Neigh", "Comm", "Modify", "Output", "Other"):
        m = re.search(rf"^{name}\s+\|.*\|\s*([0-9.]+)\s*$", block, re.M)
        if m:
            out[name] = float(m.group(1))
    return out


# ---------------------------------------------------------------------------------------------
# the race with Yade 2023.02a (Debian's yade; installed here only when this subcommand runs)

YADE_HEADER = ["code", "ranks", "phi", "N", "dt_source", "dt", "pairs_in_range", "repeats",
               "min_s_per_particle_step", "median_s_per_particle_step", "min_s_per_strain", "sxy", "syy"]
RACE = dict(E=1e7, ktratio=0.5, mu=0.5, eps=1e-3, cutlub=2.0, theta=0.55)
# the factor of fix lubrough/timestep the examples use: examples/in.shear's default dtfactor
DT_FACTOR = float(re.search(r"^variable\s+dtfactor\s+index\s+(\S+)",
                            (REPO / "examples" / "in.shear").read_text(), re.M).group(1))
# and its cap (fix lubrough/timestep bound): examples/in.shear's default dtbound
DT_BOUND = float(re.search(r"^variable\s+dtbound\s+index\s+(\S+)",
                           (REPO / "examples" / "in.shear").read_text(), re.M).group(1))


def ensure_yade():
    """Debian's yade (2023.02a on Debian 12), installed with apt-get if it is missing."""
    if shutil.which("yade"):
        return "yade"
    sudo = [] if os.geteuid() == 0 else ["sudo"]
    print("bench yade: installing Debian's yade (apt-get install yade)", flush=True)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    for cmd in (sudo + ["apt-get", "update", "-qq"],
                sudo + ["apt-get", "install", "-y", "-qq", "--no-install-recommends", "yade"]):
        if subprocess.run(cmd, env=env).returncode != 0:
            sys.exit(f"bench yade: {' '.join(cmd)} failed")
    return "yade"


def read_spheres(data):
    """Box lengths (orthogonal box) and (x, y, z, r) of a LAMMPS sphere data file."""
    lines = Path(data).read_text().splitlines()
    box, atoms = [], []
    for i, line in enumerate(lines):
        w = line.split()
        if len(w) == 4 and w[2] in ("xlo", "ylo", "zlo"):
            box.append(float(w[1]) - float(w[0]))
        if w and w[0] == "Atoms":
            j = i + 2
            while j < len(lines) and lines[j].strip():
                a = lines[j].split()
                atoms.append([float(a[4]), float(a[5]), float(a[6]), 0.5 * float(a[2])])
                j += 1
            break
    return np.array(box), np.array(atoms)


def pairs_in_range(data, cutoff):
    """The geometric count of pairs with u_n < cutoff * (r_i + r_j)/2 (periodic, orthogonal box)."""
    from scipy.spatial import cKDTree
    box, a = read_spheres(data)
    x, r = np.mod(a[:, :3], box), a[:, 3]
    pairs = cKDTree(x, boxsize=box).query_pairs(r.max() * (2.0 + cutoff), output_type="ndarray")
    d = x[pairs[:, 0]] - x[pairs[:, 1]]
    d -= box * np.round(d / box)
    ri, rj = r[pairs[:, 0]], r[pairs[:, 1]]
    return int(np.sum(np.linalg.norm(d, axis=1) - ri - rj < 0.5 * cutoff * (ri + rj)))


def race_ours(data, nproc, dt, warm, steps, fixdt=0.0):
    """(s per particle-step of the timed run, dt, sxy, syy) of bench/in.race."""
    args = ["-in", str(HERE / "in.race"), "-var", "data", str(data), "-var", "dt", repr(dt),
            "-var", "warm", str(warm), "-var", "steps", str(steps), "-var", "fixdt", str(fixdt)]
    for k, v in RACE.items():
        args += ["-var", k, str(v)]
    with tempfile.TemporaryDirectory() as d:
        log = run_mpi(nproc, args, d)
    loop, _, nsteps, natoms = parse_timing(log)
    m = re.search(r"^RACE_RESULT dt (\S+) sxy (\S+) syy (\S+)", log, re.M)
    return loop / (nsteps * natoms), float(m.group(1)), float(m.group(2)), float(m.group(3))


def race_yade(yade, data, dt, warm, steps, mode):
    cmd = [yade, "-j1", "-n", "-x", str(HERE / "yade_shear.py"), str(data)] + \
          [str(RACE[k]) for k in ("E", "ktratio", "mu", "eps", "cutlub", "theta")] + \
          [repr(dt), str(warm), str(steps), mode]
    with tempfile.TemporaryDirectory() as d:
        res = subprocess.run(cmd, cwd=d, env=dict(os.environ, OMP_NUM_THREADS="1"),
                             capture_output=True, text=True)
    m = re.search(r"^YADE_RESULT (.*)$", res.stdout, re.M)
    if res.returncode != 0 or not m:
        sys.exit(f"bench yade: {' '.join(cmd)} failed:\n{res.stdout[-2000:]}{res.stderr[-2000:]}")
    return json.loads(m.group(1))


def bench_yade(args):
    """The same packing and the same physics in pair lubrough and in Yade 2023.02a, one core each
    (and ours on 2 MPI ranks), timed alternately in one run: per particle-step at one common step
    (ours from fix lubrough/timestep at DT_FACTOR), and per unit strain with each code at its own
    automatic step (Yade: GlobalStiffnessTimeStepper, safety 0.8). Before timing anything, Yade's
    interaction count in a fresh scene must equal the geometric count of pairs in range."""
    yade = ensure_yade()
    # (N, phi, with Yade): Yade on the N = 1000 packings; ours alone at N = 10^4
    cases = [(300, 0.50, True)] if args.quick else [(1000, 0.45, True), (1000, 0.50, True),
                                                     (10000, 0.50, False)]
    warm, steps = (20, 100) if args.quick else (200, 2000)
    rows = []
    for n, phi, with_yade in cases:
        data = packing(n, phi)
        geo = pairs_in_range(data, RACE["cutlub"])
        _, dt, _, _ = race_ours(data, 1, 1e-6, warm, 1, fixdt=DT_FACTOR)
        if with_yade:
            check = race_yade(yade, data, dt, 0, 0, "fixed")
            if check["pairs_at_start"] != geo:
                sys.exit(f"bench yade: the Yade scene has {check['pairs_at_start']} interactions, the "
                         f"packing {geo} pairs in range (N {n}, phi {phi}): Yade's collider missed "
                         "pairs; not timing")
        res = {k: [] for k in ("ours1", "ours2", "yade", "yade_gsts")}
        for _ in range(args.repeats):
            res["ours1"].append(race_ours(data, 1, dt, warm, steps))
            res["ours2"].append(race_ours(data, 2, dt, warm, steps))
            if not with_yade:
                continue
            y = race_yade(yade, data, dt, warm, steps, "fixed")
            res["yade"].append((y["wall"] / (y["steps"] * y["atoms"]), y["dt"], y["sxy"], y["syy"]))
            y = race_yade(yade, data, dt, warm, steps, "gsts")
            res["yade_gsts"].append((y["wall"] / (y["steps"] * y["atoms"]), y["dt"], y["sxy"], y["syy"]))
        for key, code, ranks, src in (("ours1", "pair lubrough", 1, f"fix lubrough/timestep {DT_FACTOR}"),
                                      ("ours2", "pair lubrough", 2, f"fix lubrough/timestep {DT_FACTOR}"),
                                      ("yade", "Yade 2023.02a", 1, "the same as ours"),
                                      ("yade_gsts", "Yade 2023.02a", 1, "GlobalStiffnessTimeStepper 0.8")):
            t = [r[0] for r in res[key]]
            if not t:
                continue
            dtk = res[key][0][1]
            rows.append([code, ranks, phi, n, src, dtk, geo, len(t), min(t), statistics.median(t),
                         min(t) * n / dtk, res[key][0][2], res[key][0][3]])
            print(f"N {n} phi {phi} {code} {ranks} rank(s), dt {dtk:.4g} ({src}): "
                  f"{min(t) * 1e9:.0f} ns per particle-step, {min(t) * n / dtk:.0f} s per unit strain",
                  flush=True)
    write_csv("yade" + ("_quick" if args.quick else ""), YADE_HEADER, rows)


# the cross-check with Yade: both codes' stress series from one packing (tools/lubrough-validate)

SERIES_PARTS = ("NC", "SC", "NL", "SL")
SERIES_COLUMNS = ["strain"] + [f"{p}_{c}" for p in SERIES_PARTS for c in ("xx", "yy", "zz", "xy")]


def series_complete(path, strain):
    """Is the series file there and does it reach the strain (within one sample)?"""
    if not Path(path).exists():
        return False
    try:
        data = np.loadtxt(path, comments="#", ndmin=2)
    except ValueError:
        return False
    if data.shape[0] < 2:
        return False
    col = 1 if data.shape[1] == len(SERIES_COLUMNS) + 1 else 0   # ours: a step column first
    step = data[-1, col] - data[-2, col]
    return data[-1, col] >= strain - 1.5 * step


def bench_yade_series(args):
    """The stress series of pair lubrough and of Yade 2023.02a on one packing, at one time step
    (ours from fix lubrough/timestep at DT_FACTOR), the two runs side by side on one core each;
    files yade_series_<N>_<phi>_{ours,yade}.txt in --series-dir (a finished file is kept: a rerun
    resumes with what is missing). The Yade scene's interaction count is asserted first."""
    yade = ensure_yade()
    outdir = Path(args.series_dir or RESULTS).resolve()    # the two runs have other working dirs
    outdir.mkdir(parents=True, exist_ok=True)
    n = 300 if args.quick else args.series_n
    strain = 0.002 if args.quick else args.series_strain
    seed = args.series_seed
    for phi in args.phi:
        data = packing(n, phi, seed)
        geo = pairs_in_range(data, RACE["cutlub"])
        _, dt, _, _ = race_ours(data, 1, 1e-6, 1, 1, fixdt=DT_FACTOR)
        steps = int(round(strain / dt))
        every = max(1, int(round(0.01 / dt))) if not args.quick else 10
        # the bench's packing keeps the names of the first cross-checks; another one says its seed
        stem = f"yade_series_{n}_{phi:.3f}" + ("" if seed == PACK_SEED else f"_s{seed}")
        ours = outdir / f"{stem}_ours.txt"
        theirs = outdir / f"{stem}_yade.txt"
        meta = outdir / f"{stem}.json"
        if meta.exists() and not args.series_collect:
            # series of another time step (an earlier build's estimate) are not resumed or mixed
            # with this step's: they are set aside (git keeps the committed ones)
            prev = json.loads(meta.read_text()).get("dt")
            if prev is not None and abs(prev - dt) > 1e-9 * dt:
                for p in (outdir.glob(f"{stem}_ours*"), outdir.glob(f"{stem}_yade*")):
                    for q in p:
                        q.unlink()
                meta.unlink()
                print(f"bench yade-series: N {n} phi {phi}: the time step is {dt:.4g}, the stored "
                      f"series were run at {prev:.4g}: they are set aside and run again", flush=True)
        for path in (ours, theirs):     # a run that finished while its bench was cut
            part = Path(f"{path}.part")
            if not path.exists() and series_complete(part, strain):
                part.replace(path)
        if args.series_collect:         # only that, and the record of the settings
            old = json.loads(meta.read_text()) if meta.exists() else {}
            old.update(dict(N=n, phi=phi, seed=seed, dt=dt, steps=steps, every=every, strain=strain,
                            pairs_in_range=geo, parameters=RACE))
            meta.write_text(json.dumps(old, indent=1) + "\n")
            continue
        procs, t0 = [], time.time()
        if not series_complete(theirs, strain):
            check = race_yade(yade, data, dt, 0, 0, "fixed")
            if check["pairs_at_start"] != geo:
                sys.exit(f"bench yade-series: the Yade scene has {check['pairs_at_start']} interactions, "
                         f"the packing {geo} pairs in range (N {n}, phi {phi}): not running")
            cmd = [yade, "-j1", "-n", "-x", str(HERE / "yade_shear.py"), str(data)] + \
                  [str(RACE[k]) for k in ("E", "ktratio", "mu", "eps", "cutlub", "theta")] + \
                  [repr(dt), "0", str(steps), f"series:{theirs}.part:{every}"]
            ylog = open(Path(tempfile.mkdtemp(prefix="yade_series_")) / "yade.out", "w+")
            procs.append(("yade", theirs, subprocess.Popen(
                cmd, cwd=outdir, env=dict(os.environ, OMP_NUM_THREADS="1"),
                stdout=ylog, stderr=subprocess.STDOUT, text=True), ylog))
        if not series_complete(ours, strain):
            cargs = ["-in", str(HERE / "in.race"), "-var", "data", str(data), "-var", "dt", repr(dt),
                     "-var", "warm", "0", "-var", "steps", str(steps), "-var", "series",
                     f"{ours}.part", "-var", "every", str(every)]
            for k, v in RACE.items():
                cargs += ["-var", k, str(v)]
            wd = Path(tempfile.mkdtemp(prefix="race_series_"))
            olog = open(wd / "lmp.out", "w+")
            procs.append(("ours", ours, subprocess.Popen(
                [str(LMP), "-log", str(wd / "log.lammps"), "-screen", "none", "-nocite"] + cargs,
                cwd=wd, env=dict(os.environ, OMP_NUM_THREADS="1"), stdout=olog,
                stderr=subprocess.STDOUT, text=True), olog))
        walls, failed, ended = {}, [], {}
        while len(ended) < len(procs):          # each code's own end time (they run side by side)
            for code, _, proc, _ in procs:
                if code not in ended and proc.poll() is not None:
                    ended[code] = time.time() - t0
            time.sleep(1.0)
        for code, path, proc, logf in procs:
            logf.seek(0)
            out = logf.read()
            logf.close()
            if proc.returncode != 0:
                failed.append(f"{code} failed:\n{out[-3000:]}")
                continue
            Path(f"{path}.part").replace(path)
            walls[code] = round(ended[code], 1)
        old = json.loads(meta.read_text()) if meta.exists() else {}
        old.update(dict(N=n, phi=phi, seed=seed, dt=dt, steps=steps, every=every, strain=strain,
                        pairs_in_range=geo, parameters=RACE))
        old.update({f"wall_s_{k}": v for k, v in walls.items()})
        meta.write_text(json.dumps(old, indent=1) + "\n")
        if failed:     # what finished is kept: a rerun runs only the rest
            sys.exit("bench yade-series: " + "\n".join(failed))
        print(f"bench yade-series: N {n} phi {phi}: dt {dt:.4g}, {steps} steps; wall {walls} s",
              flush=True)


# ---------------------------------------------------------------------------------------------
# hard cases: near phi_m

def bench_hardcase(args):
    phim = 0.58
    fracs = [0.9, 0.95] if args.quick else [0.9, 0.95, 0.99, 0.995]
    n, strain = (250, 0.02) if args.quick else (500, 0.3)
    rows = []
    for f in fracs:
        params = dict(BASE, N=n, strain=strain, phi=round(f * phim, 4))
        with tempfile.TemporaryDirectory() as d:
            series, loop, steps, atoms, log = shear_point(params, d)
        sub = re.findall(r"^\s*\d+\s+\S+\s+\S+\s+\S+\s+\S+\s+\S+\s+(\S+)\s*$", log, re.M)
        m = re.search(r"smallest gap u/h_c = (\S+) this run; (\d+) pair-steps with a collapsed gap.*?, (\d+) held", log)
        umin, ncoll, nfloor = (float(m.group(1)), int(m.group(2)), int(m.group(3))) if m else (np.nan, 0, 0)
        substeps = float(np.nanmean(series[:, 5])) if len(series) else float("nan")
        fallbacks = float(np.nanmean(series[:, 6])) if len(series) else float("nan")
        rows.append([f, params["phi"], n, loop / (steps * atoms), loop / strain, ncoll / steps, nfloor / steps,
                     umin, substeps, fallbacks])
        print(f"phi/phi_m {f}: {loop / (steps * atoms) * 1e9:.0f} ns/particle-step, "
              f"collapsed {ncoll / steps:.1f} pairs/step, floor {nfloor / steps:.2f} pairs/step")
    write_csv("hardcase" + ("_quick" if args.quick else ""),
              ["phi_over_phim", "phi", "N", "s_per_particle_step", "s_per_unit_strain",
               "collapsed_pairs_per_step", "floor_pairs_per_step", "smallest_u_over_hc",
               "extra_substeps_per_step", "fallbacks_per_step"], rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("what", choices=["effects", "effects-ir", "baselines", "accuracy", "accuracy-cost",
                                     "scaling", "hardcase", "dt-limit", "dt-estimate", "dt-calibrate", "dt-track", "kernel-ab", "yade", "yade-series", "inertia", "all"])
    ap.add_argument("--phi-dt", type=float, nargs="+", default=DT_PHIS,
                    help="volume fractions of dt-limit (default: 0.40 0.45 0.50 0.55 0.995 phi_m)")
    ap.add_argument("--dt-seeds", type=int, nargs="+", default=DT_SEEDS,
                    help="packing seeds of dt-limit (default: %(default)s)")
    ap.add_argument("--dt-kappa", type=float, nargs="+", default=[1e7],
                    help="stiffnesses k_n / (eta gdot a) of dt-limit (default: %(default)s)")
    ap.add_argument("--phi", type=float, nargs="+", default=[0.50, 0.55])
    ap.add_argument("--phi-inertia", type=float, nargs="+", default=INERTIA_PHIS,
                    help="volume fractions of inertia (default: 0.50 0.45 0.55)")
    ap.add_argument("--inertia-only", nargs="+", default=None, metavar="AXIS=VALUE",
                    help="run only these points of inertia, e.g. kappa=1e8 Rep=1e-3")
    ap.add_argument("--series-n", type=int, default=1000, help="N of yade-series (default 1000)")
    ap.add_argument("--series-strain", type=float, default=3.0,
                    help="strain of yade-series (default 3)")
    ap.add_argument("--series-dir", default=None, help="where yade-series writes (default bench/results)")
    ap.add_argument("--series-seed", type=int, default=PACK_SEED,
                    help="packing seed of yade-series (default %(default)s, the bench's packing)")
    ap.add_argument("--series-collect", action="store_true",
                    help="yade-series: start nothing, keep what finished and record the settings")
    ap.add_argument("--quick", action="store_true", help="small and short (a smoke test, seconds)")
    ap.add_argument("--tag", default="", help="suffix of the results file (effects-ir, e.g. 'before' "
                    "with LUBROUGH_LMP set to another build; kernel-ab, e.g. the compared build)")
    ap.add_argument("--repeats", type=int, default=None)
    args = ap.parse_args()
    if args.repeats is None:
        args.repeats = 2 if args.quick else 5
    if not LMP.exists():
        sys.exit(f"{LMP} not found: build first (bash tools/build.sh)")
    if args.what in ("effects", "all"):
        bench_effects(args)
    if args.what in ("effects-ir", "all"):
        bench_effects_ir(args)
    if args.what in ("baselines", "all"):
        bench_baselines(args)
    if args.what in ("scaling", "all"):
        bench_scaling(args)
    if args.what in ("hardcase", "all"):
        bench_hardcase(args)
    if args.what in ("accuracy", "all"):
        bench_accuracy(args)
    if args.what in ("accuracy-cost", "all"):
        bench_accuracy_cost(args)
    if args.what in ("dt-limit", "all"):
        bench_dt_limit(args)
        bench_dt_estimate(args)
        bench_dt_calibrate(args)
        bench_dt_track(args)
    if args.what == "dt-estimate":
        bench_dt_estimate(args)
    if args.what == "dt-calibrate":
        bench_dt_calibrate(args)
    if args.what == "dt-track":
        bench_dt_track(args)
    if args.what == "kernel-ab":
        bench_kernel_ab(args)
    if args.what == "yade":
        bench_yade(args)
    if args.what == "yade-series":
        bench_yade_series(args)
    if args.what in ("inertia", "all"):
        bench_inertia(args)


if __name__ == "__main__":
    main()
