/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The batch kernel of pair_style lubrough (its default force loop on the
   steps that advance the history) and the transpose that moves the history
   between the pairs' rows and the batch's columns. Internal to
   pair_lubrough.cpp, which instantiates it per set of effects.
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_LUBROUGH_BATCH_H
#define LMP_PAIR_LUBROUGH_BATCH_H

#include "pair_lubrough.h"
#include "pair_lubrough_kernel.h"

#include "atom.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstring>

namespace LAMMPS_NS {
namespace LubroughKernel {

  /* the batch's columns of each element's history, in the element's order (LubRough::*Element) */

  using HistColumn = double (LubRough::PairBatch::*)[LubRough::BATCH];

  template <class E> struct ElementColumns;
  template <> struct ElementColumns<LubRough::NormalElement> {
    static constexpr HistColumn c[] = {&LubRough::PairBatch::hu, &LubRough::PairBatch::hq};
  };
  template <> struct ElementColumns<LubRough::TangentialElement> {
    static constexpr HistColumn c[] = {&LubRough::PairBatch::hfx, &LubRough::PairBatch::hfy,
                                       &LubRough::PairBatch::hfz};
  };
  template <> struct ElementColumns<LubRough::RollingElement> {
    static constexpr HistColumn c[] = {&LubRough::PairBatch::hmx, &LubRough::PairBatch::hmy,
                                       &LubRough::PairBatch::hmz};
  };
  template <> struct ElementColumns<LubRough::TwistingElement> {
    static constexpr HistColumn c[] = {&LubRough::PairBatch::htw};
  };

  // an element's columns at its place in the history (at < 0: not in this layout)
  template <class E> constexpr void place_columns(std::array<HistColumn, 9> &c, int at)
  {
    static_assert(sizeof(ElementColumns<E>::c) / sizeof(HistColumn) == E::history,
                  "one batch column per double of the element's history");
    if (at >= 0)
      for (int m = 0; m < E::history; m++) c[at + m] = ElementColumns<E>::c[m];
  }

  /* the batch's history columns in the order of the layout of the effects EFF: column f holds
   the f-th double of each lane's history */

  template <int EFF> constexpr std::array<HistColumn, 9> history_columns()
  {
    constexpr LubRough::HistoryLayout h = LubRough::HistoryLayout::of(EFF);
    std::array<HistColumn, 9> c{};
    place_columns<LubRough::NormalElement>(c, h.u);
    place_columns<LubRough::TangentialElement>(c, h.ft);
    place_columns<LubRough::RollingElement>(c, h.mr);
    place_columns<LubRough::TwistingElement>(c, h.tw);
    return c;
  }

  /* four lanes' rows of four history doubles into four columns of four lanes (and back: the
   transpose is its own inverse), in vector registers: 4 loads, 8 shuffles and 4 stores for 16
   doubles instead of 16 loads and 16 stores. GCC's vector extensions; other compilers copy
   one double at a time (the same values) */

#if defined(__GNUC__) && !defined(__clang__)
#define LUBROUGH_TRANSPOSE 1
  typedef double v4d_t __attribute__((vector_size(32)));
  typedef long long v4i_t __attribute__((vector_size(32)));

  // (vectors by reference only: by value they would change the ABI where AVX is not enabled)
  LUBROUGH_INLINE void load4(v4d_t &v, const double *p)
  {
    std::memcpy(&v, p, sizeof(v));
  }

  LUBROUGH_INLINE void store4(double *p, const v4d_t &v)
  {
    std::memcpy(p, &v, sizeof(v));
  }

  LUBROUGH_INLINE void transpose4(v4d_t &a, v4d_t &b, v4d_t &c, v4d_t &d)
  {
    const v4d_t t0 = __builtin_shuffle(a, b, v4i_t{0, 4, 2, 6});
    const v4d_t t1 = __builtin_shuffle(a, b, v4i_t{1, 5, 3, 7});
    const v4d_t t2 = __builtin_shuffle(c, d, v4i_t{0, 4, 2, 6});
    const v4d_t t3 = __builtin_shuffle(c, d, v4i_t{1, 5, 3, 7});
    a = __builtin_shuffle(t0, t2, v4i_t{0, 1, 4, 5});
    b = __builtin_shuffle(t1, t3, v4i_t{0, 1, 4, 5});
    c = __builtin_shuffle(t0, t2, v4i_t{2, 3, 6, 7});
    d = __builtin_shuffle(t1, t3, v4i_t{2, 3, 6, 7});
  }
#else
#define LUBROUGH_TRANSPOSE 0
#endif

