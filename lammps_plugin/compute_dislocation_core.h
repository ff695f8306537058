/* -*- c++ -*- ----------------------------------------------------------
   compute dislocation/core: position, width and defect count of the
   dislocation core on the interface line, from per-atom contact numbers
------------------------------------------------------------------------- */

#ifdef COMPUTE_CLASS
// clang-format off
ComputeStyle(dislocation/core,ComputeDislocationCore);
// clang-format on
#else

#ifndef LMP_COMPUTE_DISLOCATION_CORE_H
#define LMP_COMPUTE_DISLOCATION_CORE_H

#include "compute.h"
#include "lammps_compat.h"

#include <string>
#include <vector>

namespace LAMMPS_NS {

class ComputeDislocationCore : public Compute {
 public:
  ComputeDislocationCore(class LAMMPS *, int, char **);
  ~ComputeDislocationCore() override;
  void init() override;
  void compute_vector() override;

 private:
  std::string id_coord, id_store;
  int ibottom, itop;                // group indices of the two wall rows
  double band_arg, gap_arg;         // user values (box units), < 0: default from the lattice spacing
  double band, gap, spacing;        // values in use (set in init)
  int ideal;                        // contact number of an intact lattice site
  class Compute *coord;
  Compat::FixStoreGlobal *store;    // {have_previous, previous wrapped x, unwrapped x}, kept in restarts
  std::vector<double> local_x, all_x;
  std::vector<int> counts, displs;

  double interface_y();
  void gather_defects(double);
  double unwrap(double);
};

}    // namespace LAMMPS_NS

#endif
#endif
