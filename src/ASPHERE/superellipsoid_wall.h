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
   Contact geometry of a superellipsoid and a wall (a body of infinite mass and
   radius): plane walls in closed form, curved wall surfaces through a
   nearest-point oracle (LAMMPS regions; spheres and cylinders in closed form),
   the inside of a cylinder in one dimension. Header only, no LAMMPS classes.

   Conventions, written once: the wall normal m is a unit vector pointing from the
   wall into the side where the particles live (LAMMPS' dx / r). The contact point
   is the particle's deepest point X beyond the wall (for a sphere X_c - r m, whose
   branch vector is the lever arm -r m of fix wall/gran); the overlap delta is its
   depth, positive when penetrating, so that the wall point is X + delta m. At the
   deepest point the particle's outward normal is -m: X is the support point along
   -m. Wall radii follow LAMMPS' Region::Contact::radius: signed mean radius of
   curvature 2/(k1 + k2), 0 flat, > 0 convex (particle outside an obstacle),
   < 0 concave (particle inside a sphere, cylinder or cone).
------------------------------------------------------------------------- */

#ifndef LMP_SUPERELLIPSOID_WALL_H
#define LMP_SUPERELLIPSOID_WALL_H

#include "superellipsoid_contact.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace SuperEllipsoid {

// support_point(const Shape &, ...) of superellipsoid_shape.h for a placed body, d and the
// result in the space frame
Vec3 support_point(const Body &b, const Vec3 &d, double *h = nullptr);

enum class WallStatus {
  CONVERGED,        // the deepest point, to WallSettings::angle_tol (floor_tol)
  NOT_CONVERGED,    // iteration limit or no ascent: the deepest point found
  OFF_FACE,         // the ascent left the face's range (oracle: not found) and stopped there
  NO_SURFACE        // the oracle found no surface point for the start: no result
};

struct WallContact {
  WallStatus status;
  bool touching;         // overlap > 0
  int iterations;        // Newton steps of surface_contact(), all starts (0 for planes)
  double overlap;        // depth of the deepest point beyond the wall (negative: the gap)
  Vec3 point;            // the contact point, the deepest point of the particle (space frame)
  Vec3 branch;           // point - centre (space frame): the lever arm of the wall force
  Vec3 body_point;       // the same in the body frame: the next step's WallGuess (3 doubles)
  Vec3 normal;           // m, unit, from the wall into the particle's side
  Vec3 wall_point;       // nearest wall point of the contact point, point + overlap normal
  double wall_radius;    // the wall's signed mean radius there (0 flat, LAMMPS' convention)
};

// plane through point with unit normal (into the particles' side), exact: the support
// point along -normal, overlap h(-normal) - normal.(X_c - point)
WallContact plane_contact(const Body &b, const Vec3 &point, const Vec3 &normal);
// a point of the wall (on an edge) seen from the particle's centre X_c: the surface point X on
// the ray from X_c through it, overlap |X - X_c| - |point - X_c|, normal from the point
// towards X_c (for a sphere the contact of a sphere with an edge); no contact for a point at
// the centre
WallContact edge_contact(const Body &b, const Vec3 &point);
// a circle of the wall (the rim of an open face: centre o, unit axis, radius rho > 0) and the
// particle: the circle's point Q deepest inside the particle, the maximum over the circle of
// the signed distance d(Q) of Q from the particle's surface (> 0 inside), the surface point X
// nearest to Q as the contact point, overlap d(Q), normal -n (n the particle's outward normal
// at X: from the wall into the particle), wall point Q. At a maximum over the circle Q moves
// along it only, to first order, so that the overlap is a function of the particle's pose whose
// gradient is the normal force: the contact stores and returns energy as a plane does (the
// rim point nearest the centre along the ray, edge_contact(), does not for other shapes than
// spheres; for a sphere both are the contact of a sphere with the circle). The arc of the
// circle in the bounding sphere is sampled at CIRCLE_SAMPLES points, the deepest refined
// (several cuts of the circle through the particle: the deepest; with away, the deepest
// maximum of the circle's points farther than apart from each of the naway points away: a
// further cut). Not touching where no point of the circle lies inside the particle
WallContact circle_contact(const Body &b, const Vec3 &o, const Vec3 &axis, double rho,
                           const Vec3 *away = nullptr, double apart = 0.0, int naway = 1);
// the same for a straight edge of the wall, the segment from a to e (a block's edge seen from
// outside, the rim of its open face): the segment's point deepest inside the particle
WallContact segment_contact(const Body &b, const Vec3 &a, const Vec3 &e, const Vec3 *away = nullptr,
                            double apart = 0.0, int naway = 1);

/* ----------------------------------------------------------------------
   Curved walls. The oracle is a callable  SurfacePoint surface(const Vec3 &X)  that for a
   query X on EITHER side of one face of the wall (space frame) returns the nearest point S of
   that face, its unit normal m at S pointing into the particles' side (beyond the wall, where
   X = S - depth m, from X towards S), and the face's signed mean radius at S; found = false
   when the nearest point lies off the face (beyond its edges). A function of X alone, smooth
   across the surface. radius = 0 declares the face flat: the ascent then takes exact support
   steps and differences nothing; otherwise the radius is only reported.
   LAMMPS adapter, per contact that Region::surface() reports for the particle's centre X_c
   (moving and rotating regions as Region::surface() handles them; del = (delx, dely, delz),
   S_c = X_c - del, m_c = del / r):
   - radius 0 (the faces of blocks, prisms, planes, the caps of cylinders and cones, and the
     edges and corners of an exterior region): plane_contact() with the plane through S_c
     normal to m_c: exact on a face, on an edge or a corner LAMMPS' rule for spheres (the
     plane normal to the direction from the nearest point to the centre).
   - sphere regions and the sides of cylinder regions: surface_contact() with SphereFace or
     CylinderFace (below), the regions' nearest points in closed form;
   - other curved faces: surface_contact() with an oracle calling, for X on the particles' side,
     surface_interior (interior region; the contact of the same iwall) or surface_exterior
     (exterior region): S = X - del, m = del / r; for X beyond the wall the other of the two
     (for an exterior region the nearest face): S = X - del, m = -del / r; radius that of the
     centre's contact (only reported), found = true. r = 0 (X on the surface) leaves m
     undefined: query X moved by a round-off distance along m_c.
------------------------------------------------------------------------- */

struct SurfacePoint {
  bool found;
  Vec3 point;       // nearest surface point
  Vec3 normal;      // unit, into the particles' side
  double radius;    // signed mean radius (LAMMPS' Contact::radius), 0 flat
};

// Oracles in closed form for the curved faces of LAMMPS' sphere and cylinder regions, the
// nearest points their surface queries give (Region::surface(), as the adapter asks them):
// radial projections, without the region's calls.
// The sphere of centre c and radius R: S = c + R u, u = (X - c) / |X - c|, m = -u with the
// particles inside (concave, radius -R), +u outside (radius R); none for X = c.
struct SphereFace {
  Vec3 centre;
  double R;
  bool inside;    // the particles' side
  SurfacePoint operator()(const Vec3 &X) const
  {
    SurfacePoint out = {false, X, Vec3::Zero(), inside ? -R : R};
    const Vec3 d = X - centre;
    const double r = d.norm();
    if (!(r > 0.0)) return out;
    const Vec3 u = d / r;
    out.point = centre + R * u;
    out.normal = inside ? Vec3(-u) : u;
    out.found = true;
    return out;
  }
};

// The side of a cylinder of radius R about the axis through `axis_point` along the unit
// `axis`, with the ends lo <= s <= hi of the axial coordinate s = axis.(X - origin) (radius
// -2R with the particles inside, 2R outside). X with s in [lo, hi]: S = the projection
// normal to the axis, m = -u inside, +u outside (u the direction from the axis to X). Beyond
// an end: none where that end is open or where X lies within the radius (the end's cap, a flat
// face, answers there); outside the radius the rim point S (s clamped to the end), m = the
// unit (S - X) inside (X beyond the wall), (X - S) outside (X on the particles' side)
struct CylinderFace {
  Vec3 axis_point, axis, origin;
  double lo, hi, R;
  bool inside;              // the particles' side
  bool open_lo, open_hi;    // the ends' caps are open faces
  SurfacePoint operator()(const Vec3 &X) const
  {
    SurfacePoint out = {false, X, Vec3::Zero(), inside ? -2.0 * R : 2.0 * R};
    const double s = axis.dot(X - origin);
    const Vec3 d = X - axis_point;
    const Vec3 perp = d - axis.dot(d) * axis;
    const double r = perp.norm();
    if (!(r > 0.0)) return out;
    const Vec3 u = perp / r;
    if (s >= lo && s <= hi) {
      out.point = X + (R - r) * u;
      out.normal = inside ? Vec3(-u) : u;
    } else {
      if ((s < lo) ? open_lo : open_hi) return out;
      if (!(r > R)) return out;
      out.point = X + (R - r) * u + (((s < lo) ? lo : hi) - s) * axis;
      const Vec3 away = X - out.point;
      const double dist = away.norm();
      if (!(dist > 0.0)) return out;
      out.normal = (inside ? -1.0 / dist : 1.0 / dist) * away;
    }
    out.found = true;
    return out;
  }
};

// The side of a cone region with the particles inside, near a particle whose every point is
// nearest to the side itself or lies beyond an open rim (detail::ray_applies()): about the
// axis through axis_point along the unit axis, radius R at axis_point and R + s tan(alpha) at
// the axial coordinate s = axis.(X - axis_point), from s = lo to s = hi (alpha > 0: widening
// along axis). X off the axis with its generator coordinate (the distance along the side from the
// rim at lo, in the meridian plane of X) in [0, length]: the outward normal n = cos(alpha) u -
// sin(alpha) axis (u the direction from the axis to X), S = X - depth n with depth = n.(X -
// axis_point) - R cos(alpha), m = -n; none elsewhere. radius: the centre's contact's (LAMMPS'
// -2 R(S_c)), reported only, as for the faces the region answers. open_lo, open_hi: the rims
// at lo and hi are those of open faces (beyond them the side has no points either way; only
// where a rim is open may a particle reach past it and still be solved in closed form)
struct ConeFace {
  Vec3 axis_point, axis;
  double R, cos_a, sin_a;
  double lo, hi;
  double radius;
  bool open_lo = false, open_hi = false;
  // the cone's radius at the axial coordinate s
  double radius_at(double s) const { return R + s * sin_a / cos_a; }
  // of a point at radius r from the axis and axial coordinate s: (r - R_lo) sin + (s - lo) cos
  double generator(double r, double s) const
  {
    return (r - radius_at(lo)) * sin_a + (s - lo) * cos_a;
  }
  double length() const { return (hi - lo) / cos_a; }
  SurfacePoint operator()(const Vec3 &X) const
  {
    SurfacePoint out = {false, X, Vec3::Zero(), radius};
    const Vec3 d = X - axis_point;
    const double s = axis.dot(d);
    const Vec3 perp = d - s * axis;
    const double r = perp.norm();
    if (!(r > 0.0)) return out;
    const double t = generator(r, s);
    if (!(t >= 0.0 && t <= length())) return out;
    const Vec3 n = (cos_a / r) * perp - sin_a * axis;
    out.point = X - (n.dot(d) - R * cos_a) * n;
    out.normal = -n;
    out.found = true;
    return out;
  }
};

