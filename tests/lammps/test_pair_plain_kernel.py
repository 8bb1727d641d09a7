"""The plain kernel (pair_style lubrough ... kernel plain), the benchmark reference of a kernel
without the code of the other effects, against the generic kernel with those effects off: the
same forces, trajectories, split virial, per-atom split and counters, with newton on and off, in
a sheared Lees-Edwards box. The generic kernel itself is checked against analytic references by
test_pair_two_spheres.py."""

import numpy as np
import pytest

from lubrough_testing import random_packing, read_dump, run_lmp, shear_velocities, write_data

COLS = ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"]
EXTRAS_OFF = "friction no tangential no rolling no twisting no"

INPUT = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
newton          ${newton}
read_data       ${data}
pair_style      lubrough 1.0 ${extras} ${kernel}
pair_coeff      1 1 kn 1e4 eps 1e-2
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
timestep        1e-3
fix             integrate all nve/sphere
fix             shear all deform 1 xy erate 1.0 remap v flip yes units box
compute         W all pair lubrough
compute         S all lubrough/stress
variable        pxyC equal c_W[2]
variable        pyyL equal c_W[23]
thermo_style    custom step c_W[2] c_W[23] c_W[37] c_W[38] c_W[41] c_S[2][4] c_S[3][5] pxy
thermo_modify   norm no format float %.17g lost error
thermo          20
run             300
write_dump      all custom final.dump id x y z vx vy vz fx fy fz modify format float %.17g
"""


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    d = tmp_path_factory.mktemp("pack")
    # pairs pushed into contact by the shear and a random velocity
    L, x, r = random_packing(200, 0.33, seed=11)
    write_data(d / "data.pack", L, x, r, v=shear_velocities(x, 1.0, 0.2, seed=5))
    return d / "data.pack"


def _run(tmp_path, packing, kernel, newton):
    d = tmp_path / f"{kernel}_{newton}"
    d.mkdir()
    (d / "in.plain").write_text(INPUT)
    log = run_lmp(d / "in.plain", 1, {"data": packing, "newton": newton, "extras": EXTRAS_OFF,
                                      "kernel": "kernel " + kernel}, cwd=d)
    rows = []
    for line in log.splitlines():
        parts = line.split()
        if len(parts) == 9 and parts[0].isdigit():
            rows.append([float(p) for p in parts])
    return np.array(rows), read_dump(d / "final.dump"), log


@pytest.mark.parametrize("newton", ["on", "off"])
def test_plain_kernel_equals_generic(tmp_path, packing, newton):
    gen, gdump, glog = _run(tmp_path, packing, "generic", newton)
    pla, pdump, plog = _run(tmp_path, packing, "plain", newton)
    assert gen.shape == pla.shape and gen.shape[0] == 16
    # the run did something: pairs in range, contacts, a nonzero contact stress
    assert gen[-1, 3] > 100 and gen[1:, 4].max() > 0 and np.abs(gen[1:, 1]).max() > 0
    scale = np.maximum(np.abs(gen).max(axis=0), 1e-300)
    assert np.max(np.abs(gen - pla) / scale) <= 1e-12
    for c in COLS:
        s = max(np.abs(gdump[c]).max(), 1e-300)
        assert np.max(np.abs(gdump[c] - pdump[c])) / s <= 1e-12, c
