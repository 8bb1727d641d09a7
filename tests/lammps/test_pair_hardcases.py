"""Hard cases of pair_style lubrough through the lmp binary: dense and very dense sheared packings
at the printed stable time step, collapsed gaps, deep initial overlaps, a 1:3 size ratio, stiffness
from 1e3 to 1e9, the lubrication cut-off edge, and Lees-Edwards/periodic crossings.

Everything must stay finite (forces, torques, positions, velocities, stresses), no atom may be
lost (thermo_modify lost error), the true gap u (compute pair/local p6) must stay > 0, and forces
must stay bounded. Units: radius a = 1, fluid viscosity eta = 1, shear rate 1 (reduced units);
normal squeeze coefficient nu = (3/2) pi eta abar^2, contact threshold h_c = 2 eps abar.
"""

import math
import time

import numpy as np
import pytest

ETA = 1.0
NU = 1.5 * math.pi * ETA             # squeeze coefficient for abar = 1
GAP_FLOOR = 1.0e-12                  # u >= GAP_FLOOR * h_c
STOKES_DRAG = 6.0 * math.pi * ETA    # for fix viscous, unit sphere

HEADER = """
units           lj
atom_style      sphere
atom_modify     map array
comm_modify     vel yes
newton          on
"""

CONTACT_ONLY = "pair_style lubrough 1.0 normal no tangential no rolling no twisting no friction no"

# per-sphere quantities written at the end of a run, and the pair states (single())
FINAL_DUMPS = """
write_dump      all custom final.dump id type radius x y z vx vy vz fx fy fz omegax omegay omegaz tqx tqy tqz ix iy iz modify format float %.17g
write_dump      all local pairs.dump c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] c_pd modify format float %.17g
"""

# thermo reductions shared by the scenes: largest |f|, |torque|, |omega|, |v|
REDUCTIONS = """
compute         rot all property/atom tqx tqy tqz omegax omegay omegaz
variable        fabs atom sqrt(fx*fx+fy*fy+fz*fz)
variable        tabs atom sqrt(c_rot[1]^2+c_rot[2]^2+c_rot[3]^2)
variable        wabs atom sqrt(c_rot[4]^2+c_rot[5]^2+c_rot[6]^2)
variable        vabs atom sqrt(vx*vx+vy*vy+vz*vz)
compute         mx all reduce max v_fabs v_tabs v_wabs v_vabs
compute         W all pair lubrough
compute         pl all pair/local p1 p2 p3 p4 p5 p6
compute         pd all pair/local dist
"""

THERMO_COLS = ("step atoms c_W[37] c_W[38] c_W[41] c_W[42] c_mx[1] c_mx[2] c_mx[3] c_mx[4] "
               "pxx pyy pzz pxy")


def loaded_pair_script(kn, F):
    """Two spheres 0.05 a apart; the second (the only one integrated) is pushed onto the first by
    a constant force F against a Stokes drag. The script stops after its set-up run if probe == 1."""
    return HEADER + f"""
region          box block -10 10 -10 10 -10 10
create_box      1 box
create_atoms    1 single 0 0 0
create_atoms    1 single 2.05 0 0
set             group all diameter 2.0
set             group all density 1.0
group           mobile id 2
pair_style      lubrough 1.0
pair_coeff      1 1 kn {kn!r} eps 1e-3 mu 0.5
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
fix             integrate mobile nve/sphere
fix             drag mobile viscous {STOKES_DRAG!r}
fix             load mobile addforce {-F!r} 0 0
{REDUCTIONS}
thermo_style    custom {THERMO_COLS}
thermo_modify   norm no lost error
timestep        ${{dt}}
run             0
if              "${{probe}} == 1" then quit
"""


def sphere_mass_for_stokes(st, gdot=1.0, a=1.0):
    """m = 6 pi eta a St / gdot, and the density that gives it to a sphere of radius a."""
    m = 6.0 * math.pi * ETA * a * st / gdot
    return m, m / (4.0 / 3.0 * math.pi * a ** 3)


def check_final_state(tools, res, fmax=None, wmax=None, natoms=None):
    """All per-sphere fields finite (and bounded), every pair state finite with u > 0."""
    runs = tools.thermo_finite(res)
    atoms = np.concatenate([r["Atoms"] for r in runs if "Atoms" in r])
    if natoms is not None:
        assert np.all(atoms == natoms), f"atom count changed: {np.unique(atoms)}"
    d = res.dump("final.dump")
    for c in ["x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "omegax", "omegay", "omegaz",
              "tqx", "tqy", "tqz"]:
        tools.assert_all_finite(f"final {c}", d[c])
    f = np.sqrt(d["fx"] ** 2 + d["fy"] ** 2 + d["fz"] ** 2)
    w = np.sqrt(d["omegax"] ** 2 + d["omegay"] ** 2 + d["omegaz"] ** 2)
    if fmax is not None:
        assert f.max() < fmax, f"largest |f| = {f.max():.6g} >= bound {fmax:.6g}"
        for r in runs:
            if "c_mx[1]" in r:
                assert r["c_mx[1]"].max() < fmax, f"|f| during the run {r['c_mx[1]'].max():.6g}"
    if wmax is not None:
        assert w.max() < wmax, f"largest |omega| = {w.max():.6g} >= bound {wmax:.6g}"
        for r in runs:
            if "c_mx[3]" in r:
                assert r["c_mx[3]"].max() < wmax, f"|omega| during the run {r['c_mx[3]'].max():.6g}"
    pairs = res.dump("pairs.dump")
    for k in range(1, 7):
        tools.assert_all_finite(f"pair/local p{k}", pairs[f"c_pl[{k}]"])
    u = pairs["c_pl[6]"]
    return runs, d, pairs, u


