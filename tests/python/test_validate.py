"""Smoke test of the validation command (tools/lubrough-validate --quick): it runs tiny versions of
every scene and writes the report with its tables and plots. The physics of the tiny runs is not
meaningful; what is checked is that the pipeline (sweeps, profile analysis, plots, report) works."""

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np

from lubrough.campaigns import common

REPO = Path(__file__).resolve().parents[2]


def test_quick_validation_writes_report(tmp_path):
    res = subprocess.run([sys.executable, str(REPO / "tools" / "lubrough-validate"), "--quick",
                          "--out", str(tmp_path)], capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    text = (tmp_path / "validation.md").read_text()
    assert "## Homogeneous simple shear" in text and "## Viscous resuspension" in text
    shear = text.split("## Homogeneous simple shear")[1].split("\n## ")[0]
    rows = [l for l in shear.splitlines() if l.startswith("| yes |") or l.startswith("| no |")]
    assert len(rows) == 4
    # the paper-scale part: one checkpointed point per rolling convention, its row in the table
    paper = text.split("## Homogeneous shear at the paper's settings")[1].split("\n## ")[0]
    prow = [l for l in paper.splitlines() if l.startswith(("| yes | 150 |", "| no | 150 |"))]
    assert len(prow) == 2, paper
    assert "core-hours" in paper
    for rolling in ("yes", "no"):
        rows = list(csv.DictReader(open(tmp_path / "validation" / f"paper_shear_rolling_{rolling}.csv")))
        assert len(rows) == 1 and float(rows[0]["resumes"]) == 0
        assert float(rows[0]["etar_err_si"]) > 0.0 and float(rows[0]["etar_g"]) >= 1.0 - 1e-9
        wd = Path(rows[0]["workdir"])
        wd = wd if wd.is_absolute() else REPO / wd
        assert not list(wd.glob("ckpt.*.restart")) and (wd / "final.restart").is_file()
    assert "## Cross-check with Yade" in text               # opt-in part: the section says so
    # one setting for every scene: the shear at the resuspension setting, its row and its table
    same = text.split("## One setting for every scene")[1].split("\n## ")[0]
    assert len([l for l in same.splitlines() if l.startswith("| 150 | 0.45 |")]) == 1, same
    assert (tmp_path / "validation" / "shear_resusp_setting_mean.csv").is_file()
    forcing = text.split("## Gradient-direction resuspension: the forcing")[1].split("\n## ")[0]
    frows = [l for l in forcing.splitlines() if l.startswith("| 200 | 0.02 |")]
    assert len(frows) == 2 and "| bed |" in frows[0] and "| suspension |" in frows[1]
    # the group that records the mean-height series: its row, and the series' columns in its file
    lrows = [l for l in forcing.splitlines() if l.startswith("| 150 | 0.02 | suspension |")]
    assert len(lrows) == 1 and "| 2, 1e+07 |" in lrows[0], forcing
    long_rows = list(csv.DictReader(open(tmp_path / "validation" / "gradient_forcing_paper_setting_s32.csv")))
    assert len(long_rows) == 1 and "ycm_g" in long_rows[0] and 0.0 < float(long_rows[0]["ycm"]) < 1e3
    # the inertia check (part paper-shear-inertia): the same packing at St = Re_p = 1e-2, 3e-2, k~ 3e6
    inertia = text.split("\n## Inertia and stiffness with several packings")[1].split("\n## ")[0]
    for setting in ("St 0.01", "St 0.03", "k~ 3e6"):
        rows = [l for l in inertia.splitlines() if l.startswith(f"| 0.45 | {setting} | 1 |")]
        assert len(rows) == 1, inertia
    assert "## The paper's headline" in text
    for png in ("viscosities_rolling_yes.png", "ratios_rolling_no.png", "profiles.png",
                "height.png", "height_series.png", "resusp_vs_shear_22.png",
                "resusp_vs_shear_33.png"):
        assert (tmp_path / "validation" / png).stat().st_size > 1000, png
    # the resuspension table: gradient and vorticity rows, and the inertia rows at raised Re_p
    resusp = [l for l in text.splitlines() if l.startswith("| 150 |")]
    assert any("| gradient |" in l for l in resusp) and any("| vorticity |" in l for l in resusp)
    assert any("| 0.02 |" in l.split("| vorticity |")[1] for l in resusp if "| vorticity |" in l)
    # the vorticity scene at the paper-scale setting (part resusp-paper-setting) has its own row
    assert any("| vorticity (cutoff 2, k~ 1e+07) |" in l for l in resusp), resusp


def test_window_inefficiency_of_an_ar1_height_series():
    # the windows' statistical inefficiency from a finely sampled mean-height series: an AR(1)
    # series of lag-one correlation rho per sample has g = (1 + rho) / (1 - rho) samples; windows
    # of 10 samples then count about g / 10 windows per independent sample (never below 1), and a
    # drift of the height does not lengthen the correlation time it reports
    rng = np.random.default_rng(7)
    rho, n, spacing = 0.95, 40000, 100
    x = np.empty(n)
    x[0] = rng.normal()
    for i in range(1, n):
        x[i] = rho * x[i - 1] + np.sqrt(1 - rho * rho) * rng.normal()
    steps = spacing * np.arange(n)
    g_exact = (1 + rho) / (1 - rho)                       # 39 samples
    g = common.window_inefficiency(np.column_stack([steps, 10.0 + x]), 10 * spacing)
    assert abs(g - g_exact / 10) < 0.25 * g_exact / 10
    drifting = np.column_stack([steps, 10.0 + x + 5.0 * steps / steps[-1]])
    assert abs(common.window_inefficiency(drifting, 10 * spacing) - g) < 0.05 * g
    assert common.window_inefficiency(np.column_stack([steps, 10.0 + x]), 1000 * spacing) == 1.0


def test_bins_inefficiency_of_correlated_windows():
    # the windows' inefficiency from the bins themselves: every bin an AR(1) series over the
    # windows with lag-one correlation rho has g = (1 + rho) / (1 - rho) windows; the pooled
    # estimate finds it, a drift of every bin does not lengthen it, independent windows give 1,
    # and bins without scatter (empty, or the frozen floor) are left out
    rng = np.random.default_rng(11)
    rho, k, nbins = 0.5, 400, 20
    x = np.empty((k, nbins))
    x[0] = rng.normal(size=nbins)
    for i in range(1, k):
        x[i] = rho * x[i - 1] + np.sqrt(1 - rho * rho) * rng.normal(size=nbins)
    profile = np.linspace(0.6, 0.05, nbins)
    windows = profile + 0.01 * x
    g_exact = (1 + rho) / (1 - rho)                       # 3 windows
    g = common.bins_inefficiency(windows)
    assert abs(g - g_exact) < 0.2 * g_exact
    drift = np.linspace(0.0, 0.05, k)[:, None] * np.ones(nbins)
    assert abs(common.bins_inefficiency(windows + drift) - g) < 0.02 * g
    white = profile + 0.01 * rng.normal(size=(k, nbins))
    assert common.bins_inefficiency(white) < 1.15
    padded = np.hstack([windows, np.zeros((k, 3)), np.full((k, 2), 0.64)])
    assert abs(common.bins_inefficiency(padded) - g) < 1e-9 * g
