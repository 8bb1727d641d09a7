"""Bad input to pair_style lubrough: every mistake must stop LAMMPS with a clear error at the
command that contains it (parsing errors at pair_style / pair_coeff, consistency errors at the
first run's init), and the instance must stay closable.

The Python module raises ``Exception('ERROR: ...')``; note that LAMMPS' ``core.py`` reads only the
first 99 characters of the message, so the asserted substrings are taken from its beginning.
"""

import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

# two spheres of two types, in a periodic box; everything pair lubrough needs except the pair
SETUP = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
region box block 0 10 0 10 0 10
create_box 2 box
create_atoms 1 single 2 2 2
create_atoms 2 single 4.5 2 2
set group all diameter 2.0
set group all density 1.0
"""

SETUP_TRICLINIC = SETUP.replace("region box block 0 10 0 10 0 10",
                                "region box prism 0 10 0 10 0 10 0 0 0")

SETUP_NO_VEL = SETUP.replace("comm_modify vel yes\n", "")

SETUP_ATOMIC = """
units lj
atom_style atomic
atom_modify map array
comm_modify vel yes
region box block 0 10 0 10 0 10
create_box 2 box
create_atoms 1 single 2 2 2
create_atoms 2 single 4.5 2 2
mass * 1.0
"""

PS = "pair_style lubrough 1.0"
PC = "pair_coeff * * kn 1e4"


def expect_error(factory, setup, before, failing, substrings):
    """``setup`` and the commands ``before`` succeed; ``failing`` raises an exception whose text
    starts with 'ERROR' and contains every one of ``substrings``; the instance then closes."""
    lmp = factory()
    lmp.commands_string(setup)
    for c in before:
        lmp.command(c)    # must not raise: the error belongs to `failing`
    with pytest.raises(Exception) as info:
        lmp.command(failing)
    msg = str(info.value)
    assert msg.startswith("ERROR"), f"{failing!r}: not a LAMMPS error: {msg!r}"
    for s in ([substrings] if isinstance(substrings, str) else substrings):
        assert s in msg, f"{failing!r}: expected {s!r} in the error message, got {msg!r}"
    lmp.close()
    return msg


# ---------------------------------------------------------------------------------------------
# parsing errors: raised by the pair_style / pair_coeff command itself

PAIR_STYLE_ERRORS = [
    # wrong argument counts
    ("no_eta", "pair_style lubrough", "Illegal pair_style lubrough command: missing argument"),
    ("cutoff_without_value", "pair_style lubrough 1.0 cutoff",
     "Illegal pair_style lubrough cutoff command: missing argument"),
    ("theta_without_value", "pair_style lubrough 1.0 rolling no theta",
     "Illegal pair_style lubrough theta command: missing argument"),
    ("keps_without_value", "pair_style lubrough 1.0 keps", "pair_style lubrough keps command"),
    ("kroll_without_value", "pair_style lubrough 1.0 kroll", "pair_style lubrough kroll command"),
    ("radius_without_value", "pair_style lubrough 1.0 radius", "pair_style lubrough radius command"),
    ("switch_without_value", "pair_style lubrough 1.0 normal",
     "Illegal pair_style lubrough normal command: missing argument"),
    ("switch_without_value_last", "pair_style lubrough 1.0 normal yes twisting",
     "pair_style lubrough twisting command: missing argument"),
    # unknown keyword, non-numbers, non-booleans
    ("unknown_keyword", "pair_style lubrough 1.0 foo 1", "Unknown pair_style lubrough keyword 'foo'"),
    ("unknown_keyword_after_valid", "pair_style lubrough 1.0 cutoff 1.5 kn 1e4",
     "Unknown pair_style lubrough keyword 'kn'"),
    ("eta_not_a_number", "pair_style lubrough abc", "Expected floating point parameter instead of 'abc'"),
    ("switch_not_boolean", "pair_style lubrough 1.0 rolling maybe",
     "Expected boolean parameter instead of 'maybe'"),
    # out of range
    ("eta_zero", "pair_style lubrough 0", "viscosity eta must be > 0, got 0"),
    ("eta_negative", "pair_style lubrough -2.5", "viscosity eta must be > 0, got -2.5"),
    ("theta_zero", "pair_style lubrough 1.0 theta 0", "theta must be in (0,1], got 0"),
    ("kernel_bad_value", "pair_style lubrough 1.0 kernel fast",
     "kernel must be 'batch', 'generic' or 'plain', got 'fast'"),
    ("kernel_plain_with_tangential_effects", "pair_style lubrough 1.0 kernel plain",
     "kernel plain computes normal lubrication and asperity"),
    ("kernel_plain_without_contact",
     "pair_style lubrough 1.0 kernel plain contact no friction no tangential no rolling no "
     "twisting no", "kernel plain computes normal lubrication"),
    ("theta_negative", "pair_style lubrough 1.0 theta -0.5", "theta must be in (0,1], got -0.5"),
    ("theta_above_one", "pair_style lubrough 1.0 theta 1.01", "theta must be in (0,1], got 1.01"),
    ("cutoff_zero", "pair_style lubrough 1.0 cutoff 0", "cutoff must be > 0"),
    ("cutoff_negative", "pair_style lubrough 1.0 cutoff -1", "cutoff must be > 0"),
    ("keps_zero", "pair_style lubrough 1.0 keps 0", "keps (asperity stiffness / k_n) must be > 0"),
    ("kroll_negative", "pair_style lubrough 1.0 kroll -1", "kroll must be > 0"),
    ("radius_bad_value", "pair_style lubrough 1.0 radius harmonic",
     "radius must be 'mean' or 'exact', got 'harmonic'"),
    # inconsistent effects
    ("tangential_without_normal", "pair_style lubrough 1.0 normal no rolling no twisting no",
     "tangential, rolling and twisting lubrication use the gap of the normal"),
    ("rolling_without_normal", "pair_style lubrough 1.0 normal no tangential no twisting no",
     "tangential, rolling and twisting lubrication use the gap"),
    ("friction_without_contact", "pair_style lubrough 1.0 contact no",
     "friction acts only in asperity contact"),
    ("all_effects_off",
     "pair_style lubrough 1.0 normal no contact no friction no tangential no rolling no twisting no",
     "all effects are switched off"),
]


@pytest.mark.parametrize("failing,substring", [c[1:] for c in PAIR_STYLE_ERRORS],
                         ids=[c[0] for c in PAIR_STYLE_ERRORS])
def test_pair_style_error(lammps_factory, failing, substring):
    expect_error(lammps_factory, SETUP, [], failing, substring)


PAIR_COEFF_ERRORS = [
    # wrong argument counts
    ("types_only", "pair_coeff 1 1", "Illegal pair_coeff lubrough command: missing argument"),
    ("keyword_only", "pair_coeff 1 1 kn", "Illegal pair_coeff lubrough command: missing argument"),
    ("mu_without_value", "pair_coeff 1 1 kn 1e4 mu",
     "Illegal pair_coeff lubrough mu command: missing argument"),
    ("eps_without_value", "pair_coeff 1 1 kn 1e4 mu 0.3 eps",
     "Illegal pair_coeff lubrough eps command: missing argument"),
    # unknown keyword, non-number
    ("unknown_keyword", "pair_coeff 1 1 kn 1e4 foo 1", "Unknown pair_coeff lubrough keyword 'foo'"),
    ("pair_style_keyword_in_coeff", "pair_coeff 1 1 kn 1e4 theta 0.5",
     "Unknown pair_coeff lubrough keyword 'theta'"),
    ("kn_not_a_number", "pair_coeff 1 1 kn stiff", "Expected floating point parameter instead of 'stiff'"),
    ("type_out_of_range", "pair_coeff 1 3 kn 1e4", "Numeric index 3 is out of bounds (1-2)"),
    # out of range
    ("kn_zero", "pair_coeff 1 1 kn 0", "Pair_coeff lubrough kn must be > 0, got 0"),
    ("kn_negative", "pair_coeff 1 1 kn -1e4", "Pair_coeff lubrough kn must be > 0, got -10000"),
    ("E_zero", "pair_coeff 1 1 E 0", "Pair_coeff lubrough E must be > 0, got 0"),
    ("E_negative", "pair_coeff 1 1 E -1", "Pair_coeff lubrough E must be > 0, got -1"),
    ("kt_zero", "pair_coeff 1 1 kn 1e4 kt 0", "Pair_coeff lubrough kt must be > 0, got 0"),
    ("ktratio_negative", "pair_coeff 1 1 kn 1e4 ktratio -0.5",
     "Pair_coeff lubrough ktratio must be > 0, got -0.5"),
    ("mu_negative", "pair_coeff 1 1 kn 1e4 mu -0.1",
     "friction coefficient mu must be >= 0, got -0.1"),
    ("eps_zero", "pair_coeff 1 1 kn 1e4 eps 0", "roughness eps must be > 0, got 0"),
    ("eps_negative", "pair_coeff 1 1 kn 1e4 eps -1e-3", "roughness eps must be > 0, got -0.001"),
    # stiffness given twice or not at all
    ("kn_and_E", "pair_coeff 1 1 kn 1e4 E 1e6", ["Pair_coeff lubrough", "kn or E"]),
    ("E_and_kn", "pair_coeff 1 1 E 1e6 mu 0.3 kn 1e4", ["Pair_coeff lubrough", "kn or E"]),
    ("kn_twice", "pair_coeff 1 1 kn 1e4 kn 2e4", ["Pair_coeff lubrough", "kn or E"]),
    ("kt_and_ktratio", "pair_coeff 1 1 kn 1e4 kt 1e3 ktratio 0.5", ["Pair_coeff lubrough", "kt or ktratio"]),
    ("ktratio_twice", "pair_coeff 1 1 kn 1e4 ktratio 0.5 ktratio 0.4", ["Pair_coeff lubrough", "kt or ktratio"]),
    ("no_stiffness", "pair_coeff 1 1 mu 0.3 eps 1e-3", "needs a normal stiffness: 'kn <force/length>' or 'E"),
    ("no_stiffness_kt_only", "pair_coeff * * kt 1e3", "needs a normal stiffness"),
]


@pytest.mark.parametrize("failing,substring", [c[1:] for c in PAIR_COEFF_ERRORS],
                         ids=[c[0] for c in PAIR_COEFF_ERRORS])
def test_pair_coeff_error(lammps_factory, failing, substring):
    expect_error(lammps_factory, SETUP, [PS], failing, substring)


# ---------------------------------------------------------------------------------------------
# consistency errors: the commands are accepted, the first run's init stops

def test_valid_input_runs(lammps_factory):
    """The positive control of the init errors below: the same scenes, correctly set up, run."""
    for setup, cmds in [
        (SETUP, [PS, PC]),
        (SETUP, [PS, "pair_coeff 1 1 kn 1e4", "pair_coeff 2 2 kn 2e4"]),             # kn mixes
        (SETUP, [PS, "pair_coeff 1 1 E 1e6", "pair_coeff 2 2 E 2e6 eps 2e-3"]),     # E mixes
        (SETUP, [PS, "pair_coeff 1 1 kn 1e4", "pair_coeff 2 2 E 1e6", "pair_coeff 1 2 kn 1e4"]),
        (SETUP, [PS, "pair_coeff 1 1 kn 1e4 kt 1e3", "pair_coeff 2 2 kn 1e4 ktratio 0.5",
                 "pair_coeff 1 2 kn 1e4 kt 2e3"]),
        ("newton off\n" + SETUP, ["comm_style tiled", PS, PC]),
        (SETUP_TRICLINIC, [PS, PC, "fix d all deform 1 xy erate 1.0 remap v"]),
    ]:
        lmp = lammps_factory()
        lmp.commands_string(setup)
        for c in cmds:
            lmp.command(c)
        lmp.command("run 0")
        f = np.array(lmp.numpy.extract_atom("f")[:2])
        assert np.all(np.isfinite(f))
        lmp.close()


INIT_ERRORS = [
    ("atom_style_atomic", SETUP_ATOMIC, [PS, PC],
     "requires atom attributes radius, rmass, omega and torque (use atom_style"),
    ("no_comm_modify_vel", SETUP_NO_VEL, [PS, PC],
     "requires ghost atoms store velocity: use comm_modify vel yes"),
    ("pair_after_fix_deform", SETUP_TRICLINIC, ["fix d all deform 1 xy erate 1.0 remap v", PS, PC],
     ["Pair styles using neighbor history must be defined before fix d deform"]),
    ("comm_tiled_newton_on", "newton on\n" + SETUP, ["comm_style tiled", PS, PC],
     "with comm_style tiled requires newton off for pair"),
    ("mix_kn_with_E", SETUP, [PS, "pair_coeff 1 1 kn 1e4", "pair_coeff 2 2 E 1e6"],
     "cannot mix types 1 and 2: one gives kn, the other E"),
    ("mix_E_with_kn", SETUP, [PS, "pair_coeff 1 1 E 1e6", "pair_coeff 2 2 kn 1e4"],
     "cannot mix types 1 and 2: one gives kn, the other E"),
    ("mix_kt_with_ktratio", SETUP,
     [PS, "pair_coeff 1 1 kn 1e4 kt 1e3", "pair_coeff 2 2 kn 1e4 ktratio 0.5"],
     "cannot mix types 1 and 2: one gives kt, the other ktratio"),
    ("coeffs_of_type_2_missing", SETUP, [PS, "pair_coeff 1 1 kn 1e4"], "All pair coeffs are not set"),
    ("coeffs_only_cross", SETUP, [PS, "pair_coeff 1 2 kn 1e4"], "All pair coeffs are not set"),
    ("no_pair_coeff", SETUP, [PS], "All pair coeffs are not set"),
]


@pytest.mark.parametrize("setup,before,substring", [c[1:] for c in INIT_ERRORS],
                         ids=[c[0] for c in INIT_ERRORS])
def test_init_error_at_run(lammps_factory, setup, before, substring):
    """Accepted commands, error at `run 0` (the init of the first run)."""
    expect_error(lammps_factory, setup, before, "run 0", substring)


def test_atom_style_atomic_error_also_at_minimize_or_run_n(lammps_factory):
    """The init checks stop every kind of run, not only `run 0`."""
    expect_error(lammps_factory, SETUP_ATOMIC, [PS, PC, "fix 1 all nve"], "run 10",
                 "requires atom attributes radius, rmass, omega and torque")


def test_error_after_a_successful_run(lammps_factory):
    """A mixing error introduced after a good run (new type-2 coefficients) stops the next run."""
    expect_error(lammps_factory, SETUP,
                 [PS, "pair_coeff 1 1 kn 1e4", "pair_coeff 2 2 kn 2e4", "run 0", "pair_coeff 2 2 E 1e6"],
                 "run 0",
                 "cannot mix types 1 and 2: one gives kn, the other E")


def test_instance_closes_after_each_kind_of_error(lammps_factory):
    """After a parse error, an init error and a second error in the same instance, close() works
    (no crash, no hang) and a new instance runs normally."""
    lmp = lammps_factory()
    lmp.commands_string(SETUP)
    for bad in ["pair_style lubrough -1", "pair_style lubrough 1.0 theta 2"]:
        with pytest.raises(Exception):
            lmp.command(bad)
    lmp.command(PS)
    with pytest.raises(Exception):
        lmp.command("pair_coeff 1 1 kn 0")
    with pytest.raises(Exception):
        lmp.command("run 0")    # no coefficients
    lmp.close()
    lmp = lammps_factory()
    lmp.commands_string(SETUP)
    lmp.command(PS)
    lmp.command(PC)
    lmp.command("run 0")
    lmp.close()


# ---------------------------------------------------------------------------------------------
# a failed pair_style command must not leave a broken pair style behind

CHILD = textwrap.dedent(r"""
    import json, sys
    import numpy as np
    from lammps import lammps
    setup, first, bad, nsteps = json.loads(sys.argv[1])
    lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
    lmp.commands_string(setup)
    for c in first:
        lmp.command(c)
    lmp.command("run 0")
    result = {"bad_error": None, "run_error": None}
    if bad:
        try:
            lmp.command(bad)
        except Exception as exc:
            result["bad_error"] = str(exc)
    try:
        lmp.command(f"run {nsteps}")
    except Exception as exc:
        result["run_error"] = str(exc)
    n = lmp.get_natoms()
    result["f"] = np.array(lmp.numpy.extract_atom("f")[:n]).tolist()
    result["x"] = np.array(lmp.numpy.extract_atom("x")[:n]).tolist()
    lmp.close()
    print("RESULT " + json.dumps(result))
