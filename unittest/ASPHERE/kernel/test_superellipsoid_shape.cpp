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

// shape function, derivatives and curvature of superellipsoid_shape.h

#include "superellipsoid_shape.h"
#include "superellipsoid_reference.h"

#include "kernel_test_utils.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

using namespace SuperEllipsoid;
using KernelTest::mixed_error;
using KernelTest::Random;

namespace {

// random point in [-1.5, 1.5] x half axes; a quarter exactly on coordinate planes or
// axes, a quarter within 1e-3 half axes of them
Vec3 random_point(Random &rng, const Shape &s)
{
  Vec3 x;
  for (int k = 0; k < 3; ++k) x[k] = rng.uniform(-1.5, 1.5) * s.half[k];
  const double kind = rng.uniform();
  const int count = rng.integer(1, 2);
  for (int c = 0; c < count; ++c) {
    const int k = rng.integer(0, 2);
    if (kind < 0.25)
      x[k] = 0.0;
    else if (kind < 0.5)
      x[k] = ((rng.uniform() < 0.5) ? -1e-3 : 1e-3) * s.half[k];
  }
  return x;
}

// |x|^e has a Hoelder-continuous second derivative at 0 for 2 < e < 3, so a finite
// difference stencil straddling a zero (up to round-off) does not converge to it there
bool hessian_smooth_at(const Shape &s, const Vec3 &x)
{
  auto rough = [](double e) {
    return e > 2.0 && e < 3.0;
  };
  const Vec3 r = x.cwiseProduct(s.inv_half).cwiseAbs();
  const bool zero = r.minCoeff() < 1e-12;
  return !(zero && (rough(s.n1) || rough(s.n2)));
}

// central differences with step h = 1e-7 rho half axes (rho = gauge of x, at least 1e-2:
// near the centre the functions vary on the scale rho a): of f for the gradient, of the
// analytic gradient for the Hessian
template <class Fn>
void finite_differences(Fn fn, const Shape &s, const Vec3 &x, const Vec3 &center, Vec3 &g, Mat3 &H,
                        const Mat3 &rot = Mat3::Identity())
{
  const double rho =
      std::max(radial_local(s, rot.transpose() * (x - center), nullptr, nullptr) + 1.0, 1e-2);
  for (int k = 0; k < 3; ++k) {
    const double h = 1e-7 * rho * s.half.minCoeff();
    Vec3 xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    Vec3 gp, gm;
    g[k] = (fn(xp, &gp) - fn(xm, &gm)) / (2.0 * h);
    H.col(k) = (gp - gm) / (2.0 * h);
  }
}

// natural scale of a Hessian entry at gauge rho: |grad| / (rho a_min) (exact for the
// homogeneous f + 1 and G + 1)
double hessian_scale(const Shape &s, const Vec3 &x, const Vec3 &g)
{
  const double rho = std::max(radial_local(s, x, nullptr, nullptr) + 1.0, 1e-2);
  return g.norm() / (rho * s.half.minCoeff());
}

}    // namespace

// error metric: max |analytic - FD| over the entries, relative to the larger of the largest
// FD entry and the natural scale of the quantity: (1 + |f|) / a_min for a gradient,
// |grad| / (rho a_min) for a Hessian (G's Hessian vanishes along rays: a relative metric
// alone would compare round-off with round-off)
TEST(SuperellipsoidShape, derivatives_match_finite_differences)
{
  Random rng(12345);
  double worst_g = 0.0, worst_H = 0.0, worst_G = 0.0, worst_GH = 0.0;
  int points = 0;
  for (int shape = 0; shape < 400; ++shape) {
    const Shape s = rng.shape(3.0, 10.0);
    const double amin = s.half.minCoeff();
    for (int p = 0; p < 20; ++p, ++points) {
      const Vec3 x = random_point(rng, s);
      Vec3 g, gfd, G, Gfd;
      Mat3 H, Hfd, GH, GHfd;
      const double f = shape_local(s, x, &g, &H);
      finite_differences(
          [&](const Vec3 &y, Vec3 *gy) {
            return shape_local(s, y, gy, nullptr);
          },
          s, x, Vec3::Zero(), gfd, Hfd);
      const double Gv = radial_local(s, x, &G, &GH);
      finite_differences(
          [&](const Vec3 &y, Vec3 *gy) {
            return radial_local(s, y, gy, nullptr);
          },
          s, x, Vec3::Zero(), Gfd, GHfd);
      ASSERT_TRUE(g.allFinite() && H.allFinite() && G.allFinite() && GH.allFinite());
      const double eg = mixed_error(g, gfd, (1.0 + std::fabs(f)) / amin);
      const double eG = mixed_error(G, Gfd, (1.0 + std::fabs(Gv)) / amin);
      EXPECT_LT(eg, 1e-6) << "n1 " << s.n1 << " n2 " << s.n2 << " x " << x.transpose();
      EXPECT_LT(eG, 1e-6) << "n1 " << s.n1 << " n2 " << s.n2 << " x " << x.transpose();
      worst_g = std::max(worst_g, eg);
      worst_G = std::max(worst_G, eG);
      if (hessian_smooth_at(s, x)) {
        const double eH = mixed_error(H, Hfd, hessian_scale(s, x, g));
        const double eGH = mixed_error(GH, GHfd, hessian_scale(s, x, G));
        EXPECT_LT(eH, 1e-6) << "n1 " << s.n1 << " n2 " << s.n2 << " x " << x.transpose();
        EXPECT_LT(eGH, 1e-6) << "n1 " << s.n1 << " n2 " << s.n2 << " x " << x.transpose();
        worst_H = std::max(worst_H, eH);
        worst_GH = std::max(worst_GH, eGH);
      }
    }
  }
  std::printf("[ INFO ] %d points: max FD error grad f %.2e hess f %.2e grad G %.2e hess G %.2e\n",
              points, worst_g, worst_H, worst_G, worst_GH);
}

