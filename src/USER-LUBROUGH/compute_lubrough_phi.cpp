/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Solid volume fraction in slabs, with the exact sphere-slab overlap
------------------------------------------------------------------------- */

#include "compute_lubrough_phi.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "lubrough_bins.h"
#include "math_const.h"
#include "memory.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;
using MathConst::MY_PI;

static constexpr int NCOLS = 4;

/* ---------------------------------------------------------------------- */

ComputeLubroughPhi::ComputeLubroughPhi(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), local(nullptr), global(nullptr), out(nullptr)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "compute lubrough/phi", error);

  LubroughBins::parse(&arg[3], "Compute lubrough/phi", "dimension", lmp, dim, nbins);

  lostyle = histyle = 0;
  loval = hival = 0.0;
  int iarg = 5;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "bound") {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "compute lubrough/phi bound", error);
      const std::string lo = arg[iarg + 1], hi = arg[iarg + 2];
      if (lo == "lower")
        lostyle = 0;
      else {
        lostyle = 1;
        loval = utils::numeric(FLERR, lo, false, lmp);
      }
      if (hi == "upper")
        histyle = 0;
      else {
        histyle = 1;
        hival = utils::numeric(FLERR, hi, false, lmp);
      }
      if (lostyle && histyle && loval >= hival)
        error->all(FLERR, "Compute lubrough/phi bound: lo {} must be < hi {}", loval, hival);
      iarg += 3;
    } else
      error->all(FLERR, "Unknown compute lubrough/phi keyword '{}'", kw);
  }

  if (!atom->radius_flag)
    error->all(FLERR, "Compute lubrough/phi requires atom attribute radius (atom_style sphere)");
  if (domain->dimension != 3) error->all(FLERR, "Compute lubrough/phi requires a 3d simulation");

  array_flag = 1;
  size_array_rows = nbins;
  size_array_cols = NCOLS;
  extarray = 0;

  memory->create(local, 3 * nbins, "lubrough/phi:local");
  memory->create(global, 3 * nbins, "lubrough/phi:global");
  memory->create(out, nbins, NCOLS, "lubrough/phi:array");
  array = out;
}

/* ---------------------------------------------------------------------- */

ComputeLubroughPhi::~ComputeLubroughPhi()
{
  memory->destroy(local);
  memory->destroy(global);
  memory->destroy(out);
}

/* ---------------------------------------------------------------------- */

void ComputeLubroughPhi::init()
{
  check_planes();
  double lo, hi;
  bin_range(lo, hi);
}

/* ----------------------------------------------------------------------
   the binned range along dim for the current box
------------------------------------------------------------------------- */

void ComputeLubroughPhi::bin_range(double &lo, double &hi)
{
  const double boxlo = domain->boxlo[dim], boxhi = domain->boxhi[dim];
  lo = lostyle ? loval : boxlo;
  hi = histyle ? hival : boxhi;
  if (lo >= hi) error->all(FLERR, "Compute lubrough/phi: bin range [{}, {}] is empty", lo, hi);
  if (domain->periodicity[dim] && (lo < boxlo || hi > boxhi))
    error->all(FLERR,
               "Compute lubrough/phi: bound [{}, {}] exceeds the periodic box [{}, {}] "
               "along the binned dimension",
               lo, hi, boxlo, boxhi);
}

/* ----------------------------------------------------------------------
   slabs are planes of constant reduced coordinate; they are planes of
   constant box coordinate only if no tilt couples dim to another direction
------------------------------------------------------------------------- */

void ComputeLubroughPhi::check_planes()
{
  if (!domain->triclinic) return;
  if (dim == 0 && (domain->xy != 0.0 || domain->xz != 0.0))
    error->all(FLERR,
               "Compute lubrough/phi cannot bin along x in a triclinic box with xy or xz "
               "tilt (xy = {}, xz = {}): planes of constant reduced x are oblique to x; bin along "
               "y or z, or use an orthogonal box",
               domain->xy, domain->xz);
  if (dim == 1 && domain->yz != 0.0)
    error->all(FLERR,
               "Compute lubrough/phi cannot bin along y in a triclinic box with yz tilt "
               "(yz = {}): planes of constant reduced y are oblique to y; bin along z, or use a "
               "box without yz tilt",
               domain->yz);
}

