/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lubrough/buoyancy,FixLubroughBuoyancy);
// clang-format on
#else

#ifndef LMP_FIX_LUBROUGH_BUOYANCY_H
#define LMP_FIX_LUBROUGH_BUOYANCY_H

#include "fix.h"

namespace LAMMPS_NS {

class FixLubroughBuoyancy : public Fix {
 public:
  FixLubroughBuoyancy(class LAMMPS *, int, char **);
  ~FixLubroughBuoyancy() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void min_setup(int) override;
  void post_force(int) override;
  void min_post_force(int) override;
  double compute_scalar() override;
  double compute_vector(int) override;

 protected:
  double magnitude;    // |g|
  double dir[3];       // unit direction of g
  double rhof;         // fluid density
  char *mstr;          // equal-style variable for |g|, or nullptr
  int mvar;
  double eng, fsum[3], eng_all, fsum_all[3];
  int reduced;
};

}    // namespace LAMMPS_NS

#endif
#endif
