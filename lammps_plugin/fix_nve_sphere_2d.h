/* -*- c++ -*- ----------------------------------------------------------
   fix nve/sphere/2d: velocity-Verlet for finite-size spheres (or discs)
   that move in the xy plane of a 2d simulation. It updates x, y, v_x, v_y
   and omega_z only, with the same arithmetic as fix nve/sphere, so that it
   replaces "fix nve/sphere" + "fix enforce2d" on its group bitwise wherever
   the out-of-plane force and in-plane torque are zero (docs/fix_nve_sphere_2d.md).
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(nve/sphere/2d,FixNVESphere2D);
// clang-format on
#else

#ifndef LMP_FIX_NVE_SPHERE_2D_H
#define LMP_FIX_NVE_SPHERE_2D_H

#include "fix.h"

namespace LAMMPS_NS {

class FixNVESphere2D : public Fix {
 public:
  FixNVESphere2D(class LAMMPS *, int, char **);
  int setmask() override;
  void init() override;
  void setup(int) override;
  void initial_integrate(int) override;
  void final_integrate() override;
  void reset_dt() override;

 private:
  double inertia;    // moment of inertia prefactor: 2/5 (sphere) or 1/2 (disc)
  double dtv, dtf;
};

}    // namespace LAMMPS_NS

#endif
#endif
