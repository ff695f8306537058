/* ----------------------------------------------------------------------
   compute dislocation/core

   The core is where the two crystals are out of registry: particles of the
   two rows next to the interface lose contacts there. The rule (defect
   particles near the interface line, clustered along the periodic x) is in
   dislocation_core_rule.h, free of LAMMPS so that it is tested on its own
   against analysis/measures/core.py; this file feeds it and keeps state:

   - gathering: the wall rows' y sums are reduced over all ranks; each rank
     selects its defect particles, and their positions (a few tens) are
     gathered on every rank and sorted, so every rank computes the same
     result whatever the domain decomposition;
   - unwrapping: each evaluation adds the minimum-image change of the wrapped
     position since the previous evaluation that found a core, so it is
     continuous as long as the core moves less than L/2 between evaluations.
     That state lives in an internal global fix STORE (STORE/GLOBAL since
     2022), so it survives a restart file (when this compute is defined again
     with the same ID after read_restart).
     With no defect in the band, x and width are NaN and the counts 0; the
     next core found continues the unwrapping from the last one.

   Defaults: a = L / (atoms in the bottom wall group), band = sqrt(3)/2 a (one
   row pitch), gap = 3 a.
------------------------------------------------------------------------- */

#include "compute_dislocation_core.h"

#include "dislocation_core_rule.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <cmath>

using namespace LAMMPS_NS;

namespace {
constexpr int NVALUES = 5;

// {have_previous, previous wrapped x, unwrapped x} in the store
enum { HAVE_PREV = 0, PREV_X = 1, UNWRAPPED_X = 2, NSTORE = 3 };
}    // namespace

ComputeDislocationCore::ComputeDislocationCore(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), ibottom(-1), itop(-1), band_arg(-1.0), gap_arg(-1.0), band(0.0), gap(0.0),
    spacing(0.0), ideal(6), coord(nullptr), store(nullptr)
{
  if (narg < 6)
    error->all(FLERR, "Illegal compute dislocation/core command: expected 'compute ID group dislocation/core "
               "coord-ID bottom-group top-group [band B] [gap G] [ideal Z]'");
  id_coord = arg[3];
  ibottom = group->find(arg[4]);
  if (ibottom < 0) error->all(FLERR, "Compute dislocation/core: bottom wall group {} does not exist", arg[4]);
  itop = group->find(arg[5]);
  if (itop < 0) error->all(FLERR, "Compute dislocation/core: top wall group {} does not exist", arg[5]);
  if (ibottom == itop) error->all(FLERR, "Compute dislocation/core: bottom and top wall groups must differ");

  int iarg = 6;
  while (iarg < narg) {
    if (iarg + 2 > narg) error->all(FLERR, "Compute dislocation/core: keyword {} needs a value", arg[iarg]);
    const std::string key = arg[iarg], value = arg[iarg + 1];
    if (key == "band" || key == "gap") {
      if (!utils::is_double(value))
        error->all(FLERR, "Compute dislocation/core: {} value '{}' is not a number", key, value);
      const double v = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(v > 0.0)) error->all(FLERR, "Compute dislocation/core: {} {} must be > 0", key, value);
      (key == "band" ? band_arg : gap_arg) = v;
    } else if (key == "ideal") {
      if (!utils::is_integer(value))
        error->all(FLERR, "Compute dislocation/core: ideal value '{}' is not an integer", value);
      ideal = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      if (ideal < 1) error->all(FLERR, "Compute dislocation/core: ideal {} must be >= 1", value);
    } else
      error->all(FLERR, "Compute dislocation/core: unknown keyword '{}'", arg[iarg]);
    iarg += 2;
  }
  if (domain->dimension != 2) error->all(FLERR, "Compute dislocation/core requires dimension 2");
  if (!domain->xperiodic) error->all(FLERR, "Compute dislocation/core requires a periodic x boundary");
  if (domain->triclinic) error->all(FLERR, "Compute dislocation/core requires an orthogonal box");

  vector_flag = 1;
  size_vector = NVALUES;
  extvector = 0;
  vector = new double[size_vector];
  for (int k = 0; k < size_vector; k++) vector[k] = 0.0;

  // the unwrapping state; a fix STORE of the same ID read from a restart file gets its values back
  id_store = std::string(id) + "_STORE";
  store = dynamic_cast<Compat::FixStoreGlobal *>(
      modify->add_fix(id_store + " all " + Compat::store_global_style(NSTORE, 1)));
  if (store == nullptr) error->all(FLERR, "Compute dislocation/core: could not create its internal fix STORE");
}

ComputeDislocationCore::~ComputeDislocationCore()
{
  if (modify->nfix && modify->find_fix(id_store) >= 0) modify->delete_fix(id_store);
  delete[] vector;
}

