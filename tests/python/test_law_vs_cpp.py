"""Step-by-step comparison of the reference law (tools/lubrough/law.py) with
the C++ law, through the driver program named by ``$LUBROUGH_LAW_DRIVER``.

Protocol (see ``lubrough.law.format_driver_input``): stdin line 1 is
``eta= a= kn= keps= hc= theta= dt= kt= mu= contact= fric= lubt=``, then one
line ``un undot vtx vty`` per step (the first line is the first step of a new
pair); the driver prints ``u q F_lub F_con Ftc_x Ftc_y Ftl_x Ftl_y nsub
fallback`` per step.

Tolerance: every float column at 1e-10 relative, with an absolute floor of
1e-14 times the scale of the column group (u; q; normal forces F_lub and
F_con together; the four tangential force components together: a column
that is identically zero in exact arithmetic, e.g. the tangential
lubrication part in a slip step without tangential lubrication, is compared
on the scale of the forces it belongs to).  nsub and fallback exactly.

Scenarios start out of contact (first-step gap above hc), so that the first
step's rules (u = un, q = nu undot, zero normal force, F_p = 0) are never
combined with a contact.
"""

import math

import numpy as np
import pytest

from lubrough import law

RTOL = 1e-10
ATOL_FACTOR = 1e-14
GROUPS = {"u": [0], "q": [1], "normal force": [2, 3], "tangential force": [4, 5, 6, 7]}

HC = 2e-3
BASE = dict(eta=1.0, a=1.0, kn=1e4, keps=1e4, hc=HC, kt=5e3, mu=0.5)

THETAS = [0.5, 0.55, 1.0]
FLAGS = {                      # (contact, fric, lubt)
    "all": (True, True, True),
    "nofric": (True, False, True),
    "nolubt": (True, True, False),
    "nocontact": (False, True, True),     # contact off: friction impossible
    "contact_only": (True, False, False),
}


def _smooth_ramp(t, t0, t1, y0, y1):
    """C1 cosine ramp from y0 (t <= t0) to y1 (t >= t1), and its rate."""
    s = np.clip((t - t0) / (t1 - t0), 0.0, 1.0)
    y = y0 + (y1 - y0) * 0.5 * (1 - np.cos(np.pi * s))
    inside = (t > t0) & (t < t1)
    dy = np.where(inside, (y1 - y0) * 0.5 * np.pi / (t1 - t0) * np.sin(np.pi * s), 0.0)
    return y, dy


def scenario_approach_separation():
    """Approach from 0.05 a into contact (overlap un = -hc/4), hold, separate."""
    dt, n = 2e-3, 2000
    t = np.arange(n) * dt
    y1, d1 = _smooth_ramp(t, 0.1, 1.2, 0.05, -0.25 * HC)
    y2, d2 = _smooth_ramp(t, 2.5, 3.5, 0.0, 0.05 + 0.25 * HC)
    un, undot = y1 + y2, d1 + d2
    vt = np.column_stack([0.01 * np.sin(3 * t), 0.004 * np.cos(2 * t)])
    return dict(dt=dt), np.column_stack([un, undot, vt])


def scenario_oscillating_gap():
    """un = hc (1 + 1.5 sin): the pair enters and leaves contact every period."""
    dt, n, period = 2e-3, 3000, 2.0
    t = np.arange(n) * dt
    w = 2 * np.pi / period
    un = HC * (1.0 + 1.5 * np.sin(w * t))
    undot = HC * 1.5 * w * np.cos(w * t)
    vt = 0.02 * np.column_stack([np.cos(1.3 * t), np.sin(1.3 * t)])
    return dict(dt=dt), np.column_stack([un, undot, vt])


def scenario_stick_slip():
    """Held in contact (un = 0, u -> hc/2) and slid back and forth."""
    dt, n, period = 1e-3, 3000, 0.5
    t = np.arange(n) * dt
    un, undot = _smooth_ramp(t, 0.05, 0.3, 0.01, 0.0)
    w = 2 * np.pi / period
    vt = 0.02 * np.column_stack([np.sin(w * t), 0.2 * np.sin(w * t + 0.2)])
    return dict(dt=dt), np.column_stack([un, undot, vt])


def scenario_large_dt():
    """dt = 1 with kn = 1e5: the theta-step fails and sub-steps (theta < 1),
    down to backward-Euler fallbacks; ends in a slow gap collapse."""
    dt = 1.0
    un = np.concatenate([np.linspace(0.2, 0.0, 6), np.full(6, 0.0),
                         np.linspace(0.0, 0.2, 6), np.linspace(0.2, -0.002, 3),
                         np.full(6, -0.002)])
    undot = np.gradient(un, dt)
    n = len(un)
    vt = np.column_stack([0.1 * np.cos(np.arange(n)), 0.05 * np.sin(np.arange(n))])
    return dict(dt=dt, kn=1e5, keps=1e5, kt=5e4), np.column_stack([un, undot, vt])


