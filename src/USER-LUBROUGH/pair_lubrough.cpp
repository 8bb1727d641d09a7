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
  use_wide = wide_kernels() ? 1 : 0;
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
