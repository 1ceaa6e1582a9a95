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
   Granular walls of superellipsoid particles: a wall is a body of infinite
   mass and radius. Thin adapter as the pair style: parse (into LAMMPS'
   granular models), gather the particles near a wall as kernel bodies, call
   the kernel's wall protocol (wall_plane_step(), wall_surface_step(): the
   contact point, overlap or gap, curvature and contact radius, the warm start
   of curved faces) and the granular model, scatter forces, torques, heat.

   Conventions: the wall normal m points from the wall into the particle
   (LAMMPS' nx, from j = the wall to i = the particle); the force acts at the
   particle's deepest point, the branch vector from its centre is the lever
   arm; the wall's velocity is taken at its surface point of the contact.
------------------------------------------------------------------------- */

#include "fix_wall_gran_superellipsoid.h"

#include "atom.h"
#include "atom_vec_ellipsoid.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "fix_wall.h"
#include "gran_sub_mod.h"
#include "granular_model_superellipsoid.h"
#include "graphics.h"
#include "group.h"
#include "input.h"
#include "math_const.h"
#include "math_extra.h"
#include "memory.h"
#include "modify.h"
#include "neighbor.h"
#include "region.h"
#include "respa.h"
#include "update.h"
#include "variable.h"

#include "superellipsoid_atoms.h"
#include "superellipsoid_protocol.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

using namespace LAMMPS_NS;
using namespace FixConst;
using Granular_NS::GranularModelSuperellipsoid;
using SuperEllipsoid::Vec3;
using SuperEllipsoid::WallCache;
using SuperEllipsoid::WallStep;

namespace {

constexpr double BIG = 1.0e20;
constexpr int MAX_WARNINGS = 10;    // warnings per run and rank about failed ascents

enum { NOSTYLE = -1, XPLANE = 0, YPLANE = 1, ZPLANE = 2, REGION };

}    // namespace

/* ----------------------------------------------------------------------
   fix ID group wall/gran/superellipsoid [granular] model args ... wallstyle lo hi
       [wiggle dim amplitude period | shear dim vshear] [contacts] [temperature T]
       [curvature_gaussian]
   fix ID group wall/gran/region/superellipsoid [granular] model args ... region ID
       [contacts] [temperature T] [curvature_gaussian]
------------------------------------------------------------------------- */

FixWallGranSuperellipsoid::FixWallGranSuperellipsoid(LAMMPS *lmp, int narg, char **arg) :
    Fix(lmp, narg, arg), settings(new SuperEllipsoid::WallStepSettings), tstr(nullptr),
    ncontact(nullptr), walls(nullptr), history(nullptr), screen(nullptr), fix_rigid(nullptr),
    mass_rigid(nullptr), avec(nullptr), shape_table(new ShapeTable), imgobjs(nullptr),
    imgparms(nullptr)
{
  command = std::string("fix ") + style;
  const bool region_style = utils::strmatch(style, "^wall/gran/region/superellipsoid");
  if (narg < 4) utils::missing_cmd_args(FLERR, command, error);

  avec = dynamic_cast<AtomVecEllipsoid *>(atom->style_match("ellipsoid"));
  if (!avec || !atom->superellipsoid_flag)
    error->all(FLERR, "Fix {} requires atom_style ellipsoid superellipsoid", style);
  if (!atom->radius_flag || !atom->rmass_flag || !atom->angmom_flag || !atom->torque_flag)
    error->all(FLERR, "Fix {} requires atom attributes radius, rmass, angmom and torque", style);

  create_attribute = 1;
  restart_global = 1;
  restart_peratom = 1;
  heat_flag = 0;
  nlevels_respa = 0;
  wallstyle = NOSTYLE;
  lo = -BIG;
  hi = BIG;
  wiggle = wshear = 0;
  axis = 0;
  amplitude = period = vshear = 0.0;
  Twall = 0.0;
  tvar = -1;
  nmax_rigid = 0;
  restart_mismatch = 0;
  force_flag = 0;
  nwarnings = 0;
  numwalls = 0;
  std::fill(stats, stats + NSTATS, 0.0);

  // the model: the syntax of pair_coeff granular/superellipsoid, with LAMMPS' wall mixing of
  // material stiffnesses (contact type set before parsing)

  model = std::make_unique<GranularModelSuperellipsoid>(lmp);
  model->contact_type = region_style ? Granular_NS::WALLREGION : Granular_NS::WALL;
  int iarg = parse_model(narg, arg, 3);
  heat_flag = (model->sub_models[Granular_NS::HEAT]->name != "none") ? 1 : 0;

  // the model's history after the kernel's cache, sub-model by sub-model
  int offset = 0;
  for (int k = 0; k < Granular_NS::NSUBMODELS; k++) {
    model->sub_models[k]->history_index = offset;
    offset += model->sub_models[k]->size_history;
  }
  slot_size = WallCache::SIZE + offset;
  settings->curvature_needed = model->needs_curvature();
  settings->beyond_contact = model->acts_beyond_contact();

  // the wall

  if (iarg >= narg)
    error->all(FLERR, "{}: missing the wall ({}) after the model", command,
               region_style ? "region ID" : "xplane, yplane or zplane lo hi");
  const std::string word = arg[iarg];
  if (region_style) {
    if (word != "region")
      error->all(FLERR, "Unknown {} keyword {}: expected 'region ID' after the model", command,
                 word);
    if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, command + " region", error);
    idregion = arg[iarg + 1];
    wallstyle = REGION;
    iarg += 2;
  } else if (word == "xplane" || word == "yplane" || word == "zplane") {
    if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, command + " " + word, error);
    wallstyle = word[0] - 'x';
    if (strcmp(arg[iarg + 1], "NULL") != 0) {
      lo = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      numwalls++;
    }
    if (strcmp(arg[iarg + 2], "NULL") != 0) {
      hi = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
      numwalls++;
    }
    if (numwalls == 0) error->all(FLERR, "{}: {} NULL NULL defines no wall", command, word);
    if (numwalls == 2 && !(lo < hi))
      error->all(FLERR, "{}: {} lo {} must be below hi {}", command, word, lo, hi);
    iarg += 3;
  } else if (word == "region") {
    error->all(FLERR, "{}: walls of a region are fix wall/gran/region/superellipsoid", command);
  } else {
    error->all(FLERR,
               "Unknown {} keyword or wall style {}: expected a model keyword of pair_coeff "
               "granular/superellipsoid or xplane, yplane, zplane",
               command, word);
  }
  parse_keywords(narg, arg, iarg);

  // every particle may touch 2 plane walls (lo and hi) or the faces of a region, concave
  // faces in several places (wall_second_step(), region_slots())

  tmax = 2;
  if (region_style) {
    Region *region = domain->get_region_by_id(idregion);
    if (!region) error->all(FLERR, "{}: region {} does not exist", command, idregion);
    if (region->tmax <= 0)
      error->all(FLERR, "{}: region {} of style {} has no surface that particles could touch",
                 command, idregion, region->style);
    const std::string unsupported = region_unsupported(region, command);
    if (!unsupported.empty()) error->all(FLERR, unsupported);
    tmax = region_slots(region->tmax);
  }
  nwall_vector = region_style ? 1 : 2;
  vector_flag = 1;
  size_vector = 3 * nwall_vector;
  global_freq = 1;
  extvector = 1;
  wall_force.assign(size_vector, 0.0);
  wall_force_all.assign(size_vector, 0.0);
  thread_scratch(1);

  FixWallGranSuperellipsoid::grow_arrays(atom->nmax);
  atom->add_callback(Atom::GROW);
  atom->add_callback(Atom::RESTART);
  for (int i = 0; i < atom->nlocal; i++) {
    ncontact[i] = 0;
    screen[i][MARGIN] = 0.0;
  }
  if (peratom_flag) clear_stored_contacts();

  time_origin = update->ntimestep;

  // dump image: as fix wall/gran, one cylinder (2d) or two triangles (3d) per plane wall,
  // colored as the first atom type unless fix_modify says otherwise

  if (numwalls > 0) {
    const int per_wall = (domain->dimension == 2) ? 1 : 2;
    memory->create(imgobjs, per_wall * numwalls, "wall/gran/superellipsoid:imgobjs");
    memory->create(imgparms, per_wall * numwalls, (per_wall == 1) ? 8 : 10,
                   "wall/gran/superellipsoid:imgparms");
    for (int m = 0; m < per_wall * numwalls; m++) {
      imgobjs[m] = (per_wall == 1) ? Graphics::CYLINDER : Graphics::TRIANGLE;
      imgparms[m][0] = 1;
    }
  }
}

