"""What the campaigns of tools/lubrough-validate share: the repository, the paper's jamming
fraction and the paper-scale shear's settings, the sizes of a campaign (Campaign), the paths of
the tables several campaigns read, the runner of checkpointed in.shear points, and the statistics
and report helpers (means of packings, Maron-Pierce phi_m, the steady-profile test, the agreement
of resuspension with shear)."""

import csv
import math
from pathlib import Path

import numpy as np

from .. import dumps, sbm, sweep

REPO = Path(__file__).resolve().parents[3]
PHIM = 0.58   # the paper's jamming fraction for mu = 0.5


PHIS = (0.40, 0.45, 0.50, 0.53, 0.55, 0.57)
SEEDS = (4928, 7411, 9157)
SIZES = (1000, 4000, 10000)
STRAIN = 4.5
STEADY_MIN = 3.0
CHECKPOINT = 0.25
KAPPA = 1e7
#: in.shear's stress parts, plus the pair counts of compute pair lubrough (contacts, collapsed gaps)
SERIES = dict(sweep.SHEAR_SERIES, npairs="c_W[37]", ncontact="c_W[38]", ncollapsed="c_W[41]")
STEADY = ("etar", "eta22", "eta33")
#: the transient cut: pymbar's detectEquilibration (the MSER-5 cut, kept as n_discarded_mser, is
#: more conservative on these series: 1.65 of 4.5 strain units at phi 0.40, pymbar's 0.43)
TRUNCATION = "pymbar"


#: the settings of examples/in.shear that the campaign's points do not name, at the values every
#: point of doc/validation/ ran with (in.shear's defaults when they ran; phidef nominal: the box
#: sized with the mean radius, so a point's phi is nominal, lubrough.campaigns.packing): passed to
#: every run of the campaign outside the points' keys (sweep.run_points' unkeyed), so that a changed
#: default of the example cannot change what a resumed or rerun point computes
#: (tests/python/test_paper.py)
SHEAR_UNKEYED = {"Rep": 3e-3, "dtfactor": 0.8, "dtbound": 0.0, "dtfrac": 0.0, "theta": 0.55, "phidef": "nominal"}


#: the packing of the resuspension examples' initial bed: their h0 = N 4/3 pi a^3 / (BED_PHI0 Lxz^2),
#: and A = (9/2) a Sh / h0 with it
BED_PHI0 = 0.5


def nominal_h0(N, Lxz):
    """The resuspension examples' h0: a bed at BED_PHI0 of N spheres of the mean radius a = 1."""
    return N * 4.0 / 3.0 * math.pi / (BED_PHI0 * Lxz * Lxz)


def resusp_ranks(N):
    """The MPI ranks a resuspension point of N spheres runs on (part resusp-large: N = 10^4 on 2)."""
    return 2 if N >= 10000 else 1


def bed_file(outdir):
    """h0 of the drawn radii of each resuspension bed (part packing-phi)."""
    return Path(outdir) / "bed_h0.csv"


def bed_key(row):
    """What makes a resuspension run's bed: (scene, N, Lxz, MPI ranks, start, phis), from its result
    row (the example it ran, its keyed settings and the examples' defaults); None for a row without
    its box width."""
    if not row.get("Lxz"):
        return None
    N = int(float(row["N"]))
    return (Path(str(row["input"])).name.rsplit(".", 1)[-1], N, round(float(row["Lxz"]), 6), resusp_ranks(N),
            row.get("start") or "bed", round(float(row.get("phis") or 0.2), 6))


def read_beds(outdir):
    """{bed_key: h0 of the drawn radii} of the measured beds ({} if none)."""
    path = bed_file(outdir)
    if not path.exists():
        return {}
    with open(path, newline="") as fh:
        return {(r["scene"], int(r["N"]), round(float(r["Lxz"]), 6), int(r["nprocs"]), r["start"],
                 round(float(r["phis"]), 6)): float(r["h0_drawn"]) for r in csv.DictReader(fh)}

#: strain units of the vorticity scene (the gradient scene: --resusp-strain, 16)
VORTICITY_STRAIN = 32.0
#: Re_p of the inertia study (part inertia): the viscous 3e-3 first, the reference of the others
INERTIA_REP = (3e-3, 5e-3, 1e-2, 2e-2, 5e-2)


