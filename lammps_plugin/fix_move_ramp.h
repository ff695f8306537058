/* -*- c++ -*- ----------------------------------------------------------
   fix move/ramp: moves its group rigidly along x with a smooth velocity
   history (a cosine start ramp to v, optionally a cosine turn from v to v2),
   y held, z integrated, with the arithmetic of the decks' fix move variable
   formulas, so that it replaces those formulas bitwise without parsing them
   on every step and without scheduling every compute on every step
   (docs/fix_move_ramp.md).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(move/ramp,FixMoveRamp);
// clang-format on
#else

#ifndef LMP_FIX_MOVE_RAMP_H
#define LMP_FIX_MOVE_RAMP_H

#include "fix.h"

namespace LAMMPS_NS {

class FixMoveRamp : public Fix {
 public:
  FixMoveRamp(class LAMMPS *, int, char **);
  ~FixMoveRamp() override;
  int setmask() override;
  void init() override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;
  double compute_vector(int) override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int maxsize_restart() override;
  int size_restart(int) override;

 private:
  double v1, ramp;            // velocity after the start ramp, ramp (and turn) duration T
  int turn;                   // 1: the velocity turns from v1 to v2 at time t1, displacement x1
  double x1, v2, t1;
  int time_digits;            // 0, or t rounded to this many significant digits (see time_at)
  bigint creation_step;       // reference positions are those at this step (or the restart file's)
  int creation_checked;
  double dtv, dtf;
  double **xoriginal;         // unwrapped reference position of each atom of the group

  double time_at(bigint step) const;
  void motion(double t, double &dx, double &vx) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
