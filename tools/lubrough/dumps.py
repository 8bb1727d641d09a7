"""LAMMPS dump files of sphere packings: frames (positions, radii, box) and volume-fraction profiles.

Reading
-------
:func:`read_dump` returns a list of :class:`Frame` (one per snapshot) from a text dump written by
``dump custom`` (or ``dump atom``). Two engines:

``engine="mdanalysis"`` (default)
    positions from ``MDAnalysis.Universe(path, format="LAMMPSDUMP")`` (MDAnalysis 2.4: columns
    x y z, xs ys zs, xu yu zu or xsu ysu zsu, scaled ones converted; atoms sorted by id). MDAnalysis
    2.4 exposes neither the radius/diameter columns, nor the box origin (it translates the positions
    so that the box starts at 0), nor the periodicity flags; and it stores positions in *float32*.
    So the box (lo, hi, tilts, periodicity) and the radii are read from the dump text by this module,
    the positions are shifted back to LAMMPS box coordinates and converted to float64 (they keep the
    float32 rounding, ~1e-7 relative) and checked against the text (a disagreement beyond float32
    precision, e.g. from a changed MDAnalysis convention, falls back to the text reader with a
    warning). MDAnalysis needs an ``id`` column, a constant number of atoms
    and the plain ``ITEM:`` layout; when it cannot read the file the text engine is used instead,
    with a warning.
``engine="text"``
    everything parsed by this module in float64 (exact to the printed digits; use ``dump_modify
    format float %.17g`` for round-trip precision); needs no ``id`` column and allows a changing
    number of atoms.

Radii come from a ``radius`` column, else ``diameter``/2, else ``default_radius`` (an error if not
given). Frames: ``positions`` (N, 3) float64 in LAMMPS box coordinates, ``radii`` (N,), ``ids``,
``types`` (or None), ``step``, and ``box`` (:class:`Box`: ``lo``, ``hi`` of the parallelepiped,
``tilt`` = (xy, xz, yz), ``periodic`` from the ``pp``/``ff``/``fs``... flags of ``ITEM: BOX
BOUNDS``). Rows are sorted by id when an id column exists.

Profiles
--------
:func:`phi_profile` / :func:`phi_profile_from_dump`: volume fraction in ``nbins`` equal slabs
[lo, hi] along ``axis``, with the exact volume of the part of each sphere (centre c, radius R) inside
a slab [a, b] (:func:`slab_overlap_volume`)::

    V = pi [R^2 (b' - a') - ((b' - c)^3 - (a' - c)^3)/3],  a' = max(a, c - R), b' = min(b, c + R)

(0 if a' >= b'), divided by the slab volume V_box (b - a)/L_axis. Along a periodic axis the periodic
images of every sphere are added (so in a periodic box the profile integrates to N V_p/V_box
exactly); along a non-periodic axis the parts beyond [lo, hi] are not counted. Slabs are planes of
constant coordinate along ``axis``; as in ``compute lubrough/phi``, bins along x with an xy or xz
tilt and along y with a yz tilt are refused (their slabs of constant reduced coordinate are not
planes of constant coordinate). ``method="centre"`` assigns the whole sphere volume to the slab of
its centre (wrapped into the box along a periodic axis): noisier, wrong near walls; it is column 4
of ``compute lubrough/phi``. Profiles are averaged over the selected frames.

:func:`profile_from_ave_time` reads the profile that an input computed itself with ``compute
lubrough/phi`` averaged by ``fix ave/time ... mode vector file`` (e.g. phi.gradient.txt of
examples/in.resusp.gradient). :func:`write_profile_csv` writes a profile in the format read by
``lubrough.plots`` (columns y, phi; metadata such as Sh as ``# key = value`` comment lines).
"""

import math
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np

AXES = {"x": 0, "y": 1, "z": 2}


@dataclass
class Box:
    """Simulation box of a frame: lo, hi (3,), tilt (xy, xz, yz), periodic (3 bools)."""

    lo: np.ndarray
    hi: np.ndarray
    tilt: tuple = (0.0, 0.0, 0.0)
    periodic: tuple = (True, True, True)

    @property
    def lengths(self):
        return self.hi - self.lo

    @property
    def volume(self):
        return float(np.prod(self.lengths))

    @property
    def triclinic(self):
        return any(t != 0.0 for t in self.tilt)


@dataclass
class Frame:
    """One dump snapshot; see the module docstring."""

    step: int
    box: Box
    positions: np.ndarray
    radii: np.ndarray
    ids: np.ndarray
    types: object = None

    @property
    def n_atoms(self):
        return int(self.positions.shape[0])


