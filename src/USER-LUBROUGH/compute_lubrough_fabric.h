/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(lubrough/fabric,ComputeLubroughFabric);
// clang-format on
#else

#ifndef LMP_COMPUTE_LUBROUGH_FABRIC_H
#define LMP_COMPUTE_LUBROUGH_FABRIC_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeLubroughFabric : public Compute {
 public:
  // the sets of pairs, rows of the global array (blocks of columns per bin)
  enum { CONTACT, GAP, NSETS };
  // columns of a set: the number of pairs, <n (x) n> (9, row-major), principal values (3,
  // ascending), principal axes (3 x 3, in the order of the values)
  enum { COL_COUNT = 0, COL_TENSOR = 1, COL_VALUES = 10, COL_AXES = 13, NCOLS = 22 };

  ComputeLubroughFabric(class LAMMPS *, int, char **);
  ~ComputeLubroughFabric() override;
  void init() override;
  void compute_array() override;
  double memory_usage() override;

 protected:
  class PairLubrough *pair;
  int binflag, dim, nbins;
  double gap;         // the gap rows: u_n < gap * abar (abar the mean radius of the pair)
  int gapset;         // 1: gap given, 0: the lubrication range of the pair (its cutoff)
  int gapflag;        // 1: the pair has a lubrication effect (else the gap rows count no pairs)
  int contactflag;    // 1: the pair has asperity contact (else the contact rows count no pairs)
  int warned;
  double *local, *global;
  double **out;

  void assemble(const double *sums, double *row) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
