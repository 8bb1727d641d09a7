"""Stress-controlled shear (part shear-stress): examples/in.shear.stress (fix lubrough/shearstress)
at the stresses the rate-controlled runs of the shear part measured, and a packing above phi_m
under a small stress; its report section."""

import math

from .. import correlations as corr
from .. import sweep
from .common import PHIM, REPO, phim_fit, shear_file

#: stress control: the rate and the stress of fix lubrough/shearstress, sampled during the averaging
STRESS_SERIES = {"rate": "f_ctl[3]", "sxy": "f_ctl[4]"}
STRESS_OUTPUTS = {"rate_window": "f_avg[1]", "sxy_window": "f_avg[2]", "strain_end": "v_strainnow",
                  "rate_end": "v_gdotnow"}
#: the packing above phi_m (mu = 0.5: phi_m ~ 0.58) and the small stress it gets
JAMMED = {"phi": 0.60, "sigma": 100.0, "rate0": 0.1, "tau": 0.05, "tmax": 1.5}


def stress_file(outdir):
    return outdir / "shear_stress.csv"


def stress_points(outdir, c):
    """At each phi of the rate-controlled campaign (rolling on, N = c.N): the particle shear stress
    it measured at gdot = 1, sigma = eta_r - 1, so that the rate should come out 1; then the jammed
    packing."""
    rows = [r for r in sweep.read_results(shear_file(outdir, "yes"), numeric=True)
            if int(r["N"]) == c.N and float(r["strain"]) == c.strain and float(r["mu"]) == 0.5]
    sig = {round(float(r["phi"]), 4): float(r["etar"]) - 1.0 for r in rows}
    phis = [0.45] if c.quick else [0.45, 0.50, 0.55]
    pts = []
    for phi in phis:
        # without a rate-controlled run at this phi: Maron-Pierce's eta_r - 1 at phi_m = PHIM
        sigma = sig.get(phi, float(corr.maron_pierce(phi, PHIM)) - 1.0)
        pts.append({"phi": phi, "sigma": round(sigma, 4), "N": c.N, "strain": c.strain, "tau": 0.1,
                    "rate0": 1.0, "tmax": 10.0 * c.strain})
    j = dict(JAMMED)
    if c.quick:
        j["tmax"] = 0.01
    # (a box of N = 150 at phi 0.60 is narrower than twice the neighbor cutoff)
    pts.append(dict(j, N=max(c.N, 300), strain=c.strain))
    return pts


#: examples/in.shear.stress's automatic step as its stored points ran it: without the cap of fix
#: lubrough/timestep bound (in.shear.stress's dtbound), which came after them; and its box as they
#: sized it, phi = N 4/3 pi a^3 / V (phidef nominal)
STRESS_UNKEYED = {"dtbound": 0.0, "phidef": "nominal"}


def run_stress(outdir, c):
    sweep.run_points(REPO / "examples" / "in.shear.stress", stress_points(outdir, c), stress_file(outdir),
                     outputs=STRESS_OUTPUTS, series=STRESS_SERIES, series_every="100", files=(),
                     progress=False, jobs=c.jobs, unkeyed=STRESS_UNKEYED)


def stress_section(outdir, c):
    figs = outdir / "validation"
    rows = sweep.read_results(stress_file(figs), numeric=True)
    if not rows:
        return []
    rate_rows = {round(float(r["phi"]), 4): r for r in sweep.read_results(shear_file(figs, "yes"), numeric=True)
                 if int(r["N"]) == c.N and float(r["strain"]) == c.strain and float(r["mu"]) == 0.5}
    lines = ["## Stress-controlled shear", "",
             "examples/in.shear.stress (fix lubrough/shearstress, tau = 0.1, the settings of the "
             "homogeneous shear above): the particle shear stress is imposed, the rate measured; "
             "means over the series of the second half of the strain (MSER cut, block-averaged "
             "errors), eta_r = 1 + <sigma_xy>/<gdot>. Each stress is the one the rate-controlled run "
             f"(N = {c.N}, rolling on) measured at gdot = 1, so the rate should come out 1 and both "
             "eta_r agree.", "",
             "| phi | N | imposed sigma_xy | mean sigma_xy | mean rate | eta_r (stress control) | eta_r (rate control) | ratio | strain reached |",
             "|---|---|---|---|---|---|---|---|---|"]
    st_phi, st_eta = [], []
    jammed = []
    for r in sorted(rows, key=lambda r: float(r["phi"])):
        phi, n = float(r["phi"]), int(r["N"])
        rate, drate = float(r["rate"]), float(r.get("rate_err") or "nan")
        sxy, dsxy = float(r["sxy"]), float(r.get("sxy_err") or "nan")
        # (outputs read after the run carry the prefix window_ in the series mode)
        strain_end, rate_end = float(r["window_strain_end"]), float(r["window_rate_end"])
        reached = strain_end >= 0.999 * float(r["strain"])
        if not reached:
            stopped = rate_end < 1e-3 * abs(float(r["rate0"]))
            if stopped:
                jammed.append(r)
            lines.append(f"| {phi} | {n} | {float(r['sigma']):.4g} | {sxy:.4g} | rate at the end "
                         f"{rate_end:.2g} | {'jammed (the rate vanished)' if stopped else 'time limit'} "
                         f"| — | — | {strain_end:.3g} of {float(r['strain']):g} |")
            continue
        eta = 1.0 + sxy / rate
        deta = (eta - 1.0) * math.hypot(dsxy / sxy, drate / rate)
        st_phi.append(phi)
        st_eta.append(eta)
        rr = rate_rows.get(round(phi, 4))
        ref = f"{float(rr['etar']):.4g} ± {float(rr['etar_err']):.2g}" if rr else "—"
        ratio = f"{eta / float(rr['etar']):.3f}" if rr else "—"
        lines.append(f"| {phi} | {n} | {float(r['sigma']):.4g} | {sxy:.4g} ± {dsxy:.2g} | {rate:.4g} ± "
                     f"{drate:.2g} | {eta:.4g} ± {deta:.2g} | {ref} | {ratio} | {strain_end:.3g} |")
    fit_s = phim_fit(st_phi, st_eta)
    rphi = sorted(rate_rows)
    fit_r = phim_fit(rphi, [float(rate_rows[p]["etar"]) for p in rphi])
    lines.append("")
    txt = "phi_m from Maron-Pierce fits, eta_r = (1 - phi/phi_m)^-2: "
    txt += f"stress control {fit_s:.3f}" if fit_s else "stress control: too few points"
    txt += f", rate control {fit_r:.3f} (its phi = {', '.join(str(p) for p in rphi)})" if fit_r else ""
    for r in jammed:
        txt += (f". At phi = {float(r['phi'])} under sigma_xy = {float(r['sigma']):g} the rate fell from "
                f"{float(r['rate0']):g} to {float(r['window_rate_end']):.2g} within t = "
                f"{float(r['tmax']):g} (strain {float(r['window_strain_end']):.3g}): the packing is "
                f"jammed, phi_m < {float(r['phi'])}")
    lines += [txt + ".", ""]
    return lines
