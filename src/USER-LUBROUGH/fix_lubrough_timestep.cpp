/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   Sets the time step at the setup of each run to a fraction of the stable
   step that pair lubrough estimates from the springs engaged.
------------------------------------------------------------------------- */

#include "fix_lubrough_timestep.h"

#include "comm.h"
#include "error.h"
#include "force.h"
#include "integrate.h"
#include "modify.h"
#include "output.h"
#include "pair_lubrough.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

static constexpr int MAX_ITER = 20;
static constexpr double TOL = 1.0e-3;
// default of keyword bound: the step is at most factor x BOUND_DEFAULT x the bound for 12 fully
// engaged springs. The estimate counts the springs engaged at the setup, and a shear that starts
// from rest engages its contacts later, so at large St the estimate can exceed the stable step of
// the contacts to come. The value lies below the stability limits measured on dense sheared
// packings with stiff contacts (doc/performance.md, "The time step the physics allows"); with
// soft contacts the estimate is the smaller and the cap does not act
static constexpr double BOUND_DEFAULT = 2.5;

/* ---------------------------------------------------------------------- */

FixLubroughTimestep::FixLubroughTimestep(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), factor(0.0), dtmax(0.0), bound_mult(BOUND_DEFAULT), reset_flag(1),
    estimate(0.0), dtprev(0.0), every(0), est_now(0.0), est_min(0.0), step_min(0),
    median_cache(0.0), median_count(0), warned(0), pair(nullptr)
{
  if (narg < 4) utils::missing_cmd_args(FLERR, "fix lubrough/timestep", error);
  factor = utils::numeric(FLERR, arg[3], false, lmp);
  if (!(factor > 0.0) || factor > 2.0)
    error->all(FLERR,
               "Fix lubrough/timestep factor must be in (0,2] (a fraction of the estimated "
               "stable step), got {}",
               factor);
  int iarg = 4;
  while (iarg < narg) {
    const std::string kw = arg[iarg];
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "fix lubrough/timestep " + kw, error);
    if (kw == "max") {
      dtmax = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(dtmax > 0.0))
        error->all(FLERR, "Fix lubrough/timestep max must be > 0, got {}", arg[iarg + 1]);
    } else if (kw == "bound") {
      bound_mult = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(bound_mult >= 0.0))
        error->all(FLERR,
                   "Fix lubrough/timestep bound must be >= 0 (a multiple of pair lubrough's bound "
                   "for 12 fully engaged springs; 0: no cap), got {}",
                   arg[iarg + 1]);
    } else if (kw == "reset") {
      reset_flag = utils::logical(FLERR, arg[iarg + 1], false, lmp);
    } else if (kw == "every") {
      every = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (every < 0)
        error->all(FLERR,
                   "Fix lubrough/timestep every must be >= 0 (steps between refreshed estimates; "
                   "0: only at the setup), got {}",
                   every);
    } else
      error->all(FLERR,
                 "Unknown fix lubrough/timestep keyword '{}' (expected max, bound, reset or every)",
                 kw);
    iarg += 2;
  }
  if (factor > 1.0 && comm->me == 0)
    error->warning(FLERR,
                   "Fix lubrough/timestep factor {} exceeds 1: the time step will be above the "
                   "estimated stable step",
                   factor);

  if (every > 0) nevery = every;
  vector_flag = 1;
  size_vector = 6;
  global_freq = 1;
  extvector = 0;
}

/* ---------------------------------------------------------------------- */

int FixLubroughTimestep::setmask()
{
  return every > 0 ? END_OF_STEP : 0;
}

/* ---------------------------------------------------------------------- */

void FixLubroughTimestep::init()
{
  pair = dynamic_cast<PairLubrough *>(force->pair_match("^lubrough", 0));
  if (!pair) error->all(FLERR, "Fix lubrough/timestep requires pair style lubrough");
  // the pair style's report at the setup force computation: no warning about the step that this
  // fix replaces right after it
  if (reset_flag) pair->timestep_reset = 1;
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix lubrough/timestep does not support run_style respa");
}

/* ----------------------------------------------------------------------
   after the setup forces: the fixed point dt = factor x estimate(dt) (the
   estimate depends on dt through the dashpots), then the reset
------------------------------------------------------------------------- */

