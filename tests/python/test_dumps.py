"""Tests of tools/lubrough/dumps.py on hand-written LAMMPS dump files with known spheres."""

import math
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

_TOOLS = str(Path(__file__).resolve().parents[2] / "tools")
if _TOOLS not in sys.path:
    sys.path.insert(0, _TOOLS)

from lubrough import dumps  # noqa: E402

# Two frames of 4 spheres, ids out of order, box [0,8] x [-1,9] x [2,6], periodic in x and z,
# walls in y ("pp ff pp"). Sphere id 3 straddles the periodic z boundary in frame 0.
SPHERES = {  # id: (type, radius, (x, y, z) frame 0, (x, y, z) frame 1)
    1: (1, 1.0, (1.0, 4.0, 4.0), (1.5, 4.25, 4.5)),
    2: (1, 0.5, (7.75, 0.0, 3.0), (7.5, 0.5, 3.5)),
    3: (2, 1.25, (4.0, 7.0, 2.25), (4.0, 7.5, 5.5)),
    4: (2, 0.75, (2.5, 1.5, 5.0), (3.0, 2.0, 2.5)),
}
ORDER = [3, 1, 4, 2]        # order of the rows in the file
LO, HI = np.array([0.0, -1.0, 2.0]), np.array([8.0, 9.0, 6.0])


def write_dump(path, radius_col="radius", order=ORDER, with_id=True, bounds="pp ff pp"):
    lines = []
    for f in (0, 1):
        lines += ["ITEM: TIMESTEP", str(100 * f), "ITEM: NUMBER OF ATOMS", str(len(order)),
                  "ITEM: BOX BOUNDS %s" % bounds]
        lines += ["%r %r" % (LO[d], HI[d]) for d in range(3)]
        cols = (["id"] if with_id else []) + ["type", radius_col, "x", "y", "z"]
        lines.append("ITEM: ATOMS " + " ".join(cols))
        for i in order:
            t, r, p0, p1 = SPHERES[i]
            p = p0 if f == 0 else p1
            rv = r if radius_col == "radius" else 2 * r
            lines.append(" ".join(([str(i)] if with_id else []) + [str(t), repr(rv)]
                                  + [repr(v) for v in p]))
    Path(path).write_text("\n".join(lines) + "\n")
    return path


def write_triclinic_scaled(path):
    """One frame, triclinic (xy = 2), scaled coordinates xs ys zs, diameters."""
    lo, hi, xy = np.array([-1.0, 2.0, 3.0]), np.array([9.0, 12.0, 13.0]), 2.0
    s = np.array([[0.1, 0.2, 0.3], [0.5, 0.5, 0.5], [0.95, 0.05, 0.7]])
    lines = ["ITEM: TIMESTEP", "7", "ITEM: NUMBER OF ATOMS", "3",
             "ITEM: BOX BOUNDS xy xz yz pp pp pp",
             "%r %r %r" % (lo[0], hi[0] + xy, xy), "%r %r 0.0" % (lo[1], hi[1]),
             "%r %r 0.0" % (lo[2], hi[2]), "ITEM: ATOMS id type diameter xs ys zs"]
    for i, row in enumerate(s):
        lines.append("%d 1 2.0 %r %r %r" % (i + 1, *row))
    Path(path).write_text("\n".join(lines) + "\n")
    x = lo[0] + s[:, 0] * 10.0 + s[:, 1] * xy
    return np.column_stack((x, lo[1] + 10.0 * s[:, 1], lo[2] + 10.0 * s[:, 2]))


def expected(frame):
    ids = sorted(SPHERES)
    pos = np.array([SPHERES[i][2 + frame] for i in ids])
    rad = np.array([SPHERES[i][1] for i in ids])
    typ = np.array([SPHERES[i][0] for i in ids])
    return np.array(ids), typ, rad, pos


