"""Tests of the reference pair law (tools/lubrough/law.py) against analytic results.

Sources: docs/model.md sections 2 (normal law) and 3 (tangential law);
docs/references.md 2.2, 2.3 (Yade's law), 4.1 (constant-force approach), 4.5
(one theta-step).  Convention used throughout: contact threshold ``hc`` given
directly (it stands for 2 eps a, model.md's default), mean radius ``a``.
"""

import math

import numpy as np
import pytest

from lubrough import law

NU1 = 1.5 * math.pi          # nu for eta = a = 1


# ---------------------------------------------------------------------------
# Coefficients
# ---------------------------------------------------------------------------

def test_normal_viscosity_value():
    assert law.normal_viscosity(1.0, 1.0) == pytest.approx(NU1, rel=1e-15)
    assert law.normal_viscosity(2.0, 3.0) == pytest.approx(1.5 * math.pi * 2 * 9, rel=1e-15)
    assert law.LawParams(eta=2.0, a=3.0).nu == pytest.approx(27 * math.pi, rel=1e-15)


def test_tangential_viscosity_table():
    """references.md 2.3 table: nu_t/(eta a) at u/a = 1e-1 ... 1e-4, and the
    small-gap limit pi [ln(a/u) + ln 2 - 1]."""
    table = {1e-1: 6.901, 1e-2: 13.603, 1e-3: 20.751, 1e-4: 27.973}
    for a in (1.0, 0.3):
        eta = 2.5
        for x, val in table.items():
            assert law.tangential_viscosity(eta, a, x * a) / (eta * a) == pytest.approx(val, abs=6e-4)
    for x in (1e-6, 1e-8):
        lim = math.pi * (math.log(1 / x) + math.log(2.0) - 1.0)
        assert law.tangential_viscosity(1.0, 1.0, x) == pytest.approx(lim, rel=1e-5)


# ---------------------------------------------------------------------------
# Constant-force approach (references.md 4.1)
# ---------------------------------------------------------------------------

F_LOAD, H0, KEPS_41, HC_41 = 1.0, 0.1, 1.0e3, 2.0e-3


def test_constant_force_analytic_reference_numbers():
    """The analytic helper reproduces the numbers quoted in references.md 4.1."""
    tc = law.constant_force_contact_time(F_LOAD, H0, NU1, HC_41)
    assert tc == pytest.approx(18.43497, rel=1e-6)
    u1 = law.constant_force_gap_analytic(tc + 1.0, F_LOAD, H0, NU1, KEPS_41, HC_41)
    assert float(u1) == pytest.approx(1.678976e-3, rel=1e-6)
    # continuity at t_c, and the limit u* = hc - F/keps
    eps = 1e-9
    below = law.constant_force_gap_analytic(tc - eps, F_LOAD, H0, NU1, KEPS_41, HC_41)
    above = law.constant_force_gap_analytic(tc + eps, F_LOAD, H0, NU1, KEPS_41, HC_41)
    assert float(below) == pytest.approx(HC_41, rel=1e-8)
    assert float(above) == pytest.approx(HC_41, rel=1e-8)
    far = law.constant_force_gap_analytic(tc + 500.0, F_LOAD, H0, NU1, KEPS_41, HC_41)
    assert float(far) == pytest.approx(HC_41 - F_LOAD / KEPS_41, rel=1e-10)


@pytest.mark.parametrize("theta", [0.5, 1.0])
@pytest.mark.parametrize("kn", [1.0e8, 1.0e4])
def test_constant_force_approach(theta, kn):
    """Gap under a constant force: h0 exp(-F t/nu), then the logistic contact
    law, within 0.5 % at every step (references.md 4.1; kn drops out)."""
    dt = 2.0e-3
    tc = law.constant_force_contact_time(F_LOAD, H0, NU1, HC_41)
    nsteps = int(math.ceil((tc + 3.0) / dt))
    t, u, un = law.approach_constant_force(F_LOAD, H0, NU1, kn, KEPS_41, HC_41,
                                           theta, dt, nsteps)
    # the series element carries exactly F at every step
    np.testing.assert_allclose(kn * (u[1:] - un[1:]), F_LOAD, rtol=1e-6)
    exact = law.constant_force_gap_analytic(t, F_LOAD, H0, NU1, KEPS_41, HC_41)
    rel = np.abs(u / exact - 1.0)
    before = t < tc
    assert before.sum() > 1000 and (~before).sum() > 1000
    assert rel[before].max() < 5e-3, f"approach phase: max rel. error {rel[before].max():.3g}"
    assert rel[~before].max() < 5e-3, f"contact phase: max rel. error {rel[~before].max():.3g}"
    # the quoted point u(t_c + 1) = 1.678976e-3
    i = int(np.argmin(np.abs(t - (tc + 1.0))))
    u_at = np.interp(tc + 1.0, t[i - 2:i + 3], u[i - 2:i + 3])
    assert u_at == pytest.approx(1.678976e-3, rel=5e-3)
    # the pair entered contact and settles towards u* = hc - F/keps
    assert u[-1] < HC_41
    assert u[-1] == pytest.approx(float(exact[-1]), rel=5e-3)


