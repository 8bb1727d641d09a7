"""The stable time step pair lubrough estimates from the springs engaged, and fix
lubrough/timestep that sets it: the estimate for two spheres against an independent evaluation
of the step stiffnesses (spring k in series with a dashpot c acts over a step as k d/(k+d),
d = c/dt), the fixed point the fix sets, the imposed strain rate after a reset under fix deform,
and bad input."""

import math
import os
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from lammps import lammps

from conftest import lammps_error

ETA, KN, KTR, MU, EPS, THETA = 1.0, 1e5, 0.5, 0.5, 1e-2, 0.55
RHO = 0.5


def new_lmp(logfile):
    return lammps(cmdargs=["-log", logfile, "-screen", "none", "-nocite"])


def two_spheres(gap, dt, extra=""):
    return f"""
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
region box block -10 10 -10 10 -10 10
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single {2.0 + gap} 0 0
set group all diameter 2.0
set group all density {RHO}
pair_style lubrough {ETA} theta {THETA}
pair_coeff 1 1 kn {KN} ktratio {KTR} mu {MU} eps {EPS}
neighbor 0.3 bin
timestep {dt}
fix integrate all nve/sphere
{extra}
"""


def logged_estimate(lmp_cmds, logfile):
    lmp = new_lmp(logfile)
    for c in lmp_cmds.splitlines():
        lmp.command(c)
    lmp.command("run 0 post no")
    dt = lmp.get_thermo("dt")
    lmp.close()
    text = open(logfile).read()
    m = re.findall(r"from the springs engaged: ([0-9.eE+-]+) \(at time step ([0-9.eE+-]+)", text)
    return [(float(a), float(b)) for a, b in m], dt, text


def independent_estimate(gap, dt):
    """1.94 x sqrt(m / K) (the documented calibration of the estimate against the measured limit),
    K = k_n' + 3.5 k_t' + 2.5 k_r' / a^2 (reference formulas of
    model.md: squeeze 3/2 pi eta a^2 / u, tangential pi eta/2 [-2a + (2a+u) ln(1 + 2a/u)],
    rolling pi eta a^2 (3/2 a + 0.126 u) ln(a/u), twisting pi eta a^2 u ln(a/u))."""
    a = 1.0
    m = RHO * 4.0 / 3.0 * math.pi * a**3
    kt = KTR * KN
    hc = 2 * EPS * a
    # a pair not tracked yet: u = u_n, or closer than h_c the static balance of k_n in series with
    # k_eps = k_n, k_n (u_n - u) = -k_eps (h_c - u), at least 0.01 h_c
    u = gap if gap > hc else max((KN * gap + KN * hc) / (2.0 * KN), 0.01 * hc)
    series = lambda k, d: k * d / (k + d)
    if u < hc:    # asperity contact: k_eps = k_n in parallel with the dashpot; sticking friction
        kn_eff = series(KN, 1.5 * math.pi * ETA * a * a / (u * THETA * dt) + KN)
        kt_eff = kt
    else:
        kn_eff = series(KN, 1.5 * math.pi * ETA * a * a / (u * THETA * dt))
        nut = 0.5 * math.pi * ETA * (-2 * a + (2 * a + u) * math.log1p(2 * a / u))
        kt_eff = series(kt, nut / dt)
    lg = math.log(a / u) if u < a else 0.0
    c = max(math.pi * ETA * a * a * (1.5 * a + 0.126 * u) * lg, math.pi * ETA * a * a * u * lg)
    kr_eff = series(kt * a * a, c / dt) if c > 0 else 0.0
    K = kn_eff + 3.5 * kt_eff + 2.5 * kr_eff / (a * a)
    return 1.94 * math.sqrt(m / K)


@pytest.mark.parametrize("gap,dt", [(0.5, 1e-3), (0.05, 1e-3), (0.05, 1e-4), (1.5, 1e-3),
                                    (0.01, 1e-3)])
