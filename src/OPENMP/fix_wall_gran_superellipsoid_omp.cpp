// clang-format off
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
// clang-format on

/* ----------------------------------------------------------------------
   fix wall/gran/superellipsoid with OpenMP threads. The shape table may grow
   when it meets a new shape: the shapes of all the group's atoms are found
   before the threads start, so that within them shape_index() only reads it
   (and writes the atom's own index). Each thread then takes a share of the
   atoms, with its own Scratch (model copy, statistics, wall loads, slots):
   an atom's results are those of the plain fix, bit for bit; the wall loads
   differ by the order of their sums. The region fix has no such variant:
   Region::surface() writes the region's one contact list.
------------------------------------------------------------------------- */

#include "fix_wall_gran_superellipsoid_omp.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "fix_wall.h"

#include "omp_compat.h"
#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace LAMMPS_NS;

namespace {
constexpr double BIG = 1.0e20;
}

/* ---------------------------------------------------------------------- */

FixWallGranSuperellipsoidOMP::FixWallGranSuperellipsoidOMP(LAMMPS *lmp, int narg, char **arg) :
    FixWallGranSuperellipsoid(lmp, narg, arg)
{
}

/* ---------------------------------------------------------------------- */

void FixWallGranSuperellipsoidOMP::post_force(int /*vflag*/)
{
  const int nthreads = comm->nthreads;
  thread_scratch(nthreads);
  prepare_step();
  Planes walls;
  wall_positions(walls.lo, walls.hi, walls.v);

  const int *const mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) shape_index(i);

#if defined(_OPENMP)
#pragma omp parallel LMP_DEFAULT_NONE LMP_SHARED(walls)
#endif
  {
#if defined(_OPENMP)
    const int tid = omp_get_thread_num();
#else
    const int tid = 0;
#endif
    Scratch &s = scratch[tid];
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
    for (int i = 0; i < nlocal; i++)
      if (mask[i] & groupbit) plane_contacts(i, walls, s);
  }
  finish_step();

  int m = 0;
  if (lo > -BIG) FixWall::update_image_plane(m++, 2 * wallstyle, walls.lo, imgparms, domain);
  if (hi < BIG) FixWall::update_image_plane(m++, 2 * wallstyle + 1, walls.hi, imgparms, domain);
}
