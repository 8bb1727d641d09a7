"""Rows of the figure table (lubrough.campaigns.figures) written from small tables with known
content: the resuspended height against A and the Re_p inset."""

from lubrough import sbm
from lubrough.campaigns import figures

HEIGHT = """A,h_h0,Rep,ycm,ycm_err,source
0.2,1.25,0.003,9.0,0.03,vorticity direction (N = 1000)
0.4,1.35,0.003,,,vorticity direction (N = 1000)
0.2,1.2,0.003,9.0,0.03,vorticity direction (inertia; N = 1000)
0.2,1.26,0.05,9.5,0.04,vorticity direction (inertia; N = 1000)
0.2,1.23,0.02,9.05,0.04,vorticity direction (inertia; N = 1000)
0.2,1.22,0.01,9.09,0.04,vorticity direction (inertia; N = 1000)
"""


def test_height_rows(tmp_path):
    assert figures.height_rows(tmp_path) == []
    (tmp_path / "height.csv").write_text(HEIGHT)
    (text, verdict), (inset, iverdict) = figures.height_rows(tmp_path)
    # the vorticity runs against the Leighton & Acrivos model for their bed's packing 0.5. The same
    # particle volume and Sh at the packing 0.58 of references.md §1.6 has h0 0.5/0.58 as high and
    # A 0.58/0.5 as large: A 0.2 -> 0.232 lies between the table's 0.1 (1.301) and 0.3 (1.442),
    # A 0.4 -> 0.464 between 0.3 and 1.0 (1.656), and h/h0 at 0.5 is 0.5/0.58 of those; here 1.25
    # at 0.2 and 1.35 at 0.4 are within 10 % of the model
    la02, la04 = (sbm.leighton_acrivos_height(A, phi0=0.5)[0] for A in (0.2, 0.4))
    k = 0.5 / 0.58
    assert 1.301 * k < la02 < 1.442 * k < la04 < 1.656 * k
    assert verdict == "agree"
    assert text.startswith(f"h/h0 1.250 at A 0.2 (vorticity direction (N = 1000); {1.25 / la02:.3f} x the LA model); "
                           f"1.350 at A 0.4 (vorticity direction (N = 1000); {1.35 / la04:.3f} x the LA model)")
    # the inset's runs in order of Re_p, each against the smallest
    assert "Re_p 0.003, 0.01, 0.02, 0.05: h/h0 1.200, 1.220, 1.230, 1.260 (+1.7%, +2.5%, +5.0% against" in inset
    # mean heights: +0.09 over sqrt(0.03^2 + 0.04^2) = 0.05 is +1.8 sigma; +0.05 is 1.0;
    # +0.5 is 10 sigma: the onset is Re_p 0.05, above the paper's 1e-2
    assert "+1.0% (+1.8 sigma), +0.6% (+1.0 sigma), +5.6% (+10.0 sigma)" in inset
    assert "raised beyond 2 sigma from Re_p 0.05" in inset and iverdict == "disagree"
    (tmp_path / "height.csv").write_text(HEIGHT.replace("9.09,0.04", "9.2,0.04"))
    inset, iverdict = figures.height_rows(tmp_path)[1]
    assert "from Re_p 0.01" in inset and iverdict == "agree"
    (tmp_path / "height.csv").write_text(HEIGHT.replace("9.5,0.04", "9.05,0.04"))
    inset, iverdict = figures.height_rows(tmp_path)[1]
    assert "no lift beyond 2 sigma at any Re_p run" in inset and iverdict == "disagree"
    # rows of an older table without the mean heights: no verdict
    old = "\n".join(",".join(c for k, c in enumerate(l.split(",")) if k not in (3, 4)) for l in HEIGHT.splitlines())
    (tmp_path / "height.csv").write_text(old + "\n")
    assert figures.height_rows(tmp_path)[1][1] == "—"


def _done(scene, sh, profile, vs_shear, comp=3):
    """A finished point as resusp_large.large_results gives it (the ratio and its text)."""
    ratio = None if vs_shear.startswith("n/a") else float(vs_shear.split()[0])
    return {"scene": scene, "Sh": sh, "strain": 32.0, "comp": comp, "hh0": 1.4, "profile": profile,
            "vs_shear": vs_shear, "shear_ratio": ratio}


