"""bench/run.py dt-limit, dt-estimate, dt-calibrate and dt-track: the stability limit of the time
step and what the estimate of pair lubrough and fix lubrough/timestep makes of it. They share the
dt-limit results (dt_rows, dt_limit_table) and the runs of bench/in.dtlimit."""

import math
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from .common import HERE, REPO, RESULTS, add_row_locked, block_average, packing, read_csv_rows, \
    run_lmp, RunFailed, write_csv


# the stability limit of the time step

DT_PHIS = [0.40, 0.45, 0.50, 0.55, round(0.995 * 0.58, 4)]
#: packings per phi (bench/in.pack's seed): the limit is set by rare events of a packing, so one
#: packing per phi cannot tell the estimate's error from the scatter of the limit
DT_SEEDS = [9127, 4711]
DT_HEADER = ["phi", "N", "kappa", "seed", "rung", "dt", "steps", "finite", "estimate_bound",
             "estimate_engaged", "estimate_min", "loop_s"]
DT_EVERY = 100    # steps between the refreshed estimates of fix lubrough/timestep ... every


def dt_rows(name):
    """The dt-limit results as dicts (numbers converted; finite a bool)."""
    out = []
    for r in read_csv_rows(name, DT_HEADER):
        d = dict(zip(DT_HEADER, r))
        for key in ("phi", "kappa", "dt", "estimate_bound", "estimate_engaged", "estimate_min", "loop_s"):
            d[key] = float(d[key]) if d[key] else float("nan")
        for key in ("N", "seed", "steps"):
            d[key] = int(d[key])
        # a rung k (dt = bound x 2^(k/4)) is an integer, or a half rung of the refinement
        k = float(d["rung"])
        d["rung"] = int(k) if k.is_integer() else k
        d["finite"] = d["finite"] == "True"
        out.append(d)
    return out


def series_file(sdir, phi, kappa, seed, k):
    """The stress series of one rung (the stiffness in the name only where it is not 1e7)."""
    tag = "" if kappa == 1e7 else f"_kappa{kappa:g}"
    return Path(sdir) / f"phi{phi}{tag}_s{seed}_k{k}.txt"


def dtlimit_point(data, dt, kappa, strain, workdir, estimates=False):
    """One sheared run of bench/in.dtlimit; (finite, series array, log) where series columns are
    strain, sigma_xy, sigma_yy, sigma_zz, contacts (block averages over 0.01 strain). With
    ``estimates`` the refreshed estimate is written to <workdir>/estimates.txt as well."""
    args = ["-in", str(HERE / "in.dtlimit"), "-var", "data", str(data), "-var", "dt", repr(dt),
            "-var", "kappa", str(kappa), "-var", "strain", str(strain), "-var", "series", "series.txt",
            "-var", "fixevery", str(DT_EVERY), "-var", "estimates", "1" if estimates else "0"]
    try:
        log = run_lmp(args, workdir, fatal=False)
    except RunFailed as e:
        return False, None, str(e)
    series = np.loadtxt(Path(workdir) / "series.txt", comments="#", ndmin=2)
    finite = bool(np.all(np.isfinite(series)))
    return finite, series[:, 1:], log


def series_deviation(a, b, early=0.5):
    """How far run a is from run b (the dt/2 run), relative to the mean magnitude of b's series:
    the largest of (1) the mean sigma_xy and sigma_yy over the whole strain and (2) their series
    over the first ``early`` of it. Later, trajectories of a sheared suspension decorrelate (a
    single contact event at a slightly different strain moves the series by a few percent while
    the means agree to 0.1 %), so the series are compared only where they are still one
    trajectory; both sampled at the same strains."""
    n = min(len(a), len(b))
    ne = max(1, int(round(early * n)))
    out = 0.0
    for col in (1, 2):
        ref = b[:n, col]
        scale = np.mean(np.abs(ref))
        out = max(out, abs(np.mean(a[:n, col]) - np.mean(ref)) / scale,
                  float(np.max(np.abs(a[:ne, col] - ref[:ne]))) / scale)
    return out


def dtlimit_setup_log(data, kappa, dt):
    """The log of bench/in.dtlimit run for 0 strain at step dt: the estimates pair lubrough and
    fix lubrough/timestep print at the start of the shear."""
    with tempfile.TemporaryDirectory() as d:
        return run_lmp(["-in", str(HERE / "in.dtlimit"), "-var", "data", str(data), "-var", "dt",
                        repr(dt), "-var", "kappa", str(kappa), "-var", "strain", "0"], d)


