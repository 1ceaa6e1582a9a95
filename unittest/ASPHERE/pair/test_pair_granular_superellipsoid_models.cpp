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

// pair_style granular/superellipsoid with the models beyond hooke/hertz and linear_history
// (issue 16) in LAMMPS runs against analytic solutions: rolling resistance (sds) and
// twisting (marshall) decelerating spheres and ellipsoids on a frozen floor, the coefficient
// of restitution of coeff_restitution, the pull-off forces of dmt and jkr with the
// curvature radius, heat conduction between two particles at the rate of the radius and
// area models; errors of mixing different models.

#include "atom.h"
#include "fix.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "update.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include "../lammps_session.h"

#include <cmath>
#include <cstring>
#include <mpi.h>
#include <string>
#include <vector>

bool verbose = false;

using LAMMPS_NS::LAMMPS;

namespace {

using namespace LammpsSession;

bool have_style()
{
    return have_styles();
}

// angular velocity of atom ID 2 about a principal axis k: angmom_k / I_k (the body axes
// stay aligned with the space axes in these tests)
double omega(LAMMPS *lmp, int k, double inertia)
{
    return lmp->atom->angmom[lmp->atom->map(2)][k] / inertia;
}

// a particle (atom 2, type 2) resting on the flat top of a frozen slab (atom 1: half axes
// 24 x 3 x 0.5, n = 10: at |x| < 8 its top is level to 1e-6 and its curvature below 1e-5)
// at x, under gravity g = 1, settled; shape: its three diameters, half_height: its half
// height
std::vector<std::string> on_floor(const std::string &shape, double x, double half_height,
                                  double mass, double kn, const std::string &models)
{
    const double z = 0.5 + half_height - mass / kn; // at the equilibrium overlap m g / kn
    return {"units lj",
            "atom_style ellipsoid superellipsoid",
            "atom_modify map array",
            "comm_modify vel yes",
            "boundary f f f",
            "region box block -30 30 -10 10 -3 5",
            "create_box 2 box",
            "create_atoms 1 single 0.0 0.0 0.0 units box",
            fmt::format("create_atoms 2 single {} 0.0 {} units box", x, z),
            "set type 1 mass 1000.0",
            fmt::format("set type 2 mass {}", mass),
            "set type 1 shape 48.0 6.0 1.0",
            "set type 1 block 10.0 10.0",
            "set type 2 shape " + shape,
            "set type 2 block 2.0 2.0",
            "group floor type 1",
            "group grain type 2",
            "velocity all set 0 0 0",
            "pair_style granular/superellipsoid",
            fmt::format("pair_coeff * * hooke {} 200.0 tangential linear_history {} 0.5 0.5 "
                        "damping mass_velocity {}",
                        kn, 0.5 * kn, models),
            "timestep 0.0005",
            "fix 1 grain nve/asphere",
            "fix 2 floor freeze",
            "fix 3 grain gravity 1.0 vector 0 0 -1",
            "run 2000 post no"};
}

} // namespace

