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

// fix wall/gran/superellipsoid and wall/gran/region/superellipsoid in LAMMPS runs: the sphere
// limit against fix wall/gran and wall/gran/region, analytic solutions (resting, rebound,
// sliding, rocking), the wall's load, history through sorting and exchange, errors.

#include "atom.h"
#include "domain.h"
#include "fix.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "update.h"
#include "variable.h"

#include "wall_test_utils.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mpi.h>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

bool verbose = false;

using namespace WallTest;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

// the lines that integrate the grains (nve/asphere, time step dt) and define their energy v_e,
// kinetic and rotational
static std::vector<std::string> energy_lines(const std::string &dt)
{
    return {"fix nve all nve/asphere",         "timestep " + dt,
            "compute rot all erotate/asphere", "compute ke all ke",
            "variable e equal c_ke+c_rot",     "thermo_style custom step v_e"};
}

namespace {

bool have_styles()
{
    LAMMPS *lmp = make_lammps();
    bool ok     = LAMMPS_NS::Info(lmp).has_style("fix", "wall/gran/superellipsoid") &&
              LAMMPS_NS::Info(lmp).has_style("fix", "wall/gran");
    destroy(lmp);
    return ok;
}

// --------------------------------------------------------------------------
// sphere limit: spheres (shape D D D, block 2 2) against atom_style sphere with fix
// wall/gran (granular syntax) or wall/gran/region, the same coefficients, spinning
// --------------------------------------------------------------------------

enum class Geometry { PLANES, CYLINDER, CONE, POINTED_CONE, SPHERE_OUT, ROTATING_CYLINDER,
                      UNION_CYLINDER, INTERSECT_CYLINDER, RIM_EDGE, RIM_FACE, OPEN_SHELL,
                      OPEN_HOPPER, POST_RIMS };

// overlap of particle k with its wall at the start: -0.02 (a gap) to 0.04
double overlap_of(int k)
{
    return 0.03 * sin(1.7 * k + 0.3) + 0.01;
}

// 12 to 16 spheres of diameter 1, each near a wall (some near two), none touching another
std::vector<std::array<double, 3>> positions(Geometry g)
{
    std::vector<std::array<double, 3>> p;
    const double r = 0.5;
    switch (g) {
        case Geometry::PLANES:
            for (int k = 0; k < 12; k++) {
                const double z = (k % 2) ? 4.0 - r + overlap_of(k) : r - overlap_of(k);
                p.push_back({-3.0 + 2.0 * (k % 4), -2.0 + 2.0 * (k / 4), z});
            }
            break;
        case Geometry::CYLINDER:
        case Geometry::ROTATING_CYLINDER:
        case Geometry::UNION_CYLINDER:
        case Geometry::INTERSECT_CYLINDER:
            // radius 3, z from 0 to 4: on the side, some on a cap as well (an edge)
            for (int k = 0; k < 12; k++) {
                const double t = 2.0 * M_PI * k / 12, rho = 3.0 - r + overlap_of(k);
                const double z = (k % 3 == 0) ? r - overlap_of(k + 5)
                                              : ((k % 3 == 1) ? 2.0 : 4.0 - r + overlap_of(k + 7));
                p.push_back({rho * cos(t), rho * sin(t), z});
            }
            break;
        case Geometry::CONE:
        case Geometry::POINTED_CONE: {
            // radius 1.5 + z / 2 from z = 0 (pointed: from its apex at z = -3) to 4: half angle
            // atan(1/2)
            const double ca = 2.0 / sqrt(5.0);
            for (int k = 0; k < 16; k++) {
                const double z = (k < 8) ? 1.5 : 2.9, t = 2.0 * M_PI * (k % 8) / 8 + 0.3 * (k >= 8);
                const double rho = 1.5 + 0.5 * z - (r - overlap_of(k)) / ca;
                p.push_back({rho * cos(t), rho * sin(t), z});
            }
            break;
        }
        case Geometry::RIM_EDGE:
            // in the orifice (radius 0.4, z = 0) of an open cone of half angle 45 degrees: on
            // its rim alone (the face's tangent point would lie below it), 0.49 from it; and
            // one on the face higher up
            p.push_back({0.02, 0.01, sqrt(0.49 * 0.49 - pow(0.4 - sqrt(0.0005), 2))});
            p.push_back({-(0.4 + 1.2 - 0.49 * sqrt(2.0)), 0.0, 1.2});
            break;
        case Geometry::RIM_FACE:
            // the same with an orifice of radius 0.3: on the face 0.11 above the rim, poking
            // through the orifice (the bottom 0.05 below it)
            p.push_back({0.06, 0.0, 0.49 * sqrt(2.0) - 0.3 + 0.06});
            p.push_back({-(0.3 + 1.2 - 0.49 * sqrt(2.0)), 0.0, 1.2});
            break;
        case Geometry::OPEN_SHELL:
            // a tube of radius 3 open at both ends, z from 0 to 4: on its side from outside and
            // from inside, pressed onto it (a region with open faces is a shell with two sides,
            // as LAMMPS' regions for spheres: helper-28 found spheres outside pushed in through
            // the wall)
            for (int k = 0; k < 12; k++) {
                const double t = 2.0 * M_PI * k / 12, out = (k % 2) ? 1.0 : -1.0;
                const double rho = 3.0 + out * (r - overlap_of(k)), z = 0.8 + 0.2 * k;
                p.push_back({rho * cos(t), rho * sin(t), z});
            }
            break;
        case Geometry::OPEN_HOPPER: {
            // a hopper cone open at its top (radius 0.5 + 0.625 z, z from 0 to 4): spheres on the
            // outside of its side, on its inside, and above its top inside the rim, where the
            // centre is outside the closed shape, its nearest point on the side below the rim
            // and on the inner side of it (helper-29: pushed out through the wall, 8315 where
            // fix wall/gran/region pushes it in with 767)
            const double ca = 1.0 / std::sqrt(1.0 + 0.625 * 0.625);
            for (int k = 0; k < 12; k++) {
                const double t = 2.0 * M_PI * k / 12, d = (r - overlap_of(k)) / ca;
                const double z   = (k % 3 == 2) ? 4.04 : 1.0 + 0.25 * k;
                const double rho = (k % 3 == 0)   ? 0.5 + 0.625 * z + d
                                   : (k % 3 == 1) ? 0.5 + 0.625 * z - d
                                                  : 2.5 + 0.01 * k;
                p.push_back({rho * cos(t), rho * sin(t), z});
            }
            // in the corner of the closed bottom cap, the centre outside the cap's radius (its
            // flat contact was taken for an open face's rim and dropped: helper-29, 2343 where
            // fix wall/gran/region has 5243), and one exactly over the cap's rim
            p.push_back({0.563, 0.0, 0.21});
            p.push_back({0.0, -0.53, 0.46});
            p.push_back({-0.5, 0.0, -0.45});
            break;
        }
        case Geometry::POST_RIMS:
            // over the rims of a post (a cylinder of radius 1, z from 0.5 to 3.5, side out): the
            // centres beside the side beyond a cap's plane, the rim nearest (helper-28's centres
            // at the rims of an obstacle got the side's push at the face's end, 2000 where fix
            // wall/gran/region pushes off the rim with 1394); some on the side, one on a cap
            for (int k = 0; k < 12; k++) {
                const double t = 2.0 * M_PI * k / 12, d = r - overlap_of(k);
                const double a   = (k % 3 == 2) ? 0.0 : 0.4 + 0.1 * (k % 4); // off the cap plane
                const double rho = (k == 11) ? 0.4 : 1.0 + d * std::cos(a);
                const double z0 = (k % 2) ? 3.5 : 0.5, s = (k % 2) ? 1.0 : -1.0;
                const double z = (k == 11) ? 3.5 + d
                                           : ((k % 3 == 2) ? 2.0 : z0 + s * d * std::sin(a));
                p.push_back({rho * cos(t), rho * sin(t), z});
            }
            break;
        case Geometry::SPHERE_OUT:
            // outside a ball of radius 1.5 centred at (0, 0, 2): Fibonacci directions
            for (int k = 0; k < 12; k++) {
                const double cz = 1.0 - (2.0 * k + 1.0) / 12, s = sqrt(1.0 - cz * cz);
                const double phi = k * M_PI * (3.0 - sqrt(5.0)), d = 1.5 + r - overlap_of(k);
                p.push_back({d * s * cos(phi), d * s * sin(phi), 2.0 + d * cz});
            }
            break;
    }
    return p;
}

std::vector<std::string> wall_system(bool ours, Geometry g, const std::string &model,
                                     const std::string &extra)
{
    std::vector<std::string> c = {
        "units lj",
        ours ? "atom_style ellipsoid superellipsoid" : "atom_style sphere",
        "atom_modify map array",
        "comm_modify vel yes",
        g == Geometry::PLANES ? "boundary p p f" : "boundary f f f",
        "region box block -5 5 -5 5 -1 5",
        "create_box 1 box",
    };
    for (const auto &x : positions(g))
        c.push_back(fmt::format("create_atoms 1 single {:.17g} {:.17g} {:.17g} units box", x[0],
                                x[1], x[2]));
    c.emplace_back("set group all mass 1.0");
    if (ours) {
        c.emplace_back("set group all shape 1.0 1.0 1.0");
        c.emplace_back("set group all block 2.0 2.0");
    } else {
        c.emplace_back("set group all diameter 1.0");
        c.emplace_back("set group all mass 1.0");
    }
    c.emplace_back("velocity all create 2.0 4928459 loop geom");
    c.emplace_back("timestep 0.0005");
    c.emplace_back(ours ? "fix 1 all nve/asphere" : "fix 1 all nve/sphere");

    const std::string style    = ours ? "wall/gran/superellipsoid" : "wall/gran";
    const std::string rstyle   = ours ? "wall/gran/region/superellipsoid" : "wall/gran/region";
    const std::string granular = ours ? "" : "granular ";
    switch (g) {
        case Geometry::PLANES:
            c.push_back(
                fmt::format("fix w all {} {}{} zplane 0.0 4.0 {}", style, granular, model, extra));
            break;
        case Geometry::CYLINDER:
            c.emplace_back("region wall cylinder z 0 0 3.0 0.0 4.0 side in units box");
            break;
        case Geometry::ROTATING_CYLINDER:
            c.emplace_back("variable theta equal 3.0*step*dt");
            c.emplace_back("region wall cylinder z 0 0 3.0 0.0 4.0 side in units box rotate "
                           "v_theta 0.3 -0.2 0 0 0 1");
            break;
        case Geometry::UNION_CYLINDER:
            // a union and an intersection (their faces are those of the sub-regions, whose
            // numbering the fix resolves), the other sub-region untouched
            c.emplace_back("region side cylinder z 0 0 3.0 0.0 4.0 side in units box");
            c.emplace_back("region far block 4.0 4.5 4.0 4.5 0.0 1.0 side in units box");
            c.emplace_back("region wall union 2 side far side in");
            break;
        case Geometry::INTERSECT_CYLINDER:
            c.emplace_back("region side cylinder z 0 0 3.0 0.0 4.0 side in units box");
            c.emplace_back("region big block -4.0 4.0 -4.0 4.0 -0.5 4.5 side in units box");
            c.emplace_back("region wall intersect 2 side big side in");
            break;

        case Geometry::CONE:
            c.emplace_back("region wall cone z 0 0 1.5 3.5 0.0 4.0 side in units box");
            break;
        case Geometry::POINTED_CONE:
            // LAMMPS' RegCone::surface_exterior() divides by the zero length of the pointed end's
            // cap (its nearest point NaN, then the other cap's): the ascent with the region's
            // queries gave no contact or forces 40 times too large (helper-18's F3); the side in
            // closed form is right away from the apex
            c.emplace_back("region wall cone z 0 0 0.0 3.5 -3.0 4.0 side in units box");
            break;
        case Geometry::SPHERE_OUT:
            c.emplace_back("region wall sphere 0 0 2.0 1.5 side out units box");
            break;
        case Geometry::OPEN_SHELL:
            c.emplace_back("region wall cylinder z 0 0 3.0 0.0 4.0 side in open 1 open 2 units box");
            break;
        case Geometry::POST_RIMS:
            c.emplace_back("region wall cylinder z 0 0 1.0 0.5 3.5 side out units box");
            break;
        case Geometry::OPEN_HOPPER:
            c.emplace_back("region wall cone z 0 0 0.5 3.0 0.0 4.0 side in open 2 units box");
            break;
        case Geometry::RIM_EDGE:
        case Geometry::RIM_FACE: {
            // orifice radius 0.4 or 0.3 at z = 0, half angle 45 degrees
            const double r = (g == Geometry::RIM_EDGE) ? 0.4 : 0.3;
            c.push_back(fmt::format("region wall cone z 0 0 {} {} 0.0 2.0 side in open 1 units box",
                                    r, r + 2.0));
            break;
        }
    }
    if (g != Geometry::PLANES)
        c.push_back(
            fmt::format("fix w all {} {}{} region wall {}", rstyle, granular, model, extra));

    // a force of 30 pressing every particle on its wall: the contacts persist, slide and roll
    c.emplace_back("variable rho atom sqrt(x*x+y*y)");
    c.emplace_back("variable updown atom 30.0*(2*(z>2.0)-1)");
    switch (g) {
        case Geometry::PLANES:
            c.emplace_back("variable fx atom 0.0");
            c.emplace_back("variable fy atom 0.0");
            c.emplace_back("variable fz atom v_updown");
            break;
        case Geometry::RIM_EDGE:
        case Geometry::RIM_FACE:
            // pressed into the orifice
            c.emplace_back("variable fx atom 0.0");
            c.emplace_back("variable fy atom 0.0");
            c.emplace_back("variable fz atom -30.0");
            break;
        case Geometry::OPEN_HOPPER:
            c.emplace_back("variable fx atom 0.0");
            c.emplace_back("variable fy atom 0.0");
            c.emplace_back("variable fz atom -30.0");
            break;
        case Geometry::POST_RIMS:
            // towards the post's middle
            c.emplace_back("variable d atom sqrt(x*x+y*y+(z-2.0)^2)");
            c.emplace_back("variable fx atom -30.0*x/v_d");
            c.emplace_back("variable fy atom -30.0*y/v_d");
            c.emplace_back("variable fz atom -30.0*(z-2.0)/v_d");
            break;
        case Geometry::OPEN_SHELL:
            c.emplace_back("variable fx atom 30.0*x/v_rho*(2*(v_rho<3.0)-1)");
            c.emplace_back("variable fy atom 30.0*y/v_rho*(2*(v_rho<3.0)-1)");
            c.emplace_back("variable fz atom 0.0");
            break;
        case Geometry::SPHERE_OUT:
            c.emplace_back("variable d atom sqrt(x*x+y*y+(z-2.0)^2)");
            c.emplace_back("variable fx atom -30.0*x/v_d");
            c.emplace_back("variable fy atom -30.0*y/v_d");
            c.emplace_back("variable fz atom -30.0*(z-2.0)/v_d");
            break;
        default:
            c.emplace_back("variable fx atom 30.0*x/v_rho");
            c.emplace_back("variable fy atom 30.0*y/v_rho");
            c.emplace_back((g == Geometry::CONE || g == Geometry::POINTED_CONE)
                               ? "variable fz atom 0.0"
                               : "variable fz atom v_updown");
    }
    c.emplace_back("fix push all addforce v_fx v_fy v_fz");
    return c;
}

struct SphereCase {
    const char *name;
    Geometry geometry;
    const char *model;
    const char *extra;
};

void PrintTo(const SphereCase &c, std::ostream *os)
{
    *os << c.name;
}

class SphereLimit : public ::testing::TestWithParam<SphereCase> {};

const char *const HOOKE =
    "hooke 2000.0 20.0 tangential linear_history 800.0 0.5 0.4 damping mass_velocity";
const char *const HERTZ   = "hertz/material 1.0e5 0.5 0.3 tangential mindlin NULL 1.0 0.4 damping "
                            "viscoelastic limit_damping";
const char *const ROLLING = "hertz/material 1.0e5 20.0 0.3 tangential mindlin NULL 1.0 0.4 rolling "
                            "sds 500.0 5.0 0.2 twisting marshall";

TEST_P(SphereLimit, forces_torques_trajectory)
{
    if (!have_styles()) GTEST_SKIP();
    const SphereCase &p = GetParam();
    LAMMPS *sph         = make_lammps();
    LAMMPS *ell         = make_lammps();
    run(sph, wall_system(false, p.geometry, p.model, p.extra));
    run(ell, wall_system(true, p.geometry, p.model, p.extra));
    set_spins(sph);
    set_spins(ell);

    run(sph, {"run 0 post no"});
    run(ell, {"run 0 post no"});
    const double fscale = max_abs(gather(sph, "f"));
    const double tscale = max_abs(gather(sph, "torque"));
    ASSERT_GT(fscale, 1.0);
    ASSERT_GT(tscale, 1.0e-2);
    const double df0 = max_diff(gather(sph, "f"), gather(ell, "f"));
    const double dt0 = max_diff(gather(sph, "torque"), gather(ell, "torque"));
    EXPECT_LT(df0, 1.0e-10 * fscale);
    EXPECT_LT(dt0, 1.0e-10 * tscale);

    run(sph, {"run 200 post no"});
    run(ell, {"run 200 post no"});
    const double fscale1 = max_abs(gather(sph, "f"));
    ASSERT_GT(fscale1, 1.0);
    const double df = max_diff(gather(sph, "f"), gather(ell, "f"));
    const double dx = max_diff(gather(sph, "x"), gather(ell, "x"));
    const double dv = max_diff(gather(sph, "v"), gather(ell, "v"));
    const double dw = max_diff(gather(sph, "spin"), gather(ell, "spin"));
    EXPECT_LT(dx, 1.0e-9);
    EXPECT_LT(dv, 1.0e-9);
    EXPECT_LT(dw, 1.0e-9);
    EXPECT_LT(df, 1.0e-9 * fscale1);
    if (verbose)
        std::cout << p.name << ": |f| " << fscale << " |t| " << tscale << "; run 0: df/|f| "
                  << df0 / fscale << " dt/|t| " << dt0 / tscale << "; 200 steps: df/|f| "
                  << df / fscale << " dx " << dx << " dv " << dv << " domega " << dw << "\n";
    destroy(sph);
    destroy(ell);
}

INSTANTIATE_TEST_SUITE_P(
    FixWallGranSuperellipsoid, SphereLimit,
    ::testing::Values(
        SphereCase{"planes_hooke", Geometry::PLANES, HOOKE, ""},
        SphereCase{"planes_hertz", Geometry::PLANES, HERTZ, ""},
        SphereCase{"planes_rolling_twisting", Geometry::PLANES, ROLLING, ""},
        SphereCase{"planes_wiggle_normal", Geometry::PLANES, HOOKE, "wiggle z 0.05 0.3"},
        SphereCase{"planes_wiggle_tangential", Geometry::PLANES, HERTZ, "wiggle x 0.1 0.2"},
        SphereCase{"planes_shear", Geometry::PLANES, HOOKE, "shear y 1.5"},
        SphereCase{"cylinder_hooke", Geometry::CYLINDER, HOOKE, ""},
        SphereCase{"cylinder_hertz", Geometry::CYLINDER, HERTZ, ""},
        SphereCase{"cone_hooke", Geometry::CONE, HOOKE, ""},
        SphereCase{"cone_hertz", Geometry::CONE, HERTZ, ""},
        SphereCase{"pointed_cone_hertz", Geometry::POINTED_CONE, HERTZ, ""},
        SphereCase{"cone_rim_hertz", Geometry::RIM_EDGE, HERTZ, ""},
        SphereCase{"cone_face_by_the_rim_hertz", Geometry::RIM_FACE, HERTZ, ""},
        SphereCase{"sphere_outside_rolling", Geometry::SPHERE_OUT, ROLLING, ""},
        SphereCase{"open_shell_both_sides_hooke", Geometry::OPEN_SHELL, HOOKE, ""},
        SphereCase{"open_shell_both_sides_hertz", Geometry::OPEN_SHELL, HERTZ, ""},
        SphereCase{"open_hopper_both_sides_hooke", Geometry::OPEN_HOPPER, HOOKE, ""},
        SphereCase{"post_rims_hooke", Geometry::POST_RIMS, HOOKE, ""},
        SphereCase{"post_rims_rolling", Geometry::POST_RIMS, ROLLING, ""},
        SphereCase{"rotating_cylinder_hooke", Geometry::ROTATING_CYLINDER, HOOKE, ""},
        SphereCase{"rotating_cylinder_hertz", Geometry::ROTATING_CYLINDER, HERTZ, ""},
        SphereCase{"union_cylinder_hooke", Geometry::UNION_CYLINDER, HOOKE, ""},
        SphereCase{"intersect_cylinder_hertz", Geometry::INTERSECT_CYLINDER, HERTZ, ""}),
    [](const ::testing::TestParamInfo<SphereCase> &info) {
        return std::string(info.param.name);
    });

// inside a concave face the curvature radius is capped at the particle's bounding radius r (the
// pair style's rule: a wall's own is infinite), where fix wall/gran/region has
// Reff = r R_w / (r + R_w) > r (R_w = -2R for a cylinder of radius R). Only the models that read
// Reff itself differ (rolling, dmt, jkr): the contact radius sqrt(Reff delta) (hertz, mindlin,
// viscoelastic) is that of the uncapped Reff. A spinning sphere on the side of a cylinder at
// run 0, rolling sds below its Coulomb limit: the rolling torque gamma Reff^2 (omega x n) x n
// of ours is (r / Reff)^2 times LAMMPS', all else equal
TEST(FixWallGranSuperellipsoid, concave_rolling_radius_capped)
{
    if (!have_styles()) GTEST_SKIP();
    const double r = 0.5, R = 2.99, Reff = r * (-2.0 * R) / (r - 2.0 * R);
    const std::string base =
        "hooke 2000.0 20.0 tangential linear_history 800.0 0.5 0.4 damping mass_velocity";
    auto torque = [&](bool ours, const std::string &model) {
        LAMMPS *lmp = make_lammps();
        run(lmp, {"units lj", ours ? "atom_style ellipsoid superellipsoid" : "atom_style sphere",
                  "atom_modify map array", "boundary f f f", "region box block -5 5 -5 5 -1 5",
                  "create_box 1 box", "create_atoms 1 single 2.0 1.5 2.0 units box",
                  "set group all mass 1.0",
                  ours ? "set group all shape 1.0 1.0 1.0" : "set group all diameter 1.0",
                  ours ? "set group all block 2.0 2.0" : "set group all mass 1.0",
                  "region wall cylinder z 0 0 2.99 0.0 4.0 side in units box",
                  fmt::format("fix w all {} {}{} region wall",
                              ours ? "wall/gran/region/superellipsoid" : "wall/gran/region",
                              ours ? "" : "granular ", model)});
        set_spins(lmp);
        run(lmp, {"run 0 post no"});
        const Vec t = gather(lmp, "torque").at(1), f = gather(lmp, "f").at(1);
        destroy(lmp);
        return std::make_pair(t, f);
    };
    const std::string rolling = base + " rolling sds 500.0 1.0 0.2";
    const auto none           = torque(false, base);
    const auto theirs         = torque(false, rolling);
    const auto ours           = torque(true, rolling);
    const double ratio        = (r / Reff) * (r / Reff);
    double worst = 0.0, size = 0.0;
    for (int k = 0; k < 3; k++) {
        const double roll_theirs = theirs.first[k] - none.first[k];
        const double roll_ours   = ours.first[k] - none.first[k];
        worst                    = std::max(worst, std::fabs(roll_ours - ratio * roll_theirs));
        size                     = std::max(size, std::fabs(roll_theirs));
        EXPECT_NEAR(ours.second[k], theirs.second[k], 1e-12 * 20.0);
    }
    ASSERT_GT(size, 1e-3);
    EXPECT_LT(worst, 1e-12 * size);
    if (verbose)
        std::cout << "rolling torque " << size << ", ours/LAMMPS " << ratio << ", deviation "
                  << worst / size << "\n";
}

// hostile QA W1: a flat-bottomed grain falling flat into a cylinder meets the concave face with
// both lower edges, two separate deepest points. With one contact per face the contact held one
// edge, the other sank unseen and was found deep when the first let go: a damped bounce gained
// energy (-2 -> +7) and spin. With the second contact of a concave face: symmetric, damped
std::vector<std::string> flat_grain_in_cylinder(double z, double vz)
{
    return {"units lj",
            "atom_style ellipsoid superellipsoid",
            "boundary f f f",
            "comm_modify vel yes",
            "region box block -5 5 -5 5 -5 5",
            "create_box 1 box",
            "region cylY cylinder y 0 0 3 -4 4 side in",
            fmt::format("create_atoms 1 single 0 0 {}", z),
            "set group all mass 1.0",
            "set group all shape 1.0 0.6 0.4 block 4 3",
            fmt::format("velocity all set 0 0 {}", vz),
            "fix nve all nve/asphere",
            "fix g all gravity 1.0 vector 0 0 -1",
            "fix_modify g energy yes",
            "fix w all wall/gran/region/superellipsoid hertz/material 1e6 0.5 0.3 tangential "
            "mindlin NULL 1.0 0.5 damping tsuji region cylY",
            "compute ke all ke",
            "compute rke all erotate/asphere",
            "variable etot equal c_ke+c_rke+f_g",
            "variable rke equal c_rke",
            "variable load equal f_w[3]",
            "thermo_style custom step v_etot v_rke v_load",
            "timestep 0.0005"};
}

TEST(FixWallGranSuperellipsoid, flat_grain_in_cylinder_two_edges)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp, flat_grain_in_cylinder(-2.5, -1.0));
    run(lmp, {"run 0 post no"});
    const double e0 = LammpsSession::variable(lmp, "etot");
    double emax = -INFINITY, rkemax = 0.0;
    for (int k = 0; k < 40; k++) {
        run(lmp, {"run 50 post no"});
        emax   = std::max(emax, LammpsSession::variable(lmp, "etot"));
        rkemax = std::max(rkemax, LammpsSession::variable(lmp, "rke"));
    }
    EXPECT_LT(emax, e0 + 1e-9);    // before: +7.05 after the first bounce
    EXPECT_LT(rkemax, 1e-6);       // before: 0.34 (one edge pushed)
    if (verbose) std::cout << "flat grain in cylinder: E0 " << e0 << " Emax " << emax
                           << " rke max " << rkemax << "\n";
    destroy(lmp);
}

