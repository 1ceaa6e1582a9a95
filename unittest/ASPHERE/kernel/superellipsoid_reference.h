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
   Kernel functions that only the tests and benchmarks use: reference paths
   (every power through std::pow, shape functions in the space frame), the
   plain bounding-sphere test and the separating-plane rejection on their
   own, and zeroing a pair's or a wall's cache. The pair style and the wall
   fixes do these inside the kernel's entry points.
------------------------------------------------------------------------- */

#ifndef LMP_SUPERELLIPSOID_REFERENCE_H
#define LMP_SUPERELLIPSOID_REFERENCE_H

#include "superellipsoid_contact.h"
#include "superellipsoid_protocol.h"
#include "superellipsoid_shape.h"

#include <algorithm>
#include <cmath>

namespace SuperEllipsoid {

inline bool bounding_spheres_overlap(const Vec3 &xi, double ri, const Vec3 &xj, double rj)
{
  const double rsum = ri + rj;
  return (xj - xi).squaredNorm() <= rsum * rsum;
}

// true if the plane through guess.point normal to grad F_i there separates the bodies,
// judged by their exact support functions (so never for touching bodies; 1e-12 relative
// margin for round-off): a cheap rejection, before solve_contact(), of a pair that was
// separated at its last solve. False when undecided: invalid guess, guess inside body i.
inline bool separated_at_guess(const Body &bi, const Body &bj, const ContactGuess &guess)
{
  if (!guess.valid || !detail::finite(guess.point)) return false;
  Vec3 g;
  // inside body i: the pair most likely touches, do not spend the support functions
  if (!(shape_local(*bi.shape, bi.rot.transpose() * (guess.point - bi.center), &g, nullptr) >= 0.0))
    return false;
  const double len = g.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return false;
  return detail::plane_separates(bi, bj, bi.rot * (g / len));
}

// shape_local() through std::pow for every power, the textbook derivatives: the reference path
// of the tests
inline double shape_local_general(const Shape &s, const Vec3 &x, Vec3 *grad, Mat3 *hess)
{
  using std::pow;
  const double n1 = s.n1, n2 = s.n2, a = s.half[0], b = s.half[1], c = s.half[2];
  const double X = std::fabs(x[0]) / a, Y = std::fabs(x[1]) / b, Z = std::fabs(x[2]) / c;
  const double sx = detail::sign(x[0]), sy = detail::sign(x[1]), sz = detail::sign(x[2]);
  const double u = pow(X, n2) + pow(Y, n2);
  const bool on_axis = u <= detail::AXIS_U;
  if (on_axis && X + Y > 0.0) return detail::axis_band(s, x, pow(Z, n1 - 2.0), grad, hess) - 1.0;
  const double f = pow(u, n1 / n2) + pow(Z, n1) - 1.0;

  if (grad) {
    const double du = on_axis ? 0.0 : n1 * pow(u, n1 / n2 - 1.0);
    (*grad)[0] = du * pow(X, n2 - 1.0) * sx / a;
    (*grad)[1] = du * pow(Y, n2 - 1.0) * sy / b;
    (*grad)[2] = n1 * pow(Z, n1 - 1.0) * sz / c;
  }
  if (hess) {
    Mat3 &H = *hess;
    H.setZero();
    if (on_axis) {
      H(0, 0) = n1 * (n1 - 1.0) * pow(X, n1 - 2.0) / (a * a);
      H(1, 1) = n1 * (n1 - 1.0) * pow(Y, n1 - 2.0) / (b * b);
    } else {
      const double d1 = pow(u, n1 / n2 - 1.0), d2 = (n1 / n2 - 1.0) * n2 * pow(u, n1 / n2 - 2.0);
      H(0, 0) = n1 / (a * a) * (d2 * pow(X, 2.0 * n2 - 2.0) + d1 * (n2 - 1.0) * pow(X, n2 - 2.0));
      H(1, 1) = n1 / (b * b) * (d2 * pow(Y, 2.0 * n2 - 2.0) + d1 * (n2 - 1.0) * pow(Y, n2 - 2.0));
      H(0, 1) = H(1, 0) = n1 * d2 * pow(X, n2 - 1.0) * pow(Y, n2 - 1.0) * sx * sy / (a * b);
    }
    H(2, 2) = n1 * (n1 - 1.0) * pow(Z, n1 - 2.0) / (c * c);
  }
  return f;
}

// F(X) = f(R^T (X - X_i)), grad F = R grad f, hess F = R hess f R^T
inline double shape_global(const Body &b, const Vec3 &X, Vec3 *grad, Mat3 *hess)
{
  const Vec3 x = b.rot.transpose() * (X - b.center);
  Vec3 g;
  Mat3 H;
  const double f = shape_local(*b.shape, x, grad ? &g : nullptr, hess ? &H : nullptr);
  detail::rotate_derivatives(b.rot, g, H, grad, hess);
  return f;
}

// G(X) = (F(X) + 1)^(1/n1) - 1
inline double radial_global(const Body &b, const Vec3 &X, Vec3 *grad, Mat3 *hess)
{
  const Vec3 x = b.rot.transpose() * (X - b.center);
  Vec3 g;
  Mat3 H;
  const double G = radial_local(*b.shape, x, grad ? &g : nullptr, hess ? &H : nullptr);
  detail::rotate_derivatives(b.rot, g, H, grad, hess);
  return G;
}

// zero the cache (bounding spheres apart: nothing about the pair is worth keeping)
inline void forget_pair(double *cache)
{
  std::fill(cache, cache + PairCache::SIZE, 0.0);
}

// zero the cache (the face out of the particle's reach)
inline void forget_wall(double *cache)
{
  std::fill(cache, cache + WallCache::SIZE, 0.0);
}

}    // namespace SuperEllipsoid

#endif