/* ---------------------------------------------------------------------- */

FixWallGranSuperellipsoid::~FixWallGranSuperellipsoid()
{
  if (copymode) return;
  atom->delete_callback(id, Atom::GROW);
  atom->delete_callback(id, Atom::RESTART);
  delete settings;
  delete shape_table;
  delete[] tstr;
  memory->destroy(ncontact);
  memory->destroy(walls);
  memory->destroy(history);
  memory->destroy(screen);
  memory->destroy(mass_rigid);
  memory->destroy(imgobjs);
  memory->destroy(imgparms);
  if (peratom_flag) memory->destroy(array_atom);
}

/* ----------------------------------------------------------------------
   [granular] model ...: the syntax of pair_coeff granular/superellipsoid; the
   classic syntax of fix wall/gran (hooke Kn Kt gamman gammat xmu dampflag,
   hooke/history, hertz/history) is refused with the granular equivalent
------------------------------------------------------------------------- */

int FixWallGranSuperellipsoid::parse_model(int narg, char **arg, int iarg)
{
  if (strcmp(arg[iarg], "granular") == 0) {
    iarg++;
    if (iarg >= narg) utils::missing_cmd_args(FLERR, command + " granular", error);
  } else {
    const std::string first = arg[iarg];
    const bool classic = first == "hooke/history" || first == "hertz/history" ||
        (first == "hooke" && iarg + 3 < narg && utils::is_double(arg[iarg + 3]));
    if (classic)
      error->all(FLERR,
                 "{} takes the granular model syntax of pair_coeff granular/superellipsoid "
                 "(optionally after the word granular), not fix wall/gran's classic '{} Kn Kt "
                 "gamman gammat xmu dampflag': e.g. 'hooke kn eta_n0 tangential linear_history "
                 "kt x_gamma_t mu damping mass_velocity' (or 'hertz ...', 'tangential mindlin ...' "
                 "for hertz/history)",
                 command, first);
  }
  return model->parse(arg, iarg, narg, command, nullptr);
}

