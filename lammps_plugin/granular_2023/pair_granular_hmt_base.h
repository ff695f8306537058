/* -*- c++ -*- ----------------------------------------------------------
   pair granular/hmt's lifecycle on LAMMPS since the 2023 rewrite of stock
   pair granular (GranularModel and sub-models; tested: 4 Feb 2025, 4 Jul
   2026), picked by CMakeLists.txt: stock PairGranular's. pair_coeff builds
   stock's model from E e nu mu; the neighbor request, the history fix, the
   cutoffs, restart files (the model and, by the history fix, the contacts),
   transfer_history and single() are stock's. The contact loop is
   PairGranularHMT's (pair_granular_hmt.h).
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_GRANULAR_HMT_BASE_H
#define LMP_PAIR_GRANULAR_HMT_BASE_H

#include "GRANULAR/pair_granular.h"
#include "pair_granular_hmt_kernel.h"

#include <string>

namespace LAMMPS_NS {

class PairGranularHMTBase : public PairGranular {
 public:
  PairGranularHMTBase(class LAMMPS *);

 protected:
  // contact history layout: cumulative tangential displacement (x, y, z), stock's with "tangential mindlin"
  static constexpr int SIZE_HISTORY = 3;
  // stock's history fix ID, as a pattern for the restart file's fix IDs
  const char *history_id_pattern();
  static GranularHMT::StockOrder stock_order();

  // the derived contact coefficients (stock's values), set by init_lifecycle()
  double kn, kt, damp_coeff, friction;

  void settings_lifecycle();
  void set_material(double E, double e, double nu, double mu);
  // at init_style: stock's (neighbor request, history fix, cutoffs), then the coefficients from stock's model;
  // restart_id: the restart file's history fix ID, checked by the caller, "" if none
  void init_lifecycle(const std::string &restart_id);

 private:
  // stock's history fix ID: a member id_history (NEIGH_HISTORY_GRANULAR<n>, n the pair's instance) in
  // 4 Jul 2026, the fixed NEIGH_HISTORY_GRANULAR in 4 Feb 2025. A feature test in this class's scope (the
  // member is protected, so only a derived class can name it): the ID's slot where stock has one, nullptr
  // where it is fixed.
  template <class P> static auto history_id_slot(P *pair, int) -> decltype(&pair->id_history)
  {
    return &pair->id_history;
  }
  template <class P> static char **history_id_slot(P *, long) { return nullptr; }
};

}    // namespace LAMMPS_NS

#endif
