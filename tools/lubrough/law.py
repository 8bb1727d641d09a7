"""Plain-numpy reference implementation of the LubRough per-pair law.

This module is an independent, readable transcription of the pair law of
``docs/model.md`` (section 2, normal law; section 3, tangential law), with the
time-integration details of ``docs/references.md`` (section 2.2, normal force
and theta-method; section 2.3, tangential force; section 4.5, one-step
theta-method formula).  It exists to test the C++ implementation step by step
(through a small driver program, see :func:`format_driver_input`) and to check
the law itself against analytic results (references.md section 4.1).

Conventions (shared with the C++ driver)
----------------------------------------
* Pair of spheres with mean radius ``a`` (model.md section 1, a-bar).
* ``un``: undeformed gap (centre distance minus both radii); ``u``: true gap
  (state variable, > 0); ``q = nu du/dt``, with ``nu = 1.5 pi eta a^2``.
* Contact iff ``u < hc`` (``hc = 2 eps a`` in the model; given directly here).
* Normal forces on sphere i, positive = repulsive:
  ``F_lub = -q/u`` and ``F_con = keps max(0, hc - u)``; their sum is the
  spring force ``kn (u - un)``.
* Tangential forces on sphere i (2-vectors in a fixed tangent plane):
  ``v_t`` is the relative tangential velocity, the increment is
  ``ds = v_t dt`` and the force opposes it (``F = -nu_t v_t`` in steady
  sliding without contact).

Everything is scalar Python/``math`` arithmetic (numpy only for 2-vectors and
arrays of results), written in the same order as the formulas of the
specification, so that a C++ transcription agrees to round-off.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Iterable, List, NamedTuple, Optional, Sequence, Tuple

import numpy as np

__all__ = [
    "MAX_SUBSTEP_DEPTH",
    "OUTPUT_COLUMNS",
    "LawParams",
    "StepResult",
    "NormalStepResult",
    "PairLaw",
    "normal_viscosity",
    "tangential_viscosity",
    "normal_coefficients",
    "theta_quadratic_coefficients",
    "solve_theta_quadratic",
    "elementary_normal_step",
    "normal_step",
    "normal_forces",
    "tangential_step",
    "run_sequence",
    "format_driver_input",
    "parse_driver_output",
    "approach_constant_force",
    "constant_force_gap_analytic",
    "constant_force_contact_time",
]

#: Maximum recursion depth of the sub-stepping rule (references.md 2.2,
#: ``maxSubSteps = 4``: the smallest sub-step is dt/2**4).
MAX_SUBSTEP_DEPTH = 4

#: Columns printed by the driver, one line per step, and returned by
#: :func:`run_sequence` in this order.
OUTPUT_COLUMNS = (
    "u", "q", "F_lub", "F_con",
    "Ftc_x", "Ftc_y", "Ftl_x", "Ftl_y",
    "nsub", "fallback",
)

# Order of the keys on the first line of the driver's input.
_HEADER_KEYS = ("eta", "a", "kn", "keps", "hc", "theta", "dt", "kt", "mu",
                "contact", "fric", "lubt")
_FLAG_KEYS = ("contact", "fric", "lubt")


# ---------------------------------------------------------------------------
# Parameters
# ---------------------------------------------------------------------------

@dataclass
class LawParams:
    """Parameters of one pair (the driver's header line).

    ``eta`` fluid viscosity, ``a`` mean radius, ``kn`` normal spring,
    ``keps`` asperity stiffness, ``hc`` contact threshold (2 eps a),
    ``theta`` of the theta-method, ``dt`` time step, ``kt`` tangential spring,
    ``mu`` contact friction coefficient; effect flags ``contact`` (asperity
    contact), ``fric`` (contact friction), ``lubt`` (tangential lubrication).
    Normal lubrication is always on (model.md section 5; the driver protocol
    has no switch for it).
    """

    eta: float = 1.0
    a: float = 1.0
    kn: float = 1.0e4
    keps: float = 1.0e4
    hc: float = 2.0e-3
    theta: float = 0.55
    dt: float = 1.0e-3
    kt: float = 5.0e3
    mu: float = 0.5
    contact: bool = True
    fric: bool = True
    lubt: bool = True

    @property
    def nu(self) -> float:
        """Squeeze coefficient ``nu = (3/2) pi eta a^2`` (model.md section 2)."""
        return normal_viscosity(self.eta, self.a)

    @property
    def keps_eff(self) -> float:
        """Asperity stiffness actually used: 0 when the contact effect is off."""
        return self.keps if self.contact else 0.0

    def header_line(self) -> str:
        """First line of the driver's input: ``key=value`` tokens."""
        toks = []
        for k in _HEADER_KEYS:
            v = getattr(self, k)
            if k in _FLAG_KEYS:
                toks.append(f"{k}={1 if v else 0}")
            else:
                toks.append(f"{k}={float(v):.17g}")
        return " ".join(toks)

    def replace(self, **kw) -> "LawParams":
        """A copy with some fields changed."""
        d = {k: getattr(self, k) for k in _HEADER_KEYS}
        d.update(kw)
        return LawParams(**d)


# ---------------------------------------------------------------------------
# Coefficients
# ---------------------------------------------------------------------------

def normal_viscosity(eta: float, a: float) -> float:
    """``nu = (3/2) pi eta a^2`` (model.md section 2; references.md 2.2)."""
    return 1.5 * math.pi * eta * a * a


def tangential_viscosity(eta: float, a: float, u: float) -> float:
    """Frankel-Acrivos sliding coefficient of model.md section 3.

    ``nu_t = (pi eta / 2) [-2a + (2a + u) ln((2a + u)/u)]`` evaluated with the
    true gap ``u`` (references.md 2.3).  Small-gap limit
    ``pi eta a [ln(a/u) + ln 2 - 1]``.
    """
    two_a = 2.0 * a
    return 0.5 * math.pi * eta * (-two_a + (two_a + u) * math.log((two_a + u) / u))


def normal_coefficients(un: float, in_contact: bool, kn: float, keps: float,
                        hc: float) -> Tuple[float, float]:
    """``(k_eff, un_eff)`` of the normal ODE for one contact status.

    model.md section 2: in contact ``k_eff = kn + keps`` and
    ``un_eff = (kn un + keps hc)/k_eff``; out of contact ``k_eff = kn`` and
    ``un_eff = un``.  With these, ``nu du/dt = k_eff u (un_eff - u)``.
    """
    if in_contact:
        k_eff = kn + keps
        return k_eff, (kn * un + keps * hc) / k_eff
    return kn, un


# ---------------------------------------------------------------------------
# Normal law: one theta-step (references.md 4.5)
# ---------------------------------------------------------------------------

def theta_quadratic_coefficients(u_p: float, q_p: float, k_eff: float,
                                 un_eff: float, nu: float, dt: float,
                                 theta: float) -> Tuple[float, float]:
    """``(b, c)`` of the step equation ``u^2 + b u + c = 0``.

    references.md 4.5 / model.md section 2:
    ``w = nu/(dt k_eff)``, ``b = w/theta - un_eff``,
    ``c = -[(1 - theta) q_p/k_eff + w u_p]/theta``.
    This is the theta-method applied to ``nu du/dt = k_eff u (un_eff - u)``:
    ``nu (u - u_p)/dt = theta k_eff u (un_eff - u) + (1 - theta) q_p``.
    """
    w = nu / (dt * k_eff)
    b = w / theta - un_eff
    c = -((1.0 - theta) * q_p / k_eff + w * u_p) / theta
    return b, c


def solve_theta_quadratic(u_p: float, q_p: float, k_eff: float, un_eff: float,
                          nu: float, dt: float, theta: float) -> Optional[float]:
    """One theta-step with fixed coefficients; ``None`` when it fails.

    Returns the positive root of ``u^2 + b u + c = 0`` closest to ``u_p``
    (references.md 4.5).  The roots are computed without cancellation:
    ``q' = -(b + sign(b) sqrt(b^2 - 4c))/2``, roots ``q'`` and ``c/q'``
    (``sign(0) = +1``).  No real root, or no strictly positive one, is a
    failure (model.md section 2: the caller then sub-steps).
    """
    b, c = theta_quadratic_coefficients(u_p, q_p, k_eff, un_eff, nu, dt, theta)
    disc = b * b - 4.0 * c
    if not disc >= 0.0:          # negative or NaN
        return None
    qq = -0.5 * (b + math.copysign(math.sqrt(disc), b))
    if qq == 0.0:                # b == c == 0: double root at 0
        return None
    best = None
    for r in (qq, c / qq):
        if r > 0.0 and math.isfinite(r):
            if best is None or abs(r - u_p) < abs(best - u_p):
                best = r
    return best


class NormalStepResult(NamedTuple):
    """Result of a normal update: new state and bookkeeping."""
    u: float            #: new true gap
    q: float            #: new nu du/dt = k_eff u (un_eff - u)
    contact_used: bool  #: status whose coefficients gave (u, q)
    nsub: int           #: elementary solves kept (1 without sub-stepping)
    fallback: int       #: backward-Euler fallbacks among them


def elementary_normal_step(u_p: float, q_p: float, un: float, dt: float,
                           theta: float, nu: float, kn: float, keps: float,
                           hc: float, contact: bool = True
                           ) -> Optional[Tuple[float, float, bool]]:
    """One theta-step over ``dt`` with the contact-status logic.

    model.md section 2: the status is predicted from the previous gap
    (``u_p < hc``); if the new gap has the other status, the step is solved
    again once with the other status's coefficients and that second result
    is kept whatever its status.  ``q`` uses the coefficients of the kept
    solve.  Returns ``(u, q, contact_used)`` or ``None`` when a solve has no
    positive root (either the first or the repeated one).  With
    ``contact=False`` the pair is never in contact (``keps`` is ignored).
    """
    status = bool(contact) and u_p < hc
    k_eff, une = normal_coefficients(un, status, kn, keps, hc)
    u = solve_theta_quadratic(u_p, q_p, k_eff, une, nu, dt, theta)
    if u is None:
        return None
    new_status = bool(contact) and u < hc
    if new_status != status:
        status = new_status
        k_eff, une = normal_coefficients(un, status, kn, keps, hc)
        u = solve_theta_quadratic(u_p, q_p, k_eff, une, nu, dt, theta)
        if u is None:
            return None
    q = k_eff * u * (une - u)
    return u, q, status


def normal_step(u_p: float, q_p: float, un: float, dt: float, theta: float,
                nu: float, kn: float, keps: float, hc: float,
                contact: bool = True, depth: int = 0) -> NormalStepResult:
    """Advance the normal state over ``dt`` towards the target gap ``un``.

    Recursive failure rule (model.md section 2, references.md 2.2): try the
    theta-step over the whole interval; if it fails and ``depth < 4``, do two
    half steps, each by this same rule at ``depth + 1``, both with the same
    target ``un``; if it fails at ``depth == 4``, take a backward-Euler
    (theta = 1) step over that interval.  ``nsub`` counts the elementary
    solves kept, ``fallback`` the backward-Euler fallbacks.
    """
    r = elementary_normal_step(u_p, q_p, un, dt, theta, nu, kn, keps, hc, contact)
    if r is not None:
        return NormalStepResult(r[0], r[1], r[2], 1, 0)
    if depth < MAX_SUBSTEP_DEPTH:
        h = 0.5 * dt
        first = normal_step(u_p, q_p, un, h, theta, nu, kn, keps, hc, contact,
                            depth + 1)
        second = normal_step(first.u, first.q, un, h, theta, nu, kn, keps, hc,
                             contact, depth + 1)
        return NormalStepResult(second.u, second.q, second.contact_used,
                                first.nsub + second.nsub,
                                first.fallback + second.fallback)
    r = elementary_normal_step(u_p, q_p, un, dt, 1.0, nu, kn, keps, hc, contact)
    if r is None:  # cannot happen for u_p > 0 (c < 0), barring under/overflow
        raise FloatingPointError(
            f"backward-Euler fallback failed (u_p={u_p!r}, q_p={q_p!r}, "
            f"un={un!r}, dt={dt!r})")
    return NormalStepResult(r[0], r[1], r[2], 1, 1)


#: A collapsed gap (load beyond the asperities' capacity) decays exponentially without bound; the
#: model holds it at GAP_FLOOR * hc (the element then acts as the spring kn) and reports it.
GAP_FLOOR = 1.0e-12


def apply_gap_floor(u: float, q: float, un: float, kn: float, keps: float, hc: float,
                    contact: bool, contact_used: bool):
    """Hold the gap at ``GAP_FLOOR * hc``: there q is the right-hand side of the
    ODE with the coefficients of the status at the floor (contact when on)."""
    umin = GAP_FLOOR * hc
    if u >= umin:
        return u, q, contact_used
    status = bool(contact) and keps > 0.0 and umin < hc
    k_eff, un_eff = normal_coefficients(un, status, kn, keps, hc)
    return umin, k_eff * umin * (un_eff - umin), status


def normal_forces(u: float, q: float, keps: float, hc: float,
                  contact: bool = True) -> Tuple[float, float]:
    """Normal force parts on sphere i, positive = repulsive.

    Lubrication ``F_lub = -q/u`` (``F_l = nu du/dt / u`` of model.md
    section 2, sign flipped to "repulsive positive"), asperity contact
    ``F_con = keps max(0, hc - u)`` (0 with the contact effect off).  When the
    kept solve's status matches ``u < hc`` (always for backward Euler),
    ``F_lub + F_con = kn (u - un)``.
    """
    f_lub = -q / u
    f_con = keps * max(0.0, hc - u) if contact else 0.0
    return f_lub, f_con


# ---------------------------------------------------------------------------
# Tangential law (model.md section 3, references.md 2.3)
# ---------------------------------------------------------------------------

def tangential_step(F_p: Sequence[float], v_t: Sequence[float], dt: float,
                    nu_t: float, kt: float, mu: float, F_con: float,
                    in_contact: bool, fric: bool = True
                    ) -> Tuple[np.ndarray, np.ndarray, str]:
    """Spring ``kt`` in series with (Coulomb slider || dashpot ``nu_t``).

    Backward Euler on the increment ``ds = v_t dt`` (model.md section 3; the
    force on sphere i opposes ``ds``, so the trial force is
    ``T = F_p - kt ds``):

    * out of contact, or friction off:
      ``F = T nu_t/(nu_t + kt dt)``, all lubrication;
    * in contact with friction, cap ``C = mu F_con``:
      stick (``|T| <= C``): ``F = T``, all contact;
      slip: contact part ``Fc = C T/|T|`` and
      ``F = (kt (Fc dt - ds nu_t) + F_p nu_t)/(kt dt + nu_t)``, lubrication
      part ``F - Fc``.  With ``nu_t = 0`` this is exactly ``F = Fc``.

    Pass ``nu_t = 0`` for tangential lubrication off.  Returns
    ``(contact_part, lubrication_part, branch)`` with branch in
    ``{"free", "stick", "slip"}``.
    """
    F_p = np.asarray(F_p, dtype=float)
    ds = np.asarray(v_t, dtype=float) * dt
    T = F_p - kt * ds
    zero = np.zeros(2)
    if in_contact and fric:
        C = mu * F_con
        nT = math.sqrt(T[0] * T[0] + T[1] * T[1])
        if nT <= C:
            return T, zero, "stick"
        Fc = C * T / nT
        if nu_t == 0.0:
            return Fc, zero, "slip"
        F = (kt * (Fc * dt - ds * nu_t) + F_p * nu_t) / (kt * dt + nu_t)
        return Fc, F - Fc, "slip"
    if nu_t == 0.0:
        return zero, zero.copy(), "free"
    return zero, T * nu_t / (nu_t + kt * dt), "free"


# ---------------------------------------------------------------------------
# A pair, step by step (the driver's protocol)
# ---------------------------------------------------------------------------

class StepResult(NamedTuple):
    """One step's outputs (the driver's columns, plus diagnostics)."""
    u: float
    q: float
    F_lub: float
    F_con: float
    Ftc: np.ndarray       #: tangential contact part on sphere i
    Ftl: np.ndarray       #: tangential lubrication part on sphere i
    nsub: int
    fallback: int
    branch: str           #: tangential branch: "free", "stick" or "slip"
    contact_used: bool    #: status of the kept normal solve

    def row(self) -> List[float]:
        """The driver's output columns (:data:`OUTPUT_COLUMNS`)."""
        return [self.u, self.q, self.F_lub, self.F_con,
                float(self.Ftc[0]), float(self.Ftc[1]),
                float(self.Ftl[0]), float(self.Ftl[1]),
                float(self.nsub), float(self.fallback)]


@dataclass
class PairLaw:
    """State of one pair, advanced with :meth:`step` (driver protocol).

    The first call is the first step of a new pair (model.md section 2):
    ``u = un``, ``q = nu undot``, zero normal force, and the tangential
    update starts from ``F_p = 0``.
    """

    params: LawParams
    u: Optional[float] = None
    q: Optional[float] = None
    F: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def reset(self) -> None:
        """Forget the pair (the next step is a first step)."""
        self.u = None
        self.q = None
        self.F = np.zeros(2)

    def step(self, un: float, undot: float, v_t: Sequence[float]) -> StepResult:
        """Advance one step with undeformed gap ``un`` (end of step), its rate
        ``undot`` and the tangential relative velocity ``v_t`` (2-vector)."""
        p = self.params
        nu = p.nu
        keps = p.keps_eff
        if self.u is None:
            if not un > 0.0:
                raise ValueError("a new pair needs un > 0 (u starts at un)")
            u, q = float(un), nu * undot
            nsub, fallback, contact_used = 1, 0, bool(p.contact) and u < p.hc
            f_lub, f_con = 0.0, 0.0
            F_p = np.zeros(2)
        else:
            r = normal_step(self.u, self.q, un, p.dt, p.theta, nu, p.kn, keps,
                            p.hc, p.contact)
            u, q, nsub, fallback, contact_used = r.u, r.q, r.nsub, r.fallback, r.contact_used
            u, q, contact_used = apply_gap_floor(u, q, un, p.kn, keps, p.hc, p.contact,
                                                 contact_used)
            f_lub, f_con = normal_forces(u, q, keps, p.hc, p.contact)
            F_p = self.F
        in_contact = bool(p.contact) and u < p.hc
        nu_t = tangential_viscosity(p.eta, p.a, u) if p.lubt else 0.0
        ftc, ftl, branch = tangential_step(F_p, v_t, p.dt, nu_t, p.kt, p.mu,
                                           f_con, in_contact, p.fric)
        self.u, self.q = u, q
        self.F = ftc + ftl
        return StepResult(u, q, f_lub, f_con, ftc, ftl, nsub, fallback, branch,
                          contact_used)


def run_sequence(params: LawParams, steps: Iterable[Sequence[float]],
                 return_results: bool = False):
    """Run a new pair through ``steps`` (rows ``un undot vtx vty``).

    Returns an ``(nsteps, 10)`` float array in the driver's column order
    (:data:`OUTPUT_COLUMNS`); with ``return_results=True`` also the list of
    :class:`StepResult`.
    """
    pair = PairLaw(params)
    results = []
    for row in steps:
        un, undot, vx, vy = (float(x) for x in row)
        results.append(pair.step(un, undot, (vx, vy)))
    out = np.array([r.row() for r in results], dtype=float).reshape(-1, len(OUTPUT_COLUMNS))
    return (out, results) if return_results else out


def format_driver_input(params: LawParams, steps: Iterable[Sequence[float]]) -> str:
    """The driver's stdin: the header line, then ``un undot vtx vty`` per step."""
    lines = [params.header_line()]
    for row in steps:
        lines.append(" ".join(f"{float(x):.17g}" for x in row))
    return "\n".join(lines) + "\n"


def parse_driver_output(text: str) -> np.ndarray:
    """Parse the driver's stdout into an ``(nsteps, 10)`` float array."""
    rows = []
    for line in text.splitlines():
        line = line.strip()
        if not line:
            continue
        toks = line.split()
        if len(toks) != len(OUTPUT_COLUMNS):
            raise ValueError(f"driver line has {len(toks)} fields, expected "
                             f"{len(OUTPUT_COLUMNS)}: {line!r}")
        rows.append([float(t) for t in toks])
    return np.array(rows, dtype=float).reshape(-1, len(OUTPUT_COLUMNS))


# ---------------------------------------------------------------------------
# Constant-force approach (references.md 4.1)
# ---------------------------------------------------------------------------

def constant_force_contact_time(F: float, h0: float, nu: float, hc: float) -> float:
    """``t_c = (nu/F) ln(h0/hc)`` (references.md 4.1)."""
    return nu / F * math.log(h0 / hc)


def constant_force_gap_analytic(t, F: float, h0: float, nu: float, keps: float,
                                hc: float) -> np.ndarray:
    """Exact gap under a constant pushing force ``F`` (references.md 4.1).

    Before contact ``h = h0 exp(-F t/nu)``; after ``t_c`` the logistic law
    ``u = u*/[1 + (u*/hc - 1) exp(-(keps u*/nu)(t - t_c))]`` with
    ``u* = hc - F/keps``.  (``kn`` drops out: the spring just carries ``F``.)
    """
    t = np.asarray(t, dtype=float)
    tc = constant_force_contact_time(F, h0, nu, hc)
    ustar = hc - F / keps
    before = h0 * np.exp(-F * t / nu)
    after = ustar / (1.0 + (ustar / hc - 1.0) * np.exp(-(keps * ustar / nu) * (t - tc)))
    return np.where(t < tc, before, after)


def approach_constant_force(F: float, h0: float, nu: float, kn: float,
                            keps: float, hc: float, theta: float, dt: float,
                            nsteps: int):
    """Integrate the pair law under a constant pushing force ``F``.

    The series element carries the force: ``kn (u - un) = F`` (repulsive
    spring force balancing the load, i.e. ``kn u_e = -F``).  The target
    ``un`` of each step depends on the step's own result, so each step solves
    ``kn (u(un) - un) = F`` for ``un`` (Brent's method on the law's own
    :func:`normal_step`, which sees ``un`` as usual).  Starts from
    ``u = h0`` in steady approach, ``q = -F h0``.

    Returns ``(t, u, un)`` arrays of length ``nsteps + 1``.
    """
    from scipy.optimize import brentq  # only this helper needs scipy

    u = float(h0)
    q = -F * u
    ts, us, uns = [0.0], [u], [u - F / kn]
    for i in range(nsteps):
        def resid(un, u_p=u, q_p=q):
            r = normal_step(u_p, q_p, un, dt, theta, nu, kn, keps, hc, True)
            return kn * (r.u - un) - F
        guess = u - F / kn - u * dt * F / nu
        width = 0.25 * u + F / kn
        lo, hi = guess - width, guess + width
        while resid(lo) <= 0.0:
            width *= 2.0
            lo = guess - width
        while resid(hi) >= 0.0:
            width *= 2.0
            hi = guess + width
        un = brentq(resid, lo, hi, xtol=1e-15 * u, rtol=4.0 * np.finfo(float).eps,
                    maxiter=200)
        r = normal_step(u, q, un, dt, theta, nu, kn, keps, hc, True)
        u, q = r.u, r.q
        ts.append((i + 1) * dt)
        us.append(u)
        uns.append(un)
    return np.array(ts), np.array(us), np.array(uns)