/* ---------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::parse_keywords(int narg, char **arg, int iarg)
{
  int twall_defined = 0;
  auto dimension = [&](const char *word) {
    if (strcmp(word, "x") == 0) return 0;
    if (strcmp(word, "y") == 0) return 1;
    if (strcmp(word, "z") == 0) return 2;
    error->all(FLERR, "{}: expected dimension x, y or z, not {}", command, word);
    return -1;
  };
  std::vector<std::string> seen;    // each keyword once: a repeated one is most likely a typo
  while (iarg < narg) {
    const std::string word = arg[iarg];
    if (std::find(seen.begin(), seen.end(), word) != seen.end())
      error->all(FLERR, "{}: keyword {} is given twice", command, word);
    seen.push_back(word);
    if (word == "wiggle" || word == "shear") {
      if (wallstyle == REGION)
        error->all(FLERR,
                   "{} has no keyword {}: move or rotate the region instead (region keywords "
                   "move, rotate)",
                   command, word);
      if (word == "wiggle") {
        if (iarg + 4 > narg) utils::missing_cmd_args(FLERR, command + " wiggle", error);
        axis = dimension(arg[iarg + 1]);
        amplitude = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        period = utils::numeric(FLERR, arg[iarg + 3], false, lmp);
        if (!(period > 0.0))
          error->all(FLERR, "{}: wiggle period must be > 0, not {}", command, arg[iarg + 3]);
        wiggle = 1;
        iarg += 4;
      } else {
        if (iarg + 3 > narg) utils::missing_cmd_args(FLERR, command + " shear", error);
        axis = dimension(arg[iarg + 1]);
        vshear = utils::numeric(FLERR, arg[iarg + 2], false, lmp);
        wshear = 1;
        iarg += 3;
      }
    } else if (word == "contacts") {
      peratom_flag = 1;
      size_peratom_cols = 8 + model->nsvector;
      peratom_freq = 1;
      iarg += 1;
    } else if (word == "temperature") {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, command + " temperature", error);
      if (utils::strmatch(arg[iarg + 1], "^v_")) {
        delete[] tstr;
        tstr = utils::strdup(arg[iarg + 1] + 2);
      } else {
        Twall = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
        if (!(Twall >= 0.0))
          error->all(FLERR, "{}: the wall temperature is absolute, it must be >= 0, not {}",
                     command, arg[iarg + 1]);
      }
      twall_defined = 1;
      iarg += 2;
    } else if (word == "curvature_gaussian") {
      settings->curvature = SuperEllipsoid::CurvatureMode::GAUSSIAN;
      iarg += 1;
    } else if (word == "tangential" || word == "damping" || word == "rolling" ||
               word == "twisting" || word == "heat" || word == "limit_damping") {
      error->all(FLERR, "{}: the model keyword {} must come before the wall", command, word);
    } else {
      error->all(FLERR, "Unknown {} keyword {}", command, word);
    }
  }

  if (heat_flag && !twall_defined)
    error->all(FLERR, "{}: a heat model needs the wall temperature (keyword temperature)", command);
  if (!heat_flag && twall_defined)
    error->all(FLERR, "{}: keyword temperature needs a heat model (heat ...)", command);
  if (wallstyle >= XPLANE && wallstyle <= ZPLANE && domain->periodicity[wallstyle])
    error->all(FLERR, "{}: cannot use a wall in the periodic dimension {}", command,
               "xyz"[wallstyle]);
  if (wiggle && wshear) error->all(FLERR, "{}: cannot wiggle and shear at once", command);
  if (wshear && axis == wallstyle)
    error->all(FLERR, "{}: the shear direction {} must lie in the wall plane", command,
               "xyz"[axis]);
}

/* ---------------------------------------------------------------------- */

int FixWallGranSuperellipsoid::region_slots(int ntouch)
{
  return 2 * ntouch + SuperEllipsoid::MAX_FACE_CONTACTS - 2;
}

/* ---------------------------------------------------------------------- */

std::string FixWallGranSuperellipsoid::region_unsupported(Region *r, const std::string &command)
{
  if (strcmp(r->style, "ellipsoid") == 0)
    return fmt::format("{}: region {} is an ellipsoid, whose surface LAMMPS' region reports "
                       "without its curvature (the contact radius is left unset): it cannot be "
                       "a wall; a sphere region can",
                       command, r->id);
  // every face open: no surface at all (LAMMPS' rim points of such a cylinder are found on its
  // axis, a particle there met its open cap as a plane, helper-32)
  int nfaces = 0;
  if (strcmp(r->style, "cylinder") == 0 || strcmp(r->style, "cone") == 0) nfaces = 3;
  if (strcmp(r->style, "block") == 0 || strcmp(r->style, "prism") == 0) nfaces = 6;
  if (nfaces > 0 && std::count(r->open_faces, r->open_faces + nfaces, 1) == nfaces)
    return fmt::format("{}: every face of region {} is open: it has no surface to be a wall",
                       command, r->id);
  for (int k = 0; r->reglist && k < r->nregion; k++) {
    const std::string why = region_unsupported(r->reglist[k], command);
    if (!why.empty()) return why;
  }
  return "";
}

/* ---------------------------------------------------------------------- */

int FixWallGranSuperellipsoid::setmask()
{
  int mask = 0;
  mask |= POST_FORCE;
  mask |= POST_FORCE_RESPA;
  return mask;
}

