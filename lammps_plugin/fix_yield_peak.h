/* -*- c++ -*- ----------------------------------------------------------
   fix yield/peak: the stop of a shear whose yield point is a standing
   maximum (a glide case's glide peak). Every N steps it samples an
   equal-style variable s (the wall-mean sigma_xy/E) and a strain variable
   gamma, and flags the first sample at which the earliest running maximum
   of s not exceeded since (a candidate at gamma > after) has stood for
   `span` of strain: the rule of analysis.measures.yield_point.standing_peak,
   applied as the shear runs. Its state goes into restart files
   (docs/fix_yield_peak.md).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(yield/peak,FixYieldPeak);
// clang-format on
#else

#ifndef LMP_FIX_YIELD_PEAK_H
#define LMP_FIX_YIELD_PEAK_H

#include "fix.h"

#include <string>

namespace LAMMPS_NS {

class FixYieldPeak : public Fix {
 public:
  FixYieldPeak(class LAMMPS *, int, char **);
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
  double span, after;
  bigint nextstep;      // the next step a sample is taken on
  int nsamples;         // usable (finite) samples so far
  double smax;          // running maximum of s
  int has_candidate;    // 1 while a candidate stands
  double cand_s, cand_gamma;
  bigint cand_step;
  int stood;            // 1 from the sample that confirms the candidate on
};

}    // namespace LAMMPS_NS

#endif
#endif