def probe_then_run(run_lammps, script, name, factor, nprocs=1):
    """Run ``script`` with probe = 1 (it must print the stable step in a `run 0` and quit), then
    again with dt = factor x the printed stable step. Returns (dt_stable, dt, result)."""
    probe = run_lammps(script, name=name + "_probe", nprocs=nprocs,
                       variables={"probe": 1, "dt": 1e-9})
    steps = probe.stable_steps()
    assert steps, f"pair lubrough printed no stable time step\n{probe.tail()}"
    dts = steps[-1]
    assert dts > 0.0 and math.isfinite(dts)
    dt = factor * dts
    res = run_lammps(script, name=name, nprocs=nprocs, variables={"probe": 0, "dt": repr(dt)})
    return dts, dt, res


# =============================================================================================
# dense packings, made by compressing a random gas with the contact-only pair

def packing_script(n, phi, seed, rho, kn, nsqueeze, nrelax, mu=0.5):
    m = rho * 4.0 / 3.0 * math.pi
    dt = 0.5 * 0.4 * math.sqrt(m / kn)          # well inside the contact-only stable step
    return HEADER + f"""
variable        L0 equal ({n}*4.0/3.0*PI/0.08)^(1.0/3.0)
variable        L  equal ({n}*4.0/3.0*PI/{phi})^(1.0/3.0)
region          box prism 0 ${{L0}} 0 ${{L0}} 0 ${{L0}} 0 0 0
create_box      1 box
create_atoms    1 random {n} {seed} NULL overlap 2.2 maxtry 1000
set             group all diameter 2.0
set             group all density {rho!r}
velocity        all set 0.0 0.0 0.0
{CONTACT_ONLY}
pair_coeff      1 1 kn {kn!r} eps 1e-3
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
timestep        {dt!r}
fix             integrate all nve/sphere
fix             damp all viscous {STOKES_DRAG!r}
fix             squeeze all deform 1 x final 0 ${{L}} y final 0 ${{L}} z final 0 ${{L}} remap x units box
compute         W all pair lubrough
thermo_style    custom step atoms press c_W[37] c_W[38] vol
thermo_modify   norm no lost error
thermo          1000
run             {nsqueeze}
unfix           squeeze
run             {nrelax}
write_data      packing.data nocoeff
# the full model on this packing, for its printed stable step (a first `run 0`)
pair_style      lubrough 1.0
pair_coeff      1 1 kn {kn!r} eps 1e-3 mu {mu}
run             0
"""


def make_packing(tools, workdir, n, phi, seed, rho, kn, nsqueeze=4000, nrelax=1000):
    res = tools.run_script(packing_script(n, phi, seed, rho, kn, nsqueeze, nrelax), workdir,
                           name="packing", timeout=300)
    tools.thermo_finite(res)
    runs = res.thermo()
    vol = runs[-1]["Volume"][-1]
    phi_got = n * 4.0 / 3.0 * math.pi / vol
    assert abs(phi_got - phi) < 1e-6 * phi, f"packing reached phi = {phi_got}, wanted {phi}"
    steps = res.stable_steps()
    assert steps, res.tail()
    return workdir / "packing.data", steps[-1]


def shear_script(data, kn, dt, strain, mu=0.5, nrelax=200, thermo_every=500, extra=""):
    nsteps = int(round(strain / dt))
    return HEADER + f"""
read_data       {data}
{CONTACT_ONLY}
pair_coeff      1 1 kn {kn!r} eps 1e-3
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
timestep        {dt!r}
fix             integrate all nve/sphere
fix             damp all viscous {STOKES_DRAG!r}
{REDUCTIONS}
thermo_style    custom {THERMO_COLS}
thermo_modify   norm no lost error
thermo          {thermo_every}
run             {nrelax}
unfix           damp
# the full model (defaults: normal, contact, friction, tangential, rolling and twisting on); the
# repeated pair_style resets the pair states; fix deform comes after the pair style
pair_style      lubrough 1.0
pair_coeff      1 1 kn {kn!r} eps 1e-3 mu {mu}
velocity        all ramp vx 0.0 $(ly) y 0.0 $(ly) sum no units box
fix             shear all deform 1 xy erate 1.0 remap v flip yes units box
{extra}
run             {nsteps}
{FINAL_DUMPS}
"""


@pytest.fixture(scope="module")
def dense_packing(lmp_tools, tmp_path_factory):
    """1000 unit spheres at phi = 0.55, St = 1e-3 (m = 6 pi eta a 1e-3 / gdot), k_n = 1e4."""
    m, rho = sphere_mass_for_stokes(1e-3)
    data, dts = make_packing(lmp_tools, tmp_path_factory.mktemp("dense"), 1000, 0.55, 4928, rho,
                             1.0e4)
    return data, dts, m