#: the constant C of pair lubrough's estimate dt = C min_i sqrt(m_i/K_i): this build's (from its
#: source) and the one before its calibration against bench/run.py dt-limit, with the date from
#: which results files carry the calibrated one
C_BEFORE_CALIBRATION = 0.8 * math.sqrt(2.0)
CALIBRATED_FROM = "2026-12-17 08:30"


def estimate_constant(machine=None):
    """C of the build that wrote a results file (its machine-and-date line; None: this build)."""
    m = re.search(r"(\d{4}-\d\d-\d\d \d\d:\d\d) UTC", machine or "")
    if m and m.group(1) < CALIBRATED_FROM:
        return C_BEFORE_CALIBRATION
    # the pair style's sources: pair_lubrough.cpp, or the file its time-step estimators moved to
    src = "".join(p.read_text() for p in sorted((REPO / "src" / "USER-LUBROUGH").glob("pair_lubrough*.cpp")))
    return float(re.search(r"DT_ENGAGED = ([0-9.]+);", src).group(1))


# the date from which fix lubrough/timestep caps the step (keyword bound, default 2.5)
BOUNDED_FROM = "2026-12-18 05:50"


def before_bound(machine):
    """Whether a results file (its machine-and-date line) was written before the cap of fix
    lubrough/timestep existed: its automatic steps are the uncapped estimate's."""
    m = re.search(r"(\d{4}-\d\d-\d\d \d\d:\d\d) UTC", machine or "")
    return bool(m) and m.group(1) < BOUNDED_FROM


def log_number(pattern, log):
    m = re.findall(pattern, log)
    return m[0] if m else ""


ENGAGED_RE = r"Fix lubrough/timestep: estimated stable step ([0-9.eE+-]+)"
MIN_RE = r"smallest estimated stable step of this run ([0-9.eE+-]+)"
BOUND_RE = r"bound for 12 fully engaged springs: ([0-9.eE+-]+)"


def bench_dt_limit(args):
    """Time steps 2^(k/4) times the bound estimate (k = 0, 1, ...) on sheared packings (DT_SEEDS
    per phi), until a run is lost or non-finite; the stability limit is the largest dt whose run is
    finite with stress series within 1 % of the run at dt/2 (4 rungs lower). Then, from the
    largest finite rung down, the dt/2 rungs the comparison needs are run too (negative k where
    the limit is below twice the bound) until a rung passes, and then the half rung above the
    one that passed (k + 1/2, with its dt/2 rung k - 7/2), so that the limit is resolved to
    2^(1/8) = 1.09x. Every run records the engaged-spring
    estimate at the start of the shear (its fixed point) and the smallest estimate of the run,
    refreshed every DT_EVERY steps at the run's step. Resumable, and safe to run side by side
    (e.g. --phi-dt split over two processes): rows already in bench/results/dt_limit.csv are
    kept."""
    n, strain = (250, 0.05) if args.quick else (300, 1.0)
    name = "dt_limit" + ("_quick" if args.quick else "")
    sdir = RESULTS / (name + "_series")
    sdir.mkdir(parents=True, exist_ok=True)
    phis = [0.50] if args.quick else args.phi_dt
    seeds = DT_SEEDS[:1] if args.quick else args.dt_seeds
    for phi, kappa, seed in ((p, k, s) for p in phis for k in args.dt_kappa for s in seeds):
        data = packing(n, phi, seed)
        done = {r["rung"]: r for r in dt_rows(name)
                if r["phi"] == phi and r["N"] == n and r["seed"] == seed and r["kappa"] == kappa}
        base = None
        for k, r in done.items():
            base = r["dt"] / 2.0 ** (k / 4.0)

        def rung(k):
            nonlocal base
            if base is None:
                # the bound estimate the pair prints, from a run 0 at a nominal step
                base = float(re.search(BOUND_RE, dtlimit_setup_log(data, kappa, 1e-6)).group(1))
            with tempfile.TemporaryDirectory() as d:
                dt = base * 2.0 ** (k / 4.0)
                t0 = time.time()
                finite, series, log = dtlimit_point(data, dt, kappa, strain, d)
                wall = time.time() - t0
                if finite:
                    np.savetxt(series_file(sdir, phi, kappa, seed, k), series,
                               header="strain sigma_xy sigma_yy sigma_zz contacts")
            row = [str(x) for x in (phi, n, kappa, seed, k, dt, round(strain / dt), finite,
                                    log_number(BOUND_RE, log), log_number(ENGAGED_RE, log),
                                    log_number(MIN_RE, log), round(wall, 1))]
            add_row_locked(name, DT_HEADER, row)
            done[k] = dict(zip(DT_HEADER, row), finite=finite, dt=dt)
            print(f"phi {phi} kappa {kappa:g} seed {seed} rung {k}: dt {dt:.4g} finite {finite} ({wall:.0f} s)", flush=True)

        # up the ladder to the first lost rung
        for k in range(0, 17):
            if k not in done:
                rung(k)
            if not done[k]["finite"]:
                break
        # down from the largest finite rung: each needs its dt/2 rung; stop at the first pass
        # of the statistical criterion (the 1 % of the means cannot pass at phi >= 0.55)
        finite_k = sorted((kk for kk, r in done.items() if r["finite"]), reverse=True)
        for k in finite_k:
            if k - 4 not in done:
                rung(k - 4)
            if not done[k - 4]["finite"]:
                continue
            a = np.loadtxt(series_file(sdir, phi, kappa, seed, k), ndmin=2)
            b = np.loadtxt(series_file(sdir, phi, kappa, seed, k - 4), ndmin=2)
            z, early = statistical_deviation(a, b)
            if early <= 0.01 and not (z >= 3.0):    # criterion B (z is nan in quick runs)
                print(f"phi {phi} kappa {kappa:g} seed {seed}: limit at rung {k} (dt {done[k]['dt']:.4g})", flush=True)
                # the half rung above it (2^(1/8) = 1.09x) and its dt/2 rung: the limit to that
                # resolution (dt_limit_table takes the largest passing rung)
                if k + 1 in done and isinstance(k, int):
                    for kk in (k + 0.5, k - 3.5):
                        if kk not in done:
                            rung(kk)
                        if not done[kk]["finite"]:
                            break
                break