// and resting on both edges it settles, carrying its weight (before: jumped out at R = 3)
TEST(FixWallGranSuperellipsoid, flat_grain_rests_in_cylinder)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    // both lower edges (x = +-0.5, z = -0.2 from the centre) just touching the wall
    run(lmp, flat_grain_in_cylinder(-std::sqrt(9.0 - 0.25) + 0.2 + 0.001, 0.0));
    run(lmp, {"run 10000 post no"});
    EXPECT_NEAR(LammpsSession::variable(lmp, "load"), -1.0, 0.02);
    EXPECT_LT(LammpsSession::variable(lmp, "rke"), 1e-6);
    destroy(lmp);
}

// a region with open faces reports the contacts of both sides at once; the side of a particle
// point is found next to its nearest wall point, and no point penetrates a face by more than its
// distance from the centre. A grain across the axis of a narrow open cylinder, 0.36 from its
// wall (brute force: the farthest surface point from the axis is at 0.740 of the radius 1.1):
// no contact. Before, the points across the axis, whose nearest wall point lies on the far side,
// were taken as 1.02 beyond the wall (a contact force of 1.0e4, hostile case min_cyl at step
// 2498; the same region closed was right)
TEST(FixWallGranSuperellipsoid, open_cylinder_across_the_axis)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    // the grains and the region (its open faces appended), then the wall's total force: none
    const auto no_force = [lmp](const std::vector<std::string> &grains, const std::string &region,
                                const std::string &model) {
        for (const char *open : {"open 1", "open 1 open 2", ""}) {
            std::vector<std::string> lines = {"clear",
                                              "units lj",
                                              "atom_style ellipsoid superellipsoid",
                                              "boundary f f f",
                                              "region box block -5 5 -5 5 -5 5 units box",
                                              "create_box 1 box"};
            lines.insert(lines.end(), grains.begin(), grains.end());
            lines.insert(lines.end(),
                         {region + " side in " + open + " units box",
                          "fix w all wall/gran/region/superellipsoid " + model + " region r contacts",
                          "variable fx equal f_w[1]", "variable fz equal f_w[3]", "run 0 post no"});
            run(lmp, lines);
            EXPECT_EQ(LammpsSession::variable(lmp, "fx"), 0.0) << region << " " << open;
            EXPECT_EQ(LammpsSession::variable(lmp, "fz"), 0.0) << region << " " << open;
        }
    };
    no_force({"create_atoms 1 single 0.136314985220925 0.2143482121334445 0.4482254056323063 "
              "units box",
              "set atom 1 mass 0.3", "set atom 1 shape 1 0.5 0.6 block 8 6",
              "set atom 1 quat 0.827000169151039 -0.5219682814243151 -0.2088536171846207 "
              "45.42316862020084"},
             "region r cylinder y 0 0 1.1 -3 3",
             "hooke 1.0e4 0.0 tangential linear_history 5.0e3 0.0 0.3 damping mass_velocity");
    // grains near the axis of a tube of radius 0.3, clearances 0.067 to 0.174 (hostile4 t5:
    // contacts of overlap about the radius, 300 to 600, where the depth did not exceed the
    // point's distance from the centre): the side of a point from the region's inside() next to
    // its nearest wall point
    no_force({"create_atoms 1 single 0.05 0 0.2 units box",
              "create_atoms 1 single 0.02 0.01 0.9 units box",
              "create_atoms 1 single -0.05 0 -0.4 units box", "set atom * mass 1.0",
              "set atom 1 shape 0.3 0.3 0.9 block 8 2", "set atom 2 shape 0.2 0.2 1.0 block 2 2",
              "set atom 2 quat 1 0 0 5", "set atom 3 shape 0.3 0.3 0.3 block 8 8"},
             "region r cylinder z 0 0 0.3 -1 1.5",
             "hooke 1000.0 0.0 tangential linear_nohistory 0.0 0.0");
    destroy(lmp);
}

// --------------------------------------------------------------------------
// analytic solutions
// --------------------------------------------------------------------------

std::vector<std::string> one_particle(const std::string &shape, const std::string &block, double z,
                                      const std::string &boundary = "p p f")
{
    return {"units lj",
            "atom_style ellipsoid superellipsoid",
            "atom_modify map array",
            "boundary " + boundary,
            "region box block -3 3 -3 3 -1 4",
            "create_box 1 box",
            fmt::format("create_atoms 1 single 0.1 -0.2 {:.17g} units box", z),
            "set group all mass 1.0",
            "set group all shape " + shape,
            "set group all block " + block,
            "fix 1 all nve/asphere"};
}

// one grain (shape: full diameters) at x, y, z in region r (its arguments before "units box"),
// the fix with a damped hertz model, time integration
std::vector<std::string> grain_in_region(const std::string &shape, const std::string &block,
                                         const std::string &quat, double x, double y, double z,
                                         const std::string &region)
{
    return {"units lj",
            "atom_style ellipsoid superellipsoid",
            "atom_modify map array",
            "boundary f f f",
            "region box block -6 6 -6 6 -6 6",
            "create_box 1 box",
            fmt::format("create_atoms 1 single {} {} {} units box", x, y, z),
            fmt::format("set type 1 shape {} block {}", shape, block),
            "set type 1 mass 1.0",
            fmt::format("set type 1 quat {}", quat),
            fmt::format("region r {} units box", region),
            "fix w all wall/gran/region/superellipsoid hertz 1.0e5 20.0 tangential linear_history "
            "2.0e4 1.0 0.5 damping viscoelastic region r contacts",
            "fix i all nve/asphere",
            "comm_modify vel yes"};
}

// grains at the orifice (radius 0.3) of an open cone of half angle 45 degrees under gravity,
// damped, its total energy (kinetic, rotational, potential) read every 20 steps: a disc 1 x 1 x
// 0.5, wider than the orifice, dropped onto it settles on the face inside the rim (it neither
// gains energy nor sinks through); a rod 0.9 x 0.3 x 0.3 tilted 60 degrees passes through the
// orifice without touching it (0.02 from the face, 0.03 from the rim: no contact, its energy
// conserved). Both failed with the side of the points beyond the orifice taken from the centre's
// normal (the disc with a plane through the rim point as its contact: energy 0.5 -> 5.6; the rod:
// 0.6 -> 22 with a contact of 600 at the rim)
TEST(FixWallGranSuperellipsoid, grains_at_the_rim_of_an_orifice)
{
    if (!have_styles()) GTEST_SKIP();
    struct Grain {
        const char *shape, *quat;
        double x, y, z;
        bool touches;
    };
    for (const Grain &g : {Grain{"1.0 1.0 0.5", "1 0 0 0", 0.05, 0.03, 0.5, true},
                           Grain{"0.9 0.3 0.3", "0 1 0 60", 0.01, 0.0, 0.6, false}}) {
        LAMMPS *lmp = make_lammps();
        auto lines  = grain_in_region(g.shape, "2.0 2.0", g.quat, g.x, g.y, g.z,
                                      "cone z 0 0 0.3 1.5 0.0 1.2 side in open 1 open 2");
        lines.insert(lines.end(), {"fix g all gravity 1.0 vector 0 0 -1", "timestep 1e-4",
                                   "compute rot all erotate/asphere", "compute ke all ke",
                                   "variable e equal c_ke+c_rot+mass[1]*z[1]",
                                   "thermo_style custom step v_e", "run 0 post no"});
        run(lmp, lines);
        const double e0 = lmp->input->variable->compute_equal("v_e");
        double emax = e0, contacts = 0.0;
        for (int chunk = 0; chunk < (g.touches ? 1000 : 400); chunk++) {
            run(lmp, {"run 20 pre no post no"});
            emax = std::max(emax, lmp->input->variable->compute_equal("v_e"));
            for (int d = 0; d < 3; d++)
                contacts = std::max(contacts, std::fabs(fix_vector(lmp, "w", d)));
        }
        const double e1 = lmp->input->variable->compute_equal("v_e");
        if (verbose)
            std::cout << g.shape << ": energy " << e0 << " -> " << e1 << " (max " << emax
                      << "), z " << lmp->atom->x[0][2] << "\n";
        if (g.touches) {
            EXPECT_LT(emax, e0 + 1e-3 * e0);    // an elastic energy of the contact at most
            EXPECT_LT(e1, 0.6 * e0);
            EXPECT_GT(lmp->atom->x[0][2], 0.2);    // held by the face above the orifice
        } else {
            EXPECT_NEAR(emax, e0, 1e-6 * e0);
            EXPECT_NEAR(e1, e0, 1e-6 * e0);
            EXPECT_EQ(contacts, 0.0);
        }
        destroy(lmp);
    }
}

// no contact for grains that reach past a rim without touching the face or the rim (helper-15):
// a rounded cube (4, 3) of width 0.9 below the orifice (radius 0.6) of an open cone, 0.13 from
// its rim; a 3:1 ellipsoid tilted 60 degrees with its tip out of the open end of a tube, 0.1
// from its rim. With the side of their points beyond the rim taken as a face's: forces of 2.9e4
// and 5.4e3 at run 0
TEST(FixWallGranSuperellipsoid, no_contact_beyond_a_rim)
{
    if (!have_styles()) GTEST_SKIP();
    struct Case {
        const char *shape, *block, *quat, *region;
        double x, y, z;
    };
    for (const Case &g :
         {Case{"0.9 0.9 0.9", "4.0 3.0", "1 0 0 0",
               "cone z 0 0 0.6 2.938269 0 2.338269 side in open 1 open 2", 1e-6, 0.0, -0.3463},
          Case{"1.5 0.5 0.5", "2.0 2.0", "0 1 0 60",
               "cylinder x 0 0 0.887197 0 3 side in open 1 open 2", 2.9, 0.001, -0.2636}}) {
        LAMMPS *lmp = make_lammps();
        auto lines  = grain_in_region(g.shape, g.block, g.quat, g.x, g.y, g.z, g.region);
        lines.emplace_back("run 0 post no");
        run(lmp, lines);
        for (int d = 0; d < 3; d++) {
            EXPECT_EQ(fix_vector(lmp, "w", d), 0.0) << g.region;
            EXPECT_EQ(lmp->atom->f[0][d], 0.0) << g.region;
        }
        destroy(lmp);
    }
}

