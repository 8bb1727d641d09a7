"""A resuspension point longer than a job may run: examples/in.resusp.vorticity and
in.resusp.gradient cut by a kill and resumed from their newest restart file (lubrough.sweep's
checkpoints) must give the run an uncut point gives: the same mean-height series and the same
window profiles (phi.<scene>.windows.txt: bit for bit up to the restart's step, which the cut run
wrote, and to round-off after it: a continued run is the same run), so the same time-averaged
profile, which the campaign takes from the second-half windows of a resumed point. And the input's
own error: a restart at or beyond the end of the run."""

from pathlib import Path

import numpy as np
import pytest
from lubrough_testing import kill_after_checkpoints, run_lmp

from lubrough import dumps, sweep
from lubrough.campaigns import resusp

REPO = Path(__file__).resolve().parents[2]
CKPT = 0.1
POINTS = {"vorticity": {"N": 150, "Lxz": 14.0, "strain": 0.6, "window": 0.05, "Sh": 0.5},
          "gradient": {"N": 150, "Lxz": 14.0, "strain": 0.6, "window": 0.05, "Sh": 0.5,
                       "start": "suspension", "dragfrac": 1.0, "dragdims": "x"}}


def _job(scene):
    return sweep.make_job(REPO / "examples" / f"in.resusp.{scene}", resusp.RESUSP_OUTPUTS,
                          resusp.RESUSP_SERIES, "${every}", None, checkpoint=CKPT)


def _run(scene, out, workdir):
    res = sweep.run_points(REPO / "examples" / f"in.resusp.{scene}", [POINTS[scene]], out,
                           outputs=resusp.RESUSP_OUTPUTS, series=resusp.RESUSP_SERIES,
                           series_every="${every}", checkpoint=CKPT, runner="subprocess",
                           workdir=workdir, progress=False)
    assert res.ok, res.failed
    return res.rows[-1]


def _same_run(uncut, other, scene, resumed_at):
    """Assert that the run of work directory ``other``, resumed from a restart file of step
    ``resumed_at``, is the uncut run of ``uncut``: every window once (none lost), bit for bit
    before that step (the files the first run wrote), to round-off after it (the files hold 6
    digits: a last digit may differ where the sums did by round-off), and the same mean-height
    series. Returns the last window's step."""
    a = dict(dumps.read_ave_time_vector(uncut / f"phi.{scene}.windows.txt"))
    b = dict(dumps.read_ave_time_vector(other / f"phi.{scene}.windows.txt"))
    assert sorted(a) == sorted(b)
    scale = max(float(np.abs(v).max()) for v in a.values())
    for step in sorted(a):
        if step < resumed_at:
            np.testing.assert_array_equal(a[step], b[step])
        else:
            np.testing.assert_allclose(a[step], b[step], rtol=0, atol=1e-5 * scale)
    s0 = np.loadtxt(uncut / "series.txt", comments="#", ndmin=2)
    s1 = np.loadtxt(other / "series.txt", comments="#", ndmin=2)
    np.testing.assert_array_equal(s0[:, 0], s1[:, 0])
    np.testing.assert_allclose(s0[:, 1:], s1[:, 1:], rtol=0, atol=1e-8 * float(np.abs(s0[:, 1:]).max()))
    return max(a)


