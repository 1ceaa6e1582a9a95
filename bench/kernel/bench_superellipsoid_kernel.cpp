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
   Micro-benchmark of the superellipsoid contact kernel (reports, never asserts):
   - ns per shape_local call (value, gradient, Hessian) per fast path
   - ns per OBB separating-axis test (cold and cached axis)
   - per shape class: ns per new-contact solve (robust start), per persistent
     solve (warm start from the previous step while the pair rolls and slides
     by 1e-3 of its size per step), and per full persistent contact-step
     (OBB + warm solve + overlap + contact radius + force model)
   - walls: ns per plane contact (with and without the curvature there) and per
     curved-wall contact (new, and persistent under the same motion), for a
     cylinder wall from inside (the one-dimensional solution) and an obstacle
     from outside (the ascent with the closed-form face);
     and per step of the wall fixes' protocol (wall_plane_step(),
     wall_surface_step(): contact, curvature and contact radius, cache), to
     compare with the pair's persistent contact-step
   usage: bench_superellipsoid_kernel [pairs] [steps] [walls: the walls only]
------------------------------------------------------------------------- */

#include "superellipsoid_contact.h"
#include "superellipsoid_protocol.h"
#include "superellipsoid_wall.h"

#include "superellipsoid_reference.h"    // unittest/ASPHERE/kernel

#include <Eigen/Geometry>

#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <string>
#include <vector>

#if defined(__has_include)
#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define BENCH_CALLGRIND
#endif
#endif

using namespace SuperEllipsoid;

namespace {

// CPU time of this thread: on a shared machine wall-clock time counts the other jobs too.
// Under valgrind --tool=callgrind --instr-atstart=no every timed section (from now() to
// seconds_since()) is instrumented alone and dumped as one part: instruction counts per
// section, in the order of the printed table, free of the noise of a shared machine
struct Clock {
  using time_point = double;
  static double time()
  {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
  }
  static double now()
  {
#ifdef BENCH_CALLGRIND
    CALLGRIND_ZERO_STATS;
    CALLGRIND_START_INSTRUMENTATION;
#endif
    return time();
  }
};

double seconds_since(double start)
{
  const double elapsed = Clock::time() - start;
#ifdef BENCH_CALLGRIND
  CALLGRIND_STOP_INSTRUMENTATION;
  CALLGRIND_DUMP_STATS;
#endif
  return elapsed;
}

volatile double sink = 0.0;    // keeps results alive

std::mt19937_64 gen(7);

double uniform(double lo, double hi)
{
  return std::uniform_real_distribution<double>(lo, hi)(gen);
}

Vec3 unit()
{
  std::normal_distribution<double> normal;
  return Vec3(normal(gen), normal(gen), normal(gen)).normalized();
}

Mat3 rotation()
{
  std::normal_distribution<double> normal;
  return Eigen::Quaterniond(normal(gen), normal(gen), normal(gen), normal(gen))
      .normalized()
      .toRotationMatrix();
}

Mat3 small_rotation(double angle)
{
  return Eigen::AngleAxisd(angle, unit()).toRotationMatrix();
}

// pair near contact: j placed along a random direction so that the solver finds a small
// overlap (found by bisection on the centre distance with the solver itself)
struct Pair {
  Shape si, sj;
  Body bi, bj;
};

Pair make_pair(double n1, double n2)
{
  Pair p;
  auto half = [] {
    return Vec3(0.7, uniform(0.35, 0.7), uniform(0.35, 0.7));
  };
  const Vec3 hi = half(), hj = half();
  p.si = make_shape(hi[0], hi[1], hi[2], n1, n2);
  p.sj = make_shape(hj[0], hj[1], hj[2], n1, n2);
  p.bi = {&p.si, Vec3::Zero(), rotation()};
  p.bj = {&p.sj, Vec3::Zero(), rotation()};
  const Vec3 e = unit();
  double lo = 0.0, hi_d = p.si.bound_radius + p.sj.bound_radius;
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi_d);
    p.bj.center = mid * e;
    const ContactSolution s = solve_contact(p.bi, p.bj, Formulation::MIDWAY, {false, {}, 0.0});
    const double delta = s.touching ? compute_overlap(p.bi, p.bj, s.point, s.normal).delta : 0.0;
    if (!s.touching || delta < 5e-3 * p.si.avg_radius)
      hi_d = mid;
    else
      lo = mid;
  }
  p.bj.center = hi_d * e;
  return p;
}