// a rounded cube falling through the orifice of the hopper example (a state of its discharge,
// in SI units), its centre 5 mm below the orifice and 6 mm inside its rim: an open region's
// surface reports the rim (the side's nearest point) as a curved face, and none of the
// particle's points is nearest to the side itself (NO_SURFACE). That is no contact with the
// side, not a failure: no warning, 0 not converged (18 in 20 steps and a warning per step
// before); the grain falls freely
// one grain in the cone of the hopper example (SI units, its wall model), at x, y, z with its
// diameters, blockiness and quaternion (axis and angle), the fix and the integrator defined
std::vector<std::string> grain_in_hopper(double x, double y, double z, const std::string &shape,
                                         const std::string &block, const std::string &quat)
{
    return {"units si",
            "atom_style ellipsoid superellipsoid",
            "boundary f f f",
            "region box block -0.17 0.17 -0.17 0.17 0 0.34 units box",
            "create_box 1 box",
            "region hopper cone z 0 0 0.04 0.1554700538 0.10 0.30 side in open 1 open 2 units box",
            fmt::format("create_atoms 1 single {:.17g} {:.17g} {:.17g} units box", x, y, z),
            "set type 1 mass 0.0023490",
            fmt::format("set type 1 shape {} block {}", shape, block),
            fmt::format("set atom 1 quat {}", quat),
            "comm_modify vel yes",
            "fix hopper all wall/gran/region/superellipsoid hertz 1.0e6 3.0e5 tangential "
            "linear_history 7.0e5 1.0 0.5 damping viscoelastic region hopper",
            "fix integrate all nve/asphere",
            "timestep 5.0e-5"};
}

TEST(FixWallGranSuperellipsoid, grain_beyond_an_open_face_is_no_failure)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    auto lines  = grain_in_hopper(0.02984444851699533, 0.0146235136886411, 0.09504825647017977,
                                  "0.010 0.010 0.010", "8.0 8.0",
                                  "0.6633125466251529 -0.09119776947458182 -0.7353474865598619 "
                                  "-0.1047067635953347");
    lines.insert(lines.end(),
                 {"velocity all set 0.007813130447020951 -0.01132755684340281 -0.4440011028712341",
                  "fix grav all gravity 9.81 vector 0 0 -1", "run 20 post no"});
    const std::string log = run_capture(lmp, lines);
    EXPECT_THAT(log, ContainsRegex("curved faces: [1-9][0-9]* ascents, [0-9.]+ Newton steps "
                                   "each, 0 not converged"));
    EXPECT_THAT(log, Not(ContainsRegex("did not converge")));
    EXPECT_NEAR(lmp->atom->v[0][2], -0.4440011028712341 - 20 * 5.0e-5 * 9.81, 1e-12);
    destroy(lmp);
}

// three grains passing the orifice of the hopper example (states of its discharge, SI units):
// two cylinders 10 x 14 mm (8, 2) and a rounded cube (8, 8), their centres 0.5 to 2.7 mm below
// the orifice's plane and inside its rim, the cylinders clear of the side by 1e-5 and 3e-4 m,
// the rim's edge 1.9e-5 m inside the cube. The ascents with the region's queries (the rim's
// circle in the bounding spheres) did not converge, cold at run 0 (a warning
// each): two crept towards the rim, each step a fraction of the rest, for all their
// iterations, one found no ascent along a step from a point by the rim. Now those stop at the
// face's end, and the other is taken once more with the other mapping
TEST(FixWallGranSuperellipsoid, grains_passing_an_orifice_converge)
{
    if (!have_styles()) GTEST_SKIP();
    struct Grain {
        const char *shape, *block, *quat;
        double x, y, z;
    };
    for (const Grain &g :
         {Grain{"0.01 0.01 0.014", "8 2",
                "-0.29825535095546973 -0.16175660977331763 0.94067983119713605 102.36287995867239",
                -0.005859583549458142, -0.034384591859427882, 0.09758582459278517},
          Grain{"0.01 0.01 0.014", "8 2",
                "-0.90700799831555223 -0.23037901693269963 -0.35250815529394236 52.430681167208306",
                -0.032576916811119162, 0.0086989124205478878, 0.097291034507013055},
          Grain{"0.01 0.01 0.01", "8 8",
                "-0.51843952156419371 -0.85274500716273116 -0.063611439531923039 104.18904912442102",
                -0.027258570556744702, 0.021077214384990134, 0.099521829145532717}}) {
        LAMMPS *lmp = make_lammps();
        auto lines  = grain_in_hopper(g.x, g.y, g.z, g.shape, g.block, g.quat);
        lines.emplace_back("run 0 post no");
        const std::string log = run_capture(lmp, lines);
        EXPECT_THAT(log, ContainsRegex("curved faces: [1-9][0-9]* ascents, [0-9.]+ Newton steps "
                                       "each, 0 not converged"))
            << g.shape;
        EXPECT_THAT(log, Not(ContainsRegex("did not converge"))) << g.shape;
        for (int d = 0; d < 3; d++) EXPECT_TRUE(std::isfinite(lmp->atom->f[0][d])) << g.shape;
        destroy(lmp);
    }
}

// an ellipsoid 1.2 x 0.4 x 0.4 resting on the bottom of a horizontal tube (radius 1, open at
// its end x = 0; hooke, no damping, no friction), sliding out of it at 0.1 and 0.3 and tipping
// over the rim: its energy is that of the start and of its contact's spring (0.5 kn delta^2 =
// 5e-5) to 1e-7 (1e-8 measured). Beyond the open end the region reports the rim as a flat contact
// of the point nearest the centre: taken as the plane through that point the grain gained 0.12 (a
// plane normal to the centre's direction cuts the grain's long axis where the rim does not); the
// rim's circle gives the contact (circle_contact()), static and moving tube alike
TEST(FixWallGranSuperellipsoid, ellipsoid_leaving_an_open_tube_keeps_its_energy)
{
    if (!have_styles()) GTEST_SKIP();
    for (const char *motion : {"", " move v_zero NULL NULL"})
        for (const double vx : {0.1, 0.3}) {
            LAMMPS *lmp = make_lammps();
            run(lmp, {"units lj",
                      "atom_style ellipsoid superellipsoid",
                      "atom_modify map array",
                      "boundary f f f",
                      "region box block -10 10 -10 10 -100 10 units box",
                      "create_box 1 box",
                      "create_atoms 1 single -1.5 0.0 -0.8001 units box",
                      "set atom 1 mass 1.0",
                      "set atom 1 shape 1.2 0.4 0.4 block 2 2",
                      fmt::format("velocity all set {} 0 0 units box", vx),
                      "variable zero equal 0",
                      std::string("region c cylinder x 0 0 1.0 -5 0 side in open 2") + motion +
                          " units box",
                      "comm_modify vel yes",
                      "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
                      "linear_nohistory 0.0 0.0 damping mass_velocity region c",
                      "fix g all gravity 1.0 vector 0 0 -1",
                      "fix nve all nve/asphere",
                      "timestep 5e-4",
                      "compute rot all erotate/asphere",
                      "compute ke all ke",
                      "variable e equal c_ke+c_rot+mass[1]*z[1]",
                      "thermo_style custom step v_e",
                      "run 0 post no"});
            const double e0  = lmp->input->variable->compute_equal("v_e") + 5e-5;
            double emax      = e0;
            const int chunks = static_cast<int>((2.1 / vx + 2.0) / (100 * 5e-4));
            for (int chunk = 0; chunk < chunks; chunk++) {
                run(lmp, {"run 100 pre no post no"});
                emax = std::max(emax, lmp->input->variable->compute_equal("v_e"));
            }
            const double e1 = lmp->input->variable->compute_equal("v_e");
            if (verbose)
                std::cout << "tube" << motion << ", vx " << vx << ": energy " << e0 << " -> " << e1
                          << " (max " << emax << "), x " << lmp->atom->x[0][0] << " z "
                          << lmp->atom->x[0][2] << "\n";
            EXPECT_GT(lmp->atom->x[0][0], 0.5) << motion << vx;  // out of the tube
            EXPECT_LT(lmp->atom->x[0][2], -1.0) << motion << vx; // fallen over the rim
            EXPECT_NEAR(e1, e0, 1e-7) << motion << vx;
            EXPECT_LT(emax, e0 + 1e-7) << motion << vx;
            destroy(lmp);
        }
}

// an ellipsoid 1.2 x 0.4 x 0.4 tilted by 30 degrees, its lower end 0.0064 into the bottom of
// a horizontal tube (radius 1, open at x = 0), moved along the axis by fix move (helper-22):
// its overlap does not change while the end lies inside the tube, nor its force, as its centre
// crosses the open end's plane. Beyond it the region reports the rim alone: the rim's circle
// gave no force (0 from x = 0.0001 to 0.33, the end still in the side), the plane through its
// point forces up to 1179; now the side's contact where it lies inside the side
TEST(FixWallGranSuperellipsoid, grain_reaching_back_into_a_tube_keeps_its_side_contact)
{
    if (!have_styles()) GTEST_SKIP();
    for (const char *motion : {"", " move v_zero NULL NULL"}) {
        LAMMPS *lmp = make_lammps();
        run(lmp,
            {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
             "boundary f f f", "region box block -20 20 -20 20 -100 20 units box",
             "create_box 1 box", "create_atoms 1 single -0.1 0 -0.66 units box",
             "set atom 1 mass 1.0", "set atom 1 shape 1.2 0.4 0.4 block 2 2",
             "set atom 1 quat 0 1 0 -30", "variable zero equal 0",
             std::string("region c cylinder x 0 0 1.0 -5 0 side in open 2") + motion + " units box",
             "comm_modify vel yes",
             "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
             "linear_nohistory 0.0 0.0 damping mass_velocity region c",
             "fix m all move linear 0.1 0 0 units box", "timestep 1e-3", "run 0 post no"});
        const double f0 = fix_vector(lmp, "w", 2);
        EXPECT_LT(f0, -60.0) << motion;
        for (int chunk = 0; chunk < 8; chunk++) {
            run(lmp, {"run 500 pre no post no"});
            const double x = lmp->atom->x[0][0];
            EXPECT_NEAR(fix_vector(lmp, "w", 2), f0, 1e-9 * std::fabs(f0)) << motion << " x " << x;
            EXPECT_NEAR(fix_vector(lmp, "w", 0), 0.0, 1e-9 * std::fabs(f0)) << motion << " x " << x;
        }
        EXPECT_GT(lmp->atom->x[0][0], 0.3) << motion; // the centre beyond the open end
        destroy(lmp);
    }
}

// an ellipsoid 1.2 x 0.4 x 0.4 tilted by 15 and 30 degrees dropped at 1 (no gravity, no damping,
// no friction) onto the bottom of a horizontal tube near its open end x = 0, its centre inside
// the tube at x = -0.05 and -0.1, its deepest part beyond the open end's plane (helper-22):
// the side's contact stopped at the face's end was kept where the centre's nearest wall point
// is not the rim, a force along the side's normal only: energy 0.5 -> 0.82 and 0.5 -> 0.33.
// Now the rim's circle takes a contact that stops at an open end: the energy after the bounce
// is the energy before it
TEST(FixWallGranSuperellipsoid, grain_bouncing_past_an_open_end_keeps_its_energy)
{
    if (!have_styles()) GTEST_SKIP();
    struct Drop {
        double x, tilt;
    };
    for (const Drop &g : {Drop{-0.05, 15.0}, Drop{-0.1, 30.0}}) {
        LAMMPS *lmp = make_lammps();
        run(lmp,
            {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
             "boundary f f f", "region box block -20 20 -20 20 -100 20 units box",
             "create_box 1 box", fmt::format("create_atoms 1 single {} 0 -0.5 units box", g.x),
             "set atom 1 mass 1.0", "set atom 1 shape 1.2 0.4 0.4 block 2 2",
             fmt::format("set atom 1 quat 0 1 0 {}", g.tilt), "velocity all set 0 0 -1 units box",
             "region c cylinder x 0 0 1.0 -5 0 side in open 2 units box", "comm_modify vel yes",
             "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
             "linear_nohistory 0.0 0.0 damping mass_velocity region c"});
        run(lmp, energy_lines("2.5e-4"));
        run(lmp, {"run 0 post no"});
        const double e0 = lmp->input->variable->compute_equal("v_e");
        double contacts = 0.0;
        for (int chunk = 0; chunk < 80; chunk++) {
            run(lmp, {"run 100 pre no post no"});
            contacts = std::max(contacts, std::fabs(fix_vector(lmp, "w", 2)));
        }
        const double e1 = lmp->input->variable->compute_equal("v_e");
        if (verbose)
            std::cout << "drop at " << g.x << ", tilt " << g.tilt << ": energy " << e0 << " -> "
                      << e1 << ", largest force " << contacts << "\n";
        EXPECT_GT(contacts, 10.0) << g.x;               // it bounced
        EXPECT_EQ(fix_vector(lmp, "w", 2), 0.0) << g.x; // and left
        EXPECT_NEAR(e1, e0, 1e-3 * e0) << g.x;
        destroy(lmp);
    }
}

// an ellipsoid 1.04 x 0.6 x 0.6 across a tube of diameter 1 open at its bottom z = 0, its centre
// 0.005 and 0.02 off the axis (hooke, no damping, no friction): inside, the side presses on both
// ends of its long axis, 0.02 +- x0 deep; the rim's circle then cuts it at both ends. With the
// centre beyond the open end's plane the region reports the rim as one flat contact, which gave
// one cut, the deeper: the force jumped from 100 to 250 as the centre crossed the plane, and the
// grain squeezed out of the tube left with 2.76 instead of 4.75 (8.5: 6.58). Now the flat
// report has the rim's second cut too: the force is continuous, and the energy stored at the
// start (the two overlaps' 0.5 k delta^2 and the kinetic 0.5) is the energy it leaves with;
// static and moving tube
TEST(FixWallGranSuperellipsoid, grain_squeezed_out_of_an_open_tube_keeps_both_rim_cuts)
{
    if (!have_styles()) GTEST_SKIP();
    const double k = 1.0e4;
    for (const char *motion : {"", " move v_zero NULL NULL"}) {
        for (double x0 : {0.005, 0.02}) {
            LAMMPS *lmp = make_lammps();
            run(lmp,
                {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
                 "boundary f f f", "region box block -20 20 -20 20 -20 20 units box",
                 "create_box 1 box", fmt::format("create_atoms 1 single {} 0 0.3 units box", x0),
                 "set atom 1 mass 1.0", "set atom 1 shape 1.04 0.6 0.6 block 2 2",
                 "velocity all set 0 0 -1 units box", "variable zero equal 0",
                 std::string("region c cylinder z 0 0 0.5 0 5 side in open 1") + motion +
                     " units box",
                 "comm_modify vel yes",
                 "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
                 "linear_nohistory 0.0 0.0 damping mass_velocity region c"});
            run(lmp, energy_lines("1e-4"));
            run(lmp, {"run 0 post no"});
            const double e0 =
                0.5 + 0.5 * k * ((0.02 + x0) * (0.02 + x0) + (0.02 - x0) * (0.02 - x0));
            EXPECT_NEAR(fix_vector(lmp, "w", 0), 2.0 * k * x0, 1e-9 * k) << motion << x0;
            // the centre to 1e-4 above and below the open end's plane, still in the tube's bottom
            double before = 0.0;
            while (lmp->atom->x[0][2] > 1e-4) {
                before = fix_vector(lmp, "w", 0);
                run(lmp, {"run 1 pre no post no"});
            }
            run(lmp, {"run 2 pre no post no"});
            EXPECT_LT(lmp->atom->x[0][2], -1e-4) << motion << x0;
            // (it swings across the tube: 4 steps change the force by 1% of its amplitude)
            EXPECT_NEAR(fix_vector(lmp, "w", 0), before, 0.05 * 2.0 * k * x0) << motion << x0;
            run(lmp, {"run 6000 pre no post no"});
            const double e1 = lmp->input->variable->compute_equal("v_e");
            if (verbose)
                std::cout << "squeezed out" << motion << ", x0 " << x0 << ": energy " << e0
                          << " -> " << e1 << ", force at the plane " << before << "\n";
            EXPECT_EQ(fix_vector(lmp, "w", 2), 0.0) << motion << x0; // it left
            EXPECT_LT(lmp->atom->x[0][2], -0.5) << motion << x0;
            EXPECT_NEAR(e1, e0, 1e-4 * e0) << motion << x0;
            destroy(lmp);
        }
    }
}

// grains across the open bottom z = 0 of a tube of diameter 1, centres 0.001 off the axis, at
// centre heights on both sides of the open end's plane (helper-24): a flat-ended rod 1.03 x 0.3
// x 0.3 (block 8 2), both ends in the wall by 0.016 and 0.014, whose upper part touches the side
// where the centre is beyond the plane: the side's contact alone, 160, where both ends give 20
// (the rim's cut apart from the side's contact now); a block 1.03 x 0.6 x 0.6 (block 4 4), cut
// at its four vertical edges: two cuts of the same end gave 571.6 beyond the plane (a second
// cut at the edge of the excluded arc, on the first's slope), and inside, the ascent started
// from its end face's middle stayed there (a minimum of the depth, between the corners), 445.8
// with a y force of -96.7; the ellipsoid 1.04 x 0.6 x 0.6 tilted by 5 degrees about y, its
// lower end beyond the plane with the centre inside: that end's contact stopped at the open end
// (the side's ascent at the face's end, off the symmetry plane: a y force of 8.7), now the rim's
// cut. Now the same force on both sides of the plane (the ellipsoid's changes with the height,
// by 3.5e-5 of itself between 1e-7 above and below), none along y
TEST(FixWallGranSuperellipsoid, grains_across_an_open_rim_keep_all_their_cuts)
{
    if (!have_styles()) GTEST_SKIP();
    struct Grain {
        const char *shape;
        double tilt; // about y, degrees
        std::vector<double> heights;
        double force;  // the expected force, 0: not known in closed form
        double spread; // of the forces at the heights, relative
    };
    for (const Grain &g :
         {Grain{"1.03 0.3 0.3 block 8 2", 0.0, {0.001, -1e-9, -0.003, -0.0095}, 20.0, 1e-6},
          Grain{"1.03 0.6 0.6 block 4 4", 0.0, {0.01, 0.001, -0.001, -0.01}, 0.0, 1e-6},
          Grain{"1.04 0.6 0.6 block 2 2", 5.0, {1e-7, -1e-7}, 0.0, 1e-4}}) {
        std::vector<double> fx;
        for (double z : g.heights) {
            LAMMPS *lmp = make_lammps();
            run(lmp,
                {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
                 "boundary f f f", "region box block -30 30 -30 30 -30 30 units box",
                 "create_box 1 box", fmt::format("create_atoms 1 single 0.001 0 {} units box", z),
                 "set atom 1 mass 1.0", std::string("set atom 1 shape ") + g.shape,
                 fmt::format("set atom 1 quat 0 1 0 {}", g.tilt),
                 "region c cylinder z 0 0 0.5 0 5 side in open 1 units box",
                 "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
                 "linear_nohistory 0.0 0.0 damping mass_velocity region c",
                 "run 0 post no"});
            fx.push_back(fix_vector(lmp, "w", 0));
            EXPECT_NEAR(fix_vector(lmp, "w", 1), 0.0, 1e-8) << g.shape << " z " << z;
            destroy(lmp);
        }
        if (g.force > 0.0)
            for (std::size_t k = 0; k < fx.size(); k++)
                EXPECT_NEAR(fx[k], g.force, 1e-6) << g.shape << " z " << g.heights[k];
        for (std::size_t k = 1; k < fx.size(); k++)
            EXPECT_NEAR(fx[k], fx[0], g.spread * std::fabs(fx[0]))
                << g.shape << " z " << g.heights[k];
        EXPECT_LT(std::fabs(fx[0]), 40.0) << g.shape;
    }
}

