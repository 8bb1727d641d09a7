/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Fabric tensor <n (x) n> of the asperity contacts and of the lubricated
   pairs within a gap of pair_style lubrough, globally or in bins, with its
   principal values and axes (lubrough_tensor.h, Eigen)
------------------------------------------------------------------------- */

#include "compute_lubrough_fabric.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lubrough_bins.h"
#include "lubrough_tensor.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_lubrough.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

// per bin and set: the number of pairs and the sums of n_a n_b, xx yy zz xy xz yz
static constexpr int NSUM = 7;
// the components of the symmetric sums in the 9 row-major slots xx xy xz yx yy yz zx zy zz
static constexpr int SYM9[9] = {1, 4, 5, 4, 2, 6, 5, 6, 3};

/* ---------------------------------------------------------------------- */

ComputeLubroughFabric::ComputeLubroughFabric(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), local(nullptr), global(nullptr), out(nullptr)
{
  binflag = 0;
  dim = 1;
  nbins = 1;
  gap = 0.0;
  gapset = 0;
  gapflag = contactflag = 1;
  warned = 0;

  int iarg = 3;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "bin") {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "compute lubrough/fabric bin", error);
      LubroughBins::parse(&arg[iarg + 1], "Compute lubrough/fabric", "bin dimension", lmp, dim,
                          nbins);
      binflag = 1;
      iarg += 3;
    } else if (kw == "gap") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "compute lubrough/fabric gap", error);
      gap = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(gap > 0.0))
        error->all(FLERR,
                   "Compute lubrough/fabric gap (the largest undeformed gap of the lubricated "
                   "pairs, in units of the pair's mean radius) must be > 0, got {}",
                   arg[iarg + 1]);
      gapset = 1;
      iarg += 2;
    } else
      error->all(FLERR, "Unknown compute lubrough/fabric keyword '{}' (expected bin or gap)", kw);
  }

  array_flag = 1;
  extarray = 0;
  // the pair's history and neighbor list are those of the last force computation: ask for the
  // virial tally as compute lubrough/stress does, so that split_step tells that the pair ran on
  // the step the compute is evaluated
  pressflag = 1;
  timeflag = 1;
  if (binflag) {
    size_array_rows = nbins;
    size_array_cols = 1 + NSETS * NCOLS;
  } else {
    size_array_rows = NSETS;
    size_array_cols = NCOLS;
  }

  memory->create(local, nbins * NSETS * NSUM, "lubrough/fabric:local");
  memory->create(global, nbins * NSETS * NSUM, "lubrough/fabric:global");
  memory->create(out, size_array_rows, size_array_cols, "lubrough/fabric:array");
  array = out;
}

/* ---------------------------------------------------------------------- */

ComputeLubroughFabric::~ComputeLubroughFabric()
{
  memory->destroy(local);
  memory->destroy(global);
  memory->destroy(out);
}

/* ---------------------------------------------------------------------- */

void ComputeLubroughFabric::init()
{
  pair = dynamic_cast<PairLubrough *>(force->pair_match("lubrough", 1));
  if (!pair) error->all(FLERR, "Compute lubrough/fabric requires pair style lubrough");
  if (!pair->single_enable)
    error->all(FLERR, "Compute lubrough/fabric requires pair lubrough's single() function");

  int dummy;
  const int effects = *static_cast<int *>(pair->extract("effects", dummy));
  const double cut_lub = *static_cast<double *>(pair->extract("cut_lub", dummy));
  contactflag = (effects & PairLubrough::CONTACT) != 0;
  gapflag =
      (effects &
       (PairLubrough::LUBN | PairLubrough::LUBT | PairLubrough::ROLL | PairLubrough::TWIST)) != 0;

  if (!gapset)
    gap = cut_lub;
  else if (gapflag && gap > cut_lub)
    error->all(FLERR,
               "Compute lubrough/fabric {}: gap {} (in mean radii) exceeds the lubrication range "
               "of pair lubrough (its cutoff, {} mean radii): pairs beyond it are not lubricated "
               "and may be missing from the neighbor list; use gap <= {}",
               id, gap, cut_lub, cut_lub);

  if (!warned && comm->me == 0) {
    if (!gapflag)
      error->warning(FLERR,
                     "Compute lubrough/fabric {}: pair lubrough has no lubrication effect, so "
                     "there are no lubricated pairs: the gap rows count 0 pairs",
                     id);
    if (!contactflag)
      error->warning(FLERR,
                     "Compute lubrough/fabric {}: pair lubrough has asperity contact off "
                     "(contact no): the contact rows count 0 pairs",
                     id);
  }
  if (!gapflag || !contactflag) warned = 1;
}

/* ----------------------------------------------------------------------
   sums: NSUM sums of one set (count, n_a n_b); row: its NCOLS output columns.
   No pairs: every column 0
------------------------------------------------------------------------- */

