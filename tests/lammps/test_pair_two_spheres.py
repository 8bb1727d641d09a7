"""Two-sphere cases of pair lubrough through LAMMPS (forces from the pair style, not the header),
against the analytic results of references.md §4.1 and §2.3."""

import math

import numpy as np
import pytest

from lubrough_testing import new_lammps, per_atom

BASE = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
region box block -8 8 -8 8 -8 8
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single {x2} 0 0
set atom * diameter 2.0 density {rho}
group fixed id 1
group mobile id 2
neighbor 0.5 bin
neigh_modify every 1 delay 0 check yes
velocity all set 0 0 0
"""


def test_constant_force_approach_exponential_then_logistic():
    """eta = a = 1, F = 1, k_eps = k_n = 1e3, h_c = 2e-3, h0 = 0.1: h(t) = h0 exp(-F t/nu) until
    contact at t_c = 18.43497, then u(t) = u*/(1 + (u*/h_c - 1) exp(-(k u*/nu)(t - t_c))); the
    true gap u is read through single() (compute pair/local p6). Each phase within 0.5 %."""
    F, kn, h0, hc = 1.0, 1.0e3, 0.1, 2.0e-3
    nu = 1.5 * math.pi
    lmp = new_lammps()
    # a light sphere: the inertial time m h/nu is 1e-5 of the approach time (quasi-static)
    lmp.commands_string(BASE.format(x2=2.0 + h0, rho=1e-3 / (4.0 / 3.0 * math.pi)))
    lmp.commands_string(f"""
pair_style lubrough 1.0 theta 0.5 rolling no twisting no
pair_coeff 1 1 kn {kn} eps 1e-3 mu 0.5
fix 1 mobile nve/sphere
fix 2 mobile addforce {-F} 0 0
compute pl all pair/local p6
compute gap all reduce max c_pl inputs local
timestep 2e-4
thermo_style custom step c_gap
run 0
""")
    tc = nu / F * math.log(h0 / hc)
    ustar = hc - F / kn
    t, errs_exp, errs_log = 0.0, [], []
    nchunk = 500
    dt = 2e-4
    while t < tc + 20.0:
        lmp.command(f"run {nchunk} pre no post no")
        t += nchunk * dt
        u = lmp.extract_compute("gap", 0, 0)
        if t < tc - 0.2:
            ex = h0 * math.exp(-F * t / nu)
            errs_exp.append(abs(u - ex) / ex)
        elif t > tc + 0.5:
            lg = ustar / (1.0 + (ustar / hc - 1.0) * math.exp(-(kn * ustar / nu) * (t - tc)))
            errs_log.append(abs(u - lg) / lg)
    lmp.close()
    print(f"two-sphere approach: max relative error exponential {max(errs_exp):.3e}, logistic {max(errs_log):.3e}")
    assert len(errs_exp) > 50 and len(errs_log) > 50
    assert max(errs_exp) < 0.005, max(errs_exp)
    assert max(errs_log) < 0.005, max(errs_log)


def test_rotation_sliding_gives_tangential_lubrication():
    """Sphere 1 spins at omega about z next to a fixed sphere at gap u (out of contact): the
    surface speed is a*omega, and the steady tangential force is nu_t(u) a omega (the Maxwell
    element relaxes within nu_t/k_t) with nu_t = (pi eta/2)(-2a + (2a+u) ln((2a+u)/u))."""
    u, omega, eta = 0.02, 0.3, 2.0
    lmp = new_lammps()
    lmp.commands_string(BASE.format(x2=2.0 + u, rho=1.0))
    lmp.commands_string(f"""
