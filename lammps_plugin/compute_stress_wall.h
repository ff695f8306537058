/* -*- c++ -*- ----------------------------------------------------------
   compute stress/wall: shear and normal stress on the bottom and top wall
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(stress/wall,ComputeStressWall);
// clang-format on
#else

#ifndef LMP_COMPUTE_STRESS_WALL_H
#define LMP_COMPUTE_STRESS_WALL_H

#include "compute.h"

#include <string>

namespace LAMMPS_NS {

class ComputeStressWall : public Compute {
 public:
  ComputeStressWall(class LAMMPS *, int, char **);
  ~ComputeStressWall() override;
  void init() override;
  void compute_vector() override;

 private:
  double thickness, modulus;
  std::string id_bottom, id_top, id_store;
  class FixStressWallStore *store;
  class FixStressWallStore *find_store();
};

}    // namespace LAMMPS_NS

#endif
#endif
