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
   Granular contact forces and torques between superellipsoids.
   Thin adapter around the header-only contact kernel (namespace
   SuperEllipsoid): parse, gather per-atom bodies once per step, loop over
   neighbours, call the kernel, scatter forces, torques and virial.

   Conventions (those of the kernel): the normal n points from i towards j,
   the contact point X0 is the midway point, branch vectors are X0 - X_i and
   X0 - X_j, the kernel returns the force on i.
------------------------------------------------------------------------- */

#include "pair_granular_superellipsoid.h"

#include "atom.h"
#include "atom_vec_ellipsoid.h"
#include "comm.h"
#include "error.h"
#include "fix.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "math_extra.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "update.h"

#include "granular_superellipsoid_models.h"
#include "superellipsoid_contact.h"
#include "superellipsoid_shape.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <vector>

using namespace LAMMPS_NS;

namespace {

using SuperEllipsoid::Mat3;
using SuperEllipsoid::Vec3;

enum { HOOKE = 0, HERTZ = 1 };
enum { MASS_VELOCITY = 0, VISCOELASTIC = 1 };
enum { NONE = -1, LINEAR_HISTORY = 0, CLASSIC = 1 };

const char *const normal_names[] = {"hooke", "hertz"};
const char *const damping_names[] = {"mass_velocity", "viscoelastic"};
const char *const tangential_names[] = {"linear_history", "classic"};

constexpr int MAX_WARNINGS = 10;    // warnings per run and rank about failed solves
constexpr int SIZE_SVECTOR = 11;

bool same_shape(const AtomVecEllipsoid::BonusSuper &bonus, const SuperEllipsoid::Shape &shape)
{
  return shape.half[0] == bonus.shape[0] && shape.half[1] == bonus.shape[1] &&
      shape.half[2] == bonus.shape[2] && shape.n1 == bonus.block[0] && shape.n2 == bonus.block[1];
}

// place a shape: centre and rotation (body -> space) from the quaternion

void place_body(const AtomVecEllipsoid::BonusSuper &bonus, const double *x,
                const SuperEllipsoid::Shape &shape, SuperEllipsoid::Body &body)
{
  double rot[3][3];
  MathExtra::quat_to_mat(bonus.quat, rot);
  body.shape = &shape;
  body.center = Vec3(x[0], x[1], x[2]);
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) body.rot(a, b) = rot[a][b];
}

// space-frame angular velocity from angular momentum and principal inertia,
// the same operation as MathExtra::mq_to_omega(), reusing the rotation matrix

void angular_velocity(const SuperEllipsoid::Body &body, const double *angmom, const double *inertia,
                      double *omega)
{
  const Vec3 wbody = body.rot.transpose() * Vec3(angmom[0], angmom[1], angmom[2]);
  Vec3 w;
  for (int a = 0; a < 3; a++) w[a] = (inertia[a] == 0.0) ? 0.0 : wbody[a] / inertia[a];
  const Vec3 wspace = body.rot * w;
  omega[0] = wspace[0];
  omega[1] = wspace[1];
  omega[2] = wspace[2];
}

// 0: fine, 1: not a convex superellipsoid (shape <= 0 or n < 2), 2: n beyond
// SuperEllipsoid::MAX_BLOCKINESS (the range the contact solver supports)
inline int bad_particle(const AtomVecEllipsoid::BonusSuper &bonus)
{
  if (!(bonus.shape[0] > 0.0 && bonus.shape[1] > 0.0 && bonus.shape[2] > 0.0 &&
        bonus.block[0] >= 2.0 && bonus.block[1] >= 2.0))
    return 1;
  const double nmax = SuperEllipsoid::MAX_BLOCKINESS;
  return (bonus.block[0] <= nmax && bonus.block[1] <= nmax) ? 0 : 2;
}

}    // namespace

/* ----------------------------------------------------------------------
   the distinct kernel shapes (half axes and blockiness) of owned + ghost
   atoms, each built once, and every atom's index into them. An atom's index
   from the last step is kept while it still names the atom's shape (atoms
   move between slots when the lists are rebuilt: then the previous atom's
   shape, then the hash, are tried). Started afresh when atoms leaving have
   made it much larger than the atoms present.
------------------------------------------------------------------------- */

struct LAMMPS_NS::ShapeTable {
  struct KeyHash {
    size_t operator()(const std::array<double, 5> &k) const
    {
      size_t h = 0;
      for (double v : k) h = h * 1000003u ^ std::hash<double>()(v);
      return h;
    }
  };
  std::vector<SuperEllipsoid::Shape> shapes;
  std::unordered_map<std::array<double, 5>, int, KeyHash> index_of;
  std::vector<int> atom_index;

  int find(const AtomVecEllipsoid::BonusSuper &bonus, int i)
  {
    const int last = atom_index[i];
    if (last >= 0 && last < (int) shapes.size() && same_shape(bonus, shapes[last])) return last;
    if (i > 0 && same_shape(bonus, shapes[atom_index[i - 1]])) return atom_index[i - 1];
    const std::array<double, 5> key = {bonus.shape[0], bonus.shape[1], bonus.shape[2],
                                       bonus.block[0], bonus.block[1]};
    const auto found = index_of.find(key);
    if (found != index_of.end()) return found->second;
    shapes.push_back(SuperEllipsoid::make_shape(key[0], key[1], key[2], key[3], key[4]));
    index_of.emplace(key, (int) shapes.size() - 1);
    return (int) shapes.size() - 1;
  }

  void clear()
  {
    shapes.clear();
    index_of.clear();
    std::fill(atom_index.begin(), atom_index.end(), -1);
  }
};

/* ----------------------------------------------------------------------
   what the pair loop reads of an owned or ghost atom, packed
------------------------------------------------------------------------- */

struct alignas(64) PairGranularSuperellipsoid::Particle {
  // the first two cache lines: what every pair test reads
  SuperEllipsoid::Body body;    // shape, centre (= x), rotation
  double chord;                 // of the rotation since the epoch's start (rotation_chord)
  double radius;                // bounding radius
  // the third: what only a touching pair reads
  double mass;        // of the rigid body the atom belongs to, if any
  double omega[3];    // space-frame angular velocity from angmom, principal inertia
  double v[3];
  int frozen;    // in the group of a fix freeze: infinitely heavy
};

/* ---------------------------------------------------------------------- */

