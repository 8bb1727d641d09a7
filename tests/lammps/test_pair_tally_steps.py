"""pair lubrough tallies its stress split and counters only on steps where energy or virial is
tallied (thermo, compute pair, compute lubrough/stress through fix ave/time): the trajectory must
not depend on which steps tally (bitwise), the split on a tallied step must be the same whichever
other steps tallied, and it must still sum to LAMMPS' own pair virial (pxy) there."""

import numpy as np
import pytest

from lubrough_testing import random_packing, read_dump, run_lmp, shear_velocities, write_data

COLS = ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz"]

INPUT = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
newton          on
read_data       ${data}
pair_style      lubrough 1.0
pair_coeff      1 1 kn 1e4 ktratio 0.5 mu 0.5 eps 1e-2
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
timestep        1e-3
fix             integrate all nve/sphere
fix             shear all deform 1 xy erate 1.0 remap v flip yes units box
compute         W all pair lubrough
compute         S all lubrough/stress
compute         P all pressure NULL pair
variable        sxy equal c_S[7][2]
fix             avg all ave/time 1 1 ${avgevery} v_sxy c_P[4] file avg.txt format " %.17g"
thermo_style    custom step c_W[2] c_W[11] c_W[20] c_W[29] c_W[37] c_W[38] c_S[7][2] pxy
thermo_modify   norm no format float %.17g lost error
thermo          ${thermo}
run             200
write_dump      all custom final.dump id x y z vx vy vz fx fy fz modify format float %.17g
"""


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    d = tmp_path_factory.mktemp("pack")
    L, x, r = random_packing(200, 0.33, seed=21)
    write_data(d / "data.pack", L, x, r, v=shear_velocities(x, 1.0, 0.2, seed=3))
    return d / "data.pack"


def _run(tmp_path, packing, thermo, avgevery):
    d = tmp_path / f"t{thermo}_a{avgevery}"
    d.mkdir()
    (d / "in.tally").write_text(INPUT)
    log = run_lmp(d / "in.tally", 1, {"data": packing, "thermo": thermo, "avgevery": avgevery},
                  cwd=d)
    rows = {}
    for line in log.splitlines():
        parts = line.split()
        if len(parts) == 9 and parts[0].isdigit():
            rows[int(parts[0])] = np.array([float(p) for p in parts[1:]])
    avg = np.loadtxt(d / "avg.txt", comments="#")
    return rows, read_dump(d / "final.dump"), avg


def test_trajectory_and_split_do_not_depend_on_tallied_steps(tmp_path, packing):
    every, dump_every, avg_every = _run(tmp_path, packing, 1, 1)
    sparse, dump_sparse, avg_sparse = _run(tmp_path, packing, 50, 25)
    for c in COLS:
        assert np.array_equal(dump_every[c], dump_sparse[c]), f"{c} depends on the tallied steps"
    assert sorted(sparse) == [0, 50, 100, 150, 200]
    for step, row in sparse.items():
        assert np.array_equal(row, every[step]), f"thermo at step {step} differs"
    # compute lubrough/stress through fix ave/time on its own steps: the same values as every step
    ref = {int(r[0]): r for r in avg_every}
    assert len(avg_sparse) == 9    # steps 0, 25, ..., 200
    for r in avg_sparse:
        assert np.array_equal(r, ref[int(r[0])])
        # the pair part of the split stress equals LAMMPS' pair virial stress (sign: stress = -P)
        assert abs(r[1] + r[2]) <= 1e-9 * abs(r[2])
    # there are contacts and lubricated pairs to tally
    assert sparse[200][4] > 0 and sparse[200][5] > 0