// --------------------------------------------------------------------------
// rolling resistance: a sphere (radius r = 0.5) and a prolate spheroid (half axes 0.5, 1,
// 0.5, rolling about its long axis y like a cylinder of radius b = 0.5) roll along x on a
// flat frozen floor with sliding friction (no slip) and rolling sds. In the sliding regime
// of the rolling spring (k_roll xi_r > mu_roll F_n) the rolling torque is mu_roll F_n Reff
// with Reff the curvature radius of the contact (the rolling radius), F_n = m g. Rolling
// without slipping about the contact point, (I + m b^2) domega/dt = -mu_roll m g Reff.
// Sphere: Reff = r (the floor is flat), I = 0.4 m r^2. Spheroid: at its lowest point the
// principal curvatures are 1/b (the circular section) and b/a_y^2 = 0.5 (along its axis),
// the mean curvature radius Reff = 2 / (1/b + b/a_y^2) = 0.8, I_y = m (a^2 + c^2) / 5 = 0.4 m
// b^2. (The branch vector is b - delta/2 long: 1e-5 of b, below what is measured.)
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoidModels, rolling_resistance_decelerates)
{
    if (!have_style()) GTEST_SKIP();
    const double mu_roll = 0.1, g = 1.0, m = 1.0, b = 0.5, kn = 1.0e5;
    struct Case {
        const char *shape;
        double reff;
    };
    for (const Case &c : {Case{"1.0 1.0 1.0", 0.5}, Case{"1.0 2.0 1.0", 0.8}}) {
        LAMMPS *lmp = make_lammps();
        run(lmp,
            on_floor(c.shape, -6.0, b, m, kn, fmt::format("rolling sds 1000.0 0.0 {}", mu_roll)));
        const double inertia = 0.4 * m * b * b;
        // rolling without slipping: v = omega_y b
        run(lmp, {"velocity grain set 1.0 0.0 0.0",
                  fmt::format("set group grain angmom 0.0 {} 0.0", inertia * 1.0 / b),
                  "run 400 post no"});
        const double t1 = lmp->update->ntimestep * 0.0005, w1 = omega(lmp, 1, inertia);
        const double v1 = lmp->atom->v[lmp->atom->map(2)][0];
        run(lmp, {"run 8000 post no"});
        const double t2 = lmp->update->ntimestep * 0.0005, w2 = omega(lmp, 1, inertia);
        const double v2       = lmp->atom->v[lmp->atom->map(2)][0];
        const double alpha    = (w1 - w2) / (t2 - t1);
        const double expected = mu_roll * m * g * c.reff / (inertia + m * b * b);
        if (verbose)
            std::cout << "rolling " << c.shape << ": omega " << w1 << " -> " << w2
                      << ", angular deceleration " << alpha << " (analytic " << expected
                      << "), v/(omega b) " << v2 / (w2 * b) << "\n";
        ASSERT_GT(w2, 0.5 * w1); // still rolling
        EXPECT_NEAR(alpha, expected, 1.0e-3 * expected) << c.shape;
        EXPECT_NEAR((v1 - v2) / (t2 - t1), alpha * b, 1.0e-3 * alpha * b) << c.shape;
        EXPECT_NEAR(v2, w2 * b, 1.0e-3 * v2) << c.shape; // no slip
        destroy(lmp);
    }
}

// --------------------------------------------------------------------------
// twisting: a particle spinning about the vertical (the contact normal) on the floor. No
// sliding velocity arises (omega parallel to the branch vector). Marshall's twisting torque
// at its limit (eq. 44 of Marshall, J. Comp. Phys. 228 (2009) 1541) is (2/3) mu a F_n, with
// the contact radius a = sqrt(R delta) (R = 1 / (k_i + k_j), here the particle's own mean
// curvature radius at its lowest point, the floor being flat), delta = m g / kn, so that
// I_z domega/dt = -(2/3) mu a m g. Sphere: R = r = 0.5, I_z = 0.4 m r^2. Oblate ellipsoid of
// half axes 0.6, 0.6, 0.4 on its short axis: R = a^2 / c = 0.9 (the contact radius uses it
// uncapped; the curvature radius Reff is capped at the bounding radius 0.6), I_z = m (a^2 +
// b^2) / 5.
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoidModels, twisting_marshall_stops_spin)
{
    if (!have_style()) GTEST_SKIP();
    const double mu = 0.5, g = 1.0, m = 1.0, kn = 1.0e4;
    struct Case {
        const char *shape;
        double half_height, R, inertia;
    };
    for (const Case &c : {Case{"1.0 1.0 1.0", 0.5, 0.5, 0.4 * 0.25},
                          Case{"1.2 1.2 0.8", 0.4, 0.9, 0.2 * (0.36 + 0.36)}}) {
        LAMMPS *lmp = make_lammps();
        run(lmp, on_floor(c.shape, 0.0, c.half_height, m, kn, "twisting marshall"));
        run(lmp,
            {fmt::format("set group grain angmom 0.0 0.0 {}", c.inertia * 2.0), "run 400 post no"});
        const double t1 = lmp->update->ntimestep * 0.0005, w1 = omega(lmp, 2, c.inertia);
        run(lmp, {"run 6000 post no"});
        const double t2 = lmp->update->ntimestep * 0.0005, w2 = omega(lmp, 2, c.inertia);
        const double a        = sqrt(c.R * m * g / kn);
        const double expected = 2.0 / 3.0 * mu * a * m * g / c.inertia;
        const double alpha    = (w1 - w2) / (t2 - t1);
        if (verbose)
            std::cout << "twisting " << c.shape << ": omega " << w1 << " -> " << w2
                      << ", angular deceleration " << alpha << " (analytic " << expected << ")\n";
        ASSERT_GT(w2, 0.1);
        EXPECT_NEAR(alpha, expected, 1.0e-4 * expected) << c.shape;
        // the spin axis stays vertical, the particle in place
        EXPECT_NEAR(omega(lmp, 0, c.inertia), 0.0, 1e-10);
        EXPECT_NEAR(lmp->atom->v[lmp->atom->map(2)][0], 0.0, 1e-10);
        destroy(lmp);
    }
}

