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

// the contact protocol of superellipsoid_protocol.h: its shortcuts (box test, kept planes,
// plane rejection) never change what it finds, the sphere limit in closed form (overlap,
// gap, curvature and contact radius), and the cache's life cycle

#include "superellipsoid_protocol.h"
#include "superellipsoid_reference.h"

#include "kernel_test_utils.h"

#include "gtest/gtest.h"

#include <Eigen/Geometry>

#include <cmath>
#include <vector>

using namespace SuperEllipsoid;
using KernelTest::Random;

namespace {

PlacedBody placed(const Shape &s, const Vec3 &center, const Mat3 &rot, double chord = 0.0)
{
  return {{&s, center, rot}, chord, s.bound_radius};
}

// two spheres of radii ri, rj at centre distance d along e
struct SpherePair {
  Shape si, sj;
  PlacedBody i, j;
  SpherePair(double ri, double rj, double d, const Vec3 &e) :
      si(make_shape(ri, ri, ri, 2.0, 2.0)), sj(make_shape(rj, rj, rj, 2.0, 2.0)),
      i(placed(si, Vec3::Zero(), Mat3::Identity())), j(placed(sj, d * e, Mat3::Identity()))
  {
    i.body.shape = &si;
    j.body.shape = &sj;
  }
};

}    // namespace

// spheres: overlap ri + rj - d, normal along the centres, curvature radius ri rj / (ri + rj),
// contact radius sqrt(R delta); the cache then holds a warm start and the TOUCH flag
TEST(SuperellipsoidProtocol, sphere_limit)
{
  const Vec3 e = Vec3(0.3, -0.5, 0.8).normalized();
  for (double rj : {0.5, 0.8, 2.0}) {
    const double ri = 0.6, d = 0.97 * (ri + rj);
    SpherePair p(ri, rj, d, e);
    std::vector<double> cache(PairCache::SIZE, 0.0);
    PairSettings set;
    PairContact c;
    ASSERT_TRUE(pair_contact_step(p.i, p.j, cache.data(), set, c));
    EXPECT_TRUE(c.touching);
    EXPECT_FALSE(c.was_touching);
    EXPECT_NEAR(c.delta, ri + rj - d, 1e-13);
    EXPECT_LT((c.normal - e).norm(), 1e-12);
    const double R = ri * rj / (ri + rj);
    EXPECT_NEAR(c.curvature_radius, R, 1e-12 * R);
    EXPECT_NEAR(c.contact_radius, std::sqrt(R * (ri + rj - d)), 1e-12);
    EXPECT_EQ(cache[PairCache::TOUCH], 1.0);
    EXPECT_GT(cache[PairCache::NU], 0.0);

    // the next step from the warm start: the same contact
    PairContact warm;
    ASSERT_TRUE(pair_contact_step(p.i, p.j, cache.data(), set, warm));
    EXPECT_TRUE(warm.was_touching);
    EXPECT_NEAR(warm.delta, c.delta, 1e-14);
  }
}

// a pair in contact at the last step, now apart: with beyond_contact the gap along the
// normal (d - ri - rj for spheres), without it nothing, and TOUCH cleared in both cases
// (the caller's model sets it again if it keeps the pair in contact)
TEST(SuperellipsoidProtocol, gap_beyond_contact)
{
  const Vec3 e = Vec3(1.0, 2.0, -0.5).normalized();
  const double ri = 0.5, rj = 0.7;
  for (double gap : {1e-8, 1e-5, 1e-3, 0.05}) {
    SpherePair p(ri, rj, ri + rj + gap, e);
    for (bool beyond : {false, true}) {
      std::vector<double> cache(PairCache::SIZE, 0.0);
      cache[PairCache::TOUCH] = 1.0;
      PairSettings set;
      set.beyond_contact = beyond;
      PairContact c;
      const bool geometry = pair_contact_step(p.i, p.j, cache.data(), set, c);
      EXPECT_EQ(geometry, beyond) << gap;
      EXPECT_FALSE(c.touching);
      EXPECT_EQ(cache[PairCache::TOUCH], 0.0);
      if (!beyond) continue;
      EXPECT_NEAR(c.delta, -gap, 1e-13) << gap;
      EXPECT_LT((c.normal - e).norm(), 1e-10);
      EXPECT_NEAR(c.curvature_radius, ri * rj / (ri + rj), 1e-12);
    }
  }
}