def test_estimate_two_spheres(tmp_path, gap, dt):
    est, _, _ = logged_estimate(two_spheres(gap, dt), str(tmp_path / "log"))
    assert len(est) == 1 and est[0][1] == pytest.approx(dt)
    ref = independent_estimate(gap, dt)
    assert est[0][0] == pytest.approx(ref, rel=1e-5)


def independent_bound():
    """The pair style's bound for 12 fully engaged springs, 0.4 sqrt(m_min / k_max), k_max the
    larger of k_n and 3.5 k_t + 2.5 kroll k_t (kroll 1), from the documented formula."""
    m = RHO * 4.0 / 3.0 * math.pi
    kt = KTR * KN
    return 0.4 * math.sqrt(m / max(KN, 3.5 * kt + 2.5 * kt))


def test_fix_sets_the_fixed_point(tmp_path):
    cmds = two_spheres(0.05, 1e-3, "fix dts all lubrough/timestep 0.8 bound 0")
    est, dt, text = logged_estimate(cmds, str(tmp_path / "log"))
    assert "Fix lubrough/timestep: time step" in text and "was 0.001" in text
    # the step set is 0.8 x the estimate at that very step (fixed point, within the 0.1 %)
    assert dt == pytest.approx(0.8 * independent_estimate(0.05, dt), rel=2e-3)
    # a second run from the same state keeps it
    lmp = new_lmp(str(tmp_path / "log2"))
    for c in cmds.splitlines():
        lmp.command(c)
    lmp.command("run 0 post no")
    dt1 = lmp.get_thermo("dt")
    lmp.command("run 0 post no")
    assert lmp.get_thermo("dt") == dt1
    assert lmp.extract_fix("dts", 0, 1, 0) == dt1
    assert lmp.extract_fix("dts", 0, 1, 2) == pytest.approx(1e-3)
    lmp.close()


def test_bound_caps_the_step(tmp_path):
    """Two spheres 0.05 apart, nothing in contact: the engaged estimate (the dashpot of the gap,
    soft over a long step) is 26 times the bound for 12 fully engaged springs, and the step set is
    factor x 2.5 (the default bound) x that bound; the fixed point stays the estimate reported.
    A larger bound does not bind, bound 0 is none."""
    cmds = two_spheres(0.05, 1e-3, "fix dts all lubrough/timestep 0.8")
    lmp = new_lmp(str(tmp_path / "log"))
    for c in cmds.splitlines():
        lmp.command(c)
    lmp.command("run 0 post no")
    dt = lmp.get_thermo("dt")
    est = lmp.extract_fix("dts", 0, 1, 1)
    lmp.close()
    b = independent_bound()
    assert est > 2.5 * b    # the case the bound is for
    assert dt == pytest.approx(0.8 * 2.5 * b, rel=1e-9)
    # the estimate reported is the fixed point without the cap
    assert est == pytest.approx(independent_estimate(0.05, 0.8 * est), rel=2e-3)
    text = open(tmp_path / "log").read()
    assert "= 0.8 x 2.5 x the bound for 12 fully engaged springs" in text
    _, dt2, _ = logged_estimate(two_spheres(0.05, 1e-3, "fix dts all lubrough/timestep 0.8 bound 100"),
                                str(tmp_path / "log2"))
    _, dt0, _ = logged_estimate(two_spheres(0.05, 1e-3, "fix dts all lubrough/timestep 0.8 bound 0"),
                                str(tmp_path / "log3"))
    assert dt2 == dt0 and dt0 == pytest.approx(0.8 * est, rel=2e-3)
    # a second run from the same state keeps the capped step
    lmp = new_lmp(str(tmp_path / "log4"))
    for c in cmds.splitlines():
        lmp.command(c)
    lmp.command("run 0 post no")
    lmp.command("run 0 post no")
    assert lmp.get_thermo("dt") == dt
    lmp.close()
    assert "capped at 0.8 x 2.5 x the bound" in open(tmp_path / "log4").read()