// --------------------------------------------------------------------------
// coeff_restitution: head-on collisions of two ellipsoids (14 x 10 x 8 diameters 2.0 1.2
// 0.8) tip on (along their long axes) and side on (along their middle axes), no friction:
// the normal restitution is the requested e. Exact for hooke (the damping is that of a
// linear oscillator with ln e = -pi zeta / sqrt(1 - zeta^2)); for hertz the damping law
// (sqrt(meff dF/ddelta) prefactor) makes e independent of the impact speed and the formula
// reproduces it closely.
// --------------------------------------------------------------------------

// half: the half axis along the line of centres; they start 0.6 apart at relative speed 2
double collide(const std::string &normal, const std::string &quat, double half, double dt,
               int nsteps)
{
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj",
              "atom_style ellipsoid superellipsoid",
              "atom_modify map array",
              "comm_modify vel yes",
              "boundary f f f",
              "region box block -5 5 -3 3 -3 3",
              "create_box 1 box",
              fmt::format("create_atoms 1 single {} 0.0 0.0 units box", -half - 0.3),
              fmt::format("create_atoms 1 single {} 0.0 0.0 units box", half + 0.3),
              "set group all mass 1.0",
              "set group all shape 2.0 1.2 0.8",
              "set group all block 2.0 2.0",
              "set group all quat " + quat,
              "velocity all set 0 0 0",
              "set atom 1 vx 1.0",
              "set atom 2 vx -1.0",
              "pair_style granular/superellipsoid",
              "pair_coeff * * " + normal +
                  " tangential linear_history 1000.0 0.0 0.0 damping coeff_restitution",
              fmt::format("timestep {}", dt),
              "fix 1 all nve/asphere",
              fmt::format("run {} post no", nsteps)});
    const double e = (lmp->atom->v[1][0] - lmp->atom->v[0][0]) / 2.0;
    EXPECT_NEAR(lmp->atom->v[0][1], 0.0, 1e-12);
    destroy(lmp);
    return e;
}

TEST(PairGranSuperellipsoidModels, coeff_restitution_tip_and_side)
{
    if (!have_style()) GTEST_SKIP();
    for (double e : {0.9, 0.5}) {
        for (const char *normal : {"hooke 1.0e4", "hertz/material 1.0e6"}) {
            const std::string coeff =
                fmt::format("{} {} {}", normal, e, normal[1] == 'o' ? "" : "0.3");
            // the gap closes after 0.3, the contact lasts ~0.02 (hooke) or less
            const double tip  = collide(coeff, "0 0 1 0", 1.0, 2.0e-5, 20000);
            const double side = collide(coeff, "0 0 1 90", 0.6, 2.0e-5, 20000);
            if (verbose)
                std::cout << "coeff_restitution " << coeff << ": tip on " << tip << " side on "
                          << side << "\n";
            EXPECT_NEAR(tip, e, 3.0e-3) << coeff;
            EXPECT_NEAR(side, e, 3.0e-3) << coeff;
        }
    }
}

