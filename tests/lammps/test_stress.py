"""compute lubrough/stress: split particle stress sigma = -W/V (tension positive),
W = sum_pairs l (x) F_i, l = x_i - x_j; kinetic part -(1/V) sum m v' (x) v', v' = v - U(x).

References: a hand-computed contact-only configuration (static series spring
k_n k_e / (k_n + k_e) (h_c - u_n)), LAMMPS' compute pressure NULL pair and compute
temp/deform, and the invariants bins x bin volume = global.
"""

import itertools
import math

import numpy as np
import pytest

from conftest import run_lmp, lammps_error, garray, cvec, atoms_by_id, box, rel

KN = 1000.0
EPS = 1e-3
R = 0.5
ROWS = ["cn", "ct", "ln", "lt", "contact", "lub", "pair", "kinetic", "total"]
# ev_tally_xyz order of compute pressure: xx yy zz xy(l_x f_y) xz(l_x f_z) yz(l_y f_z)
P_INDEX = [0, 4, 8, 1, 2, 5]


def triangle():
    p1 = np.array([3.0, 3.0, 3.0])
    d = np.array([0.5, 0.8, 0.3])
    d /= np.linalg.norm(d)
    p2 = p1 + 0.9995 * np.array([1.0, 0.0, 0.0])
    p3 = p1 + 0.9992 * d
    return [p1, p2, p3]


def hand_virial(pos, radius=R):
    """W = sum over touching pairs of l (x) F_i for the contact-only law."""
    w = np.zeros((3, 3))
    keff = KN * KN / (KN + KN)  # keps = k_n
    for i, j in itertools.combinations(range(len(pos)), 2):
        l = pos[i] - pos[j]
        r = np.linalg.norm(l)
        un = r - 2 * radius
        hc = 2 * EPS * radius
        if un < hc:
            f = keff * (hc - un)  # repulsive magnitude
            w += np.outer(l, f * l / r)
    return w


def contact_scene(pos, extra=""):
    s = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
         "comm_modify vel yes", "region box block 0 6 0 7 0 8", "create_box 1 box"]
    for p in pos:
        s.append(f"create_atoms 1 single {p[0]:.17g} {p[1]:.17g} {p[2]:.17g}")
    s += [f"set group all diameter {2 * R} density 1.0",
          "pair_style lubrough 1.0 normal no tangential no rolling no twisting no friction no",
          f"pair_coeff * * kn {KN} eps {EPS}",
          "compute s all lubrough/stress", "compute sb all lubrough/stress bin z 3",
          "compute p all pressure NULL pair",
          "thermo_style custom step c_p[1] c_p[4]", extra, "run 0 post no"]
    return "\n".join(s)


def test_hand_computed_contact_triangle():
    pos = triangle()
    lmp = run_lmp(contact_scene(pos))
    vol = 6.0 * 7.0 * 8.0
    w = hand_virial(pos)
    assert np.count_nonzero(w) > 6  # off-diagonal parts present
    sigma = -w.reshape(9) / vol
    a = garray(lmp, "s")
    assert a.shape == (9, 9)
    for row in ("cn", "contact", "pair", "total"):
        assert rel(a[ROWS.index(row)], sigma) < 1e-12, row
    for row in ("ct", "ln", "lt", "lub", "kinetic"):
        assert np.max(np.abs(a[ROWS.index(row)])) == 0.0, row
    # LAMMPS' pair pressure: +W/V in its six components
    p = cvec(lmp, "p")
    assert rel(-p, a[ROWS.index("pair"), P_INDEX]) < 1e-12
    # bins x bin volume sum to the global value
    b = garray(lmp, "sb")
    assert b.shape == (3, 82)
    assert rel(b[:, 1:].sum(axis=0) / 3.0, a.reshape(81)) < 1e-12


def sheared_scene(extra=""):
    s = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
         "comm_modify vel yes", "lattice sc 0.98", "region box prism 0 5 0 5 0 5 0 0 0",
         "create_box 1 box", "create_atoms 1 box", "set group all diameter 1.0 density 1.0",
         "displace_atoms all random 0.01 0.01 0.01 4321 units box",
         "pair_style lubrough 1.0", "pair_coeff * * kn 2000 mu 0.3",
         "velocity all create 0.01 1234 dist gaussian",
         "fix dfm all deform 1 xy erate 0.05 remap v units box",
         "fix 1 all nve/sphere", "timestep 0.002",
         "compute s all lubrough/stress", "compute sb all lubrough/stress bin y 5",
         "compute s1 all lubrough/stress bin z 1",
         "compute p all pressure NULL pair", "compute td all temp/deform",
         "thermo 10", "thermo_style custom step c_p[1] c_td", extra, "run 60 post no"]
    return "\n".join(s)


