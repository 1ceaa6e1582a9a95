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
   Contact detection between two superellipsoids: bounding tests, the
   midway contact point, overlap along the normal and the contact radius.

   Conventions, written once: the normal n points from body i towards body j;
   the contact point X0 is the midway point (Houlsby 2009; Podlozhnyuk et al.
   2017, eqs. 22-23), the minimiser of max(F_i, F_j), where the two gradients
   are anti-parallel and F_i = F_j; branch vectors are X0 - X_i and X0 - X_j.
   The pair touches iff F_i(X0) = F_j(X0) < 0.

   The functions that run at every step of a pair in contact or near it (here
   and in superellipsoid_protocol.h) are gnu::hot: GCC places them together
   (.text.hot), so that their code shares few instruction-cache lines with the
   rest of LAMMPS. Not the paired shape evaluation (superellipsoid_shape.h):
   GCC's tuning for hot code gives it more instructions.
------------------------------------------------------------------------- */

#ifndef LMP_SUPERELLIPSOID_CONTACT_H
#define LMP_SUPERELLIPSOID_CONTACT_H

#include "superellipsoid_shape.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace SuperEllipsoid {

using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

// 15-axis separating-axis test of the oriented bounding boxes (half extents a, b, c
// along the body axes; Eberly 2008). True if a separating axis exists. axis_cache in
// [-1, 14] (-1: none) is tried first and set to the separating axis found; it is left
// unchanged when the boxes intersect. Never reports intersecting boxes as separated.
bool obb_separated(const Body &bi, const Body &bj, int &axis_cache);

enum class Formulation { MIDWAY, GEOMETRIC };
enum class ContactStatus { TOUCHING, SEPARATED, NOT_CONVERGED };

struct ContactGuess {
  bool valid;
  Vec3 point;    // space frame
  double nu;
  // hint, only the cost depends on it: false if the guess is the solution of a separated
  // pair, which with plane_rejection is first tested without the Hessians
  bool touching = true;
};

struct ContactSolution {
  ContactStatus status;
  bool touching;          // also decided when NOT_CONVERGED: the point lies inside both bodies
  int iterations;         // Newton iterations, all continuation stages included
  bool plane_rejected;    // SEPARATED by the plane through the warm start (plane_rejection)
  bool plane_kept;        // ... as proven with SolverSettings::kept_plane (no support functions)
  // plane_rejected and not plane_kept: upper bounds of h_i, h_j along normal that separated
  // (n.(X_j - X_i) > h_i + h_j), the KeptPlane of the next steps; 0 otherwise
  double plane_support_i, plane_support_j;
  bool box_separated;         // SEPARATED by the deferred box test (SolverSettings::box_axis)
  Vec3 point;                 // X0, always finite; the best point found when not converged
  double nu;                  // Lagrange multiplier, g_i + nu g_j = 0 (> 0)
  Vec3 normal;                // unit, from i towards j
  Formulation formulation;    // the one solved (GEOMETRIC may fall back to MIDWAY, see below)
  // G_i, G_j at X0, their slopes dG_i/dl along +n, dG_j/dl along -n and curvatures
  // d2G/dl2 there (from the Hessians where the last Newton step started: an estimate, 0 if
  // none) of a touching solution; compute_overlap starts from them (slopes and curvatures are
  // 0 when not converged); all 0 when not touching
  double radial_i, radial_j, slope_i, slope_j, curvature_i, curvature_j;
};

// a separating plane found at an earlier step (ContactSolution::plane_support_i, _j along its
// normal), carried to the present: upper bounds of h_i, h_j along the same normal now
// (rotation_chord() below)
struct KeptPlane {
  Vec3 normal;    // unit, from i towards j
  double support_i, support_j;
};

// body i at the warm start of a separated pair, as kept_plane_test() evaluated it there
struct GuessValues {
  bool valid = false;    // evaluated: the guess is a warm start (as solve_contact() takes one)
  double phi_i;          // scaled values of the solver (see detail::PairEval)
  Vec3 g_i;
};

struct SolverSettings {
  double angle_tol = 1e-10;    // converged when |g_i x g_j| <= angle_tol |g_i| |g_j| ...
  double value_tol = 1e-10;    // ... and |phi_i - phi_j| <= value_tol (dimensionless)
  int max_iterations = 40;     // per solve from a warm start and for the last stage
  int stages = 0;              // continuation stages of a new contact, 0: by shape
  double max_step = 0.25;      // step clamp, fraction of the smaller average radius
  // a warm start outside both bodies first tries the plane through the guess normal to
  // grad F_i (as separated_at_guess(), sharing the evaluation): if it separates the
  // bodies, the result is SEPARATED after 0 iterations with the guess as its point
  bool plane_rejection = false;
  // non-null: the caller's oriented-bounding-box test (obb_separated() with this axis cache),
  // deferred to after the plane rejection (for a pair whose boxes intersected at the last
  // step): boxes separated give SEPARATED after 0 iterations with box_separated set, the same
  // result as that test made first would give, and no Newton iteration is spent on the pair
  int *box_axis = nullptr;
  // non-null, with plane_rejection: a plane that separated the pair at an earlier step. Before
  // the plane test through the guess, body i alone is evaluated there: when the kept plane
  // proves that this test rejects (the guess outside body j, and the test's plane normal
  // within a distance of the kept one that the supports cannot bridge), the result is that of
  // the test, found without body j and the support functions. Results are the same as without
  const KeptPlane *kept_plane = nullptr;
  // non-null, with plane_rejection, for a separated pair's guess: kept_plane_test() at this
  // guess found no proof, and these are body i's values there (not evaluated again)
  const GuessValues *guess_values = nullptr;
};

// !guess.valid: robust start (centre-weighted point, then continuation from spheres).
// When the centre of one body lies deep inside the other, GEOMETRIC's min max(r_i G_i, r_j G_j)
// can sit on the cone point of G at that centre, where Newton cannot converge, and for very
// blocky bodies MIDWAY's F = gauge^n - 1 is -1 to round-off there (gauge^n underflows): a new
// contact that fails in one formulation is solved in the other (formulation says which one
// was solved).
ContactSolution solve_contact(const Body &bi, const Body &bj, Formulation form,
                              const ContactGuess &guess);
ContactSolution solve_contact(const Body &bi, const Body &bj, Formulation form,
                              const ContactGuess &guess, const SolverSettings &settings);

// A support function h(v) = max over the body of x.v (body frame) has Lipschitz constant R,
// the bound radius: an upper bound s of h along a space-frame direction n at one orientation
// gives s + R c at another, c = |R1^T n - R0^T n| <= 2 sin(theta/2), the chord of the
// rotation (angle theta) between the two, rotation_chord() of their unit quaternions
// (w, x, y, z). Chords of rotations through a third orientation add (triangle inequality),
// and a direction n' instead of n adds R |n' - n|.
double rotation_chord(const double q1[4], const double q0[4]);

// the kept-plane proof of solve_contact() (SolverSettings::kept_plane) made before it, for a
// separated pair's guess (guess.touching false) with plane_rejection: true if solve_contact()
// would return SEPARATED, plane_rejected and plane_kept, with the guess's point and nu and 0
// iterations. Else, for a valid warm start, values holds body i there (values.valid) for
// SolverSettings::guess_values: the same solution as with kept_plane, one evaluation less
bool kept_plane_test(const Body &bi, const Body &bj, Formulation form, const ContactGuess &guess,
                     const KeptPlane &kept, GuessValues &values);

struct Overlap {
  double delta;                 // l_i + l_j; negative (a gap estimate) if not touching
  Vec3 surface_i, surface_j;    // X0 + l_i n on body i, X0 - l_j n on body j
};
// 1-D safeguarded Newton on G along +n (body i) and -n (body j); meant for touching pairs
Overlap compute_overlap(const Body &bi, const Body &bj, const Vec3 &point, const Vec3 &normal);
// the same from a solution, starting from its values at X0
Overlap compute_overlap(const Body &bi, const Body &bj, const ContactSolution &sol);

