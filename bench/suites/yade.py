"""bench/run.py yade and yade-series: the race with Yade 2023.02a and both codes' stress series."""

import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from . import common
from .common import HERE, PACK_SEED, REPO, RESULTS, packing, parse_timing, run_mpi, write_csv


# the race with Yade 2023.02a (Debian's yade; installed here only when this subcommand runs)

YADE_HEADER = ["code", "ranks", "phi", "N", "dt_source", "dt", "pairs_in_range", "repeats",
               "min_s_per_particle_step", "median_s_per_particle_step", "min_s_per_strain", "sxy", "syy"]
RACE = dict(E=1e7, ktratio=0.5, mu=0.5, eps=1e-3, cutlub=2.0, theta=0.55)
# the factor of fix lubrough/timestep the examples use: examples/in.shear's default dtfactor
DT_FACTOR = float(re.search(r"^variable\s+dtfactor\s+index\s+(\S+)",
                            (REPO / "examples" / "in.shear").read_text(), re.M).group(1))
# and its cap (fix lubrough/timestep bound): examples/in.shear's default dtbound
DT_BOUND = float(re.search(r"^variable\s+dtbound\s+index\s+(\S+)",
                           (REPO / "examples" / "in.shear").read_text(), re.M).group(1))


def ensure_yade():
    """Debian's yade (2023.02a on Debian 12), installed with apt-get if it is missing."""
    if shutil.which("yade"):
        return "yade"
    sudo = [] if os.geteuid() == 0 else ["sudo"]
    print("bench yade: installing Debian's yade (apt-get install yade)", flush=True)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    for cmd in (sudo + ["apt-get", "update", "-qq"],
                sudo + ["apt-get", "install", "-y", "-qq", "--no-install-recommends", "yade"]):
        if subprocess.run(cmd, env=env).returncode != 0:
            sys.exit(f"bench yade: {' '.join(cmd)} failed")
    return "yade"


def read_spheres(data):
    """Box lengths (orthogonal box) and (x, y, z, r) of a LAMMPS sphere data file."""
    lines = Path(data).read_text().splitlines()
    box, atoms = [], []
    for i, line in enumerate(lines):
        w = line.split()
        if len(w) == 4 and w[2] in ("xlo", "ylo", "zlo"):
            box.append(float(w[1]) - float(w[0]))
        if w and w[0] == "Atoms":
            j = i + 2
            while j < len(lines) and lines[j].strip():
                a = lines[j].split()
                atoms.append([float(a[4]), float(a[5]), float(a[6]), 0.5 * float(a[2])])
                j += 1
            break
    return np.array(box), np.array(atoms)


def pairs_in_range(data, cutoff):
    """The geometric count of pairs with u_n < cutoff * (r_i + r_j)/2 (periodic, orthogonal box)."""
    # imported here, not at the top: scipy is needed by the yade suites only, and importing it
    # would make every other suite (and bench/report.py, through run.py) depend on it
    from scipy.spatial import cKDTree
    box, a = read_spheres(data)
    x, r = np.mod(a[:, :3], box), a[:, 3]
    pairs = cKDTree(x, boxsize=box).query_pairs(r.max() * (2.0 + cutoff), output_type="ndarray")
    d = x[pairs[:, 0]] - x[pairs[:, 1]]
    d -= box * np.round(d / box)
    ri, rj = r[pairs[:, 0]], r[pairs[:, 1]]
    return int(np.sum(np.linalg.norm(d, axis=1) - ri - rj < 0.5 * cutoff * (ri + rj)))


def race_ours(data, nproc, dt, warm, steps, fixdt=0.0):
    """(s per particle-step of the timed run, dt, sxy, syy) of bench/in.race."""
    args = ["-in", str(HERE / "in.race"), "-var", "data", str(data), "-var", "dt", repr(dt),
            "-var", "warm", str(warm), "-var", "steps", str(steps), "-var", "fixdt", str(fixdt)]
    for k, v in RACE.items():
        args += ["-var", k, str(v)]
    with tempfile.TemporaryDirectory() as d:
        log = run_mpi(nproc, args, d)
    loop, _, nsteps, natoms = parse_timing(log)
    m = re.search(r"^RACE_RESULT dt (\S+) sxy (\S+) syy (\S+)", log, re.M)
    return loop / (nsteps * natoms), float(m.group(1)), float(m.group(2)), float(m.group(3))


def race_yade(yade, data, dt, warm, steps, mode):
    cmd = [yade, "-j1", "-n", "-x", str(HERE / "yade_shear.py"), str(data)] + \
          [str(RACE[k]) for k in ("E", "ktratio", "mu", "eps", "cutlub", "theta")] + \
          [repr(dt), str(warm), str(steps), mode]
    with tempfile.TemporaryDirectory() as d:
        res = subprocess.run(cmd, cwd=d, env=dict(os.environ, OMP_NUM_THREADS="1"),
                             capture_output=True, text=True)
    m = re.search(r"^YADE_RESULT (.*)$", res.stdout, re.M)
    if res.returncode != 0 or not m:
        sys.exit(f"bench yade: {' '.join(cmd)} failed:\n{res.stdout[-2000:]}{res.stderr[-2000:]}")
    return json.loads(m.group(1))