/* ----------------------------------------------------------------------
   V = pi [R^2 (b'-a') - ((b'-c)^3 - (a'-c)^3)/3], a' = max(a, c-R), b' = min(b, c+R)
------------------------------------------------------------------------- */

double ComputeLubroughPhi::sphere_slab(double c, double R, double a, double b)
{
  const double ap = (a > c - R) ? a : c - R;
  const double bp = (b < c + R) ? b : c + R;
  if (ap >= bp) return 0.0;
  const double sa = ap - c, sb = bp - c;
  // R^2 (sb - sa) - (sb^3 - sa^3)/3, factored for accuracy
  return MY_PI * (sb - sa) * (R * R - (sb * sb + sb * sa + sa * sa) / 3.0);
}

/* ---------------------------------------------------------------------- */

void ComputeLubroughPhi::compute_array()
{
  invoked_array = update->ntimestep;
  check_planes();

  const double boxlo = domain->boxlo[dim], boxhi = domain->boxhi[dim];
  double lo, hi;
  bin_range(lo, hi);
  const int periodic = domain->periodicity[dim];
  const double L = domain->prd[dim];
  const double delta = (hi - lo) / nbins;

  for (int m = 0; m < 3 * nbins; m++) local[m] = 0.0;
  double *vexact = local, *count = local + nbins, *vcentre = local + 2 * nbins;

  double **x = atom->x;
  double *radius = atom->radius;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const double vfactor = 4.0 * MY_PI / 3.0;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double R = radius[i];
    double c = x[i][dim];
    if (periodic) {
      // centre into [boxlo, boxhi)
      c -= std::floor((c - boxlo) / L) * L;
      if (c >= boxhi) c -= L;
    }

    // centre binning
    if (c >= lo && c < hi) {
      int b = static_cast<int>((c - lo) / delta);
      if (b >= nbins) b = nbins - 1;
      count[b] += 1.0;
      vcentre[b] += vfactor * R * R * R;
    }

    // exact overlap, with the periodic images along dim
    int kmin = 0, kmax = 0;
    if (periodic) {
      kmin = static_cast<int>(std::ceil((lo - R - c) / L));
      kmax = static_cast<int>(std::floor((hi + R - c) / L));
    }
    for (int k = kmin; k <= kmax; k++) {
      const double cc = c + k * L;
      if (cc + R <= lo || cc - R >= hi) continue;
      int b0 = static_cast<int>(std::floor((cc - R - lo) / delta));
      int b1 = static_cast<int>(std::floor((cc + R - lo) / delta));
      if (b0 < 0) b0 = 0;
      if (b1 > nbins - 1) b1 = nbins - 1;
      for (int b = b0; b <= b1; b++) {
        const double a = lo + b * delta;
        const double e = (b == nbins - 1) ? hi : lo + (b + 1) * delta;
        vexact[b] += sphere_slab(cc, R, a, e);
      }
    }
  }

  MPI_Allreduce(local, global, 3 * nbins, MPI_DOUBLE, MPI_SUM, world);

  // slab volume: the cell's volume times the slab's share of the box length
  const double vbin = domain->xprd * domain->yprd * domain->zprd * delta / L;
  for (int b = 0; b < nbins; b++) {
    out[b][0] = lo + (b + 0.5) * delta;
    out[b][1] = global[b] / vbin;
    out[b][2] = global[nbins + b];
    out[b][3] = global[2 * nbins + b] / vbin;
  }
}

/* ---------------------------------------------------------------------- */

double ComputeLubroughPhi::memory_usage()
{
  return (6.0 + NCOLS) * nbins * sizeof(double);
}