# ---------------------------------------------------------------------------
# One theta-step (references.md 4.5)
# ---------------------------------------------------------------------------

def _random_step_inputs(rng):
    u_p = 10 ** rng.uniform(-6, -1)
    k_eff = 10 ** rng.uniform(2, 8)
    un_eff = rng.uniform(-0.02, 0.1)
    dt = 10 ** rng.uniform(-6, 1)
    nu = NU1 * 10 ** rng.uniform(-1, 1)
    # previous rate of any sign and of the size the law produces
    q_p = k_eff * u_p * rng.uniform(-1, 1) * 10 ** rng.uniform(-3, 1)
    return u_p, q_p, k_eff, un_eff, nu, dt


@pytest.mark.parametrize("theta", [0.5, 0.55, 1.0])
def test_theta_step_matches_numpy_roots(theta):
    rng = np.random.default_rng(12345 + int(100 * theta))
    n_ok = n_fail = n_two = 0
    for _ in range(3000):
        u_p, q_p, k, une, nu, dt = _random_step_inputs(rng)
        # coefficients written out here from references.md 4.5
        w = nu / (dt * k)
        b = w / theta - une
        c = -((1 - theta) * q_p / k + w * u_p) / theta
        disc = b * b - 4 * c
        if abs(disc) < 1e-8 * b * b:
            continue  # (near) double root: existence is ill-conditioned
        roots = np.roots([1.0, b, c])
        pos = [r.real for r in roots if abs(r.imag) == 0.0 and r.real > 0]
        got = law.solve_theta_quadratic(u_p, q_p, k, une, nu, dt, theta)
        if not pos:
            assert got is None, (u_p, q_p, k, une, nu, dt, roots)
            n_fail += 1
            continue
        n_two += len(pos) == 2
        want = min(pos, key=lambda r: abs(r - u_p))
        assert got is not None
        scale = max(abs(r) for r in roots)
        assert abs(got - want) <= 1e-9 * scale, (got, want, roots)
        # it is the theta-method for nu du/dt = k u (une - u)
        lhs = nu * (got - u_p) / dt
        rhs = theta * k * got * (une - got) + (1 - theta) * q_p
        size = nu * (abs(got) + abs(u_p)) / dt + k * abs(got) * (abs(une) + abs(got)) + abs(q_p)
        assert abs(lhs - rhs) <= 1e-12 * size
        n_ok += 1
    assert n_ok > 1000
    if theta < 1.0:
        assert n_fail > 10 and n_two > 10, (n_fail, n_two)
    else:
        assert n_fail == 0  # backward Euler: c < 0, always exactly one positive root


def test_theta_step_equilibrium_is_fixed_point():
    for theta in (0.5, 0.55, 1.0):
        for une in (1e-4, 0.01, 0.3):
            got = law.solve_theta_quadratic(une, 0.0, 1e5, une, NU1, 0.1, theta)
            assert got == pytest.approx(une, rel=1e-13)


# ---------------------------------------------------------------------------
# Robustness: u > 0 for any dt and stiffness, gap collapse included
# ---------------------------------------------------------------------------

