// Registers the plugin's styles with LAMMPS ("plugin load dislocationplugin.so").

#include "lammpsplugin.h"
#include "version.h"

#include <cstring>

#include "compute_coord_mean.h"
#include "compute_dislocation_core.h"
#include "compute_stress_wall.h"
#include "fix_dislocation_lattice.h"
#include "fix_stress_wall_store.h"
#include "pair_granular_hmt.h"

using namespace LAMMPS_NS;

namespace {
template <class T> Fix *fix_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new T(lmp, argc, argv);
}
template <class T> Pair *pair_creator(LAMMPS *lmp)
{
  return new T(lmp);
}
template <class T> Compute *compute_creator(LAMMPS *lmp, int argc, char **argv)
{
  return new T(lmp, argc, argv);
}

void add(lammpsplugin_regfunc reg, void *lmp, void *handle, const char *style, const char *name,
         const char *info, void *creator)
{
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.style = style;
  plugin.name = name;
  plugin.info = info;
  plugin.author = "lammps-dislocation-glide project";
  if (strcmp(style, "pair") == 0)
    plugin.creator.v1 = (lammpsplugin_factory1 *) creator;    // pair styles: constructor(lmp) only
  else
    plugin.creator.v2 = (lammpsplugin_factory2 *) creator;
  plugin.handle = handle;
  (*reg)(&plugin, lmp);
}
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = (lammpsplugin_regfunc) regfunc;
  add(reg, lmp, handle, "fix", "dislocation/lattice", "dislocated hexagonal bicrystal between wall rows",
      (void *) &fix_creator<FixDislocationLattice>);
  add(reg, lmp, handle, "fix", "STRESS/WALL/STORE", "internal: wall forces for compute stress/wall",
      (void *) &fix_creator<FixStressWallStore>);
  add(reg, lmp, handle, "compute", "coord/mean", "contacts per particle and their group mean",
      (void *) &compute_creator<ComputeCoordMean>);
  add(reg, lmp, handle, "compute", "dislocation/core", "position, width and defect count of the dislocation core",
      (void *) &compute_creator<ComputeDislocationCore>);
  add(reg, lmp, handle, "compute", "stress/wall", "shear and normal stress on two wall groups",
      (void *) &compute_creator<ComputeStressWall>);
  add(reg, lmp, handle, "pair", "granular/hmt", "Hertz-Mindlin-Tsuji-Coulomb granular contacts, one material, 2d",
      (void *) &pair_creator<PairGranularHMT>);
}
