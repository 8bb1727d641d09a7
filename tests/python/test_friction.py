"""The friction sweep's stages (lubrough.campaigns.friction) decided from finished points: stage 1's
phi, the phi near a phi_m that a Maron-Pierce law with a known phi_m gives back, the rigid-rough
search up the stiffness ladder, the other packings at the rigid-rough k~ (alongside the search of
another phi); and the analysis helpers (collapse on phi/phi_m, where a mean vanishes) on synthetic
data with a known answer."""

import csv
import math

import numpy as np
import pytest

from lubrough import sweep
from lubrough.campaigns import convention
from lubrough.campaigns import friction as f
from lubrough.campaigns import friction_report as fr
from lubrough.campaigns import friction_stats as fs
from lubrough.campaigns.common import SEEDS

COLS = ("key", "phi", "mu", "N", "strain", "kappa", "seed", "Rep", "cutlub", "rolling", "twisting",
        "etar", "eta11", "eta22", "eta33", "etar_err", "eta11_err", "eta22_err", "eta33_err", "ncontact",
        "ncollapsed", "n_samples", "n_discarded", "wall_s")


def write(outdir, pts, phim=0.60, collapsed=lambda p: 0.0):
    """Rows for the points ``pts`` with eta_r of Maron-Pierce at ``phim`` and the given collapsed
    fraction of 1000 contacts."""
    path = f.sweep_file(outdir)
    new = not path.exists()
    with open(path, "a", newline="") as fh:
        w = csv.DictWriter(fh, COLS)
        if new:
            w.writeheader()
        for p in pts:
            eta = (1.0 - p["phi"] / phim) ** -2
            w.writerow(dict(p, key=sweep.point_key(p), etar=eta, eta11=eta, eta22=eta, eta33=eta, etar_err=0.1,
                            eta11_err=0.1, eta22_err=0.1, eta33_err=0.1, ncontact=1000.0,
                            ncollapsed=1000.0 * collapsed(p), n_samples=450, n_discarded=50, wall_s=1.0))


def test_stages_follow_the_finished_points(tmp_path):
    mu = 0.2
    first = f.next_batch(tmp_path, (mu,))
    assert sorted(p["phi"] for p in first) == list(f.PHIS_FIRST)
    assert all(p["seed"] == SEEDS[0] and p["mu"] == mu for p in first)
    # the stiffer start where phi/0.58 > 0.93 (0.55: 3e7), 1e7 below
    assert {p["phi"]: p["kappa"] for p in first}[0.55] == 3e7
    assert {p["phi"]: p["kappa"] for p in first}[0.50] == 1e7
    write(tmp_path, first)
    near = f.next_batch(tmp_path, (mu,))
    # Maron-Pierce at phi_m 0.60 exactly: the fit gives 0.60 back, the new phi are fractions of it
    assert sorted(p["phi"] for p in near) == pytest.approx([0.95 * 0.60, 0.98 * 0.60, 0.995 * 0.60], abs=1e-4)
    assert {round(p["phi"] / 0.60, 3): p["kappa"] for p in near} == {0.95: 3e7, 0.98: 3e8, 0.995: 3e8}
    assert [p["kappa"] for p in near] == [3e7, 3e8, 3e8]       # the cheapest first
    # the densest point is not rigid-rough at its start (5 % collapsed): it goes one step up
    dense = max(p["phi"] for p in near)
    write(tmp_path, near, collapsed=lambda p: 0.05 if p["phi"] == dense else 0.0)
    # while the other phi, rigid-rough already, run their other packings at their own k~
    up = f.next_batch(tmp_path, (mu,))
    climb = [(p["phi"], p["kappa"], p["seed"]) for p in up if p["phi"] == dense]
    assert climb == [(dense, 1e9, SEEDS[0])]
    others = [p for p in up if p["phi"] != dense]
    assert len(others) == 2 * (len(f.PHIS_FIRST) + len(f.NEAR) - 1)
    assert {p["seed"] for p in others} == set(SEEDS[1:])
    assert {p["phi"]: p["kappa"] for p in others} == {p["phi"]: p["kappa"] for p in first + near if p["phi"] != dense}
    assert [p["kappa"] for p in up] == sorted(p["kappa"] for p in up)     # the ladder point, stiffest, last
    write(tmp_path, up)
    # every phi rigid-rough: the densest one's other packings, at its rigid-rough k~
    rest = f.next_batch(tmp_path, (mu,))
    assert [(p["phi"], p["kappa"]) for p in rest] == [(dense, 1e9)] * 2
    assert {p["seed"] for p in rest} == set(SEEDS[1:])
    write(tmp_path, rest)
    assert f.next_batch(tmp_path, (mu,)) == []
    stats = fs.sweep_stats(tmp_path)[mu]
    assert all(rigid for _, _, rigid, _ in stats.values())
    assert stats[dense][1] == 1e9 and stats[dense][0]["n"] == 3


