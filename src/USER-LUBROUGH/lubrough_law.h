/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The lubricated rough-contact law of Chevremont, Chareyre & Bodiguel,
   free of LAMMPS bookkeeping so that unit tests can call it directly.
   Equations: doc/pair_lubrough.rst and the model specification.
------------------------------------------------------------------------- */

#ifndef LUBROUGH_LAW_H
#define LUBROUGH_LAW_H

#include <cmath>
#include <cstdint>
#include <cstring>

// the force loops call these laws once per pair and step: inline them whatever the compiler's
// size heuristics say (one template instantiation per set of effects makes those loops large)
#if defined(__GNUC__) || defined(__clang__)
#define LUBROUGH_INLINE inline __attribute__((always_inline))
#define LUBROUGH_LAMBDA_INLINE __attribute__((always_inline))
#else
#define LUBROUGH_INLINE inline
#define LUBROUGH_LAMBDA_INLINE
#endif

// the batched law's wide path: a function with LUBROUGH_WIDE_TARGET is compiled for AVX-512 (8
// doubles per instruction) whatever the flags of its file, and whatever it inlines with it; it is
// called only where the processor runs AVX-512 (LubRough::cpu_runs_wide()). CMake defines
// LUBROUGH_WIDE_SIMD (option LUBROUGH_SIMD=AUTO); GCC on x86-64 only
#if defined(LUBROUGH_WIDE_SIMD) && defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define LUBROUGH_HAVE_WIDE 1
#define LUBROUGH_WIDE_TARGET \
  __attribute__((target("avx2,avx512f,avx512dq,avx512vl,prefer-vector-width=512")))
#else
#define LUBROUGH_HAVE_WIDE 0
#define LUBROUGH_WIDE_TARGET
#endif

