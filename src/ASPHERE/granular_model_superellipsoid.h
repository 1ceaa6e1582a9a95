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

#include "granular_model.h"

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
  void compute(const Contact &c, double *history);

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
  int curvature_flag;        // some sub-model reads Reff or the contact radius
  int own_contact_radius;    // the normal model computes the contact radius itself (jkr)
};

}    // namespace LAMMPS_NS::Granular_NS

#endif