enum class CurvatureMode { MEAN, GAUSSIAN };
// a = sqrt(R_eff delta), R_eff = 1/(k_i + k_j) with k = |K_M| (MEAN) or sqrt(K_G)
// (GAUSSIAN) at the surface points; capped to min(ri, rj), floored at 1e-4 min(ri, rj),
// a = min(ri, rj) when k_i + k_j vanishes. ri, rj: the caller's bounding radii.
double contact_radius(const Body &bi, const Body &bj, const Overlap &o, CurvatureMode mode,
                      double ri, double rj);
// the same rule from the curvature sum ksum = 1/R_eff, the overlap and rmin (also for walls)
double capped_contact_radius(double ksum, double delta, double rmin);

// ---------------------------------------------------------------------------

namespace detail {
  // added to |c_kl| = |A_k . B_l| (Eberly 2008): a near-parallel edge pair makes the
  // cross-product axis vanish, and round-off alone must not separate along it
  static constexpr double OBB_EPSILON = 1e-6;

  // pair values in units of L (y = X / L): phi dimensionless, g = d phi/dy (space frame),
  // H = d2 phi/dy2 in each body frame (rotated only when a Newton step needs it), valid
  // if hessian (evaluated only where a Newton step starts); nearby: not valid, but those of
  // the point where the Newton step to this one started (an estimate)
  struct PairEval {
    double phi_i, phi_j;
    Vec3 g_i, g_j;
    Mat3 H_i, H_j;
    bool hessian, nearby;
  };

  struct Iterate {
    Vec3 point;
    double nu;
    double merit;    // |r|^2 in scaled units
    PairEval e;
  };

  // separating-axis index tables: (k+1)%3, (k+2)%3
  static constexpr int NEXT1[3] = {1, 2, 0};
  static constexpr int NEXT2[3] = {2, 0, 1};

  struct Tolerance {
    double angle, value;
    int max_iterations;
    bool eager_hessian;    // trial points evaluated with their Hessians
    double roundoff;       // value test: |phi_i - phi_j| <= roundoff (1 + |phi|) suffices
  };

  struct ObbFrame;
  struct ObbTables;
  template <class T> bool obb_axis_separates(int axis, const Vec3 &a, const Vec3 &b, const T &t);
  // internal formulation of the continuation of very blocky pairs (see continuation()):
  // MIDWAY on (F + 1)^root - 1, root = s.pow_radial.value of stage shapes made for it;
  // newton() evaluates MIDWAY and maps the values with root_form()
  static constexpr Formulation MIDWAY_ROOT = static_cast<Formulation>(2);
  void root_form(const Body &bi, const Body &bj, PairEval &e);
  void scaled_values(const Body &b, Formulation form, double L, double h, const Vec3 &f, Mat3 *H,
                     double &phi, Vec3 &g);
  void evaluate(const Body &bi, const Body &bj, Formulation form, double L, const Vec3 &X,
                PairEval &e, bool hessian);
  void evaluate_one(const Body &b, Formulation form, double L, const Vec3 &X, double &phi, Vec3 &g);
  double merit(const PairEval &e, double nu);
  bool converged(const PairEval &e, const Tolerance &tol);
  double roundoff(const Body &bi, const Body &bj, double L);
  Tolerance tolerance(double angle, double value, int max_iterations, bool eager_hessian,
                      double roundoff);
  Mat3 rotate_symmetric(const Mat3 &R, const Mat3 &H, bool block = false);
  bool solve4(Mat4 A, Vec4 b, Vec4 &x);
  bool schur_step(const Mat3 &A, const Vec3 &b, const Vec3 &c, const Vec4 &r, Vec4 &p);
  Vec4 newton_step(const Mat3 &A, const PairEval &e, double nu, double lambda);
  bool newton(const Body &bi, const Body &bj, Formulation form, double L, double max_step,
              const Tolerance &tol, Iterate &cur, int &iterations);
  bool finite(const Vec3 &v);
  bool warm_start(const ContactGuess &guess);    // a guess solve_contact() starts from
  // normal: g_i / |g_i| at it, if the caller has it already
  ContactSolution finish(const Body &bi, const Body &bj, double L, const Iterate &it,
                         bool converged, int iterations, Formulation form,
                         const Vec3 *normal = nullptr);
  void radial_at_point(const Body &b, Formulation form, double L, double phi, double gnorm,
                       const Mat3 *H, const Vec3 &n, double &radial, double &slope,
                       double &curvature);
  bool better(const Iterate &a, const Iterate &b);
  double solver_scale(const Body &bi, const Body &bj);
  int automatic_stages(const Shape &si, const Shape &sj);
  Shape stage_shape(const Shape &s, double t);
  bool continuation(const Body &bi, const Body &bj, Formulation form, double L,
                    const SolverSettings &set, double roundoff, Iterate &best, int &iterations);
  bool midway_polish(const Body &bi, const Body &bj, double L, const SolverSettings &set,
                     double roundoff, Iterate &it, int &iterations);
  bool continuation_stages(const Body &bi, const Body &bj, Formulation form, double L,
                           const SolverSettings &set, double roundoff, Iterate &cur,
                           int &iterations);
  // above this blockiness MIDWAY's continuation solves on (F + 1)^(1/m) - 1 (continuation())
  static constexpr double ROOT_BLOCKINESS = 10.0;
  bool slab_separates(double d, double hi, double hj, double margin = 1e-12);
  bool plane_separates(const Body &bi, const Body &bj, const Vec3 &n, double *support = nullptr);
  bool kept_plane_rejects(const Body &bi, const Body &bj, const Vec3 &X, double phi_i,
                          const Vec3 &g_i, const KeptPlane &kept);
  struct SurfaceSearch;    // distance to a body's surface along a line, one step at a time
  void surface_searches(SurfaceSearch &a, SurfaceSearch &b);
  double inverse_radius(const Vec3 &g, const Mat3 &H, CurvatureMode mode);
  double curvature_sum(const Body &bi, const Body &bj, const Overlap &o, CurvatureMode mode);
}    // namespace detail

/* ---------------------------------------------------------------------- */

/* ----------------------------------------------------------------------
   OBB separating axes (Eberly 2008, table 1): 0-2 the face normals A_k of box i,
   3-5 the face normals B_l of box j, 6-14 the edge cross products A_k x B_l
   (k = (axis-6)/3, l = (axis-6)%3). c = A^T B, d = A^T (X_j - X_i). The cached
   axis is tested with only the entries it needs (ObbFrame), the others with all of
   them (ObbTables); both compute every entry as the same sum, so the tests agree.
------------------------------------------------------------------------- */

struct detail::ObbFrame {
  const Mat3 &ri, &rj;
  Vec3 D;    // X_j - X_i
  double c(int k, int l) const
  {
    return ri(0, k) * rj(0, l) + ri(1, k) * rj(1, l) + ri(2, k) * rj(2, l);
  }
  double absc(int k, int l) const { return std::fabs(c(k, l)) + OBB_EPSILON; }
  double d(int k) const { return ri(0, k) * D[0] + ri(1, k) * D[1] + ri(2, k) * D[2]; }
};

struct detail::ObbTables {
  Mat3 cm, absm;
  Vec3 dv;
  explicit ObbTables(const ObbFrame &f)
  {
    for (int k = 0; k < 3; ++k) {
      for (int l = 0; l < 3; ++l) {
        cm(k, l) = f.c(k, l);
        absm(k, l) = std::fabs(cm(k, l)) + OBB_EPSILON;
      }
      dv[k] = f.d(k);
    }
  }
  double c(int k, int l) const { return cm(k, l); }
  double absc(int k, int l) const { return absm(k, l); }
  double d(int k) const { return dv[k]; }
};