  /* the history of lanes [k0, k1) from their rows hp[k] into the batch's columns (TO_ROWS false),
   or from the columns into the rows (TO_ROWS true) */

  template <int EFF, bool TO_ROWS>
  LUBROUGH_INLINE void move_history(LubRough::PairBatch &b, double *const *hp, int k0, int k1)
  {
    constexpr int nh = LubRough::HistoryLayout::of(EFF).nlaw;
    constexpr std::array<HistColumn, 9> col = history_columns<EFF>();
    // one double of lane k, field f
    auto one = [&](int k, int f) LUBROUGH_LAMBDA_INLINE {
      double &row = hp[k][f], &column = (b.*col[f])[k];
      if (TO_ROWS)
        row = column;
      else
        column = row;
    };
    int k = k0;
#if LUBROUGH_TRANSPOSE
    for (; k + 4 <= k1; k += 4) {
      for (int f = 0; f + 4 <= nh; f += 4) {
        double *rows[4] = {hp[k] + f, hp[k + 1] + f, hp[k + 2] + f, hp[k + 3] + f};
        double *columns[4] = {&(b.*col[f])[k], &(b.*col[f + 1])[k], &(b.*col[f + 2])[k],
                              &(b.*col[f + 3])[k]};
        double *const *from = TO_ROWS ? columns : rows;
        double *const *to = TO_ROWS ? rows : columns;
        v4d_t r0, r1, r2, r3;
        load4(r0, from[0]);
        load4(r1, from[1]);
        load4(r2, from[2]);
        load4(r3, from[3]);
        transpose4(r0, r1, r2, r3);
        store4(to[0], r0);
        store4(to[1], r1);
        store4(to[2], r2);
        store4(to[3], r3);
      }
      for (int f = nh - nh % 4; f < nh; f++)
        for (int q = 0; q < 4; q++) one(k + q, f);
    }
#endif
    for (; k < k1; k++)
      for (int f = 0; f < nh; f++) one(k, f);
  }

}    // namespace LubroughKernel

using LubroughKernel::move_history;

/* ----------------------------------------------------------------------
   the batch kernel: the force loop of PairLubrough::eval() on steps that
   advance the history, the law evaluated in batches (LubRough::BatchLaw).
   gather() puts the pairs in range of one atom into the batch's lanes; a
   full batch is evaluated by flush() (several pairs per instruction, its
   slow lanes by the scalar law), and its forces, torques, history, split
   virial and counters are scattered in neighbor order (scatter_*()), so
   that every sum is accumulated in the order of eval(). Every member is
   inlined into run(), so that PairLubrough::eval_batch_wide() compiles the
   whole loop for its target.
------------------------------------------------------------------------- */

template <int EFF> class PairLubroughBatch {
  using Law = LubRough::PairLaw<EFF>;
  using Batch = LubRough::BatchLaw<EFF>;
  using TypeCoeff = LubRough::TypeCoeff;
  static constexpr int B = LubRough::BATCH;
  static constexpr bool lubn = Law::lubn;
  static constexpr bool tangential = Law::tangential;
  static constexpr bool rot = Law::rot;
  // the history layout of these effects (the pair's hlayout), known to the compiler
  static constexpr LubRough::HistoryLayout hl = LubRough::HistoryLayout::of(EFF);
  static constexpr int nhist = hl.size;
  // (batches need normal lubrication, BatchLaw::available: a tracked pair stays in the loop)
  static_assert(lubn, "the batch kernel evaluates laws with normal lubrication only");

 public:
  LUBROUGH_INLINE explicit PairLubroughBatch(PairLubrough &p) :
      pair(p), x(p.atom->x), v(p.atom->v), f(p.atom->f), omega(p.atom->omega),
      torque(p.atom->torque), radius(p.atom->radius), type(p.atom->type), nlocal(p.atom->nlocal),
      ntp(p.atom->ntypes + 1), newton_pair(p.force->newton_pair), step{p.update->dt, 1}, s(p.law),
      list(p.list), firsttouch(p.fix_history->firstflag), firsthistory(p.fix_history->firstvalue),
      b(*p.batch),
      // one type: every pair has the coefficients of type pair (1,1), derived per batch in
      // vector lanes by flush() (the same expressions as per pair) instead of looked up per pair
      uniform(p.atom->ntypes == 1), cu(p.coeffs.flat()[ntp + 1]),
      // (evflag is a member: read once, not after every store of the loops below)
      tally(p.split_now || p.evflag),
      // the neighbors to test: the sub-list's (those that can be in range), or all of the list's
      sub(p.sublist.current(p.list, p.neighbor->lastcall, p.atom))
  {
  }

  /* the loop over the list's atoms; the tallies go to the pair at the end */
  LUBROUGH_INLINE void run()
  {
    PairLubrough::Tallies tl = pair.new_tallies();
    nruns = 0;
    b.n = 0;
    for (int ii = 0; ii < list->inum; ii++) gather(ii, tl);
    if (b.n) flush(tl);
    pair.accumulate(tl.w, tl.cnt, tl.umin, 1);
  }

 private:
  PairLubrough &pair;
  double **const x, **const v, **const f, **const omega, **const torque;
  double *const radius;
  int *const type;
  const int nlocal, ntp, newton_pair;
  const LubRough::LawStep step;
  const LubRough::LawSettings &s;
  NeighList *const list;
  int **const firsttouch;
  double **const firsthistory;
  LubRough::PairBatch &b;
  const bool uniform;
  const TypeCoeff &cu;
  const bool tally;
  const bool sub;
  // per lane: j, j's index in i's neighbor list, its touch flag, the history; per run of lanes of
  // one i: i and its first lane
  int bj[B], bjj[B], btc[B];
  double *bh[B];
  int run_i[B + 1], run_start[B + 1];
  int nruns;

  /* the neighbors of the ii-th atom into the batch, which is evaluated whenever it is full */
  LUBROUGH_INLINE void gather(int ii, PairLubrough::Tallies &tl)
  {
    const int i = list->ilist[ii];
    const double xi = x[i][0], yi = x[i][1], zi = x[i][2];
    const double ri = radius[i];
    const TypeCoeff *ci = &pair.coeffs.flat()[type[i] * ntp];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];
    // i's velocities once (the batch's stores could alias them for the compiler)
    const double vi[3] = {v[i][0], v[i][1], v[i][2]};
    double wi[3] = {0.0, 0.0, 0.0};
    if (tangential || rot)
      for (int a = 0; a < 3; a++) wi[a] = omega[i][a];
    // the neighbors to test (atom index, index in the neighbor list), in neighbor order
    const int *nj, *njj;
    const double *nlim = nullptr;
    int nn;
    if (sub) {
      nj = pair.sublist.atoms(ii);
      njj = pair.sublist.slots(ii);
      nlim = pair.sublist.limits(ii);
      nn = pair.sublist.count(ii);
    } else {
      const int *jlist = list->firstneigh[i];
      nn = list->numneigh[i];
      if (nn > pair.ncand_max) {
        pair.ncand_max = nn;
        pair.memory->grow(pair.cand_j, pair.ncand_max, "pair:cand_j");
        pair.memory->grow(pair.cand_jj, pair.ncand_max, "pair:cand_jj");
      }
      for (int jj = 0; jj < nn; jj++) {
        pair.cand_j[jj] = jlist[jj] & NEIGHMASK;
        pair.cand_jj[jj] = jj;
      }
      nj = pair.cand_j;
      njj = pair.cand_jj;
    }

    // the neighbors in runs that fill the batch: the batch is evaluated full (no lanes that
    // are computed for nothing, no scalar remainder of the vector loops) except the last
    for (int c = 0; c < nn;) {
      const int n0 = b.n;
      // at most the room left, so that every lane written is in the batch
      const int cend = c + std::min(nn - c, B - n0);
      int n;
      if (sub)
        n = candidates<true, true>(c, cend, n0, nj, njj, nlim, xi, yi, zi, ri, ci, touch);
      else if (uniform)
        n = candidates<true, false>(c, cend, n0, nj, njj, nlim, xi, yi, zi, ri, ci, touch);
      else
        n = candidates<false, false>(c, cend, n0, nj, njj, nlim, xi, yi, zi, ri, ci, touch);
      c = cend;
      const int w = in_range(n0, n, ri, ci, touch, allhistory, vi, wi);
      // a run of lanes of i (continued, or a new one)
      if (w > n0 && (nruns == 0 || run_i[nruns - 1] != i)) {
        run_i[nruns] = i;
        run_start[nruns] = n0;
        nruns++;
      }
      b.n = w;
      if (b.n == B) flush(tl);
    }
  }

