/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Lubricated rough contacts (Chevremont, Chareyre & Bodiguel): implicit
   normal lubrication regularised by asperity contact, Coulomb friction
   spring, tangential, rolling and twisting lubrication, per-pair history.
------------------------------------------------------------------------- */

#include "pair_lubrough.h"

#include "atom.h"
#include "citeme.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include "lubrough_law.h"

#include <array>
#include <cmath>
#include <cstring>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using LubRough::Vec3;

static constexpr double KEEP_DEFLECTED = 0.99;    // keep a pair beyond the range while u < 0.99 u_n
static constexpr double COLLAPSE_RATIO = 0.01;    // u < 0.01 h_c counts as a collapsed gap
static constexpr double FIRST_GAP_FLOOR = 0.01;    // a new pair starts at u >= 0.01 h_c
static constexpr double DT_SAFETY = 0.4;           // Gershgorin bound for 12 contacts, Verlet
static constexpr double BIG = 1.0e300;

static const char cite_pair_lubrough[] =
    "pair lubrough command: doi:10.1016/j.powtec.2019.12.051\n\n"
    "@Article{Chevremont2020,\n"
    " author = {W. Chèvremont and B. Chareyre and H. Bodiguel},\n"
    " title = {Lubricated contact model for numerical simulations of suspensions},\n"
    " journal = {Powder Technology},\n"
    " year = 2020,\n"
    " volume = 372,\n"
    " pages = {600--610}\n"
    "}\n\n";

namespace {

// everything a pair's law needs, gathered once per pair
struct PairOut {
  double fn_lub, fn_con;    // normal parts on i, positive = repulsive
  Vec3 ft, ftc;             // tangential force on i and its contact part
  Vec3 mr;                  // rolling torque on i
  double tw;                // twisting torque on i along n
  double u;                 // true gap
  double r;                 // centre distance
  Vec3 n;                   // unit normal (x_i - x_j)/r
  int nsub, fallback, incontact, collapsed, floored;
};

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

/* add l (x) f of one part of a pair's force to the split virial w (weight wgt, as ev_tally_xyz
   does globally) and, when vs is given, half of it to each owned atom's per-atom split */

LUBROUGH_INLINE void tally_split(double (*w)[9], double **vs, int i, int j, bool jown, double wgt,
                                 const double *l, int part, const Vec3 &fpart)
{
  const double fp[3] = {fpart.x, fpart.y, fpart.z};
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) w[part][3 * a + b] += wgt * l[a] * fp[b];
  if (vs) {
    double *vi = &vs[i][9 * part];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) vi[3 * a + b] += 0.5 * l[a] * fp[b];
    if (jown) {
      double *vj = &vs[j][9 * part];
      for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) vj[3 * a + b] += 0.5 * l[a] * fp[b];
    }
  }
}

/* the diagnostic counters of pvector (pairs, contacts, extra sub-steps, fallbacks, collapsed,
   floored) and the smallest u/h_c */

LUBROUGH_INLINE void count_pair(double *cnt, double &umin, const PairOut &o, double wgt, double hc,
                                bool lubn)
{
  cnt[0] += wgt;
  if (o.incontact) cnt[1] += wgt;
  cnt[2] += wgt * (o.nsub > 1 ? o.nsub - 1 : 0);
  cnt[3] += wgt * o.fallback;
  if (o.collapsed) cnt[4] += wgt;
  if (o.floored) cnt[5] += wgt;
  if (lubn && (umin == 0.0 || o.u / hc < umin)) umin = o.u / hc;
}

}    // namespace

/* ---------------------------------------------------------------------- */

PairLubrough::PairLubrough(LAMMPS *lmp) :
    Pair(lmp), kn_in(nullptr), kt_in(nullptr), mu_in(nullptr), eps_in(nullptr), kn_mode(nullptr),
    kt_mode(nullptr), kn_side(nullptr), kt_val(nullptr), mu_val(nullptr), eps_side(nullptr),
    cutsq_pair(nullptr), kn_e(nullptr), kt_ratio(nullptr), onerad(nullptr), maxrad(nullptr),
    fix_history(nullptr), fix_dummy(nullptr), peratom_split(0), vsplit(nullptr), vsplit_step(-1),
    nmax_split(0)
{
  single_enable = 1;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  size_history = 1;
  beyond_contact = 1;
  nondefault_history_transfer = 1;
  single_extra = 6;
  comm_reverse = NSTRESS;
  svector = new double[single_extra];

  nextra = NSTRESS + NCOUNT;
  pvector = new double[nextra];
  for (int m = 0; m < nextra; m++) pvector[m] = 0.0;
  std::memset(wsplit, 0, sizeof(wsplit));

  eta = 0.0;
  cut_lub = 2.0;
  theta = 0.55;
  keps_ratio = 1.0;
  kroll = 1.0;
  effects = LUBN | CONTACT | FRICTION | LUBT | ROLL | TWIST;
  exact_radius = 0;
  plain_kernel = 0;
  h_u = h_q = h_ft = h_mr = h_tw = -1;
  history_layout = -1;
  umin_ratio = 0.0;
  ncollapse_run = nfloor_run = 0;
  dt_warned = 0;
  dt_check = 0;

  // a deterministic ID keeps the history fix restartable; instance_me separates hybrid instances
  history_id = "NEIGH_HISTORY_LUBROUGH" + std::to_string(instance_me);
  fix_dummy = dynamic_cast<FixDummy *>(modify->add_fix(history_id + "_DUMMY all DUMMY"));

  if (lmp->citeme) lmp->citeme->add(cite_pair_lubrough);
}

/* ---------------------------------------------------------------------- */

PairLubrough::~PairLubrough()
{
  delete[] svector;
  delete[] pvector;
  pvector = nullptr;
  memory->destroy(vsplit);

  if (modify->nfix) {
    if (!fix_history)
      modify->delete_fix(history_id + "_DUMMY");
    else
      modify->delete_fix(history_id);
  }

  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(kn_in);
    memory->destroy(kt_in);
    memory->destroy(mu_in);
    memory->destroy(eps_in);
    memory->destroy(kn_mode);
    memory->destroy(kt_mode);
    memory->destroy(kn_side);
    memory->destroy(kt_val);
    memory->destroy(mu_val);
    memory->destroy(eps_side);
    memory->destroy(cutsq_pair);
    memory->destroy(kn_e);
    memory->destroy(kt_ratio);
    delete[] onerad;
    delete[] maxrad;
  }
}

/* ----------------------------------------------------------------------
   the compiled kernels, one per set of active effects
------------------------------------------------------------------------- */

template <int... I>
static std::array<PairLubrough::KernelFn, sizeof...(I)>
make_kernels(std::integer_sequence<int, I...>)
{
  return {{&PairLubrough::eval<I>...}};
}

