/* ----------------------------------------------------------------------
   pair granular/hmt's lifecycle before stock pair granular's 2023 rewrite
   (see the header): the same fix IDs and history layout as stock's there
------------------------------------------------------------------------- */

#include "pair_granular_hmt_base.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "math_special.h"
#include "memory.h"
#include "modify.h"
#include "neigh_request.h"
#include "neighbor.h"

using namespace LAMMPS_NS;

namespace {
// fix IDs of stock pair granular 29Sep2021
const char *const HISTORY_ID = "NEIGH_HISTORY_GRANULAR";
const char *const DUMMY_ID = "NEIGH_HISTORY_GRANULAR_DUMMY";

// Tsuji's damping coefficient alpha(e) (Tsuji et al. 1992 fit), summed as stock does here
double tsuji_alpha(double e)
{
  using MathSpecial::cube;
  using MathSpecial::powint;
  using MathSpecial::square;
  return 1.2728 - 4.2783 * e + 11.087 * square(e) - 22.348 * cube(e) + 27.467 * powint(e, 4) -
      18.022 * powint(e, 5) + 4.8218 * powint(e, 6);
}
}    // namespace

PairGranularHMTBase::PairGranularHMTBase(LAMMPS *lmp) :
    Pair(lmp), kn(0.0), kt(0.0), damp_coeff(0.0), friction(0.0), fix_history(nullptr), youngs(0.0),
    restitution(0.0), poisson(0.0), maxrad(nullptr)
{
  single_enable = 0;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;

  // placeholder for the history fix, replaced in init_lifecycle(): keeps that fix at
  // the position of the pair_style command in the fix list (as stock does)
  modify->add_fix(std::string(DUMMY_ID) + " all DUMMY");
}

PairGranularHMTBase::~PairGranularHMTBase()
{
  const char *id = fix_history ? HISTORY_ID : DUMMY_ID;
  if (modify->find_fix(id) >= 0) modify->delete_fix(id);

  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    delete[] maxrad;
  }
}

void PairGranularHMTBase::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  memory->create(setflag, n + 1, n + 1, "pair:setflag");
  memory->create(cutsq, n + 1, n + 1, "pair:cutsq");
  for (int i = 1; i <= n; i++)
    for (int j = i; j <= n; j++) setflag[i][j] = 0;
  maxrad = new double[n + 1];
  for (int i = 0; i <= n; i++) maxrad[i] = 0.0;
}

void PairGranularHMTBase::set_material(double E, double e, double nu, double mu)
{
  if (!allocated) allocate();
  youngs = E;
  restitution = e;
  poisson = nu;
  friction = mu;
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) setflag[i][j] = 1;
}

void PairGranularHMTBase::init_lifecycle(const std::string & /*restart_id*/)
{
  // one material: the same coefficients for every pair, evaluated as stock does
  kn = 4.0 / 3.0 * (1.0 / ((1.0 - poisson * poisson) / youngs + (1.0 - poisson * poisson) / youngs));
  const double gi = 2.0 * (2.0 - poisson) * (1.0 + poisson) / youngs;
  kt = 8.0 * (1.0 / (gi + gi));
  damp_coeff = tsuji_alpha(restitution);

  // radius-sized half list; contacts flagged for the history fix
  const int irequest = neighbor->request(this, instance_me);
  neighbor->requests[irequest]->size = 1;
  neighbor->requests[irequest]->history = 1;

  // on the first init, the history fix takes the place of the dummy
  if (fix_history == nullptr) {
    fix_history = dynamic_cast<FixNeighHistory *>(modify->replace_fix(
        DUMMY_ID, std::string(HISTORY_ID) + " all NEIGH_HISTORY " + std::to_string(SIZE_HISTORY), 1));
    fix_history->pair = this;
  }
  const int ifix = modify->find_fix(HISTORY_ID);
  if (ifix < 0) error->all(FLERR, "Pair granular/hmt: could not find its fix {}", HISTORY_ID);
  fix_history = dynamic_cast<FixNeighHistory *>(modify->fix[ifix]);

  // per-type largest radius, for the type-pair cutoffs (as stock)
  const int ntypes = atom->ntypes;
  auto onerad = new double[ntypes + 1];
  for (int i = 0; i <= ntypes; i++) onerad[i] = 0.0;
  const double *radius = atom->radius;
  const int *type = atom->type;
  for (int i = 0; i < atom->nlocal; i++) onerad[type[i]] = MAX(onerad[type[i]], radius[i]);
  MPI_Allreduce(&onerad[1], &maxrad[1], ntypes, MPI_DOUBLE, MPI_MAX, world);
  delete[] onerad;
}

double PairGranularHMTBase::init_one(int i, int j)
{
  if (setflag[i][j] == 0) error->all(FLERR, "Pair granular/hmt: pair_coeff * * E e nu mu is not set");

  // cutoff = largest contact distance of the two types; types without atoms
  // (yet) get the largest one of any types, so they do not shrink the bins
  if (maxrad[i] > 0.0 && maxrad[j] > 0.0) return maxrad[i] + maxrad[j];
  double cutmax = 0.0;
  for (int k = 1; k <= atom->ntypes; k++) cutmax = MAX(cutmax, 2.0 * maxrad[k]);
  return cutmax;
}

double PairGranularHMTBase::atom2cut(int i)
{
  return 2.0 * atom->radius[i];
}

double PairGranularHMTBase::radii2cut(double r1, double r2)
{
  return r1 + r2;
}

// restart: the material (the history is written by the fix)
void PairGranularHMTBase::write_restart(FILE *fp)
{
  const double material[4] = {youngs, restitution, poisson, friction};
  fwrite(material, sizeof(double), 4, fp);
}

void PairGranularHMTBase::read_restart(FILE *fp)
{
  double material[4];
  if (comm->me == 0) utils::sfread(FLERR, material, sizeof(double), 4, fp, nullptr, error);
  MPI_Bcast(material, 4, MPI_DOUBLE, 0, world);
  set_material(material[0], material[1], material[2], material[3]);
}

double PairGranularHMTBase::memory_usage()
{
  return (double) (atom->ntypes + 1) * sizeof(double);
}
