// clang-format off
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
// clang-format on

/* ----------------------------------------------------------------------
   Region walls of superellipsoid particles: the region adapter of
   superellipsoid_wall.h. Per particle, the faces that Region::surface()
   reports for its centre (cutoff: the bounding radius, plus the reach of a
   model acting beyond contact), each with its own contact and history slot
   (keyed by iwall, as fix wall/gran/region):
   - radius-0 faces (planes, the faces of blocks and prisms, the caps of
     cylinders and cones, the edges and corners of an obstacle): the plane
     through the centre's nearest point S_c normal to m_c = (X_c - S_c)/r,
     exact on a face (wall_plane_step());
   - curved faces: the deepest point by the kernel's ascent
     (wall_surface_step()) with RegionFace as the oracle, or for spheres, the
     sides of cylinders and, where the particle is clear of their rims (or
     reaches past open ones clear of their edges), the insides of cones with
     the kernel's closed-form faces (round_face(),
     inside a cylinder or cone the one-dimensional solution); where S_c lies on
     the rim of an open face (an edge) and the face gives no contact inside
     it, the contact with the rim point S_c (wall_edge_step()).
   The wall's velocity is the region's (Region::velocity_contact()) at the
   wall point of the contact.
------------------------------------------------------------------------- */

#include "fix_wall_gran_region_superellipsoid.h"

#include "atom.h"
#include "comm.h"
#include "domain.h"
#include "error.h"
#include "region.h"
#include "region_block.h"
#include "update.h"

#include "superellipsoid_atoms.h"
#include "superellipsoid_protocol.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

using namespace LAMMPS_NS;
using SuperEllipsoid::ConeFace;
using SuperEllipsoid::CylinderFace;
using SuperEllipsoid::SphereFace;
using SuperEllipsoid::SurfacePoint;
using SuperEllipsoid::Vec3;
using SuperEllipsoid::WallCache;
using SuperEllipsoid::WallStep;

namespace {

constexpr double BIG = 1.0e20;

// the region styles whose faces have closed forms (RegionAxis::style)
enum RegionStyle { OTHER_STYLE, SPHERE_STYLE, CYLINDER_STYLE, CONE_STYLE };

// the bounds of a block region in its own frame (RegBlock keeps them protected: reached as
// members of a class derived from it)
struct BlockBounds : RegBlock {
  using Bound = double RegBlock::*;
  static constexpr Bound xlo = &BlockBounds::xlo, xhi = &BlockBounds::xhi;
  static constexpr Bound ylo = &BlockBounds::ylo, yhi = &BlockBounds::yhi;
  static constexpr Bound zlo = &BlockBounds::zlo, zhi = &BlockBounds::zhi;
};

// history key of the second contact of a concave face: its iwall + SECOND_KEY (beyond any
// region's face numbers)
constexpr int SECOND_KEY = 1 << 20;

/* ----------------------------------------------------------------------
   one curved face of a region as the kernel's oracle: for X on either side,
   the nearest point S of the face, the unit normal m there into the
   particles' side, the face's radius (that of the centre's contact: only
   reported). Only curved contacts (radius != 0) belong to a curved face: on
   the particles' side the region's curved contact of the same iwall,
   m = (X - S)/|X - S|; beyond the wall the nearest curved contact of the
   other side (the region's interior flag flipped, as region union does for
   its sub-regions), m = (S - X)/|S - X|. A point beyond a flat face next to
   the curved one (a cap) has no such contact: not found, the ascent stays on
   the face. A region with open faces reports both sides at once: the side
   of X is then that of the point a probe length from S towards X, by the
   region's inside() (of its closed shape), where the point as far from S
   the other way lies on the other side (S on the face's surface); else (S
   on the rim of an open face: beyond an open face the points are outside
   the region but do not penetrate the face) m points as m_c does. A point
   beyond the face by more than its distance from the centre is on the
   particles' side: no penetration is deeper (the nearest point of a
   particle point across the axis of a narrow cylinder lies on the far
   side of the face). X on the surface (|X - S| = 0) is asked again,
   moved by shift along m_c. The queries' cutoff: 4 bounding radii (a
   surface point of the particle is within 2 of the face: the face is within
   1 of the centre), so that the region skips its far faces.
------------------------------------------------------------------------- */

// the rims of a cylinder or cone region whose axis is known, in space where its motion took
// them now: circles about the axis through `base` (its axial coordinate s0, own frame) along
// `axis`, at the axial coordinates ends[e] with the radii radii[e]
struct RimCircles {
  bool known = false;
  Vec3 base, axis;
  double s0, ends[2], radii[2];
  bool open[2];    // the ends' faces open
  // X beyond an open end's plane (beyond_open_end() with the same arithmetic)
  bool beyond_open_end(const Vec3 &X) const
  {
    const double s = s0 + axis.dot(X - base);
    return (open[0] && s < ends[0]) || (open[1] && s > ends[1]);
  }
  // X within tol of either circle (in its meridian plane)
  bool near(const Vec3 &X, double tol) const
  {
    const Vec3 d = X - base;
    const double along = axis.dot(d), s = s0 + along, r = (d - along * axis).norm();
    for (int e = 0; e < 2; e++)
      if (std::hypot(s - ends[e], r - radii[e]) <= tol) return true;
    return false;
  }
};

struct RegionFace {
  Region *region;
  int iwall;
  Vec3 point, normal;    // S_c and m_c, the centre's nearest point and its normal
  Vec3 centre;           // the particle's centre
  double radius;         // of the centre's contact
  double shift;          // a round-off length of the particle
  double probe;          // a small length of the particle: the sides of a face point
  double cutoff;         // beyond the distance of the particle's surface points from the face
  bool flip;             // the particles' side is the region's outside (see face_of())
  RimCircles rims;       // of a cylinder or cone region with open faces (else not known)
  // the closed form of a cone's side where the region's queries answer by its rims (round_face()
  // 4), where it bounds the queries (second_contact_bounds() and depth_bound() below): they
  // report a particle point in contact only beyond the side itself, outside the infinite cone
  // the closed form measures; beyond an open end's plane within the cone a point is off the face,
  // the probes about the rim (wedge()) finding the closed shape's wedge there, 90 degrees plus or
  // minus the half angle wide, for wedges up to 150 degrees: set for half angles below 53 degrees
  const ConeFace *closed_cone = nullptr;

  mutable int other_side = -1;    // the particle sees the face from the other side: 0, 1, -1
                                  // not yet known (shell_side(), at the first query that needs it)
  mutable int rim = -1;           // S_c on a rim (on_rim(point, normal)): 0, 1, -1 not yet known

  // on_rim(point, normal); where the rims are known, S_c within half a probe length of one (the
  // probes' test in closed form: the edges of a cylinder's or cone's closed shape are its rims)
  bool centre_on_rim() const
  {
    if (rim < 0) rim = (rims.known ? rims.near(point, 0.5 * probe) : on_rim(point, normal)) ? 1 : 0;
    return rim != 0;
  }

  // a region with open faces is a shell with two sides, as LAMMPS' regions are for spheres: a
  // particle whose centre lies off the region's side of the face at its nearest point S (the
  // tangent plane there: beside an open tube, a heap up the outside of a hopper), S on the
  // face, not on an edge (a centre beyond an open face, leaving the tube, its nearest point on
  // the rim, keeps the region's side), meets that face from its own side (helper-28: a grain
  // beside an open tube was pushed in through the wall). Not by the side of the centre itself
  // (above an open cone's top inside its rim the centre is outside the closed shape, S on the
  // side below the rim and the centre on its inner side; helper-29), nor by the sign of the
  // contact's radius (LAMMPS' cone gives the outside of its side a concave one)
  bool shell_side() const
  {
    if (!region->openflag) return false;
    const bool region_side = (region->interior != 0) != flip;
    return inside(point + probe * normal) != region_side && !centre_on_rim();
  }
  // the particles' side is the region's closed shape (not the rest)
  bool particles_inside() const
  {
    if (other_side < 0) other_side = shell_side() ? 1 : 0;
    return ((region->interior != 0) != flip) != (other_side != 0);
  }

  // X inside the region's closed shape (open faces closed; match() is true everywhere then)
  bool inside(const Vec3 &X) const
  {
    double q[3] = {X[0], X[1], X[2]};
    if (region->dynamic) region->inverse_transform(q[0], q[1], q[2]);
    return region->inside(q[0], q[1], q[2]) != 0;
  }