/* ---------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::init()
{
  for (auto &t : scratch) t.model->dt = update->dt;
  if (utils::strmatch(update->integrate_style, "^respa"))
    nlevels_respa = (dynamic_cast<Respa *>(update->integrate))->nlevels;

  if (heat_flag && (!atom->temperature_flag || !atom->heatflow_flag))
    error->all(FLERR,
               "{}: heat conduction needs the per-atom temperature and heatflow properties "
               "(fix property/atom temperature heatflow, with fix heat/flow to integrate them)",
               command);

  fix_rigid = nullptr;
  for (const auto &ifix : modify->get_fix_list())
    if (ifix->rigid_flag) fix_rigid = ifix;

  if (tstr) {
    tvar = input->variable->find(tstr);
    if (tvar < 0) error->all(FLERR, "{}: variable {} does not exist", command, tstr);
    if (!input->variable->equalstyle(tvar))
      error->all(FLERR, "{}: variable {} must be an equal-style variable", command, tstr);
  }

  int mismatch = 0;
  MPI_Allreduce(&restart_mismatch, &mismatch, 1, MPI_INT, MPI_SUM, world);
  if (mismatch && comm->me == 0)
    error->warning(FLERR,
                   "{}: the wall contact history of {} particle(s) in the restart file has "
                   "another layout (another model), their wall contacts start afresh",
                   command, mismatch);
  restart_mismatch = 0;
}

/* ----------------------------------------------------------------------
   before the first force computation of a run: every particle of the group
   a superellipsoid the kernel can take, the particles whose centre lies
   beyond a wall counted (they do not touch it)
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::setup(int vflag)
{
  check_particles();
  bigint nbeyond = count_beyond(), nbeyond_all = 0;
  MPI_Allreduce(&nbeyond, &nbeyond_all, 1, MPI_LMP_BIGINT, MPI_SUM, world);
  if (nbeyond_all && comm->me == 0)
    error->warning(FLERR,
                   "{} {}: {} particle(s) of group {} have their centre beyond the wall; they do "
                   "not interact with it",
                   command, id, nbeyond_all, group->names[igroup]);

  if (utils::strmatch(update->integrate_style, "^verlet")) {
    post_force(vflag);
  } else {
    auto *respa = dynamic_cast<Respa *>(update->integrate);
    respa->copy_flevel_f(nlevels_respa - 1);
    post_force_respa(vflag, nlevels_respa - 1, 0);
    respa->copy_f_flevel(nlevels_respa - 1);
  }
}

/* ----------------------------------------------------------------------
   every particle of the group must be a superellipsoid with positive half
   axes, 2 <= n1, n2 <= MAX_BLOCKINESS and a unit quaternion (collective;
   the first kind found of bad_particle())
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::check_particles()
{
  const int *ellipsoid = atom->ellipsoid;
  constexpr int NKIND = 3;
  bigint nbad[NKIND] = {0, 0, 0}, nbad_all[NKIND];
  tagint first[NKIND] = {MAXTAGINT, MAXTAGINT, MAXTAGINT};
  for (int i = 0; i < atom->nlocal; i++) {
    if (!(atom->mask[i] & groupbit)) continue;
    const int why =
        (ellipsoid[i] < 0) ? 1 : SuperellipsoidAtoms::bad_particle(avec->bonus_super[ellipsoid[i]]);
    if (why) {
      nbad[why - 1]++;
      first[why - 1] = std::min(first[why - 1], atom->tag[i]);
    }
  }
  MPI_Allreduce(nbad, nbad_all, NKIND, MPI_LMP_BIGINT, MPI_SUM, world);
  int kind = 0;
  while (kind < NKIND && nbad_all[kind] == 0) kind++;
  if (kind == NKIND) return;
  tagint first_all = 0;
  MPI_Allreduce(&first[kind], &first_all, 1, MPI_LMP_TAGINT, MPI_MIN, world);
  const std::string what[NKIND] = {
      "a superellipsoid with positive shape and blockiness n1, n2 >= 2",
      fmt::format("within the supported blockiness n1, n2 <= {}", SuperEllipsoid::MAX_BLOCKINESS),
      "oriented by a unit quaternion (data file or set quat)"};
  error->all(FLERR,
             "{} requires every particle of group {} to be {}: {} particle(s) violate it, first "
             "atom ID {}",
             command, group->names[igroup], what[kind], nbad_all[kind], first_all);
}

/* ----------------------------------------------------------------------
   owned particles of the group whose centre lies beyond a plane wall
------------------------------------------------------------------------- */

int FixWallGranSuperellipsoid::count_beyond()
{
  double wlo, whi, vwall[3];
  wall_positions(wlo, whi, vwall);
  int n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && (atom->x[i][wallstyle] < wlo || atom->x[i][wallstyle] > whi))
      n++;
  return n;
}

/* ----------------------------------------------------------------------
   positions of the plane walls now (wiggle: lo + A (1 - cos(omega t))) and
   their velocity
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::wall_positions(double &wlo, double &whi, double *vwall) const
{
  wlo = lo;
  whi = hi;
  vwall[0] = vwall[1] = vwall[2] = 0.0;
  if (wiggle) {
    const double w = 2.0 * MathConst::MY_PI / period;
    const double phase = w * (update->ntimestep - time_origin) * update->dt;
    if (wallstyle == axis) {
      if (lo > -BIG) wlo = lo + amplitude - amplitude * cos(phase);
      if (hi < BIG) whi = hi + amplitude - amplitude * cos(phase);
    }
    vwall[axis] = amplitude * w * sin(phase);
  } else if (wshear) {
    vwall[axis] = vshear;
  }
}

/* ----------------------------------------------------------------------
   the largest gap at which a particle's contact with a wall persists (models
   acting beyond contact; the wall's curvature radius is at most the
   particle's bounding radius)
------------------------------------------------------------------------- */

double FixWallGranSuperellipsoid::reach(int i) const
{
  return settings->beyond_contact ? model->reach(atom->radius[i]) : 0.0;
}

