"""The install step: `cmake --install <build> --prefix P` gives a self-contained P.

P/bin/lmp finds P/lib/liblammps.so through its RUNPATH ($ORIGIN/../lib), with no LD_LIBRARY_PATH, from
any directory; the Python module in P's site directory loads the library beside itself (its link
lammps/liblammps.so -> P/lib) and reports the package's styles. Both are checked to use P's library,
not the build tree's (whose files still exist while this runs). The example is a short run (200
spheres, strain 0.02: the compression stage and a few hundred shear steps, as tests/examples'
regression).
"""

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def build_dir():
    if os.environ.get("LUBROUGH_BUILD_DIR"):
        return Path(os.environ["LUBROUGH_BUILD_DIR"]).resolve()
    if os.environ.get("LUBROUGH_LMP"):
        return Path(os.environ["LUBROUGH_LMP"]).resolve().parent
    return REPO / "build"


def clean_env(**extra):
    """The environment without any path to the build tree's library or module."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("LD_LIBRARY_PATH", "PYTHONPATH", "LAMMPS_POTENTIALS")}
    env.update(OMP_NUM_THREADS="1", **extra)
    return env


@pytest.fixture(scope="module")
def prefix():
    bdir = build_dir()
    assert (bdir / "cmake_install.cmake").is_file(), f"{bdir} is not a configured build directory"
    cmake = os.environ.get("LUBROUGH_CMAKE") or shutil.which("cmake")
    tmp = tempfile.mkdtemp(prefix="lubrough-install-")    # removed at the end (~100 MB of data)
    try:
        p = Path(tmp) / "prefix"
        res = subprocess.run([cmake, "--install", str(bdir), "--prefix", str(p)],
                             capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
        yield p
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def site_dir(p):
    cache = (build_dir() / "CMakeCache.txt").read_text()
    rel = next(l.split("=", 1)[1] for l in cache.splitlines()
               if l.startswith("LUBROUGH_PYTHON_INSTALL_DIR:"))
    return p / rel


def test_installed_files(prefix):
    assert (prefix / "bin" / "lmp").is_file()
    libs = sorted(x.name for x in (prefix / "lib").glob("liblammps.so*"))
    assert "liblammps.so" in libs and "liblammps.so.0" in libs, libs
    mod = site_dir(prefix) / "lammps"
    assert (mod / "__init__.py").is_file() and (mod / "core.py").is_file()
    link = mod / "liblammps.so"
    assert link.is_symlink() and not os.path.isabs(os.readlink(link)), "the link must be relative"
    assert link.resolve() == (prefix / "lib" / "liblammps.so.0").resolve()


def test_installed_lmp_runs_example(prefix, tmp_path):
    lmp = prefix / "bin" / "lmp"
    env = clean_env()
    # the library it loads is P's (ldd resolves through the RUNPATH, not the build tree's)
    ldd = subprocess.run(["ldd", str(lmp)], capture_output=True, text=True, env=env, timeout=60)
    line = next(l for l in ldd.stdout.splitlines() if "liblammps" in l)
    assert "=>" in line and "not found" not in line, ldd.stdout
    loaded = Path(line.split("=>")[1].split("(")[0].strip()).resolve()
    assert loaded == (prefix / "lib" / "liblammps.so.0").resolve(), ldd.stdout

    run = tmp_path / "elsewhere"
    run.mkdir()
    cmd = [str(lmp), "-in", str(REPO / "examples" / "in.shear"), "-log", "log.lammps",
           "-nocite", "-var", "N", "200", "-var", "strain", "0.02"]
    res = subprocess.run(cmd, cwd=run, env=env, capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    assert "Steady shear, phi = 0.50" in res.stdout, res.stdout[-3000:]
    eta = next(l for l in res.stdout.splitlines() if l.strip().startswith("eta_r  ="))
    assert float(eta.split("=")[1].split()[0]) > 1.0, eta


def test_installed_python_module(prefix, tmp_path):
    site = site_dir(prefix)
    py = os.environ.get("LUBROUGH_PYTHON", sys.executable)
    code = (
        "import lammps, os\n"
        "L = lammps.lammps(cmdargs=['-log', 'none', '-screen', 'none', '-nocite'])\n"
        "maps = open('/proc/self/maps').read().split('\\n')\n"
        "libs = sorted({os.path.realpath(l.split()[-1]) for l in maps if 'liblammps' in l})\n"
        "print('module', os.path.realpath(lammps.__file__))\n"
        "print('version', lammps.__version__, L.version())\n"
        "print('lib', *libs)\n"
        "print('lubrough', L.has_style('pair', 'lubrough'))\n"
        "L.close()\n")
    res = subprocess.run([py, "-c", code], cwd=tmp_path, env=clean_env(PYTHONPATH=str(site)),
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    out = dict(l.split(" ", 1) for l in res.stdout.splitlines() if " " in l)
    assert out["module"].startswith(str(site.resolve())), res.stdout
    assert out["lib"] == str((prefix / "lib" / "liblammps.so.0").resolve()), res.stdout
    assert out["version"] == "20250204 20250204", res.stdout
    assert out["lubrough"] == "True", res.stdout
