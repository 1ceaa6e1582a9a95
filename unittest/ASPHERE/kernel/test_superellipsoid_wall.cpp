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

// support point, plane and curved-wall contacts of superellipsoid_wall.h against analytic
// solutions and an independent brute-force reference:
// - analytic wall oracles (plane, sphere, cylinder, cone; inside and outside);
// - the deepest point by dense sampling of the particle surface (radial projection of
//   Fibonacci directions through the general-path shape function), refined from the best
//   samples by Nelder-Mead in a chart of directions: no support point, no Newton, no
//   curvature of the kernel is used.

#include "superellipsoid_wall.h"
#include "superellipsoid_reference.h"

#include "kernel_test_utils.h"

#include "gtest/gtest.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <type_traits>
#include <vector>

using namespace SuperEllipsoid;
using KernelTest::Random;

namespace {

// ---- analytic walls. depth(X) = m.(S - X) > 0 beyond the surface

struct PlaneWall {
  Vec3 point, normal;
  SurfacePoint operator()(const Vec3 &X) const
  {
    return {true, X - normal.dot(X - point) * normal, normal, 0.0};
  }
};

// sphere of centre c, radius R; inside: particles in the ball (concave), else outside
struct SphereWall {
  Vec3 c;
  double R;
  bool inside;
  SurfacePoint operator()(const Vec3 &X) const
  {
    Vec3 u = X - c;
    const double r = u.norm();
    u = (r > 0.0) ? Vec3(u / r) : Vec3(1.0, 0.0, 0.0);
    return {true, c + R * u, inside ? Vec3(-u) : u, inside ? -R : R};
  }
};

// infinite cylinder through c along unit axis, radius R; LAMMPS' mean radius -+2R
struct CylinderWall {
  Vec3 c, axis;
  double R;
  bool inside;
  SurfacePoint operator()(const Vec3 &X) const
  {
    const Vec3 d = X - c;
    const double z = axis.dot(d);
    Vec3 u = d - z * axis;
    const double r = u.norm();
    u = (r > 0.0) ? Vec3(u / r) : axis.unitOrthogonal();
    return {true, c + z * axis + R * u, inside ? Vec3(-u) : u, inside ? -2.0 * R : 2.0 * R};
  }
};

// inside of the cone with apex A, unit axis, half angle alpha, lateral surface only (the
// nearest point on the generator of X's half plane, valid away from the apex); mean radius
// -2 r / cos(alpha) (r: the circle's radius at the surface point)
struct ConeWall {
  Vec3 apex, axis;
  double alpha;
  SurfacePoint operator()(const Vec3 &X) const
  {
    const Vec3 d = X - apex;
    const double z = axis.dot(d);
    Vec3 u = d - z * axis;
    const double r = u.norm();
    u = (r > 0.0) ? Vec3(u / r) : axis.unitOrthogonal();
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    const Vec3 out = ca * u - sa * axis;    // outward normal of the cone
    const double dist = r * ca - z * sa;    // signed, > 0 outside
    const Vec3 S = X - dist * out;
    const double rs = (S - apex - axis.dot(S - apex) * axis).norm();
    return {true, S, -out, -2.0 * rs / ca};
  }
};

// ---- reference gauge: || ( ||(X, Y)||_n2, Z ) ||_n1 with X = |x/a|.., each norm relative to
// its larger argument (no power under- or overflows where it matters, unlike f + 1 near the
// z axis for large n2), and its gradient (N/g)^(n1-1) (X/N)^(n2-1) sgn(x) / a, ...

// ||(u, v)||_n and the ratios u/norm, v/norm
double scaled_norm(double u, double v, double n, double &ru, double &rv)
{
  const double t = std::max(u, v);
  if (t == 0.0) {
    ru = rv = 0.0;
    return 0.0;
  }
  const double norm = t * std::pow(std::pow(u / t, n) + std::pow(v / t, n), 1.0 / n);
  ru = u / norm;
  rv = v / norm;
  return norm;
}

double reference_gauge(const Shape &s, const Vec3 &x, Vec3 *grad)
{
  const Vec3 X = x.cwiseProduct(s.inv_half).cwiseAbs();
  double rx, ry, rN, rz;
  const double N = scaled_norm(X[0], X[1], s.n2, rx, ry);
  const double gauge = scaled_norm(N, X[2], s.n1, rN, rz);
  if (grad) {
    const double outer = std::pow(rN, s.n1 - 1.0);
    *grad = Vec3(outer * std::pow(rx, s.n2 - 1.0), outer * std::pow(ry, s.n2 - 1.0),
                 std::pow(rz, s.n1 - 1.0))
                .cwiseProduct(s.inv_half)
                .cwiseProduct(Vec3(detail::sign(x[0]), detail::sign(x[1]), detail::sign(x[2])));
  }
  return gauge;
}

// ---- shapes of the accuracy tests

struct ShapeClass {
  const char *name;
  std::function<Shape(Random &)> make;
};

const std::vector<ShapeClass> &shape_classes()
{
  static const std::vector<ShapeClass> classes = {
      {"sphere",
       [](Random &rng) {
         const double r = rng.uniform(0.5, 2.0);
         return make_shape(r, r, r, 2.0, 2.0);
       }},
      {"ellipsoid",
       [](Random &rng) {
         const Vec3 h = rng.half_axes(4.0);
         return make_shape(h[0], h[1], h[2], 2.0, 2.0);
       }},
      {"cube n=4",
       [](Random &rng) {
         const Vec3 h = rng.half_axes(2.0);
         return make_shape(h[0], h[1], h[2], 4.0, 4.0);
       }},
      {"cube n=8",
       [](Random &rng) {
         const Vec3 h = rng.half_axes(2.0);
         return make_shape(h[0], h[1], h[2], 8.0, 8.0);
       }},
      {"(4,3)",
       [](Random &rng) {
         const Vec3 h = rng.half_axes(2.0);
         return make_shape(h[0], h[1], h[2], 4.0, 3.0);
       }},
      {"cylinder (8,2)",
       [](Random &rng) {
         const double r = rng.uniform(0.5, 1.5);
         return make_shape(r, r, r * rng.uniform(0.5, 2.0), 8.0, 2.0);
       }},
  };
  return classes;
}

// ---- brute-force deepest point

// surface point on the ray through unit direction w (body frame), reference gauge
Vec3 surface_along(const Shape &s, const Vec3 &w)
{
  return w / reference_gauge(s, w, nullptr);
}

std::vector<Vec3> fibonacci_directions(int n)
{
  std::vector<Vec3> dirs(n);
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z);
    dirs[i] = Vec3(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return dirs;
}

// maximise f over the unit sphere near w0: Nelder-Mead in the chart
// w(t) = normalize(w0 + t1 e1 + t2 e2), from a simplex of size step
template <class Fn> Vec3 nelder_mead(Fn f, const Vec3 &w0, double step, double &best)
{
  const Vec3 e1 = w0.unitOrthogonal(), e2 = w0.cross(e1);
  const auto at = [&](const Eigen::Vector2d &t) {
    return Vec3((w0 + t[0] * e1 + t[1] * e2).normalized());
  };
  Eigen::Vector2d p[3] = {{0.0, 0.0}, {step, 0.0}, {0.0, step}};
  double v[3];
  for (int k = 0; k < 3; ++k) v[k] = -f(at(p[k]));
  for (int it = 0; it < 4000; ++it) {
    int o[3] = {0, 1, 2};
    std::sort(o, o + 3, [&](int a, int b) {
      return v[a] < v[b];
    });
    const int lo = o[0], mid = o[1], hi = o[2];
    const double size = std::max((p[mid] - p[lo]).norm(), (p[hi] - p[lo]).norm());
    if (size < 1e-14) break;
    const Eigen::Vector2d centre = 0.5 * (p[lo] + p[mid]);
    const Eigen::Vector2d xr = centre + (centre - p[hi]);
    const double vr = -f(at(xr));
    if (vr < v[lo]) {
      const Eigen::Vector2d xe = centre + 2.0 * (centre - p[hi]);
      const double ve = -f(at(xe));
      p[hi] = (ve < vr) ? xe : xr;
      v[hi] = std::min(ve, vr);
    } else if (vr < v[mid]) {
      p[hi] = xr;
      v[hi] = vr;
    } else {
      const Eigen::Vector2d xc = centre + 0.5 * (p[hi] - centre);
      const double vc = -f(at(xc));
      if (vc < v[hi]) {
        p[hi] = xc;
        v[hi] = vc;
      } else {
        for (int k : {mid, hi}) {
          p[k] = p[lo] + 0.5 * (p[k] - p[lo]);
          v[k] = -f(at(p[k]));
        }
      }
    }
  }
  int lo = 0;
  for (int k = 1; k < 3; ++k)
    if (v[k] < v[lo]) lo = k;
  best = -v[lo];
  return at(p[lo]);
}

struct Truth {
  double overlap;
  Vec3 point, normal;
};

// the deepest point of the particle beyond the wall: the best of 20000 surface samples and
// the Nelder-Mead refinement of the best sample of each of up to 6 separate regions
template <class Wall> Truth deepest_point(const Body &b, const Wall &wall)
{
  static const std::vector<Vec3> dirs = fibonacci_directions(20000);
  const Shape &s = *b.shape;
  const auto depth = [&](const Vec3 &w) {
    const Vec3 X = b.center + b.rot * surface_along(s, w);
    const SurfacePoint q = wall(X);
    return q.normal.dot(q.point - X);
  };
  std::vector<std::pair<double, int>> sampled(dirs.size());
  for (size_t i = 0; i < dirs.size(); ++i) sampled[i] = {depth(dirs[i]), static_cast<int>(i)};
  std::partial_sort(sampled.begin(), sampled.begin() + 200, sampled.end(),
                    [](const auto &a, const auto &b) {
                      return a.first > b.first;
                    });
  std::vector<Vec3> starts;
  for (int i = 0; i < 200 && starts.size() < 6; ++i) {
    const Vec3 &w = dirs[sampled[i].second];
    bool near = false;
    for (const Vec3 &o : starts) near = near || (w - o).norm() < 0.3;
    if (!near) starts.push_back(w);
  }
  Truth t;
  t.overlap = -HUGE_VAL;
  for (const Vec3 &w0 : starts) {
    double value;
    const Vec3 w = nelder_mead(depth, w0, 0.03, value);
    if (value > t.overlap) {
      t.overlap = value;
      t.point = b.center + b.rot * surface_along(s, w);
    }
  }
  t.normal = wall(t.point).normal;
  return t;
}

// ---- random configurations: a wall placed so that the particle penetrates by about
// `target` (exactly for planes)

struct Errors {
  double overlap = 0.0, normal = 0.0;    // max |delta - truth| / bound radius, max |m - truth|
  int cases = 0, unconverged = 0, iterations = 0;
  void add(const WallContact &c, const Truth &t, double size)
  {
    overlap = std::max(overlap, std::fabs(c.overlap - t.overlap) / size);
    normal = std::max(normal, (c.normal - t.normal).norm());
    ++cases;
    unconverged += (c.status != WallStatus::CONVERGED);
    iterations += c.iterations;
  }
};

double log_uniform(Random &rng, double lo, double hi)
{
  return lo * std::pow(hi / lo, rng.uniform());
}

// a unit vector normal to axis
Vec3 radial(Random &rng, const Vec3 &axis)
{
  const Vec3 u = rng.unit();
  return (u - axis.dot(u) * axis).normalized();
}

// moves the particle along the contact normal until the kernel's overlap is target (to
// first order per step; only the configuration, the truth is independent)
template <class Wall> void place(Body &b, const Wall &wall, double target)
{
  for (int k = 0; k < 4; ++k) {
    const WallContact c = surface_contact(b, wall, {false, Vec3::Zero()});
    b.center += (c.overlap - target) * c.normal;
  }
}

// the kernel's contact (cold start) and the truth for one configuration, EXPECTs on the way;
// with target > 0 the particle is placed first
template <class Wall>
void check_case(Body b, const Wall &wall, Errors &err, const char *what, double target,
                double tol = 1e-6)
{
  if (target > 0.0) place(b, wall, target);
  const WallContact c = surface_contact(b, wall, {false, Vec3::Zero()});
  const Truth t = deepest_point(b, wall);
  const double size = b.shape->bound_radius;
  err.add(c, t, size);
  EXPECT_EQ(c.status, WallStatus::CONVERGED) << what;
  EXPECT_LT(std::fabs(c.overlap - t.overlap), tol * size)
      << what << " n " << b.shape->n1 << " " << b.shape->n2 << " half " << b.shape->half.transpose()
      << " overlap " << c.overlap << " truth " << t.overlap;
  EXPECT_LT((c.normal - t.normal).norm(), tol)
      << what << " n " << b.shape->n1 << " " << b.shape->n2 << " half " << b.shape->half.transpose()
      << " overlap " << t.overlap;
  // the contact point is on the particle's surface, beyond the wall point by the overlap
  EXPECT_LT(std::fabs(radial_local(*b.shape, c.body_point, nullptr, nullptr)), 1e-12);
  EXPECT_LT((c.point + c.overlap * c.normal - c.wall_point).norm(), 1e-12 * size);
}

void print_errors(const char *wall, const char *shape, const Errors &e)
{
  std::printf("[ INFO ] %-16s %-15s %4d cases: overlap %.1e, normal %.1e, %.1f iterations, "
              "%d not converged\n",
              wall, shape, e.cases, e.overlap, e.normal,
              e.cases ? double(e.iterations) / e.cases : 0.0, e.unconverged);
}

}    // namespace

/* ---------------------------------------------------------------------- */

