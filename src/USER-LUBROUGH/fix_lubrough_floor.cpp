/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   A frozen floor: spheres whose motion is imposed (rest, or the affine
   flow), not integrated, reporting the force the rest of the system
   exerts on them.
------------------------------------------------------------------------- */

#include "fix_lubrough_floor.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "lubrough_affine.h"
#include "memory.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const STYLE = "Fix lubrough/floor";
static constexpr int NPERATOM = 6;
static_assert(LubroughAffine::NSIG == 10, "sig[] of FixLubroughFloor must hold NSIG values");

/* ---------------------------------------------------------------------- */

FixLubroughFloor::FixLubroughFloor(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), field(new LubroughAffine), xref(nullptr), uref(nullptr)
{
  if (narg < 5) utils::missing_cmd_args(FLERR, "fix lubrough/floor", error);

  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 1;
  restart_global = 1;
  restart_peratom = 1;
  time_integrate = 1;
  create_attribute = 1;

  mode = -1;
  omega_affine = 0;

  int iarg = 3;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (kw == "mode") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/floor mode", error);
      const std::string val = arg[iarg + 1];
      if (val == "rest")
        mode = REST;
      else if (val == "affine")
        mode = AFFINE;
      else
        error->all(FLERR, "Fix lubrough/floor mode must be rest or affine, got '{}'", val);
      iarg += 2;
    } else if (kw == "omega") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/floor omega", error);
      const std::string val = arg[iarg + 1];
      if (val == "zero")
        omega_affine = 0;
      else if (val == "affine")
        omega_affine = 1;
      else
        error->all(FLERR, "Fix lubrough/floor omega must be zero or affine, got '{}'", val);
      iarg += 2;
    } else {
      const int n = field->parse(iarg, narg, arg, STYLE, lmp);
      if (n == 0) error->all(FLERR, "Unknown fix lubrough/floor keyword '{}'", kw);
      iarg += n;
    }
  }
  field->check(STYLE, lmp);
  if (mode < 0) error->all(FLERR, "Fix lubrough/floor requires the mode keyword (rest or affine)");
  if (mode == REST && field->mode != LubroughAffine::AUTO)
    error->all(FLERR, "Fix lubrough/floor mode rest takes no deform or erate keyword");
  if (mode == REST && omega_affine)
    error->all(FLERR, "Fix lubrough/floor omega affine requires mode affine");
  if (omega_affine && !atom->omega_flag)
    error->all(FLERR, "Fix lubrough/floor omega affine requires atom attribute omega");

  have_ref = 0;
  tref = 0.0;
  since_restart = 0.0;
  pending_restart = 0;
  for (double &s : sig) s = 0.0;
  for (int m = 0; m < 6; m++) ftsum[m] = ftsum_all[m] = 0.0;
  ft_step = -1;
  ft_setup = -1;

  FixLubroughFloor::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);

  // the reference: the current unwrapped positions, at rest until the field is known
  tref = elapsed();
  double **x = atom->x;
  imageint *image = atom->image;
  int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (mask[i] & groupbit)
      domain->unmap(x[i], image[i], xref[i]);
    else
      xref[i][0] = xref[i][1] = xref[i][2] = 0.0;
    uref[i][0] = uref[i][1] = uref[i][2] = 0.0;
  }
}

/* ---------------------------------------------------------------------- */

FixLubroughFloor::~FixLubroughFloor()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(xref);
  memory->destroy(uref);
  delete field;
}

/* ---------------------------------------------------------------------- */