void FixLubroughTimestep::setup(int)
{
  double dt = update->dt, k = 0.0, m = 0.0;
  estimate = 0.0;
  for (int it = 0; it < MAX_ITER; it++) {
    const double est = pair->engaged_timestep(dt, k, m);
    if (est <= 0.0) break;
    estimate = est;
    double next = factor * est;
    if (dtmax > 0.0 && next > dtmax) next = dtmax;
    const bool done = std::fabs(next - dt) <= TOL * dt;
    dt = next;
    if (done) break;
  }
  // the cap: factor x bound_mult x the bound for 12 fully engaged springs, applied to the fixed
  // point (which stays the estimate reported)
  double bound = 0.0, kb = 0.0, mb = 0.0;
  if (bound_mult > 0.0) bound = pair->bound_timestep(kb, mb);
  const double dtcap = factor * bound_mult * bound;
  const bool capped = estimate > 0.0 && dtcap > 0.0 && dt > dtcap;
  if (capped) dt = dtcap;
  warned = 0;
  est_now = est_min = 0.0;
  est_all.clear();
  median_count = 0;
  step_min = update->ntimestep;
  if (estimate <= 0.0) {
    if (comm->me == 0)
      error->warning(FLERR,
                     "Fix lubrough/timestep: no pair is engaged at step {}, so there is no "
                     "estimate; the time step stays {}",
                     update->ntimestep, update->dt);
    return;
  }
  const double old = update->dt;
  const bool kept = !reset_flag || std::fabs(dt - old) <= TOL * old;
  // what the refreshed estimates of the run start from: the estimate at the step it will use
  if (every > 0) {
    double k2 = 0.0, m2 = 0.0;
    est_now = est_min = (kept || capped) ? pair->engaged_timestep(kept ? old : dt, k2, m2)
                                         : estimate;
    if (est_now > 0.0) est_all.push_back(est_now);
  }
  if (kept) {
    if (comm->me == 0)
      utils::logmesg(lmp,
                     "Fix lubrough/timestep: estimated stable step {:.6g} from the springs engaged "
                     "at step {} (stiffest sphere K = {:.6g}, mass {:.6g}){}; time step {:.6g} "
                     "{}\n",
                     estimate, update->ntimestep, k, m,
                     capped ? fmt::format(", capped at {} x {} x the bound for 12 fully engaged "
                                          "springs {:.6g}",
                                          factor, bound_mult, bound)
                            : std::string(),
                     old, reset_flag ? "kept (within 0.1 %)" : "kept (reset no)");
    return;
  }

  // the reset, as fix dt/reset does it; fix deform computed its end state from the old step
  // in its init(), so it is initialised again (nothing has moved since: this is the setup)
  dtprev = old;
  update->update_time();
  update->dt = dt;
  update->dt_default = 0;
  if (force->pair) force->pair->reset_dt();
  for (auto &ifix : modify->get_fix_list()) {
    ifix->reset_dt();
    if (utils::strmatch(ifix->style, "^deform")) ifix->init();
  }
  output->reset_dt();
  if (comm->me == 0) {
    // what the step is a fraction of: the estimate, or the cap below it
    const std::string of = capped
        ? fmt::format("{} x the bound for 12 fully engaged springs {:.6g}, below {} x ", bound_mult,
                      bound, factor)
        : std::string();
    utils::logmesg(lmp,
                   "Fix lubrough/timestep: time step {:.6g} = {} x {}the estimated stable step "
                   "{:.6g} from the springs engaged at step {} (stiffest sphere K = {:.6g}, mass "
                   "{:.6g}{}){}; was {:.6g}\n",
                   dt, factor, of, estimate, update->ntimestep, k, m,
                   capped ? "; the contacts a shear engages later are not counted there" : "",
                   (dtmax > 0.0 && dt >= dtmax) ? ", capped by max" : "", old);
  }
}

/* ----------------------------------------------------------------------
   every N steps: the estimate from the springs engaged now at the step in use
   (the step itself is not changed during a run: fix deform fixes its box
   increments per step at its initialisation); a warning the first time it
   falls below the step
------------------------------------------------------------------------- */

void FixLubroughTimestep::end_of_step()
{
  double k = 0.0, m = 0.0;
  const double dt = update->dt;
  const double est = pair->engaged_timestep(dt, k, m);
  est_now = est;
  if (est <= 0.0) return;
  est_all.push_back(est);
  if (est_min <= 0.0 || est < est_min) {
    est_min = est;
    step_min = update->ntimestep;
  }
  if (dt > est && !warned) {
    warned = 1;
    if (comm->me == 0)
      error->warning(FLERR,
                     "Fix lubrough/timestep: at step {} the estimated stable step {:.6g} from the "
                     "springs engaged now (stiffest sphere K = {:.6g}, mass {:.6g}) is below the "
                     "time step {:.6g} (what that means for a sheared packing: "
                     "doc/fix_lubrough_timestep.rst, keyword every); {}",
                     update->ntimestep, est, k, m, dt,
                     reset_flag ? "the setup of the next run sets the step again"
                                : "check the run or use a smaller factor");
  }
}

/* ---------------------------------------------------------------------- */

void FixLubroughTimestep::post_run()
{
  if (every <= 0 || est_min <= 0.0 || comm->me != 0) return;
  utils::logmesg(
      lmp,
      "Fix lubrough/timestep: smallest estimated stable step of this run {:.6g} at "
      "step {} (refreshed every {} steps; time step {:.6g} = {:.3g} x it); median {:.6g} "
      "over {} estimates\n",
      est_min, step_min, every, update->dt, update->dt / est_min, median_estimate(),
      est_all.size());
}

/* the median of the estimates since the setup of the run (the mean of the middle two of an even
   count; 0 if none). Every rank holds the same values: the estimate is a global minimum */

double FixLubroughTimestep::median_estimate() const
{
  if (est_all.empty()) return 0.0;
  if (median_count == est_all.size()) return median_cache;
  std::vector<double> v(est_all);
  const std::size_t n = v.size(), h = n / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  const double upper = v[h];
  median_cache = (n % 2) ? upper : 0.5 * (*std::max_element(v.begin(), v.begin() + h) + upper);
  median_count = n;
  return median_cache;
}

/* ---------------------------------------------------------------------- */

double FixLubroughTimestep::compute_vector(int n)
{
  if (n == 0) return update->dt;
  if (n == 1) return estimate;
  if (n == 2) return dtprev;
  if (n == 3) return est_now;
  if (n == 4) return est_min;
  return median_estimate();
}