  // S (a point of the surface of a region with open faces) on a rim, the edge of an open face,
  // seen along the unit m from S towards the particle: about a point of a face the region's
  // closed shape fills a half-space, the plane normal to m through S separating it from the
  // rest: inside() a probe length from S is the same along every direction within 80 degrees
  // of m, and the opposite within 80 degrees of -m. About a rim it fills a wedge (the face and
  // the open face's plane), which no plane separates: of the probes 80 degrees off m and off -m
  // in four directions about m, one lies on the wrong side for every wedge up to 150 degrees
  // wide, wherever m points (in the wedge, in the open face's direction, along the face)
  bool on_rim(const Vec3 &S, const Vec3 &m) const
  {
    const bool side = inside(S + probe * m);
    return inside(S - probe * m) == side || wedge(S, m, side, true);
  }
  // the probes off -m of on_rim(), and off m if both; side: inside() along m. Seen from a point
  // beyond the wall, m lies outside the wedge of a rim, and the probes off -m suffice
  bool wedge(const Vec3 &S, const Vec3 &m, bool side, bool both) const
  {
    int least = 0;
    for (int k = 1; k < 3; k++)
      if (std::fabs(m[k]) < std::fabs(m[least])) least = k;
    const Vec3 w1 = m.cross(Vec3::Unit(least)).normalized(), w2 = m.cross(w1);
    const double along = std::cos(80.0 * M_PI / 180.0), off = std::sin(80.0 * M_PI / 180.0);
    for (const Vec3 &w : {w1, Vec3(-w1), w2, Vec3(-w2)}) {
      if (inside(S + probe * (off * w - along * m)) == side) return true;
      if (both && inside(S + probe * (along * m + off * w)) != side) return true;
    }
    return false;
  }

  // the region's curved contact nearest to X: of face iwall if iwall >= 0
  const Region::Contact *nearest(const Vec3 &X, int wall) const
  {
    region->interior ^= flip;
    const int n = region->surface(X[0], X[1], X[2], cutoff);
    region->interior ^= flip;
    const Region::Contact *best = nullptr;
    for (int k = 0; k < n; k++) {
      const Region::Contact &c = region->contact[k];
      if ((wall >= 0 && c.iwall != wall) || c.radius == 0.0) continue;
      if (!best || c.r < best->r) best = &c;
    }
    return best;
  }
  const Region::Contact *beyond(const Vec3 &X) const
  {
    region->interior ^= 1;
    const Region::Contact *c = nearest(X, -1);
    region->interior ^= 1;
    return c;
  }

  // a simple region answers the other side's query only for points on that side, so the side
  // that X lies on by the tangent plane at S_c is asked first (the deepest points of a contact
  // lie beyond the wall: one query instead of two)
  SurfacePoint operator()(const Vec3 &X) const
  {
    SurfacePoint out = {false, X, normal, radius};
    for (int attempt = 0; attempt < 2; attempt++) {
      const Vec3 Y = attempt ? Vec3(X + shift * normal) : X;
      double side = 1.0;
      const Region::Contact *c = nullptr;
      if (normal.dot(Y - point) < 0.0) {
        c = beyond(Y);
        side = -1.0;
        if (!c) {
          c = nearest(Y, iwall);
          side = 1.0;
        }
      } else {
        c = nearest(Y, iwall);
        if (!c) {
          c = beyond(Y);
          side = -1.0;
        }
      }
      if (!c) return out;
      const Vec3 del(c->delx, c->dely, c->delz);
      const double r = del.norm();
      if (!(r > 0.0)) continue;
      out.point = Y - del;
      out.normal = (side / r) * del;
      // open faces: both sides' contacts at once. m is oriented by the region itself where it
      // separates the two sides of S along X - S (a point of the face's surface: one side
      // inside, the other not); where it does not, S is on the rim of an open face and X
      // beyond the open face's plane: off the face (an edge has no sides; the contact with
      // the rim is the centre's, post_force()); a point beyond the face by more than its
      // distance from the centre is on the particles' side (no penetration is deeper: the
      // segment from the centre crosses the face)
      if (region->openflag) {
        if (out.normal.dot(normal) < 0.0) out.normal = -out.normal;
        const Vec3 u = del / r;
        const bool ahead = inside(out.point + probe * u), behind = inside(out.point - probe * u);
        if (ahead == behind) return out;
        const bool particles_side = ahead == particles_inside();
        if ((particles_side ? 1.0 : -1.0) * out.normal.dot(u) < 0.0) out.normal = -out.normal;
        // beyond the wall by the two probes: a rim all the same where the wedge holds one of
        // them (X straight beyond the open face's plane, or X - S along the face)
        if (out.normal.dot(out.point - Y) > 0.0) {
          if (wedge(out.point, u, ahead, false)) return out;
          if (r > (Y - centre).norm()) out.normal = -out.normal;
        }
      }
      out.found = true;
      return out;
    }
    return out;
  }
};

// the clearance of a cone's side answered by the region's queries (wall_second_step(), found
// by argument-dependent lookup), from its closed form (RegionFace::closed_cone); the closed
// form's margin and depth (a single maximum of its depth) are not the queries' and are not taken
SuperEllipsoid::SecondBounds second_contact_bounds(const SuperEllipsoid::Body &b,
                                                   const RegionFace &face, const Vec3 &first,
                                                   double motion)
{
  SuperEllipsoid::SecondBounds out;
  const ConeFace *cone = face.closed_cone;
  if (cone) out.clearance = SuperEllipsoid::second_contact_clearance(b, *cone, first, motion);
  return out;
}

// an upper bound of the depth the region's queries give a particle point X (at local in the body
// frame) of a cone's side, from its closed form (cold_starts()): the closed form's depth, the
// signed distance from the side's line in X's meridian plane, where X lies within the cone (the
// queries' distance from the side's segment is no less) or its foot on that line lies on the
// side (the same distance); beyond an open end's plane the queries report no deeper point
double depth_bound(const RegionFace &face, const SuperEllipsoid::Body &b, const Vec3 &local)
{
  const ConeFace *cone = face.closed_cone;
  if (!cone) return std::numeric_limits<double>::infinity();
  const Vec3 d = b.center + b.rot * local - cone->axis_point;
  const double s = cone->axis.dot(d), r = (d - s * cone->axis).norm();
  const double D = SuperEllipsoid::detail::ray_depth(*cone, d, r), t = cone->generator(r, s);
  if (!(D < 0.0) && !(t >= 0.0 && t <= cone->length()))
    return std::numeric_limits<double>::infinity();
  return D + 1e-9 * (r + std::fabs(s) + cone->R);
}

/* ----------------------------------------------------------------------
   the simple region whose face is face iwall of region r, and that face:
   union and intersect number the faces of their interior contacts (side in)
   after those of the sub-regions before them (cmax each), their exterior
   contacts (side out) by the sub-region alone (any of its faces, seen from
   outside it: flip). Their own exterior query flips every sub-region and
   keeps only points inside the others, which is empty beyond a face of a
   side-in union, so the ascent asks the sub-region itself: near a seam
   between sub-regions the face continues as that sub-region's surface.
------------------------------------------------------------------------- */

void face_of(Region *r, int iwall, Region *&face, int &wall, bool &flip)
{
  face = r;
  wall = iwall;
  flip = false;
  while (face->reglist && face->nregion > 0) {
    Region *sub = nullptr;
    if (face->interior) {
      for (int k = 0; k < face->nregion; k++) {
        if (wall < face->reglist[k]->cmax) {
          sub = face->reglist[k];
          break;
        }
        wall -= face->reglist[k]->cmax;
      }
    } else if (wall >= 0 && wall < face->nregion) {
      sub = face->reglist[wall];
      wall = -1;
      flip = !flip;
    }
    if (!sub) {    // not a face this region reports: the region itself, any face
      wall = -1;
      return;
    }
    face = sub;
  }
}

/* ----------------------------------------------------------------------
   a rotating sub-region of a union or intersect (at any depth), null if none:
   their surface queries (this LAMMPS version) turn such a sub-region's
   surface points once more after Region::surface() has, and index the turn
   from the end of the contact list, before its start where some of the
   sub-region's contacts were left out (heap corruption)
------------------------------------------------------------------------- */

Region *rotating_subregion(Region *r)
{
  for (int k = 0; r->reglist && k < r->nregion; k++) {
    Region *sub = r->reglist[k];
    if (sub->rotateflag && !sub->reglist) return sub;
    if (Region *inner = rotating_subregion(sub)) return inner;
  }
  return nullptr;
}

}    // namespace

// a face in reach of a particle's centre: the region's contact for the centre, the step
struct FixWallGranRegionSuperellipsoid::Face {
  Region::Contact contact;
  WallStep step;
};

// a cylinder or cone region's axis (0, 1, 2: x, y, z of its own frame) through point (its own
// frame), its ends, the slope dR/ds of its side along the axis (0 for a cylinder) and the
// side's radii at the ends; found = false where they could not be found (round_face())
struct FixWallGranRegionSuperellipsoid::RegionAxis {
  Region *region;
  bool found;
  int axis;
  double lo, hi, slope;
  double point[3], r_lo, r_hi;
  int style;    // the region's RegionStyle (find_axis() for cylinders and cones)
  // the side's radius at the axial coordinate s (own frame)
  double radius_at(double s) const { return r_lo + slope * (s - lo); }
  // the axis' point at the axial coordinate s (own frame), in space where the motion took it
  Vec3 on_axis(double s) const
  {
    double c[3] = {point[0], point[1], point[2]};
    c[axis] = s;
    if (region->dynamic) region->forward_transform(c[0], c[1], c[2]);
    return Vec3(c[0], c[1], c[2]);
  }
};

/* ---------------------------------------------------------------------- */

FixWallGranRegionSuperellipsoid::FixWallGranRegionSuperellipsoid(LAMMPS *lmp, int narg,
                                                                 char **arg) :
    FixWallGranSuperellipsoid(lmp, narg, arg),
    region(nullptr), faces(nullptr)
{
  motion_resetflag = 0;
  region = domain->get_region_by_id(idregion);
  faces = new Face[tmax];
}

