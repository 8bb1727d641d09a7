"""pair lubrough warns at the setup of a run (with normal lubrication) when pairs start with their
surfaces overlapping by more than the asperity height h_c: their number and the deepest overlap
over the pair's mean radius, once, the same on any number of ranks; a relaxed packing is quiet."""

import re

import numpy as np

from lubrough_testing import random_packing, run_lmp, write_data

PATTERN = re.compile(r"WARNING: Pair style lubrough: (\d+) pairs overlap by more than the asperity "
                     r"height h_c .* the deepest by ([0-9.eE+-]+) of its mean radius")

INPUT = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
newton          ${newton}
read_data       ${data}
pair_style      lubrough 1.0 ${effects}
pair_coeff      1 1 kn 1e4 ktratio 0.5 mu 0.5 eps 1e-2
neighbor        0.3 bin
fix             1 all nve/sphere
timestep        1e-5
run             5
run             5
"""


def warnings(log):
    return [(int(n), float(w)) for n, w in PATTERN.findall(log)]


def run(tmp_path, tag, L, x, r, nprocs=1, newton="on", effects=""):
    d = tmp_path / tag
    d.mkdir()
    write_data(d / "data", L, x, r)
    (d / "in.run").write_text(INPUT)
    return run_lmp(d / "in.run", nprocs, {"data": d / "data", "newton": newton,
                                          "effects": effects}, cwd=d)


def overlaps(L, x, r, hc_of):
    """Independent count: pairs (minimum image) with r_i + r_j - d > h_c, and the deepest
    overlap over the mean radius."""
    n, deepest = 0, 0.0
    for i in range(len(r)):
        d = x[i + 1:] - x[i]
        d -= L * np.round(d / L)
        dist = np.sqrt((d * d).sum(axis=1))
        over = r[i] + r[i + 1:] - dist
        hit = over > hc_of(r[i], r[i + 1:])
        n += int(hit.sum())
        if hit.any():
            deepest = max(deepest, float((over[hit] / (0.5 * (r[i] + r[i + 1:][hit]))).max()))
    return n, deepest


def test_two_spheres_overlapping_by_three_quarters_of_a_diameter_warn_once(tmp_path):
    L = 20.0
    x = np.array([[10.0, 10.0, 10.0], [10.5, 10.0, 10.0]])
    r = np.array([1.0, 1.0])
    w = warnings(run(tmp_path, "two", L, x, r))
    # once over the two runs; overlap 1.5 of the mean radius (0.75 of a diameter)
    assert len(w) == 1
    assert w[0][0] == 1 and abs(w[0][1] - 1.5) < 1e-3


def test_relaxed_packing_and_overlaps_within_the_asperities_are_quiet(tmp_path):
    L, x, r = random_packing(200, 0.30, seed=5)
    assert not warnings(run(tmp_path, "relaxed", L, x, r))
    # a pair pushed into an overlap of 0.5 h_c (h_c = eps (r_i + r_j) = 0.02 for unit radii):
    # within the asperities' reach, no warning
    L2 = 20.0
    x2 = np.array([[10.0, 10.0, 10.0], [10.0 + 2.0 - 0.01, 10.0, 10.0]])
    assert not warnings(run(tmp_path, "shallow", L2, x2, np.array([1.0, 1.0])))


def test_the_warning_is_rank_invariant_and_counts_what_numpy_counts(tmp_path):
    L, x, r = random_packing(300, 0.30, seed=9)
    rng = np.random.default_rng(4)
    # move 12 spheres onto a neighbour so that each overlaps it by 0.1 to 0.6 of a radius
    for k in rng.choice(len(r), 12, replace=False):
        j = (k + 1) % len(r)
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        x[k] = (x[j] + (r[k] + r[j] - rng.uniform(0.1, 0.6)) * u) % L
    n, deepest = overlaps(L, x, r, lambda ri, rj: 1e-2 * (ri + rj))
    assert n >= 12
    seen = set()
    for nprocs, newton in ((1, "on"), (2, "on"), (2, "off")):
        w = warnings(run(tmp_path, f"r{nprocs}{newton}", L, x, r, nprocs, newton))
        assert len(w) == 1, (nprocs, newton, w)
        # (the warning prints 3 significant digits)
        assert w[0][0] == n and abs(w[0][1] - deepest) <= 6e-3 * deepest, (w, n, deepest)
        seen.add(w[0])
    assert len(seen) == 1


def test_contact_only_settings_do_not_check(tmp_path):
    """A contact-only pair style (the examples' compression stage) overlaps under compression by
    design: no warning there."""
    L = 20.0
    x = np.array([[10.0, 10.0, 10.0], [10.5, 10.0, 10.0]])
    log = run(tmp_path, "contact", L, x, np.array([1.0, 1.0]),
              effects="normal no tangential no rolling no twisting no friction no")
    assert not warnings(log)


RESTARTED = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
read_restart    ${restart}
neighbor        0.3 bin
fix             1 all nve/sphere
run             5
${again}
run             5
"""


def test_a_restart_file_brings_its_springs_and_a_new_pair_style_warns_again(tmp_path):
    L, x, r = 20.0, np.array([[5.0, 5.0, 5.0], [6.5, 5.0, 5.0]]), np.array([1.0, 1.0])
    d = tmp_path / "first"
    d.mkdir()
    write_data(d / "data", L, x, r)
    (d / "in.run").write_text(INPUT.replace("run             5\nrun             5\n",
                                            "run             5\nwrite_restart   state.restart\n"))
    log = run_lmp(d / "in.run", 1, {"data": d / "data", "newton": "on", "effects": ""}, cwd=d)
    assert len(warnings(log)) == 1
    for again, expect in (("", 0), ("pair_style lubrough 1.0", 1)):
        e = tmp_path / f"again{expect}"
        e.mkdir()
        (e / "in.run").write_text(RESTARTED.replace("${again}", again))
        if again:   # the new setting needs its coefficients again
            (e / "in.run").write_text(RESTARTED.replace(
                "${again}", again + "\npair_coeff 1 1 kn 1e4 ktratio 0.5 mu 0.5 eps 1e-2"))
        log = run_lmp(e / "in.run", 1, {"restart": d / "state.restart"}, cwd=e)
        # the pair still overlaps (0.25 of a diameter after 5 steps at dt 1e-5)
        assert len(warnings(log)) == expect, log[-2000:]
