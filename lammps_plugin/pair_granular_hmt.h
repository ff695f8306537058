/* -*- c++ -*- ----------------------------------------------------------
   pair granular/hmt: Hertz-Mindlin contacts with Tsuji damping and Coulomb
   friction for identical-material spheres moving in a plane (2d), the model
   of stock "pair granular" with
     hertz/material E e nu tangential mindlin NULL 1.0 mu damping tsuji
   specialised for speed (see docs/pair_granular_hmt.md).
------------------------------------------------------------------------- */

#ifdef PAIR_CLASS
// clang-format off
PairStyle(granular/hmt,PairGranularHMT);
// clang-format on
#else

#ifndef LMP_PAIR_GRANULAR_HMT_H
#define LMP_PAIR_GRANULAR_HMT_H

#include "pair.h"

namespace LAMMPS_NS {

class PairGranularHMT : public Pair {
 public:
  PairGranularHMT(class LAMMPS *);
  ~PairGranularHMT() override;
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  double init_one(int, int) override;
  void setup() override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  void reset_dt() override;
  double memory_usage() override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;

  // contact history layout: cumulative tangential displacement (x, y, z),
  // the same as stock pair granular with "tangential mindlin"
  static constexpr int SIZE_HISTORY = 3;

 protected:
  // material parameters as given in pair_coeff
  double youngs, restitution, poisson, friction;
  // derived contact coefficients (same values as stock pair granular)
  double kn;          // 4/3 E*, E* = E / (2 (1 - nu^2)): F_n = kn sqrt(R* xi) xi
  double kt;          // 8 G*, G* = E / (4 (2 - nu)(1 + nu)): k_t = kt sqrt(R* xi)
  double damp_coeff;  // Tsuji's alpha(e): eta_n = alpha sqrt(m* kn sqrt(R* xi))
  double dt;
  bool kernel_avx2;   // contact kernel compiled for AVX2 (else the baseline one)

  double *maxrad;     // per-type largest radius (for the cutoffs)
  class FixNeighHistory *fix_history;

  void allocate();
  void check_restart_history();
  template <int NEWTON_PAIR, int EVFLAG, int HISTORY_UPDATE, int IDENTICAL> void eval();
};

}    // namespace LAMMPS_NS

#endif
#endif
