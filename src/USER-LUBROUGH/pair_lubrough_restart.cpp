/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   What pair_style lubrough writes to and reads from restart and data
   files (settings, coefficients, the step of the stored separations), and
   the transfer of a pair's history to its partner.
------------------------------------------------------------------------- */

#include "pair_lubrough.h"

#include "atom.h"
#include "comm.h"
#include "error.h"

using namespace LAMMPS_NS;

/* ----------------------------------------------------------------------
   the gap state and twist torque are symmetric; F_t, M_roll and the separation flip sign
------------------------------------------------------------------------- */

void PairLubrough::transfer_history(double *source, double *target, int, int)
{
  for (int m = 0; m < hlayout.size; m++) target[m] = source[m];
  if (hlayout.ft >= 0)
    for (int m = 0; m < 3; m++) target[hlayout.ft + m] = -source[hlayout.ft + m];
  if (hlayout.mr >= 0)
    for (int m = 0; m < 3; m++) target[hlayout.mr + m] = -source[hlayout.mr + m];
  for (int m = 0; m < LubRough::GEO_SIZE; m++) target[hlayout.geo + m] = -source[hlayout.geo + m];
}

/* ---------------------------------------------------------------------- */

void PairLubrough::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (setflag[i][j]) {
        const LubRough::CoeffInput &c = coeffs.input(i, j);
        fwrite(&c.kn, sizeof(double), 1, fp);
        fwrite(&c.kt, sizeof(double), 1, fp);
        fwrite(&c.mu, sizeof(double), 1, fp);
        fwrite(&c.eps, sizeof(double), 1, fp);
        fwrite(&c.kn_mode, sizeof(int), 1, fp);
        fwrite(&c.kt_mode, sizeof(int), 1, fp);
      }
    }
  }
}

void PairLubrough::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  // the pairs of a restart file come with their history: an overlap there is a loaded spring the
  // run had built up, not the fresh one that the setup's overlap warning is about
  overlap_warned = 1;
  allocate();
  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (setflag[i][j]) {
        LubRough::CoeffInput &c = coeffs.input(i, j);
        if (me == 0) {
          utils::sfread(FLERR, &c.kn, sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.kt, sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.mu, sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.eps, sizeof(double), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.kn_mode, sizeof(int), 1, fp, nullptr, error);
          utils::sfread(FLERR, &c.kt_mode, sizeof(int), 1, fp, nullptr, error);
        }
        MPI_Bcast(&c.kn, 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&c.kt, 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&c.mu, 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&c.eps, 1, MPI_DOUBLE, 0, world);
        MPI_Bcast(&c.kn_mode, 1, MPI_INT, 0, world);
        MPI_Bcast(&c.kt_mode, 1, MPI_INT, 0, world);
      }
    }
  }
}

// the restart format: written first, as -RESTART_FORMAT (format 1, before the stored separation,
// began with eta > 0)
static constexpr double RESTART_FORMAT = 2.0;

void PairLubrough::write_restart_settings(FILE *fp)
{
  const double format = -RESTART_FORMAT;
  fwrite(&format, sizeof(double), 1, fp);
  fwrite(&law.eta, sizeof(double), 1, fp);
  fwrite(&law.cut_lub, sizeof(double), 1, fp);
  fwrite(&law.theta, sizeof(double), 1, fp);
  fwrite(&law.keps_ratio, sizeof(double), 1, fp);
  fwrite(&law.kroll, sizeof(double), 1, fp);
  fwrite(&law.effects, sizeof(int), 1, fp);
  fwrite(&law.exact, sizeof(int), 1, fp);
  // the step whose separations the histories hold, and its box
  fwrite(&geo_step, sizeof(bigint), 1, fp);
  fwrite(geo_box, sizeof(double), 6, fp);
}

void PairLubrough::read_restart_settings(FILE *fp)
{
  double first = 0.0;
  if (comm->me == 0) utils::sfread(FLERR, &first, sizeof(double), 1, fp, nullptr, error);
  MPI_Bcast(&first, 1, MPI_DOUBLE, 0, world);
  const int legacy = first > 0.0;
  if (!legacy && first != -RESTART_FORMAT)
    error->all(FLERR,
               "Pair style lubrough: the restart file has pair settings of format {} which this "
               "version ({}) cannot read; write it again with a matching LubRough",
               -first, RESTART_FORMAT);
  if (comm->me == 0) {
    if (legacy)
      law.eta = first;
    else
      utils::sfread(FLERR, &law.eta, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.cut_lub, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.theta, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.keps_ratio, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.kroll, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.effects, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &law.exact, sizeof(int), 1, fp, nullptr, error);
    if (!legacy) {
      utils::sfread(FLERR, &geo_step, sizeof(bigint), 1, fp, nullptr, error);
      utils::sfread(FLERR, geo_box, sizeof(double), 6, fp, nullptr, error);
    }
  }
  MPI_Bcast(&law.eta, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.cut_lub, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.theta, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.keps_ratio, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.kroll, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&law.effects, 1, MPI_INT, 0, world);
  MPI_Bcast(&law.exact, 1, MPI_INT, 0, world);
  if (!LubRough::reachable_effects(law.effects))
    error->all(FLERR,
               "Pair style lubrough: the restart file holds the effect set {}, which this "
               "version does not accept; the file is damaged or of another program",
               law.effects);
  if (legacy) {
    geo_step = -1;
    if (comm->me == 0)
      error->warning(FLERR,
                     "Pair style lubrough: restart file of an older LubRough (format 1, without "
                     "the pairs' separations): the first force computation of the next run uses "
                     "the current separations, so pairs across a sheared boundary start with a "
                     "small kick; a restart file written by this version continues exactly");
  }
  MPI_Bcast(&geo_step, 1, MPI_LMP_BIGINT, 0, world);
  MPI_Bcast(geo_box, 6, MPI_DOUBLE, 0, world);

  law.set_derived();
  set_history_layout();
}

/* ---------------------------------------------------------------------- */

void PairLubrough::write_data(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    const LubRough::CoeffInput &c = coeffs.input(i, i);
    utils::print(fp, "{} {} {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i, c.kn_mode ? "E" : "kn",
                 c.kn, c.kt_mode ? "ktratio" : "kt", c.kt, c.mu, c.eps);
  }
}

void PairLubrough::write_data_all(FILE *fp)
{
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      // mixed pairs are written with their mixed values where these are type-pair constants
      const LubRough::CoeffInput &g = coeffs.input(i, j);
      const LubRough::TypeCoeff &c = coeffs.at(i, j);
      if (setflag[i][j])
        utils::print(fp, "{} {} {} {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i, j,
                     g.kn_mode ? "E" : "kn", g.kn, g.kt_mode ? "ktratio" : "kt", g.kt, g.mu, g.eps);
      else if (!c.kn_e && c.eps_i == c.eps_j)
        utils::print(fp, "{} {} kn {:.17g} {} {:.17g} mu {:.17g} eps {:.17g}\n", i, j, c.kn_i,
                     c.kt_ratio ? "ktratio" : "kt", c.kt, c.mu, c.eps_i);
      else
        error->all(FLERR,
                   "Pair lubrough: write_data pair ij cannot express the mixed coefficients "
                   "of types {} {} (Young's modulus and roughness act per atom); use 'pair ii'",
                   i, j);
    }
  }
}