def test_the_top_of_the_ladder_ends_the_search(tmp_path):
    p = f.point(0.3, 0.55, f.LADDER[-1], SEEDS[0])
    write(tmp_path, [p], collapsed=lambda p: 0.2)
    found = f.collect(tmp_path)
    assert f.rigid_kappa(found[(0.3, 0.55)]) is None
    assert not fs.sweep_stats(tmp_path)[0.3][0.55][2]


def test_other_conventions_and_sizes_are_not_the_sweeps(tmp_path):
    p = dict(f.point(0.3, 0.45, 1e7, SEEDS[0]), rolling="no")
    q = dict(f.point(0.3, 0.45, 1e7, SEEDS[0]), N=150)
    write(tmp_path, [p, q])
    assert f.collect(tmp_path) == {}
    assert convention.convention_of(f.point(0.3, 0.45, 1e7, SEEDS[0])) == f.CONVENTION


def _curves(phims, shift=0.0):
    """eta(x) = x^2/(1-x)^2 on x = phi/phi_m, the same law for every mu (times exp(shift*mu))."""
    out = {}
    for mu, pm in phims.items():
        ph = np.linspace(0.35, 0.99 * pm, 60)
        x = ph / pm
        y = (x / (1 - x)) ** 2 * np.exp(shift * mu)
        out[mu] = (x, ph, {"eta22": y}, pm)
    return out


def test_collapse_measures_zero_for_one_law_in_phi_over_phim():
    curves = _curves({0.1: 0.62, 0.3: 0.60, 0.5: 0.58})
    assert fs.collapse_rms(curves, 0.5, "eta22", reduced=True) == pytest.approx(0.0, abs=5e-3)
    # the same data against phi itself do not collapse (the reference is another law of phi)
    assert fs.collapse_rms(curves, 0.5, "eta22", reduced=False) > 0.2
    # a factor e^{0.1 - 0.5} between mu 0.1 and 0.5 shows as its RMS of logs, 0.4
    shifted = _curves({0.1: 0.62, 0.5: 0.58}, shift=1.0)
    assert fs.collapse_rms(shifted, 0.5, "eta22", reduced=True) == pytest.approx(0.4, abs=5e-3)


def test_vanishing_phi_is_the_largest_indistinguishable_from_zero():
    def s(m, e):
        return ({"eta22": (m, e, 3)},)
    stats = {0.35: s(0.1, 0.2), 0.40: s(-0.3, 0.2), 0.45: s(1.0, 0.1), 0.50: s(5.0, 0.2)}
    assert fs.vanishing_phi(stats, "eta22") == 0.40
    assert fs.vanishing_phi({0.5: s(5.0, 0.2)}, "eta22") is None
    # a dense mean whose packings scatter widely (within 2 errors of 0) is not a vanishing one
    stats[0.58] = s(9.9e4, 7.8e4)
    assert fs.vanishing_phi(stats, "eta22") == 0.40
    assert fs.vanishing_phi({0.35: s(1.0, 0.1), 0.58: s(9.9e4, 7.8e4)}, "eta22") is None


def test_lambda1_row_spread_over_mu_and_zarragas_value():
    from lubrough.campaigns import figures
    # lambda_1 = 1.0 + 0.2 (0.5 - mu) at every phi of the window (phi_m 0.6: 0.40 ... 0.55)
    fr = {mu: (0.6, {p: {"eta11": 1.0 + 0.2 * (0.5 - mu), "eta22": 1.0} for p in (0.30, 0.40, 0.50, 0.55)})
          for mu in (0.1, 0.5)}
    text, verdict = figures.lambda1_row(fr)
    assert verdict == "agree"                                  # spread 0.08 > 0.05
    assert "spread 0.080" in text and "phi 0.40, 0.50" in text  # 0.30 is below 0.6 phi_m
    assert "1.103 outside ours, 1.000 to 1.080" in text
    fr[0.1] = (0.6, {p: {"eta11": 1.2, "eta22": 1.0} for p in (0.40, 0.50)})
    text, _ = figures.lambda1_row(fr)
    assert "1.103 within ours, 1.000 to 1.200" in text


def test_phim_from_the_rigid_rough_points_only(tmp_path):
    # Maron-Pierce at phi_m 0.60 on rigid points; a dense point whose contacts collapse (at the
    # top of the ladder, so it stays in the statistics) has a softer eta_r, that of phi_m 0.62
    pts = [f.point(0.3, phi, 1e7, SEEDS[0]) for phi in (0.35, 0.40, 0.45, 0.50, 0.53)]
    write(tmp_path, pts)
    dense = f.point(0.3, 0.59, f.LADDER[-1], SEEDS[0])
    write(tmp_path, [dense], phim=0.62, collapsed=lambda p: 0.3)
    stats = fs.sweep_stats(tmp_path)[0.3]
    assert not stats[0.59][2] and len(stats) == 6
    assert fs.phim_of(stats) is None            # 5 rigid-rough phi: fewer than stage 1's 6
    write(tmp_path, [f.point(0.3, 0.55, 1e7, SEEDS[0])])
    stats = fs.sweep_stats(tmp_path)[0.3]
    assert fs.phim_of(stats) == pytest.approx(0.60, abs=1e-6)