// warm start: WallContact::body_point of the last step (any point but the centre: it is
// projected onto the surface along its ray). History: 3 doubles; all zero (a fresh LAMMPS
// history) can stand for no guess, as the centre is never a surface point.
struct WallGuess {
  bool valid;
  Vec3 point;    // body frame
};

struct WallSettings {
  double angle_tol = 1e-10;    // converged when |m + n_particle| <= angle_tol (radians) ...
  double floor_tol = 1e-8;     // ... or below this, when a step does not halve it (round-off)
  int max_iterations = 40;
  double max_step = 0.5;    // step clamp, fraction of the average radius
  double fd_step = 1e-6;    // finite-difference step of the wall's normal field, same unit
  // a start without guess also tries the support points along the 6 body axes (the tips) and
  // the 8 diagonals (the corners of a blocky particle), 14 more oracle calls, and ascends from
  // the `starts` deepest of these 15 points (at most 4): an elongated or blocky particle on a
  // concave wall of comparable radius can have several local deepest points
  bool seeds = true;
  int starts = 3;
};

// The deepest point of the particle beyond a wall surface given by the oracle (see above):
// max of the depth phi(X) = m.(S - X) over the particle's surface, a safeguarded Newton
// ascent (see the comment above detail::wall_step). Never NaN: a failure returns the deepest
// point found and a status.
template <class Surface>
WallContact surface_contact(const Body &b, const Surface &surface, const WallGuess &guess,
                            const WallSettings &settings = WallSettings());

// A concave face (wall radius < 0: inside a cylinder, sphere or cone) can meet a convex
// particle in two places at once (a flat face across a cylinder: both lower edges), each a
// local deepest point; surface_contact() follows one. The other: the deepest end of the
// ascents from the seeds (the starts of a cold surface_contact()) that end farther than apart
// from first (the point of the contact followed, space frame), of the seeds within a quarter
// of the bounding radius of the wall; status NO_SURFACE if none does
template <class Surface>
WallContact second_surface_contact(const Body &b, const Surface &surface, const Vec3 &first,
                                   double apart, const WallSettings &set);
// the same farther than apart from each of the count points taken (the contacts followed: a
// particle that spans a concave face can touch it in more places, a block in a tube at its
// four edges); with more than one taken, from all 15 seeds (the 4 deepest may all lie at the
// contacts taken); set.starts more than 4: as many seeds for the second too
template <class Surface>
WallContact second_surface_contact(const Body &b, const Surface &surface, const Vec3 *taken,
                                   int count, double apart, const WallSettings &set);

// Inside a cylinder (CylinderFace with the particles inside) the deepest point is found in
// one dimension (below, detail::ray_ascend()) when the particle's bounding sphere lies between
// the face's ends, where every surface point is on the face; otherwise (and outside a
// cylinder) by the templates above; inside a cone (ConeFace) the same where its bounding
// sphere lies between the side's rims, or reaches past open ones only (a result beyond them is
// off the face: the templates answer). The same contacts as the templates find, to the
// tolerances.
WallContact surface_contact(const Body &b, const CylinderFace &face, const WallGuess &guess,
                            const WallSettings &settings = WallSettings());
WallContact second_surface_contact(const Body &b, const CylinderFace &face, const Vec3 &first,
                                   double apart, const WallSettings &set);
WallContact second_surface_contact(const Body &b, const CylinderFace &face, const Vec3 *taken,
                                   int count, double apart, const WallSettings &set);
WallContact surface_contact(const Body &b, const ConeFace &face, const WallGuess &guess,
                            const WallSettings &settings = WallSettings());
WallContact second_surface_contact(const Body &b, const ConeFace &face, const Vec3 &first,
                                   double apart, const WallSettings &set);
WallContact second_surface_contact(const Body &b, const ConeFace &face, const Vec3 *taken,
                                   int count, double apart, const WallSettings &set);

// What lets the search for a second contact be skipped at later steps, inside a cylinder or a
// cone (the one-dimensional ascent, its particle's bounding sphere between the face's ends:
// bounds_apply()), found from upper bounds of the support function and of the particle's
// radius of curvature over the directions near the first contact (detail::ray_bounds()); all
// zero where they prove nothing, and for the other faces. While every point of the particle
// has moved by less than a distance s since:
// - clearance > s: no point of the particle touches the face;
// - margin > s (margin <= depth), and the face's first contact (converged) deeper than
//   -(depth - s): the ascent's depth D(theta) has a single local maximum where it exceeds
//   -(depth - s) < 0, and is below that elsewhere, so that every converged ascent of
//   second_surface_contact() that ends in contact ends at the first contact (the search finds
//   no second contact).
// motion: how far a point of the particle moves in a step, if known (else negative): the
// margin is then sized for some 64 steps of it rather than for 2% of the average radius.
struct SecondBounds {
  double clearance = 0.0, margin = 0.0, depth = 0.0;
};
template <class Surface>
SecondBounds second_contact_bounds(const Body &, const Surface &, const Vec3 &, double = -1.0)
{
  return SecondBounds();
}
template <class Surface> bool bounds_apply(const Body &, const Surface &)
{
  return false;
}
SecondBounds second_contact_bounds(const Body &b, const CylinderFace &face, const Vec3 &first,
                                   double motion = -1.0);
SecondBounds second_contact_bounds(const Body &b, const ConeFace &face, const Vec3 &first,
                                   double motion = -1.0);
// its clearance alone (where the first contact lies at least the margin's target out of touch:
// not the concavity bound, for a caller that takes no margin)
double second_contact_clearance(const Body &b, const ConeFace &face, const Vec3 &first,
                                double motion = -1.0);
bool bounds_apply(const Body &b, const CylinderFace &face);
bool bounds_apply(const Body &b, const ConeFace &face);

// curvature of the particle's surface at a surface point (space frame), the pair kernel's:
// |K_M| (MEAN) or sqrt(K_G) (GAUSSIAN), the inverse of its radius R_p; 0 on a flat face
double surface_inverse_radius(const Body &b, const Vec3 &point, CurvatureMode mode);
// 1/R_eff = k_p + 1/R_w, with the wall's signed radius R_w (0: flat, no term): in the sphere
// limit k_p = 1/r and R_eff = r R_w / (r + R_w), LAMMPS' Reff (R_eff = r for a flat wall).
// Not positive when the particle is flatter there than a concave wall (R_p >= -R_w, a
// conformal contact): capped_contact_radius() then gives its cap, as for pairs.
double wall_curvature_sum(double k_particle, double wall_radius);

// ---------------------------------------------------------------------------

namespace detail {
  // a particle surface point with the oracle's answer there
  struct WallPoint {
    Vec3 local, x;        // body frame, space frame
    Vec3 local_normal;    // the particle's outward unit normal, body frame
    Vec3 normal;          // the same, space frame
    Mat3 hess;            // of f, body frame, and
    double gnorm;         // |grad f|: valid if curved
    bool curved;
    SurfacePoint wall;    // the oracle at x
    double depth;         // m.(S - x), > 0 beyond the wall
    double residual;      // |m + normal|: 0 at a stationary point of the depth
  };
  bool point_on_ray(const Shape &s, const Vec3 &y, WallPoint &p);
  bool nearest_surface_point(const Shape &s, const Vec3 &y, WallPoint &p);
  static constexpr int CIRCLE_SAMPLES = 16;
  template <class Curve>
  WallContact curve_contact(const Body &b, const Curve &curve, double start, double end,
                            double middle, bool whole, bool bounded, double speed, const Vec3 *away,
                            double apart, int naway);
  void point_along(const Shape &s, const Vec3 &d, WallPoint &p);
  void curvature(const Shape &s, WallPoint &p);
  template <class Surface> bool ask(const Body &b, const Surface &surface, WallPoint &p);
  double min_eigenvalue(const Eigen::Matrix2d &A);
  double max_abs_eigenvalue(const Eigen::Matrix2d &A);
  template <class Surface>
  void wall_jacobian(const Surface &surface, const WallPoint &p, double h, Mat3 &D);
  void wall_step(const Body &b, const WallPoint &p, const Mat3 *D, double L,
                 const WallSettings &set, Vec3 &dx, Vec3 &du, bool &point_space);
  template <class Surface>
  WallStatus ascend(const Body &b, const Surface &surface, const WallSettings &set, WallPoint &cur,
                    int &iterations, const Vec3 *taken = nullptr, int ntaken = 0,
                    bool *abandoned = nullptr);
  // an upper bound of the depth that the oracle gives the particle's point at local (body
  // frame), for cold_starts() to skip the query of a seed that cannot be among the deepest; an
  // oracle that knows one provides an overload (found by argument-dependent lookup), none known
  // in general
  template <class Surface> double depth_bound(const Surface &, const Body &, const Vec3 &)
  {
    return std::numeric_limits<double>::infinity();
  }
  // a step of a search for a further contact that lands within this fraction of the particle's
  // average radius of a maximum taken (within an arc of it at the wall: ray_ascend()) ends there
  static constexpr double ABANDON_ARC = 1e-3;
  static constexpr int MAX_STARTS = 4;
  // all seeds (the centre's support point, 6 tips, 8 corners): the starts of the search for a
  // third or fourth contact, whose seeds may all lie at the contacts taken
  static constexpr int MAX_SEEDS = 15;
  template <class Surface>
  int cold_starts(const Body &b, const Surface &surface, const WallSettings &set, WallPoint *start,
                  int capacity = MAX_STARTS);
  WallContact wall_result(const Body &b, const WallPoint &p, WallStatus status, int iterations);
  WallContact no_contact(const Body &b, int iterations);
}    // namespace detail

inline Vec3 support_point(const Body &b, const Vec3 &d, double *h)
{
  return b.center + b.rot * support_point(*b.shape, b.rot.transpose() * d, h);
}

/* ---------------------------------------------------------------------- */

inline WallContact detail::wall_result(const Body &b, const WallPoint &p, WallStatus status,
                                       int iterations)
{
  WallContact c;
  c.status = status;
  c.iterations = iterations;
  c.overlap = p.depth;
  c.touching = p.depth > 0.0;
  c.point = p.x;
  c.body_point = p.local;
  c.branch = b.rot * p.local;
  c.normal = p.wall.normal;
  c.wall_point = p.wall.point;
  c.wall_radius = p.wall.radius;
  return c;
}

inline WallContact plane_contact(const Body &b, const Vec3 &point, const Vec3 &normal)
{
  WallContact c;
  double h;
  c.body_point = support_point(*b.shape, -(b.rot.transpose() * normal), &h);
  c.branch = b.rot * c.body_point;
  c.point = b.center + c.branch;
  c.overlap = h - normal.dot(b.center - point);
  c.touching = c.overlap > 0.0;
  c.normal = normal;
  c.wall_point = c.point + c.overlap * normal;
  c.wall_radius = 0.0;
  c.status = WallStatus::CONVERGED;
  c.iterations = 0;
  return c;
}

