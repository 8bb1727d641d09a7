"""The two ways to run one point of a job: the LAMMPS Python module in this process
(:func:`run_python`) or build/lmp as a subprocess, under mpiexec for several ranks
(:func:`run_subprocess`)."""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from .common import REPO, PointError, SweepError
from .inputs import _lammps_value, parse_results_file, write_inputs
from .store import truncate_series, truncate_vector_file

DEFAULT_LMP = REPO / "build" / "lmp"
LMP_ENV = "LUBROUGH_LMP"
MPIEXEC_ENV = "LUBROUGH_MPIEXEC"


# ================================================================================================
# Runners
# ================================================================================================

def _log_tail(path, n=30):
    try:
        lines = Path(path).read_text(errors="replace").splitlines()
    except OSError:
        return ""
    return "\n".join(lines[-n:])


def _last_error(*texts):
    for text in texts:
        for line in reversed(text.splitlines()):
            if "ERROR" in line:
                return line.strip()
    return ""


def _import_lammps():
    # imported here: the LAMMPS Python module is heavy (it loads liblammps), only the python
    # runner needs it, and it may have to be found in build/python first
    try:
        from lammps import lammps
    except ImportError:
        p = str(REPO / "build" / "python")
        if p not in sys.path:
            sys.path.insert(0, p)
        try:
            from lammps import lammps
        except ImportError as exc:
            raise SweepError("the LAMMPS Python module is not importable (put build/python on "
                             "PYTHONPATH): %s" % exc)
    return lammps


_FIX_REF = re.compile(r"^f_([A-Za-z0-9_]+)(?:\[(\d+)\])?$")


def extract_output(lmp, name, expr):
    """Value of an output expression in a live LAMMPS instance (see the package docstring)."""
    m = _FIX_REF.match(expr)
    if m:
        fid, idx = m.group(1), m.group(2)
        if idx is None:
            return float(lmp.extract_fix(fid, 0, 0))                  # global scalar
        return float(lmp.extract_fix(fid, 0, 1, int(idx) - 1))        # global vector, 0-based
    # always through a fresh equal-style variable: extract_variable() on an index- or
    # string-style variable hands back LAMMPS' own storage, which the Python module then frees
    # (a double free when LAMMPS is closed)
    varname = "_sweep_" + name
    lmp.command("variable %s delete" % varname)
    lmp.command("variable %s equal %s" % (varname, expr))
    value = lmp.extract_variable(varname, None, 0)                    # LMP_VAR_EQUAL
    if value is None:
        raise PointError("output %s = %s: no such equal-style variable" % (name, expr))
    return float(value)


class _Chdir:
    def __init__(self, path):
        self.path, self.old = path, None

    def __enter__(self):
        self.old = os.getcwd()
        os.chdir(self.path)

    def __exit__(self, *exc):
        os.chdir(self.old)


def _stage_files(job, workdir):
    for f in job.get("files") or ():
        src = Path(f).resolve()
        dst = Path(workdir) / src.name
        if not dst.exists():
            try:
                dst.symlink_to(src)
            except OSError:
                shutil.copy2(src, dst)


def _varargs(point, results_file):
    args = []
    for k, v in point.items():
        args += ["-var", str(k), _lammps_value(v)]
    return args + ["-var", "results", str(results_file)]


def _prepare_point(job, workdir, resume_step=None):
    """Remove a previous attempt's results and series, write the inputs; (results file, wrapper).
    A point resumed from the restart file of step ``resume_step`` keeps the samples of its series
    up to that step (the resumed run appends the later ones), and so do its window files
    (``*.windows.txt``: fix ave/time mode vector files that the examples append when resumed)."""
    results_file = workdir / "results.txt"
    series_file = workdir / "series.txt"
    if results_file.exists():
        results_file.unlink()
    if resume_step is None:
        if series_file.exists():
            series_file.unlink()
    else:
        truncate_series(series_file, resume_step + 1)
        for f in sorted(workdir.glob("*.windows.txt")):
            truncate_vector_file(f, resume_step)
    return results_file, write_inputs(job, workdir, results_file, series_file, resume_step)


