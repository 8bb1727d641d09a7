"""Regression of the examples: each runs for a few hundred steps (a short strain) and its thermo
output is compared with a stored reference (references/<example>.txt).

Tolerance: 1e-6 relative per thermo value (absolute floor 1e-9 of the column's scale). Over these
few hundred steps the trajectories of the same input agree to ~1e-12 across rank counts and
newton settings (tests/lammps/test_pair_mpi.py), so 1e-6 leaves room for other compilers and
summation orders, while any change of the physics moves these values by 1e-4 or more.
Regenerate the references (only after the physics tests pass) with
    tools/regen-example-references
"""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
REFS = Path(__file__).resolve().parent / "references"

# example -> variables of its short run
CASES = {
    "in.shear": {"N": 200, "strain": 0.02},
    "in.shear.stress": {"N": 200, "strain": 0.02},
    "in.resusp.gradient": {"N": 200, "strain": 0.01},
    "in.resusp.vorticity": {"N": 200, "strain": 0.01},
    "in.resusp.vorticity-inertia": {"N": 200, "strain": 0.01, "A": 0.1, "Rep": 2e-2},
}


def run_example(name, workdir):
    lmp = str(Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp")).resolve())
    assert os.path.isfile(lmp), f"{lmp} not found: build first"
    infile = REPO / "examples" / name.split("-")[0]
    cmd = [lmp, "-in", str(infile), "-log", "log.lammps", "-screen", "none", "-nocite"]
    for k, v in CASES[name].items():
        cmd += ["-var", k, str(v)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    res = subprocess.run(cmd, cwd=workdir, env=env, capture_output=True, text=True, timeout=600)
    log = (Path(workdir) / "log.lammps").read_text()
    assert res.returncode == 0, log[-3000:] + res.stderr[-2000:]
    return log


def thermo_tables(log):
    """All thermo blocks of a log (header line starting with 'Step') as arrays."""
    tables, cur = [], None
    for line in log.splitlines():
        parts = line.split()
        if parts[:1] == ["Step"]:
            cur = []
            tables.append(cur)
        elif cur is not None:
            try:
                cur.append([float(p) for p in parts])
            except ValueError:
                cur = None
    return [np.array(t) for t in tables if t]


def reference_text(log):
    out = []
    for t in thermo_tables(log):
        out.append("\n".join(" ".join(f"{v:.15g}" for v in row) for row in t))
    return "\n\n".join(out) + "\n"


def read_reference(path):
    blocks = path.read_text().strip().split("\n\n")
    return [np.array([[float(v) for v in l.split()] for l in b.splitlines()]) for b in blocks]


@pytest.mark.parametrize("name", sorted(CASES))
def test_example_matches_reference(name, tmp_path):
    log = run_example(name, tmp_path)
    got = thermo_tables(log)
    ref_path = REFS / f"{name}.txt"
    assert ref_path.exists(), f"missing reference {ref_path}: run tools/regen-example-references"
    ref = read_reference(ref_path)
    assert len(got) == len(ref)
    for g, r in zip(got, ref):
        assert g.shape == r.shape
        assert np.all(np.isfinite(g))
        scale = np.maximum(np.max(np.abs(r), axis=0), 1e-300)
        dev = np.abs(g - r) / np.maximum(np.abs(r), 1e-9 * scale)
        assert dev.max() < 1e-6, f"{name}: max relative deviation {dev.max():.3e}"


def _first_frame(dump):
    lines = Path(dump).read_text().splitlines()
    n = int(lines[3])
    lo_hi = [tuple(float(v) for v in lines[5 + k].split()[:2]) for k in range(3)]
    cols = lines[8].split()[2:]
    data = np.array([[float(v) for v in l.split()] for l in lines[9:9 + n]])
    return {c: data[:, i] for i, c in enumerate(cols)}, lo_hi


def _gaps(atoms, Lxz):
    """Surface gaps of all pairs of a dump frame, minimum image in the periodic x and z (the
    diagonal is inf)."""
    x, y, z, r = (atoms[c] for c in ("x", "y", "z", "radius"))
    dx = x[:, None] - x[None, :]
    dz = z[:, None] - z[None, :]
    dx -= Lxz * np.round(dx / Lxz)
    dz -= Lxz * np.round(dz / Lxz)
    d = np.sqrt(dx ** 2 + (y[:, None] - y[None, :]) ** 2 + dz ** 2)
    np.fill_diagonal(d, np.inf)
    return d - (r[:, None] + r[None, :])


@pytest.mark.parametrize("scene", ["gradient", "vorticity"])
def test_resuspension_starts_from_a_flat_non_overlapping_bed(scene, tmp_path):
    """The initial bed of the resuspension examples: exactly N mobile spheres, none touching
    another (across the periodic seams in x and z too) or the floor, all within the nk cell layers
    that N needs on a lattice of nc x nc cells fitted to the box (nc = ceil(Lxz/3.9), phi0 = 0.5)."""
    N, Lxz = 200, 14.0
    lmp = str(Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp")).resolve())
    res = subprocess.run([lmp, "-in", str(REPO / "examples" / f"in.resusp.{scene}"), "-log",
                          "log.lammps", "-screen", "none", "-nocite", "-var", "N", str(N),
                          "-var", "Lxz", str(Lxz), "-var", "strain", "1e-4"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, (tmp_path / "log.lammps").read_text()[-2000:]
    atoms, box = _first_frame(tmp_path / f"resusp.{scene}.dump")
    mobile = atoms["type"] == 1
    assert mobile.sum() == N
    y = atoms["y"]
    assert np.min(_gaps(atoms, Lxz)[mobile]) > 0.0   # every pair with a mobile sphere (the floor ones touch)
    nc = int(np.ceil(Lxz / 3.9))
    ay = 4 * 4.0 / 3.0 * np.pi / (0.5 * (Lxz / nc) ** 2)
    nk = int(np.ceil(N / (4 * nc * nc)))
    assert y[mobile].min() >= 3.2 - 1e-9 and y[mobile].max() <= 3.2 + nk * ay


def test_resuspension_refuses_a_box_too_narrow_for_its_lattice(tmp_path):
    lmp = str(Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp")).resolve())
    res = subprocess.run([lmp, "-in", str(REPO / "examples" / "in.resusp.vorticity"), "-log",
                          "log.lammps", "-screen", "none", "-nocite", "-var", "Lxz", "5"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert res.returncode != 0
    assert "Lxz = 5 is too small for the initial lattice" in (tmp_path / "log.lammps").read_text()


@pytest.mark.parametrize("N, Lxz", [(200, 14.0), (1000, 25.6)])
def test_gradient_scene_can_start_suspended(N, Lxz, tmp_path):
    """-var start suspension: exactly N mobile spheres spread at random over the height that gives
    phi = phis (0.20) above the floor, none touching another (periodic seams included) or the
    floor."""
    lmp = str(Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp")).resolve())
    res = subprocess.run([lmp, "-in", str(REPO / "examples" / "in.resusp.gradient"), "-log",
                          "log.lammps", "-screen", "none", "-nocite", "-var", "N", str(N),
                          "-var", "Lxz", str(Lxz), "-var", "strain", "1e-4", "-var", "start",
                          "suspension"], cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, (tmp_path / "log.lammps").read_text()[-2000:]
    atoms, _ = _first_frame(tmp_path / "resusp.gradient.dump")
    mobile = atoms["type"] == 1
    assert mobile.sum() == N
    y = atoms["y"]
    assert np.min(_gaps(atoms, Lxz)[mobile]) > 0.0
    hs = N * 4.0 / 3.0 * np.pi / (0.20 * Lxz * Lxz)
    ym = y[mobile]
    assert ym.min() >= 3.2 - 1e-9 and ym.max() <= 3.2 + hs + 1e-9
    # spread over the height, not a bed: the mean near the middle, the spread of a uniform law
    assert abs(ym.mean() - (3.2 + hs / 2)) < 0.1 * hs
    assert abs(ym.std() - hs / np.sqrt(12.0)) < 0.1 * hs


def test_gradient_scene_refuses_a_bad_start(tmp_path):
    lmp = str(Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp")).resolve())
    for extra, msg in ((["-var", "start", "foo"], "start = foo; use bed or suspension"),
                       (["-var", "start", "suspension", "-var", "phis", "0.4"],
                        "phis = 0.4 cannot be placed")):
        res = subprocess.run([lmp, "-in", str(REPO / "examples" / "in.resusp.gradient"), "-log",
                              "log.lammps", "-screen", "none", "-nocite"] + extra,
                             cwd=tmp_path, capture_output=True, text=True, timeout=120)
        assert res.returncode != 0
        assert msg in (tmp_path / "log.lammps").read_text()


@pytest.mark.parametrize("example", ["in.shear", "in.shear.stress"])
def test_phi_is_the_solid_fraction_of_the_drawn_radii_unless_nominal(example, tmp_path, monkeypatch):
    """-var phidef solid (the default) sizes the box so that the drawn spheres fill phi; nominal so
    that N spheres of the mean radius would (phi = N 4/3 pi a^3 / V). Checked on the final state
    through the Python module: the radii and the box volume, summed here."""
    from lammps import lammps
    monkeypatch.chdir(tmp_path)
    N, phi, got = 300, 0.5, {}
    for phidef in ("solid", "nominal"):
        lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
        for k, v in (("N", N), ("phi", phi), ("strain", 0.005), ("phidef", phidef)):
            lmp.command(f"variable {k} index {v}")
        lmp.file(str(REPO / "examples" / example))
        r = np.array(lmp.numpy.extract_atom("radius")[: lmp.get_natoms()], dtype=float)
        assert r.size == N and r.std() / r.mean() == pytest.approx(0.05, rel=0.2)
        got[phidef] = (float(np.sum(4.0 / 3.0 * np.pi * r ** 3)) / lmp.get_thermo("vol"),
                       lmp.get_thermo("vol"), float(np.mean(r ** 3)))
        lmp.close()
    assert got["solid"][0] == pytest.approx(phi, rel=1e-9)
    assert got["nominal"][1] == pytest.approx(N * 4.0 / 3.0 * np.pi / phi, rel=1e-9)
    # the same draws: the nominal box holds phi times their mean (r/a)^3, here not 1 (a 0.44 % excess)
    assert got["nominal"][2] == pytest.approx(got["solid"][2], rel=1e-12)
    assert got["nominal"][0] == pytest.approx(phi * got["nominal"][2], rel=1e-9)
    assert abs(got["nominal"][0] / phi - 1.0) > 1e-3


def test_an_unknown_phidef_is_refused(tmp_path):
    lmp = str(Path(os.environ.get("LUBROUGH_LMP", REPO / "build" / "lmp")).resolve())
    for example in ("in.shear", "in.shear.stress"):
        res = subprocess.run([lmp, "-in", str(REPO / "examples" / example), "-log", "none", "-nocite",
                              "-var", "phidef", "mean"], cwd=tmp_path, capture_output=True, text=True, timeout=120)
        assert res.returncode != 0 and "phidef mean is not solid" in res.stdout


@pytest.mark.parametrize("scene", ["gradient", "vorticity"])
def test_resuspension_h0_of_the_drawn_radii(scene, tmp_path, monkeypatch):
    """The examples' h0drawn is the height of a bed at phi0 0.50 holding their mobile spheres: the
    radii of type 1, summed here, over 0.50 Lxz^2; h0 is that of N spheres of the mean radius."""
    from lammps import lammps
    monkeypatch.chdir(tmp_path)
    N, Lxz = 200, 14.0
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    for k, v in (("N", N), ("Lxz", Lxz), ("strain", 1e-4)):
        lmp.command(f"variable {k} index {v}")
    lmp.file(str(REPO / "examples" / f"in.resusp.{scene}"))
    n = lmp.get_natoms()
    r = np.array(lmp.numpy.extract_atom("radius")[:n], dtype=float)
    t = np.array(lmp.numpy.extract_atom("type")[:n])
    drawn = float(np.sum(4.0 / 3.0 * np.pi * r[t == 1] ** 3)) / (0.5 * Lxz * Lxz)
    assert np.count_nonzero(t == 1) == N
    assert lmp.extract_variable("h0drawn") == pytest.approx(drawn, rel=1e-12)
    assert lmp.extract_variable("h0") == pytest.approx(N * 4.0 / 3.0 * np.pi / (0.5 * Lxz * Lxz), rel=1e-12)
    assert abs(drawn / lmp.extract_variable("h0") - 1.0) > 1e-4      # the draws are not the mean radius
    lmp.close()
