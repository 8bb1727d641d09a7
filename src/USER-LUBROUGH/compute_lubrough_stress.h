/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(lubrough/stress,ComputeLubroughStress);
// clang-format on
#else

#ifndef LMP_COMPUTE_LUBROUGH_STRESS_H
#define LMP_COMPUTE_LUBROUGH_STRESS_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeLubroughStress : public Compute {
 public:
  // rows of the global array
  enum {
    CONTACT_NORMAL,
    CONTACT_TANGENTIAL,
    LUB_NORMAL,
    LUB_TANGENTIAL,
    CONTACT,
    LUB,
    PAIR,
    KINETIC,
    TOTAL,
    NROWS
  };

  ComputeLubroughStress(class LAMMPS *, int, char **);
  ~ComputeLubroughStress() override;
  void init() override;
  void compute_array() override;
  double memory_usage() override;

 protected:
  class PairLubrough *pair;
  int binflag, dim, nbins;
  int principal;    // 1: principal values and axes of each row appended (lubrough_tensor.h)
  int peratom;      // 1: pair parts from the per-atom split (bins, or a group other than all)
  class LubroughAffine *field;
  double *local, *global;
  double **out;

  void assemble(const double *w, double vol, double *row9x9) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
