// Registers the plugin's styles with LAMMPS ("plugin load dislocationplugin.so"), makes the output of this
// LAMMPS instance line-buffered so that its error messages are not lost (see make_output_line_buffered), and
// defines two string variables a deck can record (inputs/include/params.lmp writes them to params.json):
// dislocation_plugin_version (the project's VERSION) and lammps_version (the running LAMMPS, e.g. "4 Jul 2026").

#include "lammps.h"
#include "input.h"
#include "lammpsplugin.h"
#include "universe.h"
#include "variable.h"
#include "version.h"

#include <cstdio>
#include <cstring>
#include <string>

#include "compute_coord_mean.h"
#include "compute_dislocation_core.h"
#include "compute_stress_wall.h"
#include "fix_dislocation_lattice.h"
#include "fix_move_ramp.h"
#include "fix_nve_sphere_2d.h"
#include "fix_stress_wall_store.h"
#include "fix_yield_drop.h"
#include "fix_yield_peak.h"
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

// LAMMPS 29Sep2021 prints an error (Error::one, Error::all) to the screen and the log file and then, for an
// error on one rank or in a multi-partition run, calls MPI_Abort, which ends the processes without flushing
// their stdio buffers. Redirected to a file, stdout is block-buffered, and so are the log files: the message
// never reaches them, and only Open MPI's MPI_ABORT banner is seen. Line-buffered, each message line is
// written out as it is printed. Applies to the files open when the plugin is loaded (the deck loads it right
// after its `log` command); a later `log` command opens a fully buffered file again.
void line_buffered(FILE *fp)
{
  if (fp != nullptr) setvbuf(fp, nullptr, _IOLBF, BUFSIZ);
}

void make_output_line_buffered(LAMMPS *lmp)
{
  line_buffered(stdout);
  line_buffered(lmp->screen);
  line_buffered(lmp->logfile);
  if (lmp->universe != nullptr) {
    line_buffered(lmp->universe->uscreen);
    line_buffered(lmp->universe->ulogfile);
  }
}
// LAMMPS has no formula for its own version, and a deck none for a plugin's: both as string variables (a
// string variable may be redefined, so loading the plugin again, or a user's own definition first, is no error)
void define_version_variables(LAMMPS *lmp)
{
  Variable *variable = lmp->input->variable;
  variable->set(std::string("dislocation_plugin_version string ") + DISLOCATION_PLUGIN_VERSION);
  variable->set(std::string("lammps_version string \"") + lmp->version + "\"");
}
}    // namespace

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  auto reg = (lammpsplugin_regfunc) regfunc;
  make_output_line_buffered(static_cast<LAMMPS *>(lmp));
  define_version_variables(static_cast<LAMMPS *>(lmp));
  add(reg, lmp, handle, "fix", "dislocation/lattice", "dislocated hexagonal bicrystal between wall rows",
      (void *) &fix_creator<FixDislocationLattice>);
  add(reg, lmp, handle, "fix", "move/ramp", "rigid x motion with a smooth start ramp and turn (fix move variable's)",
      (void *) &fix_creator<FixMoveRamp>);
  add(reg, lmp, handle, "fix", "nve/sphere/2d", "in-plane velocity-Verlet for spheres in 2d (x, y, omega_z)",
      (void *) &fix_creator<FixNVESphere2D>);
  add(reg, lmp, handle, "fix", "yield/drop", "the decks' yield stop rule, its state kept in restart files",
      (void *) &fix_creator<FixYieldDrop>);
  add(reg, lmp, handle, "fix", "yield/peak", "the decks' glide-peak stop: a maximum that stood a span of strain",
      (void *) &fix_creator<FixYieldPeak>);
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