template <class T>
inline bool detail::obb_axis_separates(int axis, const Vec3 &a, const Vec3 &b, const T &t)
{
  double r0, r1, r;
  if (axis < 3) {
    const int k = axis;
    r0 = a[k];
    r1 = b[0] * t.absc(k, 0) + b[1] * t.absc(k, 1) + b[2] * t.absc(k, 2);
    r = std::fabs(t.d(k));
  } else if (axis < 6) {
    const int l = axis - 3;
    r0 = a[0] * t.absc(0, l) + a[1] * t.absc(1, l) + a[2] * t.absc(2, l);
    r1 = b[l];
    r = std::fabs(t.c(0, l) * t.d(0) + t.c(1, l) * t.d(1) + t.c(2, l) * t.d(2));
  } else {
    const int k = (axis - 6) / 3, l = axis - 6 - 3 * k;
    const int k1 = NEXT1[k], k2 = NEXT2[k], l1 = NEXT1[l], l2 = NEXT2[l];
    r0 = a[k1] * t.absc(k2, l) + a[k2] * t.absc(k1, l);
    r1 = b[l1] * t.absc(k, l2) + b[l2] * t.absc(k, l1);
    r = std::fabs(t.c(k1, l) * t.d(k2) - t.c(k2, l) * t.d(k1));
  }
  return r > r0 + r1;
}

[[gnu::hot]] inline bool obb_separated(const Body &bi, const Body &bj, int &axis_cache)
{
  const detail::ObbFrame frame = {bi.rot, bj.rot, bj.center - bi.center};
  const Vec3 &a = bi.shape->half, &b = bj.shape->half;

  if (axis_cache >= 0 && axis_cache < 15 && detail::obb_axis_separates(axis_cache, a, b, frame))
    return true;
  const detail::ObbTables tables(frame);
  for (int axis = 0; axis < 15; ++axis) {
    if (axis == axis_cache) continue;
    if (detail::obb_axis_separates(axis, a, b, tables)) {
      axis_cache = axis;
      return true;
    }
  }
  return false;
}

/* ----------------------------------------------------------------------
   midway system in units of L (y = X/L), so that r and J are dimensionless. L is
   the smaller Shape::solver_scale: the smaller average radius, except for elongated
   bodies (aspect > ELONGATED), where it is ELONGATED times the smaller half axis: in
   units of the average radius a needle's thin axes make |g| of its sides large
   against the values, and Newton from a sphere's solution stalls on their slopes
   (100:1 needles tip on side: 45% of new contacts did not converge). The step clamp
   stays a fraction of the smaller average radius.
     phi = F (MIDWAY) or (r/L) G (GEOMETRIC, r = average radius)
     r = [ g_i + nu g_j ; phi_i - phi_j ]
     J = [ H_i + nu H_j   g_j ; (g_i - g_j)^T   0 ]
------------------------------------------------------------------------- */

// MIDWAY values (phi = F, g, H as scaled_values()) mapped to MIDWAY_ROOT of each body:
// phi = h^root - 1 (h = F + 1), g' = c g, H' = c [ H + (root - 1)/h g_b g_b^T ] with
// c = root h^root / h and g_b = R^T g in the body frame (as radial_from_shape() with root
// for 1/n1); std::pow, a cold path
[[gnu::noinline, gnu::cold]] inline void detail::root_form(const Body &bi, const Body &bj,
                                                           PairEval &e)
{
  const Body *const b[2] = {&bi, &bj};
  double *const phi[2] = {&e.phi_i, &e.phi_j};
  Vec3 *const g[2] = {&e.g_i, &e.g_j};
  Mat3 *const H[2] = {&e.H_i, &e.H_j};
  for (int k = 0; k < 2; ++k) {
    const double root = b[k]->shape->pow_radial.value, h = *phi[k] + 1.0;
    if (h <= CENTRE_H) {
      *phi[k] = std::pow(std::max(h, 0.0), root) - 1.0;
      g[k]->setZero();
      if (e.hessian) H[k]->setZero();
      continue;
    }
    const double gauge = std::pow(h, root), c = root * gauge / h;
    *phi[k] = gauge - 1.0;
    if (e.hessian) {
      const Vec3 gb = b[k]->rot.transpose() * *g[k];
      *H[k] = c * (*H[k] + ((root - 1.0) / h) * (gb * gb.transpose()));
    }
    *g[k] *= c;
  }
}

// phi, g (space frame) and H (body frame, if not null) of one body in units of L from
// h = f + 1, grad f and hess f (H holds hess f on entry)
inline void detail::scaled_values(const Body &b, Formulation form, double L, double h,
                                  const Vec3 &f, Mat3 *H, double &phi, Vec3 &g)
{
  double scale = L;    // d/dy = L d/dX
  Vec3 grad = f;
  if (form == Formulation::MIDWAY) {
    phi = h - 1.0;
  } else {    // radial_local()
    const double c = b.shape->avg_radius / L;
    phi = c * radial_from_shape(*b.shape, h, f, &grad, H);
    scale *= c;
  }
  g = b.rot * (scale * grad);
  if (H) *H *= scale * L;
}

// phi and g are the same with and without the Hessians, and the same as evaluate_one() of
// each body; out of line (four call sites)
[[gnu::noinline, gnu::hot]] inline void detail::evaluate(const Body &bi, const Body &bj,
                                                         Formulation form, double L, const Vec3 &X,
                                                         PairEval &e, bool hessian)
{
  const Vec3 xi = bi.rot.transpose() * (X - bi.center);
  const Vec3 xj = bj.rot.transpose() * (X - bj.center);
  Vec3 fi, fj;
  Mat3 *Hi = hessian ? &e.H_i : nullptr, *Hj = hessian ? &e.H_j : nullptr;
  double hi, hj;    // f + 1 of both bodies, evaluated together
  shape_plus_one_pair(*bi.shape, xi, &fi, Hi, hi, *bj.shape, xj, &fj, Hj, hj);
  scaled_values(bi, form, L, hi, fi, Hi, e.phi_i, e.g_i);
  scaled_values(bj, form, L, hj, fj, Hj, e.phi_j, e.g_j);
  e.hessian = hessian;
  e.nearby = false;
}

inline void detail::evaluate_one(const Body &b, Formulation form, double L, const Vec3 &X,
                                 double &phi, Vec3 &g)
{
  Vec3 f;
  const double h = shape_plus_one(*b.shape, b.rot.transpose() * (X - b.center), &f, nullptr);
  scaled_values(b, form, L, h, f, nullptr, phi, g);
}

inline double detail::merit(const PairEval &e, double nu)
{
  const double dphi = e.phi_i - e.phi_j;
  const double m = (e.g_i + nu * e.g_j).squaredNorm() + dphi * dphi;
  return std::isfinite(m) ? m : HUGE_VAL;
}

// the midway point: gradients anti-parallel (g_i + nu g_j = 0) and equal values (phi_i = phi_j),
// the two conditions of the contact point; the values to the round-off
// floor where that is larger
inline bool detail::converged(const PairEval &e, const Tolerance &tol)
{
  const double dphi = std::fabs(e.phi_i - e.phi_j);
  if (!(dphi <= tol.value) &&
      !(dphi <= tol.roundoff * (1.0 + std::max(std::fabs(e.phi_i), std::fabs(e.phi_j)))))
    return false;
  if (!(e.g_i.dot(e.g_j) < 0.0)) return false;
  const double sin2 = e.g_i.cross(e.g_j).squaredNorm();
  return sin2 <= tol.angle * tol.angle * e.g_i.squaredNorm() * e.g_j.squaredNorm();
}