  /* the neighbors [c, cend) of i into the lanes from n0 on: the rejection of eval() without
     branches. The neighbors within the skin fail it, a large share in a dense packing, so as a
     branch its outcome is unpredictable; a lane that fails is overwritten by the next neighbor.
     With the sub-list (FROM_SUB) the r^2 limit of each pair is its, the same expression
     evaluated at the build with the same radii and types. Returns the lanes filled */
  template <bool ONE_TYPE, bool FROM_SUB>
  LUBROUGH_INLINE int candidates(int c, int cend, int n0, const int *nj, const int *njj,
                                 const double *nlim, double xi, double yi, double zi, double ri,
                                 const TypeCoeff *ci, const int *touch)
  {
    int n = n0;
    for (; c < cend; c++) {
      const int j = nj[c], jj = njj[c];
      const double l[3] = {xi - x[j][0], yi - x[j][1], zi - x[j][2]};
      const double rj = radius[j];
      const double rsq = l[0] * l[0] + l[1] * l[1] + l[2] * l[2];
      double lim;
      if (FROM_SUB) {
        lim = nlim[c];
      } else {
        const double radsum = ri + rj;
        const double cutsq = ONE_TYPE ? cu.cutsq : ci[type[j]].cutsq;
        lim = cutsq * radsum * radsum;
      }
      // (a tracked pair passes: nothing to forget here)
      const int t = touch[jj];
      const bool pass = !(rsq >= lim) | (t != 0);
      b.dx[n] = l[0];
      b.dy[n] = l[1];
      b.dz[n] = l[2];
      b.r[n] = rsq;
      b.rj[n] = rj;
      bj[n] = j;
      bjj[n] = jj;
      btc[n] = t;
      n += pass;
    }
    return n;
  }

