/* ----------------------------------------------------------------------
   fix move/ramp (see fix_move_ramp.h and docs/fix_move_ramp.md)

   The decks drive the top wall with fix move variable and two equal-style
   formulas of t = step*dt. LAMMPS parses each formula, and every variable it
   names, on every step, and fix move variable schedules every compute for
   the next step on every step (Modify::addstep_compute), so that computes
   which work only on the steps they are scheduled for (compute stress/wall's
   wall-force store) work on every step. This fix evaluates the same
   piecewise motion directly. Each branch below is written with the
   operation order LAMMPS's parser uses for the deck's formula (left to
   right; the inactive branches' terms are zeros that do not change a sum),
   and the file is compiled without FMA contraction, so that x and v are
   bitwise those of fix move variable when the fix is given the numbers the
   formula uses: a formula reads a variable it names (v_vw, v_t) through
   that variable's text form, 15 significant digits, so the decks pass such
   values as $(v_name:%.17g) and ask for the time rounded (time_digits 15)
   where the formula names it. The turn is written as in
   inputs/include/approach.lmp, the start ramp alone as in
   inputs/include/shear.lmp: the two associate the start ramp differently.
------------------------------------------------------------------------- */

#include "fix_move_ramp.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "force.h"
#include "math_const.h"
#include "memory.h"
#include "update.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using MathConst::MY_PI;

FixMoveRamp::FixMoveRamp(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), v1(0.0), ramp(0.0), turn(0), x1(0.0), v2(0.0), t1(0.0), time_digits(0), creation_step(0),
    creation_checked(0), dtv(0.0), dtf(0.0), xoriginal(nullptr)
{
  // fix ID group move/ramp v T [turn x1 t1 v2] [time_digits N]
  if (narg < 5) error->all(FLERR, "Fix move/ramp: expected 'fix ID group move/ramp v T [turn x1 t1 v2] [time_digits N]'");
  v1 = utils::numeric(FLERR, arg[3], false, lmp);
  ramp = utils::numeric(FLERR, arg[4], false, lmp);
  if (!std::isfinite(v1)) error->all(FLERR, "Fix move/ramp: velocity v = {} must be finite", arg[3]);
  if (!(ramp > 0.0) || !std::isfinite(ramp))
    error->all(FLERR, "Fix move/ramp: ramp time T = {} must be > 0 and finite", arg[4]);
  int iarg = 5;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "turn") == 0) {
      if (iarg + 4 > narg) error->all(FLERR, "Fix move/ramp: turn needs three values: x1 t1 v2");
      turn = 1;
      x1 = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      t1 = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      v2 = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
      if (!std::isfinite(v2))
        error->all(FLERR, "Fix move/ramp: turn velocity v2 = {} must be finite", arg[iarg + 3]);
      if (!(t1 >= ramp) || !std::isfinite(t1))
        error->all(FLERR, "Fix move/ramp: turn time t1 = {} must be >= the ramp time T = {}", arg[iarg + 2],
                   arg[4]);
      // x1 is where the wall is at t1: v (t1 - T/2); the two are given separately so that both can be the
      // numbers a deck's formula uses, but they must agree, or the wall would jump at t1
      const double x1_of_t1 = v1 * (t1 - 0.5 * ramp);
      if (!std::isfinite(x1) || std::fabs(x1 - x1_of_t1) > 1e-12 * std::fabs(x1_of_t1))
        error->all(FLERR,
                   "Fix move/ramp: turn displacement x1 = {} is not v (t1 - T/2) = {} (the wall would jump at "
                   "t1 = {})",
                   arg[iarg + 1], x1_of_t1, arg[iarg + 2]);
      iarg += 4;
    } else if (strcmp(arg[iarg], "time_digits") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix move/ramp: time_digits needs a value");
      time_digits = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (time_digits < 0 || time_digits > 17)
        error->all(FLERR, "Fix move/ramp: time_digits = {} must be 0 (off) to 17", arg[iarg + 1]);
      iarg += 2;
    } else
      error->all(FLERR, "Fix move/ramp: unknown keyword {} (keywords: turn, time_digits)", arg[iarg]);
  }

  restart_peratom = 1;
  time_integrate = 1;
  create_attribute = 1;
  vector_flag = 1;
  size_vector = 2;
  global_freq = 1;
  extvector = 0;

  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);

  // reference positions: the group's positions now (unwrapped), or those a restart file gives
  // (Modify then calls unpack_restart and sets restart_reset)
  const double *const *x = atom->x;
  const imageint *image = atom->image;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (mask[i] & groupbit)
      domain->unmap(x[i], image[i], xoriginal[i]);
    else
      xoriginal[i][0] = xoriginal[i][1] = xoriginal[i][2] = 0.0;
  }
  creation_step = update->ntimestep;
}

