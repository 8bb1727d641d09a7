"""Parameter sweeps of LAMMPS inputs (one LAMMPS run per point), with resume and progress bar.

A *point* is a mapping of LAMMPS variable names to values, passed to LAMMPS as ``-var NAME VALUE``
(the examples declare their parameters as ``index`` variables, which ``-var`` overrides). Each point
runs in its own LAMMPS instance and work directory; its results are appended to the output file as
soon as it finishes, so an interrupted sweep loses at most the points in flight.

Running a point
---------------
The example input is never edited. For every point the driver writes into the point's work directory
a small wrapper input, ``in.sweep``::

    include /abs/path/examples/in.shear
    print "# lubrough.sweep results" file ${results} screen no
    print "dt $(dt:%.17g)" append ${results} screen no
    print "etar $(v_etar:%.17g)" append ${results} screen no
    ...
    print "sweep_done 1" append ${results} screen no

``results`` is passed as ``-var results <workdir>/results.txt``. Everything the example defines
(``f_avg``, ``v_eta22``, ...) is visible after the ``include``. Output expressions must be valid
*between runs*: fix values (``f_ID[i]``) and equal-style variables built on them are; a compute
(``c_ID``) generally is not (LAMMPS: "Compute used in variable between runs is not current").

Two runners:

* ``python`` (default when ``nprocs == 1``): ``lammps.lammps(cmdargs=['-log', ..., '-screen', 'none',
  '-var', NAME, VALUE, ...])`` from the LAMMPS Python module, ``lmp.file(wrapper)``, then every
  output is read back with ``lmp.extract_fix`` (``f_ID[i]``, ``f_ID``), ``lmp.extract_variable``
  (``v_name``) or, for any other expression, ``extract_variable`` of a temporary equal-style
  variable; then ``lmp.close()``.
* ``subprocess`` (default when ``nprocs > 1``, ``--np`` on the command line, or ``jobs > 1``):
  ``mpirun -np K build/lmp -in in.sweep -var ...`` (plain ``build/lmp`` when K = 1); the values
  are parsed from the results file the wrapper prints with ``%.17g``. Fix values come back
  exactly; an equal-style variable referenced in ``$(...)`` passes through LAMMPS's ``%.15g``
  text, so the two runners agree to ~1e-15 relative.

The working directory of a run is its point directory (relative file names written by the example,
e.g. dumps, land there). An example that *reads* auxiliary files by relative name needs them in that
directory: pass them as ``files`` (``--file`` on the command line), they are symlinked in.

Averaging modes
---------------
``window``
    the example's own average, e.g. in.shear's ``fix avg`` over the last half of the strain.
``series``
    additionally, the time series of the ``series`` quantities is recorded during the *last* ``run``
    command of the example (its production run): the driver writes a copy of the example,
    ``in.example``, into the work directory with one line inserted just before that ``run``::

        fix _sweep_ts all ave/time EVERY 1 EVERY v_sxyC ... file series.txt format " %.17g"

    (EVERY is ``series_every``, a LAMMPS expression; for in.shear ``${every}``, i.e. one sample per
    0.01 strain, the sampling of its own ``fix avg``; a series expression that is not a plain
    ``c_``/``f_``/``v_`` reference, e.g. ``xcm(mobile,y)``, is first defined as
    ``variable _sweep_NAME equal EXPR`` on a line of its own), and the wrapper includes that copy instead of
    the original. The series is post-processed by :func:`series_statistics`:

    1. derived series are formed sample by sample (``derive``; for in.shear eta_r, eta_11, eta_22,
       eta_33 from the stress parts), so that their errors include the correlations of the parts;
    2. the initial transient is discarded with the MSER-5 rule (:func:`mser_truncation`): the series
       is cut into batches of 5 samples and the truncation d minimising the squared standard error of
       the remaining mean, var(batches[d:]) / (k - d), over d <= k/2 is taken. The truncation
       applied to all quantities of a point is the largest over the ``steady`` quantities (default:
       all of them), never more than half of the samples;
    3. the mean of each quantity over the retained samples and its standard error by block averaging
       (:func:`lubrough.sbm.block_average`, 10 blocks, fewer if there are fewer than 20 samples);
    4. next to it, the error from the statistical inefficiency g of the retained samples (pymbar's
       ``timeseries.statisticalInefficiency``, Debian ``python3-pymbar``): ``NAME_err_si`` =
       sqrt(var g / n), ``NAME_g``; and ``t0_pymbar``, the largest equilibration time (in samples)
       that pymbar's ``detectEquilibration`` finds in the steady quantities, to compare with MSER's
       (``truncation="pymbar"``, the paper-scale campaign's rule, cuts there instead of at MSER's
       point; ``n_discarded_mser`` keeps MSER's).

    The row then holds the series means under the plain names, ``NAME_err`` for their errors, the
    window values as ``window_NAME``, and ``n_samples``, ``n_discarded``, ``steady_step`` (first
    retained time step).

Output file and resume
----------------------
CSV (``.csv``) or JSON lines (``.jsonl``/``.json``), one row per finished point. Columns: ``key``
(canonical "name=value;..." of the point's parameters, sorted by name, numbers as Python floats so
that "0.50", 0.5 and "5e-1" agree), ``input``, the parameters, the outputs, then ``wall_s``,
``workdir``. With ``resume`` (the default of :func:`run_points`; ``--resume`` on the command line),
points whose key is already in the file are skipped. A point that fails is not written to the
results (so a re-run retries it); its error is appended to ``<out>.errors.jsonl``. A CSV keeps the
columns of its first row: appending a row with other columns (e.g. window and series modes mixed)
raises :class:`SweepError`; use another file or JSON lines.

Points longer than a job may run: with ``checkpoint`` (``--checkpoint S``; series mode, an input
with ``checkpoint``/``resume`` variables such as examples/in.shear) each point writes a restart file
every S strain units into its work directory, and a rerun of the sweep continues every unfinished
point from its newest restart file, its series cut back to the samples up to that step (see
:func:`run_points`).

Command line: ``tools/lubrough-sweep`` (see :func:`main`)::

    tools/lubrough-sweep shear --phi 0.4 0.45 --mu 0.5 --N 500 --strain 2 --out results.csv \
        [--np 2] [--resume] [--mode series]
    tools/lubrough-sweep generic --input examples/in.X --grid Sh=0.1,0.2 --set N=1000 \
        --output eta22=v_eta22 --output f_avg[1] --out sh.csv
"""