@pytest.mark.parametrize("engine,tol", [("text", 0.0), ("mdanalysis", 1e-5)])
@pytest.mark.parametrize("radius_col", ["radius", "diameter"])
def test_read_back_positions_radii_box(tmp_path, engine, tol, radius_col):
    path = write_dump(tmp_path / "d.dump", radius_col=radius_col)
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)     # no fallback to the text reader
        frames = dumps.read_dump(path, engine=engine)
    assert len(frames) == 2
    for f, fr in enumerate(frames):
        ids, typ, rad, pos = expected(f)
        assert fr.step == 100 * f
        np.testing.assert_array_equal(fr.ids, ids)
        np.testing.assert_array_equal(fr.types, typ)
        np.testing.assert_array_equal(fr.radii, rad)
        np.testing.assert_allclose(fr.positions, pos, rtol=0, atol=tol)
        np.testing.assert_array_equal(fr.box.lo, LO)
        np.testing.assert_array_equal(fr.box.hi, HI)
        assert fr.box.periodic == (True, False, True)
        assert fr.box.volume == pytest.approx(8.0 * 10.0 * 4.0, rel=1e-15)


@pytest.mark.parametrize("engine,tol", [("text", 1e-12), ("mdanalysis", 1e-5)])
def test_triclinic_scaled_coordinates(tmp_path, engine, tol):
    path = tmp_path / "tri.dump"
    pos = write_triclinic_scaled(path)
    with warnings.catch_warnings():
        warnings.simplefilter("error", UserWarning)
        fr = dumps.read_dump(path, engine=engine)[0]
    assert fr.box.tilt == (2.0, 0.0, 0.0)
    np.testing.assert_allclose(fr.box.hi - fr.box.lo, [10.0, 10.0, 10.0])
    np.testing.assert_array_equal(fr.radii, [1.0, 1.0, 1.0])
    np.testing.assert_allclose(fr.positions, pos, rtol=0, atol=tol)
    # y bins with an xy tilt are fine, x bins are refused
    dumps.phi_profile(fr.positions, fr.radii, fr.box, "y", 5)
    with pytest.raises(ValueError, match="tilt"):
        dumps.phi_profile(fr.positions, fr.radii, fr.box, "x", 5)


def test_mdanalysis_falls_back_without_id_column(tmp_path):
    path = write_dump(tmp_path / "noid.dump", with_id=False, order=sorted(SPHERES))
    with pytest.warns(UserWarning, match="text reader"):
        frames = dumps.read_dump(path)
    ids, typ, rad, pos = expected(0)
    np.testing.assert_array_equal(frames[0].positions, pos)
    np.testing.assert_array_equal(frames[0].radii, rad)


def test_missing_radius_column(tmp_path):
    path = tmp_path / "norad.dump"
    path.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n"
                    "0 5\n0 5\n0 5\nITEM: ATOMS id type x y z\n1 1 1.0 2.0 3.0\n")
    with pytest.raises(ValueError, match="radius"):
        dumps.read_dump(path, engine="text")
    fr = dumps.read_dump(path, engine="text", default_radius=0.5)[0]
    assert fr.radii[0] == 0.5


# ---------------------------------------------------------------------------------------------
# Overlap volumes
# ---------------------------------------------------------------------------------------------

def quad_overlap(c, R, a, b):
    lo, hi = max(a, c - R), min(b, c + R)
    if lo >= hi:
        return 0.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")     # "roundoff error detected": the integrand is exact
        v, _ = quad(lambda z: math.pi * (R * R - (z - c) ** 2), lo, hi, epsabs=1e-14,
                    epsrel=1e-14)
    return v