// --------------------------------------------------------------------------
// adhesion: two ellipsoids pressed together, then pulled apart slowly (fix move, no
// damping); the largest tensile force is the model's pull-off force with the curvature
// radius R = 1 / (k_i + k_j) of the contact (mean curvatures k): DMT 4 pi gamma R (reached
// as the overlap vanishes), JKR 3 pi gamma R (the minimum of F(delta), passed at a gap
// before the pair separates at the pull-off distance). Tip on (long axes, half axes a =
// 1, b = 0.6, c = 0.4): k = (a/b^2 + a/c^2) / 2, R = 1 / (a/b^2 + a/c^2); side on (middle
// axes): R = 1 / (b/a^2 + b/c^2).
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoidModels, pulloff_dmt_jkr)
{
    if (!have_style()) GTEST_SKIP();
    const double E = 1.0e5, nu = 0.3, gamma = 2.0, speed = 0.01, dt = 0.0005;
    const double a = 1.0, b = 0.6, c = 0.4;
    struct Case {
        const char *quat;
        double half, R;
    };
    const Case cases[] = {{"0 0 1 0", a, 1.0 / (a / (b * b) + a / (c * c))},
                          {"0 0 1 90", b, 1.0 / (b / (a * a) + b / (c * c))}};
    for (const char *normal : {"dmt", "jkr"}) {
        for (const Case &cs : cases) {
            const double overlap = 0.002;
            const int nsteps     = 1200;
            LAMMPS *lmp          = make_lammps();
            run(lmp,
                {"units lj",
                 "atom_style ellipsoid superellipsoid",
                 "atom_modify map array",
                 "comm_modify vel yes",
                 "boundary f f f",
                 "region box block -5 5 -3 3 -3 3",
                 "create_box 1 box",
                 "create_atoms 1 single 0.0 0.0 0.0 units box",
                 fmt::format("create_atoms 1 single {} 0.0 0.0 units box", 2 * cs.half - overlap),
                 "set group all mass 1.0",
                 "set group all shape 2.0 1.2 0.8",
                 "set group all block 2.0 2.0",
                 std::string("set group all quat ") + cs.quat,
                 "velocity all set 0 0 0",
                 "group two id 2",
                 "pair_style granular/superellipsoid",
                 fmt::format("pair_coeff * * {} {} 0.0 {} {} tangential linear_nohistory 0.0 0.0",
                             normal, E, nu, gamma),
                 fmt::format("timestep {}", dt),
                 fmt::format("fix 1 two move linear {} 0.0 0.0 units box", speed),
                 "variable fx equal fx[1]",
                 "fix fx all vector 1 v_fx",
                 fmt::format("run {} post no", nsteps)});
            auto *fix      = lmp->modify->get_fix_by_id("fx");
            double largest = 0.0;
            int last       = -1;
            for (int k = 0; k <= nsteps; k++) {
                const double f = fix->compute_vector(k); // on atom 1: > 0 pulls it towards 2
                largest        = std::max(largest, f);
                if (f != 0.0) last = k;
            }
            destroy(lmp);
            const double expected = (normal[0] == 'd' ? 4.0 : 3.0) * M_PI * gamma * cs.R;
            const double gap      = speed * dt * last - overlap;
            if (verbose)
                std::cout << normal << " " << cs.quat << ": R " << cs.R << " largest tensile force "
                          << largest << " (analytic " << expected << "), last contact at gap "
                          << gap << "\n";
            EXPECT_NEAR(largest, expected, 1.0e-3 * expected) << normal << " " << cs.quat;
            ASSERT_LT(last, nsteps);
            if (normal[0] == 'd') {
                EXPECT_LE(gap, 0.0); // dmt: no force beyond contact
            } else {
                const double estar = E / (2.0 * (1.0 - nu * nu));
                const double dpull =
                    1.2277228507842888 * cbrt(cs.R * gamma * gamma / (estar * estar));
                EXPECT_GT(gap, dpull - 2.0 * speed * dt) << cs.quat;
                EXPECT_LE(gap, dpull) << cs.quat;
            }
        }
    }
}

