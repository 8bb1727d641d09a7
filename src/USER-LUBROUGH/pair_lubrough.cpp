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
#include "pair_lubrough_batch.h"
#include "pair_lubrough_kernel.h"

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
#include "output.h"
#include "update.h"

#include "lubrough_law.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <utility>
#include <vector>

using namespace LAMMPS_NS;
using namespace LAMMPS_NS::LubroughKernel;
using LubRough::Vec3;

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

/* ---------------------------------------------------------------------- */

PairLubrough::PairLubrough(LAMMPS *lmp) :
    Pair(lmp), onerad(nullptr), maxrad(nullptr), fix_history(nullptr), fix_dummy(nullptr),
    peratom_split(0), vsplit(nullptr), vsplit_step(-1), nmax_split(0), kstiff(nullptr),
    nmax_kstiff(0), comm_mode(0)
{
  single_enable = 1;
  writedata = 1;    // write_data writes the coefficients (write_data(), write_data_all())
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  hlayout.size = LubRough::GEO_SIZE;
  beyond_contact = 1;
  nondefault_history_transfer = 1;
  single_extra = 6;
  comm_reverse = NSTRESS;
  svector = new double[single_extra];

  nextra = NSTRESS + NCOUNT;
  pvector = new double[nextra];
  for (int m = 0; m < nextra; m++) pvector[m] = 0.0;
  std::memset(wsplit, 0, sizeof(wsplit));

  law.set_derived();
  kernel_mode = KERNEL_BATCH;
  use_wide = 0;
  batch = new LubRough::PairBatch;
  cand_j = cand_jj = nullptr;
  ncand_max = 0;
  split_now = 1;
  split_step = -1;
  set_history_layout();
  umin_ratio = 0.0;
  ncollapse_run = nfloor_run = 0;
  store_geo = use_geo = 0;
  geo_step = -1;
  for (double &g : geo_box) g = 0.0;
  geo_tol2 = 0.0;
  dt_warned = 0;
  dt_check = 0;
  overlap_warned = 0;
  timestep_reset = 0;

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
  delete batch;
  memory->destroy(cand_j);
  memory->destroy(cand_jj);
  pvector = nullptr;
  memory->destroy(vsplit);
  memory->destroy(kstiff);

  if (modify->nfix) {
    if (!fix_history)
      modify->delete_fix(history_id + "_DUMMY");
    else
      modify->delete_fix(history_id);
  }

  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    delete[] onerad;
    delete[] maxrad;
  }
}

/* ----------------------------------------------------------------------
   the compiled kernels, one per set of effects that settings() accepts
   (LubRough::reachable_effects; the others are never compiled: nullptr)
------------------------------------------------------------------------- */

template <int I> static constexpr PairLubrough::KernelFn kernel_of()
{
  if constexpr (LubRough::reachable_effects(I))
    return &PairLubrough::eval<I>;
  else
    return nullptr;
}

template <int... I>
static std::array<PairLubrough::KernelFn, sizeof...(I)>
make_kernels(std::integer_sequence<int, I...>)
{
  return {{kernel_of<I>()...}};
}

static const auto kernel_table =
    make_kernels(std::make_integer_sequence<int, 1 << PairLubrough::NEFFECTS>{});

/* ---------------------------------------------------------------------- */

void PairLubrough::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);
  // the split and the counters of pvector are read only where energy (compute pair) or the
  // virial (thermo pressure, compute lubrough/stress) is tallied: other steps skip them
  split_now = eflag_global || vflag_global || vflag_atom;
  std::memset(wsplit, 0, sizeof(wsplit));
  for (int m = NSTRESS; m < nextra; m++) pvector[m] = 0.0;

  if (dt_check && domain->deform_flag && !domain->deform_vremap && comm->me == 0 &&
      (domain->h_rate[3] != 0.0 || domain->h_rate[4] != 0.0 || domain->h_rate[5] != 0.0))
    error->warning(FLERR,
                   "Fix deform shears the box without 'remap v': particles crossing the "
                   "sheared boundary get no Lees-Edwards velocity jump; pair lubrough expects "
                   "'remap v'");
  if (peratom_split && split_now) {
    if (atom->nmax > nmax_split) {
      memory->destroy(vsplit);
      nmax_split = atom->nmax;
      memory->create(vsplit, nmax_split, NSTRESS, "pair:vsplit");
    }
    const int n = force->newton_pair ? atom->nlocal + atom->nghost : atom->nlocal;
    if (n > 0) std::memset(&vsplit[0][0], 0, sizeof(double) * n * NSTRESS);
  }

  if (neighbor->ago == 0) check_box_width();
  // (with normal lubrication: a contact-only pair style is what relaxes a packing, e.g. the
  // compression stage of the examples, and its pairs overlap under the compression by design)
  if (update->setupflag && !overlap_warned && (law.effects & LUBN)) check_overlaps();

  const int history_update = update->setupflag == 0;
  prepare_geometry(history_update);
  if (kernel_mode == KERNEL_PLAIN)
    eval_plain(history_update);
  else
    (this->*kernel_table[law.effects])(history_update);
  if (store_geo) {
    geo_step = update->ntimestep;
    geo_box[0] = domain->xprd;
    geo_box[1] = domain->yprd;
    geo_box[2] = domain->zprd;
    geo_box[3] = domain->xy;
    geo_box[4] = domain->xz;
    geo_box[5] = domain->yz;
  }

  if (dt_check) report_timestep();

  if (split_now) {
    split_step = update->ntimestep;
    if (peratom_split) {
      if (force->newton_pair) comm->reverse_comm(this);
      vsplit_step = update->ntimestep;
    }
  }

  double *p = pvector;
  for (int k = 0; k < NPART; k++)
    for (int m = 0; m < 9; m++) *p++ = wsplit[k][m];
}

