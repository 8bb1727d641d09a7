"""Tests of tools/lubrough/sbm.py against the closed-form SBM profile of references.md §4.4."""

import sys
from pathlib import Path

import numpy as np
import pytest

_TOOLS = str(Path(__file__).resolve().parents[2] / "tools")
if _TOOLS not in sys.path:
    sys.path.insert(0, _TOOLS)

from lubrough import correlations as c  # noqa: E402
from lubrough import sbm  # noqa: E402

PHIM = 0.585  # Boyer, and phi0 = phim (references.md §4.4)

# references.md §4.4 table (Boyer, K = lambda2 = 1, phi0 = phim = 0.585)
TABLE_4_4 = {  # A: (l/h0, h/h0, phi(z=0))
    0.01: (2.222e-3, 1.12327, 0.55104),
    0.1: (2.222e-2, 1.38980, 0.48958),
    1.0: (0.2222, 2.23267, 0.36193),
}


def boyer_closed_form(A, h0, phim=PHIM, phi0=PHIM, K=1.0, lam2=1.0):
    """Closed-form SBM profile of references.md §4.4, written independently of the library.

    Returns (phi(z) callable, zero above the top; top height h; length l = K lam2 (2A/9) h0).
    """
    ell = K * lam2 * (2.0 * A / 9.0) * h0
    h = phi0 * h0 / phim + 2.0 * np.sqrt(ell * phi0 * h0) / phim

    def phi(z):
        z = np.asarray(z, dtype=float)
        depth = np.clip(h - z, 0.0, None)
        return np.where(z < h, phim * (1.0 - (1.0 + phim * depth / ell) ** -0.5), 0.0)

    return phi, h, ell


def sampled_profile(A, a, h0, n=20001, clear=40):
    """Closed-form profile on n points from 0 to the top, plus `clear` samples of clear fluid above."""
    phi, h, _ = boyer_closed_form(A, h0)
    z = np.linspace(0.0, h, n)
    z = np.concatenate((z, h + a * 0.5 * np.arange(1, clear + 1)))
    return z, phi(z), h


# Length unit: a = 1 (heights in radii) and a = 0.02 (physical units), with h0 = 1000 a in both.
GEOMETRIES = [(1.0, 1000.0), (0.02, 20.0)]


@pytest.mark.parametrize("A", sorted(TABLE_4_4))
def test_closed_form_matches_reference_table(A):
    """Guards the test helper itself against the §4.4 table."""
    h0 = 1000.0
    phi, h, ell = boyer_closed_form(A, h0)
    l_ref, h_ref, phib_ref = TABLE_4_4[A]
    assert ell / h0 == pytest.approx(l_ref, rel=2e-4)
    assert h / h0 == pytest.approx(h_ref, abs=5.1e-6)
    assert phi(0.0) == pytest.approx(phib_ref, abs=5.1e-6)
    # particle volume = phi0 h0
    z = np.linspace(0.0, h, 200001)
    vol = np.sum(0.5 * (phi(z)[1:] + phi(z)[:-1]) * np.diff(z))
    assert vol == pytest.approx(PHIM * h0, rel=1e-6)


def test_dimensionless_numbers():
    # Yade Resuspension.py parameters (references.md §2.5 [D]): Sh = 0.2
    assert sbm.shields(10.0, 10.0, 1000.0, -50.0, 1e-2) == pytest.approx(0.2, rel=1e-14)
    assert sbm.acrivos(2.0, 0.5, 10.0) == pytest.approx(4.5 * 0.5 * 2.0 / 10.0, rel=1e-14)
    assert sbm.shields_from_acrivos(sbm.acrivos(3.0, 0.1, 7.0), 0.1, 7.0) == pytest.approx(3.0)
    # A = (9/2) eta gdot/(drho g h0)
    eta, gdot, drho, g, a, h0 = 2.0, 3.0, 50.0, 9.81, 1e-3, 0.05
    Sh = sbm.shields(eta, gdot, drho, g, a)
    assert sbm.acrivos(Sh, a, h0) == pytest.approx(4.5 * eta * gdot / (drho * g * h0), rel=1e-13)


