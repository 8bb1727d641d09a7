/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(NEIGH_HISTORY/LUBROUGH,FixNeighHistoryLubrough);
// clang-format on
#else

#ifndef LMP_FIX_NEIGH_HISTORY_LUBROUGH_H
#define LMP_FIX_NEIGH_HISTORY_LUBROUGH_H

#include "fix_neigh_history.h"

namespace LAMMPS_NS {

// The per-pair history store of pair lubrough. It is FixNeighHistory except for two things.
// After every build of the neighbor list it tells the pair (PairLubrough::neighbors_built()).
// And FixNeighHistory::write_restart() copies the per-neighbor data into the per-atom partner lists
// (pre_exchange()) unconditionally. Between runs those lists are already current (post_run() did
// it), while the command write_restart has just re-exchanged and re-bordered the atoms, so the
// neighbor list it reads is stale and the histories are given to the wrong partners. Here that
// copy is made only while the neighbor data are current (restart files written during a run).
// And restart files of LubRough before the stored separation (GEO_SIZE doubles fewer per pair)
// are read with the separation set to zero (the pair does not use it for them).

class FixNeighHistoryLubrough : public FixNeighHistory {
 public:
  FixNeighHistoryLubrough(class LAMMPS *, int, char **);

  void pre_exchange() override;
  void post_neighbor() override;
  void post_run() override;
  void write_restart(FILE *) override;
  void unpack_restart(int, int) override;

 protected:
  int lists_current;    // 1 while the per-neighbor data match the current atoms
  bool flip_pending() const;
};

}    // namespace LAMMPS_NS

#endif
#endif
