/* -*- c++ -*- ----------------------------------------------------------
   pair granular/hmt's lifecycle on LAMMPS before the 2023 rewrite of stock
   pair granular (tested: 29 Sep 2021), picked by CMakeLists.txt: a Pair of
   its own (coefficients, neighbor request, history fix, cutoffs from the
   radii, a restart record of E, e, nu, mu), written to give the state stock
   has there. The contact loop is PairGranularHMT's (pair_granular_hmt.h).
------------------------------------------------------------------------- */

#ifndef LMP_PAIR_GRANULAR_HMT_BASE_H
#define LMP_PAIR_GRANULAR_HMT_BASE_H

#include "pair.h"
#include "pair_granular_hmt_kernel.h"

#include <string>

namespace LAMMPS_NS {

class PairGranularHMTBase : public Pair {
 public:
  PairGranularHMTBase(class LAMMPS *);
  ~PairGranularHMTBase() override;
  double init_one(int, int) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;
  double memory_usage() override;
  double atom2cut(int) override;
  double radii2cut(double, double) override;

 protected:
  // contact history layout: cumulative tangential displacement (x, y, z), stock's with "tangential mindlin"
  static constexpr int SIZE_HISTORY = 3;
  // stock's history fix ID, as a pattern for the restart file's fix IDs
  const char *history_id_pattern() { return "^NEIGH_HISTORY_GRANULAR$"; }
  static GranularHMT::StockOrder stock_order() { return GranularHMT::StockOrder::lammps2021; }

  // the derived contact coefficients (stock's values), set by init_lifecycle()
  double kn, kt, damp_coeff, friction;
  class FixNeighHistory *fix_history;

  void settings_lifecycle() {}
  void set_material(double E, double e, double nu, double mu);
  // at init_style: the coefficients, the neighbor request, the history fix (restart_id: the restart
  // file's history fix ID, checked by the caller, "" if none; the ID is fixed here)
  void init_lifecycle(const std::string &restart_id);

 private:
  double youngs, restitution, poisson;    // as given in pair_coeff
  double *maxrad;                         // per-type largest radius (for the cutoffs)
  void allocate();
};

}    // namespace LAMMPS_NS

#endif