@pytest.mark.parametrize("scene", ["vorticity", "gradient"])
def test_resumed_resuspension_equals_uncut_run(scene, tmp_path):
    uncut = _run(scene, tmp_path / "uncut.csv", tmp_path / "uncut")
    wd = tmp_path / "cut" / sweep._slug(POINTS[scene])
    kill_after_checkpoints(_job(scene), POINTS[scene], wd, 2)
    resumed_at = sweep.checkpoints(wd)[-1][0]
    row = _run(scene, tmp_path / "cut.csv", tmp_path / "cut")
    assert row["resumes"] == 1
    last = _same_run(Path(uncut["workdir"]), Path(row["workdir"]), scene, resumed_at)
    # the time-averaged profile a campaign takes: the second-half windows of the resumed point
    y0, p0 = dumps.profile_from_ave_time(Path(uncut["workdir"]) / f"phi.{scene}.txt")
    y1, p1 = dumps.profile_from_windows(Path(row["workdir"]) / f"phi.{scene}.windows.txt", after=last // 2)
    np.testing.assert_allclose(y0, y1, rtol=0, atol=1e-12)
    np.testing.assert_allclose(p0, p1, rtol=0, atol=1e-5)


def test_every_checkpoint_across_flips_reads(tmp_path):
    # the vorticity box flips at strain 0.5 (tilt Lx/2); the floor, moving with it, must keep its
    # spheres off the periodic x boundary there, or read_restart drops them (it did at strains
    # 0.7, 1.0 and 1.1 of 22 files before the floor was shifted)
    point = dict(POINTS["vorticity"], strain=1.3)
    d = tmp_path / "run"
    d.mkdir()
    run_lmp(REPO / "examples" / "in.resusp.vorticity", 1, dict(point, checkpoint=CKPT), cwd=d)
    files = sweep.checkpoints(d)
    assert len(files) >= 10
    for step, f in files:
        e = tmp_path / f"read{step}"
        e.mkdir()
        (e / "in.read").write_text(f"read_restart {f}\nprint 'NATOMS $(count(all))'\n")
        rc, log, out = run_lmp(e / "in.read", 1, {}, cwd=e, check=False)
        natoms = point["N"] + int(point["Lxz"] // 2) ** 2     # and the floor's square layer
        assert rc == 0 and f"NATOMS {natoms}" in log, (step, (log + out)[-600:])


def test_restart_at_the_end_is_an_error(tmp_path):
    # strain 0.4 runs to 0.3 (whole samples of 0.05 in each half); its last restart file is there
    point = dict(POINTS["vorticity"], strain=0.4)
    d = tmp_path / "first"
    d.mkdir()
    run_lmp(REPO / "examples" / "in.resusp.vorticity", 1, dict(point, checkpoint=CKPT), cwd=d)
    final = sweep.checkpoints(d)[-1][1]
    d = tmp_path / "again"
    d.mkdir()
    rc, log, out = run_lmp(REPO / "examples" / "in.resusp.vorticity", 1, dict(point, resume=final),
                           cwd=d, check=False)
    assert rc != 0 and "at or beyond the end" in log + out


def test_a_finished_point_continued_to_a_longer_strain_is_the_longer_run(tmp_path):
    # the campaign's continuation (resusp_large.CONTINUE, sweep.seed_continuation): a point
    # finished at strain 0.3, continued from its final restart file to 0.6, must be the uncut 0.6
    # run: every window once, bit for bit up to the restart's step, to round-off after it
    from lubrough.sweep import SweepError
    scene = "vorticity"
    short = dict(POINTS[scene], strain=0.3)
    res = sweep.run_points(REPO / "examples" / f"in.resusp.{scene}", [short], tmp_path / "short.csv",
                           outputs=resusp.RESUSP_OUTPUTS, series=resusp.RESUSP_SERIES, series_every="${every}",
                           checkpoint=CKPT, runner="subprocess", workdir=tmp_path / "short", progress=False)
    assert res.ok, res.failed
    done = Path(res.rows[-1]["workdir"])
    uncut = _run(scene, tmp_path / "uncut.csv", tmp_path / "uncut")
    wd = tmp_path / "long" / sweep._slug(POINTS[scene])
    files = ("series.txt", f"phi.{scene}.windows.txt")
    step = sweep.seed_continuation(done, wd, files)
    # the step LAMMPS reads from the file is the last multiple of the restart interval the short
    # run reached (its log's restart command, its results' last step)
    every = int(next(ln.split()[1] for ln in (done / "log.lammps").read_text().splitlines()
                     if ln.startswith("restart ") and "ckpt" in ln and ln.split()[1].isdigit()))
    last = int(next(ln.split()[1] for ln in (done / "results.txt").read_text().splitlines() if ln.startswith("step")))
    assert step == (last // every) * every and step > 0
    assert [s for s, _ in sweep.checkpoints(wd)] == [step]
    with pytest.raises(SweepError, match="has started already"):
        sweep.seed_continuation(done, wd, files)
    with pytest.raises(SweepError, match="not a finished checkpointed point"):
        sweep.seed_continuation(tmp_path / "uncut", tmp_path / "other", files)
    row = _run(scene, tmp_path / "long.csv", tmp_path / "long")
    assert row["resumes"] == 1 and float(row["strain"]) == POINTS[scene]["strain"]
    _same_run(Path(uncut["workdir"]), wd, scene, step)
    # the finished point is left as it was
    assert (done / "final.restart").is_file() and not sweep.checkpoints(done)