static const auto kernel_table =
    make_kernels(std::make_integer_sequence<int, 1 << PairLubrough::NEFFECTS>{});

/* ---------------------------------------------------------------------- */

void PairLubrough::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  std::memset(wsplit, 0, sizeof(wsplit));
  for (int m = NSTRESS; m < nextra; m++) pvector[m] = 0.0;

  if (dt_check && domain->deform_flag && !domain->deform_vremap && comm->me == 0 &&
      (domain->h_rate[3] != 0.0 || domain->h_rate[4] != 0.0 || domain->h_rate[5] != 0.0))
    error->warning(FLERR,
                   "Fix deform shears the box without 'remap v': particles crossing the "
                   "sheared boundary get no Lees-Edwards velocity jump; pair lubrough expects "
                   "'remap v'");
  if (dt_check) {
    // once per init: the explicit integrator's stable step, from the stiffest spring and the
    // lightest sphere (the implicit lubrication elements never limit it)
    dt_check = 0;
    double kmax, mmin;
    const double dtstable = stable_timestep(kmax, mmin);
    if (comm->me == 0 && dtstable > 0.0) {
      utils::logmesg(lmp,
                     "Pair lubrough: estimated stable time step {:.6g} (stiffest spring {:.6g}, "
                     "lightest sphere mass {:.6g}); time step in use {:.6g}\n",
                     dtstable, kmax, mmin, update->dt);
      if (update->dt > dtstable * (1.0 + 1.0e-6) && !dt_warned) {
        error->warning(FLERR,
                       "Pair lubrough: the time step {} exceeds the estimated stable step {}",
                       update->dt, dtstable);
        dt_warned = 1;
      }
    }
  }

  if (peratom_split) {
    if (atom->nmax > nmax_split) {
      memory->destroy(vsplit);
      nmax_split = atom->nmax;
      memory->create(vsplit, nmax_split, NSTRESS, "pair:vsplit");
    }
    const int n = force->newton_pair ? atom->nlocal + atom->nghost : atom->nlocal;
    if (n > 0) std::memset(&vsplit[0][0], 0, sizeof(double) * n * NSTRESS);
  }

  if (neighbor->ago == 0) check_box_width();

  if (plain_kernel)
    eval_plain(update->setupflag == 0);
  else
    (this->*kernel_table[effects])(update->setupflag == 0);

  if (peratom_split) {
    if (force->newton_pair) comm->reverse_comm(this);
    vsplit_step = update->ntimestep;
  }

  double *p = pvector;
  for (int k = 0; k < NPART; k++)
    for (int m = 0; m < 9; m++) *p++ = wsplit[k][m];
}

/* ----------------------------------------------------------------------
   the law for one pair, templated on the active effects.
   hist/touch: the pair's history; update = 0 in setup and single():
   stored states are used as they are, nothing is written.
------------------------------------------------------------------------- */

namespace {

struct PairIn {
  Vec3 del, v, wi, wj;    // x_i - x_j, v_i - v_j, omega_i, omega_j
  double r, un;           // centre distance |del| and undeformed gap r - r_i - r_j
  double ri, rj;
  double kn, kt, mu, hc;
};

/* the parameters of a pair's normal element (mean-radius or exact two-sphere squeeze term) */

LUBROUGH_INLINE LubRough::NormalParams normal_params(double kn, double hc, double ri, double rj,
                                                     double eta, double theta, double keps_ratio,
                                                     bool contact, int exact)
{
  LubRough::NormalParams np;
  np.kn = kn;
  np.keps = contact ? keps_ratio * kn : 0.0;
  np.hc = hc;
  np.theta = theta;
  np.umin = LubRough::GAP_FLOOR * hc;
  const double radsum = ri + rj;
  if (exact) {
    const double rstar = ri * rj / radsum;
    np.nu = 6.0 * LubRough::PI * eta * rstar * rstar;
  } else
    np.nu = LubRough::squeeze_coeff(eta, 0.5 * radsum);
  return np;
}

/* the normal lubrication element of a pair in range: its state (u, q) from the history at
   hu, hq (written back when update), the lubrication and contact parts of the normal force and
   the solver statistics into o; returns the true gap u */

LUBROUGH_INLINE double normal_lub_element(const LubRough::NormalParams &np, double un, double undot,
                                          double dt, double *hu, double *hq, int touch, int update,
                                          PairOut &o)
{
  LubRough::NormalState s;
  if (!touch) {
    if (un > np.hc)
      s = LubRough::normal_first(np, un, undot);
    else {
      // a new pair already closer than h_c: start from the static balance of the springs
      const double ueq = LubRough::normal_gap_nolub(np, un);
      s.u = (ueq > FIRST_GAP_FLOOR * np.hc) ? ueq : FIRST_GAP_FLOOR * np.hc;
      s.q = np.nu * undot;
    }
    o.nsub = 1;
  } else {
    s.u = *hu;
    s.q = *hq;
    if (update) {
      const auto stats = LubRough::normal_step(np, un, dt, s);
      o.nsub = stats.nsub;
      o.fallback = stats.fallback;
      o.floored = stats.floored;
    }
  }
  if (!touch && un > np.hc) {
    o.fn_lub = 0.0;    // the first step of a new pair carries no force
    o.fn_con = 0.0;
  } else {
    o.fn_con = LubRough::normal_contact_force(np, s);
    o.fn_lub = np.kn * (s.u - un) - o.fn_con;    // = -q/u, exact sum k_n (u - u_n)
  }
  if (update) {
    *hu = s.u;
    *hq = s.q;
  }
  return s.u;
}

/* whether a pair interacts: undeformed gap un below its range, or (normal lubrication) a pair
   still held deflected, u < 0.99 u_n, beyond it; never at r = 0 */

LUBROUGH_INLINE bool in_range(double r, double un, double range, bool lubn, int touch,
                              const double *hist, int h_u)
{
  bool inrange = un < range;
  if (lubn && !inrange && touch) inrange = hist[h_u] < KEEP_DEFLECTED * un;
  return inrange && r != 0.0;
}

/* the law of a pair in range (in_range true; in.r, in.un set) */

template <int EFF>
LUBROUGH_INLINE bool pair_law(const PairIn &in, double eta, double cut_lub, double theta,
                              double keps_ratio, double kroll, int exact, double dt, int h_u,
                              int h_q, int h_ft, int h_mr, int h_tw, double *hist, int &touch,
                              int update, PairOut &o)
{
  constexpr bool lubn = EFF & PairLubrough::LUBN;
  constexpr bool contact = EFF & PairLubrough::CONTACT;
  constexpr bool fric = (EFF & PairLubrough::FRICTION) && contact;
  constexpr bool lubt = EFF & PairLubrough::LUBT;
  constexpr bool roll = EFF & PairLubrough::ROLL;
  constexpr bool twist = EFF & PairLubrough::TWIST;
  constexpr bool tangential = fric || lubt;

  const double r = in.r;
  const double radsum = in.ri + in.rj;
  const double un = in.un;
  const double abar = 0.5 * radsum;

  const double rinv = 1.0 / r;
  const Vec3 n = rinv * in.del;
  o.r = r;
  o.n = n;
  const double undot = dot(n, in.v);

  const LubRough::NormalParams np =
      normal_params(in.kn, in.hc, in.ri, in.rj, eta, theta, keps_ratio, contact, exact);

  // ---- normal element
  double u;
  o.nsub = o.fallback = o.floored = 0;
  if (lubn) {
    u = normal_lub_element(np, un, undot, dt, hist + h_u, hist + h_q, touch, update, o);
  } else {
    u = LubRough::normal_gap_nolub(np, un);
    o.fn_lub = 0.0;
    o.fn_con = np.kn * (u - un);
  }
  o.u = u;
  o.incontact = contact && u < np.hc;
  o.collapsed = lubn && u < COLLAPSE_RATIO * np.hc;

  // ---- tangential element
  o.ft = o.ftc = {0.0, 0.0, 0.0};
  if (tangential) {
    const bool sliding_friction = fric && o.incontact;
    if (update) {
      const Vec3 fprev = touch ? vec(&hist[h_ft]) : Vec3{0.0, 0.0, 0.0};
      const double li = in.ri + 0.5 * un, lj = in.rj + 0.5 * un;
      const Vec3 wsum = li * in.wi + lj * in.wj;
      // relative surface velocity of i with respect to j, translational part scaled to contact
      const Vec3 vt = (radsum * rinv) * (in.v - undot * n - cross(wsum, n));
      double nut = 0.0;
      if (lubt) {
        nut = LubRough::tangential_coeff(eta, abar, u);
        if (exact) {
          const double lam = in.rj / in.ri;
          const double g2ya = 4.0 * lam * (2.0 + lam + 2.0 * lam * lam) /
              (15.0 * (1.0 + lam) * (1.0 + lam) * (1.0 + lam));
          nut *= 6.0 * in.ri * g2ya / abar;
        }
      }
      const Vec3 fp = LubRough::rotate_into_plane(fprev, n);
      const auto res = LubRough::tangential_step(fp, dt * vt, in.kt, nut, dt, sliding_friction,
                                                 in.mu * o.fn_con);
      o.ft = res.f;
      if (sliding_friction) o.ftc = res.fc;
      store(&hist[h_ft], o.ft);
    } else if (touch) {
      // setup or single(): the stored force as it is, split by the Coulomb criterion
      o.ft = vec(&hist[h_ft]);
      if (sliding_friction) {
        const double cap = in.mu * o.fn_con, fmag = norm(o.ft);
        o.ftc = (fmag <= cap) ? o.ft : (cap / fmag) * o.ft;
      }
    }
  }

  // ---- rotational elements
  o.mr = {0.0, 0.0, 0.0};
  o.tw = 0.0;
  if (roll || twist) {
    const double krot = kroll * in.kt * abar * abar;
    const Vec3 om = in.wj - in.wi;
    const double omw = dot(om, n);
    if (roll) {
      const Vec3 mprev = touch ? vec(&hist[h_mr]) : Vec3{0.0, 0.0, 0.0};
      if (update) {
        const double c = LubRough::rolling_coeff(eta, abar, u);
        const Vec3 omr = om - omw * n;
        const Vec3 mp = LubRough::rotate_into_plane(mprev, n);
        o.mr = LubRough::maxwell_factor(c, krot, dt) * (mp + (krot * dt) * omr);
        store(&hist[h_mr], o.mr);
      } else
        o.mr = mprev;
    }
    if (twist) {
      const double tprev = touch ? hist[h_tw] : 0.0;
      if (update) {
        const double c = LubRough::twisting_coeff(eta, abar, u);
        o.tw = LubRough::maxwell_factor(c, krot, dt) * (tprev + krot * dt * omw);
        hist[h_tw] = o.tw;
      } else
        o.tw = tprev;
    }
  }

  if (update) touch = 1;
  return true;
}

}    // namespace

