/* ----------------------------------------------------------------------
   compute coord/mean

   A contact is a pair with |r_ij| <= r_i + r_j (the criterion of stock
   compute contact/atom). Every pair is tallied, whatever the group, so a
   particle's count includes contacts with particles outside the group
   (walls); the group only selects whose counts are reported and averaged.

   The pairs come from the pair style's own radius-sized neighbour list
   (pair granular's), which is rebuilt whenever atoms are re-sorted or
   migrate. An occasional list of its own is not safe: LAMMPS 29Sep2021 does
   not rebuild one that was built earlier on the step of a re-neighbouring
   (the end of one run and the setup of the next), leaving it indexed by the
   old atom order.
------------------------------------------------------------------------- */

#include "compute_coord_mean.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "lammps_compat.h"
#include "memory.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"

using namespace LAMMPS_NS;

ComputeCoordMean::ComputeCoordMean(LAMMPS *lmp, int narg, char **arg) :
    Compute(lmp, narg, arg), nmax(0), contacts(nullptr)
{
  if (narg != 3) error->all(FLERR, "Illegal compute coord/mean command: it takes no arguments");
  if (!atom->radius_flag) error->all(FLERR, "Compute coord/mean requires per-atom radius (atom style sphere)");

  scalar_flag = 1;
  extscalar = 0;
  peratom_flag = 1;
  size_peratom_cols = 0;
  comm_reverse = 1;
}

ComputeCoordMean::~ComputeCoordMean()
{
  memory->destroy(contacts);
}

void ComputeCoordMean::init()
{
  if (force->pair == nullptr)
    error->all(FLERR, "Compute coord/mean requires a pair style (it uses the pair's neighbor list)");
}

void ComputeCoordMean::compute_peratom()
{
  invoked_peratom = update->ntimestep;

  if (atom->nmax > nmax) {
    memory->destroy(contacts);
    nmax = atom->nmax;
    memory->create(contacts, nmax, "coord/mean:contacts");
    vector_atom = contacts;
  }

  const NeighList *list = force->pair->list;
  // requests of the current run are kept as old_requests, indexed like the lists
  if (list == nullptr || list->index >= neighbor->old_nrequest || !Compat::request_size(neighbor->old_requests[list->index]))
    error->all(FLERR, "Compute coord/mean requires a pair style with a radius-sized neighbor list "
               "(e.g. pair_style granular)");

  const double *const *x = atom->x;
  const double *radius = atom->radius;
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) contacts[i] = 0.0;

  const int inum = list->inum;
  const int *ilist = list->ilist;
  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      const int j = jlist[jj] & NEIGHMASK;
      const double dx = x[i][0] - x[j][0];
      const double dy = x[i][1] - x[j][1];
      const double dz = x[i][2] - x[j][2];
      const double radsum = radius[i] + radius[j];
      if (dx * dx + dy * dy + dz * dz <= radsum * radsum) {
        contacts[i] += 1.0;
        contacts[j] += 1.0;
      }
    }
  }

  // a half list holds each pair once: ghost tallies go back to their owners
  if (force->newton_pair) Compat::reverse_comm(comm, this);

  const int *mask = atom->mask;
  for (int i = 0; i < atom->nlocal; i++)
    if (!(mask[i] & groupbit)) contacts[i] = 0.0;
}

double ComputeCoordMean::compute_scalar()
{
  invoked_scalar = update->ntimestep;
  if (invoked_peratom != update->ntimestep) compute_peratom();

  const int *mask = atom->mask;
  double local[2] = {0.0, 0.0}, global[2];
  for (int i = 0; i < atom->nlocal; i++)
    if (mask[i] & groupbit) {
      local[0] += contacts[i];
      local[1] += 1.0;
    }
  MPI_Allreduce(local, global, 2, MPI_DOUBLE, MPI_SUM, world);
  if (global[1] == 0.0) error->all(FLERR, "Compute coord/mean: group {} has no atoms", group->names[igroup]);
  scalar = global[0] / global[1];
  return scalar;
}

int ComputeCoordMean::pack_reverse_comm(int n, int first, double *buf)
{
  for (int i = first, m = 0; m < n; i++, m++) buf[m] = contacts[i];
  return n;
}

void ComputeCoordMean::unpack_reverse_comm(int n, int *list_in, double *buf)
{
  for (int i = 0; i < n; i++) contacts[list_in[i]] += buf[i];
}

double ComputeCoordMean::memory_usage()
{
  return (double) nmax * sizeof(double);
}