  /* the lanes [n0, n): their distances and gaps in vector lanes (sqrt is correctly rounded: the
     same r as one at a time) and in_range()'s first test (slow 1 where it fails, else 2 for a
     pair without history yet, left to the scalar law, 0 for the others); then the pairs in range
     (those that fail the first test are few: in_range() decides) are packed with their
     velocities, history and coefficients. Returns the end of the packed lanes */
  LUBROUGH_INLINE int in_range(int n0, int n, double ri, const TypeCoeff *ci, int *touch,
                               double *allhistory, const double *vi, const double *wi)
  {
    for (int k = n0; k < n; k++) {
      const double r = std::sqrt(b.r[k]);
      const double radsum = ri + b.rj[k];
      const double un = r - radsum;
      b.r[k] = r;
      b.un[k] = un;
      b.slow[k] = (un < Law::range(s, ri, b.rj[k], 0.0) && r != 0.0) ? (btc[k] ? 0.0 : 2.0) : 1.0;
    }
    int w = n0;
    for (int k = n0; k < n; k++) {
      const int j = bj[k], jj = bjj[k];
      double *hp = &allhistory[nhist * jj];
      if (LUBROUGH_UNLIKELY(b.slow[k] == 1.0)) {
        if (!Law::in_range(b.r[k], b.un[k], Law::range(s, ri, b.rj[k], 0.0), touch[jj], hp, hl)) {
          LubroughKernel::drop_pair(touch[jj], hp, nhist);
          continue;
        }
        b.slow[k] = touch[jj] ? 0.0 : 2.0;
      }
      if (w != k) {
        b.dx[w] = b.dx[k];
        b.dy[w] = b.dy[k];
        b.dz[w] = b.dz[k];
        b.r[w] = b.r[k];
        b.un[w] = b.un[k];
        b.rj[w] = b.rj[k];
        b.slow[w] = b.slow[k];
        bj[w] = j;
        bjj[w] = jj;
      }
      // what i's lanes share
      b.ri[w] = ri;
      if (tangential || rot) {
        b.wix[w] = wi[0];
        b.wiy[w] = wi[1];
        b.wiz[w] = wi[2];
      }
      const double *vj = v[j];
      b.vx[w] = vi[0] - vj[0];
      b.vy[w] = vi[1] - vj[1];
      b.vz[w] = vi[2] - vj[2];
      if (tangential || rot) {
        const double *wj = omega[j];
        b.wjx[w] = wj[0];
        b.wjy[w] = wj[1];
        b.wjz[w] = wj[2];
      }
      if (!uniform) {
        const TypeCoeff &c = ci[type[j]];
        const double rj = b.rj[w];
        b.hc[w] = LubroughKernel::coeff_hc(c, ri, rj);
        const double kn = LubroughKernel::coeff_kn(c, ri, rj);
        b.kn[w] = kn;
        b.kt[w] = (tangential || rot) ? LubroughKernel::coeff_kt(c, kn) : 0.0;
        b.mu[w] = (EFF & LubRough::FRICTION) ? c.mu : 0.0;
      }
      // (the lanes' history is read when the batch is evaluated)
      bh[w] = hp;
      // j's force and torque rows are written when the batch is scattered, up to a batch later:
      // asked for now, they are in cache by then (nothing else in the loop reads them)
      LubroughKernel::lubrough_prefetch_write(f[j]);
      if (tangential || rot) LubroughKernel::lubrough_prefetch_write(torque[j]);
      w++;
    }
    return w;
  }