/* ----------------------------------------------------------------------
   everything of a step before the loop over the particles
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::prepare_step()
{
  const int history_update = (update->setupflag == 0) ? 1 : 0;
  settings->update = history_update != 0;
  if (heat_flag && tstr) {
    Twall = input->variable->compute_equal(tvar);
    if (!(Twall >= 0.0))
      error->all(FLERR, "{}: the wall temperature is absolute, variable {} gave {}", command, tstr,
                 Twall);
  }
  for (auto &t : scratch) {
    GranularModelSuperellipsoid *m = t.model;
    m->history_update = history_update;
    m->dt = update->dt;
    m->calculate_svector = peratom_flag;
    if (heat_flag) m->Tj = Twall;
    std::fill(t.stats, t.stats + NSTATS, 0.0);
    std::fill(t.wall_force.begin(), t.wall_force.end(), 0.0);
    t.failed.clear();
  }

  // rigid body masses of the owned atoms, refreshed with the neighbor lists
  if (neighbor->ago == 0 && fix_rigid) {
    int tmp;
    const auto *body = static_cast<int *>(fix_rigid->extract("body", tmp));
    const auto *mass_body = static_cast<double *>(fix_rigid->extract("masstotal", tmp));
    if (atom->nmax > nmax_rigid) {
      memory->destroy(mass_rigid);
      nmax_rigid = atom->nmax;
      memory->create(mass_rigid, nmax_rigid, "wall/gran/superellipsoid:mass_rigid");
    }
    for (int i = 0; i < atom->nlocal; i++)
      mass_rigid[i] = (body[i] >= 0) ? mass_body[body[i]] : 0.0;
  }

  if (peratom_flag) clear_stored_contacts();
  force_flag = 0;

  // the shape table: an index per owned atom, started afresh when atoms leaving have made it
  // much larger than the atoms present
  std::vector<int> &index = shape_table->atom_index;
  if ((int) index.size() < atom->nmax) index.resize(atom->nmax, -1);
  if ((int) shape_table->shapes.size() > 2 * atom->nlocal + 16) shape_table->clear();
}

/* ----------------------------------------------------------------------
   the scratch of nthreads threads: thread 0 uses the fix's model, the others
   copies of it (made once; the per-step state is set by prepare_step())
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::thread_scratch(int nthreads)
{
  if ((int) scratch.size() == nthreads) return;
  scratch.resize(nthreads);
  for (int t = 0; t < nthreads; t++) {
    Scratch &s = scratch[t];
    if (t == 0) {
      s.model = model.get();
    } else if (!s.copy) {
      s.copy = std::make_unique<GranularModelSuperellipsoid>(lmp);
      s.copy->copy_from(*model);
      s.model = s.copy.get();
    }
    s.wall_force.assign(size_vector, 0.0);
    s.slot_of.resize(tmax);
  }
}

/* ----------------------------------------------------------------------
   after the loop over the particles: the threads' statistics and loads
   summed, their failed ascents warned about (at most MAX_WARNINGS a run)
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::finish_step()
{
  std::fill(wall_force.begin(), wall_force.end(), 0.0);
  for (const auto &t : scratch) {
    for (int k = 0; k < NSTATS; k++) stats[k] += t.stats[k];
    for (int k = 0; k < size_vector; k++) wall_force[k] += t.wall_force[k];
    for (const tagint tag : t.failed) {
      if (nwarnings >= MAX_WARNINGS) break;
      nwarnings++;
      error->warning(FLERR,
                     "{}: the contact ascent of atom {} on a curved wall face did not converge "
                     "on step {}; using the deepest point found",
                     command, tag, update->ntimestep);
      if (nwarnings == MAX_WARNINGS)
        error->warning(FLERR,
                       "{}: further warnings about unconverged wall contacts are suppressed for "
                       "this run (see the statistics at its end)",
                       command);
    }
  }
}

/* ---------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::post_force(int /*vflag*/)
{
  prepare_step();
  Planes walls;
  wall_positions(walls.lo, walls.hi, walls.v);
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;
  for (int i = 0; i < nlocal; i++)
    if (mask[i] & groupbit) plane_contacts(i, walls, scratch[0]);
  finish_step();

  // dump image: the walls where they are now
  int m = 0;
  if (lo > -BIG) FixWall::update_image_plane(m++, 2 * wallstyle, walls.lo, imgparms, domain);
  if (hi < BIG) FixWall::update_image_plane(m++, 2 * wallstyle + 1, walls.hi, imgparms, domain);
}

/* ----------------------------------------------------------------------
   the contacts of atom i with the plane walls: lo (wall 0, normal +e) and hi
   (wall 1, normal -e) where they reach its bounding sphere; a centre beyond a
   wall: no contact. In threads its shape must be in the table already
   (shape_index() then only reads it).
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::plane_contacts(int i, const Planes &walls, Scratch &s)
{
  const double *x = atom->x[i];
  const int dim = wallstyle;
  int faces[2], nfaces = 0;
  const double in_reach = atom->radius[i] + reach(i);
  const double dlo = x[dim] - walls.lo, dhi = walls.hi - x[dim];
  if (dlo < 0.0 || dhi < 0.0) s.stats[STAT_BEYOND] += 1.0;
  if (dlo >= 0.0 && dlo < in_reach) faces[nfaces++] = 0;
  if (dhi >= 0.0 && dhi < in_reach) faces[nfaces++] = 1;
  const int *slot = match_slots(i, faces, nfaces, s);
  if (nfaces == 0) return;

  Particle p;
  gather(i, shape_index(i), p);
  WallStep c;
  double deepest = -BIG;
  for (int k = 0; k < nfaces; k++) {
    const int wall = faces[k];
    double *cache = &history[i][slot[k] * slot_size];
    Vec3 point(x[0], x[1], x[2]), normal = Vec3::Zero();
    point[dim] = (wall == 0) ? walls.lo : walls.hi;
    normal[dim] = (wall == 0) ? 1.0 : -1.0;
    SuperEllipsoid::wall_plane_step(p.placed, point, normal, cache, *settings, c);
    contact(i, p, c, walls.v, cache, wall, deepest, s);
  }
}

/* ---------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::post_force_respa(int vflag, int ilevel, int /*iloop*/)
{
  if (ilevel == nlevels_respa - 1) post_force(vflag);
}

/* ----------------------------------------------------------------------
   the index of atom i's shape in the shape table, built if new (not thread
   safe: the /omp variant finds them all before its threads start)
------------------------------------------------------------------------- */

int FixWallGranSuperellipsoid::shape_index(int i)
{
  const int e = atom->ellipsoid[i];
  if (e < 0) error->one(FLERR, "{}: atom {} is not a superellipsoid", command, atom->tag[i]);
  const int index = shape_table->find(avec->bonus_super[e], i);
  shape_table->atom_index[i] = index;
  return index;
}