/* ---------------------------------------------------------------------- */

FixWallGranRegionSuperellipsoid::~FixWallGranRegionSuperellipsoid()
{
  delete[] faces;
}

/* ----------------------------------------------------------------------
   the region again (it may have been redefined between runs), its motion
   reset if it changed or if the restart file's does not fit it (as fix
   wall/gran/region)
------------------------------------------------------------------------- */

void FixWallGranRegionSuperellipsoid::init()
{
  FixWallGranSuperellipsoid::init();

  Region *now = domain->get_region_by_id(idregion);
  if (!now) error->all(FLERR, "{}: region {} does not exist", command, idregion);
  const std::string unsupported = region_unsupported(now, command);
  if (!unsupported.empty()) error->all(FLERR, unsupported);
  if (Region *sub = rotating_subregion(now))
    error->all(FLERR,
               "{}: region {} is a union or intersect of the rotating region {}: LAMMPS' "
               "union and intersect regions do not report the surface of a rotating "
               "sub-region correctly (they turn its points twice and can write beyond their "
               "contact list); rotate a region of its own, one fix per region",
               command, idregion, sub->id);
  // the rims of a side-out region's open faces (a tube's open top seen from outside): a
  // particle on them can sink into the solid or be thrown off (the fix's page, What is not
  // handled)
  if (now && now->openflag && !now->interior && comm->me == 0)
    error->warning(FLERR,
                   "{}: region {} is side out with open faces: contacts at the rims of its open "
                   "faces are not handled",
                   command, idregion);
  if (now != region) {
    if (region_slots(now->tmax) != tmax)
      error->all(FLERR,
                 "{}: region {} was redefined with {} faces a particle can touch, not {}; define "
                 "the fix anew",
                 command, idregion, now->tmax, region->tmax);
    region = now;
    if (comm->me == 0)
      error->warning(FLERR, "{}: region {} changed between runs, resetting its motion", command,
                     idregion);
    region->reset_vel();
  }
  // the screening, the cylinders' and cones' axes and what the searches for second contacts
  // proved out of contact (clearance, margin, depth) start afresh: the region may have changed,
  // and particles may have been moved or turned without velocities between the runs
  axes.clear();
  for (int i = 0; i < atom->nlocal; i++) {
    screen[i][MARGIN] = 0.0;
    for (int k = 0; k < ncontact[i]; k++) {
      double *cache = &history[i][k * slot_size];
      if (walls[i][k] >= SECOND_KEY && cache[WallCache::TOUCH] == 0.0)
        for (int d = 0; d < 3; d++) cache[WallCache::POINT + d] = 0.0;
    }
  }
  if (motion_resetflag) {
    if (comm->me == 0)
      error->warning(FLERR,
                     "{}: region {} is inconsistent with the restart file, resetting its motion",
                     command, idregion);
    region->reset_vel();
    motion_resetflag = 0;
  }
}

/* ----------------------------------------------------------------------
   owned particles of the group whose centre lies beyond the region's surface
------------------------------------------------------------------------- */

int FixWallGranRegionSuperellipsoid::count_beyond()
{
  if (region->dynamic_check()) region->prematch();
  int n = 0;
  for (int i = 0; i < atom->nlocal; i++)
    if ((atom->mask[i] & groupbit) && !region->match(atom->x[i][0], atom->x[i][1], atom->x[i][2]))
      n++;
  return n;
}

/* ----------------------------------------------------------------------
   atom i (no contact with the region, static region) is still out of reach
   of every face by the last query: its centre has moved by less than the
   margin that query left (the distance to a face changes by at most the
   displacement), for a reach up to the one of that query
------------------------------------------------------------------------- */

bool FixWallGranRegionSuperellipsoid::screened(int i, double cutoff) const
{
  const double *sc = screen[i];
  if (!(sc[MARGIN] > 0.0) || cutoff > sc[CUTOFF]) return false;
  const double *xi = atom->x[i];
  const double dx = xi[0] - sc[0], dy = xi[1] - sc[1], dz = xi[2] - sc[2];
  return dx * dx + dy * dy + dz * dz < sc[MARGIN] * sc[MARGIN];
}

/* ----------------------------------------------------------------------
   region->surface() of atom i within cutoff (the faces in reach, in
   region->contact). With screen (static region, no contact of atom i), asked
   within cutoff + the bounding radius first: the nearest face beyond the
   cutoff (by a relative 1e-10 more than round-off) sets the margin for
   screened(); a face at the cutoff or nearer: the query within cutoff itself
------------------------------------------------------------------------- */

static void axis_in_space(Region *r, int along, Vec3 &origin, Vec3 &axis);

int FixWallGranRegionSuperellipsoid::faces_in_reach(int i, double cutoff, bool screen_it)
{
  const double *xi = atom->x[i];
  double *sc = screen[i];
  sc[MARGIN] = 0.0;
  if (screen_it) {
    const double skin = atom->radius[i];
    // LAMMPS' cylinders and cones report no point of their side for a centre exactly on their
    // axis (where it has no nearest point), which would leave the side out of the margin (a
    // grain in a narrow tube, its cap in reach: unseen while it sinks into the side): asked a
    // round-off length off the centre, along a direction no axis of a region takes but by
    // design, the distances less that length (no screening where that point lies beyond the
    // surface: the centre is at the wall)
    const double off = 1.0e-9 * skin;
    const double shift = off * std::sqrt(1.0 + 0.49 + 0.09);
    const double q[3] = {xi[0] + off, xi[1] + 0.7 * off, xi[2] + 0.3 * off};
    const int found =
        region->match(q[0], q[1], q[2]) ? region->surface(q[0], q[1], q[2], cutoff + skin) : -1;
    double nearest = cutoff + skin;
    for (int k = 0; k < found; k++) nearest = std::min(nearest, region->contact[k].r);
    nearest -= shift;
    const double beyond = cutoff * (1.0 + 1.0e-10);
    if (found >= 0 && nearest > beyond) {
      for (int d = 0; d < 3; d++) sc[d] = xi[d];
      sc[MARGIN] = nearest - beyond;
      sc[CUTOFF] = cutoff;
      return 0;
    }
  }
  int found = region->surface(xi[0], xi[1], xi[2], cutoff);
  // a centre exactly on the axis of a cylinder or cone region: LAMMPS reports no point of its
  // side there (no nearest point), and a grain wider than the tube would pass it unopposed;
  // asked a round-off length off the axis, normal to it (the caps' contacts are the same: the
  // shift lies in their planes; not for a cone of variable shape, whose axis is found anew at
  // each use)
  for (int k = 0; k < found; k++)
    if (region->contact[k].radius != 0.0) return found;
  // (the region's entry made at its first use: the search for the axis asks the region itself,
  // the centre's faces asked again)
  const std::size_t axes_known = axes.size();
  const int style = region_entry(region).style;
  if (axes.size() != axes_known) found = region->surface(xi[0], xi[1], xi[2], cutoff);
  // the same for a centre exactly at a sphere region's centre (LAMMPS reports no point there:
  // the whole surface is nearest), asked a round-off length off it
  if (style == SPHERE_STYLE) {
    const double off = 1.0e-9 * atom->radius[i];
    return region->surface(xi[0] + off, xi[1] + 0.7 * off, xi[2] + 0.3 * off, cutoff);
  }
  RegionAxis *known = region->varshape ? nullptr : known_axis(region);
  if (!known) return found;
  Vec3 origin, axis;
  axis_in_space(region, known->axis, origin, axis);
  const Vec3 x(xi[0], xi[1], xi[2]);
  Vec3 d = x - known->on_axis(known->point[known->axis]);
  d -= d.dot(axis) * axis;
  const double rb = atom->radius[i];
  if (!(d.norm() <= 1.0e-12 * rb)) return found;
  const Vec3 q = x + 1.0e-9 * rb * axis.unitOrthogonal();
  return region->surface(q[0], q[1], q[2], cutoff);
}

/* ----------------------------------------------------------------------
   the axis (x, y or z of its own frame), the ends and the side's slope of a
   cylinder or cone region with the particles inside, from the region alone
   (the same in every run and rank): its bounding box's centre is on the
   axis (the box of the moved region is that of its moved corners); the side
   contact of a point off the axis there has, for a cylinder, a zero
   component along the axis only (RegCylinder sets it to 0), for a cone its
   nearest point S at the distance R(S) = -radius/2 from the axis along the
   axis only, and the slope from two such points; the ends are the last
   points inside() along the axis (bisection to adjacent doubles, an INF end
   is LAMMPS' 1e200). found = false where the region has no bounding box or
   the points' contacts do not show the axis
------------------------------------------------------------------------- */

