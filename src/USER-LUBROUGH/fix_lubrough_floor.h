/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lubrough/floor,FixLubroughFloor);
// clang-format on
#else

#ifndef LMP_FIX_LUBROUGH_FLOOR_H
#define LMP_FIX_LUBROUGH_FLOOR_H

#include "fix.h"

namespace LAMMPS_NS {

class FixLubroughFloor : public Fix {
 public:
  FixLubroughFloor(class LAMMPS *, int, char **);
  ~FixLubroughFloor() override;
  int setmask() override;
  void init() override;
  void setup_pre_exchange() override;
  void pre_exchange() override {}
  void initial_integrate(int) override;
  double compute_vector(int) override;

  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;

 protected:
  enum { REST, AFFINE };
  int mode;
  int omega_affine;
  class LubroughAffine *field;

  double **xref;     // unwrapped reference position at time tref
  double **uref;     // affine velocity at xref (constant along the affine trajectory)
  double tref;       // time of the reference
  double sig[10];    // the field the reference was made with (LubroughAffine::NSIG)
  int have_ref;
  // read from a restart file: the time from the reference to the file's step, which sets tref
  // at the next setup (LAMMPS' own clock, update->atime, restarts from 0 at the first run after
  // reading a file written during a run)
  double since_restart;
  int pending_restart;

  double ftsum[6], ftsum_all[6];
  bigint ft_step;
  int ft_setup;

  double elapsed() const;
  void make_reference(double);
  void impose(double, int);
};

}    // namespace LAMMPS_NS

#endif
#endif
