"""Tests of tools/lubrough/sweep/: resume/skip logic with a fake runner, series statistics, input
generation, and tiny real in.shear points (LAMMPS Python module and build/lmp)."""

import ast
import fcntl
import json
import math
import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
_TOOLS = str(REPO / "tools")
if _TOOLS not in sys.path:
    sys.path.insert(0, _TOOLS)

from lubrough import sbm, sweep  # noqa: E402

# The brief's N = 60 is refused by the current build (pair lubrough: the periodic box must be wider
# than twice the neighbor cutoff, 5.28 for in.shear); N = 150 at phi = 0.45 gives a box of 11.2.
TINY = {"N": 150, "strain": 0.05, "kappa": 1e4}
TINY_PHI, TINY_MU = 0.45, 0.5


class FakeRunner:
    """Stands in for LAMMPS: records its calls, returns a value computed from the point."""

    def __init__(self, fail=()):
        self.calls, self.fail = [], set(fail)

    def __call__(self, point, workdir):
        self.calls.append(dict(point))
        assert Path(workdir).is_dir()
        if float(point["phi"]) in self.fail:
            raise RuntimeError("LAMMPS exploded at phi = %s" % point["phi"])
        return {"eta22": 10.0 * float(point["phi"]), "wall_s": 0.0}


def test_point_key_normalisation():
    assert sweep.point_key({"phi": "0.50", "N": 500}) == sweep.point_key({"N": "500", "phi": 0.5})
    assert sweep.point_key({"kappa": "1e4"}) == sweep.point_key({"kappa": 10000})
    assert sweep.point_key({"phi": 0.5}) != sweep.point_key({"phi": 0.5, "mu": 0.1})
    assert sweep.point_key({"mode": " rest "}) == "mode=rest"
    assert sweep.grid_points({"phi": [1, 2], "mu": [3]}, {"N": 9}) == [
        {"N": 9, "phi": 1, "mu": 3}, {"N": 9, "phi": 2, "mu": 3}]


def test_unkeyed_settings_reach_the_run_but_not_the_key(tmp_path):
    """run_points' unkeyed values are passed to every run whose point does not name them, and stay
    out of the key, the row and the work directory, so that a stored point is the same point."""
    out = tmp_path / "res.jsonl"
    pts = [{"phi": 0.4}, {"phi": 0.5, "Rep": 0.03}]
    fake = FakeRunner()
    sweep.run_points("in.fake", pts, out, runner=fake, progress=False, unkeyed={"Rep": 0.003})
    assert fake.calls == [{"Rep": 0.003, "phi": 0.4}, {"Rep": 0.03, "phi": 0.5}]
    rows = sweep.read_results(out, numeric=False)
    assert [r["key"] for r in rows] == ["phi=0.4", "Rep=0.03;phi=0.5"]
    assert "Rep" not in rows[0]
    assert Path(rows[0]["workdir"]).name == sweep._slug({"phi": 0.4})
    # a rerun with another unkeyed value skips the stored points: they are the same points
    fake2 = FakeRunner()
    res = sweep.run_points("in.fake", pts, out, runner=fake2, progress=False, unkeyed={"Rep": 1})
    assert fake2.calls == [] and len(res.skipped) == 2


@pytest.mark.parametrize("ext", [".csv", ".jsonl"])
def test_resume_skips_done_points(tmp_path, ext):
    out = tmp_path / ("res" + ext)
    pts = sweep.grid_points({"phi": [0.4, 0.45, 0.5]}, {"N": 100})
    fake = FakeRunner()
    res = sweep.run_points("in.fake", pts, out, runner=fake, progress=False)
    assert len(fake.calls) == 3 and res.ok
    rows = sweep.read_results(out)
    assert [r["phi"] for r in rows] == [0.4, 0.45, 0.5]
    assert [r["eta22"] for r in rows] == pytest.approx([4.0, 4.5, 5.0])
    assert all(r["key"] == sweep.point_key(p) for r, p in zip(rows, pts))
    # a second call with one more point (and the old ones written differently) runs only the new one
    fake2 = FakeRunner()
    pts2 = [{"phi": "0.40", "N": "100"}, {"phi": 0.45, "N": 100.0}, {"phi": 0.5, "N": 100},
            {"phi": 0.55, "N": 100}]
    res2 = sweep.run_points("in.fake", pts2, out, runner=fake2, progress=False)
    assert [c["phi"] for c in fake2.calls] == [0.55]
    assert len(res2.skipped) == 3 and len(res2.ran) == 1
    assert len(sweep.read_results(out)) == 4
    # resume=False runs everything again (appending)
    fake3 = FakeRunner()
    sweep.run_points("in.fake", pts, out, runner=fake3, progress=False, resume=False)
    assert len(fake3.calls) == 3
    assert len(sweep.read_results(out)) == 7