/* ----------------------------------------------------------------------
   the coefficients of a pair from its types and radii (E per atom, eps per surface)
------------------------------------------------------------------------- */

inline double PairLubrough::pair_kn(int itype, int jtype, double ri, double rj) const
{
  if (kn_e[itype][jtype]) {
    const double ei = kn_side[itype][jtype] * ri, ej = kn_side[jtype][itype] * rj;
    return 2.0 * ei * ej / (ei + ej);
  }
  return kn_side[itype][jtype];
}

inline double PairLubrough::pair_hc(int itype, int jtype, double ri, double rj) const
{
  return eps_side[itype][jtype] * ri + eps_side[jtype][itype] * rj;
}

template <class In> inline void PairLubrough::fill_coeffs(In &in, int itype, int jtype) const
{
  in.kn = pair_kn(itype, jtype, in.ri, in.rj);
  in.kt = kt_ratio[itype][jtype] ? kt_val[itype][jtype] * in.kn : kt_val[itype][jtype];
  in.mu = mu_val[itype][jtype];
  in.hc = pair_hc(itype, jtype, in.ri, in.rj);
}

/* ---------------------------------------------------------------------- */

template <int EFF> void PairLubrough::eval(int history_update)
{
  constexpr bool lubn = EFF & LUBN;
  constexpr bool anylub = EFF & (LUBN | LUBT | ROLL | TWIST);
  constexpr bool tangential = (EFF & (FRICTION | LUBT)) && ((EFF & CONTACT) || (EFF & LUBT));
  constexpr bool rot = EFF & (ROLL | TWIST);

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double dt = update->dt;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  double w[NPART][9];
  std::memset(w, 0, sizeof(w));
  double **vs = peratom_split ? vsplit : nullptr;
  double cnt[NCOUNT] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double umin = umin_ratio;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      double *hist = &allhistory[size_history * jj];

      // cheap rejection before anything else
      const double l[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double radsum = radius[i] + radius[j];
      if (l[0] * l[0] + l[1] * l[1] + l[2] * l[2] >= cutsq_pair[itype][jtype] * radsum * radsum &&
          !(lubn && touch[jj])) {
        if (touch[jj]) {
          touch[jj] = 0;
          for (int m = 0; m < size_history; m++) hist[m] = 0.0;
        }
        continue;
      }
      PairIn in;
      in.ri = radius[i];
      in.rj = radius[j];
      in.r = std::sqrt(l[0] * l[0] + l[1] * l[1] + l[2] * l[2]);
      in.un = in.r - radsum;
      if (!in_range(in.r, in.un,
                    anylub ? cut_lub * 0.5 * radsum : pair_hc(itype, jtype, in.ri, in.rj), lubn,
                    touch[jj], hist, h_u)) {
        if (touch[jj]) {
          touch[jj] = 0;
          for (int m = 0; m < size_history; m++) hist[m] = 0.0;
        }
        continue;
      }
      in.del = {l[0], l[1], l[2]};
      in.v = {v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
      if (tangential || rot) {
        in.wi = vec(omega[i]);
        in.wj = vec(omega[j]);
      }
      // only what the active effects read: k_t for the tangential and rotational springs, mu
      // for friction
      in.kn = pair_kn(itype, jtype, in.ri, in.rj);
      in.hc = pair_hc(itype, jtype, in.ri, in.rj);
      if (tangential || rot)
        in.kt = kt_ratio[itype][jtype] ? kt_val[itype][jtype] * in.kn : kt_val[itype][jtype];
      if (EFF & FRICTION) in.mu = mu_val[itype][jtype];

      PairOut o;
      int t = touch[jj];
      pair_law<EFF>(in, eta, cut_lub, theta, keps_ratio, kroll, exact_radius, dt, h_u, h_q, h_ft,
                    h_mr, h_tw, hist, t, history_update, o);
      touch[jj] = t;

      const double r = o.r;
      const Vec3 &n = o.n;
      const double fn = o.fn_lub + o.fn_con;
      Vec3 fi = fn * n;
      if (tangential) fi = fi + o.ft;

      f[i][0] += fi.x;
      f[i][1] += fi.y;
      f[i][2] += fi.z;
      const double un = r - radsum;
      Vec3 ti{0.0, 0.0, 0.0}, tj{0.0, 0.0, 0.0};
      if (tangential) {
        const Vec3 nxf = cross(n, o.ft);
        ti = -(in.ri + 0.5 * un) * nxf;
        tj = -(in.rj + 0.5 * un) * nxf;
      }
      if (rot) {
        const Vec3 mrot = o.mr + o.tw * n;
        ti = ti + mrot;
        tj = tj - mrot;
      }
      if (tangential || rot) {
        torque[i][0] += ti.x;
        torque[i][1] += ti.y;
        torque[i][2] += ti.z;
      }
      const bool jown = newton_pair || j < nlocal;
      if (jown) {
        f[j][0] -= fi.x;
        f[j][1] -= fi.y;
        f[j][2] -= fi.z;
        if (tangential || rot) {
          torque[j][0] += tj.x;
          torque[j][1] += tj.y;
          torque[j][2] += tj.z;
        }
      }

      // split virial l (x) f per part, weighted as ev_tally_xyz does globally
      const double wgt = jown ? 1.0 : 0.5;
      if (EFF & CONTACT) tally_split(w, vs, i, j, jown, wgt, l, CONTACT_NORMAL, o.fn_con * n);
      if (lubn) tally_split(w, vs, i, j, jown, wgt, l, LUB_NORMAL, o.fn_lub * n);
      if (tangential) {
        tally_split(w, vs, i, j, jown, wgt, l, CONTACT_TANGENTIAL, o.ftc);
        tally_split(w, vs, i, j, jown, wgt, l, LUB_TANGENTIAL, o.ft - o.ftc);
      }
      count_pair(cnt, umin, o, wgt, in.hc, lubn);

      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fi.x, fi.y, fi.z, in.del.x, in.del.y,
                     in.del.z);
    }
  }

  accumulate(w, cnt, umin, history_update);
}

