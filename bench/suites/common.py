"""What every suite of bench/run.py shares: where the build, the packings and the results are, the
effect sets and coefficients of the benchmark, running lmp (one core, or mpirun), timing a point,
the machine line and the results files.

``LMP`` is read at call time (``common.LMP``), never copied at import: bench/run.py kernel-ab
points it at another build for a while.
"""

import csv
import fcntl
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parents[1]    # bench/
REPO = HERE.parent
LMP = Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp"))
CACHE = Path(os.environ.get("LUBROUGH_BENCH_CACHE", HERE / "cache"))
sys.path.insert(0, str(REPO / "tools"))
from lubrough.sbm import block_average  # noqa: E402,F401 (the suites take it from here)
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


# examples/in.shear's settings of the accuracy runs (accuracy, accuracy-cost, hardcase)

BASE = {"N": 300, "strain": 1.5, "kappa": 1e7, "dtfrac": 0.8, "theta": 0.55, "cutlub": 2.0,
        "mu": 0.5, "Rep": 3e-3}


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


def add_row_locked(name, header, row):
    """Append one row to bench/results/<name>.csv under a lock, re-reading the file first, so that
    two bench processes (e.g. one phi each, side by side) do not lose each other's rows."""
    RESULTS.mkdir(exist_ok=True)
    with open(RESULTS / f".{name}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        rows = read_csv_rows(name, header)
        rows.append(row)
        write_csv(name, header, rows)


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
