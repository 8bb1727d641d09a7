"""Every scene style gives the same outputs on 1 and 2 MPI ranks (relative 1e-10).

One small sheared suspension uses them all: fix lubrough/floor (affine), lubrough/buoyancy,
lubrough/drag (fraction of the pair viscosity, rotation), lubrough/timestep (estimate refreshed
during the run), compute lubrough/stress (global and per bin) and compute lubrough/phi, with pair
lubrough. The 2-rank runs cut the box along y
(through the Lees-Edwards boundary) and along x.
"""

import re

import numpy as np
import pytest

from conftest import run_input

SCENE = """
units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
newton ${newt}
processors ${px} ${py} 1
lattice sc 0.8
region box prism 0 5 0 5 0 5 0 0 0
create_box 1 box
create_atoms 1 box
set group all diameter 1.0 density 2.0
displace_atoms all random 0.05 0.05 0.05 777 units box
region low block INF INF INF 1.0 INF INF units box
group floor region low
group mobile subtract all floor
pair_style lubrough 1.0
pair_coeff * * kn 2000 mu 0.3
velocity mobile create 0.02 4321 dist gaussian loop geom
fix dfm all deform 1 xy erate 0.05 remap v units box
fix 1 mobile nve/sphere
fix fl floor lubrough/floor mode affine omega affine
fix b mobile lubrough/buoyancy g 0.5 0 -1 0 rhof 1.0
fix d mobile lubrough/drag fraction 0.05 rotation yes
compute s all lubrough/stress
compute sb all lubrough/stress bin y 4
compute sm mobile lubrough/stress
compute phi all lubrough/phi z 5
compute phy all lubrough/phi y 5
timestep 0.002
fix dts all lubrough/timestep 1.0 reset no every 25
thermo 50
thermo_style custom step ke c_s[9][2]
fix as all ave/time 100 1 100 c_s[*] c_sm[*] mode vector file s.txt format " %.17g"
fix ab all ave/time 100 1 100 c_sb[*] mode vector file sb.txt format " %.17g"
fix ap all ave/time 100 1 100 c_phi[*] c_phy[*] mode vector file phi.txt format " %.17g"
run 300
print "VALUES $(f_b[1]:%.17g) $(f_b[2]:%.17g) $(f_b[3]:%.17g) $(f_d[1]:%.17g) $(f_d[2]:%.17g) $(f_d[3]:%.17g) $(f_d[4]:%.17g) $(f_fl[1]:%.17g) $(f_fl[2]:%.17g) $(f_fl[3]:%.17g) $(f_fl[4]:%.17g) $(f_fl[5]:%.17g) $(f_fl[6]:%.17g) $(ke:%.17g) $(f_dts[4]:%.17g) $(f_dts[5]:%.17g)"
"""


def numbers(path):
    rows = []
    for line in path.read_text().splitlines():
        if line.startswith("#") or not line.strip():
            continue
        rows.append([float(v) for v in line.split()])
    return rows


def outputs(nprocs, px, py, newton):
    d = run_input(SCENE, nprocs=nprocs, timeout=300,
                  args=["-var", "px", str(px), "-var", "py", str(py), "-var", "newt", newton])
    log = (d / "log.lammps").read_text()
    vals = [m for m in re.findall(r"^VALUES (.*)$", log, re.M)]
    assert len(vals) == 1, log[-2000:]
    out = {"values": [[float(v) for v in vals[0].split()]]}
    for name in ("s.txt", "sb.txt", "phi.txt"):
        out[name] = numbers(d / name)
    return out


def compare(a, b, what):
    assert len(a) == len(b), what
    for ra, rb in zip(a, b):
        ra, rb = np.array(ra), np.array(rb)
        assert ra.shape == rb.shape, what
        scale = max(np.max(np.abs(rb)), 1e-300)
        err = np.max(np.abs(ra - rb)) / scale
        assert err < 1e-10, f"{what}: relative difference {err:.3g}\n{ra}\n{rb}"


@pytest.mark.parametrize("px,py,newton", [(1, 2, "on"), (2, 1, "off")])
def test_one_vs_two_ranks(px, py, newton):
    ref = outputs(1, 1, 1, newton)
    # the scene is not trivial: forces on the floor, contacts, stresses, the refreshed stable-step
    # estimate (fix lubrough/timestep every: a reduction over the ranks)
    assert abs(ref["values"][0][8]) > 1e-3
    assert ref["values"][0][-1] > 0.0 and ref["values"][0][-2] >= ref["values"][0][-1]
    two = outputs(2, px, py, newton)
    for key in ref:
        compare(two[key], ref[key], key)
