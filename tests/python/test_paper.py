"""The statistics of the paper-scale campaign against independent references: the error from the
statistical inefficiency (pymbar) of an AR(1) series against its analytic value, the finite-size
extrapolation in 1/N against an exact line and against the analytic error of a two-point line,
the combination of independent packings, and phi_m of Maron-Pierce data."""

import math
import re

import numpy as np
import pytest

from lubrough import sweep
from lubrough.campaigns import common, paper_inertia, paper_shear, resusp_setting, shear, stress, yade


def _ar1(rho, n, seed):
    rng = np.random.default_rng(seed)
    x = np.empty(n)
    x[0] = rng.normal() / math.sqrt(1 - rho ** 2)
    e = rng.normal(size=n)
    for i in range(1, n):
        x[i] = rho * x[i - 1] + e[i]
    return x


def test_statistical_inefficiency_of_ar1_matches_the_analytic_value():
    # AR(1): C(t)/C(0) = rho^t, g = (1 + rho) / (1 - rho); var = 1 / (1 - rho^2)
    rho, n = 0.8, 40000
    x = _ar1(rho, n, 5)
    g, err, _ = sweep.inefficiency_stats(x)
    g_exact = (1 + rho) / (1 - rho)
    assert g == pytest.approx(g_exact, rel=0.15)
    err_exact = math.sqrt(g_exact / (1 - rho ** 2) / n)
    assert err == pytest.approx(err_exact, rel=0.1)
    # uncorrelated samples: g ~ 1
    g1, _, _ = sweep.inefficiency_stats(np.random.default_rng(1).normal(size=20000))
    assert g1 == pytest.approx(1.0, abs=0.1)


def test_series_statistics_carries_both_errors_and_pymbars_equilibration():
    steady = _ar1(0.5, 4000, 7)
    x = np.concatenate([10.0 * np.exp(-np.arange(400) / 60.0) + steady[:400], steady])
    stats = sweep.series_statistics({"q": x})
    assert set(("q", "q_err", "q_err_si", "q_g", "t0_pymbar")) <= set(stats)
    # the two error estimates of one series agree within their own noise
    assert stats["q_err_si"] == pytest.approx(stats["q_err"], rel=0.5)
    # pymbar puts the start of equilibrium inside the decaying transient's tail, not at 0
    assert 50 <= stats["t0_pymbar"] <= 1200


def test_extrapolation_in_one_over_n():
    Ns = [1000, 4000, 10000]
    vinf, b = 20.0, 3000.0
    vals = [vinf + b / n for n in Ns]
    fit = paper_shear.extrapolate(Ns, vals, [0.1, 0.1, 0.1])
    assert fit[0] == pytest.approx(vinf, rel=1e-12) and fit[2] == pytest.approx(b, rel=1e-10)
    # two sizes: the line through both, its intercept's error by error propagation
    e1, e2 = 0.3, 0.2
    fit2 = paper_shear.extrapolate([1000, 4000], [23.0, 20.75], [e1, e2])
    assert fit2[0] == pytest.approx(20.0, rel=1e-12)
    x1, x2 = 1 / 1000, 1 / 4000
    # v_inf = (x1 v2 - x2 v1) / (x1 - x2)
    err = math.hypot(x1 * e2, x2 * e1) / (x1 - x2)
    assert fit2[1] == pytest.approx(err, rel=1e-10)
    assert paper_shear.extrapolate([1000], [1.0], [0.1]) is None


def test_combining_packings_uses_their_spread():
    rows = [{"etar": v, "etar_err": 0.01} for v in (10.0, 11.0, 12.0)]
    m, e, n = common.combine(rows, "etar")
    assert (m, n) == (11.0, 3) and e == pytest.approx(1.0 / math.sqrt(3))
    m1, e1, n1 = common.combine(rows[:1], "etar")
    assert (m1, e1, n1) == (10.0, 0.01, 1)


