"""The cross-check with Yade 2023.02a (part yade-crosscheck: installs Debian's yade, so it runs only
when named): both codes' stress series on the bench packings (bench/run.py yade-series makes them;
a finished series is kept) side by side, and its report section."""

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np

from .. import plots, sweep
from .common import REPO, _fmt

YADE_PHIS = (0.45, 0.50)
YADE_STRAIN = 3.0
#: the bench's packing seed (bench/run.py PACK_SEED): its series files carry no seed in their names
BENCH_PACK_SEED = 9127
#: the bench's packing at every phi, and more packings where a single one left the two codes'
#: means 1-2 combined errors apart (phi 0.50)
YADE_SEEDS = {0.45: (BENCH_PACK_SEED,), 0.50: (BENCH_PACK_SEED, 4711)}
PARTS = (("NC", "contact normal"), ("SC", "contact tangential"), ("NL", "lubrication normal"),
         ("SL", "lubrication tangential"))


def run_yade(outdir, phis=YADE_PHIS, strain=YADE_STRAIN, N=1000, seeds=None):
    """Both codes' stress series on the bench packings (bench/run.py yade-series; resumes): per
    phi the packings of ``seeds`` (phi -> seeds; default YADE_SEEDS, the bench's one elsewhere)."""
    seeds = YADE_SEEDS if seeds is None else seeds
    for phi in phis:
        for seed in seeds.get(phi, (BENCH_PACK_SEED,)):
            cmd = [sys.executable, str(REPO / "bench" / "run.py"), "yade-series", "--phi", str(phi),
                   "--series-n", str(N), "--series-strain", str(strain), "--series-dir", str(outdir),
                   "--series-seed", str(seed)]
            subprocess.run(cmd, check=True)


def read_series(path):
    """(strain, {column: array}) of a yade-series file (ours has a step column first)."""
    data = np.loadtxt(path, comments="#", ndmin=2)
    if data.shape[1] == 18:
        data = data[:, 1:]
    names = [f"{p}_{c}" for p, _ in PARTS for c in ("xx", "yy", "zz", "xy")]
    return data[:, 0], {n: data[:, i + 1] for i, n in enumerate(names)}


def tracking_strain(s, a, b, scale, tol):
    """First strain at which |a - b| exceeds tol x scale (the series' mean magnitude); the end if
    never. The first sample is skipped (ours is the set-up's, before any force is tallied)."""
    bad = np.nonzero(np.abs(a[1:] - b[1:]) > tol * scale)[0]
    return float(s[bad[0] + 1]) if bad.size else float(s[-1])


def _series_file(figs, stem, who):
    """The series of one code ('ours' or 'yade') of a cross-check: the finished file, else a run
    cut before its end (the bench's ``.part``, copied once to a ``_cut.txt`` that the report keeps).
    Returns (path or None, cut)."""
    final = figs / f"{stem}_{who}.txt"
    kept = figs / f"{stem}_{who}_cut.txt"
    part = figs / f"{stem}_{who}.txt.part"
    if final.exists():
        if kept.exists():
            kept.unlink()                  # superseded by a finished run
        return final, False
    if part.exists():
        kept.write_text("".join(l for l in part.read_text().splitlines(keepends=True)
                                if l.endswith("\n")))
    return (kept, True) if kept.exists() else (None, False)