/* ----------------------------------------------------------------------
   atom i as the kernel's body (its shape: index in the shape table), with
   its angular velocity and mass
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::gather(int i, int index, Particle &p)
{
  const AtomVecEllipsoid::BonusSuper &bonus = avec->bonus_super[atom->ellipsoid[i]];
  SuperellipsoidAtoms::place_body(bonus, atom->x[i], shape_table->shapes[index], p.placed.body);
  SuperellipsoidAtoms::angular_velocity(p.placed.body, atom->angmom[i], bonus.inertia, p.omega);
  p.placed.chord = 0.0;
  p.placed.radius = atom->radius[i];
  p.mass = (fix_rigid && mass_rigid && mass_rigid[i] > 0.0) ? mass_rigid[i] : atom->rmass[i];
}

/* ----------------------------------------------------------------------
   the history slots of atom i for the walls in reach now, wall[0 .. n-1]
   (fix wall/gran/region's bookkeeping): the contacts with walls no longer in
   reach are dropped, a wall new in reach gets a zeroed slot. Returns the slot
   of each wall (valid until the next call).
------------------------------------------------------------------------- */

int *FixWallGranSuperellipsoid::match_slots(int i, const int *wall, int n, Scratch &scr)
{
  if (n > tmax)
    error->one(FLERR, "{}: atom {} is in reach of {} wall faces, at most {} are possible", command,
               atom->tag[i], n, tmax);
  int k = 0;
  while (k < ncontact[i]) {
    if (std::find(wall, wall + n, walls[i][k]) != wall + n) {
      k++;
      continue;
    }
    const int last = --ncontact[i];
    if (k != last) {
      std::copy(&history[i][last * slot_size], &history[i][(last + 1) * slot_size],
                &history[i][k * slot_size]);
      walls[i][k] = walls[i][last];
    }
  }
  for (int f = 0; f < n; f++) {
    int s = 0;
    while (s < ncontact[i] && walls[i][s] != wall[f]) s++;
    if (s == ncontact[i]) {
      ncontact[i]++;
      walls[i][s] = wall[f];
      std::fill(&history[i][s * slot_size], &history[i][(s + 1) * slot_size], 0.0);
    }
    scr.slot_of[f] = s;
  }
  return scr.slot_of.data();
}

/* ----------------------------------------------------------------------
   the force model on one contact of atom i that the kernel has found (c):
   forces, torque and heat onto atom i, the load on wall `wall`, the contacts
   array (the deepest contact's point: deepest is the largest overlap of the
   atom's contacts so far). vwall: the wall's velocity at its surface point of
   the contact; cache: the contact's slot (the kernel's WallCache, then the
   model's history). Returns 1 if in contact.
------------------------------------------------------------------------- */

int FixWallGranSuperellipsoid::contact(int i, const Particle &p, WallStep &c, const double *vwall,
                                       double *cache, int wall, double &deepest, Scratch &s)
{
  GranularModelSuperellipsoid *const model = s.model;
  if (c.solved) {
    s.stats[STAT_SOLVES] += 1.0;
    s.stats[STAT_ITERATIONS] += c.iterations;
    s.stats[STAT_OFF_FACE] += c.off_face ? 1.0 : 0.0;
    if (!c.converged) {
      s.stats[STAT_FAILED] += 1.0;
      if ((int) s.failed.size() < MAX_WARNINGS) s.failed.push_back(atom->tag[i]);
    }
  }

  double *model_history = cache + WallCache::SIZE;
  const int model_size = slot_size - WallCache::SIZE;
  if (!c.geometry) {
    std::fill(model_history, model_history + model_size, 0.0);
    return 0;
  }

  // the model's inputs: the wall is body j, at rest but for vwall, of infinite mass
  GranularModelSuperellipsoid::Contact k;
  for (int d = 0; d < 3; d++) {
    k.nx[d] = c.contact.normal[d];
    k.branch_i[d] = c.contact.branch[d];
    k.branch_j[d] = 0.0;
    k.omegai[d] = p.omega[d];
    k.omegaj[d] = 0.0;
    k.vj[d] = vwall[d];
  }
  SuperellipsoidAtoms::point_velocity(atom->v[i], p.omega, k.branch_i, k.vi);
  k.delta = c.delta;
  k.curvature_radius = c.curvature_radius;
  k.contact_radius = c.contact_radius;
  k.radius_cap = p.placed.radius;
  k.meff = p.mass;

  // separated but in reach of a model acting beyond contact: its own rule
  if (!c.touching) {
    if (!model->in_contact(k, c.was_touching)) {
      std::fill(model_history, model_history + model_size, 0.0);
      return 0;
    }
    cache[WallCache::TOUCH] = 1.0;
  }

  if (heat_flag) model->Ti = atom->temperature[i];
  model->compute(k, model_history);
  s.stats[STAT_CONTACTS] += 1.0;

  const double *force = model->forces;
  MathExtra::add3(atom->f[i], force, atom->f[i]);
  MathExtra::add3(atom->torque[i], model->torquesi, atom->torque[i]);
  if (heat_flag) atom->heatflow[i] += model->dq;
  for (int d = 0; d < 3; d++) s.wall_force[3 * wall + d] -= force[d];

  // per atom, as fix wall/gran: contacts (fix wall/gran: 1), total force on the atom, the
  // wall point and bounding radius of its deepest contact, the model's extra values of it
  if (peratom_flag) {
    double *row = array_atom[i];
    row[0] += 1.0;
    for (int d = 0; d < 3; d++) row[1 + d] += force[d];
    if (c.delta > deepest) {
      deepest = c.delta;
      for (int d = 0; d < 3; d++) row[4 + d] = c.contact.wall_point[d];
      row[7] = p.placed.radius;
      for (int n = 0; n < model->nsvector; n++) row[8 + n] = model->svector[n];
    }
  }
  return 1;
}