def test_overlap_matches_quadrature():
    rng = np.random.default_rng(7)
    cases = [(0.0, 1.0, -2.0, 2.0), (0.0, 1.0, -1.0, 1.0), (0.0, 1.0, 1.0, 2.0),
             (0.0, 1.0, 0.999999, 3.0), (0.3, 1.0, -5.0, 0.0), (2.0, 0.5, 0.0, 1.0)]
    for _ in range(300):
        c, R = rng.uniform(-3, 3), rng.uniform(0.1, 2.0)
        a = rng.uniform(-5, 5)
        cases.append((c, R, a, a + rng.uniform(1e-3, 4.0)))
    for c, R, a, b in cases:
        exact = float(dumps.slab_overlap_volume(c, R, a, b))
        ref = quad_overlap(c, R, a, b)
        assert abs(exact - ref) <= 1e-12 * max(1.0, (4.0 / 3.0) * math.pi * R ** 3), (c, R, a, b)
    # a slab containing the whole sphere gets its volume; a disjoint one nothing
    assert dumps.slab_overlap_volume(0.0, 1.5, -2.0, 2.0) == pytest.approx(4.5 * math.pi, rel=1e-15)
    assert dumps.slab_overlap_volume(0.0, 1.0, 1.0, 2.0) == 0.0
    # broadcasting
    v = dumps.slab_overlap_volume(np.zeros((3, 1)), 1.0, np.array([[-1.0, 0.0]]),
                                  np.array([[0.0, 1.0]]))
    np.testing.assert_allclose(v, np.full((3, 2), 2.0 * math.pi / 3.0), rtol=1e-15)


# ---------------------------------------------------------------------------------------------
# Profiles
# ---------------------------------------------------------------------------------------------

def periodic_box(lo=(0.0, 0.0, 0.0), hi=(6.0, 10.0, 5.0), periodic=(True, True, True)):
    return dumps.Box(np.array(lo, float), np.array(hi, float), (0.0, 0.0, 0.0), periodic)


def test_exact_profile_integrates_to_total_volume():
    rng = np.random.default_rng(3)
    box = periodic_box()
    N = 40
    pos = rng.uniform(box.lo, box.hi, size=(N, 3))
    pos[:5, 1] = [0.1, 9.95, -0.3, 10.4, 5.0]          # near/over the periodic boundary
    R = np.full(N, 0.8)
    total = N * (4.0 / 3.0) * math.pi * 0.8 ** 3 / box.volume
    for nbins in (1, 7, 50):
        y, phi = dumps.phi_profile(pos, R, box, "y", nbins)
        assert np.mean(phi) == pytest.approx(total, rel=1e-12)
        assert y[0] == pytest.approx(5.0 / nbins) and y[-1] == pytest.approx(10.0 - 5.0 / nbins)
    # polydisperse, along z
    R2 = rng.uniform(0.3, 1.2, size=N)
    _, phi = dumps.phi_profile(pos, R2, box, "z", 13)
    assert np.mean(phi) == pytest.approx(np.sum(4.0 / 3.0 * math.pi * R2 ** 3) / box.volume,
                                         rel=1e-12)
    _, phic = dumps.phi_profile(pos, R2, box, "z", 13, method="centre")
    assert np.mean(phic) == pytest.approx(np.mean(phi), rel=1e-12)