int FixLubroughFloor::setmask()
{
  int mask = 0;
  mask |= INITIAL_INTEGRATE;
  mask |= PRE_EXCHANGE;    // only for setup_pre_exchange(): impose v before the setup borders
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixLubroughFloor::init()
{
  if (mode == AFFINE)
    field->init(STYLE, lmp, 1);
  else
    field->active = LubroughAffine::NONE;

  // a floor sphere must not be integrated by anything else
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (const auto &ifix : modify->get_fix_list()) {
    if (ifix == this || !ifix->time_integrate) continue;
    bigint nlap = 0, nall;
    for (int i = 0; i < nlocal; i++)
      if ((mask[i] & groupbit) && (mask[i] & ifix->groupbit)) nlap++;
    MPI_Allreduce(&nlap, &nall, 1, MPI_LMP_BIGINT, MPI_SUM, world);
    if (nall > 0)
      error->all(FLERR,
                 "Fix lubrough/floor {}: {} atoms of its group {} are also time-integrated "
                 "by fix {} ({}); exclude the floor from the integrator's group",
                 id, nall, group->names[igroup], ifix->id, ifix->style);
  }
}

/* ----------------------------------------------------------------------
   simulation time of the current step
------------------------------------------------------------------------- */

double FixLubroughFloor::elapsed() const
{
  return update->atime + (update->ntimestep - update->atimestep) * update->dt;
}

/* ----------------------------------------------------------------------
   a new reference at the current (imposed) positions, which are those of time t
------------------------------------------------------------------------- */

void FixLubroughFloor::make_reference(double t)
{
  double **x = atom->x;
  imageint *image = atom->image;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (have_ref) domain->unmap(x[i], image[i], xref[i]);
    field->velocity(domain, xref[i], uref[i]);
  }
  tref = t;
  field->signature(domain, sig);
  have_ref = 1;
}

/* ----------------------------------------------------------------------
   x, v, omega of the floor at time t; lag = 1: the box is still that of the
   previous step (initial_integrate), so image offsets use h + h_rate dt
------------------------------------------------------------------------- */

void FixLubroughFloor::impose(double t, int lag)
{
  double **x = atom->x;
  double **v = atom->v;
  double **omega = atom->omega;
  imageint *image = atom->image;
  int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  const double dt = t - tref;
  double h[6];
  for (int m = 0; m < 6; m++) h[m] = domain->h[m];
  if (lag && field->active == LubroughAffine::DEFORM)
    for (int m = 0; m < 6; m++) h[m] += update->dt * domain->h_rate[m];

  double spin[3] = {0.0, 0.0, 0.0};
  if (omega_affine) field->spin(domain, spin);

  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const int xbox = (image[i] & IMGMASK) - IMGMAX;
    const int ybox = (image[i] >> IMGBITS & IMGMASK) - IMGMAX;
    const int zbox = (image[i] >> IMG2BITS) - IMGMAX;
    const double off[3] = {h[0] * xbox + h[5] * ybox + h[4] * zbox, h[1] * ybox + h[3] * zbox,
                           h[2] * zbox};
    double du[3];
    field->image_velocity(domain, image[i], du);
    for (int k = 0; k < 3; k++) {
      x[i][k] = xref[i][k] + uref[i][k] * dt - off[k];
      v[i][k] = uref[i][k] - du[k];
    }
    if (omega)
      for (int k = 0; k < 3; k++) omega[i][k] = spin[k];
  }
}

/* ---------------------------------------------------------------------- */

void FixLubroughFloor::setup_pre_exchange()
{
  const double t = elapsed();
  if (pending_restart) {
    // the reference as far back from now as it was from the restart file's step
    tref = t - since_restart;
    pending_restart = 0;
  }
  double s[LubroughAffine::NSIG];
  field->signature(domain, s);
  if (have_ref) impose(t, 0);    // after a restart or between runs: back on the trajectory
  if (!have_ref || std::memcmp(s, sig, sizeof(s)) != 0) make_reference(t);
  impose(t, 0);
}

/* ---------------------------------------------------------------------- */

void FixLubroughFloor::initial_integrate(int /*vflag*/)
{
  const double t = elapsed();
  double s[LubroughAffine::NSIG];
  field->signature(domain, s);
  // the rates changed (fix deform trate/wiggle/variable): continue from here with the new field
  if (std::memcmp(s, sig, sizeof(s)) != 0) make_reference(t - update->dt);
  impose(t, 1);
}

/* ----------------------------------------------------------------------
   0-2: total force, 3-5: total torque (about each sphere's centre) on the
   floor, summed at the first request after the step's force computation
------------------------------------------------------------------------- */

double FixLubroughFloor::compute_vector(int n)
{
  if (ft_step != update->ntimestep || ft_setup != update->setupflag) {
    double **f = atom->f;
    double **torque = atom->torque;
    int *mask = atom->mask;
    for (int m = 0; m < 6; m++) ftsum[m] = 0.0;
    for (int i = 0; i < atom->nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      for (int k = 0; k < 3; k++) ftsum[k] += f[i][k];
      if (torque)
        for (int k = 0; k < 3; k++) ftsum[3 + k] += torque[i][k];
    }
    MPI_Allreduce(ftsum, ftsum_all, 6, MPI_DOUBLE, MPI_SUM, world);
    ft_step = update->ntimestep;
    ft_setup = update->setupflag;
  }
  return ftsum_all[n];
}

