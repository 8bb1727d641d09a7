"""Empirical viscosity correlations for dense non-Brownian suspensions.

All viscosities are relative (divided by the fluid viscosity eta); normal viscosities are defined by
sigma_ii = -eta |gdot| eta_ii(phi), directions 1 flow, 2 gradient, 3 vorticity. Every function accepts
scalars or numpy arrays (broadcasting) and returns a numpy float or array. Laws that diverge at the
jamming fraction return ``inf`` for ``phi >= phim``.

Sources and confidence tags follow ``shared/docs/references.md`` (section numbers in brackets):

- [V] verified in a cited source, [D] derived from [V] ingredients and checked numerically,
  [R] recalled from the literature, not checked against the original paper.
- "The 2021 paper" is Chevremont, Chareyre & Bodiguel, arXiv:2103.03718 ("Normal viscosity and viscous
  resuspension"); values taken from its text are [V] *as quoted there*.
"""

import numpy as np

# --- Boyer, Guazzelli & Pouliquen 2011, PRL 107, 188301 (references.md §1.1) -----------------------
BOYER_MU1 = 0.32     #: [V] quasi-static friction coefficient
BOYER_MU2 = 0.7      #: [V] limiting friction coefficient
BOYER_J0 = 0.005     #: [V] J0 (often written I0)
BOYER_PHIM = 0.585   #: [V] jamming fraction
BOYER_QUOTED_LAMBDA = {2: 1.0, 3: 0.6}  #: lambda2 = 1 by definition of eta_n; lambda3 [V] (2021 paper)
BOYER_QUOTED_N = 2

# --- Zarraga, Hill & Leighton 2000, J. Rheol. 44, 185 (§1.2; normal fits as quoted in §2.5) ---------
ZARRAGA_PHIM = 0.62                                   #: [R] original; [V] as quoted by the 2021 paper
ZARRAGA_N = 3                                         #: [V] (2021 paper)
ZARRAGA_LAMBDA = {1: 1.5, 2: 1.36, 3: 0.62}           #: [V] (2021 paper)
ZARRAGA_SHEAR_EXP = 2.34                              #: [R] exp(-2.34 phi) prefactor of eta_s

# --- Morris & Boulay 1999, J. Rheol. 43, 1213 (§1.3) ----------------------------------------------
MORRIS_BOULAY_PHIM = 0.68                             #: [R] original; [V] as quoted by the 2021 paper
MORRIS_BOULAY_KS = 0.1                                #: [V] (Royshare/MatlabCode)
MORRIS_BOULAY_KN = 0.75                               #: [V] (Royshare/MatlabCode)
MORRIS_BOULAY_Q = {1: 1.0, 2: 0.8, 3: 0.5}            #: lambda1, lambda2 [V] partly; lambda3 [R]
MORRIS_BOULAY_QUOTED_LAMBDA3 = 0.38                   #: [V] (2021 paper), n = 2
MORRIS_BOULAY_QUOTED_N = 2

# --- Suspension rheology classics (§1.4) ----------------------------------------------------------
INTRINSIC_VISCOSITY = 2.5                             #: Einstein coefficient [eta]

# --- Chevremont, Chareyre & Bodiguel 2021 new fits (§2.5) ------------------------------------------
CHEVREMONT_PHI_RCP = 0.64        #: [V] (2021 paper) random close packing fraction in the lambda3 fit
CHEVREMONT_LAMBDA3_SLOPE = 2.1   #: [V] (2021 paper)
CHEVREMONT_LAMBDA3_CUTOFF = 0.1638  #: [V] (2021 paper) lambda3 = 0 at and below this fraction
CHEVREMONT_PHIM = 0.58           #: [V] (2021 paper) phi_m of its resuspension runs (mu_m = 0.5)
#: [V] phi_m(mu_m) as the 2021 paper states it ("mu_m = 0.5, so that phi_m = 0.58"); the fitted
#: expression of Chevremont, Chareyre & Bodiguel 2019 that its inset draws is [O] (references.md §2.1)
CHEVREMONT2019_PHIM = {0.5: 0.58}