// superellipsoids on trajectories that make and break contacts: the protocol with every
// shortcut (box test with its cached axis, planes kept within epochs, plane rejection) finds
// the same contacts, overlaps and normals as the plain solve of each step from scratch
TEST(SuperellipsoidProtocol, shortcuts_change_nothing)
{
  Random rng(7);
  int steps = 0, touching = 0, kept = 0, boxes = 0;
  for (int pair = 0; pair < 120; ++pair) {
    const Formulation form = (pair % 3 == 2) ? Formulation::GEOMETRIC : Formulation::MIDWAY;
    const Shape si = rng.shape(2.5, 8.0), sj = rng.shape(2.5, 8.0);
    Eigen::Quaterniond qi(Eigen::AngleAxisd(rng.uniform(0.0, 6.3), rng.unit()));
    Eigen::Quaterniond qj(Eigen::AngleAxisd(rng.uniform(0.0, 6.3), rng.unit()));
    const Vec3 e = rng.unit(), side = e.cross(rng.unit()).normalized();
    const double L = std::min(si.avg_radius, sj.avg_radius);
    // start at the touching distance along e (bisection), then breathe in and out
    PlacedBody bi = placed(si, Vec3::Zero(), qi.toRotationMatrix());
    PlacedBody bj = placed(sj, Vec3::Zero(), qj.toRotationMatrix());
    double lo = 0.0, hi = si.bound_radius + sj.bound_radius;
    for (int it = 0; it < 30; ++it) {
      bj.body.center = 0.5 * (lo + hi) * e;
      (solve_contact(bi.body, bj.body, Formulation::MIDWAY, {false, Vec3::Zero(), 0.0}).touching
           ? lo
           : hi) = 0.5 * (lo + hi);
    }
    bj.body.center = hi * e;
    const Eigen::Quaterniond wi(Eigen::AngleAxisd(rng.uniform(0.0, 3e-3), rng.unit()));
    const Eigen::Quaterniond wj(Eigen::AngleAxisd(rng.uniform(0.0, 3e-3), rng.unit()));
    const double sideways = rng.uniform(-1e-3, 1e-3) * L;

    std::vector<double> cache(PairCache::SIZE, 0.0);
    PairSettings fast;
    fast.form = form;
    Eigen::Quaterniond ref_i = qi, ref_j = qj;
    for (int step = 0; step < 200; ++step) {
      qi = (wi * qi).normalized();
      qj = (wj * qj).normalized();
      bi.body.rot = qi.toRotationMatrix();
      bj.body.rot = qj.toRotationMatrix();
      bj.body.center += (((step / 25) % 2) ? -4e-3 : 4e-3) * L * e + sideways * side;
      if (step % 40 == 0) {    // a new epoch
        ref_i = qi;
        ref_j = qj;
        fast.epoch += 1.0;
        fast.planes = false;
      } else {
        fast.planes = true;
      }
      const double now_i[4] = {qi.w(), qi.x(), qi.y(), qi.z()};
      const double now_j[4] = {qj.w(), qj.x(), qj.y(), qj.z()};
      const double at_i[4] = {ref_i.w(), ref_i.x(), ref_i.y(), ref_i.z()};
      const double at_j[4] = {ref_j.w(), ref_j.x(), ref_j.y(), ref_j.z()};
      bi.chord = rotation_chord(now_i, at_i);
      bj.chord = rotation_chord(now_j, at_j);

      PairContact c;
      pair_contact_step(bi, bj, cache.data(), fast, c);
      const ContactSolution ref = solve_contact(bi.body, bj.body, form, {false, Vec3::Zero(), 0.0});
      ASSERT_NE(ref.status, ContactStatus::NOT_CONVERGED);
      ASSERT_TRUE(c.converged) << "pair " << pair << " step " << step;
      ++steps;
      kept += c.plane_kept;
      boxes += !c.solved;
      ASSERT_EQ(c.touching, ref.touching) << "pair " << pair << " step " << step;
      if (!ref.touching) continue;
      ++touching;
      const Overlap o = compute_overlap(bi.body, bj.body, ref);
      EXPECT_NEAR(c.delta, o.delta, 1e-9 * L) << "pair " << pair << " step " << step;
      EXPECT_LT((c.normal - ref.normal).norm(), 1e-8) << "pair " << pair << " step " << step;
    }
  }
  std::printf("protocol trajectories: %d steps, %d touching, %d rejected by a kept plane, %d "
              "by the box test\n",
              steps, touching, kept, boxes);
  EXPECT_GT(touching, steps / 10);
  EXPECT_GT(kept, steps / 10);
  EXPECT_GT(boxes, 0);
}