void ComputeDislocationCore::init()
{
  const int icoord = modify->find_compute(id_coord);
  if (icoord < 0) error->all(FLERR, "Compute dislocation/core: coordination compute {} does not exist", id_coord);
  coord = modify->compute[icoord];
  if (!coord->peratom_flag || coord->size_peratom_cols != 0)
    error->all(FLERR, "Compute dislocation/core: compute {} does not compute a per-atom vector", id_coord);

  const int istore = modify->find_fix(id_store);
  if (istore < 0) error->all(FLERR, "Compute dislocation/core: its internal fix {} was deleted", id_store);
  store = dynamic_cast<Compat::FixStoreGlobal *>(modify->fix[istore]);
  if (store == nullptr || store->vstore == nullptr)
    error->all(FLERR, "Compute dislocation/core: fix {} is not its internal fix STORE", id_store);

  const bigint nbottom = group->count(ibottom);
  if (nbottom == 0)
    error->all(FLERR, "Compute dislocation/core: bottom wall group {} has no atoms (it sets the lattice "
               "spacing L/N)", group->names[ibottom]);
  if (group->count(itop) == 0)
    error->all(FLERR, "Compute dislocation/core: top wall group {} has no atoms", group->names[itop]);
  spacing = domain->xprd / (double) nbottom;
  band = band_arg > 0.0 ? band_arg : DislocationCoreRule::default_band(spacing);
  gap = gap_arg > 0.0 ? gap_arg : DislocationCoreRule::default_gap(spacing);
}

void ComputeDislocationCore::compute_vector()
{
  invoked_vector = update->ntimestep;

  if (!(coord->invoked_flag & Compute::INVOKED_PERATOM)) {
    coord->compute_peratom();
    coord->invoked_flag |= Compute::INVOKED_PERATOM;
  }

  gather_defects(interface_y());
  const DislocationCoreRule::Core core = DislocationCoreRule::find_core(all_x, domain->xprd, gap);
  // no core (x NaN) leaves the unwrapping state as it was
  vector[0] = core.ndefects > 0 ? unwrap(domain->boxlo[0] + core.x) : core.x;
  vector[1] = core.width;
  vector[2] = core.ndefects;
  vector[3] = core.ncore;
  vector[4] = core.nclusters;
}

/* ----------------------------------------------------------------------
   interface line y_int over all ranks
------------------------------------------------------------------------- */

double ComputeDislocationCore::interface_y()
{
  const double *const *x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int bottombit = group->bitmask[ibottom], topbit = group->bitmask[itop];

  double wsum[4] = {0.0, 0.0, 0.0, 0.0}, wall[4];
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & bottombit) {
      wsum[0] += x[i][1];
      wsum[1] += 1.0;
    }
    if (mask[i] & topbit) {
      wsum[2] += x[i][1];
      wsum[3] += 1.0;
    }
  }
  MPI_Allreduce(wsum, wall, 4, MPI_DOUBLE, MPI_SUM, world);
  if (wall[1] == 0.0 || wall[3] == 0.0)
    error->all(FLERR, "Compute dislocation/core: a wall group has no atoms");
  return DislocationCoreRule::interface_y(wall);
}

/* ----------------------------------------------------------------------
   all_x = the wrapped x of every rank's defect particles, sorted, so that
   every rank holds the same list in the same order
------------------------------------------------------------------------- */

void ComputeDislocationCore::gather_defects(double y_int)
{
  local_x.clear();
  DislocationCoreRule::select_defects(atom->nlocal, atom->x, atom->mask, groupbit, coord->vector_atom, y_int,
                                      band, ideal, domain->boxlo[0], domain->xprd, local_x);

  int nme = (int) local_x.size();
  counts.resize(comm->nprocs);
  displs.resize(comm->nprocs);
  MPI_Allgather(&nme, 1, MPI_INT, counts.data(), 1, MPI_INT, world);
  int n = 0;
  for (int p = 0; p < comm->nprocs; p++) {
    displs[p] = n;
    n += counts[p];
  }
  all_x.resize(n > 0 ? n : 1);
  MPI_Allgatherv(local_x.data(), nme, MPI_DOUBLE, all_x.data(), counts.data(), displs.data(), MPI_DOUBLE, world);
  all_x.resize(n);
  std::sort(all_x.begin(), all_x.end());
}

/* ----------------------------------------------------------------------
   unwrapped x for a core found at xwrapped, advancing the stored state
------------------------------------------------------------------------- */

double ComputeDislocationCore::unwrap(double xwrapped)
{
  double *state = store->vstore;
  if (state[HAVE_PREV] == 0.0) {
    state[UNWRAPPED_X] = xwrapped;
  } else {
    double dx = xwrapped - state[PREV_X];
    dx -= domain->xprd * std::round(dx / domain->xprd);
    state[UNWRAPPED_X] += dx;
  }
  state[HAVE_PREV] = 1.0;
  state[PREV_X] = xwrapped;
  return state[UNWRAPPED_X];
}