PairGranularSuperellipsoid::PairGranularSuperellipsoid(LAMMPS *lmp) :
    Pair(lmp), normal_model(nullptr), damping_model(nullptr), tangential_model(nullptr),
    limit_damping(nullptr), kn(nullptr), eta_n0(nullptr), kt(nullptr), xgammat(nullptr),
    mu(nullptr), cutoff_type(nullptr), kernel_coeffs(nullptr), onerad_dynamic(nullptr),
    onerad_frozen(nullptr), maxrad_dynamic(nullptr), maxrad_frozen(nullptr), fix_dummy(nullptr),
    fix_history(nullptr), id_dummy(nullptr), id_history(nullptr), avec(nullptr), fix_rigid(nullptr),
    mass_rigid(nullptr), shape_table(new ShapeTable), particles(nullptr)
{
  single_enable = 1;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  respa_enable = 0;    // run_style respa only through its "pair" keyword
  beyond_contact = 0;
  nondefault_history_transfer = 1;

  single_extra = SIZE_SVECTOR;
  svector = new double[single_extra];

  // forward communication of rigid body masses
  comm_forward = 1;

  cutoff_global = -1.0;
  bounding_box_flag = 1;
  gaussian_flag = 0;
  geometric_flag = 0;
  freeze_group_bit = 0;
  neighprev = 0;
  nmax_rigid = 0;
  nmax_body = 0;
  epoch_ncalls = -1;
  plane_epoch = 0.0;
  planes_fresh = 1;
  quat_ref = nullptr;
  nmax_ref = 0;
  stat_solves = stat_contacts = stat_iterations = stat_failed = stat_plane = stat_kept = 0.0;
  nwarnings = 0;

  // dummy fix as placeholder for fix neigh/history, which replaces it in init_style(),
  // so the order of fixes follows the input script (as in pair style granular)

  // numbered per LAMMPS instance (not by the process-wide instance_me), so a restart
  // file finds its history again also when read by a later LAMMPS instance in a process

  int n = 0;
  while (modify->get_fix_by_id("NEIGH_HISTORY_GRANSE_DUMMY" + std::to_string(n)) ||
         modify->get_fix_by_id("NEIGH_HISTORY_GRANSE" + std::to_string(n)))
    n++;
  id_dummy = utils::strdup("NEIGH_HISTORY_GRANSE_DUMMY" + std::to_string(n));
  id_history = utils::strdup("NEIGH_HISTORY_GRANSE" + std::to_string(n));
  fix_dummy = dynamic_cast<FixDummy *>(modify->add_fix(fmt::format("{} all DUMMY", id_dummy)));
}

/* ---------------------------------------------------------------------- */

PairGranularSuperellipsoid::~PairGranularSuperellipsoid()
{
  delete[] svector;

  if (!fix_history)
    modify->delete_fix(id_dummy);
  else
    modify->delete_fix(id_history);
  delete[] id_dummy;
  delete[] id_history;

  if (allocated) {
    memory->destroy(setflag);
    memory->destroy(cutsq);
    memory->destroy(normal_model);
    memory->destroy(damping_model);
    memory->destroy(tangential_model);
    memory->destroy(limit_damping);
    memory->destroy(kn);
    memory->destroy(eta_n0);
    memory->destroy(kt);
    memory->destroy(xgammat);
    memory->destroy(mu);
    memory->destroy(cutoff_type);
    delete[] kernel_coeffs;
    delete[] onerad_dynamic;
    delete[] onerad_frozen;
    delete[] maxrad_dynamic;
    delete[] maxrad_frozen;
  }

  memory->destroy(mass_rigid);
  memory->destroy(quat_ref);
  delete shape_table;
  delete[] particles;
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoid::compute(int eflag, int vflag)
{
  ev_init(eflag, vflag);

  const bool history_update = (update->setupflag == 0);

  if (fix_rigid && neighbor->ago == 0) update_rigid_masses();

  // atoms may have arrived since init: check shapes whenever the lists are rebuilt

  if (neighbor->ago == 0) check_particles("run");
  gather_bodies();

  // read in the pair loop: the particles (positions, bounding radii, ...), types and IDs (for
  // the pair order); accumulated: forces and torques (on ghosts too with newton pair on)
  const int *const type = atom->type;
  const tagint *const tag = atom->tag;
  const double *const special_lj = force->special_lj;
  double **const f = atom->f;
  double **const torque = atom->torque;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  const int inum = list->inum;
  int *ilist = list->ilist;
  int *numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  ContactInfo info;
  const bool planes = !planes_fresh;

  // the bounding-sphere test reads LAMMPS' compact x and radius (copied into the particles:
  // the same values), the particle only for the pairs it lets through
  double **const x = atom->x;
  const double *const radius = atom->radius;

  for (int ii = 0; ii < inum; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2], radi = radius[i];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      const double factor_lj = special_lj[sbmask(j)];
      j &= NEIGHMASK;
      if (factor_lj == 0.0) continue;

      double *history = &allhistory[HIST_SIZE * jj];
      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      const double radsum = radi + radius[j];

      // bounding spheres apart: forget everything about this pair (a pair not flagged holds
      // zeros already: set so by this loop, or by fix neigh/history for a new neighbour)

      if (rsq >= radsum * radsum) {
        if (touch[jj]) {
          touch[jj] = 0;
          for (int k = 0; k < HIST_SIZE; k++) history[k] = 0.0;
        }
        continue;
      }

      // bounding spheres overlap: keep the geometric caches alive
      touch[jj] = 1;

      // the kernel sees every pair with the lower atom ID first, so (i,j) and (j,i) (newton
      // off, other ranks, rebuilt lists) compute the same numbers and store the same history

      const bool swap = tag[i] > tag[j];
      const int a = swap ? j : i, b = swap ? i : j;
      const int incontact = pair_contact(type[a], type[b], particles[a], particles[b], history,
                                         history_update, planes, info);
      if (info.solved) {
        stat_kept += info.plane_kept;
        stat_solves += 1.0;
        stat_iterations += info.iterations;
        stat_plane += info.plane_rejected;
        if (!info.converged) {
          stat_failed += 1.0;
          warn_not_converged(a, b);
        }
      }
      if (!incontact) continue;
      stat_contacts += 1.0;

      double fi[3], ti[3], tj[3];
      for (int k = 0; k < 3; k++) {
        fi[k] = factor_lj * (swap ? -info.force_i[k] : info.force_i[k]);
        ti[k] = factor_lj * (swap ? info.torque_j[k] : info.torque_i[k]);
        tj[k] = factor_lj * (swap ? info.torque_i[k] : info.torque_j[k]);
      }

      MathExtra::add3(f[i], fi, f[i]);
      MathExtra::add3(torque[i], ti, torque[i]);
      if (newton_pair || j < nlocal) {
        MathExtra::sub3(f[j], fi, f[j]);
        MathExtra::add3(torque[j], tj, torque[j]);
      }

      // virial of the centre-of-mass motion: the branch vectors r_cj - r_ci = X_i - X_j,
      // the torques do not enter the translational pressure

      if (evflag)
        ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fi[0], fi[1], fi[2], delx, dely, delz);
    }
  }
  if (history_update) planes_fresh = 0;
}

