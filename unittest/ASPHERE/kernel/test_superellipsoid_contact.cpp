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

// bounding tests, midway solver, overlap and contact radius of superellipsoid_contact.h,
// against analytic solutions and independent brute-force references:
// - the midway value min_X max(phi_i, phi_j) (a convex problem) by the ellipsoid method,
//   with a certified bracket [lo, hi] and a final ellipsoid that contains the minimiser;
// - support functions h(d) = max_{x in body} d.x in closed form (the dual of the nested
//   l_n1(l_n2) gauge), for projection overlaps and extents;
// - chords along the normal by bisection on the general-path shape function;
// - box intersection by clipping every edge of each box against the other box (exact).

#include "superellipsoid_contact.h"
#include "superellipsoid_reference.h"

#include "kernel_test_utils.h"

#include "gtest/gtest.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <vector>

using namespace SuperEllipsoid;
using KernelTest::Random;

namespace {

const ContactGuess NEW_CONTACT = {false, Vec3::Zero(), 0.0};

bool finite(const ContactSolution &s)
{
  return s.point.allFinite() && s.normal.allFinite() && std::isfinite(s.nu);
}

// the same solution, bitwise, and reached the same way
void expect_same_solution(const ContactSolution &a, const ContactSolution &b)
{
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.touching, b.touching);
  EXPECT_EQ(a.point, b.point);
  EXPECT_EQ(a.nu, b.nu);
  EXPECT_EQ(a.normal, b.normal);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.plane_rejected, b.plane_rejected);
}

// ---- support function: h(d) = || ( ||(a d1, b d2)||_m2, c d3 ) ||_m1, 1/m + 1/n = 1

double support_local(const Shape &s, const Vec3 &d)
{
  const double m1 = s.n1 / (s.n1 - 1.0), m2 = s.n2 / (s.n2 - 1.0);
  const Vec3 e = s.half.cwiseProduct(d).cwiseAbs();
  const double v = std::pow(e[0], m2) + std::pow(e[1], m2);
  return std::pow(std::pow(v, m1 / m2) + std::pow(e[2], m1), 1.0 / m1);
}

// support of the body scaled by `scale` about its centre
double support(const Body &b, const Vec3 &d, double scale = 1.0)
{
  return d.dot(b.center) + scale * support_local(*b.shape, b.rot.transpose() * d);
}

// ---- reference objective through the general path: F, or r G for GEOMETRIC. The gauge
// G + 1 is evaluated at x / t (t = max |x_k / a_k|) and scaled back by homogeneity, so
// that f + 1 does not cancel near the centre

double phi(const Body &b, Formulation form, const Vec3 &X, Vec3 *grad)
{
  const Shape &s = *b.shape;
  const Vec3 x = b.rot.transpose() * (X - b.center);
  Vec3 g;
  if (form == Formulation::MIDWAY) {
    const double f = shape_local_general(s, x, &g, nullptr);
    if (grad) *grad = b.rot * g;
    return f;
  }
  const double t = x.cwiseProduct(s.inv_half).cwiseAbs().maxCoeff();
  if (t == 0.0) {
    if (grad) grad->setZero();
    return -s.avg_radius;
  }
  const double h = shape_local_general(s, x / t, &g, nullptr) + 1.0;
  const double unit_gauge = std::pow(h, 1.0 / s.n1);
  if (grad) *grad = (s.avg_radius * unit_gauge / (s.n1 * h)) * (b.rot * g);
  return s.avg_radius * (t * unit_gauge - 1.0);
}

struct Reference {
  double lo, hi;    // certified: lo <= min max(phi_i, phi_j) <= hi
  Vec3 best;        // point achieving hi
  Vec3 center;      // final ellipsoid {x: (x-c)^T P^-1 (x-c) <= 1}, contains the minimiser
  Mat3 P;
};

// ellipsoid method (Shor, Yudin-Nemirovski) on the convex max(phi_i, phi_j): every cut
// keeps the minimiser, so f(c) - sqrt(g^T P g) is a lower bound at each step
Reference minimise_max(const Body &bi, const Body &bj, Formulation form, double tol)
{
  const Shape &si = *bi.shape, &sj = *bj.shape;
  const Vec3 c0 =
      bi.center + si.avg_radius / (si.avg_radius + sj.avg_radius) * (bj.center - bi.center);
  const double m0 = std::max(phi(bi, form, c0, nullptr), phi(bj, form, c0, nullptr));
  // the minimiser lies in {phi_k <= m0}, inside a ball about X_k
  auto reach = [&](const Shape &s) {
    return s.bound_radius *
        ((form == Formulation::MIDWAY) ? std::pow(1.0 + m0, 1.0 / s.n1) : 1.0 + m0 / s.avg_radius);
  };
  const double ri = reach(si), rj = reach(sj);
  Reference ref;
  ref.center = (ri < rj) ? bi.center : bj.center;
  ref.P = Mat3::Identity() * std::pow(1.001 * std::min(ri, rj), 2);
  ref.lo = -HUGE_VAL;
  ref.hi = HUGE_VAL;
  for (int it = 0; it < 4000; ++it) {
    Vec3 gi, gj;
    const double fi = phi(bi, form, ref.center, &gi), fj = phi(bj, form, ref.center, &gj);
    const double f = std::max(fi, fj);
    const Vec3 g = (fi >= fj) ? gi : gj;
    if (f < ref.hi) {
      ref.hi = f;
      ref.best = ref.center;
    }
    const double gPg = g.dot(ref.P * g);
    if (!(gPg > 0.0)) {
      ref.lo = f;    // the active function is stationary: its minimum
      break;
    }
    const double root = std::sqrt(gPg);
    ref.lo = std::max(ref.lo, f - root);
    if (ref.hi - ref.lo < tol) break;
    const Vec3 pg = ref.P * g / root;
    ref.center -= pg / 4.0;
    ref.P = 9.0 / 8.0 * (ref.P - 0.5 * pg * pg.transpose());
    ref.P = 0.5 * (ref.P + ref.P.transpose()).eval();
  }
  return ref;
}

// l > 0 with F(point + l dir) = 0 for a point inside, by bisection on the general path
double chord_bisection(const Body &b, const Vec3 &point, const Vec3 &dir)
{
  double lo = 0.0, hi = 2.0 * b.shape->bound_radius;
  for (int it = 0; it < 200 && hi - lo > 1e-16 * b.shape->bound_radius; ++it) {
    const double mid = 0.5 * (lo + hi);
    const Vec3 X = point + mid * dir;
    if (shape_local_general(*b.shape, b.rot.transpose() * (X - b.center), nullptr, nullptr) < 0.0)
      lo = mid;
    else
      hi = mid;
  }
  return 0.5 * (lo + hi);
}