/* ----------------------------------------------------------------------
   which separations this force computation uses and stores (see
   pair_lubrough.h): a step that a setup may follow stores them; a setup at
   the stored step uses them within twice the box's change since then
------------------------------------------------------------------------- */

void PairLubrough::prepare_geometry(int history_update)
{
  const bigint step = update->ntimestep;
  store_geo = history_update &&
      (step == update->laststep || (output->restart_flag && output->next_restart == step));
  use_geo = !history_update && geo_step >= 0 && geo_step == step;
  if (use_geo) {
    const double now[6] = {domain->xprd, domain->yprd, domain->zprd,
                           domain->xy,   domain->xz,   domain->yz};
    double change = 0.0;
    for (int k = 0; k < 6; k++) change += std::fabs(now[k] - geo_box[k]);
    // and the rounding of a wrap into the box at the setup's neighbor build
    const double tol = 2.0 * change + 1.0e-10 * (now[0] + now[1] + now[2]);
    geo_tol2 = tol * tol;
  }
}

/* the separation l of a tracked pair at a setup: the stored one where it is the last step's (it
   differs from the current one by the lag of the images only) */

static LUBROUGH_INLINE void stored_separation(double *l, const double *g, double tol2)
{
  const double d0 = g[0] - l[0], d1 = g[1] - l[1], d2 = g[2] - l[2];
  if (d0 * d0 + d1 * d1 + d2 * d2 <= tol2) {
    l[0] = g[0];
    l[1] = g[1];
    l[2] = g[2];
  }
}

void PairLubrough::fill_coeffs(LubRough::PairInput &in, int itype, int jtype) const
{
  const TypeCoeff &c = coeffs.flat()[itype * (atom->ntypes + 1) + jtype];
  in.kn = coeff_kn(c, in.ri, in.rj);
  in.kt = coeff_kt(c, in.kn);
  in.mu = c.mu;
  in.hc = coeff_hc(c, in.ri, in.rj);
}

/* ----------------------------------------------------------------------
   what one pair adds to the split virial (l (x) f per part, weighted as
   ev_tally_xyz does globally), to the counters and to the global virial
------------------------------------------------------------------------- */

template <int EFF>
void PairLubrough::tally_pair(Tallies &t, const LubRough::PairForces &o, const double *l, int i,
                              int j, bool jown, double hc)
{
  constexpr bool lubn = EFF & LUBN;
  constexpr bool tangential = LubRough::PairLaw<EFF>::tangential;
  const double wgt = jown ? 1.0 : 0.5;
  if (t.split) {
    if (EFF & CONTACT) tally_split(t.w, t.vs, i, j, jown, wgt, l, CONTACT_NORMAL, o.fn_con * o.n);
    if (lubn) tally_split(t.w, t.vs, i, j, jown, wgt, l, LUB_NORMAL, o.fn_lub * o.n);
    if (tangential) {
      tally_split(t.w, t.vs, i, j, jown, wgt, l, CONTACT_TANGENTIAL, o.ftc);
      tally_split(t.w, t.vs, i, j, jown, wgt, l, LUB_TANGENTIAL, o.ft - o.ftc);
    }
  }
  count_pair(t.cnt, t.umin, o, wgt, hc, lubn, t.split);
  if (evflag)
    ev_tally_xyz(i, j, atom->nlocal, force->newton_pair, 0.0, 0.0, o.fi.x, o.fi.y, o.fi.z, l[0],
                 l[1], l[2]);
}

/* the rank-local tallies of a force loop, empty */

PairLubrough::Tallies PairLubrough::new_tallies() const
{
  Tallies t;
  std::memset(t.w, 0, sizeof(t.w));
  t.vs = (split_now && peratom_split) ? vsplit : nullptr;
  for (int m = 0; m < NCOUNT; m++) t.cnt[m] = 0.0;
  t.umin = umin_ratio;
  t.split = split_now;
  return t;
}