inline WallContact edge_contact(const Body &b, const Vec3 &point)
{
  WallContact c;
  const Vec3 d = point - b.center;
  const double dist = d.norm();
  detail::WallPoint p;
  c.status = WallStatus::CONVERGED;
  c.iterations = 0;
  c.wall_radius = 0.0;
  if (!(dist > 0.0) || !detail::point_on_ray(*b.shape, b.rot.transpose() * d, p)) {
    c.touching = false;
    c.overlap = -b.shape->bound_radius;
    c.point = c.wall_point = b.center;
    c.branch = c.body_point = c.normal = Vec3::Zero();
    return c;
  }
  c.body_point = p.local;
  c.branch = b.rot * c.body_point;
  c.point = b.center + c.branch;
  c.normal = -d / dist;
  c.overlap = c.branch.norm() - dist;
  c.touching = c.overlap > 0.0;
  c.wall_point = point;
  return c;
}

// the surface point nearest to y (body frame, not the centre) by the foot-point iteration:
// from the surface point on the ray through y, a step along the tangent plane by the part t
// of y - X in it, back to the surface along the ray, halved until |y - X| or |t| decreases; at
// its fixed point y - X is normal to the surface. |y - X|^2 falls by about |t|^2 per step,
// which round-off hides below |t| ~ 1e-8 |y - X|: there the residual decides (an error of
// |t|^2 / |y - X| in the distance). False where it does not settle
inline bool detail::nearest_surface_point(const Shape &s, const Vec3 &y, WallPoint &p)
{
  if (!point_on_ray(s, y, p)) return false;
  const double tol = 1e-13 * s.avg_radius;
  const auto residual = [&y](const WallPoint &w) {
    const Vec3 v = y - w.local;
    return Vec3(v - v.dot(w.local_normal) * w.local_normal);
  };
  double dist2 = (y - p.local).squaredNorm();
  for (int it = 0; it < 100; it++) {
    const Vec3 t = residual(p);
    const double tn = t.norm();
    if (!(tn > tol)) return true;
    WallPoint q;
    bool moved = false;
    double step = 1.0;
    for (int ls = 0; ls < 30 && !moved; ls++, step *= 0.5)
      if (point_on_ray(s, p.local + step * t, q)) {
        const double d2 = (y - q.local).squaredNorm();
        moved = d2 < dist2 || residual(q).norm() < 0.5 * tn;
        if (moved) dist2 = d2;
      }
    if (!moved) return tn <= 1e-8 * (std::sqrt(dist2) + s.avg_radius);
    p = q;
  }
  return false;
}

namespace detail {
  // x within apart of one of the count points taken
  inline bool near_taken(const Vec3 &x, const Vec3 *taken, int count, double apart)
  {
    for (int k = 0; k < count; ++k)
      if ((x - taken[k]).norm() <= apart) return true;
    return false;
  }
}    // namespace detail

// the deepest point of a curve of the wall inside the particle (circle_contact()): the curve's
// point(phi) and tangent(phi) = dQ/dphi over [start, end] (its middle sample at `middle`, whole:
// a closed curve, start and end one point; bounded: the curve ends there, else it continues
// beyond them, outside the bounding sphere), |tangent| about speed
template <class Curve>
inline WallContact detail::curve_contact(const Body &b, const Curve &curve, double start,
                                         double end, double middle, bool whole, bool bounded,
                                         double speed, const Vec3 *away, double apart, int naway)
{
  const Shape &s = *b.shape;
  const double rb = s.bound_radius;
  const WallContact none = no_contact(b, 0);
  // g(phi) = d(Q(phi)) and g'(phi) = -n . Q'(phi) (grad d = -n at Q)
  struct At {
    bool ok;
    double phi, g, slope;
    detail::WallPoint p;
    Vec3 q;
  };
  const auto at = [&](double phi) {
    At a;
    a.phi = phi;
    a.q = curve.point(phi);
    const Vec3 y = b.rot.transpose() * (a.q - b.center);
    a.ok = detail::nearest_surface_point(s, y, a.p);
    a.g = (a.p.local - y).dot(a.p.local_normal);
    a.slope = -(b.rot * a.p.local_normal).dot(curve.tangent(phi));
    return a;
  };

  // the deepest sample (with away: of those farther than apart from it that are not below
  // their neighbours, a maximum of its own: not the edge of the excluded arc on the slope of
  // the first cut, which a flat face across the rim would give as a second cut of the same
  // place), then a root of g' between its neighbours (secant steps, bisected where they leave
  // the bracket)
  constexpr int K = detail::CIRCLE_SAMPLES;
  const double h = (end - start) / K;
  const auto allowed = [&](const At &a) {
    return !away || !detail::near_taken(a.q, away, naway, apart);
  };
  // (the whole circle in the bounding sphere, span = pi: its samples 0 and K are one point,
  // the neighbours of each other's neighbours)
  At sample[K + 1];
  for (int k = 0; k <= K; k++) sample[k] = at((2 * k == K) ? middle : start + k * h);
  const auto candidate = [&](int k) {
    const At &a = sample[k];
    if (!a.ok || !allowed(a)) return false;
    if (!away) return true;
    if (!whole && (k == 0 || k == K)) return false;
    // a neighbour whose nearest surface point did not settle lies below it: the foot-point
    // iteration fails far from the particle, not next to it (a flat rod 3 x 0.6 x 0.2 across
    // a tube's mouth: the samples beside the far cut, 0.3 to 0.75 from the rod, failed, and
    // the far cut, 0.02 to 0.04 deep, was found only at some steps; the rod sank over the far
    // rim, energy 25 to 235, lost, helper-30)
    const At &left = sample[(k == 0) ? K - 1 : k - 1], &right = sample[(k == K) ? 1 : k + 1];
    return (!left.ok || a.g >= left.g) && (!right.ok || a.g >= right.g);
  };
  At best = sample[K / 2];
  best.ok = candidate(K / 2);
  for (int k = 0; k <= K; k++)
    if (2 * k != K && candidate(k) && (!best.ok || sample[k].g > best.g)) best = sample[k];
  if (!best.ok || !(best.g > -rb)) return none;
  double lo = best.phi - h, hi = best.phi + h;    // g' > 0 at lo, < 0 at hi, as far as known
  if (bounded) {    // the curve ends at start and end: a maximum there is that end
    lo = std::max(lo, start);
    hi = std::min(hi, end);
  }
  At cur = best, prev = best;
  bool converged = false;
  int iterations = 0;
  const double tol = 1e-12 * s.avg_radius / speed;
  for (; iterations < 60; iterations++) {
    (cur.slope > 0.0 ? lo : hi) = cur.phi;
    // a root, or a bracket this narrow (a maximum where the nearest surface point changes
    // faces, g' jumping across it)
    if (cur.slope == 0.0 || std::fabs(hi - lo) <= tol) {
      converged = true;
      break;
    }
    double to;
    const double curvature = (cur.phi != prev.phi) ? (cur.slope - prev.slope) / (cur.phi - prev.phi)
                                                   : 0.0;
    if (curvature < 0.0)
      to = cur.phi - cur.slope / curvature;
    else
      to = cur.phi + (cur.slope > 0.0 ? 0.01 : -0.01) * h;
    if (!(to > std::min(lo, hi) && to < std::max(lo, hi))) to = 0.5 * (lo + hi);
    if (std::fabs(to - cur.phi) <= tol) {
      converged = true;
      break;
    }
    const At next = at(to);
    if (!next.ok) break;
    prev = cur;
    cur = next;
  }
  // no point inside the particle and no maximum found (one at the arc's end, on the bounding
  // sphere: no contact either): none; a maximum outside the particle gives its gap
  if (!cur.ok || (!(cur.g > 0.0) && !converged) || !allowed(cur)) return none;
  WallContact c;
  c.status = converged ? WallStatus::CONVERGED : WallStatus::NOT_CONVERGED;
  c.iterations = iterations;
  c.wall_radius = 0.0;
  c.body_point = cur.p.local;
  c.branch = b.rot * c.body_point;
  c.point = b.center + c.branch;
  c.normal = -(b.rot * cur.p.local_normal);
  c.overlap = cur.g;
  c.touching = c.overlap > 0.0;
  c.wall_point = cur.q;
  return c;
}

inline WallContact circle_contact(const Body &b, const Vec3 &o, const Vec3 &axis, double rho,
                                  const Vec3 *away, double apart, int naway)
{
  const Shape &s = *b.shape;
  const WallContact none = detail::no_contact(b, 0);
  // the circle Q(phi) = o + rho (cos phi e1 + sin phi e2), phi = 0 nearest the centre; its arc
  // in the bounding sphere |phi| <= span (|Q - X_c|^2 = rho^2 + |d|^2 - 2 rho d1 cos phi)
  const Vec3 d = b.center - o;
  Vec3 e1 = d - d.dot(axis) * axis;
  const double d1 = e1.norm(), rb = s.bound_radius;
  double span = M_PI;
  if (d1 > 1e-12 * rb) {
    e1 /= d1;
    const double c = (rho * rho + d.squaredNorm() - rb * rb) / (2.0 * rho * d1);
    if (c > 1.0) return none;
    if (c > -1.0) span = std::acos(c);
  } else {
    e1 = axis.unitOrthogonal();    // the centre on the axis: every point as near
    if (rho * rho + d.squaredNorm() > rb * rb) return none;
  }
  const Vec3 e2 = axis.cross(e1);

  struct Circle {
    Vec3 o, e1, e2;
    double rho;
    Vec3 point(double phi) const { return o + rho * (std::cos(phi) * e1 + std::sin(phi) * e2); }
    Vec3 tangent(double phi) const { return rho * (std::cos(phi) * e2 - std::sin(phi) * e1); }
  } const circle = {o, e1, e2, rho};
  return detail::curve_contact(b, circle, -span, span, 0.0, span == M_PI, false, rho, away, apart,
                               naway);
}

inline WallContact segment_contact(const Body &b, const Vec3 &a, const Vec3 &e, const Vec3 *away,
                                   double apart, int naway)
{
  // Q(t) = a + t u, t in [0, length], its part in the bounding sphere |Q - X_c| <= r_b
  const Vec3 edge = e - a;
  const double length = edge.norm(), rb = b.shape->bound_radius;
  if (!(length > 0.0)) return edge_contact(b, a);
  const Vec3 u = edge / length, d = b.center - a;
  const double along = d.dot(u), reach2 = rb * rb - (d - along * u).squaredNorm();
  if (!(reach2 > 0.0)) return detail::no_contact(b, 0);
  const double reach = std::sqrt(reach2), lo = std::max(0.0, along - reach),
               hi = std::min(length, along + reach);
  if (!(lo < hi)) return detail::no_contact(b, 0);
  struct Segment {
    Vec3 a, u;
    Vec3 point(double t) const { return a + t * u; }
    Vec3 tangent(double) const { return u; }
  } const segment = {a, u};
  return detail::curve_contact(b, segment, lo, hi, 0.5 * (lo + hi), false, true, 1.0, away, apart,
                               naway);
}

// no contact (second_surface_contact() without a second contact, circle_contact() without
// a point of the circle in the particle): not touching, the centre
inline WallContact detail::no_contact(const Body &b, int iterations)
{
  WallContact none = {};
  none.status = WallStatus::NO_SURFACE;
  none.touching = false;
  none.iterations = iterations;
  none.overlap = -b.shape->bound_radius;
  none.point = none.wall_point = b.center;
  return none;
}

