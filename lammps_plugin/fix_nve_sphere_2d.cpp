/* ----------------------------------------------------------------------
   fix nve/sphere/2d (see fix_nve_sphere_2d.h and docs/fix_nve_sphere_2d.md)

   In a 2d run with all particles in one plane, fix enforce2d only zeroes
   values that are already zero: the pair forces have no z component and the
   torques no x or y component. The in-plane motion then needs three of the
   nine degrees of freedom nve/sphere integrates: x, y and omega_z. Updating
   those with nve/sphere's own expressions (dtf/m times the force, dtf/I' times
   the torque with I' = inertia * r^2 * m) keeps the trajectory bitwise equal
   to nve/sphere + enforce2d, at a third of the loads and stores. The other
   components are never written; setup() checks that they start at zero.
------------------------------------------------------------------------- */

#include "fix_nve_sphere_2d.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

FixNVESphere2D::FixNVESphere2D(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), inertia(0.4), dtv(0.0), dtf(0.0)
{
  if (narg > 4) error->all(FLERR, "Fix nve/sphere/2d: expected 'fix ID group nve/sphere/2d [disc]'");
  if (narg == 4) {
    if (strcmp(arg[3], "disc") != 0)
      error->all(FLERR, "Fix nve/sphere/2d: unknown keyword {} (the only keyword is disc)", arg[3]);
    inertia = 0.5;
  }
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag || !atom->torque_flag)
    error->all(FLERR, "Fix nve/sphere/2d requires atom style sphere (radius, rmass, omega, torque)");
  time_integrate = 1;
}

int FixNVESphere2D::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

void FixNVESphere2D::init()
{
  if (domain->dimension != 2)
    error->all(FLERR, "Fix nve/sphere/2d requires a 2d simulation (dimension 2); use fix nve/sphere in 3d");
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix nve/sphere/2d does not support run_style respa");
  reset_dt();

  const double *radius = atom->radius;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if ((mask[i] & groupbit) && radius[i] == 0.0)
      error->one(FLERR, "Fix nve/sphere/2d requires extended particles: atom {} has radius 0", atom->tag[i]);
}

void FixNVESphere2D::reset_dt()
{
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
}

// The components this fix never writes must be zero, or the motion is not in-plane.
void FixNVESphere2D::setup(int /*vflag*/)
{
  const double *const *v = atom->v;
  const double *const *omega = atom->omega;
  const int *mask = atom->mask;
  int bad = 0;
  tagint first = 0;
  for (int i = 0; i < atom->nlocal && !bad; i++)
    if ((mask[i] & groupbit) && (v[i][2] != 0.0 || omega[i][0] != 0.0 || omega[i][1] != 0.0)) {
      bad = 1;
      first = atom->tag[i];
    }
  int any = 0;
  MPI_Allreduce(&bad, &any, 1, MPI_INT, MPI_MAX, world);
  if (!any) return;
  if (bad)
    error->one(FLERR, "Fix nve/sphere/2d: atom {} has a non-zero v_z, omega_x or omega_y; this fix "
               "integrates x, y and omega_z only (zero them, or use fix nve/sphere with fix enforce2d)", first);
  error->all(FLERR, "Fix nve/sphere/2d: an atom on another rank has a non-zero v_z, omega_x or omega_y");
}

void FixNVESphere2D::initial_integrate(int /*vflag*/)
{
  double **x = atom->x;
  double **v = atom->v;
  const double *const *f = atom->f;
  double **omega = atom->omega;
  const double *const *torque = atom->torque;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  int nlocal = atom->nlocal;
  if (igroup == atom->firstgroup) nlocal = atom->nfirst;
  const double dtfrotate = dtf / inertia;

  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      const double dtfm = dtf / rmass[i];
      v[i][0] += dtfm * f[i][0];
      v[i][1] += dtfm * f[i][1];
      x[i][0] += dtv * v[i][0];
      x[i][1] += dtv * v[i][1];
      omega[i][2] += dtfrotate / (radius[i] * radius[i] * rmass[i]) * torque[i][2];
    }
}

void FixNVESphere2D::final_integrate()
{
  double **v = atom->v;
  const double *const *f = atom->f;
  double **omega = atom->omega;
  const double *const *torque = atom->torque;
  const double *radius = atom->radius;
  const double *rmass = atom->rmass;
  const int *mask = atom->mask;
  int nlocal = atom->nlocal;
  if (igroup == atom->firstgroup) nlocal = atom->nfirst;
  const double dtfrotate = dtf / inertia;

  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) {
      const double dtfm = dtf / rmass[i];
      v[i][0] += dtfm * f[i][0];
      v[i][1] += dtfm * f[i][1];
      omega[i][2] += dtfrotate / (radius[i] * radius[i] * rmass[i]) * torque[i][2];
    }
}
