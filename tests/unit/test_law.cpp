// Unit tests of the LAMMPS-free law header against analytic results (../shared references, §2.3,
// §4.1, §4.5) and against conservation/dissipation properties. No LAMMPS involved.

#include "lubrough_batch_law.h"
#include "lubrough_law.h"
#include "lubrough_pair_law.h"
#include "lubrough_shear_control.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>
#include <vector>

using namespace LubRough;

namespace {

// solve the series element under a constant compressive load F: k_n (u_n - u) = -F holds at the
// end of each step, so u_n = u - F/k_n is found by fixed-point iteration around the implicit step
double step_constant_force(const NormalParams &p, double F, double dt, NormalState &s)
{
  const NormalState prev = s;
  double un = prev.u - F / p.kn;
  for (int it = 0; it < 200; it++) {
    NormalState t = prev;
    normal_step(p, un, dt, t);
    const double unew = t.u - F / p.kn;
    s = t;
    if (std::fabs(unew - un) <= 1e-15 * std::fabs(un) + 1e-300) break;
    un = unew;
  }
  return un;
}

NormalParams reference_params(double theta)
{
  NormalParams p;
  p.nu = squeeze_coeff(1.0, 1.0);    // 1.5 pi
  p.kn = 1.0e3;
  p.keps = 1.0e3;
  p.hc = 2.0e-3;
  p.theta = theta;
  p.umin = GAP_FLOOR * p.hc;
  return p;
}

}    // namespace

// references.md §4.1: exponential approach, then the logistic law to u* = h_c - F/k_eps
class ConstantForce : public ::testing::TestWithParam<double> {};

TEST_P(ConstantForce, ExponentialThenLogistic)
{
  const NormalParams p = reference_params(GetParam());
  const double F = 1.0, h0 = 0.1, dt = 2.0e-4;
  const double tc = p.nu / F * std::log(h0 / p.hc);
  EXPECT_NEAR(tc, 18.43497, 1e-5);
  const double ustar = p.hc - F / p.keps;

  NormalState s{h0, -F * h0};    // q = nu du/dt = -F u in the lubrication phase
  double t = 0.0;
  double maxerr_exp = 0.0, maxerr_log = 0.0;
  const int nsteps = static_cast<int>(std::lround((tc + 40.0) / dt));
  for (int k = 0; k < nsteps; k++) {
    step_constant_force(p, F, dt, s);
    t += dt;
    ASSERT_GT(s.u, 0.0);
    if (t < tc - 0.05) {
      const double ex = h0 * std::exp(-F * t / p.nu);
      maxerr_exp = std::max(maxerr_exp, std::fabs(s.u - ex) / ex);
    } else if (t > tc + 0.05) {
      const double lg =
          ustar / (1.0 + (ustar / p.hc - 1.0) * std::exp(-(p.keps * ustar / p.nu) * (t - tc)));
      maxerr_log = std::max(maxerr_log, std::fabs(s.u - lg) / lg);
    }
    if (std::fabs(t - (tc + 1.0)) < 0.5 * dt) EXPECT_NEAR(s.u, 1.678976e-3, 0.005 * 1.678976e-3);
  }
  EXPECT_LT(maxerr_exp, 0.005);
  EXPECT_LT(maxerr_log, 0.005);
  EXPECT_NEAR(s.u, ustar, 0.005 * ustar);    // 8 relaxation times past contact: at u*
}

INSTANTIATE_TEST_SUITE_P(Theta, ConstantForce, ::testing::Values(0.5, 0.55, 1.0));

// references.md §4.5: the theta-step is the positive root of the quadratic; check the residual of
// the theta-discretised ODE directly
TEST(ThetaStep, SatisfiesDiscreteEquation)
{
  std::mt19937 gen(12345);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int k = 0; k < 2000; k++) {
    NormalParams p;
    p.nu = std::pow(10.0, -2.0 + 4.0 * U(gen));
    p.kn = std::pow(10.0, 3.0 + 6.0 * U(gen));
    p.keps = 0.0;    // no contact: one set of coefficients
    p.hc = 1e-3;
    p.umin = 0.0;
    const double thetas[3] = {0.5, 0.55, 1.0};
    p.theta = thetas[k % 3];
    const double uprev = std::pow(10.0, -4.0 + 3.0 * U(gen));
    const double un = uprev * (0.5 + U(gen));
    const double qprev = p.kn * uprev * (un * (0.8 + 0.4 * U(gen)) - uprev) * 0.1;
    const double dt = std::pow(10.0, -8.0 + 4.0 * U(gen));
    NormalState s{uprev, qprev};
    const auto st = normal_step(p, un, dt, s);
    ASSERT_GT(s.u, 0.0);
    if (st.nsub == 1) {
      // nu (u - u_p)/dt = theta k u (u_n - u) + (1 - theta) q_p
      const double lhs = p.nu * (s.u - uprev) / dt;
      const double rhs = p.theta * p.kn * s.u * (un - s.u) + (1.0 - p.theta) * qprev;
      const double scale = std::fabs(p.nu * s.u / dt) + std::fabs(p.nu * uprev / dt) +
          std::fabs(rhs) + std::fabs(qprev);
      EXPECT_LE(std::fabs(lhs - rhs), 1e-10 * scale);
      EXPECT_NEAR(s.q, p.kn * s.u * (un - s.u),
                  1e-12 * (std::fabs(s.q) + p.kn * s.u * std::fabs(un)));
    }
  }
}

