/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The stable time-step estimators of pair_style lubrough (the bound for 12
   fully engaged springs, the estimate from the springs engaged) and the
   report at the first force computation of a run. fix lubrough/timestep
   calls them; the pair style does not depend on the fix.
------------------------------------------------------------------------- */

#include "pair_lubrough.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

static constexpr double DT_SAFETY = 0.4;      // Gershgorin bound for 12 contacts, Verlet
static constexpr double DT_ENGAGED = 1.94;    // see engaged_timestep()
static constexpr double BIG = 1.0e300;

/* ----------------------------------------------------------------------
   stable time step bound: Verlet with up to 12 fully engaged stiffest springs
   per sphere; it does not depend on the state (fix lubrough/timestep caps
   its step at a multiple of it)
------------------------------------------------------------------------- */

double PairLubrough::bound_timestep(double &kmax, double &mmin)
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

  const bool tangential = law.effects & (FRICTION | LUBT);
  const bool rot = law.effects & (ROLL | TWIST);
  kmax = 0.0;
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      const LubRough::TypeCoeff &c = coeffs.at(i, j);
      double kn;
      if (c.kn_e)
        kn = MAX(c.kn_i, c.kn_j) * rmax;
      else
        kn = c.kn_i;
      const double kt = c.kt_ratio ? c.kt * kn : c.kt;
      // normal mode k_n; tangential mode at the contact point sees 1/m + r^2/I = 3.5/m;
      // the rotational springs law.kroll k_t a^2 act on I = 0.4 m a^2
      double k = kn;
      double ktan = 0.0;
      if (tangential) ktan += 3.5 * kt;
      if (rot) ktan += 2.5 * law.kroll * kt;
      kmax = MAX(kmax, MAX(k, ktan));
    }
  }
  if (kmax <= 0.0 || mmin >= BIG) return 0.0;
  return DT_SAFETY * std::sqrt(mmin / kmax);
}

/* ----------------------------------------------------------------------
   the stable step from the springs engaged: per sphere, K_i = sum over its
   pairs in range of the step stiffnesses (normal + 3.5 tangential + 2.5
   rotational / r_i^2, LubRough::sphere_stiffness; a slipping contact has no
   friction spring engaged, LubRough::pair_slipping), and
   dt = DT_ENGAGED min_i sqrt(m_i / K_i). Verlet is stable for omega dt < 2
   and Gershgorin bounds omega^2 by 2 K_i / m_i, so sqrt(2) sqrt(m/K) is a
   strict bound; the modes of a packing do not load a sphere's springs all
   at once, and DT_ENGAGED is the constant the measured stability limits of
   dense sheared packings allow (doc/performance.md, "The time step the
   physics allows")
------------------------------------------------------------------------- */

