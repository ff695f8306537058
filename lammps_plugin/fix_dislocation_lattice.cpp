/* ----------------------------------------------------------------------
   fix dislocation/lattice

   Geometry (paper, Method paragraph 5 and Table 1), a = alpha*d, h = sqrt(3)/2*a:
     rows 0 .. Ny/2-1   lower crystal, Nx per row, spacing a, row pitch h
     rows Ny/2 .. Ny-1  upper crystal, Nx+1 per row, both lattice vectors scaled
                        by Nx/(Nx+1) (control crystal: Nx per row, unscaled)
   Row 0 is the bottom wall, row Ny-1 the top wall. Box: L = Nx*a, H = (Ny+1)*h.
   Placement choices the paper leaves open (see docs/fix_dislocation_lattice.md):
     - wall rows sit one pitch h inside the box: y = h and y = Ny*h, so the
       wall-to-wall distance is that of a perfect Ny-row crystal of pitch h;
     - the upper crystal hangs from the top wall row, so the gap at the
       interface is (Ny/2)*h - (Ny/2-1)*h' >= h;
     - column c of row r sits at x = (c + 1/4 + (r%2)/2) * spacing: the two
       crystals are in hexagonal registry at x = 0 (and L), the misfit grows
       along x and reaches half a spacing at x = L/2, where the core forms.
------------------------------------------------------------------------- */

#include "fix_dislocation_lattice.h"
#include "parameter_ranges.h"

#include "atom.h"
#include "atom_vec.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "group.h"
#include "math_const.h"
#include "memory.h"
#include "modify.h"

#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace FixConst;
using MathConst::MY_PI;

static constexpr int NCOLS = 5;          // crystal, row, column, x0, y0
static constexpr int NRESTART = 9;       // global restart record length
static constexpr double BOXTOL = 1.0e-9; // relative tolerance of the box check

FixDislocationLattice::FixDislocationLattice(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), attached(false), sites(nullptr)
{
  if (narg < 8) error->all(FLERR, "Illegal fix dislocation/lattice command: expected "
                           "'fix ID all dislocation/lattice Nx Ny alpha d rho [keyword value ...]'");

  nx = utils::inumeric(FLERR, arg[3], false, lmp);
  ny = utils::inumeric(FLERR, arg[4], false, lmp);
  alpha = utils::numeric(FLERR, arg[5], false, lmp);
  diameter = utils::numeric(FLERR, arg[6], false, lmp);
  density = utils::numeric(FLERR, arg[7], false, lmp);
  dislocation = 1;
  type_bulk = 1;
  type_bottom = 2;
  type_top = 3;

  int iarg = 8;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "dislocation") == 0) {
      if (iarg + 2 > narg) error->all(FLERR, "Fix dislocation/lattice: keyword 'dislocation' needs yes or no");
      if (strcmp(arg[iarg + 1], "yes") == 0) dislocation = 1;
      else if (strcmp(arg[iarg + 1], "no") == 0) dislocation = 0;
      else error->all(FLERR, "Fix dislocation/lattice: 'dislocation {}' must be yes or no", arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "types") == 0) {
      if (iarg + 4 > narg) error->all(FLERR, "Fix dislocation/lattice: keyword 'types' needs 3 atom types");
      type_bulk = utils::inumeric(FLERR, arg[iarg + 1], false, lmp);
      type_bottom = utils::inumeric(FLERR, arg[iarg + 2], false, lmp);
      type_top = utils::inumeric(FLERR, arg[iarg + 3], false, lmp);
      iarg += 4;
    } else
      error->all(FLERR, "Fix dislocation/lattice: unknown keyword '{}'", arg[iarg]);
  }

  // the ranges of inputs/parameters.txt, which the decks check too
  using namespace ParameterRanges;
  if (!Nx_ok(nx)) error->all(FLERR, "Fix dislocation/lattice: Nx = {} {}", nx, Nx_rule);
  if (!Ny_ok(ny)) error->all(FLERR, "Fix dislocation/lattice: Ny = {} {}", ny, Ny_rule);
  if (!alpha_ok(alpha))
    error->all(FLERR, "Fix dislocation/lattice: alpha = {} {} (beyond: overlap above 20% of d, or particles "
               "not in contact)", alpha, alpha_rule);
  if (!d_ok(diameter)) error->all(FLERR, "Fix dislocation/lattice: diameter d = {} {}", diameter, d_rule);
  if (!rho_ok(density)) error->all(FLERR, "Fix dislocation/lattice: density rho = {} {}", density, rho_rule);
  const bigint natoms_expected = (bigint) (2 * (bigint) nx + dislocation) * ny / 2;
  if (natoms_expected > MAXTAGINT)
    error->all(FLERR, "Fix dislocation/lattice: {} atoms exceed the atom ID range", natoms_expected);
  for (int t : {type_bulk, type_bottom, type_top})
    if (t < 1 || t > atom->ntypes)
      error->all(FLERR, "Fix dislocation/lattice: atom type {} outside 1..{} of the box", t, atom->ntypes);
  if (type_bulk == type_bottom || type_bulk == type_top || type_bottom == type_top)
    error->all(FLERR, "Fix dislocation/lattice: bulk, bottom and top types must differ");

  check_setup();

  restart_global = 1;
  restart_peratom = 1;
  peratom_flag = 1;
  size_peratom_cols = NCOLS;
  peratom_freq = 1;

  // Atom::add_callback() must run inside the constructor: it takes this fix to be the one being added
  grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);

  attached = restarting();
  if (!attached && atom->natoms > 0)
    error->all(FLERR, "Fix dislocation/lattice: the box already holds {} atoms; "
               "the fix creates all atoms itself", atom->natoms);
}

