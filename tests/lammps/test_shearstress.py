"""fix lubrough/shearstress: stress-controlled simple shear of a Lees-Edwards box.

- the stress the fix controls is compute lubrough/stress's sigma_xy (an independent path through
  the split virial and the kinetic part), and the tilt it hands to fix deform integrates its rate,
  across flips;
- the feedback: for a suspension whose stress follows the rate at once (dilute, lubricated, low
  Stokes number), ln(sigma/sigma_t) follows the ODE of the documented law,
  dy/dt = (1 - e^y)/tau, integrated independently here;
- the viscosity: at the mean rate the stress-controlled run settled at, an imposed-rate run of the
  same packing gives the target stress within the statistical errors;
- stable for relaxation times from 0.01 to 1 strain unit; a jammed packing under a small stress
  stops (rate -> 0, bounded strain, nothing lost); restart keeps the rate; 2 ranks = 1 rank;
- bad input gets clear errors.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from conftest import fvec, garray, lammps_error, new_lmp, run_input

import sys
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tools"))
from lubrough.sbm import block_average  # noqa: E402


def packing(n, phi, seed=4321, kn=1e6, rho=3e-3):
    """Commands: a random gas compressed to phi with rough contacts only (as examples/in.shear),
    then the full model; the shear is left to the caller."""
    L0 = (n * 4.0 / 3.0 * math.pi / 0.05) ** (1.0 / 3.0)
    L = (n * 4.0 / 3.0 * math.pi / phi) ** (1.0 / 3.0)
    dt = 0.32 * math.sqrt(4.0 / 3.0 * math.pi * rho * 0.85 ** 3 / (3.0 * kn))
    return f"""
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
newton on
region box prism 0 {L0} 0 {L0} 0 {L0} 0 0 0
create_box 1 box
create_atoms 1 random {n} {seed} NULL overlap 2.5 maxtry 200
variable d atom 2.0*(1.0+0.05*normal(0.0,1.0,{seed}))
set group all diameter v_d
set group all density {rho}
pair_style lubrough 1.0 normal no tangential no rolling no twisting no friction no
pair_coeff 1 1 kn {kn} eps 1e-3
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
timestep {dt}
fix integrate all nve/sphere
fix damp all viscous {6.0 * math.pi}
fix squeeze all deform 1 x final 0 {L} y final 0 {L} z final 0 {L} remap x units box
run 15000
unfix squeeze
run 3000
unfix damp
velocity all set 0 0 0
pair_style lubrough 1.0
pair_coeff 1 1 kn {kn} ktratio 0.5 mu 0.5 eps 1e-3
thermo_modify lost error
"""


def controlled(target, tau, rate0, extra="", ramp=True):
    vel = f"velocity all ramp vx 0.0 $({rate0}*ly) y 0.0 $(ly) sum no units box" if ramp else ""
    return f"""
{vel}
fix ctl all lubrough/shearstress xy {target} {tau} {rate0} {extra}
variable dtilt equal f_ctl[1]
variable tiltrate equal f_ctl[2]
fix shear all deform 1 xy variable v_dtilt v_tiltrate remap v flip yes units box
"""


# the shear's time step from the springs engaged at its start (as the examples do)
AUTO_DT = """
fix dts all lubrough/timestep 0.8
run 0 post no
unfix dts
"""
# the fix's strain, rate and stress as variables
SERIES_VARS = """
variable strain equal f_ctl[6]
variable rate equal f_ctl[3]
variable sxy equal f_ctl[4]
"""

DATA = {}


def data_file(n, phi, **kw):
    """A packing made once per test session (write_data), read by the tests."""
    key = (n, phi, tuple(sorted(kw.items())))
    if key not in DATA:
        tmp = run_input(packing(n, phi, **kw) + "write_data pack.data nocoeff\n", timeout=300)
        DATA[key] = (tmp / "pack.data").read_text()
    return DATA[key]


READ = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
newton on
read_data pack.data
pair_style lubrough 1.0
pair_coeff 1 1 kn {kn} ktratio 0.5 mu 0.5 eps 1e-3
neighbor 0.3 bin
neigh_modify every 1 delay 0 check yes
reset_timestep 0
fix integrate all nve/sphere
thermo_modify lost error
"""