def test_reset_keeps_the_imposed_strain_rate(tmp_path):
    """The reset at setup re-initialises fix deform: the tilt after the run is gdot x time."""
    cmds = two_spheres(0.05, 1e-4, "").replace("region box block -10 10 -10 10 -10 10",
                                               "region box prism -10 10 -10 10 -10 10 0 0 0")
    cmds += "fix dts all lubrough/timestep 0.8\nfix shear all deform 1 xy erate 0.5 remap v flip no units box\n"
    lmp = new_lmp(str(tmp_path / "log"))
    for c in cmds.splitlines():
        lmp.command(c)
    lmp.command("run 200 post no")
    dt = lmp.get_thermo("dt")
    assert dt > 2e-4    # it was reset
    xy, ly, t = lmp.get_thermo("xy"), lmp.get_thermo("ly"), lmp.get_thermo("time")
    assert t == pytest.approx(200 * dt, rel=1e-12)
    assert xy / ly == pytest.approx(0.5 * t, rel=1e-9)
    lmp.close()


def test_no_pair_engaged_warns_and_keeps_the_step(tmp_path):
    est, dt, text = logged_estimate(two_spheres(8.0, 1e-3, "fix dts all lubrough/timestep 0.8"),
                                    str(tmp_path / "log"))
    assert est == [] and dt == 1e-3
    assert "no pair is engaged at step 0" in text
    assert "Pair lubrough: no pairs engaged yet" in text


@pytest.mark.parametrize("args,msg", [
    ("0", "factor must be in (0,2]"),
    ("-0.5", "factor must be in (0,2]"),
    ("3", "factor must be in (0,2]"),
    ("0.8 max 0", "max must be > 0"),
    ("0.8 max -1e-3", "max must be > 0"),
    ("0.8 bound -1", "bound must be >= 0 (a multiple of pair lubrough's bound for 12 fully "
                     "engaged springs; 0: no cap), got -1"),
    ("0.8 bound nan", "Expected floating point parameter instead of 'nan'"),
    ("0.8 every -1", "every must be >= 0"),
    ("0.8 every 2.5", "Expected integer"),
    ("0.8 often 10", "Unknown fix lubrough/timestep keyword 'often'"),
    ("0.8 reset maybe", "Expected boolean"),
    ("", "Illegal fix lubrough/timestep command: missing argument"),
])
def test_bad_input(args, msg):
    err = lammps_error(two_spheres(0.5, 1e-3) + f"fix dts all lubrough/timestep {args}")
    assert msg in err, err


def test_requires_pair_lubrough():
    cmds = two_spheres(0.5, 1e-3).replace(f"pair_style lubrough {ETA} theta {THETA}",
                                          "pair_style granular").replace(
        f"pair_coeff 1 1 kn {KN} ktratio {KTR} mu {MU} eps {EPS}",
        "pair_coeff * * hooke 1000 10 tangential linear_nohistory 1 0.5")
    err = lammps_error(cmds + "fix dts all lubrough/timestep 0.8\nrun 0")
    assert "Fix lubrough/timestep requires pair style lubrough" in err, err


def test_reset_no_keeps_the_step_and_the_warning(tmp_path):
    """With reset no the fix only reports; the pair still warns about a step above its estimate
    (only a resetting fix, which replaces the step right away, silences that warning)."""
    est, dt, text = logged_estimate(two_spheres(0.05, 1e-1, "fix dts all lubrough/timestep 0.8 reset no"),
                                    str(tmp_path / "log"))
    assert dt == 1e-1 and est[0][0] < 1e-1
    assert "kept (reset no)" in text
    assert "exceeds the estimated stable step" in text
    _, _, text = logged_estimate(two_spheres(0.05, 1e-1, "fix dts all lubrough/timestep 0.8"),
                                 str(tmp_path / "log2"))
    assert "exceeds the estimated stable step" not in text


