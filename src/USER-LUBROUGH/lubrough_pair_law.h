/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The law of one pair (normal, tangential, rolling and twisting elements
   with their history), free of LAMMPS bookkeeping as the GRANULAR
   package's GranularModel is: settings in one struct, the history layout
   in one, the pair's state in and its forces out. pair_style lubrough
   keeps only parsing, the neighbor loop, tallies and restart.
------------------------------------------------------------------------- */

#ifndef LUBROUGH_PAIR_LAW_H
#define LUBROUGH_PAIR_LAW_H

#include "lubrough_law.h"

namespace LubRough {

// the effects; one law (and one force loop) is compiled per set of active effects
enum Effect : int { LUBN = 1, CONTACT = 2, FRICTION = 4, LUBT = 8, ROLL = 16, TWIST = 32 };
static constexpr int NEFFECTS = 6;
static constexpr int ALL_EFFECTS = (1 << NEFFECTS) - 1;

/* the sets of effects that pair_style lubrough accepts, and the only ones compiled: tangential,
   rolling and twisting lubrication use the gap of the normal lubrication element, friction acts
   in asperity contact only, and at least one effect is on */
constexpr bool effects_need_normal(int e)
{
  return (e & (LUBT | ROLL | TWIST)) != 0 && (e & LUBN) == 0;
}
constexpr bool friction_without_contact(int e)
{
  return (e & FRICTION) != 0 && (e & CONTACT) == 0;
}
constexpr bool reachable_effects(int e)
{
  return e > 0 && e <= ALL_EFFECTS && !effects_need_normal(e) && !friction_without_contact(e);
}

static constexpr double KEEP_DEFLECTED = 0.99;    // keep a pair beyond the range while u < 0.99 u_n
static constexpr double COLLAPSE_RATIO = 0.01;    // u < 0.01 h_c counts as a collapsed gap
static constexpr double FIRST_GAP_FLOOR = 0.01;    // a new pair starts at u >= 0.01 h_c

/* ----------------------------------------------------------------------
   the settings of pair_style lubrough that the law reads, and the
   viscous prefactors derived from them once (set_derived)
------------------------------------------------------------------------- */

struct LawSettings {
  double eta = 0.0;           // fluid viscosity
  double cut_lub = 2.0;       // lubrication range in units of the mean radius
  double theta = 0.55;        // theta of the gap integrator
  double keps_ratio = 1.0;    // asperity stiffness / k_n
  double kroll = 1.0;         // rotational springs kroll k_t a^2
  int effects = ALL_EFFECTS;
  int exact = 0;    // 1: exact two-sphere prefactors, 0: mean radius

