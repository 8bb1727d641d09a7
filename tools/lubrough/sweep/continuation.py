"""A longer run of a finished checkpointed point: a new point (its strain larger) whose work
directory starts as the finished one ended, so that :func:`run_point` resumes it from the finished
point's last restart file instead of running the first part again.

The finished point keeps its newest restart file as ``final.restart`` (store.FINAL_RESTART); the
new point gets a copy of it named as a checkpoint of its time step (``ckpt.<step>.restart``), which
LAMMPS itself reads from the file (``lmp -r2info``), and a copy of the output files the input
appends to when it resumes (series, windows, dumps). run_point then cuts those files at that step
and runs on to the new point's strain, as it resumes a point cut by a kill (its row counts one
resume). The finished point and its row stay as they are; the new point's wall time is its own
run's only."""

import re
import shutil
import subprocess
from pathlib import Path

from .common import SweepError
from .runners import launch_env, lmp_binary
from .store import CHECKPOINT_GLOB, FINAL_RESTART, SEGMENTS_FILE, checkpoints

_STEP = re.compile(r"^Current timestep number\s*=\s*(\d+)\s*$", re.M)


def restart_step(path, lmp=None, timeout=300):
    """The time step a LAMMPS restart file was written at, as LAMMPS reads it (``-r2info``)."""
    path = Path(path)
    if not path.is_file():
        raise SweepError("restart file %s not found" % path)
    cmd = [str(lmp_binary(lmp)), "-r2info", str(path), "-log", "none", "-cite", "none"]
    proc = subprocess.run(cmd, cwd=str(path.parent), capture_output=True, text=True, timeout=timeout,
                          env=launch_env())
    m = _STEP.search(proc.stdout)
    if proc.returncode != 0 or m is None:
        raise SweepError("LAMMPS could not read the time step of %s (-r2info, exit %d): %s"
                         % (path, proc.returncode, (proc.stdout + proc.stderr).strip()[-500:]))
    return int(m.group(1))


def seed_continuation(finished, workdir, files, lmp=None):
    """Make ``workdir`` (a point not started) continue the finished point of work directory
    ``finished``: the files named in ``files`` that it has are copied, and its ``final.restart``
    becomes ``workdir``'s checkpoint. Returns that checkpoint's step. A work directory that has
    started already (a checkpoint, a segment record or one of those files) is refused: it would
    mix two runs."""
    finished, workdir = Path(finished), Path(workdir)
    final = finished / FINAL_RESTART
    if not final.is_file():
        raise SweepError("%s has no %s: not a finished checkpointed point" % (finished, FINAL_RESTART))
    started = [f.name for f in ([p for _, p in checkpoints(workdir)] + [workdir / SEGMENTS_FILE]
                                + [workdir / n for n in files]) if f.exists()]
    if started:
        raise SweepError("%s has started already (%s); remove it to continue %s there"
                         % (workdir, ", ".join(started), finished))
    step = restart_step(final, lmp)
    workdir.mkdir(parents=True, exist_ok=True)
    for name in files:
        if (finished / name).is_file():
            shutil.copy2(finished / name, workdir / name)
    target = workdir / CHECKPOINT_GLOB.replace("*", str(step))
    tmp = target.with_name(target.name + ".part")      # not a checkpoint until it is whole
    shutil.copyfile(final, tmp)
    tmp.replace(target)
    return step