# ================================================================================================
# Text parsing
# ================================================================================================

def _parse_box(header, lines):
    """Box from the 'ITEM: BOX BOUNDS ...' header and its three lines (triclinic bounding box)."""
    tokens = header.split()[3:]
    flags = [t for t in tokens if t not in ("xy", "xz", "yz")]
    periodic = (True, True, True)
    if len(flags) == 3:
        periodic = tuple(f == "pp" for f in flags)
    vals = [list(map(float, line.split())) for line in lines]
    if any(len(v) == 3 for v in vals):
        (xlo_b, xhi_b, xy), (ylo_b, yhi_b, xz), (zlo, zhi, yz) = vals
        xlo = xlo_b - min(0.0, xy, xz, xy + xz)
        xhi = xhi_b - max(0.0, xy, xz, xy + xz)
        ylo = ylo_b - min(0.0, yz)
        yhi = yhi_b - max(0.0, yz)
        tilt = (xy, xz, yz)
    else:
        (xlo, xhi), (ylo, yhi), (zlo, zhi) = [v[:2] for v in vals]
        tilt = (0.0, 0.0, 0.0)
    return Box(np.array([xlo, ylo, zlo]), np.array([xhi, yhi, zhi]), tilt, periodic)


_COORDS = (("x", "y", "z", False), ("xs", "ys", "zs", True), ("xu", "yu", "zu", False),
           ("xsu", "ysu", "zsu", True))


def _scaled_to_box(s, box):
    xy, xz, yz = box.tilt
    L = box.lengths
    x = box.lo[0] + s[:, 0] * L[0] + s[:, 1] * xy + s[:, 2] * xz
    y = box.lo[1] + s[:, 1] * L[1] + s[:, 2] * yz
    z = box.lo[2] + s[:, 2] * L[2]
    return np.column_stack((x, y, z))


def _radii_from(cols, data, default_radius, path):
    if "radius" in cols:
        return data[:, cols.index("radius")].astype(float)
    if "diameter" in cols:
        return 0.5 * data[:, cols.index("diameter")].astype(float)
    if default_radius is None:
        raise ValueError("%s: no 'radius' or 'diameter' column (give default_radius)" % path)
    return np.full(data.shape[0], float(default_radius))


def _iter_text_frames(path):
    """Yield (step, box, columns, data rows as a 2-D float array) for each snapshot."""
    with open(path) as fh:
        line = fh.readline()
        while line:
            if not line.startswith("ITEM: TIMESTEP"):
                if line.strip():
                    raise ValueError("%s: expected 'ITEM: TIMESTEP', got %r" % (path, line[:80]))
                line = fh.readline()
                continue
            step = int(fh.readline().split()[0])
            item = fh.readline()
            if not item.startswith("ITEM: NUMBER OF ATOMS"):
                raise ValueError("%s: expected 'ITEM: NUMBER OF ATOMS', got %r" % (path, item[:80]))
            n = int(fh.readline())
            header = fh.readline()
            if not header.startswith("ITEM: BOX BOUNDS"):
                raise ValueError("%s: expected 'ITEM: BOX BOUNDS', got %r" % (path, header[:80]))
            box = _parse_box(header, [fh.readline() for _ in range(3)])
            atoms = fh.readline()
            if not atoms.startswith("ITEM: ATOMS"):
                raise ValueError("%s: expected 'ITEM: ATOMS', got %r" % (path, atoms[:80]))
            cols = atoms.split()[2:]
            rows = [fh.readline() for _ in range(n)]
            if n and not rows[-1]:
                raise ValueError("%s: truncated snapshot at step %d" % (path, step))
            data = np.array([r.split() for r in rows], dtype=float).reshape(n, len(cols))
            yield step, box, cols, data
            line = fh.readline()


def _frame_from_text(step, box, cols, data, default_radius, path):
    pos = None
    for cx, cy, cz, scaled in _COORDS:
        if all(c in cols for c in (cx, cy, cz)):
            p = data[:, [cols.index(cx), cols.index(cy), cols.index(cz)]]
            pos = _scaled_to_box(p, box) if scaled else p.copy()
            break
    if pos is None:
        raise ValueError("%s: no coordinate columns (x y z, xs ys zs, xu yu zu or xsu ysu zsu)" % path)
    radii = _radii_from(cols, data, default_radius, path)
    ids = data[:, cols.index("id")].astype(np.int64) if "id" in cols else np.arange(1, len(data) + 1)
    types = data[:, cols.index("type")].astype(np.int64) if "type" in cols else None
    order = np.argsort(ids, kind="stable")
    return Frame(step, box, pos[order], radii[order], ids[order],
                 None if types is None else types[order])


