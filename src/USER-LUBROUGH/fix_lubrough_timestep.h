/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(lubrough/timestep,FixLubroughTimestep);
// clang-format on
#else

#ifndef LMP_FIX_LUBROUGH_TIMESTEP_H
#define LMP_FIX_LUBROUGH_TIMESTEP_H

#include "fix.h"

#include <vector>

namespace LAMMPS_NS {

class FixLubroughTimestep : public Fix {
 public:
  FixLubroughTimestep(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  void post_run() override;
  double compute_vector(int) override;

 protected:
  double factor;        // time step = factor x estimated stable step
  double dtmax;         // upper bound (0: none)
  double bound_mult;    // cap: factor x bound_mult x the pair style's bound (0: none)
  int reset_flag;       // 0: only estimate and report
  double estimate;      // last estimated stable step (0: none)
  double dtprev;        // time step before the last reset
  int every;            // > 0: the estimate is refreshed every this many steps during a run
  double est_now;       // the last refreshed estimate (0: none)
  double est_min;       // smallest estimate since the setup of the run, and its step
  bigint step_min;
  std::vector<double> est_all;    // the estimates since the setup of the run (for their median)
  mutable double median_cache;    // their median when est_all had median_count values
  mutable std::size_t median_count;
  double median_estimate() const;
  int warned;    // the time step exceeded a refreshed estimate in this run
  class PairLubrough *pair;
};

}    // namespace LAMMPS_NS

#endif
#endif
