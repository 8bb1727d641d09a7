/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Particle stress split into contact/lubrication, normal/tangential and
   kinetic parts, globally or in bins: sigma = -W / V (tension positive)
------------------------------------------------------------------------- */

#include "compute_lubrough_stress.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "lubrough_affine.h"
#include "lubrough_bins.h"
#include "lubrough_tensor.h"
#include "memory.h"
#include "pair_lubrough.h"
#include "update.h"

#include <cmath>

using namespace LAMMPS_NS;

static const char *const STYLE = "Compute lubrough/stress";
static constexpr int NPART = 4;                        // parts of the pair's split
static constexpr int NW = NPART + 1;                   // 4 pair parts + kinetic, 9 components each
static constexpr int NP = LubRough::PRINCIPAL_SIZE;    // principal values (3) and axes (3 x 3)

/* ---------------------------------------------------------------------- */

ComputeLubroughStress::ComputeLubroughStress(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), pair(nullptr), field(new LubroughAffine), local(nullptr),
    global(nullptr), out(nullptr)
{
  binflag = 0;
  dim = 1;
  nbins = 1;
  principal = 0;

  int iarg = 3;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "bin") {
      if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, "compute lubrough/stress bin", error);
      LubroughBins::parse(&arg[iarg + 1], "Compute lubrough/stress", "bin dimension", lmp, dim,
                          nbins);
      binflag = 1;
      iarg += 3;
    } else if (kw == "principal") {
      if (iarg + 2 > narg)
        utils::missing_cmd_args(FLERR, "compute lubrough/stress principal", error);
      principal = utils::logical(FLERR, arg[iarg + 1], false, lmp);
      iarg += 2;
    } else {
      const int n = field->parse(iarg, narg, arg, STYLE, lmp);
      if (n == 0) error->all(FLERR, "Unknown compute lubrough/stress keyword '{}'", kw);
      iarg += n;
    }
  }
  field->check(STYLE, lmp);

  array_flag = 1;
  extarray = 0;
  // the pair tallies its split only on steps where the virial is tallied: ask for it
  pressflag = 1;
  timeflag = 1;
  // principal yes appends NP columns per row (global) or per row block (bins) after the
  // columns of the default layout, which stay where they are
  if (binflag) {
    size_array_rows = nbins;
    size_array_cols = 1 + NROWS * 9 + (principal ? NROWS * NP : 0);
  } else {
    size_array_rows = NROWS;
    size_array_cols = 9 + (principal ? NP : 0);
  }
  peratom = binflag || (igroup != 0);

  memory->create(local, nbins * NW * 9, "lubrough/stress:local");
  memory->create(global, nbins * NW * 9, "lubrough/stress:global");
  memory->create(out, size_array_rows, size_array_cols, "lubrough/stress:array");
  array = out;
}

/* ---------------------------------------------------------------------- */

ComputeLubroughStress::~ComputeLubroughStress()
{
  memory->destroy(local);
  memory->destroy(global);
  memory->destroy(out);
  delete field;
}

/* ---------------------------------------------------------------------- */

void ComputeLubroughStress::init()
{
  pair = dynamic_cast<PairLubrough *>(force->pair_match("lubrough", 1));
  if (!pair) error->all(FLERR, "Compute lubrough/stress requires pair style lubrough");
  if (peratom) pair->peratom_split = 1;
  field->init(STYLE, lmp, 0);
}

/* ----------------------------------------------------------------------
   w: NW x 9 sums (4 pair parts W = sum l (x) f, kinetic K = sum m v' (x) v'),
   row9x9: the 9 rows of stresses -W/V in the order of the enum
------------------------------------------------------------------------- */