void FixWallGranRegionSuperellipsoid::find_axis(Region *r, RegionAxis &c)
{
  c.found = false;
  if (!r->bboxflag) return;
  double q[3] = {0.5 * (r->extent_xlo + r->extent_xhi), 0.5 * (r->extent_ylo + r->extent_yhi),
                 0.5 * (r->extent_zlo + r->extent_zhi)};
  if (r->dynamic) r->inverse_transform(q[0], q[1], q[2]);
  if (!r->inside(q[0], q[1], q[2])) return;
  // points a little off the axis in directions with three distinct components
  const double span = std::min({r->extent_xhi - r->extent_xlo, r->extent_yhi - r->extent_ylo,
                                r->extent_zhi - r->extent_zlo});
  const double off[3] = {0.11 * span, 0.07 * span, 0.05 * span};
  const bool cone = strcmp(r->style, "cone") == 0;
  int axis = -1;
  double slope = 0.0, radius = 0.0, s_radius = 0.0;    // the side's radius at s_radius
  if (!cone) {
    double p[3] = {q[0] + off[0], q[1] + off[1], q[2] + off[2]};
    const int n = r->surface_interior(p, BIG);
    for (int k = 0; k < n; k++) {
      const Region::Contact &rc = r->contact[k];
      if (rc.radius == 0.0) continue;
      radius = -0.5 * rc.radius;
      const double del[3] = {rc.delx, rc.dely, rc.delz};
      int zeros = 0;
      for (int d = 0; d < 3; d++)
        if (del[d] == 0.0) {
          axis = d;
          zeros++;
        }
      if (zeros != 1) return;
    }
  } else {
    // the side's nearest points of q + off and q - off, with their radii
    double S[2][3], R[2];
    for (int side = 0; side < 2; side++) {
      double p[3];
      for (int d = 0; d < 3; d++) p[d] = q[d] + (side ? -off[d] : off[d]);
      const int n = r->surface_interior(p, BIG);
      int found = 0;
      for (int k = 0; k < n; k++) {
        const Region::Contact &rc = r->contact[k];
        if (rc.radius == 0.0) continue;
        S[side][0] = p[0] - rc.delx;
        S[side][1] = p[1] - rc.dely;
        S[side][2] = p[2] - rc.delz;
        R[side] = -0.5 * rc.radius;
        found++;
      }
      if (found != 1 || !(R[side] > 0.0)) return;
    }
    for (int k = 0; k < 3; k++) {
      bool on = true;
      for (int side = 0; side < 2; side++) {
        double d2 = 0.0;
        for (int d = 0; d < 3; d++)
          if (d != k) d2 += (S[side][d] - q[d]) * (S[side][d] - q[d]);
        on = on && std::fabs(std::sqrt(d2) - R[side]) <= 1e-9 * R[side];
      }
      if (on) {
        if (axis >= 0) return;
        axis = k;
      }
    }
    if (axis < 0 || S[1][axis] == S[0][axis]) return;
    slope = (R[1] - R[0]) / (S[1][axis] - S[0][axis]);
    radius = R[0];
    s_radius = S[0][axis];
  }
  if (axis < 0 || !(radius > 0.0)) return;
  double a[3] = {q[0], q[1], q[2]};
  const auto in = [&](double s) {
    a[axis] = s;
    return r->inside(a[0], a[1], a[2]) != 0;
  };
  const double s0 = q[axis];
  double ends[2];
  for (int side = 0; side < 2; side++) {
    const double dir = side ? 1.0 : -1.0;
    double good = s0, step = std::max(std::fabs(s0), span), bad = s0 + dir * step;
    while (in(bad) && std::fabs(bad) < 1e300) {
      good = bad;
      step *= 2.0;
      bad = good + dir * step;
    }
    for (;;) {
      const double mid = 0.5 * (good + bad);
      if (mid == good || mid == bad) break;
      (in(mid) ? good : bad) = mid;
    }
    ends[side] = good;
  }
  c = {r,
       true,
       axis,
       ends[0],
       ends[1],
       slope,
       {q[0], q[1], q[2]},
       radius + slope * (ends[0] - s_radius),
       radius + slope * (ends[1] - s_radius),
       c.style};
}

// the origin of region r's own frame and its unit axis `axis` (0, 1, 2) in space, where the
// region's motion has taken them now
static void axis_in_space(Region *r, int along, Vec3 &origin, Vec3 &axis)
{
  double o[3] = {0.0, 0.0, 0.0}, t[3] = {0.0, 0.0, 0.0};
  t[along] = 1.0;
  axis = Vec3::Unit(along);
  if (r->dynamic) {
    r->forward_transform(o[0], o[1], o[2]);
    if (r->rotateflag) {
      r->forward_transform(t[0], t[1], t[2]);
      axis = Vec3(t[0] - o[0], t[1] - o[1], t[2] - o[2]).normalized();
    }
  }
  origin = Vec3(o[0], o[1], o[2]);
}

// the axis of cylinder or cone region r, found at its first use (a cone of variable shape: at
// every call, for its radii now); nullptr for other regions and where it cannot be found
FixWallGranRegionSuperellipsoid::RegionAxis *FixWallGranRegionSuperellipsoid::known_axis(Region *r)
{
  RegionAxis &known = region_entry(r);
  if (known.style != CYLINDER_STYLE && known.style != CONE_STYLE) return nullptr;
  if (r->varshape) find_axis(r, known);
  return known.found ? &known : nullptr;
}

// the entry of region r, made at its first use: its style, and its axis where it has one (asked
// at every contact: the region's style compared once)
FixWallGranRegionSuperellipsoid::RegionAxis &
FixWallGranRegionSuperellipsoid::region_entry(Region *r)
{
  for (RegionAxis &c : axes)
    if (c.region == r) return c;
  int style = OTHER_STYLE;
  if (strcmp(r->style, "sphere") == 0) style = SPHERE_STYLE;
  if (strcmp(r->style, "cylinder") == 0) style = CYLINDER_STYLE;
  if (strcmp(r->style, "cone") == 0) style = CONE_STYLE;
  axes.push_back({r, false, 0, 0.0, 0.0, 0.0, {0.0, 0.0, 0.0}, 0.0, 0.0, style});
  RegionAxis &known = axes.back();
  if ((style == CYLINDER_STYLE || style == CONE_STYLE) && !r->varshape) find_axis(r, known);
  return known;
}

// the contact of a particle with the rim of an open face of cylinder or cone region r (the
// rim whose circle is nearest to the region's point S = centre - del, space frame), or with
// the rim of a closed face where S lies on it (an edge of the closed shape seen from outside:
// a centre beside the region's side beyond that face's plane): the circle's deepest point
// inside the particle (circle_contact()); with ntaken contacts taken
// (found before), the deepest maximum a quarter of the average radius or more from the wall
// point of each (the face's further contacts, as wall_second_step() keeps them apart). False for
// other regions and where r's axis cannot be found (the caller takes the rim point S itself)
bool FixWallGranRegionSuperellipsoid::rim_contact(Region *r, const SuperEllipsoid::Body &body,
                                                  const double *del,
                                                  SuperEllipsoid::WallContact &contact,
                                                  const SuperEllipsoid::WallContact *taken,
                                                  int ntaken)
{
  Vec3 away[SuperEllipsoid::MAX_FACE_CONTACTS];
  ntaken = std::min(ntaken, SuperEllipsoid::MAX_FACE_CONTACTS);
  for (int k = 0; k < ntaken; k++) away[k] = taken[k].wall_point;
  const double apart = 0.25 * body.shape->avg_radius;
  if (auto *block = dynamic_cast<RegBlock *>(r)) {
    // the rim of a block's open faces: its edges between an open and a closed face (faces
    // 2 a + side normal to the own frame's axis a), each along the third axis c; the deepest
    // point of any of them inside the particle (segment_contact()), its further cuts those of
    // the others or of the same edge apart from the contacts taken (a grain across a corner of
    // the rim touches both edges; the region reports one point of the rim for its centre)
    using B = BlockBounds;
    const double lo[3] = {block->*B::xlo, block->*B::ylo, block->*B::zlo};
    const double hi[3] = {block->*B::xhi, block->*B::yhi, block->*B::zhi};
    bool found = false;
    for (int a = 0; a < 3; a++)
      for (int b = a + 1; b < 3; b++)
        for (int sa = 0; sa < 2; sa++)
          for (int sb = 0; sb < 2; sb++) {
            if ((r->open_faces[2 * a + sa] != 0) == (r->open_faces[2 * b + sb] != 0)) continue;
            const int c = 3 - a - b;
            double q0[3], q1[3];
            q0[a] = q1[a] = sa ? hi[a] : lo[a];
            q0[b] = q1[b] = sb ? hi[b] : lo[b];
            q0[c] = lo[c];
            q1[c] = hi[c];
            if (r->dynamic) {
              r->forward_transform(q0[0], q0[1], q0[2]);
              r->forward_transform(q1[0], q1[1], q1[2]);
            }
            const SuperEllipsoid::WallContact edge = SuperEllipsoid::segment_contact(
                body, Vec3(q0[0], q0[1], q0[2]), Vec3(q1[0], q1[1], q1[2]),
                (ntaken > 0) ? away : nullptr, apart, ntaken);
            if (edge.status == SuperEllipsoid::WallStatus::NO_SURFACE) continue;
            if (!found || edge.overlap > contact.overlap) contact = edge;
            found = true;
          }
    if (!found) contact = SuperEllipsoid::detail::no_contact(body, 0);
    return true;
  }
  RegionAxis *known = known_axis(r);
  if (!known) return false;
  Vec3 origin, axis;
  axis_in_space(r, known->axis, origin, axis);
  const Vec3 S = body.center - Vec3(del[0], del[1], del[2]);
  int end = -1;
  Vec3 centre[2];
  double off[2];
  for (int e = 0; e < 2; e++) {
    centre[e] = known->on_axis(e ? known->hi : known->lo);
    const Vec3 d = S - centre[e];
    const double along = d.dot(axis);
    const double radial = (d - along * axis).norm() - (e ? known->r_hi : known->r_lo);
    off[e] = along * along + radial * radial;
    if (r->open_faces[e] && (end < 0 || off[e] < off[end])) end = e;
  }
  const double on = 1e-20 * (1.0 + S.squaredNorm());    // S on the circle, to round-off
  for (int e = 0; e < 2; e++)
    if (!r->open_faces[e] && off[e] <= on && (end < 0 || off[e] < off[end])) end = e;
  if (end < 0) return false;
  const double rho = end ? known->r_hi : known->r_lo;
  if (!(rho > 0.0)) return false;
  if (ntaken > 0)
    contact = SuperEllipsoid::circle_contact(body, centre[end], axis, rho, away, apart, ntaken);
  else
    contact = SuperEllipsoid::circle_contact(body, centre[end], axis, rho);
  return true;
}

