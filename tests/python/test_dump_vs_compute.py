"""Cross-check of lubrough.dumps.phi_profile_from_dump against LAMMPS's compute lubrough/phi.

The same configurations are dumped (``dump custom ... id type radius x y z`` at %.17g) and profiled
by the compute (global array, nbins x 4: slab centre, exact phi, centre count, centre-binning phi;
doc/compute_lubrough_phi.rst). Needs the LAMMPS Python module (``build/python`` on PYTHONPATH) and
a build that has the compute: without it every test here FAILS (never skips), saying so.
"""

import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
for p in (REPO / "tools", REPO / "build" / "python"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

from lubrough import dumps  # noqa: E402

STYLE = "lubrough/phi"

# geometry: (boundary, region, bins [(compute id, group, axis, nbins, bound or None)])
CASES = {
    "triclinic-periodic": (
        "p p p", "prism 0 8 0 10 0 6 1.5 0 0",
        [("py", "all", "y", 10, None), ("pz", "all", "z", 7, None),
         ("pb", "all", "y", 8, (2.0, 7.0)), ("pm", "mobile", "y", 5, None)]),
    "walls-y": (
        "p f p", "block 0 8 -1 9 0 6",
        [("py", "all", "y", 10, None), ("pb", "all", "y", 6, (1.0, 8.0)),
         ("px", "all", "x", 4, None), ("pm", "mobile", "y", 5, None)]),
}


def _lammps():
    try:
        from lammps import lammps
    except ImportError as exc:
        pytest.fail("the LAMMPS Python module is not importable (%s): put build/python on "
                    "PYTHONPATH" % exc, pytrace=False)
    return lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])


@pytest.fixture(scope="module")
def has_compute():
    lmp = _lammps()
    try:
        ok = lmp.has_style("compute", STYLE)
    finally:
        lmp.close()
    if not ok:
        pytest.fail("compute %s is missing from this LAMMPS build (the LAMMPS Python module in "
                    "build/python): build the package with compute lubrough/phi to run the "
                    "comparison of lubrough.dumps with it" % STYLE, pytrace=False)
    return True


def _run(case, tmp_path):
    from lammps.constants import LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY
    boundary, region, bins = CASES[case]
    dump = tmp_path / ("%s.lammpstrj" % case)
    lmp = _lammps()
    try:
        cmds = ["units lj", "atom_style sphere", "boundary %s" % boundary,
                "region box %s" % region, "create_box 2 box",
                "create_atoms 1 random 40 4321 NULL",
                "create_atoms 2 random 10 1234 NULL",
                # spheres straddling the y boundaries / touching the walls
                "create_atoms 2 single 4.0 $(ylo+0.2) 3.0",
                "create_atoms 1 single 2.0 $(yhi-0.35) 1.0",
                "variable d atom 2.0*(1.0+0.1*normal(0.0,1.0,77))",
                "set group all diameter v_d",
                "group mobile type 1"]
        for cid, group, axis, nbins, bound in bins:
            extra = "" if bound is None else " bound %r %r" % bound
            cmds.append("compute %s %s %s %s %d%s" % (cid, group, STYLE, axis, nbins, extra))
        cmds += ["dump d all custom 1 %s id type radius x y z" % dump,
                 "dump_modify d format float %.17g", "run 0"]
        for c in cmds:
            lmp.command(c)
        out = {cid: np.array(lmp.numpy.extract_compute(cid, LMP_STYLE_GLOBAL, LMP_TYPE_ARRAY),
                             copy=True)
               for cid, *_ in bins}
    finally:
        lmp.close()
    return dump, bins, out


@pytest.mark.parametrize("case", sorted(CASES))
def test_exact_profile_matches_compute(has_compute, case, tmp_path):
    dump, bins, computed = _run(case, tmp_path)
    frame = dumps.read_dump(dump, engine="text")[0]
    assert frame.n_atoms == 52
    for cid, group, axis, nbins, bound in bins:
        arr = computed[cid]
        assert arr.shape == (nbins, 4), "%s: compute array shape %s" % (cid, arr.shape)
        lo, hi = bound if bound is not None else (None, None)
        types = [1] if group == "mobile" else None
        y, phi = dumps.phi_profile_from_dump(dump, axis, nbins, lo, hi, types=types, engine="text")
        np.testing.assert_allclose(arr[:, 0], y, rtol=0, atol=1e-12,
                                   err_msg="%s %s: slab centres" % (case, cid))
        np.testing.assert_allclose(arr[:, 1], phi, rtol=1e-10, atol=1e-13,
                                   err_msg="%s %s: exact phi" % (case, cid))
        # MDAnalysis positions are float32: agreement to ~1e-5
        _, phi_md = dumps.phi_profile_from_dump(dump, axis, nbins, lo, hi, types=types)
        np.testing.assert_allclose(arr[:, 1], phi_md, rtol=0, atol=2e-5,
                                   err_msg="%s %s: exact phi (MDAnalysis engine)" % (case, cid))


@pytest.mark.parametrize("case", sorted(CASES))
def test_centre_binning_matches_compute(has_compute, case, tmp_path):
    dump, bins, computed = _run(case, tmp_path)
    frame = dumps.read_dump(dump, engine="text")[0]
    for cid, group, axis, nbins, bound in bins:
        arr = computed[cid]
        lo, hi = bound if bound is not None else (None, None)
        types = [1] if group == "mobile" else None
        _, phic = dumps.phi_profile_from_dump(dump, axis, nbins, lo, hi, method="centre",
                                              types=types, engine="text")
        np.testing.assert_allclose(arr[:, 3], phic, rtol=1e-10, atol=1e-13,
                                   err_msg="%s %s: centre-binning phi" % (case, cid))
        # centre counts: the centre-binned volume over the full sphere volume, per slab
        d = dumps.AXES[axis]
        m = np.ones(frame.n_atoms, bool) if types is None else np.isin(frame.types, types)
        blo, bhi = frame.box.lo[d], frame.box.hi[d]
        a = blo if lo is None else lo
        b = bhi if hi is None else hi
        c = frame.positions[m, d]
        if frame.box.periodic[d]:
            c = blo + np.mod(c - blo, bhi - blo)
        counts, _ = np.histogram(c, bins=np.linspace(a, b, nbins + 1))
        np.testing.assert_array_equal(arr[:, 2], counts, err_msg="%s %s: counts" % (case, cid))


@pytest.mark.parametrize("case", sorted(CASES))
def test_periodic_profile_integrates_to_the_sphere_volume(has_compute, case, tmp_path):
    dump, bins, computed = _run(case, tmp_path)
    frame = dumps.read_dump(dump, engine="text")[0]
    total = np.sum(4.0 / 3.0 * np.pi * frame.radii ** 3) / frame.box.volume
    for cid, group, axis, nbins, bound in bins:
        d = dumps.AXES[axis]
        if group == "all" and bound is None and frame.box.periodic[d]:
            assert np.mean(computed[cid][:, 1]) == pytest.approx(total, rel=1e-12), cid