/* ----------------------------------------------------------------------
   statistics of the run (curved faces and particles beyond a wall), then
   reset
------------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::post_run()
{
  double all[NSTATS];
  MPI_Allreduce(stats, all, NSTATS, MPI_DOUBLE, MPI_SUM, world);
  if (comm->me == 0 &&
      (all[STAT_CONTACTS] > 0.0 || all[STAT_SOLVES] > 0.0 || all[STAT_BEYOND] > 0.0)) {
    std::string mesg = fmt::format("{} {}: {:.0f} contact-steps", command, id, all[STAT_CONTACTS]);
    if (all[STAT_SOLVES] > 0.0)
      mesg += fmt::format("; curved faces: {:.0f} ascents, {:.2f} Newton steps each, {:.0f} not "
                          "converged, {:.0f} stopped at a face's end",
                          all[STAT_SOLVES], all[STAT_ITERATIONS] / all[STAT_SOLVES],
                          all[STAT_FAILED], all[STAT_OFF_FACE]);
    if (all[STAT_BEYOND] > 0.0)
      mesg += fmt::format("; {:.0f} particle-steps with the centre beyond the wall (no contact)",
                          all[STAT_BEYOND]);
    utils::logmesg(lmp, mesg + "\n");
  }
  std::fill(stats, stats + NSTATS, 0.0);
  nwarnings = 0;
}

/* ----------------------------------------------------------------------
   the force of the particles on wall n / 3 (component n % 3), summed over
   the ranks
------------------------------------------------------------------------- */

double FixWallGranSuperellipsoid::compute_vector(int n)
{
  if (!force_flag) {
    MPI_Allreduce(wall_force.data(), wall_force_all.data(), size_vector, MPI_DOUBLE, MPI_SUM,
                  world);
    force_flag = 1;
  }
  return wall_force_all[n];
}

/* ---------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::reset_dt()
{
  for (auto &t : scratch) t.model->dt = update->dt;
}

/* ---------------------------------------------------------------------- */

void FixWallGranSuperellipsoid::clear_stored_contacts()
{
  for (int i = 0; i < atom->nlocal; i++)
    std::fill(array_atom[i], array_atom[i] + size_peratom_cols, 0.0);
}

/* ----------------------------------------------------------------------
   per-atom arrays: the contacts and their slots, the contacts output
------------------------------------------------------------------------- */

double FixWallGranSuperellipsoid::memory_usage()
{
  const double nmax = atom->nmax;
  double bytes = nmax * sizeof(int) + nmax * tmax * sizeof(int);
  bytes += nmax * (tmax * slot_size + SCREEN_SIZE) * sizeof(double);
  if (peratom_flag) bytes += nmax * size_peratom_cols * sizeof(double);
  if (mass_rigid) bytes += nmax_rigid * sizeof(double);
  bytes += shape_table->atom_index.capacity() * sizeof(int);
  bytes += shape_table->shapes.capacity() * sizeof(SuperEllipsoid::Shape);
  return bytes;
}

void FixWallGranSuperellipsoid::grow_arrays(int nmax)
{
  memory->grow(ncontact, nmax, "wall/gran/superellipsoid:ncontact");
  memory->grow(walls, nmax, tmax, "wall/gran/superellipsoid:walls");
  memory->grow(history, nmax, tmax * slot_size, "wall/gran/superellipsoid:history");
  memory->grow(screen, nmax, SCREEN_SIZE, "wall/gran/superellipsoid:screen");
  if (peratom_flag)
    memory->grow(array_atom, nmax, size_peratom_cols, "wall/gran/superellipsoid:array_atom");
}

void FixWallGranSuperellipsoid::copy_arrays(int i, int j, int /*delflag*/)
{
  ncontact[j] = ncontact[i];
  for (int k = 0; k < ncontact[i]; k++) walls[j][k] = walls[i][k];
  std::copy(history[i], history[i] + ncontact[i] * slot_size, history[j]);
  std::copy(screen[i], screen[i] + SCREEN_SIZE, screen[j]);
  if (peratom_flag) std::copy(array_atom[i], array_atom[i] + size_peratom_cols, array_atom[j]);
}

void FixWallGranSuperellipsoid::set_arrays(int i)
{
  ncontact[i] = 0;
  screen[i][MARGIN] = 0.0;
  if (peratom_flag) std::fill(array_atom[i], array_atom[i] + size_peratom_cols, 0.0);
}

int FixWallGranSuperellipsoid::pack_exchange(int i, double *buf)
{
  int n = 0;
  buf[n++] = ubuf(ncontact[i]).d;
  for (int k = 0; k < ncontact[i]; k++) {
    buf[n++] = ubuf(walls[i][k]).d;
    for (int m = 0; m < slot_size; m++) buf[n++] = history[i][k * slot_size + m];
  }
  if (peratom_flag)
    for (int m = 0; m < size_peratom_cols; m++) buf[n++] = array_atom[i][m];
  return n;
}

int FixWallGranSuperellipsoid::unpack_exchange(int nlocal, double *buf)
{
  int n = 0;
  ncontact[nlocal] = (int) ubuf(buf[n++]).i;
  screen[nlocal][MARGIN] = 0.0;
  for (int k = 0; k < ncontact[nlocal]; k++) {
    walls[nlocal][k] = (int) ubuf(buf[n++]).i;
    for (int m = 0; m < slot_size; m++) history[nlocal][k * slot_size + m] = buf[n++];
  }
  if (peratom_flag)
    for (int m = 0; m < size_peratom_cols; m++) array_atom[nlocal][m] = buf[n++];
  return n;
}

/* ----------------------------------------------------------------------
   restart files: per atom its length (read by other fixes), the slot size
   (a history of another layout is dropped), the contacts with their walls
   and slots; globally the origin of the wiggle
------------------------------------------------------------------------- */

