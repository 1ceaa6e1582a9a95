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

#ifndef LMP_GRANULAR_MODEL_SUPERELLIPSOID_H
#define LMP_GRANULAR_MODEL_SUPERELLIPSOID_H

#include "gran_sub_mod_tangential.h"
#include "granular_model.h"
#include "math_extra.h"

#include <cmath>
#include <string>
#include <vector>

namespace LAMMPS_NS::Granular_NS {

/* ----------------------------------------------------------------------
   A GranularModel (parsing, mixing, restart, sub-models of the GRANULAR
   package) fed with the contact geometry of two superellipsoids, or of a
   superellipsoid and a wall, instead of the sphere geometry of
   GranularModel::calculate_forces(). The sub-models are called in the same
   order; only the geometry differs:
   - nx: the contact normal (LAMMPS' convention, from j to i), delta: the
     overlap along it (negative: the gap, for models acting beyond contact);
   - Reff: the curvature radius of the contact, contact_radius: the contact
     radius of the page (jkr: its own, from Reff);
   - the relative velocity is that of the two surfaces at the contact point,
     the torques act through the branch vectors (contact point - centres);
     rolling and twisting use Reff as the rolling radius.
------------------------------------------------------------------------- */

class GranularModelSuperellipsoid : public GranularModel {
 public:
  GranularModelSuperellipsoid(class LAMMPS *);

  // the geometry and kinematics of one contact
  struct Contact {
    double nx[3];                   // unit normal, from j to i
    double delta;                   // overlap, < 0: the gap
    double curvature_radius;        // Reff
    double contact_radius;          // the page's contact radius (capped), if a model needs it
    double radius_cap;              // the smaller bounding radius: caps jkr's own contact radius
    double branch_i[3];             // contact point - centre of i
    double branch_j[3];             // contact point - centre of j (pairs)
    double vi[3], vj[3];            // velocities of the surfaces of i and j at the contact point
    double omegai[3], omegaj[3];    // angular velocities (rolling, twisting)
    double meff;
  };

  // parse "normal_model args keyword ..." of pair_coeff (or of a wall fix) from arg[iarg],
  // as pair granular does; returns the index after what it took. what: the command, for
  // error messages; the keyword cutoff (if allowed, else nullptr) is returned in *cutoff
  int parse(char **arg, int iarg, int narg, const std::string &what, double *cutoff);
  void init_superellipsoid();    // after init(): the flags below

  // in contact now: overlap > 0, or (models acting beyond contact, e.g. jkr) the normal
  // model's own rule for a pair that was in contact (a gap below its pull-off distance)
  bool in_contact(const Contact &c, bool was_touching);
  // forces (on i), torques (torquesi, torquesj for pairs) and heat (dq) of a contact; history:
  // the sub-models' history (size_history doubles)
  void compute(const Contact &c, double *history)
  {
    if (inline_path)
      compute_inline(c, history);
    else
      compute_sub_models(c, history);
  }
  // compute() through the sub-models, for every model
  void compute_sub_models(const Contact &c, double *history);

  // 1 (set by init_superellipsoid()) for normal hooke or hertz, damping mass_velocity or
  // viscoelastic, tangential linear_history and no rolling, twisting or heat: compute() makes
  // the sub-models' operations in their order inline, with the same results (forces,
  // torques, Fnormal, Fntot, fs, history); 0: through the sub-models
  int inline_path;

  // what compute() reads of the geometry
  bool needs_curvature() const { return curvature_flag; }
  bool acts_beyond_contact() const { return beyond_contact != 0; }
  // the largest gap at which a pair stays in contact, for curvature radii up to R
  double reach(double R);

  // a copy of a model that was parsed or read from a restart file, not mixed (mix the copies
  // of its two sources instead: mixed hertz/material, dmt and jkr keep their mixed stiffness
  // where a copy could not see it): the same sub-models and coefficients (e.g. per thread)
  void copy_from(const GranularModelSuperellipsoid &source);

  std::vector<std::string> args;    // the arguments it was parsed from (messages, docs)

 protected:
  void compute_inline(const Contact &c, double *history);
  void apply_forces(const Contact &c);
  // the coefficients compute_inline() reads, from the sub-models at init_superellipsoid()
  struct InlineCoeffs {
    double kn, damp, kt, xt, mu;
    int hertz, viscoelastic;
  } inline_coeffs;

  int curvature_flag;        // some sub-model reads Reff or the contact radius
  int own_contact_radius;    // the normal model computes the contact radius itself (jkr)
};

/* ----------------------------------------------------------------------
   the operations of GranularModel::calculate_forces() with normal hooke
   (F_ne = kn delta) or hertz (kn a delta), damping mass_velocity (eta_n =
   eta_n0 meff) or viscoelastic (eta_n0 meff a) and tangential linear_history
   (Luding, Gran. Matter 10 (2008) 235: the history rotated into the tangent
   plane keeping its length, eq. 17, when its normal part exceeds 1e-10 of the
   Coulomb limit as the sub-model tests; the spring and damping force capped at
   mu |F_n| with the spring set to the capped force, eq. 20), in the sub-models'
   order and arithmetic
------------------------------------------------------------------------- */

inline void GranularModelSuperellipsoid::compute_inline(const Contact &c, double *hist)
{
  using namespace MathExtra;
  const InlineCoeffs &k = inline_coeffs;
  double n[3] = {c.nx[0], c.nx[1], c.nx[2]};

  // relative velocity of the surfaces, its tangential part
  double vr[3], vn[3], vt[3];
  sub3(c.vi, c.vj, vr);
  const double vnnr = dot3(vr, n);
  scale3(vnnr, n, vn);
  sub3(vr, vn, vt);

  const double a = c.contact_radius;
  Fnormal = k.hertz ? k.kn * a * c.delta : k.kn * c.delta;
  const double damp_prefactor = k.viscoelastic ? k.damp * c.meff * a : k.damp * c.meff;
  Fntot = Fnormal + (-damp_prefactor * vnnr);
  if (limit_damping && Fntot < 0.0) Fntot = 0.0;

  const double Fscrit = std::fabs(Fntot) * k.mu;
  const double damp = k.xt * damp_prefactor;
  double *const h = hist + tangential_model->history_index;
  if (history_update) {
    if (std::fabs(dot3(h, n)) * k.kt > 1.0e-10 * Fscrit) tangential_model->rotate_rescale_vec(h, n);
    double increment[3];
    scale3(dt, vt, increment);
    add3(h, increment, h);
  }
  double fdamp[3];
  scale3(-k.kt, h, fs);
  scale3(-damp, vt, fdamp);
  add3(fs, fdamp, fs);
  const double magfs = len3(fs);
  if (magfs > Fscrit) {
    if (len3(h) != 0.0) {
      scale3(Fscrit / magfs, fs);
      sub3(fs, fdamp, h);
      scale3(-1.0 / k.kt, h);
    } else {
      zero3(fs);
    }
  }

  apply_forces(c);
}

/* ----------------------------------------------------------------------
   the force on i from Fntot and fs, and the torques of it on i and of its
   reaction on j (pairs) through the branch vectors
------------------------------------------------------------------------- */

inline void GranularModelSuperellipsoid::apply_forces(const Contact &c)
{
  using namespace MathExtra;
  scale3(Fntot, c.nx, forces);
  add3(forces, fs, forces);
  cross3(c.branch_i, forces, torquesi);
  if (contact_type == PAIR) {
    cross3(c.branch_j, forces, torquesj);
    scale3(-1.0, torquesj);
  }
}

}    // namespace LAMMPS_NS::Granular_NS

#endif
