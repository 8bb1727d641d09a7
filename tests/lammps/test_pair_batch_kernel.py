"""The batched kernel (pair_style lubrough ... kernel batch, the default: the pairs in range
gathered into batches and the law evaluated several pairs per instruction) against the kernel
that evaluates one pair at a time (kernel generic): the same trajectories (x, v, omega), forces,
torques, split virial, per-atom split and counters to the last bit, with newton on and off, on 1
and 2 ranks, both radius conventions, two effect sets and two vector widths of the batch (AVX-512
where the processor has it, and the build's AVX2), in a sheared Lees-Edwards box where
pairs come into range, touch, slip and leave. The thermo lines every 10 steps exercise the steps
that tally the split; the steps between them the path that does not. The scalar law itself is
checked against analytic references by test_pair_two_spheres.py; the batched law against it
lane by lane in the unit tests (BatchLaw.BitwiseTheScalarLaw)."""

import numpy as np
import pytest

from lubrough_testing import random_packing, read_dump, run_lmp, shear_velocities, write_data

COLS = ["x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz", "tqx", "tqy", "tqz"]

INPUT = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
newton          ${newton}
read_data       ${data} ${readopt}
${settype}
pair_style      lubrough 1.0 ${effects} ${kernel}
pair_coeff      * * ${coeff1}
${coeff2}
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
timestep        1e-3
fix             integrate all nve/sphere
fix             shear all deform 1 xy erate 1.0 remap v flip yes units box
compute         W all pair lubrough
compute         S all lubrough/stress
group           half id 1:150
compute         SH half lubrough/stress
${extra}
thermo_style    custom step c_W[2] c_W[11] c_W[23] c_W[32] c_W[37] c_W[38] c_W[41] c_S[2][4] c_S[3][5] c_SH[1][2] c_SH[2][2] c_SH[4][5] pxy
thermo_modify   norm no format float %.17g lost error
thermo          10
run             400
write_dump      all custom final.dump id x y z vx vy vz omegax omegay omegaz fx fy fz tqx tqy tqz modify format float %.17g
"""
NCOL = 14


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    d = tmp_path_factory.mktemp("pack")
    L, x, r = random_packing(300, 0.33, seed=23)
    write_data(d / "data.pack", L, x, r, v=shear_velocities(x, 1.0, 0.3, seed=7))
    return d / "data.pack"


# one type (the batch derives the coefficients per batch), or two types whose moduli, roughness
# and friction differ (looked up per pair; the 1-2 pairs mix the two types' values)
ONE_TYPE = {"readopt": "", "settype": "", "coeff1": "kn 1e4 ktratio 0.5 mu 0.5 eps 1e-2",
            "coeff2": ""}
TWO_TYPES = {"readopt": "extra/atom/types 1", "settype": "set atom 1*120 type 2",
             "coeff1": "E 1e4 ktratio 0.5 mu 0.5 eps 1e-2",
             "coeff2": "pair_coeff 2 2 E 2.5e4 ktratio 0.3 mu 0.3 eps 2e-2"}


def _run(tmp_path, packing, kernel, newton, nprocs, effects, simd="auto", types=None, extra=""):
    types = types or ONE_TYPE
    d = tmp_path / f"{kernel}_{newton}_{nprocs}_{simd}_{'two' if types is TWO_TYPES else 'one'}"
    d.mkdir()
    text = INPUT.replace("${extra}", extra)
    if "adapt" in extra:
        # radii that change during a run: communicated every step (atom_style sphere 1)
        text = text.replace("atom_style      sphere", "atom_style      sphere 1")
    (d / "in.batch").write_text(text)
    log = run_lmp(d / "in.batch", nprocs, {"data": packing, "newton": newton, "effects": effects,
                                           "kernel": "kernel " + kernel, **types}, cwd=d,
                  env={"LUBROUGH_SIMD": simd})
    rows = []
    for line in log.splitlines():
        parts = line.split()
        if len(parts) == NCOL and parts[0].isdigit():
            rows.append([float(p) for p in parts])
    dump = read_dump(d / "final.dump")
    dump.update({"wx": dump["omegax"], "wy": dump["omegay"], "wz": dump["omegaz"]})
    return np.array(rows), dump


# simd: the batch's vector width, LUBROUGH_SIMD in the environment: auto (AVX-512 where the
# processor has it) or avx2 (the build's own width)
@pytest.mark.parametrize("newton,nprocs,effects,simd,types", [
    ("on", 1, "", "auto", ONE_TYPE), ("off", 1, "radius exact", "auto", ONE_TYPE),
    ("on", 2, "", "auto", ONE_TYPE), ("on", 1, "rolling no twisting no", "auto", ONE_TYPE),
    ("on", 1, "", "avx2", ONE_TYPE), ("off", 1, "radius exact", "avx2", ONE_TYPE),
    ("on", 1, "", "auto", TWO_TYPES), ("on", 2, "", "avx2", TWO_TYPES),
], ids=["1type", "newtonoff-exact", "2ranks", "norot", "avx2", "avx2-newtonoff-exact",
        "2types", "2types-2ranks-avx2"])
def test_batch_kernel_equals_generic(tmp_path, packing, newton, nprocs, effects, simd, types):
    gen, gdump = _run(tmp_path, packing, "generic", newton, nprocs, effects, types=types)
    bat, bdump = _run(tmp_path, packing, "batch", newton, nprocs, effects, simd, types)
    assert gen.shape == bat.shape and gen.shape[0] == 41
    # the run did something: pairs in range, contacts, contact and lubrication stresses
    assert gen[-1, 5] > 500 and gen[1:, 6].max() > 0
    assert np.abs(gen[1:, 1]).max() > 0 and np.abs(gen[1:, 3]).max() > 0
    # bitwise: the same numbers printed at 17 digits
    np.testing.assert_array_equal(gen, bat)
    for c in COLS:
        np.testing.assert_array_equal(gdump[c], bdump[c], err_msg=c)


# the spheres at rest and the radii growing by 15 % during the run (fix adapt): the neighbor list
# is rarely rebuilt, and pairs come into range that were beyond their range plus the skin at the
# last build, so the batch kernel's sub-list of the neighbors that can come into range (built
# from the radii at the build) no longer holds them: the batch kernel must see that the radii
# changed and test every neighbor
GROW = ("unfix shear\nvelocity all set 0.0 0.0 0.0\nvariable s equal 1.0+0.15*elapsed/400\n"
        "fix grow all adapt 1 atom diameter v_s scale yes")


@pytest.mark.parametrize("nprocs", [1, 2], ids=["1rank", "2ranks"])
def test_batch_kernel_equals_generic_with_growing_radii(tmp_path, packing, nprocs):
    gen, gdump = _run(tmp_path, packing, "generic", "on", nprocs, "", extra=GROW)
    bat, bdump = _run(tmp_path, packing, "batch", "on", nprocs, "", extra=GROW)
    assert gen.shape == bat.shape and gen.shape[0] == 41
    # the growth brought pairs into range: more pairs at the end than at the start
    assert gen[-1, 5] > 1.5 * gen[0, 5]
    np.testing.assert_array_equal(gen, bat)
    for c in COLS:
        np.testing.assert_array_equal(gdump[c], bdump[c], err_msg=c)


def test_unknown_vector_width_is_an_error(tmp_path, packing):
    d = tmp_path / "badsimd"
    d.mkdir()
    (d / "in.batch").write_text(INPUT.replace("${extra}", ""))
    rc, log, out = run_lmp(d / "in.batch", 1, {"data": packing, "newton": "on", "effects": "",
                                              "kernel": "", **ONE_TYPE}, cwd=d,
                           env={"LUBROUGH_SIMD": "avx1024"}, check=False)
    assert rc != 0
    assert "LUBROUGH_SIMD is 'avx1024'" in log + out and "use auto" in log + out
