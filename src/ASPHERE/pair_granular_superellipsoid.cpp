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
   Thin adapter: parse (into LAMMPS' granular models, GRANULAR package),
   gather per-atom bodies once per step, loop over neighbours, call the
   kernel's contact protocol (namespace SuperEllipsoid) for the geometry and
   the granular model for the forces, scatter forces, torques, heat, virial.

   Conventions: the kernel's normal n points from i towards j, the contact
   point X0 is the midway point, branch vectors are X0 - X_i and X0 - X_j;
   LAMMPS' granular models take nx = -n (from j to i) and return the force on i.
   Every pair is computed with the lower atom ID as body i, so that (i,j) and
   (j,i) (newton off, other ranks, rebuilt lists) give the same numbers and
   store the same history.
------------------------------------------------------------------------- */

#include "pair_granular_superellipsoid.h"

#include "atom.h"
#include "atom_vec_ellipsoid.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "error.h"
#include "fix.h"
#include "fix_dummy.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "gran_sub_mod.h"
#include "granular_model_superellipsoid.h"
#include "input.h"
#include "math_extra.h"
#include "memory.h"
#include "modify.h"
#include "neigh_list.h"
#include "neigh_request.h"
#include "neighbor.h"
#include "update.h"

#include "superellipsoid_atoms.h"
#include "superellipsoid_protocol.h"
#include "superellipsoid_shape.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <vector>

using namespace LAMMPS_NS;
using Granular_NS::GranularModelSuperellipsoid;
using SuperEllipsoid::PairCache;

namespace {

using SuperEllipsoid::Mat3;
using SuperEllipsoid::Vec3;

constexpr int MAX_WARNINGS = 10;    // warnings per run and rank about failed solves
// single(): the 12 extra values of pair granular, then the contact geometry, then those of
// the sub-models (heat)
constexpr int SVECTOR_GRANULAR = 12;
constexpr int SVECTOR_GEOMETRY = 7;

using SuperellipsoidAtoms::angular_velocity;
using SuperellipsoidAtoms::bad_particle;
using SuperellipsoidAtoms::place_body;
using SuperellipsoidAtoms::point_velocity;

}    // namespace

/* ----------------------------------------------------------------------
   what the pair loop reads of an owned or ghost atom, packed
------------------------------------------------------------------------- */

struct alignas(64) PairGranularSuperellipsoid::Particle {
  // the first two cache lines: what every pair test reads (shape, centre (= x), rotation,
  // rotation chord since the epoch's start, bounding radius)
  SuperEllipsoid::PlacedBody placed;
  // then what only a touching pair reads
  double mass;        // of the rigid body the atom belongs to, if any
  double omega[3];    // space-frame angular velocity from angmom, principal inertia
  double v[3];
  int frozen;    // in the group of a fix freeze: infinitely heavy
};

/* ---------------------------------------------------------------------- */

PairGranularSuperellipsoid::PairGranularSuperellipsoid(LAMMPS *lmp) :
    Pair(lmp), model_index(nullptr), pair_model(nullptr), pair_settings(nullptr),
    cutoff_type(nullptr), reach(nullptr), onerad_dynamic(nullptr), onerad_frozen(nullptr),
    maxrad_dynamic(nullptr), maxrad_frozen(nullptr), fix_dummy(nullptr), fix_history(nullptr),
    id_dummy(nullptr), id_history(nullptr), avec(nullptr), fix_rigid(nullptr), mass_rigid(nullptr),
    shape_table(new ShapeTable), particles(nullptr), quat_ref(nullptr)
{
  single_enable = 1;
  no_virial_fdotr_compute = 1;
  centroidstressflag = CENTROID_NOTAVAIL;
  finitecutflag = 1;
  respa_enable = 0;    // run_style respa only through its "pair" keyword
  beyond_contact = 0;
  nondefault_history_transfer = 1;

  single_extra = SVECTOR_GRANULAR + SVECTOR_GEOMETRY;
  svector = new double[single_extra];

  // forward communication of rigid body masses
  comm_forward = 1;

  history_size = PairCache::SIZE;
  heat_flag = 0;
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
  nmax_ref = 0;
  std::fill(stats, stats + NSTATS, 0.0);
  nwarnings = 0;
  scratch.resize(1);
  models_version = 0;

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
    memory->destroy(model_index);
    delete[] pair_model[0];
    delete[] pair_model;
    memory->destroy(cutoff_type);
    memory->destroy(reach);
    delete[] pair_settings[0];
    delete[] pair_settings;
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
  prepare_step();
  LoopScratch &s = scratch[0];
  s.heatflow = heat_flag ? atom->heatflow : nullptr;
  s.models = pair_model;
  pair_loop(0, list->inum, s, atom->f, atom->torque, nullptr);
  finish_step();
}

/* ----------------------------------------------------------------------
   everything of a step before the pair loop: rigid body masses, checks at
   rebuilds, the particles, the protocol's settings of this step
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::prepare_step()
{
  // the models (and the threads' copies: fix dt/reset changes dt without an init)
  const bool history_update = (update->setupflag == 0);
  for (auto &m : models) m->history_update = history_update;
  for (auto &t : scratch)
    for (auto &m : t.copies) {
      m->history_update = history_update;
      m->dt = update->dt;
    }

  if (fix_rigid && neighbor->ago == 0) update_rigid_masses();

  // atoms may have arrived since init: check shapes and sizes whenever the lists are rebuilt

  if (neighbor->ago == 0) {
    check_particles("run");
    check_sizes("run");
    check_shape_range("run");
  }
  gather_bodies();

  const int ntypes = atom->ntypes;
  for (int itype = 1; itype <= ntypes; itype++)
    for (int jtype = 1; jtype <= ntypes; jtype++) {
      SuperEllipsoid::PairSettings &set = pair_settings[itype][jtype];
      set.update = history_update;
      set.planes = !planes_fresh;
      set.epoch = plane_epoch;
    }
  for (auto &t : scratch) {
    std::fill(t.stats, t.stats + NSTATS, 0.0);
    t.unconverged.clear();
    t.error.clear();
  }
}

/* ----------------------------------------------------------------------
   the pairs of ilist[iifrom .. iito - 1]: contact, forces and torques into f
   and torque (with newton pair on also on ghosts), heat into s.heatflow, virial
   through tally(); thr: the caller's per-thread data, for tally()
------------------------------------------------------------------------- */

[[gnu::hot]] void PairGranularSuperellipsoid::pair_loop(int iifrom, int iito, LoopScratch &s,
                                                        double **f, double **torque, void *thr)
{
  // read in the pair loop: the particles (positions, bounding radii, ...), types and IDs (for
  // the pair order); accumulated: forces and torques (on ghosts too with newton pair on)
  const int *const type = atom->type;
  const tagint *const tag = atom->tag;
  const double *const special_lj = force->special_lj;
  double *const heatflow = s.heatflow;
  const int nlocal = atom->nlocal;
  const int newton_pair = force->newton_pair;

  const int *const ilist = list->ilist;
  const int *const numneigh = list->numneigh;
  int **firstneigh = list->firstneigh;
  int **firsttouch = fix_history->firstflag;
  double **firsthistory = fix_history->firstvalue;

  const bool small_box = !image_shifts.empty();

  // the bounding-sphere test reads LAMMPS' compact x and radius (copied into the particles:
  // the same values), the particle only for the pairs it lets through
  double **const x = atom->x;
  const double *const radius = atom->radius;

  ContactForces cf;
  for (int ii = iifrom; ii < iito; ii++) {
    const int i = ilist[ii];
    const double xtmp = x[i][0], ytmp = x[i][1], ztmp = x[i][2], radi = radius[i];
    const double *const reach_i = reach[type[i]];
    int *touch = firsttouch[i];
    double *allhistory = firsthistory[i];
    int *jlist = firstneigh[i];
    const int jnum = numneigh[i];

    for (int jj = 0; jj < jnum; jj++) {
      int j = jlist[jj];
      const double factor_lj = special_lj[sbmask(j)];
      j &= NEIGHMASK;
      if (factor_lj == 0.0) continue;

      double *history = &allhistory[history_size * jj];
      const double delx = xtmp - x[j][0];
      const double dely = ytmp - x[j][1];
      const double delz = ztmp - x[j][2];
      const double rsq = delx * delx + dely * dely + delz * delz;
      double radsum = radi + radius[j];
      if (beyond_contact) radsum += reach_i[type[j]];

      // bounding spheres apart: forget everything about this pair (a pair not flagged holds
      // zeros already: set so by this loop, or by fix neigh/history for a new neighbour)

      if (rsq >= radsum * radsum) {
        if (touch[jj]) {
          touch[jj] = 0;
          std::fill(history, history + history_size, 0.0);
        }
        continue;
      }

      // bounding spheres overlap: keep the geometric caches alive, unless an image of the
      // same pair overlaps too: fix neigh/history, which keys histories by atom ID, would
      // hand one's history to the other at the next rebuild. Such a pair keeps a history
      // only while in contact, and in contact through two images at once is an error
      touch[jj] = 1;
      const double del[3] = {delx, dely, delz};
      const bool twin = small_box && twin_image(i, j, del, radsum);

      // with newton pair off a pair of an owned atom and a ghost is computed by the owners of
      // both (the same numbers): the statistics count it where the lower ID is owned
      const double once = (newton_pair || j < nlocal || tag[i] < tag[j]) ? 1.0 : 0.0;
      const int incontact =
          pair_contact(i, j, particles[i], particles[j], history, once, true, s, cf, nullptr);

      if (twin) {
        if (!incontact) {
          touch[jj] = 0;
          std::fill(history, history + history_size, 0.0);
          continue;
        }
        check_twin_contact(i, j, del, radsum, s);
      }
      if (!incontact) continue;
      s.stats[STAT_CONTACTS] += once;

      double fi[3], ti[3], tj[3];
      for (int k = 0; k < 3; k++) {
        fi[k] = factor_lj * cf.force_i[k];
        ti[k] = factor_lj * cf.torque_i[k];
        tj[k] = factor_lj * cf.torque_j[k];
      }

      MathExtra::add3(f[i], fi, f[i]);
      MathExtra::add3(torque[i], ti, torque[i]);
      if (heatflow) heatflow[i] += factor_lj * cf.heat_i;
      if (newton_pair || j < nlocal) {
        MathExtra::sub3(f[j], fi, f[j]);
        MathExtra::add3(torque[j], tj, torque[j]);
        if (heatflow) heatflow[j] -= factor_lj * cf.heat_i;
      }

      // virial of the centre-of-mass motion: the branch vectors r_cj - r_ci = X_i - X_j,
      // the torques do not enter the translational pressure

      if (evflag) tally(i, j, nlocal, newton_pair, fi, del, thr);
    }
  }
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoid::tally(int i, int j, int nlocal, int newton_pair, const double *fi,
                                       const double *del, void * /*thr*/)
{
  ev_tally_xyz(i, j, nlocal, newton_pair, 0.0, 0.0, fi[0], fi[1], fi[2], del[0], del[1], del[2]);
}

/* ----------------------------------------------------------------------
   after the pair loop: the threads' statistics summed, their first error
   raised, their unconverged pairs warned about (at most MAX_WARNINGS a run)
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::finish_step()
{
  for (const auto &t : scratch)
    if (!t.error.empty()) error->one(FLERR, t.error);
  for (const auto &t : scratch) {
    for (int k = 0; k < NSTATS; k++) stats[k] += t.stats[k];
    for (const auto &pair : t.unconverged) {
      if (nwarnings >= MAX_WARNINGS) break;
      nwarnings++;
      error->warning(FLERR,
                     "Pair granular/superellipsoid: midway contact solve did not converge for "
                     "atoms {} and {} on step {}; using the best point found",
                     pair.first, pair.second, update->ntimestep);
      if (nwarnings == MAX_WARNINGS)
        error->warning(FLERR,
                       "Pair granular/superellipsoid: further warnings about unconverged "
                       "contact solves are suppressed for this run (see the solver statistics "
                       "at its end)");
    }
  }
  if (update->setupflag == 0) planes_fresh = 0;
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
   m_eff of a contact: a rigid body counts with its total mass, a particle of
   the fix freeze group as infinitely heavy (as pair granular)
------------------------------------------------------------------------- */

inline double PairGranularSuperellipsoid::effective_mass(const Particle &pi, const Particle &pj)
{
  if (pj.frozen) return pi.mass;
  if (pi.frozen) return pj.mass;
  return pi.mass * pj.mass / (pi.mass + pj.mass);
}

/* ----------------------------------------------------------------------
   one pair of owned or ghost atoms i, j whose bounding spheres overlap,
   computed with the lower atom ID as the kernel's body i: the contact
   protocol, then the granular model of the type pair.
   history: this pair's slot (the protocol's cache, then the model's history)
   or a copy; count: weight of the pair in the solver statistics; live: false
   for single() and computes (no kept planes, nothing advances).
   Returns 1 if in contact, with the force on i, the torques on i and j and the
   heat flow into i in cf, and the geometry in report (if not null).
   Inline in the pair loop (most pairs end at the protocol's rejections), the
   model's part out of line
------------------------------------------------------------------------- */

inline int PairGranularSuperellipsoid::pair_contact(int i, int j, const Particle &pi,
                                                    const Particle &pj, double *history,
                                                    double count, bool live, LoopScratch &s,
                                                    ContactForces &cf, ContactReport *report)
{
  const tagint *const tag = atom->tag;
  const bool swap = tag[i] > tag[j];
  const int a = swap ? j : i, b = swap ? i : j;
  const Particle &pa = swap ? pj : pi, &pb = swap ? pi : pj;
  const int atype = atom->type[a], btype = atom->type[b];

  SuperEllipsoid::PairContact c;
  if (live) {
    SuperEllipsoid::pair_contact_step(pa.placed, pb.placed, history, pair_settings[atype][btype],
                                      c);
  } else {
    SuperEllipsoid::PairSettings set = pair_settings[atype][btype];
    set.update = set.planes = false;
    SuperEllipsoid::pair_contact_step(pa.placed, pb.placed, history, set, c);
  }
  if (c.solved && count > 0.0) {
    s.stats[STAT_SOLVES] += count;
    s.stats[STAT_ITERATIONS] += count * c.iterations;
    s.stats[STAT_PLANE] += count * c.plane_rejected;
    s.stats[STAT_KEPT] += count * c.plane_kept;
    if (!c.converged) {
      s.stats[STAT_FAILED] += count;
      if (s.unconverged.size() < MAX_WARNINGS) s.unconverged.emplace_back(tag[a], tag[b]);
    }
  }

  // the model's history is zero unless the pair was in contact at the last step
  if (!c.geometry) {
    if (c.was_touching) std::fill(history + PairCache::SIZE, history + history_size, 0.0);
    return 0;
  }
  return contact_forces(a, b, pa, pb, swap, c, history, s, cf, report);
}

/* ----------------------------------------------------------------------
   the part of pair_contact() for a pair with a contact geometry (in contact, or
   in reach of a model acting beyond contact): the granular model of the type
   pair; a, b, pa, pb: the pair in the kernel's order (the lower ID first),
   swap: that order is not the caller's
------------------------------------------------------------------------- */

[[gnu::hot]] int PairGranularSuperellipsoid::contact_forces(int a, int b, const Particle &pa,
                                                            const Particle &pb, bool swap,
                                                            const SuperEllipsoid::PairContact &c,
                                                            double *history, LoopScratch &s,
                                                            ContactForces &cf,
                                                            ContactReport *report)
{
  GranularModelSuperellipsoid *const model = s.models[atom->type[a]][atom->type[b]];
  double *const model_history = history + PairCache::SIZE;
  const int model_size = history_size - PairCache::SIZE;

  // the model's inputs, in its conventions (nx from b to a)
  GranularModelSuperellipsoid::Contact k;
  const Vec3 &ca = pa.placed.body.center, &cb = pb.placed.body.center;
  for (int d = 0; d < 3; d++) {
    k.nx[d] = -c.normal[d];
    k.branch_i[d] = c.point[d] - ca[d];
    k.branch_j[d] = c.point[d] - cb[d];
    k.omegai[d] = pa.omega[d];
    k.omegaj[d] = pb.omega[d];
  }
  point_velocity(pa.v, pa.omega, k.branch_i, k.vi);
  point_velocity(pb.v, pb.omega, k.branch_j, k.vj);
  k.delta = c.delta;
  k.curvature_radius = c.curvature_radius;
  k.contact_radius = c.contact_radius;
  k.radius_cap = std::min(pa.placed.radius, pb.placed.radius);
  k.meff = effective_mass(pa, pb);

  // separated but in reach of a model acting beyond contact: its own rule
  if (!c.touching) {
    if (!model->in_contact(k, c.was_touching)) {
      std::fill(model_history, model_history + model_size, 0.0);
      return 0;
    }
    history[PairCache::TOUCH] = 1.0;
  }

  if (heat_flag) {
    model->Ti = atom->temperature[a];
    model->Tj = atom->temperature[b];
  }
  model->compute(k, model_history);

  // back to the order i, j
  const double sign = swap ? -1.0 : 1.0;
  for (int d = 0; d < 3; d++) {
    cf.force_i[d] = sign * model->forces[d];
    cf.torque_i[d] = swap ? model->torquesj[d] : model->torquesi[d];
    cf.torque_j[d] = swap ? model->torquesi[d] : model->torquesj[d];
  }
  cf.heat_i = heat_flag ? sign * model->dq : 0.0;

  if (report) {
    for (int d = 0; d < 3; d++) {
      report->normal[d] = sign * c.normal[d];
      report->point[d] = c.point[d];
      report->force[d] = cf.force_i[d];
    }
    report->delta = c.delta;
    report->fnormal = model->Fntot;
  }
  return 1;
}

void PairGranularSuperellipsoid::fill_particle(int i, const SuperEllipsoid::Shape &shape,
                                               Particle &p) const
{
  const AtomVecEllipsoid::BonusSuper &b = avec->bonus_super[atom->ellipsoid[i]];
  place_body(b, atom->x[i], shape, p.placed.body);
  angular_velocity(p.placed.body, atom->angmom[i], b.inertia, p.omega);
  p.placed.radius = atom->radius[i];
  p.placed.chord = 0.0;
  p.mass = (fix_rigid && mass_rigid[i] > 0.0) ? mass_rigid[i] : atom->rmass[i];
  for (int k = 0; k < 3; k++) p.v[k] = atom->v[i][k];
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
    particles[i].placed.chord =
        SuperEllipsoid::rotation_chord(bonus[ellipsoid[i]].quat, quat_ref[i]);
}

/* ----------------------------------------------------------------------
   every owned particle must be a superellipsoid with positive half axes,
   2 <= n1, n2 <= MAX_BLOCKINESS (convex, within the solver's range) and a
   unit quaternion; collective, so every rank reports the same error (the
   first kind found of bad_particle())
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::check_particles(const char *where)
{
  AtomVecEllipsoid::BonusSuper *bonus = avec->bonus_super;
  int *ellipsoid = atom->ellipsoid;
  tagint *tag = atom->tag;

  constexpr int NKIND = 3;
  bigint nbad[NKIND] = {0, 0, 0};
  tagint first[NKIND] = {MAXTAGINT, MAXTAGINT, MAXTAGINT};
  for (int i = 0; i < atom->nlocal; i++) {
    const int why = (ellipsoid[i] < 0) ? 1 : bad_particle(bonus[ellipsoid[i]]);
    if (why) {
      nbad[why - 1]++;
      if (tag[i] < first[why - 1]) first[why - 1] = tag[i];
    }
  }

  bigint nbad_kind[NKIND];
  MPI_Allreduce(nbad, nbad_kind, NKIND, MPI_LMP_BIGINT, MPI_SUM, world);
  int kind = 0;
  while (kind < NKIND && nbad_kind[kind] == 0) kind++;
  if (kind == NKIND) return;
  const bigint nbad_all = nbad_kind[kind];

  tagint first_all;
  MPI_Allreduce(&first[kind], &first_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);

  // half axes, blockiness and quaternion of the first offending atom, from its owner
  double values[9] = {0.0}, values_all[9];
  for (int i = 0; i < atom->nlocal; i++)
    if (tag[i] == first_all && ellipsoid[i] >= 0) {
      const AtomVecEllipsoid::BonusSuper &b = bonus[ellipsoid[i]];
      for (int k = 0; k < 3; k++) values[k] = b.shape[k];
      for (int k = 0; k < 2; k++) values[3 + k] = b.block[k];
      for (int k = 0; k < 4; k++) values[5 + k] = b.quat[k];
    }
  MPI_Allreduce(values, values_all, 9, MPI_DOUBLE, MPI_SUM, world);

  if (kind == 1)
    error->all(FLERR,
               "Pair style granular/superellipsoid supports blockiness 2 <= n1, n2 <= {} ({}): {} "
               "particle(s) beyond it, first atom ID {} with block {} {}",
               SuperEllipsoid::MAX_BLOCKINESS, where, nbad_all, first_all, values_all[3],
               values_all[4]);
  if (kind == 2)
    error->all(FLERR,
               "Pair style granular/superellipsoid requires every particle's orientation to be "
               "a unit quaternion ({}): {} particle(s) without one, first atom ID {} with "
               "quaternion {} {} {} {} (set it with the data file's Ellipsoids section or "
               "set quat)",
               where, nbad_all, first_all, values_all[5], values_all[6], values_all[7],
               values_all[8]);
  error->all(FLERR,
             "Pair style granular/superellipsoid requires every particle to be a superellipsoid "
             "with positive shape and blockiness n1, n2 >= 2 ({}): {} particle(s) violate it, "
             "first atom ID {} with half axes {} {} {} and block {} {}",
             where, nbad_all, first_all, values_all[0], values_all[1], values_all[2], values_all[3],
             values_all[4]);
}

/* ----------------------------------------------------------------------
   the shapes present must lie in the range where the contact solver converges
   (kernel test aspect_ratio_sweep, collective): aspect ratios (largest over
   smallest half axis) up to MAX_ASPECT, and a particle of aspect ratio above
   MAX_ASPECT_ANY_SIZE only against particles at most MAX_SIZE_RATIO times larger
   (largest half axes; a 100:1 body against one 10 to 100 times larger fails in
   up to 1 of 10 new contacts, an elongated body larger than the other does not
   fail up to 100 times larger), per type pair of this style from the extremes of
   its types. Type pairs whose particles are all frozen
   never interact, excluded ones (neigh_modify exclude type) never meet: not checked
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::check_shape_range(const char *where) const
{
  constexpr double MAX_ASPECT_ANY_SIZE = 10.0, MAX_SIZE_RATIO = 3.0;
  const int ntypes = atom->ntypes;
  AtomVecEllipsoid::BonusSuper *bonus = avec->bonus_super;
  // per type: largest aspect ratio, largest and (as -) smallest largest half axis
  std::vector<double> local(3 * (ntypes + 1), -HUGE_VAL), all(3 * (ntypes + 1));
  bigint nbad = 0;
  tagint first = MAXTAGINT;
  for (int i = 0; i < atom->nlocal; i++) {
    if (atom->ellipsoid[i] < 0) continue;
    const double *h = bonus[atom->ellipsoid[i]].shape;
    const double big = std::max({h[0], h[1], h[2]}), aspect = big / std::min({h[0], h[1], h[2]});
    double *t = &local[3 * atom->type[i]];
    t[0] = std::max(t[0], aspect);
    t[1] = std::max(t[1], big);
    t[2] = std::max(t[2], -big);
    if (!(aspect <= SuperEllipsoid::MAX_ASPECT)) {
      nbad++;
      first = std::min(first, atom->tag[i]);
    }
  }
  bigint nbad_all;
  MPI_Allreduce(&nbad, &nbad_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (nbad_all) {
    tagint first_all;
    MPI_Allreduce(&first, &first_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
    error->all(FLERR,
               "Pair style granular/superellipsoid supports aspect ratios (largest over smallest "
               "half axis) up to {} ({}): {} particle(s) beyond it, first atom ID {}; for a "
               "floor or a wall use fix wall/gran/superellipsoid or wall/gran/region/"
               "superellipsoid",
               SuperEllipsoid::MAX_ASPECT, where, nbad_all, first_all);
  }
  MPI_Allreduce(local.data(), all.data(), 3 * (ntypes + 1), MPI_DOUBLE, MPI_MAX, world);

  auto excluded = [this](int i, int j) {    // neigh_modify exclude type i j
    for (int k = 0; k < neighbor->nex_type; k++)
      if ((neighbor->ex1_type[k] == i && neighbor->ex2_type[k] == j) ||
          (neighbor->ex1_type[k] == j && neighbor->ex2_type[k] == i))
        return true;
    return false;
  };
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      if (!(setflag[i][j] || (setflag[i][i] && setflag[j][j]))) continue;
      if (contact_distance(i, j) == 0.0 || excluded(i, j)) continue;
      const double big = std::max(all[3 * i + 1], all[3 * j + 1]);
      for (const int t : {i, j}) {    // t's particles the smaller ones
        const double aspect = all[3 * t], small = -all[3 * t + 2];
        if (!(aspect > MAX_ASPECT_ANY_SIZE) || big <= MAX_SIZE_RATIO * small) continue;
        error->all(FLERR,
                   "Pair style granular/superellipsoid supports particles of aspect ratio above "
                   "{} only against particles at most {} times larger (largest half axes) ({}): "
                   "atom type {} has aspect ratios up to {:.8g} and largest half axes down to "
                   "{:.8g}, atom types {} and {} up to {:.8g}; for a floor or a wall use fix "
                   "wall/gran/superellipsoid or wall/gran/region/superellipsoid, else exclude "
                   "the pair (neigh_modify exclude type) or make the shapes less elongated",
                   MAX_ASPECT_ANY_SIZE, MAX_SIZE_RATIO, where, t, aspect, small, i, j, big);
      }
    }
}

/* ----------------------------------------------------------------------
   true if the bounding spheres of i and j (centre distance del = x_i - x_j,
   radius sum radsum, overlapping) also overlap through another periodic image,
   or if j is an image of i itself (only when image_shifts is not empty)
------------------------------------------------------------------------- */

bool PairGranularSuperellipsoid::twin_image(int i, int j, const double *del, double radsum) const
{
  if (atom->tag[i] == atom->tag[j]) return true;
  for (const auto &s : image_shifts) {
    const double d[3] = {del[0] + s[0], del[1] + s[1], del[2] + s[2]};
    if (MathExtra::lensq3(d) < radsum * radsum) return true;
  }
  return false;
}

/* ----------------------------------------------------------------------
   i and j are in contact and have a twin image (twin_image()): an error if
   j is an image of i, or if the twin images are in contact as well
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::check_twin_contact(int i, int j, const double *del, double radsum,
                                                    LoopScratch &s)
{
  const tagint *tag = atom->tag;
  if (!s.error.empty()) return;
  if (tag[i] == tag[j]) {
    s.error = fmt::format(
        "Pair style granular/superellipsoid: atom {} touches its own periodic image "
        "(bounding radius {:.8g}): the periodic box is too small for this particle; use "
        "a box wider than its bounding diameter {:.8g} along the periodic directions, or "
        "a non-periodic boundary",
        tag[i], atom->radius[i], 2.0 * atom->radius[i]);
    return;
  }

  // the other images of j whose bounding spheres overlap i's: in contact too?
  const Particle &pi = particles[i];
  for (const auto &shift : image_shifts) {
    const double d[3] = {del[0] + shift[0], del[1] + shift[1], del[2] + shift[2]};
    if (MathExtra::lensq3(d) >= radsum * radsum) continue;
    Particle pj = particles[j];
    for (int k = 0; k < 3; k++) pj.placed.body.center[k] -= shift[k];
    std::vector<double> history(history_size, 0.0);
    ContactForces cf;
    if (pair_contact(i, j, pi, pj, history.data(), 0.0, false, s, cf, nullptr)) {
      s.error = fmt::format(
          "Pair style granular/superellipsoid: atoms {} and {} touch directly and through "
          "a periodic image at once (periodic shift {:.8g} {:.8g} {:.8g}): the periodic box "
          "is too small for these particles, their contact histories cannot be kept "
          "apart; use a box wider than twice the sum of their bounding radii ({:.8g}) "
          "along the periodic directions, or a non-periodic boundary",
          tag[i], tag[j], shift[0], shift[1], shift[2], 2.0 * radsum);
      return;
    }
  }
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
  memory->create(model_index, rows, rows, "pair:model_index");
  std::fill(&model_index[0][0], &model_index[0][0] + rows * rows, -1);
  pair_model = new GranularModelSuperellipsoid **[rows];
  pair_model[0] = new GranularModelSuperellipsoid *[rows * rows]();
  for (int i = 1; i < rows; i++) pair_model[i] = pair_model[0] + i * rows;
  memory->create(reach, rows, rows, "pair:reach");
  std::fill(&reach[0][0], &reach[0][0] + rows * rows, 0.0);
  pair_settings = new SuperEllipsoid::PairSettings *[rows];
  pair_settings[0] = new SuperEllipsoid::PairSettings[rows * rows];
  for (int i = 1; i < rows; i++) pair_settings[i] = pair_settings[0] + i * rows;

  // per type largest bounding radii, for the automatic cutoff
  onerad_dynamic = new double[rows];
  onerad_frozen = new double[rows];
  maxrad_dynamic = new double[rows];
  maxrad_frozen = new double[rows];
  std::fill(maxrad_dynamic, maxrad_dynamic + rows, 0.0);
  std::fill(maxrad_frozen, maxrad_frozen + rows, 0.0);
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
   pair_coeff I J normal_model args [tangential ...] [damping ...] [rolling ...]
              [twisting ...] [heat ...] [limit_damping] [cutoff value]:
   the syntax of pair granular (GranularModelSuperellipsoid::parse())
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::coeff(int narg, char **arg)
{
  if (narg < 3) utils::missing_cmd_args(FLERR, "pair_coeff granular/superellipsoid", error);
  if (!allocated) allocate();

  int ilo, ihi, jlo, jhi;
  utils::bounds(FLERR, arg[0], 1, atom->ntypes, ilo, ihi, error);
  utils::bounds(FLERR, arg[1], 1, atom->ntypes, jlo, jhi, error);

  auto model = std::make_unique<GranularModelSuperellipsoid>(lmp);
  double cutoff_one = -1.0;
  const int iarg = model->parse(arg, 2, narg, "pair_coeff granular/superellipsoid", &cutoff_one);
  if (iarg < narg)
    error->all(FLERR, "Unknown pair_coeff granular/superellipsoid keyword: {}", arg[iarg]);
  models.push_back(std::move(model));

  // every type pair i <= j of the two ranges takes this model
  int count = 0;
  for (int i = ilo; i <= ihi; i++)
    for (int j = std::max(jlo, i); j <= jhi; j++, count++) {
      setflag[i][j] = 1;
      model_index[i][j] = static_cast<int>(models.size()) - 1;
      cutoff_type[i][j] = cutoff_type[j][i] = cutoff_one;
    }
  if (count == 0) error->all(FLERR, "Incorrect args for pair coefficients" + utils::errorurl(21));
  prune_models();
}

/* ----------------------------------------------------------------------
   the layout of the models' contact history after the protocol's cache: per
   sub-model kind the doubles of the largest history of that kind (every
   model keeps it at the same offset)
------------------------------------------------------------------------- */

std::vector<int> PairGranularSuperellipsoid::models_layout() const
{
  std::vector<int> size_max(Granular_NS::NSUBMODELS, 0);
  for (const auto &m : models)
    for (int k = 0; k < Granular_NS::NSUBMODELS; k++)
      size_max[k] = std::max(size_max[k], m->sub_models[k]->size_history);
  return size_max;
}

/* ----------------------------------------------------------------------
   delete the models no type pair set by pair_coeff refers to (pair_coeff given
   again, mixed models of an earlier init, which init_one() mixes anew)
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::prune_models()
{
  const int ntypes = atom->ntypes;
  std::vector<int> renumber(models.size(), -1);
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++)
      if (setflag[i][j] && model_index[i][j] >= 0) renumber[model_index[i][j]] = 0;
  int kept = 0;
  for (size_t m = 0; m < models.size(); m++)
    if (renumber[m] == 0) {
      renumber[m] = kept;
      if (static_cast<int>(m) != kept) models[kept] = std::move(models[m]);
      kept++;
    }
  models.resize(kept);
  for (int i = 1; i <= ntypes; i++)
    for (int j = 1; j <= ntypes; j++) {
      model_index[i][j] = (i <= j && setflag[i][j]) ? renumber[model_index[i][j]] : -1;
      pair_model[i][j] = nullptr;
    }
}

/* ----------------------------------------------------------------------
   the sub-model names of the model of type pair i,i, for messages
------------------------------------------------------------------------- */

std::string PairGranularSuperellipsoid::model_forms(int i) const
{
  using namespace Granular_NS;
  const auto &m = models[model_index[i][i]];
  std::string forms;
  for (int k : {NORMAL, DAMPING, TANGENTIAL, ROLLING, TWISTING, HEAT}) {
    const std::string &name = m->sub_models[k]->name;
    if (k <= TANGENTIAL || name != "none") forms += (forms.empty() ? "" : " ") + name;
  }
  return forms;
}

/* ----------------------------------------------------------------------
   init specific to this pair style
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::init_style()
{
  // pair_write (Pair::write_file(), not virtual) initialises the pair style, then tabulates
  // single() over distances: meaningless here, refused before it writes a table of zeros
  if (input->command && strcmp(input->command, "pair_write") == 0)
    error->all(FLERR,
               "Pair style granular/superellipsoid does not support pair_write: its forces "
               "depend on the shapes, orientations and contact history of two particles, not "
               "on their distance alone");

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

  // what the models need: heat, beyond contact; the history of each sub-model kind at the
  // same offset in every model (the largest of its kind), after the protocol's cache

  prune_models();
  models_version++;
  heat_flag = 0;
  beyond_contact = 0;
  int extra_svector = 0;
  for (const auto &m : models) {
    if (m->sub_models[Granular_NS::HEAT]->name != "none") heat_flag = 1;
    if (m->acts_beyond_contact()) beyond_contact = 1;
    extra_svector = std::max(extra_svector, m->nsvector);
  }
  const std::vector<int> size_max = models_layout();
  if (heat_flag && (!atom->temperature_flag || !atom->heatflow_flag))
    error->all(FLERR,
               "Pair style granular/superellipsoid: heat conduction needs the per-atom "
               "temperature and heatflow properties (fix property/atom temperature heatflow, "
               "with fix heat/flow to integrate them)");
  int new_size = PairCache::SIZE;
  for (int k = 0; k < Granular_NS::NSUBMODELS; k++) new_size += size_max[k];

  // the contact histories of a restart file, restored by the first fix neigh/history, are
  // read with the layout of the models they were written with: other models must have it
  if (!fix_history && !restart_layout.empty() && size_max != restart_layout) {
    int restart_size = PairCache::SIZE;
    for (int n : restart_layout) restart_size += n;
    error->all(FLERR,
               "Pair style granular/superellipsoid: the models of pair_coeff need another "
               "contact history ({} values per pair) than those of the restart file ({}), "
               "whose contacts cannot be continued with them: keep sub-models with the same "
               "histories, or continue from a data file (write_data keeps no contact history)",
               new_size, restart_size);
  }

  // other models than in the earlier runs, with another history: it starts afresh (a
  // pair_style command of the same style keeps this instance, and with it the fix)
  if (fix_history && size_max != history_layout) {
    if (comm->me == 0)
      error->warning(FLERR,
                     "Pair style granular/superellipsoid: the models of pair_coeff need another "
                     "contact history ({} values per pair) than those of the earlier runs ({}): "
                     "every contact starts afresh (friction and rolling springs, warm starts)",
                     new_size, history_size);
    // a fix of the same ID and style is replaced in its place
    fix_history = dynamic_cast<FixNeighHistory *>(
        modify->add_fix(fmt::format("{} all NEIGH_HISTORY {}", id_history, new_size), 0));
    fix_history->pair = this;
  }
  history_size = new_size;
  history_layout = size_max;
  for (auto &m : models) {
    int offset = 0;
    for (int k = 0; k < Granular_NS::NSUBMODELS; k++) {
      m->sub_models[k]->history_index = offset;
      offset += size_max[k];
    }
  }

  single_extra = SVECTOR_GRANULAR + SVECTOR_GEOMETRY + extra_svector;
  delete[] svector;
  svector = new double[single_extra];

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

  // half list; the "touch" bit set while the bounding spheres overlap, or (models acting
  // beyond contact) for every neighbour, as pair granular

  int request = NeighConst::REQ_HISTORY;
  if (!beyond_contact) request |= NeighConst::REQ_SIZE;
  neighbor->add_request(this, request);

  // fix neigh/history replaces the dummy fix on the first init, keeping its position; never
  // its /omp variant (with -sf omp): in LAMMPS 4Jul2026 its pre_exchange_newton() crashes with
  // newton on and several threads (LAMMPS' own gran/hooke/history/omp too), and the serial one
  // only runs when the neighbor lists are rebuilt

  if (fix_history == nullptr) {
    fix_history = dynamic_cast<FixNeighHistory *>(modify->replace_fix(
        id_dummy, fmt::format("{} all NEIGH_HISTORY {}", id_history, history_size), 0));
    fix_history->pair = this;
    restart_layout.clear();    // restored now
  }

  // largest bounding radius per type, dynamic and frozen, for the automatic cutoff and
  // the checks of the cutoffs (init_one()) and of the box (check_sizes())

  largest_radii();
  check_sizes("init");
  check_shape_range("init");

  // LAMMPS' compute contact/atom and compute fabric see the bounding spheres: warned about
  // once (again only if the set of such computes changes)
  std::string sphere_computes;
  for (const char *style : {"^contact/atom$", "^fabric$"})
    for (const Compute *c : modify->get_compute_by_style(style))
      sphere_computes += fmt::format(" {} ({})", c->id, c->style);
  if (!sphere_computes.empty() && sphere_computes != sphere_computes_warned && comm->me == 0)
    error->warning(FLERR,
                   "Pair style granular/superellipsoid: compute(s){} count the pairs whose "
                   "bounding spheres overlap as contacts and take the line of centres as "
                   "their normal, which is wrong for non-spherical particles; use compute "
                   "contact/atom/superellipsoid and compute fabric/superellipsoid instead",
                   sphere_computes);
  sphere_computes_warned = sphere_computes;
}

/* ----------------------------------------------------------------------
   largest bounding radius of the dynamic and of the frozen particles of each
   type, over all ranks (0: none)
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::largest_radii()
{
  const int ntypes = atom->ntypes;
  std::fill(onerad_dynamic, onerad_dynamic + ntypes + 1, 0.0);
  std::fill(onerad_frozen, onerad_frozen + ntypes + 1, 0.0);
  for (int k = 0; k < atom->nlocal; k++) {
    const bool frozen = atom->mask[k] & freeze_group_bit;
    double &largest = (frozen ? onerad_frozen : onerad_dynamic)[atom->type[k]];
    largest = std::max(largest, atom->radius[k]);
  }
  MPI_Allreduce(&onerad_dynamic[1], &maxrad_dynamic[1], ntypes, MPI_DOUBLE, MPI_MAX, world);
  MPI_Allreduce(&onerad_frozen[1], &maxrad_frozen[1], ntypes, MPI_DOUBLE, MPI_MAX, world);
}

/* ----------------------------------------------------------------------
   the largest centre distance at which particles of types i and j can touch:
   the sum of their largest bounding radii (a dynamic particle with a dynamic or
   frozen one; frozen pairs never interact), plus the reach of a model acting
   beyond contact; 0 if no such pair is present
------------------------------------------------------------------------- */

double PairGranularSuperellipsoid::contact_distance(int i, int j) const
{
  double d = 0.0;
  if (maxrad_dynamic[i] > 0.0 && maxrad_dynamic[j] > 0.0) d = maxrad_dynamic[i] + maxrad_dynamic[j];
  if (maxrad_dynamic[i] > 0.0 && maxrad_frozen[j] > 0.0)
    d = std::max(d, maxrad_dynamic[i] + maxrad_frozen[j]);
  if (maxrad_frozen[i] > 0.0 && maxrad_dynamic[j] > 0.0)
    d = std::max(d, maxrad_frozen[i] + maxrad_dynamic[j]);
  return (d > 0.0) ? d + reach[i][j] : 0.0;
}

/* ----------------------------------------------------------------------
   the particles present must fit the cutoffs and the periodic box (collective):
   - a cutoff below the contact distance of a type pair would let particles pass
     through each other (the neighbor list misses touching pairs): an error;
   - in a periodic box narrower than twice the largest contact distance a particle
     could touch its own image, or another particle directly and through an image
     at once, whose contact histories fix neigh/history cannot tell apart (it keys
     them by atom ID): the lattice shifts for which that is possible are kept, and
     compute() tests the pairs whose bounding spheres overlap against them
     (twin_image(), check_twin_contact())
   called at init (the cutoffs are checked by init_one() then) and whenever the
   neighbor lists are rebuilt (particles may have arrived, the box may have changed)
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::check_sizes(const char *where)
{
  const bool run = strcmp(where, "run") == 0;
  if (run) largest_radii();

  const int ntypes = atom->ntypes;
  double largest = 0.0;
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      const double d = contact_distance(i, j);
      largest = std::max(largest, d);
      // (as a sub-style of pair hybrid only the type pairs it was given: init_one() set them)
      if (run && d > 0.0 && pair_model[i][j] && cutsq[i][j] < d * d)
        check_cutoff(i, j, sqrt(cutsq[i][j]));
    }

  // shifts c0 a + c1 b + c2 c (box vectors, c_k in {-1, 0, 1}, 0 along non-periodic
  // directions) shorter than twice the largest contact distance
  image_shifts.clear();
  const double *h = domain->h;
  const double box[3][3] = {{h[0], 0.0, 0.0}, {h[5], h[1], 0.0}, {h[4], h[3], h[2]}};
  const int *periodic = domain->periodicity;
  const int dims = domain->dimension;
  for (int c0 = -1; c0 <= 1; c0++)
    for (int c1 = -1; c1 <= 1; c1++)
      for (int c2 = -1; c2 <= 1; c2++) {
        const int c[3] = {c0, c1, c2};
        bool ok = c0 || c1 || c2;
        for (int k = 0; k < 3; k++)
          if (c[k] && (!periodic[k] || k >= dims)) ok = false;
        if (!ok) continue;
        std::array<double, 3> shift = {0.0, 0.0, 0.0};
        for (int k = 0; k < 3; k++)
          for (int m = 0; m < 3; m++) shift[m] += c[k] * box[k][m];
        if (MathExtra::lensq3(shift.data()) < 4.0 * largest * largest)
          image_shifts.push_back(shift);
      }
}

/* ----------------------------------------------------------------------
   error if the cutoff of types i, j is below their contact distance
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::check_cutoff(int i, int j, double cutoff) const
{
  const double d = contact_distance(i, j);
  if (cutoff >= d) return;
  error->all(FLERR,
             "Pair style granular/superellipsoid: the cutoff {:.8g} of atom types {} and {} is "
             "smaller than the sum {:.8g} of the largest bounding radii of their particles, so "
             "touching pairs would be missed and pass through each other; use a cutoff of at "
             "least {:.8g} (pair_style or pair_coeff cutoff), or none to have it set from the "
             "particles",
             cutoff, i, j, d, d);
}

/* ----------------------------------------------------------------------
   init for one type pair i,j and corresponding j,i: mixing, protocol
   settings, reach beyond contact, cutoff
------------------------------------------------------------------------- */

double PairGranularSuperellipsoid::init_one(int i, int j)
{
  if (setflag[i][j] == 0) {
    // mixed by LAMMPS' rules (GranularModel::mix_coeffs(): the same sub-models, geometric
    // means of most coefficients, limit_damping if either has it)
    auto mixed = std::make_unique<GranularModelSuperellipsoid>(lmp);
    GranularModelSuperellipsoid *mi = models[model_index[i][i]].get();
    GranularModelSuperellipsoid *mj = models[model_index[j][j]].get();
    if (mixed->mix_coeffs(mi, mj) != -1)
      error->all(FLERR,
                 "Pair granular/superellipsoid: types {} and {} use different model forms "
                 "({} vs {}), cannot mix; set pair_coeff {} {} explicitly",
                 i, j, model_forms(i), model_forms(j), i, j);
    mixed->init();
    mixed->init_superellipsoid();
    for (int k = 0; k < Granular_NS::NSUBMODELS; k++)
      mixed->sub_models[k]->history_index = mi->sub_models[k]->history_index;
    models.push_back(std::move(mixed));
    model_index[i][j] = static_cast<int>(models.size()) - 1;
    cutoff_type[i][j] = cutoff_type[j][i] = MAX(cutoff_type[i][i], cutoff_type[j][j]);
  }

  GranularModelSuperellipsoid *model = models[model_index[i][j]].get();
  if (heat_flag && model->sub_models[Granular_NS::HEAT]->name == "none")
    error->all(FLERR,
               "Pair granular/superellipsoid: heat conduction needs a heat model for every pair "
               "of types: none for types {} and {}",
               i, j);
  model->dt = update->dt;
  pair_model[i][j] = pair_model[j][i] = model;

  SuperEllipsoid::PairSettings set;
  set.form = geometric_flag ? SuperEllipsoid::Formulation::GEOMETRIC
                            : SuperEllipsoid::Formulation::MIDWAY;
  set.curvature = gaussian_flag ? SuperEllipsoid::CurvatureMode::GAUSSIAN
                                : SuperEllipsoid::CurvatureMode::MEAN;
  set.bounding_box = bounding_box_flag != 0;
  set.curvature_needed = model->needs_curvature();
  set.beyond_contact = model->acts_beyond_contact();
  pair_settings[i][j] = pair_settings[j][i] = set;

  // the largest gap in contact (models acting beyond contact): the pull-off distance for the
  // largest curvature radius, which is capped at the smaller bounding radius
  double largest = 0.0;
  for (int k = 1; k <= atom->ntypes; k++)
    largest = std::max(largest, std::max(maxrad_dynamic[k], maxrad_frozen[k]));
  auto largest_of = [&](int t) {
    const double r = std::max(maxrad_dynamic[t], maxrad_frozen[t]);
    return (r > 0.0) ? r : largest;
  };
  reach[i][j] = reach[j][i] = model->reach(std::min(largest_of(i), largest_of(j)));

  // cutoff: per pair, else global, else from the bounding radii (as pair style granular)

  double cutoff = 0.0;
  if (cutoff_type[i][j] > 0.0) {
    cutoff = cutoff_type[i][j];
    check_cutoff(i, j, cutoff);
  } else if (cutoff_global > 0.0) {
    cutoff = cutoff_global;
    check_cutoff(i, j, cutoff);
  } else if (contact_distance(i, j) > 0.0) {
    cutoff = contact_distance(i, j);
  } else {
    // no particle of type i or j yet: do not shrink the neighbor bins
    for (int k = 1; k <= atom->ntypes; k++) {
      cutoff = MAX(cutoff, 2.0 * maxrad_dynamic[k]);
      cutoff = MAX(cutoff, 2.0 * maxrad_frozen[k]);
    }
    cutoff += reach[i][j];
  }
  return cutoff;
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoid::setup()
{
  nwarnings = 0;
}

/* ---------------------------------------------------------------------- */

void PairGranularSuperellipsoid::reset_dt()
{
  for (auto &m : models) m->dt = update->dt;
}

/* ----------------------------------------------------------------------
   solver statistics of the run, summed over ranks (called by Finish on all ranks)
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::finish()
{
  double all[NSTATS];
  MPI_Allreduce(stats, all, NSTATS, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0)
    utils::logmesg(lmp,
                   "Pair granular/superellipsoid contact solver: {:.0f} midway solves, {:.0f} "
                   "contacts, {:.3f} mean Newton iterations, {:.0f} not converged; {:.0f} of the "
                   "solves rejected by a separating plane, {:.3f} iterations per Newton solve; "
                   "{:.0f} of these rejections proven by the plane of an earlier step\n",
                   all[STAT_SOLVES], all[STAT_CONTACTS],
                   (all[STAT_SOLVES] > 0.0) ? all[STAT_ITERATIONS] / all[STAT_SOLVES] : 0.0,
                   all[STAT_FAILED], all[STAT_PLANE],
                   (all[STAT_SOLVES] > all[STAT_PLANE])
                       ? all[STAT_ITERATIONS] / (all[STAT_SOLVES] - all[STAT_PLANE])
                       : 0.0,
                   all[STAT_KEPT]);
  std::fill(stats, stats + NSTATS, 0.0);
  nwarnings = 0;
}

/* ----------------------------------------------------------------------
   restart files: the settings, then the granular models of the type pairs
   set by pair_coeff (GranularModel's own records), then for each type pair
   i <= j its setflag and, if set, its cutoff and model number. rank 0 writes;
   every rank reads, rank 0 from the file, in the same order
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::write_restart(FILE *fp)
{
  write_restart_settings(fp);
  // the models of the type pairs set by pair_coeff (the others are mixed again on reading)
  const int ntypes = atom->ntypes;
  std::vector<int> written(models.size(), -1);
  int nwritten = 0;
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++)
      if (setflag[i][j] && written[model_index[i][j]] < 0) written[model_index[i][j]] = nwritten++;
  fwrite(&nwritten, sizeof(int), 1, fp);
  for (int n = 0; n < nwritten; n++)
    for (size_t k = 0; k < models.size(); k++)
      if (written[k] == n) models[k]->write_restart(fp);
  for (int i = 1; i <= ntypes; i++)
    for (int j = i; j <= ntypes; j++) {
      fwrite(&setflag[i][j], sizeof(int), 1, fp);
      if (!setflag[i][j]) continue;
      fwrite(&cutoff_type[i][j], sizeof(double), 1, fp);
      fwrite(&written[model_index[i][j]], sizeof(int), 1, fp);
    }
}

void PairGranularSuperellipsoid::read_restart(FILE *fp)
{
  read_restart_settings(fp);
  allocate();

  const int me = comm->me;
  int nread = 0;
  if (me == 0) utils::sfread(FLERR, &nread, sizeof(int), 1, fp, nullptr, error);
  MPI_Bcast(&nread, 1, MPI_INT, 0, world);
  models.clear();
  for (int m = 0; m < nread; m++) {
    auto model = std::make_unique<GranularModelSuperellipsoid>(lmp);
    model->read_restart(fp);
    model->init();
    model->init_superellipsoid();
    models.push_back(std::move(model));
  }
  restart_layout = models_layout();
  for (int i = 1; i <= atom->ntypes; i++)
    for (int j = i; j <= atom->ntypes; j++) {
      if (me == 0) utils::sfread(FLERR, &setflag[i][j], sizeof(int), 1, fp, nullptr, error);
      MPI_Bcast(&setflag[i][j], 1, MPI_INT, 0, world);
      if (!setflag[i][j]) continue;
      if (me == 0) {
        utils::sfread(FLERR, &cutoff_type[i][j], sizeof(double), 1, fp, nullptr, error);
        utils::sfread(FLERR, &model_index[i][j], sizeof(int), 1, fp, nullptr, error);
      }
      MPI_Bcast(&cutoff_type[i][j], 1, MPI_DOUBLE, 0, world);
      MPI_Bcast(&model_index[i][j], 1, MPI_INT, 0, world);
      cutoff_type[j][i] = cutoff_type[i][j];
    }
}

/* ----------------------------------------------------------------------
   global settings, including the global cutoff, and the layout of the
   protocol's cache (the version of the contact history)
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::write_restart_settings(FILE *fp)
{
  fwrite(&cutoff_global, sizeof(double), 1, fp);
  fwrite(&bounding_box_flag, sizeof(int), 1, fp);
  fwrite(&gaussian_flag, sizeof(int), 1, fp);
  fwrite(&geometric_flag, sizeof(int), 1, fp);
  const int layout = PairCache::SIZE;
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
  if (layout != PairCache::SIZE)
    error->all(FLERR,
               "Pair style granular/superellipsoid: the restart file was written by another "
               "version of this pair style, with a contact cache of {} values per pair; this "
               "version uses {}",
               layout, static_cast<int>(PairCache::SIZE));
}

/* ----------------------------------------------------------------------
   the history of pair i, j in fix neigh/history, copied into history (zeros
   if none): single() and contact() never change the run
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::copy_history(int i, int j, double *history)
{
  std::fill(history, history + history_size, 0.0);
  if (!fix_history || !fix_history->firstvalue || !list) return;
  // in the list of i (from where the last was found) or, both owned, of j
  const int nlocal = atom->nlocal;
  for (const auto &owner : {std::make_pair(i, j), std::make_pair(j, i)}) {
    if (owner.first >= nlocal) continue;
    const int jnum = list->numneigh[owner.first];
    const int *jlist = list->firstneigh[owner.first];
    for (int jj = 0; jj < jnum; jj++) {
      if (++neighprev >= jnum) neighprev = 0;
      if ((jlist[neighprev] & NEIGHMASK) == owner.second) {
        const double *values = &fix_history->firstvalue[owner.first][history_size * neighprev];
        std::copy(values, values + history_size, history);
        return;
      }
    }
  }
}

/* ----------------------------------------------------------------------
   the contact of atoms i and j as compute() would find it now, from the current
   positions, orientations and velocities and a copy of the pair's history
------------------------------------------------------------------------- */

bool PairGranularSuperellipsoid::contact(int i, int j, ContactReport &report)
{
  const int nall = atom->nlocal + atom->nghost;
  if ((i >= nall) || (j >= nall))
    error->one(FLERR, "Not enough atoms for pair granular/superellipsoid contact");
  int *ellipsoid = atom->ellipsoid;
  if (!avec || ellipsoid[i] < 0 || ellipsoid[j] < 0)
    error->one(FLERR, "Pair granular/superellipsoid contacts require superellipsoids");

  double radsum = atom->radius[i] + atom->radius[j];
  if (beyond_contact) radsum += reach[atom->type[i]][atom->type[j]];
  double del[3];
  MathExtra::sub3(atom->x[i], atom->x[j], del);
  if (MathExtra::lensq3(del) >= radsum * radsum) return false;

  std::vector<double> history(history_size);
  copy_history(i, j, history.data());

  const AtomVecEllipsoid::BonusSuper &bonus_i = avec->bonus_super[ellipsoid[i]];
  const AtomVecEllipsoid::BonusSuper &bonus_j = avec->bonus_super[ellipsoid[j]];
  const SuperEllipsoid::Shape shape_i = SuperEllipsoid::make_shape(
      bonus_i.shape[0], bonus_i.shape[1], bonus_i.shape[2], bonus_i.block[0], bonus_i.block[1]);
  const SuperEllipsoid::Shape shape_j = SuperEllipsoid::make_shape(
      bonus_j.shape[0], bonus_j.shape[1], bonus_j.shape[2], bonus_j.block[0], bonus_j.block[1]);
  Particle particle_i, particle_j;
  fill_particle(i, shape_i, particle_i);
  fill_particle(j, shape_j, particle_j);

  pair_model[atom->type[i]][atom->type[j]]->history_update = 0;
  LoopScratch s;
  s.models = pair_model;
  ContactForces cf;
  return pair_contact(i, j, particle_i, particle_j, history.data(), 0.0, false, s, cf, &report);
}

/* ---------------------------------------------------------------------- */

PairGranularSuperellipsoid *PairGranularSuperellipsoid::for_compute(LAMMPS *lmp, Compute *compute,
                                                                    const char *sphere)
{
  auto *pair = dynamic_cast<PairGranularSuperellipsoid *>(
      lmp->force->pair_match("^granular/superellipsoid", 0));    // also /omp
  if (!pair)
    lmp->error->all(FLERR,
                    "Compute {} requires pair_style granular/superellipsoid (for spherical "
                    "particles use compute {})",
                    compute->style, sphere);
  if (pair != lmp->force->pair)
    lmp->error->all(FLERR,
                    "Compute {} requires pair_style granular/superellipsoid as the only pair "
                    "style, not as a sub-style of pair_style {}",
                    compute->style, lmp->force->pair_style);

  const NeighRequest *pair_request = lmp->neighbor->find_request(pair);
  if (pair_request && pair_request->get_size())
    lmp->neighbor->add_request(compute, NeighConst::REQ_SIZE | NeighConst::REQ_OCCASIONAL);
  else
    lmp->neighbor->add_request(compute, NeighConst::REQ_OCCASIONAL);
  return pair;
}

/* ----------------------------------------------------------------------
   energy is 0 (dissipative); fforce = F_n / r with F_n the normal force
   magnitude, repulsive > 0, as pair style granular does (so fforce * r is the
   normal force, which for aspherical particles acts along n, not along r)
   svector: 0-11 those of pair granular: 0-2 tangential force on i, 3 its
            magnitude, 4-6 rolling force, 7 its magnitude, 8 twisting torque,
            9-11 x_i - x_j; then 12-14 normal n (i -> j), 15 overlap delta,
            16-18 branch vector X0 - X_i; then the sub-models' own (heat flow)
   history is read, never written
------------------------------------------------------------------------- */

double PairGranularSuperellipsoid::single(int i, int j, int itype, int jtype, double rsq,
                                          double /*factor_coul*/, double factor_lj, double &fforce)
{
  fforce = 0.0;
  for (int m = 0; m < single_extra; m++) svector[m] = 0.0;
  if (factor_lj == 0.0) return 0.0;

  GranularModelSuperellipsoid *model = pair_model[itype][jtype];
  model->calculate_svector = 1;
  ContactReport report;
  const bool touching = contact(i, j, report);
  model->calculate_svector = 0;
  if (!touching) return 0.0;

  fforce = factor_lj * report.fnormal / sqrt(rsq);

  // the model's tangential force is on the lower ID, its rolling force and twisting torque
  // the same for both (their torques change sign with the normal)
  const double sign = (atom->tag[i] > atom->tag[j]) ? -1.0 : 1.0;
  for (int k = 0; k < 3; k++) {
    svector[k] = factor_lj * sign * model->fs[k];
    svector[4 + k] = factor_lj * model->fr[k];
    svector[9 + k] = atom->x[i][k] - atom->x[j][k];
    svector[12 + k] = report.normal[k];
    svector[16 + k] = report.point[k] - atom->x[i][k];
  }
  svector[3] = MathExtra::len3(&svector[0]);
  svector[7] = MathExtra::len3(&svector[4]);
  svector[8] = factor_lj * model->magtortwist;
  svector[15] = report.delta;
  for (int n = 0; n < model->nsvector; n++)
    svector[SVECTOR_GRANULAR + SVECTOR_GEOMETRY + n] = model->svector[n];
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
   compute() stores every history for the pair ordered by atom ID (the cache
   relative to the centre midpoint, the models' history of the lower ID), the
   same for both, so the partner copy is the same values, not the negated ones
   fix neigh/history would store by default
------------------------------------------------------------------------- */

void PairGranularSuperellipsoid::transfer_history(double *source, double *target, int /*itype*/,
                                                  int /*jtype*/)
{
  std::copy(source, source + history_size, target);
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
            (2 * sizeof(int) + 3 * sizeof(double) + sizeof(void *) +
             sizeof(SuperEllipsoid::PairSettings)) +
        4 * ntypes1 * sizeof(double);
  bytes += (double) models.size() * sizeof(GranularModelSuperellipsoid);
  bytes += (double) nmax_rigid * sizeof(double);
  bytes += (double) nmax_body * (sizeof(Particle) + sizeof(int));
  bytes += (double) nmax_ref * 4 * sizeof(double);
  bytes += (double) shape_table->shapes.capacity() * sizeof(SuperEllipsoid::Shape);
  bytes += (double) shape_table->index_of.size() *
          (sizeof(std::array<double, 5>) + sizeof(int) + 2 * sizeof(void *)) +
      (double) shape_table->index_of.bucket_count() * sizeof(void *);
  return bytes;
}