/* ----------------------------------------------------------------------
   round-off floor of the convergence tests: f + 1 is homogeneous of degree n1, so F
   carries n1 eps |F + 1| of the rounding of x, and Newton places X only to its ulp,
   eps |X|; the direction of grad F turns by ~ n eps |X| / L per ulp (curvature n / L
   near edges). Below 16 eps n (4 + |X_i| / L) (Shape::roundoff; |X| <= |X_i| + 3 L at
   the midway point of a pair that passed the bounding tests; times 1 + |phi| for the
   values) neither test can be met: for MIDWAY between blocky bodies far apart F grows
   as gauge^n (1e6 at n = 50 for a gap of 1/3 of the size), where a fixed value tolerance
   of 1e-10 is below its ulp. Measured floor: below 2 eps n (1 + |X| / L) (1 + |phi|).
   Up to n = ROOT_BLOCKINESS the position is left out (4 + 0): the floor stays below the
   tolerances of 1e-10 for |X| < 3e3 L there, and its cost off the path of common shapes.
------------------------------------------------------------------------- */

inline double detail::roundoff(const Body &bi, const Body &bj, double L)
{
  const double r = std::max(bi.shape->roundoff, bj.shape->roundoff);
  if (r <= 16.0 * std::numeric_limits<double>::epsilon() * ROOT_BLOCKINESS) return 4.0 * r;
  return r * (4.0 + bi.center.cwiseAbs().maxCoeff() / L);
}

inline detail::Tolerance detail::tolerance(double angle, double value, int max_iterations,
                                           bool eager_hessian, double roundoff)
{
  return {std::max(angle, roundoff), value, max_iterations, eager_hessian, roundoff};
}

// R H R^T of a symmetric H, computing the 6 distinct entries. block: H(0,2) = H(1,2) = 0,
// as for every Hessian of f (not of G), whose zero products are left out (same result)
inline Mat3 detail::rotate_symmetric(const Mat3 &R, const Mat3 &H, bool block)
{
  Mat3 T;
  if (block) {
    for (int a = 0; a < 3; ++a) {
      T(a, 0) = R(a, 0) * H(0, 0) + R(a, 1) * H(1, 0);
      T(a, 1) = R(a, 0) * H(0, 1) + R(a, 1) * H(1, 1);
      T(a, 2) = R(a, 2) * H(2, 2);
    }
  } else {
    T = R * H;
  }
  Mat3 M;
  for (int a = 0; a < 3; ++a)
    for (int b = a; b < 3; ++b) M(a, b) = M(b, a) = T.row(a).dot(R.row(b));
  return M;
}

// Gaussian elimination with partial pivoting; false if a pivot is tiny relative to the
// largest (near singular) or the result is not finite
inline bool detail::solve4(Mat4 A, Vec4 b, Vec4 &x)
{
  double pmax = 0.0, pmin = HUGE_VAL;
  for (int k = 0; k < 4; ++k) {
    int p = k;
    for (int i = k + 1; i < 4; ++i)
      if (std::fabs(A(i, k)) > std::fabs(A(p, k))) p = i;
    if (p != k) {
      A.row(k).swap(A.row(p));
      std::swap(b[k], b[p]);
    }
    const double piv = std::fabs(A(k, k));
    pmax = std::max(pmax, piv);
    pmin = std::min(pmin, piv);
    if (piv == 0.0) return false;
    for (int i = k + 1; i < 4; ++i) {
      const double m = A(i, k) / A(k, k);
      for (int j = k + 1; j < 4; ++j) A(i, j) -= m * A(k, j);
      b[i] -= m * b[k];
    }
  }
  if (pmin < 1e-13 * pmax) return false;
  for (int k = 3; k >= 0; --k) {
    double s = b[k];
    for (int j = k + 1; j < 4; ++j) s -= A(k, j) * x[j];
    x[k] = s / A(k, k);
  }
  return x.allFinite();
}

// J p = -r through the Schur complement of A = H_i + nu H_j (symmetric positive
// semi-definite): p = -A^-1 (r1 + b dnu), c.p = -r2, A^-1 = adj(A)/det(A).
// Flat faces in contact make A near singular along the faces (|x|^(n-2) -> 0, exactly 0
// on an axis): there A + eps I with eps = 1e-12 tr A keeps the Newton step along the
// faces (a regularisation of the whole 4x4 system, scaled by tr(J^T J), would swamp
// their small but real curvature and stall the solve). False if that fails too.
[[gnu::hot]] inline bool detail::schur_step(const Mat3 &A_in, const Vec3 &b, const Vec3 &c,
                                            const Vec4 &r, Vec4 &p)
{
  Mat3 A = A_in;
  Mat3 adj = adjugate_symmetric(A);
  double det = A(0, 0) * adj(0, 0) + A(0, 1) * adj(0, 1) + A(0, 2) * adj(0, 2);
  const double trace = A.trace();
  if (!(det > 1e-12 * trace * trace * trace)) {
    A.diagonal().array() += 1e-12 * trace;
    adj = adjugate_symmetric(A);
    det = A(0, 0) * adj(0, 0) + A(0, 1) * adj(0, 1) + A(0, 2) * adj(0, 2);
    if (!(det > 0.0)) return false;
  }
  const Vec3 y = adj * r.head<3>(), z = adj * b;    // det A^-1 r1, det A^-1 b
  const double denom = c.dot(z);
  if (!(std::fabs(denom) > 1e-14 * c.norm() * z.norm())) return false;
  p[3] = (r[3] * det - c.dot(y)) / denom;
  p.head<3>() = -(y + p[3] * z) / det;
  return p.allFinite();
}

// Newton step J p = -r; near singular J (flat faces in contact) or lambda > 0:
// Tikhonov-regularised least squares (J^T J + lambda I) p = -J^T r
[[gnu::hot]] inline Vec4 detail::newton_step(const Mat3 &A, const PairEval &e, double nu,
                                             double lambda)
{
  Vec4 r;
  r.head<3>() = e.g_i + nu * e.g_j;
  r[3] = e.phi_i - e.phi_j;
  const Vec3 c = e.g_i - e.g_j;
  Vec4 p;
  if (lambda == 0.0 && schur_step(A, e.g_j, c, r, p)) return p;

  Mat4 J;
  J.topLeftCorner<3, 3>() = A;
  J.topRightCorner<3, 1>() = e.g_j;
  J.bottomLeftCorner<1, 3>() = c.transpose();
  J(3, 3) = 0.0;
  if (lambda == 0.0 && solve4(J, -r, p)) return p;
  const Mat4 JtJ = J.transpose() * J;
  const double scale = JtJ.trace() / 4.0;
  double reg = std::max(lambda, 1e-10) * scale + 1e-300;
  for (int attempt = 0; attempt < 8; ++attempt, reg *= 100.0)
    if (solve4(JtJ + reg * Mat4::Identity(), -J.transpose() * r, p)) return p;
  return -r;    // steepest-descent-like fallback, still finite
}

/* ----------------------------------------------------------------------
   damped Newton from cur (evaluated): step clamp |dX| <= max_step L, nu kept
   >= nu/10, Armijo backtracking on |r|^2; a failed line search raises the
   Tikhonov parameter. |r| never increases, so cur ends as the best iterate.
   From a warm start trial points are evaluated without the Hessians (most are
   the last iterate), added when a step starts there; in the continuation, where
   most are not the last, with them. Returns true when converged.
------------------------------------------------------------------------- */