// on the z axis with n1 < n2 the derivatives are limits (0 * inf forms in the formula)
TEST(SuperellipsoidShape, axis_limits_are_finite)
{
  for (double n1 : {2.0, 2.5, 3.0, 4.0}) {
    for (double n2 : {2.5, 3.0, 6.0, 10.0}) {
      const Shape s = make_shape(1.0, 0.7, 1.3, n1, n2);
      for (double z : {0.0, 0.4, -1.3, 2.0}) {
        for (double off : {0.0, 1e-300, 1e-160, 1e-80, 1e-20}) {
          Vec3 g, ge;
          Mat3 H, He;
          const Vec3 x(off, -off, z);
          const double f = shape_local(s, x, &g, &H);
          shape_local_general(s, x, &ge, &He);
          ASSERT_TRUE(std::isfinite(f) && g.allFinite() && H.allFinite());
          ASSERT_TRUE(ge.allFinite() && He.allFinite());
          EXPECT_NEAR(g[2], n1 * std::pow(std::fabs(z) / 1.3, n1 - 1.0) / 1.3 * (z < 0 ? -1 : 1),
                      1e-12);
          if (off == 0.0) {
            EXPECT_EQ(g[0], 0.0);
            EXPECT_EQ(H(0, 1), 0.0);
            // single-axis limit n1 (n1-1) |x/a|^(n1-2) / a^2 at x = 0
            EXPECT_DOUBLE_EQ(H(0, 0), (n1 == 2.0) ? 2.0 : 0.0);
            EXPECT_DOUBLE_EQ(H(1, 1), (n1 == 2.0) ? 2.0 / 0.49 : 0.0);
          }
          Vec3 G;
          Mat3 GH;
          radial_local(s, x, &G, &GH);
          ASSERT_TRUE(G.allFinite() && GH.allFinite());
        }
      }
      // the centre: G is a cone point, its derivatives are set to zero
      Vec3 G;
      Mat3 GH;
      EXPECT_DOUBLE_EQ(radial_local(s, Vec3::Zero(), &G, &GH), -1.0);
      EXPECT_TRUE(G.allFinite() && GH.allFinite());
    }
  }
}