def test_a_packing_that_collapses_climbs_its_own_ladder(tmp_path):
    # stages 1 and 2 rigid-rough on the first packing (Maron-Pierce at phi_m 0.60); at phi 0.588
    # (0.98 phi_m, first packing rigid at 3e8) the second packing has 12 % collapsed at 3e8, the
    # third none: only the second goes up, and the point is rigid-rough once it is
    mu, phi = 0.2, round(0.98 * 0.60, 4)
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    write(tmp_path, f.next_batch(tmp_path, (mu,)),
          collapsed=lambda p: 0.12 if (p["phi"], p["seed"]) == (phi, SEEDS[1]) else 0.0)
    found = f.collect(tmp_path)[(mu, phi)]
    assert f.packing_kappa(found, SEEDS[0]) == (3e8, True)
    assert f.packing_kappa(found, SEEDS[1]) == (3e8, False)
    assert f.packing_kappa(found, 12345) is None
    st = fs.sweep_stats(tmp_path)[mu][phi]
    assert not st[2] and st[0]["n"] == 3          # not rigid-rough while one packing collapses
    batch = f.next_batch(tmp_path, (mu,))
    assert [(p["phi"], p["kappa"], p["seed"]) for p in batch] == [(phi, 1e9, SEEDS[1])]
    write(tmp_path, batch, phim=0.61)             # rigid at 1e9, another eta_r
    st = fs.sweep_stats(tmp_path)[mu][phi]
    assert st[2] and st[1] == 1e9
    # each packing's row at its own rigid-rough k~
    assert sorted((int(float(r["seed"])), float(r["kappa"])) for r in st[3]) == sorted(
        [(SEEDS[0], 3e8), (SEEDS[1], 1e9), (SEEDS[2], 3e8)])
    assert f.next_batch(tmp_path, (mu,)) == []


def test_within_one_stiffness_the_least_collapsed_climb_first(tmp_path):
    # two mu, stages 1 and 2 run (Maron-Pierce at phi_m 0.60), each densest point collapsed at
    # 3e8: mu 0.1's by 60 %, mu 0.3's by 4 %; mu 0.3's is nearer rigid-rough and climbs first
    frac = {0.1: 0.6, 0.3: 0.04}
    for mu in frac:
        write(tmp_path, f.next_batch(tmp_path, (mu,)))
        write(tmp_path, f.next_batch(tmp_path, (mu,)),
              collapsed=lambda p: frac[p["mu"]] if p["phi"] == round(0.995 * 0.60, 4) else 0.0)
    batch = f.next_batch(tmp_path, (0.1, 0.3))
    assert [(p["mu"], p["seed"]) for p in batch if p["kappa"] == 1e9] == [(0.3, SEEDS[0]), (0.1, SEEDS[0])]
    assert [p["kappa"] for p in batch] == sorted(p["kappa"] for p in batch)
    # at 1e9 mu 0.3's is rigid-rough, mu 0.1's is not (the top of the ladder): the other packings
    # of mu 0.3's run there; mu 0.1's jammed point runs none (it is beyond the rigid-rough phi_m),
    # and its bracket (0.98 to 0.995 phi_m, 0.009 wide) is already narrower than BRACKET
    write(tmp_path, batch, collapsed=lambda p: (0.003 if p["mu"] == 0.3 else 0.5) if p["kappa"] == 1e9 else 0.0)
    top = [(p["mu"], p["seed"]) for p in f.next_batch(tmp_path, (0.1, 0.3)) if p["kappa"] == 1e9]
    assert top == [(0.3, SEEDS[1]), (0.3, SEEDS[2])]


def test_the_search_table_shows_each_climb():
    def row(k, frac, eta):
        return {"ncollapsed": 1000.0 * frac, "ncontact": 1000.0, "etar": eta, "kappa": k}
    found = {(0.2, 0.59): {3e7: {SEEDS[0]: row(3e7, 0.3, 900.0)}, 1e8: {SEEDS[0]: row(1e8, 0.003, 1200.0),
                                                                       SEEDS[1]: row(1e8, 0.0, 1100.0)}},
             (0.2, 0.40): {1e7: {SEEDS[0]: row(1e7, 0.0, 11.0)}}}
    lines = fr.ladder_lines(found, {(SEEDS[0], 1000, 1): 1.01})
    body = [ln for ln in lines if ln.startswith("| 0.2")]
    # only the packing that ran at two k~; its solid phi, fractions, eta_r, and over the last step
    # d ln f / d ln k~ = ln 0.01 / ln(10/3) = -3.82, d ln eta_r / d ln k~ = ln(4/3) / ln(10/3) = +0.24
    assert body == [f"| 0.2 | 0.59 | {SEEDS[0]} | 0.5959 | 0.3 (900) | 0.003 (1.2e+03) | -3.82, +0.24 |"]
    assert f"| {SEEDS[0]} | — |" in fr.ladder_lines(found)[-2]     # no measured ratio
    assert fr.ladder_lines({(0.2, 0.40): found[(0.2, 0.40)]}) == []