// a particle of bounding radius rb spans an open rim of cylinder or cone region r: rb half
// the rim's radius or more (the rule of a concave face, up to four cuts; false where the axis
// is unknown)
bool FixWallGranRegionSuperellipsoid::spans_rim(Region *r, double rb)
{
  RegionAxis *known = known_axis(r);
  if (!known) return false;
  for (int e = 0; e < 2; e++)
    if (r->open_faces[e] && rb >= 0.5 * (e ? known->r_hi : known->r_lo)) return true;
  return false;
}

// the point S (space frame) lies in the plane of a closed cap of cylinder or cone region r
// (to round-off): a flat contact there is that cap's, not an open face's rim (false for other
// regions and where r's axis cannot be found)
bool FixWallGranRegionSuperellipsoid::on_closed_cap(Region *r, const double *point)
{
  const Vec3 S(point[0], point[1], point[2]);
  RegionAxis *known = known_axis(r);
  if (!known) return false;
  Vec3 origin, axis;
  axis_in_space(r, known->axis, origin, axis);
  const double tol = 1e-10 * (1.0 + S.norm());
  for (int e = 0; e < 2; e++)
    if (!r->open_faces[e] &&
        std::fabs(axis.dot(S - known->on_axis(e ? known->hi : known->lo))) <= tol)
      return true;
  return false;
}

// X (space frame) about the axis of cylinder or cone region r (known its axis): the unit axis in
// space, X's offset from the axis point at the own frame's axial coordinate s0 of known->point,
// and X's axial coordinate in the own frame, s0 + axis.offset (Axis: RegionAxis)
struct AxialPoint {
  Vec3 axis, offset;
  double s0, s;
};
template <class Axis> static AxialPoint about_axis(Region *r, const Axis &known, const Vec3 &X)
{
  AxialPoint a;
  Vec3 origin;
  axis_in_space(r, known.axis, origin, a.axis);
  a.s0 = known.point[known.axis];
  a.offset = X - known.on_axis(a.s0);
  a.s = a.s0 + a.axis.dot(a.offset);
  return a;
}

// the rims of cylinder or cone region r, its axis `known` (not known for a null axis: other
// regions, and where r's axis cannot be found)
template <class Axis> static RimCircles rim_circles(Region *r, const Axis *known)
{
  RimCircles c;
  if (!known) return c;
  Vec3 origin;
  axis_in_space(r, known->axis, origin, c.axis);
  c.s0 = known->point[known->axis];
  c.base = known->on_axis(c.s0);
  c.ends[0] = known->lo;
  c.ends[1] = known->hi;
  c.radii[0] = known->r_lo;
  c.radii[1] = known->r_hi;
  c.open[0] = r->open_faces[0] != 0;
  c.open[1] = r->open_faces[1] != 0;
  c.known = true;
  return c;
}

// the centre (space frame) lies beyond the side of cylinder or cone region r seen from the
// particles' side (flip: that is the region's outside): outside the side's radius at its axial
// coordinate (clamped to the side's ends) for particles inside, within it for particles
// outside (false for other regions and where r's axis cannot be found)
bool FixWallGranRegionSuperellipsoid::beyond_side(Region *r, bool flip, const double *centre)
{
  RegionAxis *known = known_axis(r);
  if (!known) return false;
  const AxialPoint c = about_axis(r, *known, Vec3(centre[0], centre[1], centre[2]));
  const double perp = (c.offset - c.axis.dot(c.offset) * c.axis).norm();
  const double at = std::min(std::max(c.s, known->lo), known->hi);
  return (perp > known->radius_at(at)) == ((r->interior != 0) != flip);
}

// X (space frame) lies beyond an open end's plane of cylinder or cone region r (false for other
// regions and where r's axis cannot be found)
bool FixWallGranRegionSuperellipsoid::beyond_open_end(Region *r, const double *X)
{
  RegionAxis *known = known_axis(r);
  if (!known) return false;
  const double sx = about_axis(r, *known, Vec3(X[0], X[1], X[2])).s;
  return (r->open_faces[0] && sx < known->lo) || (r->open_faces[1] && sx > known->hi);
}

// X (space frame) lies beyond an open face's plane of block region r, outside the block's slab
// normal to that face (false for other regions)
bool FixWallGranRegionSuperellipsoid::beyond_open_face(Region *r, const double *X)
{
  auto *block = dynamic_cast<RegBlock *>(r);
  if (!block) return false;
  double q[3] = {X[0], X[1], X[2]};
  if (r->dynamic) r->inverse_transform(q[0], q[1], q[2]);
  using B = BlockBounds;
  const double lo[3] = {block->*B::xlo, block->*B::ylo, block->*B::zlo};
  const double hi[3] = {block->*B::xhi, block->*B::yhi, block->*B::zhi};
  for (int f = 0; f < 6; f++)
    if (r->open_faces[f] && ((f % 2) ? q[f / 2] > hi[f / 2] : q[f / 2] < lo[f / 2])) return true;
  return false;
}

// the segment from the centre to X (space frame) passes through the inside of cylinder or cone
// region r's closed shape (a convex body), its radius widened by slack: over the part of the
// segment between the ends' planes where the radius is positive (t in [t0, t1]), the least of
// q(t) = |X_perp(t)|^2 - (R(s(t)) + slack)^2, a quadratic in t, is negative (false for other
// regions and where r's axis cannot be found)
bool FixWallGranRegionSuperellipsoid::passes_inside(Region *r, const double *from, const double *to,
                                                    double slack)
{
  const Vec3 centre(from[0], from[1], from[2]), X(to[0], to[1], to[2]);
  RegionAxis *known = known_axis(r);
  if (!known) return false;
  const AxialPoint from_centre = about_axis(r, *known, centre);
  const Vec3 &axis = from_centre.axis, &c = from_centre.offset, d = X - centre;
  const double s0 = from_centre.s, sd = axis.dot(d);
  const Vec3 p0 = c - axis.dot(c) * axis, pd = d - sd * axis;
  // the radius along the segment, ra + rb t; each linear bound a + b t >= 0 narrows [t0, t1]
  const double ra = known->radius_at(s0) + slack, rb = known->slope * sd;
  double t0 = 0.0, t1 = 1.0;
  const auto keep = [&](double a, double b) {
    if (b > 0.0)
      t0 = std::max(t0, -a / b);
    else if (b < 0.0)
      t1 = std::min(t1, -a / b);
    else if (a < 0.0)
      t1 = -1.0;
  };
  keep(s0 - known->lo, sd);
  keep(known->hi - s0, -sd);
  keep(ra, rb);
  if (!(t0 < t1)) return false;
  const double A = pd.squaredNorm() - rb * rb, B = 2.0 * (p0.dot(pd) - ra * rb),
               C = p0.squaredNorm() - ra * ra;
  const auto q = [&](double t) {
    return (A * t + B) * t + C;
  };
  double least = std::min(q(t0), q(t1));
  if (A > 0.0) {
    const double vertex = -B / (2.0 * A);
    if (vertex > t0 && vertex < t1) least = std::min(least, q(vertex));
  }
  return least < 0.0;
}

