/* ----------------------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   Copyright (2003) Sandia Corporation.  Under the terms of Contract
   DE-AC04-94AL85000 with Sandia Corporation, the U.S. Government retains
   certain rights in this software.  This software is distributed under
   the GNU General Public License.

   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   The per-atom contact number of compute contact/atom (GRANULAR package),
   same syntax and output, with the contacts of pair_style
   granular/superellipsoid: a pair counts if the pair style's contact() finds
   it in contact now, where compute contact/atom counts every pair whose
   bounding spheres overlap. Loop, group rules and reverse communication as
   in compute contact/atom.
------------------------------------------------------------------------- */

#include "compute_contact_atom_superellipsoid.h"

#include "atom.h"
#include "comm.h"
#include "error.h"
#include "force.h"
#include "group.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair_granular_superellipsoid.h"
#include "update.h"

using namespace LAMMPS_NS;

/* ---------------------------------------------------------------------- */

ComputeContactAtomSuperellipsoid::ComputeContactAtomSuperellipsoid(LAMMPS *lmp, int narg,
                                                                   char **arg) :
    Compute(lmp, narg, arg),
    group2(nullptr), pair(nullptr), list(nullptr), contact(nullptr)
{
  if (narg > 4)
    error->all(FLERR,
               "Illegal compute contact/atom/superellipsoid command: expected at most one "
               "argument (group2-ID), got {}",
               narg - 3);

  jgroupbit = group->bitmask[group->find("all")];
  if (narg == 4) {
    group2 = utils::strdup(arg[3]);
    const int jgroup = group->find(group2);
    if (jgroup == -1)
      error->all(FLERR, "Compute contact/atom/superellipsoid group2-ID {} does not exist", group2);
    jgroupbit = group->bitmask[jgroup];
  }

  peratom_flag = 1;
  size_peratom_cols = 0;
  comm_reverse = 1;
  nmax = 0;
}

/* ---------------------------------------------------------------------- */

ComputeContactAtomSuperellipsoid::~ComputeContactAtomSuperellipsoid()
{
  memory->destroy(contact);
  delete[] group2;
}

/* ---------------------------------------------------------------------- */

void ComputeContactAtomSuperellipsoid::init()
{
  pair = PairGranularSuperellipsoid::for_compute(lmp, this, "contact/atom");

  if (modify->get_compute_by_style("^contact/atom/superellipsoid$").size() > 1 && comm->me == 0)
    error->warning(FLERR, "More than one compute contact/atom/superellipsoid");
}

/* ---------------------------------------------------------------------- */

void ComputeContactAtomSuperellipsoid::init_list(int /*id*/, NeighList *ptr)
{
  list = ptr;
}

/* ---------------------------------------------------------------------- */

void ComputeContactAtomSuperellipsoid::compute_peratom()
{
  invoked_peratom = update->ntimestep;

  if (atom->nmax > nmax) {
    memory->destroy(contact);
    nmax = atom->nmax;
    memory->create(contact, nmax, "contact/atom/superellipsoid:contact");
    vector_atom = contact;
  }

  // ghosts as their owners are now: the velocities were advanced after the step's forward
  // communication (final_integrate), positions may have been (fix deform); the same for
  // every number of ranks and newton setting
  comm->forward_comm();
  neighbor->build_one(list);

  const int *const mask = atom->mask;
  const double *const special_lj = force->special_lj;
  const int nall = atom->nlocal + atom->nghost;
  for (int i = 0; i < nall; i++) contact[i] = 0.0;

  // each pair of the half list once: tally for i and j by the group rules of compute
  // contact/atom (i counts j if i is in the group and j in group2); pairs the pair style
  // skips (special bonds with weight 0) are no contacts

  PairGranularSuperellipsoid::ContactReport report;
  for (int ii = 0; ii < list->inum; ii++) {
    const int i = list->ilist[ii];
    if (!(mask[i] & groupbit) && !(mask[i] & jgroupbit)) continue;
    const int *jlist = list->firstneigh[i];
    const int jnum = list->numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      if (special_lj[sbmask(j)] == 0.0) continue;
      j &= NEIGHMASK;

      const bool count_i = (mask[i] & groupbit) && (mask[j] & jgroupbit);
      const bool count_j = (mask[j] & groupbit) && (mask[i] & jgroupbit);
      if (!count_i && !count_j) continue;
      if (!pair->contact(i, j, report)) continue;
      if (count_i) contact[i] += 1.0;
      if (count_j) contact[j] += 1.0;
    }
  }

  // with newton pair on, a pair with a ghost is in one rank's list only: the ghost's count
  // goes to its owner (with newton off the owner finds the pair itself)

  if (force->newton_pair) comm->reverse_comm(this);
}

/* ---------------------------------------------------------------------- */

int ComputeContactAtomSuperellipsoid::pack_reverse_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) buf[m++] = contact[i];
  return m;
}

/* ---------------------------------------------------------------------- */

void ComputeContactAtomSuperellipsoid::unpack_reverse_comm(int n, int *list, double *buf)
{
  int m = 0;
  for (int i = 0; i < n; i++) contact[list[i]] += buf[m++];
}

/* ---------------------------------------------------------------------- */

double ComputeContactAtomSuperellipsoid::memory_usage()
{
  return (double) nmax * sizeof(double);
}