def test_a_phi_the_sweep_did_not_plan_takes_its_packings_to_the_first_ones_rigid_kappa(tmp_path):
    # stages 1 and 2 done; an extra phi 0.575 (as the convention grid's mu 0.5 points) with every
    # packing at 1e7 collapsed, the first packing also at 3e8, rigid-rough there: the other two go
    # straight to 3e8, not up from 1e7 one step at a time
    mu, phi = 0.5, 0.575
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    assert f.next_batch(tmp_path, (mu,)) == []
    write(tmp_path, [f.point(mu, phi, 1e7, s) for s in SEEDS], collapsed=lambda p: 0.3)
    write(tmp_path, [f.point(mu, phi, 3e8, SEEDS[0])])
    batch = f.next_batch(tmp_path, (mu,))
    assert sorted((p["phi"], p["kappa"], p["seed"]) for p in batch) == [(phi, 3e8, s) for s in sorted(SEEDS[1:])]


def _ratios(outdir, ratios):
    """A packing table (part packing-phi) with the given {seed: solid/nominal ratio} at N 1000."""
    from lubrough.campaigns import common
    with open(common.packing_file(outdir), "w", newline="") as fh:
        w = csv.DictWriter(fh, ("seed", "N", "nprocs", "phi", "phi_solid", "ratio"))
        w.writeheader()
        for seed, r in ratios.items():
            w.writerow({"seed": seed, "N": 1000, "nprocs": 1, "phi": 0.5, "phi_solid": 0.5 * r, "ratio": r})


def test_phim_and_collapse_at_the_solid_phi_of_each_packing(tmp_path):
    # each packing follows Maron-Pierce at phi_m 0.60 in its own solid phi (the paper's phi); the
    # packings' solid/nominal ratios differ by 2 %, as in.shear's do at N = 1000
    ratio = dict(zip(SEEDS, (1.006, 1.016, 1.002)))
    _ratios(tmp_path, ratio)
    phis = (0.35, 0.40, 0.45, 0.50, 0.53, 0.55)
    rows = []
    for mu, pm in ((0.3, 0.62), (0.5, 0.60)):
        for phi in phis:
            for s in SEEDS:
                p = f.point(mu, phi, 1e7, s)
                eta = (1.0 - phi * ratio[s] / pm) ** -2
                rows.append(dict(p, key=sweep.point_key(p), etar=eta, eta11=eta, eta22=eta, eta33=eta,
                                 etar_err=0.1, eta11_err=0.1, eta22_err=0.1, eta33_err=0.1, ncontact=1000.0,
                                 ncollapsed=0.0, n_samples=450, n_discarded=50, wall_s=1.0))
    with open(f.sweep_file(tmp_path), "w", newline="") as fh:
        w = csv.DictWriter(fh, COLS)
        w.writeheader()
        w.writerows(rows)
    stats = fs.sweep_stats(tmp_path)
    assert fs.phim_of(stats[0.5]) == pytest.approx(0.60, abs=1e-9)
    assert fs.phim_of(stats[0.3]) == pytest.approx(0.62, abs=1e-9)
    mean = np.mean(list(ratio.values()))
    assert stats[0.5][0.50][0]["phi_solid"] == pytest.approx(0.50 * mean)
    # without the ratios (the nominal phi) the same rows give a phi_m lower by about the mean ratio
    (tmp_path / "packing_phi.csv").unlink()
    nominal = fs.phim_of(fs.sweep_stats(tmp_path)[0.5])
    assert nominal == pytest.approx(0.60 / mean, abs=2e-3) and abs(nominal - 0.60) > 3e-3


