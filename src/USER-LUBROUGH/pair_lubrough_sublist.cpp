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

#include "pair_lubrough_sublist.h"

#include "atom.h"
#include "neigh_list.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

void PairLubroughSubList::build(const NeighList *list, int *const *firsttouch, const Atom *atom,
                                const double *cutsq, double skin, bigint lastcall)
{
  valid = false;
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  double **x = atom->x;
  const double *rad = atom->radius;
  const int *typ = atom->type;
  const int ntp = atom->ntypes + 1;

  bigint total = 0;
  for (int ii = 0; ii < inum; ii++) total += numneigh[ilist[ii]];
  if (total > MAXSMALLINT) return;    // (the full list stays in use)
  off.resize(inum + 1);
  if (static_cast<bigint>(j.size()) < total) {
    j.resize(total);
    jj.resize(total);
    lim.resize(total);
  }
  int m = 0;
  off[0] = 0;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double ri = rad[i];
    const double *ci = &cutsq[typ[i] * ntp];
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    const int *touch = firsttouch[i];
    for (int k = 0; k < jnum; k++) {
      const int jat = jlist[k] & NEIGHMASK;
      const double dx = x[i][0] - x[jat][0], dy = x[i][1] - x[jat][1], dz = x[i][2] - x[jat][2];
      const double rsq = dx * dx + dy * dy + dz * dz;
      // the range in distance, r < factor (r_i + r_j), plus the skin (a relative 1e-12 more
      // against rounding)
      const double c = ci[typ[jat]];
      const double reach = (std::sqrt(c) * (ri + rad[jat]) + skin) * (1.0 + 1e-12);
      if (rsq < reach * reach || touch[k]) {
        j[m] = jat;
        jj[m] = k;
        // the r^2 limit of the batch kernel's range test, the same expression
        const double radsum = ri + rad[jat];
        lim[m] = c * radsum * radsum;
        m++;
      }
    }
    off[ii + 1] = m;
  }

  nall = atom->nlocal + atom->nghost;
  radius.assign(rad, rad + nall);
  type.assign(typ, typ + nall);
  built_for = list;
  built_at = lastcall;
  valid = true;
}

/* ---------------------------------------------------------------------- */

bool PairLubroughSubList::current(const NeighList *list, bigint lastcall, const Atom *atom)
{
  if (!valid) return false;
  const int n = atom->nlocal + atom->nghost;
  if (built_for != list || built_at != lastcall || nall != n ||
      static_cast<int>(off.size()) < list->inum + 1 ||
      (n > 0 &&
       (std::memcmp(radius.data(), atom->radius, sizeof(double) * n) != 0 ||
        (atom->ntypes > 1 && std::memcmp(type.data(), atom->type, sizeof(int) * n) != 0))))
    valid = false;
  return valid;
}