def _read_text(path, default_radius):
    return [_frame_from_text(s, b, c, d, default_radius, path) for s, b, c, d in
            _iter_text_frames(path)]


def _atom_columns(path):
    with open(path) as fh:
        for line in fh:
            if line.startswith("ITEM: ATOMS"):
                return line.split()[2:]
    return []


def _positions_mdanalysis(path, text_frames):
    """Frames with MDAnalysis positions (shifted back to box coordinates) and the text's other data."""
    import MDAnalysis
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")     # "Guessed all Masses to 1.0", deprecations
        u = MDAnalysis.Universe(str(path), format="LAMMPSDUMP")
        if len(u.trajectory) != len(text_frames):
            raise ValueError("MDAnalysis read %d frames, the text reader %d"
                             % (len(u.trajectory), len(text_frames)))
        cols = _atom_columns(path)
        scaled = not any(all(c in cols for c in xyz) for xyz in (("x", "y", "z"), ("xu", "yu", "zu")))
        frames = []
        for ts, tf in zip(u.trajectory, text_frames):
            if ts.n_atoms != tf.n_atoms:
                raise ValueError("atom count mismatch")
            # MDAnalysis 2.4 subtracts the box origin from the positions, also from the scaled
            # ones it has already converted relative to the origin (so those lack 2 lo)
            shift = (2.0 if scaled else 1.0) * tf.box.lo
            pos = np.asarray(ts.positions, dtype=np.float64) + shift[None, :]
            tol = 1e-5 * max(1.0, float(np.max(np.abs(tf.box.hi))), float(np.max(np.abs(tf.box.lo))))
            if pos.shape != tf.positions.shape or np.max(np.abs(pos - tf.positions), initial=0.0) > tol:
                raise ValueError("MDAnalysis positions disagree with the dump text at step %d"
                                 % tf.step)
            frames.append(Frame(int(ts.data.get("step", tf.step)), tf.box, pos, tf.radii, tf.ids,
                                tf.types))
    return frames


def read_dump(path, engine="mdanalysis", default_radius=None):
    """Frames of a LAMMPS text dump (list of :class:`Frame`); see the module docstring."""
    path = Path(path)
    if engine not in ("mdanalysis", "text"):
        raise ValueError("engine must be 'mdanalysis' or 'text', got %r" % (engine,))
    text = _read_text(path, default_radius)
    if engine == "text":
        return text
    try:
        return _positions_mdanalysis(path, text)
    except Exception as exc:   # noqa: BLE001 - any MDAnalysis failure falls back to the text reader
        warnings.warn("%s: MDAnalysis could not read the dump (%s: %s); using the text reader"
                      % (path, type(exc).__name__, exc))
        return text


# ================================================================================================
# Overlap volumes and profiles
# ================================================================================================

def slab_overlap_volume(c, R, a, b):
    """Exact volume of the part of spheres (centres c, radii R) between the planes a < b.

    pi [R^2 (b' - a') - ((b' - c)^3 - (a' - c)^3)/3], a' = max(a, c - R), b' = min(b, c + R), 0 when
    a' >= b'. Broadcasts over all arguments.
    """
    c, R, a, b = (np.asarray(v, dtype=float) for v in (c, R, a, b))
    ap = np.maximum(a, c - R)
    bp = np.minimum(b, c + R)
    v = np.pi * (R * R * (bp - ap) - ((bp - c) ** 3 - (ap - c) ** 3) / 3.0)
    return np.where(ap < bp, v, 0.0)[()]


def _check_axis(axis, box):
    d = AXES[axis] if isinstance(axis, str) else int(axis)
    if d not in (0, 1, 2):
        raise ValueError("axis must be x, y, z or 0, 1, 2")
    xy, xz, yz = box.tilt
    if (d == 0 and (xy != 0.0 or xz != 0.0)) or (d == 1 and yz != 0.0):
        raise ValueError("bins along %s are not planes of constant coordinate with tilts %s"
                         % ("xyz"[d], box.tilt))
    return d


