"""Helpers of the LAMMPS-driven tests of the USER-LUBROUGH scene styles.

* ``new_lmp()``: a LAMMPS instance of the project's build (Python module from
  ``PYTHONPATH``, set by ctest), silent.
* ``run_lmp(cmds)``: a fresh instance that ran the given commands.
* ``lammps_error(cmds)``: the message of the LAMMPS error the commands raise
  (the test fails if they raise none).
* ``run_input(text, nprocs)``: runs an input script through ``$LUBROUGH_LMP``
  (under ``$LUBROUGH_MPIEXEC -np N`` for N > 1) in a temporary directory.
"""

import os
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest

try:
    from lammps import lammps, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY, LMP_TYPE_VECTOR, \
        LMP_TYPE_SCALAR, LMP_STYLE_ATOM
except ImportError as exc:  # pragma: no cover - the environment is broken
    raise ImportError("the LAMMPS Python module of the build is not importable; "
                      "run the tests through ctest (PYTHONPATH=build/python)") from exc


def new_lmp():
    return lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def run_lmp(cmds):
    lmp = new_lmp()
    lmp.commands_string(cmds if isinstance(cmds, str) else "\n".join(cmds))
    return lmp


def lammps_error(cmds):
    """Run commands one by one; return the full message of the error they raise.

    The Python module truncates messages to 100 characters; the full text is read from
    the log file, where LAMMPS writes it before raising."""
    logfile = tempfile.NamedTemporaryFile(prefix="lubrough-err-", suffix=".log", delete=False)
    logfile.close()
    lmp = lammps(cmdargs=["-log", logfile.name, "-screen", "none", "-nocite"])
    lines = cmds.splitlines() if isinstance(cmds, str) else list(cmds)
    try:
        for line in lines:
            lmp.command(line)
    except Exception as exc:  # LAMMPS raises a plain Exception with its message
        msg = str(exc)
        lmp.close()
        text = Path(logfile.name).read_text(errors="replace")
        os.unlink(logfile.name)
        full = [ln for ln in text.splitlines() if "ERROR" in ln]
        return "\n".join(full) + "\n" + msg
    lmp.close()
    os.unlink(logfile.name)
    pytest.fail("expected a LAMMPS error, but the commands ran:\n" + "\n".join(lines))


def garray(lmp, cid):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY), copy=True)


def fvec(lmp, fid, n):
    return np.array([lmp.extract_fix(fid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, i) for i in range(n)])


def cvec(lmp, cid):
    return np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR), copy=True)


def atoms_by_id(lmp, name):
    """Per-atom property ``name`` of all atoms, sorted by ID (one rank)."""
    ids = np.array(lmp.numpy.extract_atom("id"), copy=True)
    nloc = lmp.extract_global("nlocal")
    val = np.array(lmp.numpy.extract_atom(name), copy=True)[:nloc]
    order = np.argsort(ids[:nloc])
    return val[order]


def box(lmp):
    """(boxlo, boxhi, xy, yz, xz) as numpy arrays / floats."""
    lo, hi, xy, yz, xz, _, _ = lmp.extract_box()
    return np.array(lo), np.array(hi), xy, yz, xz


def rel(a, b):
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    scale = max(np.max(np.abs(b)), 1e-300)
    return float(np.max(np.abs(a - b)) / scale)


def run_input(text, nprocs=1, timeout=120, files=None, args=()):
    lmp_exe = os.environ.get("LUBROUGH_LMP")
    if not lmp_exe or not Path(lmp_exe).is_file():
        pytest.fail(f"LUBROUGH_LMP={lmp_exe!r} does not name the lmp executable", pytrace=False)
    tmp = Path(tempfile.mkdtemp(prefix="lubrough-"))
    (tmp / "in.test").write_text(text)
    for name, content in (files or {}).items():
        (tmp / name).write_text(content)
    cmd = [lmp_exe, "-in", "in.test", "-log", "log.lammps", "-screen", "none", "-nocite"]
    cmd += list(args)
    if nprocs > 1:
        mpiexec = os.environ.get("LUBROUGH_MPIEXEC", "mpirun")
        cmd = [mpiexec, "-np", str(nprocs)] + cmd
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    env["OMP_NUM_THREADS"] = "1"
    proc = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, timeout=timeout, env=env)
    if proc.returncode != 0:
        log = (tmp / "log.lammps").read_text() if (tmp / "log.lammps").exists() else ""
        pytest.fail(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stdout[-3000:]}\n"
                    f"{proc.stderr[-3000:]}\n{log[-3000:]}", pytrace=False)
    return tmp


