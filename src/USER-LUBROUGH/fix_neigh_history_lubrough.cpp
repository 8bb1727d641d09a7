/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
------------------------------------------------------------------------- */

#include "fix_neigh_history_lubrough.h"

#include "comm.h"

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

FixNeighHistoryLubrough::FixNeighHistoryLubrough(LAMMPS *lmp, int narg, char **arg) :
    FixNeighHistory(lmp, narg, arg), lists_current(0)
{
}

/* ---------------------------------------------------------------------- */

void FixNeighHistoryLubrough::post_neighbor()
{
  FixNeighHistory::post_neighbor();
  lists_current = 1;
}

/* ---------------------------------------------------------------------- */

void FixNeighHistoryLubrough::post_run()
{
  FixNeighHistory::post_run();
  lists_current = 0;
}

/* ----------------------------------------------------------------------
   as FixNeighHistory::write_restart(), but copy to the partner lists only
   while the neighbor data are current
------------------------------------------------------------------------- */

void FixNeighHistoryLubrough::write_restart(FILE *fp)
{
  if (lists_current) pre_exchange();
  if (comm->me == 0) {
    int size = 0;
    fwrite(&size, sizeof(int), 1, fp);
  }
}
