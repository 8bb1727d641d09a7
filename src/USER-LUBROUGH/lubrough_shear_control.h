/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The feedback of fix lubrough/shearstress, free of LAMMPS: the shear rate
   relaxes in its logarithm toward the rate that gives the target stress,
       d ln(gdot)/dt = e / tau,   e = clip((sigma_t - sigma)/sigma_t, -1, 1).
   For a response sigma = eta_app gdot that follows the rate at once, ln(gdot)
   relaxes exponentially with time constant tau to ln(sigma_t/eta_app); the
   clipping bounds the change of the rate to a factor e per tau, whatever a
   stress spike. The rate keeps the sign of the target, and stays finite and
   non-zero: a jammed packing (sigma > sigma_t at any rate) sees its rate
   decay as exp(-t/tau), so its strain stays bounded.
------------------------------------------------------------------------- */

#ifndef LMP_LUBROUGH_SHEAR_CONTROL_H
#define LMP_LUBROUGH_SHEAR_CONTROL_H

#include <cmath>

namespace LubRough {

struct ShearStressControl {
  double target = 0.0;    // sigma_t, sets the sign of the rate
  double tau = 0.0;       // relaxation time of ln(gdot), > 0

  // the clipped relative error of a measured stress
  double error(double sigma) const
  {
    double e = (target - sigma) / target;
    if (e > 1.0) e = 1.0;    // (a NaN stress stays NaN: the fix refuses it)
    if (e < -1.0) e = -1.0;
    return e;
  }

  // the rate for the next step from the rate of this step and the stress it gave
  double next_rate(double rate, double sigma, double dt) const
  {
    return rate * std::exp(error(sigma) * dt / tau);
  }
};

}    // namespace LubRough

#endif