// on the surface, normal parallel to d, d.x = support_function(), for exponents up to 100,
// directions on and near the axes and coordinate planes, tiny and huge components
TEST(SuperellipsoidWall, support_point_properties)
{
  Random rng(41);
  const double exponents[] = {2.0, 2.5, 3.0, 4.0, 4.3, 8.0, 10.0, 30.0, 100.0};
  const double tiny[] = {0.0, 1e-300, 1e-200, 1e-20, 1e-8, 1e-3};
  double worst_f = 0.0, worst_h = 0.0, worst_angle = 0.0;
  for (double n1 : exponents)
    for (double n2 : exponents)
      for (int shape = 0; shape < 4; ++shape) {
        const Vec3 h = rng.half_axes(3.0);
        const Shape s = make_shape(h[0], h[1], h[2], n1, n2);
        for (int t = 0; t < 60; ++t) {
          Vec3 d = rng.unit();
          if (t % 3 == 0) d[rng.integer(0, 2)] = tiny[rng.integer(0, 5)];
          if (t % 4 == 0) d[rng.integer(0, 2)] = tiny[rng.integer(0, 5)];
          if (d.cwiseAbs().maxCoeff() == 0.0) d[2] = 1.0;
          double hs;
          const Vec3 x = support_point(s, d, &hs);
          ASSERT_TRUE(x.allFinite()) << n1 << " " << n2 << " d " << d.transpose();
          // homogeneous of degree 0 in d (h of degree 1), bitwise for powers of 2, also for
          // tiny and huge d (no denormal component: the input would differ)
          for (double scale : {std::ldexp(1.0, -700), std::ldexp(1.0, 800)}) {
            bool denormal = false;
            for (int k = 0; k < 3; ++k)
              denormal = denormal || (d[k] != 0.0 && std::fabs(d[k]) < 1e-90);
            if (scale < 1.0 && denormal) continue;
            double hscaled;
            EXPECT_EQ(support_point(s, scale * d, &hscaled), x) << n1 << " " << n2;
            EXPECT_EQ(hscaled / scale, hs) << n1 << " " << n2;
          }
          // on the surface: gauge - 1, the relative distance along the ray
          Vec3 g;
          const double G = reference_gauge(s, x, &g) - 1.0;
          EXPECT_LT(std::fabs(G), 1e-13) << n1 << " " << n2 << " d " << d.transpose();
          worst_f = std::max(worst_f, std::fabs(G));
          // d.x = h(d), with the closed form of the kernel and the value returned
          const double ref = support_function(s, d);
          EXPECT_LT(std::fabs(d.dot(x) - ref), 1e-13 * ref) << n1 << " " << n2;
          EXPECT_LT(std::fabs(hs - ref), 1e-13 * ref) << n1 << " " << n2;
          worst_h = std::max(worst_h, std::fabs(d.dot(x) - ref) / ref);
          // outward normal parallel to d
          const double angle = (g.normalized() - d.normalized()).norm();
          EXPECT_LT(angle, 1e-11) << n1 << " " << n2 << " d " << d.transpose();
          worst_angle = std::max(worst_angle, angle);
        }
      }
  EXPECT_EQ(support_point(make_shape(1.0, 2.0, 3.0, 4.0, 3.0), Vec3::Zero()), Vec3::Zero());
  std::printf("[ INFO ] support point: |G| %.1e, d.x vs h %.1e, normal angle %.1e\n", worst_f,
              worst_h, worst_angle);
}

// exactly on the axes: the tips; on a coordinate plane: the superellipse's support point
// support_point() takes the signs of d and depends on |d| alone: the seeds of the cold starts
// mirror one support point along the positive axis and one along (1, 1, 1), bit for bit
TEST(SuperellipsoidWall, support_point_mirrors_signs)
{
  Random rng(61);
  for (const ShapeClass &sc : shape_classes()) {
    for (int t = 0; t < 20; ++t) {
      const Shape s = sc.make(rng);
      const Vec3 d = (t == 0) ? Vec3::Ones() : Vec3(rng.uniform(0.0, 2.0), rng.uniform(0.0, 2.0),
                                                    rng.uniform(0.0, 2.0));
      const Vec3 P = support_point(s, d);
      for (int c = 0; c < 8; ++c) {
        const Vec3 sign((c & 1) ? 1.0 : -1.0, (c & 2) ? 1.0 : -1.0, (c & 4) ? 1.0 : -1.0);
        const Vec3 Q = support_point(s, d.cwiseProduct(sign));
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(Q[k], std::copysign(P[k], sign[k])) << sc.name << " " << c;
          EXPECT_EQ(std::signbit(Q[k]), std::signbit(sign[k])) << sc.name << " " << c;
        }
      }
      for (int k = 0; k < 3; ++k) {    // the axes, with signed zeros off the axis
        const Vec3 tip = support_point(s, Vec3::Unit(k));
        const Vec3 d_neg = -1.0 * Vec3::Unit(k);
        const Vec3 Q = support_point(s, d_neg);
        for (int l = 0; l < 3; ++l) {
          EXPECT_EQ(Q[l], std::copysign(tip[l], d_neg[l])) << sc.name << " axis " << k;
          EXPECT_EQ(std::signbit(Q[l]), std::signbit(d_neg[l])) << sc.name << " axis " << k;
        }
      }
    }
  }
}

TEST(SuperellipsoidWall, support_point_on_axes)
{
  for (double n1 : {2.0, 3.0, 8.0, 100.0})
    for (double n2 : {2.0, 3.5, 8.0, 100.0}) {
      const Shape s = make_shape(1.0, 2.0, 3.0, n1, n2);
      for (int k = 0; k < 3; ++k)
        for (double sign : {-1.0, 1.0}) {
          Vec3 d = Vec3::Zero();
          d[k] = sign * 0.7;
          Vec3 tip = Vec3::Zero();
          tip[k] = sign * s.half[k];
          EXPECT_LT((support_point(s, d) - tip).norm(), 1e-15) << n1 << " " << n2 << " " << k;
        }
      // the xy plane: the superellipse |x/a|^n2 + |y/b|^n2 = 1, x = a (a dx/N)^(1/(n2-1))
      const Vec3 d(0.6, -0.8, 0.0);
      const double q = n2 / (n2 - 1.0);
      const double N = std::pow(std::pow(0.6, q) + std::pow(2.0 * 0.8, q), 1.0 / q);
      const Vec3 x = support_point(s, d);
      EXPECT_NEAR(x[0], std::pow(0.6 / N, 1.0 / (n2 - 1.0)), 1e-14);
      EXPECT_NEAR(x[1], -2.0 * std::pow(1.6 / N, 1.0 / (n2 - 1.0)), 1e-14);
      EXPECT_EQ(x[2], 0.0);
    }
}

// the maximum of d.x over the surface by dense sampling and Nelder-Mead from the best sample
TEST(SuperellipsoidWall, support_point_brute_force)
{
  Random rng(42);
  static const std::vector<Vec3> dirs = fibonacci_directions(20000);
  double worst = 0.0;
  for (int shape = 0; shape < 40; ++shape) {
    const Shape s = rng.shape(3.0, 10.0);
    for (int t = 0; t < 5; ++t) {
      const Vec3 d = rng.unit();
      const double h = d.dot(support_point(s, d));
      const auto along = [&](const Vec3 &w) {
        return d.dot(surface_along(s, w));
      };
      double best = -HUGE_VAL;
      Vec3 start;
      for (const Vec3 &w : dirs)
        if (along(w) > best) {
          best = along(w);
          start = w;
        }
      nelder_mead(along, start, 0.03, best);
      EXPECT_LE(best, h * (1.0 + 1e-13)) << s.n1 << " " << s.n2;
      EXPECT_GE(best, h * (1.0 - 1e-12)) << s.n1 << " " << s.n2;
      worst = std::max(worst, std::fabs(h - best) / h);
    }
  }
  std::printf("[ INFO ] support point: max d.x over the surface (brute force) within %.1e\n",
              worst);
}

// the space-frame support point of a placed body
TEST(SuperellipsoidWall, support_point_space_frame)
{
  Random rng(43);
  for (int t = 0; t < 100; ++t) {
    const Shape s = rng.shape(3.0, 8.0);
    const Body b = {&s, Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)),
                    rng.rotation()};
    const Vec3 d = rng.unit();
    double h;
    const Vec3 X = support_point(b, d, &h);
    EXPECT_LT(std::fabs(d.dot(X - b.center) - h), 1e-13 * h);
    EXPECT_LT(std::fabs(shape_global(b, X, nullptr, nullptr)), 1e-12);
  }
}

/* ---------------------------------------------------------------------- */

// plane walls at random orientations against the brute-force deepest point; the contact
// point is the support point, its wall point on the plane
TEST(SuperellipsoidWall, plane_contact_brute_force)
{
  Random rng(44);
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 40; ++t) {
      const Shape s = sc.make(rng);
      const Body b = {&s, Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)),
                      rng.rotation()};
      const Vec3 m = rng.unit();
      const double delta = log_uniform(rng, 1e-5, 0.2) * s.bound_radius;
      const Vec3 P = b.center - (support_function(s, -(b.rot.transpose() * m)) - delta) * m;
      const PlaneWall wall = {P, m};
      const WallContact c = plane_contact(b, P, m);
      const Truth truth = deepest_point(b, wall);
      err.add(c, truth, s.bound_radius);
      EXPECT_LT(std::fabs(c.overlap - delta), 1e-14 * s.bound_radius);
      EXPECT_LT(std::fabs(c.overlap - truth.overlap), 1e-10 * s.bound_radius);
      EXPECT_LT(std::fabs(m.dot(c.wall_point - P)), 1e-14 * (1.0 + P.norm()));
      EXPECT_LT((c.branch - (c.point - b.center)).norm(), 1e-14 * s.bound_radius);
      EXPECT_LT(std::fabs(shape_global(b, c.point, nullptr, nullptr)), 1e-12);
      // the same as the curved-wall solver with a plane oracle, in one step
      const WallContact r = surface_contact(b, wall, {false, Vec3::Zero()});
      EXPECT_EQ(r.status, WallStatus::CONVERGED);
      EXPECT_LE(r.iterations, 2);
      EXPECT_LT(std::fabs(r.overlap - c.overlap), 1e-13 * s.bound_radius);
    }
    print_errors("plane", sc.name, err);
  }
}

// fix wall/gran: dx = centre - wall point along the normal, r = |dx|, delta = radius - r,
// torque lever arm radius (the branch vector -radius nx); Reff = radius
TEST(SuperellipsoidWall, plane_sphere_limit)
{
  Random rng(45);
  for (int t = 0; t < 200; ++t) {
    const double radius = rng.uniform(0.1, 3.0);
    const Shape s = make_shape(radius, radius, radius, 2.0, 2.0);
    const Body b = {&s, Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)),
                    rng.rotation()};
    const Vec3 m = rng.unit();
    const Vec3 P =
        b.center - rng.uniform(0.5, 1.0) * radius * m + rng.uniform(-1, 1) * radial(rng, m);
    const WallContact c = plane_contact(b, P, m);
    const Vec3 dx = m.dot(b.center - P) * m;
    const double r = dx.norm(), delta = radius - r;
    const Vec3 nx = dx / r;
    EXPECT_NEAR(c.overlap, delta, 1e-14 * radius);
    EXPECT_LT((c.normal - nx).norm(), 1e-14);
    EXPECT_LT((c.branch + radius * nx).norm(), 1e-14 * radius);
    EXPECT_LT((c.wall_point - (b.center - dx)).norm(), 1e-14 * (radius + b.center.norm()));
    const double k = surface_inverse_radius(b, c.point, CurvatureMode::MEAN);
    EXPECT_NEAR(1.0 / wall_curvature_sum(k, 0.0), radius, 1e-14 * radius);
  }
}

/* ---------------------------------------------------------------------- */

// curved walls against the brute-force deepest point, from a cold start
TEST(SuperellipsoidWall, inside_cylinder_brute_force)
{
  Random rng(46);
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 40; ++t) {
      const Shape s = sc.make(rng);
      const double R = log_uniform(rng, 1.2, 20.0) * s.bound_radius;
      const Vec3 axis = rng.unit(), base(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
      const Mat3 rot = rng.rotation();
      const Vec3 e = radial(rng, axis);
      const double delta = log_uniform(rng, 1e-5, 0.2) * s.bound_radius;
      const double d = R - support_function(s, rot.transpose() * e) + delta;
      const Body b = {&s, base + rng.uniform(-3, 3) * axis + d * e, rot};
      check_case(b, CylinderWall{base, axis, R, true}, err, "inside cylinder", delta);
    }
    print_errors("inside cylinder", sc.name, err);
  }
}

TEST(SuperellipsoidWall, inside_sphere_brute_force)
{
  Random rng(47);
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 40; ++t) {
      const Shape s = sc.make(rng);
      const double R = log_uniform(rng, 1.2, 20.0) * s.bound_radius;
      const Vec3 centre(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const Mat3 rot = rng.rotation();
      const Vec3 e = rng.unit();
      const double delta = log_uniform(rng, 1e-5, 0.2) * s.bound_radius;
      const double d = R - support_function(s, rot.transpose() * e) + delta;
      const Body b = {&s, centre + d * e, rot};
      check_case(b, SphereWall{centre, R, true}, err, "inside sphere", delta);
    }
    print_errors("inside sphere", sc.name, err);
  }
}