def test_phim_of_maron_pierce_data():
    phi = np.array([0.40, 0.45, 0.50, 0.55])
    assert common.phim_fit(phi, (1 - phi / 0.6) ** -2) == pytest.approx(0.6, rel=1e-12)


def test_points_order_and_sizes():
    pts = common.points(1000, "yes")
    assert len(pts) == len(common.PHIS) * len(common.SEEDS)
    assert [p["seed"] for p in pts[:len(common.PHIS)]] == [common.SEEDS[0]] * len(common.PHIS)
    assert len(common.points(4000, "no")) == len(common.PHIS)
    assert all(p["cutlub"] == 2.0 and p["rolling"] == "no" for p in common.points(4000, "no"))


def test_agreement_of_the_two_methods():
    # shear eta = 10 at phi 0.40, 100 at 0.55 (log-linear); resuspension 20 % above it everywhere
    sp, se = [0.40, 0.55], [10.0, 100.0]
    ph = np.linspace(0.30, 0.57, 28)
    ref = np.exp(np.interp(ph, sp, np.log(se)))
    n, frac, med, (lo, hi) = common.agreement(ph, 1.2 * ref, sp, se)
    inside = (ph / 0.58 > 0.6) & (ph / 0.58 < 0.95) & (ph >= 0.40) & (ph <= 0.55)
    assert n == inside.sum() and frac == 1.0 and med == pytest.approx(1.2)
    assert lo >= 0.40 and hi <= 0.55
    n2, frac2, med2, _ = common.agreement(ph, 1.5 * ref, sp, se)
    assert frac2 == 0.0 and med2 == pytest.approx(1.5)
    assert common.agreement(ph, ref, [0.40], [10.0]) is None


def test_pymbar_truncation_and_recomputing_a_results_file(tmp_path):
    steady = _ar1(0.5, 2000, 11)
    x = np.concatenate([20.0 * np.exp(-np.arange(300) / 40.0), np.zeros(1700)]) + steady
    a = sweep.series_statistics({"q": x}, truncation="mser")
    b = sweep.series_statistics({"q": x}, truncation="pymbar")
    assert b["n_discarded"] == b["t0_pymbar"] and b["n_discarded_mser"] == a["n_discarded"]
    # the transient left after the cut, 20 exp(-t/40), biases the mean by less than its error
    for s in (a, b):
        cut = s["n_discarded"]
        assert 20.0 * 40.0 * math.exp(-cut / 40.0) / (x.size - cut) < s["q_err"]
    with pytest.raises(ValueError):
        sweep.series_statistics({"q": x}, truncation="foo")
    # a results file whose point's series is still there gets the new rule's numbers
    wd = tmp_path / "pt"
    wd.mkdir()
    np.savetxt(wd / "series.txt", np.column_stack([np.arange(x.size) * 10, x]), header="t")
    out = tmp_path / "r.csv"
    sweep.ResultsWriter(out).append(dict(key="k=1", input="x", k=1, workdir=str(wd), **a))
    assert sweep.recompute_statistics(out, {"q": "v_q"}, truncation="pymbar") == 1
    row = sweep.read_results(out)[0]
    assert row["n_discarded"] == b["n_discarded"] and row["q"] == pytest.approx(b["q"], rel=1e-14)


def test_tracking_strain():
    s = np.linspace(0.0, 1.0, 11)
    a = np.ones(11)
    b = a.copy()
    b[0] = 0.0           # the set-up sample is skipped
    b[7:] += 0.05
    assert yade.tracking_strain(s, a, b, 1.0, 0.01) == pytest.approx(0.7)
    assert yade.tracking_strain(s, a, b, 1.0, 0.1) == 1.0


