"""The paper-scale shear section writes the means table of every size that has two phi or more,
so that the headline (which reads the size covering the most phi) never reads a table left by an
earlier run. Checked on the committed campaign tables against means computed here from the rows."""

import csv
import shutil
from pathlib import Path

import numpy as np

from lubrough.campaigns import paper_shear

REPO = Path(__file__).resolve().parents[2]
FIGS = REPO / "doc" / "validation"


def test_every_size_gets_this_runs_means(tmp_path):
    for rolling in ("yes", "no"):
        shutil.copy(FIGS / f"paper_shear_rolling_{rolling}.csv", tmp_path)
    rows = list(csv.DictReader(open(tmp_path / "paper_shear_rolling_no.csv")))
    sizes = {}
    for r in rows:
        sizes.setdefault(int(float(r["N"])), set()).add(round(float(r["phi"]), 4))
    multi = [N for N, phis in sizes.items() if len(phis) >= 2]
    assert len(multi) >= 2, sizes          # the case: two sizes with two phi or more
    # a stale table from an earlier campaign for each of them
    for N in multi:
        (tmp_path / f"paper_shear_rolling_no_N{N}_mean.csv").write_text(
            "phi,N,rolling,etar,eta22,eta33,etar_err,eta22_err,eta33_err,eta11\n"
            f"0.4,{N}.0,no,1.0,1.0,1.0,0.1,0.1,0.1,nan\n")
    paper_shear.shear_section(tmp_path)
    for N in multi:
        got = list(csv.DictReader(open(tmp_path / f"paper_shear_rolling_no_N{N}_mean.csv")))
        assert {round(float(g["phi"]), 4) for g in got} == sizes[N]
        for g in got:
            phi = round(float(g["phi"]), 4)
            runs = [float(r["etar"]) for r in rows
                    if int(float(r["N"])) == N and round(float(r["phi"]), 4) == phi]
            assert np.isclose(float(g["etar"]), np.mean(runs), rtol=1e-12), (N, phi)