TEST(SuperellipsoidWall, inside_cone_brute_force)
{
  Random rng(48);
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 40; ++t) {
      const Shape s = sc.make(rng);
      const double alpha = rng.uniform(10.0, 45.0) * M_PI / 180.0;
      const double rloc = log_uniform(rng, 1.5, 20.0) * s.bound_radius;
      const Vec3 axis = rng.unit(), apex(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
      const Mat3 rot = rng.rotation();
      const Vec3 u = radial(rng, axis);
      const Vec3 out = std::cos(alpha) * u - std::sin(alpha) * axis;
      const Vec3 S = apex + rloc / std::tan(alpha) * axis + rloc * u;
      const double delta = log_uniform(rng, 1e-5, 0.2) * s.bound_radius;
      const Body b = {&s, S - (support_function(s, rot.transpose() * out) - delta) * out, rot};
      check_case(b, ConeWall{apex, axis, alpha}, err, "inside cone", delta);
    }
    print_errors("inside cone", sc.name, err);
  }
}

TEST(SuperellipsoidWall, outside_sphere_brute_force)
{
  Random rng(49);
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 40; ++t) {
      const Shape s = sc.make(rng);
      const double R = log_uniform(rng, 0.3, 10.0) * s.bound_radius;
      const Vec3 centre(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      const Mat3 rot = rng.rotation();
      const Vec3 e = rng.unit();
      const double delta = std::min(log_uniform(rng, 1e-5, 0.2) * s.bound_radius, 0.5 * R);
      const double d = R + support_function(s, -(rot.transpose() * e)) - delta;
      const Body b = {&s, centre + d * e, rot};
      check_case(b, SphereWall{centre, R, false}, err, "outside sphere", delta);
    }
    print_errors("outside sphere", sc.name, err);
  }
}

TEST(SuperellipsoidWall, outside_cylinder_brute_force)
{
  Random rng(50);
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 40; ++t) {
      const Shape s = sc.make(rng);
      const double R = log_uniform(rng, 0.3, 10.0) * s.bound_radius;
      const Vec3 axis = rng.unit(), base(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
      const Mat3 rot = rng.rotation();
      const Vec3 e = radial(rng, axis);
      const double delta = std::min(log_uniform(rng, 1e-5, 0.2) * s.bound_radius, 0.5 * R);
      const double d = R + support_function(s, -(rot.transpose() * e)) - delta;
      const Body b = {&s, base + rng.uniform(-3, 3) * axis + d * e, rot};
      check_case(b, CylinderWall{base, axis, R, false}, err, "outside cylinder", delta);
    }
    print_errors("outside cylinder", sc.name, err);
  }
}

// fix wall/gran/region for a sphere: r = |centre - S(centre)| (S the nearest surface point),
// delta = radius - r, nx = (centre - S) / r, contact point on the wall S, lever arm radius,
// Reff = radius R_w / (radius + R_w) with the region's radius R_w (0: radius)
TEST(SuperellipsoidWall, region_sphere_limit)
{
  Random rng(51);
  double worst = 0.0;
  for (int t = 0; t < 300; ++t) {
    const double radius = rng.uniform(0.2, 2.0);
    const Shape s = make_shape(radius, radius, radius, 2.0, 2.0);
    const Vec3 axis = rng.unit(), base(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
    const Vec3 e = radial(rng, axis);
    const double R = rng.uniform(1.5, 10.0) * radius, r = rng.uniform(0.5, 1.0) * radius;
    Vec3 X;
    std::function<SurfacePoint(const Vec3 &)> wall;
    switch (t % 5) {
      case 0:
        wall = CylinderWall{base, axis, R, true};
        X = base + rng.uniform(-2, 2) * axis + (R - r) * e;
        break;
      case 1:
        wall = CylinderWall{base, axis, R, false};
        X = base + rng.uniform(-2, 2) * axis + (R + r) * e;
        break;
      case 2:
        wall = SphereWall{base, R, true};
        X = base + (R - r) * e;
        break;
      case 3:
        wall = SphereWall{base, R, false};
        X = base + (R + r) * e;
        break;
      default: {
        const double alpha = rng.uniform(0.2, 0.7);
        wall = ConeWall{base, axis, alpha};
        const Vec3 S = base + R / std::tan(alpha) * axis + R * e;
        X = S + r * (std::sin(alpha) * axis - std::cos(alpha) * e);
      }
    }
    const Body b = {&s, X, rng.rotation()};
    const SurfacePoint q = wall(X);
    const double rc = (X - q.point).norm(), delta = radius - rc;
    const Vec3 nx = (X - q.point) / rc;
    for (const bool warm : {false, true}) {
      const WallGuess guess = {warm, -radius * (b.rot.transpose() * nx) + 1e-3 * rng.unit()};
      const WallContact c = surface_contact(b, wall, guess);
      EXPECT_EQ(c.status, WallStatus::CONVERGED);
      EXPECT_NEAR(c.overlap, delta, 1e-14 * (radius + R)) << "wall " << t % 5 << " " << warm;
      // cold: the first start is exact; warm: to the tolerance of the ascent
      const double tol = warm ? 2.0 * WallSettings().angle_tol : 1e-13;
      EXPECT_LT((c.normal - nx).norm(), tol) << "wall " << t % 5 << " warm " << warm;
      EXPECT_LT((c.branch + radius * nx).norm(), tol * radius) << "wall " << t % 5 << " " << warm;
      EXPECT_LT((c.wall_point - q.point).norm(), tol * (radius + R));
      // the cone's radius varies along the wall: as exact as the wall point
      EXPECT_NEAR(c.wall_radius, q.radius, 10.0 * tol * std::fabs(q.radius));
      if (!warm)
        worst = std::max({worst, std::fabs(c.overlap - delta) / radius, (c.normal - nx).norm()});
      // Reff
      const double k = surface_inverse_radius(b, c.point, CurvatureMode::MEAN);
      const double reff = radius * q.radius / (radius + q.radius);
      EXPECT_NEAR(1.0 / wall_curvature_sum(k, c.wall_radius), reff, 10.0 * tol * std::fabs(reff));
    }
  }
  std::printf("[ INFO ] region sphere limit: max deviation from LAMMPS' sphere formulas %.1e\n",
              worst);
}

// curvature at the contact point, as the pair kernel: sphere 1/r both ways; ellipsoid tips
// (a,0,0) principal curvatures a/b^2, a/c^2: mean (a/b^2 + a/c^2)/2, gaussian a/(b c);
// combined with the wall's radius as LAMMPS does
TEST(SuperellipsoidWall, curvature_at_contact)
{
  Random rng(52);
  for (int t = 0; t < 50; ++t) {
    const double a = rng.uniform(0.5, 2.0), b = rng.uniform(0.5, 2.0), c = rng.uniform(0.5, 2.0);
    const Shape s = make_shape(a, b, c, 2.0, 2.0);
    const Mat3 rot = rng.rotation();
    const Body body = {&s, Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)), rot};
    // the plane touching the tip +a: normal -rot e_x
    const Vec3 m = -rot.col(0);
    const WallContact w = plane_contact(body, body.center + (a - 0.01) * rot.col(0), m);
    EXPECT_LT((w.body_point - Vec3(a, 0.0, 0.0)).norm(), 1e-14 * a);
    const double kmean = surface_inverse_radius(body, w.point, CurvatureMode::MEAN);
    const double kgauss = surface_inverse_radius(body, w.point, CurvatureMode::GAUSSIAN);
    EXPECT_NEAR(kmean, 0.5 * (a / (b * b) + a / (c * c)), 1e-13 * kmean);
    EXPECT_NEAR(kgauss, a / (b * c), 1e-13 * kgauss);
    EXPECT_EQ(wall_curvature_sum(kmean, 0.0), kmean);
    for (double Rw : {-5.0, 5.0})
      EXPECT_NEAR(wall_curvature_sum(kmean, Rw), kmean + 1.0 / Rw, 1e-15);
    // sphere
    const Shape sp = make_shape(a, a, a, 2.0, 2.0);
    const Body bs = {&sp, body.center, rot};
    const WallContact ws = plane_contact(bs, bs.center - 0.9 * a * m, m);
    for (CurvatureMode mode : {CurvatureMode::MEAN, CurvatureMode::GAUSSIAN})
      EXPECT_NEAR(surface_inverse_radius(bs, ws.point, mode), 1.0 / a, 1e-14 / a);
  }
  // the contact radius follows the pair kernel's caps: flat on flat (no curvature) the cap,
  // a conformal concave wall (sum not positive) too
  EXPECT_EQ(capped_contact_radius(wall_curvature_sum(0.0, 0.0), 1e-3, 0.5), 0.5);
  EXPECT_EQ(capped_contact_radius(wall_curvature_sum(0.5, -1.5), 1e-3, 0.5), 0.5);
  EXPECT_NEAR(capped_contact_radius(wall_curvature_sum(1.0, 0.0), 1e-2, 1.0), 0.1, 1e-15);
}

/* ---------------------------------------------------------------------- */