/* ----------------------------------------------------------------------
   the force loop for one set of active effects: the neighbor loop, the law of
   each pair in range (LubRough::PairLaw), forces and torques, and on tallied
   steps the split virial and the counters
------------------------------------------------------------------------- */

template <int EFF> void PairLubrough::eval(int history_update)
{
  // steps that advance the history evaluate the pairs in batches (bitwise the same forces)
  if constexpr (LubRough::BatchLaw<EFF>::available) {
    if (history_update && kernel_mode == KERNEL_BATCH && !store_geo) {
      // (a build without the wide path does not instantiate it)
      if constexpr (LUBROUGH_HAVE_WIDE) {
        if (use_wide) {
          eval_batch_wide<EFF>();
          return;
        }
      }
      eval_batch<EFF>();
      return;
    }
  }
  using Law = LubRough::PairLaw<EFF>;
  constexpr bool lubn = Law::lubn;
  constexpr bool tangential = Law::tangential;
  constexpr bool rot = Law::rot;

  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int ntp = atom->ntypes + 1;
  const int newton_pair = force->newton_pair;
  const LubRough::LawStep step{update->dt, history_update};
  const LubRough::LawSettings &s = law;
  const LubRough::HistoryLayout &hl = hlayout;
  const int nhist = hl.size;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  Tallies tl = new_tallies();

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const double ri = radius[i];
    const TypeCoeff *ci = &coeffs.flat()[type[i] * ntp];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      double *hp = &allhistory[nhist * jj];

      // cheap rejection before anything else
      double l[3] = {xi - x[j][0], yi - x[j][1], zi - x[j][2]};
      if (use_geo && touch[jj]) stored_separation(l, hp + hl.geo, geo_tol2);
      const double rj = radius[j];
      const double radsum = ri + rj;
      const TypeCoeff &c = ci[type[j]];
      const double rsq = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
      if (rsq >= c.cutsq * radsum * radsum && !(lubn && touch[jj])) {
        drop_pair(touch[jj], hp, nhist);
        continue;
      }
      LubRough::PairInput in;
      in.ri = ri;
      in.rj = rj;
      in.r = std::sqrt(rsq);
      in.un = in.r - radsum;
      in.hc = coeff_hc(c, ri, rj);
      if (!Law::interacts(s, hl, in, touch[jj], hp)) {
        drop_pair(touch[jj], hp, nhist);
        continue;
      }
      in.del = {l[0], l[1], l[2]};
      in.v = {v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
      if (tangential || rot) {
        in.wi = LubRough::vec(omega[i]);
        in.wj = LubRough::vec(omega[j]);
      }
      // only what the active effects read: k_t for the tangential and rotational springs, mu
      // for friction
      in.kn = coeff_kn(c, ri, rj);
      if (tangential || rot) in.kt = coeff_kt(c, in.kn);
      if (EFF & FRICTION) in.mu = c.mu;

      LubRough::PairForces o;
      int t = touch[jj];
      Law::evaluate(s, hl, step, in, hp, t, o);
      touch[jj] = t;
      if (store_geo) LubRough::store(hp + hl.geo, in.del);

      const bool jown = newton_pair || j < nlocal;
      add_pair_forces<tangential || rot>(f[i], torque[i], f, torque, j, jown, o.fi, o.ti, o.tj);
      tally_pair<EFF>(tl, o, l, i, j, jown, in.hc);
    }
  }

  accumulate(tl.w, tl.cnt, tl.umin, history_update);
}

/* ----------------------------------------------------------------------
   the force loop of eval() on steps that advance the history, the law
   evaluated in batches (LubRough::BatchLaw): the neighbor loop gathers the
   pairs in range into a batch; a full batch is evaluated (several pairs per
   instruction), its slow lanes by the scalar law, and its forces, torques,
   history, split virial and counters are scattered in neighbor order, so
   that every sum is accumulated in the order of eval()
------------------------------------------------------------------------- */

template <int EFF> void PairLubrough::eval_batch()
{
  PairLubroughBatch<EFF>(*this).run();
}

/* the same loop with the law in AVX-512 lanes (8 pairs per instruction): the body and the
   batch's passes inline into it and are compiled for that target; the same operations in the same
   order, so the same bits as eval_batch() */

template <int EFF> LUBROUGH_WIDE_TARGET void PairLubrough::eval_batch_wide()
{
  PairLubroughBatch<EFF>(*this).run();
}

/* ----------------------------------------------------------------------
   the batch kernel's sub-list, after every build of the neighbor list: the
   neighbors of each local atom whose distance is below its range plus the
   skin (LAMMPS rebuilds the list before any pair distance has changed by the
   skin, so no other neighbor can come into range before the next build), and
   those with history, in neighbor order. Without it (other kernels) or while
   not current (radii or types changed since: fix adapt, set) the batch kernel
   tests all of the list's neighbors.
------------------------------------------------------------------------- */