def test_profiles_row_needs_every_point_steady():
    assert figures.profiles_row([]) is None
    done = [_done("vorticity", 0.5, "steady (chi2 20 over 30 bins, p 0.9)", "1.10 (phi 0.40 … 0.49)")]
    text, verdict = figures.profiles_row(done)
    assert verdict == "agree" and "vorticity Sh 0.5 after 32 strain units: steady" in text
    done.append(_done("vorticity", 1.0, "developing (chi2 117 over 28 bins, p 1e-12)", "n/a (no overlap in phi)"))
    assert figures.profiles_row(done)[1] == "disagree"


def test_profile_vs_shear_row_within_25_percent():
    done = [_done("vorticity", 0.5, "steady", "1.10 (phi 0.40 … 0.49)"),
            _done("vorticity", 1.0, "steady", "n/a (no overlap in phi)")]
    text, verdict = figures.profile_vs_shear_row(done)
    assert verdict == "agree" and "Sh 0.5: 1.10" in text and "Sh 1" not in text   # n/a: left out
    done.append(_done("gradient", 0.5, "steady", "0.70 (phi 0.41 … 0.46)", comp=2))
    text, verdict = figures.profile_vs_shear_row(done)
    assert verdict == "disagree" and "gradient (eta_22) Sh 0.5: 0.70" in text
    assert figures.profile_vs_shear_row(done[1:2]) is None


def test_vanish_row_against_the_papers_lowest_phi():
    assert figures.vanish_row({}) is None

    def fr(e22_low, e33_low):
        rows = {0.35: {"eta22": e22_low[0], "eta22_err": e22_low[1], "eta33": e33_low[0], "eta33_err": e33_low[1]},
                0.45: {"eta22": 8.0, "eta22_err": 0.2, "eta33": 5.0, "eta33_err": 0.1}}
        return {0.5: (0.58, rows)}

    text, verdict = figures.vanish_row(fr((1.6, 0.08), (0.6, 0.03)))
    assert verdict == "disagree"
    assert text == ("mu 0.5: eta_22 nonzero at every phi run (from 0.35, phi/phi_m 0.60), "
                    "eta_33 nonzero at every phi run (from 0.35, phi/phi_m 0.60)")
    # eta_33 within 2 standard errors of zero at 0.35 (0.1 < 2 x 0.06): it vanishes in the paper's range
    text, verdict = figures.vanish_row(fr((1.6, 0.08), (0.1, 0.06)))
    assert verdict == "agree" and "eta_33 zero within 2 sigma up to phi 0.35 (phi/phi_m 0.60)" in text


def test_height_rows_against_the_la_model(tmp_path):
    # a vorticity run 20 % above the model disagrees; a gradient run is not compared
    la = sbm.leighton_acrivos_height(0.2, phi0=0.5)[0]
    (tmp_path / "height.csv").write_text("A,h_h0,Rep,ycm,ycm_err,source\n"
                                         f"0.2,{1.2 * la!r},0.003,,,vorticity direction (N = 1000)\n"
                                         "0.2,1.03,0.003,,,gradient direction (N = 1000)\n")
    (text, verdict), = figures.height_rows(tmp_path)
    assert verdict == "disagree" and "1.200 x the LA model" in text and text.count("LA model") == 1
    (tmp_path / "height.csv").write_text("A,h_h0,Rep,source\n0.2,1.03,0.003,gradient direction (N = 1000)\n")
    assert figures.height_rows(tmp_path)[0][1].startswith("—")
    done = [dict(_done("vorticity", 0.5, "steady", "n/a"), A=0.2, hh0=1.05 * la),
            dict(_done("gradient", 0.5, "steady", "n/a", comp=2), A=0.2, hh0=1.7)]
    text, verdict = figures.large_height_row(done)
    assert verdict == "agree" and "(vorticity, Sh 0.5, A 0.2: 1.050 x the LA model)" in text
    assert "h/h0 1.700 (gradient, Sh 0.5)" in text


def test_nearby_phi_print_apart():
    assert [figures._phi(p) for p in (0.4, 0.35, 0.55, 0.5453, 0.6225)] == ["0.40", "0.35", "0.55", "0.5453", "0.6225"]