def test_gap_stays_positive_random_extreme():
    rng = np.random.default_rng(2024)
    hc = 2e-3
    n_collapse = n_sub = n_fallback = n_steps = 0
    for case in range(300):
        kn = 10 ** rng.uniform(3, 9)
        keps = kn * 10 ** rng.uniform(-1, 0.5)
        theta = float(rng.choice([0.5, 0.55, 0.75, 1.0]))
        dt = 10 ** rng.uniform(-6, 3)
        p = law.LawParams(kn=kn, keps=keps, hc=hc, theta=theta, dt=dt,
                          kt=0.5 * kn, mu=0.5)
        pair = law.PairLaw(p)
        pair.step(rng.uniform(hc, 0.2), rng.uniform(-1, 1), (0.0, 0.0))
        # a third of the cases: loaded far beyond the asperity capacity keps*hc
        collapse = case % 3 == 0
        for _ in range(8):
            if pair.u < 1e-150:   # beyond here the exact gap underflows anyway
                break
            if collapse:
                un = -hc * 10 ** rng.uniform(-1, 0.7) * max(1.0, keps / kn)
            else:
                un = rng.uniform(-0.01, 0.2)
            r = pair.step(un, 0.0, rng.normal(size=2))
            n_steps += 1
            assert r.u > 0.0 and math.isfinite(r.u), (case, p, un, r)
            for x in (r.q, r.F_lub, r.F_con, *r.Ftc, *r.Ftl):
                assert math.isfinite(x), (case, p, un, r)
            assert 1 <= r.nsub <= 2 ** law.MAX_SUBSTEP_DEPTH
            assert 0 <= r.fallback <= r.nsub
            n_sub += r.nsub > 1
            n_fallback += r.fallback > 0
        if collapse and pair.u < 1e-3 * hc:
            n_collapse += 1
    assert n_steps > 1500
    assert n_collapse > 30 and n_sub > 30 and n_fallback > 10, (n_collapse, n_sub, n_fallback)


# ---------------------------------------------------------------------------
# Normal force split
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("theta", [0.5, 0.55, 1.0])
def test_normal_split_sums_to_spring_force(theta):
    """F_lub + F_con = kn (u - un) (model.md 2: kn u_e = F_l + F_c) whenever
    the kept solve's status is the status of the new gap, which is always
    the case for backward Euler."""
    rng = np.random.default_rng(7 + int(100 * theta))
    hc = 2e-3
    n_checked = n_contact = 0
    for case in range(200):
        kn = 10 ** rng.uniform(3, 7)
        p = law.LawParams(kn=kn, keps=kn * 10 ** rng.uniform(-1, 1), hc=hc,
                          theta=theta, dt=10 ** rng.uniform(-5, -1), kt=kn,
                          contact=bool(case % 4))
        pair = law.PairLaw(p)
        r = pair.step(rng.uniform(hc, 0.05), rng.uniform(-0.1, 0.1), (0.0, 0.0))
        assert r.F_lub == 0.0 and r.F_con == 0.0   # first step: no normal force
        for _ in range(20):
            un = rng.uniform(-hc, 4 * hc)
            r = pair.step(un, 0.0, (0.0, 0.0))
            consistent = r.contact_used == (p.contact and r.u < hc)
            if theta == 1.0:
                assert consistent
            if not consistent:
                continue
            spring = kn * (r.u - un)
            scale = max(abs(r.F_lub), abs(r.F_con), kn * abs(r.u), kn * abs(un))
            assert abs(r.F_lub + r.F_con - spring) <= 1e-12 * scale
            if not p.contact:
                assert r.F_con == 0.0
            n_checked += 1
            n_contact += r.F_con > 0
    assert n_checked > 3000 and n_contact > 200


def test_first_step_of_new_pair():
    p = law.LawParams(theta=0.55, dt=1e-3, kt=1e3)
    pair = law.PairLaw(p)
    r = pair.step(0.03, -0.2, (0.1, 0.0))
    assert r.u == 0.03 and r.q == pytest.approx(p.nu * -0.2, rel=1e-15)
    assert (r.F_lub, r.F_con, r.nsub, r.fallback) == (0.0, 0.0, 1, 0)
    # tangential update from F_p = 0, out of contact
    nut = law.tangential_viscosity(p.eta, p.a, 0.03)
    want = -p.kt * 0.1 * p.dt * nut / (nut + p.kt * p.dt)
    assert r.Ftl[0] == pytest.approx(want, rel=1e-14) and r.Ftl[1] == 0.0
    assert np.all(r.Ftc == 0.0)


# ---------------------------------------------------------------------------
# Sub-stepping and backward-Euler fallback
# ---------------------------------------------------------------------------