// noclone, and the continuation's functions noipa: one body of newton() for warm and cold solves,
// the cold paths out of the inliner's budget for the unit (a clone of newton() for the
// continuation's constants cost the pair loop the inlining of shape_plus_one(), +1.3%)
[[gnu::noclone, gnu::hot]] inline bool detail::newton(const Body &bi, const Body &bj,
                                                      Formulation form, double L, double max_step,
                                                      const Tolerance &tol, Iterate &cur,
                                                      int &iterations)
{
  double lambda = 0.0;
  Iterate trial;
  const Formulation eval_form = (form == MIDWAY_ROOT) ? Formulation::MIDWAY : form;
  for (int it = 0;; ++it) {
    if (converged(cur.e, tol)) return true;
    if (it == tol.max_iterations) return false;
    ++iterations;
    if (!cur.e.hessian) {
      evaluate(bi, bj, eval_form, L, cur.point, cur.e, true);
      if (form == MIDWAY_ROOT) root_form(bi, bj, cur.e);
    }

    const bool block = (form == Formulation::MIDWAY);
    const Mat3 A = rotate_symmetric(bi.rot, cur.e.H_i, block) +
        cur.nu * rotate_symmetric(bj.rot, cur.e.H_j, block);
    const Vec4 p = newton_step(A, cur.e, cur.nu, lambda);
    // the root of |p|^2 only for a step that may need the clamp (most do not): the same t
    const double py2 = p.head<3>().squaredNorm();
    double t = 1.0;
    if (py2 > 0.99 * max_step * max_step) {
      const double py = std::sqrt(py2);
      if (py > max_step) t = max_step / py;
    }
    if (cur.nu + t * p[3] < 0.1 * cur.nu) t = 0.9 * cur.nu / -p[3];

    // directional derivative of |r|^2 along p: 2 r . (J p)
    const Vec3 r1 = cur.e.g_i + cur.nu * cur.e.g_j;
    const double r2 = cur.e.phi_i - cur.e.phi_j;
    const Vec3 Jp1 = A * p.head<3>() + p[3] * cur.e.g_j;
    const double Jp2 = (cur.e.g_i - cur.e.g_j).dot(p.head<3>());
    const double slope = std::min(2.0 * (r1.dot(Jp1) + r2 * Jp2), 0.0);

    bool accepted = false;
    for (int ls = 0; ls < 12 && !accepted; ++ls, t *= 0.5) {
      trial.point = cur.point + (t * L) * p.head<3>();
      trial.nu = cur.nu + t * p[3];
      evaluate(bi, bj, eval_form, L, trial.point, trial.e, tol.eager_hessian);
      if (form == MIDWAY_ROOT) root_form(bi, bj, trial.e);
      trial.merit = merit(trial.e, trial.nu);
      accepted = trial.merit <= cur.merit + 1e-4 * t * slope;
    }
    // the trial taken (accepted, or still better) becomes cur; one without Hessians keeps
    // those of the step's start (cur's already), as an estimate
    if (accepted || trial.merit < cur.merit) {
      if (trial.e.hessian) {
        cur = trial;
      } else {
        cur.point = trial.point;
        cur.nu = trial.nu;
        cur.merit = trial.merit;
        cur.e.phi_i = trial.e.phi_i;
        cur.e.phi_j = trial.e.phi_j;
        cur.e.g_i = trial.e.g_i;
        cur.e.g_j = trial.e.g_j;
        cur.e.hessian = false;
        cur.e.nearby = true;
      }
    }
    if (accepted) {
      lambda = 0.0;
    } else {
      lambda = (lambda == 0.0) ? 1e-6 : 100.0 * lambda;
      if (lambda > 1e6) return false;
    }
  }
}

inline bool detail::finite(const Vec3 &v)
{
  return v.allFinite();
}

inline bool detail::warm_start(const ContactGuess &guess)
{
  return guess.valid && finite(guess.point) && guess.nu > 0.0 && std::isfinite(guess.nu);
}

inline bool detail::better(const Iterate &a, const Iterate &b)
{
  return a.merit < b.merit;
}

inline double detail::solver_scale(const Body &bi, const Body &bj)
{
  return std::min(bi.shape->solver_scale, bj.shape->solver_scale);
}

/* ----------------------------------------------------------------------
   G, |grad G| and (H not null, in the body frame) d2G/dl2 along the unit normal n
   (either sign) at X0 from the solver's scaled values (gnorm = |g|): GEOMETRIC phi = (r/L) G,
   g = r grad G, H = r L hess G; MIDWAY phi = F, g = L grad f, H = L^2 hess f, and with
   h = f + 1, G = h^(1/n1) - 1, f' = |grad f| (g parallel to n):
     G' = h^(1/n1) / (n1 h) f',  G'' = h^(1/n1) / (n1 h) [ f'' + (1/n1 - 1) f'^2 / h ]
------------------------------------------------------------------------- */

[[gnu::always_inline]] inline void detail::radial_at_point(const Body &b, Formulation form,
                                                           double L, double phi, double gnorm,
                                                           const Mat3 *H, const Vec3 &n,
                                                           double &radial, double &slope,
                                                           double &curvature)
{
  const Shape &s = *b.shape;
  curvature = 0.0;
  double vHv = 0.0;
  if (H) {
    const Vec3 v = b.rot.transpose() * n;
    const Mat3 &M = *H;
    // MIDWAY: M(0,2) = M(1,2) = 0 (a Hessian of f), left out of v.(M v) (the same sums)
    if (form == Formulation::MIDWAY)
      vHv = v[0] * (M(0, 0) * v[0] + M(0, 1) * v[1]) + v[1] * (M(1, 0) * v[0] + M(1, 1) * v[1]) +
          v[2] * (M(2, 2) * v[2]);
    else
      vHv = v.dot(M * v);
  }
  if (form == Formulation::GEOMETRIC) {
    radial = phi * L / s.avg_radius;
    slope = gnorm / s.avg_radius;
    if (H) curvature = vHv / (s.avg_radius * L);
  } else {
    const double h = phi + 1.0, gauge = power(std::max(h, 0.0), s.pow_radial);
    radial = gauge - 1.0;
    slope = 0.0;
    if (h > CENTRE_H) {
      const double scale = gauge / (s.n1 * h), df = gnorm / L;
      slope = scale * df;
      if (H) curvature = scale * (vHv / (L * L) + (s.pow_radial.value - 1.0) * df * df / h);
    }
  }
}

[[gnu::hot]] inline ContactSolution detail::finish(const Body &bi, const Body &bj, double L,
                                                   const Iterate &it, bool converged,
                                                   int iterations, Formulation form,
                                                   const Vec3 *normal)
{
  ContactSolution sol;
  sol.formulation = form;
  sol.iterations = iterations;
  sol.plane_rejected = false;
  sol.plane_kept = false;
  sol.plane_support_i = sol.plane_support_j = 0.0;
  sol.box_separated = false;
  sol.point = it.point;
  sol.nu = it.nu;
  double gi_norm = -1.0;    // |g_i|, once computed
  if (converged) {
    if (normal) {
      sol.normal = *normal;
    } else {
      gi_norm = it.e.g_i.norm();
      sol.normal = it.e.g_i / gi_norm;
    }
  } else {
    // best estimate: the bisector of the two outward normals
    const double ni = it.e.g_i.norm(), nj = it.e.g_j.norm();
    gi_norm = ni;
    Vec3 n = Vec3::Zero();
    if (ni > 0.0) n += it.e.g_i / ni;
    if (nj > 0.0) n -= it.e.g_j / nj;
    const double len = n.norm();
    sol.normal = (len > 0.0 && std::isfinite(len)) ? Vec3(n / len) : Vec3(1.0, 0.0, 0.0);
  }
  sol.touching = std::max(it.e.phi_i, it.e.phi_j) < 0.0;
  if (!converged)
    sol.status = ContactStatus::NOT_CONVERGED;
  else
    sol.status = sol.touching ? ContactStatus::TOUCHING : ContactStatus::SEPARATED;
  sol.radial_i = sol.radial_j = sol.slope_i = sol.slope_j = 0.0;
  sol.curvature_i = sol.curvature_j = 0.0;
  if (!sol.touching) return sol;
  const bool curv = converged && (it.e.hessian || it.e.nearby);
  if (gi_norm < 0.0) gi_norm = it.e.g_i.norm();
  radial_at_point(bi, form, L, it.e.phi_i, gi_norm, curv ? &it.e.H_i : nullptr, sol.normal,
                  sol.radial_i, sol.slope_i, sol.curvature_i);
  radial_at_point(bj, form, L, it.e.phi_j, it.e.g_j.norm(), curv ? &it.e.H_j : nullptr, sol.normal,
                  sol.radial_j, sol.slope_j, sol.curvature_j);
  if (!converged) sol.slope_i = sol.slope_j = 0.0;
  return sol;
}

