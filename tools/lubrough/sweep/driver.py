"""One point, a sweep: the job description (:func:`make_job`), one point with its checkpoints
(:func:`run_point`), a list of points with resume, locking and a progress bar
(:func:`run_points`), and :func:`recompute_statistics` of a finished results file."""

import concurrent.futures
import json
import sys
import time
import traceback
from pathlib import Path

from tqdm import tqdm

from .common import REPO, PointError, SweepError
from .inputs import _check_outputs, _lammps_value, _slug, point_key
from .runners import _stage_files, run_python, run_subprocess
from .statistics import read_ave_time, series_statistics
from .store import (FINAL_RESTART, ResultsWriter, _default_workdir, _PointLock,
                    _restart_unreadable, checkpoints, drop_repeated_samples, finish_segments, read_results,
                    start_segment)


# ================================================================================================
# One point, a sweep
# ================================================================================================

def make_job(input, outputs, series=None, series_every=None, derive=None, steady=None, nblocks=10,
             files=(), checkpoint=None, truncation="mser"):
    """The description of what to run for every point (a plain dict)."""
    input = Path(input)
    if not input.is_file():
        raise SweepError("input %s not found" % input)
    outputs = dict(outputs or {})
    if not outputs and not series:
        raise SweepError("nothing to collect: give outputs (name -> LAMMPS expression) or series")
    _check_outputs(outputs)
    if series:
        series = dict(series)
        _check_outputs(series)
        if not series_every:
            raise SweepError("series mode needs series_every (a LAMMPS expression, in steps)")
    if checkpoint is not None:
        checkpoint = float(checkpoint)
        if not checkpoint > 0.0:
            raise SweepError("checkpoint must be a positive interval (strain units), got %r"
                             % (checkpoint,))
        if not series:
            raise SweepError("checkpoint needs the series mode: a resumed run's own window covers "
                             "only what it ran, the statistics come from the series across cuts")
        if "resume" not in Path(input).read_text():
            raise SweepError("%s has no 'resume' variable: it cannot continue from a restart file "
                             "(examples/in.shear can)" % input)
    return {"input": input.resolve(), "outputs": outputs, "series": series or None,
            "series_every": series_every, "derive": derive, "steady": steady,
            "nblocks": nblocks, "files": list(files or ()), "checkpoint": checkpoint,
            "truncation": truncation}


def run_point(job, point, workdir, runner="python", nprocs=1, lmp=None, mpiexec=None,
              mpiexec_args=(), timeout=None):
    """Run one point in ``workdir``; returns its result row (outputs, series statistics, meta)."""
    workdir = Path(workdir).absolute()
    workdir.mkdir(parents=True, exist_ok=True)
    _stage_files(job, workdir)
    t0 = time.time()
    if runner not in ("python", "subprocess"):
        raise SweepError("unknown runner %r" % (runner,))
    if runner == "python" and int(nprocs) > 1:
        raise SweepError("the python runner runs one process; use runner='subprocess' for "
                         "nprocs > 1")
    ckpt = job.get("checkpoint")
    if ckpt is not None:
        for name in ("checkpoint", "resume"):
            if name in point:
                raise SweepError("a point of a checkpointed sweep must not set %r itself" % name)
    resumes_file = workdir / "resumes.txt"
    if ckpt is not None and not checkpoints(workdir) and resumes_file.exists():
        resumes_file.unlink()           # a fresh start: no earlier cuts count
    if ckpt is not None:                # wall time across cuts: this segment and the kept work of earlier ones
        found = checkpoints(workdir)
        start_segment(workdir, t0, found[-1][1] if found else None)
    while True:
        found = checkpoints(workdir) if ckpt is not None else []
        step, restart = found[-1] if found else (None, None)
        run_vars = dict(point)
        if ckpt is not None:
            run_vars["checkpoint"] = ckpt
            if restart is not None:
                run_vars["resume"] = restart
        try:
            if runner == "python":
                values = run_python(job, run_vars, workdir, step)
            else:
                values = run_subprocess(job, run_vars, workdir, nprocs, lmp, mpiexec, mpiexec_args,
                                        timeout, step)
        except PointError:
            if restart is not None and _restart_unreadable(workdir):
                # cut while it was being written: set it aside, continue from the one before
                restart.rename(restart.with_name(restart.name + ".unreadable"))
                continue
            raise
        break
    if restart is not None:
        with open(resumes_file, "a") as fh:
            fh.write("%d\n" % step)
        if job["series"]:
            drop_repeated_samples(workdir / "series.txt")
    row = {}
    if job["series"]:
        table = read_ave_time(workdir / "series.txt", list(job["series"]))
        stats = series_statistics(table, job["derive"], job["steady"], job["nblocks"],
                                  truncation=job.get("truncation", "mser"))
        for name in job["outputs"]:
            row["window_" + name] = values[name]
        row.update(stats)
    else:
        for name in job["outputs"]:
            row[name] = values[name]
    row["dt"] = values.get("dt")
    if ckpt is not None:
        row["resumes"] = len(resumes_file.read_text().split()) if resumes_file.exists() else 0
        # a finished point is never resumed: its newest restart file becomes final.restart (a
        # longer run can start from it by hand: -var resume final.restart -var strain <more>)
        found = checkpoints(workdir)
        for _, f in found[:-1]:
            f.unlink()
        if found:
            found[-1][1].replace(workdir / FINAL_RESTART)
    row["wall_s"] = round(finish_segments(workdir, time.time()) if ckpt is not None else time.time() - t0, 3)
    row["workdir"] = str(workdir)
    return row