def phi_profile(positions, radii, box, axis, nbins, lo=None, hi=None, method="exact"):
    """Volume-fraction profile of one configuration; returns (bin centres, phi).

    ``box``: :class:`Box`; ``lo``/``hi``: slab range in box units (default the box bounds); along a
    periodic axis it must lie inside the box. ``method``: 'exact' or 'centre'.
    """
    d = _check_axis(axis, box)
    nbins = int(nbins)
    if nbins < 1:
        raise ValueError("nbins must be >= 1")
    blo, bhi = float(box.lo[d]), float(box.hi[d])
    L = bhi - blo
    lo = blo if lo is None else float(lo)
    hi = bhi if hi is None else float(hi)
    if not hi > lo:
        raise ValueError("hi must exceed lo")
    periodic = bool(box.periodic[d])
    if periodic and (lo < blo - 1e-12 * L or hi > bhi + 1e-12 * L):
        raise ValueError("along a periodic axis the bins must lie inside the box [%g, %g]" % (blo, bhi))
    edges = np.linspace(lo, hi, nbins + 1)
    width = (hi - lo) / nbins
    slab_volume = box.volume * width / L
    c = np.asarray(positions, dtype=float)[:, d]
    R = np.asarray(radii, dtype=float).ravel()
    if periodic:
        c = blo + np.mod(c - blo, L)
    vol = np.zeros(nbins)
    if method == "exact":
        shifts = [0.0]
        if periodic:
            kmax = int(math.ceil((R.max() if R.size else 0.0) / L)) + 1
            shifts = [k * L for k in range(-kmax, kmax + 1)]
        for s in shifts:
            cs = c + s
            near = (cs + R > lo) & (cs - R < hi)
            if not near.any():
                continue
            v = slab_overlap_volume(cs[near, None], R[near, None], edges[None, :-1], edges[None, 1:])
            vol += v.sum(axis=0)
    elif method in ("centre", "center"):
        idx = np.floor((c - lo) / width).astype(np.int64)
        inside = (c >= lo) & (idx >= 0) & (idx < nbins)
        vol = np.bincount(idx[inside], weights=(4.0 / 3.0) * np.pi * R[inside] ** 3,
                          minlength=nbins).astype(float)
    else:
        raise ValueError("method must be 'exact' or 'centre', got %r" % (method,))
    return 0.5 * (edges[:-1] + edges[1:]), vol / slab_volume


def _select(frame, types, select):
    mask = np.ones(frame.n_atoms, dtype=bool)
    if types is not None:
        if frame.types is None:
            raise ValueError("types given but the dump has no 'type' column")
        mask &= np.isin(frame.types, np.atleast_1d(types))
    if select is not None:
        mask &= np.asarray(select(frame), dtype=bool)
    return mask


def phi_profile_from_dump(path, axis, nbins, lo=None, hi=None, method="exact", frames=None,
                          types=None, select=None, engine="mdanalysis", default_radius=None,
                          return_frames=False):
    """Frame-averaged volume-fraction profile of a dump file; returns (bin centres, phi).

    ``frames``: a slice or sequence of frame indices (default all); ``types``: keep the spheres of
    these types (e.g. leave the fixed floor out); ``select``: callable(frame) -> boolean mask.
    With ``return_frames`` the per-frame profiles (nframes, nbins) are returned as a third value.
    Other arguments as in :func:`phi_profile` and :func:`read_dump`. The bin centres are averaged
    over the frames (they differ only if lo/hi follow a changing box).
    """
    all_frames = read_dump(path, engine=engine, default_radius=default_radius)
    if frames is None:
        chosen = all_frames
    elif isinstance(frames, slice):
        chosen = all_frames[frames]
    else:
        chosen = [all_frames[i] for i in frames]
    if not chosen:
        raise ValueError("%s: no frames selected" % path)
    centres, profiles = [], []
    for fr in chosen:
        m = _select(fr, types, select)
        y, phi = phi_profile(fr.positions[m], fr.radii[m], fr.box, axis, nbins, lo, hi, method)
        centres.append(y)
        profiles.append(phi)
    profiles = np.array(profiles)
    y = np.mean(centres, axis=0)
    if return_frames:
        return y, profiles.mean(axis=0), profiles
    return y, profiles.mean(axis=0)


