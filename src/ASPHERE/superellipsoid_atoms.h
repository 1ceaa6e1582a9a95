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
   LAMMPS' superellipsoid atoms (atom_style ellipsoid superellipsoid) as
   bodies of the contact kernel: the shared gathering code of the pair style
   and the wall fixes (shapes built once per distinct shape, placement from
   the quaternion, angular velocity from the angular momentum)
------------------------------------------------------------------------- */

#ifndef LMP_SUPERELLIPSOID_ATOMS_H
#define LMP_SUPERELLIPSOID_ATOMS_H

#include "atom_vec_ellipsoid.h"
#include "math_extra.h"

#include "superellipsoid_protocol.h"
#include "superellipsoid_shape.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>
#include <vector>

namespace LAMMPS_NS {

namespace SuperellipsoidAtoms {

  inline bool same_shape(const AtomVecEllipsoid::BonusSuper &bonus,
                         const SuperEllipsoid::Shape &shape)
  {
    return shape.half[0] == bonus.shape[0] && shape.half[1] == bonus.shape[1] &&
        shape.half[2] == bonus.shape[2] && shape.n1 == bonus.block[0] && shape.n2 == bonus.block[1];
  }

  // place a shape: centre and rotation (body -> space) from the quaternion
  inline void place_body(const AtomVecEllipsoid::BonusSuper &bonus, const double *x,
                         const SuperEllipsoid::Shape &shape, SuperEllipsoid::Body &body)
  {
    double rot[3][3];
    MathExtra::quat_to_mat(bonus.quat, rot);
    body.shape = &shape;
    body.center = SuperEllipsoid::Vec3(x[0], x[1], x[2]);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) body.rot(a, b) = rot[a][b];
  }

  // space-frame angular velocity from angular momentum and principal inertia,
  // the same operation as MathExtra::mq_to_omega(), reusing the rotation matrix
  inline void angular_velocity(const SuperEllipsoid::Body &body, const double *angmom,
                               const double *inertia, double *omega)
  {
    using SuperEllipsoid::Vec3;
    const Vec3 wbody = body.rot.transpose() * Vec3(angmom[0], angmom[1], angmom[2]);
    Vec3 w;
    for (int a = 0; a < 3; a++) w[a] = (inertia[a] == 0.0) ? 0.0 : wbody[a] / inertia[a];
    const Vec3 wspace = body.rot * w;
    omega[0] = wspace[0];
    omega[1] = wspace[1];
    omega[2] = wspace[2];
  }

  // what the kernel cannot take of a particle: 0 fine, 1 not a convex superellipsoid (a half
  // axis not positive, or n1, n2 < 2), 2 n1 or n2 beyond SuperEllipsoid::MAX_BLOCKINESS (the
  // range the contact solver supports), 3 an orientation that is not a unit quaternion (a
  // data file's 0 0 0 0 becomes NaN when LAMMPS normalises it)
  inline int bad_particle(const AtomVecEllipsoid::BonusSuper &bonus)
  {
    if (!(bonus.shape[0] > 0.0 && bonus.shape[1] > 0.0 && bonus.shape[2] > 0.0 &&
          bonus.block[0] >= 2.0 && bonus.block[1] >= 2.0))
      return 1;
    const double nmax = SuperEllipsoid::MAX_BLOCKINESS;
    if (!(bonus.block[0] <= nmax && bonus.block[1] <= nmax)) return 2;
    const double *q = bonus.quat;
    const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    return (std::fabs(norm2 - 1.0) <= 1e-6) ? 0 : 3;
  }

  // velocity of a particle's material point at branch vector r: v + omega x r
  inline void point_velocity(const double *v, const double *omega, const double *r, double *out)
  {
    double w[3];
    MathExtra::cross3(omega, r, w);
    MathExtra::add3(v, w, out);
  }

  // what a wall contact reads of a particle (the wall fixes)
  struct WallParticle {
    SuperEllipsoid::PlacedBody placed;
    double omega[3];    // space-frame angular velocity from angmom, principal inertia
    double mass;        // of the rigid body the atom belongs to, if any
  };

}    // namespace SuperellipsoidAtoms

/* ----------------------------------------------------------------------
   the distinct kernel shapes (half axes and blockiness) of the atoms, each
   built once, and every atom's index into them. An atom's index from the last
   step is kept while it still names the atom's shape (atoms move between slots
   when the lists are rebuilt: then the previous atom's shape, then the hash,
   are tried). Started afresh when atoms leaving have made it much larger than
   the atoms present. The shapes move when one is added: take a pointer into
   them only after the last find() of a use.
------------------------------------------------------------------------- */

struct ShapeTable {
  struct KeyHash {
    size_t operator()(const std::array<double, 5> &k) const
    {
      size_t h = 0;
      for (double v : k) h = h * 1000003u ^ std::hash<double>()(v);
      return h;
    }
  };
  std::vector<SuperEllipsoid::Shape> shapes;
  std::unordered_map<std::array<double, 5>, int, KeyHash> index_of;
  std::vector<int> atom_index;    // per atom, -1: none yet

  int find(const AtomVecEllipsoid::BonusSuper &bonus, int i)
  {
    using SuperellipsoidAtoms::same_shape;
    const int size = (int) shapes.size();
    const int last = atom_index[i];
    if (last >= 0 && last < size && same_shape(bonus, shapes[last])) return last;
    const int previous = (i > 0) ? atom_index[i - 1] : -1;
    if (previous >= 0 && previous < size && same_shape(bonus, shapes[previous])) return previous;
    const std::array<double, 5> key = {bonus.shape[0], bonus.shape[1], bonus.shape[2],
                                       bonus.block[0], bonus.block[1]};
    const auto found = index_of.find(key);
    if (found != index_of.end()) return found->second;
    shapes.push_back(SuperEllipsoid::make_shape(key[0], key[1], key[2], key[3], key[4]));
    index_of.emplace(key, (int) shapes.size() - 1);
    return (int) shapes.size() - 1;
  }

  void clear()
  {
    shapes.clear();
    index_of.clear();
    std::fill(atom_index.begin(), atom_index.end(), -1);
  }
};

}    // namespace LAMMPS_NS

#endif
