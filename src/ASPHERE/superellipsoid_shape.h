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
   Superellipsoid shape function, its derivatives and surface curvature.
   Header only, no LAMMPS classes; used by pair granular/superellipsoid.

   Local frame (x = R^T (X - X_i)), half axes a, b, c, blockiness n1, n2 >= 2:
     f(x) = (|x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 - 1,  f < 0 inside
   f + 1 is positively homogeneous of degree n1, so G = (f + 1)^(1/n1) - 1
   is the gauge of the body minus one (quasi-radial, convex).
------------------------------------------------------------------------- */

#ifndef LMP_SUPERELLIPSOID_SHAPE_H
#define LMP_SUPERELLIPSOID_SHAPE_H

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace SuperEllipsoid {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// x^e for x >= 0, the strategy fixed once: e = m/d with d in {1, 2, 3, 4, 6, 8} as the
// d-th root (sqrt, cbrt) raised to m by multiplication, anything else with std::pow
struct Exponent {
  int root;        // d; 0: std::pow
  int whole;       // m
  double value;    // e
};

enum class ShapeKind { ELLIPSOID, EQUAL_INTEGER, EQUAL, INTEGER, GENERAL };

// largest n1, n2 supported: every solve of the kernel test blockiness_sweep converges up to
// here; beyond it random new contacts start to fail (4e-4 of them for n in [100, 120])
static constexpr double MAX_BLOCKINESS = 100.0;

// largest max/min half axis supported: every solve of the kernel test aspect_ratio_sweep
// converges up to here (needles and plates, blockiness 2 and 8; against bodies more than 3 times
// larger see the pair style's size-ratio rule, check_shape_range())
static constexpr double MAX_ASPECT = 100.0;
// elongated shapes, aspect > ELONGATED: the solver's length unit is ELONGATED times the
// smallest half axis instead of the average radius (Shape::solver_scale), and new contacts
// morph them from spheres in more, geometric stages (superellipsoid_contact.h). Up to it
// nothing changes: avg_radius <= max(a, b, c) <= ELONGATED min(a, b, c)
static constexpr double ELONGATED = 4.0;

struct Shape {
  Vec3 half;              // half axes a, b, c (= LAMMPS bonus shape[])
  double n1, n2;          // blockiness
  ShapeKind kind;         // fast path, chosen once by make_shape()
  int blend;              // instance of blended(): 3 root(pow_xy) + root(pow_z) when both roots
                          // are 1 or 2 (4, 5, 7, 8), BLEND_4_3 for (n1, n2) = (4, 3) (every
                          // power fixed), else -1, the generic one (detail::blend_variant; -1
                          // for n2 > 10 too, see axis_band)
  double avg_radius;      // (a + b + c) / 3, the r of the GEOMETRIC formulation
  double aspect;          // max(a, b, c) / min(a, b, c)
  double solver_scale;    // the contact solver's unit: min(avg_radius, ELONGATED min(a, b, c))
  double bound_radius;    // radius of a sphere about the centre enclosing the shape
  Vec3 inv_half;          // 1/a, 1/b, 1/c
  Vec3 inv_half_sq;       // 1/a^2, 1/b^2, 1/c^2
  Exponent pow_xy;        // n2 - 2, applied to |x/a| and |y/b|
  Exponent pow_z;         // n1 - 2, applied to |z/c|
  Exponent pow_outer;     // n1 / n2, applied to u = |x/a|^n2 + |y/b|^n2
  Exponent pow_radial;    // 1 / n1, applied to f + 1
  // support function (dual gauge) exponents q = n/(n-1) and 1/q, see support_function()
  Exponent dual_xy, dual_xy_inv, dual_z, dual_z_inv;
  // support point (gradient of h, support_point()) exponents q - 1 = 1/(n2-1), 1/(n1-1)
  Exponent support_xy, support_z;
  // support_point() along (1, 1, 1): the corner of a blocky shape, the walls' seeds (NaN for the
  // shapes of make_shape(..., full = false))
  Vec3 corner;
  // relative error bound of detail::support_lanes<N, true> (fast cube roots): their value
  // times 1 + support_slack is an upper bound of the support function
  double support_slack;
  // 16 eps max(n1, n2): relative round-off of f + 1 per unit of |x| / a (the contact solver's
  // convergence floor, detail::roundoff() in superellipsoid_contact.h)
  double roundoff;
};

// rigid placement of a shape; rot maps body to space (columns = body axes)
struct Body {
  const Shape *shape;
  Vec3 center;
  Mat3 rot;
};

Exponent make_exponent(double e);
double power(double x, const Exponent &e);
double ipow(double x, int k);
// x^(1/3) within 1 ulp of the exact value for x in [DBL_MIN, 1e300], inline (std::cbrt
// outside that range: 0, denormals, negative, inf, nan)
double cube_root(double x);

// precondition: a, b, c > 0 and n1, n2 >= 2 (not checked). full = false, for the throw-away
// shapes of the solver's continuation: only what shape_local() and radial_local() need, no
// fast paths for support_function() (std::pow there) nor, for n1 = n2, for pow_xy and
// pow_outer (unused there), and bound_radius NaN
Shape make_shape(double a, double b, double c, double n1, double n2, bool full = true);

// f in the local frame; grad, hess (may be nullptr) receive its derivatives
double shape_local(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess);
// G = (f + 1)^(1/n1) - 1 in the local frame, with its derivatives
double radial_local(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess);

// support function h(d) = max of d.x over the body (x relative to the centre, local frame):
// the dual of the nested gauge, h = || ( ||(a d_x, b d_y)||_q2, c d_z ) ||_q1, q = n/(n-1)
double support_function(const Shape &s, const Vec3 &d);
// point x of the body maximising d.x (body frame, relative to the centre): the gradient of
// support_function(), where the outward normal is parallel to d; h (if not null) receives
// support_function(s, d) from the same powers. d = 0 gives the centre. Precondition: d finite,
// |d| max(a, b, c) < 1e300 (not checked)
Vec3 support_point(const Shape &s, const Vec3 &d, double *h = nullptr);

// curvatures of the level set through a point with gradient g and Hessian H of
// any function of F (Goldman 2005, "Curvature formulas for implicit curves and surfaces", eqs.
// 4.1 and 4.2):
// K_M = (g^T H g - |g|^2 tr H) / (2 |g|^3), negative on convex bodies (sphere: -1/r);
// K_G = g^T adj(H) g / |g|^4 (sphere: 1/r^2). Both return 0 when g = 0.
double mean_curvature(const Vec3 &g, const Mat3 &H);
double gaussian_curvature(const Vec3 &g, const Mat3 &H);
// adjugate (transposed cofactors) of a symmetric 3x3 matrix: H adj(H) = det(H) I
Mat3 adjugate_symmetric(const Mat3 &H);

// ---------------------------------------------------------------------------

namespace detail {
  // Below this u = |x/a|^n2 + |y/b|^n2 the powers of u under- or overflow (u^(n1/n2 - 2),
  // 0 * inf, for n1 < n2): axis_band() evaluates the terms in x, y there (|x/a| up to 0.03
  // for n2 = 100), and exactly on the z axis the derivatives are the limits 0 (gradient) and
  // the single-axis Hessian n1 (n1-1) |x/a|^(n1-2) / a^2.
  static constexpr double AXIS_U = 1e-150;
  // below this f + 1 the point is the centre, where G is not differentiable
  static constexpr double CENTRE_H = 1e-200;
  // denominators of the exponents evaluated without std::pow
  static constexpr int ROOTS[] = {1, 2, 3, 4, 6, 8};

  // floor() and round() of x >= 0 by integer conversion (libm calls without SSE4.1); every
  // double from 2^52 up is whole
  inline double floor_nonnegative(double x)
  {
    return (x < 4503599627370496.0) ? static_cast<double>(static_cast<long long>(x)) : x;
  }
  inline bool is_whole(double e)
  {
    return (e >= 0.0) ? e == floor_nonnegative(e) : e == std::floor(e);
  }
  inline bool is_half(double e)
  {
    return is_whole(2.0 * e);
  }
  inline double sign(double x)
  {
    return (x > 0.0) ? 1.0 : ((x < 0.0) ? -1.0 : 0.0);
  }

  double ellipsoid(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess);
  template <bool WHOLE> double separable(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess);
  // RXY, RZ: the roots of pow_xy, pow_z when known at compile time (1 or 2), 0: any;
  // WXY, WZ >= 0: their wholes, RO > 0: root and WO whole of pow_outer, known as well
  template <int RXY, int RZ, int WXY = -1, int WZ = -1, int RO = 0, int WO = 0>
  double blended(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess);
  // lanes: N bodies at once, see blended_lanes(); HESS 1: every hess[k] is given, 0: none is,
  // -1: each as it comes
  template <int RXY, int RZ, int N, int WXY = -1, int WZ = -1, int RO = 0, int WO = 0,
            int HESS = -1>
  void blended_lanes(const Shape *const s[], const Vec3 *const x[], double h[], Vec3 *const grad[],
                     Mat3 *const hess[]);
  template <int HESS>
  void blended_pair(int blend, const Shape *const s[], const Vec3 *const x[], double h[],
                    Vec3 *const grad[], Mat3 *const hess[]);
  static constexpr int BLEND_4_3 = 10;    // blended<1, 1, 1, 2, 3, 4>: n2 - 2, n1 - 2, n1 / n2
  bool blended_path(const Shape &s);
  // shape_plus_one() of two bodies, interleaved when they take the same blended() instance
  void shape_plus_one_pair(const Shape &si, const Vec3 &xi, Vec3 *gi, Mat3 *Hi, double &hi,
                           const Shape &sj, const Vec3 &xj, Vec3 *gj, Mat3 *Hj, double &hj);
  // G and its derivatives from h = f + 1 and those of f (hess: hess f in, hess G out)
  double radial_from_shape(const Shape &s, double h, const Vec3 &g, Vec3 *grad, Mat3 *hess);
  // BOUND: upper bounds of the support functions through cbrt_fast() (see support_slack)
  template <int N, bool BOUND = false>
  void support_lanes(const Shape *const s[], const Vec3 d[], double h[]);
  // x^(1/3) to a relative error below CBRT_FAST_ERROR, one division, for x in [DBL_MIN, 1e300]
  double cbrt_fast(double x);
  double power_bound(double x, const Exponent &e);    // power() with cbrt_fast()
  double power_bound_error(const Exponent &e);        // its relative error bound
  double support_slack(const Shape &s);
  template <int R, int W = -1> double known_root_power(double x, const Exponent &e);
  int blend_variant(const Exponent &xy, const Exponent &z, const Exponent &outer);
  double shape_plus_one(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess);
  // f + 1 and its derivatives of the generic blended() instance where u <= AXIS_U off the z
  // axis; pz = |z/c|^(n1-2)
  double axis_band(const Shape &s, const Vec3 &x, double pz, Vec3 *grad, Mat3 *hess);
  double near_axis_lane(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess);
  // the generic instance out of line (std::pow and the near-axis test stay out of the callers)
  double blended_generic(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess);
  template <int HESS>
  void blended_generic_pair(const Shape *const s[], const Vec3 *const x[], double h[],
                            Vec3 *const grad[], Mat3 *const hess[]);
  double root_power(double x, const Exponent &e);    // power() for roots 6 and 0, not inlined
  void rotate_derivatives(const Mat3 &rot, const Vec3 &g, const Mat3 &H, Vec3 *grad, Mat3 *hess);
}    // namespace detail

/* ---------------------------------------------------------------------- */

// binary powering; the small powers of the fast paths spelled out with the same products
[[gnu::always_inline]] inline double ipow(double x, int k)
{
  switch (k) {
    case 0:
      return 1.0;
    case 1:
      return x;
    case 2:
      return x * x;
    case 3:
      return x * (x * x);
    case 4: {
      const double x2 = x * x;
      return x2 * x2;
    }
    case 6: {
      const double x2 = x * x;
      return x2 * (x2 * x2);
    }
    case 8: {
      const double x2 = x * x, x4 = x2 * x2;
      return x4 * x4;
    }
    default: {
      double r = 1.0;
      while (k > 0) {
        if (k & 1) r *= x;
        x *= x;
        k >>= 1;
      }
      return r;
    }
  }
}

/* ----------------------------------------------------------------------
   cube root without libm (glibc's cbrt calls frexp and ldexp, ~15 ns), without a
   division and with a short dependency chain (it sits on the solver's): x = 2^(3k+j) y
   with y = 2^j m, m in [1, 2), j in {0, 1, 2}; m lies within 2^-8 (relative) of the
   centre m_i of its interval of 2^-7, so with s = (m - m_i)/m_i (dm = m - m_i exact)
     cbrt(y) = r (1 + s)^(1/3),  r = cbrt(2^j m_i) = hi + lo from the table,
     (1 + s)^(1/3) = 1 + s q(s),  q the Taylor polynomial of degree 5 of
     ((1 + s)^(1/3) - 1)/s (the first term left out of s q, 374/19683 s^7, is below
     3e-19 for |s| <= 2^-8),
   q in Estrin's scheme. The root 2^k (hi + ((hi s) q + lo)) ends in one rounding, the
   terms before it are good to ~1e-18 (relative): within 0.51 ulp of the exact root
   (measured 0.50). The table (7 KB: hi, lo for each j and i, 1/m_i) is built at
   compile time in long double.
------------------------------------------------------------------------- */

namespace detail {
  static constexpr int CBRT_BITS = 7;    // mantissa bits indexing the table
  static constexpr int CBRT_SIZE = 1 << CBRT_BITS;

  struct CbrtEntry {
    double hi;    // cbrt(2^j m_i) rounded, m_i = 1 + (i + 1/2) / CBRT_SIZE
    double lo;    // cbrt(2^j m_i) - hi, rounded
  };
  struct CbrtTable {
    CbrtEntry entry[3][CBRT_SIZE];
    double inv_centre[CBRT_SIZE];    // 1 / m_i
  };

  constexpr long double cbrt_newton(long double z)    // z in [1, 8)
  {
    long double c = 1.5L;
    for (int it = 0; it < 40; ++it) c -= (c * c * c - z) / (3.0L * c * c);
    return c;
  }

  constexpr CbrtTable make_cbrt_table()
  {
    CbrtTable t{};
    for (int i = 0; i < CBRT_SIZE; ++i) {
      const long double centre = 1.0L + (i + 0.5L) / CBRT_SIZE;
      t.inv_centre[i] = static_cast<double>(1.0L / centre);
      for (int j = 0; j < 3; ++j) {
        const long double r = cbrt_newton(centre * static_cast<long double>(1 << j));
        const double hi = static_cast<double>(r);
        t.entry[j][i] = {hi, static_cast<double>(r - hi)};
      }
    }
    return t;
  }

  inline constexpr CbrtTable CBRT_TABLE = make_cbrt_table();

  inline double from_bits(std::uint64_t bits)
  {
    double d;
    std::memcpy(&d, &bits, sizeof(d));
    return d;
  }
}    // namespace detail

[[gnu::always_inline]] inline double cube_root(double x)
{
  using detail::CBRT_BITS;
  if (!(x >= 2.2250738585072014e-308 && x <= 1e300)) return std::cbrt(x);
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  // biased exponent + 2049 = E + 3072 = 3 (k + 1024) + j, for the unbiased exponent E
  const unsigned eo = static_cast<unsigned>(bits >> 52) + 2049u;
  // eo / 3 by multiplication (exact for every 32-bit eo): compilers may otherwise emit an
  // integer division (its remainder is j), 15-30 cycles on the cube root's critical path
  const unsigned k = static_cast<unsigned>((static_cast<std::uint64_t>(eo) * 0xAAAAAAABull) >> 33);
  const unsigned j = eo - 3u * k;
  const std::uint64_t mant = bits & 0x000FFFFFFFFFFFFFull;
  const unsigned i = static_cast<unsigned>(mant >> (52 - CBRT_BITS));
  const std::uint64_t one = 0x3FF0000000000000ull;
  const std::uint64_t centre_bits =
      (mant & ~((1ull << (52 - CBRT_BITS)) - 1)) | (1ull << (51 - CBRT_BITS)) | one;
  const double dm = detail::from_bits(mant | one) - detail::from_bits(centre_bits);    // exact
  const double scale = detail::from_bits(static_cast<std::uint64_t>(k - 1u) << 52);    // 2^k
  const detail::CbrtEntry &e = detail::CBRT_TABLE.entry[j][i];
  const double s = dm * detail::CBRT_TABLE.inv_centre[i];
  const double hi = e.hi * scale, lo = e.lo * scale;    // exact (powers of 2, no denormals)
  const double s2 = s * s;
  const double q = ((1.0 / 3.0) + s * (-1.0 / 9.0)) + s2 * ((5.0 / 81.0) + s * (-10.0 / 243.0)) +
      (s2 * s2) * ((22.0 / 729.0) + s * (-154.0 / 6561.0));
  return hi + ((hi * s) * q + lo);
}

/* ----------------------------------------------------------------------
   cube root to 2.1e-5 (relative; measured over every exponent residue mod 3 and the
   mantissas in steps of 2^-22): the bit-pattern start of the old cube root (3.2%) and
   one Halley step; for bounds only (support_lanes<N, true>)
------------------------------------------------------------------------- */

namespace detail {
  static constexpr double CBRT_FAST_ERROR = 2.5e-5;

  [[gnu::always_inline]] inline double cbrt_fast(double x)
  {
    if (!(x >= 2.2250738585072014e-308 && x <= 1e300)) return std::cbrt(x);
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof(bits));
    const double c = from_bits(bits / 3 + 0x2A9F7893782DA1CEull);
    const double c3 = c * c * c;
    return c * ((c3 + 2.0 * x) / (2.0 * c3 + x));    // the ratio first: no overflow
  }
}    // namespace detail

inline Exponent make_exponent(double e)
{
  for (int d : detail::ROOTS) {
    // round(e d); floor(x + 0.5) differs from it only where |e d - m| > 1e-13 anyway
    const double m = (e >= 0.0) ? detail::floor_nonnegative(e * d + 0.5) : std::round(e * d);
    if (m <= 64.0 && std::fabs(e * d - m) <= 1e-13 * std::max(1.0, m))
      return {d, static_cast<int>(m), e};
  }
  return {0, 0, e};
}

// the whole, square-root (2, 4, 8) and cube-root cases inline at every call (most calls of
// the fast paths: an out-of-line call also spills every live SSE register), sixth roots and
// std::pow out of line (noinline), so that power() stays small enough to be inlined everywhere
[[gnu::always_inline]] inline double power(double x, const Exponent &e)
{
  if (e.root == 3) return ipow(cube_root(x), e.whole);
  if (e.root == 0 || e.root == 6) return detail::root_power(x, e);
  double root = x;    // roots 1, 2, 4, 8: nested square roots
  if (e.root >= 2) root = std::sqrt(root);
  if (e.root >= 4) root = std::sqrt(root);
  if (e.root == 8) root = std::sqrt(root);
  return ipow(root, e.whole);
}

[[gnu::noinline]] inline double detail::root_power(double x, const Exponent &e)
{
  if (e.root == 6) return ipow(cube_root(std::sqrt(x)), e.whole);
  return std::pow(x, e.value);
}

/* ----------------------------------------------------------------------
   bound_radius: x^2 + y^2 on the superellipse |x/a|^n + |y/b|^n = 1 is at most
   min(a^2 + b^2, max(a,b)^2 2^(1-2/n)) (power-mean inequality, n >= 2); the same
   bound nests for z. Exact for ellipsoids and for spheres/cubes with a = b = c.
------------------------------------------------------------------------- */

inline Shape make_shape(double a, double b, double c, double n1, double n2, bool full)
{
  Shape s;
  s.half = Vec3(a, b, c);
  s.n1 = n1;
  s.n2 = n2;
  s.inv_half = s.half.cwiseInverse();
  s.inv_half_sq = s.inv_half.cwiseProduct(s.inv_half);
  s.avg_radius = (a + b + c) / 3.0;
  s.aspect = s.half.maxCoeff() / s.half.minCoeff();
  s.solver_scale = std::min(s.avg_radius, ELONGATED * s.half.minCoeff());

  s.bound_radius = std::numeric_limits<double>::quiet_NaN();
  if (full) {
    const double ab = std::max(a, b);
    const double rxy_sq = std::min(a * a + b * b, ab * ab * std::pow(2.0, 1.0 - 2.0 / n2));
    const double rmax_sq = std::max(rxy_sq, c * c);
    s.bound_radius = std::sqrt(std::min(rxy_sq + c * c, rmax_sq * std::pow(2.0, 1.0 - 2.0 / n1)));
  }

  s.pow_z = make_exponent(n1 - 2.0);
  s.pow_radial = make_exponent(1.0 / n1);
  if (full || n1 != n2) {
    s.pow_xy = make_exponent(n2 - 2.0);
    s.pow_outer = make_exponent(n1 / n2);
  } else {    // the paths of n1 = n2 (ellipsoid, separable) use pow_z only: no search
    s.pow_xy = {0, 0, n2 - 2.0};
    s.pow_outer = {0, 0, n1 / n2};
  }
  const double q1 = n1 / (n1 - 1.0), q2 = n2 / (n2 - 1.0);
  if (full) {
    s.dual_xy = make_exponent(q2);
    s.dual_xy_inv = make_exponent(1.0 / q2);
    s.dual_z = make_exponent(q1);
    s.dual_z_inv = make_exponent(1.0 / q1);
    s.support_xy = make_exponent(1.0 / (n2 - 1.0));
    s.support_z = make_exponent(1.0 / (n1 - 1.0));
  } else {    // std::pow throughout: as exact, no strategy search
    s.dual_xy = {0, 0, q2};
    s.dual_xy_inv = {0, 0, 1.0 / q2};
    s.dual_z = {0, 0, q1};
    s.dual_z_inv = {0, 0, 1.0 / q1};
    s.support_xy = {0, 0, 1.0 / (n2 - 1.0)};
    s.support_z = {0, 0, 1.0 / (n1 - 1.0)};
  }

  // n2 > 10: the generic instance, whose terms in x, y stay exact near the z axis
  s.blend = (n2 > 10.0) ? -1 : detail::blend_variant(s.pow_xy, s.pow_z, s.pow_outer);
  const bool simple1 = detail::is_half(n1), simple2 = detail::is_half(n2);
  if (n1 == 2.0 && n2 == 2.0)
    s.kind = ShapeKind::ELLIPSOID;
  else if (n1 == n2 && detail::is_whole(n1) && s.pow_z.root == 1)    // n - 2 <= 64: ipow()
    s.kind = ShapeKind::EQUAL_INTEGER;
  else if (n1 == n2)
    s.kind = ShapeKind::EQUAL;
  else if (simple1 && simple2)
    s.kind = ShapeKind::INTEGER;
  else
    s.kind = ShapeKind::GENERAL;
  s.support_slack = detail::support_slack(s);
  s.roundoff = 16.0 * std::numeric_limits<double>::epsilon() * std::max(n1, n2);
  s.corner = full ? support_point(s, Vec3::Ones())
                  : Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
  return s;
}

/* ---------------------------------------------------------------------- */

inline double detail::ellipsoid(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess)
{
  const Vec3 xs = x.cwiseProduct(s.inv_half_sq);
  if (grad) *grad = 2.0 * xs;
  if (hess) *hess = (2.0 * s.inv_half_sq).asDiagonal();
  return x.dot(xs);
}

/* ----------------------------------------------------------------------
   n1 = n2 = n: f + 1 = sum_k |x_k / a_k|^n. With P = |x_k/a_k|^(n-2):
   df/dx_k = n P x_k / a_k^2, d2f/dx_k^2 = n (n-1) P / a_k^2, no cross terms.
------------------------------------------------------------------------- */

template <bool WHOLE>
inline double detail::separable(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess)
{
  const double n = s.n1;
  double h = 0.0;
  Vec3 p;
  for (int k = 0; k < 3; ++k) {
    const double xk = std::fabs(x[k]) * s.inv_half[k];
    p[k] = WHOLE ? ipow(xk, s.pow_z.whole) : power(xk, s.pow_z);
    h += p[k] * xk * xk;
  }
  if (grad) *grad = n * p.cwiseProduct(x).cwiseProduct(s.inv_half_sq);
  if (hess) *hess = (n * (n - 1.0) * p.cwiseProduct(s.inv_half_sq)).asDiagonal();
  return h;
}

/* ----------------------------------------------------------------------
   general n1 != n2. With X = |x/a|, Px = X^(n2-2), p = Px X^2 (same for y),
   u = p + q, w = u^(n1/n2), w1 = w/u, w2 = w1/u, Pz = |z/c|^(n1-2), and
   ex = Px x / a^2 (= X^(n2-1) sign(x) / a):
     f + 1     = w + Pz (z/c)^2
     df/dx     = n1 w1 ex
     d2f/dx2   = n1 [ (n1 - n2) w2 ex^2 + (n2 - 1) w1 Px / a^2 ]
     d2f/dxdy  = n1 (n1 - n2) w2 ex ey
     d2f/dz2   = n1 (n1 - 1) Pz / c^2
------------------------------------------------------------------------- */

// power() with the root known at compile time (R = 1, 2), the same products; R = 0: power();
// W >= 0: the whole known too (e.whole = W)
template <int R, int W>
[[gnu::always_inline]] inline double detail::known_root_power(double x, const Exponent &e)
{
  const int whole = (W >= 0) ? W : e.whole;
  if (R == 1) return ipow(x, whole);
  if (R == 2) return ipow(std::sqrt(x), whole);
  return power(x, e);
}

// the blended() instance for these exponents: BLEND_4_3, else 3 RXY + RZ with roots 1 or 2,
// else -1 (any)
inline int detail::blend_variant(const Exponent &xy, const Exponent &z, const Exponent &outer)
{
  if (xy.root == 1 && xy.whole == 1 && z.root == 1 && z.whole == 2 && outer.root == 3 &&
      outer.whole == 4)
    return BLEND_4_3;
  const bool known = (xy.root == 1 || xy.root == 2) && (z.root == 1 || z.root == 2);
  return known ? 3 * xy.root + z.root : -1;
}

/* ----------------------------------------------------------------------
   blended() of N bodies (N = 1, 2) at once: each statement for all bodies before
   the next, so that their independent chains of roots and divisions overlap in
   the processor; lane k computes exactly what blended() computes for body k
------------------------------------------------------------------------- */

template <int RXY, int RZ, int N, int WXY, int WZ, int RO, int WO, int HESS>
[[gnu::always_inline]] inline void detail::blended_lanes(const Shape *const s[],
                                                         const Vec3 *const x[], double h[],
                                                         Vec3 *const grad[], Mat3 *const hess[])
{
  auto hessian = [hess](int k) {
    return (HESS < 0) ? hess[k] != nullptr : HESS > 0;
  };
  double X[N], Y[N], Z[N], px[N], py[N], pz[N], u[N], w[N];
  for (int k = 0; k < N; ++k) {
    X[k] = std::fabs((*x[k])[0]) * s[k]->inv_half[0];
    Y[k] = std::fabs((*x[k])[1]) * s[k]->inv_half[1];
    Z[k] = std::fabs((*x[k])[2]) * s[k]->inv_half[2];
  }
  for (int k = 0; k < N; ++k) {
    px[k] = known_root_power<RXY, WXY>(X[k], s[k]->pow_xy);
    py[k] = known_root_power<RXY, WXY>(Y[k], s[k]->pow_xy);
    pz[k] = known_root_power<RZ, WZ>(Z[k], s[k]->pow_z);
    u[k] = px[k] * X[k] * X[k] + py[k] * Y[k] * Y[k];
  }
  // the generic instance (BAND), u <= AXIS_U in a lane (near or on the z axis, rare): each lane
  // by itself, out of line. The fixed instances (n2 <= 10, where that is |x/a| < 1e-15) take
  // the point to lie on the axis there
  constexpr bool BAND = (RXY == 0 && RZ == 0);
  if (BAND) {
    bool near_axis = false;
    for (int k = 0; k < N; ++k) near_axis |= u[k] <= AXIS_U;
    if (near_axis) {
      for (int k = 0; k < N; ++k)
        h[k] = near_axis_lane(*s[k], *x[k], grad[k], hessian(k) ? hess[k] : nullptr);
      return;
    }
  }
  // w = u^e and w1 = u^(e-1): with e = m/d (d = 2, 3; m >= d) both powers of the same root
  // (r^m, r^(m-d)), and w2 = w1 (1/u) of the Hessian: no division after the root (1/u is
  // issued beside it)
  double inv_u[N];
  for (int k = 0; k < N; ++k) inv_u[k] = (hessian(k) && u[k] > AXIS_U) ? 1.0 / u[k] : 0.0;
  double w1[N];
  for (int k = 0; k < N; ++k) {
    const Exponent &e = s[k]->pow_outer;
    const int root = (RO > 0) ? RO : e.root, whole = (RO > 0) ? WO : e.whole;
    if ((root == 2 || root == 3) && whole >= root) {
      const double r = (root == 2) ? std::sqrt(u[k]) : cube_root(u[k]);
      w[k] = ipow(r, whole);
      w1[k] = ipow(r, whole - root);
    } else {
      w[k] = power(u[k], e);
      w1[k] = -1.0;    // w / u, where needed
    }
  }
  for (int k = 0; k < N; ++k) {
    h[k] = w[k] + pz[k] * Z[k] * Z[k];
    if (!grad[k] && !hessian(k)) continue;

    const Shape &sk = *s[k];
    const Vec3 &xk = *x[k];
    const double n1 = sk.n1, n2 = sk.n2;
    const bool on_axis = !BAND && u[k] <= AXIS_U;
    const double wu = on_axis ? 0.0 : ((w1[k] < 0.0) ? w[k] / u[k] : w1[k]);
    const double ex = px[k] * xk[0] * sk.inv_half_sq[0];
    const double ey = py[k] * xk[1] * sk.inv_half_sq[1];
    if (grad[k])
      *grad[k] = Vec3(n1 * wu * ex, n1 * wu * ey, n1 * pz[k] * xk[2] * sk.inv_half_sq[2]);
    if (hessian(k)) {
      Mat3 &H = *hess[k];
      H.setZero();
      if (on_axis) {
        const double axis = (n1 == 2.0) ? 2.0 : 0.0;    // n1 (n1-1) 0^(n1-2)
        H(0, 0) = axis * sk.inv_half_sq[0];
        H(1, 1) = axis * sk.inv_half_sq[1];
      } else {
        const double cross = n1 * (n1 - n2) * (wu * inv_u[k]);
        H(0, 0) = cross * ex * ex + n1 * (n2 - 1.0) * wu * px[k] * sk.inv_half_sq[0];
        H(1, 1) = cross * ey * ey + n1 * (n2 - 1.0) * wu * py[k] * sk.inv_half_sq[1];
        H(0, 1) = H(1, 0) = cross * ex * ey;
      }
      H(2, 2) = n1 * (n1 - 1.0) * pz[k] * sk.inv_half_sq[2];
    }
  }
}

/* ----------------------------------------------------------------------
   u <= AXIS_U off the z axis (n2 large, n1 < n2: u^e and u^(e-1) lose the x, y terms
   there, u^(e-2) overflows): with M = max(X, Y) > 0, s = X/M, t = Y/M, v = s^n2 + t^n2
   in [1, 2] (u = M^n2 v) each term is a power of M (n1 - 2 >= 0) times powers of s, t, v,
   none of which under- or overflows:
     w         = M^n1 v^e
     df/dx     = n1 M^(n1-1) v^(e-1) s^(n2-1) sign(x) / a
     d2f/dx2   = n1 M^(n1-2) [ (n1 - n2) v^(e-2) s^(2 n2 - 2) + (n2 - 1) v^(e-1) s^(n2-2) ] / a^2
     d2f/dxdy  = n1 (n1 - n2) M^(n1-2) v^(e-2) s^(n2-1) t^(n2-1) sign(x) sign(y) / (a b)
   (e = n1/n2), the z terms as in blended(); std::pow throughout (a rare path)
------------------------------------------------------------------------- */

[[gnu::noinline, gnu::cold]] inline double detail::axis_band(const Shape &s, const Vec3 &x,
                                                             double pz, Vec3 *grad, Mat3 *hess)
{
  using std::pow;
  const double n1 = s.n1, n2 = s.n2, e = n1 / n2;
  const double X = std::fabs(x[0]) * s.inv_half[0], Y = std::fabs(x[1]) * s.inv_half[1];
  const double Z = std::fabs(x[2]) * s.inv_half[2];
  const double M = std::max(X, Y), sx = X / M, ty = Y / M;
  const double v = pow(sx, n2) + pow(ty, n2);
  const double h = pow(M, n1) * pow(v, e) + pz * Z * Z;
  if (grad) {
    const double d = n1 * pow(M, n1 - 1.0) * pow(v, e - 1.0);
    const double gx = d * pow(sx, n2 - 1.0) * sign(x[0]) * s.inv_half[0];
    const double gy = d * pow(ty, n2 - 1.0) * sign(x[1]) * s.inv_half[1];
    *grad = Vec3(gx, gy, n1 * pz * x[2] * s.inv_half_sq[2]);
  }
  if (hess) {
    Mat3 &H = *hess;
    H.setZero();
    const double m2 = n1 * pow(M, n1 - 2.0), v1 = pow(v, e - 1.0), v2 = pow(v, e - 2.0);
    H(0, 0) = m2 *
        ((n1 - n2) * v2 * pow(sx, 2.0 * n2 - 2.0) + (n2 - 1.0) * v1 * pow(sx, n2 - 2.0)) *
        s.inv_half_sq[0];
    H(1, 1) = m2 *
        ((n1 - n2) * v2 * pow(ty, 2.0 * n2 - 2.0) + (n2 - 1.0) * v1 * pow(ty, n2 - 2.0)) *
        s.inv_half_sq[1];
    H(0, 1) = H(1, 0) = m2 * (n1 - n2) * v2 * pow(sx, n2 - 1.0) * pow(ty, n2 - 1.0) * sign(x[0]) *
        sign(x[1]) * s.inv_half[0] * s.inv_half[1];
    H(2, 2) = n1 * (n1 - 1.0) * pz * s.inv_half_sq[2];
  }
  return h;
}

// a lane of the generic instance with u <= AXIS_U, or beside one: that instance (the same
// values) above AXIS_U, axis_band() below it, exactly on the z axis the limits
[[gnu::noinline, gnu::cold]] inline double detail::near_axis_lane(const Shape &s, const Vec3 &x,
                                                                  Vec3 *grad, Mat3 *hess)
{
  const double X = std::fabs(x[0]) * s.inv_half[0], Y = std::fabs(x[1]) * s.inv_half[1];
  const double Z = std::fabs(x[2]) * s.inv_half[2];
  const double px = power(X, s.pow_xy), py = power(Y, s.pow_xy), pz = power(Z, s.pow_z);
  const double u = px * X * X + py * Y * Y;
  if (u > AXIS_U) return blended<0, 0>(s, x, grad, hess);
  if (X + Y > 0.0) return axis_band(s, x, pz, grad, hess);
  const double n1 = s.n1;
  if (grad) {
    const double ex = px * x[0] * s.inv_half_sq[0], ey = py * x[1] * s.inv_half_sq[1];
    *grad = Vec3(n1 * 0.0 * ex, n1 * 0.0 * ey, n1 * pz * x[2] * s.inv_half_sq[2]);
  }
  if (hess) {
    Mat3 &H = *hess;
    H.setZero();
    const double axis = (n1 == 2.0) ? 2.0 : 0.0;    // n1 (n1-1) 0^(n1-2)
    H(0, 0) = axis * s.inv_half_sq[0];
    H(1, 1) = axis * s.inv_half_sq[1];
    H(2, 2) = n1 * (n1 - 1.0) * pz * s.inv_half_sq[2];
  }
  return pz * Z * Z;
}

template <int RXY, int RZ, int WXY, int WZ, int RO, int WO>
inline double detail::blended(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess)
{
  const Shape *const sp[1] = {&s};
  const Vec3 *const xp[1] = {&x};
  Vec3 *const gp[1] = {grad};
  Mat3 *const hp[1] = {hess};
  double h[1];
  blended_lanes<RXY, RZ, 1, WXY, WZ, RO, WO>(sp, xp, h, gp, hp);
  return h[0];
}

[[gnu::noinline]] inline double detail::blended_generic(const Shape &s, const Vec3 &x, Vec3 *grad,
                                                        Mat3 *hess)
{
  return blended<0, 0>(s, x, grad, hess);
}

template <int HESS>
[[gnu::noinline]] inline void detail::blended_generic_pair(const Shape *const s[],
                                                           const Vec3 *const x[], double h[],
                                                           Vec3 *const grad[], Mat3 *const hess[])
{
  blended_lanes<0, 0, 2, -1, -1, 0, 0, HESS>(s, x, h, grad, hess);
}

/* ---------------------------------------------------------------------- */

inline double detail::shape_plus_one(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess)
{
  switch (s.kind) {
    case ShapeKind::ELLIPSOID:
      return ellipsoid(s, x, grad, hess);
    case ShapeKind::EQUAL_INTEGER:
      return separable<true>(s, x, grad, hess);
    case ShapeKind::EQUAL:
      return separable<false>(s, x, grad, hess);
    default:
      switch (s.blend) {
        case 4:
          return blended<1, 1>(s, x, grad, hess);
        case 5:
          return blended<1, 2>(s, x, grad, hess);
        case 7:
          return blended<2, 1>(s, x, grad, hess);
        case 8:
          return blended<2, 2>(s, x, grad, hess);
        case BLEND_4_3:
          return blended<1, 1, 1, 2, 3, 4>(s, x, grad, hess);
        default:
          return blended_generic(s, x, grad, hess);
      }
  }
}

inline bool detail::blended_path(const Shape &s)
{
  return s.kind == ShapeKind::INTEGER || s.kind == ShapeKind::GENERAL;
}

template <int HESS>
[[gnu::always_inline]] inline void detail::blended_pair(int blend, const Shape *const sp[],
                                                        const Vec3 *const xp[], double h[],
                                                        Vec3 *const gp[], Mat3 *const hp[])
{
  switch (blend) {
    case 4:
      blended_lanes<1, 1, 2, -1, -1, 0, 0, HESS>(sp, xp, h, gp, hp);
      break;
    case 5:
      blended_lanes<1, 2, 2, -1, -1, 0, 0, HESS>(sp, xp, h, gp, hp);
      break;
    case 7:
      blended_lanes<2, 1, 2, -1, -1, 0, 0, HESS>(sp, xp, h, gp, hp);
      break;
    case 8:
      blended_lanes<2, 2, 2, -1, -1, 0, 0, HESS>(sp, xp, h, gp, hp);
      break;
    case BLEND_4_3:
      blended_lanes<1, 1, 2, 1, 2, 3, 4, HESS>(sp, xp, h, gp, hp);
      break;
    default:
      blended_generic_pair<HESS>(sp, xp, h, gp, hp);
  }
}

// the Hessians of both bodies or of neither (every solver and search evaluation): the lanes,
// without a test of them per body; of one body only: each body alone (the same values)
[[gnu::noinline]] inline void detail::shape_plus_one_pair(const Shape &si, const Vec3 &xi, Vec3 *gi,
                                                          Mat3 *Hi, double &hi, const Shape &sj,
                                                          const Vec3 &xj, Vec3 *gj, Mat3 *Hj,
                                                          double &hj)
{
  if (blended_path(si) && blended_path(sj) && si.blend == sj.blend && !Hi == !Hj) {
    const Shape *const sp[2] = {&si, &sj};
    const Vec3 *const xp[2] = {&xi, &xj};
    Vec3 *const gp[2] = {gi, gj};
    Mat3 *const hp[2] = {Hi, Hj};
    double h[2];
    if (Hi)
      blended_pair<1>(si.blend, sp, xp, h, gp, hp);
    else
      blended_pair<0>(si.blend, sp, xp, h, gp, hp);
    hi = h[0];
    hj = h[1];
    return;
  }
  hi = shape_plus_one(si, xi, gi, Hi);
  hj = shape_plus_one(sj, xj, gj, Hj);
}

inline double shape_local(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess)
{
  return detail::shape_plus_one(s, x, grad, hess) - 1.0;
}

/* ----------------------------------------------------------------------
   support: the gauge is the nested norm || ( ||(x/a, y/b)||_n2, z/c ) ||_n1, whose
   dual norm (Hoelder, conjugate exponents q = n/(n-1), nested the same way) is the
   support function; n1 = n2 collapses to one q-norm, ellipsoids to a 2-norm
------------------------------------------------------------------------- */

// N bodies at once (N = 1, 2) of the same kind, interleaved as in blended_lanes()
template <int N, bool BOUND>
[[gnu::always_inline]] inline void detail::support_lanes(const Shape *const s[], const Vec3 d[],
                                                         double h[])
{
  const auto pw = [](double x, const Exponent &e) __attribute__((always_inline))
  {
    return BOUND ? power_bound(x, e) : power(x, e);
  };
  Vec3 e[N];
  for (int k = 0; k < N; ++k) e[k] = s[k]->half.cwiseProduct(d[k]).cwiseAbs();
  switch (s[0]->kind) {
    case ShapeKind::ELLIPSOID:
      for (int k = 0; k < N; ++k) h[k] = e[k].norm();
      return;
    case ShapeKind::EQUAL_INTEGER:
    case ShapeKind::EQUAL: {
      double sum[N];
      for (int k = 0; k < N; ++k) {
        const Exponent &q = s[k]->dual_z;
        sum[k] = pw(e[k][0], q) + pw(e[k][1], q) + pw(e[k][2], q);
      }
      for (int k = 0; k < N; ++k) h[k] = pw(sum[k], s[k]->dual_z_inv);
      break;
    }
    default: {
      double sxy[N], xy[N], z[N], sum[N];
      for (int k = 0; k < N; ++k) {
        sxy[k] = pw(e[k][0], s[k]->dual_xy) + pw(e[k][1], s[k]->dual_xy);
        z[k] = pw(e[k][2], s[k]->dual_z);
      }
      for (int k = 0; k < N; ++k) xy[k] = pw(sxy[k], s[k]->dual_xy_inv);
      for (int k = 0; k < N; ++k) sum[k] = pw(xy[k], s[k]->dual_z) + z[k];
      for (int k = 0; k < N; ++k) h[k] = pw(sum[k], s[k]->dual_z_inv);
    }
  }
  if (BOUND)
    for (int k = 0; k < N; ++k) h[k] *= 1.0 + s[k]->support_slack;
}

// power() with cbrt_fast() for the cube and sixth roots
[[gnu::always_inline]] inline double detail::power_bound(double x, const Exponent &e)
{
  if (e.root == 3) return ipow(cbrt_fast(x), e.whole);
  if (e.root == 6) return ipow(cbrt_fast(std::sqrt(x)), e.whole);
  return power(x, e);
}

// first order in the root's error, with 1e-15 per multiplication for the rounding
inline double detail::power_bound_error(const Exponent &e)
{
  const double rounding = 1e-15 * (1.0 + std::abs(e.whole));
  return (e.root == 3 || e.root == 6) ? std::abs(e.whole) * CBRT_FAST_ERROR + rounding : rounding;
}

// relative error bound of support_lanes<N, true> before its slack: each power adds its own
// error to e times that of its argument; sums of positive terms keep the largest (twice
// the first-order bound covers the higher orders)
inline double detail::support_slack(const Shape &s)
{
  const auto err = [](double arg, const Exponent &e) {
    return e.value * arg + power_bound_error(e);
  };
  double bound;
  switch (s.kind) {
    case ShapeKind::ELLIPSOID:
      return 0.0;
    case ShapeKind::EQUAL_INTEGER:
    case ShapeKind::EQUAL:
      bound = err(err(0.0, s.dual_z), s.dual_z_inv);
      break;
    default: {
      const double xy = err(err(0.0, s.dual_xy), s.dual_xy_inv);
      const double sum = std::max(err(xy, s.dual_z), err(0.0, s.dual_z));
      bound = err(sum, s.dual_z_inv);
    }
  }
  return 2.0 * bound + 1e-14;
}

inline double support_function(const Shape &s, const Vec3 &d)
{
  const Shape *const sp[1] = {&s};
  double h[1];
  detail::support_lanes<1>(sp, &d, h);
  return h[0];
}

/* ----------------------------------------------------------------------
   support point: with e = (a |d_x|, b |d_y|, c |d_z|), p = 1/(n-1) = q - 1 and the nested
   norms N = ||(e_x, e_y)||_q2, h = ||(N, e_z)||_q1 of support_function(), grad h is
     x = a sgn(d_x) (N/h)^p1 (e_x/N)^p2,  y likewise,  z = c sgn(d_z) (e_z/h)^p1
   (on the surface: (x/a)^n2 + (y/b)^n2 = (N/h)^(q1 n2/n1), so f = (N/h)^q1 + (e_z/h)^q1 - 1
   = 0). Each norm is taken relative to its larger argument (ratios in [0, 1], one of them 1):
   with P = ratio^p, ratio^q = P ratio, so that no power under- or overflows where its term
   matters and a zero ratio gives 0 (no 0 * inf on the axes): for ||(u, v)||_q = t s^(1/q),
   t = max(u, v), s = (u/t)^q + (v/t)^q in [1, 2], (u/norm)^p = P_u s^(1/q) / s.
------------------------------------------------------------------------- */

inline Vec3 support_point(const Shape &s, const Vec3 &d, double *h)
{
  const Vec3 e = s.half.cwiseProduct(d).cwiseAbs();
  // ratio^p, exactly 1 for the larger argument of a norm
  const auto pw = [](double ratio, const Exponent &p) __attribute__((always_inline))
  {
    return (ratio == 1.0) ? 1.0 : power(ratio, p);
  };
  Vec3 r;    // |x_k| / a_k
  double value = 0.0;
  switch (s.kind) {
    case ShapeKind::ELLIPSOID: {
      const double t = e.maxCoeff();
      if (!(t > 0.0)) {
        r.setZero();
        break;
      }
      const Vec3 ratio = e * (1.0 / t);
      const double root = ratio.norm();
      value = t * root;
      r = ratio * (1.0 / root);
      break;
    }
    case ShapeKind::EQUAL_INTEGER:
    case ShapeKind::EQUAL: {
      const double t = e.maxCoeff();
      if (!(t > 0.0)) {
        r.setZero();
        break;
      }
      Vec3 P;
      double sum = 0.0;
      const double inv_t = 1.0 / t;
      for (int k = 0; k < 3; ++k) {
        const double ratio = e[k] * inv_t;
        P[k] = pw(ratio, s.support_z);
        sum += P[k] * ratio;
      }
      const double root = power(sum, s.dual_z_inv);
      value = t * root;
      r = P * (root / sum);
      break;
    }
    default: {
      // inner norm N of (e_x, e_y), then h of (N, e_z)
      const double t = std::max(e[0], e[1]);
      double Px = 0.0, Py = 0.0, inner = 0.0, N = 0.0;
      if (t > 0.0) {
        const double inv_t = 1.0 / t, ax = e[0] * inv_t, ay = e[1] * inv_t;
        Px = pw(ax, s.support_xy);
        Py = pw(ay, s.support_xy);
        const double sum = Px * ax + Py * ay;
        const double root = power(sum, s.dual_xy_inv);
        N = t * root;
        inner = root / sum;    // (e_x/N)^p2 = Px inner
      }
      const double T = std::max(N, e[2]);
      if (!(T > 0.0)) {
        r.setZero();
        break;
      }
      const double inv_T = 1.0 / T, gN = N * inv_T, gz = e[2] * inv_T;
      const double PN = pw(gN, s.support_z), Pz = pw(gz, s.support_z);
      const double sum = PN * gN + Pz * gz;
      const double root = power(sum, s.dual_z_inv);
      value = T * root;
      const double outer = root / sum;    // (N/h)^p1 = PN outer, (e_z/h)^p1 = Pz outer
      r = Vec3(PN * outer * Px * inner, PN * outer * Py * inner, Pz * outer);
    }
  }
  if (h) *h = value;
  return Vec3(std::copysign(s.half[0] * r[0], d[0]), std::copysign(s.half[1] * r[1], d[1]),
              std::copysign(s.half[2] * r[2], d[2]));
}

/* ----------------------------------------------------------------------
   G = h^(1/n1) - 1 with h = f + 1:
   grad G = (G+1)/(n1 h) grad f,
   hess G = (G+1)/(n1 h) [ hess f + (1/n1 - 1)/h grad f grad f^T ]
------------------------------------------------------------------------- */

inline double radial_local(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess)
{
  Vec3 g;
  const double h = detail::shape_plus_one(s, x, (grad || hess) ? &g : nullptr, hess);
  return detail::radial_from_shape(s, h, g, grad, hess);
}

inline double detail::radial_from_shape(const Shape &s, double h, const Vec3 &g, Vec3 *grad,
                                        Mat3 *hess)
{
  if (h <= detail::CENTRE_H) {
    if (grad) grad->setZero();
    if (hess) hess->setZero();
    return power(std::max(h, 0.0), s.pow_radial) - 1.0;
  }
  const double gauge = power(h, s.pow_radial);
  const double scale = gauge / (s.n1 * h);
  if (hess) *hess = scale * (*hess + ((1.0 / s.n1 - 1.0) / h) * (g * g.transpose()));
  if (grad) *grad = scale * g;
  return gauge - 1.0;
}

/* ---------------------------------------------------------------------- */

inline void detail::rotate_derivatives(const Mat3 &rot, const Vec3 &g, const Mat3 &H, Vec3 *grad,
                                       Mat3 *hess)
{
  if (grad) *grad = rot * g;
  if (hess) *hess = rot * H * rot.transpose();
}

/* ---------------------------------------------------------------------- */

inline double mean_curvature(const Vec3 &g, const Mat3 &H)
{
  const double gg = g.squaredNorm();
  if (gg == 0.0) return 0.0;
  return (g.dot(H * g) - gg * H.trace()) / (2.0 * gg * std::sqrt(gg));
}

inline Mat3 adjugate_symmetric(const Mat3 &H)
{
  Mat3 adj;
  adj(0, 0) = H(1, 1) * H(2, 2) - H(1, 2) * H(1, 2);
  adj(1, 1) = H(0, 0) * H(2, 2) - H(0, 2) * H(0, 2);
  adj(2, 2) = H(0, 0) * H(1, 1) - H(0, 1) * H(0, 1);
  adj(0, 1) = adj(1, 0) = H(0, 2) * H(1, 2) - H(0, 1) * H(2, 2);
  adj(0, 2) = adj(2, 0) = H(0, 1) * H(1, 2) - H(0, 2) * H(1, 1);
  adj(1, 2) = adj(2, 1) = H(0, 1) * H(0, 2) - H(0, 0) * H(1, 2);
  return adj;
}

inline double gaussian_curvature(const Vec3 &g, const Mat3 &H)
{
  const double gg = g.squaredNorm();
  if (gg == 0.0) return 0.0;
  return g.dot(adjugate_symmetric(H) * g) / (gg * gg);
}

}    // namespace SuperEllipsoid

#endif