void bench_shape_local()
{
  struct Kind {
    const char *name;
    double n1, n2;
  };
  const Kind kinds[] = {{"ellipsoid (2,2)", 2, 2},     {"equal integer (4,4)", 4, 4},
                        {"equal (3.7,3.7)", 3.7, 3.7}, {"integer (3.5,2.5)", 3.5, 2.5},
                        {"integer (4,3)", 4, 3},       {"general (3.3,2.7)", 3.3, 2.7}};
  const int count = 4096, repeat = 500;
  std::vector<Vec3> points(count);
  for (Vec3 &x : points) x = Vec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  std::printf("\nshape_local (value + gradient + Hessian; general = reference path)\n");
  std::printf("%-22s %10s %10s %12s\n", "kind", "ns/call", "value only", "general ns");
  for (const Kind &k : kinds) {
    const Shape s = make_shape(1.0, 0.8, 0.6, k.n1, k.n2);
    Vec3 g;
    Mat3 H;
    double acc = 0.0;
    auto start = Clock::now();
    for (int r = 0; r < repeat; ++r)
      for (const Vec3 &x : points) acc += shape_local(s, x, &g, &H) + H(0, 1) + g[2];
    const double full = seconds_since(start) * 1e9 / (count * repeat);
    start = Clock::now();
    for (int r = 0; r < repeat; ++r)
      for (const Vec3 &x : points) acc += shape_local(s, x, nullptr, nullptr);
    const double value = seconds_since(start) * 1e9 / (count * repeat);
    start = Clock::now();
    for (int r = 0; r < repeat / 5; ++r)
      for (const Vec3 &x : points) acc += shape_local_general(s, x, &g, &H) + H(0, 1) + g[2];
    const double general = seconds_since(start) * 1e9 / (count * (repeat / 5));
    sink = sink + acc;
    std::printf("%-22s %10.1f %10.1f %12.1f\n", k.name, full, value, general);
  }
}

void bench_obb()
{
  const int count = 4096, repeat = 200;
  std::vector<Shape> shapes(2 * count);
  std::vector<Body> bodies(2 * count);
  for (int i = 0; i < 2 * count; ++i) {
    shapes[i] = make_shape(uniform(0.3, 1.0), uniform(0.3, 1.0), uniform(0.3, 1.0), 2, 2);
    bodies[i] = {&shapes[i], (i % 2) ? Vec3(uniform(0.8, 2.2) * unit()) : Vec3::Zero(), rotation()};
  }
  std::vector<int> cache(count, -1);
  int separated = 0;
  auto start = Clock::now();
  for (int r = 0; r < repeat; ++r)
    for (int i = 0; i < count; ++i) {
      int fresh = -1;
      separated += obb_separated(bodies[2 * i], bodies[2 * i + 1], fresh);
    }
  const double cold = seconds_since(start) * 1e9 / (count * repeat);
  start = Clock::now();
  for (int r = 0; r < repeat; ++r)
    for (int i = 0; i < count; ++i)
      separated += obb_separated(bodies[2 * i], bodies[2 * i + 1], cache[i]);
  const double cached = seconds_since(start) * 1e9 / (count * repeat);
  sink = sink + separated;
  std::printf("\nOBB separating-axis test: %.1f ns (no cache), %.1f ns (cached axis); "
              "%.0f%% of the pairs separated\n",
              cold, cached, 50.0 * separated / (count * repeat));
}