/* ----------------------------------------------------------------------
   a kernel's rank-local sums into the split virial, the counters of pvector
   and the run's diagnostics
------------------------------------------------------------------------- */

void PairLubrough::accumulate(const double (*w)[9], const double *cnt, double umin,
                              int history_update)
{
  for (int k = 0; k < NPART; k++)
    for (int m = 0; m < 9; m++) wsplit[k][m] += w[k][m];
  for (int m = 0; m < NCOUNT; m++) pvector[NSTRESS + m] += cnt[m];
  umin_ratio = umin;
  if (history_update) {
    ncollapse_run += cnt[4];
    nfloor_run += cnt[5];
  }
}

/* ----------------------------------------------------------------------
   the plain kernel (pair_style lubrough ... kernel plain): normal lubrication
   and asperity contact written out with none of the other effects' code; the
   reference that the generic kernel with those effects off is measured
   against (bench/run.py effects). Same forces, virial split and counters.
------------------------------------------------------------------------- */

void PairLubrough::eval_plain(int history_update)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double *radius = atom->radius;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const double dt = update->dt;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  double w[NPART][9];
  std::memset(w, 0, sizeof(w));
  double **vs = peratom_split ? vsplit : nullptr;
  double cnt[NCOUNT] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double umin = umin_ratio;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int itype = type[i];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const int jtype = type[j];
      double *hist = &allhistory[size_history * jj];
      const double l[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double ri = radius[i], rj = radius[j], radsum = ri + rj;
      const double rsq = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
      bool inrange = rsq < cutsq_pair[itype][jtype] * radsum * radsum || touch[jj];
      double r = 0.0, un = 0.0;
      if (inrange) {
        r = std::sqrt(rsq);
        un = r - radsum;
        inrange = in_range(r, un, cut_lub * 0.5 * radsum, true, touch[jj], hist, h_u);
      }
      if (!inrange) {
        if (touch[jj]) {
          touch[jj] = 0;
          for (int m = 0; m < size_history; m++) hist[m] = 0.0;
        }
        continue;
      }

      const Vec3 n = (1.0 / r) * Vec3{l[0], l[1], l[2]};
      const Vec3 dv{v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
      const double hc = pair_hc(itype, jtype, ri, rj);
      const LubRough::NormalParams np = normal_params(pair_kn(itype, jtype, ri, rj), hc, ri, rj,
                                                      eta, theta, keps_ratio, true, exact_radius);
      PairOut o;
      o.nsub = o.fallback = o.floored = 0;
      o.u = normal_lub_element(np, un, dot(n, dv), dt, hist + h_u, hist + h_q, touch[jj],
                               history_update, o);
      if (history_update) touch[jj] = 1;
      o.incontact = o.u < hc;
      o.collapsed = o.u < COLLAPSE_RATIO * hc;

      const Vec3 fi = (o.fn_lub + o.fn_con) * n;
      f[i][0] += fi.x;
      f[i][1] += fi.y;
      f[i][2] += fi.z;
      const bool jown = newton_pair || j < nlocal;
      if (jown) {
        f[j][0] -= fi.x;
        f[j][1] -= fi.y;
        f[j][2] -= fi.z;
      }
      const double wgt = jown ? 1.0 : 0.5;
      tally_split(w, vs, i, j, jown, wgt, l, CONTACT_NORMAL, o.fn_con * n);
      tally_split(w, vs, i, j, jown, wgt, l, LUB_NORMAL, o.fn_lub * n);
      count_pair(cnt, umin, o, wgt, hc, true);
      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fi.x, fi.y, fi.z, l[0], l[1], l[2]);
    }
  }

  accumulate(w, cnt, umin, history_update);
}