import argparse
import concurrent.futures
import csv
import hashlib
import itertools
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time
import traceback
from pathlib import Path

import numpy as np

from . import sbm

REPO = Path(__file__).resolve().parents[2]
SHEAR_INPUT = REPO / "examples" / "in.shear"
DEFAULT_LMP = REPO / "build" / "lmp"
LMP_ENV = "LUBROUGH_LMP"
MPIEXEC_ENV = "LUBROUGH_MPIEXEC"

#: outputs of examples/in.shear read after its run (window averages of its ``fix avg``; stresses in
#: units of eta*gdot, tension-positive: eta_ii = -(C + L)).
SHEAR_OUTPUTS = {
    "etar": "v_etar", "eta11": "v_eta11", "eta22": "v_eta22", "eta33": "v_eta33",
    "sxyC": "f_avg[1]", "sxyL": "f_avg[2]", "sxxC": "f_avg[3]", "sxxL": "f_avg[4]",
    "syyC": "f_avg[5]", "syyL": "f_avg[6]", "szzC": "f_avg[7]", "szzL": "f_avg[8]",
    "sxyK": "f_avg[9]",
}
#: per-sample quantities of examples/in.shear recorded in the series mode
SHEAR_SERIES = {name: "v_" + name for name in
                ("sxyC", "sxyL", "sxxC", "sxxL", "syyC", "syyL", "szzC", "szzL", "sxyK")}
#: sampling interval (LAMMPS expression, steps) of the series: in.shear's own (0.01 strain)
SHEAR_SERIES_EVERY = "${every}"

#: meta columns every row gets (after the parameters and outputs)
META_COLUMNS = ("wall_s", "workdir")


class SweepError(RuntimeError):
    """A sweep cannot proceed (bad arguments, incompatible output file)."""


class PointError(RuntimeError):
    """One point failed (LAMMPS error, missing results); carries the log tail."""

    def __init__(self, message, log_tail=""):
        super().__init__(message)
        self.log_tail = log_tail


class PointBusy(PointError):
    """Another process is running the same point (its work directory is locked)."""


