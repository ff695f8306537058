/* ----------------------------------------------------------------------
   compute stress/wall

   vector = {sigma_xy, sigma_yy} of the top wall, then of the bottom wall:
   the net pair force F on a wall's atoms over the area L*thickness, divided by
   the modulus. Forces between atoms of the same wall cancel in the sum, so F
   is the force the other particles exert on the wall. Signs: compressive
   sigma_yy > 0; sigma_xy > 0 when the medium resists the top wall moving in +x:
     top:    sigma_xy = -Fx/A,  sigma_yy = +Fy/A
     bottom: sigma_xy = +Fx/A,  sigma_yy = -Fy/A
   The forces are summed by an internal fix (STRESS/WALL/STORE) at the
   pre_reverse stage, before any fix acts in post_force, so constraints on the
   walls (setforce, aveforce, move) do not hide them wherever they are defined.
   The compute's group must be all: the walls are the two group arguments.
------------------------------------------------------------------------- */

#include "compute_stress_wall.h"

#include "atom.h"
#include "domain.h"
#include "error.h"
#include "fix_stress_wall_store.h"
#include "group.h"
#include "modify.h"
#include "update.h"

#include <cstring>

using namespace LAMMPS_NS;

ComputeStressWall::ComputeStressWall(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), thickness(0.0), modulus(1.0), store(nullptr)
{
  if (narg < 7)
    error->all(FLERR, "Illegal compute stress/wall command: expected "
               "'compute ID all stress/wall bottom-group top-group thickness d [modulus E]'");
  if (igroup != group->find("all"))
    error->all(FLERR, "Compute stress/wall: its group must be all, not {} (the walls are its two group "
               "arguments)", arg[1]);
  if (group->find(arg[3]) < 0) error->all(FLERR, "Compute stress/wall: bottom wall group {} does not exist", arg[3]);
  if (group->find(arg[4]) < 0) error->all(FLERR, "Compute stress/wall: top wall group {} does not exist", arg[4]);
  if (strcmp(arg[3], arg[4]) == 0) error->all(FLERR, "Compute stress/wall: bottom and top wall groups must differ");

  int iarg = 5;
  while (iarg < narg) {
    if (iarg + 2 > narg) error->all(FLERR, "Compute stress/wall: keyword {} needs a value", arg[iarg]);
    if (strcmp(arg[iarg], "thickness") == 0) {
      thickness = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(thickness > 0.0)) error->all(FLERR, "Compute stress/wall: thickness {} must be > 0", thickness);
    } else if (strcmp(arg[iarg], "modulus") == 0) {
      modulus = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (!(modulus > 0.0)) error->all(FLERR, "Compute stress/wall: modulus {} must be > 0", modulus);
    } else
      error->all(FLERR, "Compute stress/wall: unknown keyword '{}'", arg[iarg]);
    iarg += 2;
  }
  if (thickness == 0.0) error->all(FLERR, "Compute stress/wall: keyword 'thickness' is required");
  if (domain->dimension != 2) error->all(FLERR, "Compute stress/wall requires dimension 2");
  if (!domain->xperiodic) error->all(FLERR, "Compute stress/wall requires a periodic x boundary");

  vector_flag = 1;
  size_vector = 4;
  timeflag = 1;    // the store sums the wall forces only on the steps this compute is scheduled for
  extvector = 0;
  vector = new double[size_vector];

  id_bottom = arg[3];
  id_top = arg[4];
  id_store = std::string(id) + "_STORE";
  modify->add_fix(id_store + " all STRESS/WALL/STORE " + arg[3] + " " + arg[4]);
  store = find_store();
  store->owner = this;
}

// the internal fix under id_store; an error if it was deleted or another fix took its ID
FixStressWallStore *ComputeStressWall::find_store()
{
  const int istore = modify->find_fix(id_store);
  if (istore < 0) error->all(FLERR, "Compute stress/wall: its internal fix {} was deleted", id_store);
  auto found = dynamic_cast<FixStressWallStore *>(modify->fix[istore]);
  if (found == nullptr)
    error->all(FLERR, "Compute stress/wall: fix {} is a fix {}, not its internal STRESS/WALL/STORE fix",
               id_store, modify->fix[istore]->style);
  return found;
}

ComputeStressWall::~ComputeStressWall()
{
  if (modify->nfix && modify->find_fix(id_store) >= 0) modify->delete_fix(id_store);
  delete[] vector;
}

void ComputeStressWall::init()
{
  store = find_store();
  store->owner = this;

  // an atom in both walls would be summed into one of them only
  const int bottombit = group->bitmask[group->find(id_bottom)];
  const int topbit = group->bitmask[group->find(id_top)];
  bigint nboth_local = 0, nboth = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & bottombit) && (atom->mask[i] & topbit)) nboth_local++;
  MPI_Allreduce(&nboth_local, &nboth, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (nboth > 0)
    error->all(FLERR, "Compute stress/wall: {} atoms belong to both wall groups {} and {}", nboth, id_bottom,
               id_top);
}

void ComputeStressWall::compute_vector()
{
  invoked_vector = update->ntimestep;
  store = find_store();    // the fix may have been replaced since init (a compute invoked between runs)
  if (store->stored_step != update->ntimestep)
    error->all(FLERR, "Compute stress/wall: no wall forces stored on step {} (invoke it during a run, from "
               "a command that schedules its computes: thermo, dump, fix print, fix halt, fix ave/*, ...)",
               update->ntimestep);

  double force[4];
  MPI_Allreduce(store->wall_force, force, 4, MPI_DOUBLE, MPI_SUM, world);
  const double scale = 1.0 / (domain->xprd * thickness * modulus);
  vector[0] = -force[2] * scale;    // top sigma_xy
  vector[1] = force[3] * scale;     // top sigma_yy
  vector[2] = force[0] * scale;     // bottom sigma_xy
  vector[3] = -force[1] * scale;    // bottom sigma_yy
}