// the ellipsoid 1.04 x 0.6 x 0.6 below a tube of diameter 1 open at both ends, 0.005 off its axis,
// thrown up at 2.5 into its bottom rim (no damping, no friction): too slow to enter, it bounces
// back with its energy 3.125 (helper-24: 2.087 where the side's contact replaced the rim's two
// cuts beyond the open end, 2.679 with the rim point's plane)
TEST(FixWallGranSuperellipsoid, grain_bouncing_off_an_open_rim_from_outside_keeps_its_energy)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp,
        {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
         "boundary f f f", "region box block -30 30 -30 30 -30 30 units box", "create_box 1 box",
         "create_atoms 1 single 0.005 0 -0.8 units box", "set atom 1 mass 1.0",
         "set atom 1 shape 1.04 0.6 0.6 block 2 2", "velocity all set 0 0 2.5 units box",
         "region c cylinder z 0 0 0.5 0 3 side in open 1 open 2 units box",
         "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
         "linear_nohistory 0.0 0.0 damping mass_velocity region c"});
    run(lmp, energy_lines("1e-4"));
    run(lmp, {"run 30000 post no"});
    const double e1 = lmp->input->variable->compute_equal("v_e");
    if (verbose) std::cout << "bounce off the rim: energy 3.125 -> " << e1 << "\n";
    EXPECT_LT(lmp->atom->v[0][2], 0.0); // it bounced back
    EXPECT_EQ(fix_vector(lmp, "w", 2), 0.0);
    EXPECT_NEAR(e1, 3.125, 1e-3 * 3.125);
    destroy(lmp);
}

// one grain (mass 1) set up by `lines` (its wall fix "w" with the contacts keyword, its gravity g
// along -z), run in chunks of 100 steps of dt: the largest total energy ke + erotate + m g z met
// (from its start) and the most contacts it had at once
struct FallingGrain {
    double start, most, touched;
};
static FallingGrain fall(const std::vector<std::string> &lines, const char *dt, double g, int steps)
{
    LAMMPS *lmp = make_lammps();
    run(lmp, lines);
    run(lmp, energy_lines(dt));
    run(lmp, {"variable E equal v_e+" + std::to_string(g) + "*mass[1]*z[1]", "run 0 post no"});
    FallingGrain out;
    out.start = out.most = lmp->input->variable->compute_equal("v_E");
    out.touched          = 0.0;
    for (int done = 0; done < steps; done += 100) {
        run(lmp, {"run 100 pre no post no"});
        out.most    = std::max(out.most, lmp->input->variable->compute_equal("v_E"));
        out.touched = std::max(out.touched, lmp->modify->get_fix_by_id("w")->array_atom[0][0]);
    }
    destroy(lmp);
    return out;
}

// the lines of fall() for one grain at `at` (shape, quat: LAMMPS' set arguments; `mass`: "mass 1.0"
// or "density 1.0") in the box block `box`, region `region` (its arguments, units box) its wall
// "w" (hooke kn, undamped, frictionless, with the contacts keyword), gravity 10 along -z
static std::vector<std::string> grain_in(const std::string &box, const std::string &at,
                                         const std::string &shape, const std::string &mass,
                                         const std::string &quat, const std::string &region,
                                         const std::string &kn)
{
    return {"units lj",
            "atom_style ellipsoid superellipsoid",
            "atom_modify map array",
            "boundary f f f",
            "region box block " + box + " units box",
            "create_box 1 box",
            "create_atoms 1 single " + at + " units box",
            "set atom 1 shape " + shape,
            "set atom 1 " + mass,
            "set atom 1 quat " + quat,
            "region wall " + region + " units box",
            "fix w all wall/gran/region/superellipsoid hooke " + kn +
                " 0 tangential linear_nohistory 0 0 region wall contacts",
            "fix g all gravity 10.0 vector 0 0 -1"};
}

// helper-29: grains falling onto the top rim of an open tube (radius 1, both ends open) from
// outside, moving in (hooke, no damping, no friction, gravity 1): the centre's nearest point is
// the rim, and the tube seen from inside took the grain's part beside the tube, below the rim,
// for a penetration through the wall: pulled in, energy 3.9 to 1080-5500. A centre beyond the
// side at a rim now has the rim's contact alone, as a sphere's is the rim point's. The last, a
// rod longer than the tube is wide, lands across its mouth with its centre just inside the
// radius and its ends beside the tube (3.8 to 3846): the side's contact there is taken only
// where the segment from the centre to it passes through the tube. The energy stays (to 1e-3)
// through the contacts
TEST(FixWallGranSuperellipsoid, grains_on_an_open_tube_rim_keep_their_energy)
{
    if (!have_styles()) GTEST_SKIP();
    struct Grain {
        const char *at, *shape, *quat, *vx;
        int steps;
    };
    const Grain grains[] = {
        {"1.7 0.1 3.8", "1 0.6 0.4 block 2 2", "0.622902 0.741787 0.795194 169.641", "-0.5", 8000},
        {"1.7 0.1 3.8", "1 0.6 0.4 block 4 3", "0.622902 0.741787 0.795194 169.641", "-0.5", 8000},
        {"1.5 0.1 3.8", "1 0.6 0.4 block 4 3", "0.943357 0.648975 0.9009 20.3771", "-0.3", 20000},
        {"1.7 0.1 3.8", "2 0.4 0.4 block 2 2", "0.739899 0.922325 0.0290052 83.8121", "-0.5",
         20000},
        {"1.1 0.1 3.8", "2 0.4 0.4 block 2 2", "0.209456 0.215481 0.982421 157.033", "-0.1",
         20000}};
    for (const Grain &g : grains) {
        const FallingGrain r =
            fall({"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
                  "boundary f f f", "region box block -20 20 -20 20 -20 20 units box",
                  "create_box 1 box", std::string("create_atoms 1 single ") + g.at + " units box",
                  "set atom 1 mass 1.0", std::string("set atom 1 shape ") + g.shape,
                  std::string("set atom 1 quat ") + g.quat,
                  std::string("velocity all set ") + g.vx + " 0 0 units box",
                  "region R cylinder z 0 0 1 0 3 side in open 1 open 2 units box",
                  "fix w all wall/gran/region/superellipsoid hooke 1e4 0 tangential "
                  "linear_nohistory 0 0 region R contacts",
                  "fix g all gravity 1.0 vector 0.0 0.0 -1.0"},
                 "2e-4", 1.0, g.steps);
        if (verbose)
            std::cout << g.shape << ": energy " << r.start << ", at most " << r.most
                      << ", contacts " << r.touched << "\n";
        EXPECT_GT(r.touched, 0.0) << g.shape;
        EXPECT_LT(r.most, r.start * (1.0 + 1e-3)) << g.shape;
    }
}

// helper-30: a flat rod 3 x 0.6 x 0.2 (an ellipsoid) dropped across the open top of a tube
// (radius 1; hooke 1e4, undamped, no friction, gravity 10) lands on both rims. The far rim's
// cut was found only at some steps: the samples of the rim's circle beside it, 0.3 to 0.75 from
// the rod, lay too far for their nearest surface points to settle, and such a neighbour
// disqualified the sample next to the cut. The rod sank over the far rim (energy 25 to 235,
// thrown out). A neighbour whose nearest point did not settle now counts as lower: the rod
// rests on both rims, ke + erotate + m g z never above its start by 1e-3, two contacts at once
TEST(FixWallGranSuperellipsoid, flat_rod_across_a_tube_mouth_rests_on_both_rims)
{
    if (!have_styles()) GTEST_SKIP();
    const FallingGrain r =
        fall(grain_in("-6 6 -6 6 -40 6", "0.3 0.0 2.5", "3.0 0.6 0.2 block 2 2", "mass 1.0",
                      "0 0 1 10", "cylinder z 0 0 1 0 2 side in open 2", "1e4"),
             "1e-4", 10.0, 6000);
    if (verbose)
        std::cout << "flat rod across a tube's mouth: energy " << r.start << ", at most " << r.most
                  << ", contacts " << r.touched << "\n";
    EXPECT_GE(r.touched, 2.0);
    EXPECT_LT(r.most, r.start + 1e-3 * std::fabs(r.start));
}

// helper-32: a rod 2 x 0.3 x 0.3 (an ellipsoid, tilted by 15 degrees) dropped across the top of
// a tube of radius 0.5 open at both ends (hooke 1e5, undamped, no friction, gravity 10) rests on
// both rim cuts. As it lifted off the near cut, the rim's circle (its deepest sample, refined)
// gave that cut out of touch, and the further cuts were looked for only apart from a cut in
// touch: the far cut, sinking, was found again 0.05 deep (energy 180.1 to 204.4). Now the
// further cuts are looked for apart from the first cut in touch or not: ke + erotate + m g z
// never above its start by 1e-3
TEST(FixWallGranSuperellipsoid, rod_lifting_off_a_tube_rim_keeps_the_far_cut)
{
    if (!have_styles()) GTEST_SKIP();
    const FallingGrain r =
        fall(grain_in("-8 8 -8 8 -8 8", "0.3 0.05 4.3", "2.0 0.3 0.3 block 2 2", "density 1.0",
                      "1 0.4 0.1 15", "cylinder z 0 0 0.5 0 3 side in open 1 open 2", "1e5"),
             "1e-4", 10.0, 6000);
    if (verbose)
        std::cout << "rod lifting off a tube's rim: energy " << r.start << ", at most " << r.most
                  << ", contacts " << r.touched << "\n";
    EXPECT_GE(r.touched, 1.0);
    EXPECT_LT(r.most, r.start + 1e-3 * std::fabs(r.start));
}

// helper-30: a rod 3.2 long, tilted by 60 degrees, moving at 1 towards the open top (open 6) of
// a box 2 x 2 x 2 from outside, its centre above the top's plane, its lower end below the rim
// (hooke, undamped, no gravity): it strikes the rim's edge. The edge's contact was the rim
// point nearest the centre, its force along the centre's direction (no torque): kinetic energy
// 0.5 to 8.5. Now the edge's point deepest inside the rod (segment_contact()): the energy
// after the bounce is the energy before it (to 1e-3), as for the moving box (the edge in the
// box's own frame)
TEST(FixWallGranSuperellipsoid, rod_striking_an_open_box_rim_keeps_its_energy)
{
    if (!have_styles()) GTEST_SKIP();
    for (const char *motion : {"", " move v_zero NULL NULL"}) {
        LAMMPS *lmp = make_lammps();
        run(lmp,
            {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
             "boundary f f f", "region box block -6 6 -6 6 -40 6 units box", "create_box 1 box",
             "create_atoms 1 single 1.6 0.1 2.3 units box", "set atom 1 mass 1.0",
             "set atom 1 shape 1.6 0.3 0.3 block 2 2", "set atom 1 quat 0 1 0 -60",
             "velocity all set -1 0 0 units box", "variable zero equal 0", "comm_modify vel yes",
             std::string("region wall block -1 1 -1 1 0 2 side in open 6") + motion + " units box",
             "fix w all wall/gran/region/superellipsoid hooke 10000.0 0 tangential "
             "linear_nohistory 0 0 region wall contacts"});
        run(lmp, energy_lines("1e-4"));
        run(lmp, {"run 0 post no"});
        const double e0 = lmp->input->variable->compute_equal("v_e");
        double touched  = 0.0;
        for (int chunk = 0; chunk < 60; chunk++) {
            run(lmp, {"run 100 pre no post no"});
            touched = std::max(touched, lmp->modify->get_fix_by_id("w")->array_atom[0][0]);
        }
        const double e1 = lmp->input->variable->compute_equal("v_e");
        if (verbose)
            std::cout << "rod on the box's rim" << motion << ": energy " << e0 << " -> " << e1
                      << "\n";
        EXPECT_GT(touched, 0.0);
        EXPECT_EQ(lmp->modify->get_fix_by_id("w")->array_atom[0][0], 0.0); // off again
        EXPECT_NEAR(e1, e0, 1e-3 * e0);
        destroy(lmp);
    }
}

// helper-31: grains dropped onto the rim of an open box (2 x 2 x 2, open 6; hooke 1e5, undamped,
// no friction, gravity 10): a disc 1 x 1 x 0.2 and a rod 1.6 x 0.3 x 0.3 lying across a corner's
// two rim edges, and the rod across one edge with its centre inside. With the contact of the
// one edge the rim point nearest the centre lies on, the other edge sank in unseen and came in
// at its full depth as the centre crossed the corner's diagonal (the disc 9 to 12.8 and, edge by
// edge, 555; the rod 23 to 3191); the rod with its centre inside met the side face's plane above
// the rim, in the air, once its centre came below the top (23 to 551, thrown out). Now the rim
// is all the block's edges between an open and a closed face, searched as a circle's rim, with
// its further cuts, and a closed face whose plane meets the grain beyond the open face gives
// the rim's contact: ke + erotate + m g z never exceeds its start by 1e-3
TEST(FixWallGranSuperellipsoid, grains_on_an_open_box_rim_keep_their_energy)
{
    if (!have_styles()) GTEST_SKIP();
    struct Grain {
        const char *at, *shape, *quat;
        int steps;
    };
    const Grain grains[] = {{"0.95 0.93 2.4", "1 1 0.2 block 2 2", "1 0 0 3", 12000},
                            {"0.85 0.85 2.3", "1.6 0.3 0.3 block 2 2", "0 0 1 -45", 30000},
                            {"0.7 0 2.3", "1.6 0.3 0.3 block 2 2", "0 0 1 0", 30000}};
    for (const Grain &g : grains) {
        const FallingGrain r = fall(
            {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
             "boundary f f f", "region box block -6 6 -6 6 -6 6 units box", "create_box 1 box",
             std::string("create_atoms 1 single ") + g.at + " units box", "set atom 1 mass 1.0",
             std::string("set atom 1 shape ") + g.shape, std::string("set atom 1 quat ") + g.quat,
             "region wall block -1 1 -1 1 0 2 side in open 6 units box",
             "fix w all wall/gran/region/superellipsoid hooke 1e5 0 tangential "
             "linear_nohistory 0 0 region wall contacts",
             "fix g all gravity 10.0 vector 0 0 -1"},
            "5e-5", 10.0, g.steps);
        if (verbose)
            std::cout << g.shape << " at " << g.at << ": energy " << r.start << ", at most "
                      << r.most << ", contacts " << r.touched << "\n";
        EXPECT_GT(r.touched, 0.0) << g.shape;
        EXPECT_LT(r.most, r.start + 1e-3 * std::fabs(r.start)) << g.shape;
    }
}

// helper-31: a square plate 1.4 x 1.4 x 0.2 (4, 3) tilted by 4 degrees dropped into a funnel
// (a cone, radius 0.5 at its open bottom, 1.5 at z = 2; hooke 1e5, undamped, no friction,
// gravity 10) lands on the side with its corners, up to four contacts with the concave face.
// Warm, the first contact followed a corner out of touch, the second one in touch, and the
// third, its deepest corner, was searched only while the first was in touch: unseen until the
// second let go, it came in at its full depth (energy 43 to 68). The third and fourth are now
// searched while any contact before them is in touch: ke + erotate + m g z never exceeds its
// start by 1e-3, and the plate touches at two corners or more at once
TEST(FixWallGranSuperellipsoid, plate_in_a_funnel_keeps_its_energy)
{
    if (!have_styles()) GTEST_SKIP();
    const FallingGrain r =
        fall(grain_in("-6 6 -6 6 -6 6", "0.05 0 1.3", "1.4 1.4 0.2 block 4 3", "mass 1.0",
                      "0 1 0 4", "cone z 0 0 0.5 1.5 0 2 side in open 1", "1e5"),
             "5e-5", 10.0, 12000);
    if (verbose)
        std::cout << "plate in a funnel: energy " << r.start << ", at most " << r.most
                  << ", contacts " << r.touched << "\n";
    EXPECT_GE(r.touched, 2.0);
    EXPECT_LT(r.most, r.start + 1e-3 * std::fabs(r.start));
}