// u stays positive and finite for any step, stiffness and load, including deep overlaps
TEST(NormalStep, GapStaysPositive)
{
  std::mt19937 gen(777);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  for (int run = 0; run < 200; run++) {
    NormalParams p;
    p.nu = squeeze_coeff(1.0, 1.0);
    p.kn = std::pow(10.0, 3.0 + 6.0 * U(gen));
    p.keps = p.kn;
    p.hc = 2e-3;
    p.theta = (run % 2) ? 0.5 : 0.55;
    p.umin = GAP_FLOOR * p.hc;
    const double dt = std::pow(10.0, -8.0 + 11.0 * U(gen));
    NormalState s = normal_first(p, 0.05, -1.0);
    for (int k = 0; k < 200; k++) {
      const double un = 0.05 * std::cos(0.1 * k) - 0.02 * U(gen);    // down to deep overlaps
      normal_step(p, un, dt, s);
      ASSERT_GT(s.u, 0.0) << "kn=" << p.kn << " dt=" << dt;
      ASSERT_TRUE(std::isfinite(s.q));
    }
  }
}

// a load far beyond the asperity capacity: the gap collapses but stays positive and finite
TEST(NormalStep, GapCollapse)
{
  NormalParams p = reference_params(0.55);
  const double F = 100.0 * p.keps * p.hc;
  NormalState s{p.hc, 0.0};
  int floored = 0;
  double u100 = 0.0;
  for (int k = 0; k < 20000; k++) {
    const NormalState prev = s;
    step_constant_force(p, F, 1e-2, s);
    if (k == 40) u100 = s.u;    // t = 0.41, before the floor is reached
    floored += (s.u == p.umin);
    ASSERT_GE(s.u, p.umin);
    ASSERT_LE(s.u, prev.u * (1.0 + 1e-12));    // monotonic collapse, no rebound
  }
  // the lubrication phase of the collapse is exponential at rate (F - k_eps h_c)/nu
  const double rate = (F - p.keps * p.hc) / p.nu;
  EXPECT_NEAR(std::log(u100 / p.hc), -rate * 0.41, 0.05 * rate * 0.41);
  EXPECT_EQ(s.u, p.umin);
  EXPECT_GT(floored, 0);
  EXPECT_TRUE(std::isfinite(std::log(1.0 / s.u)));
}

// sub-stepping and the backward-Euler fallback happen and give a valid state
TEST(NormalStep, SubstepAndFallback)
{
  NormalParams p = reference_params(0.5);
  p.keps = 0.0;
  int maxsub = 0, fallbacks = 0;
  // fast approach (large negative q) with a large step: no positive root for theta < 1
  for (double dt : {1e-3, 1e-2, 1e-1, 1.0, 10.0}) {
    NormalState s{1e-2, -1e4};
    const auto st = normal_step(p, 1e-3, dt, s);
    maxsub = std::max(maxsub, st.nsub);
    fallbacks += st.fallback;
    EXPECT_GT(s.u, 0.0);
  }
  EXPECT_GT(maxsub, 1);
  EXPECT_GT(fallbacks, 0);
}

// the normal split: lubrication + contact = k_n (u - u_n) to round-off
TEST(NormalStep, SplitSumsToTotal)
{
  NormalParams p = reference_params(0.55);
  NormalState s = normal_first(p, 0.01, -0.1);
  for (int k = 0; k < 500; k++) {
    const double un = 0.01 * std::cos(0.02 * k) - 0.002;
    normal_step(p, un, 1e-3, s);
    const double total = p.kn * (s.u - un);
    const double sum = normal_lub_force(s) + normal_contact_force(p, s);
    EXPECT_NEAR(sum, total, 1e-9 * (std::fabs(total) + p.kn * p.hc));
  }
}

// a closed loop of the undeformed gap: the element dissipates (work done on it >= 0)
TEST(NormalStep, DissipatesOverCycle)
{
  NormalParams p = reference_params(0.55);
  p.keps = 0.0;
  NormalState s = normal_first(p, 0.05, 0.0);
  double un_prev = 0.05, work = 0.0, fprev = 0.0;
  const int n = 20000;
  for (int k = 1; k <= n; k++) {
    const double un = 0.03 + 0.02 * std::cos(2.0 * PI * k / n * 3.0);
    normal_step(p, un, 1e-3, s);
    const double frep = p.kn * (s.u - un);
    work += -0.5 * (frep + fprev) * (un - un_prev);
    fprev = frep;
    un_prev = un;
  }
  EXPECT_GT(work, 0.0);
}

