/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The sub-list of pair_style lubrough's batch kernel: after each build of
   the neighbor list, per atom of the list the neighbors that can come into
   range before the next build (closer than their pair's range plus the
   skin, or with history), with the r^2 limit of each pair's range test.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUBROUGH_SUBLIST_H
#define LMP_PAIR_LUBROUGH_SUBLIST_H

#include "lmptype.h"

#include <vector>

namespace LAMMPS_NS {

class Atom;
class NeighList;

class PairLubroughSubList {
 public:
  /* build it for the list (its touch flags: the pairs with history); cutsq[ti * ntp + tj] is
     the squared range of a type pair in units of the radius sum, skin the neighbor skin,
     lastcall the neighbor list's build step. Left invalid where it cannot hold the list */
  void build(const NeighList *list, int *const *firsttouch, const Atom *atom, const double *cutsq,
             double skin, bigint lastcall);

  /* whether it belongs to the current list (built at lastcall) and the radii and types it was
     built with are unchanged; a stale sub-list is dropped until the next build */
  bool current(const NeighList *list, bigint lastcall, const Atom *atom);

  void invalidate() { valid = false; }

  // the neighbors of the ii-th atom of the list: how many, their atom indices, their indices in
  // the neighbor list (where the history is), the r^2 limit of their range test
  int count(int ii) const { return off[ii + 1] - off[ii]; }
  const int *atoms(int ii) const { return &j[off[ii]]; }
  const int *slots(int ii) const { return &jj[off[ii]]; }
  const double *limits(int ii) const { return &lim[off[ii]]; }

 private:
  bool valid = false;
  std::vector<int> off, j, jj;
  std::vector<double> lim;
  // what it was built for: the list, its build step, the local + ghost atoms and their radii
  // and types
  const NeighList *built_for = nullptr;
  bigint built_at = -1;
  int nall = 0;
  std::vector<double> radius;
  std::vector<int> type;
};

}    // namespace LAMMPS_NS

#endif