def test_lambda3_error_of_one_and_of_several_packings():
    # one packing: relative errors of eta_33 and eta_22 added in quadrature (3 % and 4 % -> 5 %);
    # several: the standard error of their ratios, as for the viscosities
    lam, err = paper_shear.lambda3_error([0.5], (100.0, 4.0), (50.0, 1.5))
    assert lam == pytest.approx(0.5, rel=1e-15) and err == pytest.approx(0.025, rel=1e-12)
    lam, err = paper_shear.lambda3_error([0.5, 0.6, 0.7], (100.0, 4.0), (60.0, 1.5))
    assert lam == pytest.approx(0.6, rel=1e-12) and err == pytest.approx(0.1 / math.sqrt(3), rel=1e-12)


def _write_points(path, rows):
    cols = ["phi", "N", "seed", "dt"] + [f"{n}{s}" for n in common.STEADY for s in ("", "_err")]
    path.write_text(",".join(cols) + "\n" + "".join(
        ",".join(repr(float(r[c])) for c in cols) + "\n" for r in rows))


def test_inertia_section_pairs_the_packings(tmp_path):
    """The same 3 packings at two St: a uniform +5 % (with +-0.5 % scatter) on top of a 20 % spread
    between the packings fails the paired t test although the unpaired difference is small; the
    scatter alone passes; the cost is the ratio of the steps per unit strain."""
    base_vals = {4928: 100.0, 7411: 120.0, 9157: 80.0}
    scatter = {4928: 0.005, 7411: -0.005, 9157: 0.0}

    def rows(shift, dt, phi):
        return [dict(phi=phi, N=1000, seed=s, dt=dt,
                     **{n: v * (1 + shift + (scatter[s] if dt > 1e-5 else 0.0))
                        for n in common.STEADY},
                     **{f"{n}_err": 2.0 for n in common.STEADY}) for s, v in base_vals.items()]

    _write_points(common.paper_file(tmp_path, "yes"), rows(0.0, 1e-5, 0.45) + rows(0.0, 1e-5, 0.50))
    _write_points(paper_inertia.inertia_file(tmp_path, "St", 1e-2),
                  rows(0.0, 2e-5, 0.45) + rows(0.05, 2e-5, 0.50))
    text = "\n".join(paper_inertia.inertia_section(tmp_path))
    st = "St 0.01"
    row45 = next(l for l in text.splitlines() if l.startswith(f"| 0.45 | {st} | 3 |"))
    row50 = next(l for l in text.splitlines() if l.startswith(f"| 0.50 | {st} | 3 |"))
    cells50 = [c.strip() for c in row50.split("|")]
    assert "| yes |" in row45 and "| no |" in row50
    assert abs(float(cells50[10].split(",")[0])) < 1.0      # unpaired: well within 2
    assert cells50[12].startswith("+5.0 ± 0.3 %")           # paired mean and its error
    assert cells50[13] == "0.50"                             # twice the step: half the steps
    assert cells50[14] == ""                                 # no packings beyond the campaign's
    assert "phi 0.50, St: none, not 0.01" in text
    # a pass states its resolution: t(0.975, 2) x the paired error of the +-0.5 % scatter
    assert "phi 0.45, St: 0.01 (cost 0.50, its changes resolved to ± 1 %)" in text