def test_failed_point_is_logged_and_retried(tmp_path):
    out = tmp_path / "res.csv"
    pts = sweep.grid_points({"phi": [0.4, 0.45, 0.5]})
    fake = FakeRunner(fail={0.45})
    res = sweep.run_points("in.fake", pts, out, runner=fake, progress=False)
    assert len(fake.calls) == 3, "a failing point must not stop the sweep"
    assert list(res.failed) == [sweep.point_key({"phi": 0.45})]
    assert [r["phi"] for r in sweep.read_results(out)] == [0.4, 0.5]
    errors = [json.loads(line) for line in
              (tmp_path / "res.csv.errors.jsonl").read_text().splitlines()]
    assert len(errors) == 1 and "exploded" in errors[0]["error"]
    fake2 = FakeRunner()
    res2 = sweep.run_points("in.fake", pts, out, runner=fake2, progress=False)
    assert [c["phi"] for c in fake2.calls] == [0.45]
    assert res2.ok and len(sweep.read_results(out)) == 3


def test_point_run_by_another_process_is_not_run_here(tmp_path):
    """A point whose work directory another process holds (the same sweep started twice) is left
    to that process: reported as failed here, its files untouched, the other points run."""
    out = tmp_path / "res.csv"
    pts = sweep.grid_points({"phi": [0.4, 0.45]})
    busy = sweep._default_workdir(out) / sweep._slug(pts[1])
    fake = FakeRunner()
    with sweep._PointLock(busy):
        res = sweep.run_points("in.fake", pts, out, runner=fake, progress=False)
    assert [c["phi"] for c in fake.calls] == [0.4]
    assert list(res.failed) == [sweep.point_key(pts[1])]
    assert "being run by another process (pid %d)" % os.getpid() in res.failed[sweep.point_key(pts[1])]
    # released: a rerun runs it
    fake2 = FakeRunner()
    res2 = sweep.run_points("in.fake", pts, out, runner=fake2, progress=False)
    assert [c["phi"] for c in fake2.calls] == [0.45] and res2.ok


def test_point_finished_elsewhere_meanwhile_is_not_run_again(tmp_path):
    """A point that another process finished after this one read the results file is skipped
    once its lock is taken (not run twice, no second row)."""
    out = tmp_path / "res.csv"
    pts = sweep.grid_points({"phi": [0.4, 0.45]})
    k2 = sweep.point_key(pts[1])

    def runner(point, workdir):
        if float(point["phi"]) == 0.4:     # meanwhile, another process records phi 0.45
            sweep.ResultsWriter(out).append({"key": k2, "input": "in.fake", "phi": 0.45,
                                             "eta22": 4.5, "wall_s": 0.0, "workdir": "elsewhere"})
        calls.append(float(point["phi"]))
        return {"eta22": 10.0 * float(point["phi"]), "wall_s": 0.0}

    calls = []
    res = sweep.run_points("in.fake", pts, out, runner=runner, progress=False)
    assert calls == [0.4] and res.ok and k2 in res.skipped
    assert sorted(r["phi"] for r in sweep.read_results(out)) == [0.4, 0.45]


def test_interrupted_write_is_not_a_done_point(tmp_path):
    out = tmp_path / "res.csv"
    pts = sweep.grid_points({"phi": [0.4, 0.45]})
    sweep.run_points("in.fake", pts[:1], out, runner=FakeRunner(), progress=False)
    with open(out, "a") as fh:     # a crash in the middle of writing the second row
        fh.write(sweep.point_key(pts[1]) + ",in.fake,0.45")
    assert len(sweep.read_results(out)) == 1
    fake = FakeRunner()
    sweep.run_points("in.fake", pts, out, runner=fake, progress=False)
    assert [c["phi"] for c in fake.calls] == [0.45]
    rows = sweep.read_results(out)
    assert [r["phi"] for r in rows] == [0.4, 0.45]
    assert rows[1]["eta22"] == pytest.approx(4.5)