SCENARIOS = {
    "approach_separation": scenario_approach_separation,
    "oscillating_gap": scenario_oscillating_gap,
    "stick_slip": scenario_stick_slip,
    "large_dt": scenario_large_dt,
}


def make_case(name, theta, flags):
    over, steps = SCENARIOS[name]()
    contact, fric, lubt = FLAGS[flags]
    kw = dict(BASE)
    kw.update(over)
    p = law.LawParams(theta=theta, contact=contact, fric=fric, lubt=lubt, **kw)
    return p, steps


def assert_outputs_match(ref, cpp, label):
    """Compare per step; report the first step where any column differs."""
    assert ref.shape == cpp.shape, f"{label}: shapes {ref.shape} vs {cpp.shape}"
    assert np.all(np.isfinite(cpp)), f"{label}: non-finite driver output"
    bad = np.zeros(ref.shape, dtype=bool)
    tol = np.zeros(ref.shape)
    for cols in GROUPS.values():
        scale = max(np.abs(ref[:, cols]).max(), np.abs(cpp[:, cols]).max())
        tol[:, cols] = RTOL * np.abs(ref[:, cols]) + ATOL_FACTOR * scale
    bad[:, :8] = np.abs(cpp[:, :8] - ref[:, :8]) > tol[:, :8]
    bad[:, 8:] = cpp[:, 8:] != ref[:, 8:]
    if bad.any():
        k = int(np.argmax(bad.any(axis=1)))
        lines = [f"{label}: {int(bad.sum())} mismatching values in "
                 f"{int(bad.any(axis=1).sum())} of {len(ref)} steps; first at step {k}:"]
        for j, name in enumerate(law.OUTPUT_COLUMNS):
            mark = "  <-- differs" if bad[k, j] else ""
            lines.append(f"  {name:9s} law.py {ref[k, j]!r:>25}  C++ {cpp[k, j]!r:>25}{mark}")
        pytest.fail("\n".join(lines), pytrace=False)


def test_driver_available(law_driver):
    """Fails (never skips) when $LUBROUGH_LAW_DRIVER is missing."""
    assert law_driver.path().is_file()


@pytest.mark.parametrize("flags", list(FLAGS))
@pytest.mark.parametrize("theta", THETAS)
@pytest.mark.parametrize("scenario", list(SCENARIOS))
def test_law_matches_cpp(law_driver, scenario, theta, flags):
    p, steps = make_case(scenario, theta, flags)
    ref = law.run_sequence(p, steps)
    cpp = law_driver.run(p, steps)
    assert_outputs_match(ref, cpp, f"{scenario} theta={theta} {flags} [{p.header_line()}]")


# ---------------------------------------------------------------------------
# The scenarios do exercise what they claim (checked on law.py and the driver)
# ---------------------------------------------------------------------------

def test_scenarios_cover_contact_changes(law_driver):
    for name in ("approach_separation", "oscillating_gap"):
        p, steps = make_case(name, 0.55, "all")
        cpp = law_driver.run(p, steps)
        inside = cpp[:, 0] < p.hc
        changes = int(np.count_nonzero(inside[1:] != inside[:-1]))
        assert not inside[0] and changes >= 2, (name, changes)
        assert_outputs_match(law.run_sequence(p, steps), cpp, name)


def test_scenario_stick_slip_transitions(law_driver):
    p, steps = make_case("stick_slip", 0.55, "all")
    ref, res = law.run_sequence(p, steps, return_results=True)
    branches = [r.branch for r in res]
    n_trans = sum(1 for a, b in zip(branches, branches[1:]) if a == "stick" and b == "slip")
    assert n_trans >= 5 and branches.count("stick") > 100 and branches.count("slip") > 100
    cpp = law_driver.run(p, steps)
    assert_outputs_match(ref, cpp, "stick_slip")
    # in the driver's output too: slip steps sit exactly on the Coulomb cap
    cap = p.mu * cpp[:, 3]
    slip = np.array([b == "slip" for b in branches])
    np.testing.assert_allclose(np.hypot(cpp[slip, 4], cpp[slip, 5]), cap[slip], rtol=1e-12)


@pytest.mark.parametrize("theta", [0.5, 0.55])
def test_scenario_large_dt_substeps_and_fallback(law_driver, theta):
    p, steps = make_case("large_dt", theta, "all")
    ref = law.run_sequence(p, steps)
    assert ref[:, 8].max() > 1, "scenario does not sub-step"
    assert ref[:, 9].sum() >= 1, "scenario has no backward-Euler fallback"
    cpp = law_driver.run(p, steps)
    assert cpp[:, 8].max() > 1 and cpp[:, 9].sum() >= 1
    assert np.all(cpp[:, 0] > 0)
    assert_outputs_match(ref, cpp, f"large_dt theta={theta}")