// near the z axis of a very blocky cross-section (n2 large, n1 < n2) u = |x/a|^n2 + |y/b|^n2
// is below AXIS_U already at |x/a| = 10^(-150/n2) (0.03 for n2 = 100), where the x, y terms
// still matter (df/dx ~ n1 |x/a|^(n1-1)): the fast path (the generic blended() instance for
// n2 > 10) and the general path against the textbook derivatives in long double (whose
// exponent range holds every power of u down to |x/a| = 1e-20), on both sides of the
// threshold and along the x axis; the fixed instances above the threshold (below it they take
// the point to lie on the axis)
TEST(SuperellipsoidShape, near_axis_band_matches_long_double)
{
  const double blocks[][2] = {{2.0, 100.0}, {2.0, 60.0}, {3.0, 100.0}, {2.5, 80.0}, {4.0, 100.0},
                              {2.0, 12.0},  {2.0, 10.0}, {4.0, 3.0},   {100.0, 50.0}};
  Random rng(2100);
  double worst = 0.0;
  int band = 0;
  for (const auto &n : blocks) {
    const Shape s = make_shape(0.5, 0.4, 0.6, n[0], n[1]);
    if (n[1] > 10.0) EXPECT_EQ(s.blend, -1);
    for (double M : {0.2, 0.1, 0.05, 0.03, 0.02, 0.01, 1e-3, 1e-8, 1e-20}) {
      if (s.blend != -1 && std::pow(M, n[1]) <= detail::AXIS_U) continue;
      for (int p = 0; p < 20; ++p) {
        const double angle = (p == 0) ? 0.0 : rng.uniform(0.0, 6.2832);
        const double cx = std::cos(angle), sy = std::sin(angle);
        const double big = std::max(std::fabs(cx), std::fabs(sy));
        const Vec3 x(M * cx / big * s.half[0], M * sy / big * s.half[1],
                     rng.uniform(-0.99, 0.99) * s.half[2]);
        // reference: the formula of shape_local_general() in long double
        const long double n1 = n[0], n2 = n[1], e = n1 / n2;
        long double r[3], sg[3];
        for (int k = 0; k < 3; ++k) {
          r[k] = std::fabs(static_cast<long double>(x[k])) / s.half[k];
          sg[k] = (x[k] > 0) ? 1.0L : ((x[k] < 0) ? -1.0L : 0.0L);
        }
        const long double u = powl(r[0], n2) + powl(r[1], n2);
        const long double fr = powl(u, e) + powl(r[2], n1) - 1.0L;
        Vec3 gr;
        Mat3 Hr = Mat3::Zero();
        gr[0] = n1 * powl(u, e - 1) * powl(r[0], n2 - 1) * sg[0] / s.half[0];
        gr[1] = n1 * powl(u, e - 1) * powl(r[1], n2 - 1) * sg[1] / s.half[1];
        gr[2] = n1 * powl(r[2], n1 - 1) * sg[2] / s.half[2];
        for (int k = 0; k < 2; ++k)
          Hr(k, k) = n1 *
              ((n1 - n2) * powl(u, e - 2) * powl(r[k], 2 * n2 - 2) +
               (n2 - 1) * powl(u, e - 1) * powl(r[k], n2 - 2)) /
              (s.half[k] * s.half[k]);
        Hr(0, 1) = Hr(1, 0) = n1 * (n1 - n2) * powl(u, e - 2) * powl(r[0], n2 - 1) *
            powl(r[1], n2 - 1) * sg[0] * sg[1] / (s.half[0] * s.half[1]);
        Hr(2, 2) = n1 * (n1 - 1) * powl(r[2], n1 - 2) / (s.half[2] * s.half[2]);
        band += std::pow(M, n[1]) <= detail::AXIS_U;
        for (int path = 0; path < 2; ++path) {
          Vec3 g;
          Mat3 H;
          const double f =
              path ? shape_local_general(s, x, &g, &H) : shape_local(s, x, &g, &H);
          const double ef = std::fabs(f - static_cast<double>(fr)) / (std::fabs(fr) + 1.0);
          const double eg = mixed_error(g, gr, 1e-300), eH = mixed_error(H, Hr, 1e-300);
          EXPECT_LT(ef, 1e-13) << n[0] << " " << n[1] << " path " << path << " x "
                               << x.transpose();
          EXPECT_LT(eg, 1e-12) << n[0] << " " << n[1] << " path " << path << " x "
                               << x.transpose();
          // the Hessian's two terms cancel by up to (n2 - 1)/(n1 - 1) (on the x axis), each
          // with 2 n2 ulps of the rounding of x/a: 2e-11 at n2 = 100
          EXPECT_LT(eH, 2e-15 * n[1] * n[1]) << n[0] << " " << n[1] << " path " << path
                                             << " x " << x.transpose();
          EXPECT_EQ(shape_local(s, x, nullptr, nullptr), path ? shape_local(s, x, &g, nullptr)
                                                              : f);
          worst = std::max({worst, ef, eg, eH});
        }
      }
    }
  }
  EXPECT_GT(band, 500);
  std::printf("[ INFO ] %d points with u <= AXIS_U off the axis: max relative difference to "
              "long double %.2e\n",
              band, worst);
}