double PairLubrough::engaged_timestep(double dt, double &kmax, double &mass)
{
  kmax = mass = 0.0;
  if (!list || !fix_history || !fix_history->firstvalue || dt <= 0.0) return 0.0;
  double **x = atom->x;
  double *radius = atom->radius;
  double *rmass = atom->rmass;
  int *type = atom->type;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + atom->nghost;
  const int newton_pair = force->newton_pair;
  if (atom->nmax > nmax_kstiff) {
    memory->destroy(kstiff);
    nmax_kstiff = atom->nmax;
    memory->create(kstiff, nmax_kstiff, "pair:kstiff");
  }
  for (int i = 0; i < nall; i++) kstiff[i] = 0.0;

  const int nhist = hlayout.size;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int *touch = fix_history->firstflag[i];
    const double *allhistory = fix_history->firstvalue[i];
    for (int jj = 0; jj < list->numneigh[i]; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double *hp = &allhistory[nhist * jj];
      LubRough::PairInput in;
      in.ri = radius[i];
      in.rj = radius[j];
      in.r = std::sqrt((x[i][0] - x[j][0]) * (x[i][0] - x[j][0]) +
                       (x[i][1] - x[j][1]) * (x[i][1] - x[j][1]) +
                       (x[i][2] - x[j][2]) * (x[i][2] - x[j][2]));
      in.un = in.r - (in.ri + in.rj);
      fill_coeffs(in, type[i], type[j]);
      if (!pair_interacts(in, touch[jj], hp)) continue;
      const double u = LubRough::pair_gap(law, hlayout, in, touch[jj], hp);
      const bool slips = LubRough::pair_slipping(law, hlayout, in, u, touch[jj], hp);
      const LubRough::StepStiffness k = LubRough::step_stiffness(law, in, u, dt, slips);
      kstiff[i] += LubRough::sphere_stiffness(k, in.ri);
      if (newton_pair || j < nlocal) kstiff[j] += LubRough::sphere_stiffness(k, in.rj);
    }
  }
  if (newton_pair) {
    comm_mode = 1;
    comm->reverse_comm(this, 1);
    comm_mode = 0;
  }

  // the sphere with the smallest m/K sets the step
  double best[2] = {BIG, 0.0};    // m/K, K
  double mbest = 0.0;
  for (int i = 0; i < nlocal; i++) {
    if (kstiff[i] <= 0.0) continue;
    if (rmass[i] <= 0.0)
      error->one(FLERR,
                 "Pair lubrough: atom {} has mass {} but engaged springs; a stable time step "
                 "needs positive masses (set density or mass)",
                 atom->tag[i], rmass[i]);
    const double r = rmass[i] / kstiff[i];
    if (r < best[0]) {
      best[0] = r;
      best[1] = kstiff[i];
      mbest = rmass[i];
    }
  }
  struct {
    double v;
    int rank;
  } mine{best[0], comm->me}, all;
  MPI_Allreduce(&mine, &all, 1, MPI_DOUBLE_INT, MPI_MINLOC, world);
  if (all.v >= BIG) return 0.0;
  double km[2] = {best[1], mbest};
  MPI_Bcast(km, 2, MPI_DOUBLE, all.rank, world);
  kmax = km[0];
  mass = km[1];
  return DT_ENGAGED * std::sqrt(all.v);
}

/* ----------------------------------------------------------------------
   once per init, after the first force computation: both estimates, and a
   warning if the time step exceeds the engaged one (the bound without pairs)
------------------------------------------------------------------------- */

void PairLubrough::report_timestep()
{
  dt_check = 0;
  double kbound, mmin, keng, meng;
  const double dtbound = bound_timestep(kbound, mmin);
  const double dteng = engaged_timestep(update->dt, keng, meng);
  if (comm->me != 0) return;
  if (dteng > 0.0)
    utils::logmesg(lmp,
                   "Pair lubrough: estimated stable time step from the springs engaged: {:.6g} "
                   "(at time step {:.6g}: stiffest sphere K = {:.6g}, mass {:.6g}); bound for 12 "
                   "fully engaged springs: {:.6g} (stiffest spring {:.6g}, lightest sphere mass "
                   "{:.6g})\n",
                   dteng, update->dt, keng, meng, dtbound, kbound, mmin);
  else
    utils::logmesg(lmp,
                   "Pair lubrough: no pairs engaged yet; bound for 12 fully engaged springs: "
                   "{:.6g} (stiffest spring {:.6g}, lightest sphere mass {:.6g}); time step in "
                   "use {:.6g}\n",
                   dtbound, kbound, mmin, update->dt);
  const double ref = dteng > 0.0 ? dteng : dtbound;
  // a fix lubrough/timestep with reset yes sets the step right after this setup force
  // computation (and says so): no warning about the step it replaces
  if (ref > 0.0 && update->dt > ref * (1.0 + 1.0e-6) && !dt_warned && !timestep_reset) {
    error->warning(FLERR,
                   "Pair lubrough: the time step {} exceeds the estimated stable step {} ({}); "
                   "fix lubrough/timestep sets it from the springs engaged",
                   update->dt, ref, dteng > 0.0 ? "springs engaged" : "bound, no pairs yet");
    dt_warned = 1;
  }
}