void PairLubrough::neighbors_built()
{
  sublist.invalidate();
  if (kernel_mode != KERNEL_BATCH || !(law.effects & LUBN) || !list || !fix_history) return;
  // LAMMPS rebuilds the list before any atom has moved by half the skin only with 'neigh_modify
  // check yes' (the default); with 'check no' or 'once yes' all neighbors are tested
  if (!neighbor->dist_check || neighbor->build_once) return;
  sublist.build(list, fix_history->firstflag, atom, coeffs.cutsq(), neighbor->skin,
                neighbor->lastcall);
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
  using Law = LubRough::PairLaw<LUBN | CONTACT>;
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double *radius = atom->radius;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int ntp = atom->ntypes + 1;
  const int newton_pair = force->newton_pair;
  const LubRough::LawStep step{update->dt, history_update};
  const int nhist = hlayout.size;
  const bool split = split_now;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  double w[NPART][9];
  std::memset(w, 0, sizeof(w));
  double **vs = (split && peratom_split) ? vsplit : nullptr;
  double cnt[NCOUNT] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  double umin = umin_ratio;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const TypeCoeff *ci = &coeffs.flat()[type[i] * ntp];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];

    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      double *hp = &allhistory[nhist * jj];
      const TypeCoeff &c = ci[type[j]];
      double l[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      if (use_geo && touch[jj]) stored_separation(l, hp + hlayout.geo, geo_tol2);
      const double ri = radius[i], rj = radius[j], radsum = ri + rj;
      const double rsq = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
      bool inrange = rsq < c.cutsq * radsum * radsum || touch[jj];
      LubRough::PairInput in;
      if (inrange) {
        in.r = std::sqrt(rsq);
        in.un = in.r - radsum;
        inrange = Law::in_range(in.r, in.un, law.cut_lub * 0.5 * radsum, touch[jj], hp, hlayout);
      }
      if (!inrange) {
        drop_pair(touch[jj], hp, nhist);
        continue;
      }

      in.ri = ri;
      in.rj = rj;
      in.kn = coeff_kn(c, ri, rj);
      in.hc = coeff_hc(c, ri, rj);
      const Vec3 n = (1.0 / in.r) * Vec3{l[0], l[1], l[2]};
      const Vec3 dv{v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
      const LubRough::NormalParams np = Law::normal_params(law, in);
      LubRough::PairForces o;
      o.stats = {0, 0, 0};
      o.u = Law::normal_lub_element(np, in.un, dot(n, dv), step, hp, hlayout, touch[jj], o);
      if (history_update) touch[jj] = 1;
      if (store_geo) LubRough::store(hp + hlayout.geo, Vec3{l[0], l[1], l[2]});
      o.incontact = o.u < in.hc;
      o.collapsed = o.u < LubRough::COLLAPSE_RATIO * in.hc;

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
      if (split) {
        tally_split(w, vs, i, j, jown, wgt, l, CONTACT_NORMAL, o.fn_con * n);
        tally_split(w, vs, i, j, jown, wgt, l, LUB_NORMAL, o.fn_lub * n);
      }
      count_pair(cnt, umin, o, wgt, in.hc, true, split);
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
  coeffs.resize(atom->ntypes);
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
  int n_effects = LUBN | CONTACT | FRICTION | LUBT | ROLL | TWIST, n_exact = 0,
      n_kernel = KERNEL_BATCH;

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
      if (val == "batch")
        n_kernel = KERNEL_BATCH;
      else if (val == "generic")
        n_kernel = KERNEL_GENERIC;
      else if (val == "plain")
        n_kernel = KERNEL_PLAIN;
      else
        error->all(FLERR,
                   "Pair style lubrough kernel must be 'batch', 'generic' or 'plain', got '{}'",
                   val);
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

  if (LubRough::effects_need_normal(n_effects))
    error->all(FLERR,
               "Pair style lubrough: tangential, rolling and twisting lubrication use the gap "
               "of the normal lubrication element; switch them off or keep 'normal yes'");
  if (LubRough::friction_without_contact(n_effects))
    error->all(FLERR,
               "Pair style lubrough: friction acts only in asperity contact; use 'friction no' "
               "with 'contact no'");
  if (n_effects == 0)
    error->all(FLERR, "Pair style lubrough: all effects are switched off; nothing to compute");
  // (what the compiled kernels cover: the checks above are that test's parts)
  if (!LubRough::reachable_effects(n_effects))
    error->all(FLERR, "Pair style lubrough: internal error, effect set {} is not compiled",
               n_effects);
  if (n_kernel == KERNEL_PLAIN && n_effects != (LUBN | CONTACT))
    error->all(FLERR,
               "Pair style lubrough: kernel plain computes normal lubrication and asperity "
               "contact only; add 'friction no tangential no rolling no twisting no' (and keep "
               "'normal yes contact yes') or use 'kernel generic'");

  // accepted
  const int old_layout = LubRough::HistoryLayout::key(law.effects);
  law.eta = n_eta;
  law.cut_lub = n_cut;
  law.theta = n_theta;
  law.keps_ratio = n_keps;
  law.kroll = n_kroll;
  law.effects = n_effects;
  law.exact = n_exact;
  law.set_derived();
  kernel_mode = n_kernel;
  overlap_warned = 0;    // a new setting of the pair style warns again

  set_history_layout();
  if (fix_history && LubRough::HistoryLayout::key(law.effects) != old_layout) {
    // new effects, new history layout: replace the history fix in place (its position in the fix
    // list must stay before fix deform); the per-pair states start afresh.
    // add_fix() with an existing ID and style replaces that fix in its slot
    if (comm->me == 0)
      error->warning(FLERR,
                     "Pair style lubrough: the active effects changed the per-pair history "
                     "layout; the stored pair states are reset");
    fix_history = dynamic_cast<FixNeighHistory *>(modify->add_fix(
        history_id + " all NEIGH_HISTORY/LUBROUGH " + std::to_string(hlayout.size), 1));
    fix_history->pair = this;
  }
}

/* ----------------------------------------------------------------------
   history layout for the active effects: u, q (normal lubrication), F_t
   (friction or tangential lubrication), M_roll (rolling), T_twist (twisting)
------------------------------------------------------------------------- */

void PairLubrough::set_history_layout()
{
  hlayout = LubRough::HistoryLayout::of(law.effects);
  hlayout.size = hlayout.size;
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

  LubRough::CoeffInput given;
  int iarg = 2;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff lubrough " + kw, error);
    const double val = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    switch (given.set(kw, val)) {
      case LubRough::CoeffInput::SET_OK:
        break;
      case LubRough::CoeffInput::SET_KN_TWICE:
        error->all(FLERR, "Pair_coeff lubrough: give the normal stiffness once (kn or E)");
        break;
      case LubRough::CoeffInput::SET_KT_TWICE:
        error->all(FLERR,
                   "Pair_coeff lubrough: give the tangential stiffness once (kt or ktratio)");
        break;
      case LubRough::CoeffInput::SET_NOT_POSITIVE:
        if (kw == "eps")
          error->all(FLERR, "Pair_coeff lubrough roughness eps must be > 0, got {}", val);
        else
          error->all(FLERR, "Pair_coeff lubrough {} must be > 0, got {}", kw, val);
        break;
      case LubRough::CoeffInput::SET_MU_NEGATIVE:
        error->all(FLERR, "Pair_coeff lubrough friction coefficient mu must be >= 0, got {}", val);
        break;
      case LubRough::CoeffInput::SET_UNKNOWN:
        error->all(
            FLERR,
            "Unknown pair_coeff lubrough keyword '{}' (expected kn, E, kt, ktratio, mu or eps)",
            kw);
        break;
    }
    iarg += 2;
  }
  if (given.kn_mode < 0)
    error->all(
        FLERR,
        "Pair_coeff lubrough needs a normal stiffness: 'kn <force/length>' or 'E <modulus>'");

  int count = 0;
  for (int i = ilo; i <= ihi; i++) {
    for (int j = MAX(jlo, i); j <= jhi; j++) {
      coeffs.input(i, j) = given;
      setflag[i][j] = 1;
      count++;
    }
  }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients (no type pair in range)");
}