def _finalize(out, phi, phim):
    """Return ``out`` with ``inf`` where ``phi >= phim``; a 0-d result becomes a numpy scalar."""
    out = np.where(np.asarray(phi) < phim, out, np.inf)
    return out[()]


def _ratio_power(phi, phim, n):
    """((phi/phim)/(1 - phi/phim))**n = (phi/(phim - phi))**n, inf at and above phim."""
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (phi / (phim - phi)) ** n
    return _finalize(out, phi, phim)


# ================================================================================================
# Boyer et al. 2011
# ================================================================================================

def boyer_mu(J, mu1=BOYER_MU1, mu2=BOYER_MU2, J0=BOYER_J0, phim=BOYER_PHIM):
    """Boyer et al. 2011 friction law, pressure-imposed form.

    mu(J) = mu1 + (mu2 - mu1)/(1 + J0/J) + J + (5/2) phim J**(1/2), with J = eta gdot / P the viscous
    number. Source: references.md §1.1. Tag [V] for the constants; the form is [D], fixed by the identity
    mu(J)/J == boyer_eta_s(boyer_phi(J)) with the [V] volume-imposed eta_s.
    """
    J = np.asarray(J, dtype=float)
    return (mu1 + (mu2 - mu1) / (1.0 + J0 / J) + J + 2.5 * phim * np.sqrt(J))[()]


def boyer_phi(J, phim=BOYER_PHIM):
    """Boyer et al. 2011 volume fraction law phi(J) = phim/(1 + J**(1/2)).

    Source: references.md §1.1. Tag [D] (consistent with the [V] eta_s through the §1.1 identity).
    """
    J = np.asarray(J, dtype=float)
    return (phim / (1.0 + np.sqrt(J)))[()]


def boyer_J(phi, phim=BOYER_PHIM):
    """Inverse of :func:`boyer_phi`: J(phi) = (phim/phi - 1)**2 (0 at and above phim).

    Source: references.md §1.1, identity check. Tag [D].
    """
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore"):
        out = np.where(phi < phim, (phim / phi - 1.0) ** 2, 0.0)
    return out[()]


def boyer_mu_c(phi, mu1=BOYER_MU1, mu2=BOYER_MU2, J0=BOYER_J0, phim=BOYER_PHIM):
    """Boyer et al. 2011 contact friction mu_c(phi) = mu1 + (mu2 - mu1)/(1 + J0 phi**2/(phim - phi)**2).

    Tends to mu2 as phi -> 0 and to mu1 as phi -> phim (returns mu1 for phi >= phim).
    Source: references.md §1.1. Tag [V] (Jon-Woo/particle-laden-flow, equilibrium-ode-solver.ipynb).
    """
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = mu1 + (mu2 - mu1) / (1.0 + J0 * phi ** 2 / (phim - phi) ** 2)
    return np.where(phi < phim, out, mu1)[()]


def boyer_eta_n(phi, phim=BOYER_PHIM):
    """Boyer et al. 2011 normal (particle-pressure) viscosity eta_n = P/(eta gdot) = (phi/(phim - phi))**2.

    Source: references.md §1.1. Tag [D] (1/J of the pressure-imposed form; the 2021 paper quotes this
    form with n = 2, phim = 0.585).
    """
    return _ratio_power(phi, phim, 2)


def boyer_eta_s(phi, mu1=BOYER_MU1, mu2=BOYER_MU2, J0=BOYER_J0, phim=BOYER_PHIM):
    """Boyer et al. 2011 shear viscosity.

    eta_s = 1 + (5/2) phi (1 - phi/phim)**(-1) + mu_c(phi) (phi/(phim - phi))**2 (note the exponent -1
    of the Einstein-like term, references.md §5 pitfall 3). Source: references.md §1.1. Tag [V].
    """
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (1.0 + 2.5 * phi / (1.0 - phi / phim)
               + boyer_mu_c(phi, mu1, mu2, J0, phim) * (phi / (phim - phi)) ** 2)
    return _finalize(out, phi, phim)


