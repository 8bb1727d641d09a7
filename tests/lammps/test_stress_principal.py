"""compute lubrough/stress principal yes: the principal values and axes of the symmetric part of
every row (global) or row block (bins), appended after the default columns, which are unchanged.

References: numpy's eigh of the symmetric part of the compute's own tensors, and the default
layout of the same compute without the keyword.
"""

import numpy as np
import pytest

from conftest import garray, lammps_error
from test_stress import BASE, PAIR, sheared_scene, run_lmp

NP = 12    # 3 values + 3 axes of 3


def check_principal(tensor9, block):
    """block: values (ascending) then axes; against numpy's eigh of the symmetric part."""
    a = tensor9.reshape(3, 3)
    sym = 0.5 * (a + a.T)
    w, v = np.linalg.eigh(sym)
    scale = max(np.max(np.abs(sym)), 1e-300)
    vals, axes = block[:3], block[3:].reshape(3, 3)
    assert np.max(np.abs(vals - w)) < 1e-12 * scale
    assert np.all(np.diff(vals) >= 0.0)
    assert np.max(np.abs(axes @ axes.T - np.eye(3))) < 1e-12
    for k in range(3):
        assert np.max(np.abs(sym @ axes[k] - vals[k] * axes[k])) < 1e-11 * scale
        assert axes[k][np.argmax(np.abs(axes[k]))] > 0.0    # sign convention
        gaps = np.abs(np.delete(w, k) - w[k])
        if scale > 0 and np.min(gaps) > 1e-6 * scale:
            assert abs(abs(np.dot(axes[k], v[:, k])) - 1.0) < 1e-9


def test_principal_columns_appended():
    extra = ("compute sp all lubrough/stress principal yes\n"
             "compute sn all lubrough/stress principal no\n"
             "compute sbp all lubrough/stress bin y 5 principal yes\n")
    lmp = run_lmp(sheared_scene(extra))
    s, sn, sp = garray(lmp, "s"), garray(lmp, "sn"), garray(lmp, "sp")
    sb, sbp = garray(lmp, "sb"), garray(lmp, "sbp")
    assert s.shape == (9, 9) and sn.shape == (9, 9) and sp.shape == (9, 9 + NP)
    assert sb.shape == (5, 82) and sbp.shape == (5, 82 + 9 * NP)
    # the default columns are those of the default layout, bit for bit
    assert np.array_equal(sp[:, :9], s) and np.array_equal(sn, s)
    assert np.array_equal(sbp[:, :82], sb)
    nontrivial = 0
    for row in range(9):
        check_principal(sp[row, :9], sp[row, 9:])
        nontrivial += np.max(np.abs(sp[row, :9])) > 0.0
        for b in range(5):
            check_principal(sbp[b, 1 + 9 * row:10 + 9 * row], sbp[b, 82 + NP * row:82 + NP * (row + 1)])
    assert nontrivial == 9    # every part is present in this scene
    lmp.close()


def test_zero_stress_gives_cartesian_axes():
    lmp = run_lmp(BASE + "\npair_style lubrough 1.0\npair_coeff * * kn 1000\n"
                  "compute sp all lubrough/stress principal yes\n"
                  "thermo_style custom step c_sp[1][1]\nrun 0 post no")
    sp = garray(lmp, "sp")
    assert np.all(np.isfinite(sp))
    assert np.all(sp[:, :12] == 0.0)
    for row in range(9):
        assert np.array_equal(sp[row, 12:].reshape(3, 3), np.eye(3))
    lmp.close()


@pytest.mark.parametrize("cmd,msg", [
    ("compute s all lubrough/stress principal", "missing argument"),
    ("compute s all lubrough/stress principal maybe", "Expected boolean parameter instead of 'maybe'"),
])
def test_principal_errors(cmd, msg):
    err = lammps_error(BASE + "\n" + PAIR + "\n" + cmd)
    assert msg in err, err