/* ----------------------------------------------------------------------
   new contacts: start from the sphere solution (centre-weighted point on the line
   of centres, spheres of the average radii, exact), then morph both bodies to
   their true shape in K stages (half axes and exponents interpolated linearly),
   solving each stage loosely from the previous one and the last one fully.
   Elongated bodies (aspect > ELONGATED) morph their half axes geometrically, the
   same ratio per stage, in ceil(log2(aspect / ELONGATED)) more stages: linearly, a
   100:1 needle's thin axes shrink from 34 to 1 mostly in the last stage, whose
   solution then lies far from the previous one.
   MIDWAY with a blockiness above ROOT_BLOCKINESS: F + 1 = gauge^n1, so a stage
   multiplies the mismatch F_i / F_j left by the last (to 2e3 at n = 100) and Newton on
   F can stall (nu -> 0 where |grad F_i| dominates |r|). The stages then solve on
   phi = (F + 1)^(1/m) - 1, m = min(n1_i, n1_j): the same midway point (one increasing
   map of both values), and convex, as the gauge^(n1/m) - 1 of each (n1/m >= 1; it is G
   for equal n1); Newton on F polishes the result from there (nu by least squares from
   the gradients). For unlike n1 (100 and 2: gauge_i^50 on i) that can still stall: the
   fallbacks are the stages of GEOMETRIC (r G, no power of the gauge), polished on F,
   then the stages on F.
------------------------------------------------------------------------- */

inline int detail::automatic_stages(const Shape &si, const Shape &sj)
{
  const double nmax = std::max(std::max(si.n1, si.n2), std::max(sj.n1, sj.n2));
  const double aspect =
      std::max(si.half.maxCoeff() / si.half.minCoeff(), sj.half.maxCoeff() / sj.half.minCoeff());
  int k = 1 + static_cast<int>(std::ceil((nmax - 2.0) / 2.0));
  if (aspect > 2.0) ++k;
  // very blocky: more, smaller stages (Newton drifts along a near-flat face whose edge the
  // last stage moved too far)
  k = std::min(k, (nmax > ROOT_BLOCKINESS) ? 9 : 6);
  if (aspect > ELONGATED) k += static_cast<int>(std::ceil(std::log2(aspect / ELONGATED)));
  return k;
}

// the shape of stage t in (0, 1) of the continuation: from the sphere of the average radius
// r to s, half axes r + t (h - r) (elongated: r (h / r)^t), exponents 2 + t (n - 2)
inline Shape detail::stage_shape(const Shape &s, double t)
{
  const double r = s.avg_radius;
  Vec3 h = (1.0 - t) * Vec3::Constant(r) + t * s.half;
  if (s.aspect > ELONGATED)
    for (int k = 0; k < 3; ++k) h[k] = r * std::pow(s.half[k] / r, t);
  return make_shape(h[0], h[1], h[2], 2.0 + t * (s.n1 - 2.0), 2.0 + t * (s.n2 - 2.0), false);
}

[[gnu::noipa]] inline bool detail::continuation(const Body &bi, const Body &bj, Formulation form,
                                                double L, const SolverSettings &set,
                                                double roundoff, Iterate &best, int &iterations)
{
  const Shape &si = *bi.shape, &sj = *bj.shape;
  const double nmax = std::max(std::max(si.n1, si.n2), std::max(sj.n1, sj.n2));
  if (form == Formulation::MIDWAY && nmax > ROOT_BLOCKINESS) {
    continuation_stages(bi, bj, MIDWAY_ROOT, L, set, roundoff, best, iterations);
    if (midway_polish(bi, bj, L, set, roundoff, best, iterations)) return true;
    Iterate other;
    continuation_stages(bi, bj, Formulation::GEOMETRIC, L, set, roundoff, other, iterations);
    const bool ok = midway_polish(bi, bj, L, set, roundoff, other, iterations);
    if (ok || better(other, best)) best = other;
    if (ok) return true;
    if (continuation_stages(bi, bj, form, L, set, roundoff, other, iterations)) {
      best = other;
      return true;
    }
    if (better(other, best)) best = other;
    return false;
  }
  return continuation_stages(bi, bj, form, L, set, roundoff, best, iterations);
}

// Newton on F from a point of another objective, nu by least squares from the gradients there
[[gnu::noipa]] inline bool detail::midway_polish(const Body &bi, const Body &bj, double L,
                                                 const SolverSettings &set, double roundoff,
                                                 Iterate &it, int &iterations)
{
  evaluate(bi, bj, Formulation::MIDWAY, L, it.point, it.e, true);
  const double nu = -it.e.g_i.dot(it.e.g_j) / it.e.g_j.squaredNorm();
  if (nu > 0.0 && std::isfinite(nu)) it.nu = nu;
  it.merit = merit(it.e, it.nu);
  const Tolerance full =
      tolerance(set.angle_tol, set.value_tol, set.max_iterations, true, roundoff);
  return newton(bi, bj, Formulation::MIDWAY, L, set.max_step, full, it, iterations);
}

// form: MIDWAY, GEOMETRIC or MIDWAY_ROOT
[[gnu::noipa]] inline bool detail::continuation_stages(const Body &bi, const Body &bj,
                                                       Formulation form, double L,
                                                       const SolverSettings &set, double roundoff,
                                                       Iterate &cur, int &iterations)
{
  const Shape &si = *bi.shape, &sj = *bj.shape;
  const double ri = si.avg_radius, rj = sj.avg_radius;
  const Vec3 D = bj.center - bi.center;
  const double dist = D.norm();
  const Vec3 e = (dist > 0.0) ? Vec3(D / dist) : Vec3(1.0, 0.0, 0.0);

  if (form != Formulation::GEOMETRIC) {
    cur.point = bi.center + (ri / (ri + rj) * dist) * e;
    cur.nu = rj / ri;
  } else {
    cur.point = bi.center + (0.5 * (dist + ri - rj)) * e;
    cur.nu = 1.0;
  }

  const int stages = (set.stages > 0) ? set.stages : automatic_stages(si, sj);
  const Tolerance loose = tolerance(1e-3, 1e-3, 8, true, roundoff);
  // very blocky: twice the iterations for the last stage, which may still have a face of the
  // true shape to cross
  const double nmax = std::max(std::max(si.n1, si.n2), std::max(sj.n1, sj.n2));
  const int last = (nmax > ROOT_BLOCKINESS) ? 2 * set.max_iterations : set.max_iterations;
  const Tolerance full = tolerance(set.angle_tol, set.value_tol, last, true, roundoff);
  bool ok = false;
  for (int k = 1; k <= stages; ++k) {
    const double t = static_cast<double>(k) / stages;
    Shape mi = (k == stages) ? si : stage_shape(si, t),
          mj = (k == stages) ? sj : stage_shape(sj, t);
    if (form == MIDWAY_ROOT) mi.pow_radial = mj.pow_radial = {0, 0, 1.0 / std::min(mi.n1, mj.n1)};
    const Body b1 = {&mi, bi.center, bi.rot}, b2 = {&mj, bj.center, bj.rot};
    evaluate(b1, b2, (form == MIDWAY_ROOT) ? Formulation::MIDWAY : form, L, cur.point, cur.e, true);
    if (form == MIDWAY_ROOT) root_form(b1, b2, cur.e);
    cur.merit = merit(cur.e, cur.nu);
    ok = newton(b1, b2, form, L, set.max_step, (k == stages) ? full : loose, cur, iterations);
  }
  return ok;
}

/* ---------------------------------------------------------------------- */

