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
                 "accuracy_cost"):
        path = tmp_path / "results" / f"{name}_quick.csv"
        rows = list(csv.reader(path.read_text().splitlines()[1:]))
        assert len(rows) > 1, name
        header, data = rows[0], rows[1:]
        for row in data:
            for h, v in zip(header, row):
                if h.endswith("per_particle_step") or h.endswith("_min_s_per_particle_step"):
                    assert math.isfinite(float(v)) and float(v) > 0.0, (name, h, v)
    out = tmp_path / "performance.md"
    res = subprocess.run([sys.executable, str(REPO / "bench" / "report.py"), "--quick", "--out", str(out)],
                         env=env, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    text = out.read_text()
    for section in ("Accuracy versus cost", "Cost of each effect", "Against the LAMMPS baselines",
                    "Scaling", "Near jamming"):
        assert section in text
