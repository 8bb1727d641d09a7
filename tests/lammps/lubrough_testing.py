"""Small helpers shared by the LAMMPS-driven tests of USER-LUBROUGH (instances, binaries)."""

import os
import re
import subprocess
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]


def lmp_binary():
    path = os.environ.get("LUBROUGH_LMP", str(REPO / "build" / "lmp"))
    assert os.path.isfile(path), f"LAMMPS binary {path} not found: build the project first"
    return path


def new_lammps():
    from lammps import lammps  # build/python, put on PYTHONPATH by ctest

    return lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


def per_atom(lmp, name, ncol=3):
    """An owned per-atom array sorted by atom ID (single-rank use)."""
    n = lmp.extract_global("nlocal")
    ids = np.array(lmp.numpy.extract_atom("id"), dtype=int)[:n]
    arr = np.array(lmp.numpy.extract_atom(name), dtype=float)[:n]
    order = np.argsort(ids)
    return arr[order]


def run_lmp(infile, nprocs=1, variables=None, cwd=None, timeout=600, env=None, check=True):
    """Run the lmp binary (optionally under mpirun) on an input file, with ``env`` added to the
    environment; return the log text (check=False: (returncode, log text, stdout + stderr))."""
    cmd = [lmp_binary(), "-in", str(infile), "-log", "log.lammps", "-nocite", "-screen", "none"]
    for k, v in (variables or {}).items():
        cmd += ["-var", k, str(v)]
    if nprocs > 1:
        mpi = os.environ.get("LUBROUGH_MPIEXEC", "mpirun")
        cmd = [mpi, "-np", str(nprocs), "--oversubscribe"] + cmd
    extra = env or {}
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env["OMP_NUM_THREADS"] = "1"
    env.update(extra)
    res = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout)
    log = Path(cwd or ".") / "log.lammps"
    text = log.read_text() if log.exists() else ""
    if not check:
        return res.returncode, text, res.stdout + res.stderr
    assert res.returncode == 0, f"lmp failed ({res.returncode}):\n{res.stdout[-3000:]}\n{res.stderr[-3000:]}\n{text[-3000:]}"
    return text


def read_dump(path):
    """A LAMMPS text dump (last snapshot) as a dict of column -> array, sorted by id."""
    lines = Path(path).read_text().splitlines()
    starts = [i for i, l in enumerate(lines) if l.startswith("ITEM: TIMESTEP")]
    block = lines[starts[-1]:]
    natoms = int(block[3])
    hdr_i = [i for i, l in enumerate(block) if l.startswith("ITEM: ATOMS")][0]
    cols = block[hdr_i].split()[2:]
    data = np.array([[float(x) for x in l.split()] for l in block[hdr_i + 1:hdr_i + 1 + natoms]])
    order = np.argsort(data[:, cols.index("id")])
    data = data[order]
    return {c: data[:, k] for k, c in enumerate(cols)}


def stable_step(logtext):
    # the state-independent bound (12 fully engaged springs) printed at each run setup
    m = re.findall(r"bound for 12 fully engaged springs: ([0-9.eE+-]+)", logtext)
    assert m, "pair lubrough printed no stable time step"
    return float(m[-1])


def random_packing(n, phi, seed=1, poly=0.05, tilt=0.0):
    """Non-overlapping spheres (radius ~ 1, Gaussian polydispersity) in a cubic periodic box at
    volume fraction phi, by random sequential addition (phi up to ~0.35). Returns (L, x, r)."""
    rng = np.random.default_rng(seed)
    r = np.clip(1.0 + poly * rng.standard_normal(n), 0.8, 1.2)
    L = (np.sum(4.0 / 3.0 * np.pi * r**3) / phi) ** (1.0 / 3.0)
    x = np.zeros((n, 3))
    for i in range(n):
        for _ in range(100000):
            p = rng.uniform(0.0, L, 3)
            d = x[:i] - p
            d -= L * np.round(d / L)
            if i == 0 or np.all(np.sum(d * d, axis=1) > (r[:i] + r[i] + 0.01) ** 2):
                x[i] = p
                break
        else:
            raise RuntimeError("random_packing: could not place a sphere")
    return L, x, r


def shear_velocities(x, gdot, noise, seed):
    """The affine shear field vx = gdot y plus Gaussian noise of standard deviation ``noise``, so that
    pairs approach and slide."""
    rng = np.random.default_rng(seed)
    v = np.zeros_like(x)
    v[:, 0] = gdot * x[:, 1]
    return v + noise * rng.standard_normal(v.shape)


def write_data(path, L, x, r, v=None, density=1.0, tilt=0.0):
    n = len(r)
    lines = ["LAMMPS data file (random packing for the USER-LUBROUGH tests)", "",
             f"{n} atoms", "1 atom types", "",
             f"0 {L!r} xlo xhi", f"0 {L!r} ylo yhi", f"0 {L!r} zlo zhi", f"{tilt!r} 0 0 xy xz yz", "",
             "Atoms # sphere", ""]
    for i in range(n):
        lines.append(f"{i + 1} 1 {2 * r[i]!r} {density!r} {x[i, 0]!r} {x[i, 1]!r} {x[i, 2]!r}")
    if v is not None:
        lines += ["", "Velocities", ""]
        for i in range(n):
            lines.append(f"{i + 1} {v[i, 0]!r} {v[i, 1]!r} {v[i, 2]!r} 0 0 0")
    Path(path).write_text("\n".join(lines) + "\n")


def kill_after_checkpoints(job, point, workdir, n):
    """Start a point's LAMMPS run as lubrough.sweep would (``job``: sweep.make_job, with
    checkpoints), kill it once n restart files exist. The run may have written more during the
    last wait (a small test writes one every ~0.1 s): they go, as if the kill had come before
    them, so that the cut, and the state resumed from, is the same in every run of the test."""
    from lubrough import sweep

    workdir.mkdir(parents=True)
    sweep._prepare_point(job, workdir)
    cmd = sweep.subprocess_command(job, dict(point, checkpoint=job["checkpoint"]), workdir)
    proc = subprocess.Popen(cmd, cwd=workdir, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.time()
    while len(sweep.checkpoints(workdir)) < n:
        assert proc.poll() is None, "the run ended before its checkpoints"
        assert time.time() - t0 < 600
        time.sleep(0.05)
    time.sleep(0.3)                       # a little past the checkpoint: samples to cut back
    proc.kill()
    proc.wait()
    assert not (workdir / "results.txt").exists()
    for _, f in sweep.checkpoints(workdir)[n:]:
        f.unlink()
