/* -*- c++ -*- ----------------------------------------------------------
   fix dislocation/lattice: builds the monolayered hexagonal bicrystal with one
   edge dislocation (N_x per row below, N_x+1 per row above) between wall rows.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(dislocation/lattice,FixDislocationLattice);
// clang-format on
#else

#ifndef LMP_FIX_DISLOCATION_LATTICE_H
#define LMP_FIX_DISLOCATION_LATTICE_H

#include "fix.h"

namespace LAMMPS_NS {

class FixDislocationLattice : public Fix {
 public:
  FixDislocationLattice(class LAMMPS *, int, char **);
  ~FixDislocationLattice() override;
  int setmask() override { return 0; }
  void post_constructor() override;
  void init() override;

  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void write_restart(FILE *) override;
  void restart(char *) override;
  double memory_usage() override;

  // site of lattice index (crystal, row, column) in box coordinates; public for unit tests
  struct Site {
    double x, y;
  };
  Site site_position(int crystal, int row, int column) const;

 private:
  int nx, ny;              // particles per row of the lower crystal, number of rows
  int dislocation;         // 1: upper crystal has nx+1 per row; 0: control crystal
  double alpha, diameter, density;
  int type_bulk, type_bottom, type_top;
  bool attached;           // defined after read_restart: atoms already exist
  double **sites;          // per atom: crystal, row, column, x0, y0

  void check_setup();
  bool restarting() const;
  void create_lattice();
  int per_row(int crystal) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
