"""Points and the inputs LAMMPS gets for them: canonical keys, grids, work-directory names,
the wrapper input ``in.sweep`` (and the instrumented copy of the series mode) and the results
file the wrapper prints."""

import hashlib
import itertools
import math
import re
from pathlib import Path

from .common import PointError, SweepError


# ================================================================================================
# Keys, points, grids
# ================================================================================================

def _norm_value(v):
    """Canonical text of a parameter value: a float repr for numbers, the stripped text otherwise."""
    if isinstance(v, bool):
        return str(v)
    try:
        f = float(v)
    except (TypeError, ValueError):
        return str(v).strip()
    if math.isnan(f) or math.isinf(f):
        return str(v).strip()
    return repr(f)


def point_key(point):
    """Canonical key of a point: 'name=value;...' sorted by name, numbers normalised to float repr."""
    return ";".join("%s=%s" % (k, _norm_value(point[k])) for k in sorted(point))


def _lammps_value(v):
    """Text passed to LAMMPS for a value (floats with full precision, other values as given)."""
    if isinstance(v, float):
        return repr(v)
    return str(v)


def grid_points(grid, fixed=None):
    """Cartesian product of a grid {name: [values]} (in the order given), plus fixed values.

    Returns a list of dicts; the fixed values are added to every point.
    """
    names = list(grid)
    points = []
    for combo in itertools.product(*(list(grid[n]) for n in names)):
        p = dict(fixed or {})
        p.update(zip(names, combo))
        points.append(p)
    return points


def _slug(point, maxlen=120):
    """A file-system friendly name for a point's work directory."""
    text = "_".join("%s%s" % (k, _lammps_value(point[k])) for k in point) or "point"
    text = re.sub(r"[^A-Za-z0-9.+\-=_]", "-", text)
    if len(text) > maxlen:
        h = hashlib.sha1(point_key(point).encode()).hexdigest()[:10]
        text = text[:maxlen - 11] + "_" + h
    return text


# ================================================================================================
# Input generation
# ================================================================================================

def _logical_lines(lines):
    """Start indices of the logical lines of a LAMMPS input ('&' at the end continues a line)."""
    starts, i = [], 0
    while i < len(lines):
        starts.append(i)
        while i < len(lines) and lines[i].rstrip().endswith("&"):
            i += 1
        i += 1
    return starts


def inject_before_last_run(text, inserted):
    """Return the input ``text`` with the lines ``inserted`` placed before its last ``run`` command.

    Raises SweepError if the input has no ``run`` command at the top level.
    """
    lines = text.splitlines(keepends=True)
    last = None
    for s in _logical_lines(lines):
        words = lines[s].split()
        if words and words[0] == "run":
            last = s
    if last is None:
        raise SweepError("the input has no 'run' command to record a time series from")
    block = "".join(line if line.endswith("\n") else line + "\n" for line in inserted)
    return "".join(lines[:last]) + block + "".join(lines[last:])


_OUT_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
#: what fix ave/time takes as it is: c_ID, f_ID, v_name, optionally with an index [i]
_REFERENCE = re.compile(r"^[cfv]_[A-Za-z0-9_]+(\[[0-9]+\])?$")


def _check_outputs(outputs):
    for name in outputs:
        if not _OUT_NAME.match(name):
            raise SweepError("output name %r must be a plain identifier" % name)


def write_inputs(job, workdir, results_file, series_file, resume_step=None):
    """Write the wrapper input (and, in series mode, the instrumented copy); return the wrapper.
    ``resume_step``: a point resumed from the restart file of that step appends its samples to
    ``series_file`` (:func:`drop_repeated_samples` then removes its sample of that step)."""
    workdir = Path(workdir)
    src = Path(job["input"]).resolve()
    target = src
    if job["series"]:
        names = list(job["series"])
        inserted = ["# ---- inserted by lubrough.sweep: time series of the production run"]
        refs = []
        for n in names:
            expr = job["series"][n]
            if _REFERENCE.match(expr):
                refs.append(expr)
            else:   # any other expression becomes an equal-style variable of its own
                inserted.append("variable _sweep_%s equal %s" % (n, expr))
                refs.append("v__sweep_%s" % n)
        mode = "file" if resume_step is None else "append"
        inserted.append('fix _sweep_ts all ave/time {e} 1 {e} {vals} {mode} {f} format " %.17g"'
                        .format(e=job["series_every"], vals=" ".join(refs), f=series_file,
                                mode=mode))
        text = inject_before_last_run(src.read_text(), inserted)
        target = workdir / "in.example"
        target.write_text(text)
    lines = ["# generated by lubrough.sweep for %s" % src,
             "include %s" % target,
             'print "# lubrough.sweep results" file ${results} screen no',
             'print "dt $(dt:%.17g)" append ${results} screen no',
             'print "step $(step)" append ${results} screen no']
    for name, expr in job["outputs"].items():
        lines.append('print "%s $(%s:%%.17g)" append ${results} screen no' % (name, expr))
    lines.append('print "sweep_done 1" append ${results} screen no')
    wrapper = workdir / "in.sweep"
    wrapper.write_text("\n".join(lines) + "\n")
    return wrapper


def parse_results_file(path):
    """Values printed by the wrapper: dict name -> float ('sweep_done' must be present)."""
    path = Path(path)
    if not path.exists():
        raise PointError("no results file %s (the input stopped before its end?)" % path)
    values = {}
    for line in path.read_text().splitlines():
        if not line.strip() or line.startswith("#"):
            continue
        parts = line.split()
        if len(parts) != 2:
            raise PointError("%s: unreadable line %r" % (path, line))
        try:
            values[parts[0]] = float(parts[1])
        except ValueError:
            raise PointError("%s: %r is not a number" % (path, line))
    if "sweep_done" not in values:
        raise PointError("%s is incomplete" % path)
    del values["sweep_done"]
    return values
