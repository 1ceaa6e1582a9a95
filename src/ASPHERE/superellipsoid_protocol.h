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

/* ----------------------------------------------------------------------
   The contact protocol of superellipsoids: one time step of one pair whose
   bounding spheres overlap, or of one particle and one wall face in reach,
   from the contact's cache (kept by the caller between steps: fix
   neigh/history for pairs, the wall fix's per-atom history for walls) to its
   contact geometry. It owns the solver's policy: for pairs the oriented
   bounding box test with its cached axis (deferred for boxes that intersected
   at the last test), separating planes kept within an epoch and the warm
   start of the midway solve; for curved walls the warm start of the ascent;
   for both the overlap (or the gap, for models acting beyond contact), the
   curvature radius and the contact radius (contact_radii(), one rule).
   Callers (pair style, wall fixes, their /omp variants, computes) only gather
   bodies, call pair_contact_step() or wall_plane_step() / wall_surface_step()
   and apply forces.

   Conventions (those of superellipsoid_contact.h and superellipsoid_wall.h):
   for pairs n points from body i to body j, the contact point X0 is the
   midway point, the cache always belongs to the pair in one order (the
   caller's body i first); for walls the normal m points from the wall into
   the particle, the contact point is the particle's deepest point beyond the
   wall, and the wall's surface point of the contact is that point + delta m.
------------------------------------------------------------------------- */

#ifndef LMP_SUPERELLIPSOID_PROTOCOL_H
#define LMP_SUPERELLIPSOID_PROTOCOL_H

#include "superellipsoid_contact.h"
#include "superellipsoid_wall.h"

#include <algorithm>
#include <cmath>