def boyer_quoted_normal_viscosity(phi, component=2, phim=BOYER_PHIM):
    """Boyer's normal viscosity in the 2021 paper's quoted form, eta_ii = lambda_i (phi/(phim - phi))**2.

    lambda2 = 1 (Boyer's eta_n is the gradient-direction particle pressure; tag [R] for that reading),
    lambda3 = 0.6 [V] (2021 paper, §2.5), n = 2, phim = 0.585. lambda1 is not quoted ([O]); asking for
    component 1 raises ValueError.
    """
    if component not in BOYER_QUOTED_LAMBDA:
        raise ValueError("Boyer's quoted form has lambda2 and lambda3 only, got component %r"
                         % (component,))
    return (BOYER_QUOTED_LAMBDA[component] * _ratio_power(phi, phim, BOYER_QUOTED_N))[()]


# ================================================================================================
# Generic quoted form of the 2021 paper
# ================================================================================================

def quoted_normal_viscosity(phi, lam, n, phim):
    """Generic normal-viscosity correlation eta_ii = lam ((phi/phim)/(1 - phi/phim))**n.

    The form of the 2021 paper's eq. (normvisc_correlations), references.md §2.5. Tag [V] (2021 paper).
    """
    return (lam * _ratio_power(phi, phim, n))[()]


# ================================================================================================
# Zarraga et al. 2000
# ================================================================================================

def zarraga_eta_s(phi, phim=ZARRAGA_PHIM):
    """Zarraga, Hill & Leighton 2000 shear viscosity eta_s = exp(-2.34 phi) (1 - phi/phim)**(-3).

    phim = 0.62. Source: references.md §1.2. Tag [R] (widely quoted, not checked against the paper).
    """
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.exp(-ZARRAGA_SHEAR_EXP * phi) * (1.0 - phi / phim) ** -3
    return _finalize(out, phi, phim)


def zarraga_normal_viscosity(phi, component=2, phim=ZARRAGA_PHIM):
    """Zarraga et al. 2000 normal viscosities as quoted by the 2021 paper.

    eta_ii = lambda_i ((phi/phim)/(1 - phi/phim))**3, lambda1 = 1.5, lambda2 = 1.36, lambda3 = 0.62,
    phim = 0.62. Source: references.md §2.5. Tag [V] as quoted by the 2021 paper; the original paper's
    values are [O].
    """
    if component not in ZARRAGA_LAMBDA:
        raise ValueError("component must be 1, 2 or 3, got %r" % (component,))
    return quoted_normal_viscosity(phi, ZARRAGA_LAMBDA[component], ZARRAGA_N, phim)


# ================================================================================================
# Morris & Boulay 1999
# ================================================================================================

def morris_boulay_eta_s(phi, phim=MORRIS_BOULAY_PHIM, Ks=MORRIS_BOULAY_KS):
    """Morris & Boulay 1999 shear viscosity.

    eta_s = 1 + 2.5 phi (1 - phi/phim)**(-1) + Ks (phi/phim)**2 (1 - phi/phim)**(-2), Ks = 0.1.
    Source: references.md §1.3. Tag [V] for the form and Ks (Royshare/MatlabCode); phim = 0.68 is [R]
    (the 2021 paper quotes it).
    """
    phi = np.asarray(phi, dtype=float)
    x = phi / phim
    with np.errstate(divide="ignore", invalid="ignore"):
        out = 1.0 + 2.5 * phi / (1.0 - x) + Ks * x ** 2 / (1.0 - x) ** 2
    return _finalize(out, phi, phim)


