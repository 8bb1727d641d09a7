"""The command line ``tools/lubrough-sweep`` (subcommands ``shear`` and ``generic``)."""

import argparse
import re
import sys
from pathlib import Path

from .common import SweepError
from .driver import run_points
from .inputs import grid_points
from .presets import phi_sweep

_VAR_REF = re.compile(r"^v_([A-Za-z0-9_]+)$")


# ================================================================================================
# Command line
# ================================================================================================

def _parse_assign(text, what):
    if "=" not in text:
        raise SweepError("%s %r: expected NAME=VALUE" % (what, text))
    name, value = text.split("=", 1)
    name = name.strip()
    if not name:
        raise SweepError("%s %r: empty name" % (what, text))
    return name, value.strip()


def _parse_outputs(items, what):
    """--output NAME=EXPR or --output EXPR (name derived: v_eta22 -> eta22, f_avg[3] -> f_avg_3)."""
    outputs = {}
    for item in items or ():
        if re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", item):
            name, expr = _parse_assign(item, what)
        else:
            expr = item.strip()
            m = _VAR_REF.match(expr)
            name = m.group(1) if m else re.sub(r"\W+", "_", expr).strip("_")
        if name in outputs:
            raise SweepError("%s: column %r given twice" % (what, name))
        outputs[name] = expr
    return outputs


def _common_args(p):
    p.add_argument("--out", required=True, help="results file (.csv or .jsonl), appended to")
    p.add_argument("--resume", action="store_true",
                   help="skip the points already in --out (required when --out exists)")
    p.add_argument("--overwrite", action="store_true", help="delete --out first")
    p.add_argument("--np", type=int, default=1,
                   help="MPI ranks per point; > 1 runs each point as 'mpirun -np K build/lmp'")
    p.add_argument("--jobs", type=int, default=1,
                   help="points run at the same time (subprocess runner; mind the cores)")
    p.add_argument("--runner", choices=("python", "subprocess"),
                   help="default: python for --np 1 --jobs 1, else subprocess")
    p.add_argument("--workdir", help="parent of the point directories (default: <out stem>.d)")
    p.add_argument("--lmp", help="LAMMPS executable (default $LUBROUGH_LMP or build/lmp)")
    p.add_argument("--mpiexec", help="MPI launcher (default $LUBROUGH_MPIEXEC or mpirun)")
    p.add_argument("--timeout", type=float, help="time limit per point, s (subprocess runner)")
    p.add_argument("--file", action="append", default=[],
                   help="auxiliary file the input reads, linked into every point directory")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--checkpoint", type=float, metavar="STRAIN",
                   help="(series mode) a restart file every STRAIN strain units per point; a "
                        "rerun with --resume continues a cut point from its newest one")


def build_parser():
    parser = argparse.ArgumentParser(
        prog="lubrough-sweep",
        description="Parameter sweeps of LAMMPS inputs, one LAMMPS run per point, resumable.")
    sub = parser.add_subparsers(dest="command", required=True)

    s = sub.add_parser("shear", help="examples/in.shear over phi x mu",
                       description="Sweep examples/in.shear over phi x mu (eta_r, eta_ii and "
                                   "their contact/lubrication parts).")
    s.add_argument("--phi", type=float, nargs="+", required=True)
    s.add_argument("--mu", type=float, nargs="+", required=True)
    s.add_argument("--N", type=int, required=True, help="number of spheres")
    s.add_argument("--strain", type=float, required=True, help="sheared strain")
    s.add_argument("--Rep", type=float, help="particle Reynolds number (default: the example's)")
    s.add_argument("--kappa", type=float, help="stiffness kn/(eta gdot a) (default: the example's)")
    s.add_argument("--seed", type=int, help="random seed (default: the example's)")
    s.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="another variable of the example, fixed")
    s.add_argument("--mode", choices=("window", "series"), default="window",
                   help="window: the example's average; series: time series + MSER-5 + blocks")
    s.add_argument("--input", help="the shear input (default examples/in.shear)")
    _common_args(s)

    g = sub.add_parser("generic", help="any input over a grid of variables",
                       description="Sweep any LAMMPS input whose parameters are index variables.")
    g.add_argument("--input", required=True)
    g.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2,...",
                   help="a swept variable (repeat for a Cartesian product)")
    g.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a fixed variable")
    g.add_argument("--output", action="append", default=[], metavar="[NAME=]EXPR",
                   help="a value read after the run, e.g. eta22=v_eta22 or f_avg[3]")
    g.add_argument("--series", action="append", default=[], metavar="[NAME=]EXPR",
                   help="a quantity recorded during the last run (series mode)")
    g.add_argument("--every", help="series sampling interval in steps (LAMMPS expression)")
    g.add_argument("--nblocks", type=int, default=10, help="blocks of the series errors")
    _common_args(g)
    return parser


def _runner_kwargs(args):
    return dict(nprocs=args.np, jobs=args.jobs, runner=args.runner, workdir=args.workdir,
                lmp=args.lmp, mpiexec=args.mpiexec, timeout=args.timeout, files=args.file,
                progress=not args.no_progress, checkpoint=args.checkpoint)


def main(argv=None):
    """Entry point of ``tools/lubrough-sweep``; returns the exit status (1 if a point failed)."""
    args = build_parser().parse_args(argv)
    out = Path(args.out)
    try:
        if out.exists() and out.stat().st_size > 0:
            if args.overwrite:
                out.unlink()
            elif not args.resume:
                raise SweepError("%s exists: add --resume to continue it or --overwrite to start "
                                 "again" % out)
        kw = _runner_kwargs(args)
        if args.command == "shear":
            extra = dict(_parse_assign(t, "--set") for t in args.set)
            res = phi_sweep(args.phi, args.mu, args.N, args.strain, out=out, Rep=args.Rep,
                            kappa=args.kappa, seed=args.seed, extra=extra, mode=args.mode,
                            input=args.input, **kw)
        else:
            grid = {}
            for t in args.grid:
                name, values = _parse_assign(t, "--grid")
                grid[name] = [v.strip() for v in values.split(",") if v.strip()]
                if not grid[name]:
                    raise SweepError("--grid %s has no values" % t)
            fixed = dict(_parse_assign(t, "--set") for t in args.set)
            both = set(grid) & set(fixed)
            if both:
                raise SweepError("variables both swept and fixed: %s" % sorted(both))
            outputs = _parse_outputs(args.output, "--output")
            series = _parse_outputs(args.series, "--series")
            res = run_points(args.input, grid_points(grid, fixed), out, outputs=outputs,
                             series=series or None, series_every=args.every,
                             nblocks=args.nblocks, **kw)
    except SweepError as exc:
        print("lubrough-sweep: error: %s" % exc, file=sys.stderr)
        return 2
    print("lubrough-sweep: %s: %d run, %d skipped, %d failed"
          % (out, len(res.ran), len(res.skipped), len(res.failed)), file=sys.stderr)
    for k, msg in res.failed.items():
        print("  failed %s: %s" % (k, msg), file=sys.stderr)
    return 1 if res.failed else 0