// references.md §2.3: nu_t / (eta a) at u/a = 0.1 ... 1e-4
// log_pos against the exact logarithm (long double logl, 64-bit mantissa on x86): over the whole
// normal range, the mantissas around the switch at sqrt(1/2), near 1 and the law's range of a/u and
// 1 + 2a/u; and exactly 0 at 1, exactly ln 2 at 2
TEST(LogPos, WithinAnUlpAndAQuarterOfTheExactLogarithm)
{
  std::mt19937_64 gen(20261217);
  std::uniform_real_distribution<double> expo(-700.0, 700.0), mant(0.5, 2.0), near1(-1e-3, 1e-3),
      lawrange(std::log(0.4), std::log(1e13));
  double worst = 0.0;
  for (int i = 0; i < 400000; i++) {
    double x;
    switch (i % 4) {
      case 0:
        x = std::exp(expo(gen));
        break;
      case 1:
        x = mant(gen);
        break;
      case 2:
        x = 1.0 + near1(gen);
        break;
      default:
        x = std::exp(lawrange(gen));
        break;
    }
    const double got = LubRough::log_pos(x);
    const long double exact = logl(static_cast<long double>(x));
    const double ulp = std::nextafter(std::fabs(static_cast<double>(exact)), INFINITY) -
        std::fabs(static_cast<double>(exact));
    const double err = static_cast<double>(fabsl(static_cast<long double>(got) - exact)) / ulp;
    worst = std::max(worst, err);
    ASSERT_LE(err, 1.25) << "x = " << x;
  }
  EXPECT_GT(worst, 0.3);    // the sample reaches the rounding error (the test can fail)
  EXPECT_EQ(LubRough::log_pos(1.0), 0.0);
  EXPECT_EQ(LubRough::log_pos(2.0), std::log(2.0));
  EXPECT_EQ(LubRough::log_pos(0.5), -std::log(2.0));
  EXPECT_NEAR(LubRough::log_pos(DBL_MAX), std::log(DBL_MAX), 1e-13);
  EXPECT_NEAR(LubRough::log_pos(DBL_MIN), std::log(DBL_MIN), 1e-13);
}

