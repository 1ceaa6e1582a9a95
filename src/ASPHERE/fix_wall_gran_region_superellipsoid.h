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
FixStyle(wall/gran/region/superellipsoid,FixWallGranRegionSuperellipsoid);
// clang-format on
#else

#ifndef LMP_FIX_WALL_GRAN_REGION_SUPERELLIPSOID_H
#define LMP_FIX_WALL_GRAN_REGION_SUPERELLIPSOID_H

#include "fix_wall_gran_superellipsoid.h"

namespace LAMMPS_NS {

// fix wall/gran/region of superellipsoid particles: the faces of any LAMMPS region with
// surfaces (moving, rotating, of variable shape), one contact per face and particle, up to
// four with a concave face or an open rim (region_slots())
class FixWallGranRegionSuperellipsoid : public FixWallGranSuperellipsoid {
 public:
  FixWallGranRegionSuperellipsoid(class LAMMPS *, int, char **);
  ~FixWallGranRegionSuperellipsoid() override;
  void init() override;
  void post_force(int) override;
  void write_restart(FILE *) override;
  void restart(char *) override;

 protected:
  class Region *region;
  int motion_resetflag;    // the restart file's motion of the region does not fit it

  // per face in reach of the particle's centre: the region's contact and the kernel's step
  struct Face;
  Face *faces;
  // per cylinder or cone region: its axis, ends and side's slope in its own frame, once found
  // (round_face())
  struct RegionAxis;
  std::vector<RegionAxis> axes;

  int count_beyond() override;
  bool screened(int, double) const;
  int faces_in_reach(int, double, bool);
  void find_axis(class Region *, RegionAxis &);
  RegionAxis *known_axis(class Region *);
  RegionAxis &region_entry(class Region *);
  bool rim_contact(class Region *, const SuperEllipsoid::Body &, const double *,
                   SuperEllipsoid::WallContact &,
                   const SuperEllipsoid::WallContact *taken = nullptr, int ntaken = 0);
  bool spans_rim(class Region *, double);
  bool on_closed_cap(class Region *, const double *point);
  bool beyond_side(class Region *, bool, const double *centre);
  bool beyond_open_face(class Region *, const double *X);
  bool beyond_open_end(class Region *, const double *X);
  bool passes_inside(class Region *, const double *centre, const double *X, double slack);
  bool side_contact(class Region *, const SuperEllipsoid::Body &, const double *,
                    SuperEllipsoid::WallContact &);
  int round_face(class Region *, int, bool, const SuperEllipsoid::Body &, const double *, double,
                 SuperEllipsoid::SphereFace &, SuperEllipsoid::CylinderFace &,
                 SuperEllipsoid::ConeFace &);
};

}    // namespace LAMMPS_NS

#endif
#endif