Mat3 axis_rotation(const Vec3 &axis, double angle)
{
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// rotation taking unit vector from onto unit vector to
Mat3 align(const Vec3 &from, const Vec3 &to)
{
  return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

}    // namespace

/* ---------------------------------------------------------------------- */

TEST(SuperellipsoidContact, bounding_spheres)
{
  EXPECT_TRUE(bounding_spheres_overlap(Vec3(0, 0, 0), 1.0, Vec3(1.99, 0, 0), 1.0));
  EXPECT_FALSE(bounding_spheres_overlap(Vec3(0, 0, 0), 1.0, Vec3(2.01, 0, 0), 1.0));
  EXPECT_TRUE(bounding_spheres_overlap(Vec3(1, 1, 1), 0.5, Vec3(1.5, 1.5, 1.5), 0.4));
  EXPECT_FALSE(bounding_spheres_overlap(Vec3(1, 1, 1), 0.5, Vec3(1.6, 1.6, 1.6), 0.5));
}

// the reference support function against the farthest of many surface points
TEST(SuperellipsoidContact, reference_support_function)
{
  Random rng(31);
  for (int shape = 0; shape < 50; ++shape) {
    const Shape s = rng.shape(3.0, 8.0);
    for (int t = 0; t < 10; ++t) {
      const Vec3 d = rng.unit();
      double best = -HUGE_VAL;
      for (int p = 0; p < 20000; ++p) {
        const Vec3 u = rng.unit();
        best = std::max(best, d.dot(u) / (radial_local(s, u, nullptr, nullptr) + 1.0));
      }
      const double h = support_local(s, d);
      EXPECT_LE(best, h * (1.0 + 1e-12));
      EXPECT_GE(best, h * (1.0 - 1e-2));
    }
  }
}

// the kernel's support function (fast paths by shape kind) against the closed form above
TEST(SuperellipsoidContact, support_function_matches_reference)
{
  Random rng(32);
  double worst = 0.0;
  for (int shape = 0; shape < 400; ++shape) {
    const Shape s = rng.shape(3.0, 10.0);
    for (int t = 0; t < 50; ++t) {
      Vec3 d = rng.uniform(0.1, 3.0) * rng.unit();
      if (t % 5 == 0) d[rng.integer(0, 2)] = 0.0;    // on coordinate planes and axes too
      if (t % 10 == 0) d[rng.integer(0, 2)] = 0.0;
      const double ref = support_local(s, d);
      const double err = std::fabs(support_function(s, d) - ref) / ref;
      EXPECT_LT(err, 1e-13) << s.n1 << " " << s.n2 << " d " << d.transpose();
      worst = std::max(worst, err);
    }
  }
  EXPECT_EQ(support_function(make_shape(1.0, 2.0, 3.0, 4.0, 3.0), Vec3::Zero()), 0.0);
  std::printf("[ INFO ] support function: max relative difference %.2e\n", worst);
}

// the upper bounds of the plane rejection's first test (fast cube roots): never below the
// exact support function (so that they separate only what it separates), above the closed
// form by at most twice support_slack (the approximation's error and the slack added), small
TEST(SuperellipsoidContact, support_bound_is_an_upper_bound)
{
  Random rng(33);
  const double blockiness[][2] = {{2, 2}, {3, 3}, {4, 4}, {4, 3},  {3, 4}, {3.5, 2.5}, {2.5, 3.5},
                                  {8, 8}, {6, 3}, {3, 6}, {5, 4}, {10, 10}, {2, 3}, {3, 2}};
  double worst_slack = 0.0, tightest = HUGE_VAL;
  for (int shape = 0; shape < 300; ++shape) {
    const auto &n = blockiness[shape % 14];
    const Shape s = (shape < 280) ? make_shape(rng.uniform(0.3, 1.0), rng.uniform(0.3, 1.0),
                                               rng.uniform(0.3, 1.0), n[0], n[1])
                                  : rng.shape(3.0, 10.0);
    worst_slack = std::max(worst_slack, s.support_slack);
    const Shape *const sp[1] = {&s};
    for (int t = 0; t < 200; ++t) {
      Vec3 d = rng.uniform(0.1, 3.0) * rng.unit();
      if (t % 5 == 0) d[rng.integer(0, 2)] = 0.0;
      const double ref = support_local(s, d);
      double bound;
      detail::support_lanes<1, true>(sp, &d, &bound);
      EXPECT_GE(bound, support_function(s, d)) << n[0] << " " << n[1] << " d " << d.transpose();
      EXPECT_LE(bound, ref * (1.0 + 2.0 * s.support_slack + 1e-14)) << n[0] << " " << n[1];
      if (s.support_slack > 1e-10)
        tightest = std::min(tightest, (bound / ref - 1.0) / s.support_slack);
    }
  }
  EXPECT_LT(worst_slack, 1e-3);
  std::printf("[ INFO ] support bounds: slack at most %.2e; bound / exact - 1 at least %.2f "
              "slack\n",
              worst_slack, tightest);
}

// persistent pairs over many steps, as the pair style runs them: with the plane rejection
// every step reaches the same verdict as without it, and touching pairs the same contact
// (the two runs warm start from histories that differ for rejected steps)
TEST(SuperellipsoidContact, plane_rejection_trajectories)
{
  Random rng(16);
  SolverSettings with;
  with.plane_rejection = true;
  int steps = 0, rejected = 0, touching = 0;
  for (int pair = 0; pair < 300; ++pair) {
    const Shape si = rng.shape(3.0, 8.0), sj = rng.shape(3.0, 8.0);
    Body bi = {&si, Vec3::Zero(), rng.rotation()};
    const double L = std::min(si.avg_radius, sj.avg_radius);
    // j touching i externally at a surface point (as in near_contact_verdicts), then moved
    // along the normal e there by -1e-2 .. 1.5e-2 L
    const Vec3 di = rng.unit(), dj = rng.unit();
    const Vec3 xi = di / (radial_local(si, di, nullptr, nullptr) + 1.0);
    const Vec3 xj = dj / (radial_local(sj, dj, nullptr, nullptr) + 1.0);
    Vec3 ni, nj;
    shape_local(si, xi, &ni, nullptr);
    shape_local(sj, xj, &nj, nullptr);
    const Vec3 e = (bi.rot * ni).normalized();
    const Mat3 rot_j = axis_rotation(e, rng.uniform(0.0, 6.3)) * align(nj.normalized(), -e);
    Body bj = {&sj, bi.rot * xi - rot_j * xj + rng.uniform(-1e-2, 1.5e-2) * L * e, rot_j};
    const Vec3 wi = 2e-4 * rng.unit(), wj = 2e-4 * rng.unit(), drift = 2e-5 * L * rng.unit();
    ContactSolution a = solve_contact(bi, bj, Formulation::MIDWAY, NEW_CONTACT), b = a;
    for (int step = 0; step < 200; ++step) {
      // rolling and sliding, the centres breathing in and out by 2e-2 L
      bi.rot = axis_rotation(wi, wi.norm()) * bi.rot;
      bj.rot = axis_rotation(wj, wj.norm()) * bj.rot;
      bj.center += drift + ((step / 50) % 2 ? 4e-4 : -4e-4) * L * e;
      const ContactGuess ga = {a.status != ContactStatus::NOT_CONVERGED, a.point, a.nu};
      const ContactGuess gb = {b.status != ContactStatus::NOT_CONVERGED, b.point, b.nu};
      a = solve_contact(bi, bj, Formulation::MIDWAY, ga);
      b = solve_contact(bi, bj, Formulation::MIDWAY, gb, with);
      ASSERT_NE(a.status, ContactStatus::NOT_CONVERGED);
      ASSERT_NE(b.status, ContactStatus::NOT_CONVERGED);
      ASSERT_EQ(a.touching, b.touching) << "pair " << pair << " step " << step;
      ++steps;
      rejected += (b.iterations == 0 && !b.touching && a.iterations > 0);
      if (!a.touching) continue;
      ++touching;
      EXPECT_LT((a.normal - b.normal).norm(), 1e-6);
      EXPECT_NEAR(compute_overlap(bi, bj, a).delta, compute_overlap(bi, bj, b).delta, 1e-9 * L);
    }
  }
  std::printf("[ INFO ] plane rejection on trajectories: %d steps, %d touching, %d solves "
              "saved, same verdicts\n",
              steps, touching, rejected);
  EXPECT_GT(touching, steps / 5);
  EXPECT_GT(rejected, (steps - touching) / 2);
}

// the block-structured rotation of Hessians of f equals the full product bit for bit
// the pair style's protocol for a pair not touching at its last step: the box test first,
// or (boxes intersecting at the last test) deferred to after the plane rejection through
// SolverSettings::box_axis. Every step gives the same midway point and multiplier, bitwise,
// either way, and a touching pair the same normal and overlap
TEST(SuperellipsoidContact, deferred_box_test_trajectories)
{
  Random rng(17);
  int steps = 0, deferred = 0, box_separated = 0, touching = 0;
  for (int pair = 0; pair < 200; ++pair) {
    const Shape si = rng.shape(2.0, 8.0), sj = rng.shape(2.0, 8.0);
    Body bi = {&si, Vec3::Zero(), rng.rotation()};
    const double L = std::min(si.avg_radius, sj.avg_radius);
    const Vec3 e = rng.unit();
    Body bj = {&sj, (si.bound_radius + sj.bound_radius) * e, rng.rotation()};
    // j approaches to a first contact (bisection on the centre distance), then breathes in
    // and out along e by up to 0.05 L while both roll
    double lo = 0.0, hi = si.bound_radius + sj.bound_radius;
    for (int it = 0; it < 30; ++it) {
      bj.center = 0.5 * (lo + hi) * e;
      (solve_contact(bi, bj, Formulation::MIDWAY, NEW_CONTACT).touching ? lo : hi) =
          0.5 * (lo + hi);
    }
    bj.center = hi * e;
    const Vec3 wi = 1e-3 * rng.unit(), wj = 1e-3 * rng.unit();
    struct Run {
      ContactSolution sol;
      int axis = -1;
      bool intersect = false;    // the pair style's BOXES_INTERSECT
    } a, b;
    a.sol = b.sol = solve_contact(bi, bj, Formulation::MIDWAY, NEW_CONTACT);
    for (int step = 0; step < 300; ++step) {
      bi.rot = axis_rotation(wi, wi.norm()) * bi.rot;
      bj.rot = axis_rotation(wj, wj.norm()) * bj.rot;
      bj.center += (((step / 50) % 2) ? -1e-3 : 1e-3) * L * e;
      for (Run *r : {&a, &b}) {
        const bool defer = (r == &b) && r->intersect && !r->sol.touching;
        SolverSettings set;
        set.plane_rejection = true;
        if (defer) set.box_axis = &r->axis;
        if (!r->sol.touching && !defer) {
          r->intersect = !obb_separated(bi, bj, r->axis);
          if (!r->intersect) continue;    // separated, the guess kept
        }
        deferred += defer;
        const ContactGuess g = {true, r->sol.point, r->sol.nu, r->sol.touching};
        const ContactSolution sol = solve_contact(bi, bj, Formulation::MIDWAY, g, set);
        ASSERT_NE(sol.status, ContactStatus::NOT_CONVERGED);
        if (sol.box_separated) {
          ++box_separated;
          r->intersect = false;
          continue;    // the guess kept
        }
        r->sol = sol;
      }
      ++steps;
      ASSERT_EQ(a.sol.touching, b.sol.touching) << "pair " << pair << " step " << step;
      EXPECT_EQ(a.sol.point, b.sol.point);
      EXPECT_EQ(a.sol.nu, b.sol.nu);
      if (!a.sol.touching) continue;
      ++touching;
      EXPECT_EQ(a.sol.normal, b.sol.normal);
      EXPECT_EQ(compute_overlap(bi, bj, a.sol).delta, compute_overlap(bi, bj, b.sol).delta);
    }
  }
  std::printf("[ INFO ] deferred box test on trajectories: %d steps, %d touching, %d box tests "
              "deferred, %d of them separated the boxes; same solutions\n",
              steps, touching, deferred, box_separated);
  EXPECT_GT(touching, steps / 5);
  EXPECT_GT(deferred, steps / 10);

  // the plane not tried (the guess inside body i), boxes apart: the deferred test decides
  const Shape s = make_shape(0.7, 0.5, 0.4, 4.0, 3.0);
  const Body bi = {&s, Vec3::Zero(), Mat3::Identity()};
  const Body bj = {&s, Vec3(1.5, 0, 0), Mat3::Identity()};
  const ContactGuess inside_i = {true, Vec3(0.1, 0, 0), 1.0};
  SolverSettings set;
  set.plane_rejection = true;
  int axis = -1;
  set.box_axis = &axis;
  const ContactSolution sol = solve_contact(bi, bj, Formulation::MIDWAY, inside_i, set);
  EXPECT_TRUE(sol.box_separated);
  EXPECT_FALSE(sol.plane_rejected);
  EXPECT_EQ(sol.status, ContactStatus::SEPARATED);
  EXPECT_FALSE(sol.touching);
  EXPECT_EQ(sol.iterations, 0);
  EXPECT_EQ(sol.point, Vec3(0.1, 0, 0));
  EXPECT_EQ(axis, 0);
  // no guess: the same, at the centre midpoint
  axis = -1;
  const ContactSolution cold = solve_contact(bi, bj, Formulation::MIDWAY, NEW_CONTACT, set);
  EXPECT_TRUE(cold.box_separated);
  EXPECT_EQ(cold.point, Vec3(0.75, 0, 0));
  // boxes intersecting: the solve goes on
  set.box_axis = &axis;
  const Body bk = {&s, Vec3(1.39, 0, 0), Mat3::Identity()};
  const ContactSolution near = solve_contact(bi, bk, Formulation::MIDWAY, inside_i, set);
  EXPECT_FALSE(near.box_separated);
  EXPECT_GT(near.iterations, 0);
  EXPECT_EQ(near.status, ContactStatus::TOUCHING);
}

// the chord of a rotation bounds how far it moves any direction, and a support function
// grows by at most bound_radius times the change of its direction (Lipschitz)
TEST(SuperellipsoidContact, rotation_chord_bounds_support_change)
{
  Random rng(18);
  double worst = 0.0;
  for (int t = 0; t < 3000; ++t) {
    const Eigen::Quaterniond q0(Eigen::AngleAxisd(rng.uniform(0.0, 6.3), rng.unit()));
    const double angle = (t % 3 == 0) ? rng.uniform(0.0, 6.3) : rng.uniform(0.0, 1e-3);
    const Eigen::Quaterniond q1 = Eigen::Quaterniond(Eigen::AngleAxisd(angle, rng.unit())) * q0;
    const double a0[4] = {q0.w(), q0.x(), q0.y(), q0.z()};
    const double a1[4] = {q1.w(), q1.x(), q1.y(), q1.z()};
    const double minus1[4] = {-a1[0], -a1[1], -a1[2], -a1[3]};    // the same rotation
    const double chord = rotation_chord(a1, a0);
    EXPECT_NEAR(chord, 2.0 * std::fabs(std::sin(0.5 * angle)), 1e-12);
    EXPECT_NEAR(rotation_chord(minus1, a0), chord, 1e-15);
    EXPECT_NEAR(rotation_chord(a0, a1), chord, 1e-15);
    const Mat3 R0 = q0.toRotationMatrix(), R1 = q1.toRotationMatrix();
    // the largest |R1^T n - R0^T n| is the largest singular value of R1 - R0
    const double largest = Eigen::JacobiSVD<Mat3>(R1 - R0).singularValues()[0];
    EXPECT_NEAR(largest, chord, 1e-12);
    const Shape s = rng.shape(2.0, 10.0);
    for (int k = 0; k < 5; ++k) {
      const Vec3 n = rng.unit();
      const double h0 = support_local(s, R0.transpose() * n);
      const double h1 = support_local(s, R1.transpose() * n);
      EXPECT_LE((R1.transpose() * n - R0.transpose() * n).norm(), chord * (1.0 + 1e-12) + 1e-15);
      EXPECT_LE(h1, h0 + s.bound_radius * chord + 1e-14);
      if (chord > 1e-6) worst = std::max(worst, (h1 - h0) / (s.bound_radius * chord));
    }
  }
  std::printf("[ INFO ] rotation chords: support change / (bound radius x chord) at most %.3f\n",
              worst);
}

// the pair style's protocol for separated pairs with kept planes: a plane that separated the
// pair at an earlier step (its support bounds carried to the orientations at the start of an
// "epoch", refreshed every 40 steps as the neighbor lists are, by the chords of the rotations
// since) is handed to the solver, which then proves most plane rejections without body j and
// the support functions. Every step gives the same solution, bitwise, as without it, also
// when the kept plane is tested first (kept_plane_test(), then the solver, as the pair style)
TEST(SuperellipsoidContact, kept_plane_trajectories)
{
  Random rng(19);
  SolverSettings plain;
  plain.plane_rejection = true;
  int steps = 0, touching = 0, rejected[2] = {0, 0}, kept[2] = {0, 0};
  for (int pair = 0; pair < 300; ++pair) {
    // every third pair in the GEOMETRIC formulation
    const Formulation form = (pair % 3 == 2) ? Formulation::GEOMETRIC : Formulation::MIDWAY;
    // odd pairs touch at times, turning and breathing fast; even pairs are near misses of a
    // settled pile: 1e-2 .. 0.1 L apart, moving and turning slowly
    const int fast = pair % 2;
    const double rate = fast ? 1.0 : 0.02;
    const Shape si = (pair % 4) ? rng.shape(2.0, 8.0) : make_shape(0.7, 0.5, 0.4, 4.0, 3.0);
    const Shape sj = rng.shape(2.0, 8.0);
    Eigen::Quaterniond qi(Eigen::AngleAxisd(rng.uniform(0.0, 6.3), rng.unit()));
    Eigen::Quaterniond qj(Eigen::AngleAxisd(rng.uniform(0.0, 6.3), rng.unit()));
    Body bi = {&si, Vec3::Zero(), qi.toRotationMatrix()};
    Body bj = {&sj, Vec3::Zero(), qj.toRotationMatrix()};
    const double L = std::min(si.avg_radius, sj.avg_radius);
    // j first touching i along e (bisection on the centre distance), then breathing in and
    // out along e by 0.09 L (fast) while both roll and j slides sideways
    const Vec3 e = rng.unit(), side = e.cross(rng.unit()).normalized();
    double lo = 0.0, hi = si.bound_radius + sj.bound_radius;
    for (int it = 0; it < 30; ++it) {
      bj.center = 0.5 * (lo + hi) * e;
      (solve_contact(bi, bj, Formulation::MIDWAY, NEW_CONTACT).touching ? lo : hi) = 0.5 * (lo + hi);
    }
    bj.center = (hi + (fast ? 0.0 : rng.uniform(1e-2, 0.1) * L)) * e;
    const Eigen::Quaterniond wi(Eigen::AngleAxisd(rate * rng.uniform(0.0, 3e-3), rng.unit()));
    const Eigen::Quaterniond wj(Eigen::AngleAxisd(rate * rng.uniform(0.0, 3e-3), rng.unit()));
    const double sideways = rate * rng.uniform(-1e-3, 1e-3) * L;
    ContactSolution a = solve_contact(bi, bj, form, NEW_CONTACT), b = a;
    double ref_i[4], ref_j[4];
    bool has_plane = false;
    KeptPlane plane, stored;    // stored: bounds at the epoch's orientations
    for (int step = 0; step < 300; ++step) {
      qi = (wi * qi).normalized();
      qj = (wj * qj).normalized();
      bi.rot = qi.toRotationMatrix();
      bj.rot = qj.toRotationMatrix();
      bj.center += (((step / 30) % 2) ? -3e-3 : 3e-3) * rate * L * e + sideways * side;
      const double now_i[4] = {qi.w(), qi.x(), qi.y(), qi.z()};
      const double now_j[4] = {qj.w(), qj.x(), qj.y(), qj.z()};
      if (step % 40 == 0) {    // a new epoch: the planes of the last are forgotten
        std::copy(now_i, now_i + 4, ref_i);
        std::copy(now_j, now_j + 4, ref_j);
        has_plane = false;
      }
      const double drift_i = si.bound_radius * rotation_chord(now_i, ref_i);
      const double drift_j = sj.bound_radius * rotation_chord(now_j, ref_j);
      const ContactGuess ga = {a.status != ContactStatus::NOT_CONVERGED, a.point, a.nu, a.touching};
      const ContactGuess gb = {b.status != ContactStatus::NOT_CONVERGED, b.point, b.nu, b.touching};
      SolverSettings with = plain;
      if (has_plane) {
        plane = {stored.normal, stored.support_i + drift_i, stored.support_j + drift_j};
        with.kept_plane = &plane;
      }
      // the pair style's protocol: kept_plane_test() first, then (no proof) the solver with
      // body i's values from it
      bool proven = false;
      ContactSolution c;
      if (has_plane) {
        GuessValues at_guess;
        proven = kept_plane_test(bi, bj, form, gb, plane, at_guess);
        if (!proven) {
          SolverSettings told = with;
          if (at_guess.valid) told.guess_values = &at_guess;
          c = solve_contact(bi, bj, form, gb, told);
        }
      }
      a = solve_contact(bi, bj, form, ga, plain);
      b = solve_contact(bi, bj, form, gb, with);
      if (has_plane) {
        EXPECT_EQ(proven, b.plane_kept) << "pair " << pair << " step " << step;
        if (!proven) {
          expect_same_solution(c, b);
          EXPECT_EQ(c.plane_support_i, b.plane_support_i);
          EXPECT_EQ(c.plane_support_j, b.plane_support_j);
          EXPECT_FALSE(c.plane_kept);
        }
      }
      ASSERT_EQ(a.status, b.status) << "pair " << pair << " step " << step;
      ASSERT_EQ(a.touching, b.touching);
      expect_same_solution(a, b);
      EXPECT_FALSE(a.plane_kept);
      if (b.plane_kept) EXPECT_TRUE(has_plane);
      if (b.touching) EXPECT_EQ(compute_overlap(bi, bj, a).delta, compute_overlap(bi, bj, b).delta);
      if (b.plane_rejected && !b.plane_kept) {
        // as the pair style stores them: bounds for the orientations at the epoch's start
        stored = {b.normal, b.plane_support_i + drift_i, b.plane_support_j + drift_j};
        has_plane = true;
      }
      ++steps;
      rejected[fast] += b.plane_rejected;
      kept[fast] += b.plane_kept;
      touching += b.touching;
    }
  }
  std::printf("[ INFO ] kept planes on trajectories: %d steps, %d touching, plane rejections "
              "%d (slow pairs) and %d (fast), %d and %d of them proven by a kept plane; same "
              "solutions\n",
              steps, touching, rejected[0], rejected[1], kept[0], kept[1]);
  EXPECT_GT(touching, steps / 10);
  EXPECT_GT(rejected[0] + rejected[1], steps / 5);
  EXPECT_GT(kept[0], rejected[0] * 3 / 4);
  EXPECT_GT(kept[1], rejected[1] / 10);
}

TEST(SuperellipsoidContact, rotate_symmetric_block)
{
  Random rng(15);
  for (int t = 0; t < 2000; ++t) {
    const Shape s = rng.shape(3.0, 10.0);
    Vec3 g;
    Mat3 H;
    shape_local(s, Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)), &g, &H);
    ASSERT_EQ(H(0, 2), 0.0);
    ASSERT_EQ(H(1, 2), 0.0);
    const Mat3 R = rng.rotation();
    const Mat3 full = detail::rotate_symmetric(R, H), block = detail::rotate_symmetric(R, H, true);
    for (int k = 0; k < 9; ++k) ASSERT_EQ(full(k), block(k)) << k;
  }
}

