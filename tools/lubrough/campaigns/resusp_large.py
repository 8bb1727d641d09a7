"""Resuspension at the paper's N = 10^4 (part resusp-large, opt-in: hours per point on 2 ranks;
issue 30, item 5): both scenes at two Shields numbers, Re_p 3e-3, the examples' own interaction
setting (the reference code's resuspension example: cutoff 1, k~ 1e6, rolling and twisting on),
the gradient scene with the forcing that shears its bed (part gradient-forcing: a suspended start,
the drag eta on the flow component). The box is as wide as the campaign's (h0 = 12.8 a whatever N).
A restart file every strain unit; a cut point continues from its newest one when the part runs
again, and its profile is then the mean of its second-half windows (the examples' windows file).
A point whose profile is still developing at its end continues, as a longer point of its own,
from its last restart file (CONTINUE: the vorticity points from 32 to 64 strain units), and the
report shows the longest run that has finished.
The section gives each point's state: finished (h/h0, the steady-profile test, eta_ii from the
profile over the paper's fit) or how far it has run."""

import csv

from .. import dumps, sbm, sweep
from . import resusp_setting
from .common import REPO, RESUSP_SERIES, Campaign, _profile_steady, read_beds, resusp_ranks
from .resusp import (RESUSP_OUTPUTS, _against_paper, _against_shear, _height, _shear_ratio, _steady, resusp_file,
                     resusp_results)

N = 10000
SHIELDS = (0.5, 1.0)
REP = 3e-3
STRAIN = {"vorticity": 32.0, "gradient": 20.0}
#: the longer runs of a point whose profile is still developing at the end of the one before
#: (the report's steady-profile test), each continued from its last restart file: the vorticity
#: points were developing after 32 strain units
CONTINUE = {"vorticity": (64.0,), "gradient": ()}
CHECKPOINT = 1.0
#: the gradient scene's forcing that shears the bed (the forcing study's choice)
GRADIENT_FORCING = dict(start="suspension", dragfrac=1.0, dragdims="x")
COMPONENT = {"gradient": 2, "vorticity": 3}


def levels(scene):
    """The strains a point of ``scene`` runs to: the first, then each continuation."""
    return (STRAIN[scene],) + CONTINUE[scene]


def level_file(outdir, scene, strain):
    return resusp_file(outdir, scene, N, strain)


def large_file(outdir, scene):
    return level_file(outdir, scene, STRAIN[scene])


def _suffix(scene, strain):
    """The tag suffix of a continuation's kept files (profile, series, windows); none for the
    first strain, whose files keep their names."""
    return "" if strain == STRAIN[scene] else f"_s{strain:g}"


def points(scene, quick=False, strain=None):
    n = 150 if quick else N
    base = {"N": n, "strain": 0.02 if quick else (STRAIN[scene] if strain is None else strain), "kappa": 1e6,
            "Rep": REP, "Lxz": round(Campaign.lxz(n), 6)}
    if scene == "gradient":
        base.update(GRADIENT_FORCING)
    return [dict(base, Sh=sh) for sh in (SHIELDS[:1] if quick else SHIELDS)]


def _results(outdir, scene, strain):
    return resusp_results(outdir, scene, N, strain, SHIELDS, COMPONENT[scene], out=level_file(outdir, scene, strain),
                          tag_suffix=_suffix(scene, strain), label_extra=", N = 10^4")


def _workdir(outdir, scene, p):
    return sweep._default_workdir(level_file(outdir, scene, p["strain"])) / sweep._slug(p)


def developing(entry):
    """Whether a finished point's profile is still developing by the report's steady-profile test."""
    return _profile_steady(entry).startswith("developing")


def continuations(outdir, scene):
    """The points of ``scene`` to continue, as (finished point, longer point): each longer point
    not run yet whose run one strain shorter has finished still developing."""
    out = []
    steps = levels(scene)
    done = {s: {r.get("key") for r in sweep.read_results(level_file(outdir, scene, s), numeric=False)}
            for s in steps}
    for shorter, longer in zip(steps, steps[1:]):
        res = _results(outdir, scene, shorter)
        for p in points(scene, strain=longer):
            entry = res.get(p["Sh"])
            if entry is not None and sweep.point_key(p) not in done[longer] and developing(entry):
                out.append((dict(p, strain=shorter), p))
    return out


def _run(outdir, scene, pts, strain, quick=False):
    sweep.run_points(REPO / "examples" / f"in.resusp.{scene}", pts, level_file(outdir, scene, strain),
                     outputs=RESUSP_OUTPUTS, series=RESUSP_SERIES, series_every="${every}",
                     checkpoint=0.01 if quick else CHECKPOINT, nprocs=resusp_ranks(pts[0]["N"]),
                     runner="subprocess", progress=False)


def run_large(outdir, quick=False):
    """Both scenes' points (resusp_ranks: 2 ranks at N = 10^4), then the continuation of each
    developing one (not in the quick check), on as many ranks. A continuation starts in a work
    directory of its own from a copy of the finished point's last restart file, series and windows
    (sweep.continuation); a cut one resumes from its own checkpoints."""
    for scene in ("vorticity", "gradient"):
        _run(outdir, scene, points(scene, quick), STRAIN[scene], quick)
        if quick:
            continue
        for shorter, longer in continuations(outdir, scene):
            wd = _workdir(outdir, scene, longer)
            if not sweep.checkpoints(wd):
                sweep.seed_continuation(_workdir(outdir, scene, shorter), wd,
                                        ("series.txt", f"phi.{scene}.windows.txt"))
            _run(outdir, scene, [longer], longer["strain"])