// persistent contacts as a wall fix runs them: each step warm started from the last
// body_point while the particle slides by 1e-3 of its size and turns by 2e-3 rad per step,
// its overlap between 1e-4 and 3e-2 of its size; every 25th step against the brute force.
// Walls with a unique deepest point: convex obstacles (the depth is concave) and concave
// walls of radius 5 to 20 times the particle's
TEST(SuperellipsoidWall, warm_start_trajectories)
{
  Random rng(53);
  using clock = std::chrono::steady_clock;
  for (int wall_kind = 0; wall_kind < 4; ++wall_kind) {
    Errors err;
    int steps = 0, iterations = 0;
    double seconds = 0.0;
    for (const ShapeClass &sc : shape_classes()) {
      for (int run = 0; run < 3; ++run) {
        const Shape s = sc.make(rng);
        const double rb = s.bound_radius;
        const Vec3 axis = rng.unit(), base(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
        const Vec3 e = radial(rng, axis);
        const double R =
            (wall_kind < 2 ? log_uniform(rng, 5.0, 20.0) : log_uniform(rng, 0.3, 5.0)) * rb;
        std::function<SurfacePoint(const Vec3 &)> wall;
        Vec3 centre;
        switch (wall_kind) {
          case 0:
            wall = CylinderWall{base, axis, R, true};
            centre = base + (R - rb) * e;
            break;
          case 1:
            wall = SphereWall{base, R, true};
            centre = base + (R - rb) * e;
            break;
          case 2:
            wall = CylinderWall{base, axis, R, false};
            centre = base + (R + rb) * e;
            break;
          default:
            wall = SphereWall{base, R, false};
            centre = base + (R + rb) * e;
        }
        Body b = {&s, centre, rng.rotation()};
        place(b, wall, 1e-2 * rb);
        const Vec3 spin = rng.unit(), drift = radial(rng, e);
        WallContact c = surface_contact(b, wall, {false, Vec3::Zero()});
        for (int step = 1; step <= 200; ++step) {
          const Mat3 turn = Eigen::AngleAxisd(2e-3, spin).toRotationMatrix();
          b.rot = turn * b.rot;
          // slide along the wall, in and out by up to 1.5e-2 rb about the placed depth
          b.center += 1e-3 * rb * drift -
              1.5e-2 * rb * (std::sin(0.05 * step) - std::sin(0.05 * (step - 1))) * c.normal;
          const auto t0 = clock::now();
          c = surface_contact(b, wall, {true, c.body_point});
          seconds += std::chrono::duration<double>(clock::now() - t0).count();
          ++steps;
          iterations += c.iterations;
          ASSERT_TRUE(c.point.allFinite() && c.normal.allFinite());
          EXPECT_EQ(c.status, WallStatus::CONVERGED);
          if (step % 25 == 0) {
            const Truth t = deepest_point(b, wall);
            err.add(c, t, rb);
            EXPECT_LT(std::fabs(c.overlap - t.overlap), 1e-6 * rb) << sc.name << " " << wall_kind;
            EXPECT_LT((c.normal - t.normal).norm(), 1e-6) << sc.name << " " << wall_kind;
          }
        }
      }
    }
    const char *names[] = {"inside cylinder", "inside sphere", "outside cylinder",
                           "outside sphere"};
    print_errors(names[wall_kind], "all, warm", err);
    std::printf("[ INFO ] %-16s warm: %.2f iterations, %.0f ns per contact (analytic oracle)\n",
                names[wall_kind], double(iterations) / steps, 1e9 * seconds / steps);
  }
}

// the face of a finite cylinder (|z| <= half_length): the oracle finds no point beyond its
// rims. A contact whose deepest point lies beyond the rim stops at the rim (OFF_FACE), no
// deeper than the point on the face; a particle whose whole surface is off the face has no
// surface (NO_SURFACE, not touching); neither gives NaN
TEST(SuperellipsoidWall, face_range)
{
  Random rng(54);
  const double half_length = 1.0, R = 3.0;
  const CylinderWall infinite = {Vec3::Zero(), Vec3(0, 0, 1), R, true};
  const auto face = [&](const Vec3 &X) {
    SurfacePoint q = infinite(X);
    q.found = std::fabs(q.point[2]) <= half_length;
    return q;
  };
  int off = 0;
  for (int t = 0; t < 100; ++t) {
    const Shape s = make_shape(0.5, 0.3, 0.4, 4.0, 4.0);
    const Vec3 e = radial(rng, Vec3(0, 0, 1));
    // centre just inside the lateral surface, near the rim
    const double z = half_length + rng.uniform(-0.5, 0.5);
    Body b = {&s, Vec3(0, 0, z) + (R - 0.45) * e, rng.rotation()};
    const WallContact c = surface_contact(b, face, {false, Vec3::Zero()});
    const WallContact full = surface_contact(b, infinite, {false, Vec3::Zero()});
    ASSERT_TRUE(c.point.allFinite() && c.normal.allFinite() && std::isfinite(c.overlap));
    if (c.status == WallStatus::NO_SURFACE) {
      EXPECT_FALSE(c.touching);
      continue;
    }
    EXPECT_LE(c.overlap, full.overlap + 1e-14);
    if (std::fabs(full.wall_point[2]) <= half_length) {
      EXPECT_EQ(c.status, WallStatus::CONVERGED);
      EXPECT_NEAR(c.overlap, full.overlap, 1e-12);
    } else {
      EXPECT_NE(c.status, WallStatus::CONVERGED);
      EXPECT_LE(std::fabs(c.wall_point[2]), half_length);
      ++off;
    }
  }
  EXPECT_GT(off, 10);
  // far beyond the rim: no surface point for any start
  const Shape s = make_shape(0.5, 0.3, 0.4, 4.0, 4.0);
  const Body far = {&s, Vec3(0, 0, 5.0) + (R - 0.45) * Vec3(1, 0, 0), Mat3::Identity()};
  const WallContact none = surface_contact(far, face, {false, Vec3::Zero()});
  EXPECT_EQ(none.status, WallStatus::NO_SURFACE);
  EXPECT_FALSE(none.touching);
  EXPECT_TRUE(none.point.allFinite() && none.normal.allFinite());
}

// exponents up to 100, n1 != n2, aspect up to 4, any wall: finite results, never shallower
// than the best start, and the deepest point to the brute force where the solve converged
TEST(SuperellipsoidWall, extreme_shapes_are_finite)
{
  Random rng(55);
  int converged = 0, cases = 0;
  double worst = 0.0;
  for (int t = 0; t < 120; ++t) {
    const double n1 = rng.exponent(2.0, 100.0), n2 = rng.exponent(2.0, 100.0);
    const Vec3 h = rng.half_axes(4.0);
    const Shape s = make_shape(h[0], h[1], h[2], n1, n2);
    const double rb = s.bound_radius;
    const Vec3 axis = rng.unit(), e = radial(rng, axis);
    const double R = log_uniform(rng, 1.2, 20.0) * rb;
    Body b = {&s, Vec3::Zero(), rng.rotation()};
    std::function<SurfacePoint(const Vec3 &)> wall;
    if (t % 2 == 0) {
      wall = CylinderWall{Vec3::Zero(), axis, R, true};
      b.center = (R - support_function(s, b.rot.transpose() * e) + 0.01 * rb) * e;
    } else {
      wall = SphereWall{Vec3::Zero(), R, false};
      b.center = (R + support_function(s, -(b.rot.transpose() * e)) - 0.01 * rb) * e;
    }
    const WallContact c = surface_contact(b, wall, {false, Vec3::Zero()});
    ASSERT_TRUE(c.point.allFinite() && c.normal.allFinite() && std::isfinite(c.overlap))
        << n1 << " " << n2;
    ++cases;
    if (c.status != WallStatus::CONVERGED) continue;
    ++converged;
    const Truth truth = deepest_point(b, wall);
    worst = std::max(worst, std::fabs(c.overlap - truth.overlap) / rb);
    EXPECT_LT(std::fabs(c.overlap - truth.overlap), 1e-6 * rb) << n1 << " " << n2;
  }
  EXPECT_GE(converged, cases * 9 / 10);
  std::printf("[ INFO ] exponents up to 100: %d of %d converged, overlap within %.1e of the "
              "brute force\n",
              converged, cases, worst);
}

// cost of a plane contact (the support point), with the curvature at the contact point, and
// the ratio to the support function alone
TEST(SuperellipsoidWall, plane_contact_cost)
{
  Random rng(56);
  using clock = std::chrono::steady_clock;
  const int N = 2000, repeats = 50;
  for (const ShapeClass &sc : shape_classes()) {
    std::vector<Shape> shapes;
    std::vector<Body> bodies;
    std::vector<Vec3> normals;
    shapes.reserve(N);
    for (int i = 0; i < N; ++i) shapes.push_back(sc.make(rng));
    for (int i = 0; i < N; ++i) {
      bodies.push_back({&shapes[i], Vec3(0, 0, 0.9 * shapes[i].bound_radius), rng.rotation()});
      normals.push_back(Vec3(0, 0, 1));
    }
    double sink = 0.0;
    const auto t0 = clock::now();
    for (int r = 0; r < repeats; ++r)
      for (int i = 0; i < N; ++i)
        sink += plane_contact(bodies[i], Vec3::Zero(), normals[i]).overlap;
    const auto t1 = clock::now();
    for (int r = 0; r < repeats; ++r)
      for (int i = 0; i < N; ++i) {
        const WallContact c = plane_contact(bodies[i], Vec3::Zero(), normals[i]);
        sink += surface_inverse_radius(bodies[i], c.point, CurvatureMode::MEAN);
      }
    const auto t2 = clock::now();
    for (int r = 0; r < repeats; ++r)
      for (int i = 0; i < N; ++i)
        sink += support_function(shapes[i], bodies[i].rot.transpose() * normals[i]);
    const auto t3 = clock::now();
    const double per = 1e9 / (double(N) * repeats);
    std::printf("[ INFO ] plane contact %-15s %6.1f ns, with curvature %6.1f ns, support "
                "function alone %6.1f ns%s\n",
                sc.name, per * std::chrono::duration<double>(t1 - t0).count(),
                per * std::chrono::duration<double>(t2 - t1).count(),
                per * std::chrono::duration<double>(t3 - t2).count(), sink == 0.123 ? " " : "");
  }
}

// the one-dimensional solution for particle b touching face at its radial direction e (local
// wall radius R, reported radius wall_radius), where it applies: cold against the brute force
// with the wall `truth_wall` and against the two-dimensional ascent with the same face (the
// same local maximum, or the deeper: overlap to 1e-9, normal to 1e-8 of the bounding radius),
// then 100 warm steps sliding along the wall and turning, each path from its own last point
struct OneDimension {
  int differ = 0, cases = 0, warm_steps = 0, iterations_1d = 0, iterations_2d = 0;
  void print(const char *wall) const
  {
    std::printf("[ INFO ] one dimension, %s: %d cold cases, %d ended at another local maximum "
                "than the ascent (the deeper); warm %.2f iterations (ascent %.2f)\n",
                wall, cases, differ, double(iterations_1d) / warm_steps,
                double(iterations_2d) / warm_steps);
  }
};

template <class Face, class Wall>
void check_one_dimension(Random &rng, const ShapeClass &sc, int t, const Face &face,
                         const Wall &truth_wall, Body b, const Vec3 &e, double R,
                         double wall_radius, Errors &err, OneDimension &count)
{
  const Shape &s = *b.shape;
  const double rb = s.bound_radius;
  ASSERT_TRUE(detail::ray_applies(b, face)) << sc.name << " " << t;
  const WallContact c1 = surface_contact(b, face, {false, Vec3::Zero()});
  const WallContact c2 = surface_contact<Face>(b, face, {false, Vec3::Zero()});
  const Truth truth = deepest_point(b, truth_wall);
  err.add(c1, truth, rb);
  ++count.cases;
  EXPECT_EQ(c1.status, WallStatus::CONVERGED) << sc.name;
  EXPECT_LT(std::fabs(c1.overlap - truth.overlap), 1e-6 * rb) << sc.name << " " << t;
  EXPECT_LT((c1.normal - truth.normal).norm(), 1e-6) << sc.name << " " << t;
  EXPECT_LT(std::fabs(radial_local(s, c1.body_point, nullptr, nullptr)), 1e-12);
  EXPECT_LT((c1.point + c1.overlap * c1.normal - c1.wall_point).norm(), 1e-12 * rb);
  EXPECT_DOUBLE_EQ(c1.wall_radius, wall_radius);
  // the two ascents' starts can end at different local maxima; the deeper is the truth
  if (std::fabs(c1.overlap - c2.overlap) > 1e-9 * rb) {
    ++count.differ;
    EXPECT_GE(c1.overlap, c2.overlap - 1e-9 * rb) << sc.name << " " << t;
  } else {
    EXPECT_LT((c1.normal - c2.normal).norm(), 1e-8) << sc.name << " " << t;
  }
  const Vec3 spin = rng.unit(), drift = radial(rng, e);
  WallContact w1 = c1, w2 = c1;
  for (int step = 1; step <= 100; ++step) {
    b.rot = Eigen::AngleAxisd(2e-3, spin).toRotationMatrix() * b.rot;
    b.center += 1e-3 * rb * drift -
        1e-2 * rb * (std::sin(0.05 * step) - std::sin(0.05 * (step - 1))) * w1.normal;
    ASSERT_TRUE(detail::ray_applies(b, face));
    w1 = surface_contact(b, face, {true, w1.body_point});
    w2 = surface_contact<Face>(b, face, {true, w2.body_point});
    ++count.warm_steps;
    count.iterations_1d += w1.iterations;
    count.iterations_2d += w2.iterations;
    ASSERT_TRUE(w1.point.allFinite() && w1.normal.allFinite());
    EXPECT_EQ(w1.status, WallStatus::CONVERGED) << sc.name << " " << t << " " << step;
    if (w2.status == WallStatus::CONVERGED && (w1.point - w2.point).norm() < 0.1 * rb) {
      EXPECT_LT(std::fabs(w1.overlap - w2.overlap), 1e-9 * rb) << sc.name << " " << step;
      EXPECT_LT((w1.normal - w2.normal).norm(), 1e-8) << sc.name << " " << step;
    }
  }
  // a wall of radius 5 rb and more: one deepest point (it may have moved to another local
  // maximum in a narrower one, which the second contact follows)
  EXPECT_GE(w1.overlap, w2.overlap - 1e-9 * rb) << sc.name << " " << t;
  if (R >= 5.0 * rb) {
    const Truth late = deepest_point(b, truth_wall);
    EXPECT_LT(std::fabs(w1.overlap - late.overlap), 1e-6 * rb) << sc.name << " " << t;
  }
}

// inside a cylinder (CylinderFace, the particle between its ends) the deepest point is found
// in one dimension: cold and warm against the brute force and against the two-dimensional
// ascent with the same face (the template), which must agree to the tolerances (the same
// local maximum: overlap to 1e-9, normal to 1e-8 of the bounding radius), and the second
// contact of a blocky particle lying flat against the wall (both its lower edges touch)
TEST(SuperellipsoidWall, inside_cylinder_in_one_dimension)
{
  Random rng(57);
  OneDimension count;
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 30; ++t) {
      const Shape s = sc.make(rng);
      const double rb = s.bound_radius;
      const double R = log_uniform(rng, 1.2, 20.0) * rb;
      const Vec3 axis = rng.unit(), base(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
      const Vec3 origin = base + rng.uniform(-2, 2) * axis;
      const CylinderFace face = {base, axis, origin, -50.0 * rb, 50.0 * rb, R, true, false, false};
      const Mat3 rot = rng.rotation();
      const Vec3 e = radial(rng, axis);
      const double delta = log_uniform(rng, 1e-5, 0.2) * rb;
      const double d = R - support_function(s, rot.transpose() * e) + delta;
      Body b = {&s, base + rng.uniform(-3, 3) * axis + d * e, rot};
      check_one_dimension(rng, sc, t, face, face, b, e, R, -2.0 * R, err, count);
    }
    print_errors("inside cylinder", sc.name, err);
  }
  count.print("cylinder");

  // wide cylinders (1e3 to 1e4 bounding radii, a drum of powder): a turn of the particle moves
  // its deepest point by an arc of many of its sizes at the wall; warm steps turning by 2e-3 rad
  // converge in a few Newton steps (they took up to 40, not converged, with the turns bounded
  // to half an average radius at the wall)
  for (const ShapeClass &sc : shape_classes()) {
    for (const double scale : {1e3, 1e4}) {
      const Shape s = sc.make(rng);
      const double rb = s.bound_radius, R = scale * rb;
      const CylinderFace wide = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), -10.0 * rb,
                                 10.0 * rb, R, true, false, false};
      Body b = {&s, Vec3::Zero(), rng.rotation()};
      const Vec3 e(1.0, 0.0, 0.0);
      b.center = (R - support_function(s, b.rot.transpose() * e) + 1e-3 * rb) * e;
      WallContact w = surface_contact(b, wide, {false, Vec3::Zero()});
      const Vec3 spin = rng.unit();
      int iterations = 0;
      for (int step = 1; step <= 50; ++step) {
        b.rot = Eigen::AngleAxisd(2e-3, spin).toRotationMatrix() * b.rot;
        w = surface_contact(b, wide, {true, w.body_point});
        iterations += w.iterations;
        EXPECT_EQ(w.status, WallStatus::CONVERGED) << sc.name << " " << scale << " " << step;
      }
      EXPECT_LT(iterations, 4 * 50) << sc.name << " " << scale;
      const WallContact ascent = surface_contact<CylinderFace>(b, wide, {true, w.body_point});
      EXPECT_NEAR(w.overlap, ascent.overlap, 1e-9 * rb) << sc.name << " " << scale;
      EXPECT_LT((w.normal - ascent.normal).norm(), 1e-8) << sc.name << " " << scale;
    }
  }

  // a blocky (8,8) particle flat against the inside of a cylinder of radius 3: its face
  // spans 2.4 (chord sagitta 0.25 about), pushed in by 0.2 beyond its box's touch
  const Shape cube = make_shape(1.2, 0.5, 1.2, 8.0, 8.0);
  const double R = 3.0;
  const CylinderFace face = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), -10.0, 10.0, R, true,
                             false, false};
  // the body's y axis along the radius: its lower edges at x = +-1.2, 0.5 beyond the centre
  const Body b = {&cube, Vec3(0.0, std::sqrt(R * R - 1.2 * 1.2) - 0.5 + 0.2, 0.0),
                  Mat3::Identity()};
  const WallContact first = surface_contact(b, face, {false, Vec3::Zero()});
  const WallContact ref_first = surface_contact<CylinderFace>(b, face, {false, Vec3::Zero()});
  ASSERT_TRUE(first.touching);
  EXPECT_NEAR(first.overlap, ref_first.overlap, 1e-9);
  const double apart = 0.25 * cube.avg_radius;
  const WallContact second = second_surface_contact(b, face, first.point, apart, WallSettings());
  const WallContact ref_second =
      second_surface_contact<CylinderFace>(b, face, first.point, apart, WallSettings());
  ASSERT_TRUE(second.touching);
  ASSERT_TRUE(ref_second.touching);
  EXPECT_NEAR(second.overlap, ref_second.overlap, 1e-9);
  EXPECT_NEAR(second.overlap, first.overlap, 1e-9);    // mirror images
  EXPECT_NEAR(second.point[0], -first.point[0], 1e-6);
  EXPECT_GT((second.point - first.point).norm(), 2.0);
  EXPECT_EQ(first.status, WallStatus::CONVERGED);
  EXPECT_EQ(second.status, WallStatus::CONVERGED);

  // a (4,3) plate with its flat face across a cylinder along y, both lower edges near the wall,
  // aligned with the axes: the shape operator is singular along the axis at its support points
  // (zero curvature along y at y = 0); both contacts converge, as deep as the ascent's
  const Shape plate = make_shape(0.5, 0.3, 0.2, 4.0, 3.0);
  const CylinderFace along_y = {Vec3::Zero(), Vec3(0, 1, 0), Vec3::Zero(), -4.0, 4.0, 3.0, true,
                                false, false};
  for (const double dz : {-0.01, 0.0, 0.01}) {
    const Body p = {&plate, Vec3(0.0, 0.0, -std::sqrt(9.0 - 0.25) + 0.2 + dz), Mat3::Identity()};
    const double gap = 0.25 * plate.avg_radius;
    const WallContact a = surface_contact(p, along_y, {false, Vec3::Zero()});
    const WallContact a2 = surface_contact<CylinderFace>(p, along_y, {false, Vec3::Zero()});
    const WallContact c = second_surface_contact(p, along_y, a.point, gap, WallSettings());
    const WallContact c2 =
        second_surface_contact<CylinderFace>(p, along_y, a2.point, gap, WallSettings());
    EXPECT_EQ(a.status, WallStatus::CONVERGED) << dz;
    EXPECT_EQ(c.status, WallStatus::CONVERGED) << dz;
    EXPECT_NEAR(a.overlap, a2.overlap, 1e-12) << dz;
    EXPECT_NEAR(c.overlap, c2.overlap, 1e-12) << dz;
    EXPECT_NEAR(c.point[0], -a.point[0], 1e-9) << dz;    // the other edge
  }

  // a rounded cube (6,6) with a face nearly flat on the wall of the drum example (R = 14 half
  // sides), warm from a point of that face (drum example, step 44397): D varies by 1e-10 of
  // itself over 1e-4 rad with D'' changing sign; the line search must reach below 2^-8 of the
  // bounded step (it stopped there, not converged, before)
  const Shape cube6 = make_shape(0.005, 0.005, 0.005, 6.0, 6.0);
  Mat3 rot;
  rot << 0.010322203498914925, 0.50934243033021831, 0.86050202834173151, 0.99993892429125153,
      -0.0018587240105517183, -0.010894624009473941, -0.0039496584893121134,
      0.86056192909654083, -0.50933050800777546;
  const Body flat = {&cube6, Vec3(-0.025523370258441813, 0.023271099583438485, -0.059515626059756722),
                     rot};
  const CylinderFace drum = {Vec3(0.0, 0.023271099583438485, 0.0), Vec3(0, 1, 0), Vec3::Zero(),
                             -1e200, 1e200, 0.07, true, false, false};
  const detail::RayFrame fr = detail::ray_frame(drum);
  detail::RayPoint start;
  detail::ray_point(flat, drum, fr, -1.2053511480509593, start);
  const WallContact warm = surface_contact(flat, drum, {true, start.local});
  const WallContact ascent = surface_contact<CylinderFace>(flat, drum, {false, Vec3::Zero()});
  EXPECT_EQ(warm.status, WallStatus::CONVERGED);
  EXPECT_EQ(ascent.status, WallStatus::CONVERGED);
  EXPECT_NEAR(warm.overlap, ascent.overlap, 1e-15);    // 1.2275e-4
  EXPECT_LT((warm.normal - ascent.normal).norm(), 1e-8);
}

