"""bench/run.py kernel-ab: another build against this one, the same trajectories and the pair time."""

import io
import os
import statistics
import sys
import tempfile
from pathlib import Path

import numpy as np

from . import common
from .common import COEFF, EFFECTS, bench_args, packing, run_lmp, simd_width, time_point, write_csv


def bench_kernel_ab(args):
    """The full model's pair time per particle-step of another build (LUBROUGH_LMP_BEFORE: its
    lmp, with its liblammps beside it) against this one, runs alternating in one bench run."""
    other = os.environ.get("LUBROUGH_LMP_BEFORE")
    if not other:
        sys.exit("kernel-ab: set LUBROUGH_LMP_BEFORE to the lmp of the build to compare with")
    n, steps, warm = (500, 100, 50) if args.quick else (2000, 1000, 200)
    data = packing(n, 0.50)
    mine = common.LMP
    builds = (("before", Path(other)), ("after", mine))

    def with_build(exe, fn):
        common.LMP = exe    # run_lmp and time_point read it at call time
        old = os.environ.get("LD_LIBRARY_PATH")
        os.environ["LD_LIBRARY_PATH"] = str(exe.parent)
        try:
            return fn()
        finally:
            common.LMP = mine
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
