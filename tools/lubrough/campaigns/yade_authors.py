"""Yade 2023.02a with the authors' simple-shear protocol (part yade-authors; installs Debian's yade,
so it runs only when named; issue 28, item 3): bench/yade_authors_shear.py, the protocol of
examples/Lubrication/SimpleShear_lubrication.py (compress along y, then shear in the same scene;
resolution 2, MaxDist 2, rolling and twisting on, k~ 1e6, kt/kn 0.3, theta 1) changed only in N,
phi, St and output, at phi 0.50 and N 1000; its real interactions counted against the pairs in
range during the shear, and its viscosities against pair lubrough's at the same settings. A run
that Yade aborts is recorded with Yade's message. Resumes: a finished run's file is kept."""

import json
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from .. import correlations as corr
from .. import sweep
from .common import CHECKPOINT, PHIM, REPO, SERIES, STEADY, TRUNCATION, _fmt, read_ratios, row_solid_phi

SCRIPT = REPO / "bench" / "yade_authors_shear.py"
#: (St, seed, torques): the authors' St 1, 0.1 and the grid's 3e-2 on the first packings, and at
#: St 1 the diagnostic without rolling and twisting torques (it isolates the torques of scheme 2,
#: which act only for gaps beyond one mean radius)
RUNS = ((1.0, 1, "on"), (1.0, 2, "on"), (1.0, 3, "on"), (0.03, 1, "on"), (0.03, 2, "on"),
        (1.0, 2, "off"), (0.1, 2, "on"))
N, PHI, STRAIN, MAXDIST = 1000, 0.50, 4.0, 2.0
#: strain of the shear left out of the means (the transient after the compression)
SKIP = 1.0
#: in.shear at the torque-free Yade runs' settings (k~ 1e6, kt/kn 0.3, theta 1, cutoff 2, no
#: torques), at both St
OURS = {"phi": PHI, "mu": 0.5, "N": N, "strain": 4.5, "kappa": 1e6, "seed": 4928, "cutlub": 2.0,
        "rolling": "no", "twisting": "no", "ktratio": 0.3, "theta": 1.0}
OURS_REP = (1.0, 0.1, 0.03)


def run_file(outdir, st, seed, torques):
    return Path(outdir) / f"yade_authors_N{N}_phi{PHI:g}_St{st:g}_s{seed}_{torques}.json"


def ours_file(outdir):
    return Path(outdir) / "yade_authors_ours.csv"


def ours_solid_file(outdir):
    return Path(outdir) / "yade_authors_ours_solid.csv"


#: the torque-free Yade run whose solid phi the comparison at the same phi takes
SAME_PHI_RUN = (1.0, 2, "off")
#: in.shear's settings outside the points' keys, as the stored points ran them
OURS_UNKEYED = {"dtfactor": 0.8, "dtbound": 2.5, "dtfrac": 0.0, "phidef": "nominal"}


def run_one(outdir, st, seed, torques, yade="yade"):
    out = run_file(outdir, st, seed, torques)
    if out.exists():
        return
    log = out.with_suffix(".log")
    t0 = time.time()
    with open(log, "w") as fh:
        res = subprocess.run([yade, "-j1", "-n", "-x", str(SCRIPT), str(N), str(PHI), str(st), str(STRAIN),
                              str(MAXDIST), str(out), str(seed), torques], stdout=fh,
                             stderr=subprocess.STDOUT, cwd=outdir)
    if not out.exists():        # Yade aborted (an exception of the law ends the process)
        text = log.read_text(errors="replace")
        msg = re.findall(r"(phys->u < 0 at starting point[^\n]*|Initial point problem[^\n]*|what\(\):[^\n]*)",
                         text)
        if not msg or res.returncode in (-2, -9, -15):   # killed, or failed otherwise: not a result
            raise RuntimeError(f"yade ended with status {res.returncode} without a result: {log}")
        last = [ln for ln in text.splitlines() if ln.startswith(("compression", "strain", "start"))]
        out.write_text(json.dumps({"N": N, "phi_target": PHI, "St": st, "maxdist": MAXDIST, "seed": seed,
                                   "torques": torques == "on", "wall_s": time.time() - t0,
                                   "status": "aborted by Yade: " + " / ".join(
                                       re.sub(r"\x1b\[[0-9;]*m", "", m).strip() for m in msg[:3]),
                                   "last": last[-1] if last else "in the compression, before iteration 2000", "rows": []}))


def run_authors(outdir, quick=False):
    """Every run of RUNS (quick: the first, 0.05 strain units), then in.shear at OURS; resumes."""
    # Debian's yade, installed by the bench's installer when it is missing
    subprocess.run([sys.executable, "-c", "import sys; sys.path.insert(0, sys.argv[1]); "
                    "from suites.yade import ensure_yade; ensure_yade()", str(REPO / "bench")], check=True)
    for st, seed, torques in RUNS[:1] if quick else RUNS:
        run_one(outdir, st, seed, torques)
    pts = [dict(OURS, Rep=st) for st in OURS_REP]
    _run_ours([dict(pts[0], strain=0.06, N=150)] if quick else pts, ours_file(outdir), quick)
    if not quick:
        run_ours_at_yade_phi(outdir)