def test_the_collapse_takes_rigid_rough_points_only():
    # one law in phi/phi_m for both mu; a point of mu 0.3 inside the window that is not rigid-rough
    # (its contacts carry the stress: eta 100 times the law) is left out
    def stats(pm, soft=None):
        out = {}
        for phi in np.linspace(0.62 * pm, 0.94 * pm, 6):
            x = phi / pm
            eta = (x / (1 - x)) ** 2 * (100.0 if phi == soft else 1.0)
            s = {q: (eta, 0.1, 3) for q in ("eta11", "eta22", "eta33")}
            s["etar"], s["phi_solid"] = (eta, 0.1, 3), None
            out[phi] = (s, 1e7, phi != soft, [])
        return out
    st = {0.5: stats(0.58), 0.3: stats(0.60)}
    soft = sorted(st[0.3])[3]
    st[0.3] = stats(0.60, soft=soft)
    phims = {0.5: 0.58, 0.3: 0.60}
    curves = fs._curves(st, phims)
    assert len(curves[0.3][1]) == 5 and soft not in curves[0.3][1]
    assert fs.collapse_rms(curves, 0.5, "eta22", reduced=True) == pytest.approx(0.0, abs=2e-2)


def test_the_collapse_rms_error_follows_the_means_errors():
    # mu 0.1 is e^0.2 times the reference law everywhere, each mean with a relative error of 10 %,
    # the reference exact: every ln ratio is 0.2 +- 0.1, so the RMS is 0.2 with an error 0.1/sqrt(n)
    curves = _curves({0.1: 0.62, 0.5: 0.58})
    x, ph, ys, pm = curves[0.1]
    ys = {"eta22": ys["eta22"] * np.exp(0.2), "eta22_err": 0.1 * ys["eta22"] * np.exp(0.2)}
    curves[0.1] = (x, ph, ys, pm)
    n = len(fs._collapse_logs(curves, 0.5, "eta22", True))
    assert n > 10
    assert fs.collapse_rms(curves, 0.5, "eta22", True) == pytest.approx(0.2, abs=5e-3)
    assert fs.collapse_rms_err(curves, 0.5, "eta22", True) == pytest.approx(0.1 / np.sqrt(n), rel=0.03)
    # the reference's own errors add in quadrature
    xr, pr, yr, pmr = curves[0.5]
    curves[0.5] = (xr, pr, dict(yr, eta22_err=0.1 * yr["eta22"]), pmr)
    assert fs.collapse_rms_err(curves, 0.5, "eta22", True) == pytest.approx(0.1 * np.sqrt(2.0 / n), rel=0.03)


def test_the_rigid_rough_limit_is_bracketed_and_bisected(tmp_path):
    # stage 1 rigid-rough (Maron-Pierce at phi_m 0.60); of the three points near phi_m only the
    # least dense climbs; it stays collapsed up to the ladder's top, so the denser two stop and
    # the sweep bisects between phi 0.55 (rigid-rough) and it
    mu = 0.3
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    near = f.next_batch(tmp_path, (mu,))
    low = min(p["phi"] for p in near)                      # 0.95 phi_m = 0.57
    write(tmp_path, near, collapsed=lambda p: 0.4)
    climbing = [p for p in f.next_batch(tmp_path, (mu,)) if p["seed"] == SEEDS[0]]
    assert [p["phi"] for p in climbing] == [low]           # the denser ones wait
    for k in [k for k in f.LADDER if k > climbing[0]["kappa"]] + [climbing[0]["kappa"]]:
        write(tmp_path, [f.point(mu, low, k, SEEDS[0])], collapsed=lambda p: 0.4)
    batch = f.next_batch(tmp_path, (mu,))
    mid = round(0.5 * (0.55 + low), 4)
    assert [(p["phi"], p["seed"]) for p in batch if p["seed"] == SEEDS[0]] == [(mid, SEEDS[0])]
    assert not [p for p in batch if p["phi"] >= low]        # nothing at or beyond the jammed phi
    # the midpoint rigid-rough: the bracket [mid, low] is 0.01 wide, no further bisection; its
    # other packings run
    write(tmp_path, [p for p in batch if p["phi"] == mid])
    after = f.next_batch(tmp_path, (mu,))
    assert {(p["phi"], p["seed"]) for p in after if p["phi"] == mid} == {(mid, SEEDS[1]), (mid, SEEDS[2])}
    limit = f.rigid_limit(f.collect(tmp_path), mu, f.phis_of(f.collect(tmp_path), mu)[0])
    assert limit["jammed"] == low and limit["next"] is None
    # the coverage table: while packings are left it names the next one; once they have run, 7
    # phi are rigid-rough with every packing (stage 1 and the midpoint) and the sweep is complete
    stats = fs.sweep_stats(tmp_path)
    row = [ln for ln in fr.coverage_lines(tmp_path, stats, {mu: fs.phim_of(stats[mu])}) if ln.startswith("| 0.3")]
    k = f"{after[0]['kappa']:.0e}".replace("e+0", "e")         # 1e9, not 1e+09
    assert row[0].endswith(f"| {mid:g} to {low:g} (0.0100 wide) | {len(after)} points, first phi "
                           f"{after[0]['phi']:g} at k~ {k} (packing {after[0]['seed']}) |")
    while f.next_batch(tmp_path, (mu,)):
        write(tmp_path, f.next_batch(tmp_path, (mu,)))
    stats = fs.sweep_stats(tmp_path)
    lines = fr.coverage_lines(tmp_path, stats, {mu: fs.phim_of(stats[mu])})
    row = [ln for ln in lines if ln.startswith("| 0.3")]
    assert row == [f"| 0.3 | 7 | {mid:.4f} ({mid / fs.phim_of(stats[mu]):.3f}) | {mid:g} to {low:g} (0.0100 wide) "
                   "| none: complete |"]
    assert any("Every mu has at least 7 rigid-rough phi" in ln for ln in lines)