class _PointLock:
    """An exclusive lock on a point's work directory while it runs (fcntl, released when the
    process ends, however it ends): a second sweep process that reaches the same point (the same
    part started twice, say) must not write the same files at the same time."""

    def __init__(self, workdir):
        self.path = Path(workdir) / ".sweep.lock"
        self.fh = None

    def __enter__(self):
        import fcntl
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.fh = open(self.path, "a+")
        try:
            fcntl.flock(self.fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            self.fh.seek(0)
            who = self.fh.read().strip() or "?"
            self.fh.close()
            raise PointBusy("point %s is being run by another process (pid %s); not run here"
                            % (self.path.parent.name, who)) from None
        self.fh.seek(0)
        self.fh.truncate()
        self.fh.write("%d\n" % os.getpid())
        self.fh.flush()
        return self

    def __exit__(self, *exc):
        self.fh.close()     # releases the lock


# ================================================================================================
# Derived quantities of in.shear
# ================================================================================================

def shear_derive(v):
    """Derived quantities of in.shear from its stress parts (arrays or floats, same shapes).

    eta_r = 1 + sxyC + sxyL + sxyK (1 = the fluid), eta_ii = -(siiC + siiL): the formulas of the
    example's ``v_etar``, ``v_eta11``, ... Returns a dict.
    """
    return {
        "etar": 1.0 + v["sxyC"] + v["sxyL"] + v["sxyK"],
        "eta11": -(v["sxxC"] + v["sxxL"]),
        "eta22": -(v["syyC"] + v["syyL"]),
        "eta33": -(v["szzC"] + v["szzL"]),
    }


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
# Results file
# ================================================================================================

def _is_jsonl(path):
    return str(path).endswith((".jsonl", ".json"))


def _to_number(text):
    if text is None:
        return None
    if not isinstance(text, str):
        return text
    try:
        return float(text)
    except ValueError:
        return text


def plain_outputs(row, names):
    """A results row with the outputs ``names`` under their plain names also where the series mode
    stored them as ``window_NAME`` (rows of both modes read alike). Modifies and returns ``row``."""
    for name in names:
        if name not in row and "window_" + name in row:
            row[name] = row["window_" + name]
    return row


def read_results(path, numeric=True):
    """Rows of a sweep results file (CSV or JSON lines) as a list of dicts.

    With ``numeric``, CSV fields that parse as numbers become floats. Incomplete rows (a CSV row with
    missing fields, an unparsable JSON line: e.g. a write interrupted by a crash) are left out.
    Returns [] for a missing file.
    """
    path = Path(path)
    if not path.exists():
        return []
    rows = []
    if _is_jsonl(path):
        with open(path) as fh:
            for line in fh:
                line = line.strip()
                if not line:
                    continue
                try:
                    rows.append(json.loads(line))
                except json.JSONDecodeError:
                    continue
        return rows
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        for row in reader:
            if None in row or any(v is None for v in row.values()):
                continue
            rows.append({k: (_to_number(v) if numeric else v) for k, v in row.items()})
    return rows


def _csv_header(path):
    with open(path, newline="") as fh:
        return next(csv.reader(fh), None)


class ResultsWriter:
    """Appends result rows to a CSV or JSON-lines file, one flushed line per row."""

    def __init__(self, path):
        self.path = Path(path)
        self.jsonl = _is_jsonl(self.path)
        self.header = None
        if not self.jsonl and self.path.exists() and self.path.stat().st_size > 0:
            self.header = _csv_header(self.path)

    def append(self, row):
        """Append one row under an exclusive lock of the file (fcntl): another process appending to
        the same file (the same sweep started twice) neither interleaves with this row nor loses
        its own rows to a header written over them."""
        import fcntl
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "a+", newline="") as fh:
            fcntl.flock(fh, fcntl.LOCK_EX)
            fh.seek(0, os.SEEK_END)
            size = fh.tell()
            if size > 0:
                fh.seek(size - 1)
                if fh.read(1) != "\n":      # a row cut by a crash: start on a fresh line
                    fh.write("\n")
            if self.jsonl:
                fh.write(json.dumps(row, default=_json_default) + "\n")
                fh.flush()
                return
            if size == 0:
                self.header = list(row)
                csv.writer(fh).writerow(self.header)
            elif self.header is None:     # written by another process since this one opened it
                self.header = _csv_header(self.path)
            extra = [k for k in row if k not in self.header]
            if extra:
                raise SweepError("%s: the row has columns %s that the file's header lacks (mixing "
                                 "window and series modes, or other outputs?); write to another file "
                                 "or use JSON lines (.jsonl)" % (self.path, extra))
            csv.writer(fh).writerow([_csv_text(row.get(k, "")) for k in self.header])
            fh.flush()


def _csv_text(v):
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (np.floating, np.integer)):
        return repr(v.item())
    return v


def _json_default(v):
    if isinstance(v, (np.floating, np.integer)):
        return v.item()
    if isinstance(v, Path):
        return str(v)
    raise TypeError("not JSON serialisable: %r" % (v,))


# ================================================================================================
# Time-series statistics
# ================================================================================================

