"""The solid volume fraction of in.shear's packings (lubrough.campaigns.packing): the mean and
scatter of (1 + s X)^3 against a direct sample, the parser of in.shear's line, and the report
section from a measured table."""

import csv

import numpy as np
import pytest

from lubrough.campaigns import packing


def test_mean_and_scatter_of_the_cubed_radii_against_a_sample():
    rng = np.random.default_rng(7)
    y = (1.0 + packing.SPREAD * rng.standard_normal((4000, 1000))) ** 3
    assert packing.expected_ratio() == pytest.approx(1.0075, abs=1e-12)
    assert y.mean() == pytest.approx(packing.expected_ratio(), abs=2e-4)
    # the spread of the sample means of 1000 spheres: 3 x 0.05 / sqrt(1000) to leading order
    assert y.mean(axis=1).std() == pytest.approx(packing.ratio_scatter(1000), rel=0.05)
    assert packing.ratio_scatter(1000) == pytest.approx(3 * 0.05 / np.sqrt(1000), rel=0.01)


def test_the_line_in_shear_prints_is_parsed():
    out = ("Steady shear, phi = 0.50, mu = 0.5, N = 300, averaged over the last half of 1.5 strain units\n"
           "  solid volume fraction of the drawn radii = 0.50221 (phi sizes the box with the mean radius)\n")
    assert packing.parse(out) == 0.50221
    assert packing.parse("no such line") is None


def test_section_from_a_measured_table(tmp_path):
    assert "not measured" in "\n".join(packing.packing_section(tmp_path))
    with open(packing.packing_file(tmp_path), "w", newline="") as fh:
        w = csv.DictWriter(fh, packing.FIELDS)
        w.writeheader()
        for seed, r in ((1, 1.0075), (2, 1.0175)):
            w.writerow({"seed": seed, "N": 1000, "nprocs": 1, "phi": 0.5, "phi_solid": 0.5 * r, "ratio": r})
    text = "\n".join(packing.packing_section(tmp_path))
    assert "| 1 | 1000 | 1 | 1.00750 | +0.0 |" in text
    assert f"| 2 | 1000 | 1 | 1.01750 | {0.01 / packing.ratio_scatter(1000):+.1f} |" in text
    assert "differ by 1.00 %" in text


def test_points_that_follow_the_fit_at_their_solid_phi_have_zero_merit_there():
    from lubrough import correlations as corr
    ratio = 1.009
    rows = {phi: {"eta22": float(corr.chevremont_eta22(ratio * phi)),
                  "eta33": float(corr.chevremont_eta33(ratio * phi))} for phi in (0.40, 0.45, 0.50, 0.53)}
    at_solid, at_nominal = packing._merit_at(rows, ratio), packing._merit_at(rows, 1.0)
    assert at_solid[0] == pytest.approx(0.0, abs=1e-12)
    assert at_nominal[0] > 0.05                       # the nominal phi put them above the fit
    assert at_solid[2] == pytest.approx([ratio * p for p in sorted(rows)])


def test_solid_phi_of_a_point_is_the_mean_over_its_measured_packings():
    from lubrough.campaigns import common, convention
    ratios = {(1, 1000, 1): 1.01, (2, 1000, 1): 1.02, (1, 10000, 2): 1.005}
    rows = [{"phi": "0.5", "seed": "1", "N": "1000"}, {"phi": "0.5", "seed": "2", "N": "1000"}]
    assert common.solid_phi(rows, ratios) == pytest.approx(0.5 * 1.015)
    assert common.row_solid_phi({"phi": 0.5, "seed": 1, "N": 10000}, ratios, nprocs=2) == pytest.approx(0.5025)
    # a packing not measured (or the other rank count): no solid phi, the point stays at its nominal one
    assert common.solid_phi(rows + [{"phi": "0.5", "seed": "3", "N": "1000"}], ratios) is None
    assert common.row_solid_phi({"phi": 0.5, "seed": 1, "N": 10000}, ratios) is None
    assert convention.phi_of(0.5, {"phi_solid": None}) == 0.5