// --------------------------------------------------------------------------
// heat: two ellipsoids (tip on, overlap delta = 0.01, at rest, no integrator) at different
// temperatures; fix heat/flow with a constant cp: with conductance k_c (radius model: 2 k a,
// area model: h pi a^2, a = sqrt(R delta), R the curvature radius of the tip contact) the
// difference dT obeys d(dT)/dt = -lambda dT, lambda = k_c (1 / (cp m_1) + 1 / (cp m_2)):
// forward Euler steps of fix heat/flow give dT_n = dT_0 (1 - lambda dt)^n, close to the
// exponential exp(-lambda t); the heat content m_1 T_1 + m_2 T_2 is conserved
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoidModels, heat_conduction_rate)
{
    if (!have_style()) GTEST_SKIP();
    const double delta = 0.01, cp = 2.0, m1 = 1.0, m2 = 3.0, dt = 0.001;
    const double R = 1.0 / (1.0 / 0.36 + 1.0 / 0.16), contact = sqrt(R * delta);
    const int nsteps = 2000;
    for (const char *heat : {"radius 5.0", "area 200.0"}) {
        const double coeff = atof(heat + (heat[0] == 'r' ? 7 : 5));
        const double kc = heat[0] == 'r' ? 2.0 * coeff * contact : coeff * M_PI * contact * contact;
        LAMMPS *lmp     = make_lammps();
        run(lmp, {"units lj",
                  "atom_style ellipsoid superellipsoid",
                  "atom_modify map array",
                  "comm_modify vel yes",
                  "boundary f f f",
                  "region box block -5 5 -3 3 -3 3",
                  "create_box 1 box",
                  "fix temp all property/atom temperature heatflow",
                  "create_atoms 1 single 0.0 0.0 0.0 units box",
                  fmt::format("create_atoms 1 single {} 0.0 0.0 units box", 2.0 - delta),
                  fmt::format("set atom 1 mass {}", m1),
                  fmt::format("set atom 2 mass {}", m2),
                  "set group all shape 2.0 1.2 0.8",
                  "set group all block 2.0 2.0",
                  "set atom 1 temperature 400.0",
                  "set atom 2 temperature 300.0",
                  "pair_style granular/superellipsoid",
                  std::string("pair_coeff * * hertz/material 1.0e5 0.0 0.3 tangential mindlin "
                              "NULL 0.0 0.5 heat ") +
                      heat,
                  fmt::format("timestep {}", dt),
                  fmt::format("fix heat all heat/flow constant {}", cp),
                  fmt::format("run {} post no", nsteps)});
        const double *T = lmp->atom->temperature;
        const double T1 = T[lmp->atom->map(1)], T2 = T[lmp->atom->map(2)];
        const double lambda = kc * (1.0 / (cp * m1) + 1.0 / (cp * m2));
        const double euler  = 100.0 * pow(1.0 - lambda * dt, nsteps);
        const double expo   = 100.0 * exp(-lambda * dt * nsteps);
        if (verbose)
            std::cout << "heat " << heat << ": conductance " << kc << " rate " << lambda
                      << ", T1 - T2 = " << T1 - T2 << " (Euler " << euler << ", exponential "
                      << expo << ")\n";
        ASSERT_LT(T1 - T2, 90.0); // it changed noticeably ...
        ASSERT_GT(T1 - T2, 10.0); // ... but did not equilibrate yet
        EXPECT_NEAR(T1 - T2, euler, 1e-10 * euler) << heat;
        EXPECT_NEAR(T1 - T2, expo, 2.0e-3 * expo) << heat;
        EXPECT_NEAR(m1 * T1 + m2 * T2, m1 * 400.0 + m2 * 300.0, 1e-9);
        destroy(lmp);
    }
}

// --------------------------------------------------------------------------
// mixing: the i-j pair of types whose models differ needs its own pair_coeff (LAMMPS'
// rule, with its error naming both types and their models); with the same models it is
// mixed: hertz/material with the effective modulus of the two materials E* = 1 / ((1 -
// nu_1^2) / E_1 + (1 - nu_2^2) / E_2) (stiffness 4/3 E*), geometric means of the others,
// which "hertz 4/3 E*" with the means reproduces
// --------------------------------------------------------------------------

std::vector<std::string> two_types(const std::string &c1, const std::string &c2)
{
    return {"units lj",
            "atom_style ellipsoid superellipsoid",
            "atom_modify map array",
            "comm_modify vel yes",
            "boundary f f f",
            "region box block -5 5 -5 5 -5 5",
            "create_box 2 box",
            "create_atoms 1 single 0.0 0.0 0.0 units box",
            "create_atoms 2 single 1.0 0.35 0.2 units box",
            "set group all mass 1.0",
            "set type 1 shape 1.6 1.0 0.8",
            "set type 2 shape 1.2 1.2 0.9",
            "set type 1 block 3.0 2.5",
            "set type 2 block 2.0 4.0",
            "set atom 1 quat 1 1 0 40",
            "set atom 2 quat 0 1 1 -25",
            "velocity all set 0 0 0",
            "set atom 1 vx 0.3 vy 0.1",
            "set atom 1 angmom 0.1 0.0 -0.2",
            "set atom 2 angmom 0.0 0.2 0.1",
            "pair_style granular/superellipsoid",
            "pair_coeff 1 1 " + c1,
            "pair_coeff 2 2 " + c2,
            "timestep 0.0001",
            "fix 1 all nve/asphere"};
}