def test_csv_columns_must_match(tmp_path):
    out = tmp_path / "res.csv"
    sweep.run_points("in.fake", [{"phi": 0.4}], out, runner=FakeRunner(), progress=False)

    def other(point, workdir):
        return {"eta33": 1.0}

    with pytest.raises(sweep.SweepError, match="columns"):
        sweep.run_points("in.fake", [{"phi": 0.5}], out, runner=other, progress=False)
    with pytest.raises(sweep.SweepError, match="duplicate"):
        sweep.run_points("in.fake", [{"phi": 0.5}, {"phi": "0.5"}], out, runner=other,
                         progress=False)


def test_cli_refuses_to_append_without_resume(tmp_path, capsys):
    out = tmp_path / "res.csv"
    out.write_text("key,phi\nphi=0.4,0.4\n")
    rc = sweep.main(["shear", "--phi", "0.4", "--mu", "0.5", "--N", "10", "--strain", "0.1",
                     "--out", str(out), "--no-progress"])
    assert rc == 2
    assert "--resume" in capsys.readouterr().err


def test_generic_cli_parsing():
    assert sweep._parse_outputs(["eta22=v_eta22", "f_avg[3]", "v_ytop"], "--output") == {
        "eta22": "v_eta22", "f_avg_3": "f_avg[3]", "ytop": "v_ytop"}
    with pytest.raises(sweep.SweepError):
        sweep._parse_assign("Sh", "--grid")


# ---------------------------------------------------------------------------------------------
# Statistics and input generation
# ---------------------------------------------------------------------------------------------

def test_mser_removes_the_transient():
    rng = np.random.default_rng(5)
    n = 400
    t = np.arange(n)
    x = 1.0 + 5.0 * np.exp(-t / 20.0) + 0.1 * rng.normal(size=n)
    cut = sweep.mser_truncation(x)
    assert 40 <= cut <= 200
    assert sweep.mser_truncation(1.0 + 0.1 * rng.normal(size=n)) <= 50   # stationary: small cut
    assert sweep.mser_truncation(x[:15]) == 0                            # too short: nothing
    stats = sweep.series_statistics({"step": t * 10, "s": x}, nblocks=10)
    assert stats["n_discarded"] == cut and stats["steady_step"] == 10 * cut
    mean, err = sbm.block_average(x[cut:], 10)
    assert stats["s"] == mean and stats["s_err"] == err
    assert abs(stats["s"] - 1.0) < 4 * stats["s_err"] + 0.01
    assert abs(np.mean(x) - 1.0) > 10 * stats["s_err"], "the transient biases the naive mean"


def test_series_statistics_derived_and_common_cut():
    rng = np.random.default_rng(6)
    n = 200
    parts = {name: -0.5 + 0.05 * rng.normal(size=n) for name in sweep.SHEAR_SERIES}
    parts["syyC"][:60] += np.linspace(-3, 0, 60)         # transient in one part only
    stats = sweep.series_statistics(parts, derive=sweep.shear_derive)
    cut = stats["n_discarded"]
    assert cut >= 30
    eta22 = -(parts["syyC"] + parts["syyL"])[cut:]
    assert stats["eta22"] == pytest.approx(np.mean(eta22[len(eta22) % 10:]), rel=1e-12)
    assert stats["eta11"] == pytest.approx(np.mean(-(parts["sxxC"] + parts["sxxL"])[cut:][
        (n - cut) % 10:]), rel=1e-12)
    assert math.isfinite(stats["etar_err"]) and stats["n_samples"] == n