  /* evaluate the batch and scatter it */
  LUBROUGH_INLINE void flush(PairLubrough::Tallies &tl)
  {
    const int n = b.n;
    if (uniform) {
      for (int k = 0; k < n; k++) b.hc[k] = LubroughKernel::coeff_hc(cu, b.ri[k], b.rj[k]);
      for (int k = 0; k < n; k++) b.kn[k] = LubroughKernel::coeff_kn(cu, b.ri[k], b.rj[k]);
      for (int k = 0; k < n; k++)
        b.kt[k] = (tangential || rot) ? LubroughKernel::coeff_kt(cu, b.kn[k]) : 0.0;
      for (int k = 0; k < n; k++) b.mu[k] = (EFF & LubRough::FRICTION) ? cu.mu : 0.0;
    }
    // the lanes' history. A pair without one yet (slow) has zeros or the finite values of an
    // earlier pair there: the scalar law evaluates its lane, the batch's values only have to be
    // finite, its gap that of the pair at rest
    move_history<EFF, false>(b, bh, 0, n);
#pragma omp simd
    for (int k = 0; k < n; k++)
      b.hu[k] = (b.slow[k] != 0.0) ? ((b.un[k] > 0.0) ? b.un[k] : b.hc[k]) : b.hu[k];
    Batch::evaluate(s, step.dt, b);
    double nslow = 0.0;
#pragma omp simd reduction(+ : nslow)
    for (int k = 0; k < n; k++) nslow += b.slow[k];
    // the counters the lanes update, in registers (tl escapes into tally_pair)
    double umin = tl.umin, ncollapsed = 0.0;
    run_start[nruns] = n;
    if (nslow == 0.0 && !tally)
      scatter_batch(umin, ncollapsed);
    else
      scatter_lanes(tl, umin, ncollapsed);
    // (a sum of halves and ones: exact in any order)
    tl.cnt[4] += ncollapsed;
    tl.umin = umin;
    b.n = 0;
    nruns = 0;
  }

  /* i's force and torque sums are kept in registers over its run of lanes and stored at its
     end: no other store reaches them in the run (j != i), so the same sums in the same order */
  LUBROUGH_INLINE void load_i(int i, double *fs, double *ts)
  {
    for (int a = 0; a < 3; a++) fs[a] = f[i][a];
    if (tangential || rot)
      for (int a = 0; a < 3; a++) ts[a] = torque[i][a];
  }
  LUBROUGH_INLINE void store_i(int i, const double *fs, const double *ts)
  {
    for (int a = 0; a < 3; a++) f[i][a] = fs[a];
    if (tangential || rot)
      for (int a = 0; a < 3; a++) torque[i][a] = ts[a];
  }

  /* a lane of the batch: its history (WITH_HISTORY) and forces straight from the arrays */
  template <bool WITH_HISTORY>
  LUBROUGH_INLINE void scatter_lane(int k, int j, bool jown, double *fs, double *ts)
  {
    if (WITH_HISTORY) move_history<EFF, true>(b, bh, k, k + 1);
    const LubRough::Vec3 fi{b.fx[k], b.fy[k], b.fz[k]};
    if (tangential || rot)
      LubroughKernel::add_pair_forces<true>(fs, ts, f, torque, j, jown, fi,
                                            {b.tix[k], b.tiy[k], b.tiz[k]},
                                            {b.tjx[k], b.tjy[k], b.tjz[k]});
    else
      LubroughKernel::add_pair_forces<false>(fs, ts, f, torque, j, jown, fi, fi, fi);
  }