void bench_solver(const char *name, double n1, double n2, Formulation form, int npairs, int nsteps)
{
  std::vector<Pair> pairs;
  pairs.reserve(npairs);
  for (int p = 0; p < npairs; ++p) pairs.push_back(make_pair(n1, n2));
  for (Pair &p : pairs) {    // the pair stores pointers into itself
    p.bi.shape = &p.si;
    p.bj.shape = &p.sj;
  }

  // new contacts
  long iterations = 0;
  int failed = 0;
  auto start = Clock::now();
  std::vector<ContactSolution> prev(npairs);
  for (int p = 0; p < npairs; ++p) {
    prev[p] = solve_contact(pairs[p].bi, pairs[p].bj, form, {false, {}, 0.0});
    iterations += prev[p].iterations;
    failed += prev[p].status == ContactStatus::NOT_CONVERGED;
  }
  const double cold = seconds_since(start) * 1e9 / npairs;
  const double cold_it = static_cast<double>(iterations) / npairs;

  // trajectories: each step every pair rotates by 1e-3 rad and j drifts by 2e-4 size
  std::vector<std::vector<Body>> traj_i(nsteps), traj_j(nsteps);
  for (int s = 0; s < nsteps; ++s) {
    traj_i[s].resize(npairs);
    traj_j[s].resize(npairs);
    for (int p = 0; p < npairs; ++p) {
      const Body &bi0 = s ? traj_i[s - 1][p] : pairs[p].bi;
      const Body &bj0 = s ? traj_j[s - 1][p] : pairs[p].bj;
      traj_i[s][p] = {bi0.shape, bi0.center, small_rotation(1e-3) * bi0.rot};
      const Vec3 drift = 2e-4 * pairs[p].si.avg_radius * unit();
      const double pull = ((s / 20) % 2) ? 1.0 : -1.0;    // breathe the overlap
      const Vec3 e = (bj0.center - bi0.center).normalized();
      traj_j[s][p] = {bj0.shape, bj0.center + drift + pull * 5e-5 * e,
                      small_rotation(1e-3) * bj0.rot};
    }
  }

  // persistent: warm solve only
  std::vector<ContactSolution> warm = prev;
  iterations = 0;
  start = Clock::now();
  for (int s = 0; s < nsteps; ++s)
    for (int p = 0; p < npairs; ++p) {
      warm[p] = solve_contact(traj_i[s][p], traj_j[s][p], form, {true, warm[p].point, warm[p].nu});
      iterations += warm[p].iterations;
      failed += warm[p].status == ContactStatus::NOT_CONVERGED;
    }
  const double persistent = seconds_since(start) * 1e9 / (npairs * nsteps);
  const double warm_it = static_cast<double>(iterations) / (npairs * nsteps);

  // persistent: the contact protocol's step the pair style performs (the geometry; the
  // forces are LAMMPS' granular sub-models)
  std::vector<double> cache(PairCache::SIZE * npairs, 0.0);
  for (int p = 0; p < npairs; ++p) {    // warm started from the new-contact solve
    const Vec3 rel = prev[p].point - 0.5 * (pairs[p].bi.center + pairs[p].bj.center);
    for (int k = 0; k < 3; ++k) cache[PairCache::SIZE * p + PairCache::POINT + k] = rel[k];
    cache[PairCache::SIZE * p + PairCache::NU] = prev[p].nu;
    cache[PairCache::SIZE * p + PairCache::TOUCH] = 1.0;
  }
  PairSettings protocol;
  protocol.form = form;
  double acc = 0.0;
  start = Clock::now();
  for (int s = 0; s < nsteps; ++s)
    for (int p = 0; p < npairs; ++p) {
      const Body &bi = traj_i[s][p], &bj = traj_j[s][p];
      const PlacedBody pi = {bi, 0.0, bi.shape->bound_radius};
      const PlacedBody pj = {bj, 0.0, bj.shape->bound_radius};
      PairContact c;
      if (pair_contact_step(pi, pj, &cache[PairCache::SIZE * p], protocol, c))
        acc += c.delta + c.contact_radius;
    }
  const double step = seconds_since(start) * 1e9 / (npairs * nsteps);
  sink = sink + acc;

  // near contacts: each pair pulled apart along its normal to a gap of 1e-3 L (bounding
  // boxes still overlapping, most of them), solved once; then per step the warm solve of
  // the separated pair against the plane rejection from its last midway point
  std::vector<Body> apart_j(npairs);
  std::vector<ContactSolution> apart(npairs);
  for (int p = 0; p < npairs; ++p) {
    const Body &bi = pairs[p].bi, &bj = pairs[p].bj;
    const double delta = compute_overlap(bi, bj, prev[p]).delta;
    const double L = std::min(bi.shape->avg_radius, bj.shape->avg_radius);
    apart_j[p] = {bj.shape, bj.center + (delta + 1e-3 * L) * prev[p].normal, bj.rot};
    apart[p] = solve_contact(bi, apart_j[p], form, {true, prev[p].point, prev[p].nu});
  }
  int rejected = 0;
  start = Clock::now();
  for (int r = 0; r < nsteps; ++r)
    for (int p = 0; p < npairs; ++p) {
      const ContactSolution sol =
          solve_contact(pairs[p].bi, apart_j[p], form, {true, apart[p].point, apart[p].nu});
      acc += sol.nu;
    }
  const double apart_solve = seconds_since(start) * 1e9 / (npairs * nsteps);
  start = Clock::now();
  for (int r = 0; r < nsteps; ++r)
    for (int p = 0; p < npairs; ++p)
      rejected += separated_at_guess(pairs[p].bi, apart_j[p], {true, apart[p].point, apart[p].nu});
  const double reject = seconds_since(start) * 1e9 / (npairs * nsteps);
  sink = sink + acc + rejected;

  // the same warm solves as the pair style makes them for a pair separated at its last
  // step: plane rejection, and the plane that rejected it at the last step kept (tested
  // first with kept_plane_test(), the solver only without proof)
  SolverSettings plane;
  plane.plane_rejection = true;
  std::vector<KeptPlane> kept(npairs);
  std::vector<char> has_kept(npairs);
  for (int p = 0; p < npairs; ++p) {
    const ContactSolution sol = solve_contact(pairs[p].bi, apart_j[p], form,
                                              {true, apart[p].point, apart[p].nu, false}, plane);
    has_kept[p] = sol.plane_rejected;
    kept[p] = {sol.normal, sol.plane_support_i, sol.plane_support_j};
  }
  int proven = 0;
  start = Clock::now();
  for (int r = 0; r < nsteps; ++r)
    for (int p = 0; p < npairs; ++p) {
      const ContactGuess guess = {true, apart[p].point, apart[p].nu, false};
      GuessValues at_guess;
      if (has_kept[p] && kept_plane_test(pairs[p].bi, apart_j[p], form, guess, kept[p], at_guess)) {
        ++proven;
        acc += guess.nu;
        continue;
      }
      SolverSettings set = plane;
      if (has_kept[p]) set.kept_plane = &kept[p];
      if (at_guess.valid) set.guess_values = &at_guess;
      acc += solve_contact(pairs[p].bi, apart_j[p], form, guess, set).nu;
    }
  const double kept_solve = seconds_since(start) * 1e9 / (npairs * nsteps);
  sink = sink + acc + proven;

  std::printf("%-18s %9.0f %7.1f %11.0f %7.2f %12.0f %8d %9.0f %8.0f %5.0f%% %8.0f %5.0f%%\n", name,
              cold, cold_it, persistent, warm_it, step, failed, apart_solve, reject,
              100.0 * rejected / (npairs * nsteps), kept_solve, 100.0 * proven / (npairs * nsteps));
}

