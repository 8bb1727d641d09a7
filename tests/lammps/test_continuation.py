"""A continued run is the same run: `run 2N` == `run N` + `run N` == `run N` + write_restart +
read_restart + `run N`, to roundoff, on a sheared dense packing with asperity contacts (Lees-Edwards
box, fix deform xy erate remap v), for the full model and for normal lubrication + contact only,
with each kernel, on 1 and 2 ranks; and the tallies at the end of a run equal those at the setup
of the next.

Why this can fail: fix deform moves the box after the forces of a step, so the images across the
sheared boundary that a step's forces saw lag the box of the next setup by one step (gdot L_y dt
along x). A setup that evaluated the stored gap states at the setup's separations gave those pairs
a spring kick k_n gdot L_y dt: before pair lubrough stored the separations, the split run's
forces differed by 4e-2 and its velocities by 1e-3 relative after 500 steps (this scene, full
model), against 1e-10 and 1e-12 now (and 1e-10 between 1 and 2 ranks, test_pair_mpi.py)."""

from pathlib import Path

import numpy as np
import pytest

from lubrough_testing import read_dump, run_lmp

COLS = ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay", "omegaz",
        "tqx", "tqy", "tqz"]
NSTEPS = 600
# the bound: roundoff grown over NSTEPS steps of a dense packing (1e-10 measured in the forces,
# the most sensitive column) with a margin; the kick it catches is 1e-3 (v) to 4e-2 (f)
TOL = 1e-8

EFFECTS = {
    "full": "",
    "normal": "friction no tangential no rolling no twisting no",
}

BASE = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
newton          on
variable        L0 equal (300*4.0/3.0*PI/0.05)^(1.0/3.0)
variable        L equal (300*4.0/3.0*PI/0.52)^(1.0/3.0)
region          box prism 0 ${L0} 0 ${L0} 0 ${L0} 0 0 0
create_box      1 box
create_atoms    1 random 300 4321 NULL overlap 2.5 maxtry 200
variable        d atom 2.0*(1.0+0.1*normal(0.0,1.0,4321))
set             group all diameter v_d
set             group all density 3e-2
pair_style      lubrough 1.0 normal no tangential no rolling no twisting no friction no
pair_coeff      1 1 kn 1e5 eps 3e-3
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
timestep        1e-4
fix             integrate all nve/sphere
fix             damp all viscous 20
fix             squeeze all deform 1 x final 0 ${L} y final 0 ${L} z final 0 ${L} remap x units box
run             10000
unfix           squeeze
run             2000
unfix           damp
reset_timestep  0
pair_style      lubrough 1.0 cutoff 2 {effects}
pair_coeff      1 1 kn 1e5 ktratio 0.4 mu 0.3 eps 3e-3
velocity        all ramp vx 0.0 $(ly) y 0.0 $(ly) sum no units box
fix             shear all deform 1 xy erate 1 remap v flip yes units box
run             1500
write_restart   base.restart
"""

HEAD = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
read_restart    {restart}
{pair}
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
fix             integrate all nve/sphere
fix             shear all deform 1 xy erate 1 remap v flip yes units box
compute         W all pair lubrough
thermo_style    custom step c_W[1] c_W[5] c_W[20] c_W[23] c_W[38] pxy
thermo_modify   norm no format float %.17g
thermo          100
"""

DUMP = ("write_dump all custom final.dump id x y z vx vy vz fx fy fz omegax omegay omegaz "
        "tqx tqy tqz modify format float %.17g\n")


@pytest.fixture(scope="module")
def bases(tmp_path_factory):
    out = {}
    for name, eff in EFFECTS.items():
        d = tmp_path_factory.mktemp(f"base-{name}")
        (d / "in.base").write_text(BASE.replace("{effects}", eff))
        run_lmp(d / "in.base", 1, cwd=d)
        out[name] = d / "base.restart"
    return out


def thermo_rows(log):
    rows = []
    for line in log.splitlines():
        p = line.split()
        if len(p) == 7 and p[0].isdigit():
            rows.append([float(v) for v in p])
    return np.array(rows)


def run_case(tmp_path, tag, restart, body, nprocs, pair=""):
    d = tmp_path / tag
    d.mkdir()
    (d / "in.run").write_text(HEAD.format(restart=restart, pair=pair) + body + DUMP)
    log = run_lmp(d / "in.run", nprocs, cwd=d)
    return read_dump(d / "final.dump"), thermo_rows(log), d


def max_rel(a, b):
    return {c: float(np.max(np.abs(a[c] - b[c])) / max(np.max(np.abs(a[c])), 1e-300))
            for c in COLS}


def check_boundary(rows, step):
    """The thermo line at the end of a run and at the setup of the next (the same step)."""
    at = rows[rows[:, 0] == step]
    assert len(at) == 2, f"expected the step {step} twice (end of one run, setup of the next)"
    scale = np.maximum(np.abs(at[0, 1:]), 1e-300)
    jump = np.abs(at[1, 1:] - at[0, 1:]) / scale
    assert np.all(jump <= 1e-12), f"tallies jump at the run boundary: {jump}"


KERNELS = [("full", "batch", 1), ("full", "batch", 2), ("full", "generic", 1),
           ("normal", "batch", 1), ("normal", "batch", 2), ("normal", "plain", 1)]


