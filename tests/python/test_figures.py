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