def morris_boulay_eta_n(phi, phim=MORRIS_BOULAY_PHIM, Kn=MORRIS_BOULAY_KN):
    """Morris & Boulay 1999 normal viscosity eta_n = Kn (phi/(phim - phi))**2, Kn = 0.75.

    It multiplies the anisotropy tensor Q (see :func:`morris_boulay_normal_viscosity`).
    Source: references.md §1.3. Tag [V] (form, Kn); phim = 0.68 [R].
    """
    return (Kn * _ratio_power(phi, phim, 2))[()]


def morris_boulay_normal_viscosity(phi, component=2, phim=MORRIS_BOULAY_PHIM, Kn=MORRIS_BOULAY_KN,
                                   Q=None):
    """Morris & Boulay 1999 normal viscosity of direction ``component``: eta_ii = Q_i eta_n(phi).

    Q = diag(1, 0.8, 0.5) by default. Source: references.md §1.3 and §3. Tags: Q1 = 1, Q2 = 0.8 [V]
    partly (Jon-Woo notebook), Q3 = 0.5 [R] (consistent with the 2021 paper's quoted 0.38 ~ 0.75*0.5).
    ``Q`` may be a mapping {1: q1, 2: q2, 3: q3} or a length-3 sequence.
    """
    if Q is None:
        Q = MORRIS_BOULAY_Q
    elif not isinstance(Q, dict):
        Q = {i + 1: float(q) for i, q in enumerate(Q)}
    if component not in Q:
        raise ValueError("component must be 1, 2 or 3, got %r" % (component,))
    return (Q[component] * morris_boulay_eta_n(phi, phim, Kn))[()]


def morris_boulay_quoted_eta33(phi, phim=MORRIS_BOULAY_PHIM):
    """Morris & Boulay's vorticity normal viscosity as quoted by the 2021 paper.

    eta_33 = 0.38 ((phi/phim)/(1 - phi/phim))**2, phim = 0.68. Tag [V] (2021 paper, §2.5); note
    0.38 ~ Kn*Q3 = 0.375 ([D], references.md §1.3).
    """
    return quoted_normal_viscosity(phi, MORRIS_BOULAY_QUOTED_LAMBDA3, MORRIS_BOULAY_QUOTED_N, phim)


# ================================================================================================
# Krieger-Dougherty, Maron-Pierce, Eilers
# ================================================================================================

def krieger_dougherty(phi, phim=BOYER_PHIM, intrinsic=INTRINSIC_VISCOSITY):
    """Krieger-Dougherty relative viscosity (1 - phi/phim)**(-[eta] phim), [eta] = 2.5.

    Default phim = 0.585 (the references.md §1.5 table); phim is a fit parameter.
    Source: references.md §1.4. Tag [V] (pyflowgo, flowgo_relative_viscosity_model_kd.py).
    """
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (1.0 - phi / phim) ** (-intrinsic * phim)
    return _finalize(out, phi, phim)


def maron_pierce(phi, phim=BOYER_PHIM):
    """Maron-Pierce relative viscosity (1 - phi/phim)**(-2).

    Default phim = 0.585 (the §1.5 table). Source: references.md §1.4. Tag [V] (pyflowgo,
    flowgo_relative_viscosity_model_mp.py).
    """
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (1.0 - phi / phim) ** -2
    return _finalize(out, phi, phim)


