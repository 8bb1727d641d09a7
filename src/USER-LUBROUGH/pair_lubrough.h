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

#include "lubrough_batch_law.h"
#include "lubrough_type_coeffs.h"
#include "pair_lubrough_sublist.h"

#include <vector>

namespace LAMMPS_NS {

class PairLubrough : public Pair {
 public:
  // effect bits (lubrough_pair_law.h): the compiled kernel is selected from the active set
  enum {
    LUBN = LubRough::LUBN,
    CONTACT = LubRough::CONTACT,
    FRICTION = LubRough::FRICTION,
    LUBT = LubRough::LUBT,
    ROLL = LubRough::ROLL,
    TWIST = LubRough::TWIST,
    NEFFECTS = LubRough::NEFFECTS
  };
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

  // split of the pair virial sum(l (x) f), full 3x3 row-major, per part; rank-local, weighted
  // so that the sum over ranks is the global value (newton on or off). Tallied only on steps
  // where energy or virial is tallied (LAMMPS' eflag/vflag: thermo, compute pair, compute
  // lubrough/stress and every compute with pressflag schedule them); split_step is the last
  // step it was tallied
  double wsplit[NPART][9];
  bigint split_step;

  // per-atom split on request: a consumer sets peratom_split = 1 (in its init()); on the steps
  // the split is tallied, vsplit[i][9*part + 3*a + b] holds half of l_a f_b of every pair of
  // owned atom i (ghost parts reverse-communicated); vsplit_step is the step it was last filled
  int peratom_split;
  double **vsplit;
  bigint vsplit_step;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;

  // the stable time step from the springs engaged at the last force computation (per-sphere
  // sums of the step stiffnesses of its pairs, LubRough::step_stiffness) at time step dt;
  // 0 if no sphere has an engaged pair. kmax/mass: the stiffness sum and mass of the sphere
  // that sets it. Collective.
  double engaged_timestep(double dt, double &kmax, double &mass);
  // 1 while a fix lubrough/timestep with reset yes is defined: it sets the step right after the
  // setup force computation, so report_timestep() does not warn about the step it replaces (set
  // by the fix's init(), cleared by init_style(), which LAMMPS calls first)
  int timestep_reset;
  double bound_timestep(double &kmax, double &mmin);
  void report_timestep();
  // after every build of the neighbor list (FixNeighHistoryLubrough::post_neighbor(), the history
  // moved to the new list): the batch kernel's sub-list of the neighbors within range + skin
  void neighbors_built();

  template <int EFF> void eval(int history_update);
  // the batched force loop (PairLubroughBatch, pair_lubrough_batch.h): the default build's
  // instance and the wide one (AVX-512, chosen at run time where the processor has it: use_wide)
  template <int EFF> friend class PairLubroughBatch;
  template <int EFF> void eval_batch();
  template <int EFF> void eval_batch_wide();
  int use_wide;
  // whether the wide instances are compiled (in the kernels' file) and this processor runs them
  static bool wide_kernels();
  // the rank-local tallies of a force loop: split virial, counters, smallest u/h_c
  struct Tallies {
    double w[NPART][9];
    double **vs;    // per-atom split, or nullptr
    double cnt[NCOUNT];
    double umin;
    int split;
  };
  Tallies new_tallies() const;
  template <int EFF>
  void tally_pair(Tallies &, const LubRough::PairForces &, const double *, int, int, bool, double);
  void eval_plain(int history_update);
  void accumulate(const double (*)[9], const double *, double, int);
  using KernelFn = void (PairLubrough::*)(int);

  // the coefficients of an ordered type pair as the force loops read them (lubrough_type_coeffs.h)
  using TypeCoeff = LubRough::TypeCoeff;

 protected:
  LubRough::LawSettings law;          // the settings of pair_style the law reads
  LubRough::HistoryLayout hlayout;    // the per-pair history of the active effects
  // kernel batch (default), generic (one pair at a time), plain (the hand-written normal +
  // contact loop, a benchmark reference)
  enum KernelMode { KERNEL_BATCH, KERNEL_GENERIC, KERNEL_PLAIN };
  int kernel_mode;
  LubRough::PairBatch *batch;    // the pairs of the batch being gathered
  int split_now;                 // 1: this step tallies the virial split

  // the force of a setup is the force of the last step (a continued run is the same run): on a
  // step that a setup may follow (the last of a run, one that writes a restart file) every pair
  // stores its separation l in its history (store_geo; the generic kernel, bitwise the batch's),
  // and a setup at that step (use_geo) evaluates each tracked pair at it. The separations of
  // the setup differ from it only for pairs across a sheared boundary: fix deform moves the box
  // after the forces, so a step's images lag the box by one step. geo_box: the box (xprd, yprd,
  // zprd, xy, xz, yz) at geo_step; a stored separation is used where it differs from the
  // current one by at most twice the box's change since then (geo_tol; atoms moved between the
  // runs are evaluated where they are)
  void prepare_geometry(int history_update);
  int store_geo, use_geo;
  bigint geo_step;
  double geo_box[6];
  double geo_tol2;
  // eval_batch() without a current sub-list: the neighbors of one atom and their indices
  int *cand_j, *cand_jj;
  int ncand_max;

  // the sub-list of the batch kernel (neighbors_built())
  PairLubroughSubList sublist;
  // the range test of the active effects (the stable-step estimate's)
  bool pair_interacts(const LubRough::PairInput &, int touch, const double *hist) const;

  // per type pair: the pair_coeff inputs and the derived table of both orders (init_one())
  LubRough::TypeCoeffs coeffs;

  double *onerad, *maxrad;    // per-type largest radius
  class FixNeighHistory *fix_history;
  class FixDummy *fix_dummy;
  std::string history_id;

  // diagnostics of the last compute() (rank-local; summed over ranks by compute pair)
  double umin_ratio;                   // smallest u/h_c seen during the run (rank-local)
  double ncollapse_run, nfloor_run;    // pair-steps, summed with the virial weights
  int dt_warned, dt_check;
  int nmax_split;
  double *kstiff;    // per-atom stiffness sums of engaged_timestep()
  int nmax_kstiff;
  int comm_mode;    // what the reverse communication carries: 0 vsplit, 1 kstiff

  void allocate();
  void set_history_layout();
  void fill_coeffs(LubRough::PairInput &, int, int) const;
  void check_box_width();
  // at the setup of a run with normal lubrication, until it has warned once for the current
  // settings: the pairs whose surfaces overlap by more than the asperity height (u_n < -h_c),
  // their number and the deepest overlap over the pair's mean radius, in a warning (collective)
  void check_overlaps();
  int overlap_warned;
};

}    // namespace LAMMPS_NS

#endif
#endif
