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

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "modify.h"
#include "pair_lubrough.h"
#include "update.h"

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

FixNeighHistoryLubrough::FixNeighHistoryLubrough(LAMMPS *lmp, int narg, char **arg) :
    FixNeighHistory(lmp, narg, arg), lists_current(0)
{
}

/* ----------------------------------------------------------------------
   on a box-flip step: wrap atoms with the Lees-Edwards velocity jump before
   fix deform remaps them without it
------------------------------------------------------------------------- */

void FixNeighHistoryLubrough::pre_exchange()
{
  FixNeighHistory::pre_exchange();
  if (domain->triclinic && domain->deform_vremap && flip_pending()) {
    domain->x2lamda(atom->nlocal);
    domain->pbc();
    domain->lamda2x(atom->nlocal);
  }
}

bool FixNeighHistoryLubrough::flip_pending() const
{
  // fix deform forces a reneighbor on the step it flips the box
  for (const auto &ifix : modify->get_fix_by_style("^deform"))
    if (ifix->force_reneighbor && ifix->next_reneighbor == update->ntimestep) return true;
  return false;
}

/* ---------------------------------------------------------------------- */

void FixNeighHistoryLubrough::post_neighbor()
{
  FixNeighHistory::post_neighbor();
  lists_current = 1;
  // the pair's batch kernel selects the neighbors that can come into range until the next build
  auto *lub = dynamic_cast<PairLubrough *>(pair);
  if (lub) lub->neighbors_built();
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