class Campaign:
    """The sizes of one campaign (full or quick) and what each part runs."""

    def __init__(self, quick=False, N=1000, strain=2.0, strain_norolling=1.5, resusp_N=1000,
                 resusp_strain=16.0, shields=(0.5, 1.0), shields_gradient=(0.5,), jobs=1,
                 paper_sizes=SIZES, paper_phis=PHIS, paper_seeds=len(SEEDS),
                 resusp_strain_vorticity=VORTICITY_STRAIN):
        self.quick = quick
        if quick:
            N, strain, strain_norolling = 150, 0.05, 0.05
            resusp_N, resusp_strain, shields, shields_gradient = 150, 0.02, (0.5,), (0.5,)
            resusp_strain_vorticity = 0.02
        self.N, self.strain, self.strain_norolling = int(N), float(strain), float(strain_norolling)
        self.phis = [0.45, 0.50] if quick else [0.40, 0.45, 0.50, 0.55]
        self.resusp_N, self.resusp_strain = int(resusp_N), float(resusp_strain)
        # the vorticity scene runs longer: its profile is still developing after 16 strain units
        # at N = 1000 (the steady-profile test decides)
        self.strain_of = {"gradient": self.resusp_strain, "vorticity": float(resusp_strain_vorticity)}
        self.shields = {"gradient": tuple(shields_gradient), "vorticity": tuple(shields)}
        # the inertia study (the paper's Re_p inset): the vorticity scene at the Acrivos number of
        # Sh = 0.5 and the campaign's h0, Re_p raised from the viscous 3e-3 across the paper's
        # onset (5e-3 ... 1e-2) to 5e-2, at the resuspension table's N and strain (a larger Re_p
        # is cheaper: the step grows as sqrt(Re_p))
        self.inertia_N = 150 if quick else 1000
        self.inertia_strain = 0.02 if quick else VORTICITY_STRAIN
        self.inertia_rep = (3e-3, 2e-2) if quick else INERTIA_REP
        self.jobs = int(jobs)
        # the paper-scale campaign (paper_shear, paper_inertia); quick: one tiny checkpointed point
        self.paper_sizes = (150,) if quick else tuple(int(n) for n in paper_sizes)
        self.paper_phis = (0.45,) if quick else tuple(float(p) for p in paper_phis)
        self.paper_seeds = SEEDS[:1] if quick else SEEDS[:int(paper_seeds)]
        self.paper_strain = 0.06 if quick else STRAIN
        self.paper_checkpoint = 0.02 if quick else CHECKPOINT

    @staticmethod
    def lxz(N):
        """Periodic box side of the resuspension scenes: the bed height h0 = 12.8 a of N = 300 in a
        14 a box, whatever N (so that a Shields number gives the same Acrivos number)."""
        return 14.0 * math.sqrt(N / 300.0)

    def strain_for(self, rolling):
        return self.strain if rolling == "yes" else self.strain_norolling


def shear_file(outdir, rolling):
    return outdir / f"shear_rolling_{rolling}.csv"


#: the resuspension series: the mean height of the mobile spheres, for the steady-state check
RESUSP_SERIES = {"ycm": "xcm(mobile,y)", "ytop": "v_ytop"}


def paper_file(outdir, rolling):
    return Path(outdir) / f"paper_shear_rolling_{rolling}.csv"


def points(N, rolling, phis=PHIS, seeds=SEEDS, strain=STRAIN):
    """The points of one size, in the order they run: every phi of the first packing, then the
    next packing (only N = 1000 has several)."""
    use = seeds if N == 1000 else seeds[:1]
    return [{"phi": phi, "mu": 0.5, "N": N, "strain": strain, "kappa": KAPPA, "seed": s,
             "rolling": rolling, "cutlub": 2.0} for s in use for phi in phis]


def run_shear_points(pts, out, checkpoint=CHECKPOINT, nprocs=1, jobs=1):
    """examples/in.shear at the points ``pts`` into the table ``out``: checkpointed series, the
    campaign's statistics; resumes (finished points are skipped, cut ones continue)."""
    sweep.run_points(sweep.SHEAR_INPUT, pts, out, outputs=sweep.SHEAR_OUTPUTS, series=SERIES,
                     series_every=sweep.SHEAR_SERIES_EVERY, derive=sweep.shear_derive,
                     steady=STEADY, checkpoint=checkpoint, truncation=TRUNCATION, nprocs=nprocs,
                     jobs=jobs if nprocs == 1 else 1, runner="subprocess", progress=False,
                     unkeyed=SHEAR_UNKEYED)


def write_means(path, rows):
    """The table of mean viscosities per phi that plots.read_table reads (plots, headline)."""
    cols = list(rows[0])
    Path(path).write_text(",".join(cols) + "\n" + "".join(
        ",".join(r[c] if c == "rolling" else repr(float(r[c])) for c in cols) + "\n" for r in rows))


