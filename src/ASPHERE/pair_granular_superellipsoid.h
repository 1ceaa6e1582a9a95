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

// read twice: for the style's entry in LAMMPS' table of pair styles (style_pair.h defines
// PAIR_CLASS), and for the class (once)
// clang-format off
#if defined(PAIR_CLASS)
PairStyle(granular/superellipsoid,PairGranularSuperellipsoid);
#elif !defined(LMP_PAIR_GRANULAR_SUPERELLIPSOID_CLASS_H)
#define LMP_PAIR_GRANULAR_SUPERELLIPSOID_CLASS_H
// clang-format on

#include "pair.h"

#include <array>
#include <memory>
#include <vector>

// the contact kernel (header-only, namespace SuperEllipsoid) and the granular model are only
// used in the .cpp file
namespace SuperEllipsoid {
struct Shape;
struct PairSettings;
struct PairContact;
}    // namespace SuperEllipsoid

namespace LAMMPS_NS {
namespace Granular_NS {
  class GranularModelSuperellipsoid;
}

class PairGranularSuperellipsoid : public Pair {
 public:
  PairGranularSuperellipsoid(class LAMMPS *);
  ~PairGranularSuperellipsoid() override;

  // input: pair_style and pair_coeff, binary restart files
  void settings(int, char **) override;
  void coeff(int, char **) override;
  void write_restart_settings(FILE *) override;
  void read_restart_settings(FILE *) override;
  void write_restart(FILE *) override;
  void read_restart(FILE *) override;

  // set-up before a run, statistics after it
  void init_style() override;
  double init_one(int, int) override;
  void setup() override;
  void finish() override;
  void reset_dt() override;

  // forces
  void compute(int, int) override;
  double single(int, int, int, int, double, double, double, double &) override;

  // ghost rigid-body masses and the partner copy of per-contact history
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  void transfer_history(double *, double *, int, int) override;

  double memory_usage() override;

  // the contact of owned or ghost atoms i, j as compute() finds it now (history read, never
  // written), for computes of contacts and fabric: false if they do not touch
  struct ContactReport {
    double normal[3];    // unit, from i to j
    double point[3];     // contact point X0
    double delta;        // overlap
    double force[3];     // on i (its normal part -fnormal n)
    double fnormal;      // normal force magnitude, repulsive > 0
  };
  bool contact(int i, int j, ContactReport &report);

  // for a compute of the contacts (its style names it in errors, sphere: the LAMMPS compute
  // for spheres): the pair style, which must be the only one (not a sub-style of pair hybrid:
  // contact() knows every type pair), and an occasional neighbor list for the compute like the
  // pair's own (by size, unless its models act beyond contact), so that it can be a copy of it
  static PairGranularSuperellipsoid *for_compute(class LAMMPS *lmp, class Compute *compute,
                                                 const char *sphere);

 protected:
  // per type pair: its granular model (owned by models; set by pair_coeff, mixed in init_one),
  // the cutoff given with it, the protocol's settings and the reach beyond contact
  std::vector<std::unique_ptr<Granular_NS::GranularModelSuperellipsoid>> models;
  int **model_index;
  Granular_NS::GranularModelSuperellipsoid ***pair_model;
  SuperEllipsoid::PairSettings **pair_settings;
  double **cutoff_type;
  double **reach;
  int history_size;    // doubles per neighbor pair: the kernel's PairCache, then the models'
  int heat_flag;       // some model has a heat sub-model
  // the models' part of the history (models_layout()): of the models the fix neigh/history
  // was made for, and of the models read from a restart file until that fix restores its
  // histories
  std::vector<int> history_layout, restart_layout;

  // global settings
  double cutoff_global;
  int bounding_box_flag;    // 1: oriented bounding box test before the midway solve
  int gaussian_flag;        // 1: contact radius from gaussian, 0: from mean curvature
  int geometric_flag;       // 1: midway point of r_i G_i, r_j G_j instead of F_i, F_j

  // per type, the largest bounding radius of its dynamic and of its frozen atoms, and the
  // largest over all types (the cutoffs of init_one)
  double *onerad_dynamic, *onerad_frozen;
  double *maxrad_dynamic, *maxrad_frozen;