def read_packing(kn=1e6, dt=1e-5):
    return READ.format(kn=kn) + f"timestep {dt}\n"


# ---------------------------------------------------------------------------------------------
# the measured stress and the tilt


def test_stress_is_the_split_stress_and_the_tilt_integrates_the_rate_across_flips(tmp_path):
    data = data_file(120, 0.30, kn=1e5)
    (tmp_path / "pack.data").write_text(data)
    import os
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        lmp = new_lmp()
        lmp.commands_string(read_packing(kn=1e5, dt=2e-5))
        lmp.commands_string(controlled(2.0, 0.05, 3.0, "kinetic no") + """
compute S all lubrough/stress
variable xy0 equal xy
""")
        lx, ly = lmp.get_thermo("lx"), lmp.get_thermo("ly")
        # runs of 1000 steps up to ~0.75 strain at rates of order 1 to 3: at least one flip
        flips, total, xy = 0, 0.0, lmp.get_thermo("xy")
        for _ in range(15):
            lmp.command("run 3000")
            new = lmp.get_thermo("xy")
            dtilt = fvec(lmp, "ctl", 6)[0]    # tilt change of this run (restarts at each run)
            total += dtilt
            jump = new - xy - dtilt           # zero, or a flip of one box length
            assert jump == pytest.approx(lx * round(jump / lx), abs=1e-9 * lx)
            flips += abs(round(jump / lx))
            xy = new
        ctl = fvec(lmp, "ctl", 6)
        S = garray(lmp, "S")
        lmp.close()
    finally:
        os.chdir(cwd)
    # stress of the last step: the pair part (row 7) symmetrised, as the fix measures it
    assert ctl[3] == pytest.approx(0.5 * (S[6][1] + S[6][3]), rel=1e-12)
    assert flips >= 1, (ctl, flips)
    # the tilt integrates the rate: all tilt changes = ly x the strain the fix counted
    assert ctl[5] > 0.5
    assert total == pytest.approx(ly * ctl[5], rel=1e-10)


def test_kinetic_part_is_compute_stress_kinetic_row(tmp_path):
    (tmp_path / "pack.data").write_text(data_file(120, 0.30, kn=1e5))
    import os
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        lmp = new_lmp()
        lmp.commands_string(read_packing(kn=1e5, dt=2e-5))
        lmp.commands_string(controlled(2.0, 1e6, 1.0) + "compute S all lubrough/stress\nrun 500\n")
        ctl = fvec(lmp, "ctl", 6)
        S = garray(lmp, "S")
        lmp.close()
    finally:
        os.chdir(cwd)
    # with tau huge the rate does not change, so the affine field of the compute (read after the
    # run, from the rate fix deform set last) is the one the fix used: exact
    total = 0.5 * (S[8][1] + S[8][3])
    assert abs(S[7][1]) > 0.0
    assert ctl[3] == pytest.approx(total, rel=1e-9)


# ---------------------------------------------------------------------------------------------
# the feedback law


