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

#include "granular_model_superellipsoid.h"

#include "error.h"
#include "gran_sub_mod.h"
#include "gran_sub_mod_damping.h"
#include "gran_sub_mod_heat.h"
#include "gran_sub_mod_normal.h"
#include "gran_sub_mod_rolling.h"
#include "gran_sub_mod_tangential.h"
#include "gran_sub_mod_twisting.h"
#include "math_extra.h"

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace LAMMPS_NS;
using namespace Granular_NS;
using namespace MathExtra;

namespace {

const char *const KIND_NAMES[NSUBMODELS] = {"normal",  "damping",  "tangential",
                                            "rolling", "twisting", "heat"};

// the names of the sub-models of one kind in this LAMMPS build (style_gran_sub_mod.h), as
// GranularModel's constructor lists them; "none" and the refused ones left out
std::vector<std::string> sub_model_names(int kind)
{
  std::vector<std::string> names;
#define GRAN_SUB_MOD_CLASS
#define GranSubModStyle(key, Class, type) \
  if ((type) == kind) names.emplace_back(#key);
#include "style_gran_sub_mod.h"    // IWYU pragma: keep
#undef GranSubModStyle
#undef GRAN_SUB_MOD_CLASS
  names.erase(std::remove_if(names.begin(), names.end(),
                             [](const std::string &n) {
                               return n == "none" || n == "mdr";
                             }),
              names.end());
  return names;
}

// the coefficients of a sub-model by name, as the pair granular page calls them (the seed's
// names kn, eta_n0, kt, x_gamma_t, mu for the models it had); all must be >= 0, but a Poisson
// ratio in (-1, 0.5] and a mindlin kt that may be NULL (-1: from the material)
const char *coeff_name(const std::string &model, int kind, int index)
{
  static const char *const normal[] = {"kn", "eta_n0", "poisson", "cohesion"};
  static const char *const material[] = {"E", "eta_n0", "poisson", "cohesion"};
  static const char *const tangential[] = {"kt", "x_gamma_t", "mu"};
  static const char *const nohistory[] = {"x_gamma_t", "mu"};
  static const char *const rolling[] = {"k_roll", "gamma_roll", "mu_roll"};
  static const char *const twisting[] = {"k_twist", "gamma_twist", "mu_twist"};
  static const char *const heat[] = {"conductivity"};
  switch (kind) {
    case NORMAL:
      return (model == "hooke" || model == "hertz") ? normal[index] : material[index];
    case TANGENTIAL:
      return (model == "linear_nohistory") ? nohistory[index] : tangential[index];
    case ROLLING:
      return rolling[index];
    case TWISTING:
      return twisting[index];
    case HEAT:
      return (model == "area") ? "heat_transfer_coeff" : heat[index];
    default:
      return "coefficient";
  }
}

}    // namespace

/* ---------------------------------------------------------------------- */

GranularModelSuperellipsoid::GranularModelSuperellipsoid(LAMMPS *lmp) :
    GranularModel(lmp), inline_path(0), inline_coeffs{}, curvature_flag(0), own_contact_radius(0)
{
}

/* ----------------------------------------------------------------------
   normal_model args [tangential ...] [damping ...] [rolling ...] [twisting ...]
   [heat ...] [limit_damping] [cutoff value]: the syntax of pair granular's
   pair_coeff from arg[iarg]; stops at the first word it does not know.
   "classic" is the history of pair gran/hooke/history (linear_history_classic)
   or, with a Hertzian normal model, of gran/hertz/history (mindlin_classic).
   The damping model defaults to viscoelastic.
------------------------------------------------------------------------- */

int GranularModelSuperellipsoid::parse(char **arg, int iarg, int narg, const std::string &what,
                                       double *cutoff)
{
  const int start = iarg;
  std::string command = what;    // for messages that begin with it
  command[0] = static_cast<char>(toupper(command[0]));

  // one sub-model: its name checked against the build's list, its coefficients against
  // their ranges (LAMMPS' sub-models check fewer, with less specific messages)
  auto sub_model = [&](int at, int kind) {
    if (at >= narg) utils::missing_cmd_args(FLERR, what + " " + KIND_NAMES[kind], error);
    std::string name = arg[at];
    if (kind == TANGENTIAL && name == "classic")
      name = (normal_model && normal_model->name == "hooke") ? "linear_history_classic"
                                                             : "mindlin_classic";
    if (name == "mdr")
      error->all(FLERR,
                 "{}: the {} model mdr is not supported for superellipsoids: its geometry "
                 "(growing apparent radius, intersection volumes) is defined for spheres",
                 command, KIND_NAMES[kind]);
    const auto names = sub_model_names(kind);
    if (std::find(names.begin(), names.end(), name) == names.end() && name != "none")
      error->all(FLERR, "Unknown {} {} model {}: expected {}", what, KIND_NAMES[kind], name,
                 utils::join_words(names, ", "));
    construct_sub_model(name, static_cast<SubModelType>(kind));
    GranSubMod *m = sub_models[kind];
    if (at + 1 + m->num_coeffs > narg) utils::missing_cmd_args(FLERR, what + " " + name, error);
    for (int c = 0; c < m->num_coeffs; c++) {
      const char *word = arg[at + 1 + c];
      const char *coeff = coeff_name(name, kind, c);
      if (kind == TANGENTIAL && c == 0 && strcmp(word, "NULL") == 0 &&
          utils::strmatch(name, "^mindlin") && name != "mindlin_classic") {
        m->coeffs[c] = -1.0;    // from the normal model's material properties
        continue;
      }
      if (!utils::is_double(word)) {
        std::vector<std::string> coeffs;
        for (int k = 0; k < m->num_coeffs; k++) coeffs.emplace_back(coeff_name(name, kind, k));
        error->all(FLERR, "{}: the {} model {} takes {} coefficients ({}), not '{}'", command,
                   KIND_NAMES[kind], name, m->num_coeffs, utils::join_words(coeffs, " "), word);
      }
      const double value = utils::numeric(FLERR, word, false, lmp);
      if (strcmp(coeff, "poisson") == 0) {
        if (!(value > -1.0 && value <= 0.5))
          error->all(FLERR, "{} {} poisson must be > -1 and <= 0.5, not {}", command, name, word);
      } else if (strcmp(coeff, "E") == 0) {
        // the material stiffness divides the pull-off distance and cohesion terms
        if (!(value > 0.0)) error->all(FLERR, "{} {} E must be > 0, not {}", command, name, word);
      } else if (value < 0.0) {
        error->all(FLERR, "{} {} must be >= 0, not {}", command, coeff, word);
      }
      m->coeffs[c] = value;
    }
    m->coeffs_to_local();
    return at + 1 + m->num_coeffs;
  };

  iarg = sub_model(iarg, NORMAL);
  while (iarg < narg) {
    const std::string word = arg[iarg];
    if (word == "tangential") {
      iarg = sub_model(iarg + 1, TANGENTIAL);
    } else if (word == "damping") {
      iarg = sub_model(iarg + 1, DAMPING);
    } else if (word == "rolling") {
      iarg = sub_model(iarg + 1, ROLLING);
    } else if (word == "twisting") {
      iarg = sub_model(iarg + 1, TWISTING);
    } else if (word == "heat") {
      iarg = sub_model(iarg + 1, HEAT);
    } else if (word == "limit_damping") {
      limit_damping = 1;
      iarg++;
    } else if (word == "synchronized_verlet") {
      error->all(FLERR,
                 "{}: synchronized_verlet is not supported for superellipsoids: its half-step "
                 "normal is that of two spheres",
                 command);
    } else if (word == "cutoff" && cutoff) {
      if (iarg + 2 > narg) utils::missing_cmd_args(FLERR, what + " cutoff", error);
      *cutoff = utils::numeric(FLERR, arg[iarg + 1], false, lmp);
      if (*cutoff <= 0.0)
        error->all(FLERR, "{} cutoff must be > 0, not {}", command, arg[iarg + 1]);
      iarg += 2;
    } else {
      break;
    }
  }
  args.assign(arg + start, arg + iarg);

  if (!tangential_model)
    error->all(FLERR,
               "{} requires a tangential model: add 'tangential linear_history kt "
               "x_gamma_t mu' (or another of {})",
               command, utils::join_words(sub_model_names(TANGENTIAL), ", "));
  if (!damping_model) construct_sub_model("viscoelastic", DAMPING);
  init();
  init_superellipsoid();

  // a stiffness of zero with friction or damping: the Coulomb rescale (reached at once by the
  // damping force when mu = 0) divides by it
  auto stiff = [&](GranSubMod *m, int kind, int k_index, int damp_index, int mu_index) {
    if (!m || m->name == "none" || m->num_coeffs <= mu_index || m->coeffs[k_index] != 0.0) return;
    for (int c : {mu_index, damp_index})
      if (m->coeffs[c] > 0.0)
        error->all(FLERR, "{}: {} must be > 0 when {} > 0", command,
                   coeff_name(m->name, kind, k_index), coeff_name(m->name, kind, c));
  };
  if (tangential_model->name != "linear_nohistory") stiff(tangential_model, TANGENTIAL, 0, 1, 2);
  stiff(rolling_model, ROLLING, 0, 1, 2);
  stiff(twisting_model, TWISTING, 0, 1, 2);

  // twisting marshall's spring is kt a^2 / 2 of the tangential model (Marshall eq. 32), and its
  // rescale divides by it: linear_nohistory has none
  const double x_gamma_t =
      tangential_model->coeffs[(tangential_model->name == "linear_nohistory") ? 0 : 1];
  if (twisting_model->name == "marshall" && tangential_model->get_k() <= 0.0 &&
      (tangential_model->get_mu() > 0.0 || x_gamma_t > 0.0))
    error->all(FLERR,
               "{}: twisting marshall takes its stiffness kt a^2/2 from the tangential model, "
               "{} has none with friction or damping; use a tangential model with kt > 0 or "
               "twisting sds",
               command, tangential_model->name);

  // tsuji and coeff_restitution read the normal model's damping coefficient as the
  // coefficient of restitution
  if (damping_model->name == "tsuji" || damping_model->name == "coeff_restitution") {
    const double e = normal_model->coeffs[1];
    if (!(e > 0.0 && e <= 1.0))
      error->all(FLERR,
                 "{}: with damping {} the normal model's damping coefficient is the coefficient "
                 "of restitution, it must be in (0, 1], not {}",
                 command, damping_model->name, e);
  }
  return iarg;
}

/* ---------------------------------------------------------------------- */

void GranularModelSuperellipsoid::init_superellipsoid()
{
  own_contact_radius = (normal_model->name == "jkr");
  curvature_flag = contact_radius_flag || rolling_defined || normal_model->get_cohesive_flag() ? 1
                                                                                               : 0;

  const std::string &normal = normal_model->name, &damping = damping_model->name;
  inline_path = (normal == "hooke" || normal == "hertz") &&
          (damping == "mass_velocity" || damping == "viscoelastic") &&
          tangential_model->name == "linear_history" && !rolling_defined && !twisting_defined &&
          !heat_defined && !synchronized_verlet
      ? 1
      : 0;
  // hooke's and hertz's k and damp are their coefficients 0 and 1, linear_history's xt its 1
  inline_coeffs.kn = normal_model->coeffs[0];
  inline_coeffs.damp = normal_model->get_damp();
  inline_coeffs.kt = tangential_model->get_k();
  inline_coeffs.xt = tangential_model->coeffs[1];
  inline_coeffs.mu = tangential_model->get_mu();
  inline_coeffs.hertz = (normal == "hertz") ? 1 : 0;
  inline_coeffs.viscoelastic = (damping == "viscoelastic") ? 1 : 0;
}

/* ----------------------------------------------------------------------
   the sub-models in the order of their kinds (the tangential model may read
   the normal model's material properties), each with the coefficients of the
   source, then what init() derives from them
------------------------------------------------------------------------- */

void GranularModelSuperellipsoid::copy_from(const GranularModelSuperellipsoid &source)
{
  contact_type = source.contact_type;
  limit_damping = source.limit_damping;
  for (int k = 0; k < NSUBMODELS; k++) {
    const GranSubMod *from = source.sub_models[k];
    construct_sub_model(from->name, static_cast<SubModelType>(k));
    std::copy(from->coeffs, from->coeffs + from->num_coeffs, sub_models[k]->coeffs);
    sub_models[k]->coeffs_to_local();
  }
  init();
  init_superellipsoid();
  for (int k = 0; k < NSUBMODELS; k++)
    sub_models[k]->history_index = source.sub_models[k]->history_index;
  dt = source.dt;
  history_update = source.history_update;
  args = source.args;
}

/* ----------------------------------------------------------------------
   the normal model's touch() (jkr keeps a pair that was in contact until its
   gap exceeds the pull-off distance), fed with a centre distance r and a sum
   of radii L such that L - r is the overlap: touch() compares r with L, or
   with L plus the pull-off distance
------------------------------------------------------------------------- */

bool GranularModelSuperellipsoid::in_contact(const Contact &c, bool was_touching)
{
  if (!beyond_contact) return c.delta > 0.0;
  Reff = c.curvature_radius;
  radsum = 2.0 * c.curvature_radius + std::fabs(c.delta);
  rsq = (radsum - c.delta) * (radsum - c.delta);
  touch = was_touching;
  return normal_model->touch();
}

/* ----------------------------------------------------------------------
   pull-off distance for a curvature radius R: normal_model->pulloff_distance()
   takes two sphere radii, whose reduced radius is R for 2R and 2R
------------------------------------------------------------------------- */

double GranularModelSuperellipsoid::reach(double R)
{
  if (!beyond_contact || R <= 0.0) return 0.0;
  return normal_model->pulloff_distance(2.0 * R, 2.0 * R);
}

/* ----------------------------------------------------------------------
   GranularModel::calculate_forces() with the geometry of a superellipsoid
   contact: the same sub-model calls in the same order
------------------------------------------------------------------------- */

void GranularModelSuperellipsoid::compute_sub_models(const Contact &c, double *hist)
{
  history = hist;
  meff = c.meff;
  copy3(c.nx, nx);
  copy3(c.nx, nx_unrotated);
  delta = c.delta;
  Reff = c.curvature_radius;
  dR = delta * Reff;

  // relative velocity of i's surface against j's at the contact point, normal and tangential
  sub3(c.vi, c.vj, vr);
  vnnr = dot3(vr, nx);
  scale3(vnnr, nx, vn);
  sub3(vr, vn, vt);
  copy3(vt, vtr);
  vrel = len3(vtr);

  // jkr's contact radius follows from its own law (larger than sqrt(Reff delta) under
  // adhesion, positive beyond contact), capped only as the page's for flat faces
  if (contact_radius_flag) {
    contact_radius = own_contact_radius
        ? std::min(normal_model->calculate_contact_radius(), c.radius_cap)
        : c.contact_radius;
  }
  Fnormal = normal_model->calculate_forces();
  const double Fdamp = damping_model->calculate_forces();
  Fntot = Fnormal + Fdamp;
  if (limit_damping && Fntot < 0.0) Fntot = 0.0;

  normal_model->set_fncrit();    // needed by tangential, rolling, twisting
  tangential_model->calculate_forces();

  apply_forces(c);

  if (rolling_defined || twisting_defined) sub3(c.omegai, c.omegaj, relrot);

  // rolling velocity and torque with Reff as the rolling radius (eq. 31 of Wang et al.,
  // Particuology 23 (2015) 49, as GranularModel)
  if (rolling_defined) {
    cross3(relrot, nx, vrl);
    scale3(Reff, vrl);
    rolling_model->calculate_forces();
    double torroll[3];
    cross3(nx, fr, torroll);
    scale3(Reff, torroll);
    add3(torquesi, torroll, torquesi);
    if (contact_type == PAIR) sub3(torquesj, torroll, torquesj);
  }

  // twisting about the normal (eq. 29 of Marshall, J. Comp. Phys. 228 (2009) 1541)
  if (twisting_defined) {
    magtwist = dot3(relrot, nx);
    magtortwist = twisting_model->calculate_forces();
    double tortwist[3];
    scale3(magtortwist, nx, tortwist);
    add3(torquesi, tortwist, torquesi);
    if (contact_type == PAIR) sub3(torquesj, tortwist, torquesj);
  }

  if (heat_defined) dq = heat_model->calculate_heat();
}
