/* -*- c++ -*- ----------------------------------------------------------
   fix STRESS/WALL/STORE: internal to compute stress/wall. Sums the
   interaction forces on the two wall groups at the pre_reverse stage, after
   the pair (and any bonded or kspace) forces are computed and before any fix
   acts in post_force, so no fix (setforce, aveforce, move, ...) can change
   them first, wherever it is defined. It sums on the steps its compute is
   scheduled for (Compute::matchstep: the steps fix print, fix halt, thermo,
   ... announce, as for the pe and virial computes), not on every step.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(STRESS/WALL/STORE,FixStressWallStore);
// clang-format on
#else

#ifndef LMP_FIX_STRESS_WALL_STORE_H
#define LMP_FIX_STRESS_WALL_STORE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixStressWallStore : public Fix {
 public:
  FixStressWallStore(class LAMMPS *, int, char **);
  ~FixStressWallStore() override;
  int setmask() override;
  void setup_pre_reverse(int, int) override;
  void pre_reverse(int, int) override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

  // local sums {Fx, Fy} on the bottom wall, then on the top wall
  double wall_force[4];
  bigint stored_step;    // step of the last sum, -1 before the first
  class Compute *owner;  // the compute whose invocation steps are summed for (set by it)

 private:
  void sum_wall_forces();
  int bottombit, topbit;
  int nmax;
  double **fxy;    // per-atom copy of (fx, fy), owned and ghost atoms, summed like atom->f
};

}    // namespace LAMMPS_NS

#endif
#endif