@pytest.mark.parametrize("a,h0", GEOMETRIES)
@pytest.mark.parametrize("A", sorted(TABLE_4_4))
def test_eta_from_profile_recovers_boyer(A, a, h0):
    Sh = sbm.shields_from_acrivos(A, a, h0)
    z, phi, h = sampled_profile(A, a, h0)
    y_kept, phi_kept, eta = sbm.eta_from_profile(z, phi, Sh, a=a, drop_top=6.0, return_y=True)
    assert phi_kept.size > 0.9 * np.count_nonzero(phi)
    # the top 6a below the interface are dropped, not more
    top = sbm.interface_height(z, phi)
    assert y_kept.max() <= top - 6.0 * a
    assert y_kept.max() >= top - 6.0 * a - (z[1] - z[0]) * 1.0001
    rel = eta / c.boyer_eta_n(phi_kept) - 1.0
    assert np.max(np.abs(rel)) < 0.01
    # two-output form
    p2, e2 = sbm.eta_from_profile(z, phi, Sh, a=a)
    np.testing.assert_array_equal(p2, phi_kept)
    np.testing.assert_array_equal(e2, eta)


def test_eta_from_profile_unit_of_length_matters():
    """eta uses y/a: forgetting a (a = 1 for data in units of 0.02) must give a wrong eta."""
    A, a, h0 = 0.1, 0.02, 20.0
    Sh = sbm.shields_from_acrivos(A, a, h0)
    z, phi, _ = sampled_profile(A, a, h0)
    p, eta = sbm.eta_from_profile(z, phi, Sh, a=1.0, drop_top=0.0)
    m = p > 0.1
    assert np.min(np.abs(eta[m] / c.boyer_eta_n(p[m]) - 1.0)) > 0.5


@pytest.mark.parametrize("a,h0", GEOMETRIES)
@pytest.mark.parametrize("A", sorted(TABLE_4_4))
def test_height_ratio_matches_table(A, a, h0):
    z, phi, _ = sampled_profile(A, a, h0)
    h_ref = TABLE_4_4[A][1]
    assert sbm.height_ratio(z, phi, PHIM) == pytest.approx(h_ref, rel=0.01)
    assert sbm.height_ratio(z, phi, PHIM, h0=h0) == pytest.approx(h_ref, rel=0.01)
    # much better than 1 % on a clean profile
    assert sbm.height_ratio(z, phi, PHIM) == pytest.approx(h_ref, rel=1e-3)
    assert sbm.sediment_height(z, phi, PHIM) == pytest.approx(h0, rel=1e-5)


def test_height_ratio_with_floor_offset():
    A, a, h0 = 0.1, 1.0, 1000.0
    z, phi, _ = sampled_profile(A, a, h0)
    y_floor = 37.0
    r = sbm.height_ratio(z + y_floor, phi, PHIM, y_floor=y_floor)
    assert r == pytest.approx(TABLE_4_4[A][1], rel=1e-3)


def test_interface_height_definition():
    y = np.arange(0.0, 10.0, 1.0)
    phi = np.array([0.5, 0.5, 0.4, 0.2, 0.0, 0.0, 0.0, 0.02, 0.0, 0.0])   # a stray particle at y = 7
    # first drop to 0.1 above the maximum: between y = 3 (0.2) and y = 4 (0.0) -> 3.5
    assert sbm.interface_height(y, phi, phi_threshold=0.1) == pytest.approx(3.5)
    assert sbm.interface_height(y, phi, phi_threshold=0.01) == pytest.approx(3.95)
    # unsorted input gives the same answer
    order = np.random.default_rng(1).permutation(y.size)
    assert sbm.interface_height(y[order], phi[order], phi_threshold=0.1) == pytest.approx(3.5)
    # no crossing: the highest sample
    assert sbm.interface_height(y[:3], phi[:3], phi_threshold=0.1) == pytest.approx(2.0)


