/* -*- c++ -*- ----------------------------------------------------------
   The rule of compute dislocation/core on plain arrays, without LAMMPS or
   MPI, so that it can be checked on its own against analysis/measures/core.py (its
   reference): tests/cpp/core_rule_check.cpp runs it on dump frames.

   1. defect particles: atoms of the group whose contact number, rounded,
      differs from `ideal`, and whose |y - y_int| <= band; y_int is the
      midpoint of the mean y of the bottom and of the top wall atoms;
   2. their x, wrapped into [0, L), lie on a circle of circumference L; they
      are split into clusters wherever two neighbours along the circle are
      more than `gap` apart;
   3. the cluster with most particles (ties: the shorter one, then the first
      after the largest cut's circular order) is the core: its position is its
      mean x measured along the arc, its width the arc length from its first to
      its last particle. Defects without any gap ring the box: the circular
      mean of all of them, width L.
------------------------------------------------------------------------- */

#ifndef LMP_DISLOCATION_CORE_RULE_H
#define LMP_DISLOCATION_CORE_RULE_H

#include <vector>

namespace LAMMPS_NS {
namespace DislocationCoreRule {

  // defaults from the lattice spacing a = L / (atoms in the bottom wall group)
  double default_band(double spacing);    // sqrt(3)/2 a: the interface rows sit at y_int -/+ one half of it
  double default_gap(double spacing);     // 3 a

  // y_int from {sum of y, count} of the bottom wall atoms followed by the same of the top wall atoms
  double interface_y(const double wall_sums[4]);

  // appends to u the x of the defect particles (step 1) among atoms 0..n-1, wrapped into [0, length)
  // from xlo; an atom is in the group when mask[i] & groupbit, z[i] is its contact number
  void select_defects(int n, const double *const *x, const int *mask, int groupbit, const double *z,
                      double y_int, double band, int ideal, double xlo, double length, std::vector<double> &u);

  struct Core {
    double x;         // core position in [0, length), from the box's x origin; NaN without defects
    double width;     // arc length of the core cluster (length for a ring); NaN without defects
    int ndefects;     // all defect particles
    int ncore;        // those in the core cluster
    int nclusters;
  };

  // steps 2 and 3 on the wrapped x of all defect particles, sorted ascending
  Core find_core(const std::vector<double> &u, double length, double gap);

}    // namespace DislocationCoreRule
}    // namespace LAMMPS_NS

#endif
