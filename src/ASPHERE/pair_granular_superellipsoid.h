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

// the contact kernel (header-only, namespace SuperEllipsoid) is only used in the .cpp file
namespace SuperEllipsoid {
struct Shape;
struct Body;
struct ContactCoeffs;
}    // namespace SuperEllipsoid

namespace LAMMPS_NS {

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

  // forces
  void compute(int, int) override;
  double single(int, int, int, int, double, double, double, double &) override;

  // ghost rigid-body masses and the partner copy of per-contact history
  int pack_forward_comm(int, int *, double *, int, int *) override;
  void unpack_forward_comm(int, int, double *) override;
  void transfer_history(double *, double *, int, int) override;

  double memory_usage() override;

  // per-contact history layout (doubles per neighbor in fix neigh/history), always for the
  // pair ordered by atom ID (lower ID = body i of the kernel), so both copies are equal
  enum HistoryIndex {
    HIST_XI = 0,          // tangential displacement of the lower-ID particle (3)
    HIST_POINT = 3,       // midway point relative to the centre midpoint (X_i + X_j)/2 (3)
    HIST_NU = 6,          // Lagrange multiplier nu of the midway solve, 0 = no warm start
    HIST_PLANE = 7,       // unit normal of the last separating plane found (3) ...
    HIST_SUPPORT = 10,    // ... and bounds of h_i, h_j along it at the epoch's orientations (2)
    HIST_EPOCH = 12,      // the plane_epoch they belong to, 0 = none
    HIST_AXIS = 13,       // last separating axis + 1, 0 = none, BOXES_INTERSECT: the boxes
                          // intersected at the last test (read only with the bounding box test)
    HIST_SIZE = 14        // the same with every setting: a restart file can be continued with
                          // any, also by a new pair_style command after read_restart
  };
  static constexpr double BOXES_INTERSECT = -1.0;

 protected:
  // per type pair coefficients, as given by pair_coeff or mixed in init_one
  int **normal_model, **damping_model, **tangential_model, **limit_damping;
  double **kn, **eta_n0, **kt, **xgammat, **mu;
  double **cutoff_type;
  SuperEllipsoid::ContactCoeffs *kernel_coeffs;    // (ntypes+1)^2 copy for the kernel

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
  double stat_solves, stat_contacts, stat_iterations, stat_failed, stat_plane, stat_kept;
  int nwarnings;

  // result of one exact contact test, plain values (no kernel types in this header)
  struct ContactInfo {
    int solved, converged, iterations;    // midway solve done?, its status, Newton steps
    int plane_rejected;                   // separated by the plane through the warm start
    int plane_kept;                       // separated by a plane kept from an earlier step
    double force_i[3], torque_i[3], torque_j[3];
    double fnormal;    // normal force magnitude F_n, repulsive > 0
    double normal[3], branch_i[3], branch_j[3], delta;
  };

  int pair_contact(int, int, const Particle &, const Particle &, double *, bool, bool,
                   ContactInfo &);
  void allocate();
  void gather_bodies();
  void fill_particle(int, const SuperEllipsoid::Shape &, Particle &) const;
  void update_rigid_masses();
  static double effective_mass(const Particle &, const Particle &);
  void check_particles(const char *where);
  void warn_not_converged(int, int);
};

}    // namespace LAMMPS_NS

#endif