// the contact of a particle with the side of cylinder or cone region r (side in) where the
// region does not report it (the centre beyond an open end: the region reports the rim's
// point only), the side in closed form from its axis, warm started from the body point at
// (zero: cold); false for other regions, where r's axis cannot be found, and where no point
// of the particle's bounding sphere reaches the side
bool FixWallGranRegionSuperellipsoid::side_contact(Region *r, const SuperEllipsoid::Body &body,
                                                   const double *at,
                                                   SuperEllipsoid::WallContact &contact)
{
  RegionAxis *known = known_axis(r);
  if (!known || !r->interior) return false;
  Vec3 origin, axis;
  axis_in_space(r, known->axis, origin, axis);
  const double s = known->point[known->axis];    // the point's axial coordinate, own frame
  const Vec3 point = known->on_axis(s);
  // no point of the particle within the side's radius over its axial range: no contact (the
  // bounding sphere's farthest radius and axial range against the side's least radius there)
  const Vec3 d = body.center - point;
  const double along = axis.dot(d), perp = (d - along * axis).norm();
  const double rb = body.shape->bound_radius;
  const double from = std::max(s + along - rb, known->lo), to = std::min(s + along + rb, known->hi);
  if (!(from <= to)) return false;
  const double least = std::min(known->radius_at(from), known->radius_at(to));
  if (perp + rb < least) return false;
  SuperEllipsoid::WallGuess guess;
  guess.point = Vec3(at[0], at[1], at[2]);
  guess.valid = guess.point != Vec3::Zero();
  if (strcmp(r->style, "cylinder") == 0) {
    SuperEllipsoid::CylinderFace face;
    face.axis_point = point;
    face.axis = axis;
    face.origin = origin;
    face.lo = known->lo;
    face.hi = known->hi;
    face.R = known->r_lo;
    face.inside = true;
    face.open_lo = r->open_faces[0] != 0;
    face.open_hi = r->open_faces[1] != 0;
    contact = SuperEllipsoid::surface_contact(body, face, guess);
    return true;
  }
  SuperEllipsoid::ConeFace face;
  const double R = known->radius_at(s);
  face.axis_point = point;
  face.axis = axis;
  face.R = R;
  face.cos_a = 1.0 / std::sqrt(1.0 + known->slope * known->slope);
  face.sin_a = known->slope * face.cos_a;
  face.lo = known->lo - s;
  face.hi = known->hi - s;
  face.radius = -2.0 * face.radius_at(axis.dot(body.center - point));
  face.open_lo = r->open_faces[0] != 0;
  face.open_hi = r->open_faces[1] != 0;
  contact = SuperEllipsoid::surface_contact(body, face, guess);
  return true;
}

/* ----------------------------------------------------------------------
   the closed form of face wall of region r (face_of(): a region itself or
   a sub-region of a union or intersect) for a particle (body) whose curved
   contact with it is del (from its nearest point S_c to the centre), with
   the contact's radius: 1 (sphere, SphereFace), 2 (the side of a cylinder
   with the particles inside, CylinderFace), 3 (the side of a cone with the
   particles inside, ConeFace, where the particle's bounding sphere is clear
   of its rims, or reaches past an open one but not its circle, and the
   cone's radii, ends and centre are not variables; 4 where its circle cuts
   into that sphere: the region oracle answers, cone filled for the bounds of
   its second contact), 0 where the region oracle answers (other regions, cylinders and cones with
   the particles outside, a face seen from its other side (flip), a cylinder
   or cone whose axis find_axis() could not find, S_c not on a cone's side
   but on a rim). The centre of a sphere is S_c -+ R m_c, m_c = del/|del|; a
   point of a cylinder's axis S_c + R m_c, of a cone's axis S_c + R(S_c)
   times the unit part of m_c normal to the axis (m_c = sin(alpha) axis -
   cos(alpha) u); their axis, ends and slope found once per run, their motion
   now (forward_transform())
------------------------------------------------------------------------- */

int FixWallGranRegionSuperellipsoid::round_face(Region *r, int wall, bool flip,
                                                const SuperEllipsoid::Body &body, const double *del,
                                                double radius, SphereFace &sphere,
                                                CylinderFace &cylinder, ConeFace &cone)
{
  if (flip || wall < 0 || radius == 0.0) return 0;
  const bool inside = r->interior != 0;
  if (inside != (radius < 0.0)) return 0;
  const Vec3 d(del[0], del[1], del[2]);
  const double dist = d.norm();
  if (!(dist > 0.0)) return 0;
  const Vec3 S = body.center - d, m = d / dist;
  const int style = region_entry(r).style;
  if (style == SPHERE_STYLE) {
    sphere.R = std::fabs(radius);
    sphere.inside = inside;
    sphere.centre = S + (inside ? sphere.R : -sphere.R) * m;
    return 1;
  }
  const bool is_cone = style == CONE_STYLE;
  if (!inside || wall != 2 || (is_cone && r->varshape)) return 0;
  RegionAxis *known = known_axis(r);
  if (!known) return 0;

  // the axis and the frame's origin in space (the region's motion now)
  Vec3 origin, axis;
  axis_in_space(r, known->axis, origin, axis);
  const double R = 0.5 * std::fabs(radius);
  if (!is_cone) {
    cylinder.axis = axis;
    cylinder.origin = origin;
    cylinder.axis_point = S + R * m;
    cylinder.lo = known->lo;
    cylinder.hi = known->hi;
    cylinder.R = R;
    cylinder.inside = true;
    cylinder.open_lo = r->open_faces[0] != 0;
    cylinder.open_hi = r->open_faces[1] != 0;
    return 2;
  }
  const double cos_a = 1.0 / std::sqrt(1.0 + known->slope * known->slope),
               sin_a = known->slope * cos_a;
  const Vec3 normal = m - m.dot(axis) * axis;
  const double n = normal.norm();
  if (!(n > 0.0) || std::fabs(m.dot(axis) - sin_a) > 1e-9) return 0;
  cone.axis = axis;
  cone.axis_point = S + (R / n) * normal;
  cone.R = R;
  cone.cos_a = cos_a;
  cone.sin_a = sin_a;
  const double s = axis.dot(cone.axis_point - origin);
  cone.lo = known->lo - s;
  cone.hi = known->hi - s;
  cone.radius = radius;
  cone.open_lo = r->open_faces[0] != 0;
  cone.open_hi = r->open_faces[1] != 0;
  if (!SuperEllipsoid::detail::ray_applies(body, cone)) return 0;
  // past an open rim: beyond it the region's side (its queries) continues as the rim's edge,
  // depths measured from the rim, where the closed form has no points. The two agree where
  // no point of the rim's circle lies in the bounding sphere (none inside the particle); else
  // the queries answer (an orifice's edge cutting into a grain: helper-20)
  const Vec3 dc = body.center - cone.axis_point;
  const double sc = axis.dot(dc), rc = (dc - sc * axis).norm(), rb = body.shape->bound_radius;
  for (const double end : {cone.lo, cone.hi}) {
    const double r_end = cone.radius_at(end);
    if ((sc - end) * (sc - end) + (rc - r_end) * (rc - r_end) <= rb * rb) return 4;
  }
  return 3;
}

/* ---------------------------------------------------------------------- */