[[gnu::hot]] inline ContactSolution solve_contact(const Body &bi, const Body &bj, Formulation form,
                                                  const ContactGuess &guess,
                                                  const SolverSettings &set)
{
  const double L = detail::solver_scale(bi, bj);
  // the step clamp in units of L (x (r / r) is x exactly: unchanged unless elongated)
  const double max_step = set.max_step * (std::min(bi.shape->avg_radius, bj.shape->avg_radius) / L);
  int iterations = 0;

  detail::Iterate warm;
  warm.merit = HUGE_VAL;
  const bool warm_start = detail::warm_start(guess);
  if (warm_start) {
    warm.point = guess.point;
    warm.nu = guess.nu;
    const bool hessian = !set.plane_rejection || guess.touching;
    if (!hessian && (set.kept_plane || set.guess_values)) {
      // body i alone first: the kept plane may prove what the plane test below finds
      GuessValues at_guess;
      bool proven = false;
      if (set.guess_values)
        at_guess = *set.guess_values;
      else
        proven = kept_plane_test(bi, bj, form, guess, *set.kept_plane, at_guess);
      warm.e.phi_i = at_guess.phi_i;
      warm.e.g_i = at_guess.g_i;
      if (proven) {
        warm.e.phi_j = 1.0;    // outside body j, as proven (finish() reads only its sign)
        const Vec3 n = warm.e.g_i / warm.e.g_i.norm();    // as the plane test below
        ContactSolution sol = detail::finish(bi, bj, L, warm, true, 0, form, &n);
        sol.plane_rejected = sol.plane_kept = true;
        return sol;
      }
      detail::evaluate_one(bj, form, L, warm.point, warm.e.phi_j, warm.e.g_j);
      warm.e.hessian = warm.e.nearby = false;
    } else {
      detail::evaluate(bi, bj, form, L, warm.point, warm.e, hessian);
    }
    if (set.plane_rejection && warm.e.phi_i > 0.0 && warm.e.phi_j > 0.0) {
      const double len = warm.e.g_i.norm();
      double support[2];
      const Vec3 n = warm.e.g_i / len;
      if (len > 0.0 && std::isfinite(len) && detail::plane_separates(bi, bj, n, support)) {
        ContactSolution sol = detail::finish(bi, bj, L, warm, true, 0, form, &n);
        sol.plane_rejected = true;
        sol.plane_support_i = support[0];
        sol.plane_support_j = support[1];
        return sol;
      }
    }
    warm.merit = detail::merit(warm.e, warm.nu);
  }
  if (set.box_axis && obb_separated(bi, bj, *set.box_axis)) {
    detail::Iterate apart = warm;    // the guess, or the centre midpoint: a finite point
    if (!warm_start) {
      apart.point = 0.5 * (bi.center + bj.center);
      apart.nu = 1.0;
      detail::evaluate(bi, bj, form, L, apart.point, apart.e, false);
    }
    ContactSolution sol = detail::finish(bi, bj, L, apart, true, 0, form);
    sol.status = ContactStatus::SEPARATED;
    sol.touching = false;
    sol.box_separated = true;
    return sol;
  }
  const double roundoff = detail::roundoff(bi, bj, L);
  const detail::Tolerance full =
      detail::tolerance(set.angle_tol, set.value_tol, set.max_iterations, false, roundoff);
  if (warm_start && detail::newton(bi, bj, form, L, max_step, full, warm, iterations))
    return detail::finish(bi, bj, L, warm, true, iterations, form);

  SolverSettings cold_set = set;
  cold_set.max_step = max_step;
  detail::Iterate cold;
  const bool ok = detail::continuation(bi, bj, form, L, cold_set, roundoff, cold, iterations);
  if (ok) return detail::finish(bi, bj, L, cold, true, iterations, form);
  // the other formulation, from scratch (see the declaration)
  const Formulation other = (form == Formulation::GEOMETRIC) ? Formulation::MIDWAY
                                                             : Formulation::GEOMETRIC;
  detail::Iterate alt;
  if (detail::continuation(bi, bj, other, L, cold_set, roundoff, alt, iterations))
    return detail::finish(bi, bj, L, alt, true, iterations, other);
  const detail::Iterate &best = detail::better(warm, cold) ? warm : cold;
  return detail::finish(bi, bj, L, best, false, iterations, form);
}

[[gnu::hot]] inline ContactSolution solve_contact(const Body &bi, const Body &bj, Formulation form,
                                                  const ContactGuess &guess)
{
  return solve_contact(bi, bj, form, guess, SolverSettings());
}

/* ----------------------------------------------------------------------
   slab test: body i lies in n.(X - X_i) <= h_i(n), body j in n.(X - X_j) >= -h_j(n)
   (central symmetry), so n.(X_j - X_i) > h_i + h_j separates them. At the midway
   point of a separated pair n = grad F_i/|grad F_i| is the best such direction; after
   the small motion of a step it still is a good one.
------------------------------------------------------------------------- */

// d = n.(X_j - X_i) beyond the supports hi + hj, with a margin for round-off
inline bool detail::slab_separates(double d, double hi, double hj, double margin)
{
  return d - hi - hj > margin * (hi + hj + std::fabs(d));
}

// n: unit normal (space frame) of the plane, pointing from i towards j. First with upper
// bounds of the support functions (fast cube roots): what they separate the exact ones do.
// support (if not null): h_i, h_j that separated
[[gnu::hot]] inline bool detail::plane_separates(const Body &bi, const Body &bj, const Vec3 &n,
                                                 double *support)
{
  const Vec3 dir[2] = {bi.rot.transpose() * n, bj.rot.transpose() * n};
  const double d = n.dot(bj.center - bi.center);
  double h[2];    // support functions of both, together when they take the same path
  const Shape *const sp[2] = {bi.shape, bj.shape};
  bool apart;
  if (bi.shape->kind == bj.shape->kind) {
    support_lanes<2, true>(sp, dir, h);
    apart = slab_separates(d, h[0], h[1]);
    if (!apart) {
      support_lanes<2>(sp, dir, h);
      apart = slab_separates(d, h[0], h[1]);
    }
  } else {
    for (int k = 0; k < 2; ++k) support_lanes<1, true>(sp + k, dir + k, h + k);
    apart = slab_separates(d, h[0], h[1]);
    if (!apart) {
      h[0] = support_function(*bi.shape, dir[0]);
      h[1] = support_function(*bj.shape, dir[1]);
      apart = slab_separates(d, h[0], h[1]);
    }
  }
  if (support) {
    support[0] = h[0];
    support[1] = h[1];
  }
  return apart;
}

/* ----------------------------------------------------------------------
   true only if plane_separates() along n = g_i/|g_i| at X (with phi_i, g_i there) is true
   and phi_j(X) > 0, as the plane test of solve_contact() requires, proven with a kept
   plane m: X lies beyond the support plane of j along m, and along n the supports are at
   most those along m plus (R_i + R_j) |n - m|. The slab test along n is made times |g_i|
   (the same inequality, no division). 1e-10 margins: far above the round-off of the support
   functions and of these sums, so that the plane test's own sums agree
------------------------------------------------------------------------- */

inline bool detail::kept_plane_rejects(const Body &bi, const Body &bj, const Vec3 &X, double phi_i,
                                       const Vec3 &g_i, const KeptPlane &kept)
{
  constexpr double MARGIN = 1e-10;
  if (!(phi_i > 0.0)) return false;
  const double len = g_i.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  const Vec3 &m = kept.normal;
  if (!slab_separates(m.dot(bj.center - X), kept.support_j, 0.0, MARGIN)) return false;
  const double widen = (bi.shape->bound_radius + bj.shape->bound_radius) * (g_i - len * m).norm();
  return slab_separates(g_i.dot(bj.center - bi.center), len * kept.support_i + widen,
                        len * kept.support_j, MARGIN);
}

inline bool kept_plane_test(const Body &bi, const Body &bj, Formulation form,
                            const ContactGuess &guess, const KeptPlane &kept, GuessValues &values)
{
  values.valid = detail::warm_start(guess);
  if (!values.valid) return false;
  const double L = detail::solver_scale(bi, bj);
  detail::evaluate_one(bi, form, L, guess.point, values.phi_i, values.g_i);
  return detail::kept_plane_rejects(bi, bj, guess.point, values.phi_i, values.g_i, kept);
}