/* ----------------------------------------------------------------------
   atoms are created once the fix is registered with Modify, so that the
   per-atom callbacks triggered by creating them reach this fix
------------------------------------------------------------------------- */

void FixDislocationLattice::post_constructor()
{
  if (attached) return;    // atoms and bookkeeping come from the restart file

  create_lattice();
  const bigint natoms_expected = (bigint) (2 * (bigint) nx + dislocation) * ny / 2;
  if (atom->natoms != natoms_expected)
    error->all(FLERR, "Fix dislocation/lattice created {} atoms instead of {}", atom->natoms,
               natoms_expected);
}

FixDislocationLattice::~FixDislocationLattice()
{
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  memory->destroy(sites);
}

/* ---------------------------------------------------------------------- */

void FixDislocationLattice::check_setup()
{
  if (strcmp(group->names[igroup], "all") != 0)
    error->all(FLERR, "Fix dislocation/lattice must use group all");
  for (int i = 0; i < modify->nfix; i++) {
    // Modify::add_fix() deletes a fix being replaced (same ID and style) and leaves its slot empty
    if (modify->fix[i] == nullptr)
      error->all(FLERR, "Fix dislocation/lattice is already defined (ID {}); it may be defined once", id);
    if (strcmp(modify->fix[i]->style, style) == 0)
      error->all(FLERR, "Fix dislocation/lattice is already defined (ID {}); it may be defined once",
                 modify->fix[i]->id);
  }
  if (domain->dimension != 2) error->all(FLERR, "Fix dislocation/lattice requires dimension 2");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->omega_flag)
    error->all(FLERR, "Fix dislocation/lattice requires atom style sphere (radius, rmass, omega)");
  if (domain->triclinic) error->all(FLERR, "Fix dislocation/lattice requires an orthogonal box");
  if (!domain->xperiodic) error->all(FLERR, "Fix dislocation/lattice requires a periodic x boundary");
  if (domain->yperiodic)
    error->all(FLERR, "Fix dislocation/lattice requires a non-periodic y boundary (walls are particles)");

  const double a = alpha * diameter;
  const double length = nx * a;
  const double height = (ny + 1) * 0.5 * sqrt(3.0) * a;
  if (fabs(domain->xprd - length) > BOXTOL * length)
    error->all(FLERR, "Fix dislocation/lattice: box width {} differs from L = Nx*alpha*d = {}",
               domain->xprd, length);
  if (fabs(domain->yprd - height) > BOXTOL * height)
    error->all(FLERR, "Fix dislocation/lattice: box height {} differs from H = sqrt(3)*(Ny+1)*alpha*d/2 = {}",
               domain->yprd, height);
}

/* ----------------------------------------------------------------------
   after read_restart the atoms exist and the fix is defined again to take
   back its per-atom data; Modify hands that data over after the constructor
   (setting restart_reset), which init() verifies
------------------------------------------------------------------------- */

bool FixDislocationLattice::restarting() const
{
  return atom->natoms > 0 && modify->nfix_restart_peratom > 0;
}

void FixDislocationLattice::init()
{
  if (attached && !restart_reset)
    error->all(FLERR, "Fix dislocation/lattice {}: the box held atoms but the restart file has no "
               "per-atom data of this fix ID and style", id);
}

int FixDislocationLattice::per_row(int crystal) const
{
  return crystal == 0 ? nx : nx + dislocation;
}

FixDislocationLattice::Site FixDislocationLattice::site_position(int crystal, int row, int column) const
{
  const double a = alpha * diameter;
  const double h = 0.5 * sqrt(3.0) * a;
  const double offset = column + 0.25 + 0.5 * (row % 2);
  if (crystal == 0) return {domain->boxlo[0] + offset * a, domain->boxlo[1] + (row + 1) * h};
  const double scale = dislocation ? (double) nx / (nx + 1) : 1.0;
  const int rows_below_top = ny - 1 - row;
  return {domain->boxlo[0] + offset * (a * scale),
          domain->boxlo[1] + ny * h - rows_below_top * (h * scale)};
}

/* ----------------------------------------------------------------------
   every rank evaluates every site with the same arithmetic and keeps those in
   its sub-box, so ids and positions do not depend on the rank count
------------------------------------------------------------------------- */

