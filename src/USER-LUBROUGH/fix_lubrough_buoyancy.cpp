/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Gravity with buoyancy on spheres: F = (rho_p - rho_f) V_p g
------------------------------------------------------------------------- */

#include "fix_lubrough_buoyancy.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "input.h"
#include "math_const.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using MathConst::MY_PI;

/* ---------------------------------------------------------------------- */

FixLubroughBuoyancy::FixLubroughBuoyancy(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), mstr(nullptr)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "fix lubrough/buoyancy", error);

  dynamic_group_allow = 1;
  scalar_flag = 1;
  vector_flag = 1;
  size_vector = 3;
  global_freq = 1;
  extscalar = 1;
  extvector = 1;
  energy_global_flag = 1;

  magnitude = 0.0;
  dir[0] = dir[1] = dir[2] = 0.0;
  rhof = -1.0;
  mvar = -1;
  int gset = 0;

  int iarg = 3;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "g") {
      if (iarg + 5 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/buoyancy g", error);
      if (utils::strmatch(arg[iarg + 1], "^v_")) {
        delete[] mstr;
        mstr = utils::strdup(arg[iarg + 1] + 2);
      } else {
        magnitude = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (magnitude < 0.0)
          error->all(FLERR,
                     "Fix lubrough/buoyancy g magnitude must be >= 0 (the direction gives "
                     "the sign), got {}",
                     magnitude);
      }
      double d[3];
      for (int k = 0; k < 3; k++) d[k] = utils::numeric(FLERR, arg[iarg + 2 + k], false, lmp);
      if (domain->dimension == 2 && d[2] != 0.0)
        error->all(FLERR, "Fix lubrough/buoyancy g direction must have gz = 0 in a 2d simulation");
      const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (len == 0.0)
        error->all(FLERR, "Fix lubrough/buoyancy g direction vector must not be zero");
      for (int k = 0; k < 3; k++) dir[k] = d[k] / len;
      gset = 1;
      iarg += 5;
    } else if (kw == "rhof") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/buoyancy rhof", error);
      rhof = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (rhof < 0.0)
        error->all(FLERR, "Fix lubrough/buoyancy fluid density rhof must be >= 0, got {}", rhof);
      iarg += 2;
    } else
      error->all(FLERR, "Unknown fix lubrough/buoyancy keyword '{}'", kw);
  }
  if (!gset) error->all(FLERR, "Fix lubrough/buoyancy requires the g keyword");
  if (rhof < 0.0) error->all(FLERR, "Fix lubrough/buoyancy requires the rhof keyword");

  if (!atom->radius_flag || !atom->rmass_flag)
    error->all(FLERR,
               "Fix lubrough/buoyancy requires atom attributes radius and rmass "
               "(atom_style sphere)");

  eng = eng_all = 0.0;
  fsum[0] = fsum[1] = fsum[2] = 0.0;
  fsum_all[0] = fsum_all[1] = fsum_all[2] = 0.0;
  reduced = 0;
}

/* ---------------------------------------------------------------------- */

FixLubroughBuoyancy::~FixLubroughBuoyancy()
{
  delete[] mstr;
}

/* ---------------------------------------------------------------------- */

int FixLubroughBuoyancy::setmask()
{
  int mask = 0;
  mask |= POST_FORCE;
  mask |= MIN_POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixLubroughBuoyancy::init()
{
  if (mstr) {
    mvar = input->variable->find(mstr);
    if (mvar < 0) error->all(FLERR, "Variable {} for fix lubrough/buoyancy does not exist", mstr);
    if (!input->variable->equalstyle(mvar))
      error->all(FLERR, "Variable {} for fix lubrough/buoyancy is not equal-style", mstr);
  }
}

/* ---------------------------------------------------------------------- */

void FixLubroughBuoyancy::setup(int vflag)
{
  post_force(vflag);
}

void FixLubroughBuoyancy::min_setup(int vflag)
{
  post_force(vflag);
}

void FixLubroughBuoyancy::min_post_force(int vflag)
{
  post_force(vflag);
}

/* ----------------------------------------------------------------------
   F_i = m_i g (1 - rho_f / rho_i), rho_i = m_i / (4/3 pi r_i^3);
   energy -F_i . x_i with unwrapped coordinates
------------------------------------------------------------------------- */

void FixLubroughBuoyancy::post_force(int /*vflag*/)
{
  if (mstr) {
    modify->clearstep_compute();
    magnitude = input->variable->compute_equal(mvar);
    modify->addstep_compute(update->ntimestep + 1);
  }

  double **x = atom->x;
  double **f = atom->f;
  double *rmass = atom->rmass;
  double *radius = atom->radius;
  imageint *image = atom->image;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  const double g[3] = {magnitude * dir[0], magnitude * dir[1], magnitude * dir[2]};
  const double vfactor = 4.0 * MY_PI / 3.0;
  eng = 0.0;
  fsum[0] = fsum[1] = fsum[2] = 0.0;
  reduced = 0;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double r = radius[i];
    const double vol = vfactor * r * r * r;
    // (m - rho_f V) g = m g (1 - rho_f / rho_p), well defined for any mass
    const double meff = rmass[i] - rhof * vol;
    double unwrap[3];
    domain->unmap(x[i], image[i], unwrap);
    for (int k = 0; k < 3; k++) {
      const double fk = meff * g[k];
      f[i][k] += fk;
      fsum[k] += fk;
      eng -= fk * unwrap[k];
    }
  }
}

/* ---------------------------------------------------------------------- */

double FixLubroughBuoyancy::compute_scalar()
{
  if (!reduced) {
    MPI_Allreduce(fsum, fsum_all, 3, MPI_DOUBLE, MPI_SUM, world);
    MPI_Allreduce(&eng, &eng_all, 1, MPI_DOUBLE, MPI_SUM, world);
    reduced = 1;
  }
  return eng_all;
}

/* ---------------------------------------------------------------------- */

double FixLubroughBuoyancy::compute_vector(int n)
{
  compute_scalar();
  return fsum_all[n];
}