/* ----------------------------------------------------------------------
   allocate all arrays
------------------------------------------------------------------------- */

void PairLubrough::allocate()
{
  allocated = 1;
  const int n = atom->ntypes + 1;

  memory->create(setflag, n, n, "pair:setflag");
  for (int i = 1; i < n; i++)
    for (int j = i; j < n; j++) setflag[i][j] = 0;
  memory->create(cutsq, n, n, "pair:cutsq");
  memory->create(kn_in, n, n, "pair:kn_in");
  memory->create(kt_in, n, n, "pair:kt_in");
  memory->create(mu_in, n, n, "pair:mu_in");
  memory->create(eps_in, n, n, "pair:eps_in");
  memory->create(kn_mode, n, n, "pair:kn_mode");
  memory->create(kt_mode, n, n, "pair:kt_mode");
  memory->create(kn_side, n, n, "pair:kn_side");
  memory->create(kt_val, n, n, "pair:kt_val");
  memory->create(mu_val, n, n, "pair:mu_val");
  memory->create(eps_side, n, n, "pair:eps_side");
  memory->create(cutsq_pair, n, n, "pair:cutsq_pair");
  memory->create(kn_e, n, n, "pair:kn_e");
  memory->create(kt_ratio, n, n, "pair:kt_ratio");
  onerad = new double[n];
  maxrad = new double[n];
}

/* ----------------------------------------------------------------------
   global settings: pair_style lubrough eta keyword value ...
------------------------------------------------------------------------- */

void PairLubrough::settings(int narg, char **arg)
{
  if (narg < 1) utils::missing_cmd_args(FLERR, "pair_style lubrough", error);

  // parse and check everything first: a rejected command leaves the pair style as it was.
  // A repeated pair_style command starts again from the defaults.
  double n_cut = 2.0, n_theta = 0.55, n_keps = 1.0, n_kroll = 1.0;
  int n_effects = LUBN | CONTACT | FRICTION | LUBT | ROLL | TWIST, n_exact = 0, n_plain = 0;

  const double n_eta = utils::numeric(FLERR, arg[0], false, lmp);
  if (n_eta <= 0.0)
    error->all(FLERR, "Pair style lubrough viscosity eta must be > 0, got {}", n_eta);

  int iarg = 1;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_style lubrough " + kw, error);
    const std::string val = arg[iarg + 1];
    int bit = 0;
    if (kw == "normal")
      bit = LUBN;
    else if (kw == "contact")
      bit = CONTACT;
    else if (kw == "friction")
      bit = FRICTION;
    else if (kw == "tangential")
      bit = LUBT;
    else if (kw == "rolling")
      bit = ROLL;
    else if (kw == "twisting")
      bit = TWIST;
    if (bit) {
      if (utils::logical(FLERR, val, false, lmp))
        n_effects |= bit;
      else
        n_effects &= ~bit;
    } else if (kw == "radius") {
      if (val == "mean")
        n_exact = 0;
      else if (val == "exact")
        n_exact = 1;
      else
        error->all(FLERR, "Pair style lubrough radius must be 'mean' or 'exact', got '{}'", val);
    } else if (kw == "kernel") {
      if (val == "generic")
        n_plain = 0;
      else if (val == "plain")
        n_plain = 1;
      else
        error->all(FLERR, "Pair style lubrough kernel must be 'generic' or 'plain', got '{}'", val);
    } else if (kw == "cutoff" || kw == "theta" || kw == "keps" || kw == "kroll") {
      const double x = utils::numeric(FLERR, val, false, lmp);
      if (kw == "cutoff") {
        if (x <= 0.0)
          error->all(FLERR,
                     "Pair style lubrough cutoff must be > 0 (in units of the mean radius), got {}",
                     x);
        n_cut = x;
      } else if (kw == "theta") {
        if (x <= 0.0 || x > 1.0)
          error->all(FLERR, "Pair style lubrough theta must be in (0,1], got {}", x);
        n_theta = x;
      } else if (kw == "keps") {
        if (x <= 0.0)
          error->all(FLERR,
                     "Pair style lubrough keps (asperity stiffness / k_n) must be > 0, got {}", x);
        n_keps = x;
      } else {
        if (x <= 0.0) error->all(FLERR, "Pair style lubrough kroll must be > 0, got {}", x);
        n_kroll = x;
      }
    } else
      error->all(FLERR, "Unknown pair_style lubrough keyword '{}'", kw);
    iarg += 2;
  }

  if ((n_effects & (LUBT | ROLL | TWIST)) && !(n_effects & LUBN))
    error->all(FLERR,
               "Pair style lubrough: tangential, rolling and twisting lubrication use the gap "
               "of the normal lubrication element; switch them off or keep 'normal yes'");
  if ((n_effects & FRICTION) && !(n_effects & CONTACT))
    error->all(FLERR,
               "Pair style lubrough: friction acts only in asperity contact; use 'friction no' "
               "with 'contact no'");
  if (n_effects == 0)
    error->all(FLERR, "Pair style lubrough: all effects are switched off; nothing to compute");
  if (n_plain && n_effects != (LUBN | CONTACT))
    error->all(FLERR,
               "Pair style lubrough: kernel plain computes normal lubrication and asperity "
               "contact only; add 'friction no tangential no rolling no twisting no' (and keep "
               "'normal yes contact yes') or use 'kernel generic'");

  // accepted
  eta = n_eta;
  cut_lub = n_cut;
  theta = n_theta;
  keps_ratio = n_keps;
  kroll = n_kroll;
  effects = n_effects;
  exact_radius = n_exact;
  plain_kernel = n_plain;

  const int old_layout = history_layout;
  set_history_layout();
  if (fix_history && history_layout != old_layout) {
    // new effects, new history layout: replace the history fix in place (its position in the fix
    // list must stay before fix deform); the per-pair states start afresh.
    // add_fix() with an existing ID and style replaces that fix in its slot
    if (comm->me == 0)
      error->warning(FLERR,
                     "Pair style lubrough: the active effects changed the per-pair history "
                     "layout; the stored pair states are reset");
    fix_history = dynamic_cast<FixNeighHistory *>(modify->add_fix(
        history_id + " all NEIGH_HISTORY/LUBROUGH " + std::to_string(size_history), 1));
    fix_history->pair = this;
  }
}

/* ----------------------------------------------------------------------
   history layout for the active effects: u, q (normal lubrication), F_t
   (friction or tangential lubrication), M_roll (rolling), T_twist (twisting)
------------------------------------------------------------------------- */

