/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lubrough/shearstress,FixLubroughShearstress);
// clang-format on
#else

#ifndef LMP_FIX_LUBROUGH_SHEARSTRESS_H
#define LMP_FIX_LUBROUGH_SHEARSTRESS_H

#include "fix.h"
#include "lubrough_shear_control.h"

#include <string>

namespace LAMMPS_NS {

class FixLubroughShearstress : public Fix {
 public:
  FixLubroughShearstress(class LAMMPS *, int, char **);
  ~FixLubroughShearstress() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override {}
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  LubRough::ShearStressControl control;
  int tilt;                // index of the tilt in domain->h: 5 xy, 4 xz, 3 yz
  int flow, grad;          // flow and gradient dimensions of that tilt
  int kinetic, solvent;    // parts added to the pair stress
  double rate;             // shear rate of the coming step
  double tiltrate;         // d(tilt)/dt given to fix deform (rate x gradient length)
  double dtilt;            // tilt change since the setup of this run
  double tilt0;            // tilt at that setup
  double sigma;            // measured stress of the last step
  double strain;           // integral of the rate since the fix was defined
  double eta;              // fluid viscosity (pair lubrough), for the solvent part
  std::string id_press;    // internal compute pressure: makes the pair tally each step
  class PairLubrough *pair;
  class LubroughAffine *field;

  double measure(double rate_step);
  void schedule_virial();
};

}    // namespace LAMMPS_NS

#endif
#endif