  // derived: squeeze 3/2 pi eta (exact: 6 pi eta), tangential pi eta / 2, rotational pi eta
  double nu_fac = 0.0, nut_fac = 0.0, rot_fac = 0.0;
  void set_derived()
  {
    nu_fac = (exact ? 6.0 * PI : 1.5 * PI) * eta;
    nut_fac = 0.5 * PI * eta;
    rot_fac = PI * eta;
  }
};

/* ----------------------------------------------------------------------
   the resistances of a pair from the settings: squeeze nu = (3/2) pi eta a^2
   (exact: 6 pi eta R*^2) and tangential nu_t(u) (exact: times the two-sphere
   factor 6 r_i g2(Y_A) / a)
------------------------------------------------------------------------- */

LUBROUGH_INLINE double squeeze_resistance(const LawSettings &s, double ri, double rj)
{
  const double radsum = ri + rj;
  if (s.exact) {
    const double rstar = ri * rj / radsum;
    return s.nu_fac * rstar * rstar;
  }
  const double a = 0.5 * radsum;
  return s.nu_fac * a * a;
}

// the factor of the exact two-sphere sliding resistance over the mean-radius one, 6 r_i g2(Y_A)/a
LUBROUGH_INLINE double two_sphere_sliding_factor(double ri, double rj, double abar)
{
  const double lam = rj / ri;
  const double g2ya =
      4.0 * lam * (2.0 + lam + 2.0 * lam * lam) / (15.0 * (1.0 + lam) * (1.0 + lam) * (1.0 + lam));
  return 6.0 * ri * g2ya / abar;
}

LUBROUGH_INLINE double tangential_resistance(const LawSettings &s, double ri, double rj, double u)
{
  const double abar = 0.5 * (ri + rj);
  double nut = s.nut_fac * tangential_log_factor(abar, u);
  if (s.exact) nut *= two_sphere_sliding_factor(ri, rj, abar);
  return nut;
}

/* the gap a pair starts from when it comes into range closer than h_c: the static balance of
   the springs, at least FIRST_GAP_FLOOR h_c */

LUBROUGH_INLINE double first_contact_gap(const NormalParams &np, double un)
{
  const double ueq = normal_gap_nolub(np, un);
  return (ueq > FIRST_GAP_FLOOR * np.hc) ? ueq : FIRST_GAP_FLOOR * np.hc;
}

/* ----------------------------------------------------------------------
   one pair in, its forces out
------------------------------------------------------------------------- */

struct PairInput {
  Vec3 del, v, wi, wj;      // x_i - x_j, v_i - v_j, omega_i, omega_j
  double r, un;             // centre distance |del| (> 0) and undeformed gap r - r_i - r_j
  double ri, rj;            // radii
  double kn, kt, mu, hc;    // stiffnesses, friction coefficient, contact threshold h_c
};

struct PairForces {
  Vec3 n;                      // unit normal (x_i - x_j)/r
  double u;                    // true gap
  double fn_lub, fn_con;       // normal lubrication and contact parts on i, positive = repulsive
  Vec3 ft, ftc;                // tangential force on i and its contact (friction) part
  Vec3 fi, ti, tj;             // total force on i (on j: -fi), torques on i and on j
  NormalStats stats;           // gap solver: elementary solves, fallbacks, floored
  int incontact, collapsed;    // u < h_c, u < COLLAPSE_RATIO h_c
};

// the time step and whether the history advances (0 in setup and single(): the stored states
// are used as they are and nothing is written)
struct LawStep {
  double dt;
  int update;
};

/* ----------------------------------------------------------------------
   the per-pair history: u, q (normal lubrication), F_t (friction or
   tangential lubrication), M_roll (rolling), T_twist (twisting); -1 if absent.
   The law's fields come first (nlaw doubles); then, for every set of
   effects, the pair's separation l = x_i - x_j at the last step that
   stored it (geo): the step before a setup, whose force the setup returns
------------------------------------------------------------------------- */

static constexpr int GEO_SIZE = 3;

/* the elements of the law that carry per-pair history: the effects that switch each on and the
   doubles it stores. HistoryLayout::of() places them in this order and the batch kernel's
   columns (pair_lubrough_batch.h, ElementColumns) follow them: a new element is one struct
   here, its place in of(), and its columns */

struct NormalElement {    // gap state u, q = nu du/dt
  static constexpr int effects = LUBN;
  static constexpr int history = 2;

  /* the state (u, q) from the history hn (written back when the step updates), the
     lubrication and contact parts of the normal force; returns the true gap */
  static LUBROUGH_INLINE double step(const NormalParams &np, double un, double undot,
                                     const LawStep &step, double *hn, int touch, PairForces &o)
  {
    NormalState st;
    if (!touch) {
      if (un > np.hc)
        st = normal_first(np, un, undot);
      else {
        // a new pair already closer than h_c: start from the static balance of the springs
        st.u = first_contact_gap(np, un);
        st.q = np.nu * undot;
      }
      o.stats.nsub = 1;
    } else {
      st.u = hn[0];
      st.q = hn[1];
      if (step.update) o.stats = normal_step(np, un, step.dt, st);
    }
    if (!touch && un > np.hc) {
      o.fn_lub = 0.0;    // the first step of a new pair carries no force
      o.fn_con = 0.0;
    } else {
      o.fn_con = normal_contact_force(np, st);
      o.fn_lub = np.kn * (st.u - un) - o.fn_con;    // = -q/u, exact sum k_n (u - u_n)
    }
    if (step.update) {
      hn[0] = st.u;
      hn[1] = st.q;
    }
    return st.u;
  }
};

struct TangentialElement {    // tangential force F_t (friction spring and sliding dashpot)
  static constexpr int effects = FRICTION | LUBT;
  static constexpr int history = 3;