/* ----------------------------------------------------------------------
   surface points: on the ray through y, x = y / gauge(y) (gauge = (f + 1)^(1/n1)), and the
   derivatives there from those at y by homogeneity (f + 1 of degree n1): grad f(x) =
   grad f(y) gauge / h, hess f(x) = hess f(y) gauge^2 / h, h = f(y) + 1: one evaluation
   projects and differentiates. Or the support point along d, whose normal is d / |d|
   (no evaluation; the Hessian when needed, curvature())
------------------------------------------------------------------------- */

inline bool detail::point_on_ray(const Shape &s, const Vec3 &y, WallPoint &p)
{
  Vec3 g;
  const double h = shape_local(s, y, &g, &p.hess) + 1.0;
  if (!(h > detail::CENTRE_H) || !std::isfinite(h)) return false;
  const double gauge = power(h, s.pow_radial);
  const double len = g.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  p.local = y / gauge;
  p.local_normal = g / len;
  p.gnorm = len * gauge / h;
  p.hess *= gauge * gauge / h;
  p.curved = true;
  return true;
}

inline void detail::point_along(const Shape &s, const Vec3 &d, WallPoint &p)
{
  p.local = support_point(s, d);
  p.local_normal = d.normalized();
  p.curved = false;
}

inline void detail::curvature(const Shape &s, WallPoint &p)
{
  if (p.curved) return;
  Vec3 g;
  shape_local(s, p.local, &g, &p.hess);
  p.gnorm = g.norm();
  p.curved = true;
}

// the space-frame point and normal, the oracle there, depth and residual; false if the
// oracle finds no surface point (wall.found) or the values are not finite
template <class Surface>
inline bool detail::ask(const Body &b, const Surface &surface, WallPoint &p)
{
  p.x = b.center + b.rot * p.local;
  p.normal = b.rot * p.local_normal;
  p.wall = surface(p.x);
  if (!p.wall.found) return false;
  p.depth = p.wall.normal.dot(p.wall.point - p.x);
  p.residual = (p.wall.normal + p.normal).norm();
  return std::isfinite(p.depth) && std::isfinite(p.residual);
}

// eigenvalues of a symmetric 2x2 matrix
inline double detail::min_eigenvalue(const Eigen::Matrix2d &A)
{
  const double half_gap = 0.5 * (A(0, 0) - A(1, 1));
  return 0.5 * (A(0, 0) + A(1, 1)) - std::sqrt(half_gap * half_gap + A(0, 1) * A(0, 1));
}

inline double detail::max_abs_eigenvalue(const Eigen::Matrix2d &A)
{
  const double half_gap = 0.5 * (A(0, 0) - A(1, 1));
  return 0.5 * std::fabs(A(0, 0) + A(1, 1)) + std::sqrt(half_gap * half_gap + A(0, 1) * A(0, 1));
}

// D = dm/dX on the particle's tangent plane at p (D n = 0), by forward differences of the
// oracle's normal with step h along t1, t2 (backward where the forward point is off the face)
template <class Surface>
inline void detail::wall_jacobian(const Surface &surface, const WallPoint &p, double h, Mat3 &D)
{
  const Vec3 t1 = p.normal.unitOrthogonal(), t2 = p.normal.cross(t1);
  D.setZero();
  for (const Vec3 &t : {t1, t2}) {
    double step = h;
    SurfacePoint q = surface(p.x + step * t);
    if (!q.found) {
      step = -h;
      q = surface(p.x + step * t);
    }
    if (q.found) D += ((q.normal - p.wall.normal) / step) * t.transpose();
  }
}

/* ----------------------------------------------------------------------
   One step of the ascent of the depth phi over the particle's surface. Stationary where
   r = m + n = 0 (n the particle's outward normal, m the wall's): X is the support point along
   -m. Newton on r in the tangent plane (basis t1, t2 normal to n), in the point X:
     (K + W) dx = -r,  K = t^T hess f t / |grad f| (the particle's shape operator),
                       W = t^T D t, D = dm/dX (the wall's, wall_jacobian()),
   which at a deepest point is positive definite (the second-order condition of the maximum);
   otherwise (a saddle: a flat particle face on a concave wall) J is shifted to the smallest
   eigenvalue |r| / max_step, a bounded ascent step. The step is taken where it is nearly
   linear: where the particle is more curved than the wall in every direction (the smallest
   eigenvalue of K at least the largest |eigenvalue| of W) as a change of the normal,
   X_new = support point along n + K dx (for a flat wall, D = null: along -m, exact in one
   step), else as a move of the point, X_new = the radial projection of X + dx onto the
   surface (point_space): along a flat direction of the particle (a face, the length of an
   edge) its normal barely turns, and a turn the size of round-off moves the support point far.
------------------------------------------------------------------------- */

inline void detail::wall_step(const Body &b, const WallPoint &p, const Mat3 *D, double L,
                              const WallSettings &set, Vec3 &dx, Vec3 &du, bool &point_space)
{
  const Vec3 r = p.wall.normal + p.normal;
  if (!D) {    // flat: the support point along -m
    dx.setZero();
    du = -r;
    point_space = false;
    return;
  }
  const Vec3 t1 = p.normal.unitOrthogonal(), t2 = p.normal.cross(t1);
  const Vec3 l1 = b.rot.transpose() * t1, l2 = b.rot.transpose() * t2;
  const Vec3 Hl1 = p.hess * l1, Hl2 = p.hess * l2;
  const double k12 = 0.5 * (l1.dot(Hl2) + l2.dot(Hl1));
  Eigen::Matrix2d K;
  K << l1.dot(Hl1), k12, k12, l2.dot(Hl2);
  K /= p.gnorm;
  const Vec3 Dt1 = *D * t1, Dt2 = *D * t2;
  const double w12 = 0.5 * (t1.dot(Dt2) + t2.dot(Dt1));
  Eigen::Matrix2d W;
  W << t1.dot(Dt1), w12, w12, t2.dot(Dt2);

  Eigen::Matrix2d J = K + W;
  const Eigen::Vector2d rhs(-t1.dot(r), -t2.dot(r));
  const double lambda_min = min_eigenvalue(J);
  const double floor = rhs.norm() / (set.max_step * L);
  if (!(lambda_min >= floor)) J.diagonal().array() += floor - lambda_min;
  const double det = J(0, 0) * J(1, 1) - J(0, 1) * J(0, 1);
  const Eigen::Vector2d step =
      Eigen::Vector2d(J(1, 1) * rhs[0] - J(0, 1) * rhs[1], J(0, 0) * rhs[1] - J(0, 1) * rhs[0]) /
      det;
  const Eigen::Vector2d turn = K * step;
  dx = step[0] * t1 + step[1] * t2;
  du = turn[0] * t1 + turn[1] * t2;
  point_space = min_eigenvalue(K) < max_abs_eigenvalue(W);
}

/* ----------------------------------------------------------------------
   the ascent from cur (a point found by the oracle) to the deepest point, cur updated: steps
   of wall_step() with a backtracking line search on the depth (the step halved up to 8 times;
   a trial must be found by the oracle and not be shallower than cur beyond round-off). D is
   differenced at the first step on a curved wall and again after a step that was cut or that
   did not reduce the residual tenfold. A step that moves the point by less than a thousandth
   of what it asked is taken again with the other mapping (the normal of a flat direction
   cannot carry a move along it). Converged at angle_tol, or at the round-off floor: below
   floor_tol, a step that does not halve the residual or finds no ascent. An ascent that ends
   its iterations pressing against the face's end (the last PRESSED steps each cut back from
   trials the oracle did not find) has its maximum there, at the face's end: OFF_FACE, as a
   step that finds no ascent beyond it (it creeps towards that end, each step a fraction of
   the rest: a grain at an orifice's rim, the region's own nearest points)
------------------------------------------------------------------------- */

template <class Surface>
inline WallStatus detail::ascend(const Body &b, const Surface &surface, const WallSettings &set,
                                 WallPoint &cur, int &iterations, const Vec3 *taken, int ntaken,
                                 bool *abandoned)
{
  const Shape &s = *b.shape;
  const double L = s.avg_radius;
  constexpr int PRESSED = 5;
  bool flip = false, refresh = true;
  int pressed = 0;         // consecutive steps cut back from trials off the face
  bool retried = false;    // the step from cur found no ascent once
  Mat3 D;
  for (int it = 0; it < set.max_iterations; ++it, ++iterations) {
    if (cur.residual <= set.angle_tol) return WallStatus::CONVERGED;
    const bool flat = cur.wall.radius == 0.0;
    if (!flat) {
      curvature(s, cur);
      if (refresh) wall_jacobian(surface, cur, set.fd_step * L, D);
    }
    Vec3 dx, du;
    bool point_space;
    wall_step(b, cur, flat ? nullptr : &D, L, set, dx, du, point_space);
    if (flip && !flat) point_space = !point_space;
    const double slack = 1e-14 * (cur.x.norm() + cur.wall.point.norm() + L);
    bool accepted = false, off_face = false;
    double alpha = 1.0;
    WallPoint trial;
    for (int ls = 0; ls < 9; ++ls, alpha *= 0.5) {
      if (point_space) {
        if (!point_on_ray(s, cur.local + alpha * (b.rot.transpose() * dx), trial)) continue;
      } else {
        point_along(s, b.rot.transpose() * (cur.normal + alpha * du), trial);
      }
      // taken: the contacts taken (a search for a further contact). A full step that lands
      // within 1e-3 average radii of one, a strict maximum of the depth, ends there: the
      // search drops the ascent as it would at its end (as ray_ascend())
      if (ls == 0 && ntaken > 0 &&
          near_taken(b.center + b.rot * trial.local, taken, ntaken, ABANDON_ARC * L)) {
        *abandoned = true;
        ++iterations;
        return WallStatus::NOT_CONVERGED;
      }
      if (!ask(b, surface, trial)) {
        off_face = off_face || !trial.wall.found;
        continue;
      }
      if (trial.depth >= cur.depth - slack) {
        accepted = true;
        break;
      }
    }
    if (!accepted) {
      if (cur.residual <= set.floor_tol) return WallStatus::CONVERGED;
      if (off_face) return WallStatus::OFF_FACE;
      // no ascent along the step (the differenced D of a wall point near an edge, where the
      // region's normals turn): once more with D differenced anew and the other mapping
      if (retried || flat) return WallStatus::NOT_CONVERGED;
      retried = true;
      refresh = true;
      flip = !flip;
      continue;
    }
    retried = false;
    pressed = off_face ? pressed + 1 : 0;
    const double asked = std::max(dx.norm(), du.norm() * L);
    flip = !flip && (trial.x - cur.x).norm() < 1e-3 * asked;
    const double before = cur.residual;
    cur = trial;
    refresh = alpha < 1.0 || cur.residual > 0.1 * before;
    if (cur.residual <= set.floor_tol && cur.residual > 0.5 * before) {
      ++iterations;
      return WallStatus::CONVERGED;
    }
  }
  if (cur.residual <= set.angle_tol) return WallStatus::CONVERGED;
  return (pressed >= PRESSED) ? WallStatus::OFF_FACE : WallStatus::NOT_CONVERGED;
}

