/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   What the force loops of pair_style lubrough share (generic, plain and
   batch kernels): the coefficients of a pair from its type pair and radii,
   the tallies of a pair, the forces on its two atoms, the reset of a pair
   that left the range. Internal to pair_lubrough*.cpp.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUBROUGH_KERNEL_H
#define LMP_PAIR_LUBROUGH_KERNEL_H

#include "lubrough_pair_law.h"
#include "lubrough_type_coeffs.h"

namespace LAMMPS_NS {
namespace LubroughKernel {

  using LubRough::Vec3;

  /* ----------------------------------------------------------------------
   the coefficients of a pair from its types and radii (E per atom, eps per surface)
------------------------------------------------------------------------- */

  LUBROUGH_INLINE double coeff_kn(const LubRough::TypeCoeff &c, double ri, double rj)
  {
    if (c.kn_e) {
      const double ei = c.kn_i * ri, ej = c.kn_j * rj;
      return 2.0 * ei * ej / (ei + ej);
    }
    return c.kn_i;
  }

  LUBROUGH_INLINE double coeff_hc(const LubRough::TypeCoeff &c, double ri, double rj)
  {
    return c.eps_i * ri + c.eps_j * rj;
  }

  LUBROUGH_INLINE double coeff_kt(const LubRough::TypeCoeff &c, double kn)
  {
    return c.kt_ratio ? c.kt * kn : c.kt;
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

  /* the smallest u/h_c seen (0: none yet): the smallest of the ratios, so the same value in any
   order (the batch kernel takes it in vector lanes) */

  LUBROUGH_INLINE void track_gap(double &umin, double u, double hc)
  {
    const double g = u / hc;
    if (umin == 0.0 || g < umin) umin = g;
  }

  /* the counters of pvector: pairs, contacts, extra sub-steps, fallbacks (read on tallied steps
   only), collapsed and floored gaps (summed over the run for finish()), smallest u/h_c */

  LUBROUGH_INLINE void count_pair(double *cnt, double &umin, const LubRough::PairForces &o,
                                  double wgt, double hc, bool lubn, bool split)
  {
    if (split) {
      cnt[0] += wgt;
      if (o.incontact) cnt[1] += wgt;
      cnt[2] += wgt * (o.stats.nsub > 1 ? o.stats.nsub - 1 : 0);
      cnt[3] += wgt * o.stats.fallback;
    }
    if (o.collapsed) cnt[4] += wgt;
    if (o.stats.floored) cnt[5] += wgt;
    if (lubn) track_gap(umin, o.u, hc);
  }

  /* a branch rarely taken, for the compiler's layout of the code (no effect on any result) */

#if defined(__GNUC__)
#define LUBROUGH_UNLIKELY(c) __builtin_expect(!!(c), 0)
#else
#define LUBROUGH_UNLIKELY(c) (c)
#endif

  /* a hint to fetch the cache line of p for writing (no effect on any result) */

  LUBROUGH_INLINE void lubrough_prefetch_write(const double *p)
  {
#if defined(__GNUC__)
    __builtin_prefetch(p, 1);
#else
    (void) p;
#endif
  }

  /* the force of a pair on i (added to its rows fi_row, ti_row: f[i], torque[i], or sums kept in
   registers) and -f on j, and the torques, j's only where j is owned or newton is on (jown) */

  template <bool TORQUE>
  LUBROUGH_INLINE void add_pair_forces(double *fi_row, double *ti_row, double **f, double **torque,
                                       int j, bool jown, const LubRough::Vec3 &fi,
                                       const LubRough::Vec3 &ti, const LubRough::Vec3 &tj)
  {
    fi_row[0] += fi.x;
    fi_row[1] += fi.y;
    fi_row[2] += fi.z;
    if (TORQUE) {
      ti_row[0] += ti.x;
      ti_row[1] += ti.y;
      ti_row[2] += ti.z;
    }
    if (jown) {
      f[j][0] -= fi.x;
      f[j][1] -= fi.y;
      f[j][2] -= fi.z;
      if (TORQUE) {
        torque[j][0] += tj.x;
        torque[j][1] += tj.y;
        torque[j][2] += tj.z;
      }
    }
  }

  /* forget the state of a pair that left the range */

  LUBROUGH_INLINE void drop_pair(int &touch, double *hist, int n)
  {
    if (touch) {
      touch = 0;
      for (int m = 0; m < n; m++) hist[m] = 0.0;
    }
  }

}    // namespace LubroughKernel
}    // namespace LAMMPS_NS

#endif