def test_the_densest_rigid_rough_point_gives_its_own_phi_m():
    # Maron-Pierce at 0.60 through a rigid-rough point; a denser collapsed one is not the densest
    def entry(phi, pm, rigid):
        s = {"etar": ((1.0 - phi / pm) ** -2, 0.1, 3), "phi_solid": phi}
        return (s, 1e7, rigid, [])
    stats = {0.50: entry(0.50, 0.62, True), 0.57: entry(0.57, 0.60, True), 0.59: entry(0.59, 0.66, False)}
    x, eta, pm = fs.densest_phim(stats)
    assert (x, pm) == (0.57, pytest.approx(0.60, abs=1e-12))
    assert fs.densest_phim({0.59: entry(0.59, 0.66, False)}) is None


def _scheduled(tmp_path, monkeypatch, offered, runner, jobs):
    """run_sweep with next_batch replaced by ``offered(finished keys)`` and a fake runner, in a
    thread that must end within 30 s (a scheduler that hangs fails instead of blocking the suite);
    returns the keys of the rows written, in the order they were written."""
    import threading

    def next_batch(outdir, mus, quick=False):
        finished = {r["key"] for r in sweep.read_results(f.sweep_file(outdir), numeric=False)}
        return [p for p in offered(finished) if sweep.point_key(p) not in finished]

    monkeypatch.setattr(f, "next_batch", next_batch)
    t = threading.Thread(target=f.run_sweep, args=(tmp_path,), kwargs={"jobs": jobs, "runner": runner})
    t.start()
    t.join(30)
    assert not t.is_alive(), "run_sweep did not end"
    return [r["key"] for r in sweep.read_results(f.sweep_file(tmp_path), numeric=False)]


def test_a_free_worker_takes_the_next_point_while_another_still_runs(tmp_path, monkeypatch):
    # A (stiff) and B (cheap) are offered; C only once B has finished. With two workers C must
    # start while A still runs: A's run waits for C's start (it would wait its whole 10 s, and
    # record that C never came, if the next point were decided only after the batch {A, B} ended)
    import threading
    A, B, C = (f.point(0.1, 0.60, 1e9, SEEDS[0]), f.point(0.2, 0.40, 1e7, SEEDS[0]),
               f.point(0.2, 0.40, 1e7, SEEDS[1]))
    kA, kB, kC = (sweep.point_key(p) for p in (A, B, C))
    c_started, seen = threading.Event(), {}

    def runner(point, workdir):
        k = sweep.point_key({n: point[n] for n in A})
        seen.setdefault(k, 0)
        seen[k] += 1
        if k == kC:
            c_started.set()
        if k == kA:
            seen["C during A"] = c_started.wait(10)
        return {"etar": 10.0, "ncontact": 1000.0, "ncollapsed": 0.0}

    keys = _scheduled(tmp_path, monkeypatch, lambda done: [B, A] + ([C] if kB in done else []), runner, 2)
    assert seen["C during A"]
    assert sorted(keys) == sorted([kA, kB, kC])       # each once (A and C end in either order)
    assert all(seen[k] == 1 for k in (kA, kB, kC))


def test_the_sweep_ends_when_nothing_runs_and_nothing_is_left(tmp_path, monkeypatch):
    # one point in all, two workers: the idle one waits for it, then both end
    A = f.point(0.3, 0.45, 1e7, SEEDS[0])
    keys = _scheduled(tmp_path, monkeypatch, lambda done: [A], lambda p, wd: {"etar": 5.0}, 2)
    assert keys == [sweep.point_key(A)]


def test_a_failed_point_stops_the_sweep_without_running_it_again(tmp_path, monkeypatch):
    from lubrough.sweep.common import PointError
    A, B = f.point(0.3, 0.45, 1e7, SEEDS[0]), f.point(0.3, 0.50, 1e7, SEEDS[0])
    calls = []

    def runner(point, workdir):
        calls.append(point["phi"])
        raise PointError("LAMMPS stopped")

    assert _scheduled(tmp_path, monkeypatch, lambda done: [A, B], runner, 1) == []
    assert calls == [0.45]          # not again, and B not started after the failure
    errors = f.sweep_file(tmp_path).with_name(f.sweep_file(tmp_path).name + ".errors.jsonl")
    assert "LAMMPS stopped" in errors.read_text()