// the inline cube root of the rational-exponent fast paths: within 1 ulp of the exact root
// (cbrtl) from 1e-300 to 1e300 (0.51 over the random samples: it ends in one rounding, the
// terms before it good to ~1e-18), and of std::cbrt within 1 ulp plus libm's own error (glibc's
// cbrt is up to 3.3 ulp off, measured here too); exact special values, and the std::cbrt
// fallback outside its range (denormals, 0, negative, huge)
TEST(SuperellipsoidShape, cube_root_matches_libm)
{
  Random rng(4242);
  auto ulps = [](double a, long double ref) {
    const double r = static_cast<double>(ref);
    const double ulp = std::nextafter(std::fabs(r), HUGE_VAL) - std::fabs(r);
    return static_cast<double>(fabsl(a - ref) / ulp);
  };
  double worst_exact = 0.0, worst_libm = 0.0, libm_error = 0.0;
  for (int i = 0; i < 2000000; ++i) {
    const double x = (i % 2) ? rng.uniform(0.0, 10.0)
                             : std::ldexp(rng.uniform(1.0, 2.0), rng.integer(-996, 995));
    const double c = cube_root(x);
    const long double exact = cbrtl(static_cast<long double>(x));
    worst_exact = std::max(worst_exact, ulps(c, exact));
    worst_libm = std::max(worst_libm, ulps(c, std::cbrt(x)));
    libm_error = std::max(libm_error, ulps(std::cbrt(x), exact));
  }
  EXPECT_LE(worst_exact, 0.51);
  EXPECT_LE(worst_libm, 1.0 + std::max(libm_error, 1.0));
  std::printf("[ INFO ] cube_root: max %.3f ulp from cbrtl, %.3f ulp from std::cbrt "
              "(itself up to %.3f ulp from cbrtl)\n",
              worst_exact, worst_libm, libm_error);

  EXPECT_EQ(cube_root(0.0), 0.0);
  EXPECT_EQ(cube_root(1.0), 1.0);
  EXPECT_EQ(cube_root(8.0), 2.0);
  EXPECT_EQ(cube_root(27.0), 3.0);
  for (double x : {2.3e-308, 1e-300, 1e300})
    EXPECT_LE(ulps(cube_root(x), cbrtl(static_cast<long double>(x))), 1.0) << x;
  // (volatile: the compiler folds std::cbrt of a constant correctly rounded, libm is not)
  for (volatile double x : {1e-310, 5e-324, 1.7e308, -8.0, -1e-5})
    EXPECT_EQ(cube_root(x), std::cbrt(x)) << x;
  EXPECT_EQ(cube_root(HUGE_VAL), HUGE_VAL);
  EXPECT_TRUE(std::isnan(cube_root(NAN)));
}

// the bounds' cube root (one Halley step from the bit pattern): within CBRT_FAST_ERROR
TEST(SuperellipsoidShape, cbrt_fast_error_bound)
{
  Random rng(4343);
  double worst = 0.0;
  for (int i = 0; i < 2000000; ++i) {
    const double x = std::ldexp(rng.uniform(1.0, 2.0), rng.integer(-996, 995));
    const long double exact = cbrtl(static_cast<long double>(x));
    worst = std::max(worst, static_cast<double>(fabsl(detail::cbrt_fast(x) - exact) / exact));
  }
  EXPECT_LT(worst, detail::CBRT_FAST_ERROR);
  for (double x : {2.3e-308, 1e-300, 1e300})    // the ends of its range
    EXPECT_LT(std::fabs(detail::cbrt_fast(x) / std::cbrt(x) - 1.0), detail::CBRT_FAST_ERROR) << x;
  EXPECT_EQ(detail::cbrt_fast(0.0), 0.0);
  std::printf("[ INFO ] cbrt_fast: max relative error %.3e (bound %.1e)\n", worst,
              detail::CBRT_FAST_ERROR);
}