TEST(Coefficients, TangentialTable)
{
  const double ua[4] = {1e-1, 1e-2, 1e-3, 1e-4};
  const double ref[4] = {6.901, 13.603, 20.751, 27.973};
  for (int k = 0; k < 4; k++) EXPECT_NEAR(tangential_coeff(1.0, 1.0, ua[k]), ref[k], 1.5e-3);
  // small-gap limit pi [ln(a/u) + ln 2 - 1]
  EXPECT_NEAR(tangential_coeff(1.0, 1.0, 1e-8), PI * (std::log(1e8) + std::log(2.0) - 1.0), 1e-5);
  EXPECT_EQ(rolling_coeff(1.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(twisting_coeff(1.0, 1.0, 2.0), 0.0);
  EXPECT_NEAR(rolling_coeff(2.0, 1.0, 1e-3), 2.0 * PI * (1.5 + 0.126e-3) * std::log(1e3), 1e-12);
}

// imposed sliding out of contact: the Maxwell element reaches F_t = -nu_t v
TEST(Tangential, SteadySliding)
{
  const double nut = tangential_coeff(1.0, 1.0, 1e-2), kt = 1e3, dt = 1e-4;
  const Vec3 v{0.3, -0.1, 0.0};
  Vec3 f{0.0, 0.0, 0.0};
  for (int k = 0; k < 200000; k++) f = tangential_step(f, dt * v, kt, nut, dt, false, 0.0).f;
  EXPECT_NEAR(f.x, -nut * v.x, 1e-9 * nut);
  EXPECT_NEAR(f.y, -nut * v.y, 1e-9 * nut);
}

// sliding contact: the friction part sits exactly on the Coulomb cap, stick below it
TEST(Tangential, CoulombCap)
{
  const double kt = 1e4, dt = 1e-4, cap = 0.37, nut = 5.0;
  const Vec3 v{1.0, 0.5, 0.0};
  Vec3 f{0.0, 0.0, 0.0};
  int nslip = 0;
  for (int k = 0; k < 5000; k++) {
    const auto r = tangential_step(f, dt * v, kt, nut, dt, true, cap);
    if (r.slip) {
      nslip++;
      EXPECT_NEAR(norm(r.fc), cap, 1e-15 * cap);
      // the lubrication (dashpot) part opposes the sliding
      EXPECT_LT(dot(r.f - r.fc, v), 0.0);
    } else {
      EXPECT_LE(norm(r.f), cap * (1.0 + 1e-15));
      EXPECT_EQ(r.fc.x, r.f.x);
    }
    f = r.f;
  }
  EXPECT_GT(nslip, 4000);
}

TEST(Geometry, RotateIntoPlane)
{
  const Vec3 n{0.0, 0.6, 0.8};
  const Vec3 v{1.0, 2.0, -3.0};
  const Vec3 r = rotate_into_plane(v, n);
  EXPECT_NEAR(dot(r, n), 0.0, 1e-15);
  EXPECT_NEAR(norm(r), norm(v), 1e-14);
  const Vec3 z = rotate_into_plane(Vec3{0.0, 0.0, 0.0}, n);
  EXPECT_EQ(norm(z), 0.0);
}

// ---- the law of one pair (lubrough_pair_law.h), without LAMMPS

namespace {

LawSettings pair_settings(int effects)
{
  LawSettings s;
  s.eta = 1.0;
  s.effects = effects;
  s.set_derived();
  return s;
}

// two unit spheres along z at undeformed gap un, i above j
PairInput pair_input(double un, const Vec3 &v, const Vec3 &wi, const Vec3 &wj)
{
  PairInput in;
  in.ri = in.rj = 1.0;
  in.r = 2.0 + un;
  in.un = un;
  in.del = {0.0, 0.0, in.r};
  in.v = v;
  in.wi = wi;
  in.wj = wj;
  in.kn = 1.0e4;
  in.kt = 0.5e4;
  in.mu = 0.5;
  in.hc = 2.0e-3;
  return in;
}

}    // namespace

TEST(HistoryLayout, FollowsTheEffects)
{
  EXPECT_EQ(HistoryLayout::of(ALL_EFFECTS).size, 12);
  EXPECT_EQ(HistoryLayout::of(LUBN | CONTACT).size, 5);
  // contact alone: the separation only; the legacy size of older restart files was 1
  EXPECT_EQ(HistoryLayout::of(CONTACT).size, GEO_SIZE);
  EXPECT_EQ(HistoryLayout::of(CONTACT).nlaw, 0);
  EXPECT_EQ(HistoryLayout::of(CONTACT).legacy_size(), 1);
  const auto h = HistoryLayout::of(LUBN | LUBT | TWIST);
  EXPECT_EQ(h.u, 0);
  EXPECT_EQ(h.ft, 2);
  EXPECT_EQ(h.mr, -1);
  EXPECT_EQ(h.tw, 5);
  // the separation follows the law's fields
  EXPECT_EQ(h.nlaw, 6);
  EXPECT_EQ(h.geo, 6);
  EXPECT_EQ(h.size, 9);
  EXPECT_EQ(h.legacy_size(), 6);
}

// references.md: steady sliding at a fixed gap, the Maxwell element's force tends to the dashpot
// force nu_t v_t (v_t scaled to the contact point by (r_i + r_j)/r), and the torques on both
// spheres are -(r + u_n/2) n x F_t
TEST(PairLaw, SteadySlidingTangentialLubrication)
{
  constexpr int EFF = LUBN | LUBT;
  const LawSettings s = pair_settings(EFF);
  const HistoryLayout h = HistoryLayout::of(EFF);
  const double un = 0.05, dt = 1e-4;
  const PairInput in = pair_input(un, {0.3, 0.0, 0.0}, {0, 0, 0}, {0, 0, 0});
  std::vector<double> hist(h.size, 0.0);
  int touch = 0;
  PairForces o;
  for (int k = 0; k < 20000; k++) PairLaw<EFF>::evaluate(s, h, {dt, 1}, in, hist.data(), touch, o);
  const double nut = tangential_coeff(1.0, 1.0, o.u);
  const double vt = 0.3 * 2.0 / in.r;
  EXPECT_NEAR(o.ft.x, -nut * vt, 1e-9 * nut * vt);
  EXPECT_NEAR(o.ft.y, 0.0, 1e-15);
  EXPECT_NEAR(o.ti.y, -(1.0 + 0.5 * un) * o.ft.x, 1e-12 * std::fabs(o.ft.x));
  EXPECT_NEAR(o.tj.y, o.ti.y, 1e-15);
  // no normal motion: the gap stays u_n and the normal force vanishes
  EXPECT_NEAR(o.u, un, 1e-12);
  EXPECT_NEAR(o.fn_lub + o.fn_con, 0.0, 1e-9);
}

// steady relative rotation about the normal: the twisting torque tends to c_tw Omega on i, equal
// and opposite on j
TEST(PairLaw, SteadyTwisting)
{
  constexpr int EFF = LUBN | TWIST;
  const LawSettings s = pair_settings(EFF);
  const HistoryLayout h = HistoryLayout::of(EFF);
  const double un = 0.01, dt = 1e-4;
  const PairInput in = pair_input(un, {0, 0, 0}, {0, 0, -0.2}, {0, 0, 0.2});
  std::vector<double> hist(h.size, 0.0);
  int touch = 0;
  PairForces o;
  for (int k = 0; k < 20000; k++) PairLaw<EFF>::evaluate(s, h, {dt, 1}, in, hist.data(), touch, o);
  const double ctw = twisting_coeff(1.0, 1.0, un);
  EXPECT_NEAR(o.ti.z, ctw * 0.4, 1e-9 * ctw);
  EXPECT_NEAR(o.tj.z, -o.ti.z, 1e-15);
}

// swapping i and j (del, v and the spins exchanged, the vector histories negated as
// transfer_history does) gives the opposite force on the other sphere
TEST(PairLaw, ExchangeSymmetry)
{
  const LawSettings s = pair_settings(ALL_EFFECTS);
  const HistoryLayout h = HistoryLayout::of(ALL_EFFECTS);
  PairInput a = pair_input(0.0015, {0.2, -0.1, -0.05}, {0.1, 0.3, -0.2}, {-0.4, 0.1, 0.05});
  PairInput b = a;
  b.del = -a.del;
  b.v = -a.v;
  b.wi = a.wj;
  b.wj = a.wi;
  std::vector<double> ha(h.size, 0.0), hb(h.size, 0.0);
  int ta = 0, tb = 0;
  PairForces oa, ob;
  for (int k = 0; k < 50; k++) {
    PairLaw<ALL_EFFECTS>::evaluate(s, h, {1e-4, 1}, a, ha.data(), ta, oa);
    PairLaw<ALL_EFFECTS>::evaluate(s, h, {1e-4, 1}, b, hb.data(), tb, ob);
  }
  const double scale = norm(oa.fi) + norm(oa.ti);
  ASSERT_GT(scale, 0.0);
  EXPECT_NEAR(oa.fi.x, -ob.fi.x, 1e-12 * scale);
  EXPECT_NEAR(oa.fi.y, -ob.fi.y, 1e-12 * scale);
  EXPECT_NEAR(oa.fi.z, -ob.fi.z, 1e-12 * scale);
  EXPECT_NEAR(oa.ti.x, ob.tj.x, 1e-12 * scale);
  EXPECT_NEAR(oa.ti.y, ob.tj.y, 1e-12 * scale);
  EXPECT_NEAR(oa.ti.z, ob.tj.z, 1e-12 * scale);
  EXPECT_EQ(oa.u, ob.u);
}

// the step stiffness: a sticking contact presents the full k_t; a wider gap a softer normal one
TEST(StepStiffness, MaxwellElements)
{
  const LawSettings s = pair_settings(ALL_EFFECTS);
  const PairInput in = pair_input(1e-3, {0, 0, 0}, {0, 0, 0}, {0, 0, 0});
  const double dt = 1e-4;
  const auto kc = step_stiffness(s, in, 1e-3, dt, false);
  EXPECT_EQ(kc.tangential, in.kt);
  const double d = squeeze_coeff(1.0, 1.0) / (1e-3 * s.theta * dt) + in.kn;
  EXPECT_NEAR(kc.normal, in.kn * d / (in.kn + d), 1e-12 * in.kn);
  const auto kw = step_stiffness(s, in, 1.5, dt, false);
  const double dw = squeeze_coeff(1.0, 1.0) / (1.5 * s.theta * dt);
  EXPECT_NEAR(kw.normal, in.kn * dw / (in.kn + dw), 1e-12 * in.kn);
  EXPECT_LT(kw.normal, kc.normal);
  EXPECT_EQ(kw.rotational, 0.0);    // no rolling or twisting resistance beyond u = a
}

// a contact pressed to u_n < h_c: held still it sticks and presents its friction spring; sheared
// along x it slips (the law's contact friction at mu f_con), and then only the spring in series
// with the tangential lubrication dashpot acts over a step: k_t d / (k_t + d), d = nu_t / dt
TEST(StepStiffness, SlippingContactHasNoFrictionSpring)
{
  const LawSettings s = pair_settings(ALL_EFFECTS);
  const HistoryLayout h = HistoryLayout::of(ALL_EFFECTS);
  const double un = -1.0e-3, dt = 1e-4;
  for (const double vx : {0.0, 0.5}) {
    const PairInput in = pair_input(un, {vx, 0.0, 0.0}, {0, 0, 0}, {0, 0, 0});
    std::vector<double> hist(h.size, 0.0);
    int touch = 0;
    PairForces o;
    for (int k = 0; k < 2000; k++)
      PairLaw<ALL_EFFECTS>::evaluate(s, h, {dt, 1}, in, hist.data(), touch, o);
    ASSERT_TRUE(o.incontact);
    ASSERT_GT(o.fn_con, 0.0);
    const bool slips = pair_slipping(s, h, in, o.u, touch, hist.data());
    const auto k = step_stiffness(s, in, o.u, dt, slips);
    if (vx == 0.0) {
      EXPECT_LT(norm(o.ftc), 1e-9 * in.mu * o.fn_con);
      EXPECT_FALSE(slips);
      EXPECT_EQ(k.tangential, in.kt);
    } else {
      EXPECT_NEAR(norm(o.ftc), in.mu * o.fn_con, 1e-12 * in.mu * o.fn_con);
      EXPECT_TRUE(slips);
      const double d = tangential_coeff(1.0, 1.0, o.u) / dt;
      EXPECT_NEAR(k.tangential, in.kt * d / (in.kt + d), 1e-12 * in.kt);
      EXPECT_LT(k.tangential, in.kt);
    }
    // a pair not tracked yet, or a setting without friction, does not slip
    EXPECT_FALSE(pair_slipping(s, h, in, o.u, 0, hist.data()));
    EXPECT_FALSE(
        pair_slipping(pair_settings(ALL_EFFECTS & ~FRICTION), h, in, o.u, touch, hist.data()));
  }
}

// ---------------------------------------------------------------------------------------------
// the feedback of fix lubrough/shearstress

// a response that follows the rate at once (sigma = eta_app gdot): near the target ln(gdot)
// relaxes as exp(-t/tau); the discrete step is exp(e dt/tau), so after t = tau the deviation is
// e^-1 of the initial one to O(dt/tau + y0)
TEST(ShearControl, LinearResponseRelaxesWithTau)
{
  ShearStressControl c;
  c.target = 50.0;
  c.tau = 0.1;
  const double eta_app = 40.0, dt = 1.0e-5;
  const double rate_star = c.target / eta_app;
  double rate = rate_star * std::exp(0.01);    // y0 = 0.01
  const int n = static_cast<int>(std::lround(c.tau / dt));
  for (int i = 0; i < n; i++) rate = c.next_rate(rate, eta_app * rate, dt);
  EXPECT_NEAR(std::log(rate / rate_star), 0.01 * std::exp(-1.0), 0.01 * 0.01);
  for (int i = 0; i < 20 * n; i++) rate = c.next_rate(rate, eta_app * rate, dt);
  EXPECT_NEAR(rate / rate_star, 1.0, 1e-8);
}

// the clipped relative error: a stress spike changes the rate by at most e^(dt/tau); the rate
// keeps the sign of a negative target; NaN stays NaN (the fix refuses it)
TEST(ShearControl, ClippingSignAndNaN)
{
  ShearStressControl c;
  c.target = 2.0;
  c.tau = 0.5;
  EXPECT_DOUBLE_EQ(c.error(1e30), -1.0);
  EXPECT_DOUBLE_EQ(c.error(-1e30), 1.0);
  EXPECT_DOUBLE_EQ(c.error(1.0), 0.5);
  EXPECT_DOUBLE_EQ(c.next_rate(3.0, 1e30, 0.01), 3.0 * std::exp(-0.01 / 0.5));
  EXPECT_DOUBLE_EQ(c.next_rate(3.0, -1e30, 0.01), 3.0 * std::exp(0.01 / 0.5));
  EXPECT_TRUE(std::isnan(c.next_rate(3.0, std::nan(""), 0.01)));
  ShearStressControl neg;
  neg.target = -2.0;
  neg.tau = 0.5;
  // a stress more negative than the target is too much: the rate's magnitude falls
  const double r = neg.next_rate(-1.0, -3.0, 0.01);
  EXPECT_LT(r, 0.0);
  EXPECT_LT(std::fabs(r), 1.0);
  EXPECT_DOUBLE_EQ(r, -std::exp(-0.5 * 0.01 / 0.5));
}

// jammed: a stress the contacts carry at any rate, above the target: the rate decays as
// exp(-t/tau) and the strain, the integral of the rate, stays below rate0 tau
TEST(ShearControl, JammedStrainIsBounded)
{
  ShearStressControl c;
  c.target = 1.0;
  c.tau = 0.05;
  const double dt = 1e-4, rate0 = 0.2;
  double rate = rate0, strain = 0.0;
  for (int i = 0; i < 100000; i++) {
    strain += rate * dt;
    rate = c.next_rate(rate, 5.0 + 30.0 * rate, dt);
  }
  EXPECT_LT(rate, rate0 * 1e-80);
  EXPECT_LT(strain, rate0 * c.tau * 1.01);
  EXPECT_GT(strain, rate0 * c.tau * 0.99);
}

// the batched law (lubrough_batch_law.h) against the scalar law, lane by lane, bitwise: random
// touched pairs from deep contact to the end of the lubrication range, sticking and slipping
// friction, zero and non-zero stored forces and moments, both radius conventions. A lane the
// batch leaves to the scalar law (slow) must be one whose gap step the scalar law sub-steps or
// floors; every other lane must carry the scalar law's forces, torques and history exactly.
namespace {

bool same(double a, double b)
{
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

// the batch's passes compiled for AVX-512, as pair lubrough's wide force loop compiles them (they
// inline into this function); called only where the processor runs it
template <int EFF>
LUBROUGH_WIDE_TARGET void wide_evaluate(const LawSettings &s, double dt, PairBatch &b)
{
  BatchLaw<EFF>::evaluate(s, dt, b);
}

template <int EFF> void batch_against_scalar(int exact, unsigned seed, bool wide = false)
{
  using Law = PairLaw<EFF>;
  LawSettings s;
  s.eta = 1.3;
  s.cut_lub = 2.0;
  s.theta = 0.55;
  s.keps_ratio = 1.0;
  s.kroll = 1.0;
  s.effects = EFF;
  s.exact = exact;
  s.set_derived();
  const HistoryLayout h = HistoryLayout::of(EFF);
  const double dt = 2e-4;
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
  std::vector<PairInput> ins;
  std::vector<std::vector<double>> hists;
  PairBatch b;
  b.n = 0;
  int nslow = 0;
  for (int k = 0; k < BATCH; k++) {
    PairInput in;
    in.ri = 1.0 + 0.1 * U(gen);
    in.rj = 1.0 + 0.1 * U(gen);
    in.kn = 1e4 * (1.0 + 0.5 * P(gen));
    in.kt = 0.5 * in.kn;
    in.mu = 0.5;
    in.hc = 1e-3 * (in.ri + in.rj);
    // gaps from deep contact (u_n < 0) to the lubrication range 2 abar, on a log scale near h_c
    const double abar = 0.5 * (in.ri + in.rj);
    const double un = (k % 4 == 0) ? -in.hc * P(gen) : in.hc * std::pow(10.0, 3.5 * P(gen) - 1.0);
    in.un = std::fmin(un, 1.9 * abar);
    in.r = in.ri + in.rj + in.un;
    Vec3 d{U(gen), U(gen), U(gen)};
    d = (in.r / norm(d)) * d;
    in.del = d;
    const double vs = (k % 3 == 0) ? 1e-3 : 1.0;    // slow approach or fast shear
    in.v = {vs * U(gen), vs * U(gen), vs * U(gen)};
    in.wi = {U(gen), U(gen), U(gen)};
    in.wj = {U(gen), U(gen), U(gen)};
    // a stored state near the present gap; zero stored force/moment on some lanes
    std::vector<double> hist(h.size, 0.0);
    if (h.u >= 0) {
      hist[h.u] = std::fmax(in.un, 0.0) + in.hc * (0.05 + 2.0 * P(gen));
      hist[h.q] = 1e-2 * U(gen);
    }
    const double fscale = (k % 5 == 0) ? 0.0 : ((k % 2) ? 1e-3 : 10.0);    // stick / slip
    if (h.ft >= 0)
      for (int m = 0; m < 3; m++) hist[h.ft + m] = fscale * U(gen);
    if (h.mr >= 0)
      for (int m = 0; m < 3; m++) hist[h.mr + m] = fscale * U(gen);
    if (h.tw >= 0) hist[h.tw] = fscale * U(gen);
    ins.push_back(in);
    hists.push_back(hist);
    b.dx[k] = in.del.x;
    b.dy[k] = in.del.y;
    b.dz[k] = in.del.z;
    b.vx[k] = in.v.x;
    b.vy[k] = in.v.y;
    b.vz[k] = in.v.z;
    b.wix[k] = in.wi.x;
    b.wiy[k] = in.wi.y;
    b.wiz[k] = in.wi.z;
    b.wjx[k] = in.wj.x;
    b.wjy[k] = in.wj.y;
    b.wjz[k] = in.wj.z;
    b.r[k] = in.r;
    b.un[k] = in.un;
    b.ri[k] = in.ri;
    b.rj[k] = in.rj;
    b.kn[k] = in.kn;
    b.kt[k] = in.kt;
    b.mu[k] = in.mu;
    b.hc[k] = in.hc;
    b.hu[k] = h.u >= 0 ? hist[h.u] : 0.0;
    b.hq[k] = h.q >= 0 ? hist[h.q] : 0.0;
    b.hfx[k] = h.ft >= 0 ? hist[h.ft] : 0.0;
    b.hfy[k] = h.ft >= 0 ? hist[h.ft + 1] : 0.0;
    b.hfz[k] = h.ft >= 0 ? hist[h.ft + 2] : 0.0;
    b.hmx[k] = h.mr >= 0 ? hist[h.mr] : 0.0;
    b.hmy[k] = h.mr >= 0 ? hist[h.mr + 1] : 0.0;
    b.hmz[k] = h.mr >= 0 ? hist[h.mr + 2] : 0.0;
    b.htw[k] = h.tw >= 0 ? hist[h.tw] : 0.0;
    b.slow[k] = 0.0;
    b.n++;
  }
  if (wide)
    wide_evaluate<EFF>(s, dt, b);
  else
    BatchLaw<EFF>::evaluate(s, dt, b);
  int ncontact = 0, nslip = 0;
  for (int k = 0; k < b.n; k++) {
    std::vector<double> hist = hists[k];
    int touch = 1;
    PairForces o;
    Law::evaluate(s, h, {dt, 1}, ins[k], hist.data(), touch, o);
    const bool scalar_slow = o.stats.nsub != 1 || o.stats.floored;
    // the batch also leaves to the scalar law a step whose first solve changes the contact
    // status (the scalar law solves it twice)
    const NormalParams np = Law::normal_params(s, ins[k]);
    const NormalState prev{hists[k][h.u], hists[k][h.q]};
    const bool status = np.keps > 0.0 && prev.u < np.hc;
    NormalState first;
    const bool changes = detail::theta_solve(np, np.theta, status, ins[k].un, dt, prev, first) &&
        ((np.keps > 0.0 && first.u < np.hc) != status);
    ASSERT_EQ(b.slow[k] != 0.0, scalar_slow || changes) << "lane " << k;
    if (scalar_slow || changes) {
      nslow++;
      continue;
    }
    ncontact += o.incontact;
    const double cap = ins[k].mu * o.fn_con;
    if (o.incontact && norm(o.ftc) >= cap * (1.0 - 1e-12)) nslip++;
    EXPECT_TRUE(same(b.u[k], o.u)) << "lane " << k;
    EXPECT_TRUE(same(b.fnl[k], o.fn_lub)) << "lane " << k;
    EXPECT_TRUE(same(b.fnc[k], o.fn_con)) << "lane " << k;
    EXPECT_TRUE(same(b.fx[k], o.fi.x) && same(b.fy[k], o.fi.y) && same(b.fz[k], o.fi.z))
        << "lane " << k << ": " << b.fx[k] << " vs " << o.fi.x;
    EXPECT_EQ(b.incontact[k] != 0.0, o.incontact != 0) << "lane " << k;
    EXPECT_EQ(b.collapsed[k] != 0.0, o.collapsed != 0) << "lane " << k;
    if (Law::tangential || Law::rot) {
      EXPECT_TRUE(same(b.tix[k], o.ti.x) && same(b.tiy[k], o.ti.y) && same(b.tiz[k], o.ti.z))
          << "lane " << k << ": " << b.tix[k] << " vs " << o.ti.x;
      EXPECT_TRUE(same(b.tjx[k], o.tj.x) && same(b.tjy[k], o.tj.y) && same(b.tjz[k], o.tj.z))
          << "lane " << k;
    }
    if (Law::tangential) {
      EXPECT_TRUE(same(b.fcx[k], o.ftc.x) && same(b.fcy[k], o.ftc.y) && same(b.fcz[k], o.ftc.z))
          << "lane " << k;
      EXPECT_TRUE(same(b.hfx[k], hist[h.ft]) && same(b.hfy[k], hist[h.ft + 1]) &&
                  same(b.hfz[k], hist[h.ft + 2]))
          << "lane " << k;
    }
    EXPECT_TRUE(same(b.hu[k], hist[h.u]) && same(b.hq[k], hist[h.q])) << "lane " << k;
    if (Law::roll)
      EXPECT_TRUE(same(b.hmx[k], hist[h.mr]) && same(b.hmy[k], hist[h.mr + 1]) &&
                  same(b.hmz[k], hist[h.mr + 2]))
          << "lane " << k;
    if (Law::twist) EXPECT_TRUE(same(b.htw[k], hist[h.tw])) << "lane " << k;
  }
  // the draw covers the cases: most lanes in the batch, contacts, and (with friction) slip
  EXPECT_LT(nslow, BATCH / 4);
  if (Law::contact) EXPECT_GT(ncontact, 4);
  if (Law::fric) EXPECT_GT(nslip, 0);
}

}    // namespace

TEST(BatchLaw, BitwiseTheScalarLaw)
{
  for (unsigned seed = 1; seed <= 20; seed++) {
    for (int exact = 0; exact <= 1; exact++) {
      for (int wide = 0; wide <= (cpu_runs_wide() ? 1 : 0); wide++) {
        batch_against_scalar<ALL_EFFECTS>(exact, seed, wide);
        batch_against_scalar<ALL_EFFECTS & ~ROLL>(exact, seed, wide);
        batch_against_scalar<ALL_EFFECTS & ~TWIST>(exact, seed, wide);
        batch_against_scalar<LUBN | CONTACT>(exact, seed, wide);
        batch_against_scalar<LUBN | CONTACT | FRICTION>(exact, seed, wide);
        batch_against_scalar<LUBN | CONTACT | LUBT>(exact, seed, wide);
        batch_against_scalar<LUBN | LUBT | ROLL | TWIST>(exact, seed, wide);
      }
    }
  }
  if (!cpu_runs_wide())
    std::printf("note: this processor (or this build) runs no AVX-512: the wide instance of the "
                "batch was not exercised\n");
}

// a lane whose gap step has no positive root at the full step is left to the scalar law
TEST(BatchLaw, FailedStepIsLeftToTheScalarLaw)
{
  LawSettings s;
  s.eta = 1.0;
  s.theta = 0.5;
  s.effects = LUBN | CONTACT;
  s.set_derived();
  const HistoryLayout h = HistoryLayout::of(s.effects);
  PairBatch b;
  b.n = 1;
  // a fast separation from a tiny gap: the trapezoidal step overshoots to a negative gap
  PairInput in;
  in.ri = in.rj = 1.0;
  in.kn = 1e6;
  in.kt = 5e5;
  in.mu = 0.5;
  in.hc = 2e-3;
  in.un = 1e-2;
  in.r = 2.0 + in.un;
  in.del = {in.r, 0.0, 0.0};
  in.v = {-50.0, 0.0, 0.0};
  in.wi = in.wj = {0.0, 0.0, 0.0};
  std::vector<double> hist(h.size, 0.0);
  hist[h.u] = 1e-6;
  hist[h.q] = -1e3;
  int touch = 1;
  PairForces o;
  std::vector<double> hs = hist;
  PairLaw<LUBN | CONTACT>::evaluate(s, h, {1e-3, 1}, in, hs.data(), touch, o);
  b.dx[0] = in.del.x;
  b.dy[0] = in.del.y;
  b.dz[0] = in.del.z;
  b.vx[0] = in.v.x;
  b.vy[0] = b.vz[0] = 0.0;
  b.r[0] = in.r;
  b.un[0] = in.un;
  b.ri[0] = in.ri;
  b.rj[0] = in.rj;
  b.kn[0] = in.kn;
  b.kt[0] = in.kt;
  b.mu[0] = in.mu;
  b.hc[0] = in.hc;
  b.hu[0] = hist[h.u];
  b.hq[0] = hist[h.q];
  b.slow[0] = 0.0;
  ASSERT_TRUE(o.stats.nsub > 1 || o.stats.floored) << "the case no longer needs sub-steps";
  BatchLaw<LUBN | CONTACT>::evaluate(s, 1e-3, b);
  EXPECT_NE(b.slow[0], 0.0);
}