void FixWallGranRegionSuperellipsoid::post_force(int /*vflag*/)
{
  prepare_step();

  // the region's motion now; set_velocity() also moves its previous position to this step
  const int dynamic = region->dynamic_check();
  if (dynamic) {
    region->prematch();
    region->set_velocity();
  }

  double **x = atom->x;
  const double *radius = atom->radius;
  const int *mask = atom->mask;
  const int nlocal = atom->nlocal;

  Scratch &s = scratch[0];
  Particle p;
  std::vector<int> iwall(tmax);
  std::vector<int> first(tmax);            // of each further contact, its face
  std::vector<int> rank(tmax);             // and its rank: 1 its second contact, 2 its third, ...
  std::vector<Region *> open_rim(tmax);    // of each flat face of a region with open faces
  SphereFace sphere_face;
  CylinderFace cylinder_face;
  ConeFace cone_face;
  // the searches for the further contacts of a particle that spans a concave face start from
  // all seeds (the deepest few may all lie at its first contact, the other side's missed)
  SuperEllipsoid::WallStepSettings spanning = *settings;
  spanning.surface.starts = SuperEllipsoid::detail::MAX_SEEDS;
  for (int i = 0; i < nlocal; i++) {
    if (!(mask[i] & groupbit)) continue;

    // the faces in reach of the bounding sphere; a centre beyond the surface: no contact
    // (a static region's faces are asked only when the particle may have come in reach)
    const double cutoff = radius[i] + reach(i);
    const bool screen_it = !dynamic && ncontact[i] == 0;
    int nc = 0;
    if (region->match(x[i][0], x[i][1], x[i][2])) {
      if (screen_it && screened(i, cutoff)) continue;
      nc = faces_in_reach(i, cutoff, screen_it);
      if (nc > region->tmax)
        error->one(FLERR, "{}: atom {} is in reach of {} faces of region {}, at most {} expected",
                   command, atom->tag[i], nc, idregion, region->tmax);
    } else {
      s.stats[STAT_BEYOND] += 1.0;
    }
    // the faces, then a second contact of each concave one (radius < 0) and of each flat one of
    // a region with open faces (the rim's second cut, below), then up to MAX_FACE_CONTACTS in
    // all of one concave face that the particle spans (its bounding radius a quarter of the
    // face's LAMMPS radius or more, half the radius of a cylinder: a block in a tube touches it
    // at its four edges; a convex grain much smaller than the face touches it in two places at
    // most, which must then be nearly opposite on it), keyed apart
    int n = nc;
    for (int k = 0; k < nc; k++) {
      faces[k].contact = region->contact[k];
      iwall[k] = region->contact[k].iwall;
      open_rim[k] = nullptr;
      if (region->contact[k].radius == 0.0) {
        Region *face_region;
        int face_wall;
        bool flip;
        face_of(region, iwall[k], face_region, face_wall, flip);
        if (face_region->openflag) open_rim[k] = face_region;
      }
      if (region->contact[k].radius < 0.0 || open_rim[k]) {
        faces[n].contact = region->contact[k];
        iwall[n] = SECOND_KEY + iwall[k];
        rank[n] = 1;
        first[n++] = k;
      }
    }
    for (int k = 0; k < nc; k++) {
      const double rk = region->contact[k].radius;
      const bool spans = (rk < 0.0 && radius[i] >= -0.25 * rk) ||
          (open_rim[k] && spans_rim(open_rim[k], radius[i]));
      if (!spans) continue;
      for (int m = 2; m < SuperEllipsoid::MAX_FACE_CONTACTS; m++) {
        faces[n].contact = region->contact[k];
        iwall[n] = m * SECOND_KEY + iwall[k];
        rank[n] = m;
        first[n++] = k;
      }
      break;
    }
    const int *slot = match_slots(i, iwall.data(), n, s);
    if (nc == 0) continue;
    for (int j = nc; j < n; j++) faces[j].step.solved = faces[j].step.geometry = false;

    // the contact geometry of each face (the oracle's calls overwrite region->contact)
    gather(i, shape_index(i), p);
    // how far a point of the particle can have moved since the last step, for the second
    // contacts of concave faces (a moving region: unknown, -1)
    const double *v = atom->v[i];
    const double approach = dynamic
        ? -1.0
        : (std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) +
           std::sqrt(p.omega[0] * p.omega[0] + p.omega[1] * p.omega[1] + p.omega[2] * p.omega[2]) *
               p.placed.body.shape->bound_radius) *
            update->dt;
    const Vec3 centre(x[i][0], x[i][1], x[i][2]);
    bool curved = false;
    // further contact j out of contact, its cache as of a contact never seen
    const auto forget = [&](int j) {
      double *cache_j = &history[i][slot[j] * slot_size];
      WallStep &further = faces[j].step;
      further.solved = further.geometry = further.touching = false;
      cache_j[WallCache::TOUCH] = 0.0;
      if (settings->update)
        for (int d = 0; d < 3; d++) cache_j[WallCache::POINT + d] = 0.0;
    };
    // the further contacts of face k where its contact is the rim's circle `rim` (or, beyond
    // the open end, the side's contact): those of a concave face (stepped: wall_second_step())
    // kept where they lie inside the face apart from the rim's, the others the rim's further
    // cuts, each apart from the contacts before it (a flat face across the rim cut at both its
    // edges, a block spanning the rim at its four edges, with the centre on either side of the
    // open face's plane; the slots in turn), the cuts' radius wall_radius; none without rim
    const auto rim_further = [&](int k, Region *face_region, const double *rdel,
                                 const SuperEllipsoid::WallContact *rim, double wall_radius,
                                 bool stepped) {
      SuperEllipsoid::WallContact taken[SuperEllipsoid::MAX_FACE_CONTACTS];
      int ntaken = 0;
      // a first cut out of touch still has further cuts: the circle's deepest sample, refined,
      // can be the shallower of two cuts (a rod across a tube's mouth lifting off the near rim
      // while it sinks into the far one, found again 0.05 deep, helper-32: energy +13%); a rim
      // with no point in the bounding sphere has none
      if (rim && rim->status == SuperEllipsoid::WallStatus::NO_SURFACE) rim = nullptr;
      if (rim) taken[ntaken++] = *rim;
      const double apart = 0.25 * p.placed.body.shape->avg_radius;
      for (int j = nc; j < n; j++) {
        if (first[j] != k) continue;
        double *further = &history[i][slot[j] * slot_size];
        WallStep &s2 = faces[j].step;
        if (!stepped) s2.was_touching = further[WallCache::TOUCH] != 0.0;
        if (rim && stepped && s2.geometry && s2.touching && s2.converged && !s2.off_face &&
            (s2.contact.point - rim->point).norm() > apart) {
          taken[ntaken++] = s2.contact;
          continue;
        }
        SuperEllipsoid::WallContact cut;
        if (rim && rim_contact(face_region, p.placed.body, rdel, cut, taken, ntaken) &&
            cut.touching) {
          cut.wall_radius = wall_radius;
          further[WallCache::TOUCH] = s2.was_touching ? 1.0 : 0.0;
          SuperEllipsoid::wall_contact_step(p.placed, cut, further, *settings, s2);
          s2.solved = false;
          taken[ntaken++] = cut;
        } else {
          forget(j);
        }
      }
    };
    bool block_rim = false;    // a block's rim contact taken for a face (once per particle)
    for (int k = 0; k < nc; k++) {
      const Region::Contact &rc = faces[k].contact;
      WallStep &c = faces[k].step;
      double *cache = &history[i][slot[k] * slot_size];
      const Vec3 del(rc.delx, rc.dely, rc.delz);
      const double r = del.norm();
      if (!(r > 0.0)) {    // the centre on the surface: no normal
        c.solved = c.geometry = false;
        continue;
      }
      const Vec3 m = del / r;
      Region *face_region;
      int face_wall;
      bool flip;
      face_of(region, rc.iwall, face_region, face_wall, flip);
      RegionFace face = {face_region,
                         face_wall,
                         centre - del,
                         m,
                         centre,
                         rc.radius,
                         1e-12 * p.placed.body.shape->avg_radius,
                         1e-6 * p.placed.body.shape->avg_radius,
                         4.0 * p.placed.body.shape->bound_radius,
                         flip,
                         face_region->openflag ? rim_circles(face_region, known_axis(face_region))
                                               : RimCircles()};
      // a contact of a cylinder's or cone's side that is no point of it: beyond an open end's
      // plane (the side continued in the air over the open end: a rod hovering over a cone's
      // narrow open top, helper-31), or, with the centre beyond an open end, one where the
      // segment from the centre to it does not pass through the tube, missing it by more than
      // the contact's depth (at most 5% of the average radius: a contact at the rim, as of a
      // grain wider than the tube pressed into its open end): the grain's part beside the tube,
      // reached over the rim (a rod lying across a tube's mouth, its ends hanging beside it,
      // helper-29: energy 3.8 to 3846; one across a cone's narrow open top, its end beside the
      // cone at the top's plane 0.37 deep, helper-31: energy 9 to 1130)
      const auto off_open_end = [&](const SuperEllipsoid::WallContact &wc) {
        if (!face_region->openflag) return false;
        const auto beyond = [&](const Vec3 &X) {
          return face.rims.known ? face.rims.beyond_open_end(X)
                                 : beyond_open_end(face_region, X.data());
        };
        if (beyond(wc.point)) return true;
        return beyond(centre) &&
            !passes_inside(face_region, x[i], wc.point.data(),
                           std::min(wc.overlap, 0.05 * p.placed.body.shape->avg_radius));
      };
      if (rc.radius == 0.0) {
        // a region with open faces reports the rim of an open face as a flat contact where the
        // centre lies beyond the open face (its exterior query: the rim point nearest the
        // centre, no curvature): that is the rim's contact (rim_contact(), else the rim
        // point's, edge_contact(); for a sphere both are the plane's), not the plane through
        // the point normal to the centre's direction, which cuts into a particle that the rim
        // does not touch (an elongated grain leaving an open tube was thrown off by it)
        if (face_region->openflag && face.centre_on_rim() &&
            !on_closed_cap(face_region, Vec3(centre - del).data())) {
          const double rdel[3] = {rc.delx, rc.dely, rc.delz};
          SuperEllipsoid::WallContact rim, side;
          bool reported = false;    // the region's side itself (the curved face's rules)
          for (int j = 0; j < nc; j++) {
            Region *other;
            int other_wall;
            bool other_flip;
            face_of(region, faces[j].contact.iwall, other, other_wall, other_flip);
            reported = reported ||
                (j != k && faces[j].contact.radius != 0.0 && other == face_region);
          }
          // the first contact, if the rim's circle or the side: the rim's further cuts apart from it
          const SuperEllipsoid::WallContact *cut_by = nullptr;
          if (reported) {
            SuperEllipsoid::wall_contact_step(p.placed,
                                              SuperEllipsoid::detail::no_contact(p.placed.body, 0),
                                              cache, *settings, c);
          } else if (!block_rim && rim_contact(face_region, p.placed.body, rdel, rim)) {
            block_rim = dynamic_cast<RegBlock *>(face_region) != nullptr;
            // the side's contact where it lies inside the side (a grain reaching back into the
            // tube), else the rim's: the rules of a curved face's contact by its rim
            const double *at = cache + WallCache::POINT;
            int iterations = rim.iterations;
            cut_by = &rim;
            if (!beyond_side(face_region, flip, x[i]) &&
                side_contact(face_region, p.placed.body, at, side)) {
              iterations += side.iterations;
              // a penetration through the side only where it is a point of the side (a grain
              // reaching back into the tube), not its part beside the tube (off_open_end())
              if (side.touching && side.status == SuperEllipsoid::WallStatus::CONVERGED &&
                  !off_open_end(side))
                cut_by = &side;
            }
            SuperEllipsoid::wall_contact_step(p.placed, *cut_by, cache, *settings, c);
            c.solved = true;    // the ascents along the rim's circle and the side
            c.iterations = iterations;
          } else {
            SuperEllipsoid::wall_edge_step(p.placed, centre - del, 0.0, cache, *settings, c);
          }
          rim_further(k, face_region, rdel, cut_by, rim.wall_radius, false);
        } else {
          // the face's plane; for a closed face of a block whose plane meets the particle beyond
          // an open face (in the air past the rim: a rod leaning over the rim, its tip above it)
          // the rim's contact instead, once for the particle (the faces that report so would
          // each give it)
          const SuperEllipsoid::WallContact plane =
              SuperEllipsoid::plane_contact(p.placed.body, centre - del, m);
          const double rdel[3] = {rc.delx, rc.dely, rc.delz};
          SuperEllipsoid::WallContact rim;
          if (!face_region->openflag || !beyond_open_face(face_region, plane.point.data())) {
            SuperEllipsoid::wall_contact_step(p.placed, plane, cache, *settings, c);
            rim_further(k, face_region, nullptr, nullptr, 0.0, false);
          } else if (!block_rim && rim_contact(face_region, p.placed.body, rdel, rim)) {
            block_rim = true;
            SuperEllipsoid::wall_contact_step(p.placed, rim, cache, *settings, c);
            rim_further(k, face_region, rdel, &rim, 0.0, false);
          } else {
            SuperEllipsoid::wall_contact_step(p.placed,
                                              SuperEllipsoid::detail::no_contact(p.placed.body, 0),
                                              cache, *settings, c);
            rim_further(k, face_region, nullptr, nullptr, 0.0, false);
          }
        }
      } else {
        const double touched = cache[WallCache::TOUCH];
        // the face's contact and that of its second contact, if any, with the oracle
        // (a third and fourth searched while one before is in touch, apart from the first and
        // those in touch, and followed while they are: a further contact in touch stays when
        // the first lets go). Warm, each contact follows its own maximum of the depth, the
        // first not always the deepest: a plate across a funnel's orifice touching at one
        // corner while its first contact followed another, out of touch, kept its deepest
        // corner unsearched until that one let go (helper-31: energy 1.61 times its start)
        const auto solve = [&](const auto &oracle) {
          SuperEllipsoid::wall_surface_step(p.placed, oracle, cache, *settings, c);
          Vec3 also[SuperEllipsoid::MAX_FACE_CONTACTS];
          int nalso = 0;
          bool chain = c.geometry && c.touching;
          const SuperEllipsoid::WallStepSettings &further_set =
              (radius[i] >= -0.25 * rc.radius) ? spanning : *settings;
          for (int j = nc; j < n; j++) {
            if (first[j] != k) continue;
            WallStep &further = faces[j].step;
            double *cache_j = &history[i][slot[j] * slot_size];
            if (rank[j] == 1 || chain || cache_j[WallCache::TOUCH] != 0.0) {
              SuperEllipsoid::wall_second_step(p.placed, oracle, c, cache_j, further_set, approach,
                                               further, also, nalso);
              // beyond an open end's plane no point of the face, as for the first contact (a rod
              // across a cone's narrow open top whose end hangs beside the cone: its second
              // contact in the air above the rim, 0.19 deep, helper-31: energy 9 to 1130)
              if (further.geometry && further.touching && off_open_end(further.contact)) {
                const WallStep searched = further;
                cache_j[WallCache::TOUCH] = searched.was_touching ? 1.0 : 0.0;
                SuperEllipsoid::wall_contact_step(
                    p.placed, SuperEllipsoid::detail::no_contact(p.placed.body, 0), cache_j,
                    *settings, further);
                further.solved = searched.solved;
                further.iterations = searched.iterations;
              }
            } else {
              further.was_touching = false;
              forget(j);
            }
            const bool in_touch = further.geometry && further.touching;
            chain = chain || in_touch;
            if (in_touch && nalso < SuperEllipsoid::MAX_FACE_CONTACTS - 2)
              also[nalso++] = further.contact.point;
          }
        };
        const double rdel[3] = {rc.delx, rc.dely, rc.delz};
        // the centre's nearest point on the rim of an open face and the centre beyond the side
        // (a grain coming over an open tube's rim from outside, or one that sits on the rim with
        // its centre just outside): the rim's contact alone, as for a sphere, whose contact is
        // the rim point's. The face seen from the particles' side would take the grain's part
        // beyond the side, beside the tube, as a penetration through the wall (helper-29: energy
        // 3.9 to 1080-5500 for grains coming over an open tube's top rim from outside)
        if (face_region->openflag && face.centre_on_rim() && beyond_side(face_region, flip, x[i])) {
          SuperEllipsoid::WallContact rim;
          if (rim_contact(face_region, p.placed.body, rdel, rim)) {
            rim.wall_radius = rc.radius;
            SuperEllipsoid::wall_contact_step(p.placed, rim, cache, *settings, c);
            c.solved = true;    // the ascent along the rim's circle
            c.iterations = rim.iterations;
            rim_further(k, face_region, rdel, &rim, rc.radius, false);
          } else {
            SuperEllipsoid::wall_edge_step(p.placed, centre - del, rc.radius, cache, *settings, c);
            rim_further(k, face_region, nullptr, nullptr, 0.0, false);
          }
          continue;
        }
        switch (round_face(face_region, face_wall, flip, p.placed.body, rdel, rc.radius,
                           sphere_face, cylinder_face, cone_face)) {
          case 1:
            solve(sphere_face);
            break;
          case 2:
            solve(cylinder_face);
            break;
          case 3:
            solve(cone_face);
            break;
          case 4:
            if (std::fabs(cone_face.sin_a) < 0.8) face.closed_cone = &cone_face;
            solve(face);
            break;
          default:
            solve(face);
        }
        // the centre's nearest point on the rim of an open face, and no contact inside the face
        // (none, or one that stopped at its end): the rim's contact where it cuts into the
        // particle (rim_contact(), else the rim point's, edge_contact(); for a sphere both are
        // its contact with the rim, with the face's radius as fix wall/gran/region)
        // (the same for the rim of a closed face, an edge of the closed shape, where the ascent
        // stopped at the face's end and the centre's nearest point is on the rim: a particle
        // outside beside the side, beyond that face's plane)
        // a contact beyond an open end's plane of a cylinder or cone is no point of the face
        // (its continuation there, in the air over the open end: a rod hovering over a cone's
        // narrow open top, helper-31): the rim's, if any
        const bool past_end = c.geometry && c.touching && off_open_end(c.contact);
        const bool inside_face =
            c.geometry && c.touching && c.converged && !c.off_face && !past_end;
        const auto by_rim = [&]() {
          return face_region->openflag ? (c.off_face || face.centre_on_rim())
                                       : (c.off_face && face.centre_on_rim());
        };
        SuperEllipsoid::WallContact rim;
        if (!inside_face && by_rim()) {
          if (!rim_contact(face_region, p.placed.body, rdel, rim))
            rim = SuperEllipsoid::edge_contact(p.placed.body, centre - del);
          rim.wall_radius = rc.radius;
        } else {
          rim.touching = false;
        }
        if (rim.touching) {
          cache[WallCache::TOUCH] = touched;
          // the statistics of the face's ascent and of the one along the rim's circle
          const WallStep face_step = c;
          SuperEllipsoid::wall_contact_step(p.placed, rim, cache, *settings, c);
          c.solved = face_step.solved || rim.iterations > 0;
          c.iterations = face_step.iterations + rim.iterations;
          c.off_face = face_step.off_face;
          rim_further(k, face_region, rdel, &rim, rc.radius, true);
        } else if (past_end) {
          cache[WallCache::TOUCH] = touched;
          SuperEllipsoid::wall_contact_step(
              p.placed, SuperEllipsoid::detail::no_contact(p.placed.body, 0), cache, *settings, c);
        } else if (inside_face && face_region->openflag) {
          // the face's contact inside it, a further one stopped at an open end (a tilted grain
          // with one end beyond it): that one the rim's cut apart from the contacts kept
          bool stopped = false;
          for (int j = nc; j < n; j++)
            stopped = stopped ||
                (first[j] == k && faces[j].step.geometry && faces[j].step.off_face);
          if (stopped) rim_further(k, face_region, rdel, &c.contact, rc.radius, true);
        }
        curved = true;
      }
    }
    if (dynamic && curved) region->surface(x[i][0], x[i][1], x[i][2], radius[i] + reach(i));

    // forces, the wall's velocity at the wall point of each contact
    double deepest = -BIG;
    for (int k = 0; k < n; k++) {
      WallStep &c = faces[k].step;
      double *cache = &history[i][slot[k] * slot_size];
      double vwall[3] = {0.0, 0.0, 0.0};
      if (dynamic && c.geometry) {
        // velocity_contact() takes the wall point as x - del of contact k (of its face)
        const Region::Contact &rc = faces[k].contact;
        double xq[3] = {c.contact.wall_point[0] + rc.delx, c.contact.wall_point[1] + rc.dely,
                        c.contact.wall_point[2] + rc.delz};
        region->velocity_contact(vwall, xq, (k < nc) ? k : first[k]);
      }
      contact(i, p, c, vwall, cache, 0, deepest, s);
    }
  }
  finish_step();
}

/* ----------------------------------------------------------------------
   restart files: the region's motion, as fix wall/gran/region (the wiggle of
   the plane fix has no meaning here)
------------------------------------------------------------------------- */

void FixWallGranRegionSuperellipsoid::write_restart(FILE *fp)
{
  if (comm->me) return;
  int len = 0;
  region->length_restart_string(len);
  fwrite(&len, sizeof(int), 1, fp);
  region->write_restart(fp);
}

void FixWallGranRegionSuperellipsoid::restart(char *buf)
{
  int n = 0;
  if (!region->restart(buf, n)) motion_resetflag = 1;
}