def _run_ours(pts, out, quick=False):
    sweep.run_points(sweep.SHEAR_INPUT, pts, out, outputs=sweep.SHEAR_OUTPUTS, series=SERIES,
                     series_every=sweep.SHEAR_SERIES_EVERY, derive=sweep.shear_derive, steady=STEADY,
                     checkpoint=0.02 if quick else CHECKPOINT, truncation=TRUNCATION, runner="subprocess",
                     progress=False, unkeyed=OURS_UNKEYED)


def yade_phi(outdir, run=SAME_PHI_RUN):
    """The solid volume fraction (1 - porosity) of a finished Yade run's shear; None if it has not
    finished."""
    path = run_file(outdir, *run)
    if not path.exists():
        return None
    return summarize(path).get("phi")


def run_ours_at_yade_phi(outdir):
    """in.shear at OURS and the St of SAME_PHI_RUN, its box sized so that its spheres fill the solid
    phi of that Yade run (phidef solid): the two at the same solid volume fraction (Yade's protocol
    stops its compression once 1 - porosity passes the target, in.shear's nominal phi 0.5 filled
    its packing's ratio times that)."""
    phi = yade_phi(outdir)
    if phi is not None:
        _run_ours([dict(OURS, Rep=SAME_PHI_RUN[0], phi=round(phi, 5), phidef="solid")], ours_solid_file(outdir))


def summarize(path):
    """The run's status and, over the shear after SKIP strain units, the real interactions over the
    pairs in range (mean, min), eta_r, eta_22, eta_33 (means, with the block error of 5 blocks)."""
    d = json.loads(Path(path).read_text())
    rows = [r for r in d["rows"] if r["shear"] and r["strain"] >= SKIP]
    status = d["status"]
    if status.startswith("aborted"):
        status = status.split(" / ")[0].replace("!!!", ":") + (
            f" (last record: {d['last']})" if d.get("last") else "")
    out = {"status": status, "St": d["St"], "seed": d["seed"], "torques": d["torques"],
           "wall_s": d["wall_s"], "last": d.get("last", "")}
    shear = [r for r in d["rows"] if r["shear"]]
    out["strain"] = shear[-1]["strain"] if shear else 0.0
    if not rows:
        return out
    ratio = np.array([r["real"] / r["geometric"] for r in rows])
    out["ratio_mean"], out["ratio_min"] = float(ratio.mean()), float(ratio.min())
    out["pairs"] = float(np.mean([r["geometric"] for r in rows]))
    tot = np.array([r["total"] for r in rows])     # xy, yy, zz, xx over eta gdot, tension positive

    def block(x):
        b = np.array_split(x, 5)
        m = np.array([v.mean() for v in b if len(v)])
        return float(x.mean()), float(m.std(ddof=1) / np.sqrt(len(m))) if len(m) > 1 else float("nan")

    out["etar"] = block(1.0 + tot[:, 0])
    out["eta22"] = block(-tot[:, 1])
    out["eta33"] = block(-tot[:, 2])
    out["phi"] = float(np.mean([r["phi"] for r in rows]))
    return out


def summaries(outdir):
    """summarize() of every run that has ended (finished or aborted), in file order."""
    return [summarize(f) for f in sorted(Path(outdir).glob(f"yade_authors_N{N}_*.json"))]


def torque_pairs(summ):
    """{(St, seed, torques): summary} of the finished runs and the (St, seed) run both with and
    without the torques of scheme 2, largest St first."""
    done = {(s["St"], s["seed"], s["torques"]): s for s in summ if "etar" in s}
    pairs = sorted(((st, seed) for (st, seed, tq) in done if tq and (st, seed, False) in done), reverse=True)
    return done, pairs


def torque_effect(outdir):
    """(St, eta_22 with over without the torques of scheme 2, the St at which the scene with them
    aborted) from the runs that ended, or None."""
    summ = summaries(outdir)
    done, pairs = torque_pairs(summ)
    if not pairs:
        return None
    st, seed = pairs[0]
    aborted = sorted({s["St"] for s in summ if s["status"].startswith("aborted") and s["torques"]})
    return st, done[(st, seed, True)]["eta22"][0] / done[(st, seed, False)]["eta22"][0], aborted