/* ---------------------------------------------------------------------- */

void PairLubrough::init_style()
{
  timestep_reset = 0;    // fix lubrough/timestep's init() (after this) sets it
  // the batched law's vector width: AVX-512 where the processor has it, unless the environment
  // says LUBROUGH_SIMD=avx2 (the same results either way: for comparisons)
  use_wide = LubRough::cpu_runs_wide() ? 1 : 0;
  if (const char *simd = std::getenv("LUBROUGH_SIMD")) {
    const std::string want = utils::lowercase(simd);
    if (want == "avx2")
      use_wide = 0;
    else if (!want.empty() && want != "auto")
      error->all(FLERR,
                 "Pair style lubrough: the environment variable LUBROUGH_SIMD is '{}': use auto "
                 "(the widest vectors this processor runs) or avx2 (no AVX-512)",
                 simd);
  }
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
        history_id + " all NEIGH_HISTORY/LUBROUGH " + std::to_string(hlayout.size), 1));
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
  if (!setflag[i][j] && (!setflag[i][i] || !setflag[j][j]))
    error->all(FLERR,
               "Pair lubrough coefficients for types {} {} are not set and cannot be mixed "
               "(set pair_coeff {} {} and {} {}, or {} {} explicitly)",
               i, j, i, i, j, j, i, j);
  const LubRough::TypeCoeffs::MixError mixed = coeffs.derive(i, j, setflag[i][j] != 0);
  if (mixed == LubRough::TypeCoeffs::MIX_KN_MODES)
    error->all(FLERR,
               "Pair lubrough cannot mix types {} and {}: one gives kn, the other E; "
               "set pair_coeff {} {} explicitly",
               i, j, i, j);
  if (mixed == LubRough::TypeCoeffs::MIX_KT_MODES)
    error->all(FLERR,
               "Pair lubrough cannot mix types {} and {}: one gives kt, the other ktratio; "
               "set pair_coeff {} {} explicitly",
               i, j, i, j);

  // interaction range in units of the radius sum: (1 + c_lub/2) with lubrication, (1 + eps) without
  const bool anylub = law.effects & (LUBN | LUBT | ROLL | TWIST);
  const double epsmax = coeffs.eps_max(i, j);
  // the asperities (h_c = eps_i r_i + eps_j r_j) must sit inside the lubrication range c_lub a
  if (anylub && epsmax >= 0.5 * law.cut_lub)
    error->all(FLERR,
               "Pair lubrough roughness eps {} of types {} {} reaches beyond the lubrication "
               "range: eps must be < cutoff/2 = {}",
               epsmax, i, j, 0.5 * law.cut_lub);
  const double factor = anylub ? 1.0 + 0.5 * law.cut_lub : 1.0 + epsmax;
  coeffs.set_range(i, j, factor);
  return factor * (maxrad[i] + maxrad[j]);
}