namespace SuperEllipsoid {

// a body as the protocol sees it
struct PlacedBody {
  Body body;
  double chord;     // rotation_chord() of its orientation since the epoch's start
  double radius;    // bounding radius (the caller's): the cap of the contact radius
};

// the doubles of a pair's cache; all zero for a pair never seen (or forgotten)
struct PairCache {
  enum : int {
    POINT = 0,      // midway point relative to the centre midpoint (X_i + X_j)/2 (3)
    NU = 3,         // its multiplier nu, 0 = no warm start
    PLANE = 4,      // unit normal of the last separating plane found (3) ...
    SUPPORT = 7,    // ... bounds of h_i, h_j along it at the epoch's orientations (2)
    EPOCH = 9,      // ... the epoch they belong to, 0 = none
    AXIS = 10,      // last separating axis + 1, 0 = none, BOXES_INTERSECT: the boxes
                    // intersected at the last test
    TOUCH = 11,     // 1 if the pair was in contact at the last step (beyond contact too)
    SIZE = 12
  };
  static constexpr double BOXES_INTERSECT = -1.0;
};

struct PairSettings {
  Formulation form = Formulation::MIDWAY;
  CurvatureMode curvature = CurvatureMode::MEAN;
  bool bounding_box = true;        // oriented bounding box test before the midway solve
  bool curvature_needed = true;    // curvature radius and contact radius of a contact
  // the cache advances (false in the setup of a run); TOUCH is written in either case
  bool update = true;
  bool planes = false;    // planes kept in this epoch may be used
  double epoch = 0.0;     // the epoch's number, > 0
  // the caller's force model acts beyond contact: a separated pair that was in contact at
  // the last step is solved in full (no rejection shortcut) and gets its gap
  bool beyond_contact = false;
};

struct PairContact {
  // statistics: a midway solve was made (a plane rejection counts), its result
  bool solved, converged, plane_rejected, plane_kept;
  int iterations;
  bool was_touching;    // TOUCH as found in the cache
  bool touching;        // overlap > 0
  // normal, point, delta, curvature and contact radius are set: touching, or (beyond_contact)
  // separated after a converged solve of a pair that was in contact at the last step
  bool geometry;
  Vec3 normal, point;    // n (unit, from i to j) and X0
  double delta;          // overlap l_i + l_j along n; negative: the gap between the surfaces
  // 1 / (k_i + k_j), k the mean (or gaussian, CurvatureMode) curvature at the surface points,
  // capped at the smaller bounding radius (flat faces); the smaller bounding radius when the
  // curvature sum vanishes
  double curvature_radius;
  // sqrt(R delta) with R = 1 / (k_i + k_j) uncapped, capped at the smaller bounding radius and
  // floored at 1e-4 of it (contact_radius() of superellipsoid_contact.h)
  double contact_radius;
};

// the curvature radius and the contact radius of a contact (pair or wall) from its curvature
// sum ksum (1 / R), its overlap delta and the cap (the smaller bounding radius; a wall's is
// infinite): R capped at cap (flat faces: R would be infinite; pull-off and rolling radius stay
// bounded), the contact radius capped_contact_radius(ksum, delta, cap) of the uncapped R; both
// cap when the sum is not positive (flat on flat, or a particle flatter than a concave wall)
void contact_radii(double ksum, double delta, double cap, double &curvature_radius,
                   double &contact_radius);

// one step of a pair whose bounding spheres overlap; cache: its PairCache::SIZE doubles
// (read, and written as settings.update says). Returns out.geometry.
bool pair_contact_step(const PlacedBody &i, const PlacedBody &j, double *cache,
                       const PairSettings &settings, PairContact &out);

/* ----------------------------------------------------------------------
   Walls: one face of a wall (a plane, or a curved face known through an oracle, see
   superellipsoid_wall.h) and one particle whose bounding sphere reaches it (the caller's
   test). The cache of a particle's contact with the face lives in the wall fix's per-atom
   history, the model's history after it.
------------------------------------------------------------------------- */

// the doubles of a particle's cache for one wall face; all zero for a contact never seen (or
// forgotten)
struct WallCache {
  enum : int {
    POINT = 0,    // body-frame contact point of the last ascent that found it (3), all zero =
                  // none: the warm start of a curved face (planes need none)
    // the second contact of a concave face out of contact (wall_second_step()): the clearance,
    // margin and depth of second_contact_bounds()
    CLEARANCE = POINT,
    MARGIN = POINT + 1,
    DEPTH = POINT + 2,
    TOUCH = 3,    // 1 if in contact at the last step (beyond contact too)
    SIZE = 4
  };
};

struct WallStepSettings {
  CurvatureMode curvature = CurvatureMode::MEAN;
  bool curvature_needed = true;    // curvature radius and contact radius of a contact
  // the cache advances (false in the setup of a run); TOUCH is written in either case
  bool update = true;
  // the caller's force model acts beyond contact: a separated particle that was in contact at
  // the last step gets its gap
  bool beyond_contact = false;
  WallSettings surface;    // the ascent on curved faces
};

struct WallStep {
  // statistics: an ascent was made (curved faces), it found the deepest point (planes: always;
  // OFF_FACE counts as found: the ascent reached the face's end, the point is on the face;
  // NO_SURFACE too: no point of the particle is nearest to the face, no contact), it stopped
  // at the face's end, its Newton steps
  bool solved, converged, off_face;
  int iterations;
  bool was_touching;    // TOUCH as found in the cache
  bool touching;        // overlap > 0
  // delta, curvature and contact radius are set: touching, or (beyond_contact) separated after
  // a converged step of a particle that was in contact at the last step
  bool geometry;
  WallContact contact;    // point, branch, normal m (from the wall into the particle), wall point
  double delta;           // overlap along m; negative: the gap
  // contact_radii() of 1/R = k_p + 1/R_w (wall_curvature_sum()) with the particle's bounding
  // radius as cap (the wall's is infinite): a sphere's R is LAMMPS' r R_w / (r + R_w) on a plane
  // (R = r) and outside a convex face, capped at r inside a concave one; the contact radius
  // sqrt(R delta) of the uncapped R in every case
  double curvature_radius, contact_radius;
};

// one step of a particle in reach of the plane through point with unit normal (into the
// particle's side), exact (plane_contact()); cache: its WallCache::SIZE doubles (read, and
// written as settings.update says). Returns out.geometry.
bool wall_plane_step(const PlacedBody &p, const Vec3 &point, const Vec3 &normal, double *cache,
                     const WallStepSettings &settings, WallStep &out);
// the same for a contact the caller found (circle_contact() of a rim)
bool wall_contact_step(const PlacedBody &p, const WallContact &contact, double *cache,
                       const WallStepSettings &set, WallStep &out);
// the same for a point of an edge (edge_contact()), with the wall radius wall_radius in the
// curvature sum (the rim of an open curved face takes the face's, as LAMMPS does for spheres)
bool wall_edge_step(const PlacedBody &p, const Vec3 &point, double wall_radius, double *cache,
                    const WallStepSettings &settings, WallStep &out);
// the same for a curved face given by an oracle (surface_contact()), warm started from the
// contact point of the last step (in the body frame); an ascent that did not converge is no
// warm start for the next step
template <class Surface>
bool wall_surface_step(const PlacedBody &p, const Surface &surface, double *cache,
                       const WallStepSettings &settings, WallStep &out);

namespace detail {
  bool wall_step_geometry(const PlacedBody &p, double *cache, const WallStepSettings &set,
                          WallStep &out);
}

/* ---------------------------------------------------------------------- */

inline void contact_radii(double ksum, double delta, double cap, double &curvature_radius,
                          double &contact_radius)
{
  curvature_radius = contact_radius = cap;
  if (!(ksum > 0.0) || !std::isfinite(ksum)) return;
  curvature_radius = std::min(1.0 / ksum, cap);
  contact_radius = capped_contact_radius(ksum, delta, cap);
}

[[gnu::hot]] inline bool pair_contact_step(const PlacedBody &pi, const PlacedBody &pj,
                                           double *cache, const PairSettings &set, PairContact &out)
{
  using C = PairCache;
  const Body &bi = pi.body, &bj = pj.body;

  out.solved = out.plane_rejected = out.plane_kept = out.touching = out.geometry = false;
  out.converged = true;
  out.iterations = 0;
  out.was_touching = cache[C::TOUCH] != 0.0;
  const bool touched = out.was_touching;
  // a pair of a model acting beyond contact that was in contact: solved in full
  const bool in_reach = set.beyond_contact && touched;

  // a separating plane found at an earlier step of this epoch, if any (read after the boxes)
  const bool has_plane = set.planes && cache[C::EPOCH] == set.epoch && !in_reach;
  if (!has_plane && set.update)
    cache[C::EPOCH] = 0.0;    // none, or of another epoch (restart file, earlier run)

  // oriented bounding boxes, trying the last separating axis first; not for a pair in contact
  // at the last step: its boxes intersect all but surely. Boxes that intersected at their
  // last test most likely still do: that test (15 axes, all failing) waits until the plane
  // through the warm start has not separated the pair
  int axis = -1;
  bool defer_box = false;
  if (set.bounding_box && !touched) {
    if (cache[C::AXIS] == C::BOXES_INTERSECT) {
      defer_box = true;
    } else {
      axis = static_cast<int>(cache[C::AXIS]) - 1;
      const bool separated = obb_separated(bi, bj, axis);
      if (set.update) cache[C::AXIS] = separated ? axis + 1 : C::BOXES_INTERSECT;
      if (separated) {
        cache[C::TOUCH] = 0.0;
        return false;
      }
    }
  }

  // the kept plane's support bounds are stored for the orientations at the epoch's start and
  // grow by R c (bound radius R, chord c of the rotation since that start)
  const double drift_i = bi.shape->bound_radius * pi.chord;
  const double drift_j = bj.shape->bound_radius * pj.chord;
  KeptPlane kept;
  if (has_plane) {
    kept.normal = Vec3(cache[C::PLANE], cache[C::PLANE + 1], cache[C::PLANE + 2]);
    kept.support_i = cache[C::SUPPORT] + drift_i;
    kept.support_j = cache[C::SUPPORT + 1] + drift_j;
  }

  // midway point, warm started from the last step (stored relative to the centre midpoint)
  const Vec3 midpoint = 0.5 * (bi.center + bj.center);
  ContactGuess guess;
  guess.valid = cache[C::NU] > 0.0;
  guess.point = midpoint + Vec3(cache[C::POINT], cache[C::POINT + 1], cache[C::POINT + 2]);
  guess.nu = cache[C::NU];
  guess.touching = touched;

  // a pair separated at the last solve is first tested against the plane through the warm
  // start (exact support functions: never rejects a touching pair). With a kept plane that
  // test is most often proven here, as solve_contact() would prove it (the same result);
  // without a proof the solver gets body i's values from it
  GuessValues at_guess;
  if (has_plane && !touched && kept_plane_test(bi, bj, set.form, guess, kept, at_guess)) {
    out.solved = out.plane_rejected = out.plane_kept = true;
    if (set.update) {
      const Vec3 rel = guess.point - midpoint;
      for (int k = 0; k < 3; k++) cache[C::POINT + k] = rel[k];
      cache[C::NU] = guess.nu;
    }
    cache[C::TOUCH] = 0.0;
    return false;
  }
  SolverSettings solver;
  solver.plane_rejection = !in_reach;
  if (defer_box) solver.box_axis = &axis;
  if (at_guess.valid) solver.guess_values = &at_guess;
  const ContactSolution sol = solve_contact(bi, bj, set.form, guess, solver);

  // the deferred box test separated the pair: as if made first (the cached point kept)
  if (sol.box_separated) {
    if (set.update) cache[C::AXIS] = axis + 1;
    cache[C::TOUCH] = 0.0;
    return false;
  }
  out.solved = true;
  out.iterations = sol.iterations;
  out.plane_rejected = sol.plane_rejected;
  out.plane_kept = sol.plane_kept;
  out.converged = (sol.status != ContactStatus::NOT_CONVERGED);

  // a plane test that separated the pair with its support functions: its plane is kept for
  // the next steps, the bounds as for the orientations at the epoch's start
  if (sol.plane_rejected && !sol.plane_kept && set.update) {
    for (int k = 0; k < 3; k++) cache[C::PLANE + k] = sol.normal[k];
    cache[C::SUPPORT] = sol.plane_support_i + drift_i;
    cache[C::SUPPORT + 1] = sol.plane_support_j + drift_j;
    cache[C::EPOCH] = set.epoch;
  }

  // a failed solve is no good start for the next step
  if (set.update) {
    const Vec3 rel = sol.point - midpoint;
    for (int k = 0; k < 3; k++) cache[C::POINT + k] = out.converged ? rel[k] : 0.0;
    cache[C::NU] = out.converged ? sol.nu : 0.0;
  }

  out.touching = sol.touching;
  if (!sol.touching && !(in_reach && out.converged)) {
    cache[C::TOUCH] = 0.0;
    return false;
  }

  // overlap (or, separated, the gap) along the normal; the caller's model decides whether a
  // separated pair in reach is still in contact, and sets TOUCH again then
  const Overlap overlap = compute_overlap(bi, bj, sol);
  out.geometry = true;
  out.normal = sol.normal;
  out.point = sol.point;
  out.delta = sol.touching ? overlap.delta : std::min(overlap.delta, 0.0);
  cache[C::TOUCH] = sol.touching ? 1.0 : 0.0;

  const double rmin = std::min(pi.radius, pj.radius);
  out.curvature_radius = out.contact_radius = rmin;
  if (set.curvature_needed)
    contact_radii(detail::curvature_sum(bi, bj, overlap, set.curvature), out.delta, rmin,
                  out.curvature_radius, out.contact_radius);
  return true;
}

/* ----------------------------------------------------------------------
   walls
------------------------------------------------------------------------- */

// the part of a wall step after the contact point: contact or (beyond contact) gap, TOUCH,
// curvature radius and contact radius (the pair's rule, contact_radii())
inline bool detail::wall_step_geometry(const PlacedBody &p, double *cache,
                                       const WallStepSettings &set, WallStep &out)
{
  const WallContact &c = out.contact;
  out.touching = c.touching;
  out.geometry = false;
  const bool in_reach = set.beyond_contact && out.was_touching;
  if (!c.touching && !(in_reach && out.converged)) {
    cache[WallCache::TOUCH] = 0.0;
    return false;
  }
  out.geometry = true;
  out.delta = c.touching ? c.overlap : std::min(c.overlap, 0.0);
  cache[WallCache::TOUCH] = c.touching ? 1.0 : 0.0;
  out.curvature_radius = out.contact_radius = p.radius;
  if (set.curvature_needed)
    contact_radii(
        wall_curvature_sum(surface_inverse_radius(p.body, c.point, set.curvature), c.wall_radius),
        out.delta, p.radius, out.curvature_radius, out.contact_radius);
  return true;
}

inline bool wall_plane_step(const PlacedBody &p, const Vec3 &point, const Vec3 &normal,
                            double *cache, const WallStepSettings &set, WallStep &out)
{
  out.solved = out.off_face = false;
  out.converged = true;
  out.iterations = 0;
  out.was_touching = cache[WallCache::TOUCH] != 0.0;
  out.contact = plane_contact(p.body, point, normal);
  return detail::wall_step_geometry(p, cache, set, out);
}

inline bool wall_contact_step(const PlacedBody &p, const WallContact &contact, double *cache,
                              const WallStepSettings &set, WallStep &out)
{
  out.solved = out.off_face = false;
  out.converged = contact.status != WallStatus::NOT_CONVERGED;
  out.iterations = 0;
  out.was_touching = cache[WallCache::TOUCH] != 0.0;
  out.contact = contact;
  return detail::wall_step_geometry(p, cache, set, out);
}

inline bool wall_edge_step(const PlacedBody &p, const Vec3 &point, double wall_radius,
                           double *cache, const WallStepSettings &set, WallStep &out)
{
  WallContact contact = edge_contact(p.body, point);
  contact.wall_radius = wall_radius;
  return wall_contact_step(p, contact, cache, set, out);
}

template <class Surface>
inline bool wall_surface_step(const PlacedBody &p, const Surface &surface, double *cache,
                              const WallStepSettings &set, WallStep &out)
{
  using C = WallCache;
  out.was_touching = cache[C::TOUCH] != 0.0;
  WallGuess guess;
  guess.point = Vec3(cache[C::POINT], cache[C::POINT + 1], cache[C::POINT + 2]);
  guess.valid = guess.point != Vec3::Zero();
  out.contact = surface_contact(p.body, surface, guess, set.surface);
  out.solved = true;
  out.iterations = out.contact.iterations;
  out.off_face = out.contact.status == WallStatus::OFF_FACE;
  // no start of the particle whose nearest point is on the face (NO_SURFACE: next to the rim
  // of an open face, all of it beyond): no contact with the face, a result, not a failure
  const bool none = out.contact.status == WallStatus::NO_SURFACE;
  out.converged = out.contact.status == WallStatus::CONVERGED || out.off_face || none;
  if (set.update)
    for (int k = 0; k < 3; k++)
      cache[C::POINT + k] = (out.converged && !none) ? out.contact.body_point[k] : 0.0;
  if (none) {
    cache[C::TOUCH] = 0.0;
    out.touching = out.geometry = false;
    return false;
  }
  return detail::wall_step_geometry(p, cache, set, out);
}

// the second contact of a concave face (second_surface_contact()) with its own cache: warm
// from its last point while it stays in contact and apart from the first contact (a quarter of
// the particle's average radius), else searched anew from the seeds, unless what the last
// search left still holds, the distance `approach` that any point of the particle can have
// moved since subtracted at every step (a negative approach: unknown, search at every step):
// the clearance of second_contact_bounds(), or where they apply their margin with a converged
// first contact deeper than -(depth - approach) (a search's own evidence skips nothing: a
// second contact near an open rim touched while it still claimed a clearance, helper-21). Out
// of contact the cache holds these in CLEARANCE, MARGIN and DEPTH. With nalso further points
// `also` (the face's contacts found after the first, in touch: a particle that spans the face
// can touch it in more places), the face's next contact, apart from all of them, warm or
// searched at every step (nothing is skipped; the cache holds no bounds)
constexpr double BOUNDS_BACKOFF = 8.0;
constexpr int MAX_FACE_CONTACTS = 4;    // contacts of a particle with one concave face at most
template <class Surface>
inline bool wall_second_step(const PlacedBody &p, const Surface &surface, const WallStep &first,
                             double *cache, const WallStepSettings &set, double approach,
                             WallStep &out, const Vec3 *also = nullptr, int nalso = 0)
{
  using C = WallCache;
  out.was_touching = cache[C::TOUCH] != 0.0;
  nalso = std::max(0, std::min(nalso, MAX_FACE_CONTACTS - 2));
  if (nalso > 0) approach = -1.0;
  const bool clear = cache[C::CLEARANCE] > approach;
  const bool single = cache[C::MARGIN] > approach && cache[C::DEPTH] > approach &&
      first.contact.status == WallStatus::CONVERGED &&
      first.contact.overlap > approach - cache[C::DEPTH] && bounds_apply(p.body, surface);
  if (!out.was_touching && approach >= 0.0 && (clear || single)) {
    if (set.update)
      for (int k : {C::CLEARANCE, C::MARGIN, C::DEPTH})
        cache[k] = std::max(cache[k] - approach, 0.0);
    out.solved = out.off_face = out.touching = out.geometry = false;
    out.converged = true;
    out.iterations = 0;
    return false;
  }
  const double apart = 0.25 * p.body.shape->avg_radius;
  const Vec3 &at = first.contact.point;
  Vec3 taken[MAX_FACE_CONTACTS - 1] = {at};
  for (int k = 0; k < nalso; ++k) taken[k + 1] = also[k];
  const double countdown = out.was_touching ? 0.0 : std::min(cache[C::DEPTH], 0.0);
  bool kept = false;
  int iterations = 0;
  WallGuess guess;
  guess.point = Vec3(cache[C::POINT], cache[C::POINT + 1], cache[C::POINT + 2]);
  guess.valid = out.was_touching && guess.point != Vec3::Zero();
  if (guess.valid) {
    out.contact = surface_contact(p.body, surface, guess, set.surface);
    iterations = out.contact.iterations;
    kept = out.contact.status != WallStatus::NO_SURFACE &&
        !detail::near_taken(out.contact.point, taken, 1 + nalso, apart);
  }
  if (!kept) {
    out.contact = second_surface_contact(p.body, surface, taken, 1 + nalso, apart, set.surface);
    out.contact.iterations += iterations;
  }
  out.solved = guess.valid || out.contact.status != WallStatus::NO_SURFACE;    // an ascent made
  out.iterations = out.contact.iterations;
  out.off_face = out.contact.status == WallStatus::OFF_FACE;
  out.converged = out.contact.status == WallStatus::CONVERGED || out.off_face ||
      out.contact.status == WallStatus::NO_SURFACE;
  if (set.update) {
    const bool keep = out.converged && out.contact.touching;
    for (int k = 0; k < 3; k++) cache[C::POINT + k] = keep ? out.contact.body_point[k] : 0.0;
    // a contact separated but in reach of a model acting beyond contact may stay in contact
    // (the caller's model sets TOUCH): its cache then holds no point, and nothing else
    const bool may_stay = set.beyond_contact && out.was_touching;
    if (!keep && !may_stay) {
      cache[C::CLEARANCE] = 0.0;    // nothing proven: the next step searches
      // where the search has just found no second contact in touch; where they prove
      // nothing, not again for the next BOUNDS_BACKOFF searches (a negative DEPTH counts them)
      if (nalso > 0) {
        cache[C::MARGIN] = cache[C::DEPTH] = 0.0;
      } else if (countdown < 0.0) {
        cache[C::DEPTH] = countdown + 1.0;
      } else if (!kept && !out.contact.touching && first.contact.status == WallStatus::CONVERGED) {
        const SecondBounds bounds =
            second_contact_bounds(p.body, surface, first.contact.point, approach);
        cache[C::CLEARANCE] = bounds.clearance;
        cache[C::MARGIN] = bounds.margin;
        cache[C::DEPTH] = bounds.depth;
        if (bounds.margin == 0.0 && bounds.clearance == 0.0 && bounds_apply(p.body, surface))
          cache[C::DEPTH] = -BOUNDS_BACKOFF;
      }
    }
  }
  const bool geometry = detail::wall_step_geometry(p, cache, set, out);
  // out of contact after a step that left the cache's point (the setup of a run, after the
  // particle was turned or moved between runs): the point must not be read as a clearance
  if (!set.update && out.was_touching && cache[C::TOUCH] == 0.0)
    for (int k = 0; k < 3; k++) cache[C::POINT + k] = 0.0;
  return geometry;
}

}    // namespace SuperEllipsoid

#endif