""")

RECOVERY_SETUP = """
units lj
atom_style sphere
atom_modify map array
comm_modify vel yes
region box block 0 12 0 12 0 12
create_box 1 box
create_atoms 1 single 2 2 2
create_atoms 1 single 4.01 2.1 2
set group all diameter 2.0
set group all density 1.0
velocity all set 0 0 0
group g1 id 1
velocity g1 set 1.0 0.3 0 units box
fix 1 all nve/sphere
timestep 1e-3
"""

CONTACT_ONLY = "pair_style lubrough 1.0 normal no tangential no rolling no twisting no friction no"


def _child(setup, first, bad, nsteps=200):
    env = dict(os.environ)
    proc = subprocess.run([sys.executable, "-c", CHILD, json.dumps([setup, first, bad, nsteps])],
                          capture_output=True, text=True, timeout=120, env=env)
    lines = [l for l in proc.stdout.splitlines() if l.startswith("RESULT ")]
    return proc, (json.loads(lines[-1][7:]) if lines else None)


@pytest.mark.parametrize("first,bad", [
    ([CONTACT_ONLY, PC], "pair_style lubrough 1.0 theta 0"),
    ([CONTACT_ONLY, PC], "pair_style lubrough 1.0 normal no"),
    ([PS, PC], "pair_style lubrough 1.0 normal no tangential no rolling no twisting no cutoff -1"),
    ([PS, PC], "pair_style lubrough -1"),
], ids=["contact_only_then_bad_theta", "contact_only_then_inconsistent_effects",
        "full_then_bad_cutoff", "full_then_negative_eta"])
def test_failed_pair_style_leaves_previous_settings(first, bad):
    """A repeated `pair_style lubrough` that fails (caught in the Python module) must leave the
    instance consistent: the next run either stops with a clean LAMMPS error or continues with the
    previous settings, identical to a run without the failed command. It must never run with a
    half-applied setting (effects, eta) or a history layout that does not match (memory
    corruption, crash at close). Runs in a child process so that a crash cannot kill pytest."""
    ref_proc, ref = _child(RECOVERY_SETUP, first, None)
    assert ref_proc.returncode == 0 and ref is not None and ref["run_error"] is None, \
        f"reference run failed: rc={ref_proc.returncode}\n{ref_proc.stderr[-3000:]}"
    proc, res = _child(RECOVERY_SETUP, first, bad)
    assert proc.returncode == 0 and res is not None, (
        f"after the failed {bad!r} the process crashed (rc={proc.returncode}; "
        f"stdout {proc.stdout[-500:]!r}):\n{proc.stderr[-3000:]}")
    assert res["bad_error"] and res["bad_error"].startswith("ERROR"), res
    if res["run_error"] is not None:
        assert res["run_error"].startswith("ERROR"), res["run_error"]
        return
    f, fref = np.array(res["f"]), np.array(ref["f"])
    x, xref = np.array(res["x"]), np.array(ref["x"])
    assert np.all(np.isfinite(f)) and np.all(np.isfinite(x))
    np.testing.assert_allclose(x, xref, rtol=0, atol=1e-12,
                               err_msg=f"after the failed {bad!r} the run continued with other settings")
    np.testing.assert_allclose(f, fref, rtol=1e-10, atol=1e-12 * max(1.0, np.abs(fref).max()),
                               err_msg=f"after the failed {bad!r} the run continued with other settings")


# ---------------------------------------------------------------------------------------------
# scenes the pair cannot handle must be refused (or at least flagged), not run silently

def test_all_radii_zero_error(lammps_factory):
    """Point particles only (diameter 0): no lubrication range, no roughness; error at init."""
    expect_error(lammps_factory, SETUP.replace("set group all diameter 2.0", "set group all diameter 0.0"),
                 [PS, PC], "run 0", "needs atoms with a radius > 0 at init")



@pytest.mark.parametrize("ps,eps", [("pair_style lubrough 1.0", 1.5),
                                    ("pair_style lubrough 1.0 cutoff 1.0", 0.6)],
                         ids=["eps1.5_cutoff2", "eps0.6_cutoff1"])
def test_roughness_beyond_the_lubrication_range_error(lammps_factory, ps, eps):
    """With lubrication on, the contact threshold h_c = 2 eps abar must lie inside the
    lubrication range c_lub abar (eps < c_lub/2). Otherwise a pair enters the range already
    'in asperity contact' and is hit by a repulsive force k_eps (h_c - u_n) at the range edge
    (an asperity wall at u_n = c_lub abar: 5000 for k_n = 1e4, eps = 1.5). Such coefficients
    must be refused with an error naming eps (at pair_coeff or at the run's init)."""
    lmp = lammps_factory()
    lmp.commands_string(SETUP)
    lmp.command(ps)
    msg = None
    try:
        lmp.command(f"pair_coeff * * kn 1e4 eps {eps}")
        lmp.command("run 0")
    except Exception as exc:
        msg = str(exc)
    assert msg is not None, (f"eps = {eps} (h_c = {2 * eps} abar) beyond the lubrication range "
                             f"({ps}) was accepted")
    assert msg.startswith("ERROR") and ("eps" in msg or "rough" in msg.lower()), msg
    lmp.close()