@pytest.mark.parametrize("A", sorted(TABLE_4_4))
def test_predict_profile_reproduces_closed_form(A):
    a, h0 = 1.0, 1000.0
    Sh = sbm.shields_from_acrivos(A, a, h0)
    phi_exact, h, _ = boyer_closed_form(A, h0)
    y, phi, info = sbm.predict_profile(c.boyer_eta_n, Sh, PHIM * h0, a=a, full_output=True)
    assert y[0] == 0.0 and np.all(np.diff(y) > 0)
    assert info["height"] / h0 == pytest.approx(TABLE_4_4[A][1], rel=0.01)
    assert info["phi_bottom"] == pytest.approx(TABLE_4_4[A][2], rel=0.01)
    assert info["volume"] == pytest.approx(PHIM * h0, rel=1e-6)
    ex = phi_exact(y)
    m = ex > 1e-3
    assert m.sum() > 0.99 * y.size
    assert np.max(np.abs(phi[m] / ex[m] - 1.0)) < 0.01
    # far tighter in practice
    assert np.max(np.abs(phi - ex)) < 1e-5


def test_predict_profile_physical_units():
    """Same profile in units where a = 0.02: y scales by a, phi unchanged."""
    A, a, h0 = 0.1, 0.02, 20.0
    Sh = sbm.shields_from_acrivos(A, a, h0)
    phi_exact, h, _ = boyer_closed_form(A, h0)
    y, phi = sbm.predict_profile(c.boyer_eta_n, Sh, PHIM * h0, a=a)
    assert y[-1] == pytest.approx(h, rel=1e-4)
    m = phi_exact(y) > 1e-3
    assert np.max(np.abs(phi[m] / phi_exact(y)[m] - 1.0)) < 0.01


def test_predict_then_analyse_chevremont_eta22():
    """Round trip with a law that has no closed form: predict_profile, then eta_from_profile."""
    a, Sh, vol = 1.0, 5.0, 0.58 * 300.0
    y, phi = sbm.predict_profile(c.chevremont_eta22, Sh, vol, a=a, npoints=8001)
    assert np.sum(0.5 * (phi[1:] + phi[:-1]) * np.diff(y)) == pytest.approx(vol, rel=1e-3)
    y = np.concatenate((y, y[-1] + 0.5 * np.arange(1, 21)))
    phi = np.concatenate((phi, np.zeros(20)))
    p, eta = sbm.eta_from_profile(y, phi, Sh, a=a)
    m = p > 0.2
    assert m.sum() > 100
    assert np.max(np.abs(eta[m] / c.chevremont_eta22(p[m]) - 1.0)) < 0.01
    # and it differs clearly from the Boyer law on the same profile
    assert np.max(np.abs(eta[m] / c.boyer_eta_n(p[m], phim=0.58) - 1.0)) > 0.2


def test_collapse_near_top():
    a, h0 = 1.0, 1000.0
    curves = []
    for A in (0.1, 1.0):
        Sh = sbm.shields_from_acrivos(A, a, h0)
        z, phi, _ = sampled_profile(A, a, h0)
        top = sbm.interface_height(z, phi)
        xi = sbm.collapse(z, Sh, a, y_ref=top)
        raw = (z - top) / a
        curves.append((xi, raw, phi))
    grid = np.linspace(-8.0, -0.05, 200)          # depth below the interface in units of a Sh
    f1 = np.interp(grid, curves[0][0], curves[0][2])
    f2 = np.interp(grid, curves[1][0], curves[1][2])
    assert np.max(np.abs(f1 - f2)) < 1e-3
    # without the a*Sh scaling the same profiles do not collapse
    raw_grid = np.linspace(-100.0, -1.0, 200)
    g1 = np.interp(raw_grid, curves[0][1], curves[0][2])
    g2 = np.interp(raw_grid, curves[1][1], curves[1][2])
    assert np.max(np.abs(g1 - g2)) > 0.05
    # default reference: plain y/(a Sh)
    np.testing.assert_allclose(sbm.collapse(np.array([0.0, 3.0]), 2.0, 0.5), [0.0, 3.0])