// helper-31: rods 1.6 x 0.3 x 0.3 (an ellipsoid, n = 2, and a block, n = 8) tilted by 5 degrees
// dropped across the narrow open top of a cone (radius 1.5 at z = 0, 0.5 at z = 2; hooke 1e5,
// undamped, no friction, gravity 10) land on its rim with their ends beside the cone. The
// side's second contact lay in the air above the rim (the side continued beyond the open end,
// refused for the first contact only), and later, the rod turned, its first contact at the
// top's plane where its end hangs beside the cone (0.37 deep): energy 9 to 1130 and 1.4e4, the
// atom lost. Now a contact beyond an open end's plane is no point of the face for any contact,
// nor, with the centre beyond the open end, one the segment from the centre does not reach
// through the cone: ke + erotate + m g z never exceeds its start by 1e-3
TEST(FixWallGranSuperellipsoid, rods_across_a_cone_orifice_keep_their_energy)
{
    if (!have_styles()) GTEST_SKIP();
    // each far enough for what it met: the block's energy went at step 1780 (its first true
    // contact is at 4080), the ellipsoid's at 4858 and again at 12030
    struct Grain {
        const char *at, *shape, *quat;
        int steps;
    };
    const Grain grains[] = {{"0.1 0 2.4", "1.6 0.3 0.3 block 2 2", "0 1 0 5", 14000},
                            {"0.1 0.05 2.4", "1.6 0.3 0.3 block 8 8", "1 1 0 5", 5000}};
    for (const Grain &g : grains) {
        const FallingGrain r = fall(grain_in("-6 6 -6 6 -6 6", g.at, g.shape, "mass 1.0", g.quat,
                                             "cone z 0 0 1.5 0.5 0 2 side in open 2", "1e5"),
                                    "5e-5", 10.0, g.steps);
        if (verbose)
            std::cout << g.shape << " across a cone's orifice: energy " << r.start << ", at most "
                      << r.most << ", contacts " << r.touched << "\n";
        EXPECT_GT(r.touched, 0.0) << g.shape;
        EXPECT_LT(r.most, r.start + 1e-3 * std::fabs(r.start)) << g.shape;
    }
}

// helper-32: a sphere of diameter 0.6 dropped 1e-3 off the axis of a funnel (a cone, radius 0.1
// at its open bottom, 2 at z = 3; hooke 1e5, undamped, no friction, gravity 10) seats in it,
// touching along a ring whose curvature is its own: the depth is nearly constant along the ring.
// As the sphere crossed the axis, the first contact, warm, stayed where the deepest point had
// been, now a minimum of the depth along the ring (stationary: converged), and the second
// contact took the deepest: two contacts, energy +17% against fix wall/gran/region. A warm start
// that is already stationary is now tested for a maximum, as a cold one is: the trajectory of
// fix wall/gran/region after 10000 steps (0.3 apart before) to 2.5e-9 in x, 1.6e-7 in v (asserted
// with a margin of 40 and 60): along a ridge this flat the ascent's residual of 1e-10 places the
// deepest point only to about 3e-7 rad around the ring (the depth varies there as 1e-3 of the
// offset times the cosine of the angle), which turns the normal by as much; LAMMPS takes the
// sphere's nearest point exactly
TEST(FixWallGranSuperellipsoid, sphere_seated_in_a_funnel_as_fix_wall_gran_region)
{
    if (!have_styles()) GTEST_SKIP();
    const auto system = [](bool ours) {
        std::vector<std::string> c = {
            "units lj",
            ours ? "atom_style ellipsoid superellipsoid" : "atom_style sphere",
            "atom_modify map array",
            "boundary f f f",
            "region box block -8 8 -8 8 -8 8 units box",
            "create_box 1 box",
            "create_atoms 1 single 0.001 0 1.0 units box",
            ours ? "set atom 1 shape 0.6 0.6 0.6 block 2 2" : "set atom 1 diameter 0.6",
            "set atom 1 density 1.0",
            "region R cone z 0 0 0.1 2 0 3 side in open 1 open 2 units box",
            std::string("fix w all wall/gran/region") + (ours ? "/superellipsoid " : " granular ") +
                "hooke 1e5 0 tangential linear_nohistory 0 0 region R",
            "fix g all gravity 10.0 vector 0 0 -1",
            ours ? "fix nve all nve/asphere" : "fix nve all nve/sphere",
            "timestep 1e-4",
            "run 10000 post no"};
        return c;
    };
    LAMMPS *sph = make_lammps();
    LAMMPS *ell = make_lammps();
    run(sph, system(false));
    run(ell, system(true));
    const double dx = max_diff(gather(sph, "x"), gather(ell, "x"));
    const double dv = max_diff(gather(sph, "v"), gather(ell, "v"));
    if (verbose) std::cout << "sphere seated in a funnel: dx " << dx << " dv " << dv << "\n";
    EXPECT_GT(std::fabs(sph->atom->v[0][2]), 0.1); // bouncing
    EXPECT_LT(dx, 1e-7);
    EXPECT_LT(dv, 1e-5);
    destroy(sph);
    destroy(ell);
}

// helper-31: a rod 1.6 x 0.3 x 0.3 tilted by 5 degrees sinking slowly (no gravity) over the
// narrow open top of a cone (radius 1.5 at z = 0, 0.5 at z = 2), its lowest point 0.06 above the
// orifice's plane at the end: the cone's side continued beyond the open end, in the air, gave it
// a force of 3.8e4 (energy 0.02 to 1.2e4, thrown out); a contact beyond an open end's plane is no
// point of the face: no force, the energy as it was
TEST(FixWallGranSuperellipsoid, rod_hovering_over_a_cone_orifice_feels_nothing)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
              "boundary f f f", "region box block -6 6 -6 6 -6 6 units box", "create_box 1 box",
              "create_atoms 1 single 0.1 0 2.35 units box", "set atom 1 mass 1.0",
              "set atom 1 shape 1.6 0.3 0.3 block 2 2", "set atom 1 quat 0 1 0 5",
              "velocity all set 0 0 -0.2 units box",
              "region wall cone z 0 0 1.5 0.5 0 2 side in open 2 units box",
              "fix w all wall/gran/region/superellipsoid hooke 1e5 0 tangential "
              "linear_nohistory 0 0 region wall contacts"});
    run(lmp, energy_lines("5e-5"));
    run(lmp, {"run 0 post no"});
    const double e0 = lmp->input->variable->compute_equal("v_e");
    double touched  = 0.0;
    for (int chunk = 0; chunk < 120; chunk++) {
        run(lmp, {"run 100 pre no post no"});
        touched = std::max(touched, lmp->modify->get_fix_by_id("w")->array_atom[0][0]);
    }
    EXPECT_EQ(touched, 0.0);
    EXPECT_NEAR(lmp->input->variable->compute_equal("v_e"), e0, 1e-12);
    EXPECT_LT(lmp->atom->x[0][2], 2.3); // it sank over the orifice
    destroy(lmp);
}

// a block 1.04 x 0.6 x 0.6 with a square-ish cross-section (block 4 3 and 2 4) jammed in a tube
// of diameter 1, started 0.005 and 0.003 off the axis at rest (hooke, no damping, no friction):
// its four edges along the tube press on the side. With two contacts per concave face it
// rattled from edge to edge, each switch a jump of the force: its mean kinetic energy went
// from 0.0 to 328 in 5e4 steps ((4,3)), and the (2,4) block was thrown through the wall. A
// particle that spans the face (its bounding radius half the tube's radius or more) now has up
// to four contacts with it: the mean kinetic energy over the last 5000 steps is that of the
// first 5000 (0.2536 -> 0.2510, 0.2456 -> 0.2461; an ellipsoid's run, one contact at each end,
// is as before); static and moving tube alike
TEST(FixWallGranSuperellipsoid, block_jammed_in_a_tube_keeps_its_energy)
{
    if (!have_styles()) GTEST_SKIP();
    for (const char *shape : {"block 4 3", "block 2 4"}) {
        std::vector<double> means;
        for (const char *motion : {"", " move v_zero NULL NULL"}) {
            LAMMPS *lmp = make_lammps();
            run(lmp,
                {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
                 "boundary f f f", "region box block -20 20 -20 20 -60 60 units box",
                 "create_box 1 box", "create_atoms 1 single 0.005 0.003 0.3 units box",
                 "set atom 1 mass 1.0", std::string("set atom 1 shape 1.04 0.6 0.6 ") + shape,
                 "variable zero equal 0",
                 std::string("region c cylinder z 0 0 0.5 -50 50 side in") + motion + " units box",
                 "comm_modify vel yes",
                 "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
                 "linear_nohistory 0.0 0.0 damping mass_velocity region c contacts"});
            run(lmp, energy_lines("1e-4"));
            run(lmp, {"run 0 post no"});
            double early = 0.0, late = 0.0, most = 0.0;
            const int chunks = 1000, window = 100;
            for (int chunk = 0; chunk < chunks; chunk++) {
                run(lmp, {"run 50 pre no post no"});
                const double e = lmp->input->variable->compute_equal("v_e");
                if (chunk < window) early += e / window;
                if (chunk >= chunks - window) late += e / window;
                most = std::max(most, lmp->modify->get_fix_by_id("w")->array_atom[0][0]);
            }
            if (verbose)
                std::cout << shape << motion << ": mean kinetic energy " << early << " -> " << late
                          << ", contacts at most " << most << "\n";
            EXPECT_EQ(lmp->atom->natoms, 1) << shape << motion;
            EXPECT_GT(early, 0.1) << shape << motion;
            EXPECT_NEAR(late, early, 0.03 * early) << shape << motion;
            EXPECT_GE(most, 3.0) << shape << motion;
            means.push_back(late);
            destroy(lmp);
        }
        EXPECT_NEAR(means[1], means[0], 1e-9 * means[0]) << shape;
    }
}

// a block 0.8 x 0.5 x 0.5 (block 4 4) dropped spinning into a cone of radius 0.3 to 1 (helper-25;
// undamped, frictionless): it spans the cone's side where it bounces, with up to three contacts
// at once; the third was dropped, 0.0017 deep, where the first let go (a further contact was
// followed only while the ones before it touched): energy 0.51097 -> 0.49679. Now a further
// contact in touch is followed on its own: the energy after the bounces is the energy before
TEST(FixWallGranSuperellipsoid, block_bouncing_in_a_cone_keeps_its_energy)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
              "boundary f f f", "region box block -30 30 -30 30 -30 30 units box",
              "create_box 1 box", "create_atoms 1 single 0 0 3 units box", "set atom 1 mass 1.0",
              "set atom 1 shape 0.8 0.5 0.5 block 4 4", "velocity all set 0.1 0.05 -1 units box",
              "set atom 1 angmom 0.01 0.02 0", "region c cone z 0 0 0.3 1.0 0 5 side in units box",
              "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
              "linear_nohistory 0.0 0.0 damping mass_velocity region c contacts"});
    run(lmp, energy_lines("1e-4"));
    run(lmp, {"run 0 post no"});
    const double e0 = lmp->input->variable->compute_equal("v_e");
    double most     = 0.0;
    for (int chunk = 0; chunk < 400; chunk++) {
        run(lmp, {"run 100 pre no post no"});
        most = std::max(most, lmp->modify->get_fix_by_id("w")->array_atom[0][0]);
    }
    const double e1 = lmp->input->variable->compute_equal("v_e");
    if (verbose)
        std::cout << "block in a cone: energy " << e0 << " -> " << e1 << ", contacts at most "
                  << most << "\n";
    EXPECT_EQ(fix_vector(lmp, "w", 2), 0.0); // in flight at the end
    EXPECT_GE(most, 3.0);
    EXPECT_NEAR(e1, e0, 1e-4 * e0);
    destroy(lmp);
}

// a cube 0.8 (n = 8) centred exactly on the axis of a tube of diameter 1 (helper-25), its four
// vertical edges 0.0187 into the side, spinning about the axis: LAMMPS' cylinder reports no point
// of its side for a centre on its axis, and the cube had no contact in 40000 steps (its edges
// turned through the wall unopposed). The region is now asked a round-off length off the axis:
// four contacts at every step, static and moving tube
TEST(FixWallGranSuperellipsoid, grain_centred_on_a_tube_axis_touches_it)
{
    if (!have_styles()) GTEST_SKIP();
    for (const char *motion : {"", " move v_zero NULL NULL"}) {
        LAMMPS *lmp = make_lammps();
        run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
                  "boundary f f f", "region box block -30 30 -30 30 -30 30 units box",
                  "create_box 1 box", "create_atoms 1 single 0 0 0 units box",
                  "set atom 1 mass 1.0", "set atom 1 shape 0.8 0.8 0.8 block 8 8",
                  "set atom 1 angmom 0 0 0.3", "variable zero equal 0",
                  std::string("region c cylinder z 0 0 0.5 -50 50 side in") + motion + " units box",
                  "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
                  "linear_nohistory 0.0 0.0 damping mass_velocity region c contacts",
                  "fix nve all nve/asphere", "timestep 1e-4", "run 0 post no"});
        EXPECT_EQ(lmp->modify->get_fix_by_id("w")->array_atom[0][0], 4.0) << motion;
        double fewest = 4.0;
        for (int chunk = 0; chunk < 20; chunk++) {
            run(lmp, {"run 100 pre no post no"});
            fewest = std::min(fewest, lmp->modify->get_fix_by_id("w")->array_atom[0][0]);
        }
        EXPECT_EQ(fewest, 4.0) << motion;
        EXPECT_LT(std::hypot(lmp->atom->x[0][0], lmp->atom->x[0][1]), 1e-9) << motion;
        destroy(lmp);
    }
}

// the same at a sphere region's centre, where LAMMPS reports no point either (helper-28: a rod
// 2.2 long centred there, both ends 0.1 into a ball of radius 1, had no contact at all): both
// ends touch, their pushes cancel; static and moving ball alike
TEST(FixWallGranSuperellipsoid, grain_centred_in_a_ball_touches_it)
{
    if (!have_styles()) GTEST_SKIP();
    for (const char *motion : {"", " move v_zero NULL NULL"}) {
        LAMMPS *lmp = make_lammps();
        run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
                  "boundary f f f", "region box block -3 3 -3 3 -3 3 units box", "create_box 1 box",
                  "create_atoms 1 single 0 0 0 units box", "set atom 1 mass 1.0",
                  "set atom 1 shape 2.2 0.4 0.4 block 2 2", "set atom 1 quat 0 1 1 30",
                  "variable zero equal 0",
                  std::string("region ball sphere 0 0 0 1 side in") + motion + " units box",
                  "fix w all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
                  "linear_nohistory 0.0 0.0 region ball contacts",
                  "fix nve all nve/asphere", "timestep 1e-4", "run 0 post no"});
        const double *const c = lmp->modify->get_fix_by_id("w")->array_atom[0];
        EXPECT_EQ(c[0], 2.0) << motion;
        // the deepest contact's wall point on the ball (asked 1e-9 rb off the centre)
        EXPECT_NEAR(std::sqrt(c[4] * c[4] + c[5] * c[5] + c[6] * c[6]), 1.0, 1e-8) << motion;
        EXPECT_LT(std::fabs(lmp->atom->f[0][0]) + std::fabs(lmp->atom->f[0][1]) +
                      std::fabs(lmp->atom->f[0][2]),
                  1e-3)
            << motion;
        destroy(lmp);
    }
}

// a (4,3) grain falling through a static open hopper cone (helper-21): the search for the
// second contact of the concave side was skipped by its own clearance (a seed a quarter
// bounding radius from the wall, no ascent gaining more than that: the search's evidence, no
// proof), and near the open rim a second contact came into touch while the clearance still
// claimed 0.006: no force at steps 3886-3891 where the varshape cone (searched at every step)
// has 2.2 to 11.9, then a jump. Now only second_contact_bounds()' clearance skips a search:
// the static cone gives the varshape cone's run. Since the rims' contacts are those of their
// circles (circle_contact()) the grain passes the orifice by step 2080 instead of bouncing in
// it (forces up to 264) until step 3995: compared at step 2000, in contact with the rim
TEST(FixWallGranSuperellipsoid, second_contact_near_an_open_rim_in_time)
{
    if (!have_styles()) GTEST_SKIP();
    PerAtom state[2];
    double load[2][3];
    for (int varshape = 0; varshape < 2; varshape++) {
        LAMMPS *lmp = make_lammps();
        run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
                  "boundary f f f", "comm_modify vel yes",
                  "region box block -20 20 -20 20 -20 20 units box", "create_box 1 box",
                  "variable rlo equal 0.45", "variable rhi equal 2.2",
                  std::string("region c cone z 0 0 ") + (varshape ? "v_rlo v_rhi" : "0.45 2.2") +
                      " 0.0 3.0 side in open 1 open 2 units box",
                  "create_atoms 1 single -0.028285484037260389 0.025792801140721799 "
                  "0.623476017421698 units box",
                  "set atom 1 mass 1.0", "set atom 1 shape 0.8 0.6 0.4 block 4 3",
                  "set atom 1 quat 0.97424331793829388 0.14607850774905387 "
                  "-0.17178773828883781 45.70998851367932",
                  "velocity all set -0.03014711765166242 0.030594815970329207 "
                  "-1.3002790278918397 units box",
                  "set atom 1 angmom -0.027606330001575675 -0.052542412244132142 "
                  "-0.033967716760839782",
                  "fix w all wall/gran/region/superellipsoid hooke 1.0e4 10.0 tangential "
                  "linear_history 5.0e3 0.5 0.4 damping mass_velocity region c",
                  "fix grav all gravity 1.0 vector 0.0 0.0 -1.0", "fix nve all nve/asphere",
                  "timestep 0.00025", "run 2000 post no"});
        for (int d = 0; d < 3; d++) load[varshape][d] = fix_vector(lmp, "w", d);
        state[varshape] = gather(lmp, "x");
        destroy(lmp);
    }
    const double f = std::sqrt(load[1][0] * load[1][0] + load[1][1] * load[1][1] +
                               load[1][2] * load[1][2]);
    EXPECT_GT(f, 1.0);    // in contact at step 2000
    for (int d = 0; d < 3; d++) EXPECT_NEAR(load[0][d], load[1][d], 1e-9 * f);
    EXPECT_LT(max_diff(state[0], state[1]), 1e-12);
}

// a ball of diameter 0.9 started exactly on the axis of a tube of radius 0.833 (no gravity)
// at speed 1 towards its side: LAMMPS' cylinder reports no point on its axis, so the static
// region's screening must not take that for a margin of the bounding radius (helper-15: the
// ball reached the side unseen, 0.07 deep, and left with 9 times its kinetic energy); now it
// bounces at x = 0.383 as the sphere of fix wall/gran/region and comes back slower
TEST(FixWallGranSuperellipsoid, centre_on_the_axis_bounces)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    auto lines  = grain_in_region("0.9 0.9 0.9", "2.0 2.0", "1 0 0 0", 0.0, 0.0, 1.5,
                                  "cylinder z 0 0 0.833 0 3 side in open 1 open 2");
    lines.insert(lines.end(), {"velocity all set 1.0 0.0 0.0", "timestep 1e-4"});
    run(lmp, lines);
    double xmax = 0.0;
    for (int chunk = 0; chunk < 60; chunk++) {
        run(lmp, {"run 100 pre no post no"});
        xmax = std::max(xmax, lmp->atom->x[0][0]);
    }
    // the contact's overlap beyond x = 0.383: fix wall/gran/region's sphere reaches 0.39492
    EXPECT_LT(xmax, 0.3955);
    EXPECT_LT(lmp->atom->v[0][0], 0.0);        // turned back
    EXPECT_GT(lmp->atom->v[0][0], -1.0);       // slower: a damped contact
    destroy(lmp);
}

