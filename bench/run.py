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
import sys

from suites import accuracy, baselines, common, dt, effects, hardcase, inertia, kernel_ab, scaling, yade
from suites.common import PACK_SEED
from suites.dt import DT_PHIS, DT_SEEDS
from suites.inertia import INERTIA_PHIS
# what bench/report.py and tests/bench read as run.<name>
from suites.dt import DT_EVERY, before_bound, dt_limit_table, estimate_constant  # noqa: F401
from suites.yade import DT_BOUND, DT_FACTOR, RACE, pairs_in_range  # noqa: F401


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
    if not common.LMP.exists():
        sys.exit(f"{common.LMP} not found: build first (bash tools/build.sh)")
    if args.what in ("effects", "all"):
        effects.bench_effects(args)
    if args.what in ("effects-ir", "all"):
        effects.bench_effects_ir(args)
    if args.what in ("baselines", "all"):
        baselines.bench_baselines(args)
    if args.what in ("scaling", "all"):
        scaling.bench_scaling(args)
    if args.what in ("hardcase", "all"):
        hardcase.bench_hardcase(args)
    if args.what in ("accuracy", "all"):
        accuracy.bench_accuracy(args)
    if args.what in ("accuracy-cost", "all"):
        accuracy.bench_accuracy_cost(args)
    if args.what in ("dt-limit", "all"):
        dt.bench_dt_limit(args)
        dt.bench_dt_estimate(args)
        dt.bench_dt_calibrate(args)
        dt.bench_dt_track(args)
    if args.what == "dt-estimate":
        dt.bench_dt_estimate(args)
    if args.what == "dt-calibrate":
        dt.bench_dt_calibrate(args)
    if args.what == "dt-track":
        dt.bench_dt_track(args)
    if args.what == "kernel-ab":
        kernel_ab.bench_kernel_ab(args)
    if args.what == "yade":
        yade.bench_yade(args)
    if args.what == "yade-series":
        yade.bench_yade_series(args)
    if args.what in ("inertia", "all"):
        inertia.bench_inertia(args)


if __name__ == "__main__":
    main()