def bench_yade(args):
    """The same packing and the same physics in pair lubrough and in Yade 2023.02a, one core each
    (and ours on 2 MPI ranks), timed alternately in one run: per particle-step at one common step
    (ours from fix lubrough/timestep at DT_FACTOR), and per unit strain with each code at its own
    automatic step (Yade: GlobalStiffnessTimeStepper, safety 0.8). Before timing anything, Yade's
    interaction count in a fresh scene must equal the geometric count of pairs in range."""
    yade = ensure_yade()
    # (N, phi, with Yade): Yade on the N = 1000 packings; ours alone at N = 10^4
    cases = [(300, 0.50, True)] if args.quick else [(1000, 0.45, True), (1000, 0.50, True),
                                                     (10000, 0.50, False)]
    warm, steps = (20, 100) if args.quick else (200, 2000)
    rows = []
    for n, phi, with_yade in cases:
        data = packing(n, phi)
        geo = pairs_in_range(data, RACE["cutlub"])
        _, dt, _, _ = race_ours(data, 1, 1e-6, warm, 1, fixdt=DT_FACTOR)
        if with_yade:
            check = race_yade(yade, data, dt, 0, 0, "fixed")
            if check["pairs_at_start"] != geo:
                sys.exit(f"bench yade: the Yade scene has {check['pairs_at_start']} interactions, the "
                         f"packing {geo} pairs in range (N {n}, phi {phi}): Yade's collider missed "
                         "pairs; not timing")
        res = {k: [] for k in ("ours1", "ours2", "yade", "yade_gsts")}
        for _ in range(args.repeats):
            res["ours1"].append(race_ours(data, 1, dt, warm, steps))
            res["ours2"].append(race_ours(data, 2, dt, warm, steps))
            if not with_yade:
                continue
            y = race_yade(yade, data, dt, warm, steps, "fixed")
            res["yade"].append((y["wall"] / (y["steps"] * y["atoms"]), y["dt"], y["sxy"], y["syy"]))
            y = race_yade(yade, data, dt, warm, steps, "gsts")
            res["yade_gsts"].append((y["wall"] / (y["steps"] * y["atoms"]), y["dt"], y["sxy"], y["syy"]))
        for key, code, ranks, src in (("ours1", "pair lubrough", 1, f"fix lubrough/timestep {DT_FACTOR}"),
                                      ("ours2", "pair lubrough", 2, f"fix lubrough/timestep {DT_FACTOR}"),
                                      ("yade", "Yade 2023.02a", 1, "the same as ours"),
                                      ("yade_gsts", "Yade 2023.02a", 1, "GlobalStiffnessTimeStepper 0.8")):
            t = [r[0] for r in res[key]]
            if not t:
                continue
            dtk = res[key][0][1]
            rows.append([code, ranks, phi, n, src, dtk, geo, len(t), min(t), statistics.median(t),
                         min(t) * n / dtk, res[key][0][2], res[key][0][3]])
            print(f"N {n} phi {phi} {code} {ranks} rank(s), dt {dtk:.4g} ({src}): "
                  f"{min(t) * 1e9:.0f} ns per particle-step, {min(t) * n / dtk:.0f} s per unit strain",
                  flush=True)
    write_csv("yade" + ("_quick" if args.quick else ""), YADE_HEADER, rows)


# the cross-check with Yade: both codes' stress series from one packing (tools/lubrough-validate)

SERIES_PARTS = ("NC", "SC", "NL", "SL")
SERIES_COLUMNS = ["strain"] + [f"{p}_{c}" for p in SERIES_PARTS for c in ("xx", "yy", "zz", "xy")]


def series_complete(path, strain):
    """Is the series file there and does it reach the strain (within one sample)?"""
    if not Path(path).exists():
        return False
    try:
        data = np.loadtxt(path, comments="#", ndmin=2)
    except ValueError:
        return False
    if data.shape[0] < 2:
        return False
    col = 1 if data.shape[1] == len(SERIES_COLUMNS) + 1 else 0   # ours: a step column first
    step = data[-1, col] - data[-2, col]
    return data[-1, col] >= strain - 1.5 * step


