"""bench/run.py effects and effects-ir: the cost of each effect of pair lubrough, timed and as
instruction counts."""

import os
import re
import statistics
import subprocess
import sys
import tempfile

from . import common
from .common import COEFF, EFFECTS, HERE, packing, simd_width, time_point, write_csv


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
            cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=cg.out", str(common.LMP),
                   "-log", "log.lammps", "-screen", "none", "-nocite", "-in", str(HERE / "in.bench"),
                   "-var", "data", str(data), "-var", "pairstyle", style, "-var", "paircoeff", COEFF,
                   "-var", "steps", str(steps), "-var", "warm", str(warm), "-var", "dt", "1e-5"]
            res = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True)
            if res.returncode != 0:
                if "Unrecognised instruction" in res.stderr:
                    sys.exit(f"effects-ir: valgrind cannot decode an instruction of {common.LMP} (valgrind "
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
                     pair_incl / ((steps + warm) * n), simd_width(common.LMP, valgrind=True)])
        print(f"{label:45s} {per:10.0f} instructions per particle-step ({pair / ((steps + warm) * n):.0f} in the pair style)")
    write_csv("effects_ir" + (f"_{args.tag}" if args.tag else "") + ("_quick" if args.quick else ""),
              ["effects", "pair_style", "N", "steps", "instructions_total", "instructions_pair",
               "instructions_per_particle_step", "pair_instructions_per_particle_step",
               "pair_inclusive_instructions_per_particle_step", "simd"], rows)