def _ar1(n, rho, rng):
    noise = rng.standard_normal(n)
    x = np.empty(n)
    x[0] = noise[0] / np.sqrt(1 - rho ** 2)
    for i in range(1, n):
        x[i] = rho * x[i - 1] + noise[i]
    return x


def test_block_average_correlated_noise():
    rng = np.random.default_rng(12345)
    rho, n = 0.9, 200000
    x = 3.0 + _ar1(n, rho, rng)
    mean, err = sbm.block_average(x, 20)
    naive = x.std(ddof=1) / np.sqrt(n)
    assert err > 2.0 * naive
    # theory for AR(1): inflation sqrt((1 + rho)/(1 - rho)) = 4.36
    assert 2.5 < err / naive < 7.0
    assert abs(mean - 3.0) < 5.0 * err


def test_block_average_white_noise_and_errors():
    rng = np.random.default_rng(7)
    x = rng.standard_normal(100003)
    mean, err = sbm.block_average(x, 50)
    naive = x.std(ddof=1) / np.sqrt(x.size)
    assert 0.6 < err / naive < 1.5
    # the oldest len mod nblocks samples are dropped
    assert mean == pytest.approx(x[3:].mean(), rel=1e-12)
    with pytest.raises(ValueError):
        sbm.block_average(x[:5], 10)
    with pytest.raises(ValueError):
        sbm.block_average(x, 1)


# ---------------------------------------------------------------------------------------------
# steady state of a profile (sbm.profile_steady)

def _windows(K, drift, seed, nbins=30, noise=0.01):
    """K windows of a tanh profile whose interface rises by ``drift`` bins per window."""
    rng = np.random.default_rng(seed)
    y = np.arange(nbins, dtype=float)
    return np.array([0.25 * (1 - np.tanh((y - 15.0 - drift * k) / 2.0)) + noise * rng.normal(size=nbins)
                     for k in range(K)])


def test_profile_steady_accepts_a_steady_profile_at_the_nominal_rate():
    # with p_min = 0.01 a steady profile is rejected in about 1 % of the trials
    rejected = sum(not sbm.profile_steady(_windows(10, 0.0, s))["steady"] for s in range(200))
    assert rejected <= 10


def test_profile_steady_rejects_a_rising_interface():
    res = sbm.profile_steady(_windows(10, 0.2, 3))
    assert not res["steady"] and res["p"] < 1e-4 and res["max_z"] > 3


def _correlated_windows(K, rho, seed, nbins=30, noise=0.01):
    """K windows of a steady tanh profile whose interface height wanders as an AR(1) process of
    lag-one correlation ``rho`` (a collective rise and fall, as a sedimented bed's), plus
    independent noise per bin. The windows' statistical inefficiency is (1 + rho) / (1 - rho)."""
    rng = np.random.default_rng(seed)
    y = np.arange(nbins, dtype=float)
    shift, out = rng.normal(), []
    for _ in range(K):
        out.append(0.25 * (1 - np.tanh((y - 15.0 - 0.5 * shift) / 2.0)) + noise * rng.normal(size=nbins))
        shift = rho * shift + np.sqrt(1.0 - rho * rho) * rng.normal()
    return np.array(out)


def test_profile_steady_counts_correlated_windows():
    # a steady profile whose windows are correlated (g = 2, as the resuspension runs' at N = 1000):
    # taken as independent, the test calls it developing far more often than its nominal 1 %;
    # with the windows' g (the exact AR(1) one) it is back near 1 %
    rho = 1.0 / 3.0
    g = (1 + rho) / (1 - rho)
    naive = sum(not sbm.profile_steady(_correlated_windows(16, rho, s))["steady"] for s in range(400))
    fixed = sum(not sbm.profile_steady(_correlated_windows(16, rho, s), g=g)["steady"] for s in range(400))
    assert naive > 30 and fixed <= 10
    # and a rising interface is still found with that g
    res = sbm.profile_steady(_windows(16, 0.2, 3), g=g)
    assert not res["steady"] and res["g"] == g