  /* the tangential force from the history ht (written back when the step updates) and its
     torques on i and j, given the normal element's results in o; FRIC: the Coulomb slider,
     LUBT: the sliding dashpot */
  template <bool FRIC, bool LUBT_ON>
  static LUBROUGH_INLINE void step(const LawSettings &s, const LawStep &step, const PairInput &in,
                                   const Vec3 &n, double rinv, double undot, double u, double *ht,
                                   int touch, PairForces &o)
  {
    const double dt = step.dt;
    const double radsum = in.ri + in.rj;
    const double un = in.un;
    o.ft = o.ftc = {0.0, 0.0, 0.0};
    const bool sliding_friction = FRIC && o.incontact;
    const double li = in.ri + 0.5 * un, lj = in.rj + 0.5 * un;
    if (step.update) {
      const Vec3 fprev = touch ? vec(ht) : Vec3{0.0, 0.0, 0.0};
      const Vec3 wsum = li * in.wi + lj * in.wj;
      // relative surface velocity of i with respect to j, translational part scaled to contact
      const Vec3 vt = (radsum * rinv) * (in.v - undot * n - cross(wsum, n));
      const double nut = LUBT_ON ? tangential_resistance(s, in.ri, in.rj, u) : 0.0;
      const Vec3 fp = rotate_into_plane(fprev, n);
      const auto res =
          tangential_step(fp, dt * vt, in.kt, nut, dt, sliding_friction, in.mu * o.fn_con);
      o.ft = res.f;
      if (sliding_friction) o.ftc = res.fc;
      store(ht, o.ft);
    } else if (touch) {
      // setup or single(): the stored force as it is, split by the Coulomb criterion
      o.ft = vec(ht);
      if (sliding_friction) {
        const double cap = in.mu * o.fn_con, fmag = norm(o.ft);
        o.ftc = (fmag <= cap) ? o.ft : (cap / fmag) * o.ft;
      }
    }
    o.fi = o.fi + o.ft;
    const Vec3 nxf = cross(n, o.ft);
    o.ti = -li * nxf;
    o.tj = -lj * nxf;
  }
};

/* what the rolling and twisting elements share over a step: the rotational spring, the
   relative rotation rate, its twisting part and ln(a/u) of their resistances */
struct RotationalRates {
  double krot;    // kroll k_t a^2
  Vec3 om;        // omega_j - omega_i
  double omw;     // om . n
  double lg;      // ln(a/u) (0 where the step does not update)
};

struct RollingElement {    // rolling torque M_roll
  static constexpr int effects = ROLL;
  static constexpr int history = 3;

  /* the rolling torque from the history hr (written back when the step updates) */
  static LUBROUGH_INLINE Vec3 step(const LawSettings &s, const LawStep &step, const Vec3 &n,
                                   double abar, double u, const RotationalRates &rr, double *hr,
                                   int touch)
  {
    const Vec3 mprev = touch ? vec(hr) : Vec3{0.0, 0.0, 0.0};
    if (!step.update) return mprev;
    const double c = rolling_coeff_log(s.rot_fac, abar, u, rr.lg);
    const Vec3 omr = rr.om - rr.omw * n;
    const Vec3 mp = rotate_into_plane(mprev, n);
    const Vec3 mr = maxwell_factor(c, rr.krot, step.dt) * (mp + (rr.krot * step.dt) * omr);
    store(hr, mr);
    return mr;
  }
};

struct TwistingElement {    // twisting torque T_twist
  static constexpr int effects = TWIST;
  static constexpr int history = 1;

