/* -*- c++ -*- ----------------------------------------------------------
   compute coord/mean: contacts per particle and their mean over the group
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(coord/mean,ComputeCoordMean);
// clang-format on
#else

#ifndef LMP_COMPUTE_COORD_MEAN_H
#define LMP_COMPUTE_COORD_MEAN_H

#include "compute.h"

namespace LAMMPS_NS {

class ComputeCoordMean : public Compute {
 public:
  ComputeCoordMean(class LAMMPS *, int, char **);
  ~ComputeCoordMean() override;
  void init() override;
  double compute_scalar() override;
  void compute_peratom() override;
  int pack_reverse_comm(int, int, double *) override;
  void unpack_reverse_comm(int, int *, double *) override;
  double memory_usage() override;

 private:
  int nmax;
  double *contacts;
};

}    // namespace LAMMPS_NS

#endif
#endif
