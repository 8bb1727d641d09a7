"""The comparison of a resuspension profile with the suspension balance's prediction from the
paper's fits (lubrough.campaigns.predicted): a profile that is the prediction compares as equal,
one whose particles sit higher (a stretched copy) shows its mean height, which for a profile
stretched by s from the floor is s times the original's."""

import numpy as np
import pytest

from lubrough import correlations as corr
from lubrough import plots, sbm
from lubrough.campaigns import predicted


def _predicted(Sh, vol, comp):
    law = (lambda p: corr.chevremont_eta22(p, phim=0.58)) if comp == 2 else (
        lambda p: corr.chevremont_eta33(p, phim=0.58))
    return sbm.predict_profile(law, Sh, vol, npoints=3000)


@pytest.mark.parametrize("comp", [2, 3])
def test_a_profile_equal_to_the_prediction_compares_equal(comp):
    y, phi = _predicted(0.5, 6.0, comp)
    floor = 2.0
    # the run's profile sits on a floor whose top is at y = 2, sampled on a grid of its own
    yy = np.linspace(0.0, y[-1] + 10.0, 800)
    prof = plots.Profile(yy + floor, np.interp(yy, y, phi, right=0.0), 0.5, y_floor=floor)
    h, hp, yb, ybp, rms, lo, lop = predicted.compare(prof, comp)
    assert ybp / yb == pytest.approx(1.0, abs=2e-3)
    assert hp / h == pytest.approx(1.0, abs=5e-3)
    assert rms < 2e-3 and lo == pytest.approx(lop, abs=2e-3)


def test_a_stretched_profile_shows_its_mean_height():
    y, phi = _predicted(0.5, 6.0, 3)
    s = 1.2
    yy = np.linspace(0.0, s * y[-1] + 10.0, 1200)
    # stretched by s at a density lowered by s: the same particle volume, mean height s times
    prof = plots.Profile(yy, np.interp(yy / s, y, phi, right=0.0) / s, 0.5)
    _, _, yb, ybp, rms, _, _ = predicted.compare(prof, 3)
    assert yb / ybp == pytest.approx(s, rel=5e-3)
    assert rms > 0.03
    row = predicted.figure_row([("x", 3, ybp / yb)])
    assert row[1] == "disagree"
    assert predicted.figure_row([("x", 3, 1.05)])[1] == "agree"