// a block spanning a tube touches it at its four edges: 0.52 x 0.3 x 0.3 (n = 4, 3: the cross
// section |x/a|^3 + |y/b|^3 = 1) in a cylinder of radius 0.5 about z, its centre 0.005 and
// 0.003 off the axis, turned by 0.1 about z, and on the line y = 0 not turned (the cold start
// along the centre's direction is the middle of its end face, a minimum of the depth between
// the corners, where the ascent stayed; the ascent with the face, of the fallback, still stays
// there: only the one-dimensional solution is tested for it). The first contact and the
// further ones, each the deepest apart from those taken (a quarter of the average radius), one
// in each quadrant of the body, against the brute force: the largest distance from the axis of
// the cross section z = 0 (the section shrinks with |z|) in each quadrant, by sampling its
// curve; with all four taken there is none. The one-dimensional solution and the ascent with
// the same face agree
TEST(SuperellipsoidWall, further_contacts_of_a_block_in_a_tube)
{
  const double a = 0.52, b = 0.3, n2 = 3.0, R = 0.5;
  const Shape block = make_shape(a, b, b, 4.0, n2);
  const CylinderFace face = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), -10.0, 10.0, R,
                             true,         false,         false};
  for (const double turn : {0.1, 0.0}) {
    const Body body = {&block, Vec3(0.005, turn > 0.0 ? 0.003 : 0.0, 0.0),
                       Eigen::AngleAxisd(turn, Vec3(0, 0, 1)).toRotationMatrix()};
    // brute force: per quadrant of the body frame, max |c + Q x(phi)| - R over the section
    double depth[4];
    for (int q = 0; q < 4; ++q) {
      const auto at = [&](double phi) {
        const double cx = std::cos(phi), sy = std::sin(phi);
        const double t =
            std::pow(std::pow(std::fabs(cx) / a, n2) + std::pow(std::fabs(sy) / b, n2), -1.0 / n2);
        return (body.center + body.rot * Vec3(t * cx, t * sy, 0.0)).norm() - R;
      };
      const int samples = 20000;
      double best = -1.0, where = 0.0;
      for (int k = 0; k <= samples; ++k) {
        const double phi = 0.5 * M_PI * (q + static_cast<double>(k) / samples);
        if (at(phi) > best) best = at(phi), where = phi;
      }
      double lo = where - 0.5 * M_PI / samples, hi = where + 0.5 * M_PI / samples;
      for (int it = 0; it < 100; ++it) {    // golden section on the bracket
        const double m1 = hi - 0.618033988749895 * (hi - lo),
                     m2 = lo + 0.618033988749895 * (hi - lo);
        if (at(m1) > at(m2))
          hi = m2;
        else
          lo = m1;
      }
      depth[q] = at(0.5 * (lo + hi));
      ASSERT_GT(depth[q], 0.0) << q;
    }
    const double apart = 0.25 * block.avg_radius;
    for (int form = 0; form < (turn > 0.0 ? 2 : 1); ++form) {
      const WallContact first = form
          ? surface_contact<CylinderFace>(body, face, {false, Vec3::Zero()})
          : surface_contact(body, face, {false, Vec3::Zero()});
      ASSERT_TRUE(first.touching) << form;
      Vec3 taken[4] = {first.point};
      bool found[4] = {false, false, false, false};
      const auto quadrant = [&](const WallContact &c) {
        const Vec3 local = body.rot.transpose() * (c.point - body.center);
        const int q = (local[0] >= 0.0) ? ((local[1] >= 0.0) ? 0 : 3) : ((local[1] >= 0.0) ? 1 : 2);
        EXPECT_FALSE(found[q]) << form << " quadrant " << q;
        found[q] = true;
        EXPECT_NEAR(c.overlap, depth[q], 1e-9) << form << " quadrant " << q;
        EXPECT_EQ(c.status, WallStatus::CONVERGED) << form << " quadrant " << q;
      };
      quadrant(first);
      for (int count = 1; count < 4; ++count) {
        const WallContact next = form
            ? second_surface_contact<CylinderFace>(body, face, taken, count, apart, WallSettings())
            : second_surface_contact(body, face, taken, count, apart, WallSettings());
        ASSERT_TRUE(next.touching) << form << " " << count;
        quadrant(next);
        taken[count] = next.point;
      }
      const WallContact none = form
          ? second_surface_contact<CylinderFace>(body, face, taken, 4, apart, WallSettings())
          : second_surface_contact(body, face, taken, 4, apart, WallSettings());
      EXPECT_FALSE(none.touching) << form;
    }
  }
}

// inside a cone (ConeFace, the particle's bounding sphere between the side's rims) the same
// one-dimensional solution as inside a cylinder, along the side's outward normal w = cos(alpha)
// u - sin(alpha) axis: cold against the brute force with the test's own cone (ConeWall) and
// against the two-dimensional ascent with the same face, warm along 100 steps, cones widening
// and narrowing along their axis (sin(alpha) < 0), and the second contact of a plate lying
// flat against the side
TEST(SuperellipsoidWall, inside_cone_in_one_dimension)
{
  Random rng(59);
  OneDimension count;
  // the face about the wall's apex and axis, radius R at s0 from the apex, the face's axis
  // reversed (narrowing along it) when flip
  const auto face_of = [](const ConeWall &w, double s0, bool flip) {
    const double ca = std::cos(w.alpha), sa = std::sin(w.alpha);
    ConeFace f;
    f.axis_point = w.apex + s0 * w.axis;
    f.axis = flip ? Vec3(-w.axis) : w.axis;
    f.R = s0 * sa / ca;
    f.cos_a = ca;
    f.sin_a = flip ? -sa : sa;
    f.lo = flip ? -3.0 * s0 : -0.95 * s0;
    f.hi = flip ? 0.95 * s0 : 3.0 * s0;
    f.radius = -2.0 * f.R;
    return f;
  };
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 30; ++t) {
      const Shape s = sc.make(rng);
      const double rb = s.bound_radius;
      const double R = log_uniform(rng, 1.2, 20.0) * rb;
      const double alpha = rng.uniform(5.0, 40.0) * M_PI / 180.0;
      const ConeWall wall = {Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
                             rng.unit(), alpha};
      const double s0 = R / std::tan(alpha);
      const ConeFace face = face_of(wall, s0, t % 2 == 1);
      // the particle touching the side at the generator point of radial direction e at s0
      const Vec3 e = radial(rng, wall.axis);
      const Vec3 n = std::cos(alpha) * e - std::sin(alpha) * wall.axis;
      const Mat3 rot = rng.rotation();
      const double delta = log_uniform(rng, 1e-5, 0.2) * rb;
      const Vec3 W = wall.apex + s0 * wall.axis + R * e;
      Body b = {&s, W - (support_function(s, rot.transpose() * n) - delta) * n, rot};
      check_one_dimension(rng, sc, t, face, wall, b, e, R, face.radius, err, count);
    }
    print_errors("inside cone", sc.name, err);
  }
  count.print("cone");

  // a blocky (8,8) particle flat against the side of a 15-degree cone (radius 3 at its level),
  // pushed in by 0.2 beyond its box's touch, both lower edges touching: the second contact as
  // the ascent finds it, the mirror image
  const Shape plate = make_shape(1.2, 0.5, 1.2, 8.0, 8.0);
  const double alpha = 15.0 * M_PI / 180.0, R = 3.0, s0 = R / std::tan(alpha);
  const ConeWall wall = {Vec3(0.0, 0.0, -s0), Vec3(0, 0, 1), alpha};
  const ConeFace face = face_of(wall, s0, false);
  // the plate's y axis along the side's normal at +y, its x axis across the side
  const Vec3 n(0.0, std::cos(alpha), -std::sin(alpha));
  Mat3 rot;
  rot.col(0) = Vec3(1, 0, 0);
  rot.col(1) = n;
  rot.col(2) = Vec3(1, 0, 0).cross(n);
  const Vec3 W(0.0, std::sqrt(R * R - 1.2 * 1.2), 0.0);
  const Body b = {&plate, W - (0.5 - 0.2) * n, rot};
  ASSERT_TRUE(detail::ray_applies(b, face));
  const WallContact first = surface_contact(b, face, {false, Vec3::Zero()});
  const WallContact ref_first = surface_contact<ConeFace>(b, face, {false, Vec3::Zero()});
  ASSERT_TRUE(first.touching);
  EXPECT_NEAR(first.overlap, ref_first.overlap, 1e-9);
  const double apart = 0.25 * plate.avg_radius;
  const WallContact second = second_surface_contact(b, face, first.point, apart, WallSettings());
  const WallContact ref_second =
      second_surface_contact<ConeFace>(b, face, first.point, apart, WallSettings());
  ASSERT_TRUE(second.touching);
  ASSERT_TRUE(ref_second.touching);
  EXPECT_NEAR(second.overlap, ref_second.overlap, 1e-9);
  EXPECT_NEAR(second.overlap, first.overlap, 1e-9);    // mirror images
  EXPECT_NEAR(second.point[0], -first.point[0], 1e-6);
  EXPECT_EQ(second.status, WallStatus::CONVERGED);

  // the face's nearest points against the test's cone at random points on both sides of the
  // side; none beyond the rims' generator coordinates or on the axis
  for (int t = 0; t < 200; ++t) {
    const ConeWall w = {rng.unit(), rng.unit(), rng.uniform(2.0, 60.0) * M_PI / 180.0};
    const double level = rng.uniform(1.0, 5.0);
    const ConeFace f = face_of(w, level, t % 2 == 1);
    const Vec3 e = radial(rng, w.axis);
    const double r = f.R * rng.uniform(0.5, 1.5), z = rng.uniform(-0.5, 0.5) * level;
    const Vec3 X = f.axis_point + z * w.axis + r * e;
    const SurfacePoint a = f(X), ref = w(X);
    ASSERT_TRUE(a.found);
    EXPECT_LT((a.point - ref.point).norm(), 1e-12 * (level + X.norm()));
    EXPECT_LT((a.normal - ref.normal).norm(), 1e-12);
    EXPECT_EQ(a.radius, f.radius);
  }
  const ConeFace unit = face_of(ConeWall{Vec3::Zero(), Vec3(0, 0, 1), M_PI / 4}, 2.0, false);
  EXPECT_TRUE(unit(Vec3(2.5, 0.0, 2.0)).found);
  EXPECT_FALSE(unit(Vec3(0.0, 0.0, 2.0)).found);     // on the axis
  EXPECT_FALSE(unit(Vec3(9.0, 0.0, 8.5)).found);     // beyond the rim at hi (z = 8)
  EXPECT_FALSE(unit(Vec3(-0.05, 0.0, -0.5)).found);  // below the rim at lo (z = 0.1)
}