  /* the twisting torque from the history htw (written back when the step updates) */
  static LUBROUGH_INLINE double step(const LawSettings &s, const LawStep &step, double abar,
                                     double u, const RotationalRates &rr, double *htw, int touch)
  {
    const double tprev = touch ? htw[0] : 0.0;
    if (!step.update) return tprev;
    const double c = twisting_coeff_log(s.rot_fac, abar, u, rr.lg);
    const double tw = maxwell_factor(c, rr.krot, step.dt) * (tprev + rr.krot * step.dt * rr.omw);
    htw[0] = tw;
    return tw;
  }
};

struct HistoryLayout {
  int u = -1, q = -1, ft = -1, mr = -1, tw = -1;
  int nlaw = 0;           // doubles the law reads and writes (the batch kernel moves these)
  int geo = 0;            // first of the GEO_SIZE doubles of the stored separation
  int size = GEO_SIZE;    // doubles per pair

  // the first double of element E where the effects switch it on (-1 if not); next advances
  template <class E> static constexpr int place(int effects, int &next)
  {
    if (!(effects & E::effects)) return -1;
    const int at = next;
    next += E::history;
    return at;
  }

  static constexpr HistoryLayout of(int effects)
  {
    HistoryLayout h;
    int next = 0;
    h.u = place<NormalElement>(effects, next);
    h.q = (h.u >= 0) ? h.u + 1 : -1;
    h.ft = place<TangentialElement>(effects, next);
    h.mr = place<RollingElement>(effects, next);
    h.tw = place<TwistingElement>(effects, next);
    h.nlaw = next;
    h.geo = next;
    h.size = next + GEO_SIZE;
    return h;
  }
  // the effects that decide the layout (contact alone stores the separation only)
  static int key(int effects) { return effects & (LUBN | FRICTION | LUBT | ROLL | TWIST); }
  // doubles per pair of the restart files of LubRough before the stored separation
  int legacy_size() const { return nlaw > 0 ? nlaw : 1; }
};

/* the parameters of a pair's normal element, contact: the asperity spring is on (the one
   builder: the force loops' PairLaw::normal_params with the effects fixed at compile time, the
   stable-step estimate's pair_normal_params with them read at run time; the batched law
   computes the same fields in its lanes) */

LUBROUGH_INLINE NormalParams normal_params(const LawSettings &s, const PairInput &in, bool contact)
{
  NormalParams np;
  np.kn = in.kn;
  np.keps = contact ? s.keps_ratio * in.kn : 0.0;
  np.hc = in.hc;
  np.theta = s.theta;
  np.umin = GAP_FLOOR * in.hc;
  np.nu = squeeze_resistance(s, in.ri, in.rj);
  return np;
}

template <int EFF> struct PairLaw {
  static constexpr bool lubn = EFF & LUBN;
  static constexpr bool contact = EFF & CONTACT;
  static constexpr bool fric = (EFF & FRICTION) && contact;
  static constexpr bool lubt = EFF & LUBT;
  static constexpr bool roll = EFF & ROLL;
  static constexpr bool twist = EFF & TWIST;
  static constexpr bool tangential = fric || lubt;
  static constexpr bool rot = roll || twist;
  static constexpr bool anylub = EFF & (LUBN | LUBT | ROLL | TWIST);

  /* the interaction range of a pair (undeformed gap), in length units */
  static LUBROUGH_INLINE double range(const LawSettings &s, double ri, double rj, double hc)
  {
    return anylub ? s.cut_lub * 0.5 * (ri + rj) : hc;
  }

  /* whether a pair interacts: undeformed gap below its range, or (normal lubrication) a pair
     still held deflected, u < 0.99 u_n, beyond it; never at r = 0 */
  static LUBROUGH_INLINE bool in_range(double r, double un, double range, int touch,
                                       const double *hist, const HistoryLayout &h)
  {
    bool inrange = un < range;
    if (lubn && !inrange && touch) inrange = hist[h.u] < KEEP_DEFLECTED * un;
    return inrange && r != 0.0;
  }

  /* in_range() for a pair whose r, un, radii and h_c are set */
  static LUBROUGH_INLINE bool interacts(const LawSettings &s, const HistoryLayout &h,
                                        const PairInput &in, int touch, const double *hist)
  {
    return in_range(in.r, in.un, range(s, in.ri, in.rj, in.hc), touch, hist, h);
  }

  /* the parameters of a pair's normal element (contact known at compile time) */
  static LUBROUGH_INLINE NormalParams normal_params(const LawSettings &s, const PairInput &in)
  {
    return LubRough::normal_params(s, in, contact);
  }

  /* the normal lubrication element (NormalElement::step) at its place in the history */
  static LUBROUGH_INLINE double normal_lub_element(const NormalParams &np, double un, double undot,
                                                   const LawStep &step, double *hist,
                                                   const HistoryLayout &h, int touch, PairForces &o)
  {
    return NormalElement::step(np, un, undot, step, &hist[h.u], touch, o);
  }

  /* the law of a pair in range (in_range() true). touch: the pair's history is set; it is set
     on return when the step updates */
  static LUBROUGH_INLINE void evaluate(const LawSettings &s, const HistoryLayout &h,
                                       const LawStep &step, const PairInput &in, double *hist,
                                       int &touch, PairForces &o)
  {
    const double r = in.r;
    const double radsum = in.ri + in.rj;
    const double un = in.un;
    const double abar = 0.5 * radsum;

    const double rinv = 1.0 / r;
    const Vec3 n = rinv * in.del;
    o.n = n;
    const double undot = dot(n, in.v);

    const NormalParams np = normal_params(s, in);

    // ---- normal element
    double u;
    o.stats = {0, 0, 0};
    if (lubn) {
      u = normal_lub_element(np, un, undot, step, hist, h, touch, o);
    } else {
      u = normal_gap_nolub(np, un);
      o.fn_lub = 0.0;
      o.fn_con = np.kn * (u - un);
    }
    o.u = u;
    o.incontact = contact && u < np.hc;
    o.collapsed = lubn && u < COLLAPSE_RATIO * np.hc;
    o.fi = (o.fn_lub + o.fn_con) * n;

    // ---- tangential element
    if (tangential)
      TangentialElement::step<fric, lubt>(s, step, in, n, rinv, undot, u, &hist[h.ft], touch, o);
    else
      o.ti = o.tj = {0.0, 0.0, 0.0};

    // ---- rotational elements: the rolling and twisting resistances share ln(a/u)
    if (rot) {
      RotationalRates rr;
      rr.krot = s.kroll * in.kt * abar * abar;
      rr.om = in.wj - in.wi;
      rr.omw = dot(rr.om, n);
      rr.lg = step.update ? gap_log(abar, u) : 0.0;
      Vec3 mr{0.0, 0.0, 0.0};
      double tw = 0.0;
      if (roll) mr = RollingElement::step(s, step, n, abar, u, rr, &hist[h.mr], touch);
      if (twist) tw = TwistingElement::step(s, step, abar, u, rr, &hist[h.tw], touch);
      const Vec3 mrot = mr + tw * n;
      o.ti = o.ti + mrot;
      o.tj = o.tj - mrot;
    }

    if (step.update) touch = 1;
  }
};

/* ----------------------------------------------------------------------
   the stiffness a pair's elements present over one time step dt (for the
   stable step of the explicit integrator): a spring k in series with a
   dashpot c, integrated implicitly, acts over a step as k d / (k + d) with
   d = c / dt (theta dt for the gap element), and as the full spring when
   the dashpot is stiff or (tangential) the contact sticks. A contact that
   slips (its stored tangential force at the Coulomb cap) has no friction
   spring engaged: the slider carries mu f_n whatever the tangential
   displacement, so only the spring in series with the tangential
   lubrication dashpot acts. u is the pair's true gap (its stored state,
   u_n for a pair not tracked yet).
   Effects are read from s.effects at run time: this is not the force loop.
------------------------------------------------------------------------- */

// relative tolerance of the Coulomb cap below which a stored tangential force counts as slipping
static constexpr double SLIP_TOLERANCE = 1.0e-9;

struct StepStiffness {
  double normal;        // along n (force / length)
  double tangential;    // at the contact point (force / length)
  double rotational;    // rolling / twisting springs (torque / angle)
};

/* the parameters of a pair's normal element with the effects read from s.effects at run time
   (PairLaw::normal_params is the force loop's, with the effects fixed at compile time) */

inline NormalParams pair_normal_params(const LawSettings &s, const PairInput &in)
{
  return normal_params(s, in, (s.effects & CONTACT) != 0);
}

/* the true gap the law would use for a pair in range: its stored state, the first-step gap of a
   pair not tracked yet, or the algebraic gap without normal lubrication */

inline double pair_gap(const LawSettings &s, const HistoryLayout &h, const PairInput &in, int touch,
                       const double *hist)
{
  const NormalParams np = pair_normal_params(s, in);
  if (!(s.effects & LUBN)) return normal_gap_nolub(np, in.un);
  if (touch) return hist[h.u];
  return (in.un > in.hc) ? in.un : first_contact_gap(np, in.un);
}

/* whether a tracked pair in contact slips: its stored tangential force (friction and, in slip,
   the lubrication dashpot in parallel with the slider) at or above the Coulomb cap mu k_eps
   (h_c - u) of its stored gap. A pair not tracked yet or without friction does not slip */

inline bool pair_slipping(const LawSettings &s, const HistoryLayout &h, const PairInput &in,
                          double u, int touch, const double *hist)
{
  if (!(s.effects & FRICTION) || !(s.effects & CONTACT) || !touch || u >= in.hc) return false;
  const double cap = in.mu * normal_contact_force(pair_normal_params(s, in), NormalState{u, 0.0});
  const double *f = &hist[h.ft];
  return std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) >= (1.0 - SLIP_TOLERANCE) * cap;
}