def _large_dt_run(theta=0.5, dt=1.0, kn=1e5):
    p = law.LawParams(kn=kn, keps=kn, theta=theta, dt=dt, kt=0.5 * kn)
    un = np.concatenate([np.linspace(0.2, 0.0, 6), np.full(6, 0.0),
                         np.linspace(0.0, 0.2, 6), np.linspace(0.2, -0.002, 3),
                         np.full(6, -0.002)])
    steps = np.column_stack([un, np.gradient(un, dt), np.full(len(un), 0.1),
                             np.zeros(len(un))])
    return p, steps


def test_substepping_rule():
    p, steps = _large_dt_run()
    out, res = law.run_sequence(p, steps, return_results=True)
    assert out[:, 8].max() > 1 and out[:, 9].sum() >= 1
    pair_u, pair_q = None, None
    for k, r in enumerate(res):
        if k > 0:
            whole = law.elementary_normal_step(pair_u, pair_q, steps[k, 0], p.dt,
                                               p.theta, p.nu, p.kn, p.keps, p.hc)
            if r.nsub == 1 and r.fallback == 0:
                assert whole is not None and whole[0] == r.u
            else:
                assert whole is None          # sub-stepping only after a failure
            if r.nsub == 2 and r.fallback == 0:
                h = 0.5 * p.dt
                a = law.elementary_normal_step(pair_u, pair_q, steps[k, 0], h,
                                               p.theta, p.nu, p.kn, p.keps, p.hc)
                b = law.elementary_normal_step(a[0], a[1], steps[k, 0], h,
                                               p.theta, p.nu, p.kn, p.keps, p.hc)
                assert (b[0], b[1]) == (r.u, r.q)
        pair_u, pair_q = r.u, r.q
    # backward Euler never sub-steps
    out1 = law.run_sequence(p.replace(theta=1.0), steps)
    assert np.all(out1[:, 8] == 1) and np.all(out1[:, 9] == 0)


def test_fallback_at_max_depth():
    """A state whose theta-step fails at every level ends in 16 backward-Euler
    solves of dt/16 (2**4 sub-steps, all fallbacks)."""
    nu, kn, keps, hc, theta, dt = NU1, 1e9, 1e9, 2e-3, 0.5, 1e3
    u_p = 1e-3
    q_p = kn * u_p * (-0.01 - u_p)        # fast collapse under a deep overlap
    r = law.normal_step(u_p, q_p, -0.01, dt, theta, nu, kn, keps, hc)
    assert (r.nsub, r.fallback) == (16, 16)
    assert 0.0 < r.u < u_p


# ---------------------------------------------------------------------------
# Tangential law
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("fric", [True, False])
def test_sliding_steady_state_out_of_contact(fric):
    """Imposed sliding at constant gap: the Maxwell element (kt in series with
    nu_t) reaches F_t = -nu_t(u) v_t (model.md 3)."""
    un, vt = 0.05, np.array([0.3, -0.2])
    p = law.LawParams(kt=1e3, dt=1e-3, fric=fric)
    pair = law.PairLaw(p)
    for _ in range(3000):
        r = pair.step(un, 0.0, vt)
    assert r.u == pytest.approx(un, rel=1e-12)
    want = -law.tangential_viscosity(p.eta, p.a, r.u) * vt
    np.testing.assert_allclose(r.Ftl, want, rtol=1e-6)
    assert np.all(r.Ftc == 0.0) and r.branch == "free"
    # tangential lubrication off: no force at all out of contact
    pair0 = law.PairLaw(p.replace(lubt=False))
    for _ in range(10):
        r0 = pair0.step(un, 0.0, vt)
    assert np.all(r0.Ftl == 0.0) and np.all(r0.Ftc == 0.0)


def _sliding_contact_run(p, nsteps=3000, vamp=0.02, period=0.5):
    """Approach, then held in contact (u -> hc/2) and slid back and forth."""
    pair = law.PairLaw(p)
    res = [pair.step(0.01, 0.0, (0.0, 0.0))]
    w = 2 * math.pi / period
    for k in range(1, nsteps):
        t = k * p.dt
        un = 0.01 if t < 0.5 else 0.0
        vt = (vamp * math.sin(w * t), 0.2 * vamp * math.sin(w * t + 0.2))
        res.append(pair.step(un, 0.0, vt))
    return res