// update = false (setup of a run, single()): the cache keeps its warm start, planes and axis;
// forget_pair() clears everything
TEST(SuperellipsoidProtocol, cache_read_only_and_forgotten)
{
  SpherePair p(0.5, 0.5, 0.98, Vec3::UnitX());
  std::vector<double> cache(PairCache::SIZE, 0.0);
  PairSettings set;
  PairContact c;
  pair_contact_step(p.i, p.j, cache.data(), set, c);
  const std::vector<double> after = cache;
  set.update = false;
  p.j.body.center[0] = 0.97;
  pair_contact_step(p.i, p.j, cache.data(), set, c);
  for (int k = 0; k < PairCache::SIZE; ++k) EXPECT_EQ(cache[k], after[k]) << k;
  forget_pair(cache.data());
  for (int k = 0; k < PairCache::SIZE; ++k) EXPECT_EQ(cache[k], 0.0) << k;
}

// ---- walls

namespace {

// inside (concave) or outside (convex) of an infinite cylinder along z through the origin, of
// radius R: LAMMPS' signed mean radius -+2R
struct Cylinder {
  double R;
  bool inside;
  mutable int calls = 0;
  SurfacePoint operator()(const Vec3 &X) const
  {
    ++calls;
    Vec3 u(X[0], X[1], 0.0);
    u.normalize();
    return {true, Vec3(R * u[0], R * u[1], X[2]), inside ? Vec3(-u) : u,
            inside ? -2.0 * R : 2.0 * R};
  }
};

}    // namespace

// a sphere on a plane: overlap r - d, lever arm -r m, the curvature radius r (LAMMPS' Reff of a
// flat wall), contact radius sqrt(r delta); apart by a gap: nothing, or with beyond_contact
// after a contact the gap (TOUCH cleared, the caller's model sets it again)
TEST(SuperellipsoidProtocol, wall_plane_sphere_limit)
{
  const double r = 0.6;
  const Shape s = make_shape(r, r, r, 2.0, 2.0);
  const Vec3 m = Vec3(0.2, -0.4, 0.9).normalized(), P(0.3, 0.1, -0.2);
  Random rng(3);
  for (double d : {0.59, 0.5, 0.6 + 1e-3}) {
    const PlacedBody p = placed(s, P + d * m, rng.rotation());
    for (bool beyond : {false, true}) {
      std::vector<double> cache(WallCache::SIZE, 0.0);
      cache[WallCache::TOUCH] = 1.0;
      WallStepSettings set;
      set.beyond_contact = beyond;
      WallStep c;
      const bool geometry = wall_plane_step(p, P, m, cache.data(), set, c);
      EXPECT_TRUE(c.was_touching);
      EXPECT_FALSE(c.solved);
      EXPECT_EQ(c.touching, d < r);
      EXPECT_EQ(geometry, d < r || beyond) << d;
      EXPECT_EQ(cache[WallCache::TOUCH], d < r ? 1.0 : 0.0);
      if (!geometry) continue;
      EXPECT_NEAR(c.delta, r - d, 1e-15);
      EXPECT_LT((c.contact.normal - m).norm(), 1e-15);
      EXPECT_LT((c.contact.branch + r * m).norm(), 1e-15);
      EXPECT_LT((c.contact.wall_point - (p.body.center - d * m)).norm(), 1e-15);
      EXPECT_NEAR(c.curvature_radius, r, 1e-14);
      if (d < r) EXPECT_NEAR(c.contact_radius, std::sqrt(r * (r - d)), 1e-14);
    }
  }
}

// a sphere inside and outside a cylinder: 1/R = 1/r + 1/R_w (LAMMPS' Reff r R_w / (r + R_w)),
// capped at r inside (R > r there), contact radius sqrt(R delta) of the uncapped R; the cache
// then holds the body-frame contact point, from which the next step starts (fewer oracle
// calls, the same contact); update = false leaves the cache as it was
TEST(SuperellipsoidProtocol, wall_surface_sphere_limit_and_cache)
{
  const double r = 0.5, R = 3.0, d = 0.45;
  const Shape s = make_shape(r, r, r, 2.0, 2.0);
  Random rng(5);
  for (bool inside : {true, false}) {
    Cylinder wall{R, inside};
    const double rho = inside ? R - d : R + d;
    const Vec3 e = Vec3(0.6, 0.8, 0.0);
    const PlacedBody p = placed(s, Vec3(rho * e[0], rho * e[1], 0.7), rng.rotation());
    std::vector<double> cache(WallCache::SIZE, 0.0);
    WallStepSettings set;
    WallStep c;
    ASSERT_TRUE(wall_surface_step(p, wall, cache.data(), set, c));
    const int cold_calls = wall.calls;
    EXPECT_TRUE(c.solved && c.converged && c.touching && !c.was_touching);
    EXPECT_NEAR(c.delta, r - d, 1e-14);
    const Vec3 m = inside ? Vec3(-e) : e;
    EXPECT_LT((c.contact.normal - m).norm(), 1e-12);
    const double Rw = inside ? -2.0 * R : 2.0 * R, reff = r * Rw / (r + Rw);
    EXPECT_NEAR(c.curvature_radius, std::min(reff, r), 1e-12);
    EXPECT_NEAR(c.contact_radius, std::sqrt(reff * (r - d)), 1e-12);
    const Vec3 cached(cache[WallCache::POINT], cache[WallCache::POINT + 1],
                      cache[WallCache::POINT + 2]);
    EXPECT_LT((cached - c.contact.body_point).norm(), 1e-15);
    EXPECT_EQ(cache[WallCache::TOUCH], 1.0);

    // warm: the same contact from the cache, with fewer calls of the oracle
    wall.calls = 0;
    WallStep warm;
    ASSERT_TRUE(wall_surface_step(p, wall, cache.data(), set, warm));
    EXPECT_TRUE(warm.was_touching);
    EXPECT_NEAR(warm.delta, c.delta, 1e-14);
    EXPECT_LT(wall.calls, cold_calls);

    // read only
    const std::vector<double> before = cache;
    set.update = false;
    PlacedBody moved = p;
    moved.body.center[2] += 0.1;
    moved.body.rot = rng.rotation();
    wall_surface_step(moved, wall, cache.data(), set, warm);
    for (int k = 0; k < WallCache::SIZE; ++k) EXPECT_EQ(cache[k], before[k]) << k;
    forget_wall(cache.data());
    for (int k = 0; k < WallCache::SIZE; ++k) EXPECT_EQ(cache[k], 0.0) << k;
  }
}