def test_every_refreshes_the_estimate_during_the_run(tmp_path):
    """every N: the estimate at the step in use from the springs engaged now (the two spheres
    approach, so it falls as the gap closes), its smallest value over the run, and the step left
    as it is during the run."""
    cmds = two_spheres(0.5, 1e-4, "fix dts all lubrough/timestep 1.0 reset no every 100")
    lmp = new_lmp(str(tmp_path / "log"))
    for c in cmds.splitlines():
        lmp.command(c)
    lmp.command("velocity all set NULL 0 0")
    lmp.command("set atom 2 vx -2.0")
    lmp.command("run 0 post no")
    start = lmp.extract_fix("dts", 0, 1, 4)
    assert start == pytest.approx(independent_estimate(0.5, 1e-4), rel=1e-6)
    lmp.command("run 1000 post no")
    x = lmp.numpy.extract_atom("x")
    gap = float(x[1][0] - x[0][0]) - 2.0
    assert 0.2 < gap < 0.45    # the spheres approached
    now, low = lmp.extract_fix("dts", 0, 1, 3), lmp.extract_fix("dts", 0, 1, 4)
    # the tracked gap differs from the distance by the spring's deflection F/k_n ~ 1e-5
    assert now == pytest.approx(independent_estimate(gap, 1e-4), rel=1e-3)
    assert low == now < 0.95 * start    # approaching: the last refresh is the smallest
    assert lmp.get_thermo("dt") == 1e-4
    lmp.close()
    text = open(tmp_path / "log").read()
    assert "smallest estimated stable step of this run" in text
    assert "is below the time step" not in text


def test_every_reports_the_median_of_its_estimates(tmp_path):
    """the 6th value and the end-of-run line: the median of the estimates since the setup (the
    setup's one and every refresh), checked against numpy's median of the refreshed values that
    fix ave/time wrote, over an odd and an even count."""
    for nsteps in (1000, 1100):
        cmds = two_spheres(0.5, 1e-4, "fix dts all lubrough/timestep 1.0 reset no every 100")
        log = tmp_path / f"log{nsteps}"
        lmp = new_lmp(str(log))
        for c in cmds.splitlines():
            lmp.command(c)
        lmp.command("velocity all set NULL 0 0")
        lmp.command("set atom 2 vx -2.0")
        est = tmp_path / f"est{nsteps}.txt"
        lmp.command(f"fix out all ave/time 100 1 100 f_dts[4] file {est} format \" %.17g\"")
        lmp.command("run 0 post no")
        setup = lmp.extract_fix("dts", 0, 1, 3)
        lmp.command(f"run {nsteps} post no")
        median = lmp.extract_fix("dts", 0, 1, 5)
        lmp.close()
        written = np.loadtxt(est, comments="#", ndmin=2)
        refreshed = written[written[:, 0] > 0, 1]
        assert len(refreshed) == nsteps // 100
        values = np.concatenate([[setup], refreshed])
        assert len(np.unique(values)) == len(values)    # the spheres approach: all distinct
        assert median == pytest.approx(float(np.median(values)), rel=1e-12)
        text = log.read_text()
        assert f"over {len(values)} estimates" in text


def fixed_point(gap):
    dt = 1e-3
    for _ in range(60):
        dt = independent_estimate(gap, dt)
    return dt


def test_every_warns_once_when_the_step_exceeds_the_estimate(tmp_path):
    """A step 10 % above the estimate's fixed point (static spheres, reset no): one warning, at
    the first refresh, that names the estimate at that step and the step."""
    dt = 1.1 * fixed_point(0.05)
    cmds = two_spheres(0.05, dt, "fix dts all lubrough/timestep 0.8 reset no every 10")
    lmp = new_lmp(str(tmp_path / "log"))
    for c in cmds.splitlines():
        lmp.command(c)
    lmp.command("run 50 post no")
    assert lmp.get_thermo("dt") == dt
    lmp.close()
    text = open(tmp_path / "log").read()
    warnings = re.findall(r"WARNING: Fix lubrough/timestep: at step (\d+) the estimated stable step "
                          r"([0-9.eE+-]+) .* is below the time step ([0-9]*\.?[0-9]+(?:[eE][+-]?[0-9]+)?)", text)
    assert len(warnings) == 1, text
    step, est, used = warnings[0]
    assert int(step) == 10 and float(used) == pytest.approx(dt, rel=1e-5)
    # the estimate at the step in use (it grows with the step, more slowly than the step)
    assert float(est) == pytest.approx(independent_estimate(0.05, dt), rel=1e-5) and float(est) < dt