def test_where_contacts_dominate_counts_rigid_rough_points_only():
    # lubrication above contacts in syy at phi 0.40 (rigid-rough) and at 0.60, whose gaps collapse:
    # the limit is 0.40's phi/phi_m; the collapsed point, where the regularised lubrication of the
    # collapsed gaps carries the stress, does not move it
    def entry(phi, lub_wins, rigid):
        parts = {"sxxC": 2.0, "sxxL": 1.0, "syyC": -2.0, "syyL": -3.0 if lub_wins else -1.0,
                 "szzC": -2.0, "szzL": -1.0}
        return ({"phi_solid": phi}, 1e7, rigid, [parts])
    stats = {0.40: entry(0.40, True, True), 0.50: entry(0.50, False, True), 0.60: entry(0.60, True, False)}
    assert fs.contact_dominance_limit(stats, 0.64) == pytest.approx(0.40 / 0.64)
    del stats[0.40]
    assert fs.contact_dominance_limit(stats, 0.64) is None


def _runs(seed, steps):
    """{k~: {seed: row}} of one packing with (k~, collapsed fraction, eta_r) runs."""
    return {k: {seed: {"ncollapsed": 1000.0 * frac, "ncontact": 1000.0, "etar": eta, "kappa": k}}
            for k, frac, eta in steps}


def test_a_packing_whose_collapse_stays_while_eta_grows_as_k_is_stiffness_bound():
    s = SEEDS[0]
    # mu 0's phi 0.6607 (first packing): 0.957 -> 0.950 collapsed and eta_r x2.6 from 1e8 to 3e8
    assert f.stiffness_bound(_runs(s, [(1e8, 0.957, 6.11e4), (3e8, 0.950, 1.59e5)]))
    # mu 0.5's phi 0.57 from 1e6 to 1e7: the fraction fell by a third (it went on to rigid-rough)
    assert not f.stiffness_bound(_runs(s, [(1e6, 0.823, 479.0), (1e7, 0.551, 2.1e3)]))
    # a fraction that stays but an eta_r that settles (d ln eta / d ln k~ 0.09): not bound
    assert not f.stiffness_bound(_runs(s, [(1e8, 0.50, 1e4), (3e8, 0.49, 1.1e4)]))
    # below 1 % collapsed, one run only, or another packing's runs: not bound
    assert not f.stiffness_bound(_runs(s, [(1e8, 0.0099, 1e4), (3e8, 0.0098, 3e4)]))
    assert not f.stiffness_bound(_runs(s, [(3e8, 0.9, 3e4)]))
    assert not f.stiffness_bound(_runs(SEEDS[1], [(1e8, 0.957, 6.11e4), (3e8, 0.950, 1.59e5)]))
    # d ln f / d ln k~ and d ln eta_r / d ln k~ over the last step, by hand
    fe, ee = f.last_step({1e8: _runs(s, [(1e8, 0.4, 100.0)])[1e8][s], 1e9: _runs(s, [(1e9, 0.2, 1000.0)])[1e9][s]})
    assert (fe, ee) == (pytest.approx(math.log(0.5) / math.log(10.0)), pytest.approx(1.0))


def test_a_stiffness_bound_phi_stops_climbing_and_the_bisection_starts(tmp_path):
    # as test_the_rigid_rough_limit_is_bracketed_and_bisected, but the least dense phi near phi_m
    # stalls on its first step up (collapsed 40 % then 39 %, eta_r 400 then 3.1e3 from 3e7 to 1e8):
    # it is jammed there, below the ladder's top, and the sweep bisects at once
    mu = 0.3
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    near = f.next_batch(tmp_path, (mu,))
    low = min(p["phi"] for p in near)
    write(tmp_path, near, collapsed=lambda p: 0.4)
    (climb,) = [p for p in f.next_batch(tmp_path, (mu,)) if p["seed"] == SEEDS[0]]
    assert climb["phi"] == low and climb["kappa"] < f.LADDER[-1]
    write(tmp_path, [climb], phim=0.5805, collapsed=lambda p: 0.39)
    found = f.collect(tmp_path)
    assert f.stiffness_bound(found[(mu, low)])
    limit = f.rigid_limit(found, mu, f.phis_of(found, mu)[0])
    assert limit["jammed"] == low and limit["next"] == round(0.5 * (0.55 + low), 4)
    batch = f.next_batch(tmp_path, (mu,))
    assert not [p for p in batch if p["phi"] >= low]
    assert [p["phi"] for p in batch if p["seed"] == SEEDS[0]] == [limit["next"]]