void PairLubrough::set_history_layout()
{
  int next = 0;
  h_u = h_q = h_ft = h_mr = h_tw = -1;
  if (effects & LUBN) {
    h_u = next++;
    h_q = next++;
  }
  if (effects & (FRICTION | LUBT)) {
    h_ft = next;
    next += 3;
  }
  if (effects & ROLL) {
    h_mr = next;
    next += 3;
  }
  if (effects & TWIST) h_tw = next++;
  size_history = next > 0 ? next : 1;
  history_layout = effects & (LUBN | FRICTION | LUBT | ROLL | TWIST);
}

/* ----------------------------------------------------------------------
   pair_coeff I J keyword value ...
------------------------------------------------------------------------- */

void PairLubrough::coeff(int narg, char **arg)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "pair_coeff lubrough", error);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  double kn = -1.0, kt = 0.5, mu = 0.5, eps = 1.0e-3;
  int knm = -1, ktm = 1, ktgiven = 0;
  int iarg = 2;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff lubrough " + kw, error);
    const double val = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (kw == "kn" || kw == "E") {
      if (knm >= 0)
        error->all(FLERR, "Pair_coeff lubrough: give the normal stiffness once (kn or E)");
      if (val <= 0.0) error->all(FLERR, "Pair_coeff lubrough {} must be > 0, got {}", kw, val);
      kn = val;
      knm = (kw == "E") ? 1 : 0;
    } else if (kw == "kt" || kw == "ktratio") {
      if (ktgiven)
        error->all(FLERR,
                   "Pair_coeff lubrough: give the tangential stiffness once (kt or ktratio)");
      ktgiven = 1;
      if (val <= 0.0) error->all(FLERR, "Pair_coeff lubrough {} must be > 0, got {}", kw, val);
      kt = val;
      ktm = (kw == "ktratio") ? 1 : 0;
    } else if (kw == "mu") {
      if (val < 0.0)
        error->all(FLERR, "Pair_coeff lubrough friction coefficient mu must be >= 0, got {}", val);
      mu = val;
    } else if (kw == "eps") {
      if (val <= 0.0)
        error->all(FLERR, "Pair_coeff lubrough roughness eps must be > 0, got {}", val);
      eps = val;
    } else
      error->all(
          FLERR,
          "Unknown pair_coeff lubrough keyword '{}' (expected kn, E, kt, ktratio, mu or eps)", kw);
    iarg += 2;
  }
  if (knm < 0)
    error->all(
        FLERR,
        "Pair_coeff lubrough needs a normal stiffness: 'kn <force/length>' or 'E <modulus>'");

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      kn_in[i][j] = kn;
      kn_mode[i][j] = knm;
      kt_in[i][j] = kt;
      kt_mode[i][j] = ktm;
      mu_in[i][j] = mu;
      eps_in[i][j] = eps;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients (no type pair in range)");
}

/* ---------------------------------------------------------------------- */

void PairLubrough::init_style()
{
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR,
               "Pair style lubrough requires atom attributes radius, rmass, omega and torque "
               "(use atom_style sphere)");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "Pair style lubrough requires ghost atoms store velocity: use comm_modify vel yes");
  if (comm->style != Comm::BRICK && force->newton_pair)
    error->all(FLERR,
               "Pair style lubrough with comm_style tiled requires newton off for pair "
               "(history exchange is not supported there): use 'newton off' or comm_style brick");
  if (atom->tag_enable == 0) error->all(FLERR, "Pair style lubrough requires atom IDs");

  neighbor->add_request(this, NeighConst::REQ_HISTORY);
  dt_check = 1;
  dt_warned = 0;    // the time step may have changed: warn once per run

  if (fix_history == nullptr) {
    fix_history = dynamic_cast<FixNeighHistory *>(modify->replace_fix(
        history_id + "_DUMMY",
        history_id + " all NEIGH_HISTORY/LUBROUGH " + std::to_string(size_history), 1));
    fix_history->pair = this;
    fix_dummy = nullptr;
  } else {
    fix_history = dynamic_cast<FixNeighHistory *>(modify->get_fix_by_id(history_id));
    if (!fix_history) error->all(FLERR, "Could not find pair lubrough history fix {}", history_id);
  }
  // the pair decides which neighbors carry history, not the neighbor-list bit
  fix_history->use_bit_flag = 0;

  // largest radius per type
  double *radius = atom->radius;
  int *type = atom->type;
  for (int i = 1; i <= atom->ntypes; i++) onerad[i] = 0.0;
  for (int i = 0; i < atom->nlocal; i++) onerad[type[i]] = MAX(onerad[type[i]], radius[i]);
  MPI_Allreduce(&onerad[1], &maxrad[1], atom->ntypes, MPI_DOUBLE, MPI_MAX, world);
  double rmax = 0.0;
  for (int i = 1; i <= atom->ntypes; i++) rmax = MAX(rmax, maxrad[i]);
  if (rmax <= 0.0)
    error->all(FLERR, "Pair style lubrough needs atoms with a radius > 0 at init (none found)");
  for (int i = 1; i <= atom->ntypes; i++)
    if (maxrad[i] <= 0.0) maxrad[i] = rmax;
}

/* ----------------------------------------------------------------------
   mixing and cutoff for type pair i,j
------------------------------------------------------------------------- */

double PairLubrough::init_one(int i, int j)
{
  if (setflag[i][j]) {
    kn_e[i][j] = kn_mode[i][j];
    kn_side[i][j] = kn_side[j][i] = kn_in[i][j];
    kt_ratio[i][j] = kt_mode[i][j];
    kt_val[i][j] = kt_in[i][j];
    mu_val[i][j] = mu_in[i][j];
    eps_side[i][j] = eps_side[j][i] = eps_in[i][j];
  } else {
    if (!setflag[i][i] || !setflag[j][j])
      error->all(FLERR,
                 "Pair lubrough coefficients for types {} {} are not set and cannot be mixed "
                 "(set pair_coeff {} {} and {} {}, or {} {} explicitly)",
                 i, j, i, i, j, j, i, j);
    if (kn_mode[i][i] != kn_mode[j][j])
      error->all(FLERR,
                 "Pair lubrough cannot mix types {} and {}: one gives kn, the other E; "
                 "set pair_coeff {} {} explicitly",
                 i, j, i, j);
    if (kt_mode[i][i] != kt_mode[j][j])
      error->all(FLERR,
                 "Pair lubrough cannot mix types {} and {}: one gives kt, the other ktratio; "
                 "set pair_coeff {} {} explicitly",
                 i, j, i, j);
    kn_e[i][j] = kn_mode[i][i];
    if (kn_e[i][j]) {
      // Young's moduli enter per atom: k_n = 2 E_i R_i E_j R_j / (E_i R_i + E_j R_j)
      kn_side[i][j] = kn_in[i][i];
      kn_side[j][i] = kn_in[j][j];
    } else {
      // series springs: harmonic mean
      const double k = 2.0 * kn_in[i][i] * kn_in[j][j] / (kn_in[i][i] + kn_in[j][j]);
      kn_side[i][j] = kn_side[j][i] = k;
    }
    kt_ratio[i][j] = kt_mode[i][i];
    if (kt_ratio[i][j])
      kt_val[i][j] = 0.5 * (kt_in[i][i] + kt_in[j][j]);
    else
      kt_val[i][j] = 2.0 * kt_in[i][i] * kt_in[j][j] / (kt_in[i][i] + kt_in[j][j]);
    mu_val[i][j] = MIN(mu_in[i][i], mu_in[j][j]);    // the weaker surface decides
    // roughness is a property of each surface: h_c = eps_i r_i + eps_j r_j
    eps_side[i][j] = eps_in[i][i];
    eps_side[j][i] = eps_in[j][j];
  }
  kn_e[j][i] = kn_e[i][j];
  kt_ratio[j][i] = kt_ratio[i][j];
  kt_val[j][i] = kt_val[i][j];
  mu_val[j][i] = mu_val[i][j];

  // interaction range in units of the radius sum: (1 + c_lub/2) with lubrication, (1 + eps) without
  const bool anylub = effects & (LUBN | LUBT | ROLL | TWIST);
  const double epsmax = MAX(eps_side[i][j], eps_side[j][i]);
  // the asperities (h_c = eps_i r_i + eps_j r_j) must sit inside the lubrication range c_lub a
  if (anylub && epsmax >= 0.5 * cut_lub)
    error->all(FLERR,
               "Pair lubrough roughness eps {} of types {} {} reaches beyond the lubrication "
               "range: eps must be < cutoff/2 = {}",
               epsmax, i, j, 0.5 * cut_lub);
  const double factor = anylub ? 1.0 + 0.5 * cut_lub : 1.0 + epsmax;
  cutsq_pair[i][j] = cutsq_pair[j][i] = factor * factor;
  return factor * (maxrad[i] + maxrad[j]);
}