def bench_dt_estimate(args):
    """The engaged-spring estimate at its fixed point (fix lubrough/timestep 1.0 reset no) and the
    bound, at the start of the shear of each dt-limit packing."""
    name = "dt_limit" + ("_quick" if args.quick else "")
    out = []
    for phi, n, kappa, seed in sorted({(r["phi"], r["N"], r["kappa"], r["seed"]) for r in dt_rows(name)}):
        log = dtlimit_setup_log(packing(n, phi, seed), kappa, 1e-6)
        eng = float(re.search(ENGAGED_RE, log).group(1))
        bound = float(re.search(BOUND_RE, log).group(1))
        out.append([phi, n, kappa, seed, bound, eng])
        print(f"phi {phi} seed {seed}: bound {bound:.4g}, engaged estimate {eng:.4g}")
    write_csv("dt_estimate" + ("_quick" if args.quick else ""),
              ["phi", "N", "kappa", "seed", "bound", "engaged_fixed_point"], out)


def bench_dt_calibrate(args):
    """The constant of pair lubrough's estimate, dt = C sqrt(m/K(dt)), that the dt-limit runs
    allow: per run, L / sqrt(m/K(L)) with L its limit (criterion B) and K the engaged stiffness at
    the start of its shear at the step L (from the estimate E the pair prints at time step L and the
    build's own C: sqrt(m/K) = E/C). C at or below the smallest keeps the fixed point of fix
    lubrough/timestep at or below every measured limit."""
    name = "dt_limit" + ("_quick" if args.quick else "")
    c_build = estimate_constant()
    out = []
    for (phi, kappa, seed), v in dt_limit_table(name).items():
        if v["limit_stat"] is None:
            continue
        n = next(iter(v["rows"].values()))["N"]
        lim = v["rows"][v["limit_stat"]]["dt"]
        log = dtlimit_setup_log(packing(n, phi, seed), kappa, lim)
        est = float(re.search(r"from the springs engaged: ([0-9.eE+-]+) \(at time step", log).group(1))
        ratio = lim / (est / c_build)
        out.append([phi, n, kappa, seed, lim, est, c_build, ratio])
        print(f"phi {phi} kappa {kappa:g} seed {seed}: L {lim:.4g}, L / sqrt(m/K(L)) = {ratio:.3f}")
    write_csv("dt_calibration" + ("_quick" if args.quick else ""),
              ["phi", "N", "kappa", "seed", "limit", "estimate_at_limit", "C_build", "limit_over_sqrt_m_K"],
              out)


DT_TRACK_HEADER = ["phi", "N", "kappa", "seed", "limit", "refreshes", "first", "median", "mean",
                   "smallest"]


