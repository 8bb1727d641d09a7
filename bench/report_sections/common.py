"""What the sections of doc/performance.md share: where the results are, reading a results file,
formatting a number."""

import csv
import math
import os
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]    # bench/
REPO = HERE.parent
RESULTS = Path(os.environ.get("LUBROUGH_BENCH_RESULTS", HERE / "results"))


def read(name):
    path = RESULTS / f"{name}.csv"
    if not path.exists():
        return None, []
    with open(path) as fh:
        lines = fh.read().splitlines()
    first = lines[0].strip('"') if lines else ""
    machine = first.lstrip("# ").strip() if first.startswith("#") else ""
    rows = list(csv.DictReader(lines[1:] if machine else lines))
    return machine, rows


def f(x, digits=3):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(v):
        return "n/a"
    return f"{v:.{digits}g}"