/* ----------------------------------------------------------------------
   total mass of the rigid body each owned and ghost atom belongs to (0: none),
   refreshed with the neighbor lists; the effective mass of a contact uses it
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::update_rigid_masses()
{
  int dim;
  const auto *body = static_cast<int *>(fix_rigid->extract("body", dim));
  const auto *body_mass = static_cast<double *>(fix_rigid->extract("masstotal", dim));
  if (nmax_rigid < atom->nmax) {
    nmax_rigid = atom->nmax;
    memory->destroy(mass_rigid);
    memory->create(mass_rigid, nmax_rigid, "pair:mass_rigid");
  }
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++) {
    mass_rigid[i] = 0.0;
    if (body[i] >= 0) mass_rigid[i] = body_mass[body[i]];
  }
  comm->forward_comm(this);
}

/* ----------------------------------------------------------------------
   m_eff of a contact (SPEC.md section 3): a rigid body counts with its total
   mass, a particle of the fix freeze group as infinitely heavy
------------------------------------------------------------------------- */

inline double PairGranularSuperellipsoid::effective_mass(const Particle &pi, const Particle &pj)
{
  if (pj.frozen) return pi.mass;
  if (pi.frozen) return pj.mass;
  return pi.mass * pj.mass / (pi.mass + pj.mass);
}

/* ----------------------------------------------------------------------
   exact contact test and forces for a pair whose bounding spheres overlap
   history: this pair's slot in fix neigh/history (or a copy, for single())
   returns 1 if the particles touch, with forces and torques in info
------------------------------------------------------------------------- */

int PairGranularSuperellipsoid::pair_contact(int itype, int jtype, const Particle &pi,
                                             const Particle &pj, double *history,
                                             bool history_update, bool planes, ContactInfo &info)
{
  using namespace SuperEllipsoid;
  const Body &bi = pi.body, &bj = pj.body;

  info.solved = 0;
  info.plane_rejected = 0;
  info.plane_kept = 0;
  info.converged = 1;
  info.iterations = 0;
  double *tangential = history + HIST_XI;

  // the separating plane found at an earlier step of this epoch, if any: its support bounds
  // are stored for the orientations at the epoch's start and grow by R c (bound radius R,
  // chord c of the rotation since that start)

  const double drift_i = bi.shape->bound_radius * pi.chord;
  const double drift_j = bj.shape->bound_radius * pj.chord;
  KeptPlane kept;
  const bool has_plane = planes && history[HIST_EPOCH] == plane_epoch;
  if (has_plane) {
    kept.normal = Vec3(history[HIST_PLANE], history[HIST_PLANE + 1], history[HIST_PLANE + 2]);
    kept.support_i = history[HIST_SUPPORT] + drift_i;
    kept.support_j = history[HIST_SUPPORT + 1] + drift_j;
  } else if (history_update) {
    history[HIST_EPOCH] = 0.0;    // none, or of another epoch (restart file, earlier run)
  }

  // oriented bounding boxes, trying the last separating axis first; not for a pair that
  // touched at the last step (nonzero tangential history): its boxes intersect all but surely.
  // Boxes that intersected at their last test most likely still do: that test (15 axes, all
  // failing) waits until the plane through the warm start has not separated the pair

  const bool touched = tangential[0] != 0.0 || tangential[1] != 0.0 || tangential[2] != 0.0;
  int axis = -1;
  bool defer_box = false;
  if (bounding_box_flag && !touched) {
    if (history[HIST_AXIS] == BOXES_INTERSECT) {
      defer_box = true;
    } else {
      axis = static_cast<int>(history[HIST_AXIS]) - 1;
      const bool separated = obb_separated(bi, bj, axis);
      if (history_update) history[HIST_AXIS] = separated ? axis + 1 : BOXES_INTERSECT;
      if (separated) {
        tangential[0] = tangential[1] = tangential[2] = 0.0;
        return 0;
      }
    }
  }

  // midway point, warm started from the last step (stored relative to the centre midpoint)

  const Vec3 midpoint = 0.5 * (bi.center + bj.center);
  ContactGuess guess;
  guess.valid = history[HIST_NU] > 0.0;
  guess.point =
      midpoint + Vec3(history[HIST_POINT], history[HIST_POINT + 1], history[HIST_POINT + 2]);
  guess.nu = history[HIST_NU];
  guess.touching = touched;

  // a pair separated at the last solve is first tested against the plane through the
  // warm start (exact support functions: never rejects a touching pair). With a kept plane
  // that test is most often proven here, as solve_contact() would prove it (the same result);
  // without a proof the solver gets body i's values from it (and needs no kept plane)
  const Formulation form = geometric_flag ? Formulation::GEOMETRIC : Formulation::MIDWAY;
  GuessValues at_guess;
  if (has_plane && !touched && kept_plane_test(bi, bj, form, guess, kept, at_guess)) {
    info.solved = 1;
    info.plane_rejected = info.plane_kept = 1;
    if (history_update) {
      const Vec3 rel = guess.point - midpoint;
      for (int k = 0; k < 3; k++) history[HIST_POINT + k] = rel[k];
      history[HIST_NU] = guess.nu;
    }
    tangential[0] = tangential[1] = tangential[2] = 0.0;
    return 0;
  }
  SolverSettings settings;
  settings.plane_rejection = true;
  if (defer_box) settings.box_axis = &axis;
  if (at_guess.valid) settings.guess_values = &at_guess;
  const ContactSolution sol = solve_contact(bi, bj, form, guess, settings);

  // the deferred box test separated the pair: as if made first (the history point kept)
  if (sol.box_separated) {
    if (history_update) history[HIST_AXIS] = axis + 1;
    tangential[0] = tangential[1] = tangential[2] = 0.0;
    return 0;
  }
  info.solved = 1;
  info.iterations = sol.iterations;
  info.plane_rejected = sol.plane_rejected;
  info.plane_kept = sol.plane_kept;
  info.converged = (sol.status != ContactStatus::NOT_CONVERGED);

  // a plane test that separated the pair with its support functions: its plane is kept for
  // the next steps, the bounds as for the orientations at the epoch's start
  if (sol.plane_rejected && !sol.plane_kept && history_update) {
    for (int k = 0; k < 3; k++) history[HIST_PLANE + k] = sol.normal[k];
    history[HIST_SUPPORT] = sol.plane_support_i + drift_i;
    history[HIST_SUPPORT + 1] = sol.plane_support_j + drift_j;
    history[HIST_EPOCH] = plane_epoch;
  }

  // a failed solve is no good start for the next step
  if (history_update) {
    const Vec3 rel = sol.point - midpoint;
    for (int k = 0; k < 3; k++) history[HIST_POINT + k] = info.converged ? rel[k] : 0.0;
    history[HIST_NU] = info.converged ? sol.nu : 0.0;
  }

  if (!sol.touching) {
    tangential[0] = tangential[1] = tangential[2] = 0.0;
    return 0;
  }

  const Overlap overlap = compute_overlap(bi, bj, sol);
  const ContactCoeffs &coeffs = kernel_coeffs[itype * (atom->ntypes + 1) + jtype];

  const double meff = effective_mass(pi, pj);

  ContactState state;
  state.normal = sol.normal;
  state.branch_i = sol.point - bi.center;
  state.branch_j = sol.point - bj.center;
  state.delta = overlap.delta;
  state.meff = meff;
  state.v_i = Vec3(pi.v[0], pi.v[1], pi.v[2]);
  state.v_j = Vec3(pj.v[0], pj.v[1], pj.v[2]);
  state.omega_i = Vec3(pi.omega[0], pi.omega[1], pi.omega[2]);
  state.omega_j = Vec3(pj.omega[0], pj.omega[1], pj.omega[2]);

  // the contact radius (curvatures at the surface points) only when a model uses it
  state.contact_radius = 0.0;
  if (coeffs.normal == NormalModel::HERTZ || coeffs.damping == DampingModel::VISCOELASTIC)
    state.contact_radius = contact_radius(
        bi, bj, overlap, gaussian_flag ? CurvatureMode::GAUSSIAN : CurvatureMode::MEAN, pi.radius,
        pj.radius);

  const PairForce pf = pair_force(coeffs, state, tangential, history_update, update->dt);

  for (int k = 0; k < 3; k++) {
    info.force_i[k] = pf.force_i[k];
    info.torque_i[k] = pf.torque_i[k];
    info.torque_j[k] = pf.torque_j[k];
    info.normal[k] = sol.normal[k];
    info.branch_i[k] = state.branch_i[k];
    info.branch_j[k] = state.branch_j[k];
  }
  info.fnormal = pf.fnormal;
  info.delta = overlap.delta;
  return 1;
}