IMGMAX, IMGBITS, IMG2BITS, IMGMASK = 512, 10, 20, 1023  # LAMMPS_SMALLBIG (the default)


def images(lmp):
    img = atoms_by_id(lmp, "image").astype(np.int64)
    return np.stack([(img & IMGMASK) - IMGMAX, ((img >> IMGBITS) & IMGMASK) - IMGMAX,
                     (img >> IMG2BITS) - IMGMAX], axis=1)


def unwrapped(lmp):
    """Unwrapped positions (sorted by ID), as Domain::unmap with the current box."""
    x = atoms_by_id(lmp, "x")
    lo, hi, xy, yz, xz = box(lmp)
    h = hi - lo
    im = images(lmp)
    xu = x.copy()
    xu[:, 0] += h[0] * im[:, 0] + xy * im[:, 1] + xz * im[:, 2]
    xu[:, 1] += h[1] * im[:, 1] + yz * im[:, 2]
    xu[:, 2] += h[2] * im[:, 2]
    return xu


# ---- helpers of the pair_style lubrough tests (bad input, hard cases)

"""Shared fixtures of the LAMMPS-driven tests of pair_style lubrough.

* ``lmp_binary_path``: the ``lmp`` executable named by ``$LUBROUGH_LMP`` (default
  ``<repo>/build/lmp``).  A missing or non-executable binary FAILS the test (never skips).
* ``run_lammps``: runs an input script text with that binary (optionally under
  ``$LUBROUGH_MPIEXEC -np N``) in the test's ``tmp_path`` and returns an ``LmpResult``
  (log text, return code, thermo tables, the pair's diagnostics, dumps).
* ``lammps_factory``: creates Python-module instances (``from lammps import lammps``, from
  ``build/python`` on ``PYTHONPATH``) with ``-log none -screen none -nocite`` and closes them
  at teardown.
* ``lmp_tools`` (session): the same runner for module-scoped fixtures (``run_script(script,
  workdir, ...)``) and the checks ``thermo_finite``, ``assert_all_finite``, ``read_dump_frames``.
"""

import os
import re
import subprocess
import time
import types
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
LMP_ENV = "LUBROUGH_LMP"
MPI_ENV = "LUBROUGH_MPIEXEC"

_FLOAT = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?nan|[-+]?inf"


def lmp_binary():
    """Path of the LAMMPS binary; ``pytest.fail`` (not skip) when it is missing."""
    value = os.environ.get(LMP_ENV) or str(REPO / "build" / "lmp")
    p = Path(value).absolute()    # the runs happen in temporary directories
    if not p.is_file():
        pytest.fail(f"LAMMPS binary {value!r} (${LMP_ENV} or <repo>/build/lmp) not found: build "
                    "the project first", pytrace=False)
    if not os.access(p, os.X_OK):
        pytest.fail(f"LAMMPS binary {value!r} is not executable", pytrace=False)
    return p


def mpiexec():
    value = os.environ.get(MPI_ENV) or "mpirun"
    return value