// a particle inside a cone across the open rim of its narrow or wide end (a hopper's orifice, a
// funnel's mouth): the bounding sphere reaches past the rim, every point of the particle has its
// nearest point on the cone itself (the radius positive there), the side has no points beyond
// the rim. The one-dimensional solution applies with the rim open (not with it closed) and finds
// the deepest point of the face: against the brute force over the points nearest to the face
// (overlap and normal to 1e-6 of the bounding radius), and against the two-dimensional ascent
// with the same face (the same local maximum to 1e-9, or the deeper); where its deepest point
// lies beyond the rim the result comes from that ascent, off the face
TEST(SuperellipsoidWall, inside_cone_across_an_open_rim)
{
  Random rng(61);
  int cases = 0, off_face = 0;
  for (const ShapeClass &sc : shape_classes()) {
    Errors err;
    for (int t = 0; t < 30; ++t) {
      const Shape s = sc.make(rng);
      const double rb = s.bound_radius;
      const double R = log_uniform(rng, 1.5, 20.0) * rb;
      const double alpha = rng.uniform(5.0, 40.0) * M_PI / 180.0;
      const double ca = std::cos(alpha), sa = std::sin(alpha);
      const ConeWall wall = {Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)),
                             rng.unit(), alpha};
      const double s0 = R / std::tan(alpha);
      // the face along the wall's axis, or reversed (narrowing along it); the rim near the
      // particle at the generator distance t0 from its contact, towards the apex (narrow) or
      // away from it (wide), open; the other rim far
      const bool flip = t % 2 == 1, narrow = (t / 2) % 2 == 0;
      const double t0 = rng.uniform(0.05, 0.8) * rb;
      ConeFace face;
      face.axis_point = wall.apex + s0 * wall.axis;
      face.axis = flip ? Vec3(-wall.axis) : wall.axis;
      face.R = R;
      face.cos_a = ca;
      face.sin_a = flip ? -sa : sa;
      face.radius = -2.0 * R;
      // along the face's axis the apex lies below (not flipped) or above (flipped)
      const bool near_lo = narrow != flip;
      face.lo = near_lo ? -t0 * ca : (flip ? -3.0 * s0 : -0.95 * s0);
      face.hi = near_lo ? (flip ? 0.95 * s0 : 3.0 * s0) : t0 * ca;
      face.open_lo = near_lo;
      face.open_hi = !near_lo;
      ConeFace closed = face;
      closed.open_lo = closed.open_hi = false;
      const Vec3 e = radial(rng, wall.axis);
      const Vec3 n = ca * e - sa * wall.axis;
      const Mat3 rot = rng.rotation();
      const double delta = log_uniform(rng, 1e-5, 0.1) * rb;
      const Vec3 W = wall.apex + s0 * wall.axis + R * e;
      const Body b = {&s, W - (support_function(s, rot.transpose() * n) - delta) * n, rot};
      if (!detail::ray_applies(b, face)) continue;    // the radius too small for the particle
      ++cases;
      EXPECT_FALSE(detail::ray_applies(b, closed)) << sc.name << " " << t;
      // and so do the second-contact bounds (those of the whole cone, an upper bound for the
      // face; second_contact_bounds_hold)
      EXPECT_TRUE(bounds_apply(b, face)) << sc.name << " " << t;
      EXPECT_FALSE(bounds_apply(b, closed)) << sc.name << " " << t;
      // the depth of the points nearest to the face, none elsewhere
      const auto on_face = [&](const Vec3 &X) {
        SurfacePoint q = wall(X);
        if (!face(X).found) q.point = X - 1e3 * rb * q.normal;
        return q;
      };
      const WallContact c1 = surface_contact(b, face, {false, Vec3::Zero()});
      const WallContact c2 = surface_contact<ConeFace>(b, face, {false, Vec3::Zero()});
      if (c1.status == WallStatus::OFF_FACE) {
        ++off_face;
        EXPECT_EQ(c2.status, WallStatus::OFF_FACE) << sc.name << " " << t;
        EXPECT_EQ(c1.overlap, c2.overlap) << sc.name << " " << t;
        continue;
      }
      EXPECT_EQ(c1.status, WallStatus::CONVERGED) << sc.name << " " << t;
      EXPECT_TRUE(face(c1.point).found) << sc.name << " " << t;
      const Truth truth = deepest_point(b, on_face);
      err.add(c1, truth, rb);
      EXPECT_LT(std::fabs(c1.overlap - truth.overlap), 1e-6 * rb) << sc.name << " " << t;
      EXPECT_LT((c1.normal - truth.normal).norm(), 1e-6) << sc.name << " " << t;
      if (c2.status == WallStatus::CONVERGED && (c1.point - c2.point).norm() < 0.1 * rb)
        EXPECT_LT(std::fabs(c1.overlap - c2.overlap), 1e-9 * rb) << sc.name << " " << t;
      else
        EXPECT_GE(c1.overlap, c2.overlap - 1e-9 * rb) << sc.name << " " << t;
    }
    print_errors("across an open rim", sc.name, err);
  }
  std::printf("[ INFO ] across an open rim: %d cases, %d off the face\n", cases, off_face);
  EXPECT_GT(cases, 100);
}

// a particle turned by a large angle between two steps (0.5 to 3 rad: a fast-spinning grain,
// small against the wall's radius, helper-18's F2): its normal at the stored point is far from
// the wall's, and the bounded steps of the one-dimensional ascent took more than its 40
// iterations (4222 of 16041 ascents not converged in a cone). The cold starts then answer: the
// warm solve converges, as deep as the cold one and the brute force
TEST(SuperellipsoidWall, one_dimension_after_a_large_turn)
{
  Random rng(60);
  for (const ShapeClass &sc : shape_classes()) {
    for (int t = 0; t < 20; ++t) {
      const Shape s = sc.make(rng);
      const double rb = s.bound_radius, R = 20.0 * rb;
      const double alpha = (t % 2) ? 0.3 : 0.0;
      const ConeWall wall = {Vec3::Zero(), Vec3(0, 0, 1), alpha};
      const double s0 = (t % 2) ? R / std::tan(alpha) : 0.0;
      ConeFace cone = {Vec3(0, 0, s0), Vec3(0, 0, 1), R, std::cos(alpha), std::sin(alpha),
                       -0.9 * s0, 2.0 * s0, -2.0 * R};
      const CylinderFace cyl = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), -50 * rb, 50 * rb, R,
                                true, false, false};
      const CylinderWall cyl_wall = {Vec3::Zero(), Vec3(0, 0, 1), R, true};
      const Vec3 e = radial(rng, Vec3(0, 0, 1));
      const Vec3 n = std::cos(alpha) * e - std::sin(alpha) * Vec3(0, 0, 1);
      Body b = {&s, Vec3::Zero(), rng.rotation()};
      b.center = Vec3(0, 0, s0) + R * e - (support_function(s, b.rot.transpose() * n) - 0.01 * rb) * n;
      const bool is_cone = t % 2;
      const auto solve = [&](const WallGuess &g) {
        return is_cone ? surface_contact(b, cone, g) : surface_contact(b, cyl, g);
      };
      const WallContact before = solve({false, Vec3::Zero()});
      b.rot = Eigen::AngleAxisd(rng.uniform(0.5, 3.0), rng.unit()).toRotationMatrix() * b.rot;
      const WallContact warm = solve({true, before.body_point});
      const WallContact cold = solve({false, Vec3::Zero()});
      const Truth truth = is_cone ? deepest_point(b, wall) : deepest_point(b, cyl_wall);
      EXPECT_EQ(warm.status, WallStatus::CONVERGED) << sc.name << " " << t;
      EXPECT_NEAR(warm.overlap, cold.overlap, 1e-9 * rb) << sc.name << " " << t;
      EXPECT_NEAR(warm.overlap, truth.overlap, 1e-6 * rb) << sc.name << " " << t;
    }
  }
}

// the closed-form faces against the test's walls (independent formulas), at random points on
// both sides: nearest point, normal into the particles' side, LAMMPS' radius; a cylinder's ends:
// beyond a closed end outside the radius the rim point, the normal along the way to it; within
// the radius, or beyond an open end, none
TEST(SuperellipsoidWall, closed_form_faces)
{
  Random rng(58);
  for (int t = 0; t < 200; ++t) {
    const Vec3 c(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2)), axis = rng.unit();
    const double R = log_uniform(rng, 0.1, 10.0);
    const bool inside = t % 2 == 0;
    const SphereFace sphere = {c, R, inside};
    const SphereWall sphere_ref = {c, R, inside};
    const CylinderFace cyl = {c, axis, c - 3.0 * axis, -1e3, 1e3, R, inside, false, false};
    const CylinderWall cyl_ref = {c, axis, R, inside};
    for (int k = 0; k < 20; ++k) {
      const Vec3 X = c + log_uniform(rng, 0.01, 3.0) * R * rng.unit();
      for (int which = 0; which < 2; ++which) {
        const SurfacePoint a = which ? cyl(X) : sphere(X);
        const SurfacePoint b = which ? cyl_ref(X) : sphere_ref(X);
        ASSERT_TRUE(a.found);
        EXPECT_LT((a.point - b.point).norm(), 1e-12 * (R + X.norm()));
        EXPECT_LT((a.normal - b.normal).norm(), 1e-12);
        EXPECT_EQ(a.radius, b.radius);
      }
    }
  }
  // the ends of a cylinder along z, radius 2, 0 <= z <= 5
  for (const bool inside : {true, false}) {
    const CylinderFace closed = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), 0.0, 5.0, 2.0,
                                 inside, false, false};
    CylinderFace open = closed;
    open.open_lo = true;
    const SurfacePoint rim = closed(Vec3(3.0, 0.0, -1.0));
    ASSERT_TRUE(rim.found);
    EXPECT_LT((rim.point - Vec3(2.0, 0.0, 0.0)).norm(), 1e-15);
    const Vec3 away = Vec3(1.0, 0.0, -1.0).normalized();    // from the rim to the point
    EXPECT_LT((rim.normal - (inside ? Vec3(-away) : away)).norm(), 1e-15);
    EXPECT_FALSE(closed(Vec3(1.0, 0.0, -1.0)).found);    // below the cap: the cap answers
    EXPECT_FALSE(open(Vec3(3.0, 0.0, -1.0)).found);      // beyond the open end
    EXPECT_TRUE(open(Vec3(3.0, 0.0, 6.0)).found);        // the closed top's rim
    EXPECT_FALSE(closed(Vec3(0.0, 0.0, 1.0)).found);     // on the axis
  }
}

// --------------------------------------------------------------------------
// second_contact_bounds() inside cylinders and cones against a dense sampling of the ascent's
// depth D(theta) = g(theta) - R cos(alpha) (the support function along the side's normal at
// each direction about the axis: D's maximum is the particle's deepest point): particles of
// every class touching the side (overlaps 1e-5 to 0.05 bounding radii) or short of it,
// turned and moved at random by less than the bounds (a point's displacement at most the
// translation plus the turn times the bounding radius). Where the clearance holds: D below
// -(clearance - moved) everywhere. Where the margin holds and the moved particle's first
// contact (warm from the unmoved one) is deeper than -(depth - moved): D has a single local
// maximum where it exceeds -(depth - moved) (samples rise, then fall), and
// second_surface_contact() finds no second contact in touch. Both bounds must hold somewhere;
// plates flat on a wide wall and particles with two maxima near the wall are the hard cases
// (the test fails with the concavity test dropped or the depth five times too large).
// --------------------------------------------------------------------------

namespace {
// D at n directions tau in [lo, hi] from u1 about the axis: g along w(tau) less E
template <class Face>
std::vector<double> sampled_depth(const Body &b, const Face &f, const Vec3 &u1, double lo,
                                  double hi, int n)
{
  const Vec3 t1 = f.axis.cross(u1);
  std::vector<double> D(n);
  for (int k = 0; k < n; ++k) {
    const double tau = lo + (hi - lo) * k / (n - 1);
    const Vec3 w = detail::ray_direction(f, Vec3(std::cos(tau) * u1 + std::sin(tau) * t1));
    D[k] = support_function(*b.shape, b.rot.transpose() * w) + w.dot(b.center - f.axis_point) -
        f.R * detail::ray_cos(f);
  }
  return D;
}

// the samples above `level`: one run, rising then falling (to a round-off slack)
bool single_maximum_above(const std::vector<double> &D, double level, double slack)
{
  int runs = 0, turns = 0;
  bool in = false, falling = false;
  for (size_t k = 0; k < D.size(); ++k) {
    if (!(D[k] > level)) {
      in = false;
      continue;
    }
    if (!in) {
      ++runs;
      in = true;
      falling = false;
      continue;
    }
    if (D[k] < D[k - 1] - slack) falling = true;
    if (falling && D[k] > D[k - 1] + slack) ++turns;
  }
  return runs <= 1 && turns == 0;
}
}    // namespace

