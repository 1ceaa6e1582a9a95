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
FixStyle(wall/gran/superellipsoid,FixWallGranSuperellipsoid);
// clang-format on
#else

#ifndef LMP_FIX_WALL_GRAN_SUPERELLIPSOID_H
#define LMP_FIX_WALL_GRAN_SUPERELLIPSOID_H

#include "fix.h"

#include <memory>
#include <string>
#include <vector>

// the contact kernel (header-only, namespace SuperEllipsoid) and the granular model are only
// used in the .cpp files
namespace SuperEllipsoid {
struct WallStep;
struct WallStepSettings;
struct SphereFace;
struct CylinderFace;
struct ConeFace;
struct Body;
struct WallContact;
}    // namespace SuperEllipsoid

namespace LAMMPS_NS {
namespace Granular_NS {
  class GranularModelSuperellipsoid;
}
namespace SuperellipsoidAtoms {
  struct WallParticle;
}

/* ----------------------------------------------------------------------
   fix wall/gran of superellipsoid particles: plane walls (xplane, yplane,
   zplane lo hi), a body of infinite mass and radius, with LAMMPS' granular
   models (the syntax of pair_coeff granular/superellipsoid). The base of
   fix wall/gran/region/superellipsoid: the model, the per-atom contact
   history (up to tmax contacts per particle, each keyed by its wall: lo = 0,
   hi = 1 here, the region's iwall there), the force model of one contact,
   the outputs.
------------------------------------------------------------------------- */

class FixWallGranSuperellipsoid : public Fix {
 public:
  FixWallGranSuperellipsoid(class LAMMPS *, int, char **);
  ~FixWallGranSuperellipsoid() override;
  void post_constructor() override;
  int setmask() override;
  void init() override;
  void setup(int) override;
  void post_force(int) override;
  void post_force_respa(int, int, int) override;
  void post_run() override;
  double compute_vector(int) override;
  void reset_dt() override;

  double memory_usage() override;
  void grow_arrays(int) override;
  void copy_arrays(int, int, int) override;
  void set_arrays(int) override;
  int pack_exchange(int, double *) override;
  int unpack_exchange(int, double *) override;
  int pack_restart(int, double *) override;
  void unpack_restart(int, int) override;
  int size_restart(int) override;
  int maxsize_restart() override;
  void write_restart(FILE *) override;
  void restart(char *) override;

  int image(int *&, double **&) override;

 protected:
  std::string command;    // "fix wall/gran/superellipsoid" or the region's, for messages
  std::unique_ptr<Granular_NS::GranularModelSuperellipsoid> model;
  SuperEllipsoid::WallStepSettings *settings;    // the kernel's, of this step
  int heat_flag;                                 // the model has a heat sub-model
  int nlevels_respa;

  // planes: the axis (0, 1, 2) of the walls lo, hi (-BIG, BIG: none), their motion; or the
  // region (fix wall/gran/region/superellipsoid)
  int wallstyle;
  std::string idregion;
  double lo, hi;
  int wiggle, wshear, axis;
  double amplitude, period, vshear;
  bigint time_origin;    // of the wiggle, kept in restart files

  // wall temperature (heat models): a constant or an equal-style variable
  double Twall;
  char *tstr;
  int tvar;

  // per-atom contact history: ncontact[i] contacts, the k-th with wall walls[i][k] and its
  // slot history[i][k * slot_size ...]: the kernel's WallCache, then the model's history
  int tmax;    // contacts per particle at most (region_slots() for a region)
  // of a region of ntouch faces: a first and a second contact per face (a concave face, or
  // the rim of an open one), and MAX_FACE_CONTACTS - 2 more for one concave face that a
  // particle spans (a block in a tube at its four edges)
  static int region_slots(int ntouch);
  // the region's error where it cannot be a wall: LAMMPS' ellipsoid region (itself or in a
  // union or intersect) reports no curvature of its surface; empty where it can
  static std::string region_unsupported(class Region *, const std::string &command);
  int slot_size;    // doubles per contact
  int *ncontact;
  int **walls;
  double **history;
  // the region fix's screening of particles out of reach of a static region: the centre at
  // the last query (3), how far it may move from there before its bounding sphere can reach a
  // face (MARGIN, 0: query now) and the reach it was proven for (CUTOFF); not migrated (an
  // arriving or new atom is queried)
  enum { MARGIN = 3, CUTOFF = 4, SCREEN_SIZE = 5 };
  double **screen;
  int restart_mismatch;    // particles whose restart history had another layout (dropped)

  // the load on the walls: nwall_vector walls, 3 force components each (on the wall), this
  // step's sum on this rank, summed over the ranks on demand
  int nwall_vector;
  std::vector<double> wall_force, wall_force_all;
  int force_flag;

  // statistics of a run (curved faces: ascents, their Newton steps, failures, contacts that
  // reached a face's end) and particles found beyond a wall; warnings about failed ascents
  enum {
    STAT_CONTACTS,
    STAT_SOLVES,
    STAT_ITERATIONS,
    STAT_FAILED,
    STAT_OFF_FACE,
    STAT_BEYOND,
    NSTATS
  };
  double stats[NSTATS];
  int nwarnings;

  // what the loop over the particles changes besides their own data, per thread (one without
  // threads): the granular model (it keeps state between sub-model calls: thread 0 the fix's,
  // the others copies), the step's statistics and wall loads, the slots of match_slots(), the
  // atoms whose ascent failed (warned about after the loop)
  struct Scratch {
    Granular_NS::GranularModelSuperellipsoid *model;
    std::unique_ptr<Granular_NS::GranularModelSuperellipsoid> copy;
    double stats[NSTATS];
    std::vector<double> wall_force;
    std::vector<int> slot_of;
    std::vector<tagint> failed;
  };
  std::vector<Scratch> scratch;

  // rigid body masses (fix rigid), per owned atom, refreshed at reneighboring
  class Fix *fix_rigid;
  double *mass_rigid;
  int nmax_rigid;

  // the particles as the kernel's bodies: distinct shapes built once
  class AtomVecEllipsoid *avec;
  struct ShapeTable *shape_table;
  using Particle = SuperellipsoidAtoms::WallParticle;

  // dump image: two triangles per plane wall (3d), a cylinder (2d)
  int numwalls;
  int *imgobjs;
  double **imgparms;

  // the plane walls at this step: positions and velocity
  struct Planes {
    double lo, hi, v[3];
  };

  int parse_model(int, char **, int);
  void parse_keywords(int, char **, int);
  void thread_scratch(int);
  void prepare_step();
  void plane_contacts(int, const Planes &, Scratch &);
  void finish_step();
  int shape_index(int);
  void gather(int, int, Particle &);
  int *match_slots(int, const int *, int, Scratch &);
  int contact(int, const Particle &, SuperEllipsoid::WallStep &, const double *, double *, int,
              double &, Scratch &);
  virtual int count_beyond();
  void check_particles();
  double reach(int) const;
  void clear_stored_contacts();
  void wall_positions(double &, double &, double *) const;
};

}    // namespace LAMMPS_NS

#endif
#endif