inline double rotation_chord(const double q1[4], const double q0[4])
{
  // vector part of q1 q0^*: q0w v1 - q1w v0 - v1 x v0 (its length does not depend on the
  // order of the product: the cross product is normal to the other two terms)
  const Vec3 v1(q1[1], q1[2], q1[3]), v0(q0[1], q0[2], q0[3]);
  return 2.0 * (q0[0] * v1 - q1[0] * v0 - v1.cross(v0)).norm();
}

/* ----------------------------------------------------------------------
   l >= 0 with G(point + l dir) = 0 for a point inside the body: G is convex along
   the line and the exit lies in (0, 2 bound_radius]; Newton safeguarded by that
   bracket (bisection when a step leaves it); near the surface the steps are taken
   on f, which has the same root and is as well conditioned there. From outside the
   iterates decrease monotonically and the error after a step s is ~ s^2 / R: a step
   below 1e-8 R is taken as the last one. A point outside gives a finite (negative)
   Newton estimate towards the body. G0, slope0: G and dG/dl at the point if known
   (slope0 > 0); curv0 > 0, an estimate of d2G/dl2 there, makes the first step from
   inside the root of the quadratic model, most often within 1e-8 R of the surface.
   One SurfaceSearch per body: compute_overlap() advances both searches together,
   their shape evaluations paired (shape_plus_one_pair) while both need one, so that
   the two chains of roots overlap; each search takes exactly its own steps.
------------------------------------------------------------------------- */

struct detail::SurfaceSearch {
  enum Phase { START, OUTSIDE, BRACKET, DONE };
  const Shape *s;
  Vec3 x0, v;    // point and direction in the body frame
  double R, l, G, slope, curv, lo, hi, step, result;
  int phase, it;

  SurfaceSearch(const Body &b, const Vec3 &point, const Vec3 &dir, double G0, double slope0,
                double curv0 = 0.0) :
      s(b.shape),
      x0(b.rot.transpose() * (point - b.center)), v(b.rot.transpose() * dir),
      R(b.shape->bound_radius), l(0.0), G(G0), slope(slope0), curv(curv0), lo(0.0), hi(2.0 * R),
      step(0.0), result(0.0), phase(START), it(0)
  {
    if (slope0 > 0.0) choose();
  }

  bool done() const { return phase == DONE; }
  Vec3 where() const { return x0 + l * v; }

  // G and dG/dl at l from h = f + 1 and grad f there; within 10% of the surface f itself
  // (same root and sign, f ~ n1 G there): the Newton steps need no root of h
  [[gnu::always_inline]] void evaluated(double h, const Vec3 &g)
  {
    if (std::fabs(h - 1.0) < 0.1) {
      slope = g.dot(v);
      G = h - 1.0;
    } else if (h <= CENTRE_H) {
      slope = 0.0;
      G = -1.0;
    } else {
      const double gauge = power(h, s->pow_radial);
      slope = gauge / (s->n1 * h) * g.dot(v);
      G = gauge - 1.0;
    }
    if (phase == START) {
      choose();
      return;
    }
    if (phase == OUTSIDE) {
      ++it;
      outside();
      return;
    }
    if (G < 0.0)
      lo = l;
    else
      hi = l;
    if (G == 0.0 || step <= 1e-15 * R || hi - lo <= 1e-15 * R) {
      finish(l);
      return;
    }
    ++it;
    bracket();
  }

 private:
  void finish(double value)
  {
    result = value;
    phase = DONE;
  }
  void choose()
  {
    phase = (G >= 0.0) ? OUTSIDE : BRACKET;
    if (phase == OUTSIDE)
      outside();
    else
      bracket();
  }
  // from outside: Newton towards the body, monotone
  void outside()
  {
    if (!(it < 20 && G > 1e-15) || !(slope > 0.0)) {
      finish(std::isfinite(l) ? l : 0.0);
      return;
    }
    l -= std::min(G / slope, R);
  }
  // from inside: Newton safeguarded by the bracket [lo, hi]
  void bracket()
  {
    if (it == 60) {
      finish(l);
      return;
    }
    double newton = (slope > 0.0) ? l - G / slope : hi;
    if (curv > 0.0 && slope > 0.0) {    // G0 + slope l + curv l^2 / 2 = 0, the nearer root
      newton = l - 2.0 * G / (slope + std::sqrt(slope * slope - 2.0 * curv * G));
      curv = 0.0;
    }
    if (std::fabs(newton - l) <= 1e-8 * R && newton > lo && newton <= hi) {
      finish(newton);
      return;
    }
    const double next = (newton > lo && newton < hi) ? newton : 0.5 * (lo + hi);
    step = std::fabs(next - l);
    l = next;
  }
};

// both searches to the end, their evaluations paired while both need one
[[gnu::hot]] inline void detail::surface_searches(SurfaceSearch &a, SurfaceSearch &b)
{
  Vec3 ga, gb;
  double ha, hb;
  while (!a.done() && !b.done()) {
    shape_plus_one_pair(*a.s, a.where(), &ga, nullptr, ha, *b.s, b.where(), &gb, nullptr, hb);
    a.evaluated(ha, ga);
    b.evaluated(hb, gb);
  }
  for (SurfaceSearch *c : {&a, &b})
    while (!c->done()) {
      const double h = shape_plus_one(*c->s, c->where(), &ga, nullptr);
      c->evaluated(h, ga);
    }
}

inline Overlap compute_overlap(const Body &bi, const Body &bj, const Vec3 &point,
                               const Vec3 &normal)
{
  detail::SurfaceSearch si(bi, point, normal, 0.0, 0.0), sj(bj, point, -normal, 0.0, 0.0);
  detail::surface_searches(si, sj);
  const double li = si.result, lj = sj.result;
  return {li + lj, point + li * normal, point - lj * normal};
}

inline Overlap compute_overlap(const Body &bi, const Body &bj, const ContactSolution &sol)
{
  const Vec3 &n = sol.normal;
  detail::SurfaceSearch si(bi, sol.point, n, sol.radial_i, sol.slope_i, sol.curvature_i);
  detail::SurfaceSearch sj(bj, sol.point, -n, sol.radial_j, sol.slope_j, sol.curvature_j);
  detail::surface_searches(si, sj);
  const double li = si.result, lj = sj.result;
  return {li + lj, sol.point + li * n, sol.point - lj * n};
}

/* ---------------------------------------------------------------------- */

// curvature is invariant under rotation: g and H in the body frame
inline double detail::inverse_radius(const Vec3 &g, const Mat3 &H, CurvatureMode mode)
{
  if (mode == CurvatureMode::MEAN) return std::fabs(mean_curvature(g, H));
  return std::sqrt(std::max(gaussian_curvature(g, H), 0.0));
}

// k_i + k_j at the surface points of an overlap (k = |K_M| or sqrt(K_G), CurvatureMode)
inline double detail::curvature_sum(const Body &bi, const Body &bj, const Overlap &o,
                                    CurvatureMode mode)
{
  Vec3 gi, gj;
  Mat3 Hi, Hj;
  double hi, hj;
  detail::shape_plus_one_pair(*bi.shape, bi.rot.transpose() * (o.surface_i - bi.center), &gi, &Hi,
                              hi, *bj.shape, bj.rot.transpose() * (o.surface_j - bj.center), &gj,
                              &Hj, hj);
  return detail::inverse_radius(gi, Hi, mode) + detail::inverse_radius(gj, Hj, mode);
}

inline double capped_contact_radius(double ksum, double delta, double rmin)
{
  if (!(ksum > 0.0) || !std::isfinite(ksum)) return rmin;
  const double a = std::sqrt(std::max(delta, 0.0) / ksum);
  return std::max(std::min(a, rmin), 1e-4 * rmin);
}

inline double contact_radius(const Body &bi, const Body &bj, const Overlap &o, CurvatureMode mode,
                             double ri, double rj)
{
  const double rmin = std::min(ri, rj);
  return capped_contact_radius(detail::curvature_sum(bi, bj, o, mode), o.delta, rmin);
}

}    // namespace SuperEllipsoid

#endif