// every third case with the margin's motion scale of a step (second_contact_bounds()'s
// motion: the margin's target 64 times it, down to 1e-6 of the average radius), the others
// with the fixed target (2% of the average radius)
int step_margins = 0;
// cone cases where the clearance alone (second_contact_clearance()) is positive: it must be the
// full bounds' clearance, or 0 where that came with a margin (the first contact nearer)
int clearances_alone = 0;

template <class Face>
void check_second_bounds(Random &rng, const char *name, int t, const Face &face, const Body &b,
                         int &margins, int &clearances)
{
  const Shape &s = *b.shape;
  const double rb = s.bound_radius, apart = 0.25 * s.avg_radius;
  const WallContact first = surface_contact(b, face, {false, Vec3::Zero()});
  if (first.status != WallStatus::CONVERGED || !bounds_apply(b, face)) return;
  const double motion = (t % 3 == 2) ? log_uniform(rng, 1e-10, 1e-3) * rb : -1.0;
  const SecondBounds bounds = second_contact_bounds(b, face, first.point, motion);
  if constexpr (std::is_same_v<Face, ConeFace>) {
    const double alone = second_contact_clearance(b, face, first.point, motion);
    EXPECT_TRUE(alone == bounds.clearance || (alone == 0.0 && bounds.margin > 0.0))
        << name << " " << t << ": " << alone << " against " << bounds.clearance;
    if (alone > 0.0) ++clearances_alone;
  }
  EXPECT_GE(bounds.clearance, 0.0);
  EXPECT_GE(bounds.margin, 0.0);
  if (bounds.margin > 0.0) EXPECT_LE(bounds.margin, bounds.depth) << name << " " << t;
  if (motion >= 0.0) EXPECT_LE(bounds.margin, std::max(64.0 * motion, 1e-6 * s.avg_radius));
  if (bounds.clearance > 0.0) ++clearances;
  if (bounds.margin > 0.0) ++margins;
  if (bounds.margin > 0.0 && motion >= 0.0) ++step_margins;
  if (!(bounds.margin > 0.0) && !(bounds.clearance > 0.0)) return;
  for (int m = 0; m < 4; ++m) {
    // a motion by `moved` (m = 0: none), split between a translation and a turn
    const double reach = std::max(bounds.margin, bounds.clearance);
    const double moved = (m == 0) ? 0.0 : rng.uniform(0.0, 0.999) * reach;
    const double share = rng.uniform(0.0, 1.0);
    Body c = b;
    c.center += share * moved * rng.unit();
    c.rot = Eigen::AngleAxisd((1.0 - share) * moved / rb, rng.unit()).toRotationMatrix() * b.rot;
    if (!bounds_apply(c, face)) continue;
    Vec3 d1 = first.point - face.axis_point;
    d1 -= face.axis.dot(d1) * face.axis;
    const Vec3 u1 = d1.normalized();
    const double slack = 1e-12 * (face.R + rb + (c.center - face.axis_point).norm());
    const std::vector<double> all = sampled_depth(c, face, u1, -M_PI, M_PI, 20000);
    const std::vector<double> near = sampled_depth(c, face, u1, -0.6, 0.6, 12000);
    if (bounds.clearance > moved) {
      const double top = std::max(*std::max_element(all.begin(), all.end()),
                                  *std::max_element(near.begin(), near.end()));
      EXPECT_LT(top, -(bounds.clearance - moved)) << name << " " << t << " " << m;
    }
    if (bounds.margin > moved) {
      const WallContact now = surface_contact(c, face, {true, first.body_point});
      if (now.status != WallStatus::CONVERGED || !(now.overlap > moved - bounds.depth)) continue;
      const double level = -(bounds.depth - moved);
      EXPECT_TRUE(single_maximum_above(all, level, slack)) << name << " " << t << " " << m;
      EXPECT_TRUE(single_maximum_above(near, level, slack)) << name << " " << t << " " << m;
      const WallContact second = second_surface_contact(c, face, now.point, apart, WallSettings());
      EXPECT_FALSE(second.touching && second.status == WallStatus::CONVERGED)
          << name << " " << t << " " << m;
    }
  }
}

TEST(SuperellipsoidWall, second_contact_bounds_hold)
{
  Random rng(61);
  int margins = 0, clearances = 0, cases = 0, open_margins = 0, open_cases = 0;
  // a particle against the side of a cylinder or cone whose ends lie far (open = false), or with
  // an open end across the particle (open = true): the bound is then the whole surface's, beyond
  // the end as well, where the face has no points (no less an upper bound for it). Returns
  // whether the bounds were checked
  const auto one_case = [&](const Shape &s, const char *name, int t, bool open, int &count) {
    const double rb = s.bound_radius;
    const double R = log_uniform(rng, 2.0, 20.0) * rb;
    const Mat3 rot = rng.rotation();
    // overlaps 1e-5 to 0.05 bounding radii, or a gap up to 0.3 (a quarter of the cases)
    const double delta = (t % 4 == 3) ? -rng.uniform(0.0, 0.3) * rb
                                      : log_uniform(rng, 1e-5, 0.05) * rb;
    // the open end's axial coordinate from the centre's, at the low or the high end
    const double end = open ? rng.uniform(-0.9, 0.9) * rb : 0.0;
    const bool open_lo = open && (t / 2) % 2 == 0, open_hi = open && !open_lo;
    if (t % 2 == 0) {
      const Vec3 axis = rng.unit(), base(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
      const Vec3 e = radial(rng, axis);
      const double d = R - support_function(s, rot.transpose() * e) + delta;
      const double along = rng.uniform(-3, 3);
      const CylinderFace face = {base,
                                 axis,
                                 base,
                                 open_lo ? along + end : -50.0 * rb,
                                 open_hi ? along + end : 50.0 * rb,
                                 R,
                                 true,
                                 open_lo,
                                 open_hi};
      const Body b = {&s, base + along * axis + d * e, rot};
      EXPECT_TRUE(bounds_apply(b, face)) << name << " " << t;
      check_second_bounds(rng, name, t, face, b, count, clearances);
      return true;
    }
    const double alpha = rng.uniform(5.0, 40.0) * M_PI / 180.0 * ((t % 4 == 1) ? 1 : -1);
    const Vec3 axis = rng.unit(), point(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
    ConeFace face;
    face.axis_point = point;
    face.axis = axis;
    face.R = R;
    face.cos_a = std::cos(alpha);
    face.sin_a = std::sin(alpha);
    face.lo = open_lo ? end : -0.5 * R / std::fabs(std::tan(alpha));
    face.hi = open_hi ? end : 0.5 * R / std::fabs(std::tan(alpha));
    face.open_lo = open_lo;
    face.open_hi = open_hi;
    face.radius = -2.0 * R;
    const Vec3 e = radial(rng, axis), n = face.cos_a * e - face.sin_a * axis;
    const Body b = {&s, point + R * e - (support_function(s, rot.transpose() * n) - delta) * n,
                    rot};
    if (open && !bounds_apply(b, face)) return false;    // the radius too small for the particle
    check_second_bounds(rng, name, t, face, b, count, clearances);
    return true;
  };
  for (const ShapeClass &sc : shape_classes())
    for (int t = 0; t < 40; ++t) {
      one_case(sc.make(rng), sc.name, t, false, margins);
      ++cases;
    }
  std::printf("[ INFO ] second-contact bounds: %d cases, margin in %d, clearance in %d (cones, by "
              "second_contact_clearance() alone: %d)\n",
              cases, margins, clearances, clearances_alone);
  EXPECT_GT(margins, cases / 10);
  EXPECT_GT(clearances, 0);
  EXPECT_GT(clearances_alone, 0);
  for (const ShapeClass &sc : shape_classes())
    for (int t = 0; t < 20; ++t)
      if (one_case(sc.make(rng), sc.name, t, true, open_margins)) ++open_cases;
  std::printf("[ INFO ] second-contact bounds across an open end: %d cases, margin in %d\n",
              open_cases, open_margins);
  EXPECT_GT(open_cases, 100);
  EXPECT_GT(open_margins, open_cases / 10);

  // plates with a flat face nearly flat against a wide cylinder (10 to 50 bounding radii),
  // turned about the axis by 1e-4 to 0.5 rad: one edge touching (or short of the wall), the
  // other as near as the turn makes it, often within the directions the margin's single
  // maximum is claimed for
  int plate_margins = 0, plates = 0;
  for (const double n : {8.0, 4.0}) {
    for (int t = 0; t < 150; ++t) {
      const double a = rng.uniform(0.5, 1.5);
      const Shape s = make_shape(a, 0.3 * a, rng.uniform(0.5, 1.5) * a, n, n - 1.0);
      const double rb = s.bound_radius, R = log_uniform(rng, 10.0, 50.0) * rb;
      const CylinderFace face = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), -50.0 * rb, 50.0 * rb,
                                 R, true, false, false};
      // the face's normal (body y) along the radius +y, turned about z
      const Mat3 rot = Eigen::AngleAxisd(log_uniform(rng, 1e-4, 0.5), Vec3(0, 0, 1)).toRotationMatrix();
      Body b = {&s, Vec3::Zero(), rot};
      // in the wall by 1e-5 to 0.01 bounding radii, or short of it by up to 0.2 (a quarter)
      const double delta = (t % 4 == 3) ? -rng.uniform(0.01, 0.2) * rb
                                        : log_uniform(rng, 1e-5, 0.01) * rb;
      b.center = Vec3(0.0, R - 0.3 * a - 0.5 * a * a / R, 0.0);
      for (int k = 0; k < 3; ++k)    // the deepest point at delta
        b.center[1] += delta - surface_contact(b, face, {false, Vec3::Zero()}).overlap;
      check_second_bounds(rng, "plate", t, face, b, plate_margins, clearances);
      ++plates;
    }
  }
  std::printf("[ INFO ] second-contact bounds, plates flat on the wall: %d cases, margin in %d, "
              "clearance in %d in all\n",
              plates, plate_margins, clearances);

  // blocky particles with two local maxima of D within 0.5 bounding radii of each other (two
  // corners or edges near the wall, the other at a gap), found among random orientations (the
  // margin rarely holds for them: the other maximum lies near the first's directions)
  int pair_margins = 0, pairs = 0;
  for (int t = 0; t < 3000 && pairs < 150; ++t) {
    const Vec3 h = rng.half_axes(2.0);
    const Shape s = (t % 2) ? make_shape(h[0], h[1], h[2], 8.0, 8.0)
                            : make_shape(h[0], h[1], h[2], 4.0, 3.0);
    const double rb = s.bound_radius, R = log_uniform(rng, 3.0, 30.0) * rb;
    const CylinderFace face = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), -50.0 * rb, 50.0 * rb,
                               R, true, false, false};
    const Mat3 rot = rng.rotation();
    const Vec3 e(0.0, 1.0, 0.0);
    const double delta = log_uniform(rng, 1e-5, 0.01) * rb;
    const Body b = {&s, (R - support_function(s, rot.transpose() * e) + delta) * e, rot};
    const std::vector<double> D = sampled_depth(b, face, e, -1.0, 1.0, 4000);
    const double top = *std::max_element(D.begin(), D.end());
    int maxima = 0;
    for (size_t k = 1; k + 1 < D.size(); ++k)
      if (D[k] > D[k - 1] && D[k] >= D[k + 1] && D[k] > top - 0.5 * rb) ++maxima;
    if (maxima < 2) continue;
    check_second_bounds(rng, "two maxima", t, face, b, pair_margins, clearances);
    ++pairs;
  }
  std::printf("[ INFO ] second-contact bounds, two maxima near the wall: %d cases, margin in %d\n",
              pairs, pair_margins);
  EXPECT_GT(pairs, 50);
  std::printf("[ INFO ] second-contact bounds with the motion of a step: margin in %d\n",
              step_margins);
  EXPECT_GT(step_margins, 20);
}

// grains of helper-26 at rest inside a cylinder of radius 1 about z (blocks n1 = 2, n2 = 4):
// the second maximum of D lies just beyond `apart` from the first (0.0613 and 0.161 apart,
// against 0.0597 and 0.153), and the only seed whose ascent reaches it passes within `apart`
// of the first contact on its way (a search that stopped such ascents there, tried for speed,
// lost the contact: half the wall force). The second contact is found, at the deepest other
// local maximum of the sampled depth D over the whole circle
TEST(SuperellipsoidWall, second_contact_just_beyond_apart)
{
  struct Grain {
    Vec3 diameters, centre, axis;
    double degrees;    // LAMMPS' set quat: the turn about axis
  };
  const Grain grains[] = {{{0.6509972691, 0.5360529555, 0.2466377895},
                           {0.006628171508, -0.876810761338, 2.048369425636},
                           {0.056472849069624, 0.711597166554588, -0.700314422148681},
                           173.052457930489737},
                          {{1.3646682476, 1.0897449747, 1.2108648614},
                           {-0.216670758602, -0.330169533756, 2.233218873387},
                           {-0.36030938175730787, 0.76663541214932873, -0.53145770693094274},
                           260.00387890855581}};
  const CylinderFace face = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), 0.0,  10.0,
                             1.0,          true,          false,        false};
  for (const Grain &g : grains) {
    const Vec3 h = 0.5 * g.diameters;
    const Shape s = make_shape(h[0], h[1], h[2], 2.0, 4.0);
    const Mat3 rot =
        Eigen::AngleAxisd(g.degrees * M_PI / 180.0, g.axis.normalized()).toRotationMatrix();
    const Body b = {&s, g.centre, rot};
    const double apart = 0.25 * s.avg_radius;
    const WallContact first = surface_contact(b, face, {false, Vec3::Zero()});
    ASSERT_TRUE(first.touching);
    const WallContact second = second_surface_contact(b, face, first.point, apart, WallSettings());
    EXPECT_TRUE(second.touching);
    EXPECT_EQ(second.status, WallStatus::CONVERGED);
    EXPECT_GT((second.point - first.point).norm(), apart);
    // brute force: the local maxima of D at 4e5 directions about the axis from the first's
    const Vec3 u1 = Vec3(first.point[0], first.point[1], 0.0).normalized();
    const std::vector<double> D = sampled_depth(b, face, u1, -M_PI, M_PI, 400000);
    std::vector<double> maxima;
    for (size_t k = 1; k + 1 < D.size(); ++k)
      if (D[k] > D[k - 1] && D[k] >= D[k + 1] && D[k] > 0.0) maxima.push_back(D[k]);
    std::sort(maxima.rbegin(), maxima.rend());
    ASSERT_GE(maxima.size(), 2u);
    EXPECT_NEAR(first.overlap, maxima[0], 1e-9);
    EXPECT_NEAR(second.overlap, maxima[1], 1e-9);
  }
}