// a rounded cube (n = 8) at rest on a plane, at its equilibrium overlap m g / kn: the face's
// support point is its centre, the contact carries the weight exactly (the wall's load is the
// weight, the net force and torque vanish) and nothing drifts in 10^5 steps
TEST(FixWallGranSuperellipsoid, rounded_cube_rests)
{
    if (!have_styles()) GTEST_SKIP();
    const double kn = 1.0e5, m = 1.0, g = 1.0, z0 = 0.5 - m * g / kn;
    LAMMPS *lmp = make_lammps();
    auto lines  = one_particle("1.0 1.0 1.0", "8.0 8.0", z0);
    lines.insert(lines.end(),
                 {"fix g all gravity 1.0 vector 0 0 -1",
                  fmt::format("fix w all wall/gran/superellipsoid hooke {} 50.0 tangential "
                              "linear_history 50000.0 0.5 0.5 damping mass_velocity zplane 0.0 "
                              "NULL contacts",
                              kn),
                  "timestep 0.0001", "run 100000 post no"});
    run(lmp, lines);
    const auto *atom = lmp->atom;
    EXPECT_NEAR(fix_vector(lmp, "w", 2), -m * g, 1e-12);
    EXPECT_EQ(fix_vector(lmp, "w", 0), 0.0);
    EXPECT_EQ(fix_vector(lmp, "w", 1), 0.0);
    for (int k = 3; k < 6; k++)
        EXPECT_EQ(fix_vector(lmp, "w", k), 0.0); // no hi wall
    for (int k = 0; k < 3; k++) {
        EXPECT_LT(std::fabs(atom->f[0][k]), 1e-12);
        EXPECT_EQ(atom->torque[0][k], 0.0);
        EXPECT_EQ(atom->angmom[0][k], 0.0);
    }
    EXPECT_EQ(atom->x[0][0], 0.1);
    EXPECT_EQ(atom->x[0][1], -0.2);
    EXPECT_NEAR(atom->x[0][2], z0, 1e-12);
    // the contacts array: one contact, its force, the wall point below the centre, the radius
    double **contacts = lmp->modify->get_fix_by_id("w")->array_atom;
    EXPECT_EQ(contacts[0][0], 1.0);
    EXPECT_NEAR(contacts[0][3], m * g, 1e-12);
    EXPECT_EQ(contacts[0][4], 0.1);
    EXPECT_EQ(contacts[0][5], -0.2);
    EXPECT_NEAR(contacts[0][6], 0.0, 1e-15);
    EXPECT_EQ(contacts[0][7], atom->radius[0]);
    // dump image: the floor as two triangles at z = 0 (as fix wall/gran draws it)
    int *objs       = nullptr;
    double **parms  = nullptr;
    auto *fix       = lmp->modify->get_fix_by_id("w");
    const int nobjs = fix->image(objs, parms);
    ASSERT_EQ(nobjs, 2);
    for (int m = 0; m < nobjs; m++)
        for (int corner = 0; corner < 3; corner++)
            EXPECT_EQ(parms[m][3 + 3 * corner], 0.0);
    destroy(lmp);
}

// an ellipsoid (half axes 1, 0.5, 0.5) dropped on a plane, tip-on (long axis vertical) and
// side-on: with hooke and mass_velocity the contact is a damped linear oscillator of mass
// m_eff = m (the wall is infinitely heavy), m d'' + eta_n0 m d' + kn d = 0, which leaves after
// half a period with e = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = eta_n0 / (2 sqrt(kn / m));
// the contact point is on the axis: no spin
TEST(FixWallGranSuperellipsoid, ellipsoid_rebound_restitution)
{
    if (!have_styles()) GTEST_SKIP();
    const double kn = 1.0e4, eta = 20.0, m = 1.0, v0 = 1.0;
    const double zeta    = eta / (2.0 * sqrt(kn / m));
    const double e_exact = exp(-M_PI * zeta / sqrt(1.0 - zeta * zeta));
    for (bool tip : {true, false}) {
        const double h = tip ? 1.0 : 0.5;
        LAMMPS *lmp    = make_lammps();
        auto lines     = one_particle("2.0 1.0 1.0", "2.0 2.0", h + 0.005);
        lines.insert(lines.end(),
                     {tip ? "set group all quat 0 1 0 90" : "set group all quat 0 0 1 30",
                      fmt::format("velocity all set 0.0 0.0 {}", -v0),
                      fmt::format("fix w all wall/gran/superellipsoid hooke {} {} tangential "
                                  "linear_history 5000.0 0.0 0.0 damping mass_velocity zplane 0.0 "
                                  "NULL",
                                  kn, eta),
                      "timestep 0.00001", "run 5000 post no"});
        run(lmp, lines);
        const double e = lmp->atom->v[0][2] / v0;
        if (verbose)
            std::cout << (tip ? "tip-on" : "side-on") << ": e " << e << " exact " << e_exact
                      << "\n";
        EXPECT_NEAR(e, e_exact, 2.0e-4 * e_exact);
        EXPECT_GT(lmp->atom->x[0][2], h + 0.005); // left the wall
        for (int k = 0; k < 3; k++)
            EXPECT_LT(std::fabs(lmp->atom->angmom[0][k]), 1e-12);
        destroy(lmp);
    }
}

// a blocky grain sliding on a plane: Coulomb friction decelerates it at mu g
TEST(FixWallGranSuperellipsoid, sliding_block_decelerates_at_mu_g)
{
    if (!have_styles()) GTEST_SKIP();
    const double mu = 0.3, g = 1.0, kn = 1.0e5, m = 1.0;
    LAMMPS *lmp = make_lammps();
    auto lines  = one_particle("1.0 1.0 1.0", "8.0 8.0", 0.5 - m * g / kn);
    lines.insert(lines.end(),
                 {fmt::format("fix g all gravity {} vector 0 0 -1", g),
                  fmt::format("fix w all wall/gran/superellipsoid hooke {} 200.0 tangential "
                              "linear_history {} 0.0 {} damping mass_velocity zplane 0.0 NULL",
                              kn, 0.5 * kn, mu),
                  "timestep 0.0005", "run 2000 post no", "velocity all set 1.5 0.0 0.0",
                  "run 200 post no"});
    run(lmp, lines);
    const double v1 = lmp->atom->v[0][0];
    // the load on the wall averaged over the steps measured: the weight, and the friction
    // that takes the block's momentum
    run(lmp, {"reset_timestep 0", "fix load all ave/time 1 4000 4000 f_w[1] f_w[3]",
              "run 4000 post no"});
    const double v2    = lmp->atom->v[0][0];
    const double decel = (v1 - v2) / (4000 * 0.0005);
    if (verbose) std::cout << "sliding: v1 " << v1 << " v2 " << v2 << " decel " << decel << "\n";
    ASSERT_GT(v2, 0.0); // still sliding
    EXPECT_NEAR(decel, mu * g, 0.01 * mu * g);
    auto *load = lmp->modify->get_fix_by_id("load");
    EXPECT_NEAR(load->compute_vector(0), m * decel, 1e-3 * m * decel);
    EXPECT_NEAR(load->compute_vector(1), -m * g, 1e-3 * m * g);
    destroy(lmp);
}

/* rocking without slip. A body of mass m, moment of inertia I about a horizontal axis through
   its centre G, rests on a plane; G is at height h above the contact point P, and the
   surface's radius of curvature at P in the plane of rocking is rho (the normal curvature in
   that plane, not the mean curvature), centre of curvature C at height rho above P. Rolling by
   a small angle theta without slip, the osculating circle rolls on the plane: C keeps its
   height, G lies at distance rho - h below C, so its height is rho - (rho - h) cos(theta) and
   U = m g (rho - h) theta^2 / 2 + const (stable if rho > h). The body turns about the contact
   point (the instantaneous axis), |GP| = h to first order: T = (I + m h^2) theta'^2 / 2. Hence
       omega^2 = m g (rho - h) / (I + m h^2).
   An oblate spheroid of half axes a = b, c (c vertical) on its flat side: h = c, rho = a^2/c,
   I = m (a^2 + c^2)/5: omega^2 = 5 g (a^2 - c^2) / (c (a^2 + 6 c^2)); a = 1, c = 0.5: 3 g. */
TEST(FixWallGranSuperellipsoid, oblate_ellipsoid_rocking_period)
{
    if (!have_styles()) GTEST_SKIP();
    const double a = 1.0, c = 0.5, g = 1.0, m = 1.0, kn = 1.0e6;
    const double omega  = sqrt(5.0 * g * (a * a - c * c) / (c * (a * a + 6.0 * c * c)));
    const double period = 2.0 * M_PI / omega, I = m * (a * a + c * c) / 5.0;
    const double amplitude = 0.005, w0 = amplitude * omega; // rad, rad/time
    const double dt = 1.0e-4;
    LAMMPS *lmp     = make_lammps();
    auto lines      = one_particle("2.0 2.0 1.0", "2.0 2.0", c - m * g / kn);
    lines.insert(lines.end(),
                 {fmt::format("fix g all gravity {} vector 0 0 -1", g),
                  // no damping, friction enough to roll without slip
                  fmt::format("fix w all wall/gran/superellipsoid hooke {} 0.0 tangential "
                              "linear_history {} 0.0 2.0 damping mass_velocity zplane 0.0 NULL",
                              kn, kn),
                  fmt::format("timestep {}", dt),
                  // rolling: v_G = omega x (G - P) = w0 h along x
                  fmt::format("velocity all set {} 0.0 0.0", w0 * c),
                  fmt::format("set group all angmom 0.0 {} 0.0", I * w0), "variable vx equal vx[1]",
                  "fix rec all vector 5 v_vx",
                  fmt::format("run {} post no", static_cast<int>(4.2 * period / dt))});
    run(lmp, lines);
    // zero crossings of v_x (cos-like: the tilt, and the centre's x = h theta, are sine-like)
    auto *rec   = lmp->modify->get_fix_by_id("rec");
    const int n = rec->size_vector;
    std::vector<double> crossings;
    for (int k = 1; k < n; k++) {
        const double v0 = rec->compute_vector(k - 1), v1 = rec->compute_vector(k);
        if ((v0 > 0.0) != (v1 > 0.0)) crossings.push_back(5 * dt * (k - 1 + v0 / (v0 - v1)));
    }
    ASSERT_GE(crossings.size(), 8u);
    const double measured = 2.0 * (crossings.back() - crossings.front()) / (crossings.size() - 1);
    if (verbose)
        std::cout << "rocking: period " << measured << " analytic " << period << " ("
                  << crossings.size() << " crossings)\n";
    EXPECT_NEAR(measured, period, 2.0e-4 * period);
    destroy(lmp);
}

// the contacts array and the wall's load of a region: a rounded cube at rest on the bottom of
// a cylinder (a radius-0 face of the region)
TEST(FixWallGranSuperellipsoid, region_load)
{
    if (!have_styles()) GTEST_SKIP();
    const double kn = 1.0e5, m = 1.0, g = 1.0, z0 = 0.5 - m * g / kn;
    LAMMPS *lmp = make_lammps();
    auto lines  = one_particle("1.0 1.0 1.0", "8.0 8.0", z0, "f f f");
    lines.insert(lines.end(),
                 {"fix g all gravity 1.0 vector 0 0 -1",
                  "region drum cylinder z 0 0 2.5 0.0 3.0 side in units box",
                  fmt::format("fix w all wall/gran/region/superellipsoid hooke {} 50.0 tangential "
                              "linear_history 50000.0 0.5 0.5 damping mass_velocity region drum "
                              "contacts",
                              kn),
                  "timestep 0.0001", "run 20000 post no"});
    run(lmp, lines);
    EXPECT_EQ(lmp->modify->get_fix_by_id("w")->size_vector, 3);
    EXPECT_NEAR(fix_vector(lmp, "w", 2), -m * g, 1e-12);
    EXPECT_NEAR(fix_vector(lmp, "w", 0), 0.0, 1e-14);
    double **contacts = lmp->modify->get_fix_by_id("w")->array_atom;
    EXPECT_EQ(contacts[0][0], 1.0);
    EXPECT_NEAR(contacts[0][3], m * g, 1e-12);
    destroy(lmp);
}

// --------------------------------------------------------------------------
// a curved face of an intersection: a tilted blocky grain pushed against the side of a cylinder
// moves as against the plain cylinder region (the intersection's other part, a large sphere,
// contains the cylinder), step by step. The face's nearest-point queries of a compound region
// go through the same cutoff as a simple region's (4 bounding radii, not 0 or 1 length unit).
// --------------------------------------------------------------------------

PerAtom grain_against_cylinder(const std::string &region, std::string &log)
{
    LAMMPS *lmp = make_lammps();
    log         = run_capture(lmp, {"units lj",
                                    "atom_style ellipsoid superellipsoid",
                                    "atom_modify map array",
                                    "boundary f f f",
                                    "region box block -3 3 -3 3 -1 4",
                                    "create_box 1 box",
                                    "create_atoms 1 single 1.95 0.1 1.5 units box",
                                    "set group all mass 1.0",
                                    "set group all shape 1.0 0.7 0.5",
                                    "set group all block 4.0 3.0",
                                    "set group all quat 1 2 3 40",
                                    "fix 1 all nve/asphere",
                                    "fix g all gravity 1.0 vector 1 0 0",
                                    "region drum cylinder z 0 0 2.5 -0.5 3.5 side in units box",
                                    "region big sphere 0.0 0.0 1.5 10.0 side in units box",
                                    "region both intersect 2 drum big side in units box",
                                    "fix w all wall/gran/region/superellipsoid hertz 1.0e5 20.0 "
                                    "tangential linear_history 5.0e4 1.0 0.5 region " +
                                        region,
                                    "timestep 0.0002",
                                    "run 5000 post no"});
    PerAtom x = gather(lmp, "x");
    destroy(lmp);
    return x;
}

TEST(FixWallGranSuperellipsoid, curved_face_of_an_intersection)
{
    if (!have_styles()) GTEST_SKIP();
    std::string log_simple, log_compound;
    const PerAtom simple = grain_against_cylinder("drum", log_simple);
    const PerAtom both   = grain_against_cylinder("both", log_compound);
    // it reached the wall (2.0: 0.05 beyond its start) and stayed inside
    EXPECT_GT(simple.at(1)[0], 2.0);
    EXPECT_LT(simple.at(1)[0], 2.5);
    EXPECT_LT(max_diff(simple, both), 1e-12);
    EXPECT_THAT(log_simple, ContainsRegex(" 0 not converged, 0 stopped at a face's end"));
    EXPECT_THAT(log_compound, ContainsRegex(" 0 not converged, 0 stopped at a face's end"));
}

// --------------------------------------------------------------------------
// the screening of a static region (a particle out of reach is asked again only when it may
// have come in reach) changes no result: grains thrown around a box with a ball in it (plane
// faces and a convex one: no second contacts) move bit for bit as with the same region made
// dynamic by a motion of zero (asked for every particle at every step)
// --------------------------------------------------------------------------

// positions (by atom ID) and angular momenta (by atom ID + 1000) of an instance, which is
// destroyed
PerAtom final_state(LAMMPS *lmp)
{
    PerAtom xa = gather(lmp, "x");
    for (auto &[id, v] : gather(lmp, "angmom"))
        xa[id + 1000] = v;
    destroy(lmp);
    return xa;
}

PerAtom grains_in_box_with_ball(bool dynamic, std::string &log, double &load)
{
    const std::string motion = dynamic ? " move v_zero NULL NULL" : "";
    LAMMPS *lmp              = make_lammps();
    log         = run_capture(
        lmp, {"units lj",
                      "atom_style ellipsoid superellipsoid",
                      "atom_modify map array",
                      "boundary f f f",
                      "region box block -4 4 -4 4 0 8",
                      "create_box 1 box",
                      "region cloud block -3 3 -3 3 5.5 7.5",
                      "create_atoms 1 random 24 9157 cloud overlap 1.5 units box",
                      "set group all mass 1.0",
                      "set group all shape 1.0 0.8 0.6",
                      "set group all block 4.0 3.0",
                      "set group all quat/random 4412",
                      "velocity all create 4.0 1299 loop geom",
                      "variable zero equal 0.0",
                      "region inside block -3.9 3.9 -3.9 3.9 0.1 7.9 side in units box" + motion,
                      "region ball sphere 0.0 0.0 2.5 1.5 side out units box" + motion,
                      "region cell intersect 2 inside ball side in",
                      "fix 1 all nve/asphere",
                      "fix g all gravity 2.0 vector 0 0 -1",
                      "fix w all wall/gran/region/superellipsoid hertz 1.0e4 20.0 tangential "
                      "linear_history 5.0e3 1.0 0.5 region cell",
                      "timestep 0.001",
                      "thermo_style custom step f_w[3]",
                      "run 4000 post no"});
    load       = fix_vector(lmp, "w", 2);
    return final_state(lmp);
}

TEST(FixWallGranSuperellipsoid, static_region_screening_changes_nothing)
{
    if (!have_styles()) GTEST_SKIP();
    std::string log_static, log_dynamic;
    double load_static = 0.0, load_dynamic = 0.0;
    const PerAtom screened = grains_in_box_with_ball(false, log_static, load_static);
    const PerAtom asked    = grains_in_box_with_ball(true, log_dynamic, load_dynamic);
    ASSERT_EQ(screened.size(), 48u);
    EXPECT_EQ(max_diff(screened, asked), 0.0);
    EXPECT_EQ(load_static, load_dynamic);
    // the grains hit the faces (curved ones too) and came to rest on the floor and the ball
    EXPECT_THAT(log_static, ContainsRegex("curved faces: [1-9][0-9]+ ascents"));
    EXPECT_GT(-load_static, 0.5 * 24 * 2.0);
}