/* ----------------------------------------------------------------------
   the history is keyed by atom IDs: two periodic images of one sphere must
   never both be neighbors of a sphere, i.e. every periodic width of the
   (possibly tilted) box must be at least twice the neighbor cutoff
------------------------------------------------------------------------- */

void PairLubrough::check_box_width()
{
  const double *hi = domain->h_inv;
  // distance between lattice planes lambda_d = const: 1 / |row d of h_inv|
  const double width[3] = {1.0 / std::sqrt(hi[0] * hi[0] + hi[5] * hi[5] + hi[4] * hi[4]),
                           1.0 / std::sqrt(hi[1] * hi[1] + hi[3] * hi[3]), 1.0 / hi[2]};
  const int periodic[3] = {domain->xperiodic, domain->yperiodic, domain->zperiodic};
  const double cutneigh = neighbor->cutneighmax;
  for (int d = 0; d < 3; d++) {
    if (periodic[d] && width[d] < 2.0 * cutneigh)
      error->all(FLERR,
                 "Pair lubrough: the periodic box width {:.6g} along {} is less than twice "
                 "the neighbor cutoff {:.6g} (interaction range + skin), so two images of one "
                 "sphere could interact with the same sphere; enlarge the box or reduce the "
                 "pair_style cutoff or the neighbor skin",
                 width[d], "xyz"[d], cutneigh);
  }
}

/* ----------------------------------------------------------------------
   stable time step estimate: Verlet with up to 12 springs per sphere
------------------------------------------------------------------------- */

double PairLubrough::stable_timestep(double &kmax, double &mmin)
{
  double *rmass = atom->rmass;
  double *radius = atom->radius;
  double mloc = BIG, rloc = 0.0;
  for (int i = 0; i < atom->nlocal; i++) {
    mloc = MIN(mloc, rmass[i]);
    rloc = MAX(rloc, radius[i]);
  }
  MPI_Allreduce(&mloc, &mmin, 1, MPI_DOUBLE, MPI_MIN, world);
  double rmax;
  MPI_Allreduce(&rloc, &rmax, 1, MPI_DOUBLE, MPI_MAX, world);

  const bool tangential = effects & (FRICTION | LUBT);
  const bool rot = effects & (ROLL | TWIST);
  kmax = 0.0;
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      double kn;
      if (kn_e[i][j])
        kn = MAX(kn_side[i][j], kn_side[j][i]) * rmax;
      else
        kn = kn_side[i][j];
      const double kt = kt_ratio[i][j] ? kt_val[i][j] * kn : kt_val[i][j];
      // normal mode k_n; tangential mode at the contact point sees 1/m + r^2/I = 3.5/m;
      // the rotational springs kroll k_t a^2 act on I = 0.4 m a^2
      double k = kn;
      double ktan = 0.0;
      if (tangential) ktan += 3.5 * kt;
      if (rot) ktan += 2.5 * kroll * kt;
      kmax = MAX(kmax, MAX(k, ktan));
    }
  }
  if (kmax <= 0.0 || mmin >= BIG) return 0.0;
  return DT_SAFETY * std::sqrt(mmin / kmax);
}

/* ---------------------------------------------------------------------- */

void PairLubrough::finish()
{
  double nall, nfloor;
  MPI_Allreduce(&ncollapse_run, &nall, 1, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&nfloor_run, &nfloor, 1, MPI_DOUBLE, MPI_SUM, world);
  double umin = (umin_ratio > 0.0) ? umin_ratio : BIG, uall;
  MPI_Allreduce(&umin, &uall, 1, MPI_DOUBLE, MPI_MIN, world);
  if (comm->me == 0 && (effects & LUBN) && uall < BIG) {
    utils::logmesg(lmp,
                   "Pair lubrough: smallest gap u/h_c = {:.6g} this run; {} pair-steps with a "
                   "collapsed gap (u < {} h_c), {} held at the gap floor {} h_c\n",
                   uall, (bigint) std::lround(nall), COLLAPSE_RATIO, (bigint) std::lround(nfloor),
                   LubRough::GAP_FLOOR);
  }
  ncollapse_run = nfloor_run = 0;
  umin_ratio = 0.0;
}

/* ----------------------------------------------------------------------
   the gap state and twist torque are symmetric; F_t and M_roll flip sign
------------------------------------------------------------------------- */

void PairLubrough::transfer_history(double *source, double *target, int, int)
{
  for (int m = 0; m < size_history; m++) target[m] = source[m];
  if (h_ft >= 0)
    for (int m = 0; m < 3; m++) target[h_ft + m] = -source[h_ft + m];
  if (h_mr >= 0)
    for (int m = 0; m < 3; m++) target[h_mr + m] = -source[h_mr + m];
}

/* ---------------------------------------------------------------------- */

void PairLubrough::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        fwrite(&kn_in[i][j], sizeof(double), 1, fp);
        fwrite(&kt_in[i][j], sizeof(double), 1, fp);
        fwrite(&mu_in[i][j], sizeof(double), 1, fp);
        fwrite(&eps_in[i][j], sizeof(double), 1, fp);
        fwrite(&kn_mode[i][j], sizeof(int), 1, fp);
        fwrite(&kt_mode[i][j], sizeof(int), 1, fp);
      }
    }
  }
}