void PairGranularSuperellipsoid::fill_particle(int i, const SuperEllipsoid::Shape &shape,
                                               Particle &p) const
{
  const AtomVecEllipsoid::BonusSuper &b = avec->bonus_super[atom->ellipsoid[i]];
  place_body(b, atom->x[i], shape, p.body);
  angular_velocity(p.body, atom->angmom[i], b.inertia, p.omega);
  p.radius = atom->radius[i];
  p.mass = (fix_rigid && mass_rigid[i] > 0.0) ? mass_rigid[i] : atom->rmass[i];
  for (int k = 0; k < 3; k++) p.v[k] = atom->v[i][k];
  p.chord = 0.0;
  p.frozen = (atom->mask[i] & freeze_group_bit) ? 1 : 0;
}

/* ----------------------------------------------------------------------
   the particles of owned + ghost atoms, once per step
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::gather_bodies()
{
  const int nall = atom->nlocal + atom->nghost;
  if (nall > nmax_body) {
    nmax_body = atom->nmax > nall ? atom->nmax : nall;
    delete[] particles;
    particles = new Particle[nmax_body];
    shape_table->atom_index.resize(nmax_body, -1);
  }
  if ((int) shape_table->shapes.size() > 2 * nall + 16) shape_table->clear();

  AtomVecEllipsoid::BonusSuper *bonus = avec->bonus_super;
  int *ellipsoid = atom->ellipsoid;

  // the shape table first: a new shape may move the table, the bodies point into it
  std::vector<int> &index = shape_table->atom_index;
  for (int i = 0; i < nall; i++) {
    if (ellipsoid[i] < 0)
      error->one(FLERR, "Pair style granular/superellipsoid: atom {} is not a superellipsoid",
                 atom->tag[i]);
    index[i] = shape_table->find(bonus[ellipsoid[i]], i);
  }
  for (int i = 0; i < nall; i++) fill_particle(i, shape_table->shapes[index[i]], particles[i]);

  // a new epoch of the separating planes with every build of the neighbor lists
  if (neighbor->ncalls != epoch_ncalls) {
    epoch_ncalls = neighbor->ncalls;
    plane_epoch += 1.0;
    planes_fresh = 1;
    if (nmax_ref < nmax_body) {
      nmax_ref = nmax_body;
      memory->destroy(quat_ref);
      memory->create(quat_ref, nmax_ref, 4, "pair:quat_ref");
    }
    for (int i = 0; i < nall; i++)
      for (int k = 0; k < 4; k++) quat_ref[i][k] = bonus[ellipsoid[i]].quat[k];
  }
  for (int i = 0; i < nall; i++)
    particles[i].chord = SuperEllipsoid::rotation_chord(bonus[ellipsoid[i]].quat, quat_ref[i]);
}

/* ----------------------------------------------------------------------
   every owned particle must be a superellipsoid with positive half axes and
   2 <= n1, n2 <= MAX_BLOCKINESS (convex, within the solver's range); collective,
   so every rank reports the same error (the first kind found of bad_particle())
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::check_particles(const char *where)
{
  AtomVecEllipsoid::BonusSuper *bonus = avec->bonus_super;
  int *ellipsoid = atom->ellipsoid;
  tagint *tag = atom->tag;

  bigint nbad[2] = {0, 0};
  tagint first[2] = {MAXTAGINT, MAXTAGINT};
  for (int i = 0; i < atom->nlocal; i++) {
    const int why = (ellipsoid[i] < 0) ? 1 : bad_particle(bonus[ellipsoid[i]]);
    if (why) {
      nbad[why - 1]++;
      if (tag[i] < first[why - 1]) first[why - 1] = tag[i];
    }
  }

  bigint nbad_kind[2];
  MPI_Allreduce(nbad, nbad_kind, 2, MPI_LMP_BIGINT, MPI_SUM, world);
  if (nbad_kind[0] == 0 && nbad_kind[1] == 0) return;
  const int kind = (nbad_kind[0] > 0) ? 0 : 1;
  const bigint nbad_all = nbad_kind[kind];

  tagint first_all;
  MPI_Allreduce(&first[kind], &first_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);

  // shape (half axes) and blockiness of the first offending atom, from its owner
  double values[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, values_all[5];
  for (int i = 0; i < atom->nlocal; i++)
    if (tag[i] == first_all && ellipsoid[i] >= 0) {
      const AtomVecEllipsoid::BonusSuper &b = bonus[ellipsoid[i]];
      values[0] = b.shape[0];
      values[1] = b.shape[1];
      values[2] = b.shape[2];
      values[3] = b.block[0];
      values[4] = b.block[1];
    }
  MPI_Allreduce(values, values_all, 5, MPI_DOUBLE, MPI_SUM, world);

  if (kind == 1)
    error->all(FLERR,
               "Pair style granular/superellipsoid supports blockiness 2 <= n1, n2 <= {} ({}): {} "
               "particle(s) beyond it, first atom ID {} with block {} {}",
               SuperEllipsoid::MAX_BLOCKINESS, where, nbad_all, first_all, values_all[3],
               values_all[4]);
  error->all(FLERR,
             "Pair style granular/superellipsoid requires every particle to be a superellipsoid "
             "with positive shape and blockiness n1, n2 >= 2 ({}): {} particle(s) violate it, "
             "first atom ID {} with half axes {} {} {} and block {} {}",
             where, nbad_all, first_all, values_all[0], values_all[1], values_all[2], values_all[3],
             values_all[4]);
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoid::warn_not_converged(int i, int j)
{
  if (nwarnings >= MAX_WARNINGS) return;
  nwarnings++;
  error->warning(FLERR,
                 "Pair granular/superellipsoid: midway contact solve did not converge for atoms "
                 "{} and {} on step {}; using the best point found",
                 atom->tag[i], atom->tag[j], update->ntimestep);
  if (nwarnings == MAX_WARNINGS)
    error->warning(FLERR,
                   "Pair granular/superellipsoid: further warnings about unconverged contact "
                   "solves are suppressed for this run (see the solver statistics at its end)");
}

/* ----------------------------------------------------------------------
   allocate all arrays
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::allocate()
{
  allocated = 1;
  const int n = atom->ntypes;
  const int rows = n + 1;

  // per type pair tables, indexed 1..ntypes; no pair is set until pair_coeff or mixing
  memory->create(setflag, rows, rows, "pair:setflag");
  std::fill(&setflag[0][0], &setflag[0][0] + rows * rows, 0);
  memory->create(cutsq, rows, rows, "pair:cutsq");
  memory->create(cutoff_type, rows, rows, "pair:cutoff_type");
  memory->create(normal_model, rows, rows, "pair:normal_model");
  memory->create(kn, rows, rows, "pair:kn");
  memory->create(eta_n0, rows, rows, "pair:eta_n0");
  memory->create(damping_model, rows, rows, "pair:damping_model");
  memory->create(limit_damping, rows, rows, "pair:limit_damping");
  memory->create(tangential_model, rows, rows, "pair:tangential_model");
  memory->create(kt, rows, rows, "pair:kt");
  memory->create(xgammat, rows, rows, "pair:xgammat");
  memory->create(mu, rows, rows, "pair:mu");
  kernel_coeffs = new SuperEllipsoid::ContactCoeffs[rows * rows];

  // per type largest bounding radii, for the automatic cutoff
  onerad_dynamic = new double[rows];
  onerad_frozen = new double[rows];
  maxrad_dynamic = new double[rows];
  maxrad_frozen = new double[rows];
}

/* ----------------------------------------------------------------------
   pair_style granular/superellipsoid [cutoff] [no_bounding_box]
                                      [curvature_gaussian] [geometric]
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::settings(int narg, char **arg)
{
  cutoff_global = -1.0;
  bounding_box_flag = 1;
  gaussian_flag = 0;
  geometric_flag = 0;

  int iarg = 0;
  if (narg > 0 && utils::is_double(arg[0])) {
    cutoff_global = utils::numeric(FLERR, arg[0], false, lmp);
    if (cutoff_global <= 0.0)
      error->all(FLERR, "Pair style granular/superellipsoid cutoff must be > 0, not {}", arg[0]);
    iarg = 1;
  }
  while (iarg < narg) {
    if (strcmp(arg[iarg], "no_bounding_box") == 0) {
      bounding_box_flag = 0;
    } else if (strcmp(arg[iarg], "curvature_gaussian") == 0) {
      gaussian_flag = 1;
    } else if (strcmp(arg[iarg], "geometric") == 0) {
      geometric_flag = 1;
    } else {
      error->all(FLERR, "Unknown pair_style granular/superellipsoid keyword: {}", arg[iarg]);
    }
    iarg++;
  }
}

/* ----------------------------------------------------------------------
   pair_coeff I J hooke|hertz kn eta_n0 tangential linear_history|classic kt x_gamma_t mu
              [damping mass_velocity|viscoelastic] [limit_damping] [cutoff value]
   keywords in any order after the normal model
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::coeff(int narg, char **arg)
{
  if (narg < 3) utils::missing_cmd_args(FLERR, "pair_coeff granular/superellipsoid", error);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  auto nonnegative = [&](const char *str, const char *name) {
    const double value = utils::numeric(FLERR, str, false, lmp);
    if (value < 0.0)
      error->all(FLERR, "Pair_coeff granular/superellipsoid {} must be >= 0, not {}", name, str);
    return value;
  };

  int normal_one;
  if (strcmp(arg[2], "hooke") == 0)
    normal_one = HOOKE;
  else if (strcmp(arg[2], "hertz") == 0)
    normal_one = HERTZ;
  else
    error->all(FLERR,
               "Unknown pair_coeff granular/superellipsoid normal model {}: expected "
               "hooke or hertz",
               arg[2]);
  if (narg < 5) utils::missing_cmd_args(FLERR, fmt::format("pair_coeff {}", arg[2]), error);
  const double kn_one = nonnegative(arg[3], "kn");
  const double eta_n0_one = nonnegative(arg[4], "eta_n0");

  int damping_one = VISCOELASTIC;
  int tangential_one = NONE;
  int limit_one = 0;
  double kt_one = 0.0, xgammat_one = 0.0, mu_one = 0.0;
  double cutoff_one = -1.0;

  int iarg = 5;
  while (iarg < narg) {
    if (strcmp(arg[iarg], "tangential") == 0) {
      if (iarg + 5 > narg) utils::missing_cmd_args(FLERR, "pair_coeff tangential", error);
      if (strcmp(arg[iarg + 1], "linear_history") == 0)
        tangential_one = LINEAR_HISTORY;
      else if (strcmp(arg[iarg + 1], "classic") == 0)
        tangential_one = CLASSIC;
      else
        error->all(FLERR,
                   "Unknown pair_coeff granular/superellipsoid tangential model {}: "
                   "expected linear_history or classic",
                   arg[iarg + 1]);
      kt_one = nonnegative(arg[iarg + 2], "kt");
      xgammat_one = nonnegative(arg[iarg + 3], "x_gamma_t");
      mu_one = nonnegative(arg[iarg + 4], "mu");
      iarg += 5;
    } else if (strcmp(arg[iarg], "damping") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff damping", error);
      if (strcmp(arg[iarg + 1], "mass_velocity") == 0)
        damping_one = MASS_VELOCITY;
      else if (strcmp(arg[iarg + 1], "viscoelastic") == 0)
        damping_one = VISCOELASTIC;
      else
        error->all(FLERR,
                   "Unknown pair_coeff granular/superellipsoid damping model {}: "
                   "expected mass_velocity or viscoelastic",
                   arg[iarg + 1]);
      iarg += 2;
    } else if (strcmp(arg[iarg], "limit_damping") == 0) {
      limit_one = 1;
      iarg += 1;
    } else if (strcmp(arg[iarg], "cutoff") == 0) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, "pair_coeff cutoff", error);
      cutoff_one = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (cutoff_one <= 0.0)
        error->all(FLERR, "Pair_coeff granular/superellipsoid cutoff must be > 0, not {}",
                   arg[iarg + 1]);
      iarg += 2;
    } else {
      error->all(FLERR, "Unknown pair_coeff granular/superellipsoid keyword: {}", arg[iarg]);
    }
  }

  if (tangential_one == NONE)
    error->all(FLERR,
               "Pair_coeff granular/superellipsoid {} {} requires a tangential model: "
               "add 'tangential linear_history kt x_gamma_t mu'",
               arg[0], arg[1]);
  if (kt_one == 0.0 && mu_one > 0.0)
    error->all(FLERR, "Pair_coeff granular/superellipsoid: kt must be > 0 when mu > 0");

  // every type pair i <= j of the two ranges takes these model forms and coefficients
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++, count++) {
      setflag[i][j] = 1;
      cutoff_type[i][j] = cutoff_type[j][i] = cutoff_one;
      normal_model[i][j] = normal_one;
      kn[i][j] = kn_one;
      eta_n0[i][j] = eta_n0_one;
      damping_model[i][j] = damping_one;
      limit_damping[i][j] = limit_one;
      tangential_model[i][j] = tangential_one;
      kt[i][j] = kt_one;
      xgammat[i][j] = xgammat_one;
      mu[i][j] = mu_one;
    }

  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients" + utils::errorurl(21));
}

/* ----------------------------------------------------------------------
   init specific to this pair style
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::init_style()
{
  avec = dynamic_cast<AtomVecEllipsoid *>(atom->style_match("ellipsoid"));
  if (!avec || !atom->superellipsoid_flag)
    error->all(FLERR,
               "Pair style granular/superellipsoid requires atom_style ellipsoid "
               "superellipsoid");
  if (!atom->radius_flag || !atom->rmass_flag || !atom->angmom_flag || !atom->torque_flag)
    error->all(FLERR,
               "Pair style granular/superellipsoid requires atom attributes radius, "
               "rmass, angmom and torque");
  if (comm->ghost_velocity == 0)
    error->all(FLERR,
               "Pair style granular/superellipsoid requires ghost atoms store velocity: "
               "use comm_modify vel yes");

  check_particles("init");

  epoch_ncalls = -1;    // the planes of an earlier run (or a restart file) are not used

  // every error before the neighbor request: a request left behind by a failed init
  // would point to this pair style after it is deleted (library use, tests)

  if (fix_history) {
    fix_history = dynamic_cast<FixNeighHistory *>(modify->get_fix_by_id(id_history));
    if (!fix_history) error->all(FLERR, "Could not find pair fix neigh history ID");
  }

  // effective mass: the group of a fix freeze counts as infinitely heavy, a rigid body
  // with its total mass; one of each at most, so that the partner is unambiguous

  freeze_group_bit = 0;
  fix_rigid = nullptr;
  int nfreeze = 0, nrigid = 0;
  for (const auto &ifix : modify->get_fix_list()) {
    if (utils::strmatch(ifix->style, "^freeze")) {
      freeze_group_bit = ifix->groupbit;
      nfreeze++;
    }
    if (ifix->rigid_flag) {
      fix_rigid = ifix;
      nrigid++;
    }
  }
  if (nfreeze > 1 || nrigid > 1)
    error->all(FLERR,
               "Pair style granular/superellipsoid supports one fix freeze and one rigid "
               "body fix at most, found {} and {}",
               nfreeze, nrigid);

  // half list with the "touch" bit set while the bounding spheres overlap

  neighbor->add_request(this, NeighConst::REQ_SIZE | NeighConst::REQ_HISTORY);

  // fix neigh/history replaces the dummy fix on the first init, keeping its position

  if (fix_history == nullptr) {
    fix_history = dynamic_cast<FixNeighHistory *>(modify->replace_fix(
        id_dummy, fmt::format("{} all NEIGH_HISTORY {}", id_history, static_cast<int>(HIST_SIZE)),
        1));
    fix_history->pair = this;
  }

  // largest bounding radius per type, dynamic and frozen, for the automatic cutoff

  const int ntypes = atom->ntypes;
  std::fill(onerad_dynamic, onerad_dynamic + ntypes + 1, 0.0);
  std::fill(onerad_frozen, onerad_frozen + ntypes + 1, 0.0);
  for (int k = 0; k < atom->nlocal; k++) {
    const bool frozen = atom->mask[k] & freeze_group_bit;
    double &largest = (frozen ? onerad_frozen : onerad_dynamic)[atom->type[k]];
    largest = std::max(largest, atom->radius[k]);
  }
  MPI_Allreduce(&onerad_dynamic[1], &maxrad_dynamic[1], atom->ntypes, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&onerad_frozen[1], &maxrad_frozen[1], atom->ntypes, MPI_DOUBLE, MPI_MAX, world);
}

/* ----------------------------------------------------------------------
   init for one type pair i,j and corresponding j,i: mixing, cutoff
------------------------------------------------------------------------- */