def test_inertia_section_adds_the_extra_packings(tmp_path):
    """Packings run at both settings outside the campaign (inertia_base_file) join the pairs: 5
    packings where the campaign has 3, each paired with its own base run (a +2 % change on the
    extra packings only shows in the paired mean as 2 x 2 / 5 = +0.8 %); a change run on a packing
    whose base run is missing is left out of the row, not paired with another packing."""
    base_vals = {4928: 100.0, 7411: 120.0, 9157: 80.0, 1201: 110.0, 2333: 90.0}

    def rows(seeds, shift, dt):
        return [dict(phi=0.50, N=1000, seed=s, dt=dt,
                     **{n: base_vals[s] * (1 + (shift if s in (1201, 2333) else 0.0))
                        for n in common.STEADY},
                     **{f"{n}_err": 2.0 for n in common.STEADY}) for s in seeds]

    _write_points(common.paper_file(tmp_path, "yes"), rows((4928, 7411, 9157), 0.0, 1e-5))
    _write_points(paper_inertia.inertia_base_file(tmp_path), rows((1201, 2333), 0.0, 1e-5))
    _write_points(paper_inertia.inertia_file(tmp_path, "St", 1e-2),
                  rows((4928, 7411, 9157, 1201, 2333), 0.02, 2e-5))
    text = "\n".join(paper_inertia.inertia_section(tmp_path))
    row = next(l for l in text.splitlines() if l.startswith("| 0.50 | St 0.01 |"))
    cells = [c.strip() for c in row.split("|")]
    assert cells[3] == "5"
    assert cells[12].startswith("+0.8 ±")
    # the campaign's 3 packings alone (no change on them) pass too
    assert cells[14] == "yes"
    # without their base runs the extra packings are not paired: the campaign's 3 remain
    paper_inertia.inertia_base_file(tmp_path).unlink()
    row = next(l for l in paper_inertia.inertia_section(tmp_path) if l.startswith("| 0.50 | St 0.01 |"))
    cells = [c.strip() for c in row.split("|")]
    assert cells[3] == "3" and cells[12].startswith("+0.0 ±")


def test_campaign_runs_hold_the_stored_points_setting(tmp_path, monkeypatch):
    """The campaign's points leave Re_p, the step factor and theta out of their keys: every run of
    examples/in.shear the campaign makes passes the values its stored points ran with
    (SHEAR_UNKEYED), whatever the example's defaults are now."""
    calls = []
    monkeypatch.setattr(sweep, "run_points", lambda *a, **kw: calls.append((a, kw)))
    # and where sweep.phi_sweep (shear.run_shear) looks it up
    monkeypatch.setattr(sweep.presets, "run_points", lambda *a, **kw: calls.append((a, kw)))
    paper_shear.run(tmp_path, "yes", sizes=(1000, 4000))
    resusp_setting.run_resusp_setting(tmp_path)
    paper_inertia.run_inertia(tmp_path)
    shear.run_shear(tmp_path, common.Campaign(), "yes")
    assert len(calls) > 4
    for a, kw in calls:
        assert a[0] == sweep.SHEAR_INPUT
        assert kw["unkeyed"] == common.SHEAR_UNKEYED
    for p in common.points(1000, "yes"):
        assert not set(common.SHEAR_UNKEYED) & set(p)
    # examples/in.shear.stress: its stored points ran without the step's cap
    calls.clear()
    stress.run_stress(tmp_path, common.Campaign())
    assert calls and calls[0][0][0].name == "in.shear.stress"
    assert calls[0][1]["unkeyed"] == stress.STRESS_UNKEYED == {"dtbound": 0.0, "phidef": "nominal"}


def test_stored_points_ran_at_the_unkeyed_re_p():
    """Independently of any default: the step fix lubrough/timestep chose grows as sqrt(Re_p)
    (the masses), so the stored campaign points (Re_p unnamed) ran at the Re_p of
    SHEAR_UNKEYED if their steps are those of the points that name it, per phi, and not those of
    the next St tried (1e-2: sqrt(10/3) = 1.8x larger)."""
    out = common.REPO / "doc" / "validation"
    camp = [r for r in sweep.read_results(common.paper_file(out, "yes"), numeric=True)
            if int(r["N"]) == 1000]
    named = sweep.read_results(paper_inertia.inertia_base_file(out), numeric=True)
    assert named and all(math.isclose(float(r["Rep"]), common.SHEAR_UNKEYED["Rep"]) for r in named)
    for phi in paper_inertia.INERTIA_PHIS:
        dt_c = np.median([float(r["dt"]) for r in camp if math.isclose(float(r["phi"]), phi)])
        dt_n = np.median([float(r["dt"]) for r in named if math.isclose(float(r["phi"]), phi)])
        assert abs(dt_c / dt_n - 1.0) < 0.15, (phi, dt_c, dt_n)