def bench_yade_series(args):
    """The stress series of pair lubrough and of Yade 2023.02a on one packing, at one time step
    (ours from fix lubrough/timestep at DT_FACTOR), the two runs side by side on one core each;
    files yade_series_<N>_<phi>_{ours,yade}.txt in --series-dir (a finished file is kept: a rerun
    resumes with what is missing). The Yade scene's interaction count is asserted first."""
    yade = ensure_yade()
    outdir = Path(args.series_dir or RESULTS).resolve()    # the two runs have other working dirs
    outdir.mkdir(parents=True, exist_ok=True)
    n = 300 if args.quick else args.series_n
    strain = 0.002 if args.quick else args.series_strain
    seed = args.series_seed
    for phi in args.phi:
        data = packing(n, phi, seed)
        geo = pairs_in_range(data, RACE["cutlub"])
        _, dt, _, _ = race_ours(data, 1, 1e-6, 1, 1, fixdt=DT_FACTOR)
        steps = int(round(strain / dt))
        every = max(1, int(round(0.01 / dt))) if not args.quick else 10
        # the bench's packing keeps the names of the first cross-checks; another one says its seed
        stem = f"yade_series_{n}_{phi:.3f}" + ("" if seed == PACK_SEED else f"_s{seed}")
        ours = outdir / f"{stem}_ours.txt"
        theirs = outdir / f"{stem}_yade.txt"
        meta = outdir / f"{stem}.json"
        if meta.exists() and not args.series_collect:
            # series of another time step (an earlier build's estimate) are not resumed or mixed
            # with this step's: they are set aside (git keeps the committed ones)
            prev = json.loads(meta.read_text()).get("dt")
            if prev is not None and abs(prev - dt) > 1e-9 * dt:
                for p in (outdir.glob(f"{stem}_ours*"), outdir.glob(f"{stem}_yade*")):
                    for q in p:
                        q.unlink()
                meta.unlink()
                print(f"bench yade-series: N {n} phi {phi}: the time step is {dt:.4g}, the stored "
                      f"series were run at {prev:.4g}: they are set aside and run again", flush=True)
        for path in (ours, theirs):     # a run that finished while its bench was cut
            part = Path(f"{path}.part")
            if not path.exists() and series_complete(part, strain):
                part.replace(path)
        if args.series_collect:         # only that, and the record of the settings
            old = json.loads(meta.read_text()) if meta.exists() else {}
            old.update(dict(N=n, phi=phi, seed=seed, dt=dt, steps=steps, every=every, strain=strain,
                            pairs_in_range=geo, parameters=RACE))
            meta.write_text(json.dumps(old, indent=1) + "\n")
            continue
        procs, t0 = [], time.time()
        if not series_complete(theirs, strain):
            check = race_yade(yade, data, dt, 0, 0, "fixed")
            if check["pairs_at_start"] != geo:
                sys.exit(f"bench yade-series: the Yade scene has {check['pairs_at_start']} interactions, "
                         f"the packing {geo} pairs in range (N {n}, phi {phi}): not running")
            cmd = [yade, "-j1", "-n", "-x", str(HERE / "yade_shear.py"), str(data)] + \
                  [str(RACE[k]) for k in ("E", "ktratio", "mu", "eps", "cutlub", "theta")] + \
                  [repr(dt), "0", str(steps), f"series:{theirs}.part:{every}"]
            ylog = open(Path(tempfile.mkdtemp(prefix="yade_series_")) / "yade.out", "w+")
            procs.append(("yade", theirs, subprocess.Popen(
                cmd, cwd=outdir, env=dict(os.environ, OMP_NUM_THREADS="1"),
                stdout=ylog, stderr=subprocess.STDOUT, text=True), ylog))
        if not series_complete(ours, strain):
            cargs = ["-in", str(HERE / "in.race"), "-var", "data", str(data), "-var", "dt", repr(dt),
                     "-var", "warm", "0", "-var", "steps", str(steps), "-var", "series",
                     f"{ours}.part", "-var", "every", str(every)]
            for k, v in RACE.items():
                cargs += ["-var", k, str(v)]
            wd = Path(tempfile.mkdtemp(prefix="race_series_"))
            olog = open(wd / "lmp.out", "w+")
            procs.append(("ours", ours, subprocess.Popen(
                [str(common.LMP), "-log", str(wd / "log.lammps"), "-screen", "none", "-nocite"] + cargs,
                cwd=wd, env=dict(os.environ, OMP_NUM_THREADS="1"), stdout=olog,
                stderr=subprocess.STDOUT, text=True), olog))
        walls, failed, ended = {}, [], {}
        while len(ended) < len(procs):          # each code's own end time (they run side by side)
            for code, _, proc, _ in procs:
                if code not in ended and proc.poll() is not None:
                    ended[code] = time.time() - t0
            time.sleep(1.0)
        for code, path, proc, logf in procs:
            logf.seek(0)
            out = logf.read()
            logf.close()
            if proc.returncode != 0:
                failed.append(f"{code} failed:\n{out[-3000:]}")
                continue
            Path(f"{path}.part").replace(path)
            walls[code] = round(ended[code], 1)
        old = json.loads(meta.read_text()) if meta.exists() else {}
        old.update(dict(N=n, phi=phi, seed=seed, dt=dt, steps=steps, every=every, strain=strain,
                        pairs_in_range=geo, parameters=RACE))
        old.update({f"wall_s_{k}": v for k, v in walls.items()})
        meta.write_text(json.dumps(old, indent=1) + "\n")
        if failed:     # what finished is kept: a rerun runs only the rest
            sys.exit("bench yade-series: " + "\n".join(failed))
        print(f"bench yade-series: N {n} phi {phi}: dt {dt:.4g}, {steps} steps; wall {walls} s",
              flush=True)