  /* every lane from the batch and nothing tallied: the counters in vector lanes (the smallest
     ratio and a sum of halves and ones: the same values in any order), the history of all
     lanes at once */
  LUBROUGH_INLINE void scatter_batch(double &umin, double &ncollapsed)
  {
    const int n = b.n;
    // (track_gap() over the lanes: their ratios are finite, h_c > 0)
    double gmin = (umin == 0.0) ? DBL_MAX : umin;
#pragma omp simd reduction(min : gmin) reduction(+ : ncollapsed)
    for (int k = 0; k < n; k++) {
      gmin = std::min(gmin, b.gr[k]);
      ncollapsed += b.collapsed[k] * ((newton_pair || bj[k] < nlocal) ? 1.0 : 0.5);
    }
    if (gmin < DBL_MAX) umin = gmin;
    move_history<EFF, true>(b, bh, 0, n);
    double fs[3], ts[3] = {0.0, 0.0, 0.0};
    for (int r = 0; r < nruns; r++) {
      const int i = run_i[r];
      load_i(i, fs, ts);
      for (int k = run_start[r]; k < run_start[r + 1]; k++) {
        const int j = bj[k];
        scatter_lane<false>(k, j, newton_pair || j < nlocal, fs, ts);
      }
      store_i(i, fs, ts);
    }
  }

  /* lane by lane: the slow lanes by the scalar law, the tallies of every lane */
  LUBROUGH_INLINE void scatter_lanes(PairLubrough::Tallies &tl, double &umin, double &ncollapsed)
  {
    double fs[3], ts[3] = {0.0, 0.0, 0.0};
    for (int r = 0; r < nruns; r++) {
      const int i = run_i[r];
      load_i(i, fs, ts);
      for (int k = run_start[r]; k < run_start[r + 1]; k++) {
        const int j = bj[k];
        const bool jown = newton_pair || j < nlocal;
        LubRough::PairForces o;
        if (b.slow[k] != 0.0) {
          // a pair without history, or a gap step the batch does not take: the scalar law
          LubRough::PairInput in;
          in.del = {b.dx[k], b.dy[k], b.dz[k]};
          in.v = {b.vx[k], b.vy[k], b.vz[k]};
          if (tangential || rot) {
            in.wi = {b.wix[k], b.wiy[k], b.wiz[k]};
            in.wj = {b.wjx[k], b.wjy[k], b.wjz[k]};
          }
          in.r = b.r[k];
          in.un = b.un[k];
          in.ri = b.ri[k];
          in.rj = b.rj[k];
          in.kn = b.kn[k];
          in.kt = b.kt[k];
          in.mu = b.mu[k];
          in.hc = b.hc[k];
          int &t = firsttouch[i][bjj[k]];
          int tt = t;
          Law::evaluate(s, hl, step, in, bh[k], tt, o);
          t = tt;
          LubroughKernel::add_pair_forces<tangential || rot>(fs, ts, f, torque, j, jown, o.fi, o.ti,
                                                             o.tj);
        } else {
          scatter_lane<true>(k, j, jown, fs, ts);
          if (!tally) {
            // count_pair() of a lane (one solve, never floored)
            if (b.collapsed[k] != 0.0) ncollapsed += jown ? 1.0 : 0.5;
            LubroughKernel::track_gap(umin, b.u[k], b.hc[k]);
            continue;
          }
          o.fi = {b.fx[k], b.fy[k], b.fz[k]};
          o.n = {b.nx[k], b.ny[k], b.nz[k]};
          o.u = b.u[k];
          o.fn_lub = b.fnl[k];
          o.fn_con = b.fnc[k];
          o.stats = {1, 0, 0};
          o.incontact = b.incontact[k] != 0.0;
          o.collapsed = b.collapsed[k] != 0.0;
          if (tangential) {
            o.ft = {b.hfx[k], b.hfy[k], b.hfz[k]};
            o.ftc = {b.fcx[k], b.fcy[k], b.fcz[k]};
          }
        }
        const double l[3] = {b.dx[k], b.dy[k], b.dz[k]};
        tl.umin = umin;
        pair.template tally_pair<EFF>(tl, o, l, i, j, jown, b.hc[k]);
        umin = tl.umin;
      }
      store_i(i, fs, ts);
    }
  }
};

}    // namespace LAMMPS_NS

#endif