// the plane rejection never separates touching bodies, whatever the guess (points about
// the contact, inside and outside both bodies), and separates most pairs that are apart
// by 1e-6 .. 1e-2 L at their midway point, also after a motion small against the gap
TEST(SuperellipsoidContact, separated_at_guess_is_conservative)
{
  Random rng(14);
  int touching_checks = 0, planes_tried = 0, separated = 0, apart = 0, solver_rejected = 0;
  for (int pair = 0; pair < 1000; ++pair) {
    const Shape si = rng.shape(3.0, 8.0), sj = rng.shape(3.0, 8.0);
    const Body bi = {&si, Vec3::Zero(), rng.rotation()};
    const double L = std::min(si.avg_radius, sj.avg_radius);
    // j touching i externally at a surface point P (as in near_contact_verdicts)
    const Vec3 di = rng.unit(), dj = rng.unit();
    const Vec3 xi = di / (radial_local(si, di, nullptr, nullptr) + 1.0);
    const Vec3 xj = dj / (radial_local(sj, dj, nullptr, nullptr) + 1.0);
    Vec3 ni, nj;
    shape_local(si, xi, &ni, nullptr);
    shape_local(sj, xj, &nj, nullptr);
    const Vec3 P = bi.rot * xi, n = (bi.rot * ni).normalized();
    const Mat3 rot_j = axis_rotation(n, rng.uniform(0.0, 6.3)) * align(nj.normalized(), -n);
    const Vec3 touch = P - rot_j * xj;
    for (double gap : {-1e-2, -1e-6, -1e-9, 1e-6, 1e-4, 1e-2}) {
      const Body bj = {&sj, touch + gap * L * n, rot_j};
      if (gap < 0.0) {
        for (int g = 0; g < 20; ++g) {
          const Vec3 guess = P + rng.uniform(0.0, 0.2) * L * rng.unit();
          if (shape_local(si, bi.rot.transpose() * (guess - bi.center), nullptr, nullptr) >= 0.0)
            ++planes_tried;
          EXPECT_FALSE(separated_at_guess(bi, bj, {true, guess, 1.0}))
              << "touching by " << -gap << " L";
          ++touching_checks;
          // the solver with the rejection enabled: the very same solution
          if (g % 5 == 0) {
            SolverSettings with;
            with.plane_rejection = true;
            const ContactSolution a =
                solve_contact(bi, bj, Formulation::MIDWAY, {true, guess, 1.0});
            const ContactSolution b =
                solve_contact(bi, bj, Formulation::MIDWAY, {true, guess, 1.0}, with);
            EXPECT_EQ(a.point, b.point);
            EXPECT_EQ(a.nu, b.nu);
            EXPECT_EQ(a.iterations, b.iterations);
            EXPECT_EQ(a.touching, b.touching);
          }
        }
        continue;
      }
      const ContactSolution sol = solve_contact(bi, bj, Formulation::MIDWAY, NEW_CONTACT);
      if (sol.status != ContactStatus::SEPARATED) continue;
      // a step of motion small against the gap: j moves by gap/10, both turn by gap/(20 L)
      const Body mi = {&si, bi.center, axis_rotation(rng.unit(), 0.05 * gap) * bi.rot};
      const Body mj = {&sj, bj.center + 0.1 * gap * L * rng.unit(),
                       axis_rotation(rng.unit(), 0.05 * gap) * bj.rot};
      apart += 2;
      separated += separated_at_guess(bi, bj, {true, sol.point, sol.nu});
      separated += separated_at_guess(mi, mj, {true, sol.point, sol.nu});
      // the same through the solver: SEPARATED at once, the guess returned as the point
      SolverSettings with;
      with.plane_rejection = true;
      const ContactSolution r =
          solve_contact(mi, mj, Formulation::MIDWAY, {true, sol.point, sol.nu}, with);
      EXPECT_EQ(r.status, ContactStatus::SEPARATED);
      solver_rejected += (r.iterations == 0 && r.point == sol.point);
    }
  }
  std::printf("[ INFO ] plane rejection: %d guesses on touching pairs (%d through the "
              "support functions), none separated; %d of %d separated pairs rejected (%d of "
              "%d in the solver)\n",
              touching_checks, planes_tried, separated, apart, solver_rejected, apart / 2);
  EXPECT_GT(planes_tried, touching_checks / 4);
  EXPECT_GE(separated, 0.99 * apart);
  EXPECT_GE(solver_rejected, 0.99 * apart / 2);
  // unit spheres 5 apart: separated from a point between them; undecided from an invalid
  // guess or from inside body i
  const Shape ball = make_shape(1.0, 1.0, 1.0, 2.0, 2.0);
  const Body b0 = {&ball, Vec3::Zero(), Mat3::Identity()}, b1 = {&ball, Vec3(5, 0, 0), b0.rot};
  EXPECT_TRUE(separated_at_guess(b0, b1, {true, Vec3(2.5, 0, 0), 1.0}));
  EXPECT_FALSE(separated_at_guess(b0, b1, {false, Vec3(2.5, 0, 0), 1.0}));
  EXPECT_FALSE(separated_at_guess(b0, b1, {true, Vec3(0.5, 0, 0), 1.0}));
  EXPECT_FALSE(separated_at_guess(b0, b1, {true, Vec3(NAN, 0, 0), 1.0}));
}