/* ----------------------------------------------------------------------
   the history is keyed by atom IDs: two periodic images of one sphere must
   never both be neighbors of a sphere, i.e. every periodic width of the
   (possibly tilted) box must be at least twice the neighbor cutoff
------------------------------------------------------------------------- */

void PairLubrough::check_overlaps()
{
  double **x = atom->x;
  const double *radius = atom->radius;
  const int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int ntp = atom->ntypes + 1;
  const int newton_pair = force->newton_pair;
  // (count, deepest overlap / mean radius); a pair with a ghost counts half on each of its two
  // ranks with newton off, as the virial does: the sums are those of one rank
  double local[2] = {0.0, 0.0};
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const TypeCoeff *ci = &coeffs.flat()[type[i] * ntp];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0], dy = x[i][1] - x[j][1], dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      const double hc = coeff_hc(ci[type[j]], radius[i], radius[j]);
      const double lim = radsum - hc;
      if (lim <= 0.0) continue;
      const double rsq = dx * dx + dy * dy + dz * dz;
      if (rsq >= lim * lim) continue;
      local[0] += (newton_pair || j < nlocal) ? 1.0 : 0.5;
      local[1] = std::max(local[1], (radsum - std::sqrt(rsq)) / (0.5 * radsum));
    }
  }
  double count = 0.0, worst = 0.0;
  MPI_Allreduce(&local[0], &count, 1, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&local[1], &worst, 1, MPI_DOUBLE, MPI_MAX, world);
  if (count > 0.0) {
    overlap_warned = 1;
    if (comm->me == 0)
      error->warning(FLERR,
                     "Pair style lubrough: {:.0f} pairs overlap by more than the asperity height "
                     "h_c (undeformed gap below -h_c), the deepest by {:.3g} of its mean radius: "
                     "their springs start far loaded and push them apart at once. Relax the "
                     "packing first (e.g. the compression stage of examples/in.shear: contact "
                     "only, fix viscous) or check the radii of the data file",
                     count, worst);
  }
}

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

/* ---------------------------------------------------------------------- */

using LawFn = void (*)(const LubRough::LawSettings &, const LubRough::HistoryLayout &,
                       const LubRough::LawStep &, const LubRough::PairInput &, double *, int &,
                       LubRough::PairForces &);

using RangeFn = bool (*)(const LubRough::LawSettings &, const LubRough::HistoryLayout &,
                         const LubRough::PairInput &, int, const double *);

template <int I> static constexpr LawFn law_of()
{
  if constexpr (LubRough::reachable_effects(I))
    return &LubRough::PairLaw<I>::evaluate;
  else
    return nullptr;
}
template <int I> static constexpr RangeFn range_test_of()
{
  if constexpr (LubRough::reachable_effects(I))
    return &LubRough::PairLaw<I>::interacts;
  else
    return nullptr;
}
template <int... I>
static std::array<LawFn, sizeof...(I)> make_laws(std::integer_sequence<int, I...>)
{
  return {{law_of<I>()...}};
}
template <int... I>
static std::array<RangeFn, sizeof...(I)> make_range_tests(std::integer_sequence<int, I...>)
{
  return {{range_test_of<I>()...}};
}

// the law and the range test of each set of effects, outside the force loops (single(), the
// stable-step estimate)
static const auto law_table =
    make_laws(std::make_integer_sequence<int, 1 << PairLubrough::NEFFECTS>{});
static const auto range_tests =
    make_range_tests(std::make_integer_sequence<int, 1 << PairLubrough::NEFFECTS>{});

/* whether a pair interacts (its range test), for the stable-step estimate */