def velocity_profile(path, axis=1, component=0, nbins=10, lo=None, hi=None, types=None,
                     frames=None, last_fraction=None):
    """Mean velocity component ``component`` (0, 1, 2 = vx, vy, vz) of the atoms in slabs along
    ``axis`` of a LAMMPS text dump with velocity columns, averaged over ``frames`` (a slice of the
    snapshots, default all; or ``last_fraction``, the last such fraction of them, e.g. 0.5 for the
    second half) and over the atoms in each slab (atom centres, not volumes).

    ``types``: keep only these atom types (e.g. the mobile spheres); lo, hi: the slab range
    (default the box). Returns (centres, mean velocity, atoms per slab per frame); slabs without
    atoms give nan.
    """
    vcol = ("vx", "vy", "vz")[component]
    snaps = list(_iter_text_frames(path))
    if frames is not None:
        snaps = snaps[frames]
    if last_fraction is not None:
        snaps = snaps[len(snaps) - int(round(float(last_fraction) * len(snaps))):]
    if not snaps:
        raise ValueError("%s: no snapshots selected" % path)
    step, box, cols, data = snaps[0]
    for c in (vcol, "xyz"[axis]):
        if c not in cols:
            raise ValueError("%s: the dump has no column %r" % (path, c))
    lo = box.lo[axis] if lo is None else float(lo)
    hi = box.hi[axis] if hi is None else float(hi)
    edges = np.linspace(lo, hi, int(nbins) + 1)
    sums = np.zeros(int(nbins))
    counts = np.zeros(int(nbins))
    for step, box, cols, data in snaps:
        x = data[:, cols.index("xyz"[axis])]
        v = data[:, cols.index(vcol)]
        keep = np.ones(len(x), dtype=bool)
        if types is not None:
            keep &= np.isin(data[:, cols.index("type")].astype(int), list(types))
        idx = np.digitize(x[keep], edges) - 1
        ok = (idx >= 0) & (idx < nbins)
        np.add.at(sums, idx[ok], v[keep][ok])
        np.add.at(counts, idx[ok], 1.0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = sums / counts
    return 0.5 * (edges[1:] + edges[:-1]), mean, counts / len(snaps)


def write_profile_csv(path, y, phi, **meta):
    """Write a profile as CSV: '# key = value' metadata lines (e.g. Sh=0.5, a=1), then y,phi rows."""
    path = Path(path)
    with open(path, "w") as fh:
        for k, v in meta.items():
            if not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", str(k)):
                raise ValueError("metadata key %r must be an identifier" % (k,))
            fh.write("# %s = %s\n" % (k, v))
        fh.write("y,phi\n")
        for a, b in zip(np.asarray(y, dtype=float), np.asarray(phi, dtype=float)):
            fh.write("%r,%r\n" % (float(a), float(b)))
    return path


def read_ave_time_vector(path):
    """Blocks of a ``fix ave/time ... mode vector file`` output: list of (step, array nrows x ncols).

    Each block is a 'step nrows' line followed by nrows rows 'row value1 value2 ...'; the row index
    column is dropped.
    """
    blocks = []
    with open(path) as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.lstrip().startswith("#")]
    i = 0
    while i < len(lines):
        head = lines[i].split()
        if len(head) != 2:
            raise ValueError("%s: expected 'step nrows', got %r" % (path, lines[i][:80]))
        step, nrows = int(head[0]), int(head[1])
        rows = lines[i + 1:i + 1 + nrows]
        if len(rows) != nrows:
            raise ValueError("%s: truncated block at step %d" % (path, step))
        data = np.array([r.split() for r in rows], dtype=float)
        blocks.append((step, data[:, 1:]))
        i += 1 + nrows
    return blocks


def profile_from_windows(path, after, centre_column=1, phi_column=2):
    """(y, phi) averaged over the blocks of a windows file (the examples' phi.<scene>.windows.txt)
    after time step ``after``; of a step written twice (a run resumed from a restart file writes
    the windows after its step again) the later copy counts."""
    blocks = dict(read_ave_time_vector(path))
    use = [b for s, b in sorted(blocks.items()) if s > after]
    if not use:
        raise ValueError("%s: no window after step %d" % (path, after))
    data = np.mean(use, axis=0)
    return data[:, centre_column - 1].copy(), data[:, phi_column - 1].copy()


def profile_from_ave_time(path, block=-1, centre_column=1, phi_column=2):
    """(y, phi) of compute lubrough/phi averaged by ``fix ave/time ... mode vector file``.

    ``block``: index of the output block (default the last, i.e. the final time average), or
    'mean' for the mean of all blocks. Columns are numbered as the compute's (1 slab centre,
    2 exact phi, 4 centre-binning phi). E.g. the phi.gradient.txt of examples/in.resusp.gradient.
    """
    blocks = read_ave_time_vector(path)
    if not blocks:
        raise ValueError("%s: no data" % path)
    if block == "mean":
        data = np.mean([b for _, b in blocks], axis=0)
    else:
        data = blocks[block][1]
    return data[:, centre_column - 1].copy(), data[:, phi_column - 1].copy()
