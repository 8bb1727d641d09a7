"""Resuspension at the paper's N = 10^4 (part resusp-large, opt-in: hours per point on 2 ranks;
issue 30, item 5): both scenes at two Shields numbers, Re_p 3e-3, the examples' own interaction
setting (the reference code's resuspension example: cutoff 1, k~ 1e6, rolling and twisting on),
the gradient scene with the forcing that shears its bed (part gradient-forcing: a suspended start,
the drag eta on the flow component). The box is as wide as the campaign's (h0 = 12.8 a whatever N).
A restart file every strain unit; a cut point continues from its newest one when the part runs
again, and its profile is then the mean of its second-half windows (the examples' windows file).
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
CHECKPOINT = 1.0
#: the gradient scene's forcing that shears the bed (the forcing study's choice)
GRADIENT_FORCING = dict(start="suspension", dragfrac=1.0, dragdims="x")
COMPONENT = {"gradient": 2, "vorticity": 3}


def large_file(outdir, scene):
    return resusp_file(outdir, scene, N, STRAIN[scene])


def points(scene, quick=False):
    n = 150 if quick else N
    base = {"N": n, "strain": 0.02 if quick else STRAIN[scene], "kappa": 1e6, "Rep": REP,
            "Lxz": round(Campaign.lxz(n), 6)}
    if scene == "gradient":
        base.update(GRADIENT_FORCING)
    return [dict(base, Sh=sh) for sh in (SHIELDS[:1] if quick else SHIELDS)]


def run_large(outdir, quick=False):
    for scene in ("vorticity", "gradient"):
        sweep.run_points(REPO / "examples" / f"in.resusp.{scene}",
                         points(scene, quick), large_file(outdir, scene), outputs=RESUSP_OUTPUTS,
                         series=RESUSP_SERIES, series_every="${every}", checkpoint=0.01 if quick else CHECKPOINT,
                         nprocs=resusp_ranks(points(scene, quick)[0]["N"]), runner="subprocess", progress=False)


def _progress(outdir, scene, p):
    """Strain run so far by an unfinished point: its windows (one per strain unit, the examples'
    default window; the first at step 0), None if it has not started."""
    f = sweep._default_workdir(large_file(outdir, scene)) / sweep._slug(p) / f"phi.{scene}.windows.txt"
    if not f.exists():
        return None
    try:
        steps = {s for s, _ in dumps.read_ave_time_vector(f)}
    except ValueError:          # a block being written
        return None
    return float(len(steps) - 1) if steps else None


def shear_at_setting(outdir):
    """Rows (phi, eta22, eta33) of the homogeneous shear at the resuspension setting (part
    shear-resusp-setting, N = 1000), the same suspension as these profiles; [] if it has not run."""
    path = resusp_setting.resusp_setting_mean(outdir)
    if not path.exists():
        return []
    with open(path, newline="") as fh:
        return [r for r in csv.DictReader(fh)]


def large_results(outdir):
    """One dict per point of the part: scene, Sh, strain, state ('finished', 'running: ...', 'not
    started'), and for a finished one h/h0, the two steady-state tests, eta_ii from the profile
    against the paper's fit and against the shear at the same setting."""
    shear_rows = shear_at_setting(outdir)
    beds = read_beds(outdir)
    out = []
    for scene, comp in COMPONENT.items():
        res = resusp_results(outdir, scene, N, STRAIN[scene], SHIELDS, comp, out=large_file(outdir, scene),
                             label_extra=", N = 10^4")
        for p in points(scene):
            item = {"scene": scene, "Sh": p["Sh"], "strain": p["strain"], "comp": comp}
            entry = res.get(p["Sh"])
            if entry is None:
                s = _progress(outdir, scene, p)
                item["state"] = "not started" if s is None else f"running: {s:.1f} of {p['strain']:g} strain units"
                out.append(item)
                continue
            _, hh0, h0 = _height(entry, beds)
            rng, ratio, ph, eta = _against_paper(entry)
            vs = _shear_ratio(ph, eta, shear_rows, comp)
            item.update(state=f"finished ({float(entry['row']['wall_s']) / 3600:.1f} h)", hh0=hh0,
                        A=float(sbm.acrivos(p["Sh"], 1.0, h0)),
                        drift=_steady(entry, h0), profile=_profile_steady(entry), range=rng, vs_paper=ratio,
                        vs_shear=_against_shear(ph, eta, shear_rows, comp, vs),
                        shear_ratio=None if isinstance(vs, str) else vs[0], profile_file=entry.get("csv"))
            out.append(item)
    return out


def large_section(outdir, results=None):
    """Report lines; ``results``: large_results(outdir), if the caller has them."""
    lines = ["## Resuspension at the paper's N = 10^4", "",
             f"Both scenes at N = {N}, Sh {', '.join(f'{s:g}' for s in SHIELDS)}, Re_p {REP:g}, the examples' "
             "setting (cutoff 1, k~ 1e6), the gradient scene with the forcing that shears its bed, "
             f"{STRAIN['vorticity']:g} (vorticity) and {STRAIN['gradient']:g} (gradient) strain units, 2 "
             "ranks, a restart file every strain unit (part resusp-large, opt-in). The columns as in "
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
        lines.append(f"| {r['scene']} | {r['Sh']:g} | {r['state']} | {r['hh0']:.3f} | {r['drift']} | "
                     f"{r['profile']} | {r['range']} | {r['vs_paper']} | {r['vs_shear']} |")
    done = sum(1 for r in results if "hh0" in r)
    return lines + ["", f"{done} of {len(results)} points finished.", ""]

