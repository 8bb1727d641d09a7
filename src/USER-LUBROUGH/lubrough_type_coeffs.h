/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   Contributing authors: the LubRough developers
   The per type pair coefficients of pair_style lubrough, free of LAMMPS
   bookkeeping: what a pair_coeff command gives (one keyword at a time),
   the mixing of two types, and the flat table the force loops read.
------------------------------------------------------------------------- */

#ifndef LUBROUGH_TYPE_COEFFS_H
#define LUBROUGH_TYPE_COEFFS_H

#include <string>
#include <vector>

namespace LubRough {

/* what pair_coeff I J gives: k_n or Young's modulus E, k_t or k_t/k_n, mu, eps */

struct CoeffInput {
  double kn = -1.0, kt = 0.5, mu = 0.5, eps = 1.0e-3;
  int kn_mode = -1;    // 0 kn, 1 Young's modulus; -1 not given yet
  int kt_mode = 1;     // 0 kt, 1 kt/kn
  int kt_given = 0;

  // why a keyword was refused (set())
  enum SetError {
    SET_OK = 0,
    SET_KN_TWICE,        // kn or E given twice
    SET_KT_TWICE,        // kt or ktratio given twice
    SET_NOT_POSITIVE,    // kn, E, kt, ktratio or eps <= 0
    SET_MU_NEGATIVE,     // mu < 0
    SET_UNKNOWN          // not a keyword of pair_coeff lubrough
  };

  /* one keyword and its value */
  SetError set(const std::string &kw, double val)
  {
    if (kw == "kn" || kw == "E") {
      if (kn_mode >= 0) return SET_KN_TWICE;
      if (val <= 0.0) return SET_NOT_POSITIVE;
      kn = val;
      kn_mode = (kw == "E") ? 1 : 0;
    } else if (kw == "kt" || kw == "ktratio") {
      if (kt_given) return SET_KT_TWICE;
      kt_given = 1;
      if (val <= 0.0) return SET_NOT_POSITIVE;
      kt = val;
      kt_mode = (kw == "ktratio") ? 1 : 0;
    } else if (kw == "mu") {
      if (val < 0.0) return SET_MU_NEGATIVE;
      mu = val;
    } else if (kw == "eps") {
      if (val <= 0.0) return SET_NOT_POSITIVE;
      eps = val;
    } else
      return SET_UNKNOWN;
    return SET_OK;
  }
};

/* the coefficients of an ordered type pair as the force loops read them; "i"/"j" fields hold
   the value of the first/second type's atom */

struct TypeCoeff {
  double kn_i, kn_j;      // k_n, or Young's moduli per atom (kn_e)
  double kt;              // k_t, or k_t/k_n (kt_ratio)
  double mu;              // friction coefficient
  double eps_i, eps_j;    // roughness per surface: h_c = eps_i r_i + eps_j r_j
  double cutsq;           // squared neighbor range in units of the radius sum
  int kn_e, kt_ratio;
};

/* the table of all type pairs: the inputs of pair_coeff (upper triangle, I <= J) and the
   derived coefficients of both orders, flat [itype * (ntypes+1) + jtype] */

class TypeCoeffs {
 public:
  // why two types cannot be mixed (mix())
  enum MixError { MIX_OK = 0, MIX_KN_MODES, MIX_KT_MODES };

  void resize(int ntypes)
  {
    ntp = ntypes + 1;
    in.assign(ntp * ntp, CoeffInput());
    table.assign(ntp * ntp, TypeCoeff());
    cutsq_flat.assign(ntp * ntp, 0.0);
  }

  CoeffInput &input(int i, int j) { return in[i * ntp + j]; }
  const CoeffInput &input(int i, int j) const { return in[i * ntp + j]; }

  /* the coefficients of type pair (i, j) from its own pair_coeff (given) or mixed from those of
     (i, i) and (j, j); both orders are written, cutsq (the squared range in units of the radius
     sum) left for set_range() */
  MixError derive(int i, int j, bool given)
  {
    TypeCoeff c;
    if (given) {
      const CoeffInput &g = input(i, j);
      c.kn_e = g.kn_mode;
      c.kn_i = c.kn_j = g.kn;
      c.kt_ratio = g.kt_mode;
      c.kt = g.kt;
      c.mu = g.mu;
      c.eps_i = c.eps_j = g.eps;
    } else {
      const CoeffInput &a = input(i, i), &b = input(j, j);
      if (a.kn_mode != b.kn_mode) return MIX_KN_MODES;
      if (a.kt_mode != b.kt_mode) return MIX_KT_MODES;
      c.kn_e = a.kn_mode;
      if (c.kn_e) {
        // Young's moduli enter per atom: k_n = 2 E_i R_i E_j R_j / (E_i R_i + E_j R_j)
        c.kn_i = a.kn;
        c.kn_j = b.kn;
      } else {
        // series springs: harmonic mean
        c.kn_i = c.kn_j = 2.0 * a.kn * b.kn / (a.kn + b.kn);
      }
      c.kt_ratio = a.kt_mode;
      if (c.kt_ratio)
        c.kt = 0.5 * (a.kt + b.kt);
      else
        c.kt = 2.0 * a.kt * b.kt / (a.kt + b.kt);
      c.mu = (a.mu < b.mu) ? a.mu : b.mu;    // the weaker surface decides
      // roughness is a property of each surface: h_c = eps_i r_i + eps_j r_j
      c.eps_i = a.eps;
      c.eps_j = b.eps;
    }
    c.cutsq = 0.0;
    at(i, j) = c;
    TypeCoeff &r = at(j, i);
    r = c;
    r.kn_i = c.kn_j;
    r.kn_j = c.kn_i;
    r.eps_i = c.eps_j;
    r.eps_j = c.eps_i;
    return MIX_OK;
  }

  /* the largest roughness of the two surfaces of type pair (i, j) */
  double eps_max(int i, int j) const
  {
    const TypeCoeff &c = at(i, j);
    return (c.eps_i > c.eps_j) ? c.eps_i : c.eps_j;
  }

  /* the range of type pair (i, j), both orders, as factor x the radius sum */
  void set_range(int i, int j, double factor)
  {
    const double sq = factor * factor;
    at(i, j).cutsq = at(j, i).cutsq = sq;
    cutsq_flat[i * ntp + j] = cutsq_flat[j * ntp + i] = sq;
  }

  const TypeCoeff &at(int i, int j) const { return table[i * ntp + j]; }
  TypeCoeff &at(int i, int j) { return table[i * ntp + j]; }
  // the flat tables the force loops and the batch kernel's sub-list read
  const TypeCoeff *flat() const { return table.data(); }
  const double *cutsq() const { return cutsq_flat.data(); }

 private:
  int ntp = 0;
  std::vector<CoeffInput> in;
  std::vector<TypeCoeff> table;
  std::vector<double> cutsq_flat;
};

}    // namespace LubRough

#endif
