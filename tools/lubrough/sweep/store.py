"""What a sweep keeps on disk: the results file (CSV or JSON lines, appended under a lock), the
lock of a point's work directory, and the restart files (checkpoints) and series files of a
point cut before its end."""

import csv
import fcntl
import json
import os
import re
from pathlib import Path

import numpy as np

from .common import PointBusy, SweepError

#: meta columns every row gets (after the parameters and outputs)
META_COLUMNS = ("wall_s", "workdir")


class _PointLock:
    """An exclusive lock on a point's work directory while it runs (fcntl, released when the
    process ends, however it ends): a second sweep process that reaches the same point (the same
    part started twice, say) must not write the same files at the same time."""

    def __init__(self, workdir):
        self.path = Path(workdir) / ".sweep.lock"
        self.fh = None

    def __enter__(self):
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


def rewrite_results(path, edit):
    """Replace the text of the results file ``path`` by ``edit(text)`` under the lock that
    ResultsWriter.append takes: a row that a running sweep appends meanwhile waits for the rewrite
    and lands after it, instead of being read before the rewrite and written over by it. The
    file is written only where the text changes (lines end in a newline, as read_text gives them)."""
    with open(path, "r+") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        text = fh.read()
        new = edit(text)
        if new != text:
            fh.seek(0)
            fh.write(new)
            fh.truncate()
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


#: a checkpointed point's run segments, one line each: its start (epoch seconds) and, once it is
#: over, the wall seconds of the work it kept
SEGMENTS_FILE = "segments.txt"


def _segments(path):
    return [line.split() for line in path.read_text().splitlines() if line.strip()] if path.exists() else []


def _write_segments(path, rows):
    path.write_text("".join(" ".join(r) + "\n" for r in rows))


def start_segment(workdir, now, resume_from=None):
    """Record that a run segment of a checkpointed point starts at ``now``. A segment cut before it
    (its line still open) is closed at the time its newest restart file ``resume_from`` was
    written, the work the cut kept (0 if it wrote none). A fresh start (``resume_from`` None)
    forgets the earlier segments; segments of a cut run made before this record count 0."""
    path = Path(workdir) / SEGMENTS_FILE
    rows = _segments(path) if resume_from is not None else []
    if rows and len(rows[-1]) == 1:
        rows[-1].append(repr(max(0.0, Path(resume_from).stat().st_mtime - float(rows[-1][0]))))
    rows.append([repr(float(now))])
    _write_segments(path, rows)


def finish_segments(workdir, now):
    """Close the open segment at ``now``; the wall seconds of every segment recorded."""
    path = Path(workdir) / SEGMENTS_FILE
    rows = _segments(path)
    if rows and len(rows[-1]) == 1:
        rows[-1].append(repr(max(0.0, float(now) - float(rows[-1][0]))))
        _write_segments(path, rows)
    return sum(float(r[1]) for r in rows if len(r) > 1)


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


def truncate_vector_file(path, step):
    """Keep the comment lines and the complete blocks up to time step ``step`` of a ``fix ave/time
    ... mode vector`` file ('step nrows' and nrows rows; a block cut by a kill goes too)."""
    path = Path(path)
    if not path.exists():
        return
    lines = path.read_text().splitlines(keepends=True)
    kept, i = [], 0
    while i < len(lines):
        w = lines[i].split()
        if not w or lines[i].startswith("#"):
            kept.append(lines[i])
            i += 1
            continue
        try:
            s, n = int(w[0]), int(w[1])
        except (ValueError, IndexError):
            break
        block = lines[i:i + 1 + n]
        if len(w) != 2 or s > step or len(block) != n + 1 or not block[-1].endswith("\n"):
            break
        kept += block
        i += 1 + n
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


def _default_workdir(out):
    out = Path(out)
    return out.with_name(out.stem + ".d")
