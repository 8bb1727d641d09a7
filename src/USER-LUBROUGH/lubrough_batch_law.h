/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The law of PairLaw<EFF>::evaluate() for a batch of pairs at once, in
   structure-of-arrays form, so that the compiler evaluates several pairs
   per instruction (SIMD). Every lane performs the same floating-point
   operations in the same order as the scalar law (no reassociation, no
   contraction), so its results are bitwise those of PairLaw::evaluate();
   tests/unit/test_law.cpp checks that on random pairs. The branches of the
   scalar law are evaluated on both sides and selected per lane. A lane the
   batch does not handle is marked slow and left to the scalar law: a pair
   not tracked yet (no history), a gap step without a positive root (it is
   sub-stepped), a gap step that changes the contact status (solved twice) and
   a gap at the floor. The two logarithms are taken in a
   SIMD pass of their own between the two others (LubRough::log_pos, which
   the scalar law uses too).
   Only steps that advance the history are batched (setup and single() use
   the scalar law). The passes inline into their caller, so that a caller
   compiled for wider vectors (LUBROUGH_WIDE_TARGET) evaluates them so.
------------------------------------------------------------------------- */

#ifndef LUBROUGH_BATCH_LAW_H
#define LUBROUGH_BATCH_LAW_H

#include "lubrough_pair_law.h"

#include <cfloat>

namespace LubRough {

static constexpr int BATCH = 64;

struct PairBatch {
  int n = 0;
  // inputs (PairInput of each lane)
  double dx[BATCH], dy[BATCH], dz[BATCH];
  double vx[BATCH], vy[BATCH], vz[BATCH];
  double wix[BATCH], wiy[BATCH], wiz[BATCH], wjx[BATCH], wjy[BATCH], wjz[BATCH];
  double r[BATCH], un[BATCH], ri[BATCH], rj[BATCH], kn[BATCH], kt[BATCH], mu[BATCH], hc[BATCH];
  // the stored history in, the new history out: u, q, F_t, M_roll, T_twist (those the effects use)
  double hu[BATCH], hq[BATCH], hfx[BATCH], hfy[BATCH], hfz[BATCH];
  double hmx[BATCH], hmy[BATCH], hmz[BATCH], htw[BATCH];
  // outputs (PairForces of each lane; F_t is the new history hf)
  double nx[BATCH], ny[BATCH], nz[BATCH], u[BATCH], fnl[BATCH], fnc[BATCH];
  double fx[BATCH], fy[BATCH], fz[BATCH];
  double tix[BATCH], tiy[BATCH], tiz[BATCH], tjx[BATCH], tjy[BATCH], tjz[BATCH];
  double fcx[BATCH], fcy[BATCH], fcz[BATCH];
  // flags as doubles (0 or 1), the lane width of the rest (SSE2 selects doubles, not int64)
  double incontact[BATCH], collapsed[BATCH];
  // u/h_c (the counters' smallest gap ratio)
  double gr[BATCH];
  // not 0: the lane is left to the scalar law (set by the caller for pairs without history, by
  // the normal pass to 1 for a failed, floored or status-changing gap step)
  double slow[BATCH];
  // between the passes
  double undot[BATCH], lt[BATCH], lg[BATCH];
};

namespace detail {

  // truth values as doubles (exactly 0 or 1): 'and' is a product, 'not' 1 - x. The compiler
  // vectorises a select on a comparison of doubles, not one on a combination of bools
  LUBROUGH_INLINE double truth(bool c)
  {
    return c ? 1.0 : 0.0;
  }

  // the positive root of positive_root(), branch-free; ok = 0 where it has none
  LUBROUGH_INLINE double batch_root(double b, double c, double uprev, double &ok)
  {
    const double disc = b * b - 4.0 * c;
    const double s = std::sqrt(disc);
    const double qq = -0.5 * (b + (b >= 0.0 ? s : -s));
    const double cq = c / qq;
    const double r1 = qq, r2 = (qq != 0.0) ? cq : 0.0;
    // r > 0 and finite
    const double p1 = truth(r1 > 0.0) * truth(std::fabs(r1) <= DBL_MAX);
    const double p2 = truth(r2 > 0.0) * truth(std::fabs(r2) <= DBL_MAX);
    const double closer = truth(std::fabs(r1 - uprev) <= std::fabs(r2 - uprev));
    const double first = p1 * ((1.0 - p2) + p2 * closer);
    ok = truth(disc >= 0.0) * (p1 + p2 - p1 * p2);
    return (first != 0.0) ? r1 : r2;
  }

