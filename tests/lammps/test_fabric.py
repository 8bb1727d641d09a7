"""compute lubrough/fabric: the fabric tensor <n (x) n> of the asperity contacts (u < h_c) and of
the lubricated pairs with u_n < gap * abar, globally and per bin, with principal values and axes.

References: an independent numpy computation from a dump read with MDAnalysis (minimum image in
the sheared triclinic box), the pair's own contact and range counters (compute pair lubrough,
c_W[37] and c_W[38], from the force loop), isotropy of a random packing (1/3 I within a
jackknife error over spheres), the compressive axis (135 degrees in the x-y plane) of a dense
packing under simple shear, rank and newton invariance, and the error messages.
"""

import math
import warnings
from pathlib import Path

import numpy as np
import pytest

from conftest import garray, lammps_error, run_input, run_lmp, box
from lubrough_testing import random_packing, write_data

# columns of one set (conftest/garray give 0-based indices)
COUNT, TENSOR, VALUES, AXES, NCOLS = 0, slice(1, 10), slice(10, 13), slice(13, 22), 22
CONTACT, GAP = 0, 1


def principal_checks(row, tol=1e-12):
    """The compute's principal values/axes of one set agree with its own tensor: F a = lambda a,
    ascending, unit, orthogonal, largest component positive."""
    f = row[TENSOR].reshape(3, 3)
    vals = row[VALUES]
    axes = row[AXES].reshape(3, 3)
    assert np.all(np.diff(vals) >= 0.0), vals
    for k in range(3):
        a = axes[k]
        assert abs(np.linalg.norm(a) - 1.0) < tol
        assert np.max(np.abs(f @ a - vals[k] * a)) < 10 * tol
        big = np.argmax(np.abs(a))
        assert a[big] > 0.0
    assert np.max(np.abs(axes @ axes.T - np.eye(3))) < 10 * tol
    assert abs(np.trace(f) - 1.0) < tol and abs(vals.sum() - 1.0) < tol


def pairs_numpy(pos, rad, hmat, origin):
    """All pairs (i < j) with the minimum-image vector d = x_i - x_j in the periodic box whose
    edge vectors are the rows of hmat: (i, j, d, r, u_n, reduced midpoint)."""
    n = len(rad)
    i, j = np.triu_indices(n, 1)
    hinv = np.linalg.inv(hmat)            # reduced s = (x - origin) @ hinv
    d = pos[i] - pos[j]
    ds = d @ hinv
    ds -= np.round(ds)                    # exact minimum image for |d| < half of every plane width
    d = ds @ hmat
    r = np.linalg.norm(d, axis=1)
    un = r - rad[i] - rad[j]
    mid = (pos[j] - origin) @ hinv + 0.5 * ds
    mid -= np.floor(mid)
    return i, j, d, r, un, mid


def fabric_numpy(d, r, sel):
    n = d[sel] / r[sel, None]
    if len(n) == 0:
        return 0, np.zeros((3, 3))
    return len(n), np.einsum("pa,pb->ab", n, n) / len(n)


