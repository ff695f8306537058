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

// the lifecycle of the stock pair granular generation compiled against: granular_2021/ or granular_2023/,
// whichever CMakeLists.txt puts on the include path
#include "pair_granular_hmt_base.h"

namespace LAMMPS_NS {

class PairGranularHMT : public PairGranularHMTBase {
 public:
  PairGranularHMT(class LAMMPS *);
  void compute(int, int) override;
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void init_style() override;
  void setup() override;

 protected:
  GranularHMT::Isa kernel_isa;    // pair_style keyword kernel
  int kernel_logged;              // kernel_isa as last reported in the log, -1 none yet

  void check_scene();
  template <bool NEWTON_PAIR, bool EVFLAG, bool IDENTICAL, bool FRICTION> void eval(GranularHMT::Kernel);
};

}    // namespace LAMMPS_NS

#endif
#endif