// nwalls particles against a plane (z = 0) and against a cylinder (inside, radius 5 r; outside,
// radius r), each placed at an overlap of ~0.5% of its size, then nsteps persistent steps in
// which it slides by 1e-3 of its size and turns by 1e-3 rad (the plane: turns only)
void bench_walls(const char *name, double n1, double n2, int nwalls, int nsteps)
{
  std::vector<Shape> shapes(nwalls);
  for (Shape &s : shapes) s = make_shape(0.7, uniform(0.35, 0.7), uniform(0.35, 0.7), n1, n2);
  std::vector<Body> bodies(nwalls);
  const Vec3 m(0.0, 0.0, 1.0);
  for (int i = 0; i < nwalls; ++i) {
    bodies[i] = {&shapes[i], Vec3::Zero(), rotation()};
    const double h = support_function(shapes[i], -(bodies[i].rot.transpose() * m));
    bodies[i].center = (h - 5e-3 * shapes[i].avg_radius) * m;
  }
  std::vector<Mat3> turns(nwalls);
  for (Mat3 &t : turns) t = small_rotation(1e-3);
  double acc = 0.0;
  auto start = Clock::now();
  for (int k = 0; k < nsteps; ++k)
    for (int i = 0; i < nwalls; ++i) {
      bodies[i].rot = turns[i] * bodies[i].rot;
      acc += plane_contact(bodies[i], Vec3::Zero(), m).overlap;
    }
  const double plane = seconds_since(start) * 1e9 / (double(nwalls) * nsteps);
  start = Clock::now();
  for (int k = 0; k < nsteps; ++k)
    for (int i = 0; i < nwalls; ++i) {
      bodies[i].rot = turns[i] * bodies[i].rot;
      const WallContact c = plane_contact(bodies[i], Vec3::Zero(), m);
      acc += c.overlap + surface_inverse_radius(bodies[i], c.point, CurvatureMode::MEAN);
    }
  const double curved = seconds_since(start) * 1e9 / (double(nwalls) * nsteps);
  // the wall fix's step: the protocol (contact, curvature and contact radius, cache)
  std::vector<double> cache(WallCache::SIZE * nwalls, 0.0);
  WallStepSettings protocol;
  start = Clock::now();
  for (int k = 0; k < nsteps; ++k)
    for (int i = 0; i < nwalls; ++i) {
      bodies[i].rot = turns[i] * bodies[i].rot;
      const PlacedBody p = {bodies[i], 0.0, shapes[i].bound_radius};
      WallStep c;
      if (wall_plane_step(p, Vec3::Zero(), m, &cache[WallCache::SIZE * i], protocol, c))
        acc += c.delta + c.contact_radius;
    }
  const double plane_step = seconds_since(start) * 1e9 / (double(nwalls) * nsteps);
  std::printf("%-16s %8.1f %8.1f %8.1f", name, plane, curved, plane_step);

  for (const bool inside : {true, false}) {
    // a cylinder along z through the origin (ends far away): inside, the one-dimensional
    // solution of the wall fix; outside, the ascent
    std::vector<CylinderFace> walls(nwalls);
    std::vector<Vec3> drift(nwalls);
    std::vector<WallContact> contacts(nwalls);
    for (int i = 0; i < nwalls; ++i) {
      const Shape &s = shapes[i];
      const double R = inside ? 5.0 * s.bound_radius : s.bound_radius;
      walls[i] = {Vec3::Zero(), Vec3(0, 0, 1), Vec3::Zero(), -1e6, 1e6, R, inside, false, false};
      const double phi = uniform(0.0, 2.0 * M_PI);
      const Vec3 e(std::cos(phi), std::sin(phi), 0.0);
      Body &b = bodies[i];
      b.rot = rotation();
      const double h = support_function(s, (inside ? 1.0 : -1.0) * (b.rot.transpose() * e));
      b.center = (inside ? walls[i].R - h : walls[i].R + h) * e;
      for (int k = 0; k < 4; ++k) {    // to the overlap 5e-3 avg_radius
        const WallContact c = surface_contact(b, walls[i], {false, Vec3::Zero()});
        b.center += (c.overlap - 5e-3 * s.avg_radius) * c.normal;
      }
      drift[i] = 1e-3 * s.avg_radius * Vec3(-e[1], e[0], uniform(-1.0, 1.0)).normalized();
    }
    // one persistent step of particle i: its turn and drift
    const auto advance = [&](int i) -> Body & {
      Body &b = bodies[i];
      b.rot = turns[i] * b.rot;
      b.center += drift[i];
      return b;
    };
    int cold_it = 0, warm_it = 0, failed = 0;
    start = Clock::now();
    for (int i = 0; i < nwalls; ++i) {
      contacts[i] = surface_contact(bodies[i], walls[i], {false, Vec3::Zero()});
      cold_it += contacts[i].iterations;
    }
    const double cold = seconds_since(start) * 1e9 / nwalls;
    start = Clock::now();
    for (int k = 0; k < nsteps; ++k)
      for (int i = 0; i < nwalls; ++i) {
        const Body &b = advance(i);
        contacts[i] = surface_contact(b, walls[i], {true, contacts[i].body_point});
        warm_it += contacts[i].iterations;
        failed += contacts[i].status != WallStatus::CONVERGED;
        acc += contacts[i].overlap;
      }
    const double warm = seconds_since(start) * 1e9 / (double(nwalls) * nsteps);
    // the same motion once more through the wall fix's step (warm start from its cache); inside
    // (a concave face) once more as the region fix steps it, with the search for a second
    // contact of the face (wall_second_step(); no particle here has one: the search runs at
    // every step while the first touches)
    std::vector<double> second(cache.size(), 0.0);
    std::fill(cache.begin(), cache.end(), 0.0);
    for (int i = 0; i < nwalls; ++i)
      for (int k = 0; k < 3; ++k)
        cache[WallCache::SIZE * i + WallCache::POINT + k] = contacts[i].body_point[k];
    const auto fix_steps = [&](bool with_second) {
      start = Clock::now();
      for (int k = 0; k < nsteps; ++k)
        for (int i = 0; i < nwalls; ++i) {
          const PlacedBody p = {advance(i), 0.0, shapes[i].bound_radius};
          WallStep c, c2;
          if (wall_surface_step(p, walls[i], &cache[WallCache::SIZE * i], protocol, c))
            acc += c.delta + c.contact_radius;
          if (with_second &&
              wall_second_step(p, walls[i], c, &second[WallCache::SIZE * i], protocol, 0.0, c2))
            acc += c2.delta;
        }
      return seconds_since(start) * 1e9 / (double(nwalls) * nsteps);
    };
    const double step = fix_steps(false);
    std::printf(" %9.0f %6.1f %8.0f %6.2f %6d %8.0f", cold, double(cold_it) / nwalls, warm,
                double(warm_it) / (double(nwalls) * nsteps), failed, step);
    if (inside) std::printf(" %8.0f", fix_steps(true));
  }
  std::printf("\n");
  sink = sink + acc;
}