// --------------------------------------------------------------------------
// the second contacts of a concave face: the search skipped while the clearance lasts (static
// region) finds what the search at every step finds (the same region made dynamic by a zero
// motion): 72 grains poured into a silo (cylinder side in, open at the bottom, on a floor,
// around a ball), 1000 steps, bit for bit. Found by a hostile test: a clearance taken from the
// seeds not ascended missed the second contact of a grain at step 843
// --------------------------------------------------------------------------

PerAtom grains_in_silo(bool dynamic, double &side_load,
                       const std::string &silo  = "cylinder z 0 0 0.03 0.0 0.09",
                       const std::string &inlet = "cylinder z 0 0 0.027 0.005 0.08",
                       bool ball                = true)
{
    const std::string motion = dynamic ? " move v_zero NULL NULL" : "";
    const std::string model =
        "hooke 2.0e3 20.0 tangential linear_history 1.0e3 0.5 0.5 damping mass_velocity";
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units si",
              "atom_style ellipsoid superellipsoid",
              "boundary f f f",
              "comm_modify vel yes",
              "atom_modify map array",
              "region box block -0.05 0.05 -0.05 0.05 -0.01 0.1 units box",
              "create_box 2 box",
              "lattice sc 0.013 origin 0.5 0.5 0.5",
              "region inlet " + inlet + " units box",
              "create_atoms 1 region inlet",
              "set group all type/fraction 2 0.5 4321",
              "set group all mass 0.0014661",
              "set type 1 shape 0.012 0.009 0.007 block 4.0 3.0",
              "set type 2 shape 0.010 0.010 0.008 block 6.0 6.0",
              "set group all quat/random 777",
              "velocity all create 3.0e19 4928 loop geom",
              "variable zero equal 0.0",
              "pair_style granular/superellipsoid",
              "pair_coeff * * " + model,
              "region silo " + silo + " side in open 1 units box" + motion,
              "region ball sphere 0 0 0.012 0.009 side out units box" + motion,
              "fix side all wall/gran/region/superellipsoid " + model + " region silo",
              ball ? "fix obst all wall/gran/region/superellipsoid " + model + " region ball" : "",
              "fix floor all wall/gran/superellipsoid " + model + " zplane 0.0 NULL",
              "fix grav all gravity 9.81 vector 0 0 -1",
              "fix integrate all nve/asphere",
              "neighbor 0.002 bin",
              "neigh_modify delay 0 every 1 check yes",
              "timestep 2.0e-5",
              "thermo_modify lost ignore",
              "run 1000 post no"});
    side_load  = fix_vector(lmp, "side", 0);
    return final_state(lmp);
}

TEST(FixWallGranSuperellipsoid, concave_second_contacts_static_equals_dynamic)
{
    if (!have_styles()) GTEST_SKIP();
    double load_static = 0.0, load_dynamic = 0.0;
    const PerAtom skipped = grains_in_silo(false, load_static);
    const PerAtom every   = grains_in_silo(true, load_dynamic);
    ASSERT_EQ(skipped.size(), 144u);
    EXPECT_EQ(max_diff(skipped, every), 0.0);
    EXPECT_EQ(load_static, load_dynamic);
    EXPECT_NE(load_static, 0.0);
}

// the same in a hopper (cone side in, open at the bottom, on the floor): the search also
// skipped where second_contact_bounds() prove a single deepest point near the first contact
// (a margin) or no contact (a clearance), bit for bit
TEST(FixWallGranSuperellipsoid, cone_second_contacts_static_equals_dynamic)
{
    if (!have_styles()) GTEST_SKIP();
    const std::string cone = "cone z 0 0 0.01 0.04 0.0 0.09", inlet = "cylinder z 0 0 0.018 0.045 0.085";
    double load_static = 0.0, load_dynamic = 0.0;
    const PerAtom skipped = grains_in_silo(false, load_static, cone, inlet);
    const PerAtom every   = grains_in_silo(true, load_dynamic, cone, inlet);
    ASSERT_EQ(skipped.size(), 32u);
    EXPECT_EQ(max_diff(skipped, every), 0.0);
    EXPECT_EQ(load_static, load_dynamic);
    EXPECT_NE(load_static, 0.0);
}

// the same in a hopper narrowing to an orifice of radius 0.014 at the floor, 8 grains poured from
// just above it: grains by the orifice reach its rim's circle with their bounding spheres, where
// the region's queries answer, and the closed form's clearance lets the searches for their second
// contacts be skipped (found at 324 of its 930 computations, instrumented), bit for bit
TEST(FixWallGranSuperellipsoid, orifice_second_contacts_static_equals_dynamic)
{
    if (!have_styles()) GTEST_SKIP();
    const std::string cone  = "cone z 0 0 0.014 0.04 0.0 0.09",
                      inlet = "cylinder z 0 0 0.016 0.003 0.03";
    double load_static = 0.0, load_dynamic = 0.0;
    const PerAtom skipped = grains_in_silo(false, load_static, cone, inlet, false);
    const PerAtom every   = grains_in_silo(true, load_dynamic, cone, inlet, false);
    ASSERT_EQ(skipped.size(), 16u);
    EXPECT_EQ(max_diff(skipped, every), 0.0);
    EXPECT_EQ(load_static, load_dynamic);
    EXPECT_NE(load_static, 0.0);
}

// a rod 0.96 x 0.15 x 0.15 (block 2 8) spinning about z (angular momentum 0.5) in the orifice of
// a hopper (radius 0.5 at its open bottom z = 0), its centre 0.05 off the axis: its ends touch the
// side in turns, each the further contact while the other is the first, and its bounding sphere
// reaches the rim's circle, where the region's queries answer. The static cone, whose second
// contacts' searches may be skipped, gives what the cone with a zero motion (searched at every
// step) gives, bit for bit, after 10,000 steps (a clearance taken as always large skips the
// other end's contacts: 619 contact-steps against 658, tried)
PerAtom rod_spinning_in_orifice(bool dynamic)
{
    const std::string motion = dynamic ? " move v_zero NULL NULL" : "";
    LAMMPS *lmp              = make_lammps();
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
              "boundary f f f", "comm_modify vel yes", "region box block -3 3 -3 3 -3 4 units box",
              "create_box 1 box", "create_atoms 1 single 0.05 0 0.08 units box",
              "set atom 1 mass 1.0", "set atom 1 shape 0.96 0.15 0.15 block 2 8",
              "set atom 1 angmom 0 0 0.5", "variable zero equal 0.0",
              "region hopper cone z 0 0 0.5 1.5 0 3 side in open 1 units box" + motion,
              "fix side all wall/gran/region/superellipsoid hooke 1.0e4 0.0 tangential "
              "linear_nohistory 0.0 0.0 region hopper",
              "fix integrate all nve/asphere", "timestep 1e-4", "run 10000 post no"});
    return final_state(lmp);
}

TEST(FixWallGranSuperellipsoid, rod_spinning_in_orifice_static_equals_dynamic)
{
    if (!have_styles()) GTEST_SKIP();
    const PerAtom skipped = rod_spinning_in_orifice(false);
    const PerAtom every   = rod_spinning_in_orifice(true);
    ASSERT_EQ(skipped.size(), 2u);
    EXPECT_EQ(max_diff(skipped, every), 0.0);
}

// --------------------------------------------------------------------------
// the curved sides of cylinders and cones in closed form (CylinderFace, ConeFace, their deepest
// points in one dimension) give the contacts the region's queries give: the same cylinder or
// cone as a cone with its radii given as equal-style variables (a varshape cone, which the fix
// leaves to the ascent with RegCone's nearest points), static and rotating about its axis.
// Grains of two shapes pushed against the side (gravity across the axis, viscous damping; flat
// faces on the concave wall: second contacts), read from a data file (cold starts): forces and
// torques at run 0 within 1e-9 of the gravity force, positions, forces and torques after 200
// steps within 1e-8 (measured: cylinder 2.8e-10 and 2.8e-9, cone 2.5e-10 and 1.6e-9; each
// solver stops where the normals agree to 1e-10 rad, or 1e-8 at its round-off floor, so that
// the two contact points differ by that much); the one-dimensional solution takes fewer Newton
// steps per ascent (cylinder 3.2 against 6)
// --------------------------------------------------------------------------

const std::vector<std::string> grains_against_side_setup = {
    "units lj",
    "atom_style ellipsoid superellipsoid",
    "atom_modify map array",
    "boundary f f f",
    "comm_modify vel yes",
    "region box block -4 4 -4 4 -4 4",
    "create_box 2 box",
};
const std::string grains_against_side_model =
    "hertz 1.0e5 20.0 tangential linear_history 5.0e4 1.0 0.5 damping viscoelastic";
// the commands of the side wall `region` and of the floor `gate` if any (a plane wall's
// arguments after the model)
std::vector<std::string> side_and_gate(const std::string &region, const std::string &gate)
{
    std::vector<std::string> c = {"region drum " + region + " side in units box",
                                  "fix w all wall/gran/region/superellipsoid " +
                                      grains_against_side_model + " region drum"};
    if (!gate.empty())
        c.push_back("fix gate all wall/gran/superellipsoid " + grains_against_side_model + " " +
                    gate);
    return c;
}

// the grains settled against the side of `wall` (side in) in a data file (once per file), pulled
// by gravity along `gravity`, on the floor of `gate` (a fix's arguments after the model) if any
std::string grains_against_side_data(const std::string &wall, const std::string &file,
                                     const std::string &gravity = "1 0 0",
                                     const std::string &gate = "")
{
    static std::map<std::string, bool> written;
    if (written[file]) return file;
    LAMMPS *lmp = make_lammps();
    run(lmp, grains_against_side_setup);
    run(lmp, {"region cloud cylinder z 0 0 2.0 -2.0 2.0 units box",
              "create_atoms 1 random 16 7719 cloud overlap 1.3 units box",
              "set type 1 type/fraction 2 0.5 991",
              "set group all mass 1.0",
              "set type 1 shape 1.0 0.7 0.5 block 4.0 3.0",
              "set type 2 shape 0.9 0.9 0.6 block 8.0 8.0",
              "set group all quat/random 3371"});
    run(lmp, side_and_gate(wall, gate));
    run(lmp, {"fix 1 all nve/asphere",
              "fix g all gravity 1.0 vector " + gravity,
              "fix damp all viscous 2.0",
              "timestep 0.0005",
              "run 20000 post no",
              "write_data " + file});
    destroy(lmp);
    written[file] = true;
    return file;
}

PerAtom grains_against_side(const std::string &data, const std::string &shape,
                            const std::string &motion, int steps, double &load, std::string &log,
                            const std::string &gravity = "1 0 0", const std::string &gate = "")
{
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
              "boundary f f f", "comm_modify vel yes", "read_data " + data});
    run(lmp, {"variable theta equal 0.5*elapsed*dt", "variable r equal 3.0",
              "variable rlo equal 2.4", "variable rhi equal 3.6"});
    run(lmp, side_and_gate(shape + motion, gate));
    log           = run_capture(lmp, {"fix 1 all nve/asphere",
                                      "fix g all gravity 1.0 vector " + gravity, "timestep 0.0005",
                                      fmt::format("run {} post no", steps)});
    load          = fix_vector(lmp, "w", 0);
    PerAtom state = gather(lmp, "x");
    for (auto &[id, v] : gather(lmp, "f"))
        state[id + 1000] = v;
    for (auto &[id, v] : gather(lmp, "torque"))
        state[id + 2000] = v;
    destroy(lmp);
    return state;
}

// Newton steps per ascent of the curved faces in a run's statistics line
double newton_steps(const std::string &log)
{
    std::smatch m;
    if (!std::regex_search(log, m, std::regex("ascents, ([0-9.]+) Newton steps each"))) return -1.0;
    return std::stod(m[1]);
}

void closed_form_equals_region_queries(const std::string &data, const std::string &closed,
                                       const std::string &queried,
                                       const std::string &gravity = "1 0 0",
                                       const std::string &gate = "", double steps_ratio = 0.8)
{
    for (const std::string motion : {"", " rotate v_theta 0 0 0 0 0 1"}) {
        double load0 = 0.0, load0_queried = 0.0, load = 0.0, load_queried = 0.0;
        std::string log, log_queried;
        const PerAtom a0 = grains_against_side(data, closed, motion, 0, load0, log, gravity, gate);
        const PerAtom b0 = grains_against_side(data, queried, motion, 0, load0_queried, log_queried,
                                               gravity, gate);
        EXPECT_GT(load0, 0.1) << closed << motion;    // grains in contact with the wall
        EXPECT_LT(max_diff(a0, b0), 1e-9) << closed << motion;
        const PerAtom a = grains_against_side(data, closed, motion, 200, load, log, gravity, gate);
        const PerAtom b = grains_against_side(data, queried, motion, 200, load_queried, log_queried,
                                              gravity, gate);
        ASSERT_EQ(a.size(), 48u);
        EXPECT_LT(max_diff(a, b), 1e-8) << closed << motion;
        EXPECT_NEAR(load, load_queried, 1e-8) << closed << motion;
        // (the ascent of the region's queries does not converge once in the rotating drum, a
        // flat face of an (8,8) grain on the concave wall: its deepest point found is within
        // the tolerance above all the same)
        EXPECT_THAT(log, ContainsRegex(" 0 not converged, 0 stopped at a face's end"));
        EXPECT_LT(newton_steps(log), steps_ratio * newton_steps(log_queried)) << closed << motion;
        if (verbose)
            std::cout << closed << " against " << queried << motion << ": run 0 "
                      << max_diff(a0, b0) << ", 200 steps " << max_diff(a, b) << ", wall load "
                      << load0 << ", Newton steps per ascent " << newton_steps(log) << " against "
                      << newton_steps(log_queried) << "\n";
    }
}

TEST(FixWallGranSuperellipsoid, cylinder_in_closed_form_equals_region_queries)
{
    if (!have_styles()) GTEST_SKIP();
    const std::string data =
        grains_against_side_data("cylinder z 0 0 3.0 -3.5 3.5", "wall-gse-against-side.data");
    closed_form_equals_region_queries(data, "cylinder z 0 0 3.0 -3.5 3.5",
                                      "cone z 0 0 v_r v_r -3.5 3.5");
}

TEST(FixWallGranSuperellipsoid, cone_in_closed_form_equals_region_queries)
{
    if (!have_styles()) GTEST_SKIP();
    const std::string data =
        grains_against_side_data("cone z 0 0 2.4 3.6 -3.5 3.5", "wall-gse-against-cone.data");
    closed_form_equals_region_queries(data, "cone z 0 0 2.4 3.6 -3.5 3.5",
                                      "cone z 0 0 v_rlo v_rhi -3.5 3.5");
}

// A hopper: the grains settled on a plane gate (z = -3) at the open narrow end of a cone and
// against its side, most of them across the rim (their bounding spheres reach past it). Beyond
// an open rim the region's queries measure the depths from the rim's edge, the closed form has
// no points: it applies only where the rim's circle is clear of the bounding sphere. Measured:
// run 0 8.6e-12, after 200 steps 1.5e-9 static and 4.1e-10 rotating; Newton steps per ascent
// 5.1 against 7.1
TEST(FixWallGranSuperellipsoid, cone_open_rim_in_closed_form_equals_region_queries)
{
    if (!have_styles()) GTEST_SKIP();
    const std::string gate = "zplane -3.0 NULL", gravity = "1 0 -1";
    const std::string data = grains_against_side_data("cone z 0 0 2.4 3.6 -3.0 3.0 open 1",
                                                      "wall-gse-against-cone-rim.data", gravity,
                                                      gate);
    // the grains resting on the gate, centres within 0.5 of the rim's plane (their bounding
    // radii 0.66 and 0.70): 6 of the 16
    double load = 0.0;
    std::string log;
    int across = 0;
    for (const auto &[id, x] : grains_against_side(data, "cone z 0 0 2.4 3.6 -3.0 3.0 open 1", "",
                                                   0, load, log, gravity, gate))
        if (id < 1000 && x[2] < -3.0 + 0.5) across++;
    EXPECT_GE(across, 5);
    closed_form_equals_region_queries(data, "cone z 0 0 2.4 3.6 -3.0 3.0 open 1",
                                      "cone z 0 0 v_rlo v_rhi -3.0 3.0 open 1", gravity, gate);
}

// grains whose bounding spheres reach an open rim's circle, the side's nearest point of their
// centres on the side (helper-20): an ellipsoid 1 x 0.6 x 0.6 in an orifice of radius 0.35, its
// rim 0.010 inside the grain, the face not penetrated, and the same at the narrow rim at hi
// (0.0046 inside). The static cone's closed form had no points beyond the rim: no force (the
// queries 96), and 16% less force. Now the static cone gives the varshape cone's forces
TEST(FixWallGranSuperellipsoid, edge_of_an_open_rim_inside_a_grain)
{
    if (!have_styles()) GTEST_SKIP();
    struct Case {
        const char *cone, *quat;
        double x, y, z;
        double rlo, rhi, lo, hi;
    };
    for (const Case &g :
         {Case{"open 1 open 2", "-0.34263388861725 0.7401453209270189 0.5786077447466998 "
               "126.54934299580619",
               -0.031757548801287706, 0.03312564521078217, 0.3166444961156112, 0.35,
               1.5047005383792516, 0.0, 2.0},
          Case{"open 1 open 2", "0.5505206171459269 -0.40968022720658015 0.7273851535006971 "
               "255.8187944619276",
               -0.3418949382497247, 0.0019622998072568124, -0.09892899072763259,
               1.8047005383792514, 0.65, -2.0, 0.0}}) {
        double force[2][3];
        for (int varshape = 0; varshape < 2; varshape++) {
            LAMMPS *lmp = make_lammps();
            run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "boundary f f f",
                      "region box block -5 5 -5 5 -5 5 units box", "create_box 1 box",
                      fmt::format("variable rlo equal {:.17g}", g.rlo),
                      fmt::format("variable rhi equal {:.17g}", g.rhi),
                      fmt::format("region c cone z 0 0 {} {} {:.17g} {:.17g} side in {} units box",
                                  varshape ? "v_rlo" : fmt::format("{:.17g}", g.rlo),
                                  varshape ? "v_rhi" : fmt::format("{:.17g}", g.rhi), g.lo, g.hi,
                                  g.cone),
                      fmt::format("create_atoms 1 single {:.17g} {:.17g} {:.17g} units box", g.x,
                                  g.y, g.z),
                      "set atom 1 mass 1.0", "set atom 1 shape 1.0 0.6 0.6 block 2 2",
                      fmt::format("set atom 1 quat {}", g.quat), "comm_modify vel yes",
                      "fix w all wall/gran/region/superellipsoid hooke 1.0e4 10.0 tangential "
                      "linear_history 5.0e3 0.5 0.4 damping mass_velocity region c",
                      "fix nve all nve/asphere", "run 0 post no"});
            for (int d = 0; d < 3; d++) force[varshape][d] = fix_vector(lmp, "w", d);
            destroy(lmp);
        }
        const double scale = std::sqrt(force[1][0] * force[1][0] + force[1][1] * force[1][1] +
                                       force[1][2] * force[1][2]);
        EXPECT_GT(scale, 0.1);
        for (int d = 0; d < 3; d++) EXPECT_NEAR(force[0][d], force[1][d], 1e-9 * scale);
    }
}