def test_sphere_straddling_the_periodic_boundary():
    R, c = 1.0, 0.3
    box = periodic_box()
    slab = box.volume / 10.0          # 10 bins of width 1 along y (L = 10)
    cap = math.pi * 0.7 ** 2 * (3 * R - 0.7) / 3.0     # the part below y = 0, height 0.7
    y, phi = dumps.phi_profile(np.array([[3.0, c, 2.5]]), np.array([R]), box, "y", 10)
    assert phi[-1] * slab == pytest.approx(cap, rel=1e-12)
    assert phi[0] * slab == pytest.approx(dumps.slab_overlap_volume(c, R, 0.0, 1.0), rel=1e-13)
    assert phi[1] * slab == pytest.approx(dumps.slab_overlap_volume(c, R, 1.0, 2.0), rel=1e-13)
    assert np.all(phi[2:-1] == 0.0)
    assert phi.sum() * slab == pytest.approx(4.0 / 3.0 * math.pi, rel=1e-12)
    # the same sphere given outside the box (unwrapped) gives the same profile
    _, phi2 = dumps.phi_profile(np.array([[3.0, c + 20.0, 2.5]]), np.array([R]), box, "y", 10)
    np.testing.assert_allclose(phi2, phi, rtol=1e-12, atol=1e-15)
    # along a wall (non-periodic y) the part beyond the wall is not counted
    walls = periodic_box(periodic=(True, False, True))
    _, phiw = dumps.phi_profile(np.array([[3.0, c, 2.5]]), np.array([R]), walls, "y", 10)
    assert phiw[-1] == 0.0
    assert phiw.sum() * slab == pytest.approx(4.0 / 3.0 * math.pi - cap, rel=1e-12)
    # centre binning puts the whole sphere in the bin of its centre
    _, phic = dumps.phi_profile(np.array([[3.0, c, 2.5]]), np.array([R]), box, "y", 10,
                                method="centre")
    assert phic[0] * slab == pytest.approx(4.0 / 3.0 * math.pi, rel=1e-15)
    assert np.all(phic[1:] == 0.0)


def test_bound_inside_periodic_box_and_errors():
    box = periodic_box()
    pos, R = np.array([[3.0, 5.0, 2.5]]), np.array([1.0])
    y, phi = dumps.phi_profile(pos, R, box, "y", 4, lo=4.0, hi=6.0)
    np.testing.assert_allclose(y, [4.25, 4.75, 5.25, 5.75])
    slab = box.volume * 0.5 / 10.0
    assert phi.sum() * slab == pytest.approx(2.0 * math.pi * (1.0 - 1.0 / 3.0), rel=1e-12)
    with pytest.raises(ValueError, match="inside the box"):
        dumps.phi_profile(pos, R, box, "y", 4, lo=-1.0, hi=6.0)
    with pytest.raises(ValueError):
        dumps.phi_profile(pos, R, box, "y", 4, method="nearest")


def test_profile_from_dump_averages_frames_and_selects_types(tmp_path):
    path = write_dump(tmp_path / "d.dump")
    frames = dumps.read_dump(path, engine="text")
    y, phi = dumps.phi_profile_from_dump(path, "y", 5, engine="text")
    per = [dumps.phi_profile(f.positions, f.radii, f.box, "y", 5)[1] for f in frames]
    np.testing.assert_allclose(phi, np.mean(per, axis=0), rtol=1e-14)
    np.testing.assert_allclose(y, [0.0, 2.0, 4.0, 6.0, 8.0])
    # MDAnalysis positions agree to float32 precision
    _, phi_md = dumps.phi_profile_from_dump(path, "y", 5)
    np.testing.assert_allclose(phi_md, phi, rtol=0, atol=1e-5)
    # type 1 only, last frame only, per-frame output
    y1, phi1, each = dumps.phi_profile_from_dump(path, "z", 4, types=[1], frames=[1],
                                                 engine="text", return_frames=True)
    m = frames[1].types == 1
    ref = dumps.phi_profile(frames[1].positions[m], frames[1].radii[m], frames[1].box, "z", 4)[1]
    np.testing.assert_allclose(phi1, ref, rtol=1e-14)
    assert each.shape == (1, 4)
    # periodic z: the type-1 volume is all there
    vol = np.sum(4.0 / 3.0 * math.pi * frames[1].radii[m] ** 3)
    assert np.mean(phi1) * frames[1].box.volume == pytest.approx(vol, rel=1e-12)


def test_write_profile_csv_round_trip(tmp_path):
    y = np.linspace(0.5, 9.5, 10)
    phi = np.linspace(0.5, 0.0, 10)
    p = dumps.write_profile_csv(tmp_path / "prof.csv", y, phi, Sh=0.25, a=1.0, component=3)
    text = p.read_text().splitlines()
    assert text[:4] == ["# Sh = 0.25", "# a = 1.0", "# component = 3", "y,phi"]
    data = np.loadtxt(p, delimiter=",", skiprows=4)
    np.testing.assert_array_equal(data[:, 0], y)
    np.testing.assert_array_equal(data[:, 1], phi)


