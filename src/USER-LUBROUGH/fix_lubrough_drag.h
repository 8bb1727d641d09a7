/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lubrough/drag,FixLubroughDrag);
// clang-format on
#else

#ifndef LMP_FIX_LUBROUGH_DRAG_H
#define LMP_FIX_LUBROUGH_DRAG_H

#include "fix.h"

namespace LAMMPS_NS {

class FixLubroughDrag : public Fix {
 public:
  FixLubroughDrag(class LAMMPS *, int, char **);
  ~FixLubroughDrag() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  double compute_vector(int) override;

 protected:
  double eta_abs;     // eta given absolutely (< 0 if by fraction)
  double fraction;    // fraction of the pair's eta (< 0 if absolute)
  double eta_d;       // drag viscosity in use
  int rotation;       // 1: rotational drag too
  int dims[3];        // 1: the drag acts along this dimension
  class LubroughAffine *field;
  double stats[4], stats_all[4];
  int reduced;
};

}    // namespace LAMMPS_NS

#endif
#endif