def bench_dt_track(args):
    """How the estimate tracks the limit during a run: each dt-limit packing's limit run (criterion
    B) again at its step L, with the estimate refreshed every DT_EVERY steps and written each time
    (fix lubrough/timestep ... every, its 4th value); per run the first, median, mean and smallest
    refreshed estimate. The limit over each of them, and their spread over the packings, say
    which statistic of the sheared state the limit follows."""
    name = "dt_limit" + ("_quick" if args.quick else "")
    strain = 0.05 if args.quick else 1.0    # as the dt-limit runs
    out = []
    for (phi, kappa, seed), v in dt_limit_table(name).items():
        if v["limit_stat"] is None:
            continue
        r = v["rows"][v["limit_stat"]]
        lim, n = r["dt"], r["N"]
        with tempfile.TemporaryDirectory() as d:
            finite, _, log = dtlimit_point(packing(n, phi, seed), lim, kappa, strain, d, estimates=True)
            if not finite:
                sys.exit(f"bench dt-track: the limit run of phi {phi} kappa {kappa:g} seed {seed} is "
                         f"not finite this time:\n{log[-2000:]}")
            est = np.loadtxt(Path(d) / "estimates.txt", comments="#", ndmin=2)[:, 1]
        est = est[est > 0.0]    # before the first refresh the value is 0
        if not len(est):
            continue
        row = [phi, n, kappa, seed, lim, len(est), est[0], float(np.median(est)), float(np.mean(est)),
               float(est.min())]
        out.append(row)
        print(f"phi {phi} kappa {kappa:g} seed {seed}: L {lim:.4g}, L / median refreshed "
              f"{lim / row[7]:.3f} ({len(est)} refreshes)", flush=True)
    write_csv("dt_track" + ("_quick" if args.quick else ""), DT_TRACK_HEADER, out)


def statistical_deviation(a, b, early=0.1, nblocks=5):
    """The statistical criterion of the dt-limit: (largest |mean_a - mean_b| over the combined
    block-average error of sigma_xy and sigma_yy over the whole strain, largest deviation of
    their series over its first ``early``, relative to b's mean magnitude). Within its first
    0.1 strain unit a run is still one trajectory with its dt/2 run, so the early series measure
    the integration error; the means are compared within their statistical errors, since later
    the trajectories decorrelate (at phi >= 0.55 and N = 300 the means of two runs then differ
    by a few percent whatever the step)."""
    n = min(len(a), len(b))
    ne = max(1, int(round(early * n)))
    z = dev = 0.0
    for col in (1, 2):
        dev = max(dev, float(np.max(np.abs(a[:ne, col] - b[:ne, col]))) / np.mean(np.abs(b[:n, col])))
        if n < 2 * nblocks:    # too short for error bars (quick mode): the means are not compared
            z = float("nan")
            continue
        ma, ea = block_average(a[:n, col], nblocks)
        mb, eb = block_average(b[:n, col], nblocks)
        z = max(z, abs(ma - mb) / max(math.hypot(ea, eb), 1e-300))
    return z, dev


def dt_limit_table(name="dt_limit"):
    """Per (phi, kappa, seed), from bench/results/<name>.csv and its series: the limit by the issue's
    criterion (largest finite rung whose series are within 1 % of its dt/2 rung,
    series_deviation) and by the statistical one (statistical_deviation: means within 3 combined
    standard errors, the first 0.1 strain within 1 %), with the deviations, the first lost rung,
    the estimate at the start of the shear and the smallest refreshed estimate of the limit's
    run."""
    rows = dt_rows(name)
    sdir = RESULTS / (name + "_series")
    out = {}
    for phi, kappa, seed in sorted({(r["phi"], r["kappa"], r["seed"]) for r in rows}):
        rr = {r["rung"]: r for r in rows if r["phi"] == phi and r["seed"] == seed and r["kappa"] == kappa}
        devs, stat, limit, limit_stat = {}, {}, None, None
        for k, r in sorted(rr.items()):
            if not r["finite"] or (k - 4) not in rr or not rr[k - 4]["finite"]:
                continue
            a = np.loadtxt(series_file(sdir, phi, kappa, seed, k), ndmin=2)
            b = np.loadtxt(series_file(sdir, phi, kappa, seed, k - 4), ndmin=2)
            devs[k] = series_deviation(a, b)
            stat[k] = statistical_deviation(a, b)
            if devs[k] <= 0.01:
                limit = k
            if not (stat[k][0] >= 3.0) and stat[k][1] <= 0.01:    # nan: too short for errors
                limit_stat = k
        lost = [k for k, r in rr.items() if not r["finite"]]
        eng = [r["estimate_engaged"] for r in rr.values() if np.isfinite(r["estimate_engaged"])]
        out[(phi, kappa, seed)] = dict(rows=rr, devs=devs, stat=stat, limit=limit, limit_stat=limit_stat,
                                lost=min(lost) if lost else None,
                                engaged=eng[0] if eng else float("nan"))
    return out