// spheres: X0 = X_i + r_i/(r_i+r_j) D (midway), X_i + (d + r_i - r_j)/2 e (geometric);
// n = e, delta = r_i + r_j - d, a = sqrt(R_eff delta)
TEST(SuperellipsoidContact, sphere_sphere_exact)
{
  Random rng(1);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const double ri = rng.uniform(0.5, 2.0), rj = rng.uniform(0.5, 2.0);
    const Shape si = make_shape(ri, ri, ri, 2.0, 2.0), sj = make_shape(rj, rj, rj, 2.0, 2.0);
    const Vec3 e = rng.unit();
    const double d = rng.uniform(0.6, 1.3) * (ri + rj);
    const Body bi = {&si, Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), 0.0), rng.rotation()};
    const Body bj = {&sj, bi.center + d * e, rng.rotation()};
    for (Formulation form : {Formulation::MIDWAY, Formulation::GEOMETRIC}) {
      const ContactSolution sol = solve_contact(bi, bj, form, NEW_CONTACT);
      const Vec3 X0 = (form == Formulation::MIDWAY) ? Vec3(bi.center + ri / (ri + rj) * d * e)
                                                    : Vec3(bi.center + 0.5 * (d + ri - rj) * e);
      ASSERT_EQ(sol.status, (d < ri + rj) ? ContactStatus::TOUCHING : ContactStatus::SEPARATED);
      EXPECT_LT((sol.point - X0).norm(), 1e-12 * (ri + rj));
      EXPECT_LT((sol.normal - e).norm(), 1e-12);
      worst = std::max(worst, (sol.point - X0).norm() / (ri + rj));
      if (!sol.touching) continue;
      const Overlap o = compute_overlap(bi, bj, sol.point, sol.normal);
      EXPECT_NEAR(o.delta, ri + rj - d, 1e-12 * (ri + rj));
      EXPECT_LT((o.surface_i - (bi.center + ri * e)).norm(), 1e-12 * (ri + rj));
      EXPECT_LT((o.surface_j - (bj.center - rj * e)).norm(), 1e-12 * (ri + rj));
      worst = std::max(worst, std::fabs(o.delta - (ri + rj - d)) / (ri + rj));
      const double a = std::sqrt(ri * rj / (ri + rj) * o.delta);
      for (CurvatureMode mode : {CurvatureMode::MEAN, CurvatureMode::GAUSSIAN}) {
        const double expect = std::max(std::min(a, std::min(ri, rj)), 1e-4 * std::min(ri, rj));
        EXPECT_NEAR(contact_radius(bi, bj, o, mode, ri, rj), expect, 1e-12 * expect);
      }
    }
  }
  std::printf("[ INFO ] sphere-sphere max relative error %.2e\n", worst);
}

// coaxial bodies along a principal axis (j rotated about that axis): by symmetry X0 and
// the support points lie on the axis and delta = a_i + a_j - d exactly; ellipsoid tips
// have principal curvatures a/b^2, a/c^2
TEST(SuperellipsoidContact, aligned_along_axis_exact)
{
  Random rng(2);
  for (int trial = 0; trial < 500; ++trial) {
    const bool ellipsoids = trial % 2 == 0;
    const double n1 = ellipsoids ? 2.0 : rng.exponent(2.0, 8.0);
    const double n2 = ellipsoids ? 2.0 : rng.exponent(2.0, 8.0);
    const Vec3 hi = rng.half_axes(3.0), hj = rng.half_axes(3.0);
    const Shape si = make_shape(hi[0], hi[1], hi[2], n1, n2);
    const Shape sj = make_shape(hj[0], hj[1], hj[2], n2, n1);
    const Mat3 R = rng.rotation();
    const double d = (hi[0] + hj[0]) * rng.uniform(0.9, 0.999);
    const Body bi = {&si, Vec3(1.0, 2.0, 3.0), R};
    const Body bj = {&sj, bi.center + d * R.col(0),
                     R * axis_rotation(Vec3::UnitX(), rng.uniform(0.0, 6.3))};
    for (Formulation form : {Formulation::MIDWAY, Formulation::GEOMETRIC}) {
      const ContactSolution sol = solve_contact(bi, bj, form, NEW_CONTACT);
      ASSERT_EQ(sol.status, ContactStatus::TOUCHING);
      EXPECT_LT((sol.normal - R.col(0)).norm(), 1e-9);
      const Overlap o = compute_overlap(bi, bj, sol.point, sol.normal);
      EXPECT_NEAR(o.delta, hi[0] + hj[0] - d, 1e-9 * (hi[0] + hj[0]));
      if (!ellipsoids) continue;
      const double ki = 0.5 * (hi[0] / (hi[1] * hi[1]) + hi[0] / (hi[2] * hi[2]));
      const double kj = 0.5 * (hj[0] / (hj[1] * hj[1]) + hj[0] / (hj[2] * hj[2]));
      const double a = contact_radius(bi, bj, o, CurvatureMode::MEAN, 10.0, 10.0);
      EXPECT_NEAR(a, std::sqrt(o.delta / (ki + kj)), 1e-8 * a);
      const double gi = hi[0] / (hi[1] * hi[2]), gj = hj[0] / (hj[1] * hj[2]);
      const double ag = contact_radius(bi, bj, o, CurvatureMode::GAUSSIAN, 10.0, 10.0);
      EXPECT_NEAR(ag, std::sqrt(o.delta / (gi + gj)), 1e-8 * ag);
    }
  }
}