// ---- the contact of a rim's circle (circle_contact())

// signed distance of the body-frame point y from the surface (> 0 inside) by brute force: the
// surface sampled in its parametric form (signed powers of cosines and sines, std::pow), the
// nearest sample refined by a pattern search of the two parameters; nothing of the kernel
double brute_distance(const Shape &s, const Vec3 &y)
{
  const auto sp = [](double v, double e) {
    return std::copysign(std::pow(std::fabs(v), e), v);
  };
  const double e1 = 2.0 / s.n1, e2 = 2.0 / s.n2;
  const auto surface = [&](double th, double ph) {
    return Vec3(s.half[0] * sp(std::cos(th), e1) * sp(std::cos(ph), e2),
                s.half[1] * sp(std::cos(th), e1) * sp(std::sin(ph), e2),
                s.half[2] * sp(std::sin(th), e1));
  };
  constexpr int N = 60;
  double best = HUGE_VAL, th = 0.0, ph = 0.0;
  for (int i = 0; i <= N; i++)
    for (int j = 0; j < 2 * N; j++) {
      const double t = -M_PI / 2 + M_PI * i / N, p = M_PI * j / N;
      const double d = (surface(t, p) - y).norm();
      if (d < best) {
        best = d;
        th = t;
        ph = p;
      }
    }
  double step = M_PI / N;
  while (step > 1e-13) {
    bool better = false;
    for (int a = -1; a <= 1; a++)
      for (int c = -1; c <= 1; c++) {
        const double d = (surface(th + a * step, ph + c * step) - y).norm();
        if (d < best) {
          best = d;
          th += a * step;
          ph += c * step;
          better = true;
        }
      }
    if (!better) step *= 0.5;
  }
  return (reference_gauge(s, y, nullptr) < 1.0) ? best : -best;
}

// circles cutting shallowly into particles of every class (a circle point 0 to 0.05 average
// radii inside along a direction in the circle's radial-axial plane, the particle turned at
// random; rims of radius 0.5 to 3 bounding radii; deepest points up to 0.1 average radii
// inside): the deepest point of the circle by a scan of brute-force distances over the
// circle's arc in the bounding sphere and golden sections, against circle_contact(): overlap
// and normal within 1e-6 (of the average radius)
TEST(SuperellipsoidWall, circle_contact_brute_force)
{
  Random rng(83);
  int cases = 0, deep = 0;
  double worst = 0.0, worst_normal = 0.0;
  for (const ShapeClass &sc : shape_classes()) {
    for (int t = 0; t < 5; ++t) {
      const Shape s = sc.make(rng);
      const Mat3 rot = rng.rotation();
      const Vec3 axis = rng.unit(), o(rng.uniform(-1, 1), rng.uniform(-1, 1), 0.0);
      const double rho = rng.uniform(0.5, 3.0) * s.bound_radius;
      const Vec3 e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
      const Vec3 u = (rng.uniform(-1, 1) * e1 + rng.uniform(-1, 1) * axis).normalized();
      const double delta = rng.uniform(0.0, 0.05) * s.avg_radius;
      const Vec3 q0 = o + rho * e1;
      const Body b = {&s, q0 - delta * u - rot * support_point(s, rot.transpose() * (-u)), rot};
      const WallContact c = circle_contact(b, o, axis, rho);

      const auto Q = [&](double phi) {
        return o + rho * (std::cos(phi) * e1 + std::sin(phi) * e2);
      };
      const auto g = [&](double phi) {
        return brute_distance(s, rot.transpose() * (Q(phi) - b.center));
      };
      double best = -HUGE_VAL, at = 0.0;
      constexpr int SCAN = 120;
      for (int k = 0; k < SCAN; k++) {
        const double phi = 2.0 * M_PI * k / SCAN;
        if ((Q(phi) - b.center).norm() > s.bound_radius) continue;
        const double v = g(phi);
        if (v > best) {
          best = v;
          at = phi;
        }
      }
      double lo = at - 2.0 * M_PI / SCAN, hi = at + 2.0 * M_PI / SCAN;
      for (int it = 0; it < 60; it++) {
        const double m1 = lo + 0.381966 * (hi - lo), m2 = lo + 0.618034 * (hi - lo);
        (g(m1) > g(m2) ? hi : lo) = (g(m1) > g(m2)) ? m2 : m1;
      }
      const double phi = 0.5 * (lo + hi), depth = g(phi);
      ASSERT_GT(depth, 0.0) << sc.name << " case " << t;
      // the nearest surface point of a point this deep can be a local one: not the regime
      if (depth > 0.1 * s.avg_radius) {
        deep++;
        continue;
      }
      ASSERT_TRUE(c.touching) << sc.name << " case " << t;
      EXPECT_EQ(c.status, WallStatus::CONVERGED) << sc.name << " case " << t;
      const double err = std::fabs(c.overlap - depth) / s.avg_radius;
      EXPECT_LT(err, 1e-6) << sc.name << " case " << t << ": " << c.overlap << " vs " << depth;
      // the normal: from the rim point to the particle's nearest surface point, reversed
      EXPECT_LT((c.wall_point - Q(phi)).norm() / s.avg_radius, 1e-5) << sc.name << " case " << t;
      const Vec3 m = (c.wall_point - c.point).normalized();
      EXPECT_LT((c.normal - m).norm(), 1e-6) << sc.name << " case " << t;
      EXPECT_NEAR(c.normal.dot(c.wall_point - c.point), c.overlap, 1e-12 * s.avg_radius);
      worst = std::max(worst, err);
      worst_normal = std::max(worst_normal, (c.normal - m).norm());
      cases++;
    }
  }
  std::printf("[ INFO ] circle_contact against brute force: %d cases (%d deeper than 0.1 average "
              "radii left out), overlap within %.2g of the average radius, normal %.2g\n",
              cases, deep, worst, worst_normal);
  EXPECT_GE(cases, 25);
}

// the same for a straight edge (segment_contact(), a block's edge): the segment's points in the
// bounding sphere scanned and refined by golden sections, against segment_contact(): overlap to
// 1e-6 of the average radius, the wall point, the normal from the particle's nearest surface point
// to it; segments that end inside the particle (the deepest point at an end) included
TEST(SuperellipsoidWall, segment_contact_brute_force)
{
  Random rng(97);
  int cases = 0, at_end = 0;
  double worst = 0.0;
  for (const ShapeClass &sc : shape_classes()) {
    for (int t = 0; t < 8; ++t) {
      const Shape s = sc.make(rng);
      const Mat3 rot = rng.rotation();
      const Vec3 u = rng.unit(), a0(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
      // the edge's line through a0 along u, its deepest point at a0 + 0, the particle pressed
      // onto it by delta along a direction n normal to it; the segment from -l0 to l1 along u
      const Vec3 n = radial(rng, u);
      const double delta = rng.uniform(0.0, 0.05) * s.avg_radius;
      const Body b = {&s, a0 - delta * n - rot * support_point(s, rot.transpose() * (-n)), rot};
      const double l0 = (t % 4 == 3) ? -0.3 * s.avg_radius : rng.uniform(0.5, 3.0) * s.bound_radius;
      const double l1 = rng.uniform(0.5, 3.0) * s.bound_radius;
      const Vec3 a = a0 - l0 * u, e = a0 + l1 * u;
      const WallContact c = segment_contact(b, a, e);
      const auto Q = [&](double t) {
        return a + t * u;
      };
      const auto g = [&](double t) {
        return brute_distance(s, rot.transpose() * (Q(t) - b.center));
      };
      const double length = l0 + l1;
      double best = -HUGE_VAL, at = 0.0;
      constexpr int SCAN = 100;
      for (int k = 0; k <= SCAN; k++) {
        const double t = length * k / SCAN;
        if ((Q(t) - b.center).norm() > s.bound_radius) continue;
        const double v = g(t);
        if (v > best) {
          best = v;
          at = t;
        }
      }
      double lo = std::max(0.0, at - length / SCAN), hi = std::min(length, at + length / SCAN);
      for (int it = 0; it < 40; it++) {
        const double m1 = lo + 0.381966 * (hi - lo), m2 = lo + 0.618034 * (hi - lo);
        (g(m1) > g(m2) ? hi : lo) = (g(m1) > g(m2)) ? m2 : m1;
      }
      const double tb = 0.5 * (lo + hi), depth = g(tb);
      if (!(depth > 0.0)) {
        EXPECT_FALSE(c.touching && c.overlap > 1e-6 * s.avg_radius) << sc.name << " " << t;
        continue;
      }
      if (depth > 0.1 * s.avg_radius) continue;    // a nearest point that may be a local one
      if (tb < 1e-6 * length || tb > (1.0 - 1e-6) * length) ++at_end;
      ASSERT_TRUE(c.touching) << sc.name << " case " << t;
      const double err = std::fabs(c.overlap - depth) / s.avg_radius;
      EXPECT_LT(err, 1e-6) << sc.name << " case " << t << ": " << c.overlap << " vs " << depth;
      EXPECT_LT((c.wall_point - Q(tb)).norm() / s.avg_radius, 1e-4) << sc.name << " case " << t;
      EXPECT_LT((c.normal - (c.wall_point - c.point).normalized()).norm(), 1e-6)
          << sc.name << " case " << t;
      worst = std::max(worst, err);
      cases++;
    }
  }
  std::printf("[ INFO ] segment_contact against brute force: %d cases (%d at an end), overlap "
              "within %.2g of the average radius\n",
              cases, at_end, worst);
  EXPECT_GE(cases, 30);
  EXPECT_GT(at_end, 0);
}

// a sphere and a segment: its point nearest the centre (fix wall/gran/region's contact of a
// sphere with an edge), overlap r - its distance, the normal towards the centre
TEST(SuperellipsoidWall, segment_contact_sphere_limit)
{
  Random rng(101);
  for (int t = 0; t < 200; ++t) {
    const double r = rng.uniform(0.5, 2.0);
    const Shape s = make_shape(r, r, r, 2.0, 2.0);
    const Vec3 u = rng.unit(), a(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double length = rng.uniform(0.2, 4.0) * r;
    const Vec3 e = a + length * u;
    const Body b = {
        &s, a + rng.uniform(-0.5, 1.5) * length * u + rng.uniform(0.0, 1.2) * r * radial(rng, u),
        rng.rotation()};
    const WallContact c = segment_contact(b, a, e);
    const double along = std::min(std::max((b.center - a).dot(u), 0.0), length);
    const Vec3 near = a + along * u;
    const double dist = (b.center - near).norm();
    if (dist >= r) {
      EXPECT_FALSE(c.touching) << t;
      continue;
    }
    ASSERT_TRUE(c.touching) << t;
    EXPECT_NEAR(c.overlap, r - dist, 1e-10 * r) << t;
    EXPECT_LT((c.wall_point - near).norm(), 1e-6 * r) << t;
    EXPECT_LT((c.normal - (b.center - near).normalized()).norm(), 1e-6) << t;
  }
}

// a sphere and a circle: the circle's point nearest the centre, overlap r - its distance
// (fix wall/gran/region's contact of a sphere with an edge), the normal towards the centre;
// also with the centre on the circle's axis, and not touching beyond reach
TEST(SuperellipsoidWall, circle_contact_sphere_limit)
{
  Random rng(89);
  for (int t = 0; t < 200; ++t) {
    const double r = rng.uniform(0.5, 2.0);
    const Shape s = make_shape(r, r, r, 2.0, 2.0);
    const Vec3 axis = rng.unit(), o(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double rho = rng.uniform(0.3, 5.0) * r;
    const Vec3 e1 = axis.unitOrthogonal();
    const double along = rng.uniform(-1.0, 1.0) * r;
    const double off = (t % 10 == 0) ? 0.0 : rho + rng.uniform(-1.0, 1.0) * r;
    const Body b = {&s, o + along * axis + off * e1, rng.rotation()};
    const WallContact c = circle_contact(b, o, axis, rho);
    const double dist = std::sqrt(along * along + (std::fabs(off) - rho) * (std::fabs(off) - rho));
    if (dist >= r) {
      EXPECT_FALSE(c.touching) << t;
      continue;
    }
    ASSERT_TRUE(c.touching) << t;
    EXPECT_NEAR(c.overlap, r - dist, 1e-12 * r) << t;
    EXPECT_NEAR((b.center - c.point).norm(), r, 1e-12 * r) << t;
    EXPECT_LT((c.normal - (b.center - c.wall_point).normalized()).norm(), 1e-9) << t;
  }
}
