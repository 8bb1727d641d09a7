/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Principal values and axes of a 3x3 tensor (its symmetric part) with
   Eigen's self-adjoint eigensolver, free of LAMMPS bookkeeping; used by
   compute lubrough/fabric and compute lubrough/stress (principal yes)
------------------------------------------------------------------------- */

#ifndef LUBROUGH_TENSOR_H
#define LUBROUGH_TENSOR_H

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>

namespace LubRough {

// the principal values of a tensor in ascending order, value[0] <= value[1] <= value[2], and
// its unit axes, axis[k] the axis of value[k]. Each axis is signed so that its component of
// largest magnitude is positive (the first of equal ones): an axis is a direction, defined up to
// its sign, and this convention makes the output reproducible.
struct Principal {
  double value[3];
  double axis[3][3];
};

// the number of doubles principal_row() writes: 3 values then 3 axes of 3 components
static constexpr int PRINCIPAL_SIZE = 12;

/* the principal values and axes of the symmetric part (a + a^T)/2 of the row-major 3x3 tensor a
   (a[3*r + c]). The zero tensor gives values 0 and the Cartesian axes. A tensor with a non-finite
   component gives NaN everywhere (the iterative solver is not run on it). */

inline Principal principal_symmetric(const double *a)
{
  Principal p;
  bool finite = true;
  for (int m = 0; m < 9; m++) finite = finite && std::isfinite(a[m]);
  if (!finite) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int k = 0; k < 3; k++) {
      p.value[k] = nan;
      for (int c = 0; c < 3; c++) p.axis[k][c] = nan;
    }
    return p;
  }
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) m(r, c) = 0.5 * (a[3 * r + c] + a[3 * c + r]);
  // the iterative (QL) solver, accurate also for close eigenvalues (computeDirect() is not)
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m, Eigen::ComputeEigenvectors);
  const Eigen::Vector3d &val = es.eigenvalues();     // ascending
  const Eigen::Matrix3d &vec = es.eigenvectors();    // column k: the axis of val(k)
  for (int k = 0; k < 3; k++) {
    p.value[k] = val(k);
    int big = 0;
    for (int c = 1; c < 3; c++)
      if (std::fabs(vec(c, k)) > std::fabs(vec(big, k))) big = c;
    const double sign = (vec(big, k) < 0.0) ? -1.0 : 1.0;
    for (int c = 0; c < 3; c++) p.axis[k][c] = sign * vec(c, k) + 0.0;    // no -0
  }
  return p;
}

/* principal_symmetric() of a written as PRINCIPAL_SIZE doubles: value[0..2], then axis[0],
   axis[1], axis[2] (3 components each) */

inline void principal_row(const double *a, double *out)
{
  const Principal p = principal_symmetric(a);
  for (int k = 0; k < 3; k++) out[k] = p.value[k];
  for (int k = 0; k < 3; k++)
    for (int c = 0; c < 3; c++) out[3 + 3 * k + c] = p.axis[k][c];
}

}    // namespace LubRough

#endif