void FixDislocationLattice::create_lattice()
{
  atom->nghost = 0;
  atom->avec->clear_bonus();
  const int nlocal_previous = atom->nlocal;
  const double *sublo = domain->sublo;
  const double *subhi = domain->subhi;
  const double radius = 0.5 * diameter;
  const double mass = density * MY_PI * diameter * diameter * diameter / 6.0;

  tagint tag = 0;
  for (int row = 0; row < ny; row++) {
    const int crystal = row < ny / 2 ? 0 : 1;
    const int ncol = per_row(crystal);
    const int type = row == 0 ? type_bottom : (row == ny - 1 ? type_top : type_bulk);
    for (int column = 0; column < ncol; column++) {
      ++tag;
      const Site s = site_position(crystal, row, column);
      if (s.x < sublo[0] || s.x >= subhi[0] || s.y < sublo[1] || s.y >= subhi[1]) continue;
      double xone[3] = {s.x, s.y, 0.0};
      if (xone[2] < sublo[2] || xone[2] >= subhi[2]) continue;
      atom->avec->create_atom(type, xone);
      const int i = atom->nlocal - 1;
      atom->tag[i] = tag;
      atom->radius[i] = radius;
      atom->rmass[i] = mass;
      sites[i][0] = crystal;
      sites[i][1] = row;
      sites[i][2] = column;
      sites[i][3] = s.x;
      sites[i][4] = s.y;
    }
  }

  atom->data_fix_compute_variable(nlocal_previous, atom->nlocal);
  bigint nblocal = atom->nlocal;
  MPI_Allreduce(&nblocal, &atom->natoms, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  atom->tag_check();
  if (atom->map_style != Atom::MAP_NONE) {
    atom->map_init();
    atom->map_set();
  }
  if (comm->me == 0)
    utils::logmesg(lmp, "Fix dislocation/lattice created {} atoms ({} crystal, Nx = {}, Ny = {}, alpha = {})\n",
                   atom->natoms, dislocation ? "dislocated" : "control", nx, ny, alpha);
}

/* ---------------------------------------------------------------------- */

void FixDislocationLattice::grow_arrays(int nmax)
{
  memory->grow(sites, nmax, NCOLS, "dislocation/lattice:sites");
  array_atom = sites;
}

void FixDislocationLattice::copy_arrays(int i, int j, int /*delflag*/)
{
  for (int m = 0; m < NCOLS; m++) sites[j][m] = sites[i][m];
}

int FixDislocationLattice::pack_exchange(int i, double *buf)
{
  for (int m = 0; m < NCOLS; m++) buf[m] = sites[i][m];
  return NCOLS;
}

int FixDislocationLattice::unpack_exchange(int nlocal, double *buf)
{
  for (int m = 0; m < NCOLS; m++) sites[nlocal][m] = buf[m];
  return NCOLS;
}

int FixDislocationLattice::pack_restart(int i, double *buf)
{
  // buf[0] = record length, the convention all fixes share in atom->extra
  buf[0] = NCOLS + 1;
  for (int m = 0; m < NCOLS; m++) buf[m + 1] = sites[i][m];
  return NCOLS + 1;
}

void FixDislocationLattice::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  for (int k = 0; k < NCOLS; k++) sites[nlocal][k] = extra[nlocal][m++];
}

int FixDislocationLattice::size_restart(int /*i*/)
{
  return NCOLS + 1;
}

int FixDislocationLattice::maxsize_restart()
{
  return NCOLS + 1;
}

/* ----------------------------------------------------------------------
   global restart record: the lattice parameters, checked when the fix is
   defined again after read_restart
------------------------------------------------------------------------- */

void FixDislocationLattice::write_restart(FILE *fp)
{
  double list[NRESTART] = {(double) nx, (double) ny, alpha, diameter, density, (double) dislocation,
                           (double) type_bulk, (double) type_bottom, (double) type_top};
  if (comm->me == 0) {
    int size = NRESTART * sizeof(double);
    fwrite(&size, sizeof(int), 1, fp);
    fwrite(list, sizeof(double), NRESTART, fp);
  }
}

void FixDislocationLattice::restart(char *buf)
{
  const double *list = (const double *) buf;
  const double mine[NRESTART] = {(double) nx, (double) ny, alpha, diameter, density, (double) dislocation,
                                 (double) type_bulk, (double) type_bottom, (double) type_top};
  const char *names[NRESTART] = {"Nx", "Ny", "alpha", "d", "rho", "dislocation", "bulk type",
                                 "bottom type", "top type"};
  for (int k = 0; k < NRESTART; k++)
    if (list[k] != mine[k])
      error->all(FLERR, "Fix dislocation/lattice: {} = {} differs from {} in the restart file", names[k],
                 mine[k], list[k]);
}

double FixDislocationLattice::memory_usage()
{
  return (double) atom->nmax * NCOLS * sizeof(double);
}