void ComputeLubroughStress::assemble(const double *w, double vol, double *s) const
{
  const double pfac = -force->nktv2p / vol;
  const double kfac = -force->mvv2e * force->nktv2p / vol;
  for (int c = 0; c < 9; c++) {
    for (int p = 0; p < NPART; p++) s[9 * p + c] = pfac * w[9 * p + c];
    s[9 * CONTACT + c] = s[9 * CONTACT_NORMAL + c] + s[9 * CONTACT_TANGENTIAL + c];
    s[9 * LUB + c] = s[9 * LUB_NORMAL + c] + s[9 * LUB_TANGENTIAL + c];
    s[9 * PAIR + c] = s[9 * CONTACT + c] + s[9 * LUB + c];
    s[9 * KINETIC + c] = kfac * w[9 * NPART + c];
    s[9 * TOTAL + c] = s[9 * PAIR + c] + s[9 * KINETIC + c];
  }
}

/* ---------------------------------------------------------------------- */

void ComputeLubroughStress::compute_array()
{
  invoked_array = update->ntimestep;

  if (pair->split_step != update->ntimestep)
    error->all(FLERR,
               "Compute lubrough/stress {}: pair lubrough did not tally its stress split on step "
               "{} (last on step {}); use the compute from thermo output, fix ave/time or a dump "
               "on their steps, or run 0 before reading it between runs",
               id, update->ntimestep, pair->split_step);
  if (peratom && pair->vsplit_step != update->ntimestep)
    error->all(FLERR,
               "Compute lubrough/stress {}: the per-atom split of pair lubrough is from "
               "step {}, not the current step {}; evaluate it on steps where forces were computed",
               id, pair->vsplit_step, update->ntimestep);

  double **x = atom->x;
  double **v = atom->v;
  double *rmass = atom->rmass;
  double *mass = atom->mass;
  int *type = atom->type;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int n = nbins * NW * 9;
  for (int m = 0; m < n; m++) local[m] = 0.0;

  const int periodic = domain->periodicity[dim];

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    int b = 0;
    if (binflag) {
      double lamda[3];
      domain->x2lamda(x[i], lamda);
      double s = lamda[dim];
      if (periodic) {
        s -= std::floor(s);
        if (s >= 1.0) s = 0.0;
      }
      b = (s <= 0.0) ? 0 : static_cast<int>(s * nbins);
      if (b >= nbins) b = nbins - 1;
    }
    double *w = &local[b * NW * 9];
    if (peratom) {
      const double *vs = pair->vsplit[i];
      for (int m = 0; m < NPART * 9; m++) w[m] += vs[m];
    }
    double u[3];
    field->velocity(domain, x[i], u);
    const double vp[3] = {v[i][0] - u[0], v[i][1] - u[1], v[i][2] - u[2]};
    const double m = rmass ? rmass[i] : mass[type[i]];
    for (int a = 0; a < 3; a++)
      for (int c = 0; c < 3; c++) w[9 * NPART + 3 * a + c] += m * vp[a] * vp[c];
  }
  if (!peratom)
    for (int p = 0; p < NPART; p++)
      for (int m = 0; m < 9; m++) local[9 * p + m] += pair->wsplit[p][m];

  MPI_Allreduce(local, global, n, MPI_DOUBLE, MPI_SUM, world);

  double vol = domain->xprd * domain->yprd;
  if (domain->dimension == 3) vol *= domain->zprd;

  double s[NROWS * 9];
  if (!binflag) {
    assemble(global, vol, s);
    for (int row = 0; row < NROWS; row++) {
      for (int c = 0; c < 9; c++) out[row][c] = s[9 * row + c];
      if (principal) LubRough::principal_row(&s[9 * row], &out[row][9]);
    }
  } else {
    const double vbin = vol / nbins;
    const double lo = domain->boxlo[dim], prd = domain->prd[dim];
    for (int b = 0; b < nbins; b++) {
      assemble(&global[b * NW * 9], vbin, s);
      out[b][0] = lo + (b + 0.5) * prd / nbins;
      for (int m = 0; m < NROWS * 9; m++) out[b][1 + m] = s[m];
      if (principal)
        for (int row = 0; row < NROWS; row++)
          LubRough::principal_row(&s[9 * row], &out[b][1 + NROWS * 9 + NP * row]);
    }
  }
}

/* ---------------------------------------------------------------------- */

double ComputeLubroughStress::memory_usage()
{
  return (2.0 * nbins * NW * 9 + (double) size_array_rows * size_array_cols) * sizeof(double);
}
