/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Stress-controlled simple shear of a Lees-Edwards box: the shear rate
   follows the particle shear stress (pair lubrough's split virial, plus
   the kinetic and optionally the solvent part) toward a target by the
   feedback of lubrough_shear_control.h; fix deform applies it through its
   variable style (tilt change and tilt rate from this fix's vector).
------------------------------------------------------------------------- */

#include "fix_lubrough_shearstress.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix_deform.h"
#include "force.h"
#include "lubrough_affine.h"
#include "modify.h"
#include "pair_lubrough.h"
#include "update.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static const char *const STYLE = "Fix lubrough/shearstress";

/* ---------------------------------------------------------------------- */

FixLubroughShearstress::FixLubroughShearstress(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), tilt(5), flow(0), grad(1), kinetic(1), solvent(0), rate(0.0),
    tiltrate(0.0), dtilt(0.0), tilt0(0.0), sigma(0.0), strain(0.0), eta(0.0), pair(nullptr),
    field(new LubroughAffine)
{
  if (narg < 7) utils::missing_cmd_args(FLERR, "fix lubrough/shearstress", error);
  const std::string t = arg[3];
  if (t == "xy") {
    tilt = 5, flow = 0, grad = 1;
  } else if (t == "xz") {
    tilt = 4, flow = 0, grad = 2;
  } else if (t == "yz") {
    tilt = 3, flow = 1, grad = 2;
  } else
    error->all(FLERR, "{}: the tilt must be xy, xz or yz, got '{}'", STYLE, t);
  control.target = utils::numeric(FLERR, arg[4], false, lmp);
  control.tau = utils::numeric(FLERR, arg[5], false, lmp);
  rate = utils::numeric(FLERR, arg[6], false, lmp);
  if (control.target == 0.0 || !std::isfinite(control.target))
    error->all(FLERR,
               "{}: the target stress must be finite and non-zero, got {} (for a box at rest "
               "use no deformation; for a given rate, fix deform erate)",
               STYLE, arg[4]);
  if (!(control.tau > 0.0) || !std::isfinite(control.tau))
    error->all(FLERR, "{}: the relaxation time tau must be > 0 (time units), got {}", STYLE,
               arg[5]);
  if (!std::isfinite(rate) || rate * control.target <= 0.0)
    error->all(FLERR,
               "{}: the initial rate {} must be non-zero and of the sign of the target stress "
               "{} (a positive {} stress drives a positive {} tilt rate)",
               STYLE, arg[6], arg[4], t, t);

  int iarg = 7;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/shearstress " + kw, error);
    if (kw == "kinetic")
      kinetic = utils::logical(FLERR, arg[iarg + 1], false, lmp);
    else if (kw == "solvent")
      solvent = utils::logical(FLERR, arg[iarg + 1], false, lmp);
    else
      error->all(FLERR, "{}: unknown keyword '{}' (expected kinetic or solvent)", STYLE, kw);
    iarg += 2;
  }
  if (domain->dimension == 2 && tilt != 5)
    error->all(FLERR, "{}: a 2d simulation has only the xy tilt", STYLE);
  if (!domain->triclinic)
    error->all(FLERR,
               "{} needs a triclinic box (Lees-Edwards shear tilts it): create it with region "
               "prism or change_box all triclinic",
               STYLE);
  if (!domain->periodicity[flow] || !domain->periodicity[grad])
    error->all(FLERR, "{}: the box must be periodic along the flow and the gradient of the {} tilt",
               STYLE, t);

  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 0;
  restart_global = 1;
  nevery = 1;

  // a compute with pressflag and timeflag: scheduled every step, it makes the integrator ask
  // every pair style (pair lubrough included) for the virial, so the split is tallied each step
  id_press = std::string(id) + "_lubrough_shearstress_virial";
  modify->add_compute(id_press + " all pressure NULL virial");
}

/* ---------------------------------------------------------------------- */

FixLubroughShearstress::~FixLubroughShearstress()
{
  if (modify->get_compute_by_id(id_press)) modify->delete_compute(id_press);
  delete field;
}