TEST(SuperellipsoidShape, fast_paths_equal_general_path)
{
  struct Case {
    double n1, n2;
    ShapeKind kind;
  };
  const Case cases[] = {
      {2.0, 2.0, ShapeKind::ELLIPSOID},       {4.0, 4.0, ShapeKind::EQUAL_INTEGER},
      {10.0, 10.0, ShapeKind::EQUAL_INTEGER}, {3.5, 3.5, ShapeKind::EQUAL},
      {3.7, 3.7, ShapeKind::EQUAL},           {3.5, 2.5, ShapeKind::INTEGER},
      {4.0, 3.0, ShapeKind::INTEGER},         {2.0, 8.0, ShapeKind::INTEGER},
      {8.0, 2.0, ShapeKind::INTEGER},         {6.5, 4.0, ShapeKind::INTEGER},
      {4.0, 2.5, ShapeKind::INTEGER},
      {2.2, 5.3, ShapeKind::GENERAL},         {7.1, 3.0, ShapeKind::GENERAL},
      // very blocky: whole powers up to 64 (n = 66), std::pow beyond
      {66.0, 66.0, ShapeKind::EQUAL_INTEGER}, {67.0, 67.0, ShapeKind::EQUAL},
      {68.0, 68.0, ShapeKind::EQUAL},         {100.0, 100.0, ShapeKind::EQUAL},
      {100.0, 50.0, ShapeKind::INTEGER},      {2.0, 100.0, ShapeKind::INTEGER},
      {99.5, 30.0, ShapeKind::INTEGER}};
  Random rng(777);
  double worst = 0.0;
  for (const Case &c : cases) {
    for (int shape = 0; shape < 30; ++shape) {
      const Vec3 h = rng.half_axes(3.0);
      const Shape s = make_shape(h[0], h[1], h[2], c.n1, c.n2);
      ASSERT_EQ(static_cast<int>(s.kind), static_cast<int>(c.kind)) << c.n1 << " " << c.n2;
      for (int p = 0; p < 100; ++p) {
        const Vec3 x = random_point(rng, s);
        Vec3 g, ge;
        Mat3 H, He;
        const double f = shape_local(s, x, &g, &H), fe = shape_local_general(s, x, &ge, &He);
        const double ef = std::fabs(f - fe) / (std::fabs(fe) + 1.0);
        const double eg = mixed_error(g, ge, 1e-300), eH = mixed_error(H, He, 1e-300);
        EXPECT_LT(ef, 1e-12) << c.n1 << " " << c.n2 << " x " << x.transpose();
        EXPECT_LT(eg, 1e-12) << c.n1 << " " << c.n2 << " x " << x.transpose();
        EXPECT_LT(eH, 1e-12) << c.n1 << " " << c.n2 << " x " << x.transpose();
        EXPECT_EQ(shape_local(s, x, nullptr, nullptr), f);
        worst = std::max({worst, ef, eg, eH});
      }
    }
  }
  std::printf("[ INFO ] max relative difference fast path vs general path %.2e\n", worst);
}

// whole n1 = n2 beyond the exponents make_exponent() gives to ipow() (n - 2 > 64) take the
// EQUAL path (EQUAL_INTEGER read pow_z.whole = 0 there: f + 1 = sum (x_k/a_k)^2), with the
// values and derivatives of the general path near the surface
TEST(SuperellipsoidShape, large_whole_exponents)
{
  Random rng(778);
  for (double n : {66.0, 67.0, 100.0}) {
    const Shape s = make_shape(0.8, 1.0, 1.3, n, n);
    EXPECT_EQ(static_cast<int>(s.kind),
              static_cast<int>((n <= 66.0) ? ShapeKind::EQUAL_INTEGER : ShapeKind::EQUAL));
    for (int p = 0; p < 200; ++p) {
      Vec3 x = rng.unit().cwiseProduct(s.half);
      x /= x.cwiseProduct(s.inv_half).cwiseAbs().maxCoeff();    // f + 1 in [1, 3]
      x *= rng.uniform(0.9, 1.02) / std::pow(shape_local_general(s, x, nullptr, nullptr) + 1.0,
                                              1.0 / n);
      Vec3 g, ge;
      Mat3 H, He;
      const double f = shape_local(s, x, &g, &H), fe = shape_local_general(s, x, &ge, &He);
      EXPECT_LT(std::fabs(f - fe) / (std::fabs(fe) + 1.0), 1e-12) << n << " x " << x.transpose();
      EXPECT_LT(mixed_error(g, ge, 1e-300), 1e-12) << n << " x " << x.transpose();
      EXPECT_LT(mixed_error(H, He, 1e-300), 1e-12) << n << " x " << x.transpose();
    }
  }
}

// the blended() instances with the roots of pow_xy, pow_z (for (4,3) every power) fixed at
// compile time compute the same products as the instance for any root: bitwise equal values
// and derivatives
TEST(SuperellipsoidShape, blended_instances_equal_generic_instance)
{
  const struct {
    double n1, n2;
    int blend;
  } cases[] = {{4.0, 3.0, detail::BLEND_4_3}, {5.0, 3.0, 4}, {6.5, 4.0, 5},
               {4.0, 2.5, 7}, {3.5, 2.5, 8}, {2.2, 5.3, -1}};
  Random rng(31);
  for (const auto &c : cases) {
    const Shape s = make_shape(0.7, 0.5, 0.4, c.n1, c.n2);
    EXPECT_EQ(s.blend, c.blend) << c.n1 << " " << c.n2;
    for (int p = 0; p < 2000; ++p) {
      const Vec3 x = random_point(rng, s);
      Vec3 g, ge;
      Mat3 H, He;
      const double f = shape_local(s, x, &g, &H);
      const double fe = detail::blended<0, 0>(s, x, &ge, &He) - 1.0;
      ASSERT_EQ(f, fe) << c.n1 << " " << c.n2 << " x " << x.transpose();
      ASSERT_TRUE(g == ge && H == He) << c.n1 << " " << c.n2 << " x " << x.transpose();
    }
  }
}