FixMoveRamp::~FixMoveRamp()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(xoriginal);
}

int FixMoveRamp::setmask()
{
  return INITIAL_INTEGRATE | FINAL_INTEGRATE;
}

void FixMoveRamp::init()
{
  if (utils::strmatch(update->integrate_style, "^respa"))
    error->all(FLERR, "Fix move/ramp does not support run_style respa");
  dtv = update->dt;
  dtf = 0.5 * update->dt * force->ftm2v;
  // positions taken at a step where the motion is already under way would be offset by its displacement
  if (!creation_checked) {
    creation_checked = 1;
    double dx, vx;
    motion(time_at(creation_step), dx, vx);
    if (!restart_reset && dx != 0.0)
      error->all(FLERR,
                 "Fix move/ramp {}: defined at step {}, where its displacement is {} != 0, and no reference "
                 "positions were read from a restart file (define it at displacement 0, e.g. after "
                 "reset_timestep 0, or read the restart file of a run with this fix ID and style)",
                 id, creation_step, dx);
  }
}

void FixMoveRamp::reset_dt()
{
  error->all(FLERR, "Fix move/ramp {}: the timestep cannot change (its motion is a function of step*dt)", id);
}

// t = step*dt, rounded to time_digits significant digits if asked: a formula that names the time as an
// equal-style variable (v_t) reads it through that variable's text form, which LAMMPS writes with 15
// significant digits
double FixMoveRamp::time_at(bigint step) const
{
  const double t = step * update->dt;
  if (time_digits == 0) return t;
  char text[64];
  snprintf(text, sizeof(text), "%.*g", time_digits, t);
  return strtod(text, nullptr);
}

// Displacement and velocity along x at time t (the deck formulas' branches, see the file header).
void FixMoveRamp::motion(double t, double &dx, double &vx) const
{
  const double T = ramp;
  if (!turn) {
    // shear.lmp: v*((t<T)*0.5*(1-cos(PI t/T)) + (t>=T)) and v*((t<T)*0.5*(t - T/PI sin(PI t/T)) + (t>=T)*(t-0.5 T))
    if (t < T) {
      const double arg = MY_PI * t / T;
      vx = v1 * (0.5 * (1.0 - cos(arg)));
      dx = v1 * (0.5 * (t - T / MY_PI * sin(arg)));
    } else {
      vx = v1;
      dx = v1 * (t - 0.5 * T);
    }
    return;
  }
  // approach.lmp: start ramp to v1, v1 until t1, turn to v2 over T, then v2
  if (t < T) {
    const double arg = MY_PI * t / T;
    vx = v1 * 0.5 * (1.0 - cos(arg));
    dx = v1 * 0.5 * (t - T / MY_PI * sin(arg));
  } else if (t < t1) {
    vx = v1;
    dx = v1 * (t - 0.5 * T);
  } else if (t < t1 + T) {
    const double tau = t - t1;
    const double arg = MY_PI * tau / T;
    vx = v2 + (v1 - v2) * 0.5 * (1.0 + cos(arg));
    dx = x1 + v2 * tau + (v1 - v2) * 0.5 * (tau + T / MY_PI * sin(arg));
  } else {
    vx = v2;
    dx = x1 + v2 * (t - t1) + (v1 - v2) * 0.5 * T;
  }
}