TEST(PairGranSuperellipsoidModels, mixing_rules_and_errors)
{
    if (!have_style()) GTEST_SKIP();
    const double E1 = 1.0e5, nu1 = 0.3, E2 = 4.0e4, nu2 = 0.2;
    const std::string rest1 = "tangential mindlin 2000.0 1.0 0.4 rolling sds 500.0 5.0 0.2 "
                              "twisting sds 100.0 2.0 0.1";
    const std::string rest2 = "tangential mindlin 800.0 0.5 0.2 rolling sds 300.0 2.0 0.1 "
                              "twisting sds 50.0 1.0 0.3";
    const std::string c1    = fmt::format("hertz/material {} 20.0 {} {}", E1, nu1, rest1);
    const std::string c2    = fmt::format("hertz/material {} 10.0 {} {}", E2, nu2, rest2);
    const double estar      = 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);
    auto g                  = [](double x, double y) {
        return sqrt(x * y);
    };
    const std::string c12 = fmt::format(
        "hertz {:.17g} {:.17g} tangential mindlin {:.17g} {:.17g} {:.17g} rolling sds {:.17g} "
        "{:.17g} {:.17g} twisting sds {:.17g} {:.17g} {:.17g}",
        4.0 / 3.0 * estar, g(20.0, 10.0), g(2000.0, 800.0), g(1.0, 0.5), g(0.4, 0.2),
        g(500.0, 300.0), g(5.0, 2.0), g(0.2, 0.1), g(100.0, 50.0), g(2.0, 1.0), g(0.1, 0.3));
    LAMMPS *mixed = make_lammps();
    LAMMPS *given = make_lammps();
    run(mixed, two_types(c1, c2));
    run(given, two_types(c1, c2));
    run(given, {"pair_coeff 1 2 " + c12});
    double fscale = 0.0, df = 0.0, dt = 0.0;
    for (int chunk = 0; chunk < 4; chunk++) {
        run(mixed, {chunk ? "run 100 post no" : "run 0 post no"});
        run(given, {chunk ? "run 100 post no" : "run 0 post no"});
        for (int i = 0; i < 2; i++)
            for (int k = 0; k < 3; k++) {
                fscale = std::max(fscale, std::fabs(mixed->atom->f[i][k]));
                df     = std::max(df, std::fabs(mixed->atom->f[i][k] - given->atom->f[i][k]));
                dt = std::max(dt, std::fabs(mixed->atom->torque[i][k] - given->atom->torque[i][k]));
            }
    }
    if (verbose)
        std::cout << "mixed vs given: |f| " << fscale << " df " << df << " dt " << dt << "\n";
    ASSERT_GT(fscale, 1.0);
    EXPECT_LT(df, 1e-10 * fscale);
    EXPECT_LT(dt, 1e-10 * fscale);
    destroy(mixed);
    destroy(given);

    // different model forms: an error at the run, naming both
    struct Bad {
        std::string c2, what;
    };
    const Bad bad[] = {
        {fmt::format("hertz 5.0e4 10.0 {}", rest2), "hertz/material.*vs.*hertz"},
        {"hertz/material 4.0e4 10.0 0.2 tangential mindlin 800.0 0.5 0.2 rolling sds 300.0 2.0 "
         "0.1 twisting marshall",
         "sds.*vs.*marshall"},
        {"hertz/material 4.0e4 10.0 0.2 tangential mindlin 800.0 0.5 0.2",
         "mindlin sds sds vs hertz/material viscoelastic mindlin\\)"},
        {fmt::format("hertz/material 4.0e4 10.0 0.2 {} damping tsuji", rest2),
         "viscoelastic.*vs.*tsuji"}};
    for (const auto &b : bad) {
        LAMMPS *lmp = make_lammps();
        if (b.c2.find("tsuji") != std::string::npos) {
            // tsuji reads the damping coefficient as the restitution
            run(lmp, two_types(c1, "hertz/material 4.0e4 0.5 0.2 " + rest2 + " damping tsuji"));
        } else {
            run(lmp, two_types(c1, b.c2));
        }
        EXPECT_THAT(
            [&]() {
                run(lmp, {"run 0 post no"});
            },
            ::testing::ThrowsMessage<std::exception>(::testing::ContainsRegex(
                "types 1 and 2 use different model forms \\(.*" + b.what + ".*set pair_coeff 1 2")))
            << b.c2;
        destroy(lmp);
    }
}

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