// starts without guess, deepest first (at most set.starts <= capacity, found by the oracle): the support
// point along -m of the centre's nearest surface point; with seeds also those along the
// 6 body axes (the tips) and the 8 diagonals (the corners of a blocky particle)
template <class Surface>
inline int detail::cold_starts(const Body &b, const Surface &surface, const WallSettings &set,
                               WallPoint *start, int capacity)
{
  const Shape &s = *b.shape;
  int count = 0;
  const int wanted = set.seeds ? std::min(std::max(set.starts, 1), capacity) : 1;
  // local: support_point(s, d)
  const auto consider = [&](const Vec3 &d, const Vec3 &local) {
    if (count == wanted && depth_bound(surface, b, local) <= start[count - 1].depth)
      return;    // not deeper than the deepest `wanted` so far (the insertion's test below)
    WallPoint p;
    p.local = local;
    p.local_normal = d.normalized();
    p.curved = false;
    if (!ask(b, surface, p)) return;
    int k = std::min(count, wanted - 1);    // insertion into the list sorted by depth
    if (count == wanted && !(p.depth > start[k].depth)) return;
    for (; k > 0 && start[k - 1].depth < p.depth; --k) start[k] = start[k - 1];
    start[k] = p;
    count = std::min(count + 1, wanted);
  };
  const SurfacePoint centre = surface(b.center);
  if (centre.found) {
    const Vec3 d = -(b.rot.transpose() * centre.normal);
    consider(d, support_point(s, d));
  }
  if (set.seeds) {
    // support_point() depends on |d| alone, and takes the signs of d: the support points
    // along d mirrored from that along |d| (signed zeros included)
    const auto mirrored = [](const Vec3 &P, const Vec3 &d) {
      return Vec3(std::copysign(P[0], d[0]), std::copysign(P[1], d[1]), std::copysign(P[2], d[2]));
    };
    for (int k = 0; k < 3; ++k) {
      const Vec3 tip = support_point(s, Vec3::Unit(k));
      for (double sign : {-1.0, 1.0}) {
        const Vec3 d = sign * Vec3::Unit(k);
        consider(d, mirrored(tip, d));
      }
    }
    const Vec3 &corner = s.corner;
    for (int c = 0; c < 8; ++c) {
      const Vec3 d((c & 1) ? 1.0 : -1.0, (c & 2) ? 1.0 : -1.0, (c & 4) ? 1.0 : -1.0);
      consider(d, mirrored(corner, d));
    }
  }
  return count;
}

template <class Surface>
inline WallContact surface_contact(const Body &b, const Surface &surface, const WallGuess &guess,
                                   const WallSettings &set)
{
  const Shape &s = *b.shape;
  detail::WallPoint cur;
  int iterations = 0;
  if (guess.valid && guess.point.allFinite() && detail::point_on_ray(s, guess.point, cur) &&
      detail::ask(b, surface, cur)) {
    const WallStatus status = detail::ascend(b, surface, set, cur, iterations);
    return detail::wall_result(b, cur, status, iterations);
  }
  // cold: the deepest of the ascents from the best starts; of results as deep to round-off
  // the one of smallest residual (for a sphere the first start, exact)
  detail::WallPoint start[detail::MAX_STARTS];
  const int count = detail::cold_starts(b, surface, set, start);
  WallStatus status = WallStatus::NO_SURFACE;
  for (int k = 0; k < count; ++k) {
    detail::WallPoint &p = start[k];
    const WallStatus st = detail::ascend(b, surface, set, p, iterations);
    const double slack = 1e-14 * (p.x.norm() + p.wall.point.norm() + s.avg_radius);
    if (k == 0 || p.depth > cur.depth + slack ||
        (p.depth >= cur.depth - slack && p.residual < cur.residual)) {
      cur = p;
      status = st;
    }
  }
  if (count == 0) {    // no contact: the tip of the body's z axis, overlap -bound_radius
    cur.local = Vec3(0.0, 0.0, s.half[2]);
    cur.x = b.center + b.rot * cur.local;
    cur.wall = {false, cur.x, Vec3::Zero(), 0.0};
    cur.depth = -s.bound_radius;
  }
  return detail::wall_result(b, cur, status, iterations);
}

template <class Surface>
inline WallContact second_surface_contact(const Body &b, const Surface &surface, const Vec3 &first,
                                          double apart, const WallSettings &set)
{
  return second_surface_contact<Surface>(b, surface, &first, 1, apart, set);
}

template <class Surface>
inline WallContact second_surface_contact(const Body &b, const Surface &surface, const Vec3 *taken,
                                          int count, double apart, const WallSettings &set)
{
  WallSettings all = set;
  all.seeds = true;
  all.starts = std::min(std::max(set.starts, (count > 1) ? detail::MAX_SEEDS : detail::MAX_STARTS),
                        detail::MAX_SEEDS);
  detail::WallPoint start[detail::MAX_SEEDS], best;
  const int starts = detail::cold_starts(b, surface, all, start, all.starts);
  WallStatus status = WallStatus::NO_SURFACE;
  int iterations = 0;
  // seeds more than a quarter of the bounding radius from the wall are not ascended (the
  // seeds are 14 directions apart at most 55 degrees: an ascent from one gains less than that,
  // by the evidence of the tests; no proof, so that no search is skipped by it)
  const double gain = 0.25 * b.shape->bound_radius;
  for (int k = 0; k < starts; ++k) {
    detail::WallPoint &p = start[k];
    if (p.depth < -gain) break;    // deepest first: none of the rest touches after its ascent
    // its ascent would end at a contact taken
    if (detail::near_taken(p.x, taken, count, apart)) continue;
    bool abandoned = false;
    const WallStatus st = detail::ascend(b, surface, all, p, iterations, taken, count, &abandoned);
    if (abandoned || detail::near_taken(p.x, taken, count, apart)) continue;
    if (status == WallStatus::NO_SURFACE || p.depth > best.depth) {
      best = p;
      status = st;
    }
  }
  if (status == WallStatus::NO_SURFACE) return detail::no_contact(b, iterations);
  return detail::wall_result(b, best, status, iterations);
}

/* ----------------------------------------------------------------------
   Inside a cylinder of radius R about the axis through A: the depth of a particle point X is
   |X_perp| - R (X_perp its offset from the axis), and
     max_X |X_perp| = max_X max_u u.(X - A) = max_u h(u),  u unit normal to the axis,
   h(u) = u.(X(u) - A) with X(u) the support point along u. The deepest point is X(u*) with u*
   maximising D(theta) = h(u(theta)) - R, u = cos(theta) e1 + sin(theta) e2, u_t = du/dtheta:
     D'  = u_t.(X - A)                       (dh/du = X - A, the envelope theorem)
     D'' = u_t.W^-1 u_t - (R + D)            (dX/dtheta = W^-1 u_t, W the particle's shape
                                              operator at X: W^-1 its radii of curvature)
   with the maxima where D' = 0, D'' <= 0 (the particle's radius of curvature about the axis
   below the wall's). Inside a cone of half angle alpha (radius R at A, R + s tan(alpha) at
   the axial coordinate s) the depth of X in its meridian plane is cos(alpha) |X_perp| -
   sin(alpha) s - R cos(alpha) = max_u w(u).(X - A) - R cos(alpha), w = cos(alpha) u -
   sin(alpha) axis the side's outward normal, so that h is taken along w(theta), unit and
   normal to w_t = cos(alpha) u_t:
     D'  = cos(alpha) u_t.(X - A),   D'' = cos(alpha)^2 u_t.W^-1 u_t - cos(alpha) u.(X - A)
   (w'' = -cos(alpha) u); the cylinder is alpha = 0. Newton on D' where D'' < 0, its turn at
   most MAX_NEWTON_TURN (in a wide cylinder a turn of the particle moves its deepest point by
   an arc of many L at the wall), else a step up the slope bounded to an arc of max_step L at
   the wall (a flat face of the particle, whose support point crosses it); a backtracking line
   search on D, halved up to 39 times (a face nearly flat on the wall: D varies by 1e-10 of
   itself over 1e-4 rad and D'' changes sign there, where 2^-8 of the bounded step overshoots;
   rare, and a halving costs one support point). X_perp is (r u + u_t.(X - A) u_t), r =
   u.(X - A) (R + D in the cylinder): the ascent's residual |m + n| (m = -w at the direction of
   X_perp, n = w) is cos(alpha) 2 sin(phi/2), tan(phi) = |u_t.(X - A)| / r, converged at
   angle_tol as the ascent; the result takes the wall's normal and point from the face at X
   as the ascent does. Starts: along the particle's normal at the warm start's point (a
   converged point is found again in no step), else the directions from the axis of the
   ascent's seeds (the centre's support point, the 6 tips, the 8 corners; ray_seeds()), the
   deepest `starts` of them.
------------------------------------------------------------------------- */

namespace detail {
  struct RayPoint {
    double theta;     // NaN: not yet needed (ray_ascend() sets it from u)
    Vec3 u, ut;       // u(theta) and du/dtheta
    Vec3 local, x;    // the support point along w(u), body and space frame
    double D, D1;     // depth and D'
    double residual;
  };

  struct RayFrame {
    Vec3 e1, e2;    // normal to the axis
    double angle(const Vec3 &d) const { return std::atan2(e2.dot(d), e1.dot(d)); }
  };

  // what the two faces differ in: the support direction w(u), the depth of a point X at
  // d = X - A, its radius from the axis r (and D' with u_t), D'' from the particle's radius of
  // curvature q along u_t, the radius a result takes where the face has no nearest point
  inline Vec3 ray_direction(const CylinderFace &, const Vec3 &u)
  {
    return u;
  }
  inline Vec3 ray_direction(const ConeFace &f, const Vec3 &u)
  {
    return f.cos_a * u - f.sin_a * f.axis;
  }
  inline double ray_depth(const CylinderFace &f, const Vec3 &, double r)
  {
    return r - f.R;
  }
  inline double ray_depth(const ConeFace &f, const Vec3 &d, double r)
  {
    return f.cos_a * r - f.sin_a * f.axis.dot(d) - f.R * f.cos_a;
  }
  // 2 sin(phi/2) = sqrt(2 (1 - cos(phi))), 1 - cos(phi) = t^2 / (h (h + r)), h = |(r, t)|
  inline double ray_residual(double r, double t)
  {
    const double h = std::sqrt(r * r + t * t);
    return (t > 0.0) ? t * std::sqrt(2.0 / (h * (h + r))) : 0.0;
  }
  inline void ray_depths(const CylinderFace &f, const Vec3 &d, RayPoint &p)
  {
    p.D = p.u.dot(d) - f.R;
    p.D1 = p.ut.dot(d);
    p.residual = ray_residual(f.R + p.D, std::fabs(p.D1));
  }
  inline void ray_depths(const ConeFace &f, const Vec3 &d, RayPoint &p)
  {
    const double r = p.u.dot(d), t = p.ut.dot(d);
    p.D = ray_depth(f, d, r);
    p.D1 = f.cos_a * t;
    p.residual = f.cos_a * ray_residual(r, std::fabs(t));
  }
  inline double ray_second(const CylinderFace &f, const RayPoint &p, double q)
  {
    return q - (f.R + p.D);
  }
  inline double ray_second(const ConeFace &f, const RayPoint &p, double q)
  {
    return f.cos_a * f.cos_a * q - f.cos_a * p.u.dot(p.x - f.axis_point);
  }
  inline double ray_wall_radius(const CylinderFace &f)
  {
    return -2.0 * f.R;
  }
  inline double ray_wall_radius(const ConeFace &f)
  {
    return f.radius;
  }

