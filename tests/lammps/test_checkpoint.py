"""Points longer than a job may run: a sheared point of examples/in.shear cut by a kill and resumed
from its newest restart file (lubrough.sweep's checkpoints) must give the series of an uncut run:
the same samples up to the restart's step (bit for bit: the same code on the same state), the
same time steps after it (none lost, none twice), and after it the same samples to roundoff (a
continued run is the same run: the setup after read_restart returns the force of the step the
file was written at; 1e-10 of each column's scale measured, 1e-8 allowed, where the setup's
spring kick across the sheared boundary gave 1.6e-3 before pair lubrough stored the pairs'
separations), so the same means. A restart file cut while it was written is set aside and the
one before it used. And the input's own errors: a restart beyond the end of the run."""

import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

from lubrough import sweep
from lubrough_testing import kill_after_checkpoints

REPO = Path(__file__).resolve().parents[2]
# at Re_p 3e-3 (the paper's; in.shear's default is 3e-2)
POINT = {"N": 150, "phi": 0.45, "mu": 0.5, "strain": 0.3, "seed": 777, "Rep": 3e-3}
CKPT = 0.05


def _run(out, workdir):
    res = sweep.run_points(sweep.SHEAR_INPUT, [POINT], out, outputs=sweep.SHEAR_OUTPUTS,
                           series=sweep.SHEAR_SERIES, series_every=sweep.SHEAR_SERIES_EVERY,
                           derive=sweep.shear_derive, checkpoint=CKPT, runner="subprocess",
                           workdir=workdir, progress=False)
    assert res.ok, res.failed
    return res.rows[-1]


def _kill_after_checkpoints(workdir, n):
    job = sweep.make_job(sweep.SHEAR_INPUT, sweep.SHEAR_OUTPUTS, sweep.SHEAR_SERIES,
                         sweep.SHEAR_SERIES_EVERY, sweep.shear_derive, checkpoint=CKPT)
    kill_after_checkpoints(job, POINT, workdir, n)


def _series(row):
    return np.loadtxt(Path(row["workdir"]) / "series.txt", comments="#", ndmin=2)


@pytest.fixture(scope="module")
def uncut(tmp_path_factory):
    d = tmp_path_factory.mktemp("uncut")
    return _run(d / "uncut.csv", d / "points")


def test_resumed_point_equals_uncut_run(uncut, tmp_path):
    wd = tmp_path / "points" / sweep._slug(POINT)
    _kill_after_checkpoints(wd, 3)
    steps = [s for s, _ in sweep.checkpoints(wd)]
    # the newest restart file as if the kill had cut it while it was written
    newest = sweep.checkpoints(wd)[-1][1]
    newest.write_bytes(newest.read_bytes()[:newest.stat().st_size // 2])
    row = _run(tmp_path / "cut.csv", tmp_path / "points")
    assert row["resumes"] == 1
    assert (newest.parent / (newest.name + ".unreadable")).exists()
    resumed_at = steps[-2]
    a, b = _series(uncut), _series(row)
    assert np.array_equal(a[:, 0], b[:, 0]), "samples lost or repeated across the cut"
    before = a[:, 0] <= resumed_at
    assert before.sum() >= 5 and (~before).sum() >= 5
    assert np.array_equal(a[before], b[before])
    scale = np.abs(a[:, 1:]).max(axis=0)
    dev = np.abs(a[~before, 1:] - b[~before, 1:]) / scale
    print(f"resumed vs uncut after the cut: {dev.max(axis=0)}")
    assert np.all(dev <= 1e-8), dev.max(axis=0)
    for q in ("etar", "eta22", "eta33"):
        assert abs(float(uncut[q]) - float(row[q])) <= 1e-8 * abs(float(uncut[q])), q
    # the window average of the resumed run covers the whole last half (resumed before it)
    assert abs(float(row["window_etar"]) - float(uncut["window_etar"])) <= \
        1e-8 * abs(float(uncut["window_etar"]))
    # a finished point keeps its newest restart file as final.restart, no checkpoint
    assert sweep.checkpoints(wd) == [] and (wd / sweep.FINAL_RESTART).is_file()


def test_restart_beyond_the_end_is_an_error(uncut, tmp_path):
    wd = Path(uncut["workdir"])
    restart = wd / sweep.FINAL_RESTART
    short = dict(POINT, strain=0.1, checkpoint=CKPT, resume=str(restart))
    cmd = [os.environ.get("LUBROUGH_LMP", str(REPO / "build" / "lmp")), "-in",
           str(REPO / "examples" / "in.shear"), "-log", "none", "-echo", "screen"]
    for k, v in short.items():
        cmd += ["-var", k, str(v)]
    res = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert res.returncode != 0
    assert "beyond the end" in res.stdout


def test_checkpoint_needs_series_and_a_resumable_input(tmp_path):
    with pytest.raises(sweep.SweepError, match="series"):
        sweep.make_job(sweep.SHEAR_INPUT, sweep.SHEAR_OUTPUTS, checkpoint=0.1)
    with pytest.raises(sweep.SweepError, match="positive"):
        sweep.make_job(sweep.SHEAR_INPUT, sweep.SHEAR_OUTPUTS, sweep.SHEAR_SERIES, "1",
                       checkpoint=-1)
    other = tmp_path / "in.other"
    other.write_text("run 10\n")
    with pytest.raises(sweep.SweepError, match="resume"):
        sweep.make_job(other, {"x": "v_x"}, {"x": "v_x"}, "1", checkpoint=0.1)


def test_truncate_series_drops_cut_lines(tmp_path):
    f = tmp_path / "s.txt"
    f.write_text("# title\n0 1.0\n10 2.0\n20 3.0\n30 4")
    sweep.truncate_series(f, 20)
    assert f.read_text() == "# title\n0 1.0\n10 2.0\n"
    f.write_text("# t\n0 1\n10 2\n# t\n10 5\n20 3\n")
    sweep.drop_repeated_samples(f)
    assert f.read_text() == "# t\n0 1\n10 2\n# t\n20 3\n"