@pytest.mark.parametrize("lubt", [True, False])
def test_coulomb_cap_in_sliding_contact(lubt):
    p = law.LawParams(kn=1e4, keps=1e4, kt=5e3, mu=0.5, dt=1e-3, theta=0.55, lubt=lubt)
    res = _sliding_contact_run(p)
    n_slip = n_stick = n_transitions = 0
    prev = None
    for r in res:
        if r.branch == "slip":
            cap = p.mu * r.F_con
            assert cap > 0
            assert abs(math.hypot(*r.Ftc) - cap) <= 1e-14 * cap
            if not lubt:
                assert np.all(r.Ftl == 0.0)
            n_slip += 1
            if prev == "stick":
                n_transitions += 1
        elif r.branch == "stick":
            assert np.all(r.Ftl == 0.0)
            assert math.hypot(*r.Ftc) <= p.mu * r.F_con * (1 + 1e-15)
            n_stick += 1
        prev = r.branch
    assert n_slip > 100 and n_stick > 100 and n_transitions >= 5


def test_stick_is_pure_spring_and_slip_steady_state():
    p = law.LawParams(kn=1e4, keps=1e4, kt=5e3, mu=0.5, dt=1e-3, theta=1.0)
    pair = law.PairLaw(p)
    pair.step(0.01, 0.0, (0.0, 0.0))
    for _ in range(3000):                      # settle in contact at rest
        r = pair.step(0.0, 0.0, (0.0, 0.0))
    assert r.u < p.hc and r.F_con > 0
    F_p = r.Ftc + r.Ftl
    r = pair.step(0.0, 0.0, (1e-3, 0.0))        # small move: stick
    assert r.branch == "stick"
    np.testing.assert_array_equal(r.Ftc, F_p - p.kt * np.array([1e-3, 0.0]) * p.dt)
    v = np.array([0.2, 0.1])                   # steady sliding in contact
    for _ in range(2000):
        r = pair.step(0.0, 0.0, v)
    assert r.branch == "slip"
    nut = law.tangential_viscosity(p.eta, p.a, r.u)
    np.testing.assert_allclose(r.Ftl, -nut * v, rtol=1e-6)
    np.testing.assert_allclose(r.Ftc, -p.mu * r.F_con * v / np.linalg.norm(v), rtol=1e-12)


# ---------------------------------------------------------------------------
# Dissipation
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("theta", [0.5, 0.55, 1.0])
def test_dissipation(theta):
    """Out of contact: F_lub du/dt = -q^2/(nu u) <= 0 at every step (du/dt =
    q/nu), and over closed loops of u_n the work of the imposed motion,
    W = -sum F_n du_n, equals the change of spring energy plus the dashpot
    dissipation D = int q^2/(nu u) dt >= 0."""
    rng = np.random.default_rng(99 + int(100 * theta))
    for case in range(6):
        kn = 10 ** rng.uniform(3, 5)
        period = 10 ** rng.uniform(-0.5, 0.5)
        nper, nstep = 3, 3000
        dt = period / nstep
        p = law.LawParams(kn=kn, theta=theta, dt=dt, contact=False)
        A, B, phi = rng.uniform(0.01, 0.03), rng.uniform(0, 0.01), rng.uniform(0, 2 * math.pi)
        w = 2 * math.pi / period
        t = np.arange(nper * nstep + 1) * dt
        un = 0.05 + A * np.sin(w * t) + B * np.sin(2 * w * t + phi)
        undot = A * w * np.cos(w * t) + 2 * B * w * np.cos(2 * w * t + phi)
        out = law.run_sequence(p, np.column_stack([un, undot, 0 * t, 0 * t]))
        u, q, flub = out[:, 0], out[:, 1], out[:, 2]
        assert np.all(flub[1:] * q[1:] / p.nu <= 0.0)
        assert np.all(u > 0)
        # last period: trapezoidal energy budget
        s = slice(-nstep - 1, None)
        F = kn * (u[s] - un[s])
        W = -np.sum(0.5 * (F[1:] + F[:-1]) * np.diff(un[s]))
        dis = q[s] ** 2 / (p.nu * u[s])
        D = np.sum(0.5 * (dis[1:] + dis[:-1])) * dt
        dE = 0.5 * kn * ((u[s][-1] - un[s][-1]) ** 2 - (u[s][0] - un[s][0]) ** 2)
        assert D > 0 and W > 0
        assert abs(W - dE - D) <= 1e-3 * D, (W, dE, D)