pair_style lubrough {eta} normal yes contact yes friction yes tangential yes rolling no twisting no
pair_coeff 1 1 kn 1e5 kt 1e5 eps 1e-3 mu 0.5
velocity fixed set 0 0 0
set atom 1 omega 0 0 {omega}
timestep 1e-4
run 2000
""")
    f = per_atom(lmp, "f")
    tq = per_atom(lmp, "torque")
    lmp.close()
    nut = 0.5 * math.pi * eta * (-2.0 + (2.0 + u) * math.log((2.0 + u) / u))
    # sphere 1's surface at the contact point moves along +y (omega_z x (-a... on the +x side): v = a w
    # the force on sphere 1 opposes it: F_1y = -nu_t a omega; sphere 2 gets the opposite
    expected = -nut * 1.0 * omega
    assert f[0, 1] == pytest.approx(expected, rel=1e-6)
    assert f[1, 1] == pytest.approx(-expected, rel=1e-6)
    assert abs(f[0, 0]) < 1e-9 * abs(expected)  # positions fixed: no squeeze
    # torques: lever arm a + u/2 on both spheres, same sign (both resist the spin of 1)
    lever = 1.0 + 0.5 * u
    assert tq[0, 2] == pytest.approx(lever * expected, rel=1e-6)
    assert tq[1, 2] == pytest.approx(lever * expected, rel=1e-6)


def test_coulomb_cap_in_sliding_contact():
    """Two spheres pressed together (constant load, in asperity contact) while one spins fast:
    the contact part of the tangential force equals mu times the asperity force exactly; read
    from the split of compute pair lubrough (W = l (x) F_i with l along x)."""
    mu, F = 0.3, 5.0
    lmp = new_lammps()
    lmp.commands_string(BASE.format(x2=2.0 + 1.5e-3, rho=1.0))
    lmp.commands_string(f"""
pair_style lubrough 1.0 rolling no twisting no
pair_coeff 1 1 kn 1e5 ktratio 0.5 eps 1e-3 mu {mu}
velocity fixed set 0 0 0
set atom 1 omega 0 0 5.0
fix 1 mobile nve/sphere
fix 2 mobile addforce {-F} 0 0
fix 3 mobile setforce NULL 0.0 0.0
compute W all pair lubrough
thermo_modify norm no
thermo_style custom step c_W[1] c_W[11] c_W[10] c_W[38]
timestep 1e-4
run 3000
""")
    W = np.array([lmp.extract_compute("W", 0, 1)[k] for k in range(42)])
    x = per_atom(lmp, "x")
    lmp.close()
    lx = x[0, 0] - x[1, 0]
    fcon = W[0] / lx            # contact-normal W_xx = l_x F_con,x
    ftc_y = W[1 * 9 + 1] / lx   # contact-tangential W_xy = l_x F_tc,y
    assert W[37] == 1.0, "the pair must be in asperity contact"
    assert fcon < 0.0           # l_x < 0 and the repulsive force on 1 points to -x
    assert abs(ftc_y) == pytest.approx(mu * abs(fcon), rel=1e-12)


def test_new_pair_first_step_has_no_normal_force_then_squeezes():
    """A pair entering the lubrication range starts from u = u_n (no force on its first step);
    on the next steps the squeeze force opposes the approach: F = nu * v / u to leading order."""
    v, u0 = 0.01, 0.5
    lmp = new_lammps()
    lmp.commands_string(BASE.format(x2=2.0 + u0, rho=1.0))
    lmp.commands_string("""
pair_style lubrough 1.0 theta 1.0 rolling no twisting no tangential no
pair_coeff 1 1 kn 1e6 eps 1e-3
velocity mobile set -0.01 0 0
fix 1 mobile move linear -0.01 0 0
timestep 1e-3
run 0
""")
    f0 = per_atom(lmp, "f")
    lmp.command("run 400")
    f1 = per_atom(lmp, "f")
    x = per_atom(lmp, "x")
    lmp.close()
    assert np.all(f0 == 0.0)
    u = x[1, 0] - x[0, 0] - 2.0
    nu = 1.5 * math.pi
    # the moving sphere 2 is pushed back (+x); the fixed one pulled along (-x)
    assert f1[1, 0] == pytest.approx(nu * v / u, rel=2e-3)
    assert f1[0, 0] == pytest.approx(-f1[1, 0], rel=1e-14)