def authors_section(outdir):
    summ = summaries(outdir)
    lines = ["## Yade with the authors' protocol", "",
             "bench/yade_authors_shear.py: the protocol of the authors' "
             "examples/Lubrication/SimpleShear_lubrication.py (doc/validation/yade-history.md) in Yade "
             f"2023.02a, changed only in N ({N}), phi ({PHI}), St and output (part yade-authors): a cloud "
             "in a cell 5 times taller, compressed along y at the shear rate until phi passes the "
             "target, then sheared in the same scene; resolution 2, MaxDist 2, rolling and twisting "
             "lubrication on, k~ 1e6, kt/kn 0.3, theta 1, mu 0.5, eps 1e-3. 'real / in range' is the "
             "number of Yade's real interactions over the pairs whose undeformed gap is below MaxDist "
             "mean radii, counted from the positions every 0.05 strain of the shear (mean and "
             f"smallest after the first {SKIP:g} strain unit); the viscosities are means over the same "
             "window (errors from 5 blocks); 'solid phi' is the run's 1 - porosity over the window, "
             "'/ paper' its eta_ii over the paper's fits (phi_m 0.58) at it. Torques 'off' is a "
             "diagnostic beyond the script.", ""]
    if not summ:
        return lines + ["(not run yet: tools/lubrough-validate --parts yade-authors)", ""]
    lines += ["| St | packing | torques | status | strain reached | pairs in range | real / in range "
              "(mean, smallest) | solid phi | eta_r | eta_22 | / paper | eta_33 | / paper | wall (min) |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summ:
        has = "ratio_mean" in s
        vs = ([s["eta22"][0] / float(corr.chevremont_eta22(s["phi"], phim=PHIM)),
               s["eta33"][0] / float(corr.chevremont_eta33(s["phi"], phim=PHIM))] if has else None)
        lines.append(
            f"| {s['St']:g} | {s['seed']} | {'on' if s['torques'] else 'off'} | {s['status']} | "
            f"{s['strain']:.2f} | {s['pairs']:.0f} | {s['ratio_mean']:.5f}, {s['ratio_min']:.5f} | "
            f"{s['phi']:.5f} | {_fmt(*s['etar'])} | {_fmt(*s['eta22'])} | {vs[0]:.2f} | {_fmt(*s['eta33'])} | "
            f"{vs[1]:.2f} | {s['wall_s'] / 60:.1f} |"
            if has else
            f"| {s['St']:g} | {s['seed']} | {'on' if s['torques'] else 'off'} | {s['status']} | "
            f"{s['strain']:.2f} | — | — | — | — | — | — | — | — | {s['wall_s'] / 60:.1f} |")
    # the torques of scheme 2 (they act only for gaps beyond one mean radius): on over off, same
    # packing and St
    done, pairs = torque_pairs(summ)
    for st, seed in pairs:
        on, off = done[(st, seed, True)], done[(st, seed, False)]
        lines += ["", f"St {st:g}, packing {seed}: with the rolling and twisting torques of scheme 2 "
                  "(MaxDist 2) eta_r, eta_22, eta_33 are "
                  + ", ".join(f"{on[q][0] / off[q][0]:.2f}" for q in ("etar", "eta22", "eta33"))
                  + " times those without them."]
    aborted = sorted({s["St"] for s in summ if s["status"].startswith("aborted") and s["torques"]})
    ran = sorted({s["St"] for s in summ if s["status"] == "done" and s["torques"]})
    loss = [abs(1.0 - s["ratio_min"]) for s in summ if "ratio_min" in s]
    lines += ["", "What these runs show: with the torques on (the script as published) Yade aborts "
              "in the compression at St " + ", ".join(f"{x:g}" for x in aborted)
              + (f" and runs at St {', '.join(f'{x:g}' for x in ran)} (on some packings)" if ran else "")
              + "; where a run goes on, its real interactions follow the pairs in range"
              + (f" to {max(loss):.1e} at worst" if loss else "")
              + ", so the scene does not lose lubricated pairs and no loss lowers its stresses."]
    ours = sweep.read_results(ours_file(outdir))
    same = sweep.read_results(ours_solid_file(outdir))
    if ours:
        solid = row_solid_phi(ours[0], read_ratios(outdir))
        lines += ["", "pair lubrough at the settings of the torque-free Yade runs (examples/in.shear, "
                  + ", ".join(f"{k} {v}" for k, v in OURS.items()) + ", its own packing compressed "
                  "isotropically, the usual statistics; phi nominal"
                  + ("" if solid is None else f", a solid phi of {solid:.5f}") + "):"]
    for r in sorted(ours, key=lambda r: -float(r["Rep"])) + same:
        st = float(r["Rep"])
        yade = [v for (s_, _, tq), v in done.items() if s_ == st and not tq]
        versus = ("; over the torque-free Yade run at this St: " + ", ".join(
            f"{float(r[q]) / yade[0][q][0]:.2f}" for q in ("etar", "eta22", "eta33"))) if yade else ""
        at = (f" at Yade's solid phi {float(r['phi']):.5f} (phidef solid, the same packing draws)"
              if r.get("phidef") == "solid" else "")
        lines.append(f"St {st:g}{at}: eta_r {_fmt(float(r['etar']), float(r['etar_err']))}, "
                     f"eta_22 {_fmt(float(r['eta22']), float(r['eta22_err']))}, eta_33 "
                     f"{_fmt(float(r['eta33']), float(r['eta33_err']))}{versus}.")
    if same:
        lines += ["", "The solid phi of the torque-free Yade run is its 1 - porosity over the shear; in.shear "
                  "at phi 0.5 nominal filled its packing's ratio times 0.5 (section 'The volume fraction of "
                  "the shear packings'), so the last line compares the two at one solid volume fraction."]
    return lines + [""]