  // the support point along w(u) = w(u(theta)) (u's derivative ut)
  template <class Face>
  inline void ray_point(const Body &b, const Face &f, const Vec3 &u, const Vec3 &ut, double theta,
                        RayPoint &p)
  {
    p.theta = theta;
    p.u = u;
    p.ut = ut;
    p.local = support_point(*b.shape, b.rot.transpose() * ray_direction(f, p.u));
    p.x = b.center + b.rot * p.local;
    ray_depths(f, p.x - f.axis_point, p);
  }
  template <class Face>
  inline void ray_point(const Body &b, const Face &f, const RayFrame &fr, double theta, RayPoint &p)
  {
    const double c = std::cos(theta), s = std::sin(theta);
    ray_point(b, f, c * fr.e1 + s * fr.e2, c * fr.e2 - s * fr.e1, theta, p);
  }

  // D'' at p: u_t.W^-1 u_t from the shape operator K in the tangent basis (u_t, n x u_t) of
  // the body frame (n = w), (K^-1)_11 = K_22 / det K: infinite where K is singular along a
  // direction with a u_t component (the point slides along a flat direction as u turns); 1 /
  // K_11 where it is singular along n x u_t alone (K_12 = K_22 = 0: a face flat along the
  // axis, the section normal to it curved), the limit of K_22 / det K there
  template <class Face> inline double ray_curvature(const Body &b, const Face &f, const RayPoint &p)
  {
    Vec3 g;
    Mat3 H;
    shape_local(*b.shape, p.local, &g, &H);
    const Vec3 n = b.rot.transpose() * ray_direction(f, p.u), t1 = b.rot.transpose() * p.ut,
               t2 = n.cross(t1);
    const Vec3 Ht1 = H * t1, Ht2 = H * t2;
    const double k11 = t1.dot(Ht1), k12 = 0.5 * (t1.dot(Ht2) + t2.dot(Ht1)), k22 = t2.dot(Ht2);
    const double det = k11 * k22 - k12 * k12, tiny = 1e-12 * (std::fabs(k11) + std::fabs(k22));
    double q = std::numeric_limits<double>::infinity();
    if (k11 > 0.0 && std::fabs(k12) <= tiny && std::fabs(k22) <= tiny)
      q = g.norm() / k11;
    else if (det > 0.0 && k22 >= 0.0)
      q = g.norm() * k22 / det;
    return ray_second(f, p, q);
  }

  constexpr double MAX_NEWTON_TURN = 0.5;    // radians

  // a start that is already stationary is tested for a maximum, at a minimum the ascent turns by
  // a step and goes on. Cold: a start on a symmetry line of the particle, the middle of a face
  // across the wall, can be a minimum of D, D' = 0 there exactly (a block centred in a tube
  // started from its end face's middle, between the corners that touch). Warm: where D is
  // nearly constant along a ring (a sphere seated in a cone, its curvature the cone's), the
  // last step's maximum becomes a minimum as the particle crosses the axis (helper-32: a
  // sphere kept its contact there and got a second at the deepest, energy +17%)
  template <class Face>
  inline WallStatus ray_ascend(const Body &b, const Face &f, const RayFrame &fr,
                               const WallSettings &set, RayPoint &cur, int &iterations,
                               const double *taken = nullptr, int ntaken = 0,
                               bool *abandoned = nullptr)
  {
    const double max_turn = set.max_step * b.shape->avg_radius / f.R;
    const double abandon_turn = ABANDON_ARC * b.shape->avg_radius / f.R;
    if (std::isnan(cur.theta)) cur.theta = fr.angle(cur.u);
    for (int it = 0; it < set.max_iterations; ++it, ++iterations) {
      const double D2 = (cur.residual <= set.angle_tol && it > 0) ? 0.0 : ray_curvature(b, f, cur);
      if (cur.residual <= set.angle_tol && !(it == 0 && D2 > 0.0)) return WallStatus::CONVERGED;
      double step = std::copysign(max_turn, cur.D1);
      if (D2 < 0.0) step = std::max(-MAX_NEWTON_TURN, std::min(MAX_NEWTON_TURN, -cur.D1 / D2));
      // taken: the directions of the maxima of D taken (a search for a further contact). A Newton
      // step that lands on one, where D is concave (D'' < 0 at a strict maximum), ends there: the
      // search drops the ascent as it would at its end (the particle's point moves by about its
      // radius of curvature, at most R + D there, times the turn: 1e-3 of its average radius)
      if (D2 < 0.0)
        for (int k = 0; k < ntaken; ++k)
          if (std::fabs(std::remainder(cur.theta + step - taken[k], 2.0 * M_PI)) <= abandon_turn) {
            *abandoned = true;
            ++iterations;
            return WallStatus::NOT_CONVERGED;
          }
      const double slack = 1e-14 * (cur.x.norm() + f.axis_point.norm() + f.R);
      RayPoint trial;
      bool accepted = false;
      double alpha = 1.0;
      for (int ls = 0; ls < 40; ++ls, alpha *= 0.5) {
        ray_point(b, f, fr, cur.theta + alpha * step, trial);
        if (std::isfinite(trial.D) && trial.D >= cur.D - slack) {
          accepted = true;
          break;
        }
      }
      if (!accepted)
        return (cur.residual <= set.floor_tol) ? WallStatus::CONVERGED : WallStatus::NOT_CONVERGED;
      const double before = cur.residual;
      cur = trial;
      if (cur.residual <= set.floor_tol && cur.residual > 0.5 * before) {
        ++iterations;
        return WallStatus::CONVERGED;
      }
    }
    return (cur.residual <= set.angle_tol) ? WallStatus::CONVERGED : WallStatus::NOT_CONVERGED;
  }

  // inside the cylinder, and no point of the particle beyond a closed end (its bounding
  // sphere): beyond a closed end outside the radius the face's rim is nearer than its side.
  // Beyond an open end the face has no points: a result there is off the face (ray_on_face())
  inline bool ray_applies(const Body &b, const CylinderFace &f)
  {
    const double s = f.axis.dot(b.center - f.origin), r = b.shape->bound_radius;
    return f.inside && f.R > 0.0 && (f.open_lo || s - r > f.lo) && (f.open_hi || s + r < f.hi);
  }
  inline bool ray_on_face(const CylinderFace &f, const RayPoint &p)
  {
    const double s = f.axis.dot(p.x - f.origin);
    return s >= f.lo && s <= f.hi;
  }
  // inside a cone: every point of the bounding sphere nearest to the side itself, its
  // generator coordinate strictly between the rims (that coordinate changes by at most the
  // displacement), or beyond an open rim, where the side has no points (as beyond an open end
  // of a cylinder: a result there is off the face, ray_on_face()); the cone's radius positive
  // over those generator coordinates, R_lo + t sin(alpha) > r_b |sin(alpha)| at the centre's t
  // (the feet of the normals of all points on the cone itself, not beyond its apex). strict:
  // between the rims, open or not (bounds_apply())
  inline bool ray_applies(const Body &b, const ConeFace &f, bool strict = false)
  {
    const Vec3 d = b.center - f.axis_point;
    const double s = f.axis.dot(d), r = (d - s * f.axis).norm(), rb = b.shape->bound_radius;
    const double t = f.generator(r, s);
    if (!(f.cos_a > 0.0 && f.R > 0.0)) return false;
    const bool lo = t - rb > 0.0, hi = t + rb < f.length();
    if (lo && hi) return true;
    if (strict || !(lo || f.open_lo) || !(hi || f.open_hi)) return false;
    return f.radius_at(f.lo) + t * f.sin_a > rb * std::fabs(f.sin_a);
  }
  inline bool ray_on_face(const ConeFace &f, const RayPoint &p)
  {
    const Vec3 d = p.x - f.axis_point;
    const double s = f.axis.dot(d), t = f.generator((d - s * f.axis).norm(), s);
    return t >= 0.0 && t <= f.length();
  }

  template <class Face> inline RayFrame ray_frame(const Face &f)
  {
    RayFrame fr;
    fr.e1 = f.axis.unitOrthogonal();
    fr.e2 = f.axis.cross(fr.e1);
    return fr;
  }

  // the seeds of the ascent's cold start (cold_starts()), with the same depths (|X_perp| - R):
  // the support point along u of the centre's direction from the axis, the particle's 6 tips
  // and 8 corners; the `wanted` deepest, deepest first, as the starts of ray_ascend() (the
  // support point along the direction of the seed from the axis)
  struct RaySeed {
    double depth;
    Vec3 x, perp;    // the point, its offset normal to the axis
  };
  template <class Face>
  inline int ray_seeds(const Body &b, const Face &f, int wanted, RaySeed *seed)
  {
    const Shape &s = *b.shape;
    int count = 0;
    const auto consider = [&](const Vec3 &x) __attribute__((always_inline))
    {
      const Vec3 d = x - f.axis_point;
      RaySeed p;
      p.x = x;
      p.perp = d - f.axis.dot(d) * f.axis;
      const double r = p.perp.norm();
      if (!(r > 0.0)) return;
      p.depth = ray_depth(f, d, r);
      int k = std::min(count, wanted - 1);
      if (count == wanted && !(p.depth > seed[k].depth)) return;
      for (; k > 0 && seed[k - 1].depth < p.depth; --k) seed[k] = seed[k - 1];
      seed[k] = p;
      count = std::min(count + 1, wanted);
    };
    const Vec3 c = b.center - f.axis_point, cp = c - f.axis.dot(c) * f.axis;
    if (cp.squaredNorm() > 0.0) consider(support_point(b, cp));
    // the tips along the body axes; the corners mirrored from the one along (1, 1, 1)
    for (int k = 0; k < 3; ++k)
      for (double sign : {-1.0, 1.0}) consider(b.center + (sign * s.half[k]) * b.rot.col(k));
    const Vec3 &corner = s.corner;
    for (int m = 0; m < 8; ++m) {
      const Vec3 local((m & 1) ? corner[0] : -corner[0], (m & 2) ? corner[1] : -corner[1],
                       (m & 4) ? corner[2] : -corner[2]);
      consider(b.center + b.rot * local);
    }
    return count;
  }

  // the start of an ascent from a seed: the support point along its direction from the axis
  template <class Face>
  inline void ray_start(const Body &b, const Face &f, const RaySeed &seed, RayPoint &p)
  {
    const Vec3 u = seed.perp.normalized();
    ray_point(b, f, u, f.axis.cross(u), std::numeric_limits<double>::quiet_NaN(), p);
  }

  // the contact at p, the wall's normal and point from the face as the ascent's result
  template <class Face>
  inline WallContact ray_result(const Body &b, const Face &f, const RayPoint &p, WallStatus status,
                                int iterations)
  {
    WallPoint w;
    w.local = p.local;
    w.x = p.x;
    w.wall = f(p.x);
    if (!w.wall.found) {    // X on the axis (a particle wider than the cylinder)
      const Vec3 n = ray_direction(f, p.u);
      w.wall = {true, p.x - p.D * n, -n, ray_wall_radius(f)};
    }
    w.depth = w.wall.normal.dot(w.wall.point - p.x);
    return wall_result(b, w, status, iterations);
  }

