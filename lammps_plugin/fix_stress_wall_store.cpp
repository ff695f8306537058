#include "fix_stress_wall_store.h"

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "lammps_compat.h"
#include "memory.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

// arguments: ID all STRESS/WALL/STORE bottom-group top-group
FixStressWallStore::FixStressWallStore(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), wall_force{0.0, 0.0, 0.0, 0.0}, stored_step(-1), owner(nullptr), nmax(0), fxy(nullptr)
{
  if (narg != 5) error->all(FLERR, "Illegal fix STRESS/WALL/STORE command (internal to compute stress/wall)");
  const int ibottom = group->find(arg[3]);
  const int itop = group->find(arg[4]);
  if (ibottom < 0 || itop < 0) error->all(FLERR, "Fix STRESS/WALL/STORE: wall group not found");
  bottombit = group->bitmask[ibottom];
  topbit = group->bitmask[itop];
  comm_reverse = 2;
}

FixStressWallStore::~FixStressWallStore()
{
  memory->destroy(fxy);
}

int FixStressWallStore::setmask()
{
  return PRE_REVERSE;
}

// the setup of every run sums (its first step may be read by a print after a run 0)
void FixStressWallStore::setup_pre_reverse(int /*eflag*/, int /*vflag*/)
{
  sum_wall_forces();
}

// Inside a run only the steps the compute is scheduled for are summed: the copy and the extra reverse
// communication below cost about a tenth of a step (docs/accuracy-vs-cost.md). A compute invoked on a step
// nobody announced finds stored_step behind and stops with an error.
void FixStressWallStore::pre_reverse(int /*eflag*/, int /*vflag*/)
{
  if (owner == nullptr || owner->matchstep(update->ntimestep)) sum_wall_forces();
}

// Called before LAMMPS sums the ghost atoms' forces into their owners (with newton on). A copy of (fx, fy)
// is summed here with the same reverse communication (same swaps, same order of additions), so the sums
// equal, bit for bit, those of atom->f after the reverse communication, before any fix's post_force.
void FixStressWallStore::sum_wall_forces()
{
  const double *const *f = atom->f;
  const int nlocal = atom->nlocal;
  const int nall = nlocal + (force->newton ? atom->nghost : 0);
  if (atom->nmax > nmax) {
    memory->destroy(fxy);
    nmax = atom->nmax;
    memory->create(fxy, nmax, 2, "stress/wall/store:fxy");
  }
  for (int i = 0; i < nall; i++) {
    fxy[i][0] = f[i][0];
    fxy[i][1] = f[i][1];
  }
  if (force->newton) Compat::reverse_comm(comm, this, 2);

  const int *mask = atom->mask;
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & bottombit) {
      sum[0] += fxy[i][0];
      sum[1] += fxy[i][1];
    } else if (mask[i] & topbit) {
      sum[2] += fxy[i][0];
      sum[3] += fxy[i][1];
    }
  }
  for (int k = 0; k < 4; k++) wall_force[k] = sum[k];
  stored_step = update->ntimestep;
}

int FixStressWallStore::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  for (int i = first; i < first + n; i++) {
    buf[m++] = fxy[i][0];
    buf[m++] = fxy[i][1];
  }
  return m;
}

void FixStressWallStore::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) {
    const int j = list[i];
    fxy[j][0] += buf[m++];
    fxy[j][1] += buf[m++];
  }
}

double FixStressWallStore::memory_usage()
{
  return 2.0 * nmax * sizeof(double);
}
