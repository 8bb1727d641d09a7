/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   This software is distributed under the GNU General Public License.
   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(lubrough,PairLubrough);
// clang-format on
#else

#ifndef LMP_PAIR_LUBROUGH_H
#define LMP_PAIR_LUBROUGH_H

#include "pair.h"

namespace LAMMPS_NS {

class PairLubrough : public Pair {
 public:
  // effect bits: the compiled kernel is selected from the active set
  enum { LUBN = 1, CONTACT = 2, FRICTION = 4, LUBT = 8, ROLL = 16, TWIST = 32, NEFFECTS = 6 };
  // layout of pvector (what compute pair lubrough returns)
  enum { NPART = 4, NSTRESS = 36, NCOUNT = 6 };
  enum { CONTACT_NORMAL = 0, CONTACT_TANGENTIAL = 1, LUB_NORMAL = 2, LUB_TANGENTIAL = 3 };

  PairLubrough(class LAMMPS *);
  ~PairLubrough() override;

  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_data(FILE *) override;
  void write_data_all(FILE *) override;
  double single(int, int, int, int, double, double, double, double &) override;
  void transfer_history(double *, double *, int, int) override;
  void finish() override;
  void *extract(const char *, int &) override;
  double memory_usage() override;

  // per-step split of the pair virial sum(l (x) f), full 3x3 row-major, per part; rank-local,
  // weighted so that the sum over ranks is the global value (newton on or off)
  double wsplit[NPART][9];

  // per-atom split on request: a consumer sets peratom_split = 1 (in its init()); from the next
  // force computation on, vsplit[i][9*part + 3*a + b] holds half of l_a f_b of every pair of owned
  // atom i (ghost parts reverse-communicated); vsplit_step is the step it was last filled
  int peratom_split;
  double **vsplit;
  bigint vsplit_step;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  template <int EFF> void eval(int history_update);
  void eval_plain(int history_update);
  void accumulate(const double (*)[9], const double *, double, int);
  using KernelFn = void (PairLubrough::*)(int);

 protected:
  double eta;           // fluid viscosity
  double cut_lub;       // lubrication range in units of the mean radius
  double theta;         // theta of the gap integrator
  double keps_ratio;    // asperity stiffness / k_n
  double kroll;         // rotational spring of the roll/twist elements: kroll k_t a^2
  int effects;          // active effect bits
  int size_history;     // doubles of history per pair
  int exact_radius;     // 1: exact two-sphere prefactors, 0: mean radius (reference model)
  int plain_kernel;     // 1: the hand-written normal + contact kernel (benchmark reference)

  // history layout (offsets into a pair's values, -1 if absent)
  int h_u, h_q, h_ft, h_mr, h_tw;
  int history_layout;    // the effect bits that decide the history layout

  // per type pair input (as given by pair_coeff; 0 if mixed)
  double **kn_in, **kt_in, **mu_in, **eps_in;
  int **kn_mode, **kt_mode;    // kn_mode: 0 kn, 1 Young's modulus; kt_mode: 0 kt, 1 kt/kn
  // per type pair, derived in init_one(); "side" arrays hold the value of the first type's atom
  double **kn_side, **kt_val, **mu_val, **eps_side, **cutsq_pair;
  int **kn_e, **kt_ratio;

  double *onerad, *maxrad;    // per-type largest radius
  class FixNeighHistory *fix_history;
  class FixDummy *fix_dummy;
  std::string history_id;

  // diagnostics of the last compute() (rank-local; summed over ranks by compute pair)
  double umin_ratio;                   // smallest u/h_c seen during the run (rank-local)
  double ncollapse_run, nfloor_run;    // pair-steps, summed with the virial weights
  int dt_warned, dt_check;
  int nmax_split;

  void allocate();
  void set_history_layout();
  template <class In> void fill_coeffs(In &, int, int) const;
  double pair_kn(int, int, double, double) const;
  double pair_hc(int, int, double, double) const;
  double stable_timestep(double &kmax, double &mmin);
  void check_box_width();
};

}    // namespace LAMMPS_NS

#endif
#endif