void bench_walls_all(int nwalls, int nsteps)
{
  std::printf("\nwalls, %d particles, %d persistent steps (plane: ns per contact, + curvature "
              "at it, the wall fix's step;\ncylinder inside (R = 5 r) and outside (R = r): new ns, "
              "iterations, warm ns, iterations, failed, the wall fix's warm step ns; inside also "
              "with the search for a second contact, +2nd)\n",
              nwalls, nsteps);
  std::printf("%-16s %8s %8s %8s %9s %6s %8s %6s %6s %8s %8s %9s %6s %8s %6s %6s %8s\n",
              "shape (n1,n2)", "plane", "+curv", "step", "in new", "iter", "warm", "iter", "fail",
              "step", "+2nd", "out new", "iter", "warm", "iter", "fail", "step");
  bench_walls("ellipsoid (2,2)", 2, 2, nwalls, nsteps);
  bench_walls("(4,4)", 4, 4, nwalls, nsteps);
  bench_walls("(8,8)", 8, 8, nwalls, nsteps);
  bench_walls("(4,3)", 4, 3, nwalls, nsteps);
  bench_walls("(8,2)", 8, 2, nwalls, nsteps);
}

}    // namespace

int main(int argc, char **argv)
{
  const int npairs = (argc > 1) ? std::atoi(argv[1]) : 400;
  const int nsteps = (argc > 2) ? std::atoi(argv[2]) : 100;
  if (argc > 3 && std::string(argv[3]) == "walls") {
    bench_walls_all(npairs, nsteps);
    return 0;
  }

  // the per-atom cache of pair granular/superellipsoid is one Particle (a Body and a few
  // more values) and a shape index; one Shape per distinct grain shape
  std::printf("sizes: Shape %zu B (one per distinct grain shape), Body %zu B (one per owned "
              "or ghost atom)\n\n",
              sizeof(Shape), sizeof(Body));
  bench_shape_local();
  bench_obb();

  for (Formulation form : {Formulation::MIDWAY, Formulation::GEOMETRIC}) {
    std::printf("\ncontact solver, %s, %d pairs near contact (overlap ~0.5%% of size), "
                "%d persistent steps\n",
                (form == Formulation::MIDWAY) ? "MIDWAY" : "GEOMETRIC", npairs, nsteps);
    std::printf("%-18s %9s %7s %11s %7s %12s %8s %9s %8s %6s %8s %6s\n", "shape (n1,n2)", "new ns",
                "iter", "warm ns", "iter", "step ns", "failed", "apart ns", "plane ns", "rej",
                "kept ns", "kept");
    bench_solver("ellipsoid (2,2)", 2, 2, form, npairs, nsteps);
    bench_solver("(4,4)", 4, 4, form, npairs, nsteps);
    bench_solver("(3.5,2.5)", 3.5, 2.5, form, npairs, nsteps);
    bench_solver("(8,8)", 8, 8, form, npairs, nsteps);
    bench_solver("(4,3)", 4, 3, form, npairs, nsteps);
  }
  bench_walls_all(npairs, nsteps);
  std::printf("\n(step ns = OBB + warm solve + overlap + contact radius + hertz/viscoelastic/"
              "linear_history force;\n apart ns = warm solve of the pair separated by 1e-3 L, "
              "plane ns = separated_at_guess() from its midway point, rej = share rejected,\n "
              "kept ns = the pair style's solve of it with the plane that rejected it kept, kept = "
              "share proven by that plane)\n");
  return 0;
}