double PairGranularSuperellipsoid::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    if (normal_model[i][i] != normal_model[j][j] || damping_model[i][i] != damping_model[j][j] ||
        tangential_model[i][i] != tangential_model[j][j] ||
        limit_damping[i][i] != limit_damping[j][j])
      error->all(FLERR,
                 "Pair granular/superellipsoid: types {} and {} use different model forms "
                 "({} {} {}{} vs {} {} {}{}), cannot mix; set pair_coeff {} {} explicitly",
                 i, j, normal_names[normal_model[i][i]], damping_names[damping_model[i][i]],
                 tangential_names[tangential_model[i][i]],
                 limit_damping[i][i] ? " limit_damping" : "", normal_names[normal_model[j][j]],
                 damping_names[damping_model[j][j]], tangential_names[tangential_model[j][j]],
                 limit_damping[j][j] ? " limit_damping" : "", i, j);

    // geometric mean of every coefficient
    normal_model[i][j] = normal_model[i][i];
    damping_model[i][j] = damping_model[i][i];
    tangential_model[i][j] = tangential_model[i][i];
    limit_damping[i][j] = limit_damping[i][i];
    kn[i][j] = sqrt(kn[i][i] * kn[j][j]);
    eta_n0[i][j] = sqrt(eta_n0[i][i] * eta_n0[j][j]);
    kt[i][j] = sqrt(kt[i][i] * kt[j][j]);
    xgammat[i][j] = sqrt(xgammat[i][i] * xgammat[j][j]);
    mu[i][j] = sqrt(mu[i][i] * mu[j][j]);
    cutoff_type[i][j] = cutoff_type[j][i] = MAX(cutoff_type[i][i], cutoff_type[j][j]);
  }

  normal_model[j][i] = normal_model[i][j];
  damping_model[j][i] = damping_model[i][j];
  tangential_model[j][i] = tangential_model[i][j];
  limit_damping[j][i] = limit_damping[i][j];
  kn[j][i] = kn[i][j];
  eta_n0[j][i] = eta_n0[i][j];
  kt[j][i] = kt[i][j];
  xgammat[j][i] = xgammat[i][j];
  mu[j][i] = mu[i][j];

  SuperEllipsoid::ContactCoeffs c;
  c.normal = (normal_model[i][j] == HERTZ) ? SuperEllipsoid::NormalModel::HERTZ
                                           : SuperEllipsoid::NormalModel::HOOKE;
  c.kn = kn[i][j];
  c.eta_n0 = eta_n0[i][j];
  c.damping = (damping_model[i][j] == MASS_VELOCITY) ? SuperEllipsoid::DampingModel::MASS_VELOCITY
                                                     : SuperEllipsoid::DampingModel::VISCOELASTIC;
  c.tangential = (tangential_model[i][j] == CLASSIC)
      ? SuperEllipsoid::TangentialModel::CLASSIC
      : SuperEllipsoid::TangentialModel::LINEAR_HISTORY;
  c.kt = kt[i][j];
  c.xgammat = xgammat[i][j];
  c.mu = mu[i][j];
  c.limit_damping = limit_damping[i][j] != 0;
  const int n = atom->ntypes + 1;
  kernel_coeffs[i * n + j] = kernel_coeffs[j * n + i] = c;

  // cutoff: per pair, else global, else from the bounding radii (as pair style granular)

  double cutoff = 0.0;
  if (cutoff_type[i][j] > 0.0) {
    cutoff = cutoff_type[i][j];
  } else if (cutoff_global > 0.0) {
    cutoff = cutoff_global;
  } else if ((maxrad_dynamic[i] > 0.0 && maxrad_dynamic[j] > 0.0) ||
             (maxrad_dynamic[i] > 0.0 && maxrad_frozen[j] > 0.0) ||
             (maxrad_frozen[i] > 0.0 && maxrad_dynamic[j] > 0.0)) {
    cutoff = maxrad_dynamic[i] + maxrad_dynamic[j];
    cutoff = MAX(cutoff, maxrad_dynamic[i] + maxrad_frozen[j]);
    cutoff = MAX(cutoff, maxrad_frozen[i] + maxrad_dynamic[j]);
  } else {
    // no particle of type i or j yet: do not shrink the neighbor bins
    for (int k = 1; k <= atom->ntypes; k++) {
      cutoff = MAX(cutoff, 2.0 * maxrad_dynamic[k]);
      cutoff = MAX(cutoff, 2.0 * maxrad_frozen[k]);
    }
  }
  return cutoff;
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoid::setup()
{
  nwarnings = 0;
}