def _shear(tmp_path, name, **var):
    """examples/in.shear with these variables: (return code, log text, time step of the shear,
    eta_r or None)."""
    repo = Path(__file__).resolve().parents[2]
    lmp = os.environ.get("LUBROUGH_LMP", str(repo / "build" / "lmp"))
    wd = tmp_path / name
    wd.mkdir()
    cmd = [lmp, "-in", str(repo / "examples" / "in.shear"), "-log", "log.lammps", "-screen", "none",
           "-nocite"]
    for k, v in var.items():
        cmd += ["-var", k, str(v)]
    res = subprocess.run(cmd, cwd=wd, capture_output=True, text=True, timeout=600,
                         env=dict(os.environ, OMP_NUM_THREADS="1"))
    log = (wd / "log.lammps").read_text()
    steps = (re.findall(r"Fix lubrough/timestep: time step ([0-9.eE+-]+)", log)
             or re.findall(r"^timestep\s+([0-9.eE+-]+)", log, re.M))
    dt = float(steps[-1])
    m = re.search(r"^  eta_r  = ([0-9.eE+-]+)", log, re.M)
    return res.returncode, log, dt, (float(m.group(1)) if m else None)


def test_the_bound_keeps_a_heavy_suspension_right(tmp_path):
    """A shear from rest at St = Re_p = 0.3 (examples/in.shear, N 200, phi 0.5, 1 strain unit):
    the estimate of its start (few contacts engaged, the dashpots of the close pairs soft over a
    long step) is far above what the contacts the shear forms allow. Without the cap this packing
    loses atoms; with the default cap it runs, and its eta_r is that of a run at about half its
    step (in.shear's fixed step dtfrac 1): the mean over 6 packings of ln(eta_capped/eta_finer)
    within 0.15 plus twice its standard error (the test prints both). One packing is no test of
    that: the two trajectories part after a few tenths of a strain, and eta_r of 200 spheres over
    half a strain unit scatters between packings by more than 15 %."""
    case = dict(N=200, phi=0.5, Rep=0.3, strain=1.0)
    ratios = []
    for seed in (4928, 11, 12, 21, 22, 23):
        rc, log, dt, eta = _shear(tmp_path, f"capped{seed}", seed=seed, **case)
        assert rc == 0 and eta is not None and math.isfinite(eta), log[-2000:]
        assert "x 2.5 x the bound for 12 fully engaged springs" in log
        bound = float(re.findall(r"bound for 12 fully engaged springs: ([0-9.eE+-]+)", log)[-1])
        assert dt == pytest.approx(0.8 * 2.5 * bound, rel=1e-5)
        rc2, log2, dt2, eta2 = _shear(tmp_path, f"finer{seed}", dtfrac=1.0, seed=seed, **case)
        assert rc2 == 0 and dt2 < 0.6 * dt and eta2 is not None
        ratios.append(math.log(eta / eta2))
    mean = sum(ratios) / len(ratios)
    sem = math.sqrt(sum((r - mean) ** 2 for r in ratios) / (len(ratios) - 1) / len(ratios))
    print(f"ln(eta capped / eta finer): {mean:.3f} +- {sem:.3f} over {len(ratios)} packings")
    assert abs(mean) <= 0.15 + 2.0 * sem, (mean, sem, ratios)
    # the uncapped step: 4.9 times larger here, and the run is lost
    rc3, log3, dt3, eta3 = _shear(tmp_path, "uncapped", dtbound=0, seed=4928, **case)
    assert dt3 > 3.0 * dt
    assert rc3 != 0 and "Lost atoms" in log3, (rc3, eta3, log3[-1000:])