inline StepStiffness step_stiffness(const LawSettings &s, const PairInput &in, double u, double dt,
                                    bool slipping)
{
  const int e = s.effects;
  const bool incontact = (e & CONTACT) && u < in.hc;
  const NormalParams np = pair_normal_params(s, in);
  const double abar = 0.5 * (in.ri + in.rj);
  StepStiffness k{0.0, 0.0, 0.0};
  if (e & LUBN) {
    const double par = np.nu / (u * np.theta * dt) + (incontact ? np.keps : 0.0);
    k.normal = in.kn * par / (in.kn + par);
  } else if (incontact)
    k.normal = in.kn * np.keps / (in.kn + np.keps);
  if ((e & FRICTION) && incontact && !slipping)
    k.tangential = in.kt;
  else if (e & LUBT) {
    const double d = tangential_resistance(s, in.ri, in.rj, u) / dt;
    k.tangential = in.kt * d / (in.kt + d);
  }
  if (e & (ROLL | TWIST)) {
    const double krot = s.kroll * in.kt * abar * abar;
    const double lg = gap_log(abar, u);
    double c = 0.0;
    if (e & ROLL) c = rolling_coeff_log(s.rot_fac, abar, u, lg);
    if (e & TWIST) c = std::fmax(c, twisting_coeff_log(s.rot_fac, abar, u, lg));
    const double d = c / dt;
    k.rotational = krot * d / (krot + d);
  }
  return k;
}

/* what one pair adds to the stiffness per unit mass of a sphere of radius r: the normal spring,
   the tangential one at the contact point (1/m + r^2/I = 3.5/m) and the rotational ones on
   I = 0.4 m r^2; the sphere's stable step is then about sqrt(m / K), K the sum over its pairs */

inline double sphere_stiffness(const StepStiffness &k, double r)
{
  return k.normal + 3.5 * k.tangential + 2.5 * k.rotational / (r * r);
}

}    // namespace LubRough

#endif
