"""fix lubrough/drag: relaxation toward the imposed affine field U(x).

References: the analytic exponential relaxation (tau = m / (6 pi eta_d r), rotational
tau_r = I / (8 pi eta_d r^3)), LAMMPS' own streaming velocity (compute temp/deform), and U
computed here from the box and the deformation rate.
"""

import math

import numpy as np
import pytest

from conftest import run_lmp, lammps_error, fvec, cvec, atoms_by_id, box, rel

R = 0.5
RHO = 3.0
ETA = 0.1
GDOT = 0.2
L = 10.0
MASS = RHO * 4.0 / 3.0 * math.pi * R**3
GAM = 6.0 * math.pi * ETA * R

HEAD = f"""units lj
atom_style sphere
atom_modify map array
boundary p p p
region box prism 0 {L} 0 {L} 0 {L} 0 0 0
create_box 1 box
"""


def test_relaxation_to_affine_field():
    y0 = 7.0
    dt = 0.002
    lmp = run_lmp(HEAD + f"""create_atoms 1 single 5 {y0} 5
set atom 1 diameter {2 * R} density {RHO}
fix 1 all nve/sphere
fix dfm all deform 1 xy erate {GDOT} remap v units box
fix d all lubrough/drag eta {ETA} rotation yes
timestep {dt}
""")
    tau = MASS / GAM
    tau_r = 0.4 * MASS * R * R / (8.0 * math.pi * ETA * R**3)
    ux = GDOT * y0  # ylo = 0
    t, vx, wz = [], [], []
    for k in range(10):
        lmp.command("run 250 post no")
        t.append((k + 1) * 250 * dt)
        vx.append(atoms_by_id(lmp, "v")[0, 0])
        wz.append(atoms_by_id(lmp, "omega")[0, 2])
    t = np.array(t)
    ref = ux * (1.0 - np.exp(-t / tau))
    assert np.max(np.abs(np.array(vx) - ref)) < 2e-3 * ux
    fit = -1.0 / np.polyfit(t, np.log(1.0 - np.array(vx) / ux), 1)[0]
    assert abs(fit / tau - 1.0) < 3e-3
    # spin relaxes to half the vorticity, -gdot/2 about z
    wref = -0.5 * GDOT * (1.0 - np.exp(-t / tau_r))
    assert np.max(np.abs(np.array(wz) - wref)) < 5e-3 * 0.5 * GDOT
    lmp.command("run 5000 post no")  # 10 tau
    v = atoms_by_id(lmp, "v")[0]
    assert abs(v[0] / ux - 1.0) < 1e-3 and abs(v[1]) < 1e-12 and abs(v[2]) < 1e-12


POSITIONS = [(1.0, 0.5, 2.0), (8.0, 3.0, 9.5), (4.0, 6.5, 0.3), (2.5, 9.9, 5.0), (9.5, 5.0, 7.0)]
VEL = (3.0, 2.0, -1.5)


def field_scene(deform):
    lines = [HEAD]
    for k, p in enumerate(POSITIONS):
        lines.append(f"create_atoms 1 single {p[0]} {p[1]} {p[2]}")
        lines.append(f"group a{k + 1} id {k + 1}")
        lines.append(f"compute t{k + 1} a{k + 1} temp/deform")
    lines.append(f"set group all diameter {2 * R} density {RHO}")
    lines.append(f"velocity all set {VEL[0]} {VEL[1]} {VEL[2]}")
    lines.append(f"fix dfm all deform 1 {deform} remap v units box")
    lines.append(f"fix d all lubrough/drag eta {ETA}")
    lines.append("timestep 0.01")
    lines.append("thermo_modify norm no")
    return "\n".join(lines)


def drag_u(lmp):
    """U seen by the drag: no integrator, so f = -gamma (v - U) is the drag force."""
    f = atoms_by_id(lmp, "f")
    v = atoms_by_id(lmp, "v")
    return v + f / GAM