namespace LubRough {

/* does this processor (and its operating system) run the wide path? (static: its body depends on
   LUBROUGH_WIDE_SIMD, which only some files are compiled with) */

static inline bool cpu_runs_wide()
{
#if LUBROUGH_HAVE_WIDE
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512vl");
#else
  return false;
#endif
}

static constexpr double PI = 3.14159265358979323846;
static constexpr int MAX_SUBSTEP_LEVELS = 4;
static constexpr double GAP_FLOOR = 1.0e-12;    // u >= GAP_FLOOR * h_c (see normal_step)

/* ----------------------------------------------------------------------
   a tiny fixed-size vector: the law needs dot, cross, scale and norm only
------------------------------------------------------------------------- */

struct Vec3 {
  double x, y, z;
};

inline Vec3 operator+(const Vec3 &a, const Vec3 &b)
{
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline Vec3 operator-(const Vec3 &a, const Vec3 &b)
{
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline Vec3 operator-(const Vec3 &a)
{
  return {-a.x, -a.y, -a.z};
}
inline Vec3 operator*(double s, const Vec3 &a)
{
  return {s * a.x, s * a.y, s * a.z};
}
inline double dot(const Vec3 &a, const Vec3 &b)
{
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
inline Vec3 cross(const Vec3 &a, const Vec3 &b)
{
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm(const Vec3 &a)
{
  return std::sqrt(dot(a, a));
}
inline Vec3 vec(const double *a)
{
  return {a[0], a[1], a[2]};
}
inline void store(double *a, const Vec3 &v)
{
  a[0] = v.x;
  a[1] = v.y;
  a[2] = v.z;
}

/* project v onto the plane normal to the unit vector n, keep its magnitude
   (the tangential history of LAMMPS' linear_history model) */

LUBROUGH_INLINE Vec3 rotate_into_plane(const Vec3 &v, const Vec3 &n)
{
  const double mag2 = dot(v, v);
  if (mag2 == 0.0) return v;
  const Vec3 p = v - dot(v, n) * n;
  const double pmag2 = dot(p, p);
  if (pmag2 == 0.0) return {0.0, 0.0, 0.0};
  return std::sqrt(mag2 / pmag2) * p;
}

/* ----------------------------------------------------------------------
   resistance coefficients
------------------------------------------------------------------------- */

// squeeze coefficient nu = (3/2) pi eta a^2 (mean radius) or 6 pi eta R*^2 (exact two-sphere)
inline double squeeze_coeff(double eta, double a)
{
  return 1.5 * PI * eta * a * a;
}

/* ----------------------------------------------------------------------
   natural logarithm of a positive, finite, normal double, without branches
   or library calls so that the batched law can evaluate it in vector lanes
   (std::log is a libm call per pair). x = 2^e m with m in [sqrt(1/2),
   sqrt(2)), f = m - 1 (exact), s = f/(2+f), and
   ln m = 2 atanh(s) = f - s (f - 2 s^2 P(s^2)), P the Taylor series of
   atanh(s)/s - 1 over s^2 (1/3, 1/5, ..., 1/21: its remainder is below
   1e-16 relative for s^2 <= 0.0295); e ln 2 is added in two parts, the
   first exact. Within 1.25 ulp of the exact logarithm for every normal
   positive x (glibc's std::log: 0.5 ulp; the two agree bit for bit on 97 %
   of random arguments; tests/unit/test_law.cpp: LogPos). The one-pair and
   the batched laws both use it, so that they stay bitwise the same.
------------------------------------------------------------------------- */

LUBROUGH_INLINE double log_pos(double x)
{
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  // the mantissa as a double in [1, 2) and the biased exponent as a double (2^52 + E - 2^52)
  const std::uint64_t mb = (b & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;
  const std::uint64_t eb = (b >> 52) | 0x4330000000000000ULL;
  double m, eraw;
  std::memcpy(&m, &mb, sizeof m);
  std::memcpy(&eraw, &eb, sizeof eraw);
  double e = (eraw - 4503599627370496.0) - 1023.0;
  const bool big = m > 1.4142135623730951;
  m = big ? 0.5 * m : m;
  e = big ? e + 1.0 : e;
  const double f = m - 1.0;
  const double s = f / (2.0 + f);
  const double z = s * s;
  const double p = 1.0 / 3.0 +
      z *
          (1.0 / 5.0 +
           z *
               (1.0 / 7.0 +
                z *
                    (1.0 / 9.0 +
                     z *
                         (1.0 / 11.0 +
                          z *
                              (1.0 / 13.0 +
                               z *
                                   (1.0 / 15.0 +
                                    z * (1.0 / 17.0 + z * (1.0 / 19.0 + z / 21.0))))))));
  const double r = 2.0 * z * p;
  constexpr double LN2_HI = 6.93147180369123816490e-01;    // ln 2, 32 significant bits
  constexpr double LN2_LO = 1.90821492927058770002e-10;    // ln 2 - LN2_HI
  return e * LN2_HI + ((f - s * (f - r)) + e * LN2_LO);
}

// tangential lubrication (Frankel-Acrivos form of the reference implementation), gap u > 0:
// nu_t = (pi eta / 2) [-2a + (2a + u) ln(1 + 2a/u)]
// ln(1 + 2a/u): rounding 1 + 2a/u first adds ulp(1)/ln(1 + 2a/u) relative, about an ulp for
// the default range (u < 2a); wider pair_style cutoffs pay a few ulp at their largest gaps
LUBROUGH_INLINE double tangential_log(double a, double u)
{
  return log_pos(1.0 + 2.0 * a / u);
}
LUBROUGH_INLINE double tangential_factor_from_log(double a, double u, double lg1p)
{
  return -2.0 * a + (2.0 * a + u) * lg1p;    // lg1p = ln(1 + 2a/u)
}
LUBROUGH_INLINE double tangential_log_factor(double a, double u)
{
  return tangential_factor_from_log(a, u, tangential_log(a, u));
}
LUBROUGH_INLINE double tangential_coeff(double eta, double a, double u)
{
  return 0.5 * PI * eta * tangential_log_factor(a, u);
}

// rolling and twisting resistances; zero for u >= a. Both carry ln(a/u): gap_log() computes it
// once for the two, rot_fac = pi eta
LUBROUGH_INLINE double gap_log(double a, double u)
{
  return (u >= a) ? 0.0 : log_pos(a / u);
}
LUBROUGH_INLINE double rolling_coeff_log(double rot_fac, double a, double u, double lg)
{
  if (u >= a) return 0.0;
  return rot_fac * a * a * (1.5 * a + 0.126 * u) * lg;
}
LUBROUGH_INLINE double twisting_coeff_log(double rot_fac, double a, double u, double lg)
{
  if (u >= a) return 0.0;
  return rot_fac * a * a * u * lg;
}
LUBROUGH_INLINE double rolling_coeff(double eta, double a, double u)
{
  return rolling_coeff_log(PI * eta, a, u, gap_log(a, u));
}
LUBROUGH_INLINE double twisting_coeff(double eta, double a, double u)
{
  return twisting_coeff_log(PI * eta, a, u, gap_log(a, u));
}

/* ----------------------------------------------------------------------
   normal element: k_n u_e = F_l + F_c with u_n = u + u_e,
     nu du/dt = u [ k_n (u_n - u) + k_eps max(0, h_c - u) ]
   integrated with the theta-method (exact quadratic step)
------------------------------------------------------------------------- */

struct NormalParams {
  double nu;       // squeeze coefficient (force * time)
  double kn;       // series (surface) stiffness
  double keps;     // asperity stiffness; 0 when the contact effect is off
  double hc;       // contact threshold h_c = 2 eps a
  double theta;    // 0.5 trapezoidal ... 1 backward Euler
  double umin;     // smallest representable gap (floor against underflow in a collapsed gap)
};

struct NormalState {
  double u;    // true gap (> 0)
  double q;    // nu du/dt at the end of the last step
};

struct NormalStats {
  int nsub;        // elementary solves (1 without sub-stepping)
  int fallback;    // backward-Euler fallbacks
  int floored;     // 1 if the gap hit the floor umin
};

namespace detail {

  // positive root of u^2 + b u + c = 0 closest to uprev; false if none
  LUBROUGH_INLINE bool positive_root(double b, double c, double uprev, double &u)
  {
    const double disc = b * b - 4.0 * c;
    if (!(disc >= 0.0)) return false;
    const double s = std::sqrt(disc);
    const double qq = -0.5 * (b + (b >= 0.0 ? s : -s));
    double r1 = qq, r2 = (qq != 0.0) ? c / qq : 0.0;
    const bool p1 = r1 > 0.0 && std::isfinite(r1), p2 = r2 > 0.0 && std::isfinite(r2);
    if (p1 && p2)
      u = (std::fabs(r1 - uprev) <= std::fabs(r2 - uprev)) ? r1 : r2;
    else if (p1)
      u = r1;
    else if (p2)
      u = r2;
    else
      return false;
    return true;
  }

  // coefficients of the linearised right-hand side for a contact status
  LUBROUGH_INLINE void coefficients(const NormalParams &p, double un, bool contact, double &keff,
                                    double &une)
  {
    if (contact && p.keps > 0.0) {
      keff = p.kn + p.keps;
      une = (p.kn * un + p.keps * p.hc) / keff;
    } else {
      keff = p.kn;
      une = un;
    }
  }

  // one theta-step with a given contact status; false when no positive root exists
  LUBROUGH_INLINE bool theta_solve(const NormalParams &p, double theta, bool contact, double un,
                                   double dt, const NormalState &prev, NormalState &next)
  {
    double keff, une;
    coefficients(p, un, contact, keff, une);
    const double w = p.nu / (dt * keff);
    const double b = w / theta - une;
    const double c = -((1.0 - theta) * prev.q / keff + w * prev.u) / theta;
    double u;
    if (!positive_root(b, c, prev.u, u)) return false;
    next.u = u;
    next.q = keff * u * (une - u);
    return true;
  }

  // theta-step with the contact-status correction (one re-solve)
  LUBROUGH_INLINE bool step_once(const NormalParams &p, double theta, double un, double dt,
                                 const NormalState &prev, NormalState &next)
  {
    const bool status = (p.keps > 0.0) && prev.u < p.hc;
    if (!theta_solve(p, theta, status, un, dt, prev, next)) return false;
    const bool newstatus = (p.keps > 0.0) && next.u < p.hc;
    // the status changed within the step: solve once more with the other coefficients and keep
    // that result; no root there fails the step (it is then sub-stepped)
    if (newstatus != status) return theta_solve(p, theta, newstatus, un, dt, prev, next);
    return true;
  }

  inline void step_recursive(const NormalParams &p, double un, double dt, int level, NormalState &s,
                             NormalStats &stats)
  {
    NormalState next;
    if (step_once(p, p.theta, un, dt, s, next)) {
      s = next;
      stats.nsub++;
      return;
    }
    if (level < MAX_SUBSTEP_LEVELS) {
      step_recursive(p, un, 0.5 * dt, level + 1, s, stats);
      step_recursive(p, un, 0.5 * dt, level + 1, s, stats);
      return;
    }
    // backward Euler: c < 0, so exactly one positive root exists
    step_once(p, 1.0, un, dt, s, next);
    s = next;
    stats.nsub++;
    stats.fallback++;
  }

}    // namespace detail

/* advance the gap state over dt to the undeformed gap un (end of step).
   With theta = 1 no sub-stepping is ever needed. */

LUBROUGH_INLINE NormalStats normal_step(const NormalParams &p, double un, double dt, NormalState &s)
{
  NormalStats stats{0, 0, 0};
  // the usual case, one step, written out so that it inlines into the force loop; the
  // recursion (sub-steps, fallback) only when it fails: the same as step_recursive at level 0
  NormalState next;
  if (detail::step_once(p, p.theta, un, dt, s, next)) {
    s = next;
    stats.nsub = 1;
  } else {
    detail::step_recursive(p, un, 0.5 * dt, 1, s, stats);
    detail::step_recursive(p, un, 0.5 * dt, 1, s, stats);
  }
  if (s.u < p.umin) {
    // a gap loaded far beyond the asperities' capacity decays exponentially without bound; hold it
    // at umin (the element then acts as the spring k_n) and report it
    double keff, une;
    detail::coefficients(p, un, (p.keps > 0.0) && p.umin < p.hc, keff, une);
    s.u = p.umin;
    s.q = keff * s.u * (une - s.u);
    stats.floored = 1;
  }
  return stats;
}

/* the state of a pair that has just come into range: u = u_n, q = nu du_n/dt;
   the normal force is zero on this first step */

LUBROUGH_INLINE NormalState normal_first(const NormalParams &p, double un, double undot)
{
  return {un, p.nu * undot};
}

/* forces of the normal element, positive = repulsive.
   lubrication part -q/u, asperity part keps max(0, hc - u); they sum to kn (u - un) */

inline double normal_lub_force(const NormalState &s)
{
  return -s.q / s.u;
}
LUBROUGH_INLINE double normal_contact_force(const NormalParams &p, const NormalState &s)
{
  return (s.u < p.hc) ? p.keps * (p.hc - s.u) : 0.0;
}

/* without normal lubrication the element is algebraic:
   k_n (u_n - u) = -k_eps max(0, h_c - u) */

LUBROUGH_INLINE double normal_gap_nolub(const NormalParams &p, double un)
{
  if (un >= p.hc || p.keps <= 0.0) return un;
  return (p.kn * un + p.keps * p.hc) / (p.kn + p.keps);
}

/* ----------------------------------------------------------------------
   tangential element: spring k_t in series with (Coulomb slider || dashpot nu_t),
   backward Euler. F is the force on sphere i, ds = v_t dt the tangential
   displacement of i relative to j. Returns the contact (slider) part in fc;
   the lubrication (dashpot) part is F - fc.
     - out of contact / no friction: F = (F_p - k_t ds) nu_t / (nu_t + k_t dt)
     - stick (|F_p - k_t ds| <= cap):  F = F_p - k_t ds, all contact
     - slip: fc = cap T/|T|, F = (k_t (fc dt - ds nu_t) + F_p nu_t) / (k_t dt + nu_t)
------------------------------------------------------------------------- */

struct TangentialResult {
  Vec3 f;     // total tangential force on i
  Vec3 fc;    // its contact (friction) part
  bool slip;
};

LUBROUGH_INLINE TangentialResult tangential_step(const Vec3 &fprev, const Vec3 &ds, double kt,
                                                 double nut, double dt, bool friction, double cap)
{
  TangentialResult r;
  r.slip = false;
  if (friction) {
    const Vec3 trial = fprev - kt * ds;
    const double tmag = norm(trial);
    if (tmag <= cap) {
      r.f = trial;
      r.fc = trial;
      return r;
    }
    r.slip = true;
    r.fc = (cap / tmag) * trial;
    const double denom = kt * dt + nut;
    r.f = (1.0 / denom) * (kt * (dt * r.fc - nut * ds) + nut * fprev);
    return r;
  }
  r.fc = {0.0, 0.0, 0.0};
  if (nut > 0.0)
    r.f = (nut / (nut + kt * dt)) * (fprev - kt * ds);
  else
    r.f = {0.0, 0.0, 0.0};
  return r;
}

/* ----------------------------------------------------------------------
   rotational elements (rolling, twisting): torque M on i with relative rate
   Omega = omega_j - omega_i; a rotational spring k in series with the
   resistance c, backward Euler (never limits the time step):
     M = (M_p + k Omega dt) c / (c + k dt)
------------------------------------------------------------------------- */

LUBROUGH_INLINE double maxwell_factor(double c, double k, double dt)
{
  return c / (c + k * dt);
}

}    // namespace LubRough

#endif
