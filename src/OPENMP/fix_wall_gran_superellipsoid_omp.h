/* -*- c++ -*- ----------------------------------------------------------
   LAMMPS - Large-scale Atomic/Molecular Massively Parallel Simulator
   https://www.lammps.org/, Sandia National Laboratories
   LAMMPS development team: developers@lammps.org

   Copyright (2003) Sandia Corporation.  Under the terms of Contract
   DE-AC04-94AL85000 with Sandia Corporation, the U.S. Government retains
   certain rights in this software.  This software is distributed under
   the GNU General Public License.

   See the README file in the top-level LAMMPS directory.
------------------------------------------------------------------------- */

#ifdef FIX_CLASS
// clang-format off
FixStyle(wall/gran/superellipsoid/omp,FixWallGranSuperellipsoidOMP);
// clang-format on
#else

#ifndef LMP_FIX_WALL_GRAN_SUPERELLIPSOID_OMP_H
#define LMP_FIX_WALL_GRAN_SUPERELLIPSOID_OMP_H

#include "fix_wall_gran_superellipsoid.h"

namespace LAMMPS_NS {

// fix wall/gran/superellipsoid with OpenMP threads over the owned atoms: every atom's wall
// contacts (its forces, torque, heat flow and history slots) belong to one thread; each thread
// has its own granular model, statistics and wall loads (summed after the loop)
class FixWallGranSuperellipsoidOMP : public FixWallGranSuperellipsoid {
 public:
  FixWallGranSuperellipsoidOMP(class LAMMPS *, int, char **);
  void post_force(int) override;
};

}    // namespace LAMMPS_NS

#endif
#endif
