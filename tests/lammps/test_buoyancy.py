"""fix lubrough/buoyancy: a sphere settling against fix lubrough/drag.

References are analytic (Stokes settling): v_t = (rho_p - rho_f) V_p g / (6 pi eta_d r),
v(t) = v_t (1 - exp(-t/tau)), tau = m / (6 pi eta_d r).
"""

import math

import numpy as np
import pytest

from conftest import run_lmp, lammps_error, fvec, atoms_by_id, rel, unwrapped

R = 0.5
RHO_P = 3.0
ETA = 0.1
G = 1.0
DT = 0.001


def scene(rhof, gspec="1.0 0 0 -1", extra=""):
    return f"""
units lj
atom_style sphere
atom_modify map array
boundary p p p
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 single 5 5 5
set atom 1 diameter {2 * R} density {RHO_P}
fix 1 all nve
fix b all lubrough/buoyancy g {gspec} rhof {rhof}
fix d all lubrough/drag eta {ETA}
{extra}
timestep {DT}
thermo_modify norm no
"""


def analytic(rhof, g=G):
    vol = 4.0 / 3.0 * math.pi * R**3
    m = RHO_P * vol
    gam = 6.0 * math.pi * ETA * R
    return -(RHO_P - rhof) * vol * g / gam, m / gam


def test_terminal_velocity_and_relaxation():
    rhof = 1.0
    vt, tau = analytic(rhof)
    lmp = run_lmp(scene(rhof))
    times, vz = [], []
    nstep = 500
    for k in range(24):  # up to 12 s = 7.2 tau
        lmp.command(f"run {nstep} post no")
        times.append((k + 1) * nstep * DT)
        vz.append(atoms_by_id(lmp, "v")[0, 2])
    times = np.array(times)
    vz = np.array(vz)
    ref = vt * (1.0 - np.exp(-times / tau))
    # relaxation: the analytic exponential (explicit drag: error O(dt/tau) = 6e-4)
    assert np.max(np.abs(vz - ref)) < 2e-3 * abs(vt)
    # time constant from a fit of log(1 - v/vt)
    tau_fit = -1.0 / np.polyfit(times[:12], np.log(1.0 - vz[:12] / vt), 1)[0]
    assert abs(tau_fit / tau - 1.0) < 5e-3
    # terminal velocity within 0.5 %
    lmp.command("run 10000 post no")
    v_end = atoms_by_id(lmp, "v")[0, 2]
    assert abs(v_end / vt - 1.0) < 5e-3
    # the fix reports the buoyant weight, the drag balances it at terminal velocity
    vol = 4.0 / 3.0 * math.pi * R**3
    fb = fvec(lmp, "b", 3)
    assert rel(fb, [0.0, 0.0, -(RHO_P - rhof) * vol * G]) < 1e-14
    fd = fvec(lmp, "d", 4)
    assert abs(fd[2] / -fb[2] - 1.0) < 5e-3


def test_neutral_buoyancy_no_force():
    lmp = run_lmp(scene(RHO_P))
    lmp.command("run 1000 post no")
    v = atoms_by_id(lmp, "v")[0]
    assert np.max(np.abs(v)) < 1e-13
    assert np.max(np.abs(fvec(lmp, "b", 3))) < 1e-13


def test_plain_gravity_direction_and_variable():
    # rhof = 0: plain gravity m g; the direction is normalised; g from an equal-style variable
    vol = 4.0 / 3.0 * math.pi * R**3
    m = RHO_P * vol
    lmp = run_lmp(scene(0.0, gspec="v_g 3 0 -4", extra="variable g equal 2.5") + "run 0 post no")
    fb = fvec(lmp, "b", 3)
    assert rel(fb, [m * 2.5 * 0.6, 0.0, -m * 2.5 * 0.8]) < 1e-14
    lmp.command("variable g equal 0.5")
    lmp.command("run 1 post no")
    assert rel(fvec(lmp, "b", 3), [m * 0.5 * 0.6, 0.0, -m * 0.5 * 0.8]) < 1e-14


def test_energy_unwrapped():
    # fix_modify energy yes: pe = -F . x_unwrapped, continuous across the periodic boundary
    rhof = 1.0
    vol = 4.0 / 3.0 * math.pi * R**3
    fz = -(RHO_P - rhof) * vol * G
    lmp = run_lmp(scene(rhof) + "fix_modify b energy yes\n"
                  "thermo_style custom step pe\nrun 12000 post no")
    zu = unwrapped(lmp)[0, 2]
    assert zu < 0.0  # fell through the lower boundary at least once
    pe = lmp.get_thermo("pe")
    assert abs(pe - (-fz * zu)) < 1e-10 * abs(fz * zu)
    assert abs(lmp.extract_fix("b", 0, 0) - (-fz * zu)) < 1e-10 * abs(fz * zu)


BASE = """units lj
atom_style sphere
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 single 5 5 5"""


@pytest.mark.parametrize("cmd,msg", [
    ("fix b all lubrough/buoyancy", "Illegal fix lubrough/buoyancy command: missing argument"),
    ("fix b all lubrough/buoyancy g 1 0 0", "missing argument"),
    ("fix b all lubrough/buoyancy g 1 0 0 -1", "requires the rhof keyword"),
    ("fix b all lubrough/buoyancy rhof 1", "requires the g keyword"),
    ("fix b all lubrough/buoyancy g 1 0 0 -1 rhof -1", "rhof must be >= 0"),
    ("fix b all lubrough/buoyancy g 1 0 0 0 rhof 1", "direction vector must not be zero"),
    ("fix b all lubrough/buoyancy g -1 0 0 1 rhof 1", "magnitude must be >= 0"),
    ("fix b all lubrough/buoyancy g 1 0 0 -1 rhof 1 foo 2", "Unknown fix lubrough/buoyancy keyword 'foo'"),
    ("fix b all lubrough/buoyancy g 1 0 0 -1 rhof 1 extra", "Unknown fix lubrough/buoyancy keyword 'extra'"),
    ("fix b nogroup lubrough/buoyancy g 1 0 0 -1 rhof 1", "Could not find fix group ID"),
    ("fix b all lubrough/buoyancy g 1 0 0 -1 rhof x", "Expected floating point parameter"),
])
def test_errors(cmd, msg):
    err = lammps_error(BASE + "\n" + cmd)
    assert msg in err, err


def test_error_variable():
    err = lammps_error(BASE + "\nfix b all lubrough/buoyancy g v_nope 0 0 -1 rhof 1\nrun 0")
    assert "Variable nope for fix lubrough/buoyancy does not exist" in err
    err = lammps_error(BASE + "\nvariable a atom x\nfix b all lubrough/buoyancy g v_a 0 0 -1 rhof 1"
                       "\nrun 0")
    assert "is not equal-style" in err


def test_error_atom_style():
    err = lammps_error("units lj\natom_style atomic\nregion box block 0 10 0 10 0 10\n"
                       "create_box 1 box\nfix b all lubrough/buoyancy g 1 0 0 -1 rhof 1")
    assert "requires atom attributes radius and rmass" in err
