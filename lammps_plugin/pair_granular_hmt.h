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

// The version switch (lammps_compat.h): since the 2023 rewrite of pair granular the style derives from
// stock PairGranular and reuses its lifecycle (coefficients: the stock model is built from the style's
// pair_coeff; neighbor request, history fix, cutoffs, restart, single()). On 29 Sep 2021 it derives from
// Pair with its own lifecycle, written for that version. The .cpp holds the arithmetic that differs.
#include "lammps_compat.h"
#if DISLOCATION_STOCK_GRANULAR_MODEL
#include "GRANULAR/pair_granular.h"
namespace LAMMPS_NS {
using PairGranularHMTBase = PairGranular;
}
#else
#include "pair.h"
namespace LAMMPS_NS {
using PairGranularHMTBase = Pair;
}
#endif

namespace LAMMPS_NS {

class PairGranularHMT : public PairGranularHMTBase {
 public:
  PairGranularHMT(class LAMMPS *);
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void setup() override;
#if !DISLOCATION_STOCK_GRANULAR_MODEL
  ~PairGranularHMT() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  double memory_usage() override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;
#endif

  // contact history layout: cumulative tangential displacement (x, y, z),
  // the same as stock pair granular with "tangential mindlin"
  static constexpr int SIZE_HISTORY = 3;

 protected:
  // derived contact coefficients (the values stock pair granular computes)
  double kn;          // 4/3 E*, E* = E / (2 (1 - nu^2)): F_n = kn sqrt(R* xi) xi
  double kt;          // 8 G*, G* = E / (4 (2 - nu)(1 + nu)): k_t = kt sqrt(R* xi)
  double damp_coeff;  // Tsuji's alpha(e): eta_n = alpha sqrt(m* kn sqrt(R* xi))
  double friction;    // mu
  int kernel_isa;     // contact kernel: KERNEL_GENERIC, KERNEL_AVX2 or KERNEL_AVX512 (pair_style keyword kernel)
  int kernel_logged;  // the kernel last reported in the log, -1 none yet

  void check_scene();
  template <int NEWTON_PAIR, int EVFLAG, int HISTORY_UPDATE, int IDENTICAL, int FRICTION> void eval();

#if DISLOCATION_STOCK_GRANULAR_MODEL
  // stock's history fix ID: a member id_history (NEIGH_HISTORY_GRANULAR<n>, n the pair's instance) in
  // 4 Jul 2026, the fixed NEIGH_HISTORY_GRANULAR in 4 Feb 2025. A feature test in this class's scope (the
  // member is protected): the slot of the ID where stock has one, nullptr where it is fixed.
  template <class P> static auto history_id_slot(P *pair, int) -> decltype(&pair->id_history)
  {
    return &pair->id_history;
  }
  template <class P> static char **history_id_slot(P *, long) { return nullptr; }
#endif

#if !DISLOCATION_STOCK_GRANULAR_MODEL
  // material parameters as given in pair_coeff (on the 2023+ versions: in stock's model)
  double youngs, restitution, poisson;
  double *maxrad;     // per-type largest radius (for the cutoffs)
  class FixNeighHistory *fix_history;
  void allocate();
#endif
};

}    // namespace LAMMPS_NS

#endif
#endif