def test_rate_relaxes_as_the_documented_law(tmp_path):
    """All spheres carried by the affine field (fix lubrough/floor mode affine: a fixed
    microstructure that moves with the imposed shear), so sigma = eta_app gdot at once with eta_app
    fixed over the tiny strain of the test: y = ln(sigma/sigma_t) must obey the law's ODE
    dy/dt = clip(1 - e^y, -1, 1)/tau, here integrated independently, from above and from below
    the target (the clipped branch included)."""
    (tmp_path / "pack.data").write_text(data_file(100, 0.30, kn=1e5))
    import os
    cwd = os.getcwd()
    os.chdir(tmp_path)
    tau, dt, rate0 = 0.02, 1e-5, 1e-3
    out = {}
    try:
        for ratio in (0.3, 3.0):      # target / sigma(rate0): the rate falls (clipped: sigma > 2 sigma_t) / rises
            lmp = new_lmp()
            # stiff springs: the series elements follow a change of rate within nu/(u k_n) << tau
            # lubrication only (no static contact forces) and a tiny strain: sigma ~ gdot
            lmp.commands_string(READ.format(kn=1e7).replace("fix integrate all nve/sphere", "")
                                .replace("pair_style lubrough 1.0", "pair_style lubrough 1.0 contact no friction no")
                                + f"timestep {dt}\n")
            floor = "fix floor all lubrough/floor mode affine omega affine deform shear\n"
            # the stress at rate0 (tau huge: the rate stays rate0)
            lmp.commands_string(floor + controlled(1.0, 1e9, rate0, ramp=False) + "run 1000\n")
            s0 = fvec(lmp, "ctl", 6)[3]
            lmp.commands_string("unfix shear\nunfix ctl\nunfix floor\n")
            target = ratio * s0
            lmp.commands_string(floor + controlled(target, tau, rate0, ramp=False) + f"""
variable t equal (step-$(step))*dt
fix out all ave/time 10 1 10 v_t f_ctl[4] file relax{ratio}.txt
run {int(round(3 * tau / dt))}
""")
            lmp.close()
            rec = np.loadtxt(f"relax{ratio}.txt")
            out[ratio] = (target, rec[rec[:, 1] > 0.0])    # the setup's row: no measurement yet
    finally:
        os.chdir(cwd)
    for ratio, (target, rec) in out.items():
        t, y = rec[:, 1], np.log(rec[:, 2] / target)
        y0 = math.log(1.0 / ratio)
        ode = solve_ivp(lambda _, yy: np.clip(1.0 - np.exp(yy), -1.0, 1.0) / tau, (0.0, t[-1]),
                        [y0], dense_output=True, rtol=1e-10, atol=1e-12, max_step=tau / 50)
        assert np.max(np.abs(y - ode.sol(t)[0])) < 0.01 * abs(y0), ratio
        # the law relaxes y, it does not only drift: |y| fell by e^-3 or so
        assert abs(y[-1]) < 0.1 * abs(y0)


# ---------------------------------------------------------------------------------------------
# stress control against rate control


def series_window(path, strain_col, cols, lo):
    rec = np.loadtxt(path)
    sel = rec[rec[:, strain_col] >= lo]
    return [block_average(sel[:, c], 5) for c in cols]


def test_imposed_rate_at_the_measured_rate_gives_the_target_stress(tmp_path):
    n, phi, kn, target = 150, 0.40, 1e6, 10.0
    (tmp_path / "pack.data").write_text(data_file(n, phi, kn=kn))
    base = read_packing(kn=kn)
    common = AUTO_DT
    stress = base + controlled(target, 0.05, 1.0) + common + SERIES_VARS + """
fix out all ave/time 10 10 100 v_strain v_rate v_sxy file series.txt
fix halt all halt 100 v_strain >= 2.5 error continue
run 100000000
"""
    d = run_input(stress, timeout=600, files={"pack.data": (tmp_path / "pack.data").read_text()})
    (rate, drate), (sig, dsig) = series_window(d / "series.txt", 1, (2, 3), 1.0)
    assert drate < 0.1 * rate and dsig < 0.1 * target    # the errors are small enough to test
    assert sig == pytest.approx(target, abs=3 * dsig + 0.02 * target)

    imposed = base + f"""
velocity all ramp vx 0.0 $({rate}*ly) y 0.0 $(ly) sum no units box
fix shear all deform 1 xy erate {rate} remap v flip yes units box
""" + common + f"""
compute S all lubrough/stress
variable strain equal step*dt*{rate}
variable sxy equal 0.5*(c_S[9][2]+c_S[9][4])
fix out all ave/time 10 10 100 v_strain v_sxy file series.txt
run $(round(2.5/({rate}*dt)))
"""
    d2 = run_input(imposed, timeout=600, files={"pack.data": (tmp_path / "pack.data").read_text()})
    ((sig2, dsig2),) = series_window(d2 / "series.txt", 1, (2,), 1.0)
    # the imposed-rate stress at the measured rate: the target, within the errors of both runs
    # (the rate's error enters through sigma ~ rate)
    err = math.sqrt(dsig2 ** 2 + (target * drate / rate) ** 2)
    assert dsig2 < 0.1 * sig2
    assert abs(sig2 - target) < 3 * err, (sig2, target, err)


