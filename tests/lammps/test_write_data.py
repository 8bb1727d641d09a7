"""write_data writes pair lubrough's coefficients and read_data restores them: a 2-type scene
written with 'pair ii' (and, where the mixed values are type-pair constants, 'pair ij') and read
into a fresh instance with only 'pair_style lubrough' gives the forces that the
same coefficients given by pair_coeff give; mixed coefficients that 'pair ij' cannot express are refused with a clear error."""

import numpy as np

from conftest import atoms_by_id, lammps_error, run_lmp

SCENE = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
region          box block 0 7 0 7 0 7
create_box      2 box
create_atoms    1 random 120 99 NULL overlap 1.02 maxtry 500
set             type 1 type/fraction 2 0.5 7
set             group all diameter 1.0
set             group all density 1.0
velocity        all create 0.5 5 loop geom
pair_style      lubrough 1.0 cutoff 2
pair_coeff      1 1 {c1}
pair_coeff      2 2 {c2}
neighbor        0.3 bin
fix             integrate all nve/sphere
timestep        1e-3
run             50
"""

READ = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
pair_style      lubrough 1.0 cutoff 2
read_data       {data}
neighbor        0.3 bin
fix             integrate all nve/sphere
timestep        1e-3
run             3
"""

KN = ("kn 1e4 kt 5e3 mu 0.5 eps 1e-2", "kn 3e4 kt 1e4 mu 0.3 eps 1e-2")
YOUNG = ("E 1e4 ktratio 0.5 mu 0.5 eps 1e-2", "E 3e4 ktratio 0.3 mu 0.2 eps 2e-2")


def forces_after_reading(tmp_path, coeffs, style):
    c1, c2 = coeffs
    a = run_lmp(SCENE.format(c1=c1, c2=c2) + f"write_data {tmp_path}/scene.data pair {style}\n"
                "run 0\n")
    fa = atoms_by_id(a, "f")
    text = (tmp_path / "scene.data").read_text()
    a.close()
    # (a start from a data file has no pair history, so the pairs carry force from their
    # second step on: 3 steps are run)
    b = run_lmp(READ.format(data=tmp_path / "scene.data"))
    fb = atoms_by_id(b, "f")
    b.close()
    return fa, fb, text


def reference_forces(tmp_path, coeffs):
    """The data file's state with the coefficients given by pair_coeff (no history either)."""
    c1, c2 = coeffs
    src = (tmp_path / "scene.data").read_text()
    stripped = tmp_path / "stripped.data"
    lines, skip = [], False
    for line in src.splitlines():
        if line.startswith("Pair Coeffs") or line.startswith("PairIJ Coeffs"):
            skip = True
            continue
        if skip and line and line[0].isalpha():
            skip = False
        if not skip:
            lines.append(line)
    stripped.write_text("\n".join(lines) + "\n")
    cmds = READ.format(data=stripped).replace("run             3",
                                              f"pair_coeff 1 1 {c1}\npair_coeff 2 2 {c2}\nrun 3")
    c = run_lmp(cmds)
    f = atoms_by_id(c, "f")
    c.close()
    return f


def test_pair_ii_round_trip(tmp_path):
    for coeffs in (KN, YOUNG):
        _, fb, text = forces_after_reading(tmp_path, coeffs, "ii")
        assert "Pair Coeffs # lubrough" in text
        fref = reference_forces(tmp_path, coeffs)
        assert np.abs(fref).max() > 0, "the scene needs pairs in range"
        assert np.array_equal(fb, fref)


def test_pair_ij_round_trip_of_constant_mixed_values(tmp_path):
    _, fb, text = forces_after_reading(tmp_path, KN, "ij")
    assert "PairIJ Coeffs # lubrough" in text
    assert "1 2 kn " in text
    # the harmonic mean of the two k_n is written for the mixed pair 1 2
    line = [l for l in text.splitlines() if l.startswith("1 2 kn ")][0]
    assert float(line.split()[3]) == 2 * 1e4 * 3e4 / (1e4 + 3e4)
    fref = reference_forces(tmp_path, KN)
    assert np.array_equal(fb, fref)


def test_pair_ij_refuses_per_atom_mixing(tmp_path):
    c1, c2 = YOUNG
    msg = lammps_error(SCENE.format(c1=c1, c2=c2) + f"write_data {tmp_path}/x.data pair ij\n")
    assert "cannot express the mixed coefficients" in msg and "use 'pair ii'" in msg