def test_dense_shear_phi055_stokes_1em3_at_stable_step(dense_packing, lmp_tools, run_lammps, capsys):
    """Case 1: homogeneous shear at phi = 0.55, 1000 spheres, St = 1e-3, rolling and twisting
    lubrication on (defaults), k_n = 1e4, eps = 1e-3, mu = 0.5, dt = the printed stable step,
    2 strain units: all finite, no lost atoms, finite stress, u > 0. (The reference implementation
    blows up here through its explicit rolling/twisting torques.)"""
    data, dts, m = dense_packing
    # the printed step of the full model, with the mass of the St = 1e-3 spheres
    assert dts == pytest.approx(0.4 * math.sqrt(m / (3.5 * 0.5 * 1e4 + 2.5 * 0.5 * 1e4)), rel=1e-5)
    t0 = time.monotonic()
    res = run_lammps(shear_script(data, 1.0e4, dts, 2.0), name="shear", timeout=400)
    wall = time.monotonic() - t0
    assert res.stable_steps()[-1] == pytest.approx(dts, rel=1e-12)
    # the warning follows the estimate from the springs engaged (here below the bound: this
    # dense packing of soft contacts has many sticking contacts per sphere), not the bound
    warned = bool([w for w in res.warnings() if "exceeds the estimated stable step" in w])
    assert warned == (dts > res.engaged_steps()[-1] * (1.0 + 1e-6))
    runs, d, pairs, u = check_final_state(lmp_tools, res, fmax=1.0e4, wmax=100.0, natoms=1000)
    shear = runs[-1]
    for c in ["Pxx", "Pyy", "Pzz", "Pxy"]:
        assert np.all(np.isfinite(shear[c]))
    # a dense suspension under shear: pairs in range, contacts, compressive normal stress
    assert shear["c_W[37]"][-1] > 5000 and shear["c_W[38]"][-1] > 100
    assert np.mean(shear["Pyy"][len(shear["Pyy"]) // 2:]) > 0.0
    assert np.all(u > 0.0), f"{np.sum(u <= 0)} pairs with u <= 0"
    umin, ncol, nfloor = res.gap_reports()[-1]
    assert umin >= GAP_FLOOR * (1.0 - 1e-9)
    with capsys.disabled():
        print(f"\n[lubrough case 1] phi = 0.55, N = 1000, St = 1e-3, k_n = 1e4, dt = {dts:.6g}, "
              f"{int(round(2.0 / dts))} steps: {wall:.1f} s wall; smallest u/h_c = {umin:.3g}, "
              f"{ncol} collapsed pair-steps, {nfloor} at the floor; sigma_yy (kinetic incl.) "
              f"mean {np.mean(shear['Pyy'][len(shear['Pyy']) // 2:]):.4g}")


@pytest.mark.parametrize("factor", [0.95, 1.05], ids=["dt_0.95x", "dt_1.05x"])
def test_dense_shear_at_and_above_stable_step(dense_packing, lmp_tools, run_lammps, factor):
    """Case 6: the dense sheared box (phi = 0.55) at dt = 0.95 and 1.05 x the stable step
    estimated from the springs engaged (set by fix lubrough/timestep at the start of the shear)
    stays stable for 0.3 strain; the time-step warning appears above the estimate only."""
    data, dts, _ = dense_packing
    fixdt = f"fix dts all lubrough/timestep {factor}\nrun 0 post no\nunfix dts"
    res = run_lammps(shear_script(data, 1.0e4, dts, 0.3, nrelax=50, thermo_every=100,
                                  extra=fixdt), name=f"shear{factor}", timeout=300)
    check_final_state(lmp_tools, res, fmax=1.0e4, wmax=100.0, natoms=1000)
    assert "Fix lubrough/timestep: time step" in res.log
    # the main run: its estimate is printed at the time step the fix set
    eng = res.engaged_steps()
    assert len(eng) >= 3 and all(e > 0.0 for e in eng)
    warned = [w for w in res.warnings() if "exceeds the estimated stable step" in w]
    if factor > 1.0:
        assert warned, "no warning for dt = 1.05 x the estimated stable step"
    else:
        assert not warned, f"warning at dt = 0.95 x the estimated stable step: {warned}"


def test_time_step_warning_repeats_after_timestep_change(run_lammps):
    """A `run 0` at a too large time step (5: warning), then 0.9 x the estimated stable step
    (set by fix lubrough/timestep, bound 0: its estimate without the cap; no warning), then 1.5 x
    it: the last run must warn again; a
    warning given once for an earlier time step must not silence it for a later, different one."""
    script = HEADER + """
region          box block -8 8 -8 8 -8 8
create_box      1 box
create_atoms    1 single 0 0 0
create_atoms    1 single 2.5 0 0
set             group all diameter 2.0
set             group all density 1.0
pair_style      lubrough 1.0
pair_coeff      1 1 kn 1e4 eps 1e-3 mu 0.5
fix             integrate all nve/sphere
timestep        5.0
run             0
print           "MARK-A"
fix             dts all lubrough/timestep 0.9 bound 0
run             0 post no
unfix           dts
run             10
print           "MARK-B"
fix             dts all lubrough/timestep 1.5 bound 0
run             0 post no
unfix           dts
run             10
print           "MARK-C"
"""
    res = run_lammps(script, name="dtwarn")
    log = res.log
    a, b, c = (log.index(f"\nMARK-{k}") for k in "ABC")
    w = "exceeds the estimated stable step"
    assert w in log[:a], "no warning for the time step 5"
    assert w not in log[a:b], "warning for dt = 0.9 x the stable step"
    assert w in log[b:c], ("no warning for dt = 1.5 x the stable step after an earlier warning "
                           "(the warning is given only once per pair instance)")


# =============================================================================================
# case 2: a pair loaded far beyond the asperity capacity

def test_gap_collapse_beyond_asperity_capacity(run_lammps, lmp_tools):
    """One sphere not integrated, the other pushed onto it by F = 100 k_eps h_c (k_eps = k_n):
    the asperities carry at most k_eps h_c, so the gap collapses; it must stay >= 1e-12 h_c, the
    log must report collapsed gaps and floor hits, forces stay finite and balance F."""
    kn, hc = 1.0e4, 2.0e-3
    F = 100.0 * kn * hc
    script = loaded_pair_script(kn, F) + f"""
thermo          20
run             1000
{FINAL_DUMPS}
"""
    dts, dt, res = probe_then_run(run_lammps, script, "collapse", 0.8)
    runs, d, pairs, u = check_final_state(lmp_tools, res, fmax=10.0 * F, natoms=2)
    run = runs[-1]
    assert run["c_W[41]"][-1] == 1 and run["c_W[42]"][-1] == 1, "final state: not collapsed/floored"
    umin, ncol, nfloor = res.gap_reports()[-1]
    assert ncol > 0 and nfloor > 0, f"the log reports {ncol} collapsed and {nfloor} floored pair-steps"
    assert GAP_FLOOR * (1.0 - 1e-9) <= umin < 0.01, f"smallest u/h_c = {umin}"
    assert len(u) == 1 and u[0] >= GAP_FLOOR * hc * (1.0 - 1e-9), f"u = {u}"
    # lubrication carries the excess load: p1 + p2 = F at rest, p2 = the asperity capacity
    assert pairs["c_pl[2]"][0] == pytest.approx(kn * hc, rel=1e-6)
    assert pairs["c_pl[1]"][0] + pairs["c_pl[2]"][0] == pytest.approx(F, rel=0.05)


# =============================================================================================
# case 3: zero and near-zero gaps, overlaps deeper than the roughness

def test_zero_gaps_and_deep_overlaps_separate(run_lammps, lmp_tools):
    """Five independent pairs: zero gap, 1e-9 gap approaching, overlap 0.1 a, overlap 0.5 a and a
    gap of h_c/2 (inside the roughness). No NaN; every pair ends with u_n > 0.5 h_c (the spheres
    separate to the asperity contact or beyond), u > 0 throughout."""
    kn, hc = 1.0e4, 2.0e-3
    offsets = [2.0, 2.0 + 1e-9, 1.9, 1.5, 2.0 + 0.5 * hc]
    atoms = []
    for k, dx in enumerate(offsets):
        x0 = -16.0 + 8.0 * k
        atoms.append(f"create_atoms    1 single {x0!r} 0 0")
        atoms.append(f"create_atoms    1 single {x0 + dx!r} 0 0")
    gaps = " ".join(f"v_un{k}" for k in range(len(offsets)))
    gapvars = "\n".join(f"variable        un{k} equal x[{2 * k + 2}]-x[{2 * k + 1}]-2"
                        for k in range(len(offsets)))
    script = HEADER + f"""
region          box block -20 20 -10 10 -10 10
create_box      1 box
{chr(10).join(atoms)}
set             group all diameter 2.0
set             group all density 1.0
group           approach id 3
velocity        approach set 0.5 0 0
pair_style      lubrough 1.0
pair_coeff      1 1 kn {kn!r} eps 1e-3 mu 0.5
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
fix             integrate all nve/sphere
fix             drag all viscous {STOKES_DRAG!r}
{REDUCTIONS}
{gapvars}
thermo_style    custom {THERMO_COLS} {gaps}
thermo_modify   norm no lost error
timestep        ${{dt}}
run             0
if              "${{probe}} == 1" then quit
thermo          10
run             1500
{FINAL_DUMPS}
"""
    dts, dt, res = probe_then_run(run_lammps, script, "overlaps", 0.8)
    # the largest force is the first repulsion of the 0.5 a overlap, k_n (u - u_n) < k_n 0.5 a (+ h_c)
    runs, d, pairs, u = check_final_state(lmp_tools, res, fmax=kn * (0.5 + 2 * hc), natoms=10)
    assert np.all(u > 0.0)
    umin, ncol, nfloor = res.gap_reports()[-1]
    assert umin > 0.0
    run = runs[-1]
    for k, dx in enumerate(offsets):
        un = run[f"v_un{k}"]
        assert np.all(np.isfinite(un))
        assert un[-1] > 0.5 * hc, f"pair {k} (initial u_n = {dx - 2.0:.3g}) ends at u_n = {un[-1]:.6g}"


# =============================================================================================
# case 4: phi = 0.995 phi_m under shear

def test_very_dense_shear_phi0577(lmp_tools, tmp_path_factory, run_lammps):
    """phi = 0.995 phi_m (phi_m ~ 0.58 for mu = 0.5: phi = 0.577), 400 spheres, St = 1e-3,
    k_n = 1e4, dt = the printed stable step, 0.2 strain: stable, finite, u > 0."""
    m, rho = sphere_mass_for_stokes(1e-3)
    data, dts = make_packing(lmp_tools, tmp_path_factory.mktemp("vdense"), 400, 0.577, 771, rho,
                             1.0e4, nsqueeze=6000, nrelax=2000)
    res = run_lammps(shear_script(data, 1.0e4, dts, 0.2, nrelax=200, thermo_every=100),
                     name="vdense", timeout=300)
    runs, d, pairs, u = check_final_state(lmp_tools, res, fmax=1.0e4, wmax=100.0, natoms=400)
    assert runs[-1]["c_W[38]"][-1] > 100, "the packing should be full of contacts"
    assert np.all(u > 0.0)


# =============================================================================================
# case 5: radius ratio 1:3

@pytest.mark.parametrize("radius", ["mean", "exact"])
def test_small_big_pair_head_on_then_sliding(run_lammps, lmp_tools, radius):
    """A unit sphere pushed head-on onto a sphere of radius 3 (both free, Stokes drag) reaches
    asperity contact, then slides under a tangential force twice the friction limit: finite
    forces and torques, u > 0, the small sphere moves along the big one's surface."""
    kn, eps = 1.0e4, 1.0e-3
    hc = eps * 1.0 + eps * 3.0
    Fn = 0.25 * kn * hc          # within the asperity capacity
    Ft = 2.0 * 0.5 * Fn          # twice mu Fn
    script = HEADER + f"""
region          box block -15 15 -15 15 -15 15
create_box      2 box
create_atoms    2 single 0 0 0
create_atoms    1 single 4.3 0 0
set             type 1 diameter 2.0
set             type 2 diameter 6.0
set             group all density 1.0
group           small type 1
pair_style      lubrough 1.0 radius {radius}
pair_coeff      * * kn {kn!r} eps {eps!r} mu 0.5
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
fix             integrate all nve/sphere
fix             drag all viscous {STOKES_DRAG!r}
fix             push small addforce {-Fn!r} 0 0
velocity        small set -1.0 0 0
{REDUCTIONS}
variable        un equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2+(z[2]-z[1])^2)-4
variable        dy equal y[2]-y[1]
thermo_style    custom {THERMO_COLS} v_un v_dy
thermo_modify   norm no lost error
timestep        ${{dt}}
run             0
if              "${{probe}} == 1" then quit
thermo          100
run             4000
fix             slide small addforce 0 {Ft!r} 0
run             3000
{FINAL_DUMPS}
"""
    dts, dt, res = probe_then_run(run_lammps, script, f"bigsmall_{radius}", 0.8)
    runs, d, pairs, u = check_final_state(lmp_tools, res, fmax=100.0 * Fn, wmax=100.0, natoms=2)
    approach, slide = runs[-2], runs[-1]
    assert approach["c_W[38]"][-1] == 1, f"no asperity contact after the approach: u_n = {approach['v_un'][-1]}"
    assert np.all(slide["c_W[37]"] == 1), "the pair left the range while sliding"
    assert slide["v_dy"][-1] > 0.1, f"the small sphere did not slide: dy = {slide['v_dy'][-1]}"
    assert len(u) == 1 and u[0] > 0.0
    tq = np.sqrt(d["tqx"] ** 2 + d["tqy"] ** 2 + d["tqz"] ** 2)
    assert np.all(tq < 100.0 * Fn * 3.0)
    umin, _, _ = res.gap_reports()[-1]
    assert umin > 0.0


def test_bidisperse_1to3_box_sheared(run_lammps, lmp_tools, tmp_path):
    """50/50 (by number) radii 1 and 3, phi = 0.3, St = 1e-3 for the small spheres, sheared for
    0.2 strain at 0.8 x the printed stable step: finite; every pair whose undeformed gap is within
    the lubrication range (u_n < 2 abar, abar the pair's mean radius), small-small, small-big and
    big-big, is computed by the pair (neighbor cut-off across sizes)."""
    n_each = 50
    m, rho = sphere_mass_for_stokes(1e-3)
    vol = n_each * 4.0 / 3.0 * math.pi * (1.0 + 27.0)
    L = (vol / 0.3) ** (1.0 / 3.0)
    script = HEADER + f"""
region          box prism 0 {L!r} 0 {L!r} 0 {L!r} 0 0 0
create_box      2 box
create_atoms    2 random {n_each} 1311 NULL overlap 6.1 maxtry 5000
create_atoms    1 random {n_each} 1312 NULL overlap 4.1 maxtry 5000
set             type 1 diameter 2.0
set             type 2 diameter 6.0
set             group all density {rho!r}
pair_style      lubrough 1.0
pair_coeff      * * kn 1e4 eps 1e-3 mu 0.5
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
fix             integrate all nve/sphere
{REDUCTIONS}
thermo_style    custom {THERMO_COLS} lx ly lz xy xz yz
thermo_modify   norm no lost error format float %.17g
timestep        ${{dt}}
run             0
if              "${{probe}} == 1" then quit
velocity        all ramp vx 0.0 $(ly) y 0.0 $(ly) sum no units box
fix             shear all deform 1 xy erate 1.0 remap v flip yes units box
thermo          100
run             $(round(0.2/dt))
# fix deform tilts the box after the last force computation: a `run 0` recomputes the pairs with
# the box of the dump
run             0
{FINAL_DUMPS}
"""
    dts, dt, res = probe_then_run(run_lammps, script, "bidisperse", 0.8)
    runs, d, pairs, u = check_final_state(lmp_tools, res, fmax=1.0e4, wmax=100.0, natoms=2 * n_each)
    assert np.all(u > 0.0)
    last = runs[-1]
    lx, ly, lz, xy, xz, yz = (last[c][-1] for c in ["Lx", "Ly", "Lz", "Xy", "Xz", "Yz"])
    # all pairs with u_n < 2 abar by minimum image in the tilted box
    x = np.stack([d["x"], d["y"], d["z"]], axis=1)
    r = d["radius"]
    h = np.array([[lx, xy, xz], [0.0, ly, yz], [0.0, 0.0, lz]])
    hinv = np.linalg.inv(h)
    expect = {"11": 0, "12": 0, "22": 0}
    for i in range(len(r)):
        dx = x[i] - x[i + 1:]
        s = dx @ hinv.T
        s -= np.round(s)
        dx = s @ h.T
        dist = np.sqrt(np.sum(dx * dx, axis=1))
        un = dist - r[i] - r[i + 1:]
        abar = 0.5 * (r[i] + r[i + 1:])
        inr = un < 2.0 * abar
        for j in np.nonzero(inr)[0]:
            key = "".join(sorted(f"{int(round(r[i]))}{int(round(r[i + 1 + j]))}".replace("3", "2")))
            expect[key] += 1
    ntotal = sum(expect.values())
    assert expect["12"] > 0 and expect["22"] > 0 and expect["11"] > 0, expect
    assert last["c_W[37]"][-1] == ntotal, (f"pair lubrough computed {last['c_W[37]'][-1]} pairs in "
                                          f"range, geometry says {ntotal} ({expect})")
    assert len(u) == ntotal, f"compute pair/local lists {len(u)} pairs, geometry says {ntotal}"


# =============================================================================================
# case 7: stiffness from 1e3 to 1e9

@pytest.mark.parametrize("kn", [1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9], ids=lambda k: f"kn{k:.0e}")
def test_stiffness_range_two_sphere_approach(run_lammps, lmp_tools, kn):
    """Two spheres, one not integrated, the other pushed on it by F = 200 (Stokes drag) from a gap
    of 0.05 a, dt = 0.8 x the printed stable step, for 0.3 time units (at least 2000 steps):
    finite, u > 0, asperity contact reached (below the asperity capacity for k_n >= 1e5, a
    collapsed gap held by lubrication for smaller k_n)."""
    hc, F = 2.0e-3, 200.0
    script = loaded_pair_script(kn, F) + f"""
variable        n equal (round(0.3/dt)>2000)*round(0.3/dt)+(round(0.3/dt)<=2000)*2000
thermo          $(floor(v_n/20))
run             ${{n}}
{FINAL_DUMPS}
"""
    dts, dt, res = probe_then_run(run_lammps, script, f"kn{kn:.0e}", 0.8)
    assert dts == pytest.approx(0.4 * math.sqrt(4.0 / 3.0 * math.pi / (3.0 * kn)), rel=1e-5)
    runs, d, pairs, u = check_final_state(lmp_tools, res, fmax=50.0 * F, natoms=2)
    run = runs[-1]
    assert run["c_W[38]"][-1] == 1, "not in asperity contact at the end"
    assert len(u) == 1 and u[0] > 0.0
    umin, ncol, nfloor = res.gap_reports()[-1]
    assert GAP_FLOOR * (1.0 - 1e-9) <= umin < 1.0, f"smallest u/h_c = {umin} (contact: < 1)"
    # at rest the pair carries the load
    assert pairs["c_pl[1]"][0] + pairs["c_pl[2]"][0] == pytest.approx(F, rel=0.05)
    if kn * hc > 2.0 * F:
        assert ncol == 0 and u[0] > 0.01 * hc, "collapsed although the asperities carry the load"


# =============================================================================================
# case 8: a pair oscillating across the cut-off edge

def test_pair_oscillating_across_cutoff_edge(run_lammps, lmp_tools):
    """Sphere 2 moved by fix move relative to the fixed sphere 1: first a linear sweep of u_n from
    0.6 to 2.4 at speed V (the law F = nu V/u inside, no force beyond u_n = c_lub abar = 2), then a
    wiggle of amplitude 0.25 about u_n = 2 (the pair enters and leaves the range every period).
    Forces finite, zero beyond the edge, never (beyond a transient overshoot) above
    nu |du_n/dt| / u_n. The model cuts lubrication off sharply at u_n = c_lub abar (model.md §2),
    so |F| just inside the edge is nu |du_n/dt| / (2 abar): half of |F| at half the range
    (u_n = abar) at the same speed, a fifth of |F| at u_n = 0.4 abar, not "much smaller" than
    at half the range; the test asserts exactly that jump and no spike on entering or leaving."""
    V, A, T = 1.0, 0.25, 0.5
    script = HEADER + f"""
region          box block -10 10 -10 10 -10 10
create_box      1 box
create_atoms    1 single 0 0 0
create_atoms    1 single 2.6 0 0
set             group all diameter 2.0
set             group all density 1.0
group           mobile id 2
pair_style      lubrough 1.0
pair_coeff      1 1 kn 1e4 eps 1e-3 mu 0.5
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
{REDUCTIONS}
variable        un equal x[2]-x[1]-2
variable        vx2 equal vx[2]
variable        fx2 equal fx[2]
thermo_style    custom step v_un v_vx2 v_fx2 c_W[37] c_mx[1]
thermo_modify   norm no lost error format float %.17g
timestep        1e-3
fix             sweep mobile move linear {V!r} 0 0 units box
thermo          1
run             1800
unfix           sweep
# back to u_n = 2 exactly, then wiggle about it
set             atom 2 x 4.0
velocity        mobile set 0 0 0
run             0
fix             wiggle mobile move wiggle {A!r} 0 0 {T!r} units box
run             2000
{FINAL_DUMPS}
"""
    res = run_lammps(script, name="edge")
    runs = lmp_tools.thermo_finite(res)
    sweep, wig = runs[0], runs[-1]
    un, f, npair = sweep["v_un"], np.abs(sweep["v_fx2"]), sweep["c_W[37]"]
    # the state is that of the step's start: force at step k from the positions at step k
    inside = (un < 2.0 - 1e-9) & (un > 0.65)
    assert np.all(npair[un >= 2.0 + 1e-9] == 0) and np.all(f[un >= 2.0 + 1e-9] == 0.0)
    law = NU * V / un[inside]
    np.testing.assert_allclose(f[inside], law, rtol=0.02, err_msg="F != nu V / u_n in range")
    f_edge = f[inside][np.argmax(un[inside])]        # last step inside the range
    f_half = f[np.argmin(np.abs(un - 1.0))]          # u_n = abar, half the range
    f_near = f[np.argmin(np.abs(un - 0.7))]
    assert f_edge == pytest.approx(NU * V / 2.0, rel=0.02), "jump at the edge != nu V / (2 abar)"
    assert f_edge < 0.55 * f_half and f_edge < 0.4 * f_near
    print(f"edge: |F(u_n -> 2)| = {f_edge:.4g}, |F(u_n = 1)| = {f_half:.4g}, "
          f"|F(u_n = 0.7)| = {f_near:.4g} at V = {V}")
    # the wiggle: bounded by the instantaneous law, zero outside, finite
    un, v, f, npair = wig["v_un"], wig["v_vx2"], np.abs(wig["v_fx2"]), wig["c_W[37]"]
    assert np.all(np.isfinite(f))
    assert npair.max() == 1 and npair.min() == 0, "the pair did not cross the edge"
    crossings = int(np.sum(np.abs(np.diff(npair)) > 0))
    assert crossings >= 6, f"only {crossings} crossings of the edge"
    assert np.all(f[un >= 2.0 + 1e-9] == 0.0), "force beyond the cut-off"
    vmax = 2.0 * math.pi * A / T
    assert f.max() <= 1.15 * NU * vmax / (2.0 - A), f"force spike at the edge: {f.max()}"
    # the element lags the imposed motion by a few steps and rings after re-entry (the first
    # step of a new pair carries no force; theta = 0.55 with a relaxation time nu/(k_n u) < dt
    # overshoots by ~8 % and decays by (1-theta)/theta per step): bound by the largest speed of
    # the last 4 steps with 15 % allowed
    vwin = np.array([np.abs(v[max(0, k - 4):k + 1]).max() for k in range(len(v))])
    inside = (un < 2.0 - 1e-9)
    np.testing.assert_array_less(f[inside], 1.15 * NU * vwin[inside] / un[inside] + 1e-12)


# =============================================================================================
# case 9: periodic and Lees-Edwards crossings

LE_N, LE_PHI, LE_GDOT = 200, 0.2, 1.0
LE_L = (LE_N * 4.0 / 3.0 * math.pi / LE_PHI) ** (1.0 / 3.0)


def le_script(nprocs):
    """phi = 0.2, 200 heavy spheres (density 30) with Gaussian random velocities (4 per
    component) on top of the affine shear, 5 strain units (box flips every unit strain)."""
    g = LE_GDOT
    return HEADER + f"""
processors      {'1 2 1' if nprocs == 2 else '* * *'}
region          box prism 0 {LE_L!r} 0 {LE_L!r} 0 {LE_L!r} 0 0 0
create_box      1 box
create_atoms    1 random {LE_N} 9191 NULL overlap 2.05 maxtry 1000
set             group all diameter 2.0
set             group all density 30.0
pair_style      lubrough 1.0
pair_coeff      1 1 kn 1e4 eps 1e-3 mu 0.5
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
fix             integrate all nve/sphere
velocity        all create $(4.0*4.0*30.0*4.0/3.0*PI) 5511 dist gaussian mom yes units box
velocity        all ramp vx 0.0 $({g!r}*ly) y 0.0 $(ly) sum yes units box
{REDUCTIONS}
thermo_style    custom {THERMO_COLS} xy
thermo_modify   norm no lost error
timestep        ${{dt}}
run             0
if              "${{probe}} == 1" then quit
fix             shear all deform 1 xy erate {g!r} remap v flip yes units box
print           "flip strain 0.5 at step ~$(0.5/{g!r}/dt)"
dump            img all custom 2 images.dump id y vx ix iy iz
dump_modify     img sort id format float %.17g
thermo          20
run             $(round({5.0 / g!r}/dt))
undump          img
{FINAL_DUMPS}
"""


@pytest.fixture(scope="module", params=[1, 2], ids=["1rank", "2ranks_LE_between_ranks"])
def le_run(request, lmp_tools, tmp_path_factory):
    nprocs = request.param
    wd = tmp_path_factory.mktemp(f"le{nprocs}")

    def runner(script, name, **kw):
        return lmp_tools.run_script(script, wd, name=name, **kw)

    dts, dt, res = probe_then_run(runner, le_script(nprocs), f"le{nprocs}", 0.8, nprocs=nprocs)
    return nprocs, res


def _image_frames(res):
    frames = res.dump_frames("images.dump")
    get = lambda c: np.array([fr[c] for fr in frames])
    return get("ix"), get("iy"), get("y"), get("vx")


def test_periodic_and_lees_edwards_crossings_stable(le_run, lmp_tools):
    """Case 9: a sheared, dilute-ish box (phi = 0.2, 200 spheres with random velocities, 5 strain
    units with box flips) in which many spheres cross the x and the y (Lees-Edwards) boundaries
    (image flags change); with 2 ranks the Lees-Edwards boundary lies between the ranks
    (processors 1 2 1). No lost atoms, finite and bounded fields, u > 0."""
    nprocs, res = le_run
    runs, d, pairs, u = check_final_state(lmp_tools, res, fmax=1.0e5, wmax=1.0e3, natoms=LE_N)
    assert np.all(u > 0.0)
    assert np.any(np.diff(runs[-1]["Xy"]) < 0), "no box flip happened"
    ix, iy, y, vx = _image_frames(res)
    ny = int(np.any(np.diff(iy, axis=0) != 0, axis=0).sum())
    nx = int(np.any(np.diff(ix, axis=0) != 0, axis=0).sum())
    assert ny >= 0.2 * LE_N, f"only {ny} spheres crossed the Lees-Edwards (y) boundary"
    assert nx >= 0.5 * LE_N, f"only {nx} spheres crossed the x boundary"
    umin, _, _ = res.gap_reports()[-1]
    assert umin >= GAP_FLOOR * (1.0 - 1e-9)


def test_periodic_and_lees_edwards_crossings_velocity_jump(le_run):
    """In the same runs: the peculiar velocity v_x - gdot y is continuous across every y
    crossing seen between two dumps 2 steps apart (remap v shifts v_x by -gdot L_y per +1 in
    the y image flag). Without the shift it changes by +gdot L_y (= 16) per +1 in iy; a crossing
    counts as missing the shift when its change is closer to that than to 0 (collisions change
    it by up to ~8 between dumps). Fails while LAMMPS wraps atoms at a box-flip step without
    the velocity shift (see test_lees_edwards_velocity_jump_at_flip_step)."""
    nprocs, res = le_run
    ix, iy, y, vx = _image_frames(res)
    pec = vx - LE_GDOT * y
    diy = np.diff(iy, axis=0)
    dpec = np.diff(pec, axis=0)
    crossing = diy != 0
    assert crossing.sum() > 0
    r, jump = dpec[crossing], diy[crossing] * LE_GDOT * LE_L
    missing = np.abs(r - jump) < np.abs(r)
    steps = np.array([fr["timestep"] for fr in res.dump_frames("images.dump")])
    when = np.broadcast_to(steps[1:, None], diy.shape)[crossing][missing]
    assert not missing.any(), (
        f"{int(missing.sum())} of {int(crossing.sum())} y crossings changed the peculiar velocity "
        f"by {r[missing].tolist()} (gdot L = {LE_GDOT * LE_L:.4g}) in the dump intervals ending "
        f"at steps {when.tolist()}: the Lees-Edwards velocity shift is missing")


def test_lees_edwards_velocity_jump_at_flip_step(run_lammps, lmp_tools):
    """64 non-interacting spheres (pair lubrough, 4.6 apart in z) move down at v_y = -1 with the affine
    v_x = gdot y and cross the lower y boundary one per step, at steps 1..64, while the box
    flips at strain 0.5 (step ~50). Every sphere must get the Lees-Edwards shift
    v_x += gdot L_y when it is wrapped, also those wrapped on the flip step: at the end
    v_x - gdot y = gdot * 0.7 (the distance moved in y) for all."""
    L, dt, g, nsteps, nsph, dz = 40.0, 0.01, 1.0, 70, 64, 4.6
    lines = []
    for k in range(1, nsph + 1):
        # one sphere per z slab of 4.6: out of each other's range (u_n < 2) whatever x and y
        lines.append(f"create_atoms    1 single 20.0 {0.01 * k - 0.005!r} {dz * (k - 0.5)!r} units box")
    script = HEADER + f"""
region          box prism 0 {L!r} 0 {L!r} 0 {dz * nsph!r} 0 0 0
create_box      1 box
{chr(10).join(lines)}
set             group all diameter 2.0
set             group all density 1.0
variable        vx0 atom {g!r}*y
velocity        all set v_vx0 -1.0 0.0 units box
pair_style      lubrough 1.0
pair_coeff      1 1 kn 1e4 eps 1e-3 mu 0.5
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
fix             integrate all nve/sphere
fix             shear all deform 1 xy erate {g!r} remap v flip yes units box
{REDUCTIONS}
thermo_style    custom step atoms c_W[37] xy
thermo_modify   norm no lost error
thermo          1
timestep        {dt!r}
run             {nsteps}
{FINAL_DUMPS}
"""
    res = run_lammps(script, name="flipjump")
    runs = lmp_tools.thermo_finite(res)
    xy = runs[-1]["Xy"]
    flip = int(runs[-1]["Step"][np.argmax(np.diff(xy) < 0) + 1])
    assert np.any(np.diff(xy) < 0), "the box did not flip"
    assert np.all(runs[-1]["c_W[37]"] == 0), "the spheres should not interact"
    d = res.dump("final.dump")
    assert np.all(d["iy"] == -1), "every sphere should have crossed the lower y boundary once"
    pec = d["vx"] - g * d["y"]
    expect = g * 1.0 * dt * nsteps
    wrong = np.nonzero(np.abs(pec - expect) > 1e-6)[0]
    assert wrong.size == 0, (
        f"{wrong.size} spheres (ids {d['id'][wrong].astype(int).tolist()}) lost the Lees-Edwards "
        f"velocity shift gdot L = {g * L}: v_x - gdot y = {pec[wrong].tolist()} instead of "
        f"{expect:.3g}; the box flipped at step {flip}")
