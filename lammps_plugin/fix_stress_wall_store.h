/* -*- c++ -*- ----------------------------------------------------------
   fix STRESS/WALL/STORE: internal to compute stress/wall. Sums the pair
   forces on the two wall groups right after the force computation, before
   any later-defined fix (setforce, aveforce, move) overwrites them.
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
  int setmask() override;
  void setup(int) override;
  void post_force(int) override;

  // local sums {Fx, Fy} on the bottom wall, then on the top wall
  double wall_force[4];
  bigint stored_step;    // step of the last sum, -1 before the first

 private:
  int bottombit, topbit;
};

}    // namespace LAMMPS_NS

#endif
#endif
