"""Periodic images: the per-pair history is keyed by atom IDs, so a box narrower than twice the
neighbor cutoff (two images of one sphere in range) must stop with a clear error, also when the
tilt of a sheared box narrows it during the run."""

import pytest

from lubrough_testing import new_lammps

SCENE = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
region box prism 0 {L} 0 {L} 0 {L} 0 0 0
create_box 1 box
create_atoms 1 single 1 1 1
create_atoms 1 single 2.05 1 1
set atom * diameter 1.0 density 1.0
pair_style lubrough 1.0
pair_coeff 1 1 kn 1e4
neighbor 0.3 bin
fix 1 all nve/sphere
timestep 1e-3
"""


def test_box_narrower_than_twice_the_cutoff_is_refused():
    lmp = new_lammps()
    lmp.commands_string(SCENE.format(L=4.0))  # cutoff (1 + 2/2) * 1 + 0.3 = 2.3 > 4/2
    with pytest.raises(Exception, match="periodic box width 4 along x is less than twice"):
        lmp.command("run 10")
    lmp.close()


def test_wide_enough_box_runs():
    lmp = new_lammps()
    lmp.commands_string(SCENE.format(L=4.7))
    lmp.command("run 10")
    assert lmp.get_natoms() == 2
    lmp.close()


def test_tilt_narrowing_the_box_is_caught_at_reneighboring():
    """xy tilt shrinks the width between the x-periodic planes to Lx Ly / sqrt(Ly^2 + xy^2):
    from 5.0 to 4.47 at xy = 2.5 (flip no), below 2 x 2.3."""
    lmp = new_lammps()
    lmp.commands_string(SCENE.format(L=5.0))
    lmp.command("fix 2 all deform 1 xy erate 1.0 remap v flip no units box")
    lmp.command("neigh_modify every 1 delay 0 check no")
    with pytest.raises(Exception, match="periodic box width .* along x is less than twice"):
        lmp.command("run 600")  # xy reaches 0.6 Ly = 3: width 4.29
    lmp.close()