def mser_truncation(x, batch=5):
    """MSER-m truncation point (in samples) of a time series (White 1997; MSER-5 by default).

    The series is cut into k = len(x) // batch consecutive batches (the last len(x) mod batch
    samples are not used for the choice); for d = 0 ... k//2 the statistic var(Z[d:]) / (k - d),
    the squared standard error of the mean of the retained batch means Z, is computed and the
    smallest d is taken (ties: the earliest). Returns d * batch. Series shorter than 4 batches give
    0. The rule discards a transient that biases the mean more than it reduces its noise and never
    more than half of the data.
    """
    x = np.asarray(x, dtype=float).ravel()
    k = x.size // batch
    if k < 4:
        return 0
    z = x[:k * batch].reshape(k, batch).mean(axis=1)
    best_d, best = 0, np.inf
    for d in range(0, k // 2 + 1):
        zz = z[d:]
        stat = zz.var() / zz.size
        if stat < best * (1.0 - 1e-12):
            best, best_d = stat, d
    return best_d * batch


def _block_stats(x, nblocks):
    x = np.asarray(x, dtype=float)
    nb = min(int(nblocks), x.size)
    if x.size == 0:
        return float("nan"), float("nan")
    if nb < 2:
        return float(x.mean()), float("nan")
    return sbm.block_average(x, nb)


def _timeseries():
    try:
        from pymbar import timeseries
    except ImportError as exc:
        raise SweepError("pymbar's timeseries module is missing (Debian: apt-get install "
                         "python3-pymbar; tools/setup-debian.sh installs it): %s" % exc)
    return timeseries


def inefficiency_stats(x, whole=None):
    """Standard error of the mean of a correlated series from its statistical inefficiency.

    g = 1 + 2 sum_t (1 - t/n) C(t)/C(0) (pymbar.timeseries.statisticalInefficiency: the sum runs
    until the autocorrelation first goes negative), err = sqrt(var(x) g / n). With ``whole`` (the
    series before any truncation) also pymbar's own equilibration time (detectEquilibration: the
    start that maximises the number of uncorrelated samples) in samples, else None. Returns
    (g, err, t0); NaN for fewer than 4 samples or a constant series (g = 1, err = 0)."""
    x = np.asarray(x, dtype=float)
    if x.size < 4:
        return float("nan"), float("nan"), None
    if np.ptp(x) == 0.0:
        return 1.0, 0.0, 0
    ts = _timeseries()
    g = float(ts.statisticalInefficiency(x))
    err = math.sqrt(x.var(ddof=1) * g / x.size)
    t_eq = None
    if whole is not None:
        w = np.asarray(whole, dtype=float)
        if w.size >= 4 and np.ptp(w) > 0.0:
            t_eq = int(ts.detectEquilibration(w)[0])
    return g, err, t_eq


def series_statistics(table, derive=None, steady=None, nblocks=10, batch=5, truncation="mser"):
    """Steady-state means and standard errors of a time series table.

    ``table``: dict name -> 1-D array (equal lengths), plus optionally 'step'. ``derive``: callable
    returning a dict of derived series from the table (computed sample by sample). ``steady``: the
    names whose MSER truncation decides the common truncation (default: all quantities). Returns a
    dict with NAME, NAME_err for every quantity, n_samples, n_discarded and steady_step (the first
    retained step, if 'step' is given). See the module docstring for the rule.
    """
    series = {k: np.asarray(v, dtype=float) for k, v in table.items() if k != "step"}
    if derive is not None:
        for k, v in derive(series).items():
            series[k] = np.asarray(v, dtype=float)
    lengths = {v.size for v in series.values()}
    if len(lengths) != 1:
        raise ValueError("series of unequal lengths: %s" % sorted(lengths))
    n = lengths.pop()
    names = list(series) if steady is None else list(steady)
    cut_mser = min(max([mser_truncation(series[k], batch) for k in names] or [0]), n // 2)
    if truncation == "mser":
        cut = cut_mser
    elif truncation == "pymbar":
        cut = min(max([inefficiency_stats(series[k], series[k])[2] or 0 for k in names] or [0]),
                  n // 2)
    else:
        raise ValueError("truncation must be 'mser' or 'pymbar', got %r" % (truncation,))
    out = {}
    t0 = []
    for k, v in series.items():
        mean, err = _block_stats(v[cut:], nblocks)
        out[k] = mean
        out[k + "_err"] = err
        g, err_si, t_eq = inefficiency_stats(v[cut:], v)
        out[k + "_g"] = g
        out[k + "_err_si"] = err_si
        if k in names and t_eq is not None:
            t0.append(t_eq)
    out["t0_pymbar"] = max(t0) if t0 else float("nan")
    out["n_samples"] = n
    out["n_discarded"] = cut
    out["n_discarded_mser"] = cut_mser
    if "step" in table and n > 0:
        out["steady_step"] = int(np.asarray(table["step"])[cut])
    return out


def read_ave_time(path, names):
    """Read a ``fix ave/time ... file`` output (scalar mode): step column + one column per name."""
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[0] == 0:
        raise PointError("%s: no samples recorded" % path)
    if data.shape[1] != len(names) + 1:
        raise PointError("%s: %d columns, expected step + %d" % (path, data.shape[1], len(names)))
    table = {"step": data[:, 0].astype(np.int64)}
    for i, name in enumerate(names):
        table[name] = data[:, i + 1]
    return table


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


def _log_tail(path, n=30):
    try:
        lines = Path(path).read_text(errors="replace").splitlines()
    except OSError:
        return ""
    return "\n".join(lines[-n:])


def _last_error(*texts):
    for text in texts:
        for line in reversed(text.splitlines()):
            if "ERROR" in line:
                return line.strip()
    return ""


# ================================================================================================
# Runners
# ================================================================================================

def _import_lammps():
    try:
        from lammps import lammps
    except ImportError:
        p = str(REPO / "build" / "python")
        if p not in sys.path:
            sys.path.insert(0, p)
        try:
            from lammps import lammps
        except ImportError as exc:
            raise SweepError("the LAMMPS Python module is not importable (put build/python on "
                             "PYTHONPATH): %s" % exc)
    return lammps


_FIX_REF = re.compile(r"^f_([A-Za-z0-9_]+)(?:\[(\d+)\])?$")
_VAR_REF = re.compile(r"^v_([A-Za-z0-9_]+)$")


def extract_output(lmp, name, expr):
    """Value of an output expression in a live LAMMPS instance (see the module docstring)."""
    m = _FIX_REF.match(expr)
    if m:
        fid, idx = m.group(1), m.group(2)
        if idx is None:
            return float(lmp.extract_fix(fid, 0, 0))                  # global scalar
        return float(lmp.extract_fix(fid, 0, 1, int(idx) - 1))        # global vector, 0-based
    # always through a fresh equal-style variable: extract_variable() on an index- or
    # string-style variable hands back LAMMPS' own storage, which the Python module then frees
    # (a double free when LAMMPS is closed)
    varname = "_sweep_" + name
    lmp.command("variable %s delete" % varname)
    lmp.command("variable %s equal %s" % (varname, expr))
    value = lmp.extract_variable(varname, None, 0)                    # LMP_VAR_EQUAL
    if value is None:
        raise PointError("output %s = %s: no such equal-style variable" % (name, expr))
    return float(value)


class _Chdir:
    def __init__(self, path):
        self.path, self.old = path, None

    def __enter__(self):
        self.old = os.getcwd()
        os.chdir(self.path)

    def __exit__(self, *exc):
        os.chdir(self.old)


def _stage_files(job, workdir):
    for f in job.get("files") or ():
        src = Path(f).resolve()
        dst = Path(workdir) / src.name
        if not dst.exists():
            try:
                dst.symlink_to(src)
            except OSError:
                shutil.copy2(src, dst)


def _varargs(point, results_file):
    args = []
    for k, v in point.items():
        args += ["-var", str(k), _lammps_value(v)]
    return args + ["-var", "results", str(results_file)]


def _prepare_point(job, workdir, resume_step=None):
    """Remove a previous attempt's results and series, write the inputs; (results file, wrapper).
    A point resumed from the restart file of step ``resume_step`` keeps the samples of its series
    up to that step (the resumed run appends the later ones)."""
    results_file = workdir / "results.txt"
    series_file = workdir / "series.txt"
    if results_file.exists():
        results_file.unlink()
    if resume_step is None:
        if series_file.exists():
            series_file.unlink()
    else:
        truncate_series(series_file, resume_step + 1)
    return results_file, write_inputs(job, workdir, results_file, series_file, resume_step)


def run_python(job, point, workdir, resume_step=None):
    """Run one point with the LAMMPS Python module; returns raw values (see run_point)."""
    lammps = _import_lammps()
    workdir = Path(workdir)
    results_file, wrapper = _prepare_point(job, workdir, resume_step)
    log = workdir / "log.lammps"
    args = ["-log", str(log), "-screen", "none", "-cite", str(workdir / "log.cite")]
    args += _varargs(point, results_file)
    with _Chdir(workdir):
        lmp = lammps(cmdargs=args)
        try:
            try:
                lmp.file(str(wrapper))
                values = {"dt": float(lmp.extract_global("dt")),
                          "step": float(lmp.extract_global("ntimestep"))}
                for name, expr in job["outputs"].items():
                    values[name] = extract_output(lmp, name, expr)
            except PointError:
                raise
            except Exception as exc:
                raise PointError("LAMMPS: %s" % (str(exc).strip() or type(exc).__name__),
                                 _log_tail(log))
        finally:
            lmp.close()
    return values


def lmp_binary(path=None):
    """The LAMMPS executable: ``path``, else $LUBROUGH_LMP, else <repo>/build/lmp."""
    p = Path(path or os.environ.get(LMP_ENV) or DEFAULT_LMP).absolute()
    if not p.is_file() or not os.access(p, os.X_OK):
        raise SweepError("LAMMPS executable %s not found or not executable" % p)
    return p


def subprocess_command(job, point, workdir, nprocs=1, lmp=None, mpiexec=None, mpiexec_args=()):
    """Command line of a subprocess run (list of strings)."""
    workdir = Path(workdir)
    cmd = [str(lmp_binary(lmp)), "-in", str(workdir / "in.sweep"), "-log", str(workdir / "log.lammps"),
           "-screen", "none", "-cite", str(workdir / "log.cite")]
    cmd += _varargs(point, workdir / "results.txt")
    if int(nprocs) > 1:
        mpi = mpiexec or os.environ.get(MPIEXEC_ENV) or "mpirun"
        cmd = [mpi] + list(mpiexec_args) + ["-np", str(int(nprocs))] + cmd
    return cmd


def run_subprocess(job, point, workdir, nprocs=1, lmp=None, mpiexec=None, mpiexec_args=(),
                   timeout=None, resume_step=None):
    """Run one point as a subprocess of build/lmp (under mpiexec -np K if K > 1)."""
    workdir = Path(workdir)
    results_file, _ = _prepare_point(job, workdir, resume_step)
    cmd = subprocess_command(job, point, workdir, nprocs, lmp, mpiexec, mpiexec_args)
    env = dict(os.environ)
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    env.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    env.setdefault("OMPI_MCA_rmaps_base_oversubscribe", "1")
    try:
        proc = subprocess.run(cmd, cwd=str(workdir), capture_output=True, text=True, timeout=timeout,
                              env=env)
    except subprocess.TimeoutExpired:
        raise PointError("timed out after %s s: %s" % (timeout, " ".join(cmd)),
                         _log_tail(workdir / "log.lammps"))
    (workdir / "stdout.txt").write_text(proc.stdout + ("\n--- stderr ---\n" + proc.stderr
                                                       if proc.stderr else ""))
    tail = _log_tail(workdir / "log.lammps")
    if proc.returncode != 0:
        err = _last_error(tail, proc.stdout, proc.stderr) or proc.stderr.strip()[-500:]
        raise PointError("exit status %d: %s" % (proc.returncode, err), tail)
    return parse_results_file(results_file)


# ================================================================================================
# Checkpoints: points longer than a job may run
# ================================================================================================

#: restart files an input writes when it gets ``-var checkpoint S`` (examples/in.shear: one every
#: S strain units, named by their time step) and continues from with ``-var resume FILE``
CHECKPOINT_GLOB = "ckpt.*.restart"
#: what a finished point keeps of its restart files (not a checkpoint: a rerun starts afresh)
FINAL_RESTART = "final.restart"
_CKPT_STEP = re.compile(r"^ckpt\.(\d+)\.restart$")


def checkpoints(workdir):
    """The restart files of a point's work directory as (step, path), oldest first."""
    found = []
    for f in Path(workdir).glob(CHECKPOINT_GLOB):
        m = _CKPT_STEP.match(f.name)
        if m:
            found.append((int(m.group(1)), f))
    return sorted(found)


def truncate_series(path, step):
    """Keep the comment lines and the complete samples before time step ``step`` of a series
    file (a line cut by a kill goes too)."""
    path = Path(path)
    if not path.exists():
        return
    kept = []
    for line in path.read_text().splitlines(keepends=True):
        w = line.split()
        if not w or line.startswith("#"):
            kept.append(line)
            continue
        try:
            s = int(float(w[0]))
        except ValueError:
            continue        # a line cut by the kill
        if s < step and line.endswith("\n"):
            kept.append(line)
    path.write_text("".join(kept))


def drop_repeated_samples(path):
    """Keep the first sample of every time step of a series file. A resumed run records the step
    of its restart file again at its setup; the cut run's sample of that step stays (the two agree
    to round-off where pair lubrough stored the pairs' separations with the restart file, and
    differ by the setup's kick in a restart file of format 1)."""
    path = Path(path)
    seen, kept = set(), []
    for line in path.read_text().splitlines(keepends=True):
        w = line.split()
        if w and not line.startswith("#"):
            if w[0] in seen:
                continue
            seen.add(w[0])
        kept.append(line)
    path.write_text("".join(kept))


def _restart_unreadable(workdir):
    """Did the last run of a point stop while reading its restart file (one cut while it was
    written)? LAMMPS logs 'Reading restart file' when it starts and 'read_restart CPU' when done."""
    try:
        text = (Path(workdir) / "log.lammps").read_text(errors="replace")
    except OSError:
        return False
    return "Reading restart file" in text and "read_restart CPU" not in text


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
    row["wall_s"] = round(time.time() - t0, 3)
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


def _default_workdir(out):
    out = Path(out)
    return out.with_name(out.stem + ".d")


def run_points(input, points, out, outputs=None, series=None, series_every=None, derive=None,
               steady=None, nblocks=10, files=(), workdir=None, resume=True, nprocs=1, jobs=1,
               runner=None, lmp=None, mpiexec=None, mpiexec_args=(), timeout=None, progress=True,
               checkpoint=None, truncation="mser", unkeyed=None):
    """Run a list of points of a LAMMPS input and append one result row per point to ``out``.

    Parameters
    ----------
    input : the LAMMPS input (never modified; see the module docstring for the wrapper).
    points : iterable of dicts {variable: value}; each becomes ``-var variable value``.
    out : results file, CSV or .jsonl, appended to as points finish.
    outputs : dict {column: LAMMPS expression} read after the run (e.g. 'f_avg[3]', 'v_eta22').
    series, series_every, derive, steady, nblocks : the series mode (module docstring); ``series``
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
        from tqdm import tqdm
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


def phi_sweep(phis, mus, N, strain, out="shear.csv", Rep=None, kappa=None, seed=None, extra=None,
              mode="window", input=None, **kwargs):
    """Sweep examples/in.shear over volume fractions ``phis`` and friction coefficients ``mus``.

    Every point passes phi, mu, N, strain (and Rep, kappa, seed and the ``extra`` dict when given;
    otherwise the example's defaults hold). ``mode``: 'window' (in.shear's own average over the last
    half of the strain) or 'series' (time series of the stress parts over the whole production run,
    MSER-5 transient removal, block-averaged errors; module docstring). Other keyword arguments go
    to :func:`run_points` (nprocs, jobs, resume, workdir, progress, runner, ...). Returns its
    :class:`SweepResult`.
    """
    fixed = {"N": N, "strain": strain}
    for name, v in (("Rep", Rep), ("kappa", kappa), ("seed", seed)):
        if v is not None:
            fixed[name] = v
    fixed.update(extra or {})
    points = grid_points({"phi": list(phis), "mu": list(mus)}, fixed)
    if mode == "window":
        series = {}
    elif mode == "series":
        series = {"series": SHEAR_SERIES, "series_every": SHEAR_SERIES_EVERY,
                  "derive": shear_derive}
    else:
        raise SweepError("mode must be 'window' or 'series', got %r" % (mode,))
    return run_points(input or SHEAR_INPUT, points, out, outputs=SHEAR_OUTPUTS, **series, **kwargs)


# ================================================================================================
# Command line
# ================================================================================================

def _parse_assign(text, what):
    if "=" not in text:
        raise SweepError("%s %r: expected NAME=VALUE" % (what, text))
    name, value = text.split("=", 1)
    name = name.strip()
    if not name:
        raise SweepError("%s %r: empty name" % (what, text))
    return name, value.strip()


def _parse_outputs(items, what):
    """--output NAME=EXPR or --output EXPR (name derived: v_eta22 -> eta22, f_avg[3] -> f_avg_3)."""
    outputs = {}
    for item in items or ():
        if re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", item):
            name, expr = _parse_assign(item, what)
        else:
            expr = item.strip()
            m = _VAR_REF.match(expr)
            name = m.group(1) if m else re.sub(r"\W+", "_", expr).strip("_")
        if name in outputs:
            raise SweepError("%s: column %r given twice" % (what, name))
        outputs[name] = expr
    return outputs


def _common_args(p):
    p.add_argument("--out", required=True, help="results file (.csv or .jsonl), appended to")
    p.add_argument("--resume", action="store_true",
                   help="skip the points already in --out (required when --out exists)")
    p.add_argument("--overwrite", action="store_true", help="delete --out first")
    p.add_argument("--np", type=int, default=1,
                   help="MPI ranks per point; > 1 runs each point as 'mpirun -np K build/lmp'")
    p.add_argument("--jobs", type=int, default=1,
                   help="points run at the same time (subprocess runner; mind the cores)")
    p.add_argument("--runner", choices=("python", "subprocess"),
                   help="default: python for --np 1 --jobs 1, else subprocess")
    p.add_argument("--workdir", help="parent of the point directories (default: <out stem>.d)")
    p.add_argument("--lmp", help="LAMMPS executable (default $LUBROUGH_LMP or build/lmp)")
    p.add_argument("--mpiexec", help="MPI launcher (default $LUBROUGH_MPIEXEC or mpirun)")
    p.add_argument("--timeout", type=float, help="time limit per point, s (subprocess runner)")
    p.add_argument("--file", action="append", default=[],
                   help="auxiliary file the input reads, linked into every point directory")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--checkpoint", type=float, metavar="STRAIN",
                   help="(series mode) a restart file every STRAIN strain units per point; a "
                        "rerun with --resume continues a cut point from its newest one")


def build_parser():
    parser = argparse.ArgumentParser(
        prog="lubrough-sweep",
        description="Parameter sweeps of LAMMPS inputs, one LAMMPS run per point, resumable.")
    sub = parser.add_subparsers(dest="command", required=True)

    s = sub.add_parser("shear", help="examples/in.shear over phi x mu",
                       description="Sweep examples/in.shear over phi x mu (eta_r, eta_ii and "
                                   "their contact/lubrication parts).")
    s.add_argument("--phi", type=float, nargs="+", required=True)
    s.add_argument("--mu", type=float, nargs="+", required=True)
    s.add_argument("--N", type=int, required=True, help="number of spheres")
    s.add_argument("--strain", type=float, required=True, help="sheared strain")
    s.add_argument("--Rep", type=float, help="particle Reynolds number (default: the example's)")
    s.add_argument("--kappa", type=float, help="stiffness kn/(eta gdot a) (default: the example's)")
    s.add_argument("--seed", type=int, help="random seed (default: the example's)")
    s.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="another variable of the example, fixed")
    s.add_argument("--mode", choices=("window", "series"), default="window",
                   help="window: the example's average; series: time series + MSER-5 + blocks")
    s.add_argument("--input", help="the shear input (default examples/in.shear)")
    _common_args(s)

    g = sub.add_parser("generic", help="any input over a grid of variables",
                       description="Sweep any LAMMPS input whose parameters are index variables.")
    g.add_argument("--input", required=True)
    g.add_argument("--grid", action="append", default=[], metavar="NAME=V1,V2,...",
                   help="a swept variable (repeat for a Cartesian product)")
    g.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="a fixed variable")
    g.add_argument("--output", action="append", default=[], metavar="[NAME=]EXPR",
                   help="a value read after the run, e.g. eta22=v_eta22 or f_avg[3]")
    g.add_argument("--series", action="append", default=[], metavar="[NAME=]EXPR",
                   help="a quantity recorded during the last run (series mode)")
    g.add_argument("--every", help="series sampling interval in steps (LAMMPS expression)")
    g.add_argument("--nblocks", type=int, default=10, help="blocks of the series errors")
    _common_args(g)
    return parser


def _runner_kwargs(args):
    return dict(nprocs=args.np, jobs=args.jobs, runner=args.runner, workdir=args.workdir,
                lmp=args.lmp, mpiexec=args.mpiexec, timeout=args.timeout, files=args.file,
                progress=not args.no_progress, checkpoint=args.checkpoint)


def main(argv=None):
    """Entry point of ``tools/lubrough-sweep``; returns the exit status (1 if a point failed)."""
    args = build_parser().parse_args(argv)
    out = Path(args.out)
    try:
        if out.exists() and out.stat().st_size > 0:
            if args.overwrite:
                out.unlink()
            elif not args.resume:
                raise SweepError("%s exists: add --resume to continue it or --overwrite to start "
                                 "again" % out)
        kw = _runner_kwargs(args)
        if args.command == "shear":
            extra = dict(_parse_assign(t, "--set") for t in args.set)
            res = phi_sweep(args.phi, args.mu, args.N, args.strain, out=out, Rep=args.Rep,
                            kappa=args.kappa, seed=args.seed, extra=extra, mode=args.mode,
                            input=args.input, **kw)
        else:
            grid = {}
            for t in args.grid:
                name, values = _parse_assign(t, "--grid")
                grid[name] = [v.strip() for v in values.split(",") if v.strip()]
                if not grid[name]:
                    raise SweepError("--grid %s has no values" % t)
            fixed = dict(_parse_assign(t, "--set") for t in args.set)
            both = set(grid) & set(fixed)
            if both:
                raise SweepError("variables both swept and fixed: %s" % sorted(both))
            outputs = _parse_outputs(args.output, "--output")
            series = _parse_outputs(args.series, "--series")
            res = run_points(args.input, grid_points(grid, fixed), out, outputs=outputs,
                             series=series or None, series_every=args.every,
                             nblocks=args.nblocks, **kw)
    except SweepError as exc:
        print("lubrough-sweep: error: %s" % exc, file=sys.stderr)
        return 2
    print("lubrough-sweep: %s: %d run, %d skipped, %d failed"
          % (out, len(res.ran), len(res.skipped), len(res.failed)), file=sys.stderr)
    for k, msg in res.failed.items():
        print("  failed %s: %s" % (k, msg), file=sys.stderr)
    return 1 if res.failed else 0


if __name__ == "__main__":
    sys.exit(main())
