/* ----------------------------------------------------------------------
   compute dislocation/core

   The core is where the two crystals are out of registry: particles of the
   two rows next to the interface lose contacts there. The rule (the same as
   analysis/measures/core.py, which is its reference):

   1. defect particles: atoms of the group whose contact number (a per-atom
      vector of another compute, normally coord/mean), rounded, differs from
      `ideal` (6), and whose |y - y_int| <= band; y_int is the midpoint of the
      mean y of the bottom and of the top wall group;
   2. their x, wrapped into [0, L), lie on a circle of circumference L; they
      are split into clusters wherever two neighbours along the circle are
      more than `gap` apart;
   3. the cluster with most particles (ties: the shorter one, then the first
      after the largest cut's circular order) is the core: its position is its
      mean x measured along the arc, its width the arc length from its first to
      its last particle. Defects without any gap ring the box: the circular
      mean of all of them, width L.

   Defaults: a = L / (atoms in the bottom wall group), band = sqrt(3)/2 a (one
   row pitch: the interface rows sit at y_int -/+ h/2), gap = 3 a.

   The position is unwrapped: each evaluation adds the minimum-image change of
   the wrapped position since the previous evaluation that found a core, so it
   is continuous as long as the core moves less than L/2 between evaluations.
   That state lives in an internal global fix STORE (STORE/GLOBAL since 2022),
   so it survives a restart file (when this compute is defined again with the
   same ID after read_restart).
   With no defect in the band, x and width are NaN and the counts 0; the next
   core found continues the unwrapping from the last one.

   The defect positions (a few tens) are gathered on every rank, so every rank
   computes the same result whatever the domain decomposition.
------------------------------------------------------------------------- */

#include "compute_dislocation_core.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

using namespace LAMMPS_NS;

namespace {
constexpr int NVALUES = 5;
constexpr double TWO_PI = 6.283185307179586476925286766559;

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
  band = band_arg > 0.0 ? band_arg : 0.5 * std::sqrt(3.0) * spacing;
  gap = gap_arg > 0.0 ? gap_arg : 3.0 * spacing;
}

void ComputeDislocationCore::compute_vector()
{
  invoked_vector = update->ntimestep;

  if (!(coord->invoked_flag & Compute::INVOKED_PERATOM)) {
    coord->compute_peratom();
    coord->invoked_flag |= Compute::INVOKED_PERATOM;
  }
  const double *z = coord->vector_atom;

  const double *const *x = atom->x;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  const int bottombit = group->bitmask[ibottom], topbit = group->bitmask[itop];

  // interface line: midpoint of the two wall rows' mean y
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
  const double y_int = 0.5 * (wall[0] / wall[1] + wall[2] / wall[3]);

  // defect particles in the band, x wrapped into [0, L)
  const double xlo = domain->boxlo[0], length = domain->xprd;
  local_x.clear();
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;
    if (std::lround(z[i]) == ideal) continue;
    if (std::fabs(x[i][1] - y_int) > band) continue;
    double u = std::fmod(x[i][0] - xlo, length);
    if (u < 0.0) u += length;
    if (u >= length) u -= length;
    local_x.push_back(u);
  }

  // every rank gets all of them (a few tens), in the same order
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

  double *state = store->vstore;
  if (n == 0) {
    vector[0] = vector[1] = std::numeric_limits<double>::quiet_NaN();
    vector[2] = vector[3] = vector[4] = 0.0;
    return;
  }
  const std::vector<double> &u = all_x;

  // cuts: points followed (along the circle) by a gap larger than `gap`; the last gap wraps around
  std::vector<int> cuts;
  for (int k = 0; k < n; k++) {
    const double next = (k + 1 < n) ? u[k + 1] : u[0] + length;
    if (next - u[k] > gap) cuts.push_back(k);
  }

  double xc, width;
  int ncore, nclusters;
  if (cuts.empty()) {
    // a ring around the whole box: no arc to measure along, the circular mean of all
    double s = 0.0, c = 0.0;
    for (int k = 0; k < n; k++) {
      s += std::sin(TWO_PI * u[k] / length);
      c += std::cos(TWO_PI * u[k] / length);
    }
    xc = std::fmod(std::atan2(s / n, c / n) / TWO_PI * length, length);
    if (xc < 0.0) xc += length;
    width = length;
    ncore = n;
    nclusters = 1;
  } else {
    nclusters = (int) cuts.size();
    int best_start = -1, best_size = -1;
    double best_width = 0.0;
    for (int k = 0; k < nclusters; k++) {
      const int start = (cuts[k > 0 ? k - 1 : nclusters - 1] + 1) % n;
      const int end = cuts[k];
      const int size = (end - start + n) % n + 1;
      double w = std::fmod(u[end] - u[start], length);
      if (w < 0.0) w += length;
      if (size > best_size || (size == best_size && w < best_width)) {
        best_start = start;
        best_size = size;
        best_width = w;
      }
    }
    // mean along the arc, unwrapped from the cluster's first particle
    const double x0 = u[best_start];
    double sum = 0.0;
    for (int m = 0; m < best_size; m++) {
      const int k = (best_start + m) % n;
      double d = std::fmod(u[k] - x0, length);
      if (d < 0.0) d += length;
      sum += x0 + d;
    }
    xc = std::fmod(sum / best_size, length);
    if (xc < 0.0) xc += length;
    width = best_width;
    ncore = best_size;
    nclusters = (int) cuts.size();
  }
  const double xwrapped = xlo + xc;

  if (state[HAVE_PREV] == 0.0) {
    state[UNWRAPPED_X] = xwrapped;
  } else {
    double dx = xwrapped - state[PREV_X];
    dx -= length * std::round(dx / length);
    state[UNWRAPPED_X] += dx;
  }
  state[HAVE_PREV] = 1.0;
  state[PREV_X] = xwrapped;

  vector[0] = state[UNWRAPPED_X];
  vector[1] = width;
  vector[2] = n;
  vector[3] = ncore;
  vector[4] = nclusters;
}