# ---------------------------------------------------------------------------------------------
# stability and jamming


@pytest.mark.parametrize("tau", [0.01, 1.0])
def test_feedback_stable_for_relaxation_times_from_001_to_1_strain(tau, tmp_path):
    n, phi, kn, target = 150, 0.45, 1e6, 20.0
    text = read_packing(kn=kn) + controlled(target, tau, 1.0) + AUTO_DT + SERIES_VARS + """
fix out all ave/time 10 10 100 v_strain v_rate v_sxy file series.txt
fix halt all halt 100 v_strain >= 1.5 error continue
run $(round(15.0/dt))
"""
    d = run_input(text, timeout=600, files={"pack.data": data_file(n, phi, kn=kn)})
    rec = np.loadtxt(d / "series.txt")
    assert np.all(np.isfinite(rec)) and rec[-1, 1] >= 1.5 - 0.01
    rate, sig = rec[:, 2], rec[:, 3]
    assert np.all(rate > 0.0)
    late = rec[:, 1] >= 0.75
    if tau <= 0.01:
        # fast feedback: the stress holds the target (window mean within 10 %)
        assert np.mean(sig[late]) == pytest.approx(target, rel=0.1)
    # no growing oscillation: the rate stays within a decade of its mean over the second half
    m = np.mean(rate[late])
    assert np.all(rate[late] > 0.1 * m) and np.all(rate[late] < 10 * m)


def test_jammed_packing_under_a_small_stress_stops(tmp_path):
    n, phi, kn = 150, 0.63, 1e6
    tau = 0.02
    text = read_packing(kn=kn) + controlled(0.5, tau, 0.01) + AUTO_DT + SERIES_VARS + f"""
fix out all ave/time 50 1 50 v_strain v_rate v_sxy file series.txt
thermo 5000
thermo_style custom step atoms v_rate v_sxy
run $(round({30 * tau}/dt))
"""
    d = run_input(text, timeout=600, files={"pack.data": data_file(n, phi, kn=kn)})
    rec = np.loadtxt(d / "series.txt")
    assert np.all(np.isfinite(rec))
    rate, strain, sig = rec[:, 2], rec[:, 1], rec[:, 3]
    # the contact network carries more than the target: the rate decays by e per tau
    assert rate[-1] < 1e-8 * 0.01
    assert sig[-1] > 0.5
    assert np.all(np.diff(strain) >= 0.0)
    # stopped, not creeping or drifting: the second half of the run adds nothing measurable
    half = len(strain) // 2
    assert strain[-1] < 0.01 and strain[-1] - strain[half] < 1e-6
    assert "atoms" in (d / "log.lammps").read_text()


# ---------------------------------------------------------------------------------------------
# restart and ranks


def test_restart_keeps_rate_and_strain(tmp_path):
    n, phi, kn = 120, 0.30, 1e5
    first = read_packing(kn=kn, dt=2e-5) + controlled(2.0, 0.05, 1.0) + """
run 2000
print "STATE $(f_ctl[3]:%.17g) $(f_ctl[6]:%.17g)"
write_restart state.restart
"""
    d = run_input(first, files={"pack.data": data_file(n, phi, kn=kn)})
    log = (d / "log.lammps").read_text()
    rate, strain = (float(v) for v in log.split("STATE ")[-1].split()[:2])
    second = f"""
read_restart {d / 'state.restart'}
comm_modify vel yes
neighbor 0.3 bin
fix integrate all nve/sphere
fix ctl all lubrough/shearstress xy 2.0 0.05 7.0
variable dtilt equal f_ctl[1]
variable tiltrate equal f_ctl[2]
fix shear all deform 1 xy variable v_dtilt v_tiltrate remap v flip yes units box
run 0 post no
print "STATE $(f_ctl[3]:%.17g) $(f_ctl[6]:%.17g)"
"""
    d2 = run_input(second)
    log2 = (d2 / "log.lammps").read_text()
    rate2, strain2 = (float(v) for v in log2.split("STATE ")[-1].split()[:2])
    assert "from the restart file" in log2
    assert rate2 == rate and strain2 == strain    # not the 7.0 of the new command


