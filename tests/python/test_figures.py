"""Rows of the figure table (lubrough.campaigns.figures) written from small tables with known
content: the resuspended height against A and the Re_p inset."""

from lubrough.campaigns import figures

HEIGHT = """A,h_h0,Rep,source
0.2,1.25,0.003,vorticity direction (N = 1000)
0.4,1.5,0.003,vorticity direction (N = 1000)
0.2,1.2,0.003,vorticity direction (inertia; N = 300)
0.2,1.26,0.05,vorticity direction (inertia; N = 300)
0.2,1.23,0.02,vorticity direction (inertia; N = 300)
"""


def test_height_row(tmp_path):
    assert figures.height_row(tmp_path) is None
    (tmp_path / "height.csv").write_text(HEIGHT)
    text, verdict = figures.height_row(tmp_path)
    assert verdict == "—"          # no experiments' points to judge against
    assert text.startswith("h/h0 1.250 at A 0.2 (vorticity direction (N = 1000)); 1.500 at A 0.4")
    # the inset's runs in order of Re_p, each against the smallest
    assert "Re_p 0.003, 0.02, 0.05: 1.200, 1.230, 1.260 (+2.5%, +5.0% against Re_p 0.003; N = 300)" in text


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
