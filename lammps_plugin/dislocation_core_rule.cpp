/* ----------------------------------------------------------------------
   The rule of compute dislocation/core (see dislocation_core_rule.h).
------------------------------------------------------------------------- */

#include "dislocation_core_rule.h"

#include <cmath>
#include <limits>

namespace {
constexpr double TWO_PI = 6.283185307179586476925286766559;
}

namespace LAMMPS_NS {
namespace DislocationCoreRule {

  double default_band(double spacing)
  {
    return 0.5 * std::sqrt(3.0) * spacing;
  }

  double default_gap(double spacing)
  {
    return 3.0 * spacing;
  }

  double interface_y(const double wall_sums[4])
  {
    return 0.5 * (wall_sums[0] / wall_sums[1] + wall_sums[2] / wall_sums[3]);
  }

  void select_defects(int n, const double *const *x, const int *mask, int groupbit, const double *z,
                      double y_int, double band, int ideal, double xlo, double length, std::vector<double> &u)
  {
    for (int i = 0; i < n; i++) {
      if (!(mask[i] & groupbit)) continue;
      if (std::lround(z[i]) == ideal) continue;
      if (std::fabs(x[i][1] - y_int) > band) continue;
      double w = std::fmod(x[i][0] - xlo, length);
      if (w < 0.0) w += length;
      // fmod of a value just below 0 plus length can round up to length
      if (w >= length) w -= length;
      u.push_back(w);
    }
  }

  Core find_core(const std::vector<double> &u, double length, double gap)
  {
    const int n = (int) u.size();
    if (n == 0) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return {nan, nan, 0, 0, 0};
    }

    // cuts: points followed (along the circle) by a gap larger than `gap`; the last gap wraps around
    std::vector<int> cuts;
    for (int k = 0; k < n; k++) {
      const double next = (k + 1 < n) ? u[k + 1] : u[0] + length;
      if (next - u[k] > gap) cuts.push_back(k);
    }

    if (cuts.empty()) {
      // a ring around the whole box: no arc to measure along, the circular mean of all
      double s = 0.0, c = 0.0;
      for (int k = 0; k < n; k++) {
        s += std::sin(TWO_PI * u[k] / length);
        c += std::cos(TWO_PI * u[k] / length);
      }
      double xc = std::fmod(std::atan2(s / n, c / n) / TWO_PI * length, length);
      if (xc < 0.0) xc += length;
      return {xc, length, n, n, 1};
    }

    const int nclusters = (int) cuts.size();
    int best_start = -1, best_size = -1;
    double best_width = 0.0;
    for (int k = 0; k < nclusters; k++) {
      const int start = (cuts[k > 0 ? k - 1 : nclusters - 1] + 1) % n;
      const int end = cuts[k];
      const int size = (end - start + n) % n + 1;
      double w = std::fmod(u[end] - u[start], length);
      if (w < 0.0) w += length;
      if (size > best_size || (size == best_size && w < best_width)) {
        best_start = start;
        best_size = size;
        best_width = w;
      }
    }
    // mean along the arc, unwrapped from the cluster's first particle
    const double x0 = u[best_start];
    double sum = 0.0;
    for (int m = 0; m < best_size; m++) {
      const int k = (best_start + m) % n;
      double d = std::fmod(u[k] - x0, length);
      if (d < 0.0) d += length;
      sum += x0 + d;
    }
    double xc = std::fmod(sum / best_size, length);
    if (xc < 0.0) xc += length;
    return {xc, best_width, n, best_size, nclusters};
  }

}    // namespace DislocationCoreRule
}    // namespace LAMMPS_NS