class SweepResult:
    """Outcome of :func:`run_points`: rows (all, file order), ran / skipped keys, failed {key: msg}."""

    def __init__(self, out, rows, ran, skipped, failed):
        self.out, self.rows, self.ran, self.skipped, self.failed = out, rows, ran, skipped, failed

    @property
    def ok(self):
        return not self.failed

    def __repr__(self):
        return ("SweepResult(out=%s, ran=%d, skipped=%d, failed=%d)"
                % (self.out, len(self.ran), len(self.skipped), len(self.failed)))




def run_points(input, points, out, outputs=None, series=None, series_every=None, derive=None,
               steady=None, nblocks=10, files=(), workdir=None, resume=True, nprocs=1, jobs=1,
               runner=None, lmp=None, mpiexec=None, mpiexec_args=(), timeout=None, progress=True,
               checkpoint=None, truncation="mser", unkeyed=None):
    """Run a list of points of a LAMMPS input and append one result row per point to ``out``.

    Parameters
    ----------
    input : the LAMMPS input (never modified; see the package docstring for the wrapper).
    points : iterable of dicts {variable: value}; each becomes ``-var variable value``.
    out : results file, CSV or .jsonl, appended to as points finish.
    outputs : dict {column: LAMMPS expression} read after the run (e.g. 'f_avg[3]', 'v_eta22').
    series, series_every, derive, steady, nblocks : the series mode (package docstring); ``series``
        is a dict {column: expression} recorded every ``series_every`` steps during the last run.
    files : auxiliary files the input reads by relative name, symlinked into each work directory.
    workdir : parent of the per-point directories (default ``<out stem>.d`` next to ``out``).
    resume : skip the points whose key is in ``out`` already (False: run them again, appending).
    nprocs : MPI ranks per point (> 1 implies the subprocess runner); jobs : points run concurrently
        (subprocess runner only).
    runner : 'python', 'subprocess', or a callable ``runner(point, workdir) -> dict`` (used by the
        tests; it replaces the LAMMPS run and its return value is the row's result part).
    lmp, mpiexec, mpiexec_args, timeout : the subprocess runner's executable, launcher, extra
        launcher arguments and per-point time limit (s).
    progress : show a tqdm progress bar on stderr.
    truncation : the series mode's transient cut, 'mser' (default) or 'pymbar'
        (:func:`series_statistics`).
    unkeyed : dict {variable: value} passed to every point's run (``-var``) where the point does
        not name the variable itself, but not part of its key, its work directory or its row: the
        settings a table's stored points ran with by the input's defaults, held fixed when a
        default changes (a stored point then stays the point it was, and a resumed one runs on
        with the same values).
    checkpoint : (series mode, an input with ``checkpoint``/``resume`` variables such as
        examples/in.shear) a restart file every ``checkpoint`` strain units in the point's work
        directory; a point cut before its end (a killed job, a reboot, a wall-time limit) continues
        from its newest restart file when the sweep is run again, its series keeping the samples
        up to that step. A restart file cut while it was written is set aside
        (``.unreadable``) and the one before it used. The row counts the cuts (``resumes``); a
        finished point keeps its newest restart file as ``final.restart`` (a rerun of the point
        starts afresh; a longer run can start from it with ``-var resume``).

    Returns a :class:`SweepResult`. Failed points are reported there and in ``<out>.errors.jsonl``
    and are not written to ``out``.
    """
    out = Path(out)
    points = [dict(p) for p in points]
    keys = [point_key(p) for p in points]
    if len(set(keys)) != len(keys):
        dup = sorted({k for k in keys if keys.count(k) > 1})
        raise SweepError("duplicate points: %s" % dup)
    if callable(runner):
        job = None
        input_name = str(input)
    else:
        job = make_job(input, outputs, series, series_every, derive, steady, nblocks, files,
                       checkpoint, truncation)
        input_name = str(job["input"])
        if runner is None:
            runner = "subprocess" if int(nprocs) > 1 or int(jobs) > 1 else "python"
        if runner == "python" and int(jobs) > 1:
            raise SweepError("jobs > 1 needs the subprocess runner")
    workdir = Path(workdir) if workdir is not None else _default_workdir(out)

    existing = read_results(out, numeric=False)
    done = {r.get("key") for r in existing} if resume else set()
    def same_input(name):
        # a stored name relative to the repository (as the reports write them) is the same file
        if name in (None, "", input_name):
            return True
        return (REPO / name).resolve() == (REPO / input_name).resolve()

    for r in existing:
        if resume and r.get("key") in keys and not same_input(r.get("input")):
            print("lubrough.sweep: warning: %s: point %s was run with input %s, not %s; kept as "
                  "it is (not run again)" % (out, r.get("key"), r.get("input"), input_name),
                  file=sys.stderr)
    todo = [(p, k) for p, k in zip(points, keys) if k not in done]
    skipped = [k for k in keys if k in done]
    writer = ResultsWriter(out)
    errors_path = out.with_name(out.name + ".errors.jsonl")
    ran, failed = [], {}

    unkeyed = dict(unkeyed or {})

    def execute(p):
        wd = workdir / _slug(p)
        run_as = dict(unkeyed, **p)
        with _PointLock(wd):
            # another process may have finished the point since this one read the results file
            if resume and point_key(p) in {r.get("key") for r in read_results(out, numeric=False)}:
                return None
            if callable(runner):
                res = dict(runner(run_as, wd))
                res.setdefault("workdir", str(wd))
                return res
            return run_point(job, run_as, wd, runner, nprocs, lmp, mpiexec, mpiexec_args, timeout)

    def record(p, k, res=None, exc=None):
        if exc is None and res is None:     # finished by another process meanwhile
            skipped.append(k)
            return
        if exc is None:
            row = {"key": k, "input": input_name}
            row.update({name: _lammps_value(v) if not isinstance(v, (int, float)) else v
                        for name, v in p.items()})
            for name, v in res.items():
                if name in ("key", "input") or name in p:
                    raise SweepError("result column %r clashes with a parameter or key column"
                                     % name)
                row[name] = v
            writer.append(row)
            ran.append(k)
            return
        msg = str(exc)
        failed[k] = msg
        entry = {"key": k, "input": input_name, "time": time.strftime("%Y-%m-%dT%H:%M:%S"),
                 "error": msg, "log_tail": getattr(exc, "log_tail", "")}
        if not isinstance(exc, PointError):
            entry["traceback"] = "".join(traceback.format_exception(type(exc), exc,
                                                                     exc.__traceback__))
        errors_path.parent.mkdir(parents=True, exist_ok=True)
        with open(errors_path, "a") as fh:
            fh.write(json.dumps(entry) + "\n")

    bar = None
    if progress:
        bar = tqdm(total=len(points), initial=len(skipped), unit="pt", desc=out.name,
                   file=sys.stderr, dynamic_ncols=True)
    try:
        if int(jobs) <= 1 or not todo:
            for p, k in todo:
                if bar is not None:
                    bar.set_postfix_str(k, refresh=True)
                try:
                    res = execute(p)
                except SweepError:
                    raise
                except Exception as exc:    # noqa: BLE001 - one bad point must not stop a sweep
                    record(p, k, exc=exc)
                    if bar is not None:
                        bar.write("lubrough.sweep: point %s failed: %s" % (k, exc))
                else:
                    record(p, k, res)
                if bar is not None:
                    bar.update(1)
        else:
            with concurrent.futures.ThreadPoolExecutor(max_workers=int(jobs)) as pool:
                futures = {pool.submit(execute, p): (p, k) for p, k in todo}
                for fut in concurrent.futures.as_completed(futures):
                    p, k = futures[fut]
                    exc = fut.exception()
                    if isinstance(exc, SweepError):
                        raise exc
                    if exc is None:
                        record(p, k, fut.result())
                    else:
                        record(p, k, exc=exc)
                        if bar is not None:
                            bar.write("lubrough.sweep: point %s failed: %s" % (k, exc))
                    if bar is not None:
                        bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return SweepResult(out, read_results(out), ran, skipped, failed)


def recompute_statistics(out, series, derive=None, steady=None, nblocks=10, truncation="mser"):
    """Recompute the series statistics of the rows of a results file from their work directories'
    series (e.g. after a change of the truncation rule), rewriting the file; rows whose series is
    gone keep their values. Returns the number of rows recomputed."""
    out = Path(out)
    rows = read_results(out, numeric=False)
    if not rows:
        return 0
    done = 0
    for row in rows:
        f = Path(row.get("workdir", "")) / "series.txt"
        if not f.is_file():
            continue
        row.update(series_statistics(read_ave_time(f, list(series)), derive, steady, nblocks,
                                     truncation=truncation))
        done += 1
    tmp = out.with_name(out.name + ".tmp")
    if tmp.exists():
        tmp.unlink()
    writer = ResultsWriter(tmp)
    for row in rows:
        writer.append(row)
    tmp.replace(out)
    return done