def tempdeform_u(lmp):
    """U from compute temp/deform: its tensor is m (v - U)_a (v - U)_b; v - U > 0 here."""
    out = []
    for k in range(len(POSITIONS)):
        t = cvec(lmp, f"t{k + 1}")
        vp = np.sqrt(t[:3] / MASS)
        # signs from the off-diagonal products (v_x - U_x > 0 by construction)
        vp[1] *= np.sign(t[3]) if t[3] != 0 else 1.0
        vp[2] *= np.sign(t[4]) if t[4] != 0 else 1.0
        out.append(np.array(VEL) - vp)
    return np.array(out)


def test_field_equals_lammps_affine_field_with_flip():
    lmp = run_lmp(field_scene(f"xy erate {GDOT}"))
    flipped = False
    for nrun in (7, 300):  # tilt reaches 0.5 Lx at t = 2.5: the second run flips the box
        lmp.command(f"run {nrun} post no")
        lo, hi, xy, yz, xz = box(lmp)
        x = atoms_by_id(lmp, "x")
        u_drag = drag_u(lmp)
        u_lmp = tempdeform_u(lmp)
        # U from the deformation rate: u_x = gdot (y - ylo), the rest zero
        u_ref = np.zeros_like(x)
        u_ref[:, 0] = GDOT * (x[:, 1] - lo[1])
        assert rel(u_drag, u_ref) < 1e-12
        assert rel(u_lmp, u_ref) < 1e-12
        assert rel(u_drag, u_lmp) < 1e-12
        flipped = flipped or xy < 0.0
    assert flipped, "the box did not flip"
    # the fix's vector: total force and dissipated power sum F.(v - U) = -|F|^2 / gamma
    f = atoms_by_id(lmp, "f")
    fv = fvec(lmp, "d", 4)
    assert rel(fv[:3], f.sum(axis=0)) < 1e-12
    assert fv[3] < 0.0 and abs(fv[3] / (-(f * f).sum() / GAM) - 1.0) < 1e-12


def test_field_general_deformation():
    # tilts and a stretch: U = h_rate lamda + h_ratelo, lamda with the box of the force step.
    # run ... start 0 stop 10 keeps the rates of fix deform those of the initial box:
    # tilt rate = erate * initial length of the gradient direction, length rate erate * L,
    # the lower bound of the stretched direction moving at -h_rate/2
    lmp = run_lmp(field_scene(f"xy erate {GDOT} xz erate -0.1 yz erate 0.05 z erate 0.03"))
    lmp.command("run 9 start 0 stop 10 post no")
    lo, hi, xy, yz, xz = box(lmp)   # the box of step 9, used by the forces of step 10
    lmp.command("run 1 start 0 stop 10 post no")
    x = atoms_by_id(lmp, "x")
    hr = np.array([[0.0, GDOT * L, -0.1 * L], [0.0, 0.0, 0.05 * L], [0.0, 0.0, 0.03 * L]])
    hlo = np.array([0.0, 0.0, -0.5 * 0.03 * L])
    h = np.array([[hi[0] - lo[0], xy, xz], [0.0, hi[1] - lo[1], yz], [0.0, 0.0, hi[2] - lo[2]]])
    lam = np.linalg.solve(h, (x - lo).T).T
    u_ref = lam @ hr.T + hlo
    assert rel(drag_u(lmp), u_ref) < 1e-12
    assert np.min(np.abs(u_ref)) >= 0.0 and np.max(np.abs(u_ref[:, 2])) > 0.01


def test_fraction_of_pair_viscosity():
    common = HEAD + f"""create_atoms 1 single 5 7 5
set atom 1 diameter {2 * R} density {RHO}
velocity all set 1.0 0.5 0.0
comm_modify vel yes
pair_style lubrough 2.0
pair_coeff * * kn 1000
"""
    a = run_lmp(common + "fix d all lubrough/drag fraction 0.05\nrun 0 post no")
    b = run_lmp(common + f"fix d all lubrough/drag eta {ETA}\nrun 0 post no")
    fa, fb = fvec(a, "d", 4), fvec(b, "d", 4)
    assert rel(fa, fb) < 1e-15
    assert rel(fa[:3], [-GAM * 1.0, -GAM * 0.5, 0.0]) < 1e-14