bool PairLubrough::pair_interacts(const LubRough::PairInput &in, int touch,
                                  const double *hist) const
{
  return range_tests[law.effects](law, hlayout, in, touch, hist);
}

/* ---------------------------------------------------------------------- */

void PairLubrough::finish()
{
  double nall, nfloor;
  MPI_Allreduce(&ncollapse_run, &nall, 1, MPI_DOUBLE, MPI_SUM, world);
  MPI_Allreduce(&nfloor_run, &nfloor, 1, MPI_DOUBLE, MPI_SUM, world);
  double umin = (umin_ratio > 0.0) ? umin_ratio : BIG, uall;
  MPI_Allreduce(&umin, &uall, 1, MPI_DOUBLE, MPI_MIN, world);
  if (comm->me == 0 && (law.effects & LUBN) && uall < BIG) {
    utils::logmesg(lmp,
                   "Pair lubrough: smallest gap u/h_c = {:.6g} this run; {} pair-steps with a "
                   "collapsed gap (u < {} h_c), {} held at the gap floor {} h_c\n",
                   uall, (bigint) std::lround(nall), LubRough::COLLAPSE_RATIO,
                   (bigint) std::lround(nfloor), LubRough::GAP_FLOOR);
  }
  ncollapse_run = nfloor_run = 0;
  umin_ratio = 0.0;
}

/* ----------------------------------------------------------------------
   the gap state and twist torque are symmetric; F_t, M_roll and the separation flip sign
------------------------------------------------------------------------- */

void PairLubrough::transfer_history(double *source, double *target, int, int)
{
  for (int m = 0; m < hlayout.size; m++) target[m] = source[m];
  if (hlayout.ft >= 0)
    for (int m = 0; m < 3; m++) target[hlayout.ft + m] = -source[hlayout.ft + m];
  if (hlayout.mr >= 0)
    for (int m = 0; m < 3; m++) target[hlayout.mr + m] = -source[hlayout.mr + m];
  for (int m = 0; m < LubRough::GEO_SIZE; m++) target[hlayout.geo + m] = -source[hlayout.geo + m];
}

/* ---------------------------------------------------------------------- */

void PairLubrough::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        const LubRough::CoeffInput &c = coeffs.input(i, j);
        fwrite(&c.kn, sizeof(double), 1, fp);
        fwrite(&c.kt, sizeof(double), 1, fp);
        fwrite(&c.mu, sizeof(double), 1, fp);
        fwrite(&c.eps, sizeof(double), 1, fp);
        fwrite(&c.kn_mode, sizeof(int), 1, fp);
        fwrite(&c.kt_mode, sizeof(int), 1, fp);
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
        LubRough::CoeffInput &c = coeffs.input(i, j);
        if (me == 0) {
          utils::sfread(FLERR, &c.kn, sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.kt, sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.mu, sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.eps, sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.kn_mode, sizeof(int), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.kt_mode, sizeof(int), 1, fp, nullptr, error);
        }
        MPI_Bcast(&c.kn, 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&c.kt, 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&c.mu, 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&c.eps, 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&c.kn_mode, 1, MPI_INT, 0, world);
        MPI_Bcast(&c.kt_mode, 1, MPI_INT, 0, world);
      }
    }
  }
}

// the restart format: written first, as -RESTART_FORMAT (format 1, before the stored separation,
// began with eta > 0)
static constexpr double RESTART_FORMAT = 2.0;

void PairLubrough::write_restart_settings(FILE *fp)
{
  const double format = -RESTART_FORMAT;
  fwrite(&format, sizeof(double), 1, fp);
  fwrite(&law.eta, sizeof(double), 1, fp);
  fwrite(&law.cut_lub, sizeof(double), 1, fp);
  fwrite(&law.theta, sizeof(double), 1, fp);
  fwrite(&law.keps_ratio, sizeof(double), 1, fp);
  fwrite(&law.kroll, sizeof(double), 1, fp);
  fwrite(&law.effects, sizeof(int), 1, fp);
  fwrite(&law.exact, sizeof(int), 1, fp);
  // the step whose separations the histories hold, and its box
  fwrite(&geo_step, sizeof(bigint), 1, fp);
  fwrite(geo_box, sizeof(double), 6, fp);
}