def packing_file(outdir):
    """The solid/nominal volume fraction of each campaign packing (part packing-phi)."""
    return outdir / "packing_phi.csv"


def read_ratios(outdir):
    """{(seed, N, nprocs): phi_solid / phi} of the measured packings ({} if not measured)."""
    path = packing_file(outdir)
    if not path.exists():
        return {}
    with open(path, newline="") as fh:
        return {(int(r["seed"]), int(r["N"]), int(r["nprocs"])): float(r["ratio"]) for r in csv.DictReader(fh)}


def row_ratio(row, ratios, nprocs=1):
    """The solid/nominal ratio of the packing one result row ran on (its seed and N, ``nprocs``
    MPI ranks) from ``ratios`` (read_ratios); None if that packing has not been measured (or the
    row does not name its seed)."""
    if row.get("seed") in (None, ""):
        return None
    return ratios.get((int(float(row["seed"])), int(float(row["N"])), nprocs))


def row_solid_phi(row, ratios, nprocs=1):
    """The solid volume fraction of one result row; None if its packing has not been measured."""
    r = row_ratio(row, ratios, nprocs)
    return None if r is None else float(row["phi"]) * r


def solid_phi(rows, ratios, nprocs=1):
    """The solid volume fraction of a point run on the packings ``rows``: the mean of their solid
    fractions (to first order in their spread, the phi at which the mean over the packings is
    taken); None unless every packing has been measured."""
    vals = [row_solid_phi(r, ratios, nprocs) for r in rows]
    return None if not vals or None in vals else float(sum(vals) / len(vals))


def combine(rows, name):
    """Mean of ``name`` over independent runs and its standard error: the spread of the runs when
    there are 2 or more (err = std / sqrt(n)), else the run's own block error. Returns (mean, err,
    n)."""
    x = np.array([float(r[name]) for r in rows])
    if x.size >= 2:
        return float(x.mean()), float(x.std(ddof=1) / math.sqrt(x.size)), x.size
    e = float(rows[0].get(name + "_err") or float("nan"))
    return float(x[0]), e, 1


def phim_fit(phi, eta):
    """phi_m of Maron-Pierce eta_r = (1 - phi/phi_m)^-2 fitted to eta_r(phi) (1/sqrt(eta_r) is
    linear in phi and vanishes at phi_m). None with fewer than 2 points."""
    phi, eta = np.asarray(phi, float), np.asarray(eta, float)
    ok = np.isfinite(eta) & (eta > 1.0)
    if ok.sum() < 2:
        return None
    slope, icpt = np.polyfit(phi[ok], 1.0 / np.sqrt(eta[ok]), 1)
    return -icpt / slope if slope < 0 else None


def steady_window(row):
    """Strain of the retained part of a point's series (the MSER cut removed the rest)."""
    n, cut = float(row["n_samples"]), float(row["n_discarded"])
    return float(row["strain"]) * (n - cut) / n if n > 0 else float("nan")


def _fmt(m, e, digits=3):
    return f"{m:.{digits}g} ± {e:.2g}" if math.isfinite(e) else f"{m:.{digits}g}"


def _sci(x):
    """1e6, not 1e+06."""
    return f"{x:g}".replace("e+0", "e").replace("e+", "e")


def finite_number(v):
    """v as a finite float, or None (missing, empty, not a number, nan or inf)."""
    try:
        x = float(v)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def collapsed_fraction(row):
    """The fraction of a result row's contacts whose gap has collapsed."""
    return float(row["ncollapsed"]) / max(float(row["ncontact"]), 1e-300)


def setting_tag(cutlub, kappa):
    """What names the files of a run at another interaction setting than the resuspension one."""
    return f"_cutoff{float(cutlub):g}_k{float(kappa):g}"


#: phi / phi_m where the issues compare viscosities (the headline's two methods, the figure of
#: merit, the figure table, the collapse of the friction sweep)
WINDOW = (0.6, 0.95)
HEADLINE_RANGE = WINDOW
HEADLINE_TOL = 0.25


def agreement(ph, eta, shear_phi, shear_eta, phim=PHIM, rng=HEADLINE_RANGE, tol=HEADLINE_TOL):
    """Resuspension eta_ii(phi) points against homogeneous shear, interpolated in log eta between
    the shear volume fractions, where rng[0] < phi/phi_m < rng[1] and inside the shear points'
    range. Returns (n points compared, fraction within tol, median ratio, phi range compared) or
    None when nothing overlaps."""
    ph, eta = np.asarray(ph, float), np.asarray(eta, float)
    sp, se = np.asarray(shear_phi, float), np.asarray(shear_eta, float)
    ok = se > 0
    sp, se = sp[ok], se[ok]
    order = np.argsort(sp)
    sp, se = sp[order], se[order]
    if sp.size < 2:
        return None
    use = (ph / phim > rng[0]) & (ph / phim < rng[1]) & (ph >= sp[0]) & (ph <= sp[-1]) & (eta > 0)
    if not np.any(use):
        return None
    ratio = eta[use] / np.exp(np.interp(ph[use], sp, np.log(se)))
    return (int(use.sum()), float(np.mean(np.abs(ratio - 1.0) <= tol)), float(np.median(ratio)),
            (float(ph[use].min()), float(ph[use].max())))