  template <class Face>
  inline WallContact ray_contact(const Body &b, const Face &f, const WallGuess &guess,
                                 const WallSettings &set)
  {
    if (!detail::ray_applies(b, f)) return surface_contact<Face>(b, f, guess, set);
    const detail::RayFrame fr = detail::ray_frame(f);
    detail::RayPoint cur;
    int iterations = 0;
    bool warm = false;
    // warm: along the particle's normal at the guess (the support point's direction: a converged
    // point is found again, to round-off, in no step), or the guess's direction from the axis;
    // where that normal is more than about 30 degrees off the wall's at its support point
    // (residual 0.5: a particle turned by a large angle in one step) the cold starts instead,
    // and where the ascent does not converge the cold starts as well, the deeper result
    if (guess.valid && guess.point.allFinite() && guess.point != Vec3::Zero()) {
      Vec3 g;
      shape_local(*b.shape, guess.point, &g, nullptr);
      Vec3 n = b.rot * g;
      n -= f.axis.dot(n) * f.axis;
      if (!(n.squaredNorm() > 1e-12 * g.squaredNorm()) || !n.allFinite()) {
        n = b.center + b.rot * guess.point - f.axis_point;
        n -= f.axis.dot(n) * f.axis;
      }
      if (n.squaredNorm() > 0.0 && n.allFinite()) {
        const Vec3 u = n.normalized();
        detail::ray_point(b, f, u, f.axis.cross(u), std::numeric_limits<double>::quiet_NaN(), cur);
        if (cur.residual <= 0.5) {
          const WallStatus status = detail::ray_ascend(b, f, fr, set, cur, iterations);
          if (!detail::ray_on_face(f, cur)) return surface_contact<Face>(b, f, guess, set);
          if (status != WallStatus::NOT_CONVERGED)
            return detail::ray_result(b, f, cur, status, iterations);
          warm = true;
        }
      }
    }
    // cold: as surface_contact(), the deepest of the ascents from the best seeds
    detail::RaySeed seed[detail::MAX_STARTS];
    const int wanted = set.seeds ? std::min(std::max(set.starts, 1), detail::MAX_STARTS) : 1;
    const int count = detail::ray_seeds(b, f, set.seeds ? wanted : 1, seed);
    WallStatus status = warm ? WallStatus::NOT_CONVERGED : WallStatus::NO_SURFACE;
    for (int k = 0; k < count; ++k) {
      detail::RayPoint p;
      detail::ray_start(b, f, seed[k], p);
      const WallStatus st = detail::ray_ascend(b, f, fr, set, p, iterations);
      const double slack = 1e-14 * (p.x.norm() + f.axis_point.norm() + b.shape->avg_radius);
      if ((k == 0 && !warm) || p.D > cur.D + slack ||
          (p.D >= cur.D - slack && p.residual < cur.residual)) {
        cur = p;
        status = st;
      }
    }
    if ((count == 0 && !warm) || !detail::ray_on_face(f, cur))
      return surface_contact<Face>(b, f, guess, set);
    return detail::ray_result(b, f, cur, status, iterations);
  }

  template <class Face>
  inline WallContact ray_second_contact(const Body &b, const Face &f, const Vec3 *taken, int ntaken,
                                        double apart, const WallSettings &set)
  {
    if (!detail::ray_applies(b, f))
      return second_surface_contact<Face>(b, f, taken, ntaken, apart, set);
    const detail::RayFrame fr = detail::ray_frame(f);
    // as second_surface_contact(), with the same seeds, their depths and the same gain
    detail::RaySeed seed[detail::MAX_SEEDS];
    const int wanted = std::min(
        std::max(set.starts, (ntaken > 1) ? detail::MAX_SEEDS : detail::MAX_STARTS), MAX_SEEDS);
    const int count = detail::ray_seeds(b, f, wanted, seed);
    WallStatus status = WallStatus::NO_SURFACE;
    int iterations = 0;
    const double gain = 0.25 * b.shape->bound_radius;
    detail::RayPoint best;
    // the directions of the contacts taken from the axis (their maxima of D, converged)
    constexpr int MAX_TAKEN = 8;
    double taken_theta[MAX_TAKEN];
    const int nangles = std::min(ntaken, MAX_TAKEN);
    for (int k = 0; k < nangles; ++k) taken_theta[k] = fr.angle(taken[k] - f.axis_point);
    for (int k = 0; k < count; ++k) {
      if (seed[k].depth < -gain) break;
      if (near_taken(seed[k].x, taken, ntaken, apart)) continue;
      detail::RayPoint p;
      detail::ray_start(b, f, seed[k], p);
      if (near_taken(p.x, taken, ntaken, apart)) continue;    // its first step is at a contact
      bool abandoned = false;
      const WallStatus st =
          detail::ray_ascend(b, f, fr, set, p, iterations, taken_theta, nangles, &abandoned);
      if (abandoned) continue;
      if (!detail::ray_on_face(f, p))
        return second_surface_contact<Face>(b, f, taken, ntaken, apart, set);
      if (near_taken(p.x, taken, ntaken, apart)) continue;
      if (status == WallStatus::NO_SURFACE || p.D > best.D) {
        best = p;
        status = st;
      }
    }
    if (status == WallStatus::NO_SURFACE) return detail::no_contact(b, iterations);
    return detail::ray_result(b, f, best, status, iterations);
  }
}    // namespace detail

inline WallContact surface_contact(const Body &b, const CylinderFace &f, const WallGuess &guess,
                                   const WallSettings &set)
{
  return detail::ray_contact(b, f, guess, set);
}
inline WallContact surface_contact(const Body &b, const ConeFace &f, const WallGuess &guess,
                                   const WallSettings &set)
{
  return detail::ray_contact(b, f, guess, set);
}
inline WallContact second_surface_contact(const Body &b, const CylinderFace &f, const Vec3 &first,
                                          double apart, const WallSettings &set)
{
  return detail::ray_second_contact(b, f, &first, 1, apart, set);
}
inline WallContact second_surface_contact(const Body &b, const CylinderFace &f, const Vec3 *taken,
                                          int count, double apart, const WallSettings &set)
{
  return detail::ray_second_contact(b, f, taken, count, apart, set);
}
inline WallContact second_surface_contact(const Body &b, const ConeFace &f, const Vec3 &first,
                                          double apart, const WallSettings &set)
{
  return detail::ray_second_contact(b, f, &first, 1, apart, set);
}
inline WallContact second_surface_contact(const Body &b, const ConeFace &f, const Vec3 *taken,
                                          int count, double apart, const WallSettings &set)
{
  return detail::ray_second_contact(b, f, taken, count, apart, set);
}

/* ----------------------------------------------------------------------
   second_contact_bounds() inside a cylinder or cone, for the ascent's D(theta) = g(theta) - E:
   g(theta) = max_X w(theta).(X - A), E = R cos(alpha), u1 the direction of the first contact
   X1 from the axis, t1 = axis x u1, tau = theta - theta_1, the arc I: |tau| <= Delta.
   1. D on I strictly concave: D'' = cos(alpha)^2 Q - cos(alpha) u.(X - A) < 0, Q = t^T
      hess(h)(d) t the support function's second derivative along t (d, t the body frame's
      w(theta), u_t(theta)). For the nested norm h = ||(N, c |d_z|)||_q1, N = ||(a |d_x|,
      b |d_y|)||_q2 (q = n / (n - 1) <= 2), with the Hessian of a q-norm (q - 1) / phi
      [diag((|y_k| / phi)^(q - 2)) - grad grad^T] and its negative part dropped:
        Q <= (q2 - 1) N^(q1 - 2) h^(1 - q1) sum_{x,y} (|e_k| / N)^(q2 - 2) (a_k t_k)^2
             + (q1 - 1) / h [(N / h)^(q1 - 2) (a |t_x| + b |t_y|)^2 + (|e_z| / h)^(q1 - 2) (c t_z)^2]
      (e = half * d; the first term carries dh/dN = (N / h)^(q1 - 1)), each power at its worst
      over the ranges of |d_k| and |t_k| on I widened by psi, the largest rotation of the
      margin's motion (|omega| dt <= approach / r_b), and u.(X - A) >= (min_I w.(X1 - A) +
      sin(alpha) axis.(X - A)) / cos(alpha) less what that motion can take. The margin: that
      motion, its target 2% of the average radius, or given the motion of a step 64 times that
      (at least 1e-6 of the average radius, at most 2%: the rotation psi of so few steps widens
      the ranges far less, so that D can still be shown concave on I where a flat band of the
      particle lies near the first contact's directions), and less than the depth below (0 for no
      concavity): outside I, D stays below -(depth - moved) < 0, no point there in contact.
   2. Outside I: D < -depth. Between two sampled directions u_a, u_b (an arc of width W), u =
      l_a u_a + l_b u_b, l_a, l_b >= 0, l_a + l_b <= kappa = 1 / cos(W/2), so that g(u) <=
      kappa max(g_a, g_b) + (kappa - 1) |sin(alpha)| (|axis.(c - A)| + r_b) (w(u) = l_a w_a +
      l_b w_b + (l_a + l_b - 1) sin(alpha) axis); samples at Delta, 2 Delta, 4 Delta, ... on
      each side up to where the bounding sphere's bound cos(alpha) |c_perp| cos(theta -
      theta_c) - sin(alpha) axis.(c - A) + r_b takes over for the rest of the circle.
      With the samples at tau = 0 and +-Delta the same bound on I gives the clearance.
   Delta puts D at about -(D1 + target) at its ends for Q << E (D1 the first
   contact's depth). Upper bounds of g from support_lanes<N, true>; all less 1e-12 of the scale.
------------------------------------------------------------------------- */

namespace detail {
  inline double ray_cos(const CylinderFace &)
  {
    return 1.0;
  }
  inline double ray_cos(const ConeFace &f)
  {
    return f.cos_a;
  }
  inline double ray_sin(const CylinderFace &)
  {
    return 0.0;
  }
  inline double ray_sin(const ConeFace &f)
  {
    return f.sin_a;
  }

  // the range [lo, hi] of p cos(tau) + q sin(tau) over |tau| <= delta < pi/2 (cd, sd its cosine
  // and sine): the ends, or +-|(p, q)| where the phase atan2(q, p) lies within delta of 0 or pi
  inline void sinusoid_range(double p, double q, double cd, double sd, double &lo, double &hi)
  {
    const double a = cd * p, b = sd * q;
    lo = std::min(a - b, a + b);
    hi = std::max(a - b, a + b);
    if (std::fabs(q) * cd <= std::fabs(p) * sd) {
      const double amplitude = std::sqrt(p * p + q * q);
      if (p >= 0.0)
        hi = amplitude;
      else
        lo = -amplitude;
    }
  }