  // theta_solve() with the coefficients of one contact status (0 or 1), branch-free
  LUBROUGH_INLINE void batch_solve(double nu, double kn, double keps, double hc, double theta,
                                   double status, double un, double dt, double pu, double pq,
                                   double &u, double &q, double &ok)
  {
    const double con = status * truth(keps > 0.0);
    const double keffc = kn + keps;
    const double keff = (con != 0.0) ? keffc : kn;
    const double unec = (kn * un + keps * hc) / keffc;
    const double une = (con != 0.0) ? unec : un;
    const double w = nu / (dt * keff);
    const double b = w / theta - une;
    const double c = -((1.0 - theta) * pq / keff + w * pu) / theta;
    u = batch_root(b, c, pu, ok);
    q = keff * u * (une - u);
  }

  // rotate_into_plane(), branch-free
  LUBROUGH_INLINE void batch_rotate(double &x, double &y, double &z, double nx, double ny,
                                    double nz)
  {
    const double mag2 = x * x + y * y + z * z;
    const double vn = x * nx + y * ny + z * nz;
    const double px = x - vn * nx, py = y - vn * ny, pz = z - vn * nz;
    const double pmag2 = px * px + py * py + pz * pz;
    const double sc = std::sqrt(mag2 / pmag2);
    const bool keep = mag2 == 0.0, zero = pmag2 == 0.0;
    const double qx = sc * px, qy = sc * py, qz = sc * pz;
    x = keep ? x : (zero ? 0.0 : qx);
    y = keep ? y : (zero ? 0.0 : qy);
    z = keep ? z : (zero ? 0.0 : qz);
  }

}    // namespace detail

template <int EFF> struct BatchLaw {
  using Law = PairLaw<EFF>;
  static constexpr bool contact = Law::contact;
  static constexpr bool fric = Law::fric;
  static constexpr bool lubt = Law::lubt;
  static constexpr bool roll = Law::roll;
  static constexpr bool twist = Law::twist;
  static constexpr bool tangential = Law::tangential;
  static constexpr bool rot = Law::rot;
  // the batch evaluates the normal lubrication element; kernels without it stay scalar
  static constexpr bool available = Law::lubn;

  /* pass 1: unit normal, the gap step of the normal element, the normal forces (EXACT: the
     setting radius exact, outside the loop so that the default pays nothing for it) */
  template <bool EXACT>
  static LUBROUGH_INLINE void normal(const LawSettings &s, double dt, PairBatch &b)
  {
    const int n = b.n;
    const double theta = s.theta, keps_ratio = s.keps_ratio, nu_fac = s.nu_fac;
#pragma omp simd
    for (int k = 0; k < n; k++) {
      const double ri = b.ri[k], rj = b.rj[k], r = b.r[k], un = b.un[k], hc = b.hc[k];
      const double kn = b.kn[k];
      const double radsum = ri + rj;
      const double rinv = 1.0 / r;
      const double nx = rinv * b.dx[k], ny = rinv * b.dy[k], nz = rinv * b.dz[k];
      const double undot = nx * b.vx[k] + ny * b.vy[k] + nz * b.vz[k];
      const double keps = contact ? keps_ratio * kn : 0.0;
      const double umin = GAP_FLOOR * hc;
      // squeeze_resistance()
      double nu;
      if (EXACT) {
        const double rstar = ri * rj / radsum;
        nu = nu_fac * rstar * rstar;
      } else {
        const double a = 0.5 * radsum;
        nu = nu_fac * a * a;
      }
      // normal_step(): the first solve of step_once()
      const double pu = b.hu[k], pq = b.hq[k];
      const double haskeps = detail::truth(keps > 0.0);
      const double status = haskeps * detail::truth(pu < hc);
      double u, q, ok;
      detail::batch_solve(nu, kn, keps, hc, theta, status, un, dt, pu, pq, u, q, ok);
      // a step that changes the contact status solves again with the other status
      // (step_once()): rare, so such a lane is left to the scalar law with the failed ones
      const double other = detail::truth(haskeps * detail::truth(u < hc) != status);
      const double fcon = keps * (hc - u);
      const double fnc = (u < hc) ? fcon : 0.0;
      const double fnl = kn * (u - un) - fnc;
      b.slow[k] = (ok * (1.0 - other) == 0.0) ? 1.0 : ((u < umin) ? 1.0 : b.slow[k]);
      b.nx[k] = nx;
      b.ny[k] = ny;
      b.nz[k] = nz;
      b.undot[k] = undot;
      b.hu[k] = u;
      b.hq[k] = q;
      b.u[k] = u;
      b.fnl[k] = fnl;
      b.fnc[k] = fnc;
      b.incontact[k] = contact ? detail::truth(u < hc) : 0.0;
      b.collapsed[k] = detail::truth(u < COLLAPSE_RATIO * hc);
      b.gr[k] = u / hc;
      const double fn = fnl + fnc;
      b.fx[k] = fn * nx;
      b.fy[k] = fn * ny;
      b.fz[k] = fn * nz;
    }
  }

  /* pass 2: ln(1 + 2a/u) of the tangential resistance, ln(a/u) of the rotational ones (LubRough::
     log_pos, in vector lanes) */
  static LUBROUGH_INLINE void logs(PairBatch &b)
  {
    if (!lubt && !rot) return;
    const int n = b.n;
    // every lane (a slow lane's gap may be anything: its value is not used, and log_pos
    // neither branches nor traps)
#pragma omp simd
    for (int k = 0; k < n; k++) {
      const double abar = 0.5 * (b.ri[k] + b.rj[k]), u = b.u[k];
      if (lubt) b.lt[k] = tangential_log(abar, u);
      if (rot) b.lg[k] = gap_log(abar, u);
    }
  }

  /* pass 3: tangential and rotational elements, torques */
  template <bool EXACT>
  static LUBROUGH_INLINE void rest(const LawSettings &s, double dt, PairBatch &b)
  {
    if (!tangential && !rot) return;
    const int n = b.n;
    const double nut_fac = s.nut_fac, rot_fac = s.rot_fac, kroll = s.kroll;
#pragma omp simd
    for (int k = 0; k < n; k++) {
      const double ri = b.ri[k], rj = b.rj[k], r = b.r[k], un = b.un[k], u = b.u[k];
      const double nx = b.nx[k], ny = b.ny[k], nz = b.nz[k];
      const double radsum = ri + rj;
      const double abar = 0.5 * radsum;
      const double rinv = 1.0 / r;
      const double kt = b.kt[k];
      double tix = 0.0, tiy = 0.0, tiz = 0.0, tjx = 0.0, tjy = 0.0, tjz = 0.0;
      if (tangential) {
        const bool sliding = fric && b.incontact[k] != 0.0;
        const double li = ri + 0.5 * un, lj = rj + 0.5 * un;
        const double wsx = li * b.wix[k] + lj * b.wjx[k];
        const double wsy = li * b.wiy[k] + lj * b.wjy[k];
        const double wsz = li * b.wiz[k] + lj * b.wjz[k];
        const double undot = b.undot[k];
        const double g = radsum * rinv;
        const double vtx = g * ((b.vx[k] - undot * nx) - (wsy * nz - wsz * ny));
        const double vty = g * ((b.vy[k] - undot * ny) - (wsz * nx - wsx * nz));
        const double vtz = g * ((b.vz[k] - undot * nz) - (wsx * ny - wsy * nx));
        double nut = 0.0;
        if (lubt) {
          nut = nut_fac * tangential_factor_from_log(abar, u, b.lt[k]);
          if (EXACT) nut *= two_sphere_sliding_factor(ri, rj, abar);
        }
        double fpx = b.hfx[k], fpy = b.hfy[k], fpz = b.hfz[k];
        detail::batch_rotate(fpx, fpy, fpz, nx, ny, nz);
        const double dsx = dt * vtx, dsy = dt * vty, dsz = dt * vtz;
        // tangential_step(): the friction branch (stick or slip) and the viscous one
        const double trx = fpx - kt * dsx, try_ = fpy - kt * dsy, trz = fpz - kt * dsz;
        double fx, fy, fz, fcx = 0.0, fcy = 0.0, fcz = 0.0;
        {
          const double vis = (nut / (nut + kt * dt));
          const double vx = vis * trx, vy = vis * try_, vz = vis * trz;
          const bool pos = nut > 0.0;
          fx = pos ? vx : 0.0;
          fy = pos ? vy : 0.0;
          fz = pos ? vz : 0.0;
        }
        if (fric) {
          const double cap = b.mu[k] * b.fnc[k];
          const double tmag = std::sqrt(trx * trx + try_ * try_ + trz * trz);
          const bool stick = tmag <= cap;
          const double sc = cap / tmag;
          const double scx = sc * trx, scy = sc * try_, scz = sc * trz;
          const double dinv = 1.0 / (kt * dt + nut);
          const double slx = dinv * (kt * (dt * scx - nut * dsx) + nut * fpx);
          const double sly = dinv * (kt * (dt * scy - nut * dsy) + nut * fpy);
          const double slz = dinv * (kt * (dt * scz - nut * dsz) + nut * fpz);
          fx = sliding ? (stick ? trx : slx) : fx;
          fy = sliding ? (stick ? try_ : sly) : fy;
          fz = sliding ? (stick ? trz : slz) : fz;
          fcx = sliding ? (stick ? trx : scx) : 0.0;
          fcy = sliding ? (stick ? try_ : scy) : 0.0;
          fcz = sliding ? (stick ? trz : scz) : 0.0;
        }
        b.hfx[k] = fx;
        b.hfy[k] = fy;
        b.hfz[k] = fz;
        b.fcx[k] = fcx;
        b.fcy[k] = fcy;
        b.fcz[k] = fcz;
        b.fx[k] = b.fx[k] + fx;
        b.fy[k] = b.fy[k] + fy;
        b.fz[k] = b.fz[k] + fz;
        const double cx = ny * fz - nz * fy, cy = nz * fx - nx * fz, cz = nx * fy - ny * fx;
        tix = -li * cx;
        tiy = -li * cy;
        tiz = -li * cz;
        tjx = -lj * cx;
        tjy = -lj * cy;
        tjz = -lj * cz;
      }
      if (rot) {
        double mrx = 0.0, mry = 0.0, mrz = 0.0, tw = 0.0;
        const double krot = kroll * kt * abar * abar;
        const double omx = b.wjx[k] - b.wix[k], omy = b.wjy[k] - b.wiy[k],
                     omz = b.wjz[k] - b.wiz[k];
        const double omw = omx * nx + omy * ny + omz * nz;
        const double lg = b.lg[k];
        if (roll) {
          const double c = rolling_coeff_log(rot_fac, abar, u, lg);
          const double orx = omx - omw * nx, ory = omy - omw * ny, orz = omz - omw * nz;
          double mpx = b.hmx[k], mpy = b.hmy[k], mpz = b.hmz[k];
          detail::batch_rotate(mpx, mpy, mpz, nx, ny, nz);
          const double mf = maxwell_factor(c, krot, dt);
          const double kd = krot * dt;
          mrx = mf * (mpx + kd * orx);
          mry = mf * (mpy + kd * ory);
          mrz = mf * (mpz + kd * orz);
          b.hmx[k] = mrx;
          b.hmy[k] = mry;
          b.hmz[k] = mrz;
        }
        if (twist) {
          const double c = twisting_coeff_log(rot_fac, abar, u, lg);
          tw = maxwell_factor(c, krot, dt) * (b.htw[k] + krot * dt * omw);
          b.htw[k] = tw;
        }
        const double mx = mrx + tw * nx, my = mry + tw * ny, mz = mrz + tw * nz;
        tix = tix + mx;
        tiy = tiy + my;
        tiz = tiz + mz;
        tjx = tjx - mx;
        tjy = tjy - my;
        tjz = tjz - mz;
      }
      b.tix[k] = tix;
      b.tiy[k] = tiy;
      b.tiz[k] = tiz;
      b.tjx[k] = tjx;
      b.tjy[k] = tjy;
      b.tjz[k] = tjz;
    }
  }

  /* the law of every lane that is not slow: the three passes */
  static LUBROUGH_INLINE void evaluate(const LawSettings &s, double dt, PairBatch &b)
  {
    if (s.exact) {
      normal<true>(s, dt, b);
      logs(b);
      rest<true>(s, dt, b);
    } else {
      normal<false>(s, dt, b);
      logs(b);
      rest<false>(s, dt, b);
    }
  }
};

}    // namespace LubRough

#endif