def test_parts_sum_to_pair_virial_and_bins():
    lmp = run_lmp(sheared_scene())
    lo, hi, xy, yz, xz = box(lmp)
    vol = np.prod(hi - lo)
    a = garray(lmp, "s")
    i = ROWS.index
    # all four parts present, and they sum to the pair total
    for row in ("cn", "ct", "ln", "lt"):
        assert np.max(np.abs(a[i(row)])) > 0.0, row
    assert rel(a[i("cn")] + a[i("ct")] + a[i("ln")] + a[i("lt")], a[i("pair")]) < 1e-13
    # the tangential parts make the pair stress non-symmetric
    assert abs(a[i("pair"), 1] - a[i("pair"), 3]) > 1e-6 * abs(a[i("pair"), 1])
    # the pair total equals LAMMPS' pair virial, component by component (l_a f_b)
    p = cvec(lmp, "p")
    assert rel(-p, a[i("pair"), P_INDEX]) < 1e-11
    # the kinetic part equals compute temp/deform's tensor (mvv2e = 1): -K/V
    kt = cvec(lmp, "td")
    assert rel(-kt / vol, a[i("kinetic"), P_INDEX]) < 1e-11
    assert rel(a[i("kinetic")].reshape(3, 3), a[i("kinetic")].reshape(3, 3).T) < 1e-15
    assert rel(a[i("total")], a[i("pair")] + a[i("kinetic")]) < 1e-14
    # bins x bin volume summed equal the global value; one bin equals it too (per-atom path)
    b = garray(lmp, "sb")
    assert rel(b[:, 1:].sum(axis=0) / 5.0, a.reshape(81)) < 1e-11
    b1 = garray(lmp, "s1")
    assert rel(b1[0, 1:], a.reshape(81)) < 1e-11
    assert np.allclose(b[:, 0], lo[1] + (np.arange(5) + 0.5) * (hi[1] - lo[1]) / 5)


def test_kinetic_vanishes_for_affine_motion():
    gdot = 0.3
    s = ["units lj", "atom_style sphere", "atom_modify map array", "boundary p p p",
         "comm_modify vel yes", "region box prism 0 10 0 10 0 10 0 0 0", "create_box 1 box",
         "create_atoms 1 random 20 5678 NULL overlap 1.0 maxtry 1000",
         "set group all diameter 1.0 density 1.0",
         "pair_style lubrough 1.0", "pair_coeff * * kn 1000",
         f"variable ux atom {gdot}*y", "velocity all set v_ux 0 0",
         f"fix dfm all deform 1 xy erate {gdot} remap v units box",
         "compute s all lubrough/stress",
         "compute se all lubrough/stress erate 0.3 axis x y origin 0.0",
         "thermo_style custom step c_s[8][1]", "run 1 post no"]
    lmp = run_lmp("\n".join(s))
    v = atoms_by_id(lmp, "v")
    scale = np.max(v[:, 0] ** 2) / 1000.0
    assert scale > 1e-4
    for cid in ("s", "se"):
        k = garray(lmp, cid)[ROWS.index("kinetic")]
        assert np.max(np.abs(k)) < 1e-14 * scale, cid
    # a peculiar velocity delta on one sphere: kinetic = -m delta (x) delta / V
    lmp.command("velocity all set 0 0 0")
    lmp.command("velocity all set v_ux 0 0")
    lmp.command("group one id 3")
    x3 = atoms_by_id(lmp, "x")[2]
    lmp.command(f"velocity one set {gdot * x3[1] + 0.2} -0.1 0.05")
    lmp.command("run 0 post no")
    k = garray(lmp, "se")[ROWS.index("kinetic")]
    d = np.array([0.2, -0.1, 0.05])
    assert rel(k, -(math.pi / 6.0) * np.outer(d, d).reshape(9) / 1000.0) < 1e-12


BASE = """units lj
atom_style sphere
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 single 5 5 5
comm_modify vel yes"""
PAIR = "pair_style lubrough 1.0\npair_coeff * * kn 1000"


@pytest.mark.parametrize("cmd,msg", [
    ("compute s all lubrough/stress bin", "missing argument"),
    ("compute s all lubrough/stress bin y", "missing argument"),
    ("compute s all lubrough/stress bin w 3", "bin dimension must be x, y or z, got 'w'"),
    ("compute s all lubrough/stress bin y 0", "number of bins must be > 0, got 0"),
    ("compute s all lubrough/stress foo", "Unknown compute lubrough/stress keyword 'foo'"),
    ("compute s all lubrough/stress origin 2", "axis and origin require the erate keyword"),
    ("compute s nogroup lubrough/stress", "Could not find compute group ID"),
])
def test_errors(cmd, msg):
    err = lammps_error(BASE + "\n" + PAIR + "\n" + cmd)
    assert msg in err, err


def test_errors_at_init():
    err = lammps_error(BASE + "\npair_style lj/cut 2.5\npair_coeff * * 1 1\n"
                       "compute s all lubrough/stress\nrun 0")
    assert "requires pair style lubrough" in err
    err = lammps_error(BASE + "\ncompute s all lubrough/stress\nrun 0")
    assert "requires pair style lubrough" in err
    err = lammps_error(BASE + "\n" + PAIR + "\ncompute s all lubrough/stress deform dd\nrun 0")
    assert "fix deform ID dd does not exist" in err
    # a per-atom split that is not from the current step
    err = lammps_error(BASE + "\n" + PAIR + "\ncompute s all lubrough/stress bin z 2\n"
                       "run 0\nreset_timestep 5\nvariable a equal c_s[1][2]\nprint ${a}")
    assert "did not tally its stress split on step 5 (last on step 0)" in err