def _progress(outdir, scene, p):
    """Strain run so far by an unfinished point: its windows (one per strain unit, the examples'
    default window, each written when it ends: the first after one strain unit), None if it has
    not started."""
    f = _workdir(outdir, scene, p) / f"phi.{scene}.windows.txt"
    if not f.exists():
        return None
    try:
        steps = {s for s, _ in dumps.read_ave_time_vector(f)}
    except ValueError:          # a block being written
        return None
    return float(len(steps)) if steps else None


def shear_at_setting(outdir):
    """Rows (phi, eta22, eta33) of the homogeneous shear at the resuspension setting (part
    shear-resusp-setting, N = 1000), the same suspension as these profiles; [] if it has not run."""
    path = resusp_setting.resusp_setting_mean(outdir)
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        return [r for r in csv.DictReader(fh)]


def large_results(outdir):
    """One dict per point of the part: scene, Sh, strain (the longest run that has finished), state
    ('finished ...', 'running: ...', 'not started'), for a finished one h/h0, the two steady-state
    tests, eta_ii from the profile against the paper's fit and against the shear at the same
    setting, all of its longest finished run, and "continuing": the state of its continuation
    where that run's profile is still developing and a longer one is due (CONTINUE)."""
    shear_rows = shear_at_setting(outdir)
    beds = read_beds(outdir)
    out = []
    for scene, comp in COMPONENT.items():
        res = {s: _results(outdir, scene, s) for s in levels(scene)}
        for p in points(scene):
            item = {"scene": scene, "Sh": p["Sh"], "strain": p["strain"], "comp": comp}
            ran = [s for s in levels(scene) if p["Sh"] in res[s]]
            later = [s for s in levels(scene) if not ran or s > max(ran)]
            going = None
            if later:
                s = _progress(outdir, scene, dict(p, strain=later[0]))
                going = "not started" if s is None else f"running: {s:.1f} of {later[0]:g} strain units"
            if not ran:
                item["state"] = going
                out.append(item)
                continue
            entry = res[ran[-1]][p["Sh"]]
            _, hh0, h0 = _height(entry, beds)
            rng, ratio, ph, eta = _against_paper(entry)
            vs = _shear_ratio(ph, eta, shear_rows, comp)
            wall = sum(float(res[s][p["Sh"]]["row"]["wall_s"]) for s in ran) / 3600
            item.update(strain=ran[-1], state=f"finished after {ran[-1]:g} strain units ({wall:.1f} h"
                        + (f" over {len(ran)} runs, each continuing the one before)" if len(ran) > 1 else ")"),
                        hh0=hh0, A=float(sbm.acrivos(p["Sh"], 1.0, h0)),
                        drift=_steady(entry, h0), profile=_profile_steady(entry), range=rng, vs_paper=ratio,
                        vs_shear=_against_shear(ph, eta, shear_rows, comp, vs),
                        shear_ratio=None if isinstance(vs, str) else vs[0], profile_file=entry.get("csv"))
            if later and developing(entry):
                item["continuing"] = f"continued to {later[0]:g} strain units: {going}"
            out.append(item)
    return out


def large_section(outdir, results=None):
    """Report lines; ``results``: large_results(outdir), if the caller has them."""
    lines = ["## Resuspension at the paper's N = 10^4", "",
             f"Both scenes at N = {N}, Sh {', '.join(f'{s:g}' for s in SHIELDS)}, Re_p {REP:g}, the examples' "
             "setting (cutoff 1, k~ 1e6), the gradient scene with the forcing that shears its bed, "
             f"{STRAIN['vorticity']:g} (vorticity) and {STRAIN['gradient']:g} (gradient) strain units, 2 "
             "ranks, a restart file every strain unit (part resusp-large, opt-in). A point whose profile "
             "is still developing then continues from its last restart file to "
             + "; ".join(f"{', '.join(f'{x:g}' for x in c)} ({sc})" for sc, c in CONTINUE.items() if c)
             + " strain units; its row is then that of its longest finished run, whose profile is the mean of "
             "the second half of the whole run. The columns as in "
             "'Viscous resuspension' below; the last one divides eta_ii from the profile by the "
             "homogeneous shear at the same setting (part shear-resusp-setting, N = 1000).", "",
             "| scene | Sh | state | h/h0 | drift of the mean height | steady profile | eta_ii range (phi range) "
             "| / paper's eta_ii(phi) | / shear, same setting |",
             "|---|---|---|---|---|---|---|---|---|"]
    results = large_results(outdir) if results is None else results
    for r in results:
        if "hh0" not in r:
            lines.append(f"| {r['scene']} | {r['Sh']:g} | {r['state']} | — | — | — | — | — | — |")
            continue
        state = r["state"] + (f"; {r['continuing']}" if r.get("continuing") else "")
        lines.append(f"| {r['scene']} | {r['Sh']:g} | {state} | {r['hh0']:.3f} | {r['drift']} | "
                     f"{r['profile']} | {r['range']} | {r['vs_paper']} | {r['vs_shear']} |")
    done = sum(1 for r in results if "hh0" in r)
    return lines + ["", f"{done} of {len(results)} points finished.", ""]