  // an upper bound of t^T hess(h)(d) t for unit d, t with |d_k| in [dlo_k, dhi_k] and |t_k| <=
  // thi_k (the comment above); infinite where a power of negative exponent may meet a zero
  inline double support_curvature_bound(const Shape &s, const Vec3 &dlo, const Vec3 &dhi,
                                        const Vec3 &thi)
  {
    const double q2 = s.n2 / (s.n2 - 1.0), q1 = s.n1 / (s.n1 - 1.0);
    const Vec3 elo = s.half.cwiseProduct(dlo), ehi = s.half.cwiseProduct(dhi);
    const Vec3 at = s.half.cwiseProduct(thi);
    const auto norm = [](double x, double y, double q) {
      const double t = std::max(x, y);
      if (!(t > 0.0)) return 0.0;
      return t * std::pow(std::pow(x / t, q) + std::pow(y / t, q), 1.0 / q);
    };
    // factor x^e (e <= 0) at a lower bound x of the base: 0^0 = 1, no term for a zero factor
    const auto worst = [](double x, double e, double factor) {
      if (factor == 0.0) return 0.0;
      if (e == 0.0) return factor;
      return (x > 0.0) ? factor * std::pow(x, e) : std::numeric_limits<double>::infinity();
    };
    // a zero base under a negative exponent with a factor: infinite, before any power
    const bool flat_xy =
        q2 < 2.0 && ((!(elo[0] > 0.0) && at[0] > 0.0) || (!(elo[1] > 0.0) && at[1] > 0.0));
    const bool flat_z = q1 < 2.0 && !(elo[2] > 0.0) && at[2] > 0.0;
    if (flat_xy || flat_z) return std::numeric_limits<double>::infinity();
    const double Nlo = std::max(elo[0], elo[1]), Nhi = norm(ehi[0], ehi[1], q2);
    const double hlo = std::max(Nlo, elo[2]), hhi = norm(Nhi, ehi[2], q1);
    if (!(hlo > 0.0) || !(hhi > 0.0)) return std::numeric_limits<double>::infinity();
    double inner = 0.0;
    if (at[0] > 0.0 || at[1] > 0.0) {
      if (!(Nhi > 0.0)) return std::numeric_limits<double>::infinity();
      inner = (worst(elo[0] / Nhi, q2 - 2.0, at[0] * at[0]) +
               worst(elo[1] / Nhi, q2 - 2.0, at[1] * at[1])) *
          (q2 - 1.0) * worst(Nlo, q1 - 2.0, 1.0) * std::pow(hlo, 1.0 - q1);
    }
    const double outer = (q1 - 1.0) / hlo *
        (worst(Nlo / hhi, q1 - 2.0, (at[0] + at[1]) * (at[0] + at[1])) +
         worst(elo[2] / hhi, q1 - 2.0, at[2] * at[2]));
    return inner + outer;
  }

  // clearance_only: without the concavity on I (no margin nor depth), the clearance where the
  // first contact lies at least the margin's target out of touch (the full bounds give it there
  // too, and also where D is shown concave on I with the first contact nearer)
  template <class Face>
  inline SecondBounds ray_bounds(const Body &b, const Face &f, const Vec3 &first, double motion,
                                 bool clearance_only = false)
  {
    SecondBounds out;
    const Shape &s = *b.shape;
    const double rb = s.bound_radius, cos_a = ray_cos(f), sin_a = ray_sin(f);
    const double E = f.R * cos_a;
    const Vec3 dc = b.center - f.axis_point;
    const double sc = f.axis.dot(dc);
    const Vec3 cperp = dc - sc * f.axis;
    const double rho_c = cperp.norm();
    const Vec3 d1 = first - f.axis_point;
    const Vec3 p1 = d1 - f.axis.dot(d1) * f.axis;
    if (!(rho_c > 0.0) || !(p1.squaredNorm() > 0.0) || !(cos_a > 0.0)) return out;
    const Vec3 u1 = p1.normalized(), t1 = f.axis.cross(u1);
    const double scale = f.R + rb + rho_c + std::fabs(sc);
    const double slack = 1e-12 * scale;
    const double D1 = ray_direction(f, u1).dot(d1) - E;
    const double target = (motion >= 0.0)
        ? std::min(0.02 * s.avg_radius, std::max(64.0 * motion, 1e-6 * s.avg_radius))
        : 0.02 * s.avg_radius;
    const double delta = std::sqrt(3.5 * (std::max(D1, 0.0) + target) / E);
    if (!(delta < 0.25 * M_PI)) return out;

    // 1. concavity on I
    const auto concave = [&]() {
      const double psi = target / rb, cd = std::cos(delta), sd = std::sin(delta);
      const Vec3 U = b.rot.transpose() * u1, T = b.rot.transpose() * t1,
                 Ax = b.rot.transpose() * f.axis;
      Vec3 dlo, dhi, thi;
      for (int k = 0; k < 3; ++k) {
        double lo, hi;
        sinusoid_range(cos_a * U[k], cos_a * T[k], cd, sd, lo, hi);    // d_k + sin(alpha) A_k
        lo -= sin_a * Ax[k] + psi;
        hi -= sin_a * Ax[k] - psi;
        dlo[k] = (lo > 0.0) ? lo : ((hi < 0.0) ? -hi : 0.0);
        dhi[k] = std::min(std::max(std::fabs(lo), std::fabs(hi)), 1.0);
        sinusoid_range(T[k], -U[k], cd, sd, lo, hi);    // t_k
        thi[k] = std::min(std::max(std::fabs(lo), std::fabs(hi)) + psi, 1.0);
      }
      const double Q = support_curvature_bound(s, dlo, dhi, thi);
      double wlo, whi;
      sinusoid_range(cos_a * u1.dot(d1), cos_a * t1.dot(d1), cd, sd, wlo, whi);
      const double s_lo = (sin_a >= 0.0) ? sin_a * (sc - rb) : sin_a * (sc + rb);
      const double radial = (wlo - sin_a * f.axis.dot(d1) + s_lo) / cos_a;    // u.(X - A)
      const double room = radial - (1.0 + std::fabs(sin_a)) * target / cos_a - cos_a * Q;
      return room > 1e-3 * radial;
    };
    const bool single = !clearance_only && concave();
    // touching without a single maximum: no bound (the clearance needs no contact)
    if (!single && D1 > -target) return out;

    // 2. outside I, then on I
    const Shape *const shapes[1] = {&s};
    const auto bound = [&](double tau) {    // of g along w(tau)
      const Vec3 w = ray_direction(f, Vec3(std::cos(tau) * u1 + std::sin(tau) * t1));
      const Vec3 local = b.rot.transpose() * w;
      double h;
      support_lanes<1, true>(shapes, &local, &h);
      return h + w.dot(dc) + slack;
    };
    const double tilt = std::fabs(sin_a) * (std::fabs(sc) + rb);
    const auto piece = [&](double width, double ga, double gb) {    // g between two samples
      const double kappa = 1.0 / std::cos(0.5 * width), top = std::max(ga, gb);
      return ((top >= 0.0) ? kappa * top : top) + (kappa - 1.0) * tilt;
    };
    // the bound over [a, b] (g at the ends ga, gb), bisected where it exceeds `level` (the
    // margin's target below the wall, or half the first contact's gap), at most `budget` more
    // samples in all
    const double level = E - std::max(target, -0.5 * D1);
    int budget = 24;
    // a sample at or beyond the wall (g >= E): outside I it proves nothing (the result all
    // zero), on I no clearance; not sampled further
    bool hopeless = false;
    const auto arc = [&](double a, double b, double ga, double gb) {
      double top = -std::numeric_limits<double>::infinity();
      struct Piece {
        double a, b, ga, gb;
      } stack[32];
      int n = 0;
      stack[n++] = {a, b, ga, gb};
      while (n > 0) {
        const Piece p = stack[--n];
        hopeless = hopeless || std::max(p.ga, p.gb) >= E;
        if (hopeless) break;
        const double bound_here = piece(p.b - p.a, p.ga, p.gb);
        if (bound_here <= level || budget <= 0 || n + 2 > 32 || p.b - p.a < 1e-3) {
          top = std::max(top, bound_here);
          continue;
        }
        --budget;
        const double mid = 0.5 * (p.a + p.b), gm = bound(mid);
        stack[n++] = {p.a, mid, p.ga, gm};
        stack[n++] = {mid, p.b, gm, p.gb};
      }
      return top;
    };
    const double theta_c = std::atan2(t1.dot(cperp), u1.dot(cperp));    // from u1
    const double cos_phi = (E - target + sin_a * sc - rb) / (cos_a * rho_c);
    if (!(cos_phi > -1.0)) return out;
    const double phi = (cos_phi >= 1.0) ? 0.0 : std::acos(cos_phi);
    double outside = -std::numeric_limits<double>::infinity();
    double reach[2], edge[2];
    constexpr int MAX_SAMPLES = 8;
    for (int side = 0; side < 2; ++side) {
      const double sign = side ? -1.0 : 1.0;
      const double needed = std::max(sign * theta_c + phi, delta);
      if (!(needed < 0.5 * M_PI)) return out;
      double offset = delta, g = bound(sign * delta);
      edge[side] = g;
      for (int n = 1; n < MAX_SAMPLES && offset < needed; ++n) {
        const double next = (n == MAX_SAMPLES - 1) ? needed : std::min(2.0 * offset, needed);
        const double g_next = bound(sign * next);
        outside =
            std::max(outside, side ? arc(-next, -offset, g_next, g) : arc(offset, next, g, g_next));
        if (hopeless) return out;
        offset = next;
        g = g_next;
      }
      if (g >= E) return out;
      outside = std::max(outside, g);
      reach[side] = offset;
    }
    const double gap = std::min(reach[0] - theta_c, reach[1] + theta_c);
    if (reach[0] + reach[1] < 2.0 * M_PI)
      outside = std::max(outside, cos_a * rho_c * std::cos(std::min(gap, M_PI)) - sin_a * sc + rb);
    const double depth = E - outside - slack;
    // the motion may not close the depth either: outside I, D < -(depth - moved) < 0
    if (single && depth > 0.0) {
      out.margin = std::max(std::min(target, depth) - slack, 0.0);
      out.depth = depth;
    }
    // the first contact touching: g(0) >= E + D1 >= E, no clearance
    if (D1 >= 0.0) return out;
    const double g0 = bound(0.0);
    const double inside = std::max(arc(-delta, 0.0, edge[1], g0), arc(0.0, delta, g0, edge[0]));
    if (!hopeless) out.clearance = std::max(E - std::max(outside, inside) - slack, 0.0);
    return out;
  }
}    // namespace detail

inline bool bounds_apply(const Body &b, const CylinderFace &f)
{
  return detail::ray_applies(b, f);
}
inline bool bounds_apply(const Body &b, const ConeFace &f)
{
  return detail::ray_applies(b, f);
}
inline SecondBounds second_contact_bounds(const Body &b, const CylinderFace &face,
                                          const Vec3 &first, double motion)
{
  return bounds_apply(b, face) ? detail::ray_bounds(b, face, first, motion) : SecondBounds();
}
inline SecondBounds second_contact_bounds(const Body &b, const ConeFace &face, const Vec3 &first,
                                          double motion)
{
  return bounds_apply(b, face) ? detail::ray_bounds(b, face, first, motion) : SecondBounds();
}
inline double second_contact_clearance(const Body &b, const ConeFace &face, const Vec3 &first,
                                       double motion)
{
  return bounds_apply(b, face) ? detail::ray_bounds(b, face, first, motion, true).clearance : 0.0;
}

/* ---------------------------------------------------------------------- */

inline double surface_inverse_radius(const Body &b, const Vec3 &point, CurvatureMode mode)
{
  Vec3 g;
  Mat3 H;
  shape_local(*b.shape, b.rot.transpose() * (point - b.center), &g, &H);
  return detail::inverse_radius(g, H, mode);
}

inline double wall_curvature_sum(double k_particle, double wall_radius)
{
  return (wall_radius == 0.0) ? k_particle : k_particle + 1.0 / wall_radius;
}

}    // namespace SuperEllipsoid

#endif
