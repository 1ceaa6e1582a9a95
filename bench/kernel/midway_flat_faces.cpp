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

/* ----------------------------------------------------------------------
   Conditioning of the midway point of flat contacts (reports, never asserts; the numbers
   of the "Flat faces in contact" note of doc/pair_granular_superellipsoid.rst): two equal
   cubes of blockiness n (half size 0.5), overlapping by 1e-3 along z, face on face or with
   the upper one turned by 45 degrees about x (an edge along x on the face). The upper one
   is tilted about y by -theta and +theta (new contacts, MIDWAY); printed is the theta at
   which half the jump of the midway point between the two reaches 10% and 50% of the half
   size, found by bisection on log10(theta) (">1": not reached; tolerance-bound below 1e-10)
   usage: midway_flat_faces
------------------------------------------------------------------------- */

#include "superellipsoid_contact.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

using namespace SuperEllipsoid;

namespace {

Mat3 rotation(const Vec3 &axis, double angle)
{
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

// half the jump of the midway point (in the face plane) between tilts -theta and +theta,
// in units of the half size
double jump(const Shape &s, bool edge, double theta)
{
  const Mat3 upright = edge ? rotation(Vec3::UnitX(), M_PI / 4) : Mat3::Identity();
  Vec3 point[2];
  for (int k = 0; k < 2; ++k) {
    const Mat3 ri = rotation(Vec3::UnitY(), k ? theta : -theta) * upright;
    const Body bi = {&s, Vec3::Zero(), ri};
    // j below i, their projections onto z overlapping by 1e-3
    const double d = support_function(s, ri.transpose() * (-Vec3::UnitZ())) +
        support_function(s, Vec3::UnitZ()) - 1e-3;
    const Body bj = {&s, -d * Vec3::UnitZ(), Mat3::Identity()};
    const ContactSolution sol = solve_contact(bi, bj, Formulation::MIDWAY, {false, {}, 0.0});
    if (sol.status == ContactStatus::NOT_CONVERGED) std::printf("(not converged) ");
    point[k] = sol.point;
  }
  return 0.5 * (point[1] - point[0]).head<2>().norm() / s.half[0];
}

}    // namespace

int main()
{
  std::printf("tilt (rad) moving the midway point by 10%% / 50%% of the half size\n");
  std::printf("%6s | %22s | %22s\n", "n", "face on face", "edge on face");
  for (double n : {3.0, 4.0, 6.0, 8.0, 10.0, 12.0, 16.0, 20.0, 30.0, 50.0, 100.0}) {
    const Shape s = make_shape(0.5, 0.5, 0.5, n, n);
    std::printf("%6g |", n);
    for (bool edge : {false, true}) {
      for (double target : {0.1, 0.5}) {
        if (jump(s, edge, 1.0) < target) {
          std::printf(" %10s", ">1");
          continue;
        }
        double lo = -300.0, hi = 0.0;    // log10(theta)
        for (int it = 0; it < 40; ++it) {
          const double mid = 0.5 * (lo + hi);
          (jump(s, edge, std::pow(10.0, mid)) < target ? lo : hi) = mid;
        }
        std::printf(" %10.1e", std::pow(10.0, hi));
      }
      std::printf(" |");
    }
    std::printf("\n");
  }
  return 0;
}