@pytest.mark.parametrize("dims", ["x", "y", "z", "xz", "zyx"])
def test_dims_restricts_the_drag(dims):
    """dims: the drag acts along the dimensions named, the same force there as without dims,
    nothing along the others; the dissipated power is the sum over the dimensions that act."""
    common = HEAD + f"""create_atoms 1 single 5 7 5
set atom 1 diameter {2 * R} density {RHO}
velocity all set 1.0 0.5 -0.25
"""
    full = fvec(run_lmp(common + f"fix d all lubrough/drag eta {ETA} erate {GDOT}\nrun 0 post no"), "d", 4)
    part = fvec(run_lmp(common + f"fix d all lubrough/drag eta {ETA} erate {GDOT} dims {dims}\n"
                                 "run 0 post no"), "d", 4)
    on = np.array(["xyz"[k] in dims for k in range(3)])
    assert np.all(part[:3][on] == full[:3][on]) and np.all(part[:3][~on] == 0.0)
    dv = np.array([1.0 - GDOT * 7.0, 0.5, -0.25])       # U = gdot y e_x, origin 0
    assert part[3] == pytest.approx(-GAM * np.sum(dv[on] ** 2), rel=1e-13)


BASE = HEAD + "create_atoms 1 single 5 5 5"


@pytest.mark.parametrize("cmd,msg", [
    ("fix d all lubrough/drag", "missing argument"),
    ("fix d all lubrough/drag eta", "missing argument"),
    ("fix d all lubrough/drag rotation yes", "requires the drag viscosity"),
    ("fix d all lubrough/drag eta 0", "eta must be > 0"),
    ("fix d all lubrough/drag eta -1", "eta must be > 0"),
    ("fix d all lubrough/drag fraction 0", "fraction must be > 0"),
    ("fix d all lubrough/drag eta 1 fraction 0.1", "give one of eta or fraction"),
    ("fix d all lubrough/drag eta 1 foo", "Unknown fix lubrough/drag keyword 'foo'"),
    ("fix d all lubrough/drag eta 1 axis x y", "axis and origin require the erate keyword"),
    ("fix d all lubrough/drag eta 1 erate 1 axis x x", "must differ"),
    ("fix d all lubrough/drag eta 1 erate 1 axis x w", "expected x, y or z"),
    ("fix d all lubrough/drag eta 1 erate 1 deform dd", "deform and erate exclude each other"),
    ("fix d all lubrough/drag eta 1 rotation maybe", "Expected boolean parameter"),
    ("fix d nogroup lubrough/drag eta 1", "Could not find fix group ID"),
    ("fix d all lubrough/drag eta 1 dims w", "dims 'w': give each of x, y, z at most once"),
    ("fix d all lubrough/drag eta 1 dims xx", "dims 'xx': give each of x, y, z at most once"),
    ("fix d all lubrough/drag eta 1 dims", "missing argument"),
])
def test_errors(cmd, msg):
    err = lammps_error(BASE + "\n" + cmd)
    assert msg in err, err


def test_errors_at_init():
    err = lammps_error(BASE + "\nfix d all lubrough/drag eta 1 deform nope\nrun 0")
    assert "fix deform ID nope does not exist" in err
    err = lammps_error(BASE + "\nfix n all nve\nfix d all lubrough/drag eta 1 deform n\nrun 0")
    assert "fix n is of style nve, not deform" in err
    err = lammps_error(BASE + "\nfix d all lubrough/drag fraction 0.1\nrun 0")
    assert "fraction requires a pair style" in err
    err = lammps_error(BASE + "\npair_style lj/cut 2.5\npair_coeff * * 1 1\n"
                       "fix d all lubrough/drag fraction 0.1\nrun 0")
    assert "pair style lj/cut has no viscosity eta" in err
    err = lammps_error("units lj\natom_style atomic\nregion box block 0 1 0 1 0 1\n"
                       "create_box 1 box\nfix d all lubrough/drag eta 1")
    assert "requires atom attribute radius" in err
