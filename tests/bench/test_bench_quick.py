"""Smoke test of the benchmark suite: bench/run.py all --quick runs every measurement on tiny
systems and bench/report.py turns the results into a report. No timing is asserted (timings belong
to the benchmarks, not to pass/fail tests); only that every measurement produced finite numbers."""

import csv
import math
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_quick_benchmarks_and_report(tmp_path):
    env = dict(os.environ, LUBROUGH_BENCH_RESULTS=str(tmp_path / "results"),
               LUBROUGH_BENCH_CACHE=str(tmp_path / "cache"))
    res = subprocess.run([sys.executable, str(REPO / "bench" / "run.py"), "all", "--quick", "--repeats", "1"],
                         env=env, capture_output=True, text=True, timeout=900)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    for name in ("effects", "effects_ir", "baselines", "scaling", "hardcase", "accuracy",
                 "accuracy_cost", "inertia", "dt_track"):
        path = tmp_path / "results" / f"{name}_quick.csv"
        rows = list(csv.reader(path.read_text().splitlines()[1:]))
        assert len(rows) > 1, name
        header, data = rows[0], rows[1:]
        for row in data:
            for h, v in zip(header, row):
                if h.endswith("per_particle_step") or h.endswith("_min_s_per_particle_step") \
                        or (name == "inertia" and h in ("eta_r", "eta_22", "eta_33", "dt")):
                    assert math.isfinite(float(v)) and float(v) > 0.0, (name, h, v)
    out = tmp_path / "performance.md"
    res = subprocess.run([sys.executable, str(REPO / "bench" / "report.py"), "--quick", "--out", str(out)],
                         env=env, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    text = out.read_text()
    for section in ("Accuracy versus cost", "Cost of each effect", "Against the LAMMPS baselines",
                    "Scaling", "Near jamming", "The time step the physics allows",
                    "Inertia and stiffness"):
        assert section in text


def test_pairs_in_range_is_the_brute_force_count(tmp_path):
    """bench/run.py yade asserts Yade's interaction count against pairs_in_range(): check that
    count against an O(N^2) minimum-image loop on random spheres in a periodic box."""
    import numpy as np
    sys.path.insert(0, str(REPO / "bench"))
    import run as benchrun
    rng = np.random.default_rng(7)
    n, box, cutoff = 120, np.array([9.0, 10.0, 11.0]), 2.0
    x = rng.uniform(0.0, 1.0, (n, 3)) * box
    r = rng.uniform(0.9, 1.1, n)
    lines = ["test", "", f"{n} atoms", "1 atom types", "",
             f"0 {box[0]} xlo xhi", f"0 {box[1]} ylo yhi", f"0 {box[2]} zlo zhi", "", "Atoms # sphere", ""]
    lines += [f"{i + 1} 1 {2 * r[i]!r} 1.0 {x[i, 0]!r} {x[i, 1]!r} {x[i, 2]!r} 0 0 0" for i in range(n)]
    data = tmp_path / "spheres.data"
    data.write_text("\n".join(lines) + "\n")
    count = 0
    for i in range(n):
        for j in range(i + 1, n):
            d = x[i] - x[j]
            d -= box * np.round(d / box)
            if np.linalg.norm(d) - r[i] - r[j] < 0.5 * cutoff * (r[i] + r[j]):
                count += 1
    assert count > n    # a dense enough test
    assert benchrun.pairs_in_range(data, cutoff) == count
