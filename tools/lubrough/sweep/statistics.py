"""Steady-state statistics of a point's time series: the MSER transient cut, block-averaged
errors, pymbar's statistical inefficiency; the reader of the series file."""

import math

import numpy as np

from .. import sbm
from .common import PointError, SweepError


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
    # imported here: pymbar is optional (only the series mode needs it) and slow to
    # import (about 0.4 s)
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
    retained step, if 'step' is given). See the package docstring for the rule.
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