def test_inject_before_last_run():
    text = ("variable a equal 1\nrun 10\nfix x all ave/time 1 2 2 &\n    v_a\n"
            "run $(1+1) &\n   upto\nprint done\n")
    out = sweep.inject_before_last_run(text, ["fix ts all print 1 hi"])
    assert out.splitlines() == ["variable a equal 1", "run 10", "fix x all ave/time 1 2 2 &",
                                "    v_a", "fix ts all print 1 hi", "run $(1+1) &", "   upto",
                                "print done"]
    with pytest.raises(sweep.SweepError, match="run"):
        sweep.inject_before_last_run("print hi\n# run 5\n", ["x"])


def test_series_expressions_become_variables(tmp_path):
    """References go to fix ave/time as they are; any other expression through a variable."""
    src = tmp_path / "in.x"
    src.write_text("variable s equal 2\nrun 10\n")
    job = sweep.make_job(src, {"s": "v_s"}, series={"s": "v_s", "f": "f_avg[3]",
                                                    "ycm": "xcm(mobile,y)"}, series_every="5")
    sweep.write_inputs(job, tmp_path, "results.txt", "series.txt")
    lines = (tmp_path / "in.example").read_text().splitlines()
    assert lines[0] == "variable s equal 2" and lines[-1] == "run 10"
    assert "variable _sweep_ycm equal xcm(mobile,y)" in lines
    fix = [ln for ln in lines if ln.startswith("fix _sweep_ts")]
    assert fix == ['fix _sweep_ts all ave/time 5 1 5 v_s f_avg[3] v__sweep_ycm file series.txt '
                   'format " %.17g"']
    assert lines.index("variable _sweep_ycm equal xcm(mobile,y)") < lines.index(fix[0]) \
        < lines.index("run 10")


def test_subprocess_command_uses_mpiexec_for_np_above_1(tmp_path):
    job = sweep.make_job(sweep.SHEAR_INPUT, sweep.SHEAR_OUTPUTS)
    lmp = sweep.lmp_binary()
    cmd = sweep.subprocess_command(job, {"phi": 0.5}, tmp_path, nprocs=2, lmp=lmp,
                                   mpiexec="mpiX")
    assert cmd[:4] == ["mpiX", "-np", "2", str(lmp)]
    assert cmd[cmd.index("-var") + 1:cmd.index("-var") + 3] == ["phi", "0.5"]
    assert "results" in cmd
    cmd1 = sweep.subprocess_command(job, {"phi": 0.5}, tmp_path, nprocs=1, lmp=lmp)
    assert cmd1[0] == str(lmp)


# ---------------------------------------------------------------------------------------------
# Imports
# ---------------------------------------------------------------------------------------------

ALLOWED = {"numpy", "scipy", "matplotlib", "MDAnalysis", "tqdm", "lammps", "lubrough", "pymbar"}
SOURCES = [REPO / "tools" / "lubrough" / f for f in ("sweep/cli.py", "dumps.py", "plots.py", "campaigns/cli.py")] + [
    REPO / "tools" / "lubrough-sweep", REPO / "tools" / "lubrough-plot"]
CAMPAIGNS = sorted((REPO / "tools" / "lubrough" / "campaigns").glob("*.py"))
SWEEP = sorted((REPO / "tools" / "lubrough" / "sweep").glob("*.py"))