// two bodies evaluated together (interleaved lanes) give bitwise what each gives alone:
// values, gradients, Hessians and support functions, for pairs of every kind combination
TEST(SuperellipsoidShape, pair_evaluation_equals_single)
{
  const double blocks[][2] = {{2.0, 2.0}, {4.0, 4.0}, {3.7, 3.7}, {4.0, 3.0}, {3.5, 2.5},
                              {6.5, 4.0}, {4.0, 2.5}, {2.2, 5.3}, {8.0, 3.0}};
  Random rng(57);
  int together = 0;
  for (const auto &bi : blocks)
    for (const auto &bj : blocks) {
      const Shape si = make_shape(0.7, 0.5, 0.4, bi[0], bi[1]);
      const Shape sj = make_shape(0.6, 0.6, 0.3, bj[0], bj[1]);
      together += detail::blended_path(si) && detail::blended_path(sj) && si.blend == sj.blend;
      for (int p = 0; p < 200; ++p) {
        const Vec3 xi = random_point(rng, si), xj = random_point(rng, sj);
        Vec3 gi, gj, gi1, gj1;
        Mat3 Hi, Hj, Hi1, Hj1;
        double hi, hj;
        detail::shape_plus_one_pair(si, xi, &gi, &Hi, hi, sj, xj, &gj, &Hj, hj);
        ASSERT_EQ(hi, detail::shape_plus_one(si, xi, &gi1, &Hi1));
        ASSERT_EQ(hj, detail::shape_plus_one(sj, xj, &gj1, &Hj1));
        ASSERT_TRUE(gi == gi1 && gj == gj1 && Hi == Hi1 && Hj == Hj1);
        // the Hessian of one body only (not through the lanes)
        detail::shape_plus_one_pair(si, xi, &gi, nullptr, hi, sj, xj, &gj, &Hj, hj);
        ASSERT_EQ(hi, detail::shape_plus_one(si, xi, nullptr, nullptr));
        ASSERT_EQ(hj, detail::shape_plus_one(sj, xj, nullptr, nullptr));
        ASSERT_TRUE(gi == gi1 && gj == gj1 && Hj == Hj1);
        detail::shape_plus_one_pair(si, xi, &gi, nullptr, hi, sj, xj, nullptr, nullptr, hj);
        ASSERT_EQ(hi, detail::shape_plus_one(si, xi, nullptr, nullptr));
        ASSERT_EQ(hj, detail::shape_plus_one(sj, xj, nullptr, nullptr));
        ASSERT_TRUE(gi == gi1);

        if (si.kind != sj.kind) continue;
        const Vec3 d[2] = {rng.unit(), rng.unit()};
        const Shape *const sp[2] = {&si, &sj};
        double h[2];
        detail::support_lanes<2>(sp, d, h);
        ASSERT_EQ(h[0], support_function(si, d[0]));
        ASSERT_EQ(h[1], support_function(sj, d[1]));
      }
    }
  EXPECT_EQ(together, 6);    // each blended one with itself ((4,3) has its own instance)
}

