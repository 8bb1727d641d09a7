"""Rank/newton invariance, restart and box-flip continuity of pair lubrough in a sheared box."""

import re

import numpy as np
import pytest

from lubrough_testing import random_packing, read_dump, run_lmp, shear_velocities, write_data

HERE = __import__("pathlib").Path(__file__).resolve().parent
COLS = ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay", "omegaz", "tqx", "tqy", "tqz"]


@pytest.fixture(scope="module")
def packing(tmp_path_factory):
    d = tmp_path_factory.mktemp("pack")
    L, x, r = random_packing(250, 0.30, seed=7)
    write_data(d / "data.pack", L, x, r, v=shear_velocities(x, 1.0, 0.05, seed=3))
    return d / "data.pack"


def thermo_rows(log):
    rows = []
    for line in log.splitlines():
        parts = line.split()
        if len(parts) == 7 and parts[0].isdigit():
            rows.append([float(p) for p in parts])
    return np.array(rows)


def max_rel(a, b):
    worst = 0.0
    for c in COLS:
        scale = max(np.max(np.abs(a[c])), 1e-300)
        worst = max(worst, np.max(np.abs(a[c] - b[c])) / scale)
    return worst


def test_rank_and_newton_invariance(packing, tmp_path):
    """1, 2 and 4 ranks (one run with the Lees-Edwards boundary between ranks) x newton on/off
    agree to 1e-10 relative (per quantity, against its largest magnitude) after 300 steps."""
    ref_dir = tmp_path / "ref"
    ref_dir.mkdir()
    log = run_lmp(HERE / "in.sheared_box", 1, {"data": packing, "newton": "on"}, cwd=ref_dir)
    rows = thermo_rows(log)
    assert rows[:, 2].max() > 0, "the test needs pairs in asperity contact"
    ref = read_dump(ref_dir / "final.dump")
    cases = [(1, "off", "* * *"), (2, "on", "* * *"), (2, "off", "* * *"), (2, "on", "1 2 1"),
             (4, "on", "* * *"), (4, "off", "2 2 1")]
    for n, newton, procs in cases:
        d = tmp_path / f"r{n}{newton}{procs.replace(' ', '').replace('*', 'x')}"
        d.mkdir()
        px, py, pz = procs.split()
        run_lmp(HERE / "in.sheared_box", n, {"data": packing, "newton": newton, "px": px, "py": py, "pz": pz}, cwd=d)
        dev = max_rel(ref, read_dump(d / "final.dump"))
        print(f"ranks {n} newton {newton} grid {procs}: max relative deviation {dev:.3e}")
        assert dev < 1e-10, (n, newton, procs, dev)


def _restart_pair(tmp_path, data, shear):
    """Run 150 + write_restart + 150 steps, and read_restart + 150 steps; return both dumps."""
    src = (HERE / "in.sheared_box").read_text()
    src = src.replace("run             ${nsteps}",
                      "run             150\nwrite_restart   state.restart\nrun             150")
    fixes = "fix             integrate all nve/sphere\n"
    if shear:
        fixes += "fix             shear all deform 1 xy erate 1.0 remap v flip yes units box\n"
    else:
        src = src.replace("fix             shear all deform 1 xy erate ${gdot} remap v flip yes units box\n", "")
    split = tmp_path / "split"
    split.mkdir()
    (split / "in.split").write_text(src)
    run_lmp(split / "in.split", 1, {"data": data}, cwd=split)
    rest = tmp_path / "restart"
    rest.mkdir()
    (rest / "in.restart").write_text(f"""
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
read_restart    {split / 'state.restart'}
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
timestep        1e-3
{fixes}
run             150
write_dump      all custom final.dump id x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz modify format float %.17g
""")
    log = run_lmp(rest / "in.restart", 1, cwd=rest)
    assert "NEIGH_HISTORY/LUBROUGH" in log  # the pair history was found in the restart file
    return read_dump(split / "final.dump"), read_dump(rest / "final.dump")


def test_restart_reproduces_split_run_bitwise(tmp_path):
    """Orthogonal periodic box: run 150, write_restart, run 150 == read_restart, run 150, bit for
    bit on one rank (settings, coefficients and every pair history come from the restart file)."""
    L, x, r = random_packing(250, 0.30, seed=7)
    rng = np.random.default_rng(3)
    write_data(tmp_path / "data.orth", L, x, r, v=0.3 * rng.standard_normal(x.shape))
    src = (tmp_path / "data.orth").read_text().replace("0.0 0 0 xy xz yz\n", "")
    (tmp_path / "data.orth").write_text(src)
    a, b = _restart_pair(tmp_path, tmp_path / "data.orth", shear=False)
    for c in COLS:
        assert np.array_equal(a[c], b[c]), f"{c} differs after restart: max {np.max(np.abs(a[c] - b[c]))}"


def test_restart_sheared_box(packing, tmp_path):
    """Sheared (triclinic, Lees-Edwards) box: the restart agrees with the split run to 1e-10
    relative. Not bitwise: read_restart maps positions through reduced coordinates of the tilted
    box, which moves them by ~1e-15; a lost history would show as O(1) differences."""
    a, b = _restart_pair(tmp_path, packing, shear=True)
    dev = max_rel(a, b)
    print(f"sheared restart: max relative deviation {dev:.3e}")
    assert dev < 1e-10


def test_history_survives_box_flip(tmp_path):
    """Start at xy = 0.1 Lx and shear at gdot = 4 so that the box flips after ~100 steps: the
    friction (contact-tangential) stress is continuous through the flip step (its jump there is
    no larger than its step-to-step changes before), so no pair lost its spring."""
    d = tmp_path / "flip"
    d.mkdir()
    L, x, r = random_packing(250, 0.30, seed=11)
    write_data(d / "data.flip", L, x, r, v=shear_velocities(x, 4.0, 0.05, seed=5), tilt=0.1 * L)
    src = (HERE / "in.sheared_box").read_text().replace("thermo          10", "thermo          1")
    (d / "in.flip").write_text(src)
    log = run_lmp(d / "in.flip", 1, {"data": d / "data.flip", "gdot": 4.0, "nsteps": 250}, cwd=d)
    rows = thermo_rows(log)
    xy = rows[:, 6]
    flips = np.nonzero(np.diff(xy) < 0)[0]
    assert len(flips) == 1, "the run must cross exactly one flip"
    iflip = int(flips[0]) + 1
    assert 40 < iflip < len(rows) - 10
    wct = rows[:, 3] + rows[:, 4]          # contact-tangential W_xy + W_yx
    assert np.min(np.abs(wct[iflip - 5:iflip + 5])) > 0, "friction must act around the flip"
    jumps = np.abs(np.diff(wct))
    at_flip = jumps[iflip - 2:iflip + 2].max()
    typical = np.max(jumps[20:iflip - 3])
    level = np.abs(wct[iflip - 5:iflip + 5]).mean()
    print(f"flip at step {rows[iflip, 0]:.0f}: jump {at_flip:.3e}, largest earlier jump {typical:.3e}, level {level:.3e}")
    assert at_flip < 0.2 * level
    assert at_flip <= 1.5 * typical