void FixMoveRamp::initial_integrate(int /*vflag*/)
{
  double dx, vx;
  motion(time_at(update->ntimestep), dx, vx);

  double **x = atom->x;
  double **v = atom->v;
  const double *const *f = atom->f;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *mask = atom->mask;
  double xold[3];
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    xold[0] = x[i][0];
    xold[1] = x[i][1];
    xold[2] = x[i][2];
    v[i][0] = vx;
    x[i][0] = xoriginal[i][0] + dx;
    v[i][1] = 0.0;
    x[i][1] = xoriginal[i][1] + 0.0;    // as fix move variable with a displacement of 0.0
    const double dtfm = rmass ? dtf / rmass[i] : dtf / mass[type[i]];
    v[i][2] += dtfm * f[i][2];
    x[i][2] += dtv * v[i][2];
    domain->remap_near(x[i], xold);
  }
}

void FixMoveRamp::final_integrate()
{
  double **v = atom->v;
  const double *const *f = atom->f;
  const double *rmass = atom->rmass;
  const double *mass = atom->mass;
  const int *type = atom->type;
  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    const double dtfm = rmass ? dtf / rmass[i] : dtf / mass[type[i]];
    v[i][2] += dtfm * f[i][2];
  }
}

// 1: displacement along x, 2: velocity along x, at the current step
double FixMoveRamp::compute_vector(int n)
{
  double dx, vx;
  motion(time_at(update->ntimestep), dx, vx);
  return n == 0 ? dx : vx;
}

double FixMoveRamp::memory_usage()
{
  return (double) atom->nmax * 3 * sizeof(double);
}

void FixMoveRamp::grow_arrays(int nmax)
{
  memory->grow(xoriginal, nmax, 3, "move/ramp:xoriginal");
}

void FixMoveRamp::copy_arrays(int i, int j, int /*delflag*/)
{
  xoriginal[j][0] = xoriginal[i][0];
  xoriginal[j][1] = xoriginal[i][1];
  xoriginal[j][2] = xoriginal[i][2];
}

// an atom created while the fix exists: its reference position is known only at displacement 0
void FixMoveRamp::set_arrays(int i)
{
  if (!(atom->mask[i] & groupbit)) {
    xoriginal[i][0] = xoriginal[i][1] = xoriginal[i][2] = 0.0;
    return;
  }
  double dx, vx;
  motion(time_at(update->ntimestep), dx, vx);
  if (dx != 0.0)
    error->one(FLERR, "Fix move/ramp {}: cannot add atoms to its group once the motion is under way", id);
  domain->unmap(atom->x[i], atom->image[i], xoriginal[i]);
}

int FixMoveRamp::pack_exchange(int i, double *buf)
{
  buf[0] = xoriginal[i][0];
  buf[1] = xoriginal[i][1];
  buf[2] = xoriginal[i][2];
  return 3;
}

int FixMoveRamp::unpack_exchange(int nlocal, double *buf)
{
  xoriginal[nlocal][0] = buf[0];
  xoriginal[nlocal][1] = buf[1];
  xoriginal[nlocal][2] = buf[2];
  return 3;
}

int FixMoveRamp::pack_restart(int i, double *buf)
{
  buf[0] = 4;    // values for this fix, the count included (LAMMPS's per-atom restart layout)
  buf[1] = xoriginal[i][0];
  buf[2] = xoriginal[i][1];
  buf[3] = xoriginal[i][2];
  return 4;
}

void FixMoveRamp::unpack_restart(int nlocal, int nth)
{
  const double *extra = atom->extra[nlocal];
  int m = 0;
  for (int k = 0; k < nth; k++) m += static_cast<int>(extra[m]);
  m++;
  xoriginal[nlocal][0] = extra[m++];
  xoriginal[nlocal][1] = extra[m++];
  xoriginal[nlocal][2] = extra[m++];
}

int FixMoveRamp::maxsize_restart()
{
  return 4;
}

int FixMoveRamp::size_restart(int /*nlocal*/)
{
  return 4;
}
