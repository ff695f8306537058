/* ----------------------------------------------------------------------
   fix yield/drop (see fix_yield_drop.h and docs/fix_yield_drop.md)

   The rule is the one inputs/include/yield_stop.lmp wrote before as fix
   vector + an equal-style formula, sampled on the same steps: every multiple
   of N, the first at or after the step the fix is defined on (at the setup
   of a run that starts on a multiple). The formula read its intermediate
   variables through LAMMPS's 15-digit text form of a variable; here they
   are doubles, so the two could part only where a comparison is within
   1e-15 of a tie. The state (sample count, s_0, running maximum, flag and
   its step) goes into restart files, with the rule's parameters, which a
   resumed fix must be given again.
------------------------------------------------------------------------- */

#include "fix_yield_drop.h"

#include "error.h"
#include "input.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr double RESTART_TAG = 20261222.0;    // layout of the restart record below
constexpr int RESTART_VALUES = 10;

std::string variable_name(LAMMPS *lmp, const char *arg, const char *what)
{
  if (strncmp(arg, "v_", 2) != 0 || !arg[2])
    lmp->error->all(FLERR, "Fix yield/drop: {} must be an equal-style variable v_name, not {}", what, arg);
  return arg + 2;
}
}    // namespace

FixYieldDrop::FixYieldDrop(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), ivalue(-1), istrain(-1), drop(-1.0), floor_(-1.0), after(0.0), nsamples(0), s0(0.0),
    smax(0.0), seen(0), seen_step(-1)
{
  if (narg < 6)
    error->all(FLERR, "Fix yield/drop: expected 'fix ID group yield/drop N v_s v_gamma drop D floor F [after G]'");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, "Fix yield/drop: N = {} must be > 0", arg[3]);
  value_name = variable_name(lmp, arg[4], "the value s");
  strain_name = variable_name(lmp, arg[5], "the strain gamma");
  for (int iarg = 6; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) error->all(FLERR, "Fix yield/drop: keyword {} needs a value", arg[iarg]);
    const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!std::isfinite(v)) error->all(FLERR, "Fix yield/drop: {} = {} must be finite", arg[iarg], arg[iarg + 1]);
    if (strcmp(arg[iarg], "drop") == 0) {
      if (v <= 0.0 || v >= 1.0) error->all(FLERR, "Fix yield/drop: drop = {} must be in (0, 1)", arg[iarg + 1]);
      drop = v;
    } else if (strcmp(arg[iarg], "floor") == 0) {
      if (v < 0.0) error->all(FLERR, "Fix yield/drop: floor = {} must be >= 0", arg[iarg + 1]);
      floor_ = v;
    } else if (strcmp(arg[iarg], "after") == 0) {
      after = v;
    } else {
      error->all(FLERR, "Fix yield/drop: unknown keyword {} (keywords: drop, floor, after)", arg[iarg]);
    }
  }
  if (drop < 0.0 || floor_ < 0.0) error->all(FLERR, "Fix yield/drop: the keywords drop and floor are required");

  vector_flag = 1;
  size_vector = 4;
  global_freq = nevery;
  extvector = 0;
  restart_global = 1;

  // the first sample: this step if it is a multiple of N (taken at the next run's setup), else the next one;
  // computes that keep invocation times (compute stress/wall) must know it is coming
  nextstep = (update->ntimestep / nevery) * nevery;
  if (nextstep < update->ntimestep) nextstep += nevery;
  modify->addstep_compute_all(nextstep);
}

int FixYieldDrop::setmask()
{
  return END_OF_STEP;
}

void FixYieldDrop::init()
{
  ivalue = input->variable->find(value_name.c_str());
  istrain = input->variable->find(strain_name.c_str());
  if (ivalue < 0) error->all(FLERR, "Fix yield/drop: variable {} does not exist", value_name);
  if (istrain < 0) error->all(FLERR, "Fix yield/drop: variable {} does not exist", strain_name);
  if (!input->variable->equalstyle(ivalue) || !input->variable->equalstyle(istrain))
    error->all(FLERR, "Fix yield/drop: variables {} and {} must be equal-style", value_name, strain_name);
}

void FixYieldDrop::setup(int /*vflag*/)
{
  end_of_step();
}

void FixYieldDrop::end_of_step()
{
  if (update->ntimestep != nextstep) return;
  modify->clearstep_compute();
  const double s = input->variable->compute_equal(ivalue);
  const double gamma = input->variable->compute_equal(istrain);
  nextstep += nevery;
  modify->addstep_compute(nextstep);

  if (nsamples++ == 0) s0 = smax = s;
  else if (s > smax) smax = s;
  if (seen) return;
  const double threshold = std::max(drop * smax, floor_);
  if ((smax - s > threshold) && (smax - s0 > threshold) && (gamma > after)) {
    seen = 1;
    seen_step = update->ntimestep;
  }
}

double FixYieldDrop::compute_vector(int i)
{
  switch (i) {
    case 0: return seen;
    case 1: return static_cast<double>(seen_step);
    case 2: return nsamples ? s0 : NAN;
    default: return nsamples ? smax : NAN;
  }
}

void FixYieldDrop::write_restart(FILE *fp)
{
  const double list[RESTART_VALUES] = {RESTART_TAG, static_cast<double>(nevery), drop, floor_, after,
                                       static_cast<double>(nsamples), s0, smax, static_cast<double>(seen),
                                       static_cast<double>(seen_step)};
  const int size = RESTART_VALUES * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), RESTART_VALUES, fp);
}

void FixYieldDrop::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  if (list[0] != RESTART_TAG)
    error->all(FLERR, "Fix yield/drop {}: the restart file's record is not one of this version", id);
  const double given[4] = {static_cast<double>(nevery), drop, floor_, after};
  const char *names[4] = {"N", "drop", "floor", "after"};
  for (int k = 0; k < 4; k++)
    if (list[1 + k] != given[k])
      error->all(FLERR,
                 "Fix yield/drop {}: {} = {} differs from {} in the restart file (a resumed rule keeps its "
                 "parameters)", id, names[k], given[k], list[1 + k]);
  nsamples = static_cast<int>(list[5]);
  s0 = list[6];
  smax = list[7];
  seen = static_cast<int>(list[8]);
  seen_step = static_cast<bigint>(list[9]);
}
