"""Tests of tools/lubrough/correlations.py against shared/docs/references.md (§1, §2.5, §3, §6.1)."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

_TOOLS = str(Path(__file__).resolve().parents[2] / "tools")
if _TOOLS not in sys.path:
    sys.path.insert(0, _TOOLS)

from lubrough import correlations as c  # noqa: E402

# references.md §1.5: phi, Boyer eta_s, Boyer eta_n, KD(0.585), MP(0.585), Eilers(0.585),
# M&B eta_s(0.68), M&B eta_n(0.68), Zarraga eta_s(0.62) [R]
TABLE_1_5 = np.array([
    [0.10, 1.3313, 0.0425, 1.3154, 1.4549, 1.3243, 1.2961, 0.0223, 1.3413],
    [0.20, 1.9485, 0.2699, 1.8439, 2.3088, 1.9040, 1.7257, 0.1302, 2.0145],
    [0.30, 3.3128, 1.1080, 2.8626, 4.2133, 3.1320, 2.4044, 0.4675, 3.6045],
    [0.40, 7.3940, 4.6749, 5.3855, 9.9993, 6.6620, 3.6327, 1.5306, 8.7782],
    [0.45, 13.4306, 11.1111, 8.5379, 18.7778, 11.8164, 4.7089, 2.8710, 16.9245],
    [0.50, 31.8850, 34.6021, 16.7954, 47.3668, 28.1056, 6.4938, 5.7870, 42.8062],
    [0.55, 144.9934, 246.9388, 61.4845, 279.3673, 156.0269, 9.9822, 13.4246, 191.8421],
])

TABLE_COLUMNS = [
    ("boyer_eta_s", lambda p: c.boyer_eta_s(p)),
    ("boyer_eta_n", lambda p: c.boyer_eta_n(p)),
    ("krieger_dougherty", lambda p: c.krieger_dougherty(p, phim=0.585)),
    ("maron_pierce", lambda p: c.maron_pierce(p, phim=0.585)),
    ("eilers", lambda p: c.eilers(p, phim=0.585)),
    ("morris_boulay_eta_s", lambda p: c.morris_boulay_eta_s(p, phim=0.68)),
    ("morris_boulay_eta_n", lambda p: c.morris_boulay_eta_n(p, phim=0.68)),
    ("zarraga_eta_s", lambda p: c.zarraga_eta_s(p, phim=0.62)),
]

# Table entries have 4 decimals: a correct implementation is within half a unit of the last digit.
HALF_ULP_4DEC = 5.0001e-5


@pytest.mark.parametrize("col", range(len(TABLE_COLUMNS)), ids=[n for n, _ in TABLE_COLUMNS])
def test_reference_table_1_5(col):
    _, func = TABLE_COLUMNS[col]
    phi = TABLE_1_5[:, 0]
    np.testing.assert_allclose(func(phi), TABLE_1_5[:, col + 1], rtol=0, atol=HALF_ULP_4DEC)


def test_default_phim_values():
    assert c.BOYER_PHIM == 0.585
    assert (c.BOYER_MU1, c.BOYER_MU2, c.BOYER_J0) == (0.32, 0.7, 0.005)
    assert c.ZARRAGA_PHIM == 0.62
    assert c.MORRIS_BOULAY_PHIM == 0.68
    assert c.CHEVREMONT_PHIM == 0.58
    assert c.CHEVREMONT_PHI_RCP == 0.64
    # defaults of the functions are the documented ones
    assert c.boyer_eta_n(0.3) == pytest.approx((0.3 / (0.585 - 0.3)) ** 2, rel=1e-14)
    assert c.zarraga_eta_s(0.3) == pytest.approx(math.exp(-2.34 * 0.3) * (1 - 0.3 / 0.62) ** -3,
                                                 rel=1e-14)
    assert c.morris_boulay_eta_n(0.3) == pytest.approx(0.75 * (0.3 / (0.68 - 0.3)) ** 2, rel=1e-14)


def test_boyer_identities():
    """references.md §1.1 [D]: mu(J)/J == eta_s(phi(J)) and 1/J == eta_n(phi(J))."""
    J = np.logspace(-4, 0, 41)
    phi = c.boyer_phi(J)
    np.testing.assert_allclose(c.boyer_mu(J) / J, c.boyer_eta_s(phi), rtol=1e-12, atol=0)
    np.testing.assert_allclose(1.0 / J, c.boyer_eta_n(phi), rtol=1e-12, atol=0)
    np.testing.assert_allclose(c.boyer_J(phi), J, rtol=1e-12, atol=0)


def test_boyer_section_6_1_numbers():
    J = np.array([1e-4, 1e-3, 1e-2, 0.1, 1.0])
    expected = np.array([3421.7598, 430.5816, 72.9583, 12.4439, 3.16061])
    tol = np.array([5e-5, 5e-5, 5e-5, 5e-5, 5e-6]) * 1.0001
    got = c.boyer_mu(J) / J
    assert np.all(np.abs(got - expected) <= tol), got
    assert np.all(np.abs(c.boyer_eta_s(c.boyer_phi(J)) - expected) <= tol)


def test_boyer_limits_and_pitfall():
    # mu_c goes from mu2 (dilute) to mu1 (jamming)
    assert c.boyer_mu_c(1e-9) == pytest.approx(0.7, abs=1e-12)
    assert c.boyer_mu_c(0.585 * (1 - 1e-9)) == pytest.approx(0.32, abs=1e-9)
    # Einstein-like term is 2.5 phi/(1 - phi/phim), not 2.5 phi (1 - phi/phim) (§5 pitfall 3)
    phi = 0.4
    typo = 1 + 2.5 * phi * (1 - phi / 0.585) + c.boyer_mu_c(phi) * c.boyer_eta_n(phi)
    assert abs(c.boyer_eta_s(phi) - typo) > 1.0
    # divergence
    assert np.isinf(c.boyer_eta_s(0.585)) and np.isinf(c.boyer_eta_n(0.6))
    assert np.isinf(c.krieger_dougherty(0.7)) and np.isinf(c.maron_pierce(0.585))
    assert np.isinf(c.eilers(0.6)) and np.isinf(c.zarraga_eta_s(0.62))
    assert np.isinf(c.morris_boulay_eta_s(0.68)) and np.isinf(c.morris_boulay_eta_n(0.7))


def test_phim_keyword_is_used():
    phi = np.array([0.2, 0.4])
    np.testing.assert_allclose(c.boyer_eta_n(phi, phim=0.62), (phi / (0.62 - phi)) ** 2, rtol=1e-14)
    np.testing.assert_allclose(c.maron_pierce(phi, phim=0.64), (1 - phi / 0.64) ** -2, rtol=1e-14)
    np.testing.assert_allclose(c.krieger_dougherty(phi, phim=0.64), (1 - phi / 0.64) ** -1.6,
                               rtol=1e-14)


def test_array_and_scalar_io():
    out = c.boyer_eta_s(np.array([[0.1, 0.2], [0.3, 0.4]]))
    assert out.shape == (2, 2)
    for f in (c.boyer_eta_s, c.boyer_eta_n, c.zarraga_eta_s, c.chevremont_eta22,
              c.chevremont_eta33, c.chevremont_lambda3, c.krieger_dougherty):
        assert np.ndim(f(0.3)) == 0


def test_zarraga_quoted_normal_viscosities():
    phi, pm = 0.4, 0.62
    base = ((phi / pm) / (1 - phi / pm)) ** 3
    for comp, lam in ((1, 1.5), (2, 1.36), (3, 0.62)):
        assert c.zarraga_normal_viscosity(phi, comp) == pytest.approx(lam * base, rel=1e-13)
    with pytest.raises(ValueError):
        c.zarraga_normal_viscosity(phi, 4)


def test_morris_boulay_normal_viscosities():
    phi, pm = 0.5, 0.68
    base = (phi / (pm - phi)) ** 2
    for comp, q in ((1, 1.0), (2, 0.8), (3, 0.5)):
        assert c.morris_boulay_normal_viscosity(phi, comp) == pytest.approx(0.75 * q * base, rel=1e-13)
    assert c.morris_boulay_normal_viscosity(phi, 3, Q=(1.0, 1.0, 0.4)) == pytest.approx(0.3 * base)
    # the 2021 paper's quoted prefactor 0.38 ~ Kn*Q3 = 0.375 (§1.3 [D])
    assert c.morris_boulay_quoted_eta33(phi) == pytest.approx(0.38 * base, rel=1e-13)
    assert c.morris_boulay_quoted_eta33(phi) == pytest.approx(
        c.morris_boulay_normal_viscosity(phi, 3), rel=0.015)


def test_boyer_quoted_form():
    phi = np.array([0.2, 0.4, 0.55])
    np.testing.assert_allclose(c.boyer_quoted_normal_viscosity(phi, 2), c.boyer_eta_n(phi), rtol=1e-14)
    np.testing.assert_allclose(c.boyer_quoted_normal_viscosity(phi, 3), 0.6 * c.boyer_eta_n(phi),
                               rtol=1e-14)
    with pytest.raises(ValueError):
        c.boyer_quoted_normal_viscosity(phi, 1)
    np.testing.assert_allclose(c.quoted_normal_viscosity(phi, 0.6, 2, 0.585),
                               c.boyer_quoted_normal_viscosity(phi, 3), rtol=1e-14)


def test_chevremont_lambda3_fit():
    phi = np.array([0.2, 0.3, 0.45, 0.58, 0.64])
    np.testing.assert_allclose(c.chevremont_lambda3(phi), 2.1 * (phi - 0.64) + 1.0, rtol=0, atol=1e-15)
    assert c.chevremont_lambda3(0.64) == pytest.approx(1.0, abs=1e-15)
    # zero at and below the cut-off
    low = np.array([0.0, 0.05, 0.1, 0.16, 0.1638])
    assert np.all(c.chevremont_lambda3(low) == 0.0)
    # continuity at 0.1638: the linear branch is ~0 there (-2e-5 exactly)
    right = c.chevremont_lambda3(0.1638 + 1e-12)
    assert abs(right) < 1e-4
    assert abs(right - c.chevremont_lambda3(0.1638)) < 1e-4
    assert c.chevremont_lambda3(0.1639) == pytest.approx(2.1 * (0.1639 - 0.64) + 1.0, abs=1e-15)
    assert c.chevremont_lambda3(0.17) > 0.0
    # lambda3 < 1 below rcp: eta33 < eta22 (2021 paper: eta22 > eta33)
    assert np.all(c.chevremont_lambda3(np.linspace(0.2, 0.63, 20)) < 1.0)


def test_chevremont_eta22_hand_values():
    # phi = 0.4, phim = 0.58 (default): r = phim/phi - 1 = 0.45
    r = 0.58 / 0.4 - 1.0
    hand = math.exp(-3 * r) / (1 - 0.4 / 0.58) ** 2 + 30 * math.exp(-6 * r)
    assert c.chevremont_eta22(0.4) == pytest.approx(hand, rel=1e-13)
    assert c.chevremont_eta22(0.4) == pytest.approx(4.707783, rel=2e-7)  # value of `hand`
    # phim keyword: phi = 0.3, phim = 0.62
    r = 0.62 / 0.3 - 1.0
    hand = math.exp(-3 * r) / (1 - 0.3 / 0.62) ** 2 + 30 * math.exp(-6 * r)
    assert c.chevremont_eta22(0.3, phim=0.62) == pytest.approx(hand, rel=1e-13)


def test_chevremont_eta22_shape():
    phi = np.linspace(0.05, 0.579, 200)
    eta = c.chevremont_eta22(phi)
    assert np.all(np.diff(eta) > 0)
    # -2 divergence at phim (2021 paper)
    x = 1 - 0.5799 / 0.58
    assert c.chevremont_eta22(0.5799) * x ** 2 == pytest.approx(1.0, abs=1e-3)
    assert c.chevremont_eta22(0.0) == 0.0
    assert np.isinf(c.chevremont_eta22(0.58))
    # much smaller than Boyer in the semi-dilute range (the paper's main finding)
    assert c.chevremont_eta22(0.25, phim=0.585) < 0.2 * c.boyer_eta_n(0.25)


def test_chevremont_eta33_is_lambda3_eta22():
    phi = np.linspace(0.0, 0.575, 300)
    np.testing.assert_allclose(c.chevremont_eta33(phi), c.chevremont_lambda3(phi) * c.chevremont_eta22(phi),
                               rtol=1e-14, atol=0)
    assert np.all(c.chevremont_eta33(phi[phi <= 0.1638]) == 0.0)
    phi = 0.45
    assert c.chevremont_eta33(phi, phim=0.6) == pytest.approx(
        (2.1 * (phi - 0.64) + 1) * c.chevremont_eta22(phi, phim=0.6), rel=1e-14)


def test_chevremont2019_phim_has_only_the_papers_value():
    # the 2021 paper, section 2: "mu_m = 0.5, so that phi_m = 0.58"; the 2019 expression is [O]
    assert c.chevremont2019_phim(0.5) == 0.58
    with pytest.raises(ValueError, match="not available"):
        c.chevremont2019_phim(0.3)
