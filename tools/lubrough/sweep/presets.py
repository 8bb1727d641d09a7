"""The ready-made sweep of examples/in.shear: its outputs, series and derived quantities, and
:func:`phi_sweep` over volume fractions and friction coefficients."""

from .common import REPO, SweepError
from .driver import run_points
from .inputs import grid_points

SHEAR_INPUT = REPO / "examples" / "in.shear"

#: outputs of examples/in.shear read after its run (window averages of its ``fix avg``; stresses in
#: units of eta*gdot, tension-positive: eta_ii = -(C + L)).
SHEAR_OUTPUTS = {
    "etar": "v_etar", "eta11": "v_eta11", "eta22": "v_eta22", "eta33": "v_eta33",
    "sxyC": "f_avg[1]", "sxyL": "f_avg[2]", "sxxC": "f_avg[3]", "sxxL": "f_avg[4]",
    "syyC": "f_avg[5]", "syyL": "f_avg[6]", "szzC": "f_avg[7]", "szzL": "f_avg[8]",
    "sxyK": "f_avg[9]",
}
#: per-sample quantities of examples/in.shear recorded in the series mode
SHEAR_SERIES = {name: "v_" + name for name in
                ("sxyC", "sxyL", "sxxC", "sxxL", "syyC", "syyL", "szzC", "szzL", "sxyK")}
#: sampling interval (LAMMPS expression, steps) of the series: in.shear's own (0.01 strain)
SHEAR_SERIES_EVERY = "${every}"


def shear_derive(v):
    """Derived quantities of in.shear from its stress parts (arrays or floats, same shapes).

    eta_r = 1 + sxyC + sxyL + sxyK (1 = the fluid), eta_ii = -(siiC + siiL): the formulas of the
    example's ``v_etar``, ``v_eta11``, ... Returns a dict.
    """
    return {
        "etar": 1.0 + v["sxyC"] + v["sxyL"] + v["sxyK"],
        "eta11": -(v["sxxC"] + v["sxxL"]),
        "eta22": -(v["syyC"] + v["syyL"]),
        "eta33": -(v["szzC"] + v["szzL"]),
    }



def phi_sweep(phis, mus, N, strain, out="shear.csv", Rep=None, kappa=None, seed=None, extra=None,
              mode="window", input=None, **kwargs):
    """Sweep examples/in.shear over volume fractions ``phis`` and friction coefficients ``mus``.

    Every point passes phi, mu, N, strain (and Rep, kappa, seed and the ``extra`` dict when given;
    otherwise the example's defaults hold). ``mode``: 'window' (in.shear's own average over the last
    half of the strain) or 'series' (time series of the stress parts over the whole production run,
    MSER-5 transient removal, block-averaged errors; package docstring). Other keyword arguments go
    to :func:`run_points` (nprocs, jobs, resume, workdir, progress, runner, ...). Returns its
    :class:`SweepResult`.
    """
    fixed = {"N": N, "strain": strain}
    for name, v in (("Rep", Rep), ("kappa", kappa), ("seed", seed)):
        if v is not None:
            fixed[name] = v
    fixed.update(extra or {})
    points = grid_points({"phi": list(phis), "mu": list(mus)}, fixed)
    if mode == "window":
        series = {}
    elif mode == "series":
        series = {"series": SHEAR_SERIES, "series_every": SHEAR_SERIES_EVERY,
                  "derive": shear_derive}
    else:
        raise SweepError("mode must be 'window' or 'series', got %r" % (mode,))
    return run_points(input or SHEAR_INPUT, points, out, outputs=SHEAR_OUTPUTS, **series, **kwargs)