def eilers(phi, phim=BOYER_PHIM, intrinsic=INTRINSIC_VISCOSITY):
    """Eilers-form relative viscosity [1 + ([eta]/2) phi/(1 - phi/phim)]**2 = [1 + 1.25 phi/(1 - phi/phim)]**2.

    Default phim = 0.585 (the §1.5 table). Source: references.md §1.4. Tag [V] for the form (a public
    gravity-current script, labelled "Ferrini" after Stickel & Powell 2005); the attribution to Eilers
    1941 and Eilers' own phim are [R].
    """
    phi = np.asarray(phi, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = (1.0 + 0.5 * intrinsic * phi / (1.0 - phi / phim)) ** 2
    return _finalize(out, phi, phim)


# ================================================================================================
# Chevremont, Chareyre & Bodiguel 2021: new expressions
# ================================================================================================

def chevremont_lambda3(phi, phi_rcp=CHEVREMONT_PHI_RCP, slope=CHEVREMONT_LAMBDA3_SLOPE,
                       cutoff=CHEVREMONT_LAMBDA3_CUTOFF):
    """Normal-stress ratio lambda3 = sigma33/sigma22 of the 2021 paper (eq. lambda33lin).

    lambda3 = 2.1 (phi - phi_rcp) + 1 for cutoff < phi (fitted on 0.1638 < phi < 0.64), and 0 for
    phi <= cutoff = 0.1638, phi_rcp = 0.64. The zero branch is a conjecture of the authors. The linear
    branch is returned unchanged above phi_rcp (extrapolation, > 1). The printed cutoff is rounded: the
    linear branch crosses zero at 0.64 - 1/2.1 = 0.163810, so on (0.1638, 0.163810) it is negative by at
    most 2e-5 (kept as printed). Source: references.md §2.5, §3. Tag [V] (2021 paper).
    """
    phi = np.asarray(phi, dtype=float)
    return np.where(phi > cutoff, slope * (phi - phi_rcp) + 1.0, 0.0)[()]


def chevremont2019_phim(mu):
    """phi_m at the contact friction coefficient mu as the 2021 paper gives it from Chevremont et
    al. 2019 (Phys. Rev. Fluids 4, "Quantitative study of the rheology of frictional suspensions").

    The 2019 expression itself is not available here (references.md §2.1, tag [O]): only the value
    the 2021 paper states, phi_m = 0.58 at mu = 0.5, is known. Any other mu raises ValueError rather
    than return an invented value. Tag [V] (2021 paper) for that value.
    """
    for m, pm in CHEVREMONT2019_PHIM.items():
        if abs(float(mu) - m) < 1e-12:
            return pm
    raise ValueError(f"phi_m(mu = {mu:g}): the 2019 expression is not available; the 2021 paper "
                     f"states phi_m only at mu = {', '.join(f'{m:g}' for m in CHEVREMONT2019_PHIM)}")


def chevremont_eta22(phi, phim=CHEVREMONT_PHIM):
    """Gradient-direction normal viscosity of the 2021 paper.

    eta22 = exp(-3 (phim/phi - 1))/(1 - phi/phim)**2 + 30 exp(-6 (phim/phi - 1)), 0 at phi <= 0 and inf
    at phi >= phim. phim is the jamming fraction of the material; default 0.58, the value of the paper's
    resuspension runs (mu_m = 0.5). Source: references.md §2.5. Tag [V] (2021 paper).
    """
    phi = np.asarray(phi, dtype=float)
    pos = phi > 0.0
    safe = np.where(pos, phi, 1.0)
    r = phim / safe - 1.0
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        out = np.exp(-3.0 * r) / (1.0 - safe / phim) ** 2 + 30.0 * np.exp(-6.0 * r)
    out = np.where(pos, out, 0.0)
    return _finalize(out, phi, phim)


def chevremont_eta33(phi, phim=CHEVREMONT_PHIM, phi_rcp=CHEVREMONT_PHI_RCP,
                     cutoff=CHEVREMONT_LAMBDA3_CUTOFF):
    """Vorticity-direction normal viscosity of the 2021 paper, eta33 = lambda3(phi) eta22(phi).

    With lambda3 = 2.1 (phi - 0.64) + 1 above 0.1638 and 0 below (see :func:`chevremont_lambda3`), and
    eta22 from :func:`chevremont_eta22` (default phim = 0.58). Source: references.md §2.5. Tag [V]
    (2021 paper).
    """
    lam = chevremont_lambda3(phi, phi_rcp=phi_rcp, cutoff=cutoff)
    eta = chevremont_eta22(phi, phim=phim)
    with np.errstate(invalid="ignore"):
        out = np.where(np.asarray(lam) == 0.0, 0.0, lam * eta)
    return out[()]
