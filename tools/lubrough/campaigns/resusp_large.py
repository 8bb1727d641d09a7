"""Resuspension at the paper's N = 10^4 (part resusp-large, opt-in: hours per point on 2 ranks;
issue 30, item 5): both scenes at two Shields numbers, Re_p 3e-3, the examples' own interaction
setting (the reference code's resuspension example: cutoff 1, k~ 1e6, rolling and twisting on),
the gradient scene with the forcing that shears its bed (part gradient-forcing: a suspended start,
the drag eta on the flow component). The box is as wide as the campaign's (h0 = 12.8 a whatever N).
A restart file every strain unit; a cut point continues from its newest one when the part runs
again, and its profile is then the mean of its second-half windows (the examples' windows file).
The section gives each point's state: finished (h/h0, the steady-profile test, eta_ii from the
profile over the paper's fit) or how far it has run."""

from pathlib import Path

from .. import dumps, sweep
from .common import RESUSP_SERIES, Campaign
from .resusp import RESUSP_OUTPUTS, _against_paper, _height, resusp_results

N = 10000
SHIELDS = (0.5, 1.0)
REP = 3e-3
STRAIN = {"vorticity": 32.0, "gradient": 20.0}
CHECKPOINT = 1.0
#: the gradient scene's forcing that shears the bed (the forcing study's choice)
GRADIENT_FORCING = dict(start="suspension", dragfrac=1.0, dragdims="x")
COMPONENT = {"gradient": 2, "vorticity": 3}


def large_file(outdir, scene):
    return Path(outdir) / f"resusp_{scene}_N{N}.csv"


def points(scene, quick=False):
    n = 150 if quick else N
    base = {"N": n, "strain": 0.02 if quick else STRAIN[scene], "kappa": 1e6, "Rep": REP,
            "Lxz": round(Campaign.lxz(n), 6)}
    if scene == "gradient":
        base.update(GRADIENT_FORCING)
    return [dict(base, Sh=sh) for sh in (SHIELDS[:1] if quick else SHIELDS)]


def run_large(outdir, quick=False):
    for scene in ("vorticity", "gradient"):
        sweep.run_points(Path(__file__).resolve().parents[3] / "examples" / f"in.resusp.{scene}",
                         points(scene, quick), large_file(outdir, scene), outputs=RESUSP_OUTPUTS,
                         series=RESUSP_SERIES, series_every="${every}", checkpoint=0.01 if quick else CHECKPOINT,
                         nprocs=1 if quick else 2, runner="subprocess", progress=False)


def _progress(outdir, scene, p):
    """Strain run so far by an unfinished point: its windows (one per strain unit, the examples'
    default window; the first at step 0), None if it has not started."""
    f = Path(outdir) / f"resusp_{scene}_N{N}.d" / sweep._slug(p) / f"phi.{scene}.windows.txt"
    if not f.exists():
        return None
    try:
        steps = {s for s, _ in dumps.read_ave_time_vector(f)}
    except ValueError:          # a block being written
        return None
    return float(len(steps) - 1) if steps else None


def large_section(outdir):
    lines = ["## Resuspension at the paper's N = 10^4", "",
             f"Both scenes at N = {N}, Sh {', '.join(f'{s:g}' for s in SHIELDS)}, Re_p {REP:g}, the examples' "
             "setting (cutoff 1, k~ 1e6), the gradient scene with the forcing that shears its bed, "
             f"{STRAIN['vorticity']:g} (vorticity) and {STRAIN['gradient']:g} (gradient) strain units, 2 "
             "ranks, a restart file every strain unit (part resusp-large, opt-in).", "",
             "| scene | Sh | state | h/h0 | eta_ii range (phi range) | / paper's eta_ii(phi) |",
             "|---|---|---|---|---|---|"]
    done = 0
    for scene, comp in COMPONENT.items():
        res = resusp_results(outdir, scene, N, STRAIN[scene], SHIELDS, comp, out=large_file(outdir, scene))
        for p in points(scene):
            entry = res.get(p["Sh"])
            if entry is None:
                s = _progress(outdir, scene, p)
                state = "not started" if s is None else f"running: {s:.1f} of {p['strain']:g} strain units"
                lines.append(f"| {scene} | {p['Sh']:g} | {state} | — | — | — |")
                continue
            done += 1
            _, hh0, _ = _height(entry)
            rng, ratio, _, _ = _against_paper(entry)
            lines.append(f"| {scene} | {p['Sh']:g} | finished ({float(entry['row']['wall_s']) / 3600:.1f} h) | "
                         f"{hh0:.3f} | {rng} | {ratio} |")
    return lines + ["", f"{done} of {sum(len(points(s)) for s in COMPONENT)} points finished.", ""]


def finished(outdir):
    """{scene: number of finished points} (the figure table)."""
    return {scene: len(sweep.read_results(large_file(outdir, scene))) for scene in COMPONENT}