def test_viscosity_row_leaves_out_points_that_are_not_rigid_rough():
    from lubrough import correlations as corr
    rows = {phi: {"eta22": float(corr.chevremont_eta22(phi, phim=0.58)) * 1.1,
                  "eta33": float(corr.chevremont_eta33(phi, phim=0.58)) * 1.1, "ncontact": 100.0, "ncollapsed": 0.0}
            for phi in (0.40, 0.45, 0.50, 0.53)}
    text, verdict = figures.viscosity_row(rows, "set")
    assert verdict == "agree" and "largest deviation 10% over phi 0.40, 0.45, 0.50, 0.53" in text
    # a dense point whose contacts collapse (2 %) and whose eta is far above the fit: left out, named
    rows[0.54] = {"eta22": 1e5, "eta33": 1e5, "ncontact": 100.0, "ncollapsed": 2.0}
    text, verdict = figures.viscosity_row(rows, "set")
    assert verdict == "agree" and "(not rigid-rough, left out: phi 0.54)" in text
    # the friction sweep's means carry the point's own flag (every packing rigid-rough)
    rows[0.54] = {"eta22": 1e5, "eta33": 1e5, "rigid": True}
    assert figures.viscosity_row(rows, "set")[1] == "disagree"


def test_phim_row_fits_the_rigid_rough_points_only():
    rows = {phi: {"etar": (1.0 - phi / 0.58) ** -2, "ncontact": 100.0, "ncollapsed": 0.0} for phi in (0.40, 0.45, 0.50)}
    rows[0.57] = {"etar": 10.0, "ncontact": 100.0, "ncollapsed": 30.0}     # collapsed: a softer eta_r
    text, verdict = figures.phim_row(rows, "set")
    assert verdict == "agree" and "phi_m 0.580" in text and "left out: phi 0.57" in text


def test_collapse_row_says_when_the_error_straddles_the_criterion():
    text, verdict = figures.collapse_row((0.15, 1.4, 0.5, 4, 0.01))     # ln 1.25 = 0.223
    assert verdict == "agree" and "0.150 ± 0.010" in text and "not decided" not in text
    text, verdict = figures.collapse_row((0.23, 1.4, 0.5, 4, 0.02))
    assert verdict == "disagree" and "not decided" in text
    assert figures.collapse_row((0.20, 0.19, 0.5, 4, 0.01))[1] == "disagree"  # no better than at the same phi


def test_mu_outside_the_papers_range_is_shown_not_judged():
    fr = {0.0: (0.66, {}), 0.1: (0.65, {}), 0.5: (0.58, {})}
    paper, ext = figures.split_by_paper_mu(fr)
    assert sorted(paper) == [0.1, 0.5] and sorted(ext) == [0.0]
    (text, verdict), none = figures.extension([("mu 0 (N 1000): lambda_3 - fit +0.11", "disagree"), None])
    assert verdict == figures.NOT_JUDGED and text.endswith("[extension]") and none is None


def test_split_row_judges_the_rigid_rough_points():
    # lambda_i = sigma_ii / sigma_22 (sigma_22 = -3 < 0): lambda_1^L > 0, lambda_2^L, lambda_3^L < 0
    good = {"sxxC": -3.0, "sxxL": -0.5, "syyC": -4.0, "syyL": 1.0, "szzC": -3.0, "szzL": 0.5,
            "ncontact": 100.0, "ncollapsed": 0.0}
    rows = {0.40: dict(good), 0.50: dict(good)}
    assert figures.split_row(rows, "set")[1] == "agree"
    rows[0.56] = dict(good, sxxL=0.5, ncollapsed=30.0)         # collapsed: left out, named
    text, verdict = figures.split_row(rows, "set")
    assert verdict == "agree" and "left out: phi 0.56 (30%)" in text
    rows[0.55] = dict(good, sxxL=0.5, ncollapsed=0.4)           # rigid-rough with lambda_1^L < 0
    text, verdict = figures.split_row(rows, "set")
    assert verdict == "disagree" and "except at phi 0.55 (0.40% collapsed)" in text


def test_viscosity_row_takes_the_per_packing_ratios_at_their_phi_m():
    ones = {"eta22": (1.0, 0.0), "eta33": (1.0, 0.0)}
    rows = {phi: {"eta22": 1e4, "eta33": 1e4, "vs_paper": ones, "vs_paper_phim": 0.60} for phi in (0.40, 0.45, 0.50)}
    assert figures.viscosity_row(rows, "set", phim=0.60)[1] == "agree"       # per packing on the fit
    assert figures.viscosity_row(rows, "set", phim=0.58)[1] == "disagree"    # another phi_m: the means