// the (4,3) pair on the points where its branches and fallbacks act (on an axis, u below
// AXIS_U, u beyond the inline cube root's range in one lane or both, signed zeros), each
// lane bit for bit what blended() gives for its body alone, with and without derivatives
TEST(SuperellipsoidShape, pair_lanes_4_3_bitwise_at_edges)
{
  const Shape si = make_shape(0.7, 0.5, 0.4, 4.0, 3.0), sj = make_shape(0.6, 0.6, 0.3, 4.0, 3.0);
  ASSERT_EQ(si.blend, detail::BLEND_4_3);
  ASSERT_EQ(sj.blend, detail::BLEND_4_3);
  const std::vector<Vec3> points = {{0.3, -0.2, 0.1},   {0.0, 0.0, 0.2},    {-0.0, 0.0, -0.3},
                                    {0.0, -0.0, 0.0},   {1e-60, 0.0, 0.1},  {-1e-52, 1e-51, 0.2},
                                    {1e120, 0.0, 0.0},  {0.0, -1e110, 1.0}, {1e-110, 0.0, 0.0},
                                    {-0.0, 0.25, -0.0}, {2.0, -3.0, 4.0},   {1e-300, 1e-300, 0.0}};
  const auto same = [](const double *a, const double *b, int n) {
    return std::memcmp(a, b, n * sizeof(double)) == 0;
  };
  for (const Vec3 &xi : points)
    for (const Vec3 &xj : points) {
      Vec3 gi, gj, gi1, gj1;
      Mat3 Hi, Hj, Hi1, Hj1;
      double hi, hj;
      const double hi1 = detail::blended<1, 1, 1, 2, 3, 4>(si, xi, &gi1, &Hi1);
      const double hj1 = detail::blended<1, 1, 1, 2, 3, 4>(sj, xj, &gj1, &Hj1);
      detail::shape_plus_one_pair(si, xi, &gi, &Hi, hi, sj, xj, &gj, &Hj, hj);
      ASSERT_TRUE(same(&hi, &hi1, 1) && same(&hj, &hj1, 1))
          << xi.transpose() << " | " << xj.transpose();
      ASSERT_TRUE(same(gi.data(), gi1.data(), 3) && same(gj.data(), gj1.data(), 3));
      ASSERT_TRUE(same(Hi.data(), Hi1.data(), 9) && same(Hj.data(), Hj1.data(), 9))
          << xi.transpose() << " | " << xj.transpose();
      detail::shape_plus_one_pair(si, xi, &gi, nullptr, hi, sj, xj, &gj, nullptr, hj);
      ASSERT_TRUE(same(&hi, &hi1, 1) && same(&hj, &hj1, 1));
      ASSERT_TRUE(same(gi.data(), gi1.data(), 3) && same(gj.data(), gj1.data(), 3));
      detail::shape_plus_one_pair(si, xi, nullptr, nullptr, hi, sj, xj, nullptr, nullptr, hj);
      ASSERT_TRUE(same(&hi, &hi1, 1) && same(&hj, &hj1, 1));
    }
}

TEST(SuperellipsoidShape, make_shape_radii)
{
  const Shape ell = make_shape(1.0, 2.0, 3.0, 2.0, 2.0);
  EXPECT_DOUBLE_EQ(ell.avg_radius, 2.0);
  EXPECT_DOUBLE_EQ(ell.bound_radius, 3.0);
  const Shape cube = make_shape(1.0, 1.0, 1.0, 1e6, 1e6);
  EXPECT_NEAR(cube.bound_radius, std::sqrt(3.0), 1e-5);

  // bound_radius encloses the surface: the farthest of many surface points
  Random rng(99);
  double loosest = 1.0;
  for (int shape = 0; shape < 200; ++shape) {
    const Shape s = rng.shape(3.0, 10.0);
    double farthest = 0.0;
    for (int p = 0; p < 2000; ++p) {
      const Vec3 d = rng.unit();
      const double gauge = radial_local(s, d, nullptr, nullptr) + 1.0;
      farthest = std::max(farthest, 1.0 / gauge);
    }
    EXPECT_LE(farthest, s.bound_radius * (1.0 + 1e-12));
    loosest = std::min(loosest, farthest / s.bound_radius);
  }
  EXPECT_GT(loosest, 0.75);    // and is not far off (power-mean bound, sampled maximum)
  std::printf("[ INFO ] sampled farthest point / bound_radius >= %.3f\n", loosest);
}

TEST(SuperellipsoidShape, global_frame)
{
  Random rng(4242);
  for (int trial = 0; trial < 200; ++trial) {
    const Shape s = rng.shape(3.0, 8.0);
    const Body b = {&s, Vec3(rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-5, 5)),
                    rng.rotation()};
    const Vec3 X = b.center + b.rot * random_point(rng, s);
    Vec3 g, gfd, G;
    Mat3 H, Hfd, GH;
    const double F = shape_global(b, X, &g, &H), amin = s.half.minCoeff();
    EXPECT_DOUBLE_EQ(F, shape_local(s, b.rot.transpose() * (X - b.center), nullptr, nullptr));
    const Vec3 x = b.rot.transpose() * (X - b.center);
    finite_differences(
        [&](const Vec3 &Y, Vec3 *gy) {
          return shape_global(b, Y, gy, nullptr);
        },
        s, X, b.center, gfd, Hfd, b.rot);
    EXPECT_LT(mixed_error(g, gfd, (1.0 + std::fabs(F)) / amin), 1e-6);
    if (hessian_smooth_at(s, x)) { EXPECT_LT(mixed_error(H, Hfd, hessian_scale(s, x, g)), 1e-6); }
    EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
    // G = (F + 1)^(1/n1) - 1 and grad G is parallel to grad F
    const double Gv = radial_global(b, X, &G, &GH);
    EXPECT_NEAR(Gv, std::pow(F + 1.0, 1.0 / s.n1) - 1.0, 1e-13 * (1.0 + std::fabs(Gv)));
    EXPECT_LT(G.normalized().cross(g.normalized()).norm(), 1e-12);
  }
}

