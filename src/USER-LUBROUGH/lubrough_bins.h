/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The binning arguments of the package's computes (lubrough/stress,
   lubrough/fabric: "bin dim nbins"; lubrough/phi: "dim nbins"): a direction
   x, y or z and a positive number of bins, with the errors of the style
   that reads them.
------------------------------------------------------------------------- */

#ifndef LMP_LUBROUGH_BINS_H
#define LMP_LUBROUGH_BINS_H

#include "domain.h"
#include "error.h"
#include "lammps.h"
#include "utils.h"

#include <string>

namespace LAMMPS_NS {
namespace LubroughBins {

  /* arg[0] = x, y or z, arg[1] = the number of bins; style: e.g. "Compute lubrough/stress",
     what: how the style calls the direction in its messages ("bin dimension", "dimension") */
  inline void parse(char **arg, const std::string &style, const std::string &what, LAMMPS *lmp,
                    int &dim, int &nbins)
  {
    const std::string d = arg[0];
    if (d == "x")
      dim = 0;
    else if (d == "y")
      dim = 1;
    else if (d == "z")
      dim = 2;
    else
      lmp->error->all(FLERR, "{} {} must be x, y or z, got '{}'", style, what, d);
    if (dim == 2 && lmp->domain->dimension == 2)
      lmp->error->all(FLERR, "{} cannot bin along z in a 2d simulation", style);
    nbins = utils::inumeric(FLERR, arg[1], false, lmp);
    if (nbins <= 0) lmp->error->all(FLERR, "{} number of bins must be > 0, got {}", style, nbins);
  }

}    // namespace LubroughBins
}    // namespace LAMMPS_NS

#endif
