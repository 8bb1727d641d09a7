"""Stress split and Lees-Edwards consistency of pair lubrough through LAMMPS."""

import numpy as np
import pytest

from lubrough_testing import new_lammps, per_atom, random_packing, write_data


def test_split_virials_sum_to_pair_virial(tmp_path):
    """The four parts of compute pair lubrough (contact/lubrication x normal/tangential, full
    3x3) sum to the LAMMPS pair virial (compute pressure NULL pair times the volume) in its six
    components; the symmetric part of the sum is what LAMMPS keeps."""
    L, x, r = random_packing(200, 0.30, seed=21)
    rng = np.random.default_rng(2)
    v = 0.5 * rng.standard_normal(x.shape)
    write_data(tmp_path / "data.p", L, x, r, v=v)
    lmp = new_lammps()
    lmp.commands_string(f"""
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
read_data {tmp_path / 'data.p'}
pair_style lubrough 1.0
pair_coeff 1 1 kn 1e4 ktratio 0.5 mu 0.5 eps 2e-2
neighbor 0.3 bin
fix 1 all nve/sphere
compute W all pair lubrough
compute P all pressure NULL pair
thermo_style custom step c_W[1] c_P[1]
thermo_modify norm no
timestep 1e-3
run 200
""")
    W = np.array(lmp.extract_compute("W", 0, 1)[:36]).reshape(4, 3, 3)
    P = np.array(lmp.extract_compute("P", 0, 1)[:6])
    vol = lmp.get_thermo("vol")
    ncontact = lmp.extract_compute("W", 0, 1)[37]
    lmp.close()
    assert ncontact > 0
    assert np.all(np.abs(W[1]) > 0) and np.all(np.abs(W[3]) > 0)  # tangential parts present
    tot = W.sum(axis=0)
    lammps = P * vol  # xx yy zz xy xz yz, pressure = W/V in lj units
    mine = np.array([tot[0, 0], tot[1, 1], tot[2, 2], tot[0, 1], tot[0, 2], tot[1, 2]])
    scale = np.max(np.abs(mine))
    assert np.max(np.abs(mine - lammps)) <= 1e-12 * scale


BOX = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
region box prism 0 12 0 12 0 12 0 0 0
create_box 1 box
create_atoms 1 single {xa} {ya} 6.0
create_atoms 1 single {xb} {yb} 6.0
set atom * diameter 2.0 density 1.0
set atom 1 vx {va}
set atom 2 vx {vb}
set atom 1 omega 0.0 0.0 0.7
pair_style lubrough 1.0
pair_coeff 1 1 kn 1e4 ktratio 0.5 mu 0.5 eps 1e-3
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
fix 1 all nve/sphere
fix 2 all deform 1 xy erate {gdot} remap v flip no units box
timestep 1e-3
run 40
"""


def test_pair_across_sheared_boundary_matches_interior_mirror():
    """A pair straddling the Lees-Edwards (y) boundary feels the same force and torques as its
    unsheared interior mirror: the same relative position (the ghost image is shifted by the
    tilt) and the same relative velocity (the ghost velocity jumps by gdot*Ly)."""
    gdot, Ly = 0.5, 12.0
    # A near the bottom, B near the top: B's image below A is at (xb - xy, yb - Ly)
    xa, ya, xb, yb = 5.0, 0.3, 5.6, 10.34   # surface gap 0.05 across the boundary
    va, vb = 0.1, 0.1 + gdot * Ly - 0.4   # relative sliding of the image pair: va - (vb - gdot Ly)
    lmp = new_lammps()
    lmp.commands_string(BOX.format(xa=xa, ya=ya, xb=xb, yb=yb, va=va, vb=vb, gdot=gdot))
    fa, ta = per_atom(lmp, "f"), per_atom(lmp, "torque")
    xs = per_atom(lmp, "x")
    lmp.close()
    # the mirror: both in the interior, B at its image position shifted up by 6, A likewise;
    # the box still shears (same tilt history), velocities are the relative ones. Ghost images
    # are placed with the tilt of the previous step (fix deform updates it after the forces),
    # so the image seen at force time sits gdot*Ly*dt further along x than the integrated
    # mirror: start the mirror there.
    dt = 1e-3
    lmp = new_lammps()
    lmp.commands_string(BOX.format(xa=xa, ya=ya + 6.0, xb=xb + gdot * Ly * dt, yb=yb - Ly + 6.0, va=va,
                                   vb=vb - gdot * Ly, gdot=gdot))
    fm, tm = per_atom(lmp, "f"), per_atom(lmp, "torque")
    xm = per_atom(lmp, "x")
    lmp.close()
    assert np.linalg.norm(fa[0]) > 1e-3, "the pair must interact"
    # the interior pair is not sheared by the box, but A moved identically relative to B
    assert fa == pytest.approx(fm, rel=1e-12, abs=1e-12 * np.abs(fa).max())
    assert ta == pytest.approx(tm, rel=1e-12, abs=1e-12 * np.abs(ta).max())