/* ----------------------------------------------------------------------
   solver statistics of the run, summed over ranks (called by Finish on all ranks)
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::finish()
{
  double local[6] = {stat_solves, stat_contacts, stat_iterations,
                     stat_failed, stat_plane,    stat_kept};
  double all[6];
  MPI_Allreduce(local, all, 6, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0 && all[0] > 0.0)
    utils::logmesg(lmp,
                   "Pair granular/superellipsoid contact solver: {:.0f} midway solves, {:.0f} "
                   "contacts, {:.3f} mean Newton iterations, {:.0f} not converged; {:.0f} of the "
                   "solves rejected by a separating plane, {:.3f} iterations per Newton solve; "
                   "{:.0f} of these rejections proven by the plane of an earlier step\n",
                   all[0], all[1], all[2] / all[0], all[3], all[4],
                   (all[0] > all[4]) ? all[2] / (all[0] - all[4]) : 0.0, all[5]);
  stat_solves = stat_contacts = stat_iterations = stat_failed = stat_plane = stat_kept = 0.0;
  nwarnings = 0;
}

/* ----------------------------------------------------------------------
   restart files hold, for each type pair i <= j, the setflag and, if set, one
   record of RESTART_RECORD doubles: the four model forms, then the coefficients.
   rank 0 writes; rank 0 reads and broadcasts the records in the same order
------------------------------------------------------------------------- */

