/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The imposed affine velocity field U(x) = A x + b shared by fix
   lubrough/drag, fix lubrough/floor and compute lubrough/stress:
   - DEFORM: the field of fix deform, exactly as compute temp/deform,
     U = h_rate lamda + h_ratelo, lamda = h_inv (x - boxlo)
   - ERATE: an explicit simple shear U = gdot (x_g - origin) e_f
   - NONE: U = 0
------------------------------------------------------------------------- */

#ifndef LMP_LUBROUGH_AFFINE_H
#define LMP_LUBROUGH_AFFINE_H

#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_deform.h"
#include "lammps.h"
#include "lmptype.h"
#include "modify.h"
#include "utils.h"

#include <string>

namespace LAMMPS_NS {
class LubroughAffine {
 public:
  enum { AUTO, DEFORM, ERATE, NONE };
  int mode = AUTO;           // as given by the user
  int active = NONE;         // resolved in init(): DEFORM, ERATE or NONE
  std::string deform_id;     // fix deform named by the user (empty: any)
  double erate = 0.0;        // ERATE: shear rate
  int flow = 0, grad = 1;    // ERATE: flow and gradient dimensions
  double origin = 0.0;       // ERATE: gradient coordinate where U = 0

  // parse one keyword at arg[iarg]; returns the number of words used, 0 if not a field keyword
  int parse(int iarg, int narg, char **arg, const std::string &style, LAMMPS *lmp)
  {
    const std::string kw = arg[iarg];
    if (kw == "deform") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, style + " deform", lmp->error);
      if (mode == ERATE)
        lmp->error->all(FLERR, "{}: keywords deform and erate exclude each other", style);
      mode = DEFORM;
      deform_id = arg[iarg + 1];
      return 2;
    } else if (kw == "erate") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, style + " erate", lmp->error);
      if (mode == DEFORM)
        lmp->error->all(FLERR, "{}: keywords deform and erate exclude each other", style);
      mode = ERATE;
      erate = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      return 2;
    } else if (kw == "axis") {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, style + " axis", lmp->error);
      flow = dim_index(arg[iarg + 1], style, lmp);
      grad = dim_index(arg[iarg + 2], style, lmp);
      if (flow == grad)
        lmp->error->all(FLERR, "{} axis: the flow and gradient dimensions must differ, got {} {}",
                        style, arg[iarg + 1], arg[iarg + 2]);
      axis_given = 1;
      return 3;
    } else if (kw == "origin") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, style + " origin", lmp->error);
      origin = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      origin_given = 1;
      return 2;
    }
    return 0;
  }

  // after parsing: axis/origin only make sense with erate
  void check(const std::string &style, LAMMPS *lmp) const
  {
    if ((axis_given || origin_given) && mode != ERATE)
      lmp->error->all(FLERR, "{}: keywords axis and origin require the erate keyword", style);
  }

  // resolve the field: require_field = 1 makes a missing field an error
  void init(const std::string &style, LAMMPS *lmp, int require_field)
  {
    auto deforms = lmp->modify->get_fix_by_style("^deform");
    if (mode == DEFORM) {
      auto ifix = lmp->modify->get_fix_by_id(deform_id);
      if (!ifix) lmp->error->all(FLERR, "{}: fix deform ID {} does not exist", style, deform_id);
      if (!utils::strmatch(ifix->style, "^deform"))
        lmp->error->all(FLERR, "{}: fix {} is of style {}, not deform", style, deform_id,
                        ifix->style);
      active = DEFORM;
    } else if (mode == ERATE) {
      active = ERATE;
      if (grad >= lmp->domain->dimension || flow >= lmp->domain->dimension)
        lmp->error->all(FLERR, "{}: erate axis uses z in a 2d simulation", style);
    } else if (deforms.size() > 0)
      active = DEFORM;
    else
      active = NONE;
    if (require_field && active == NONE)
      lmp->error->all(FLERR,
                      "{} needs an imposed affine field: define a fix deform or use the "
                      "erate keyword",
                      style);
    if (active == DEFORM && deforms.size() > 0) {
      auto deform = dynamic_cast<FixDeform *>(deforms[0]);
      if (deform && deform->remapflag != Domain::V_REMAP && lmp->comm->me == 0)
        lmp->error->warning(FLERR,
                            "{}: fix {} does not use 'remap v'; the affine field of the "
                            "box deformation is used anyway",
                            style, deform->id);
    }
  }

  // U at position x (as stored by LAMMPS, not necessarily inside the box)
  void velocity(const Domain *domain, const double *x, double *u) const
  {
    if (active == DEFORM) {
      const double *h_rate = domain->h_rate;
      const double *h_ratelo = domain->h_ratelo;
      const double *h_inv = domain->h_inv;
      const double *lo = domain->boxlo;
      // lamda exactly as Domain::x2lamda()
      const double d0 = x[0] - lo[0], d1 = x[1] - lo[1], d2 = x[2] - lo[2];
      const double l0 = h_inv[0] * d0 + h_inv[5] * d1 + h_inv[4] * d2;
      const double l1 = h_inv[1] * d1 + h_inv[3] * d2;
      const double l2 = h_inv[2] * d2;
      u[0] = h_rate[0] * l0 + h_rate[5] * l1 + h_rate[4] * l2 + h_ratelo[0];
      u[1] = h_rate[1] * l1 + h_rate[3] * l2 + h_ratelo[1];
      u[2] = h_rate[2] * l2 + h_ratelo[2];
    } else {
      u[0] = u[1] = u[2] = 0.0;
      if (active == ERATE) u[flow] = erate * (x[grad] - origin);
    }
  }

  // velocity gradient A (U = A x + b), row-major A[a][b] = dU_a/dx_b
  void gradient(const Domain *domain, double A[3][3]) const
  {
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) A[a][b] = 0.0;
    if (active == DEFORM) {
      // A = Hdot H^-1, both upper triangular in Voigt order (xx, yy, zz, yz, xz, xy)
      const double *r = domain->h_rate;
      const double *hi = domain->h_inv;
      A[0][0] = r[0] * hi[0];
      A[0][1] = r[0] * hi[5] + r[5] * hi[1];
      A[0][2] = r[0] * hi[4] + r[5] * hi[3] + r[4] * hi[2];
      A[1][1] = r[1] * hi[1];
      A[1][2] = r[1] * hi[3] + r[3] * hi[2];
      A[2][2] = r[2] * hi[2];
    } else if (active == ERATE)
      A[flow][grad] = erate;
  }

  // angular velocity of the affine flow: half its vorticity, Omega = curl(U) / 2
  void spin(const Domain *domain, double *w) const
  {
    double A[3][3];
    gradient(domain, A);
    w[0] = 0.5 * (A[2][1] - A[1][2]);
    w[1] = 0.5 * (A[0][2] - A[2][0]);
    w[2] = 0.5 * (A[1][0] - A[0][1]);
  }

  // U(unmapped x) - U(x): the velocity jump of the image given by the image flags
  void image_velocity(const Domain *domain, imageint image, double *du) const
  {
    const int xbox = (image & IMGMASK) - IMGMAX;
    const int ybox = (image >> IMGBITS & IMGMASK) - IMGMAX;
    const int zbox = (image >> IMG2BITS) - IMGMAX;
    if (active == DEFORM) {
      const double *r = domain->h_rate;
      du[0] = r[0] * xbox + r[5] * ybox + r[4] * zbox;
      du[1] = r[1] * ybox + r[3] * zbox;
      du[2] = r[2] * zbox;
    } else {
      du[0] = du[1] = du[2] = 0.0;
      if (active == ERATE) {
        const double *h = domain->h;
        const double off[3] = {h[0] * xbox + h[5] * ybox + h[4] * zbox, h[1] * ybox + h[3] * zbox,
                               h[2] * zbox};
        du[flow] = erate * off[grad];
      }
    }
  }

  // rates that define the field, to detect a change of the field between steps or runs
  void signature(const Domain *domain, double *sig) const
  {
    for (int m = 0; m < 9; m++) sig[m] = 0.0;
    sig[9] = active;
    if (active == DEFORM) {
      for (int m = 0; m < 6; m++) sig[m] = domain->h_rate[m];
      for (int m = 0; m < 3; m++) sig[6 + m] = domain->h_ratelo[m];
    } else if (active == ERATE) {
      sig[0] = erate;
      sig[1] = flow;
      sig[2] = grad;
      sig[3] = origin;
    }
  }
  static constexpr int NSIG = 10;

 private:
  int axis_given = 0, origin_given = 0;

  static int dim_index(const char *s, const std::string &style, LAMMPS *lmp)
  {
    const std::string d = s;
    if (d == "x") return 0;
    if (d == "y") return 1;
    if (d == "z") return 2;
    lmp->error->all(FLERR, "{} axis: expected x, y or z, got '{}'", style, d);
    return -1;
  }
};

}    // namespace LAMMPS_NS

#endif