class LmpResult:
    """Outcome of one ``lmp`` run: return code, log, and parsers of what pair lubrough prints."""

    def __init__(self, cmd, rc, stdout, stderr, log, workdir, wall):
        self.cmd, self.rc, self.stdout, self.stderr = cmd, rc, stdout, stderr
        self.log, self.workdir, self.wall = log, Path(workdir), wall

    def tail(self, n=4000):
        return (f"command: {' '.join(map(str, self.cmd))}\nrc = {self.rc}\n--- log tail ---\n"
                f"{self.log[-n:]}\n--- stdout tail ---\n{self.stdout[-n:]}\n--- stderr tail ---\n"
                f"{self.stderr[-n:]}")

    # ---- thermo output
    def thermo(self):
        """One dict per run: column name -> numpy array of the thermo rows of that run."""
        runs, cols, rows = [], None, []
        for line in self.log.splitlines():
            s = line.split()
            if s and s[0] == "Step":
                cols, rows = s, []
                continue
            if cols is not None:
                if line.startswith("Loop time") or line.startswith("ERROR"):
                    runs.append({c: np.array([r[k] for r in rows], dtype=float)
                                 for k, c in enumerate(cols)})
                    cols = None
                    continue
                if len(s) == len(cols):
                    try:
                        rows.append([float(v) for v in s])
                    except ValueError:
                        pass    # a WARNING line of the same length
        if cols is not None and rows:
            runs.append({c: np.array([r[k] for r in rows], dtype=float) for k, c in enumerate(cols)})
        return runs

    # ---- what pair lubrough prints
    def stable_steps(self):
        """The state-independent bound of the stable step (12 fully engaged springs) printed at
        every run setup."""
        return [float(v) for v in re.findall(
            r"bound for 12 fully engaged springs: (" + _FLOAT + ")", self.log)]

    def engaged_steps(self):
        """The stable step estimated from the springs engaged, printed at every run setup."""
        return [float(v) for v in re.findall(
            r"estimated stable time step from the springs engaged: (" + _FLOAT + ")", self.log)]

    def gap_reports(self):
        """(smallest u/h_c, collapsed pair-steps, pair-steps at the floor) of every run end."""
        out = []
        for m in re.finditer(r"Pair lubrough: smallest gap u/h_c = (" + _FLOAT + r") this run; "
                             r"(\d+) pair-steps with a collapsed gap.*?, (\d+) held at the gap floor",
                             self.log):
            out.append((float(m.group(1)), int(m.group(2)), int(m.group(3))))
        return out

    def warnings(self):
        return [l for l in self.log.splitlines() if l.startswith("WARNING")]

    def errors(self):
        return [l for l in (self.log + "\n" + self.stdout).splitlines() if "ERROR" in l]

    # ---- dumps
    def dump_frames(self, name):
        return read_dump_frames(self.workdir / name)

    def dump(self, name):
        return self.dump_frames(name)[-1]


def read_dump_frames(path):
    """All snapshots of a text custom dump: list of dicts column -> array sorted by atom id (if
    present), plus 'timestep' and for local dumps the raw table."""
    text = Path(path).read_text()
    frames = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if not lines[i].startswith("ITEM: TIMESTEP"):
            i += 1
            continue
        step = int(lines[i + 1])
        n = int(lines[i + 3])
        j = i + 4
        while not (lines[j].startswith("ITEM: ATOMS") or lines[j].startswith("ITEM: ENTRIES")):
            j += 1
        cols = lines[j].split()[2:]
        rows = [l.split() for l in lines[j + 1:j + 1 + n]]
        data = np.array([[float(v) for v in r] for r in rows], dtype=float).reshape(n, len(cols))
        if "id" in cols:
            data = data[np.argsort(data[:, cols.index("id")], kind="stable")]
        frame = {c: data[:, k] for k, c in enumerate(cols)}
        frame["timestep"] = step
        frames.append(frame)
        i = j + 1 + n
    if not frames:
        raise AssertionError(f"no snapshot in dump {path}")
    return frames


