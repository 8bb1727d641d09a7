"""compute lubrough/phi: exact sphere-slab volume fraction.

References: numerical quadrature (scipy.integrate.quad) of the disc area pi (R^2 - (z-c)^2)
over each slab, periodic images added here; the total solid volume N V_p / V.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from conftest import run_lmp, lammps_error, garray, rel

L = (6.0, 8.0, 10.0)


def scene(spheres, dim="z", nbins=7, tilt=(0.0, 0.0, 0.0), boundary="p p p", extra=""):
    s = ["units lj", "atom_style sphere", f"boundary {boundary}",
         f"region box prism 0 {L[0]} 0 {L[1]} 0 {L[2]} {tilt[0]} {tilt[1]} {tilt[2]}",
         "create_box 1 box"]
    for k, (x, y, z, r) in enumerate(spheres):
        s.append(f"create_atoms 1 single {x} {y} {z}")
        s.append(f"set atom {k + 1} diameter {2 * r}")
    s.append(f"compute phi all lubrough/phi {dim} {nbins} {extra}")
    s.append("run 0 post no")
    return "\n".join(s)


def run_phi(spheres, **kw):
    lmp = run_lmp(scene(spheres, **kw))
    assert lmp.get_natoms() == len(spheres), "a sphere centre lies outside the box"
    return lmp


def quad_profile(centres, radii, lo, hi, nbins, period=None):
    """Solid volume per slab by quadrature, with images c + k*period if periodic."""
    edges = np.linspace(lo, hi, nbins + 1)
    vol = np.zeros(nbins)
    for c0, r in zip(centres, radii):
        shifts = [0.0] if period is None else [k * period for k in (-2, -1, 0, 1, 2)]
        for s in shifts:
            c = c0 + s
            for b in range(nbins):
                a, e = max(edges[b], c - r), min(edges[b + 1], c + r)
                if a < e:
                    vol[b] += quad(lambda z: math.pi * (r * r - (z - c) ** 2), a, e,
                                   epsabs=0.0, epsrel=1e-13)[0]
    return vol


SPHERES = [(1.0, 1.0, 1.3, 0.5), (3.0, 2.0, 4.77, 0.9), (2.0, 5.0, 5.1, 0.31),
           (5.5, 7.5, 8.2, 1.2), (0.5, 3.5, 9.6, 0.7)]   # the last two cross the periodic z boundary


def test_exact_overlap_against_quadrature():
    lmp = run_phi(SPHERES)
    a = garray(lmp, "phi")
    vbin = L[0] * L[1] * L[2] / 7
    ref = quad_profile([s[2] for s in SPHERES], [s[3] for s in SPHERES], 0.0, L[2], 7, L[2])
    assert rel(a[:, 1] * vbin, ref) < 1e-12
    # each slab individually to 1e-12 of its own value
    nz = ref > 0
    assert np.max(np.abs(a[nz, 1] * vbin / ref[nz] - 1.0)) < 1e-12
    assert np.allclose(a[:, 0], (np.arange(7) + 0.5) * L[2] / 7, rtol=0, atol=1e-14)
    # the profile integrates to N V_p / V exactly
    vtot = sum(4.0 / 3.0 * math.pi * s[3] ** 3 for s in SPHERES)
    assert abs(a[:, 1].mean() / (vtot / (L[0] * L[1] * L[2])) - 1.0) < 1e-13
    # centre binning: counts and phi of the spheres centred in each bin
    counts = np.zeros(7)
    vc = np.zeros(7)
    for s in SPHERES:
        b = int(s[2] / (L[2] / 7))
        counts[b] += 1
        vc[b] += 4.0 / 3.0 * math.pi * s[3] ** 3
    assert np.array_equal(a[:, 2], counts)
    assert rel(a[:, 3] * vbin, vc) < 1e-14


def test_nonperiodic_clipping_and_bound():
    # z non-periodic: nothing counted beyond the bins, no images; bound restricts the range
    sph = [(1.0, 1.0, 0.3, 0.5), (3.0, 2.0, 4.77, 0.9), (2.0, 5.0, 9.9, 0.4)]
    lmp = run_phi(sph, boundary="p p f", nbins=5, extra="bound 0.0 9.0")
    a = garray(lmp, "phi")
    vbin = L[0] * L[1] * 9.0 / 5
    ref = quad_profile([s[2] for s in sph], [s[3] for s in sph], 0.0, 9.0, 5)
    assert rel(a[:, 1] * vbin, ref) < 1e-12
    assert np.allclose(a[:, 0], (np.arange(5) + 0.5) * 9.0 / 5, rtol=0, atol=1e-14)


def test_triclinic_y_bins_with_xy_tilt():
    # planes of constant reduced y are planes y = const with only xy tilt; periodic images
    # along y are at y +- Ly (and x shifted by xy: irrelevant for y slabs)
    sph = [(4.0, 0.2, 1.0, 0.6), (7.5, 5.0, 3.0, 0.8), (4.0, 7.9, 6.0, 0.5), (5.0, 3.3, 8.0, 1.0)]
    lmp = run_phi(sph, dim="y", nbins=6, tilt=(3.0, 0.0, 0.0))
    a = garray(lmp, "phi")
    vbin = L[0] * L[1] * L[2] / 6
    ref = quad_profile([s[1] for s in sph], [s[3] for s in sph], 0.0, L[1], 6, L[1])
    assert rel(a[:, 1] * vbin, ref) < 1e-12


def test_centre_binning_is_noisier():
    rng = np.random.default_rng(7)
    n = 300
    pos = rng.uniform(0.0, 1.0, (n, 3)) * np.array(L)
    sph = [(p[0], p[1], p[2], 0.35) for p in pos]
    lmp = run_phi(sph, nbins=20)
    a = garray(lmp, "phi")
    phi_mean = n * 4.0 / 3.0 * math.pi * 0.35**3 / (L[0] * L[1] * L[2])
    assert abs(a[:, 1].mean() / phi_mean - 1.0) < 1e-13
    assert abs(a[:, 3].mean() / phi_mean - 1.0) < 1e-13
    assert not np.allclose(a[:, 1], a[:, 3])
    assert np.std(a[:, 3]) > 1.2 * np.std(a[:, 1])
    assert a[:, 2].sum() == n


def test_with_fix_ave_time():
    lmp = run_lmp(scene(SPHERES) + "\nfix av all ave/time 1 1 1 c_phi[2] mode vector\nrun 2 post no")
    a = garray(lmp, "phi")
    ave = np.array([lmp.extract_fix("av", 0, 1, i) for i in range(7)])
    assert rel(ave, a[:, 1]) < 1e-15


BASE = """units lj
atom_style sphere
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 single 5 5 5"""


@pytest.mark.parametrize("cmd,msg", [
    ("compute p all lubrough/phi", "missing argument"),
    ("compute p all lubrough/phi z", "missing argument"),
    ("compute p all lubrough/phi w 10", "dimension must be x, y or z, got 'w'"),
    ("compute p all lubrough/phi z 0", "number of bins must be > 0, got 0"),
    ("compute p all lubrough/phi z -3", "number of bins must be > 0"),
    ("compute p all lubrough/phi z 5 bound 4 2", "bound: lo 4 must be < hi 2"),
    ("compute p all lubrough/phi z 5 bound 4", "missing argument"),
    ("compute p all lubrough/phi z 5 foo", "Unknown compute lubrough/phi keyword 'foo'"),
    ("compute p nogroup lubrough/phi z 5", "Could not find compute group ID"),
])
def test_errors(cmd, msg):
    err = lammps_error(BASE + "\n" + cmd)
    assert msg in err, err


def test_errors_geometry():
    err = lammps_error("units lj\natom_style sphere\nregion box prism 0 10 0 10 0 10 2 0 0\n"
                       "create_box 1 box\ncompute p all lubrough/phi x 5\nrun 0")
    assert "cannot bin along x in a triclinic box with xy or xz tilt" in err
    err = lammps_error("units lj\natom_style sphere\nregion box prism 0 10 0 10 0 10 0 0 1\n"
                       "create_box 1 box\ncompute p all lubrough/phi y 5\nrun 0")
    assert "cannot bin along y in a triclinic box with yz tilt" in err
    err = lammps_error(BASE + "\ncompute p all lubrough/phi z 5 bound -1 5\nrun 0")
    assert "exceeds the periodic box" in err
    err = lammps_error("units lj\natom_style atomic\nregion box block 0 1 0 1 0 1\n"
                       "create_box 1 box\ncompute p all lubrough/phi z 5")
    assert "requires atom attribute radius" in err