// --------------------------------------------------------------------------
// a grain whose centre starts exactly on the axis of a static narrow tube with a cap in reach
// (helper-17's S1): LAMMPS reports no side point for a centre on the axis, and the screening
// took the cap's distance for its margin, so that the grain sank 0.081 into the side unseen
// for 4000 steps and was thrown out (|F| 814). Now static (screened), INF and dynamic (zero
// motion) tubes, cylinder and cone, give the same run: the first contact at step 10400 with
// |F| 0.24, the largest force below 5
// --------------------------------------------------------------------------

PerAtom grain_on_tube_axis(const std::string &tube, double &fmax)
{
    LAMMPS *lmp = make_lammps();
    const std::string log =
        run_capture(lmp, {"units lj",
                          "atom_style ellipsoid superellipsoid",
                          "atom_modify map array",
                          "boundary f f f",
                          "region box block -8 8 -3 3 -3 3 units box",
                          "create_box 1 box",
                          "create_atoms 1 single -5.25 0.0 0.0 units box",
                          "set group all mass 1.0",
                          "set group all shape 1.0 0.6 0.4",
                          "set group all block 2 2",
                          "set group all quat 0.5557 0.8084 -0.1844 262.2",
                          "velocity all set -0.1857 -0.1092 0.3152",
                          "variable zero equal 0.0",
                          "region tube " + tube + " side in units box",
                          "fix w all wall/gran/region/superellipsoid hertz 1e5 300 tangential "
                          "linear_history 5e4 1.0 0.5 damping viscoelastic region tube",
                          "fix g all gravity 1.0 vector 0 0 -1",
                          "fix vv all viscous 10",
                          "fix 1 all nve/asphere",
                          "timestep 2e-4",
                          "variable fmag equal sqrt(fx[1]^2+fy[1]^2+fz[1]^2)",
                          "thermo_style custom step v_fmag",
                          "thermo_modify format float %20.12g",
                          "thermo 10",
                          "run 15500 post no"});
    // the thermo lines: step |F|
    fmax = 0.0;
    std::istringstream lines(log);
    std::string line;
    while (std::getline(lines, line)) {
        std::istringstream words(line);
        long step = -1;
        double f  = 0.0;
        if ((words >> step >> f) && words.eof()) fmax = std::max(fmax, f);
    }
    PerAtom x = gather(lmp, "x");
    destroy(lmp);
    return x;
}

TEST(FixWallGranSuperellipsoid, grain_on_the_axis_of_a_capped_tube)
{
    if (!have_styles()) GTEST_SKIP();
    double f_static = 0.0, f_inf = 0.0, f_dynamic = 0.0, f_cone = 0.0;
    const PerAtom screened = grain_on_tube_axis("cylinder x 0 0 0.65 -6 6", f_static);
    const PerAtom inf      = grain_on_tube_axis("cylinder x 0 0 0.65 INF INF", f_inf);
    const PerAtom dynamic  = grain_on_tube_axis("cylinder x 0 0 0.65 -6 6 move NULL NULL v_zero",
                                                f_dynamic);
    const PerAtom cone     = grain_on_tube_axis("cone x 0 0 0.65 0.65 -6 6", f_cone);
    EXPECT_LT(f_static, 5.0);    // before: 814
    EXPECT_LT(f_cone, 5.0);
    EXPECT_LT(max_diff(screened, dynamic), 1e-12);
    EXPECT_LT(max_diff(screened, inf), 1e-9);
    EXPECT_LT(max_diff(screened, cone), 1e-6);
    if (verbose)
        std::cout << "grain on the axis: largest |F| " << f_static << " " << f_inf << " "
                  << f_dynamic << " " << f_cone << "; differences " << max_diff(screened, dynamic)
                  << " " << max_diff(screened, inf) << " " << max_diff(screened, cone) << "\n";
}

// --------------------------------------------------------------------------
// history through atom sorting: walls only, so that every particle's trajectory is its own
// and sorting every step must not change a bit of it
// --------------------------------------------------------------------------

std::vector<std::string> sliding_grains(const std::string &sort)
{
    std::vector<std::string> c = {
        "units lj",
        "atom_style ellipsoid superellipsoid",
        "atom_modify map array sort " + sort,
        "boundary p p f",
        "region box block -4 4 -4 4 0 5",
        "create_box 2 box",
        "region layer block -3.5 3.5 -3.5 3.5 0.6 1.4",
        "create_atoms 1 random 24 8123 layer overlap 1.6 units box",
        "set type 1 type/fraction 2 0.5 3311",
        "set group all mass 1.0",
        "set type 1 shape 1.2 0.9 0.8",
        "set type 1 block 2.0 2.0",
        "set type 2 shape 1.0 0.8 0.7",
        "set type 2 block 6.0 3.0",
        "set group all quat/random 18238",
        "velocity all create 3.0 4928459 loop geom",
        "timestep 0.0005",
        "fix 1 all nve/asphere",
        "fix g all gravity 10.0 vector 0 0 -1",
        "fix w all wall/gran/superellipsoid hertz/material 1.0e5 20.0 0.3 tangential mindlin NULL "
        "1.0 0.5 rolling sds 100.0 1.0 0.2 zplane 0.0 NULL shear x 0.5",
    };
    return c;
}

TEST(FixWallGranSuperellipsoid, history_survives_sorting)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *sorted   = make_lammps();
    LAMMPS *unsorted = make_lammps();
    run(sorted, sliding_grains("1 0.6"));
    run(unsorted, sliding_grains("0 0.0"));
    run(sorted, {"run 1500 post no"});
    run(unsorted, {"run 1500 post no"});
    // sorting has moved atoms between slots (their history with them)
    bool moved = false;
    for (int i = 0; i < sorted->atom->nlocal; i++)
        if (sorted->atom->tag[i] != unsorted->atom->tag[i]) moved = true;
    EXPECT_TRUE(moved);
    EXPECT_EQ(max_diff(gather(sorted, "x"), gather(unsorted, "x")), 0.0);
    EXPECT_EQ(max_diff(gather(sorted, "angmom"), gather(unsorted, "angmom")), 0.0);
    // contacts on the floor carry their histories
    EXPECT_GT(std::fabs(fix_vector(sorted, "w", 2)), 100.0);
    EXPECT_EQ(fix_vector(sorted, "w", 0), fix_vector(unsorted, "w", 0));
    destroy(sorted);
    destroy(unsorted);
}

// a side-out region with open faces (a tube's open top seen from outside): contacts at the
// rims of its open faces are not handled (helper-21: a plate on such a rim sinks into the
// solid, or is thrown off with 3000 times its kinetic energy); the run warns
TEST(FixWallGranSuperellipsoid, warns_about_open_faces_seen_from_outside)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    auto lines  = grain_in_region("1.0 1.0 1.0", "2.0 2.0", "1 0 0 0", 0.0, 0.0, 3.0,
                                  "cylinder z 0 0 1.0 0.0 2.0 side out open 2");
    run(lmp, lines);
    const std::string out = run_capture(lmp, {"run 0 post no"});
    EXPECT_THAT(out, HasSubstr("WARNING: fix wall/gran/region/superellipsoid: region r is side "
                               "out with open faces: contacts at the rims of its open faces are "
                               "not handled"));
    destroy(lmp);
}

// particles whose centre starts beyond a wall do not touch it, and are counted (at the setup
// of a run as well)
TEST(FixWallGranSuperellipsoid, warns_about_particles_beyond)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    auto lines  = one_particle("1.0 1.0 1.0", "2.0 2.0", -0.2);
    lines.insert(lines.end(), {"create_atoms 1 single 1.0 1.0 2.0 units box",
                               "create_atoms 1 single -1.0 1.0 -0.3 units box",
                               "set group all shape 1.0 1.0 1.0", "set group all block 2.0 2.0",
                               "set group all mass 1.0",
                               "fix w all wall/gran/superellipsoid hooke 1000.0 0.0 tangential "
                               "linear_history 500.0 0.0 0.5 zplane 0.0 NULL"});
    run(lmp, lines);
    const std::string out = run_capture(lmp, {"run 10"});
    EXPECT_THAT(out, HasSubstr("WARNING: fix wall/gran/superellipsoid w: 2 particle(s) of group "
                               "all have their centre beyond the wall; they do not interact "
                               "with it"));
    EXPECT_THAT(out, HasSubstr("22 particle-steps with the centre beyond the wall"));
    EXPECT_EQ(lmp->atom->f[0][2], 0.0);
    destroy(lmp);
}

// a restart file whose wall history has another layout (the fix redefined with a model of
// other history sizes): dropped with a warning, the contacts start afresh
TEST(FixWallGranSuperellipsoid, restart_with_other_model_layout)
{
    if (!have_styles()) GTEST_SKIP();
    const std::string file = "wall_gse_layout.restart";
    auto model             = [](const char *rolling) {
        return std::string("fix w all wall/gran/superellipsoid hooke 1.0e4 10.0 tangential "
                                                   "linear_history 5000.0 0.5 0.5 ") +
               rolling + " zplane 0.0 NULL";
    };
    LAMMPS *lmp = make_lammps();
    auto lines  = one_particle("1.0 1.0 1.0", "8.0 8.0", 0.49);
    lines.insert(lines.end(),
                 {"fix g all gravity 1.0 vector 0 0 -1", model(""), "velocity all set 0.5 0.0 0.0",
                  "timestep 0.0001", "run 100 post no", "write_restart " + file});
    run(lmp, lines);
    destroy(lmp);
    for (const char *rolling : {"", "rolling sds 100.0 1.0 0.2"}) {
        lmp = make_lammps();
        run(lmp, {"read_restart " + file, "fix 1 all nve/asphere", model(rolling)});
        const std::string out = run_capture(lmp, {"run 10 post no"});
        const bool other      = rolling[0] != '\0';
        EXPECT_EQ(out.find("their wall contacts start afresh") != std::string::npos, other)
            << rolling;
        EXPECT_GT(std::fabs(fix_vector(lmp, "w", 2)), 1.0);
        destroy(lmp);
    }
    remove(file.c_str());
}

} // namespace

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleMock(&argc, argv);
    if ((argc > 1) && (strcmp(argv[1], "-v") == 0)) verbose = true;
    std::cout.precision(10);
    int rv = RUN_ALL_TESTS();
    MPI_Finalize();
    return rv;
}

// --------------------------------------------------------------------------
// what the search for a second contact proved out of contact starts afresh with each run: a
// plate (8,8) lies with its face across the inside of a cylinder, its rounded edges 0.05 short
// of the wall (the search's bounds prove that clearance), and is moved between the runs
// without velocity (set x) into the wall by 0.11, both edges in it (the kernel test's case):
// at run 0 the static region finds the second contact as the region made dynamic by a zero
// motion (searched at every step) does. With the clearance kept from the last run the search
// was skipped: one contact, a force across the axis and a torque
// --------------------------------------------------------------------------

std::vector<double> plate_moved_between_runs(bool dynamic)
{
    const std::string motion = dynamic ? " move v_zero NULL NULL" : "";
    // the box 0.2 beyond the touch of its edges at x = +-1.2: the edges 0.1094 in the wall
    const double y_in = std::sqrt(9.0 - 1.44) - 0.5 + 0.2, y_out = y_in - 0.1094 - 0.05;
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj",
              "atom_style ellipsoid superellipsoid",
              "atom_modify map array",
              "boundary f f f",
              "region box block -4 4 -4 4 -4 4",
              "create_box 1 box",
              fmt::format("create_atoms 1 single 0 {:.17g} 0", y_out),
              "set type 1 mass 1.0",
              "set type 1 shape 2.4 1.0 2.4 block 8.0 8.0",
              "variable zero equal 0.0",
              "region tube cylinder z 0 0 3.0 -3.5 3.5 side in units box" + motion,
              // a tangential model without history: mirror-image contacts, no tangential force
              "fix wall all wall/gran/region/superellipsoid hooke 1000.0 0.0 tangential "
              "linear_nohistory 0.5 0.5 region tube",
              "fix integrate all nve/asphere",
              "timestep 1.0e-4",
              "run 20 post no",
              fmt::format("set atom 1 x 0 y {:.17g} z 0", y_in),
              "run 0 post no"});
    std::vector<double> out;
    for (int d = 0; d < 3; d++) out.push_back(lmp->atom->f[0][d]);
    for (int d = 0; d < 3; d++) out.push_back(lmp->atom->torque[0][d]);
    destroy(lmp);
    return out;
}

TEST(FixWallGranSuperellipsoid, second_contact_bounds_start_afresh)
{
    if (!have_styles()) GTEST_SKIP();
    const std::vector<double> skipping = plate_moved_between_runs(false);
    const std::vector<double> every    = plate_moved_between_runs(true);
    for (int d = 0; d < 6; d++)
        EXPECT_EQ(skipping[d], every[d]) << d;
    // both rounded edges in the wall: mirror images, the force along -y
    EXPECT_LT(every[1], 0.0);
    EXPECT_NEAR(every[0], 0.0, 1e-9 * std::fabs(every[1]));
    EXPECT_NEAR(every[5], 0.0, 1e-9 * std::fabs(every[1]));
}

// --------------------------------------------------------------------------
// a rounded cube (8,8) tilted on an edge inside a static cylinder rocks onto its other edge
// under gravity across the axis: the margin of the second contact's bounds was used beyond
// the depth it holds for (the other edge, outside the first's directions, came into contact
// while the search was skipped: one contact for 5 steps; hostile test). Static = dynamic
// (searched at every step), bit for bit, over 60 steps
// --------------------------------------------------------------------------

// the box of the hostile tests below: a cylinder of radius 2 along z (region wall), static or
// made dynamic by a zero motion, in a box of 12
std::vector<std::string> tube_of_radius_2(bool dynamic, std::vector<std::string> more)
{
    std::vector<std::string> lines = {
        "units lj",
        "atom_style ellipsoid superellipsoid",
        "atom_modify map array",
        "boundary f f f",
        "comm_modify vel yes",
        "region box block -6 6 -6 6 -6 6 units box",
        "create_box 1 box",
        "variable zero equal 0.0",
        std::string("region wall cylinder z 0 0 2.0 -4 4 side in units box") +
            (dynamic ? " move v_zero NULL NULL" : "")};
    lines.insert(lines.end(), more.begin(), more.end());
    return lines;
}

PerAtom rocking_cube(bool dynamic)
{
    LAMMPS *lmp = make_lammps();
    run(lmp, tube_of_radius_2(dynamic, {"create_atoms 1 single -1.54619052973193 0.3153400973552279 -2.042762956309786 "
              "units box",
              "set type 1 mass 1.0",
              "set type 1 shape 0.8 0.8 0.8 block 8 8",
              "set atom 1 quat 0.989366598086563 -0.09084131737696977 0.11358516473483005 "
              "272.88119704891227",
              "velocity all set 0.00440204859019607 0.1265436354318628 -0.1399784524244737",
              "set atom 1 angmom 0.01277160633409988 -0.03163086660086146 0.01493919052762086",
              "fix side all wall/gran/region/superellipsoid hooke 1e4 50 tangential "
              "linear_history 5e3 1.0 0.5 region wall",
              "fix grav all gravity 10.0 vector -1 0 0",
              "fix visc all viscous 0.5",
              "fix nve all nve/asphere",
              "timestep 5e-4",
              "run 60 post no"}));
    return final_state(lmp);
}

TEST(FixWallGranSuperellipsoid, rocking_cube_static_equals_dynamic)
{
    if (!have_styles()) GTEST_SKIP();
    const PerAtom skipped = rocking_cube(false);
    const PerAtom every   = rocking_cube(true);
    ASSERT_EQ(skipped.size(), 2u);
    EXPECT_EQ(max_diff(skipped, every), 0.0);
}

// --------------------------------------------------------------------------
// 24 plates (8,8) poured into a static cylinder; between the runs one of them is turned deep
// into the wall (set quat): the run's setup, which leaves the caches' points as they were,
// found its second contact out of contact, and the point left in its cache was read as a
// clearance at the next step (a search skipped, the second contact missed; hostile test).
// Static = dynamic (searched at every step), bit for bit
// --------------------------------------------------------------------------

PerAtom plates_turned_between_runs(bool dynamic)
{
    const std::string model = "hooke 1e4 50 tangential linear_history 5e3 1.0 0.5";
    LAMMPS *lmp = make_lammps();
    run(lmp, tube_of_radius_2(dynamic, {"lattice sc 1.38 origin 0.5 0.5 0.5",
              "region src cylinder z 0 0 1.2 -3 3 units box",
              "create_atoms 1 region src",
              "set type 1 mass 1.0",
              "set type 1 shape 1.2 0.5 1.2 block 8 8",
              "set group all quat/random 14",
              "pair_style granular/superellipsoid",
              "pair_coeff * * " + model,
              "neighbor 0.1 bin",
              "neigh_modify delay 0 every 1 check yes",
              "fix side all wall/gran/region/superellipsoid " + model + " region wall",
              "fix grav all gravity 10.0 vector -1 0 0",
              "fix visc all viscous 0.5",
              "fix nve all nve/asphere",
              "timestep 0.0005",
              "run 1500 post no",
              "set atom 15 quat 0.3 0.4 0.5 37",
              "run 100 post no"}));
    return final_state(lmp);
}

TEST(FixWallGranSuperellipsoid, plates_turned_between_runs_static_equals_dynamic)
{
    if (!have_styles()) GTEST_SKIP();
    const PerAtom skipped = plates_turned_between_runs(false);
    const PerAtom every   = plates_turned_between_runs(true);
    ASSERT_EQ(skipped.size(), 48u);
    EXPECT_EQ(max_diff(skipped, every), 0.0);
}