def run_lammps_script(script, workdir, name="run", nprocs=1, timeout=240, check=True,
                      variables=None):
    """Write ``script`` to ``workdir/in.<name>`` and run it; returns an ``LmpResult``.
    With ``check`` a non-zero return code (crash, LAMMPS error) or a timeout fails the test."""
    workdir = Path(workdir)
    workdir.mkdir(parents=True, exist_ok=True)
    infile = workdir / f"in.{name}"
    infile.write_text(script)
    logfile = workdir / f"log.{name}"
    cmd = [str(lmp_binary()), "-in", infile.name, "-log", logfile.name, "-screen", "none",
           "-nocite"]
    for k, v in (variables or {}).items():
        cmd += ["-var", str(k), str(v)]
    if nprocs > 1:
        cmd = [mpiexec(), "-np", str(nprocs)] + cmd
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    env["OMP_NUM_THREADS"] = "1"
    t0 = time.monotonic()
    try:
        proc = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True,
                              timeout=timeout)
        rc, out, err = proc.returncode, proc.stdout, proc.stderr
    except subprocess.TimeoutExpired as exc:
        rc = None
        out = exc.stdout.decode() if isinstance(exc.stdout, bytes) else (exc.stdout or "")
        err = exc.stderr.decode() if isinstance(exc.stderr, bytes) else (exc.stderr or "")
    wall = time.monotonic() - t0
    log = logfile.read_text(errors="replace") if logfile.exists() else ""
    res = LmpResult(cmd, rc, out, err, log, workdir, wall)
    if rc is None:
        pytest.fail(f"lmp run '{name}' did not finish within {timeout} s (hang?)\n{res.tail()}",
                    pytrace=False)
    if check and rc != 0:
        pytest.fail(f"lmp run '{name}' failed\n{res.tail()}", pytrace=False)
    return res


def assert_all_finite(what, *arrays):
    for k, a in enumerate(arrays):
        a = np.asarray(a, dtype=float)
        bad = ~np.isfinite(a)
        assert not bad.any(), f"{what}[{k}]: {int(bad.sum())} non-finite values (NaN/Inf)"


def thermo_finite(res):
    """Every number of every thermo table of the run is finite (LAMMPS prints nan/inf)."""
    runs = res.thermo()
    assert runs, f"no thermo output\n{res.tail()}"
    for k, run in enumerate(runs):
        for c, v in run.items():
            assert np.all(np.isfinite(v)), f"run {k}: thermo column {c} has NaN/Inf: {v}"
    low = res.log.lower()
    assert not re.search(r"(?<![a-z])(-?nan|-?inf)(?![a-z])", low), \
        "the log contains nan/inf:\n" + "\n".join(
            l for l in res.log.splitlines() if re.search(r"(?<![a-z])(-?nan|-?inf)(?![a-z])",
                                                         l.lower()))[:3000]
    return runs


@pytest.fixture(scope="session")
def lmp_binary_path():
    """The LAMMPS binary (fails the test if missing)."""
    return lmp_binary()


@pytest.fixture(scope="session")
def lmp_tools(lmp_binary_path):
    """The helpers above for module-scoped fixtures and tests: ``run_script(script, workdir,
    name, nprocs, timeout, check, variables)``, ``read_dump_frames``, ``assert_all_finite``,
    ``thermo_finite``."""
    return types.SimpleNamespace(run_script=run_lammps_script, read_dump_frames=read_dump_frames,
                                 assert_all_finite=assert_all_finite, thermo_finite=thermo_finite,
                                 binary=lmp_binary_path, repo=REPO)


@pytest.fixture
def run_lammps(tmp_path, lmp_binary_path):
    """``run_lammps(script, name='run', nprocs=1, timeout=240, check=True, variables=None)``."""

    def _run(script, name="run", **kw):
        return run_lammps_script(script, tmp_path, name=name, **kw)

    return _run


@pytest.fixture
def lammps_factory():
    """``lammps_factory()`` -> a new ``lammps`` instance (closed at teardown if still open)."""
    from lammps import lammps

    made = []

    def _new():
        lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
        made.append(lmp)
        return lmp

    yield _new
    for lmp in made:
        try:
            lmp.close()
        except Exception:    # already closed by the test
            pass