void PairLubrough::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        if (me == 0) {
          utils::sfread(FLERR, &kn_in[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &kt_in[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &mu_in[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &eps_in[i][j], sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &kn_mode[i][j], sizeof(int), 1, fp, nullptr, error);
          utils::sfread(FLERR, &kt_mode[i][j], sizeof(int), 1, fp, nullptr, error);
        }
        MPI_Bcast(&kn_in[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&kt_in[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&mu_in[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&eps_in[i][j], 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&kn_mode[i][j], 1, MPI_INT, 0, world);
        MPI_Bcast(&kt_mode[i][j], 1, MPI_INT, 0, world);
      }
    }
  }
}

void PairLubrough::write_restart_settings(FILE *fp)
{
  fwrite(&eta, sizeof(double), 1, fp);
  fwrite(&cut_lub, sizeof(double), 1, fp);
  fwrite(&theta, sizeof(double), 1, fp);
  fwrite(&keps_ratio, sizeof(double), 1, fp);
  fwrite(&kroll, sizeof(double), 1, fp);
  fwrite(&effects, sizeof(int), 1, fp);
  fwrite(&exact_radius, sizeof(int), 1, fp);
}

void PairLubrough::read_restart_settings(FILE *fp)
{
  if (comm->me == 0) {
    utils::sfread(FLERR, &eta, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &cut_lub, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &theta, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &keps_ratio, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &kroll, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &effects, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &exact_radius, sizeof(int), 1, fp, nullptr, error);
  }
  MPI_Bcast(&eta, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&cut_lub, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&theta, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&keps_ratio, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&kroll, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&effects, 1, MPI_INT, 0, world);
  MPI_Bcast(&exact_radius, 1, MPI_INT, 0, world);

  set_history_layout();
}

/* ---------------------------------------------------------------------- */

void PairLubrough::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++)
    utils::print(fp, "{} {} {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i,
                 kn_mode[i][i] ? "E" : "kn", kn_in[i][i], kt_mode[i][i] ? "ktratio" : "kt",
                 kt_in[i][i], mu_in[i][i], eps_in[i][i]);
}

void PairLubrough::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      // mixed pairs are written with their mixed values where these are type-pair constants
      if (setflag[i][j])
        utils::print(fp, "{} {} {} {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i, j,
                     kn_mode[i][j] ? "E" : "kn", kn_in[i][j], kt_mode[i][j] ? "ktratio" : "kt",
                     kt_in[i][j], mu_in[i][j], eps_in[i][j]);
      else if (!kn_e[i][j] && eps_side[i][j] == eps_side[j][i])
        utils::print(fp, "{} {} kn {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i, j,
                     kn_side[i][j], kt_ratio[i][j] ? "ktratio" : "kt", kt_val[i][j], mu_val[i][j],
                     eps_side[i][j]);
      else
        error->all(FLERR,
                   "Pair lubrough: write_data pair ij cannot express the mixed coefficients "
                   "of types {} {} (Young's modulus and roughness act per atom); use 'pair ii'",
                   i, j);
    }
  }
}

/* ---------------------------------------------------------------------- */

using LawFn = bool (*)(const PairIn &, double, double, double, double, double, int, double, int,
                       int, int, int, int, double *, int &, int, PairOut &);

template <int... I>
static std::array<LawFn, sizeof...(I)> make_laws(std::integer_sequence<int, I...>)
{
  return {{&pair_law<I>...}};
}

/* ----------------------------------------------------------------------
   single(): the stored state of pair i,j (no history update).
   fforce = total normal force / r; svector = normal lubrication, normal
   contact, tangential force (3), true gap
------------------------------------------------------------------------- */

double PairLubrough::single(int i, int j, int itype, int jtype, double, double, double,
                            double &fforce)
{
  fforce = 0.0;
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  if (!fix_history || !fix_history->firstvalue || !list)
    error->one(FLERR, "Pair lubrough single() needs the pair history: run at least 'run 0' first");

  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  double *radius = atom->radius;

  // find j in i's list to reach the history
  const int jnum = list->numneigh[i];
  const int *jlist = list->firstneigh[i];
  int jj;
  for (jj = 0; jj < jnum; jj++)
    if ((jlist[jj] & NEIGHMASK) == j) break;
  int touch = 0;
  double *hist = nullptr;
  std::vector<double> scratch(size_history, 0.0);
  if (jj < jnum) {
    touch = fix_history->firstflag[i][jj];
    hist = &fix_history->firstvalue[i][size_history * jj];
  } else
    hist = scratch.data();

  PairIn in;
  in.del = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
  in.v = {v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
  in.wi = vec(omega[i]);
  in.wj = vec(omega[j]);
  in.ri = radius[i];
  in.rj = radius[j];
  fill_coeffs(in, itype, jtype);

  static const auto table = make_laws(std::make_integer_sequence<int, 1 << NEFFECTS>{});

  in.r = norm(in.del);
  in.un = in.r - (in.ri + in.rj);
  const bool anylub = effects & (LUBN | LUBT | ROLL | TWIST);
  if (!in_range(in.r, in.un, anylub ? 0.5 * cut_lub * (in.ri + in.rj) : in.hc, effects & LUBN,
                touch, hist, h_u))
    return 0.0;
  PairOut o;
  table[effects](in, eta, cut_lub, theta, keps_ratio, kroll, exact_radius, update->dt, h_u, h_q,
                 h_ft, h_mr, h_tw, hist, touch, 0, o);
  fforce = (o.fn_lub + o.fn_con) / o.r;
  svector[0] = o.fn_lub;
  svector[1] = o.fn_con;
  svector[2] = o.ft.x;
  svector[3] = o.ft.y;
  svector[4] = o.ft.z;
  svector[5] = o.u;
  return 0.0;
}

/* ---------------------------------------------------------------------- */

void *PairLubrough::extract(const char *str, int &dim)
{
  dim = 0;
  if (strcmp(str, "eta") == 0) return (void *) &eta;
  if (strcmp(str, "cut_lub") == 0) return (void *) &cut_lub;
  if (strcmp(str, "effects") == 0) return (void *) &effects;
  dim = 2;
  if (strcmp(str, "wsplit") == 0) return (void *) wsplit;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

int PairLubrough::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < NSTRESS; k++) buf[m++] = vsplit[i][k];
  return m;
}

void PairLubrough::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    for (int k = 0; k < NSTRESS; k++) vsplit[j][k] += buf[m++];
  }
}

/* ---------------------------------------------------------------------- */

double PairLubrough::memory_usage()
{
  double bytes = Pair::memory_usage();
  bytes += (double) nmax_split * NSTRESS * sizeof(double);
  return bytes;
}