def run_python(job, point, workdir, resume_step=None):
    """Run one point with the LAMMPS Python module; returns raw values (see run_point)."""
    lammps = _import_lammps()
    workdir = Path(workdir)
    results_file, wrapper = _prepare_point(job, workdir, resume_step)
    log = workdir / "log.lammps"
    args = ["-log", str(log), "-screen", "none", "-cite", str(workdir / "log.cite")]
    args += _varargs(point, results_file)
    with _Chdir(workdir):
        lmp = lammps(cmdargs=args)
        try:
            try:
                lmp.file(str(wrapper))
                values = {"dt": float(lmp.extract_global("dt")),
                          "step": float(lmp.extract_global("ntimestep"))}
                for name, expr in job["outputs"].items():
                    values[name] = extract_output(lmp, name, expr)
            except PointError:
                raise
            except Exception as exc:
                raise PointError("LAMMPS: %s" % (str(exc).strip() or type(exc).__name__),
                                 _log_tail(log))
        finally:
            lmp.close()
    return values


def lmp_binary(path=None):
    """The LAMMPS executable: ``path``, else $LUBROUGH_LMP, else <repo>/build/lmp."""
    p = Path(path or os.environ.get(LMP_ENV) or DEFAULT_LMP).absolute()
    if not p.is_file() or not os.access(p, os.X_OK):
        raise SweepError("LAMMPS executable %s not found or not executable" % p)
    return p


def subprocess_command(job, point, workdir, nprocs=1, lmp=None, mpiexec=None, mpiexec_args=()):
    """Command line of a subprocess run (list of strings)."""
    workdir = Path(workdir)
    cmd = [str(lmp_binary(lmp)), "-in", str(workdir / "in.sweep"), "-log", str(workdir / "log.lammps"),
           "-screen", "none", "-cite", str(workdir / "log.cite")]
    cmd += _varargs(point, workdir / "results.txt")
    return mpi_command(cmd, nprocs, mpiexec, mpiexec_args)


def mpi_command(cmd, nprocs, mpiexec=None, mpiexec_args=()):
    """``cmd`` under mpiexec -np K when K > 1 (mpiexec: the argument, else $LUBROUGH_MPIEXEC, else
    mpirun), as it is for one rank."""
    if int(nprocs) <= 1:
        return list(cmd)
    mpi = mpiexec or os.environ.get(MPIEXEC_ENV) or "mpirun"
    return [mpi] + list(mpiexec_args) + ["-np", str(int(nprocs))] + list(cmd)


def launch_env():
    """The environment of a LAMMPS subprocess: Open MPI allowed to run as root and oversubscribed."""
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    return env


def run_subprocess(job, point, workdir, nprocs=1, lmp=None, mpiexec=None, mpiexec_args=(),
                   timeout=None, resume_step=None):
    """Run one point as a subprocess of build/lmp (under mpiexec -np K if K > 1)."""
    workdir = Path(workdir)
    results_file, _ = _prepare_point(job, workdir, resume_step)
    cmd = subprocess_command(job, point, workdir, nprocs, lmp, mpiexec, mpiexec_args)
    env = launch_env()
    try:
        proc = subprocess.run(cmd, cwd=str(workdir), capture_output=True, text=True, timeout=timeout,
                              env=env)
    except subprocess.TimeoutExpired:
        raise PointError("timed out after %s s: %s" % (timeout, " ".join(cmd)),
                         _log_tail(workdir / "log.lammps"))
    (workdir / "stdout.txt").write_text(proc.stdout + ("\n--- stderr ---\n" + proc.stderr
                                                       if proc.stderr else ""))
    tail = _log_tail(workdir / "log.lammps")
    if proc.returncode != 0:
        err = _last_error(tail, proc.stdout, proc.stderr) or proc.stderr.strip()[-500:]
        raise PointError("exit status %d: %s" % (proc.returncode, err), tail)
    return parse_results_file(results_file)