/* ---------------------------------------------------------------------- */

void FixLubroughFloor::write_restart(FILE *fp)
{
  // format 2 (first value -2): the time from the reference to now as well, since a file written
  // during a run carries a simulation time (update->atime) that the next run does not continue
  double list[4 + LubroughAffine::NSIG];
  int n = 0;
  list[n++] = -2.0;
  list[n++] = have_ref;
  list[n++] = tref;
  list[n++] = elapsed() - tref;
  for (int m = 0; m < LubroughAffine::NSIG; m++) list[n++] = sig[m];
  if (comm->me == 0) {
    int size = n * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), n, fp);
  }
}

void FixLubroughFloor::restart(char *buf)
{
  auto list = (double *) buf;
  int n = 0;
  if (list[0] == -2.0) {
    n++;
    have_ref = static_cast<int>(list[n++]);
    tref = list[n++];
    since_restart = list[n++];
    pending_restart = 1;
  } else {
    // format 1 (have_ref first): the reference time only, right only where the file was
    // written between runs
    have_ref = static_cast<int>(list[n++]);
    tref = list[n++];
    if (have_ref && comm->me == 0)
      error->warning(FLERR,
                     "Fix lubrough/floor {}: restart file of an earlier version; if it was "
                     "written during a run (the restart command), the floor is put back where it "
                     "was at the start of that run; files of this version continue where they "
                     "were written",
                     id);
  }
  for (int m = 0; m < LubroughAffine::NSIG; m++) sig[m] = list[n++];
}

/* ---------------------------------------------------------------------- */

void FixLubroughFloor::grow_arrays(int nmax)
{
  memory->grow(xref, nmax, 3, "lubrough/floor:xref");
  memory->grow(uref, nmax, 3, "lubrough/floor:uref");
}

void FixLubroughFloor::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int k = 0; k < 3; k++) {
    xref[j][k] = xref[i][k];
    uref[j][k] = uref[i][k];
  }
}

/* ----------------------------------------------------------------------
   an atom created after the fix: on the affine trajectory through its position now
------------------------------------------------------------------------- */

void FixLubroughFloor::set_arrays(int i)
{
  for (int k = 0; k < 3; k++) xref[i][k] = uref[i][k] = 0.0;
  if (!(atom->mask[i] & groupbit)) return;
  double xu[3];
  domain->unmap(atom->x[i], atom->image[i], xu);
  if (have_ref) field->velocity(domain, xu, uref[i]);
  const double dt = elapsed() - tref;
  for (int k = 0; k < 3; k++) xref[i][k] = xu[k] - uref[i][k] * dt;
}

int FixLubroughFloor::pack_exchange(int i, double *buf)
{
  int n = 0;
  for (int k = 0; k < 3; k++) buf[n++] = xref[i][k];
  for (int k = 0; k < 3; k++) buf[n++] = uref[i][k];
  return n;
}

int FixLubroughFloor::unpack_exchange(int nlocal, double *buf)
{
  int n = 0;
  for (int k = 0; k < 3; k++) xref[nlocal][k] = buf[n++];
  for (int k = 0; k < 3; k++) uref[nlocal][k] = buf[n++];
  return n;
}

int FixLubroughFloor::pack_restart(int i, double *buf)
{
  int n = 1;
  for (int k = 0; k < 3; k++) buf[n++] = xref[i][k];
  for (int k = 0; k < 3; k++) buf[n++] = uref[i][k];
  buf[0] = n;
  return n;
}

void FixLubroughFloor::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < 3; k++) xref[nlocal][k] = extra[nlocal][m++];
  for (int k = 0; k < 3; k++) uref[nlocal][k] = extra[nlocal][m++];
}

int FixLubroughFloor::size_restart(int /*nlocal*/)
{
  return NPERATOM + 1;
}

int FixLubroughFloor::maxsize_restart()
{
  return NPERATOM + 1;
}

double FixLubroughFloor::memory_usage()
{
  return 2.0 * 3.0 * atom->nmax * sizeof(double);
}
