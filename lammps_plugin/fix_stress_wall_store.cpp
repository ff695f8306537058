#include "fix_stress_wall_store.h"

#include "atom.h"
#include "error.h"
#include "group.h"
#include "update.h"

using namespace LAMMPS_NS;
using namespace FixConst;

// arguments: ID all STRESS/WALL/STORE bottom-group top-group
FixStressWallStore::FixStressWallStore(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), wall_force{0.0, 0.0, 0.0, 0.0}, stored_step(-1)
{
  if (narg != 5) error->all(FLERR, "Illegal fix STRESS/WALL/STORE command (internal to compute stress/wall)");
  const int ibottom = group->find(arg[3]);
  const int itop = group->find(arg[4]);
  if (ibottom < 0 || itop < 0) error->all(FLERR, "Fix STRESS/WALL/STORE: wall group not found");
  bottombit = group->bitmask[ibottom];
  topbit = group->bitmask[itop];
}

int FixStressWallStore::setmask()
{
  return POST_FORCE;
}

void FixStressWallStore::setup(int vflag)
{
  post_force(vflag);
}

void FixStressWallStore::post_force(int /*vflag*/)
{
  const double *const *f = atom->f;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  double sum[4] = {0.0, 0.0, 0.0, 0.0};
  for (int i = 0; i < nlocal; i++) {
    if (mask[i] & bottombit) {
      sum[0] += f[i][0];
      sum[1] += f[i][1];
    } else if (mask[i] & topbit) {
      sum[2] += f[i][0];
      sum[3] += f[i][1];
    }
  }
  for (int k = 0; k < 4; k++) wall_force[k] = sum[k];
  stored_step = update->ntimestep;
}