def test_profile_steady_rejects_a_bad_inefficiency():
    w = _windows(8, 0.0, 1)
    for bad in (0.5, float("nan"), 4.0):    # g < 1, not a number, not below the 4 windows per half
        with pytest.raises(ValueError):
            sbm.profile_steady(w, g=bad)


def test_profile_steady_needs_windows():
    with pytest.raises(ValueError):
        sbm.profile_steady(np.zeros((3, 10)))
    res = sbm.profile_steady(np.zeros((6, 10)))
    assert res["dof"] == 0 and not res["steady"]


# references.md §1.6: the Leighton & Acrivos model's prediction, tabulated there (A, h/h0, phi_b)
LA_TABLE = [(0.001, 1.033, 0.573), (0.003, 1.063, 0.564), (0.01, 1.116, 0.546), (0.03, 1.188, 0.522),
            (0.1, 1.301, 0.487), (0.3, 1.442, 0.449), (1.0, 1.656, 0.401), (3.0, 1.926, 0.354)]


@pytest.mark.parametrize("A,hh0,phib", LA_TABLE)
def test_leighton_acrivos_height_matches_reference_table(A, hh0, phib):
    h, pb = sbm.leighton_acrivos_height(A)
    assert abs(h - hh0) < 6e-4 and abs(pb - phib) < 6e-4


def test_leighton_acrivos_height_does_not_depend_on_the_packing_that_defines_h0():
    # one particle volume V per area and one Sh: h0 = V/phi0 and A = 4.5 a Sh/h0 change with the
    # packing phi0 chosen to define h0, the layer height h = (h/h0) h0 does not (the model holds
    # the volume phi0 h0 = V whatever phi0)
    V, Sh = 6.41, 0.02
    hs = []
    for phi0 in (0.45, 0.5, 0.58):
        h0 = V / phi0
        hs.append(sbm.leighton_acrivos_height(4.5 * Sh / h0, phi0=phi0)[0] * h0)
    assert hs == pytest.approx([hs[0]] * 3, rel=1e-7)
    # while the model at the packing 0.58 with h0 and A of the packing 0.5 holds 16 % more particles
    h0 = V / 0.5
    assert sbm.leighton_acrivos_height(4.5 * Sh / h0)[0] * h0 > 1.1 * hs[1]


def test_leighton_acrivos_profile_conserves_the_sediment():
    # the profile itself, integrated up from phi_b by the flux balance dphi/dy~ = -phi f/(A D^):
    # it must hold the initial sediment (phi0 h0) and end at h/h0
    A, phi0 = 0.2, 0.58
    h, pb = sbm.leighton_acrivos_height(A, phi0=phi0)

    def rhs(y, p):
        q = max(p[0], 1e-12)
        return [-q * sbm.leighton_acrivos_hindrance(q) / (A * sbm.leighton_acrivos_diffusivity(q))]

    stop = lambda y, p: p[0] - 1e-6
    stop.terminal = True
    from scipy.integrate import solve_ivp
    sol = solve_ivp(rhs, (0.0, 10.0), [pb], events=stop, rtol=1e-10, atol=1e-13, dense_output=True)
    top = sol.t_events[0][0]
    yy = np.linspace(0.0, top, 200001)
    volume = np.trapz(sol.sol(yy)[0], yy)
    assert abs(top - h) < 2e-3 * h
    assert abs(volume - phi0) < 2e-3 * phi0
    with pytest.raises(ValueError, match="A = 0"):
        sbm.leighton_acrivos_height(0.0)
    with pytest.raises(ValueError, match="phi0"):
        sbm.leighton_acrivos_height(0.1, phi0=0.7)