def test_imports_are_available_to_usr_bin_python3():
    stdlib = set(sys.stdlib_module_names)
    for src in SOURCES + CAMPAIGNS + SWEEP:
        tree = ast.parse(src.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [a.name.split(".")[0] for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                names = [node.module.split(".")[0]]
            else:
                continue
            for name in names:
                assert name in stdlib or name in ALLOWED, "%s imports %s" % (src.name, name)
    for script in SOURCES[4:]:
        assert script.read_text().splitlines()[0] == "#!/usr/bin/python3", script
        assert os.access(script, os.X_OK), script
    code = ("import sys, lubrough.sweep, lubrough.dumps, lubrough.plots, lubrough.correlations;"
            "import tqdm, MDAnalysis, matplotlib, pymbar.timeseries, lubrough.campaigns.cli;"
            "mods = {m.split('.')[0] for m in sys.modules};"
            "print(sorted(mods - set(sys.stdlib_module_names)))")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([_TOOLS, str(REPO / "build" / "python")]))
    proc = subprocess.run(["/usr/bin/python3", "-c", code], capture_output=True, text=True,
                          env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    for script in SOURCES[4:]:
        p = subprocess.run([str(script), "--help"], capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr


# ---------------------------------------------------------------------------------------------
# Real tiny in.shear points
# ---------------------------------------------------------------------------------------------

def _lammps_module():
    try:
        import lammps  # noqa: F401
    except ImportError as exc:
        pytest.fail("LAMMPS Python module not importable (%s): put build/python on PYTHONPATH"
                    % exc, pytrace=False)


def _tiny_sweep(out, **kw):
    return sweep.phi_sweep([TINY_PHI], [TINY_MU], TINY["N"], TINY["strain"], out=out,
                           kappa=TINY["kappa"], progress=False, **kw)


@pytest.fixture(scope="module")
def python_point(tmp_path_factory):
    _lammps_module()
    out = tmp_path_factory.mktemp("shear") / "shear.csv"
    res = _tiny_sweep(out)
    if not res.ok:
        pytest.fail("the tiny in.shear point failed: %s" % res.failed, pytrace=False)
    return out, res


def test_real_point_python_module_and_skip(python_point):
    out, res = python_point
    assert len(res.ran) == 1 and not res.skipped
    rows = sweep.read_results(out)
    assert len(rows) == 1
    row = rows[0]
    assert row["phi"] == TINY_PHI and row["mu"] == TINY_MU and row["N"] == TINY["N"]
    for name in sweep.SHEAR_OUTPUTS:
        assert math.isfinite(row[name]), (name, row[name])
    assert row["etar"] > 1.0
    # the derived values are the example's formulas of the parts
    d = sweep.shear_derive(row)
    for name in ("etar", "eta11", "eta22", "eta33"):
        assert row[name] == pytest.approx(d[name], rel=1e-12, abs=1e-12)
    log = Path(row["workdir"]) / "log.lammps"
    mtime = log.stat().st_mtime_ns
    res2 = _tiny_sweep(out)
    assert res2.ran == [] and res2.skipped == [row["key"]]
    assert log.stat().st_mtime_ns == mtime, "the skipped point was run again"
    assert len(sweep.read_results(out)) == 1


def test_real_point_subprocess_matches_python_module(python_point, tmp_path):
    """The same point through build/lmp, launched by a stand-in 'mpirun' that runs one process."""
    out_py, _ = python_point
    row_py = sweep.read_results(out_py)[0]
    fake_mpi = tmp_path / "fake-mpirun"
    fake_mpi.write_text("#!/bin/sh\n# drop '-np K' and run the rest as one process\n"
                        "[ \"$1\" = \"-np\" ] && shift 2\nexec \"$@\"\n")
    fake_mpi.chmod(0o755)
    out = tmp_path / "shear_sub.csv"
    res = _tiny_sweep(out, nprocs=2, mpiexec=str(fake_mpi), lmp=str(sweep.lmp_binary()))
    assert res.ok, res.failed
    row = sweep.read_results(out)[0]
    assert row["key"] == row_py["key"]
    for name in sweep.SHEAR_OUTPUTS:
        # fix values come back exactly (%.17g); equal-style variables pass LAMMPS's %.15g text
        assert row[name] == pytest.approx(row_py[name], rel=1e-13, abs=1e-14), name


def test_real_point_series_mode(tmp_path):
    _lammps_module()
    out = tmp_path / "series.jsonl"
    res = sweep.phi_sweep([TINY_PHI], [TINY_MU], TINY["N"], 0.2, out=out, kappa=TINY["kappa"],
                          mode="series", progress=False)
    assert res.ok, res.failed
    row = sweep.read_results(out)[0]
    assert row["n_samples"] >= 15
    assert 0 <= row["n_discarded"] <= row["n_samples"] // 2
    for name in ("etar", "eta11", "eta22", "eta33", "sxyC", "syyL"):
        assert math.isfinite(row[name]) and math.isfinite(row[name + "_err"]), name
        assert row[name + "_err"] > 0.0
        assert math.isfinite(row["window_" + name])
    series = np.loadtxt(Path(row["workdir"]) / "series.txt", comments="#")
    assert series.shape == (row["n_samples"], 1 + len(sweep.SHEAR_SERIES))
    # the example's window average is a mean of recorded samples (same sampling): it lies
    # within their range
    col = 1 + list(sweep.SHEAR_SERIES).index("sxyC")
    assert series[:, col].min() <= row["window_sxyC"] <= series[:, col].max()


def test_concurrent_jobs_with_fake_runner(tmp_path):
    out = tmp_path / "res.csv"
    pts = sweep.grid_points({"phi": [0.3, 0.35, 0.4, 0.45]})
    fake = FakeRunner(fail={0.35})
    res = sweep.run_points("in.fake", pts, out, runner=fake, jobs=2, progress=False)
    assert len(fake.calls) == 4 and len(res.failed) == 1
    assert sorted(r["phi"] for r in sweep.read_results(out)) == [0.3, 0.4, 0.45]


def test_generic_cli_on_in_shear(python_point, tmp_path):
    """'generic' with the in.shear input and the same point gives the shear subcommand's values."""
    row_py = sweep.read_results(python_point[0])[0]
    out = tmp_path / "gen.csv"
    rc = sweep.main(["generic", "--input", str(sweep.SHEAR_INPUT), "--grid", "phi=%r" % TINY_PHI,
                     "--set", "mu=%r" % TINY_MU, "--set", "N=%d" % TINY["N"],
                     "--set", "strain=%r" % TINY["strain"], "--set", "kappa=%r" % TINY["kappa"],
                     "--output", "eta22=v_eta22", "--output", "f_avg[5]", "--out", str(out),
                     "--no-progress"])
    assert rc == 0
    row = sweep.read_results(out)[0]
    assert row["key"] == row_py["key"]
    assert row["f_avg_5"] == row_py["syyC"]
    assert row["eta22"] == pytest.approx(row_py["eta22"], rel=1e-13)


def test_wall_time_of_a_checkpointed_point_sums_the_work_its_segments_kept(tmp_path):
    from lubrough.sweep import store
    ckpt = tmp_path / "ckpt.100.restart"
    store.start_segment(tmp_path, 100.0)                 # a fresh start at t = 100
    ckpt.write_text("x")
    os.utime(ckpt, (150.0, 150.0))                       # its last restart file, written at t = 150
    store.start_segment(tmp_path, 200.0, ckpt)           # cut; resumed at t = 200: 50 s kept
    store.start_segment(tmp_path, 300.0, ckpt)           # cut again before a new restart file: 0 s
    assert store.finish_segments(tmp_path, 360.0) == pytest.approx(50.0 + 0.0 + 60.0)
    assert store.finish_segments(tmp_path, 999.0) == pytest.approx(110.0)    # closed: unchanged
    store.start_segment(tmp_path, 1000.0)                # a fresh start forgets them
    assert store.finish_segments(tmp_path, 1010.0) == pytest.approx(10.0)


def test_a_rewrite_of_the_results_waits_for_an_append_and_keeps_its_row(tmp_path):
    """rewrite_results (the report's relative paths) takes the lock ResultsWriter.append takes:
    while a sweep holds it, the rewrite waits, and the row appended meanwhile is in the rewritten
    file (read before the append and written after it, as a rewrite without the lock does, the row
    is lost)."""
    out = tmp_path / "res.csv"
    w = sweep.ResultsWriter(out)
    w.append({"key": "a", "input": "/repo/in.fake", "phi": 0.4})
    with open(out, "a+") as held:
        fcntl.flock(held, fcntl.LOCK_EX)
        t = threading.Thread(target=sweep.rewrite_results, args=(out, lambda s: s.replace("/repo/", "")))
        t.start()
        t.join(0.3)
        assert t.is_alive()              # waits for the lock
        held.write("b,/repo/in.fake,0.45\n")
        held.flush()
        fcntl.flock(held, fcntl.LOCK_UN)
    t.join(5.0)
    assert not t.is_alive()
    rows = sweep.read_results(out, numeric=False)
    assert [(r["key"], r["input"]) for r in rows] == [("a", "in.fake"), ("b", "in.fake")]
    # an unchanged text is not written again
    before = out.stat().st_mtime_ns
    sweep.rewrite_results(out, lambda s: s)
    assert out.stat().st_mtime_ns == before
