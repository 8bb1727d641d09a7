/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(lubrough/phi,ComputeLubroughPhi);
// clang-format on
#else

#ifndef LMP_COMPUTE_LUBROUGH_PHI_H
#define LMP_COMPUTE_LUBROUGH_PHI_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeLubroughPhi : public Compute {
 public:
  ComputeLubroughPhi(class LAMMPS *, int, char **);
  ~ComputeLubroughPhi() override;
  void init() override;
  void compute_array() override;
  double memory_usage() override;

  // volume of the part of a sphere (centre c, radius R) between the planes a < b
  static double sphere_slab(double c, double R, double a, double b);

 protected:
  int dim, nbins;
  int lostyle, histyle;    // bound: 0 = box bound, 1 = value
  double loval, hival;
  double *local, *global;
  double **out;

  void check_planes();
  void bin_range(double &, double &);
};

}    // namespace LAMMPS_NS

#endif
#endif
