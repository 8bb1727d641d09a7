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