@pytest.mark.parametrize("effects,kernel,nprocs", KERNELS)
def test_split_run_equals_continuous_run(bases, tmp_path, effects, kernel, nprocs):
    restart = bases[effects]
    pair = ""
    if kernel != "batch":
        # the same settings with another kernel (the history is kept: the same layout)
        pair = (f"pair_style lubrough 1.0 cutoff 2 {EFFECTS[effects]} kernel {kernel}\n"
                "pair_coeff 1 1 kn 1e5 ktratio 0.4 mu 0.3 eps 3e-3")
    half = NSTEPS // 2
    cont, rows_c, _ = run_case(tmp_path, "cont", restart, f"run {NSTEPS}\n", nprocs, pair)
    split, rows_s, _ = run_case(tmp_path, "split", restart, f"run {half}\nrun {half}\n", nprocs,
                                pair)
    assert rows_c[:, 5].max() > 0, "the scene needs pairs in asperity contact"
    start = rows_c[0, 0]
    check_boundary(rows_s, start + half)
    dev = max_rel(cont, split)
    print(f"{effects} {kernel} {nprocs} rank(s): split vs continuous {max(dev.values()):.2e}")
    bad = {c: v for c, v in dev.items() if v > TOL}
    assert not bad, bad


@pytest.mark.parametrize("effects,nprocs", [("full", 1), ("full", 2), ("normal", 1), ("normal", 2)])
def test_restart_equals_continuous_run(bases, tmp_path, effects, nprocs):
    restart = bases[effects]
    half = NSTEPS // 2
    cont, _, _ = run_case(tmp_path, "cont", restart, f"run {NSTEPS}\n", nprocs)
    _, rows_w, dw = run_case(tmp_path, "write", restart, f"run {half}\nwrite_restart mid.restart\n",
                             nprocs)
    rest, rows_r, _ = run_case(tmp_path, "read", dw / "mid.restart", f"run {half}\n", nprocs)
    # the tallies at the setup after read_restart are those of the step the file was written at
    last = rows_w[-1]
    first = rows_r[0]
    assert first[0] == last[0]
    jump = np.abs(first[1:] - last[1:]) / np.maximum(np.abs(last[1:]), 1e-300)
    assert np.all(jump <= 1e-12), f"tallies jump across the restart: {jump}"
    dev = max_rel(cont, rest)
    print(f"{effects} {nprocs} rank(s): restart vs continuous {max(dev.values()):.2e}")
    bad = {c: v for c, v in dev.items() if v > TOL}
    assert not bad, bad


def test_moved_atoms_are_evaluated_where_they_are(bases, tmp_path):
    """Atoms moved between two runs (displace_atoms) are not given the stored separations: the
    setup's force is that of their new places, as with a fresh start from the same state."""
    restart = bases["normal"]
    body = "run 100\ndisplace_atoms all random 0.2 0.2 0.2 77 units box\nrun 0\n"
    moved, rows, _ = run_case(tmp_path, "moved", restart, body, 1)
    body_ref = ("run 100\ndisplace_atoms all random 0.2 0.2 0.2 77 units box\n"
                "write_restart moved.restart\n")
    _, _, dref = run_case(tmp_path, "ref", restart, body_ref, 1)
    # the reference: the moved state's forces from a run 0 in which nothing was stored (the
    # restart file's step is set to an earlier one, so the stored separations do not apply)
    fresh, _, _ = run_case(tmp_path, "fresh", dref / "moved.restart",
                           "reset_timestep 0\nrun 0\n", 1)
    for c in ("fx", "fy", "fz"):
        assert np.allclose(moved[c], fresh[c], rtol=0, atol=1e-12 * np.abs(fresh[c]).max()), c


LEGACY = Path(__file__).resolve().parent / "data" / "legacy-format1.restart"
# thermo (step, c_W[1], c_W[5], c_W[20], c_W[23], c_W[38], pxy: HEAD's) of HEAD + `run 200` on
# the file, as LubRough at commit adc4994 (the version that wrote it, data/in.legacy-format1)
# printed it: its setup at step 300 shows the kick (W[20] -142.1, where the writing run ended at
# -11.60)
LEGACY_THERMO = [
    [300, 0, 0, -142.11197608951767, 59.295343816797498, 0, -0.67752153401180193],
    [400, 0, 0, -12.69912564565395, 5.3227423241885159, 0, -0.074665445377167433],
    [500, 0, 0, -17.613638032717123, 0.10404027878155098, 0, -0.09014156821768167],
]


def test_restart_file_of_the_former_format_is_read_as_before(tmp_path):
    """A restart file of format 1 (no stored separations) is read with a warning and continues as
    the version that wrote it did, its per-pair states included."""
    d = tmp_path / "legacy"
    d.mkdir()
    (d / "in.read").write_text(HEAD.format(restart=LEGACY, pair="") + "run 200\n")
    log = run_lmp(d / "in.read", 1, cwd=d)
    assert "restart file of an older LubRough (format 1" in log
    got = thermo_rows(log)
    ref = np.array(LEGACY_THERMO)
    assert got.shape == ref.shape
    assert np.allclose(got, ref, rtol=1e-12, atol=0.0), got - ref