  // the history: doubles per neighbor pair, held by a fix neigh/history that replaces a
  // placeholder fix in init_style(); single() looks a pair up from where it found the last
  class FixDummy *fix_dummy;
  class FixNeighHistory *fix_history;
  char *id_dummy, *id_history;
  int neighprev;

  class AtomVecEllipsoid *avec;
  int freeze_group_bit;    // the group of a fix freeze, if any (frozen atoms)

  // rigid body masses for the effective mass, owned + ghost atoms
  class Fix *fix_rigid;
  double *mass_rigid;
  int nmax_rigid;

  // per-atom data gathered once per step for owned + ghost atoms, packed (what the pair loop
  // reads of a neighbour in a few cache lines); the bodies point into a table of the
  // distinct shapes (one per grain kind: small, stays in cache)
  int nmax_body;
  struct ShapeTable *shape_table;
  struct Particle;
  Particle *particles;

  // separating planes kept in the history (a shortcut of the plane test, same results) hold
  // within one epoch: from one build of the neighbor lists to the next (atom indices stay),
  // relative to the orientations at its start (quat_ref, owned + ghost atoms); none is used
  // before a step that advances the history has overwritten those of earlier epochs
  bigint epoch_ncalls;    // neighbor->ncalls at the start of the epoch, -1: none yet
  double plane_epoch;     // its number, counted from 1
  int planes_fresh;       // 1 until a step that advances the history has run in this epoch
  double **quat_ref;
  int nmax_ref;

  // contact solver statistics, accumulated during a run and reported by finish()
  enum { STAT_SOLVES, STAT_CONTACTS, STAT_ITERATIONS, STAT_FAILED, STAT_PLANE, STAT_KEPT, NSTATS };
  double stats[NSTATS];
  int nwarnings;

  // what one thread's share of the pair loop changes besides the pairs' history slots:
  // statistics, the first unconverged pairs and the first error (reported after the loop),
  // the heat flow (its own array but for thread 0), and the granular models it uses (they
  // keep state between sub-model calls: thread 0 those of the pair style, the others copies)
  struct LoopScratch {
    double stats[NSTATS];
    std::vector<std::pair<tagint, tagint>> unconverged;
    std::string error;
    double *heatflow;
    Granular_NS::GranularModelSuperellipsoid ***models;
    std::vector<std::unique_ptr<Granular_NS::GranularModelSuperellipsoid>> copies;
    std::vector<Granular_NS::GranularModelSuperellipsoid *> table;    // models of a copy
    std::vector<Granular_NS::GranularModelSuperellipsoid **> rows;    // its rows
  };
  std::vector<LoopScratch> scratch;    // one per thread
  int models_version;                  // counts the inits (the models may change at each)

  // LAMMPS' sphere computes of contacts last warned about by init_style() (IDs and styles)
  std::string sphere_computes_warned;

  // lattice shifts through which two particles could overlap twice (check_sizes())
  std::vector<std::array<double, 3>> image_shifts;

  // forces and torques of one contact, for the pair in the order it was given
  struct ContactForces {
    double force_i[3], torque_i[3], torque_j[3];
    double heat_i;    // heat flow into i
  };

  void prepare_step();
  void pair_loop(int, int, LoopScratch &, double **, double **, void *);
  virtual void tally(int, int, int, int, const double *, const double *, void *);
  void finish_step();
  int pair_contact(int, int, const Particle &, const Particle &, double *, double, bool,
                   LoopScratch &, ContactForces &, ContactReport *);
  int contact_forces(int, int, const Particle &, const Particle &, bool,
                     const SuperEllipsoid::PairContact &, double *, LoopScratch &, ContactForces &,
                     ContactReport *);
  void copy_history(int, int, double *);
  void allocate();
  void gather_bodies();
  void fill_particle(int, const SuperEllipsoid::Shape &, Particle &) const;
  void update_rigid_masses();
  static double effective_mass(const Particle &, const Particle &);
  void check_particles(const char *where);
  void check_shape_range(const char *where) const;
  void largest_radii();
  double contact_distance(int, int) const;
  void check_sizes(const char *where);
  void check_cutoff(int, int, double) const;
  bool twin_image(int, int, const double *, double) const;
  void check_twin_contact(int, int, const double *, double, LoopScratch &);
  void prune_models();
  std::vector<int> models_layout() const;
  std::string model_forms(int) const;
};

}    // namespace LAMMPS_NS

#endif