int FixWallGranSuperellipsoid::pack_restart(int i, double *buf)
{
  int n = 1;
  buf[n++] = slot_size;
  buf[n++] = ubuf(ncontact[i]).d;
  for (int k = 0; k < ncontact[i]; k++) {
    buf[n++] = ubuf(walls[i][k]).d;
    for (int m = 0; m < slot_size; m++) buf[n++] = history[i][k * slot_size + m];
  }
  buf[0] = n;
  return n;
}

/* ----------------------------------------------------------------------
   a restart file of the other variant (plain or /omp, the same data): LAMMPS
   passes a fix the per-atom data stored under its ID and exact style, and the
   global data under its style without the active accelerator suffix, so that
   a run with -sf omp from a plain run's restart file (or the reverse, or with
   the /omp style named in the input) dropped the contact histories with only
   an "Unused restart file" note. Here, before LAMMPS' own matching, the
   entries under this ID and the other variant's style are read as LAMMPS
   reads its matches (Modify keeps them protected: reached as members of a
   class derived from it)
------------------------------------------------------------------------- */

namespace {
struct RestartEntries : Modify {
  using Strings = char **Modify::*;
  using Ints = int *Modify::*;
  static constexpr Strings peratom_id = &RestartEntries::id_restart_peratom;
  static constexpr Strings peratom_style = &RestartEntries::style_restart_peratom;
  static constexpr Ints peratom_index = &RestartEntries::index_restart_peratom;
  static constexpr Ints peratom_used = &RestartEntries::used_restart_peratom;
  static constexpr Strings global_id = &RestartEntries::id_restart_global;
  static constexpr Strings global_style = &RestartEntries::style_restart_global;
  static constexpr Strings global_state = &RestartEntries::state_restart_global;
  static constexpr Ints global_used = &RestartEntries::used_restart_global;
};

std::string without_omp(const std::string &style)
{
  return utils::strmatch(style, "/omp$") ? style.substr(0, style.size() - 4) : style;
}
}    // namespace

void FixWallGranSuperellipsoid::post_constructor()
{
  using R = RestartEntries;
  const std::string plain = without_omp(style);
  // the other variant's, not LAMMPS' own match: a per-atom style not equal to ours, a global
  // style not equal to ours without the active suffix
  const auto other = [&](const char *id_stored, const char *style_stored, bool global) {
    if (strcmp(id_stored, id) != 0 || without_omp(style_stored) != plain) return false;
    return global ? utils::strip_style_suffix(style, lmp) != style_stored
                  : strcmp(style_stored, style) != 0;
  };
  for (int i = 0; i < modify->nfix_restart_global; i++)
    if (!(modify->*R::global_used)[i] &&
        other((modify->*R::global_id)[i], (modify->*R::global_style)[i], true)) {
      restart((modify->*R::global_state)[i]);
      (modify->*R::global_used)[i] = 1;
      restart_reset = 1;
    }
  for (int i = 0; i < modify->nfix_restart_peratom; i++)
    if (!(modify->*R::peratom_used)[i] &&
        other((modify->*R::peratom_id)[i], (modify->*R::peratom_style)[i], false)) {
      for (int j = 0; j < atom->nlocal; j++) unpack_restart(j, (modify->*R::peratom_index)[i]);
      (modify->*R::peratom_used)[i] = 1;
      restart_reset = 1;
      if (comm->me == 0)
        utils::logmesg(lmp,
                       "Resetting peratom fix info from restart file:\n  fix style: {}, "
                       "fix ID: {} (written by fix {})\n",
                       style, id, (modify->*R::peratom_style)[i]);
    }
}

void FixWallGranSuperellipsoid::unpack_restart(int nlocal, int nth)
{
  double **extra = atom->extra;
  int m = 0;
  for (int i = 0; i < nth; i++) m += static_cast<int>(extra[nlocal][m]);
  m++;
  const int stored_slot = static_cast<int>(extra[nlocal][m++]);
  const int count = (int) ubuf(extra[nlocal][m++]).i;
  ncontact[nlocal] = 0;
  screen[nlocal][MARGIN] = 0.0;
  if (stored_slot != slot_size || count > tmax || count < 0) {
    restart_mismatch++;
    return;
  }
  ncontact[nlocal] = count;
  for (int k = 0; k < count; k++) {
    walls[nlocal][k] = (int) ubuf(extra[nlocal][m++]).i;
    for (int s = 0; s < slot_size; s++) history[nlocal][k * slot_size + s] = extra[nlocal][m++];
  }
}

int FixWallGranSuperellipsoid::size_restart(int nlocal)
{
  return 3 + ncontact[nlocal] * (1 + slot_size);
}

int FixWallGranSuperellipsoid::maxsize_restart()
{
  return 3 + tmax * (1 + slot_size);
}

void FixWallGranSuperellipsoid::write_restart(FILE *fp)
{
  if (comm->me) return;
  const double list[1] = {static_cast<double>(time_origin)};
  const int size = sizeof(list);
  fwrite(&size, sizeof(int), 1, fp);
  fwrite(list, sizeof(double), 1, fp);
}

void FixWallGranSuperellipsoid::restart(char *buf)
{
  const auto *list = reinterpret_cast<double *>(buf);
  time_origin = static_cast<bigint>(list[0]);
}

/* ----------------------------------------------------------------------
   dump image: the plane walls (updated by post_force()), as fix wall/gran
------------------------------------------------------------------------- */

int FixWallGranSuperellipsoid::image(int *&objs, double **&parms)
{
  objs = imgobjs;
  parms = imgparms;
  if (numwalls == 0) return 0;
  return (domain->dimension == 2) ? numwalls : 2 * numwalls;
}