/* ---------------------------------------------------------------------- */

int FixLubroughShearstress::setmask()
{
  return PRE_EXCHANGE | END_OF_STEP;
}

/* ---------------------------------------------------------------------- */

void FixLubroughShearstress::init()
{
  pair = dynamic_cast<PairLubrough *>(force->pair_match("^lubrough", 0));
  if (!pair)
    error->all(FLERR, "{} requires pair style lubrough (it controls the pair's shear stress)",
               STYLE);
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "{} does not support run_style respa", STYLE);
  int dim = 0;
  eta = *static_cast<double *>(pair->extract("eta", dim));

  // fix deform applies the rate; it must come after this fix (it reads this step's values)
  FixDeform *deform = nullptr;
  int ideform = -1, ime = -1;
  const auto &fixes = modify->get_fix_list();
  for (int i = 0; i < (int) fixes.size(); i++) {
    if (fixes[i] == this) ime = i;
    if (!deform && utils::strmatch(fixes[i]->style, "^deform")) {
      deform = dynamic_cast<FixDeform *>(fixes[i]);
      ideform = i;
    }
  }
  if (!deform)
    error->all(FLERR,
               "{} needs a fix deform that takes the tilt from it: fix ... deform 1 {} variable "
               "v_dtilt v_tiltrate remap v flip yes with variable dtilt equal f_{}[1] and "
               "variable tiltrate equal f_{}[2]",
               STYLE, tilt == 5 ? "xy" : (tilt == 4 ? "xz" : "yz"), id, id);
  if (ideform < ime)
    error->all(FLERR,
               "{} must be defined before fix {} (fix deform reads this fix's tilt at the end of "
               "each step, after the fix has updated it)",
               STYLE, deform->id);
  if (deform->remapflag != Domain::V_REMAP)
    error->all(FLERR,
               "{}: fix {} must use 'remap v' (Lees-Edwards: velocities jump across the sheared "
               "boundary)",
               STYLE, deform->id);
  field->mode = LubroughAffine::DEFORM;
  field->deform_id = deform->id;
  field->init(STYLE, lmp, 1);
}

/* ----------------------------------------------------------------------
   before the setup's exchange and borders: the rate of the first step is in
   h_rate (fix deform's variable style sets it only at the end of a step)
------------------------------------------------------------------------- */

void FixLubroughShearstress::setup_pre_exchange()
{
  const double len = domain->h[grad];
  tiltrate = rate * len;
  domain->h_rate[tilt] = tiltrate;
  dtilt = 0.0;
  tilt0 = domain->h[tilt];
  schedule_virial();
}

/* ----------------------------------------------------------------------
   the virial of the next step is needed: scheduled on the internal compute
   directly (Modify::addstep_compute() only reschedules computes that were
   invoked, and this one never is)
------------------------------------------------------------------------- */

void FixLubroughShearstress::schedule_virial()
{
  auto press = modify->get_compute_by_id(id_press);
  if (!press) error->all(FLERR, "{}: its internal compute {} was deleted", STYLE, id_press);
  press->addstep(update->ntimestep + 1);
}

/* ----------------------------------------------------------------------
   particle shear stress of this step: pair part (symmetric), kinetic part
   (velocities relative to the affine field), solvent part
------------------------------------------------------------------------- */