def test_the_convention_merit_is_taken_at_the_solid_phi():
    from lubrough import correlations as corr
    from lubrough.campaigns import convention
    ratio = 1.008
    stats = {phi: {"eta22": (float(corr.chevremont_eta22(phi * ratio)),),
                   "eta33": (float(corr.chevremont_eta33(phi * ratio)),), "phi_solid": phi * ratio}
             for phi in (0.40, 0.45, 0.50, 0.53, 0.55)}
    m = convention.merit(stats)
    assert m[0] == pytest.approx(0.0, abs=1e-12)
    # 0.55 x 1.008 = 0.5544 is beyond 0.95 x 0.58 = 0.551: out of the window at its solid phi
    assert m[2] == pytest.approx([p * ratio for p in (0.40, 0.45, 0.50, 0.53)])


def test_each_packing_meets_the_fit_at_its_own_solid_phi():
    # three packings of one nominal phi 0.55 whose eta follow the paper's fits exactly at their own
    # solid phi (ratios 1.002 to 1.016, as in.shear's at N = 1000): per packing they are on the fit;
    # their mean, set at their mean solid phi, is not (the fits are convex near phi_m)
    from lubrough import correlations as corr
    from lubrough.campaigns import convention
    ratios = {(1, 1000, 1): 1.002, (2, 1000, 1): 1.006, (3, 1000, 1): 1.016}
    rows = [{"phi": 0.55, "seed": s, "N": 1000, "eta11": 1.0, "ncontact": 1.0, "ncollapsed": 0.0, "n_samples": 10,
             "n_discarded": 0, "strain": 1.0, "wall_s": 1.0, "etar": 10.0,
             "eta22": float(corr.chevremont_eta22(0.55 * ratios[(s, 1000, 1)])),
             "eta33": float(corr.chevremont_eta33(0.55 * ratios[(s, 1000, 1)]))} for s in (1, 2, 3)]
    s = convention.point_stats(rows, ratios)
    for q in ("eta22", "eta33"):
        assert s["vs_paper"][q][0] == pytest.approx(1.0, abs=1e-12)
        assert convention.to_paper(0.55, s, q) == pytest.approx(1.0, abs=1e-12)
        fit = corr.chevremont_eta22 if q == "eta22" else corr.chevremont_eta33
        assert s[q][0] / float(fit(s["phi_solid"])) > 1.01      # the mean at the mean solid phi
    # without the ratios: no per-packing comparison, the mean at the nominal phi
    s = convention.point_stats(rows, {})
    assert s["vs_paper"] is None and convention.to_paper(0.55, s, "eta22") > 1.1


def test_a_resuspension_run_takes_the_h0_of_its_drawn_bed(tmp_path):
    import numpy as np
    from lubrough.campaigns import common, resusp
    row = {"input": "examples/in.resusp.vorticity", "N": "1000", "Lxz": "25.560386", "h0": "12.8228",
           "Sh": "0.5"}
    key = common.bed_key(row)
    assert key == ("vorticity", 1000, 25.560386, 1, "bed", 0.2)
    assert common.bed_key(dict(row, N="10000"))[3] == 2          # N = 10^4 ran on 2 ranks
    assert common.bed_key(dict(row, input="examples/in.resusp.gradient", start="suspension"))[4] == "suspension"
    assert common.bed_key({k: v for k, v in row.items() if k != "Lxz"}) is None
    assert packing.parse_bed("  h0 of the drawn radii = 12.99991 (a bed at phi0 0.50 ...)") == 12.99991
    # a profile uniform at 0.5 up to 13 above the floor top (y = 2): h = 13
    y = np.linspace(2.05, 29.95, 280)
    entry = {"row": row, "y": y, "phi": np.where(y - 2.0 < 13.0, 0.5, 0.0)}
    h, hh, h0 = resusp._height(entry)
    assert h0 == 12.8228 and hh == pytest.approx(h / 12.8228)
    h, hh, h0 = resusp._height(entry, {key: 13.1})
    assert h0 == 13.1 and hh == pytest.approx(h / 13.1)


def test_a_row_without_its_seed_has_no_solid_phi():
    from lubrough.campaigns import common
    assert common.row_solid_phi({"phi": 0.5, "N": 1000}, {(4928, 1000, 1): 1.006}) is None