void ComputeLubroughFabric::assemble(const double *sums, double *row) const
{
  for (int m = 0; m < NCOLS; m++) row[m] = 0.0;
  const double count = sums[0];
  row[COL_COUNT] = count;
  if (count <= 0.0) return;
  double f[9];
  for (int m = 0; m < 9; m++) f[m] = sums[SYM9[m]] / count;
  for (int m = 0; m < 9; m++) row[COL_TENSOR + m] = f[m];
  LubRough::principal_row(f, &row[COL_VALUES]);
}

/* ---------------------------------------------------------------------- */

void ComputeLubroughFabric::compute_array()
{
  invoked_array = update->ntimestep;

  if (pair->split_step != update->ntimestep)
    error->all(FLERR,
               "Compute lubrough/fabric {}: pair lubrough did not compute its forces with the "
               "virial on step {} (last on step {}), so its neighbor list and pair history are "
               "not those of this step; use the compute from thermo output, fix ave/time or a "
               "dump on their steps, or run 0 before reading it between runs",
               id, update->ntimestep, pair->split_step);
  NeighList *list = pair->list;
  if (!list || !list->ilist)
    error->all(FLERR,
               "Compute lubrough/fabric {}: pair lubrough has no neighbor list yet; run 0 first",
               id);

  double **x = atom->x;
  double *radius = atom->radius;
  int *type = atom->type;
  int *mask = atom->mask;
  tagint *tag = atom->tag;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;
  const int n = nbins * NSETS * NSUM;
  for (int m = 0; m < n; m++) local[m] = 0.0;

  const int periodic = domain->periodicity[dim];
  const int inum = list->inum;
  const int *ilist = list->ilist;
  const int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    if (!(mask[i] & groupbit)) continue;
    const int *jlist = firstneigh[i];
    const int jnum = numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      if (!(mask[j] & groupbit)) continue;
      // newton off: a pair with a ghost is in the lists of both ranks (or twice on one rank,
      // through a periodic image): keep the copy whose owned atom has the smaller ID
      if (!newton_pair && j >= nlocal && tag[i] > tag[j]) continue;

      const double del[3] = {x[i][0] - x[j][0], x[i][1] - x[j][1], x[i][2] - x[j][2]};
      const double rsq = del[0] * del[0] + del[1] * del[1] + del[2] * del[2];
      if (rsq == 0.0) continue;
      const double r = std::sqrt(rsq);
      const double un = r - radius[i] - radius[j];

      const bool near = gapflag && un < gap * 0.5 * (radius[i] + radius[j]);
      bool touching = false;
      if (contactflag) {
        // the law's own state: the normal contact force of single() (its svector[1]) is
        // k_eps (h_c - u) > 0 exactly when the true gap u is below h_c (k_eps > 0)
        double fforce;
        pair->single(i, j, type[i], type[j], rsq, 1.0, 1.0, fforce);
        touching = pair->svector[1] > 0.0;
      }
      if (!near && !touching) continue;

      int b = 0;
      if (binflag) {
        // the pair's midpoint (j is the image of the partner next to i), in reduced coordinates
        const double xm[3] = {x[i][0] - 0.5 * del[0], x[i][1] - 0.5 * del[1],
                              x[i][2] - 0.5 * del[2]};
        double lamda[3];
        domain->x2lamda(const_cast<double *>(xm), lamda);
        double s = lamda[dim];
        if (periodic) {
          s -= std::floor(s);
          if (s >= 1.0) s = 0.0;
        }
        b = (s <= 0.0) ? 0 : static_cast<int>(s * nbins);
        if (b >= nbins) b = nbins - 1;
      }
      const double nv[3] = {del[0] / r, del[1] / r, del[2] / r};
      const double nn[6] = {nv[0] * nv[0], nv[1] * nv[1], nv[2] * nv[2],
                            nv[0] * nv[1], nv[0] * nv[2], nv[1] * nv[2]};
      for (int set = 0; set < NSETS; set++) {
        if (set == CONTACT ? !touching : !near) continue;
        double *s = &local[(b * NSETS + set) * NSUM];
        s[0] += 1.0;
        for (int m = 0; m < 6; m++) s[1 + m] += nn[m];
      }
    }
  }

  MPI_Allreduce(local, global, n, MPI_DOUBLE, MPI_SUM, world);

  if (!binflag) {
    for (int set = 0; set < NSETS; set++) assemble(&global[set * NSUM], out[set]);
  } else {
    const double lo = domain->boxlo[dim], prd = domain->prd[dim];
    for (int b = 0; b < nbins; b++) {
      out[b][0] = lo + (b + 0.5) * prd / nbins;
      for (int set = 0; set < NSETS; set++)
        assemble(&global[(b * NSETS + set) * NSUM], &out[b][1 + set * NCOLS]);
    }
  }
}

/* ---------------------------------------------------------------------- */

double ComputeLubroughFabric::memory_usage()
{
  return (2.0 * nbins * NSETS * NSUM + (double) size_array_rows * size_array_cols) * sizeof(double);
}