def read_dump_mdanalysis(path):
    """Positions (float64 of MDAnalysis' float32), the box edge vectors (rows), ids, and the radii
    (MDAnalysis 2.4 does not expose the radius column: read from the text, sorted by id)."""
    import MDAnalysis
    from MDAnalysis.lib.mdamath import triclinic_vectors
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = MDAnalysis.Universe(str(path), format="LAMMPSDUMP")
        ts = u.trajectory[-1]
        pos = np.asarray(ts.positions, dtype=np.float64)
        hmat = np.asarray(triclinic_vectors(ts.dimensions), dtype=np.float64)
        ids = np.asarray(u.atoms.ids)
    lines = Path(path).read_text().splitlines()
    k = next(n for n, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    tab = np.array([[float(v) for v in l.split()] for l in lines[k + 1:]])
    tab = tab[np.argsort(tab[:, cols.index("id")])]
    order = np.argsort(ids)
    return pos[order], hmat, ids[order], tab[:, cols.index("radius")]


def shear_box_scene(data, eps, extra, law="", steps=20, tilt=0.35):
    return f"""units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
read_data {data}
change_box all xy final $({tilt}*lx) remap units box
pair_style lubrough 1.0 {law}
pair_coeff * * kn 1e4 ktratio 0.5 mu 0.5 eps {eps}
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
timestep 5e-4
velocity all ramp vx 0.0 $(ly) y 0.0 $(ly) sum no units box
fix integrate all nve/sphere
fix shear all deform 1 xy erate 1.0 remap v flip yes units box
compute W all pair lubrough
{extra}
thermo_style custom step c_W[37] c_W[38]
thermo_modify norm no
run {steps} post no
"""


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    """250 spheres (radius ~1, 5 % polydisperse) at phi 0.30 by random sequential addition, their
    diameters then enlarged by 3 % so that many pairs overlap or nearly touch."""
    d = tmp_path_factory.mktemp("fabric")
    L, x, r = random_packing(250, 0.30, seed=17)
    write_data(d / "data.pack", L, x, 1.03 * r)
    return d / "data.pack"


# ------------------------------------------------------------------------------------------------
# against numpy from the dump


CONTACT_ONLY = "normal no tangential no rolling no twisting no"


@pytest.mark.parametrize("law", ["contact only", "full"])
def test_against_numpy_from_mdanalysis_dump(packing, tmp_path, law):
    """In a box tilted by 0.35 l_x and sheared further (minimum image across the tilted
    boundaries), counts, tensors, principal values and axes, globally and in 4 y bins, equal
    numpy's from the dump read by MDAnalysis, for the sets that are functions of the positions:
    the contacts of the contact-only law (u < h_c is u_n < h_c there) and the pairs within the gap
    of the full law (u_n < gap abar). The contacts of the full law (stored gap u < h_c) are the
    pair's own count of its force loop (c_W[38]), and the pairs within the default gap (the
    pair's cutoff) those in its range (c_W[37]) less those held beyond it."""
    eps, gap, nb = 0.02, 0.3, 4
    dump = tmp_path / "final.dump"
    extra = (f"compute f all lubrough/fabric gap {gap}\n"
             f"compute fb all lubrough/fabric gap {gap} bin y {nb}\n"
             "compute fd all lubrough/fabric\n")
    # fix deform changes the box at the end of a step, after the forces: the ghost images of that
    # step's pairs are those of the box before. A run 0 without it makes them those of the dump's
    lmp = run_lmp(shear_box_scene(packing, eps, extra, law=CONTACT_ONLY if law != "full" else "") +
                  "unfix shear\nrun 0 post no\n" +
                  f"write_dump all custom {dump} id type radius x y z modify format float %.17g\n")
    f = garray(lmp, "f")
    fb = garray(lmp, "fb")
    fd = garray(lmp, "fd")
    lmp.command("variable w37 equal c_W[37]")
    lmp.command("variable w38 equal c_W[38]")
    w37, w38 = lmp.extract_variable("w37"), lmp.extract_variable("w38")
    lo, hi, xy, yz, xz = box(lmp)
    assert f.shape == (2, NCOLS) and fb.shape == (nb, 1 + 2 * NCOLS)
    assert abs(xy) > 0.1 * (hi[0] - lo[0])    # a tilted box

    pos, hmat, ids, rad = read_dump_mdanalysis(dump)
    # MDAnalysis' reading of the box and the positions (origin subtracted) agrees with LAMMPS'
    assert np.allclose(hmat, [[hi[0] - lo[0], 0, 0], [xy, hi[1] - lo[1], 0], [xz, yz, hi[2] - lo[2]]],
                       rtol=1e-6, atol=1e-5)
    nloc = lmp.extract_global("nlocal")
    xl = np.array(lmp.numpy.extract_atom("x"))[:nloc]
    xl = xl[np.argsort(np.array(lmp.numpy.extract_atom("id"))[:nloc])]
    shift = xl - pos
    assert np.max(np.abs(shift - shift.mean(axis=0))) < 1e-5
    lmp.close()

    i, j, d, r, un, mid = pairs_numpy(pos, rad, hmat, np.zeros(3))
    abar = 0.5 * (rad[i] + rad[j])
    lims = {CONTACT: eps * (rad[i] + rad[j]), GAP: gap * abar}
    sets = {s: un < lim for s, lim in lims.items()}
    print(f"{law}: contacts {f[CONTACT, COUNT]:.0f} (u_n < h_c: {sets[CONTACT].sum()}), pairs "
          f"within the gap {f[GAP, COUNT]:.0f} (numpy {sets[GAP].sum()}); c_W[37] {w37:.0f}, "
          f"c_W[38] {w38:.0f}")
    check = [CONTACT] if law != "full" else [GAP]
    if law != "full":    # no lubrication: no lubricated pairs
        assert f[GAP, COUNT] == 0 and np.all(f[GAP] == 0.0) and np.all(fd[GAP] == 0.0)
        assert f[CONTACT, COUNT] == w38
    else:
        assert f[CONTACT, COUNT] == w38 and f[CONTACT, COUNT] > 20
        principal_checks(f[CONTACT])
        # u_n < 2 abar, up to the pairs that float32 positions leave undecided
        near = np.abs(un - 2.0 * abar) < 2e-5
        assert np.sum((un < 2.0 * abar) & ~near) <= fd[GAP, COUNT] <= np.sum((un < 2.0 * abar) | near)
        assert fd[GAP, COUNT] <= w37
        assert np.array_equal(fd[CONTACT], f[CONTACT])
    b = np.minimum((mid[:, 1] * nb).astype(int), nb - 1)
    for s in check:
        sel = sets[s]
        # float32 positions (rounding <= 1e-6 here, u_n to < 4e-6): no pair within 2e-5 of the
        # threshold, no midpoint at a bin edge
        assert np.min(np.abs(un - lims[s])) > 2e-5
        assert np.min(np.abs(mid[sel, 1] * nb - np.round(mid[sel, 1] * nb))) > 1e-5
        assert sel.sum() > 50
        n, fab = fabric_numpy(d, r, sel)
        assert f[s, COUNT] == n
        assert np.max(np.abs(f[s, TENSOR] - fab.reshape(9))) < 2e-5
        principal_checks(f[s])
        w, v = np.linalg.eigh(fab)
        assert np.max(np.abs(f[s, VALUES] - w)) < 2e-5
        assert np.min(np.diff(w)) > 1e-2    # distinct values: axes defined
        for k in range(3):
            assert abs(abs(np.dot(f[s, AXES].reshape(3, 3)[k], v[:, k])) - 1.0) < 1e-6
        for k in range(nb):
            row = fb[k, 1 + s * NCOLS: 1 + (s + 1) * NCOLS]
            nk, fk = fabric_numpy(d, r, sel & (b == k))
            assert row[COUNT] == nk, (s, k)
            assert np.max(np.abs(row[TENSOR] - fk.reshape(9))) < 2e-5
            if nk > 0:
                principal_checks(row)
    # bins add up to the global sets
    for s in (CONTACT, GAP):
        cols = fb[:, 1 + s * NCOLS: 1 + (s + 1) * NCOLS]
        cnt = cols[:, COUNT]
        assert cnt.sum() == f[s, COUNT]
        if cnt.sum() > 0:
            assert np.max(np.abs((cnt[:, None] * cols[:, TENSOR]).sum(axis=0) / cnt.sum()
                                 - f[s, TENSOR])) < 1e-13
    assert np.allclose(fb[:, 0], lo[1] + (np.arange(nb) + 0.5) * (hi[1] - lo[1]) / nb)


# ------------------------------------------------------------------------------------------------
# isotropy


def jackknife_fabric(d, r, i, j, sel, n_atoms, groups=10):
    """Fabric of the selected pairs and its delete-a-group jackknife standard error over groups of
    spheres (a pair is dropped with either sphere), which includes the correlation of the pairs
    that share a sphere."""
    _, full = fabric_numpy(d, r, sel)
    g = np.arange(n_atoms) % groups
    est = []
    for k in range(groups):
        keep = sel & (g[i] != k) & (g[j] != k)
        est.append(fabric_numpy(d, r, keep)[1])
    est = np.array(est)
    err = np.sqrt((groups - 1) / groups * np.sum((est - est.mean(axis=0)) ** 2, axis=0))
    return full, err


def isotropic_case(tmp_path, zscale):
    L, x, rad = random_packing(500, 0.30, seed=5)
    x = x.copy()
    x[:, 2] *= zscale
    data = tmp_path / f"data.iso{zscale}"
    write_data(data, L, x, rad)
    if zscale != 1.0:    # the box shrunk along z with the positions
        text = data.read_text().replace(f"0 {L!r} zlo zhi", f"0 {zscale * L!r} zlo zhi")
        data.write_text(text)
    lmp = run_lmp(f"""units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
read_data {data}
pair_style lubrough 1.0
pair_coeff * * kn 1e4 eps 0.05
compute f all lubrough/fabric gap 1.0
run 0 post no""")
    f = garray(lmp, "f")
    lmp.close()
    hmat = np.diag([L, L, zscale * L])
    i, j, d, r, un, _ = pairs_numpy(x, rad, hmat, np.zeros(3))
    out = {}
    for s, lim in ((CONTACT, 0.05 * (rad[i] + rad[j])), (GAP, 0.5 * (rad[i] + rad[j]))):
        sel = un < lim
        full, err = jackknife_fabric(d, r, i, j, sel, len(rad))
        assert f[s, COUNT] == sel.sum()
        assert np.max(np.abs(f[s, TENSOR] - full.reshape(9))) < 1e-12
        # the naive error of independent pairs: var(n_x^2) = 4/45, var(n_x n_y) = 1/15
        naive = np.sqrt(np.where(np.eye(3) > 0, 4.0 / 45.0, 1.0 / 15.0) / sel.sum())
        out[s] = (f[s, TENSOR].reshape(3, 3), err, naive, int(sel.sum()))
    return out


def test_random_packing_is_isotropic(tmp_path):
    """A random packing: <n (x) n> = I/3 within 4 jackknife standard errors, component by
    component, for the contacts (u < h_c = 0.1 abar) and the pairs within one mean radius; the
    contacts of an affinely compressed copy (z x 0.75) fail the same test by far (the pairs within
    one radius hardly notice such a compression: the rotation of their normals and the selection
    of the pairs that come closer compensate)."""
    for s, (fab, err, naive, n) in isotropic_case(tmp_path, 1.0).items():
        dev = np.abs(fab - np.eye(3) / 3.0)
        print(f"set {s}: {n} pairs, max |F - I/3| = {dev.max():.4f}, jackknife errors "
              f"{err.min():.4f}..{err.max():.4f}, independent-pair errors {naive.min():.4f}.."
              f"{naive.max():.4f}, max deviation / error = {(dev / err).max():.2f}")
        assert n > 100
        # the jackknife error is of the size the pair count implies (not degenerate)
        assert np.all(err > 0.3 * naive) and np.all(err < 3.0 * naive)
        assert np.all(dev < 4.0 * err), (dev, err)
    # the test has power: an anisotropic packing is detected
    for s, (fab, err, naive, n) in isotropic_case(tmp_path, 0.75).items():
        dev = np.abs(fab - np.eye(3) / 3.0)
        print(f"compressed, set {s}: F_zz = {fab[2, 2]:.4f}, max deviation / error = "
              f"{(dev / err).max():.1f}")
        if s == CONTACT:
            assert fab[2, 2] > 1.0 / 3.0 + 6.0 * err[2, 2]


# ------------------------------------------------------------------------------------------------
# sheared dense packing


def dense_shear_input(data):
    return f"""units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
read_data {data}
set group all density 1.0
# compression to phi = 0.52: contact only, damped
pair_style lubrough 1.0 normal no tangential no rolling no twisting no friction no
pair_coeff 1 1 kn 1e4 eps 1e-2
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
timestep 2e-3
fix integrate all nve/sphere
fix damp all viscous 1.0
variable Vs atom 4.0/3.0*PI*radius^3
compute Vsum all reduce sum v_Vs
thermo_style custom step c_Vsum
run 0 post no
variable Lf equal $((c_Vsum/0.52)^(1.0/3.0))
fix squeeze all deform 1 x final 0 ${{Lf}} y final 0 ${{Lf}} z final 0 ${{Lf}} remap x units box
run 3000 post no
unfix squeeze
run 1000 post no
unfix damp
# simple shear of the lubricated rough spheres, St = Re_p = 0.03
reset_timestep 0
set group all density 0.03
pair_style lubrough 1.0
pair_coeff 1 1 kn 1e4 ktratio 0.5 mu 0.5 eps 1e-2
velocity all ramp vx 0.0 $(ly) y 0.0 $(ly) sum no units box
fix shear all deform 1 xy erate 1.0 remap v flip yes units box
fix dts all lubrough/timestep 0.8 bound 2.5
run 0 post no
unfix dts
compute W all pair lubrough
compute f all lubrough/fabric gap 0.1
compute s all lubrough/stress principal yes
thermo_style custom step c_W[38] c_f[1][1]
thermo_modify norm no
run $(round(0.5/dt)) post no
"""


def angle_xy(a):
    return math.degrees(math.atan2(a[1], a[0])) % 180.0


def test_sheared_dense_packing_compressive_axis(tmp_path):
    """250 spheres at phi = 0.52 under simple shear (v_x = gdot y, fix deform xy erate): after a
    strain of 0.5, at strains 0.5, 0.75 and 1.0 the major axis of the contact fabric lies in the
    flow-gradient plane within 20 degrees of 135 (the compressive axis of the flow), with an
    anisotropy lambda_3 - lambda_1 of several standard errors; so does the near-pair fabric
    (within 0.1 mean radii); the total particle stress's most compressive axis (compute
    lubrough/stress principal yes) lies within 15 degrees of 135."""
    L, x, r = random_packing(250, 0.30, seed=11)
    write_data(tmp_path / "data.pack", L, x, r)
    lmp = run_lmp(dense_shear_input(tmp_path / "data.pack"))
    nstep = int(round(0.25 / lmp.extract_global("dt")))
    for k in range(3):
        if k:
            lmp.command(f"run {nstep} post no")
        f = garray(lmp, "f")
        s = garray(lmp, "s")
        lmp.command("variable w38 equal c_W[38]")
        assert f[CONTACT, COUNT] == lmp.extract_variable("w38")
        msg = []
        for st, tol in ((CONTACT, 20.0), (GAP, 25.0)):
            principal_checks(f[st])
            major = f[st, AXES].reshape(3, 3)[2]
            vals = f[st, VALUES]
            n = f[st, COUNT]
            ang = angle_xy(major)
            msg.append(f"set {st}: {int(n)} pairs, values {np.round(vals, 3)}, major axis "
                       f"{np.round(major, 3)} at {ang:.1f} deg")
            assert n > 200
            assert abs(major[2]) < 0.35, msg[-1]
            assert abs(ang - 135.0) < tol, msg[-1]
            assert vals[2] - vals[0] > 5.0 * math.sqrt(4.0 / 45.0 / n), msg[-1]
        comp = s[8, 12:15]    # total stress, axis of the smallest (most compressive) value
        ang = angle_xy(comp)
        msg.append(f"stress: values {np.round(s[8, 9:12], 2)}, compressive axis {np.round(comp, 3)} "
                   f"at {ang:.1f} deg")
        print("; ".join(msg))
        assert s[8, 9] < 0.0 and abs(comp[2]) < 0.3
        assert abs(ang - 135.0) < 15.0, msg[-1]
    lmp.close()


# ------------------------------------------------------------------------------------------------
# ranks and newton


def read_ave_vector(path):
    """The last block of a fix ave/time mode vector file: rows x columns (row index dropped)."""
    lines = [l for l in Path(path).read_text().splitlines() if not l.startswith("#")]
    blocks, k = [], 0
    while k < len(lines):
        step, n = map(int, lines[k].split()[:2])
        blocks.append((step, np.array([[float(v) for v in l.split()[1:]] for l in lines[k + 1:k + 1 + n]])))
        k += 1 + n
    return blocks


def test_ranks_and_newton_agree(packing):
    """1 rank and 2 ranks (the Lees-Edwards y boundary and the rank boundary cutting pairs), newton
    on and off: the same counts and, to 1e-9, the same tensors and principal values at 3 steps."""
    extra = ("compute f all lubrough/fabric gap 0.5\n"
             "compute fb all lubrough/fabric gap 0.5 bin y 3\n"
             "fix af all ave/time 20 1 20 c_f[*] mode vector file fab.txt format ' %.17g'\n"
             "fix ab all ave/time 20 1 20 c_fb[*] mode vector file fabb.txt format ' %.17g'\n")
    text = Path(packing).read_text()
    results = {}
    for nprocs, newton, grid in ((1, "on", "* * *"), (1, "off", "* * *"), (2, "on", "1 2 1"),
                                 (2, "off", "1 2 1")):
        script = (f"newton {newton}\nprocessors {grid}\n" +
                  shear_box_scene("data.pack", 0.02, extra, steps=60))
        d = run_input(script, nprocs=nprocs, files={"data.pack": text})
        results[(nprocs, newton)] = (read_ave_vector(d / "fab.txt"), read_ave_vector(d / "fabb.txt"))
    ref = results[(1, "on")]
    assert len(ref[0]) == 4    # steps 0, 20, 40, 60
    assert ref[0][-1][1][CONTACT, COUNT] > 20
    for key, res in results.items():
        for a, b, first in zip(ref, res, (0, 1)):    # global: sets from column 0; bins: from 1
            assert len(a) == len(b)
            for (s1, x1), (s2, x2) in zip(a, b):
                assert s1 == s2 and x1.shape == x2.shape
                cnt = list(range(first, x1.shape[1], NCOLS))
                assert np.array_equal(x1[:, cnt], x2[:, cnt]), (key, s1)
                assert np.max(np.abs(x1 - x2)) < 1e-9, (key, s1, np.max(np.abs(x1 - x2)))


# ------------------------------------------------------------------------------------------------
# no pairs, warnings, errors

BASE = """units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 single 2 2 2
create_atoms 1 single 7 7 7
set group all diameter 1.0 density 1.0"""
PAIR = "pair_style lubrough 1.0\npair_coeff * * kn 1000"


def test_no_pairs_gives_zeros():
    lmp = run_lmp(BASE + "\n" + PAIR + "\ncompute f all lubrough/fabric\n"
                  "compute fb all lubrough/fabric bin x 2\nthermo_style custom step c_f[1][1]\n"
                  "run 0 post no")
    f = garray(lmp, "f")
    fb = garray(lmp, "fb")
    assert np.all(np.isfinite(f)) and np.all(f == 0.0)
    assert np.all(np.isfinite(fb)) and np.all(fb[:, 1:] == 0.0)
    assert np.allclose(fb[:, 0], [2.5, 7.5])
    lmp.close()


def test_warnings_without_contact_or_lubrication():
    d = run_input(BASE + "\npair_style lubrough 1.0 contact no friction no\npair_coeff * * kn 1000\n"
                  "compute f all lubrough/fabric\nthermo_style custom step c_f[1][1]\nrun 0 post no\n")
    log = (d / "log.lammps").read_text()
    assert "the contact rows count 0 pairs" in log
    d = run_input(BASE + "\npair_style lubrough 1.0 normal no tangential no rolling no twisting no\n"
                  "pair_coeff * * kn 1000\ncompute f all lubrough/fabric\n"
                  "thermo_style custom step c_f[2][1]\nrun 0 post no\n")
    log = (d / "log.lammps").read_text()
    assert "no lubrication effect" in log and "the gap rows count 0 pairs" in log


@pytest.mark.parametrize("cmd,msg", [
    ("compute f all lubrough/fabric bin", "missing argument"),
    ("compute f all lubrough/fabric bin y", "missing argument"),
    ("compute f all lubrough/fabric bin w 3", "bin dimension must be x, y or z, got 'w'"),
    ("compute f all lubrough/fabric bin y 0", "number of bins must be > 0, got 0"),
    ("compute f all lubrough/fabric gap", "missing argument"),
    ("compute f all lubrough/fabric gap 0", "must be > 0, got 0"),
    ("compute f all lubrough/fabric gap -0.5", "must be > 0, got -0.5"),
    ("compute f all lubrough/fabric gap abc", "Expected floating point parameter"),
    ("compute f all lubrough/fabric foo", "Unknown compute lubrough/fabric keyword 'foo'"),
])
def test_errors(cmd, msg):
    err = lammps_error(BASE + "\n" + PAIR + "\n" + cmd)
    assert msg in err, err


def test_errors_at_init_and_evaluation():
    err = lammps_error(BASE + "\npair_style lj/cut 2.5\npair_coeff * * 1 1\n"
                       "compute f all lubrough/fabric\nrun 0")
    assert "Compute lubrough/fabric requires pair style lubrough" in err
    err = lammps_error(BASE + "\n" + PAIR + "\ncompute f all lubrough/fabric gap 2.5\nrun 0")
    assert "gap 2.5 (in mean radii) exceeds the lubrication range" in err and "use gap <= 2" in err
    err = lammps_error(BASE + "\n" + PAIR + "\ncompute f all lubrough/fabric\n"
                       "run 0\nreset_timestep 5\nvariable a equal c_f[1][1]\nprint ${a}")
    assert "did not compute its forces with the virial on step 5 (last on step 0)" in err