def test_two_ranks_follow_one_rank():
    n, phi, kn = 100, 0.40, 1e6
    text = read_packing(kn=kn, dt=1e-5) + controlled(8.0, 0.02, 1.0) + """
thermo 100
thermo_style custom step f_ctl[3] f_ctl[4]
thermo_modify format float %.15g
run 600
"""
    files = {"pack.data": data_file(n, phi, kn=kn)}
    out = []
    for np_ in (1, 2):
        d = run_input(text, nprocs=np_, files=files)
        rows = [ln.split() for ln in (d / "log.lammps").read_text().splitlines()]
        out.append(np.array([[float(v) for v in r] for r in rows
                             if len(r) == 3 and r[0].isdigit() and int(r[0]) % 100 == 0]))
    assert out[0].shape == out[1].shape and len(out[0]) >= 5
    np.testing.assert_allclose(out[1][:, 1:], out[0][:, 1:], rtol=1e-8)


# ---------------------------------------------------------------------------------------------
# bad input

TINY = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
region box prism 0 10 0 10 0 10 0 0 0
create_box 1 box
create_atoms 1 single 2 2 2
create_atoms 1 single 4.1 2 2
set group all diameter 2.0
set group all density 1.0
pair_style lubrough 1.0
pair_coeff 1 1 kn 1e5
timestep 1e-4
fix integrate all nve/sphere
"""
DEFORM = ("variable dtilt equal f_ctl[1]\nvariable tiltrate equal f_ctl[2]\n"
          "fix shear all deform 1 xy variable v_dtilt v_tiltrate remap v flip yes units box\n")


@pytest.mark.parametrize("cmds, message", [
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 0.0 1.0", "relaxation time tau must be > 0"),
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 -0.1 1.0", "relaxation time tau must be > 0"),
    (TINY + "fix ctl all lubrough/shearstress xy 0.0 0.1 1.0", "target stress must be finite and non-zero"),
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 0.1 -1.0", "of the sign of the target stress"),
    (TINY + "fix ctl all lubrough/shearstress xy -1.0 0.1 1.0", "of the sign of the target stress"),
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 0.1 0.0", "of the sign of the target stress"),
    (TINY + "fix ctl all lubrough/shearstress xx 1.0 0.1 1.0", "the tilt must be xy, xz or yz"),
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 0.1", "Illegal fix lubrough/shearstress"),
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 0.1 1.0 gain 2", "unknown keyword 'gain'"),
    (TINY.replace("prism 0 10 0 10 0 10 0 0 0", "block 0 10 0 10 0 10")
     + "fix ctl all lubrough/shearstress xy 1.0 0.1 1.0", "needs a triclinic box"),
    (TINY.replace("region box", "boundary p p f\nregion box")
     + "fix ctl all lubrough/shearstress xz 1.0 0.1 1.0", "must be periodic along the flow and the gradient"),
    (TINY.replace("pair_style lubrough 1.0\npair_coeff 1 1 kn 1e5", "pair_style zero 3.0\npair_coeff * *")
     + "fix ctl all lubrough/shearstress xy 1.0 0.1 1.0\n" + DEFORM + "run 1", "requires pair style lubrough"),
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 0.1 1.0\nrun 1", "needs a fix deform"),
    (TINY + "variable dtilt equal f_ctl[1]\nvariable tiltrate equal f_ctl[2]\n"
     "fix shear all deform 1 xy variable v_dtilt v_tiltrate remap v units box\n"
     "fix ctl all lubrough/shearstress xy 1.0 0.1 1.0\nrun 1", "must be defined before fix shear"),
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 0.1 1.0\n"
     + DEFORM.replace("remap v", "remap x") + "run 1", "must use 'remap v'"),
    (TINY + "fix ctl all lubrough/shearstress xy 1.0 0.1 1.0\n"
     "fix shear all deform 1 xy erate 1.0 remap v units box\nrun 2", "fix deform must take its tilt"),
])
def test_bad_input(cmds, message):
    assert message in lammps_error(cmds)
