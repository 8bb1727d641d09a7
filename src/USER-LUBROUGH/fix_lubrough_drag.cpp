/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Mean-field Stokes drag toward the imposed affine flow:
   F = -6 pi eta_d r (v - U(x)), T = -8 pi eta_d r^3 (omega - Omega)
------------------------------------------------------------------------- */

#include "fix_lubrough_drag.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lubrough_affine.h"
#include "math_const.h"
#include "pair.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using MathConst::MY_PI;

static const char *const STYLE = "Fix lubrough/drag";

/* ---------------------------------------------------------------------- */

FixLubroughDrag::FixLubroughDrag(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), field(new LubroughAffine)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix lubrough/drag", error);

  dynamic_group_allow = 1;
  vector_flag = 1;
  size_vector = 4;
  global_freq = 1;
  extvector = 1;
  // no virial: x . F of a drag toward an affine field depends on the origin in a periodic
  // Lees-Edwards box; thermo_virial stays 0
  thermo_virial = 0;

  eta_abs = fraction = -1.0;
  eta_d = 0.0;
  rotation = 0;
  for (int k = 0; k < 3; k++) dims[k] = 1;

  int iarg = 3;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "eta" || kw == "fraction") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/drag " + kw, error);
      if (eta_abs >= 0.0 || fraction >= 0.0)
        error->all(FLERR, "Fix lubrough/drag: give one of eta or fraction, not both");
      const double val = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (val <= 0.0) error->all(FLERR, "Fix lubrough/drag {} must be > 0, got {}", kw, val);
      if (kw == "eta")
        eta_abs = val;
      else
        fraction = val;
      iarg += 2;
    } else if (kw == "dims") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/drag dims", error);
      const std::string d = arg[iarg + 1];
      for (int k = 0; k < 3; k++) dims[k] = 0;
      for (const char c : d) {
        const int k = (c == 'x') ? 0 : (c == 'y') ? 1 : (c == 'z') ? 2 : -1;
        if (k < 0 || dims[k])
          error->all(FLERR,
                     "Fix lubrough/drag dims '{}': give each of x, y, z at most once (e.g. dims x "
                     "for the flow direction only, dims xyz for all)",
                     d);
        dims[k] = 1;
      }
      if (d.empty()) error->all(FLERR, "Fix lubrough/drag dims: give at least one of x, y, z");
      iarg += 2;
    } else if (kw == "rotation") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/drag rotation", error);
      rotation = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else {
      const int n = field->parse(iarg, narg, arg, STYLE, lmp);
      if (n == 0) error->all(FLERR, "Unknown fix lubrough/drag keyword '{}'", kw);
      iarg += n;
    }
  }
  field->check(STYLE, lmp);
  if (eta_abs < 0.0 && fraction < 0.0)
    error->all(FLERR, "Fix lubrough/drag requires the drag viscosity: eta <value> or fraction <f>");

  if (!atom->radius_flag) error->all(FLERR, "Fix lubrough/drag requires atom attribute radius");
  if (rotation && (!atom->omega_flag || !atom->torque_flag))
    error->all(FLERR, "Fix lubrough/drag rotation yes requires atom attributes omega and torque");

  for (int m = 0; m < 4; m++) stats[m] = stats_all[m] = 0.0;
  reduced = 0;
}

/* ---------------------------------------------------------------------- */

FixLubroughDrag::~FixLubroughDrag()
{
  delete field;
}

/* ---------------------------------------------------------------------- */

int FixLubroughDrag::setmask()
{
  int mask = 0;
  mask |= POST_FORCE;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixLubroughDrag::init()
{
  if (fraction > 0.0) {
    if (!force->pair)
      error->all(FLERR, "Fix lubrough/drag fraction requires a pair style with a viscosity eta");
    int dim = -1;
    auto peta = (double *) force->pair->extract("eta", dim);
    if (!peta || dim != 0)
      error->all(FLERR, "Fix lubrough/drag fraction: pair style {} has no viscosity eta",
                 force->pair_style);
    eta_d = fraction * (*peta);
  } else
    eta_d = eta_abs;
  field->init(STYLE, lmp, 0);
}

/* ---------------------------------------------------------------------- */

void FixLubroughDrag::setup(int vflag)
{
  post_force(vflag);
}

/* ---------------------------------------------------------------------- */

void FixLubroughDrag::post_force(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  double **f = atom->f;
  double **omega = atom->omega;
  double **torque = atom->torque;
  double *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  const double ct = 6.0 * MY_PI * eta_d;
  const double cr = 8.0 * MY_PI * eta_d;
  double spin[3] = {0.0, 0.0, 0.0};
  if (rotation) field->spin(domain, spin);

  for (int m = 0; m < 4; m++) stats[m] = 0.0;
  reduced = 0;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double r = radius[i];
    double u[3];
    field->velocity(domain, x[i], u);
    const double gam = ct * r;
    for (int k = 0; k < 3; k++) {
      if (!dims[k]) continue;
      const double dv = v[i][k] - u[k];
      const double fk = -gam * dv;
      f[i][k] += fk;
      stats[k] += fk;
      stats[3] += fk * dv;
    }
    if (rotation) {
      const double gr = cr * r * r * r;
      for (int k = 0; k < 3; k++) {
        const double dw = omega[i][k] - spin[k];
        const double tk = -gr * dw;
        torque[i][k] += tk;
        stats[3] += tk * dw;
      }
    }
  }
}

/* ----------------------------------------------------------------------
   0-2: total drag force, 3: dissipated power sum F.(v-U) [+ T.(omega-Omega)] <= 0
------------------------------------------------------------------------- */

double FixLubroughDrag::compute_vector(int n)
{
  if (!reduced) {
    MPI_Allreduce(stats, stats_all, 4, MPI_DOUBLE, MPI_SUM, world);
    reduced = 1;
  }
  return stats_all[n];
}