// the contact radius caps: flat faces (zero curvature) -> min(ri, rj); a > min(ri, rj) -> capped;
// a < 1e-4 min(ri, rj) -> floored
TEST(SuperellipsoidContact, contact_radius_caps)
{
  const Shape cube = make_shape(1.0, 1.0, 1.0, 10.0, 10.0);
  const Body bi = {&cube, Vec3::Zero(), Mat3::Identity()};
  const Body bj = {&cube, Vec3(0, 0, 1.99), Mat3::Identity()};
  const ContactSolution sol = solve_contact(bi, bj, Formulation::MIDWAY, NEW_CONTACT);
  ASSERT_EQ(sol.status, ContactStatus::TOUCHING);
  const Overlap o = compute_overlap(bi, bj, sol.point, sol.normal);
  EXPECT_NEAR(o.delta, 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(contact_radius(bi, bj, o, CurvatureMode::MEAN, 1.3, 1.2), 1.2);
  EXPECT_DOUBLE_EQ(contact_radius(bi, bj, o, CurvatureMode::GAUSSIAN, 1.3, 1.2), 1.2);

  const Shape ball = make_shape(1.0, 1.0, 1.0, 2.0, 2.0);
  const Body si = {&ball, Vec3::Zero(), Mat3::Identity()};
  const Body sj = {&ball, Vec3(1.5, 0, 0), Mat3::Identity()};
  Overlap deep = compute_overlap(si, sj, Vec3(0.75, 0, 0), Vec3::UnitX());
  EXPECT_NEAR(deep.delta, 0.5, 1e-14);
  EXPECT_NEAR(contact_radius(si, sj, deep, CurvatureMode::MEAN, 1.0, 1.0), 0.5, 1e-14);
  EXPECT_DOUBLE_EQ(contact_radius(si, sj, deep, CurvatureMode::MEAN, 0.3, 0.4), 0.3);
  Overlap tiny = deep;
  tiny.delta = 1e-12;
  EXPECT_DOUBLE_EQ(contact_radius(si, sj, tiny, CurvatureMode::MEAN, 1.0, 2.0), 1e-4);
}

/* ----------------------------------------------------------------------
   random poses of random superellipsoids vs the references. Tolerance band: pairs with
   |min max(phi_i, phi_j)| <= BAND may go either way; outside it the verdict must match.
------------------------------------------------------------------------- */

namespace {

struct RandomStats {
  int pairs = 0, converged = 0, touching = 0, in_band = 0, nonfinite = 0, fallback = 0;
  double value_err = 0.0, antiparallel = 0.0, chord_err = 0.0, projection_excess = 0.0;
  double location_dist = 0.0;
  long iterations = 0;
};

constexpr double BAND = 1e-8;

void check_pair(const Body &bi, const Body &bj, Formulation form, RandomStats &st)
{
  const double L = std::min(bi.shape->avg_radius, bj.shape->avg_radius);
  const ContactSolution sol = solve_contact(bi, bj, form, NEW_CONTACT);
  ++st.pairs;
  if (sol.formulation != form) {
    ++st.fallback;
    form = sol.formulation;    // check the problem that was solved
  }
  st.iterations += sol.iterations;
  if (!finite(sol)) {
    ++st.nonfinite;
    ADD_FAILURE() << "non-finite solution";
    return;
  }
  const double unit = (form == Formulation::MIDWAY) ? 1.0 : L;    // scale of phi
  const Reference ref = minimise_max(bi, bj, form, 1e-11 * unit);
  ASSERT_LT(ref.hi - ref.lo, 1e-9 * unit) << "reference did not converge";
  const double truth = 0.5 * (ref.lo + ref.hi);
  const bool band = std::fabs(truth) <= BAND * unit;
  if (band) ++st.in_band;
  if (!band) {
    EXPECT_EQ(sol.touching, truth < 0.0)
        << "verdict: reference [" << ref.lo << ", " << ref.hi << "] n " << bi.shape->n1 << " "
        << bi.shape->n2 << " / " << bj.shape->n1 << " " << bj.shape->n2;
  }
  if (sol.status == ContactStatus::NOT_CONVERGED) return;
  ++st.converged;

  // value: the solver's point attains the certified minimum
  const double fi = phi(bi, form, sol.point, nullptr), fj = phi(bj, form, sol.point, nullptr);
  const double value = std::max(fi, fj);
  EXPECT_GE(value, ref.lo - 1e-9 * unit);
  EXPECT_LE(value, ref.hi + 1e-9 * unit);
  st.value_err = std::max(st.value_err, std::max(ref.lo - value, value - ref.hi) / unit);

  // location: X0 inside the reference's final ellipsoid (inflated by 1e-7 L)
  const Mat3 P = ref.P + Mat3::Identity() * std::pow(1e-7 * L, 2);
  const Vec3 dx = sol.point - ref.center;
  EXPECT_LE(dx.dot(P.inverse() * dx), 1.0 + 1e-6);
  st.location_dist = std::max(st.location_dist, (sol.point - ref.best).norm() / L);

  // the normal is the outward normal of both level sets (general-path gradients)
  Vec3 gi, gj;
  phi(bi, form, sol.point, &gi);
  phi(bj, form, sol.point, &gj);
  const double sin_ij = gi.normalized().cross(gj.normalized()).norm();
  EXPECT_LT(sin_ij, 1e-9);
  EXPECT_LT((sol.normal - gi.normalized()).norm(), 1e-9);
  EXPECT_LT(gi.dot(gj), 0.0);
  st.antiparallel = std::max(st.antiparallel, sin_ij);

  if (!sol.touching) return;
  ++st.touching;
  const Overlap o = compute_overlap(bi, bj, sol.point, sol.normal);
  const Overlap os = compute_overlap(bi, bj, sol);    // starts from the solver's values
  EXPECT_NEAR(os.delta, o.delta, 1e-12 * L);
  EXPECT_LT((os.surface_i - o.surface_i).norm(), 1e-12 * L);
  const double li = chord_bisection(bi, sol.point, sol.normal);
  const double lj = chord_bisection(bj, sol.point, -sol.normal);
  EXPECT_NEAR(o.delta, li + lj, 1e-10 * L);
  st.chord_err = std::max(st.chord_err, std::fabs(o.delta - li - lj) / L);
  // a chord of the lens never exceeds the overlap of the projections onto n
  const Vec3 &n = sol.normal;
  const double projection = support(bi, n) + support(bj, -n);
  EXPECT_LE(o.delta, projection + 1e-10 * L);
  st.projection_excess = std::max(st.projection_excess, (o.delta - projection) / L);
  EXPECT_TRUE(std::isfinite(contact_radius(bi, bj, o, CurvatureMode::MEAN, 1.0, 1.0)));
}

void report(const char *name, const RandomStats &st)
{
  std::printf("[ INFO ] %s: %d pairs, %d converged (%.3f%%), %d touching, %d in band, "
              "%d fell back to MIDWAY, %.1f iterations/solve\n",
              name, st.pairs, st.converged, 100.0 * st.converged / st.pairs, st.touching,
              st.in_band, st.fallback, static_cast<double>(st.iterations) / st.pairs);
  std::printf("[ INFO ] %s: value vs ellipsoid-method bracket %.1e, |sin(g_i, g_j)| %.1e, "
              "chord vs bisection %.1e L, delta - projection overlap %.1e L, "
              "|X0 - X_ref| <= %.1e L\n",
              name, st.value_err, st.antiparallel, st.chord_err, st.projection_excess,
              st.location_dist);
}

void random_pairs(Formulation form, int count, unsigned seed, RandomStats &st)
{
  Random rng(seed);
  for (int pair = 0; pair < count; ++pair) {
    const Shape si = rng.shape(3.0, 8.0), sj = rng.shape(3.0, 8.0);
    const Body bi = {&si, Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
                     rng.rotation()};
    const double d = rng.uniform(0.3, 1.0) * (si.bound_radius + sj.bound_radius);
    const Body bj = {&sj, bi.center + d * rng.unit(), rng.rotation()};
    check_pair(bi, bj, form, st);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

}    // namespace

TEST(SuperellipsoidContact, random_pairs_midway)
{
  RandomStats st;
  random_pairs(Formulation::MIDWAY, 10000, 2024, st);
  report("midway", st);
  EXPECT_EQ(st.nonfinite, 0);
  EXPECT_GE(st.converged, 0.999 * st.pairs);
}

TEST(SuperellipsoidContact, random_pairs_geometric)
{
  RandomStats st;
  random_pairs(Formulation::GEOMETRIC, 4000, 2025, st);
  report("geometric", st);
  EXPECT_EQ(st.nonfinite, 0);
  EXPECT_GE(st.converged, 0.999 * st.pairs);
}

// near contact: j placed to touch i externally at a random surface point P of i (a random
// surface point of j turned so that its normal is -n_i(P), moved onto P): the tangent
// plane at P separates them. Then j is moved by +gap n (separated: the plane certifies it)
// or -gap n (overlapping: P - gap/2 n lies inside both; delta ~ gap), gap = 1e-6, 1e-9 L
TEST(SuperellipsoidContact, near_contact_verdicts)
{
  Random rng(13);
  RandomStats st;
  int checked = 0;
  double worst_delta = 0.0;
  for (int pair = 0; pair < 500; ++pair) {
    const Shape si = rng.shape(3.0, 8.0), sj = rng.shape(3.0, 8.0);
    const Body bi = {&si, Vec3::Zero(), rng.rotation()};
    const double L = std::min(si.avg_radius, sj.avg_radius);
    auto surface_point = [&](const Shape &s, Vec3 &normal) {
      const Vec3 d = rng.unit();
      const Vec3 x = d / (radial_local(s, d, nullptr, nullptr) + 1.0);
      shape_local(s, x, &normal, nullptr);
      normal.normalize();
      return x;
    };
    Vec3 ni, nj;
    const Vec3 xi = surface_point(si, ni), xj = surface_point(sj, nj);
    const Vec3 P = bi.rot * xi, n = bi.rot * ni;
    const Mat3 twist = axis_rotation(n, rng.uniform(0.0, 6.3));
    const Mat3 rot_j = twist * align(nj, -n);
    const Vec3 touch = P - rot_j * xj;
    for (double gap : {1e-6, 1e-9, -1e-9, -1e-6}) {
      const Body bj = {&sj, touch + gap * L * n, rot_j};
      for (Formulation form : {Formulation::MIDWAY, Formulation::GEOMETRIC}) {
        const ContactSolution sol = solve_contact(bi, bj, form, NEW_CONTACT);
        ASSERT_TRUE(finite(sol));
        EXPECT_NE(sol.status, ContactStatus::NOT_CONVERGED);
        ++checked;
        if (gap > 0.0) {
          EXPECT_FALSE(sol.touching) << "separated by a plane, gap " << gap << " L";
        } else {
          const Vec3 inside = P + 0.5 * gap * L * n;
          ASSERT_LT(phi(bi, form, inside, nullptr), 0.0);
          ASSERT_LT(phi(bj, form, inside, nullptr), 0.0);
          if (gap < -1e-8) {
            EXPECT_TRUE(sol.touching) << "overlapping by " << -gap << " L";
            const double delta = compute_overlap(bi, bj, sol).delta;
            EXPECT_NEAR(delta, -gap * L, 1e-3 * (-gap * L));
            worst_delta = std::max(worst_delta, std::fabs(delta / (-gap * L) - 1.0));
          }
          check_pair(bi, bj, form, st);
        }
      }
    }
  }
  report("near contact", st);
  std::printf("[ INFO ] near contact: %d solves at gaps +-1e-6, +-1e-9 L; overlap 1e-6 L "
              "recovered to %.1e relative\n",
              checked, worst_delta);
  EXPECT_GE(st.converged, 0.999 * st.pairs);
}

// n = 10 edge-to-edge, corner-to-corner and corner-to-face contacts, size ratios 1 to 10,
// overlaps 1e-6 to 5e-2 of the small body; symmetric set-ups put X0 and both support
// points on the line of centres, so delta equals the prescribed overlap; the same set-ups
// slightly tilted are checked against the references
TEST(SuperellipsoidContact, blocky_edges_and_corners)
{
  const Vec3 z = Vec3::UnitZ(), diagonal = Vec3::Ones().normalized();
  struct Setup {
    const char *name;
    Mat3 ri, rj;
  };
  const Setup setups[] = {
      {"edge-edge", axis_rotation(Vec3::UnitX(), M_PI / 4), axis_rotation(Vec3::UnitY(), M_PI / 4)},
      {"corner-corner", align(diagonal, z), align(diagonal, -z)},
      {"corner-face", align(diagonal, z), Mat3::Identity()},
      {"edge-face", axis_rotation(Vec3::UnitX(), M_PI / 4), Mat3::Identity()}};
  Random rng(10);
  RandomStats st;
  int exact = 0;
  for (const Setup &setup : setups) {
    for (double ratio : {1.0, 2.0, 5.0, 10.0}) {
      const Shape big = make_shape(1.0, 1.0, 1.0, 10.0, 10.0);
      const Shape small = make_shape(1.0 / ratio, 1.0 / ratio, 1.0 / ratio, 10.0, 10.0);
      for (double overlap : {1e-6, 1e-4, 1e-3, 1e-2, 5e-2}) {
        for (Formulation form : {Formulation::MIDWAY, Formulation::GEOMETRIC}) {
          const Body bi = {&big, Vec3::Zero(), setup.ri};
          Body bj = {&small, Vec3::Zero(), setup.rj};
          const double delta = overlap / ratio;
          bj.center = (support(bi, z) + support(bj, -z) - delta) * z;
          const ContactSolution sol = solve_contact(bi, bj, form, NEW_CONTACT);
          ASSERT_TRUE(finite(sol));
          EXPECT_EQ(sol.status, ContactStatus::TOUCHING) << setup.name << " ratio " << ratio;
          const Overlap o = compute_overlap(bi, bj, sol.point, sol.normal);
          EXPECT_NEAR(o.delta, delta, 1e-8 * delta) << setup.name << " ratio " << ratio;
          EXPECT_LT((sol.normal - z).norm(), 1e-8);
          ++exact;
          for (int tilt = 0; tilt < 4; ++tilt) {
            const Body ti = {&big, bi.center, axis_rotation(rng.unit(), 0.02) * bi.rot};
            const Body tj = {&small, bj.center, axis_rotation(rng.unit(), 0.02) * bj.rot};
            check_pair(ti, tj, form, st);
          }
        }
      }
    }
  }
  report("n=10 edges/corners (tilted)", st);
  std::printf("[ INFO ] %d symmetric n=10 set-ups with exact overlap\n", exact);
  EXPECT_EQ(st.nonfinite, 0);
  EXPECT_GE(st.converged, 0.99 * st.pairs);
}

// persistent contacts: after a small motion the warm start converges in few iterations
// to the cold-start solution; a perturbed guess converges to the same point
TEST(SuperellipsoidContact, warm_start)
{
  Random rng(11);
  int solves = 0, total = 0, worst = 0, same = 0, touching = 0, curved = 0;
  for (int pair = 0; pair < 2000; ++pair) {
    const Shape si = rng.shape(3.0, 8.0), sj = rng.shape(3.0, 8.0);
    Body bi = {&si, Vec3::Zero(), rng.rotation()};
    const Vec3 e = rng.unit();
    Body bj = {&sj, Vec3::Zero(), rng.rotation()};
    bj.center =
        (support(bi, e) + support(bj, -e) - 1e-2 * std::min(si.avg_radius, sj.avg_radius)) * e;
    const Formulation form = (pair % 2) ? Formulation::GEOMETRIC : Formulation::MIDWAY;
    ContactSolution prev = solve_contact(bi, bj, form, NEW_CONTACT);
    if (prev.status == ContactStatus::NOT_CONVERGED) continue;
    const double L = std::min(si.avg_radius, sj.avg_radius);
    for (int step = 0; step < 5; ++step) {
      bj.center += 1e-3 * L * rng.unit();
      bj.rot = axis_rotation(rng.unit(), 2e-3) * bj.rot;
      bi.rot = axis_rotation(rng.unit(), 2e-3) * bi.rot;
      const ContactSolution warm = solve_contact(bi, bj, form, {true, prev.point, prev.nu});
      const ContactSolution cold = solve_contact(bi, bj, form, NEW_CONTACT);
      ASSERT_NE(warm.status, ContactStatus::NOT_CONVERGED);
      ASSERT_NE(cold.status, ContactStatus::NOT_CONVERGED);
      // flat faces determine X0 only loosely along the face: compare the values
      const double vw = phi(bi, form, warm.point, nullptr), vc = phi(bi, form, cold.point, nullptr);
      EXPECT_NEAR(vw, vc, 1e-9 * ((form == Formulation::MIDWAY) ? 1.0 : L));
      EXPECT_LT((warm.normal - cold.normal).norm(), 1e-6);
      if ((warm.point - cold.point).norm() < 1e-8 * L) ++same;
      // the overlap search started from the warm solution's values and curvatures (from
      // the Hessians of a nearby point) reaches the same surface points as from scratch
      if (warm.touching) {
        const Overlap ow = compute_overlap(bi, bj, warm);
        const Overlap o = compute_overlap(bi, bj, warm.point, warm.normal);
        EXPECT_NEAR(ow.delta, o.delta, 1e-13 * L);
        EXPECT_LT((ow.surface_i - o.surface_i).norm(), 1e-13 * L);
        EXPECT_LT((ow.surface_j - o.surface_j).norm(), 1e-13 * L);
        curved += warm.curvature_i != 0.0 && warm.curvature_j != 0.0;
        ++touching;
      }
      ++solves;
      total += warm.iterations;
      worst = std::max(worst, warm.iterations);
      prev = warm;
    }
    // a perturbed guess of the same configuration
    const Vec3 guess = prev.point + 2e-2 * L * rng.unit();
    const ContactSolution again = solve_contact(bi, bj, form, {true, guess, 1.2 * prev.nu});
    ASSERT_NE(again.status, ContactStatus::NOT_CONVERGED);
    EXPECT_NEAR(phi(bi, form, again.point, nullptr), phi(bi, form, prev.point, nullptr),
                1e-9 * ((form == Formulation::MIDWAY) ? 1.0 : L));
  }
  const double mean = static_cast<double>(total) / solves;
  std::printf("[ INFO ] warm start: %d solves, %.2f iterations on average, at most %d; "
              "%d of them at the cold-start point to 1e-8 L; %d touching, %d with curvatures\n",
              solves, mean, worst, same, touching, curved);
  EXPECT_EQ(curved, touching);
  EXPECT_GT(touching, 200);
  EXPECT_LE(mean, 3.0);
  EXPECT_LE(worst, 10);
}

// a guess that is garbage (not finite, nu <= 0) falls back to the robust start
TEST(SuperellipsoidContact, invalid_guess_and_far_apart)
{
  const Shape s = make_shape(1.0, 0.5, 0.7, 8.0, 3.0);
  const Body bi = {&s, Vec3::Zero(), Mat3::Identity()};
  const Body bj = {&s, Vec3(1.5, 0.2, 0.1), axis_rotation(Vec3(1, 2, 3), 0.7)};
  const ContactSolution ref = solve_contact(bi, bj, Formulation::MIDWAY, NEW_CONTACT);
  ASSERT_EQ(ref.status, ContactStatus::TOUCHING);
  for (const ContactGuess &g :
       {ContactGuess{true, Vec3(NAN, 0, 0), 1.0}, ContactGuess{true, Vec3::Zero(), -1.0},
        ContactGuess{true, Vec3(50, 50, 50), 1e-12}, ContactGuess{true, bi.center, 1e12}}) {
    const ContactSolution sol = solve_contact(bi, bj, Formulation::MIDWAY, g);
    ASSERT_TRUE(finite(sol));
    EXPECT_EQ(sol.status, ContactStatus::TOUCHING);
    EXPECT_NEAR(phi(bi, Formulation::MIDWAY, sol.point, nullptr),
                phi(bi, Formulation::MIDWAY, ref.point, nullptr), 1e-9);
  }
  // far apart (no bounding tests in front): a finite SEPARATED answer
  const Body far = {&s, Vec3(30, -20, 10), Mat3::Identity()};
  for (Formulation form : {Formulation::MIDWAY, Formulation::GEOMETRIC}) {
    const ContactSolution sol = solve_contact(bi, far, form, NEW_CONTACT);
    ASSERT_TRUE(finite(sol));
    EXPECT_FALSE(sol.touching);
  }
  // coincident centres
  const ContactSolution same =
      solve_contact(bi, {&s, Vec3::Zero(), bj.rot}, Formulation::MIDWAY, NEW_CONTACT);
  ASSERT_TRUE(finite(same));
  EXPECT_TRUE(same.touching);
}

/* ----------------------------------------------------------------------
   OBB separating-axis test vs exact box intersection
------------------------------------------------------------------------- */

namespace {

// does the segment p0-p1 meet the box (slab clipping in the box frame)?
bool segment_meets_box(const Vec3 &p0, const Vec3 &p1, const Body &box)
{
  const Vec3 q0 = box.rot.transpose() * (p0 - box.center);
  const Vec3 q1 = box.rot.transpose() * (p1 - box.center);
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double h = box.shape->half[k], d = q1[k] - q0[k];
    if (d == 0.0) {
      if (std::fabs(q0[k]) > h) return false;
      continue;
    }
    double ta = (-h - q0[k]) / d, tb = (h - q0[k]) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// convex polytopes intersect iff an edge of one meets the other (every vertex of the
// intersection is a vertex of one or an edge-face crossing)
bool edges_meet(const Body &a, const Body &b)
{
  for (int axis = 0; axis < 3; ++axis) {
    for (int s1 : {-1, 1}) {
      for (int s2 : {-1, 1}) {
        Vec3 lo, hi;
        lo[axis] = -1.0;
        hi[axis] = 1.0;
        lo[(axis + 1) % 3] = hi[(axis + 1) % 3] = s1;
        lo[(axis + 2) % 3] = hi[(axis + 2) % 3] = s2;
        const Vec3 p0 = a.center + a.rot * lo.cwiseProduct(a.shape->half);
        const Vec3 p1 = a.center + a.rot * hi.cwiseProduct(a.shape->half);
        if (segment_meets_box(p0, p1, b)) return true;
      }
    }
  }
  return false;
}

bool boxes_intersect(const Body &a, const Body &b)
{
  return edges_meet(a, b) || edges_meet(b, a);
}

}    // namespace

TEST(SuperellipsoidContact, obb_against_exact_intersection)
{
  Random rng(12);
  int intersecting = 0, false_separated = 0, false_overlap = 0, cache_mismatch = 0;
  int thin = 0, thin_overlap = 0;
  const int pairs = 100000;
  for (int pair = 0; pair < pairs; ++pair) {
    const Vec3 ha = rng.half_axes(10.0), hb = rng.half_axes(10.0);
    const Shape sa = make_shape(ha[0], ha[1], ha[2], 2.0, 2.0);
    const Shape sb = make_shape(hb[0], hb[1], hb[2], 2.0, 2.0);
    Body a = {&sa, Vec3::Zero(), rng.rotation()};
    Body b = {&sb, Vec3::Zero(), rng.rotation()};
    const int kind = pair % 5;
    if (kind == 1) b.rot = a.rot;    // parallel edges everywhere
    if (kind == 2) b.rot = a.rot * axis_rotation(Vec3::Unit(rng.integer(0, 2)), M_PI / 2);
    if (kind == 3)
      b.rot = a.rot * axis_rotation(Vec3::Unit(rng.integer(0, 2)), rng.uniform(0, 6.3));
    if (kind == 4) b.rot = axis_rotation(rng.unit(), 1e-9) * a.rot;
    const double reach = ha.norm() + hb.norm();
    b.center = rng.uniform(0.2, 1.0) * reach * rng.unit();
    const bool touching_faces = kind >= 1 && pair % 10 < 5;
    if (touching_faces) {
      // face to face with a gap or overlap of 1e-9 and a random sideways offset
      const int k = rng.integer(0, 2);
      const double side = rng.uniform(-1.0, 1.0) * (ha[(k + 1) % 3] + 0.5);
      Vec3 local = Vec3::Zero();
      // extent of b along a's axis k: sum_l hb_l |B_l . A_k|
      local[k] =
          ha[k] + (b.rot.transpose() * a.rot.col(k)).cwiseAbs().dot(hb) + rng.uniform(-1e-9, 1e-9);
      local[(k + 1) % 3] = side;
      b.center = a.rot * local;
    }
    const bool truth = boxes_intersect(a, b);
    int cache = -1;
    const bool separated = obb_separated(a, b, cache);
    if (truth) ++intersecting;
    if (truth && separated) ++false_separated;
    // disjoint but not separated: conservative, allowed within the 1e-6 margin only
    if (!truth && !separated) ++(touching_faces ? thin_overlap : false_overlap);
    if (touching_faces) ++thin;
    int random_cache = rng.integer(-1, 14);
    if (obb_separated(a, b, random_cache) != separated) ++cache_mismatch;
    if (separated) {
      int again = cache;
      EXPECT_TRUE(obb_separated(a, b, again));
      EXPECT_EQ(again, cache);
    }
  }
  std::printf("[ INFO ] OBB: %d pairs, %d intersecting, %d false separated, %d reported "
              "overlapping but disjoint; of %d face-to-face pairs within 1e-9, %d disjoint ones "
              "reported overlapping (conservative margin)\n",
              pairs, intersecting, false_separated, false_overlap, thin, thin_overlap);
  EXPECT_EQ(false_separated, 0);
  EXPECT_EQ(cache_mismatch, 0);
  EXPECT_EQ(false_overlap, 0);
  EXPECT_GT(intersecting, pairs / 5);
}

// a block resting exactly aligned on a flat slab (n = 8 on n = 10): A = H_i + nu H_j is
// near singular along the faces and exactly singular on the block's axes (y = 0 below);
// cold and warm solves must converge. The slab is flat to |x/a|^10 <= 1e-6 where the block
// sits, so the normal is z and the overlap the prescribed one to that order
TEST(SuperellipsoidContact, aligned_flat_faces)
{
  const Shape slab = make_shape(5.0, 5.0, 0.5, 10.0, 10.0);
  const Shape block = make_shape(0.5, 0.5, 0.5, 8.0, 8.0);
  const Body bi = {&slab, Vec3::Zero(), Mat3::Identity()};
  Random rng(12);
  int solves = 0, converged = 0, warm_converged = 0, worst = 0;
  for (int k = 0; k < 400; ++k) {
    const double x = 1.25 * rng.uniform(-1.0, 1.0);
    const double y = (k % 4 == 0) ? 0.0 : 1.25 * rng.uniform(-1.0, 1.0);
    const double overlap = 1e-3 * rng.uniform(0.5, 2.0);
    Body bj = {&block, Vec3(x, y, 1.0 - overlap), Mat3::Identity()};
    for (Formulation form : {Formulation::MIDWAY, Formulation::GEOMETRIC}) {
      const ContactSolution sol = solve_contact(bi, bj, form, NEW_CONTACT);
      ++solves;
      ASSERT_TRUE(finite(sol));
      worst = std::max(worst, sol.iterations);
      if (sol.status == ContactStatus::TOUCHING) ++converged;
      EXPECT_TRUE(sol.touching);
      EXPECT_LT((sol.normal - Vec3::UnitZ()).norm(), 1e-5);
      const Overlap o = compute_overlap(bi, bj, sol);
      EXPECT_NEAR(o.delta, overlap, 1e-3 * overlap);
      Body moved = bj;
      moved.center += Vec3(1e-4 * rng.uniform(-1.0, 1.0), 1e-4 * rng.uniform(-1.0, 1.0), 0.0);
      const ContactSolution warm = solve_contact(bi, moved, form, {true, sol.point, sol.nu});
      if (warm.status == ContactStatus::TOUCHING) ++warm_converged;
    }
  }
  std::printf("[ INFO ] aligned flat faces: %d of %d cold and %d warm solves converged, "
              "at most %d iterations\n",
              converged, solves, warm_converged, worst);
  EXPECT_EQ(converged, solves);
  EXPECT_EQ(warm_converged, solves);
}

/* ----------------------------------------------------------------------
   very blocky shapes, up to MAX_BLOCKINESS (issue 15): every solve of a sweep of
   blockiness (n1 = n2 and n1 != n2, both bodies alike and, for random poses, unlike)
   x orientation class (face-face, edge-face, corner-face, edge-edge of cubes, random
   poses of random half axes) x size ratio 1 to 10 (either body the small one) x
   overlap 1e-4, 1e-2, 0.1 L and gap 1e-4, 1e-2 L along the line of centres (L the
   smaller average radius) x MIDWAY and GEOMETRIC, new contacts and five warm-started
   steps (both bodies turned by 2e-3 rad, j slid by 1e-3 L, the projections kept)
   converges, with the verdict proven independently of the solver:
   - a gap along the line of centres separates (closed-form support functions), and
     cubes of n1 = n2 (or aligned faces) placed with their supports on the line of
     centres overlap there (support points of both on it);
   - otherwise the solver's verdict is proven: a touching X0 inside both bodies (general
     path), a separated one by the plane normal to its normal (closed-form supports); what
     neither proves is decided by the ellipsoid method
------------------------------------------------------------------------- */

namespace {

struct SweepRow {
  long solves = 0, failed = 0, iterations = 0, worst = 0;
  void add(const ContactSolution &s)
  {
    ++solves;
    failed += s.status == ContactStatus::NOT_CONVERGED;
    iterations += s.iterations;
    worst = std::max(worst, static_cast<long>(s.iterations));
  }
};

}    // namespace

TEST(SuperellipsoidContact, blockiness_sweep)
{
  const double blocks[][2] = {{2, 2},     {3, 3},     {4, 4},      {8, 8},     {16, 16},
                              {30, 30},   {50, 50},   {66, 66},    {67, 67},   {68, 68},
                              {80, 80},   {99.5, 99.5}, {100, 100}, {4, 3},    {30, 60},
                              {2, 100},   {100, 2},   {3, 100},    {100, 50},  {50, 100}};
  const int nblocks = sizeof(blocks) / sizeof(blocks[0]);
  ASSERT_EQ(blocks[12][0], MAX_BLOCKINESS);
  const char *const classes[] = {"face-face", "edge-face", "corner-face", "edge-edge", "random"};
  const Vec3 z = Vec3::UnitZ(), diagonal = Vec3::Ones().normalized();
  Random rng(15);
  std::vector<SweepRow> cold(nblocks * 5), warm(nblocks * 5);
  int wrong = 0, proven = 0, references = 0, chords = 0, exact = 0, reported = 0;
  double worst_chord = 0.0, worst_exact = 0.0;

  for (int b = 0; b < nblocks; ++b) {
    for (int c = 0; c < 5; ++c) {
      for (double ratio : {1.0, 2.0, 5.0, 10.0}) {
        for (double depth : {1e-4, 1e-2, 0.1, -1e-4, -1e-2}) {
          for (int variant = 0; variant < ((c == 4) ? 4 : 2); ++variant) {
            // odd variants: i the small body, and for the cubes both turned by 0.02 rad
            const double si_n1 = blocks[b][0], si_n2 = blocks[b][1];
            double sj_n1 = si_n1, sj_n2 = si_n2;
            Vec3 half_i = Vec3::Constant(0.5), half_j = Vec3::Constant(0.5);
            Mat3 ri, rj;
            Vec3 e = z;
            switch (c) {
              case 0:
                ri = rj = Mat3::Identity();
                break;
              case 1:
                ri = axis_rotation(Vec3::UnitX(), M_PI / 4);
                rj = Mat3::Identity();
                break;
              case 2:
                ri = align(diagonal, z);
                rj = Mat3::Identity();
                break;
              case 3:
                ri = axis_rotation(Vec3::UnitX(), M_PI / 4);
                rj = axis_rotation(Vec3::UnitY(), M_PI / 4);
                break;
              default:
                ri = rng.rotation();
                rj = rng.rotation();
                e = rng.unit();
                half_i = rng.half_axes(2.0, 0.5);
                half_j = rng.half_axes(2.0, 0.5);
                if (rng.uniform() < 0.5) {    // unlike blockiness
                  const int o = rng.integer(0, nblocks - 1);
                  sj_n1 = blocks[o][0];
                  sj_n2 = blocks[o][1];
                }
            }
            if (variant == 1 && c < 4) {
              ri = axis_rotation(rng.unit(), 0.02) * ri;
              rj = axis_rotation(rng.unit(), 0.02) * rj;
            }
            (variant % 2 ? half_i : half_j) /= ratio;
            const Shape si = make_shape(half_i[0], half_i[1], half_i[2], si_n1, si_n2);
            const Shape sj = make_shape(half_j[0], half_j[1], half_j[2], sj_n1, sj_n2);
            const double L = std::min(si.avg_radius, sj.avg_radius), delta = depth * L;
            Body bi = {&si, Vec3(0.3, -0.2, 0.1), ri}, bj = {&sj, bi.center, rj};
            // j along e at the distance where the projections onto e overlap by delta
            const auto place = [&] {
              const double d = support_local(si, bi.rot.transpose() * e) +
                  support_local(sj, bj.rot.transpose() * (-e)) - delta;
              bj.center += (d - e.dot(bj.center - bi.center)) * e;
            };
            place();
            // verdicts known from the construction (variant 0 only for the overlaps), and for
            // random poses by the ellipsoid method (on r G: its verdict is that of F)
            const bool symmetric = variant == 0 && c < 4 && (c == 0 || si_n1 == si_n2);
            int known = (depth < 0.0) ? 0 : (symmetric ? 1 : -1);
            if (c == 4 && known < 0) {
              const Reference ref = minimise_max(bi, bj, Formulation::GEOMETRIC, 1e-12 * L);
              ++references;
              if (ref.hi < 0.0) known = 1;
              if (ref.lo > 0.0) known = 0;
            }
            for (int form_index = 0; form_index < 2; ++form_index) {
              const Formulation form = form_index ? Formulation::GEOMETRIC : Formulation::MIDWAY;
              Body ti = bi, tj = bj;
              ContactSolution prev;
              for (int step = 0; step <= 5; ++step) {
                ContactSolution sol;
                if (step == 0) {
                  sol = solve_contact(ti, tj, form, NEW_CONTACT);
                  cold[5 * b + c].add(sol);
                } else {
                  ti.rot = axis_rotation(rng.unit(), 2e-3) * ti.rot;
                  tj.rot = axis_rotation(rng.unit(), 2e-3) * tj.rot;
                  const Vec3 slide = 1e-3 * L * rng.unit();
                  tj.center += slide - slide.dot(e) * e;
                  const double d = support_local(si, ti.rot.transpose() * e) +
                      support_local(sj, tj.rot.transpose() * (-e)) - delta;
                  tj.center += (d - e.dot(tj.center - ti.center)) * e;
                  SolverSettings set;    // as the pair style solves
                  set.plane_rejection = true;
                  ContactGuess guess = {prev.status != ContactStatus::NOT_CONVERGED, prev.point,
                                        prev.nu, prev.touching};
                  sol = solve_contact(ti, tj, form, guess, set);
                  warm[5 * b + c].add(sol);
                }
                prev = sol;
                ASSERT_TRUE(finite(sol));
                if (sol.status == ContactStatus::NOT_CONVERGED && reported++ < 10)
                  ADD_FAILURE() << "not converged: (" << si_n1 << "," << si_n2 << ")/(" << sj_n1
                                << "," << sj_n2 << ") " << classes[c] << " ratio " << ratio
                                << " depth " << depth << " variant " << variant << " form "
                                << form_index << " step " << step << ", " << sol.iterations
                                << " iterations";
                // the truth
                int truth = (step == 0 || depth < 0.0) ? known : -1;    // 1 touching, 0 not
                bool proof;
                if (sol.touching) {
                  proof = phi(ti, Formulation::MIDWAY, sol.point, nullptr) < 0.0 &&
                      phi(tj, Formulation::MIDWAY, sol.point, nullptr) < 0.0;
                } else {
                  const Vec3 &n = sol.normal;
                  proof = support(ti, n) + support(tj, -n) < n.dot(tj.center - ti.center);
                }
                proven += proof;
                if (truth < 0 && !proof) {
                  ++references;
                  const Reference ref = minimise_max(ti, tj, Formulation::GEOMETRIC, 1e-12 * L);
                  if (ref.hi < 0.0) truth = 1;
                  if (ref.lo > 0.0) truth = 0;
                }
                if (truth >= 0 && sol.touching != (truth == 1)) {
                  ++wrong;
                  ADD_FAILURE() << "verdict " << sol.touching << ", truth " << truth << ": ("
                                << si_n1 << "," << si_n2 << ") " << classes[c] << " ratio "
                                << ratio << " depth " << depth << " variant " << variant
                                << " form " << form_index << " step " << step;
                }
                if (!sol.touching || sol.status == ContactStatus::NOT_CONVERGED) continue;
                // the overlap along the normal: the chords by bisection, and the prescribed
                // one where the support points are unique and on the line of centres
                const Overlap o = compute_overlap(ti, tj, sol);
                const double chord = chord_bisection(ti, sol.point, sol.normal) +
                    chord_bisection(tj, sol.point, -sol.normal);
                EXPECT_NEAR(o.delta, chord, 1e-9 * L);
                worst_chord = std::max(worst_chord, std::fabs(o.delta - chord) / L);
                ++chords;
                if (symmetric && step == 0 && (c == 2 || c == 3)) {
                  EXPECT_NEAR(o.delta, delta, 1e-6 * delta) << classes[c];
                  worst_exact = std::max(worst_exact, std::fabs(o.delta / delta - 1.0));
                  ++exact;
                }
              }
            }
          }
        }
      }
    }
  }

  long failed = 0, solves = 0;
  std::printf("[ INFO ] blockiness sweep: new contacts | warm starts (solves, not converged, "
              "mean and max iterations)\n");
  for (int b = 0; b < nblocks; ++b)
    for (int c = 0; c < 5; ++c) {
      const SweepRow &r = cold[5 * b + c], &w = warm[5 * b + c];
      std::printf("[ INFO ]   (%4g,%4g) %-11s %4ld %2ld %5.1f %3ld | %4ld %2ld %5.2f %3ld\n",
                  blocks[b][0], blocks[b][1], classes[c], r.solves, r.failed,
                  static_cast<double>(r.iterations) / r.solves, r.worst, w.solves, w.failed,
                  static_cast<double>(w.iterations) / w.solves, w.worst);
      failed += r.failed + w.failed;
      solves += r.solves + w.solves;
    }
  std::printf("[ INFO ] blockiness sweep: %ld solves, %ld not converged, %d wrong verdicts; %d "
              "verdicts proven by a point inside both or a separating plane, %d by the ellipsoid "
              "method; %d chords within %.1e L of bisection, %d prescribed overlaps within %.1e\n",
              solves, failed, wrong, proven, references, chords, worst_chord, exact, worst_exact);
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(exact, 100);
}

// elongated bodies (issue 15, hostile D2, D3): j placed to touch i at a surface point P of i
// (on i's side, j's tip or side), then moved along the normal from a gap of 0.2 w to an
// overlap of 0.1 w (w the smaller half axis of both), turning slowly, warm started as the
// pair style solves; needles (a, w, w) and plates (a, a, w) of aspect a / w up to MAX_ASPECT
// against the same shape up to 3 times smaller (at aspect 10 also 10 and 100 times smaller),
// and against a compact one (aspect 2) 10 and 100 times smaller. Every solve converges; a point known inside both gives a contact
// whose overlap equals the chords along the normal by bisection. Before the elongated
// continuation (geometric stages, length unit from the thin axes) 45% of the new contacts of
// 100:1 needles tip on side did not converge
namespace {
struct AspectRow {
  long solves = 0, failed = 0, cold = 0, wrong = 0;
  double chord_err = 0.0;
};

AspectRow approach(const Shape &si, const Shape &sj, bool tip, Random &rng, int trials)
{
  AspectRow row;
  const double w = std::min(si.half.minCoeff(), sj.half.minCoeff());
  auto surface_point = [&](const Shape &s, bool at_tip, Vec3 &normal) {
    Vec3 d = at_tip
        ? Vec3(rng.uniform() < 0.5 ? 1.0 : -1.0, rng.uniform(-0.02, 0.02), rng.uniform(-0.02, 0.02))
        : Vec3(rng.uniform(-0.5, 0.5) * s.half[0], rng.uniform(-1, 1) * s.half[1],
               rng.uniform(-1, 1) * s.half[2]);
    d.normalize();
    const Vec3 x = d / (radial_local(s, d, nullptr, nullptr) + 1.0);
    shape_local(s, x, &normal, nullptr);
    normal.normalize();
    return x;
  };
  for (int trial = 0; trial < trials; ++trial) {
    const Body bi = {&si, Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
                     rng.rotation()};
    Vec3 ni, nj;
    const Vec3 xi = surface_point(si, false, ni), xj = surface_point(sj, tip, nj);
    const Vec3 P = bi.center + bi.rot * xi, n = bi.rot * ni;
    const Mat3 rot_j = axis_rotation(n, rng.uniform(0.0, 6.3)) * align(nj, -n);
    const Vec3 touch = P - rot_j * xj, axis = rng.unit();
    const double turn = 1e-3 * w / std::max(si.bound_radius, sj.bound_radius);
    ContactSolution prev;
    constexpr int STEPS = 30;
    for (int step = 0; step <= STEPS; ++step) {
      const double depth = w * (-0.2 + 0.3 * step / STEPS);
      const Body ti = {&si, bi.center, axis_rotation(axis, -turn * (step - STEPS)) * bi.rot};
      const Body tj = {&sj, touch - depth * n, axis_rotation(axis, turn * (step - STEPS)) * rot_j};
      SolverSettings set;    // as the pair style solves
      set.plane_rejection = true;
      const bool warm = step > 0 && prev.status != ContactStatus::NOT_CONVERGED;
      const ContactGuess guess = {warm, prev.point, prev.nu, prev.touching};
      const ContactSolution sol = solve_contact(ti, tj, Formulation::MIDWAY, guess, set);
      prev = sol;
      ++row.solves;
      row.cold += !warm;
      if (sol.status == ContactStatus::NOT_CONVERGED) {
        ++row.failed;
        continue;
      }
      const Vec3 q = P - 0.5 * depth * n;    // inside both for an overlap
      const bool inside = depth > 0.0 &&
          shape_local_general(si, ti.rot.transpose() * (q - ti.center), nullptr, nullptr) < 0.0 &&
          shape_local_general(sj, tj.rot.transpose() * (q - tj.center), nullptr, nullptr) < 0.0;
      if (inside && !sol.touching) ++row.wrong;
      if (!sol.touching) continue;
      const Overlap o = compute_overlap(ti, tj, sol);
      const double chord =
          chord_bisection(ti, sol.point, sol.normal) + chord_bisection(tj, sol.point, -sol.normal);
      row.chord_err = std::max(row.chord_err, std::fabs(o.delta - chord) / w);
    }
  }
  return row;
}
}    // namespace

TEST(SuperellipsoidContact, aspect_ratio_sweep)
{
  Random rng(16);
  long solves = 0, failed = 0, wrong = 0;
  double chord_err = 0.0;
  std::printf("[ INFO ] aspect ratio sweep: kind aspect size-ratio n contact: solves (new), not "
              "converged\n");
  auto shape = [](bool plate, double aspect, double big, double n) {
    const double w = big / aspect;
    return plate ? make_shape(big, big, w, n, n) : make_shape(big, w, w, n, n);
  };
  for (bool plate : {false, true})
    for (double aspect : {10.0, 50.0, MAX_ASPECT})
      for (double ratio : {1.0, 3.0, 10.0, 100.0}) {
        // elongated and more than 3 times smaller: refused by the pair style, a compact j
        const double aspect_j = (ratio > 3.0 && aspect > 10.0) ? 2.0 : aspect;
        for (double n : {2.0, 8.0})
          for (bool tip : {true, false}) {
            const Shape si = shape(plate, aspect, aspect, n);
            const Shape sj = shape(plate, aspect_j, aspect / ratio, n);
            const AspectRow r = approach(si, sj, tip, rng, 3);
            std::printf("[ INFO ]   %-6s %4g %4g %g %-4s: %4ld (%3ld) %ld\n",
                        plate ? "plate" : "needle", aspect, ratio, n, tip ? "tip" : "side",
                        r.solves, r.cold, r.failed);
            solves += r.solves;
            failed += r.failed;
            wrong += r.wrong;
            chord_err = std::max(chord_err, r.chord_err);
          }
      }
  std::printf("[ INFO ] aspect ratio sweep: %ld solves, %ld not converged, %ld wrong verdicts, "
              "overlaps within %.1e w of the chords\n",
              solves, failed, wrong, chord_err);
  EXPECT_EQ(failed, 0);
  EXPECT_EQ(wrong, 0);
  EXPECT_LT(chord_err, 1e-8);
}

// hostile D2: a 10:1 ellipsoid tilted by 45 degrees, its tip on a 400 x 400 x 4 plate (n = 8)
// from 0.3 above to 0.3 into it: every new contact solves (before: none did, and an overlapping
// tip was taken as separated)
TEST(SuperellipsoidContact, needle_tip_on_plate)
{
  const Shape plate = make_shape(200.0, 200.0, 2.0, 8.0, 8.0);
  const Shape needle = make_shape(5.0, 0.5, 0.5, 2.0, 2.0);
  const Mat3 tilt = axis_rotation(Vec3::UnitY(), M_PI / 4);
  const Body bi = {&plate, Vec3(0.0, 0.0, -2.0), Mat3::Identity()};
  const double low = needle.half.cwiseProduct(tilt.transpose() * Vec3::UnitZ()).norm();
  for (int k = -6; k <= 6; ++k)
    for (Formulation form : {Formulation::MIDWAY, Formulation::GEOMETRIC}) {
      const double depth = 0.05 * k;
      if (k == 0) continue;    // touching: either verdict
      const Body bj = {&needle, Vec3(0.0, 0.0, low - depth), tilt};
      const ContactSolution sol = solve_contact(bi, bj, form, NEW_CONTACT);
      ASSERT_NE(sol.status, ContactStatus::NOT_CONVERGED) << "depth " << depth;
      EXPECT_EQ(sol.touching, depth > 0.0) << "depth " << depth;
      EXPECT_LT((sol.normal - Vec3::UnitZ()).norm(), 1e-8);
      if (!sol.touching) continue;
      const Overlap o = compute_overlap(bi, bj, sol);
      EXPECT_NEAR(o.delta,
                  chord_bisection(bi, sol.point, sol.normal) +
                      chord_bisection(bj, sol.point, -sol.normal),
                  1e-10);
      EXPECT_GT(o.delta, 0.5 * depth);    // the chord through X0 of the tip's lens
      EXPECT_LE(o.delta, depth + 1e-10);
    }
}