TEST(SuperellipsoidShape, curvature_sphere)
{
  Random rng(5);
  for (double r : {0.1, 1.0, 7.5}) {
    const Shape s = make_shape(r, r, r, 2.0, 2.0);
    for (int p = 0; p < 100; ++p) {
      const Vec3 x = r * rng.unit();
      Vec3 g;
      Mat3 H;
      shape_local(s, x, &g, &H);
      EXPECT_NEAR(mean_curvature(g, H), -1.0 / r, 1e-12 / r);
      EXPECT_NEAR(gaussian_curvature(g, H), 1.0 / (r * r), 1e-12 / (r * r));
      radial_local(s, x, &g, &H);    // invariant under F -> phi(F)
      EXPECT_NEAR(mean_curvature(g, H), -1.0 / r, 1e-12 / r);
      EXPECT_NEAR(gaussian_curvature(g, H), 1.0 / (r * r), 1e-12 / (r * r));
    }
  }
}

// ellipsoid closed forms: with h = |(x/a^2, y/b^2, z/c^2)|,
// K_G = 1 / (a b c h^2)^2, K_M = (|x|^2 - a^2 - b^2 - c^2) / (2 (a b c)^2 h^3)
TEST(SuperellipsoidShape, curvature_ellipsoid)
{
  const double a = 2.0, b = 1.0, c = 0.5;
  const Shape s = make_shape(a, b, c, 2.0, 2.0);
  Vec3 g;
  Mat3 H;
  shape_local(s, Vec3(a, 0, 0), &g, &H);
  const double k1 = a / (b * b), k2 = a / (c * c);
  EXPECT_NEAR(mean_curvature(g, H), -0.5 * (k1 + k2), 1e-12);
  EXPECT_NEAR(gaussian_curvature(g, H), k1 * k2, 1e-12);

  Random rng(6);
  for (int p = 0; p < 500; ++p) {
    const Vec3 d = rng.unit();
    const Vec3 x = d / (radial_local(s, d, nullptr, nullptr) + 1.0);    // on the surface
    shape_local(s, x, &g, &H);
    const double h = x.cwiseProduct(s.inv_half_sq).norm(), abc = a * b * c;
    const double KG = 1.0 / std::pow(abc * h * h, 2.0);
    const double KM = (x.squaredNorm() - a * a - b * b - c * c) / (2.0 * abc * abc * h * h * h);
    EXPECT_NEAR(gaussian_curvature(g, H), KG, 1e-10 * KG);
    EXPECT_NEAR(mean_curvature(g, H), KM, 1e-10 * std::fabs(KM));
  }
}

// K_M^2 >= K_G everywhere ((k1 + k2)^2 / 4 >= k1 k2), equality at umbilics; flat face
// centres of blocky shapes have zero curvature; a superball tip has K_G = 0
TEST(SuperellipsoidShape, curvature_gaussian_vs_mean)
{
  Random rng(7);
  for (int shape = 0; shape < 100; ++shape) {
    const Shape s = rng.shape(3.0, 8.0);
    for (int p = 0; p < 50; ++p) {
      const Vec3 d = rng.unit();
      const Vec3 x = d / (radial_local(s, d, nullptr, nullptr) + 1.0);
      Vec3 g;
      Mat3 H;
      shape_local(s, x, &g, &H);
      const double KM = mean_curvature(g, H), KG = gaussian_curvature(g, H);
      EXPECT_LE(KM, 1e-12 * std::fabs(KM));    // convex
      EXPECT_GE(KG, -1e-9 * KM * KM);
      EXPECT_GE(KM * KM, KG * (1.0 - 1e-9));
    }
  }
  const Shape cube = make_shape(1.0, 1.0, 1.0, 6.0, 6.0);
  Vec3 g;
  Mat3 H;
  shape_local(cube, Vec3(0, 0, 1), &g, &H);
  EXPECT_EQ(mean_curvature(g, H), 0.0);
  EXPECT_EQ(gaussian_curvature(g, H), 0.0);
  // superball n = 4: along the diagonal the surface point is umbilic by symmetry
  const Shape ball = make_shape(1.0, 1.0, 1.0, 4.0, 4.0);
  const Vec3 x = Vec3::Constant(std::pow(1.0 / 3.0, 0.25));
  shape_local(ball, x, &g, &H);
  const double KM = mean_curvature(g, H), KG = gaussian_curvature(g, H);
  EXPECT_NEAR(KM * KM, KG, 1e-12 * KG);
}