def test_a_stiffness_bound_packing_of_a_rigid_rough_phi_climbs_no_further(tmp_path):
    # stage 1 and 2 rigid-rough on the first packing (rigid at 3e8 at 0.98 phi_m). There, a second
    # packing 40 % collapsed at 3e8, its only run, climbs to 1e9; one that ran at 1e8 and 3e8 and
    # stalled (41 % then 40 % collapsed, eta_r 1.4e6 then 8.6e6) climbs no further
    mu, phi = 0.2, round(0.98 * 0.60, 4)
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    write(tmp_path, f.next_batch(tmp_path, (mu,)))
    write(tmp_path, f.next_batch(tmp_path, (mu,)),
          collapsed=lambda p: 0.4 if (p["phi"], p["seed"]) == (phi, SEEDS[1]) else 0.0)
    (up,) = [p for p in f.next_batch(tmp_path, (mu,)) if p["phi"] == phi]
    assert (up["seed"], up["kappa"]) == (SEEDS[1], 1e9)
    # a stiffness-bound first step of that packing (its runs at 1e8 and 3e8 instead): no 1e9 run
    tmp2 = tmp_path / "bound"
    tmp2.mkdir()
    write(tmp2, f.next_batch(tmp2, (mu,)))
    write(tmp2, f.next_batch(tmp2, (mu,)))
    first = f.next_batch(tmp2, (mu,))
    write(tmp2, [p for p in first if (p["phi"], p["seed"]) != (phi, SEEDS[1])])
    write(tmp2, [f.point(mu, phi, 1e8, SEEDS[1])], phim=0.5885, collapsed=lambda p: 0.41)
    write(tmp2, [f.point(mu, phi, 3e8, SEEDS[1])], phim=0.5882, collapsed=lambda p: 0.40)
    runs = f.collect(tmp2)[(mu, phi)]
    assert f.stiffness_bound(runs, SEEDS[1])
    assert not [p for p in f.next_batch(tmp2, (mu,)) if p["phi"] == phi]
    assert not fs.sweep_stats(tmp2)[mu][phi][2]        # the point stays not rigid-rough


def test_a_core_that_would_wait_for_a_climbing_midpoint_runs_the_next_one_below_it(tmp_path):
    # stage 1 Maron-Pierce at phi_m 0.66: the least dense phi near it (0.627) stays collapsed up to
    # the ladder's top and the sweep bisects [0.55, 0.627]. The midpoint, 0.5885, is collapsed at
    # its start: while it climbs, the batch ends with the midpoint of [0.55, 0.5885], the next
    # bisection should the climb end collapsed
    mu = 0.3
    write(tmp_path, f.next_batch(tmp_path, (mu,)), phim=0.66)
    near = f.next_batch(tmp_path, (mu,))
    low = float(min(p["phi"] for p in near))        # as the table gives it back (numpy rounds half to even)
    write(tmp_path, near, phim=0.66, collapsed=lambda p: 0.4)
    for k in [k for k in f.LADDER if k > near[0]["kappa"]]:
        write(tmp_path, [f.point(mu, low, k, SEEDS[0])], phim=0.66, collapsed=lambda p: 0.4)
    mid = round(0.5 * (0.55 + low), 4)
    (start,) = [p for p in f.next_batch(tmp_path, (mu,)) if p["seed"] == SEEDS[0]]
    assert start["phi"] == mid                               # no point ahead before the midpoint runs
    write(tmp_path, [start], phim=0.66, collapsed=lambda p: 0.2)
    found = f.collect(tmp_path)
    limit = f.rigid_limit(found, mu, f.phis_of(found, mu)[0])
    ahead = round(0.5 * (0.55 + mid), 4)
    assert (limit["jammed"], limit["climbing"], limit["below"], limit["ahead"]) == (low, mid, 0.55, ahead)
    batch = f.next_batch(tmp_path, (mu,))
    pm = f.first_phim(found, mu)
    assert [(p["phi"], p["seed"]) for p in batch if p["seed"] == SEEDS[0]] == [(mid, SEEDS[0]), (ahead, SEEDS[0])]
    assert batch[-1] == f.point(mu, ahead, f.start_kappa(ahead / pm), SEEDS[0])   # after every other point
    # the point ahead rigid-rough: the climb's bracket is now [ahead, mid], still wider than 0.01,
    # so the next point ahead is its midpoint; the climb goes on, not gated by the denser phi
    write(tmp_path, [batch[-1]], phim=0.66)
    found = f.collect(tmp_path)
    limit = f.rigid_limit(found, mu, f.phis_of(found, mu)[0])
    assert (limit["below"], limit["climbing"], limit["ahead"]) == (ahead, mid, round(0.5 * (ahead + mid), 4))
    firsts = [p["phi"] for p in f.next_batch(tmp_path, (mu,)) if p["seed"] == SEEDS[0]]
    assert firsts == [mid, limit["ahead"]]
    # a bracket no wider than 0.01 below the climb: nothing ahead
    assert f.rigid_limit(found, mu, [0.55, round(0.55 + 0.01, 4), low])["ahead"] is None
