/* -*- c++ -*- ----------------------------------------------------------
   fix yield/drop: the decks' yield stop rule with its state in restart files.
   Every N steps it samples an equal-style variable s (the wall-mean
   sigma_xy/E) and a strain variable gamma, keeps s_0 (the first sample) and
   the running maximum M, and flags the first sample where s has risen from
   s_0 to M and fallen from M, both by more than max(drop*M, floor), at
   gamma > after. A resumed run goes on with the same s_0, M and flag, so a
   shear resumed from a checkpoint stops where the uninterrupted one does
   (docs/fix_yield_drop.md).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(yield/drop,FixYieldDrop);
// clang-format on
#else

#ifndef LMP_FIX_YIELD_DROP_H
#define LMP_FIX_YIELD_DROP_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixYieldDrop : public Fix {
 public:
  FixYieldDrop(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void end_of_step() override;
  double compute_vector(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 private:
  std::string value_name, strain_name;    // equal-style variables s and gamma
  int ivalue, istrain;
  double drop, floor_, after;
  bigint nextstep;     // the next step a sample is taken on
  int nsamples;        // samples taken so far (restored from a restart file)
  double s0, smax;     // first sample, running maximum
  int seen;            // 1 from the first sample that meets the rule on
  bigint seen_step;    // that sample's step (-1 before)
};

}    // namespace LAMMPS_NS

#endif
#endif