namespace {
constexpr int RESTART_RECORD = 10;
}

void PairGranularSuperellipsoid::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (!setflag[i][j]) continue;
      const double record[RESTART_RECORD] = {static_cast<double>(normal_model[i][j]),
                                             static_cast<double>(damping_model[i][j]),
                                             static_cast<double>(tangential_model[i][j]),
                                             static_cast<double>(limit_damping[i][j]),
                                             kn[i][j],
                                             eta_n0[i][j],
                                             kt[i][j],
                                             xgammat[i][j],
                                             mu[i][j],
                                             cutoff_type[i][j]};
      fwrite(record, sizeof(double), RESTART_RECORD, fp);
    }
  }
}

void PairGranularSuperellipsoid::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();

  const int me = comm->me;
  for (int i = 1; i <= atom->ntypes; i++) {
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      double record[RESTART_RECORD];
      if (me == 0) utils::sfread(FLERR, record, sizeof(double), RESTART_RECORD, fp, nullptr, error);
      MPI_Bcast(record, RESTART_RECORD, MPI_DOUBLE, 0, world);
      normal_model[i][j] = static_cast<int>(record[0]);
      damping_model[i][j] = static_cast<int>(record[1]);
      tangential_model[i][j] = static_cast<int>(record[2]);
      limit_damping[i][j] = static_cast<int>(record[3]);
      kn[i][j] = record[4];
      eta_n0[i][j] = record[5];
      kt[i][j] = record[6];
      xgammat[i][j] = record[7];
      mu[i][j] = record[8];
      cutoff_type[i][j] = cutoff_type[j][i] = record[9];
    }
  }
}

/* ----------------------------------------------------------------------
   global settings, including the global cutoff
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::write_restart_settings(FILE *fp)
{
  fwrite(&cutoff_global, sizeof(double), 1, fp);
  fwrite(&bounding_box_flag, sizeof(int), 1, fp);
  fwrite(&gaussian_flag, sizeof(int), 1, fp);
  fwrite(&geometric_flag, sizeof(int), 1, fp);
  const int layout = HIST_SIZE;
  fwrite(&layout, sizeof(int), 1, fp);
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoid::read_restart_settings(FILE *fp)
{
  int layout = 0;
  if (comm->me == 0) {
    utils::sfread(FLERR, &cutoff_global, sizeof(double), 1, fp, nullptr, error);
    utils::sfread(FLERR, &bounding_box_flag, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &gaussian_flag, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &geometric_flag, sizeof(int), 1, fp, nullptr, error);
    utils::sfread(FLERR, &layout, sizeof(int), 1, fp, nullptr, error);
  }
  MPI_Bcast(&cutoff_global, 1, MPI_DOUBLE, 0, world);
  MPI_Bcast(&bounding_box_flag, 1, MPI_INT, 0, world);
  MPI_Bcast(&gaussian_flag, 1, MPI_INT, 0, world);
  MPI_Bcast(&geometric_flag, 1, MPI_INT, 0, world);
  MPI_Bcast(&layout, 1, MPI_INT, 0, world);

  // the contact history that fix neigh/history restores next is read with this layout
  if (layout != HIST_SIZE)
    error->all(FLERR,
               "Pair style granular/superellipsoid: the restart file was written with a "
               "contact history of {} values per pair by another version of this pair style, "
               "which uses {}",
               layout, static_cast<int>(HIST_SIZE));
}

/* ----------------------------------------------------------------------
   energy is 0 (dissipative); fforce = F_n / r with F_n the normal force
   magnitude, repulsive > 0, as pair style granular does (so fforce * r is the
   normal force, which for aspherical particles acts along n, not along r)
   svector: 0-2 tangential force on i, 3 its magnitude, 4-6 normal n (i -> j),
            7 overlap delta, 8-10 branch vector X0 - X_i
   history is read, never written
------------------------------------------------------------------------- */