void PairLubrough::read_restart_settings(FILE *fp)
{
  double first = 0.0;
  if (comm->me == 0) utils::sfread(FLERR, &first, sizeof(double), 1, fp, nullptr, error);
  MPI_Bcast(&first, 1, MPI_DOUBLE, 0, world);
  const int legacy = first > 0.0;
  if (!legacy && first != -RESTART_FORMAT)
    error->all(FLERR,
               "Pair style lubrough: the restart file has pair settings of format {} which this "
               "version ({}) cannot read; write it again with a matching LubRough",
               -first, RESTART_FORMAT);
  if (comm->me == 0) {
    if (legacy)
      law.eta = first;
    else
      utils::sfread(FLERR, &law.eta, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.cut_lub, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.theta, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.keps_ratio, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.kroll, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.effects, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.exact, sizeof(int), 1, fp, nullptr, error);
    if (!legacy) {
      utils::sfread(FLERR, &geo_step, sizeof(bigint), 1, fp, nullptr, error);
      utils::sfread(FLERR, geo_box, sizeof(double), 6, fp, nullptr, error);
    }
  }
  MPI_Bcast(&law.eta, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.cut_lub, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.theta, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.keps_ratio, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.kroll, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.effects, 1, MPI_INT, 0, world);
  MPI_Bcast(&law.exact, 1, MPI_INT, 0, world);
  if (!LubRough::reachable_effects(law.effects))
    error->all(FLERR,
               "Pair style lubrough: the restart file holds the effect set {}, which this "
               "version does not accept; the file is damaged or of another program",
               law.effects);
  if (legacy) {
    geo_step = -1;
    if (comm->me == 0)
      error->warning(FLERR,
                     "Pair style lubrough: restart file of an older LubRough (format 1, without "
                     "the pairs' separations): the first force computation of the next run uses "
                     "the current separations, so pairs across a sheared boundary start with a "
                     "small kick; a restart file written by this version continues exactly");
  }
  MPI_Bcast(&geo_step, 1, MPI_LMP_BIGINT, 0, world);
  MPI_Bcast(geo_box, 6, MPI_DOUBLE, 0, world);

  law.set_derived();
  set_history_layout();
}

/* ---------------------------------------------------------------------- */

void PairLubrough::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    const LubRough::CoeffInput &c = coeffs.input(i, i);
    utils::print(fp, "{} {} {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i, c.kn_mode ? "E" : "kn",
                 c.kn, c.kt_mode ? "ktratio" : "kt", c.kt, c.mu, c.eps);
  }
}

void PairLubrough::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      // mixed pairs are written with their mixed values where these are type-pair constants
      const LubRough::CoeffInput &g = coeffs.input(i, j);
      const LubRough::TypeCoeff &c = coeffs.at(i, j);
      if (setflag[i][j])
        utils::print(fp, "{} {} {} {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i, j,
                     g.kn_mode ? "E" : "kn", g.kn, g.kt_mode ? "ktratio" : "kt", g.kt, g.mu, g.eps);
      else if (!c.kn_e && c.eps_i == c.eps_j)
        utils::print(fp, "{} {} kn {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i, j, c.kn_i,
                     c.kt_ratio ? "ktratio" : "kt", c.kt, c.mu, c.eps_i);
      else
        error->all(FLERR,
                   "Pair lubrough: write_data pair ij cannot express the mixed coefficients "
                   "of types {} {} (Young's modulus and roughness act per atom); use 'pair ii'",
                   i, j);
    }
  }
}

/* ---------------------------------------------------------------------- */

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
  std::vector<double> scratch(hlayout.size, 0.0);
  if (jj < jnum) {
    touch = fix_history->firstflag[i][jj];
    hist = &fix_history->firstvalue[i][hlayout.size * jj];
  } else
    hist = scratch.data();

  LubRough::PairInput in;
  in.del = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
  in.v = {v[i][0] - v[j][0], v[i][1] - v[j][1], v[i][2] - v[j][2]};
  in.wi = LubRough::vec(omega[i]);
  in.wj = LubRough::vec(omega[j]);
  in.ri = radius[i];
  in.rj = radius[j];
  fill_coeffs(in, itype, jtype);

  in.r = norm(in.del);
  in.un = in.r - (in.ri + in.rj);
  const int e = law.effects;
  if (!range_tests[e](law, hlayout, in, touch, hist)) return 0.0;
  LubRough::PairForces o;
  law_table[e](law, hlayout, LubRough::LawStep{update->dt, 0}, in, hist, touch, o);
  fforce = (o.fn_lub + o.fn_con) / in.r;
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
  if (strcmp(str, "eta") == 0) return (void *) &law.eta;
  if (strcmp(str, "cut_lub") == 0) return (void *) &law.cut_lub;
  if (strcmp(str, "effects") == 0) return (void *) &law.effects;
  dim = 2;
  if (strcmp(str, "wsplit") == 0) return (void *) wsplit;
  return nullptr;
}

/* ---------------------------------------------------------------------- */

int PairLubrough::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  if (comm_mode == 1) {
    for (int i = first; i < first + n; i++) buf[m++] = kstiff[i];
    return m;
  }
  for (int i = first; i < first + n; i++)
    for (int k = 0; k < NSTRESS; k++) buf[m++] = vsplit[i][k];
  return m;
}

void PairLubrough::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  if (comm_mode == 1) {
    for (int i = 0; i < n; i++) kstiff[list[i]] += buf[m++];
    return;
  }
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
  bytes += (double) nmax_kstiff * sizeof(double);
  bytes += (double) ncand_max * (sizeof(int) + sizeof(double));
  return bytes;
}