def yade_section(outdir):
    figs = Path(outdir)
    stems = sorted({f.name.split("_ours")[0] for f in figs.glob("yade_series_*_ours*")})
    lines = ["## Cross-check with Yade 2023.02a", "",
             "bench/run.py yade-series (part yade-crosscheck): the bench's packing (bench/in.pack) "
             "read into pair lubrough and into a fresh Yade scene (Yade's interaction count asserted "
             "equal to the geometric count of pairs in range first), the same physics (cutoff 2, "
             "E = 1e7, kt/kn 0.5, mu 0.5, eps 1e-3, theta 0.55, rolling and twisting on, density 3e-3 "
             "at a = eta = gdot = 1: St = Re_p = 3e-3, bench/in.pack), the same time step (ours from fix "
             "lubrough/timestep 0.8), one core each. The four parts of sigma_xy and of the normal "
             "stresses (Yade's getTotalStresses(): normal/shear contact, normal/shear lubrication), "
             "sampled every 0.01 strain; means after the MSER cut of the total sigma_xy of each "
             "code, errors by block averages (pymbar's statistical-inefficiency error beside, si).",
             ""]
    plt = plots._pyplot()
    shown = 0
    pooled = {}
    for stem in stems:
        ours, ours_cut = _series_file(figs, stem, "ours")
        theirs, cut_short = _series_file(figs, stem, "yade")
        if ours is None or theirs is None:
            continue
        shown += 1
        # the run's settings: the bench's record, else the file name (N, phi) and the series (dt)
        meta_path = figs / f"{stem}.json"
        meta = json.loads(meta_path.read_text()) if meta_path.exists() else {}
        if "N" not in meta:
            n_txt, phi_txt = stem.split("_")[2:4]
            meta.update(N=int(n_txt), phi=float(phi_txt))
            raw = np.loadtxt(ours, comments="#", ndmin=2)
            if raw.shape[1] == 18 and raw.shape[0] > 1 and raw[1, 0] > 0:
                meta["dt"] = float(raw[1, 1] / raw[1, 0])
        so, o = read_series(ours)
        sy, y = read_series(theirs)
        asked = float(meta.get("strain", YADE_STRAIN))
        ours_cut = ours_cut and so[-1] < asked - 0.015       # a .part that got to its end is whole
        cut_short = cut_short and sy[-1] < asked - 0.015
        n = min(so.size, sy.size)
        so, sy = so[:n], sy[:n]
        tot = {k: {c: sum(d[f"{p}_{c}"][:n] for p, _ in PARTS) for c in ("xx", "yy", "zz", "xy")}
               for k, d in (("ours", o), ("yade", y))}
        cut = max(sweep.mser_truncation(tot["ours"]["xy"]), sweep.mser_truncation(tot["yade"]["xy"]))
        cut = min(cut, n // 2)
        phi = meta.get("phi", float("nan"))
        m = re.search(r"_s(\d+)$", stem)
        seed = int(meta.get("seed", m.group(1) if m else BENCH_PACK_SEED))
        walls = ", ".join(f"{label} {meta[k] / 60:.0f} min" for k, label in
                          (("wall_s_ours", "ours"), ("wall_s_yade", "Yade")) if k in meta)
        lines += [f"### N = {meta.get('N', '?')}, phi = {phi}, packing {seed}: {so[-1]:.2f} strain units, mean over "
                  f"strain {so[cut]:.2f} … {so[-1]:.2f} (dt {meta.get('dt', float('nan')):.4g}"
                  + (f"; wall time {walls}, run side by side on a machine shared with other runs: the cost "
                     "per unit strain is the race's in doc/performance.md" if walls else "") + ")", "",
                  "| part | component | pair lubrough | si | Yade 2023.02a | si | ratio |",
                  "|---|---|---|---|---|---|---|"]
        if cut_short or ours_cut:
            who = "Yade's" if cut_short else "Our"
            lines[-2:-2] = [f"{who} run was cut at strain {min(sy[-1], so[-1]):.2f} of the {asked:g} "
                            "asked for (cut before its end): both codes are compared over the "
                            "strain it reached. A rerun of the part runs Yade's series again from the "
                            "start.", ""]
        for p, label in PARTS + (("total", "total"),):
            for c in ("xy", "yy", "zz", "xx"):
                vals = []
                for k, d in (("ours", o), ("yade", y)):
                    x = tot[k][c] if p == "total" else d[f"{p}_{c}"][:n]
                    m, e = sweep._block_stats(x[cut:], 10)
                    _, esi, _ = sweep.inefficiency_stats(x[cut:])
                    vals.append((m, e, esi))
                (mo, eo, so_i), (my, ey, sy_i) = vals
                if p == "total" and c in ("xy", "yy"):
                    pooled.setdefault((meta.get("N"), phi), {}).setdefault(c, []).append(
                        (seed, mo, eo, my, ey))
                ratio = mo / my if my != 0 else float("nan")
                lines.append(f"| {label} | {c} | {_fmt(mo, eo, 4)} | {so_i:.2g} | {_fmt(my, ey, 4)} | "
                             f"{sy_i:.2g} | {ratio:.3f} |")
        scale = abs(float(np.mean(tot["yade"]["xy"][cut:])))
        tr = {tol: tracking_strain(so, tot["ours"]["xy"], tot["yade"]["xy"], scale, tol)
              for tol in (1e-3, 1e-2, 1e-1)}
        lines += ["", "How long the two series track each other (the first strain at which the total "
                  "sigma_xy of the two codes differs by more than a fraction of its mean): "
                  + ", ".join(f"{tol:g}: strain {s:.2f}" if s < so[-1] else
                              f"{tol:g}: not within the run (strain {so[-1]:.2f})"
                              for tol, s in tr.items())
                  + ". After that the two trajectories are different realisations of the same "
                  "statistics: the means and their errors are what must agree.", ""]
        fig, axes = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True)
        for ax, c, lab in ((axes[0], "xy", r"$\sigma_{xy}/\eta\dot\gamma$"),
                           (axes[1], "yy", r"$\sigma_{yy}/\eta\dot\gamma$")):
            ax.plot(so, tot["ours"][c], lw=0.8, label="pair lubrough")
            ax.plot(sy, tot["yade"][c], lw=0.8, ls="--", label="Yade 2023.02a")
            ax.set_ylabel(lab)
        axes[0].legend(fontsize=7)
        axes[1].set_xlabel("strain")
        axes[0].set_title(f"N = {meta.get('N', '?')}, phi = {phi}", fontsize=9)
        fig.tight_layout()
        png = f"yade_series_{meta.get('N', 'N')}_{phi}" + ("" if seed == BENCH_PACK_SEED else f"_s{seed}") + ".png"
        plots._save(fig, figs / png)
        lines += [f"![stress series of both codes, phi = {phi}, packing {seed}](validation/{png})", ""]
    for (n_, phi), comps in sorted(pooled.items(), key=lambda kv: str(kv[0])):
        if len(comps.get("xy", [])) < 2:
            continue
        text = []
        for c, vals in sorted(comps.items()):
            k = len(vals)
            mo = float(np.mean([v[1] for v in vals]))
            my = float(np.mean([v[3] for v in vals]))
            eo = math.sqrt(sum(v[2] ** 2 for v in vals)) / k
            ey = math.sqrt(sum(v[4] ** 2 for v in vals)) / k
            z = abs(mo - my) / math.hypot(eo, ey) if eo > 0 or ey > 0 else float("nan")
            text.append(f"sigma_{c} {_fmt(mo, eo, 4)} (ours) against {_fmt(my, ey, 4)} (Yade), ratio "
                        f"{mo / my:.3f}, {z:.1f} combined errors apart")
        lines += [f"Over the {len(comps['xy'])} packings at N = {n_}, phi = {phi} (packings "
                  + ", ".join(str(v[0]) for v in comps["xy"]) + "; the mean of their means, the error "
                  "from their block errors): " + "; ".join(text) + ".", ""]
    if not shown:
        lines += ["(not run yet: tools/lubrough-validate --parts yade-crosscheck)", ""]
    return lines