// a rounded cube flat on a plane: the curvature sum vanishes, both radii are the cap (the
// bounding radius); curvature_needed = false leaves them at the cap too
TEST(SuperellipsoidProtocol, wall_flat_face_caps)
{
  const Shape s = make_shape(0.5, 0.5, 0.5, 8.0, 8.0);
  const PlacedBody p = placed(s, Vec3(0.0, 0.0, 0.49), Mat3::Identity());
  for (bool needed : {true, false}) {
    std::vector<double> cache(WallCache::SIZE, 0.0);
    WallStepSettings set;
    set.curvature_needed = needed;
    WallStep c;
    ASSERT_TRUE(wall_plane_step(p, Vec3::Zero(), Vec3::UnitZ(), cache.data(), set, c));
    EXPECT_NEAR(c.delta, 0.01, 1e-15);
    EXPECT_EQ(c.curvature_radius, s.bound_radius);
    EXPECT_EQ(c.contact_radius, s.bound_radius);
  }
}

// the second contact of a concave face, separated but in reach of a model acting beyond contact
// (which may keep it in contact, setting TOUCH): its cache holds no point then, and nothing
// else either (neither a clearance nor the bounds of second_contact_bounds(), which a warm start
// would take for a point). A plate (8,8) inside a cylinder, one lower edge in the wall, the
// other turned just clear of it; the second contact's cache as the caller's model left it (in
// contact) with the first contact's point, so that the warm start ends at the first and the
// search finds the other edge, apart and separated (hostile test of the wall fixes, jkr)
TEST(SuperellipsoidProtocol, wall_second_contact_in_reach_holds_nothing)
{
  const Shape plate = make_shape(1.2, 0.5, 1.2, 8.0, 8.0);
  const double R = 3.0;
  const CylinderFace face = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), -10.0, 10.0, R, true,
                             false, false};
  const Mat3 tilt = Eigen::AngleAxisd(0.05, Vec3(0, 0, 1)).toRotationMatrix();
  const PlacedBody p = placed(plate, Vec3(0.0, std::sqrt(R * R - 1.2 * 1.2) - 0.5 + 0.12, 0.0),
                              tilt);
  for (const bool beyond : {false, true}) {
    WallStepSettings set;
    set.beyond_contact = beyond;
    std::vector<double> first_cache(WallCache::SIZE, 0.0), second(WallCache::SIZE, 0.0);
    WallStep first, out;
    ASSERT_TRUE(wall_surface_step(p, face, first_cache.data(), set, first));
    ASSERT_EQ(first.contact.status, WallStatus::CONVERGED);
    for (int k = 0; k < 3; ++k) second[WallCache::POINT + k] = first.contact.body_point[k];
    second[WallCache::TOUCH] = 1.0;
    wall_second_step(p, face, first, second.data(), set, 0.0, out);
    ASSERT_TRUE(out.solved);
    EXPECT_FALSE(out.touching);    // the other edge, just clear of the wall
    EXPECT_GT((out.contact.point - first.contact.point).norm(), 1.0);
    if (beyond) {
      EXPECT_TRUE(out.geometry);    // in reach: its gap
      for (int k = 0; k < 3; ++k) EXPECT_EQ(second[WallCache::POINT + k], 0.0) << k;
    }
  }
}