def window_inefficiency(series, window_steps):
    """The statistical inefficiency of successive profile windows of ``window_steps`` time steps
    each, from the run's finely sampled mean-height series (rows: time step, mean height, ...;
    its second half, the averaging half): pymbar's statistical inefficiency of the height after a
    fitted line is removed (a drift is the mean-height test's business and would otherwise inflate
    the correlation time and hide itself), converted from samples to windows. The slowest
    fluctuation of a sedimented profile is its collective rise and fall, which the mean height
    follows. Since a window mean correlates less than the samples inside it, g_samples x spacing /
    window is a lower bound of the windows' inefficiency: the correction errs on the strict side.
    At least 1."""
    data = np.asarray(series, dtype=float)
    half = data[data.shape[0] // 2:]
    if half.shape[0] < 10:
        return 1.0
    t, h = half[:, 0], half[:, 1]
    resid = h - np.polyval(np.polyfit(t, h, 1), t)
    if not np.any(resid):
        return 1.0
    g = float(sweep._timeseries().statisticalInefficiency(resid))
    spacing = float(np.median(np.diff(t)))
    return max(1.0, g * spacing / float(window_steps))


def bins_inefficiency(windows):
    """The statistical inefficiency of successive profile windows from the windows themselves:
    ``windows`` (K windows x nbins, oldest first), each bin's series over the windows with a
    fitted line removed (a drift is what the profile test looks for) and scaled to unit variance
    (the test weighs every bin alike), pooled over the bins that vary by pymbar's
    statisticalInefficiencyMultiple (one correlation function averaged over the bins). It sees a
    correlation of single bins that the mean height does not carry (window_inefficiency). Short
    series bias the estimate low, so like the height's it errs on the strict side. At least 1."""
    w = np.asarray(windows, dtype=float)
    if w.shape[0] < 4:
        return 1.0
    t = np.arange(w.shape[0], dtype=float)
    resid = []
    for col in w.T:
        r = col - np.polyval(np.polyfit(t, col, 1), t)
        sd = float(np.std(r))
        if sd > 1e-12 * max(float(np.max(np.abs(col))), 1e-300):
            resid.append(r / sd)
    if not resid:
        return 1.0
    return max(1.0, float(sweep._timeseries().statisticalInefficiencyMultiple(resid)))


def _profile_steady(entry):
    """The steady-state test on the profile itself (sbm.profile_steady) over the windows of the
    second half of the run, the windows' correlation g the larger of the one the mean-height
    series shows, where the run recorded one (window_inefficiency), and the one the bins' own
    series over the windows show (bins_inefficiency)."""
    if entry.get("windows") is None:
        return "not recorded"
    blocks = dumps.read_ave_time_vector(entry["windows"])
    half = blocks[len(blocks) // 2:]
    if len(half) < 4:
        return f"too few windows ({len(half)})"
    profiles = np.array([b[:, 1] for _, b in half])
    g_bins = bins_inefficiency(profiles)
    g, gtext = g_bins, f"g {g_bins:.2f} windows from the bins (no height series)"
    if entry.get("series") is not None and len(blocks) >= 2:
        g_height = window_inefficiency(entry["series"], blocks[1][0] - blocks[0][0])
        g = max(g_height, g_bins)
        gtext = f"g {g:.2f} windows (height series {g_height:.2f}, bins {g_bins:.2f})"
    try:
        res = sbm.profile_steady(profiles, g=g)
    except ValueError as exc:
        return f"not testable ({exc})"
    verdict = "steady" if res["steady"] else "developing"
    where = ""
    if not res["steady"]:     # where it moves most: that bin's height above the floor top (y = 2 a)
        y = half[0][1][res["worst"], 0] - 2.0
        where = f"; largest change {res['worst_change']:+.3f} at {y:.1f} a above the floor"
    return (f"{verdict} (chi2 {res['chi2']:.1f} over {res['dof']} bins, p {res['p']:.2g}, "
            f"{len(half)} windows, {gtext}{where})")