double FixLubroughShearstress::measure(double rate_step)
{
  if (pair->split_step != update->ntimestep)
    error->all(FLERR,
               "{}: pair lubrough did not tally its stress on step {} (last on step {}); is "
               "another pair style or run_style in the way?",
               STYLE, update->ntimestep, pair->split_step);
  const int ab = 3 * flow + grad, ba = 3 * grad + flow;
  double local[2] = {0.0, 0.0};
  for (int p = 0; p < PairLubrough::NPART; p++)
    local[0] += 0.5 * (pair->wsplit[p][ab] + pair->wsplit[p][ba]);
  if (kinetic) {
    double **x = atom->x;
    double **v = atom->v;
    double *rmass = atom->rmass;
    double *mass = atom->mass;
    int *type = atom->type;
    int *mask = atom->mask;
    for (int i = 0; i < atom->nlocal; i++) {
      if (!(mask[i] & groupbit)) continue;
      double u[3];
      field->velocity(domain, x[i], u);
      const double m = rmass ? rmass[i] : mass[type[i]];
      local[1] += m * (v[i][flow] - u[flow]) * (v[i][grad] - u[grad]);
    }
  }
  double global[2];
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
  double vol = domain->xprd * domain->yprd;
  if (domain->dimension == 3) vol *= domain->zprd;
  double s = -force->nktv2p * global[0] / vol - force->mvv2e * force->nktv2p * global[1] / vol;
  if (solvent) s += eta * rate_step;
  return s;
}

/* ----------------------------------------------------------------------
   after this step's forces: measure, integrate the tilt of this step, update
   the rate for the next one (fix deform reads f_ID[1], f_ID[2] next)
------------------------------------------------------------------------- */

void FixLubroughShearstress::end_of_step()
{
  // fix deform must have applied what this fix gave it
  const double scale = std::fabs(tiltrate) + 1.0e-300;
  if (std::fabs(domain->h_rate[tilt] - tiltrate) > 1.0e-10 * scale)
    error->all(FLERR,
               "{}: the box tilts at rate {} but this fix asked for {}: fix deform must take its "
               "tilt from this fix ({} variable v_dtilt v_tiltrate, variable dtilt equal f_{}[1], "
               "variable tiltrate equal f_{}[2]), and no other fix may change the tilt",
               STYLE, domain->h_rate[tilt], tiltrate, tilt == 5 ? "xy" : (tilt == 4 ? "xz" : "yz"),
               id, id);
  const double lflow = domain->h[flow];
  double off = domain->h[tilt] - (tilt0 + dtilt);
  off -= lflow * std::round(off / lflow);
  if (std::fabs(off) > 1.0e-8 * lflow)
    error->all(FLERR,
               "{}: the box tilt is {} but this fix has moved it to {} (modulo flips): fix deform "
               "must take its tilt change from f_{}[1]",
               STYLE, domain->h[tilt], tilt0 + dtilt, id);

  const double rate_step = rate;    // the rate of the step just done
  sigma = measure(rate_step);
  if (!std::isfinite(sigma))
    error->all(FLERR, "{}: the measured shear stress is {} on step {}", STYLE, sigma,
               update->ntimestep);

  const double dt = update->dt;
  dtilt += tiltrate * dt;
  strain += rate_step * dt;
  rate = control.next_rate(rate_step, sigma, dt);
  tiltrate = rate * domain->h[grad];
  schedule_virial();
}

/* ---------------------------------------------------------------------- */

double FixLubroughShearstress::compute_vector(int n)
{
  switch (n) {
    case 0:
      return dtilt;
    case 1:
      return tiltrate;
    case 2:
      return rate;
    case 3:
      return sigma;
    case 4:
      return control.target;
    default:
      return strain;
  }
}

/* ----------------------------------------------------------------------
   restart: the rate reached and the strain, so that a continued run goes on
   from the state it had (rate0 of the new command is then not used)
------------------------------------------------------------------------- */

void FixLubroughShearstress::write_restart(FILE *fp)
{
  double list[3] = {rate, strain, control.target};
  if (comm->me == 0) {
    int size = 3 * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), 3, fp);
  }
}

void FixLubroughShearstress::restart(char *buf)
{
  auto list = reinterpret_cast<double *>(buf);
  if (list[0] * control.target <= 0.0)
    error->all(FLERR, "{}: the restart file's rate {} has not the sign of the new target stress {}",
               STYLE, list[0], control.target);
  rate = list[0];
  strain = list[1];
  if (comm->me == 0)
    utils::logmesg(lmp, "{} {}: rate {:.6g} and strain {:.6g} from the restart file\n", STYLE, id,
                   rate, strain);
}
