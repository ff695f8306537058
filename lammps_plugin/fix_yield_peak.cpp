/* ----------------------------------------------------------------------
   fix yield/peak (see fix_yield_peak.h and docs/fix_yield_peak.md)

   standing_peak of analysis/measures/yield_point.py scans the candidates
   (samples that are the running maximum, at gamma > after) in order and
   returns the first that no sample in (gamma_c, gamma_c + span] exceeds.
   The earliest candidate not yet exceeded is the only one that can be that
   peak: a later running maximum either ties it (and the earlier one stands
   first) or exceeds it (and replaces it). So one candidate is kept, and the
   peak is confirmed at the first sample at gamma >= gamma_c + span: a sample
   past gamma_c + span does not take part, one exactly at it must not exceed.
   Non-finite samples are skipped, as the analysis skips unusable rows.
------------------------------------------------------------------------- */

#include "fix_yield_peak.h"

#include "error.h"
#include "input.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;

namespace {
constexpr double RESTART_TAG = 20261223.0;    // layout of the restart record below
constexpr int RESTART_VALUES = 11;

std::string variable_name(LAMMPS *lmp, const char *arg, const char *what)
{
  if (strncmp(arg, "v_", 2) != 0 || !arg[2])
    lmp->error->all(FLERR, "Fix yield/peak: {} must be an equal-style variable v_name, not {}", what, arg);
  return arg + 2;
}
}    // namespace

FixYieldPeak::FixYieldPeak(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), ivalue(-1), istrain(-1), span(-1.0), after(0.0), nsamples(0), smax(0.0),
    has_candidate(0), cand_s(0.0), cand_gamma(0.0), cand_step(-1), stood(0)
{
  if (narg < 8)
    error->all(FLERR, "Fix yield/peak: expected 'fix ID group yield/peak N v_s v_gamma span S [after G]'");
  nevery = utils::inumeric(FLERR, arg[3], false, lmp);
  if (nevery <= 0) error->all(FLERR, "Fix yield/peak: N = {} must be > 0", arg[3]);
  value_name = variable_name(lmp, arg[4], "the value s");
  strain_name = variable_name(lmp, arg[5], "the strain gamma");
  for (int iarg = 6; iarg < narg; iarg += 2) {
    if (iarg + 1 >= narg) error->all(FLERR, "Fix yield/peak: keyword {} needs a value", arg[iarg]);
    const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
    if (!std::isfinite(v)) error->all(FLERR, "Fix yield/peak: {} = {} must be finite", arg[iarg], arg[iarg + 1]);
    if (strcmp(arg[iarg], "span") == 0) {
      if (v <= 0.0) error->all(FLERR, "Fix yield/peak: span = {} must be > 0", arg[iarg + 1]);
      span = v;
    } else if (strcmp(arg[iarg], "after") == 0) {
      after = v;
    } else {
      error->all(FLERR, "Fix yield/peak: unknown keyword {} (keywords: span, after)", arg[iarg]);
    }
  }
  if (span < 0.0) error->all(FLERR, "Fix yield/peak: the keyword span is required");

  vector_flag = 1;
  size_vector = 4;
  global_freq = nevery;
  extvector = 0;
  restart_global = 1;

  // the first sample: this step if it is a multiple of N (taken at the next run's setup), else the next one,
  // on the steps of fix yield/drop with the same N; computes that keep invocation times must know it is coming
  nextstep = (update->ntimestep / nevery) * nevery;
  if (nextstep < update->ntimestep) nextstep += nevery;
  modify->addstep_compute_all(nextstep);
}

int FixYieldPeak::setmask()
{
  return END_OF_STEP;
}

void FixYieldPeak::init()
{
  ivalue = input->variable->find(value_name.c_str());
  istrain = input->variable->find(strain_name.c_str());
  if (ivalue < 0) error->all(FLERR, "Fix yield/peak: variable {} does not exist", value_name);
  if (istrain < 0) error->all(FLERR, "Fix yield/peak: variable {} does not exist", strain_name);
  if (!input->variable->equalstyle(ivalue) || !input->variable->equalstyle(istrain))
    error->all(FLERR, "Fix yield/peak: variables {} and {} must be equal-style", value_name, strain_name);
}

void FixYieldPeak::setup(int /*vflag*/)
{
  end_of_step();
}

void FixYieldPeak::end_of_step()
{
  if (update->ntimestep != nextstep) return;
  modify->clearstep_compute();
  const double s = input->variable->compute_equal(ivalue);
  const double gamma = input->variable->compute_equal(istrain);
  nextstep += nevery;
  modify->addstep_compute(nextstep);

  if (stood || !std::isfinite(s) || !std::isfinite(gamma)) return;
  if (has_candidate && gamma > cand_gamma + span) {    // every sample of its window was seen, none exceeded it
    stood = 1;
    return;
  }
  const bool running_max = (nsamples++ == 0) || s >= smax;
  if (running_max) smax = s;
  if (has_candidate && s > cand_s) has_candidate = 0;
  if (!has_candidate && running_max && gamma > after) {
    has_candidate = 1;
    cand_s = s;
    cand_gamma = gamma;
    cand_step = update->ntimestep;
  }
  if (has_candidate && gamma >= cand_gamma + span) stood = 1;
}

double FixYieldPeak::compute_vector(int i)
{
  switch (i) {
    case 0: return stood;
    case 1: return has_candidate ? static_cast<double>(cand_step) : -1.0;
    case 2: return has_candidate ? cand_s : NAN;
    default: return has_candidate ? cand_gamma : NAN;
  }
}

void FixYieldPeak::write_restart(FILE *fp)
{
  const double list[RESTART_VALUES] = {RESTART_TAG, static_cast<double>(nevery), span, after,
                                       static_cast<double>(nsamples), smax, static_cast<double>(has_candidate),
                                       cand_s, cand_gamma, static_cast<double>(cand_step),
                                       static_cast<double>(stood)};
  const int size = RESTART_VALUES * sizeof(double);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), RESTART_VALUES, fp);
}

void FixYieldPeak::restart(char *buf)
{
  const auto *list = reinterpret_cast<const double *>(buf);
  if (list[0] != RESTART_TAG)
    error->all(FLERR, "Fix yield/peak {}: the restart file's record is not one of this version", id);
  const double given[3] = {static_cast<double>(nevery), span, after};
  const char *names[3] = {"N", "span", "after"};
  for (int k = 0; k < 3; k++)
    if (list[1 + k] != given[k])
      error->all(FLERR,
                 "Fix yield/peak {}: {} = {} differs from {} in the restart file (a resumed rule keeps its "
                 "parameters)", id, names[k], given[k], list[1 + k]);
  nsamples = static_cast<int>(list[4]);
  smax = list[5];
  has_candidate = static_cast<int>(list[6]);
  cand_s = list[7];
  cand_gamma = list[8];
  cand_step = static_cast<bigint>(list[9]);
  stood = static_cast<int>(list[10]);
}
