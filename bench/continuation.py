#!/usr/bin/python3
"""How far a continued run is from the unsplit one (a measurement, not a test): for each effect set
of tests/lammps/test_continuation.py and 1 and 2 ranks, the largest relative difference of x, v
and f (each over its largest magnitude) after `run 300` + `run 300` and after `run 300` +
write_restart + read_restart + `run 300`, against `run 600`, and the relative jump of the
normal-lubrication virial c_W[20] from the end of one run to the setup of the next.

    LUBROUGH_LMP=build/lmp bench/continuation.py      (another build: its lmp)
"""

import os
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "lammps"))
os.environ.setdefault("LUBROUGH_LMP", str(REPO / "build" / "lmp"))
os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
os.environ.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")

import test_continuation as tc  # noqa: E402
from lubrough_testing import run_lmp  # noqa: E402


def worst(dev, cols):
    return max(dev[c] for c in cols)


def main():
    half = tc.NSTEPS // 2
    print(f"lmp: {os.environ['LUBROUGH_LMP']}")
    for name, eff in tc.EFFECTS.items():
        with tempfile.TemporaryDirectory() as tmp:
            base = Path(tmp)
            (base / "in.base").write_text(tc.BASE.replace("{effects}", eff))
            run_lmp(base / "in.base", 1, cwd=base)
            restart = base / "base.restart"
            for nprocs in (1, 2):
                d = base / f"np{nprocs}"
                d.mkdir()
                cont, rows_c, _ = tc.run_case(d, "cont", restart, f"run {tc.NSTEPS}\n", nprocs)
                split, rows_s, _ = tc.run_case(d, "split", restart, f"run {half}\nrun {half}\n",
                                               nprocs)
                _, _, dw = tc.run_case(d, "write", restart,
                                       f"run {half}\nwrite_restart mid.restart\n", nprocs)
                rest, _, _ = tc.run_case(d, "read", dw / "mid.restart", f"run {half}\n", nprocs)
                ds, dr = tc.max_rel(cont, split), tc.max_rel(cont, rest)
                at = rows_s[rows_s[:, 0] == rows_c[0, 0] + half]
                jump = abs(at[1, 3] - at[0, 3]) / abs(at[0, 3])
                xs, vs, fs = ("x", "y", "z"), ("vx", "vy", "vz"), ("fx", "fy", "fz")
                print(f"{name:6s} ranks {nprocs}: split x {worst(ds, xs):.1e} v {worst(ds, vs):.1e} "
                      f"f {worst(ds, fs):.1e} | restart x {worst(dr, xs):.1e} v {worst(dr, vs):.1e} "
                      f"f {worst(dr, fs):.1e} | W[20] jump at the boundary {jump:.1e}")


if __name__ == "__main__":
    main()