def test_read_ave_time_vector(tmp_path):
    path = tmp_path / "phi.txt"
    path.write_text("# Time-averaged data for fix prof\n# TimeStep Number-of-rows\n"
                    "# Row c_phi[1] c_phi[2] c_phi[3] c_phi[4]\n"
                    "100 3\n1 0.5 0.1 1 0.2\n2 1.5 0.2 0 0\n3 2.5 0.3 2 0.4\n"
                    "200 3\n1 0.5 0.3 1 0.2\n2 1.5 0.4 0 0\n3 2.5 0.5 2 0.4\n")
    blocks = dumps.read_ave_time_vector(path)
    assert [b[0] for b in blocks] == [100, 200] and blocks[0][1].shape == (3, 4)
    y, phi = dumps.profile_from_ave_time(path)
    np.testing.assert_array_equal(y, [0.5, 1.5, 2.5])
    np.testing.assert_array_equal(phi, [0.3, 0.4, 0.5])
    _, phim = dumps.profile_from_ave_time(path, block="mean")
    np.testing.assert_allclose(phim, [0.2, 0.3, 0.4], rtol=1e-15)
    _, phic = dumps.profile_from_ave_time(path, block=0, phi_column=4)
    np.testing.assert_array_equal(phic, [0.2, 0.0, 0.4])


def test_velocity_profile_of_a_linear_shear(tmp_path):
    """Atoms moving with vx = 2 y (plus type-2 atoms at rest that are filtered out): the slab means
    are 2 x the mean y of the atoms in each slab, exactly."""
    rng = np.random.default_rng(4)
    path = tmp_path / "shear.dump"
    allrows = []
    with open(path, "w") as fh:
        for step in (0, 10, 20):
            y = rng.uniform(0.0, 10.0, 400)
            types = np.where(np.arange(400) < 350, 1, 2)
            vx = np.where(types == 1, 2.0 * y, 0.0)
            allrows.append((y, types))
            fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n400\n"
                     "ITEM: BOX BOUNDS pp ff pp\n0 5\n0 10\n0 5\nITEM: ATOMS id type x y z vx vy vz\n")
            for k in range(400):
                fh.write(f"{k + 1} {types[k]} 1.0 {y[k]!r} 2.0 {vx[k]!r} 0 0\n")
    yc, v, n = dumps.velocity_profile(path, axis=1, component=0, nbins=5, types=[1])
    assert np.allclose(yc, [1, 3, 5, 7, 9])
    ys = np.concatenate([y[t == 1] for y, t in allrows])
    for k in range(5):
        sel = (ys >= 2 * k) & (ys < 2 * k + 2)
        assert v[k] == pytest.approx(2.0 * ys[sel].mean(), rel=1e-12)
        assert n[k] == pytest.approx(sel.sum() / 3.0)
    # the last frame only, and a missing column
    _, v1, _ = dumps.velocity_profile(path, nbins=5, types=[1], frames=slice(-1, None))
    y_last, t_last = allrows[-1]
    sel = (y_last[t_last == 1] < 2.0)
    assert v1[0] == pytest.approx(2.0 * y_last[t_last == 1][sel].mean(), rel=1e-12)
    _, v2, _ = dumps.velocity_profile(path, nbins=5, types=[1], last_fraction=1.0 / 3.0)
    assert np.array_equal(v1, v2)
    with pytest.raises(ValueError, match="no column"):
        dumps.velocity_profile(_no_velocity_dump(tmp_path), nbins=2)


def _no_velocity_dump(tmp_path):
    path = tmp_path / "novel.dump"
    path.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n"
                    "0 1\n0 1\n0 1\nITEM: ATOMS id type x y z\n1 1 0.5 0.5 0.5\n")
    return path