double PairGranularSuperellipsoid::single(int i, int j, int /*itype*/, int /*jtype*/, double rsq,
                                          double /*factor_coul*/, double factor_lj, double &fforce)
{
  fforce = 0.0;
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  if (factor_lj == 0.0) return 0.0;

  const int nall = atom->nlocal + atom->nghost;
  if ((i >= nall) || (j >= nall))
    error->one(FLERR, "Not enough atoms for pair granular/superellipsoid single function");

  double *radius = atom->radius;
  const double radsum = radius[i] + radius[j];
  if (rsq >= radsum * radsum) return 0.0;

  // a copy of this pair's history, so single() never changes the run

  double history[HIST_SIZE] = {0.0};
  if (fix_history && fix_history->firstvalue && list) {
    const int jnum = list->numneigh[i];
    int *jlist = list->firstneigh[i];
    for (int jj = 0; jj < jnum; jj++) {
      neighprev++;
      if (neighprev >= jnum) neighprev = 0;
      if ((jlist[neighprev] & NEIGHMASK) == j) break;
    }
    if (jnum > 0 && (jlist[neighprev] & NEIGHMASK) == j)
      memcpy(history, &fix_history->firstvalue[i][HIST_SIZE * neighprev],
             HIST_SIZE * sizeof(double));
  }

  int *ellipsoid = atom->ellipsoid;
  if (!avec || ellipsoid[i] < 0 || ellipsoid[j] < 0)
    error->one(FLERR, "Pair granular/superellipsoid single function requires superellipsoids");
  const AtomVecEllipsoid::BonusSuper &bonus_i = avec->bonus_super[ellipsoid[i]];
  const AtomVecEllipsoid::BonusSuper &bonus_j = avec->bonus_super[ellipsoid[j]];

  const SuperEllipsoid::Shape shape_i = SuperEllipsoid::make_shape(
      bonus_i.shape[0], bonus_i.shape[1], bonus_i.shape[2], bonus_i.block[0], bonus_i.block[1]);
  const SuperEllipsoid::Shape shape_j = SuperEllipsoid::make_shape(
      bonus_j.shape[0], bonus_j.shape[1], bonus_j.shape[2], bonus_j.block[0], bonus_j.block[1]);
  Particle particle_i, particle_j;
  fill_particle(i, shape_i, particle_i);
  fill_particle(j, shape_j, particle_j);

  // the same pair order as compute()
  const bool swap = atom->tag[i] > atom->tag[j];
  ContactInfo info;
  const int incontact = swap ? pair_contact(atom->type[j], atom->type[i], particle_j, particle_i,
                                            history, false, false, info)
                             : pair_contact(atom->type[i], atom->type[j], particle_i, particle_j,
                                            history, false, false, info);
  if (!incontact) return 0.0;

  fforce = factor_lj * info.fnormal / sqrt(rsq);

  // normal from i to j, force on i, and its tangential part F_i + F_n n
  const double sign = swap ? -1.0 : 1.0;
  double normal[3], ft[3];
  for (int k = 0; k < 3; k++) {
    normal[k] = sign * info.normal[k];
    ft[k] = factor_lj * (sign * info.force_i[k] + info.fnormal * normal[k]);
  }
  const double *branch = swap ? info.branch_j : info.branch_i;
  svector[0] = ft[0];
  svector[1] = ft[1];
  svector[2] = ft[2];
  svector[3] = MathExtra::len3(ft);
  svector[4] = normal[0];
  svector[5] = normal[1];
  svector[6] = normal[2];
  svector[7] = info.delta;
  svector[8] = branch[0];
  svector[9] = branch[1];
  svector[10] = branch[2];
  return 0.0;
}

/* ---------------------------------------------------------------------- */

int PairGranularSuperellipsoid::pack_forward_comm(int n, int *list, double *buf, int /* pbc_flag */,
                                                  int * /* pbc */)
{
  int m = 0;
  for (int i = 0; i < n; i++) buf[m++] = mass_rigid[list[i]];
  return m;
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoid::unpack_forward_comm(int n, int first, double *buf)
{
  int m = 0;
  const int last = first + n;
  for (int i = first; i < last; i++) mass_rigid[i] = buf[m++];
}

/* ----------------------------------------------------------------------
   history of pair (j,i) from that of (i,j), for fix neigh/history:
   compute() stores every history in the order of the lower atom ID first
   (tangential displacement of that particle, its multiplier nu and separating
   axis numbering) and the midway point relative to the centre midpoint, which
   is the same for both, so the partner copy is the same values, not the
   negated ones fix neigh/history would store by default
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::transfer_history(double *source, double *target, int /*itype*/,
                                                  int /*jtype*/)
{
  for (int k = 0; k < HIST_SIZE; k++) target[k] = source[k];
}

/* ----------------------------------------------------------------------
   memory usage of per-type and per-atom arrays
------------------------------------------------------------------------- */

double PairGranularSuperellipsoid::memory_usage()
{
  double bytes = Pair::memory_usage();
  const double ntypes1 = atom->ntypes + 1.0;
  if (allocated)
    bytes += ntypes1 * ntypes1 *
            (6 * sizeof(int) + 7 * sizeof(double) + sizeof(SuperEllipsoid::ContactCoeffs)) +
        4 * ntypes1 * sizeof(double);
  bytes += (double) nmax_rigid * sizeof(double);
  bytes += (double) nmax_body * (sizeof(Particle) + sizeof(int));
  bytes += (double) nmax_ref * 4 * sizeof(double);
  bytes += (double) shape_table->shapes.capacity() * sizeof(SuperEllipsoid::Shape);
  bytes += (double) shape_table->index_of.size() *
          (sizeof(std::array<double, 5>) + sizeof(int) + 2 * sizeof(void *)) +
      (double) shape_table->index_of.bucket_count() * sizeof(void *);
  return bytes;
}
