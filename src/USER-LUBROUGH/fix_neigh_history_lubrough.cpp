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
#include "error.h"
#include "lubrough_pair_law.h"
#include "modify.h"
#include "my_page.h"
#include "pair_lubrough.h"
#include "update.h"

#include <algorithm>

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

/* ----------------------------------------------------------------------
   as FixNeighHistory::unpack_restart(), and the per-pair values of a
   restart file of an older LubRough: without the separation, which is
   zeroed (one double per pair where no law field was stored)
------------------------------------------------------------------------- */

void FixNeighHistoryLubrough::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  const int size = static_cast<int>(extra[nlocal][m]);
  const int np = static_cast<int>(extra[nlocal][m + 1]);
  const int per = (np > 0) ? (size - 2) / np - 1 : dnum;
  if (per == dnum) {
    FixNeighHistory::unpack_restart(nlocal, nth);
    return;
  }
  const int nlaw = dnum - LubRough::GEO_SIZE;
  const int legacy = nlaw > 0 ? nlaw : 1;
  if (per != legacy || size != 2 + np * (per + 1))
    error->one(FLERR,
               "Pair style lubrough: the restart file holds {} values per pair where this "
               "version stores {} (or {} in older files) for these effects; was it written with "
               "other pair_style lubrough effects?",
               per, dnum, legacy);

  if (ipage_atom == nullptr) allocate_pages();
  m += 2;
  npartner[nlocal] = np;
  maxpartner = std::max(maxpartner, np);
  partner[nlocal] = ipage_atom->get(np);
  valuepartner[nlocal] = dpage_atom->get(dnum * np);
  const int ncopy = nlaw < per ? nlaw : per;
  for (int n = 0; n < np; n++) {
    partner[nlocal][n] = static_cast<tagint>(ubuf(extra[nlocal][m++]).i);
    double *vals = &valuepartner[nlocal][dnum * n];
    for (int k = 0; k < dnum; k++) vals[k] = (k < ncopy) ? extra[nlocal][m + k] : 0.0;
    m += per;
  }
}
