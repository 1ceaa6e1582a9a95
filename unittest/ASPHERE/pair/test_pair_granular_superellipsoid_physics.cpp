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

// pair_style granular/superellipsoid in LAMMPS runs: the sphere limit against
// pair_style granular, newton on/off, conservation laws, analytic collisions,
// sliding friction, virial, single(), restart.

#include "atom.h"
#include "comm.h"
#include "compute.h"
#include "domain.h"
#include "fix_neigh_history.h"
#include "force.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "neigh_list.h"
#include "neighbor.h"
#include "pair.h"
#include "update.h"
#include "variable.h"

#include "testing/core.h"
#include "dense_packing.h"
#include "../lammps_session.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <mpi.h>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

bool verbose = false;

using LAMMPS_NS::tagint;

namespace {

using namespace LammpsSession;

// --------------------------------------------------------------------------
// sphere limit: a = b = c, n1 = n2 = 2 against pair_style granular
// --------------------------------------------------------------------------

// a jostled simple cubic packing of 64 monodisperse spheres of diameter 1 at spacing 0.94:
// every particle overlaps its 6 neighbours by about 0.06, velocities random, no spin
std::vector<std::string> packing(bool ellipsoid, const std::string &pair_style,
                                 const std::string &pair_coeff, bool poly = false)
{
    std::vector<std::string> c = {
        "units lj",
        ellipsoid ? "atom_style ellipsoid superellipsoid" : "atom_style sphere",
        "atom_modify map array",
        "comm_modify vel yes",
        "newton on",
        "lattice sc 1.0",
        "region box block 0 4 0 4 0 4",
        "create_box 1 box",
        "create_atoms 1 box",
        "change_box all x scale 0.94 y scale 0.94 z scale 0.94 remap",
        "displace_atoms all random 0.03 0.03 0.03 8123 units box",
    };
    // ellipsoids: the mass first, so that set shape computes the inertia from it
    if (ellipsoid) c.emplace_back("set group all mass 1.0");
    if (poly) {
        // 0.9 and 1.1 diameters alternating by ID
        c.emplace_back("variable d atom 1.0+0.1*(2*(id%2)-1)");
        c.emplace_back(ellipsoid ? "set group all shape v_d v_d v_d"
                                 : "set group all diameter v_d");
    } else {
        c.emplace_back(ellipsoid ? "set group all shape 1.0 1.0 1.0"
                                 : "set group all diameter 1.0");
    }
    if (ellipsoid) c.emplace_back("set group all block 2.0 2.0");
    if (!ellipsoid) c.emplace_back("set group all mass 1.0");
    c.emplace_back("velocity all create 1.0 4928459 loop geom");
    c.emplace_back("pair_style " + pair_style);
    c.emplace_back("pair_coeff * * " + pair_coeff);
    c.emplace_back("timestep 0.0005");
    c.emplace_back("neighbor 0.3 bin");
    // translation only: particles never spin, so both styles see the same kinematics
    c.emplace_back("fix 1 all nve");
    return c;
}

struct SphereCase {
    const char *name;
    const char *coeff;    // our pair_coeff (the same text for pair granular ...)
    const char *settings; // our pair_style keywords
    bool poly;            // polydisperse (only the geometric formulation matches then)
    const char *granular_coeff = nullptr; // ... unless given here
};

void PrintTo(const SphereCase &c, std::ostream *os)
{
    *os << c.name;
}

class SphereLimit : public ::testing::TestWithParam<SphereCase> {};

TEST_P(SphereLimit, forces_torques_trajectory)
{
    if (!have_styles(true)) GTEST_SKIP();
    const SphereCase &p = GetParam();

    LAMMPS *sph = make_lammps();
    LAMMPS *ell = make_lammps();
    run(sph, packing(false, "granular", p.granular_coeff ? p.granular_coeff : p.coeff, p.poly));
    run(ell, packing(true, std::string("granular/superellipsoid ") + p.settings, p.coeff, p.poly));

    run(sph, {"run 0 post no"});
    run(ell, {"run 0 post no"});
    const double fscale = max_abs(gather(sph, "f"));
    const double tscale = max_abs(gather(sph, "torque"));
    ASSERT_GT(fscale, 1.0);
    ASSERT_GT(tscale, 1.0e-3);
    const double df0 = max_diff(gather(sph, "f"), gather(ell, "f"));
    const double dt0 = max_diff(gather(sph, "torque"), gather(ell, "torque"));
    EXPECT_LT(df0, 1.0e-10 * fscale);
    EXPECT_LT(dt0, 1.0e-10 * tscale);

    // 200 steps with tangential history building up: still the same trajectory
    run(sph, {"run 200 post no"});
    run(ell, {"run 200 post no"});
    const double df = max_diff(gather(sph, "f"), gather(ell, "f"));
    const double dx = max_diff(gather(sph, "x"), gather(ell, "x"));
    const double dv = max_diff(gather(sph, "v"), gather(ell, "v"));
    EXPECT_LT(df, 1.0e-9 * fscale);
    EXPECT_LT(max_diff(gather(sph, "torque"), gather(ell, "torque")), 1.0e-9 * tscale);
    EXPECT_LT(dx, 1.0e-11);
    EXPECT_LT(dv, 1.0e-9);
    if (verbose)
        std::cout << p.name << ": |f| " << fscale << " |t| " << tscale << "; run 0: df/|f| "
                  << df0 / fscale << " dt/|t| " << dt0 / tscale << "; 200 steps: df/|f| "
                  << df / fscale << " dx " << dx << " dv " << dv << "\n";
    destroy(sph);
    destroy(ell);
}

INSTANTIATE_TEST_SUITE_P(
    PairGranSuperellipsoid, SphereLimit,
    ::testing::Values(
        SphereCase{
            "hooke_mass_velocity",
            "hooke 2000.0 20.0 tangential linear_history 800.0 0.5 0.4 damping mass_velocity", "",
            false},
        SphereCase{"hooke_viscoelastic",
                   "hooke 2000.0 20.0 tangential linear_history 800.0 0.5 0.4 damping viscoelastic",
                   "no_bounding_box", false},
        SphereCase{
            "hertz_viscoelastic_limit",
            "hertz 20000.0 50.0 tangential linear_history 8000.0 1.0 0.3 damping viscoelastic "
            "limit_damping",
            "", false},
        SphereCase{
            "hertz_mass_velocity_gaussian",
            "hertz 20000.0 20.0 tangential linear_history 8000.0 1.0 0.3 damping mass_velocity",
            "curvature_gaussian", false},
        SphereCase{"hertz_geometric_polydisperse",
                   "hertz 20000.0 50.0 tangential linear_history 8000.0 1.0 0.3", "geometric",
                   true},
        // pair granular's linear_history_classic does not scale kt by the contact radius
        // for hertz (our kernel does, as pair gran/hertz/history): compare with hooke
        SphereCase{"hooke_classic",
                   "hooke 2000.0 20.0 tangential classic 800.0 0.5 0.4 damping mass_velocity", "",
                   false,
                   "hooke 2000.0 20.0 tangential linear_history_classic 800.0 0.5 0.4 damping "
                   "mass_velocity"},
        // every other model of pair granular (issue 16), each with the same text for both
        // styles; "classic" with hertz is pair granular's mindlin_classic (kt a)
        SphereCase{"hertz_classic_alias", "hertz 20000.0 50.0 tangential classic 8000.0 1.0 0.3",
                   "", false, "hertz 20000.0 50.0 tangential mindlin_classic 8000.0 1.0 0.3"},
        SphereCase{"hertz_linear_history_classic",
                   "hertz 20000.0 50.0 tangential linear_history_classic 8000.0 1.0 0.3", "",
                   false},
        SphereCase{"hooke_velocity_linear_nohistory",
                   "hooke 2000.0 10.0 tangential linear_nohistory 0.5 0.4 damping velocity", "",
                   false},
        SphereCase{"hertz_material_mindlin_null",
                   "hertz/material 1.0e5 20.0 0.3 tangential mindlin NULL 1.0 0.4", "", false},
        SphereCase{"hertz_material_mindlin_rescale_null",
                   "hertz/material 1.0e5 20.0 0.25 tangential mindlin_rescale NULL 0.5 0.3", "",
                   false},
        SphereCase{"hertz_mindlin_force",
                   "hertz 20000.0 50.0 tangential mindlin/force 8000.0 1.0 0.3", "", false},
        SphereCase{"hertz_material_mindlin_rescale_force",
                   "hertz/material 1.0e5 20.0 0.3 tangential mindlin_rescale/force NULL 1.0 "
                   "0.3",
                   "", false},
        SphereCase{"hertz_mindlin_polydisperse",
                   "hertz 20000.0 50.0 tangential mindlin 8000.0 1.0 0.3", "geometric", true},
        SphereCase{"dmt_mindlin", "dmt 1.0e5 20.0 0.3 2.0 tangential mindlin NULL 1.0 0.4", "",
                   false},
        SphereCase{"jkr_mindlin_rescale",
                   "jkr 1.0e5 20.0 0.3 2.0 tangential mindlin_rescale NULL 1.0 0.4", "", false},
        SphereCase{"jkr_linear_nohistory",
                   "jkr 1.0e5 20.0 0.3 2.0 tangential linear_nohistory 1.0 0.4", "", false},
        SphereCase{"hertz_tsuji",
                   "hertz 20000.0 0.5 tangential linear_history 8000.0 1.0 0.3 damping tsuji", "",
                   false},
        SphereCase{"hooke_coeff_restitution",
                   "hooke 2000.0 0.5 tangential linear_history 800.0 0.5 0.4 damping "
                   "coeff_restitution",
                   "", false},
        SphereCase{"hertz_material_coeff_restitution",
                   "hertz/material 1.0e5 0.6 0.3 tangential mindlin NULL 1.0 0.4 damping "
                   "coeff_restitution",
                   "", false},
        // without spin the rolling and twisting models act on no relative rotation: they
        // must not change anything (with spin: SphereLimitSpin, sphere_limit_twisting_marshall)
        SphereCase{"hertz_material_rolling_twisting",
                   "hertz/material 1.0e5 20.0 0.3 tangential mindlin NULL 1.0 0.4 rolling sds "
                   "500.0 5.0 0.2 twisting marshall",
                   "", false},
        SphereCase{"hooke_rolling_twisting_sds",
                   "hooke 2000.0 20.0 tangential linear_history 800.0 0.5 0.4 rolling sds 500.0 "
                   "5.0 0.2 twisting sds 100.0 2.0 0.1 damping mass_velocity",
                   "", false}),
    [](const ::testing::TestParamInfo<SphereCase> &info) {
        return std::string(info.param.name);
    });

// with spin the two styles differ only in the lever arm of the sliding velocity:
// pair granular uses the radius r, we use the branch vector |X0 - X_i| = r - delta/2.
// Two equal spheres in contact: scaling the spin given to pair granular by (r - delta/2)/r
// must reproduce our forces and torques exactly, and not scaling must not.
TEST(PairGranSuperellipsoid, sphere_limit_spin_lever_arm)
{
    if (!have_styles(true)) GTEST_SKIP();
    const double r = 0.5, dist = 0.93, delta = 2 * r - dist;
    const double lever = (r - 0.5 * delta) / r;
    const std::string coeff =
        "hooke 2000.0 20.0 tangential linear_history 800.0 0.5 0.4 damping mass_velocity";

    auto setup = [&](LAMMPS *lmp, bool ellipsoid, double scale) {
        run(lmp,
            {"units lj", ellipsoid ? "atom_style ellipsoid superellipsoid" : "atom_style sphere",
             "atom_modify map array", "comm_modify vel yes", "region box block -3 3 -3 3 -3 3",
             "create_box 1 box", "create_atoms 1 single 0.0 0.0 0.0 units box",
             fmt::format("create_atoms 1 single {} 0.1 -0.05 units box", 0.0),
             ellipsoid ? "set group all shape 1.0 1.0 1.0" : "set group all diameter 1.0",
             "set group all mass 1.0"});
        // second atom along a slanted line at centre distance dist
        auto *x             = lmp->atom->x;
        const double dir[3] = {0.8, 0.36, -0.48};
        for (int k = 0; k < 3; k++)
            x[1][k] = dist * dir[k];
        if (ellipsoid) run(lmp, {"set group all block 2.0 2.0"});
        run(lmp, {"velocity all set 0.0 0.0 0.0", "set atom 1 vx 0.1 vy -0.2 vz 0.05",
                  "pair_style " + std::string(ellipsoid ? "granular/superellipsoid" : "granular"),
                  "pair_coeff * * " + coeff});
        // omega_1 = (1, -2, 0.5), omega_2 = (-0.5, 0.3, 2); for ellipsoids via L = I w
        const double w[2][3] = {{1.0, -2.0, 0.5}, {-0.5, 0.3, 2.0}};
        const double inertia = 0.4 * 1.0 * r * r;
        for (int i = 0; i < 2; i++)
            for (int k = 0; k < 3; k++) {
                if (ellipsoid)
                    lmp->atom->angmom[i][k] = inertia * w[i][k];
                else
                    lmp->atom->omega[i][k] = scale * w[i][k];
            }
        run(lmp, {"run 0 post no"});
    };

    LAMMPS *ell    = make_lammps();
    LAMMPS *scaled = make_lammps();
    LAMMPS *plain  = make_lammps();
    setup(ell, true, 1.0);
    setup(scaled, false, lever);
    setup(plain, false, 1.0);

    const double fscale = max_abs(gather(ell, "f"));
    const double tscale = max_abs(gather(ell, "torque"));
    EXPECT_LT(max_diff(gather(ell, "f"), gather(scaled, "f")), 1.0e-12 * fscale);
    EXPECT_LT(max_diff(gather(ell, "torque"), gather(scaled, "torque")), 1.0e-12 * tscale);
    EXPECT_GT(max_diff(gather(ell, "torque"), gather(plain, "torque")), 1.0e-4 * tscale);
    destroy(ell);
    destroy(scaled);
    destroy(plain);
}

// the packing of SphereLimit with spin: both styles get the same angular velocities
// (omega for pair granular, angmom = I omega with I = 0.4 m r^2 for ours) and integrate the
// rotation (fix nve/sphere, nve/asphere). Without sliding friction the two styles differ in
// nothing (the lever arm of the sliding velocity is the only difference, see
// sphere_limit_spin_lever_arm): rolling and twisting act on omega_i - omega_j and the
// rolling radius Reff, which for two spheres is the curvature radius r_i r_j / (r_i + r_j)
struct SpinCase {
    const char *name;
    const char *coeff;
    const char *granular_coeff = nullptr; // for pair granular, if not the same text
};

void PrintTo(const SpinCase &c, std::ostream *os)
{
    *os << c.name;
}

class SphereLimitSpin : public ::testing::TestWithParam<SpinCase> {};

// The neighbor lists are built once (a skin of 1.0, displacements stay below 0.2): when a
// rebuild puts a pair in the other order, pair granular's fix neigh/history hands the new
// order the negated history (PairGranular::transfer_history()), right for the tangential
// displacement, which changes sign with the order, but not for the rolling and twisting
// histories, which do not (vrl = Reff (omega_i - omega_j) x n and (omega_i - omega_j) . n
// keep their sign). Ours are kept in the order of the atom IDs, whatever the lists do
// (rolling_twisting_history_survives_rebuilds).
std::vector<std::string> spinning_packing(bool ellipsoid, const std::string &pair_style,
                                          const std::string &coeff)
{
    std::vector<std::string> c = packing(ellipsoid, pair_style, coeff);
    c.back()                   = ellipsoid ? "fix 1 all nve/asphere" : "fix 1 all nve/sphere";
    for (auto &line : c)
        if (line == "neighbor 0.3 bin") line = "neighbor 1.0 bin";
    c.emplace_back("neigh_modify every 1000 delay 1000 check no");
    return c;
}

// omega of atom ID t: a few rad/time in varied directions
Vec spin_of(tagint t)
{
    return {3.0 * sin(1.3 * t), 2.5 * cos(0.7 * t + 0.4), 2.0 * sin(2.1 * t + 1.0)};
}

void set_spins(LAMMPS *lmp, bool ellipsoid)
{
    auto *atom = lmp->atom;
    for (int i = 0; i < atom->nlocal; i++) {
        const Vec w          = spin_of(atom->tag[i]);
        const double r       = atom->radius[i];
        const double inertia = 0.4 * atom->rmass[i] * r * r;
        for (int k = 0; k < 3; k++) {
            if (ellipsoid)
                atom->angmom[i][k] = inertia * w[k];
            else
                atom->omega[i][k] = w[k];
        }
    }
}

// omega of our particles from angmom (spheres: omega = L / (0.4 m r^2))
PerAtom omega_of(LAMMPS *lmp, bool ellipsoid)
{
    if (!ellipsoid) return gather(lmp, "omega");
    PerAtom out = gather(lmp, "angmom");
    auto *atom  = lmp->atom;
    for (int i = 0; i < atom->nlocal; i++) {
        const double inertia = 0.4 * atom->rmass[i] * atom->radius[i] * atom->radius[i];
        for (auto &c : out[atom->tag[i]])
            c /= inertia;
    }
    return out;
}

TEST_P(SphereLimitSpin, rolling_twisting_forces_torques_trajectory)
{
    if (!have_styles(true)) GTEST_SKIP();
    const SpinCase &p = GetParam();
    LAMMPS *sph       = make_lammps();
    LAMMPS *ell       = make_lammps();
    run(sph, spinning_packing(false, "granular", p.granular_coeff ? p.granular_coeff : p.coeff));
    run(ell, spinning_packing(true, "granular/superellipsoid", p.coeff));
    set_spins(sph, false);
    set_spins(ell, true);

    run(sph, {"run 0 post no"});
    run(ell, {"run 0 post no"});
    const double fscale = max_abs(gather(sph, "f"));
    const double tscale = max_abs(gather(sph, "torque"));
    ASSERT_GT(fscale, 1.0);
    ASSERT_GT(tscale, 1.0); // rolling and twisting torques, with no sliding friction
    const double df0 = max_diff(gather(sph, "f"), gather(ell, "f"));
    const double dt0 = max_diff(gather(sph, "torque"), gather(ell, "torque"));
    EXPECT_LT(df0, 1.0e-12 * fscale);
    EXPECT_LT(dt0, 1.0e-12 * tscale);

    // 200 steps: rolling springs and twist accumulate, some reach their Coulomb limits
    run(sph, {"run 200 post no"});
    run(ell, {"run 200 post no"});
    const double dt = max_diff(gather(sph, "torque"), gather(ell, "torque"));
    const double dx = max_diff(gather(sph, "x"), gather(ell, "x"));
    const double dv = max_diff(gather(sph, "v"), gather(ell, "v"));
    const double dw = max_diff(omega_of(sph, false), omega_of(ell, true));
    EXPECT_LT(max_diff(gather(sph, "f"), gather(ell, "f")), 1.0e-9 * fscale);
    EXPECT_LT(dt, 1.0e-9 * tscale);
    EXPECT_LT(dx, 1.0e-11);
    EXPECT_LT(dv, 1.0e-9);
    EXPECT_LT(dw, 1.0e-9);
    if (verbose)
        std::cout << p.name << ": |f| " << fscale << " |t| " << tscale << "; run 0: df/|f| "
                  << df0 / fscale << " dt/|t| " << dt0 / tscale << "; 200 steps: dt/|t| "
                  << dt / tscale << " dx " << dx << " dv " << dv << " domega " << dw << "\n";
    destroy(sph);
    destroy(ell);
}

INSTANTIATE_TEST_SUITE_P(
    PairGranSuperellipsoid, SphereLimitSpin,
    ::testing::Values(
        SpinCase{"hooke_rolling_twisting_sds",
                 "hooke 2000.0 20.0 tangential linear_nohistory 0.0 0.0 rolling sds 500.0 5.0 "
                 "0.2 twisting sds 100.0 2.0 0.1 damping mass_velocity"},
        SpinCase{"hertz_material_rolling_sds",
                 "hertz/material 1.0e5 20.0 0.3 tangential linear_history 0.0 0.0 0.0 rolling "
                 "sds 2000.0 10.0 0.3"},
        SpinCase{"hertz_twisting_sds_limit_damping",
                 "hertz 20000.0 50.0 tangential mindlin 0.0 0.0 0.0 twisting sds 300.0 1.0 0.05 "
                 "limit_damping"},
        SpinCase{"jkr_rolling_twisting_sds",
                 "jkr 1.0e5 20.0 0.3 2.0 tangential linear_nohistory 0.0 0.0 rolling sds 1000.0 "
                 "0.0 0.2 twisting sds 200.0 1.0 0.2"}),
    [](const ::testing::TestParamInfo<SpinCase> &info) {
        return std::string(info.param.name);
    });

// our rolling and twisting histories do not depend on the order in which the neighbor lists
// put a pair: rebuilt (and the atoms sorted) every step or never, the same trajectory. (pair
// granular's do, see spinning_packing(): printed with -v)
TEST(PairGranSuperellipsoid, rolling_twisting_history_survives_rebuilds)
{
    if (!have_styles(true)) GTEST_SKIP();
    const std::string coeff = "hertz/material 1.0e5 20.0 0.3 tangential linear_nohistory 0.0 "
                              "0.0 rolling sds 2000.0 10.0 0.3 twisting sds 300.0 1.0 0.1";
    auto trajectory         = [&](bool ellipsoid, bool rebuild) {
        LAMMPS *lmp = make_lammps();
        std::vector<std::string> c =
            spinning_packing(ellipsoid, ellipsoid ? "granular/superellipsoid" : "granular", coeff);
        if (rebuild) {
            c.back() = "neigh_modify every 1 delay 0 check no";
            c.emplace_back("atom_modify sort 1 0.6");
        }
        run(lmp, c);
        set_spins(lmp, ellipsoid);
        run(lmp, {"run 300 post no"});
        std::pair<PerAtom, PerAtom> out = {gather(lmp, "x"), omega_of(lmp, ellipsoid)};
        destroy(lmp);
        return out;
    };
    const auto once = trajectory(true, false), every = trajectory(true, true);
    const double dx = max_diff(once.first, every.first);
    const double dw = max_diff(once.second, every.second);
    if (verbose) {
        const auto g_once = trajectory(false, false), g_every = trajectory(false, true);
        std::cout << "lists rebuilt every step or never: ours dx " << dx << " domega " << dw
                  << "; pair granular dx " << max_diff(g_once.first, g_every.first) << " domega "
                  << max_diff(g_once.second, g_every.second) << "\n";
    }
    EXPECT_LT(dx, 1.0e-12);
    EXPECT_LT(dw, 1.0e-10);
}

// twisting marshall takes its stiffness, damping and friction from the tangential model, so
// it is only tested with sliding friction on: two spheres spinning about their line of
// centres (omega parallel to n: no sliding velocity from the spin in either style), pressed
// together, in both the elastic and the sliding regime of the twist
TEST(PairGranSuperellipsoid, sphere_limit_twisting_marshall)
{
    if (!have_styles(true)) GTEST_SKIP();
    for (const char *coeff :
         {"hertz/material 1.0e5 20.0 0.3 tangential mindlin NULL 1.0 0.4 twisting marshall",
          "hooke 2000.0 20.0 tangential linear_history 800.0 0.5 0.4 twisting marshall damping "
          "mass_velocity",
          "dmt 1.0e5 20.0 0.3 2.0 tangential mindlin_rescale 8000.0 1.0 0.3 twisting marshall"}) {
        auto setup = [&](LAMMPS *lmp, bool ellipsoid) {
            run(lmp,
                {"units lj",
                 ellipsoid ? "atom_style ellipsoid superellipsoid" : "atom_style sphere",
                 "atom_modify map array", "comm_modify vel yes", "region box block -3 3 -3 3 -3 3",
                 "create_box 1 box", "create_atoms 1 single -0.49 0.0 0.0 units box",
                 "create_atoms 1 single 0.49 0.0 0.0 units box", "set group all mass 20.0",
                 ellipsoid ? "set group all shape 1.0 1.0 1.0" : "set group all diameter 1.0",
                 ellipsoid ? "set group all block 2.0 2.0" : "set group all mass 20.0",
                 "velocity all set 0.0 0.0 0.0", "set atom 1 vx 0.2", "set atom 2 vx -0.1",
                 "pair_style " + std::string(ellipsoid ? "granular/superellipsoid" : "granular"),
                 std::string("pair_coeff * * ") + coeff, "timestep 0.0005",
                 ellipsoid ? "fix 1 all nve/asphere" : "fix 1 all nve/sphere"});
            const double w[2] = {4.0, -1.5}, inertia = 0.4 * 20.0 * 0.25;
            for (int i = 0; i < 2; i++) {
                const int k = lmp->atom->map(i + 1);
                if (ellipsoid)
                    lmp->atom->angmom[k][0] = inertia * w[i];
                else
                    lmp->atom->omega[k][0] = w[i];
            }
        };
        LAMMPS *sph = make_lammps();
        LAMMPS *ell = make_lammps();
        setup(sph, false);
        setup(ell, true);
        double tscale = 0.0, worst = 0.0, dw = 0.0;
        for (int chunk = 0; chunk < 6; chunk++) {
            run(sph, {chunk ? "run 50 post no" : "run 0 post no"});
            run(ell, {chunk ? "run 50 post no" : "run 0 post no"});
            tscale = std::max(tscale, max_abs(gather(sph, "torque")));
            worst  = std::max(worst, max_diff(gather(sph, "torque"), gather(ell, "torque")));
            dw     = std::max(dw, max_diff(omega_of(sph, false), omega_of(ell, true)));
        }
        if (verbose)
            std::cout << "marshall '" << coeff << "': |t| " << tscale << " dt/|t| "
                      << worst / tscale << " domega " << dw << "\n";
        ASSERT_GT(tscale, 1.0e-2);
        EXPECT_LT(worst, 1.0e-10 * tscale) << coeff;
        EXPECT_LT(dw, 1.0e-10) << coeff;
        // the twist slowed down the spins
        EXPECT_LT(std::fabs(omega_of(ell, true).at(1)[0]), 3.99) << coeff;
        destroy(sph);
        destroy(ell);
    }
}

// jkr acts beyond contact: two spheres pulled apart at constant speed (fix move) stay in
// contact until the gap reaches the pull-off distance 1.2277 (Reff gamma^2 / E*^2)^(1/3),
// in both styles on the same step, with the same forces on every step
TEST(PairGranSuperellipsoid, sphere_limit_jkr_beyond_contact)
{
    if (!have_styles(true)) GTEST_SKIP();
    const double E = 1.0e5, nu = 0.3, gamma = 2.0, speed = 0.02, dt = 0.0005;
    const int nsteps = 500;
    auto forces      = [&](bool ellipsoid) {
        LAMMPS *lmp = make_lammps();
        run(lmp, {"units lj",
                  ellipsoid ? "atom_style ellipsoid superellipsoid" : "atom_style sphere",
                  "atom_modify map array",
                  "comm_modify vel yes",
                  "region box block -3 3 -3 3 -3 3",
                  "create_box 1 box",
                  "create_atoms 1 single 0.0 0.0 0.0 units box",
                  "create_atoms 1 single 0.997 0.001 -0.002 units box",
                  ellipsoid ? "set group all shape 1.0 1.0 1.0" : "set group all diameter 1.0",
                  ellipsoid ? "set group all block 2.0 2.0" : "set group all mass 1.0",
                  "set group all mass 1.0",
                  "velocity all set 0.0 0.0 0.0",
                  "group two id 2",
                  "pair_style " + std::string(ellipsoid ? "granular/superellipsoid" : "granular"),
                  fmt::format("pair_coeff * * jkr {} 20.0 {} {} tangential linear_nohistory 1.0 "
                                        "0.4",
                                   E, nu, gamma),
                  fmt::format("timestep {}", dt),
                  fmt::format("fix 1 two move linear {} 0.0 0.0 units box", speed),
                  "variable fx equal fx[1]",
                  "fix fx all vector 1 v_fx",
                  "run 0 post no",
                  fmt::format("run {} post no", nsteps)});
        std::vector<double> f;
        auto *fix = lmp->modify->get_fix_by_id("fx");
        for (int k = 0; k <= nsteps; k++)
            f.push_back(fix->compute_vector(k));
        destroy(lmp);
        return f;
    };
    const std::vector<double> sph = forces(false), ell = forces(true);
    double fscale = 0.0, worst = 0.0;
    int last_sph = -1, last_ell = -1;
    for (int k = 0; k <= nsteps; k++) {
        fscale = std::max(fscale, std::fabs(sph[k]));
        worst  = std::max(worst, std::fabs(sph[k] - ell[k]));
        if (sph[k] != 0.0) last_sph = k;
        if (ell[k] != 0.0) last_ell = k;
    }
    // the gap at the last step in contact (fix vector: element k at step k): beyond contact,
    // within the pull-off distance, and the step after it beyond that
    const double estar   = E / (2.0 * (1.0 - nu * nu));
    const double pulloff = 1.2277228507842888 * cbrt(0.25 * gamma * gamma / (estar * estar));
    const double r0      = sqrt(0.997 * 0.997 + 0.001 * 0.001 + 0.002 * 0.002);
    auto gap             = [&](int k) {
        const double x = 0.997 + speed * dt * k;
        return sqrt(x * x + r0 * r0 - 0.997 * 0.997) - 1.0;
    };
    if (verbose)
        std::cout << "jkr beyond contact: |f| " << fscale << " max df " << worst
                  << ", last step in contact " << last_sph << " / " << last_ell << ", gap "
                  << gap(last_sph) << " pull-off distance " << pulloff << "\n";
    EXPECT_LT(worst, 1.0e-10 * fscale);
    EXPECT_EQ(last_sph, last_ell);
    ASSERT_GT(last_sph, 0);
    ASSERT_LT(last_sph, nsteps);
    EXPECT_GT(gap(last_sph), 0.5 * pulloff);
    EXPECT_LT(gap(last_sph), pulloff);
    EXPECT_GT(gap(last_sph + 1), pulloff);
}

// heat conduction: radius (2 k a (T_j - T_i)) and area (h pi a^2 (T_j - T_i)) models, the
// temperatures integrated by fix heat/flow: heat flows and temperatures as pair granular's
TEST(PairGranSuperellipsoid, sphere_limit_heat)
{
    if (!have_styles(true)) GTEST_SKIP();
    for (const char *heat : {"radius 5.0", "area 40.0"}) {
        const std::string coeff =
            std::string("hertz/material 1.0e5 20.0 0.3 tangential mindlin NULL 1.0 0.4 heat ") +
            heat;
        auto setup = [&](LAMMPS *lmp, bool ellipsoid) {
            std::vector<std::string> c =
                packing(ellipsoid, ellipsoid ? "granular/superellipsoid" : "granular", coeff);
            c.insert(c.begin() + 11, "fix temp all property/atom temperature heatflow");
            c.emplace_back("variable t0 atom 1.0+0.5*(id%5)");
            c.emplace_back("set group all temperature v_t0");
            c.emplace_back("fix heat all heat/flow constant 2.0");
            run(lmp, c);
        };
        LAMMPS *sph = make_lammps();
        LAMMPS *ell = make_lammps();
        setup(sph, false);
        setup(ell, true);
        auto scalar = [](LAMMPS *lmp, double *data) {
            PerAtom out;
            for (int i = 0; i < lmp->atom->nlocal; i++)
                out[lmp->atom->tag[i]] = {data[i], 0.0, 0.0};
            return out;
        };
        run(sph, {"run 0 post no"});
        run(ell, {"run 0 post no"});
        const double qscale = max_abs(scalar(sph, sph->atom->heatflow));
        ASSERT_GT(qscale, 0.1);
        const double dq0 =
            max_diff(scalar(sph, sph->atom->heatflow), scalar(ell, ell->atom->heatflow));
        EXPECT_LT(dq0, 1.0e-12 * qscale) << heat;
        run(sph, {"run 200 post no"});
        run(ell, {"run 200 post no"});
        const double dq =
            max_diff(scalar(sph, sph->atom->heatflow), scalar(ell, ell->atom->heatflow));
        const double dT =
            max_diff(scalar(sph, sph->atom->temperature), scalar(ell, ell->atom->temperature));
        const double spread = max_abs(scalar(sph, sph->atom->temperature));
        if (verbose)
            std::cout << "heat " << heat << ": |q| " << qscale << " run 0 dq/|q| " << dq0 / qscale
                      << "; 200 steps dq/|q| " << dq / qscale << " dT " << dT << " (T max "
                      << spread << ")\n";
        EXPECT_LT(dq, 1.0e-9 * qscale) << heat;
        EXPECT_LT(dT, 1.0e-11) << heat;
        destroy(sph);
        destroy(ell);
    }
}

// two types with different coefficients of the same models, the 1-2 pair mixed: pair
// granular's mixing rules (hertz/material: the effective modulus of E1, nu1, E2, nu2 and the
// mindlin NULL stiffness from it; geometric means of the others) in both styles. Translation
// only with sliding friction, then with spin and without it (rolling, twisting)
TEST(PairGranSuperellipsoid, sphere_limit_mixing)
{
    if (!have_styles(true)) GTEST_SKIP();
    struct Case {
        std::string c1, c2;
        bool spin;
    };
    const Case cases[] = {
        {"hertz/material 1.0e5 0.6 0.3 tangential mindlin NULL 1.0 0.4 damping tsuji",
         "hertz/material 4.0e4 0.8 0.2 tangential mindlin NULL 0.5 0.2 damping tsuji", false},
        {"dmt 1.0e5 20.0 0.3 2.0 tangential mindlin_rescale 8000.0 1.0 0.4",
         "dmt 4.0e4 10.0 0.2 1.0 tangential mindlin_rescale 3000.0 0.5 0.2", false},
        {"hertz/material 1.0e5 20.0 0.3 tangential linear_nohistory 0.0 0.0 rolling sds 500.0 "
         "5.0 0.2 twisting sds 100.0 2.0 0.1",
         "hertz/material 4.0e4 10.0 0.2 tangential linear_nohistory 0.0 0.0 rolling sds 300.0 "
         "2.0 0.1 twisting sds 50.0 1.0 0.3",
         true}};
    for (const Case &cs : cases) {
        auto setup = [&](LAMMPS *lmp, bool ellipsoid) {
            const std::string style    = ellipsoid ? "granular/superellipsoid" : "granular";
            std::vector<std::string> c = cs.spin ? spinning_packing(ellipsoid, style, cs.c1)
                                                 : packing(ellipsoid, style, cs.c1);
            // two types, alternating by ID
            for (auto &line : c) {
                if (line == "create_box 1 box") line = "create_box 2 box";
                if (line == "pair_coeff * * " + cs.c1) line = "pair_coeff 1 1 " + cs.c1;
            }
            c.insert(c.end() - 3, "pair_coeff 2 2 " + cs.c2);
            c.insert(c.begin() + 11,
                     {"variable odd atom id%2", "group odd variable odd", "set group odd type 2"});
            run(lmp, c);
            if (cs.spin) set_spins(lmp, ellipsoid);
        };
        LAMMPS *sph = make_lammps();
        LAMMPS *ell = make_lammps();
        setup(sph, false);
        setup(ell, true);
        run(sph, {"run 0 post no"});
        run(ell, {"run 0 post no"});
        const double fscale = max_abs(gather(sph, "f"));
        const double tscale = max_abs(gather(sph, "torque"));
        ASSERT_GT(fscale, 1.0);
        ASSERT_GT(tscale, 1.0e-3);
        const double df0 = max_diff(gather(sph, "f"), gather(ell, "f"));
        const double dt0 = max_diff(gather(sph, "torque"), gather(ell, "torque"));
        EXPECT_LT(df0, 1.0e-10 * fscale) << cs.c1;
        EXPECT_LT(dt0, 1.0e-10 * tscale) << cs.c1;
        run(sph, {"run 200 post no"});
        run(ell, {"run 200 post no"});
        const double dx = max_diff(gather(sph, "x"), gather(ell, "x"));
        const double dv = max_diff(gather(sph, "v"), gather(ell, "v"));
        if (verbose)
            std::cout << "mixing '" << cs.c1 << "': run 0 df/|f| " << df0 / fscale << " dt/|t| "
                      << dt0 / tscale << "; 200 steps dx " << dx << " dv " << dv << "\n";
        EXPECT_LT(dx, 1.0e-11) << cs.c1;
        EXPECT_LT(dv, 1.0e-9) << cs.c1;
        if (cs.spin) EXPECT_LT(max_diff(omega_of(sph, false), omega_of(ell, true)), 1.0e-9);
        destroy(sph);
        destroy(ell);
    }
}

// --------------------------------------------------------------------------
// dense packing of mixed, randomly oriented superellipsoids
// --------------------------------------------------------------------------

std::vector<std::string> dense_superellipsoids(const std::string &newton,
                                               const std::string &settings,
                                               const std::string &coeff1,
                                               const std::string &coeff2 = "")
{
    std::vector<std::string> c = {
        "units lj",
        "atom_style ellipsoid superellipsoid",
        "atom_modify map array",
        "comm_modify vel yes",
        "newton " + newton,
    };
    for (const std::string &line : dense_packing("0 4 0 4 0 3")) c.push_back(line);
    c.push_back("pair_style granular/superellipsoid " + settings);
    if (coeff2.empty()) {
        c.emplace_back("pair_coeff * * " + coeff1);
    } else {
        c.emplace_back("pair_coeff 1 1 " + coeff1);
        c.emplace_back("pair_coeff 2 2 " + coeff2);
    }
    c.emplace_back("timestep 0.0002");
    c.emplace_back("neighbor 0.3 bin");
    c.emplace_back("neigh_modify every 1 delay 0 check yes");
    c.emplace_back("fix 1 all nve/asphere");
    return c;
}

const char *const COEFF_HOOKE =
    "hooke 5000.0 30.0 tangential linear_history 2000.0 0.5 0.5 damping mass_velocity";
const char *const COEFF_HERTZ = "hertz 50000.0 40.0 tangential linear_history 20000.0 1.0 0.4";

// rolling and twisting resistance with mindlin: the 1-2 pair mixed (the same forms)
const char *const COEFF_ROLL1 = "hertz/material 5.0e4 20.0 0.3 tangential mindlin NULL 0.5 0.5 "
                                "rolling sds 2000.0 5.0 0.2 twisting marshall";
const char *const COEFF_ROLL2 = "hertz/material 3.0e4 10.0 0.25 tangential mindlin NULL 0.5 0.3 "
                                "rolling sds 1000.0 2.0 0.1 twisting marshall";

TEST(PairGranSuperellipsoid, newton_on_off)
{
    if (!have_styles()) GTEST_SKIP();
    struct Case {
        const char *settings, *coeff1, *coeff2, *coeff12;
    };
    // the 1-2 pair of hooke and hertz cannot be mixed: set
    const Case cases[] = {{"", COEFF_HOOKE, COEFF_HERTZ, COEFF_HERTZ},
                          {"geometric curvature_gaussian", COEFF_HOOKE, COEFF_HERTZ, COEFF_HERTZ},
                          {"no_bounding_box", COEFF_HOOKE, COEFF_HERTZ, COEFF_HERTZ},
                          {"", COEFF_ROLL1, COEFF_ROLL2, nullptr}};
    for (const Case &c : cases) {
        const std::string what = std::string(c.settings) + " " + c.coeff1;
        LAMMPS *on             = make_lammps();
        LAMMPS *off            = make_lammps();
        run(on, dense_superellipsoids("on", c.settings, c.coeff1, c.coeff2));
        run(off, dense_superellipsoids("off", c.settings, c.coeff1, c.coeff2));
        if (c.coeff12) {
            run(on, {std::string("pair_coeff 1 2 ") + c.coeff12});
            run(off, {std::string("pair_coeff 1 2 ") + c.coeff12});
        }
        run(on, {"run 0 post no"});
        run(off, {"run 0 post no"});
        const double fscale = max_abs(gather(on, "f"));
        const double tscale = max_abs(gather(on, "torque"));
        ASSERT_GT(fscale, 1.0);
        EXPECT_LT(max_diff(gather(on, "f"), gather(off, "f")), 1.0e-12 * fscale) << what;
        EXPECT_LT(max_diff(gather(on, "torque"), gather(off, "torque")), 1.0e-12 * tscale) << what;

        run(on, {"run 500 post no"});
        run(off, {"run 500 post no"});
        const double dx = max_diff(gather(on, "x"), gather(off, "x"));
        const double dv = max_diff(gather(on, "v"), gather(off, "v"));
        const double dl = max_diff(gather(on, "angmom"), gather(off, "angmom"));
        if (verbose)
            std::cout << "newton on/off '" << what << "': dx " << dx << " dv " << dv << " dangmom "
                      << dl << "\n";
        EXPECT_LT(dx, 1.0e-10) << what;
        EXPECT_LT(dv, 1.0e-8) << what;
        EXPECT_LT(dl, 1.0e-8) << what;
        destroy(on);
        destroy(off);
    }
}

// an isolated pair on a collision course: offset, spinning, rotated; masses before shapes
// so that the principal inertia is computed with the final mass
std::vector<std::string> two_bodies(const std::string &shape1, const std::string &shape2,
                                    const std::string &block1, const std::string &block2,
                                    const std::string &quat1, const std::string &quat2,
                                    const std::string &coeff, double dt)
{
    return {"units lj",
            "atom_style ellipsoid superellipsoid",
            "atom_modify map array",
            "comm_modify vel yes",
            "boundary f f f",
            "region box block -6 6 -6 6 -6 6",
            "create_box 2 box",
            "create_atoms 1 single -0.9 0.0 0.0 units box",
            "create_atoms 2 single 0.9 0.35 0.2 units box",
            "set atom 1 mass 1.0",
            "set atom 2 mass 2.5",
            "set atom 1 shape " + shape1,
            "set atom 2 shape " + shape2,
            "set atom 1 block " + block1,
            "set atom 2 block " + block2,
            "set atom 1 quat " + quat1,
            "set atom 2 quat " + quat2,
            "velocity all set 0 0 0",
            "set atom 1 vx 2.0 vy 0.2",
            "set atom 2 vx -1.0 vz -0.3",
            "set atom 1 angmom 0.3 0.0 -0.2",
            "set atom 2 angmom 0.0 0.5 0.0",
            "pair_style granular/superellipsoid",
            "pair_coeff * * " + coeff,
            fmt::format("timestep {}", dt),
            "fix 1 all nve/asphere"};
}

// total force and total torque about the origin vanish for every step (round-off),
// so linear and angular momentum of an isolated system are conserved
TEST(PairGranSuperellipsoid, momentum_conservation)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp, two_bodies("1.6 1.0 0.8", "1.2 1.2 0.9", "3.0 2.5", "2.0 5.0", "1 1 0 40", "0 1 1 -25",
                        COEFF_HERTZ, 0.0001));
    auto momentum = [&](double P[3], double L[3]) {
        auto *a = lmp->atom;
        for (int k = 0; k < 3; k++)
            P[k] = L[k] = 0.0;
        for (int i = 0; i < a->nlocal; i++) {
            const double m  = a->rmass[i];
            const double *x = a->x[i], *v = a->v[i];
            P[0] += m * v[0];
            P[1] += m * v[1];
            P[2] += m * v[2];
            L[0] += m * (x[1] * v[2] - x[2] * v[1]) + a->angmom[i][0];
            L[1] += m * (x[2] * v[0] - x[0] * v[2]) + a->angmom[i][1];
            L[2] += m * (x[0] * v[1] - x[1] * v[0]) + a->angmom[i][2];
        }
    };
    double P0[3], L0[3], P[3], L[3];
    momentum(P0, L0);
    int contact_steps = 0;
    double max_fsum = 0.0, max_tsum = 0.0, fmax = 0.0;
    for (int s = 0; s < 60; s++) {
        run(lmp, {"run 100 post no"});
        auto *a      = lmp->atom;
        double fs[3] = {0, 0, 0}, ts[3] = {0, 0, 0};
        for (int i = 0; i < a->nlocal; i++) {
            const double *x = a->x[i], *f = a->f[i];
            for (int k = 0; k < 3; k++)
                fs[k] += f[k];
            ts[0] += x[1] * f[2] - x[2] * f[1] + a->torque[i][0];
            ts[1] += x[2] * f[0] - x[0] * f[2] + a->torque[i][1];
            ts[2] += x[0] * f[1] - x[1] * f[0] + a->torque[i][2];
            fmax = std::max(fmax, std::fabs(f[0]) + std::fabs(f[1]) + std::fabs(f[2]));
        }
        if (std::fabs(a->f[0][0]) > 0.0) contact_steps++;
        for (int k = 0; k < 3; k++) {
            max_fsum = std::max(max_fsum, std::fabs(fs[k]));
            max_tsum = std::max(max_tsum, std::fabs(ts[k]));
        }
    }
    momentum(P, L);
    ASSERT_GT(contact_steps, 2);
    ASSERT_GT(fmax, 1.0);
    EXPECT_LT(max_fsum, 1.0e-12 * fmax);
    EXPECT_LT(max_tsum, 1.0e-12 * fmax);
    // velocity Verlet with torques conserves L to O(dt^2)
    for (int k = 0; k < 3; k++) {
        EXPECT_NEAR(P[k], P0[k], 1.0e-12);
        EXPECT_NEAR(L[k], L0[k], 1.0e-6);
    }
    destroy(lmp);
}

// --------------------------------------------------------------------------
// head-on collisions along a symmetry axis: no torque, analytic outcome
// --------------------------------------------------------------------------

struct HeadOn {
    double v_before, v_after; // relative normal speed
    double max_overlap_time;
};

// frozen: atom 2 is held by fix freeze (and starts at rest), so m_eff = m_1
HeadOn head_on(const std::string &coeff, const std::string &block, double dt, int nsteps,
               bool frozen = false)
{
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj",
              "atom_style ellipsoid superellipsoid",
              "atom_modify map array",
              "comm_modify vel yes",
              "boundary f f f",
              "region box block -5 5 -3 3 -3 3",
              "create_box 1 box",
              "create_atoms 1 single -1.01 0.0 0.0 units box",
              "create_atoms 1 single 1.01 0.0 0.0 units box",
              "set group all shape 2.0 1.2 0.8",
              "set group all block " + block,
              "set group all mass 1.0",
              "velocity all set 0 0 0",
              frozen ? "set atom 1 vx 2.0" : "set atom 1 vx 1.0",
              frozen ? "set atom 2 vx 0.0" : "set atom 2 vx -1.0",
              "pair_style granular/superellipsoid",
              "pair_coeff * * " + coeff,
              fmt::format("timestep {}", dt),
              "group one id 1",
              "group two id 2",
              "fix 1 one nve/asphere",
              frozen ? "fix 2 two freeze" : "fix 2 two nve/asphere",
              "run 0 post no"});
    HeadOn h{};
    h.v_before = lmp->atom->v[0][0] - lmp->atom->v[1][0];
    run(lmp, {fmt::format("run {} post no", nsteps)});
    h.v_after = lmp->atom->v[1][0] - lmp->atom->v[0][0];
    EXPECT_NEAR(lmp->atom->v[0][1], 0.0, 1e-12);
    EXPECT_NEAR(lmp->atom->angmom[0][2], 0.0, 1e-12);
    destroy(lmp);
    return h;
}

TEST(PairGranSuperellipsoid, head_on_energy_conservation)
{
    if (!have_styles()) GTEST_SKIP();
    // no damping, no friction: kinetic energy (and so the relative speed) is recovered
    for (const char *normal : {"hooke 10000.0", "hertz 100000.0"}) {
        for (const char *block : {"2.0 2.0", "4.0 3.0"}) {
            // contact lasts ~2200 (hooke) and ~3200 (hertz) steps
            const bool hertz = normal[1] == 'e';
            const HeadOn h =
                head_on(std::string(normal) + " 0.0 tangential linear_history 1000.0 0.0 0.0",
                        block, hertz ? 2.0e-6 : 1.0e-5, hertz ? 30000 : 5000);
            const double ke_ratio = (h.v_after * h.v_after) / (h.v_before * h.v_before);
            if (verbose)
                std::cout << normal << " block " << block << ": KE ratio " << ke_ratio << "\n";
            EXPECT_NEAR(ke_ratio, 1.0, 1.0e-6) << normal << " block " << block;
        }
    }
}

// oblique, frictionless, undamped collisions with spin: translational plus rotational kinetic
// energy is recovered. Exactly (1e-5) for spheres; for aspherical shapes the midway-point
// overlap is not exactly a potential (its gradient is n and r_c x n only as delta -> 0), so
// a few 1e-3 are lost per collision here (max overlap ~1% of the size), independent of dt.
// A wrong or missing torque would change the outcome by > 10% (rotation takes ~17%).
TEST(PairGranSuperellipsoid, oblique_collision_energy)
{
    if (!have_styles()) GTEST_SKIP();
    struct Case {
        const char *s1, *s2, *b1, *b2, *q1, *q2;
        double tol;
    };
    const Case cases[] = {
        {"1.2 1.2 1.2", "1.0 1.0 1.0", "2 2", "2 2", "1 1 0 40", "0 1 1 -25", 1.0e-5},
        {"1.6 1.0 0.8", "1.2 1.2 0.9", "2 2", "2 2", "1 0 0 0", "1 0 0 0", 1.0e-2},
        {"1.6 1.0 0.8", "1.2 1.2 0.9", "3 2.5", "2 5", "1 1 0 40", "0 1 1 -25", 1.0e-2},
    };
    for (const auto &c : cases) {
        LAMMPS *lmp = make_lammps();
        run(lmp, two_bodies(c.s1, c.s2, c.b1, c.b2, c.q1, c.q2,
                            "hooke 1e5 0.0 tangential linear_history 1000.0 0.0 0.0", 2e-5));
        run(lmp, {"compute rot all erotate/asphere", "compute kin all ke",
                  "thermo_style custom step c_kin c_rot", "run 0 post no"});
        const double e0   = compute_scalar(lmp, "kin") + compute_scalar(lmp, "rot");
        const double rot0 = compute_scalar(lmp, "rot");
        run(lmp, {"run 30000 post no"});
        const double e1   = compute_scalar(lmp, "kin") + compute_scalar(lmp, "rot");
        const double rot1 = compute_scalar(lmp, "rot");
        if (verbose)
            std::cout << c.s1 << " / " << c.s2 << " block " << c.b1 << " / " << c.b2 << ": E " << e0
                      << " -> " << e1 << " (rotational " << rot0 << " -> " << rot1 << ")\n";
        EXPECT_NEAR(e1 / e0, 1.0, c.tol) << c.s1 << " / " << c.s2;
        // the collision exchanged energy with the rotation (never for frictionless spheres)
        if (c.tol > 1.0e-4)
            EXPECT_GT(std::fabs(rot1 - rot0), 0.1 * e0) << c.s1 << " / " << c.s2;
        else
            EXPECT_NEAR(rot1, rot0, 1.0e-12) << c.s1 << " / " << c.s2;
        destroy(lmp);
    }
}

// the energy an undamped, frictionless oblique collision of aspherical grains loses grows with
// the overlap and does not depend on the time step: the normal force acting at the midway
// point along n is the gradient of a potential of the overlap only to first order in
// delta / R (exactly for spheres). The page quotes these numbers (run with -v to print them).
TEST(PairGranSuperellipsoid, oblique_energy_loss_scales_with_overlap)
{
    if (!have_styles()) GTEST_SKIP();
    struct Result {
        double loss, overlap;
    };
    auto collide = [](double kn, double dt, int steps) {
        LAMMPS *lmp = make_lammps();
        run(lmp, two_bodies("1.6 1.0 0.8", "1.2 1.2 0.9", "3 2.5", "2 5", "1 1 0 40", "0 1 1 -25",
                            fmt::format("hooke {} 0.0 tangential linear_history 1000.0 0.0 0.0",
                                        kn),
                            dt));
        run(lmp, {"compute rot all erotate/asphere", "compute kin all ke",
                  "compute pl all pair/local p16", "compute delta all reduce max c_pl inputs local",
                  "thermo_style custom step c_kin c_rot c_delta", "thermo_modify format float %.15g",
                  "run 0 post no"});
        const double e0 = compute_scalar(lmp, "kin") + compute_scalar(lmp, "rot");
        const std::string out =
            run_capture(lmp, {"thermo 10", fmt::format("run {} post no", steps)});
        const double e1 = compute_scalar(lmp, "kin") + compute_scalar(lmp, "rot");
        destroy(lmp);
        // the largest overlap from the thermo lines (step ke erot delta)
        double overlap = 0.0;
        std::istringstream lines(out);
        std::string line;
        while (std::getline(lines, line)) {
            std::istringstream words(line);
            double step, ke, erot, delta;
            if (words >> step >> ke >> erot >> delta) overlap = std::max(overlap, delta);
        }
        return Result{1.0 - e1 / e0, overlap};
    };
    std::vector<Result> results;
    for (double kn : {1.0e3, 1.0e4, 1.0e5}) {
        // contact time ~ pi sqrt(m_eff / kn): dt scaled to resolve it alike; 0.6 time units
        // from the start to well after the rebound
        const double dt = 2.0e-5 * sqrt(1.0e5 / kn);
        const int steps = static_cast<int>(std::lround(0.6 / dt));
        const Result r = collide(kn, dt, steps), half = collide(kn, 0.5 * dt, 2 * steps);
        if (verbose)
            std::cout << "kn " << kn << ": energy lost " << r.loss << " (dt/2: " << half.loss
                      << "), largest overlap " << r.overlap << ", ratio "
                      << r.loss / r.overlap << "\n";
        EXPECT_GT(r.loss, 0.0) << kn;
        EXPECT_NEAR(half.loss, r.loss, 0.05 * r.loss) << kn; // not a time-step error
        results.push_back(r);
    }
    // loss / overlap within a factor 2 over a tenfold range of overlaps
    double lo = HUGE_VAL, hi = 0.0;
    for (const auto &r : results) {
        lo = std::min(lo, r.loss / r.overlap);
        hi = std::max(hi, r.loss / r.overlap);
    }
    EXPECT_LT(hi / lo, 2.0);
    EXPECT_GT(results[0].overlap, 5.0 * results[2].overlap);
}

TEST(PairGranSuperellipsoid, restitution_mass_velocity)
{
    if (!have_styles()) GTEST_SKIP();
    // linear spring-dashpot: meff d'' + eta_n0 meff d' + kn d = 0, contact ends when d = 0
    // again, after pi / omega_d:  e = exp(-gamma pi / omega_d), gamma = eta_n0 / 2
    // a frozen partner counts as infinitely heavy: m_eff = m_1 (as pair granular)
    const double kn = 10000.0;
    struct Case {
        double eta;
        bool frozen;
    };
    for (const Case c : {Case{20.0, false}, Case{60.0, false}, Case{20.0, true}}) {
        const double meff    = c.frozen ? 1.0 : 0.5;
        const double gamma   = 0.5 * c.eta;
        const double omega_d = sqrt(kn / meff - gamma * gamma);
        const double e_exact = exp(-gamma * M_PI / omega_d);
        const HeadOn h = head_on(fmt::format("hooke {} {} tangential linear_history 1000.0 0.0 0.0 "
                                             "damping mass_velocity",
                                             kn, c.eta),
                                 "3.0 3.0", 1.0e-5, c.frozen ? 8000 : 5000, c.frozen);
        const double e = h.v_after / h.v_before;
        if (verbose)
            std::cout << "eta " << c.eta << (c.frozen ? " frozen" : "") << ": e " << e << " exact "
                      << e_exact << "\n";
        EXPECT_NEAR(e, e_exact, 2.0e-4 * e_exact);
    }
}

// --------------------------------------------------------------------------
// very blocky cubes (issue 15): a damped collision at 1 m/s, one cube turned by "set quat 1 1 1
// 30", up to MAX_BLOCKINESS = 100. Every solve converges, the kinetic energy (translational and
// rotational) never grows, and the contact is found on the step the gap closes
// --------------------------------------------------------------------------

struct CubeCollision {
    int not_converged, solves, first_contact;
    double e0, e1, max_penetration, fx_end;
};

// the support point of a cube of n1 = n2 = n (half size 0.5) turned by R along -x:
// h = ||a d||_q, x_k = a sign(d_k) (|a d_k| / h)^(q-1), q = n / (n - 1), d = R^T (-e_x)
void cube_support(double n, const double R[3][3], double &h, double X[3])
{
    const double q = n / (n - 1.0), a = 0.5;
    double d[3], x[3];
    h = 0.0;
    for (int k = 0; k < 3; k++) {
        d[k] = -R[0][k];
        h += std::pow(std::fabs(a * d[k]), q);
    }
    h = std::pow(h, 1.0 / q);
    for (int k = 0; k < 3; k++)
        x[k] = std::copysign(a * std::pow(std::fabs(a * d[k]) / h, q - 1.0), d[k]);
    for (int i = 0; i < 3; i++)
        X[i] = R[i][0] * x[0] + R[i][1] * x[1] + R[i][2] * x[2];
}

// cube 1 face on at the origin, cube 2 turned by "set quat 1 1 1 30" (the quaternion
// (cos 15, sin 15 (1, 1, 1)) normalised: 49.8 degrees about (1,1,1)), its support point along
// -x placed on the line through the centre of cube 1's face (both supports on one line along
// x, whose plane x = 0.5 they share: they touch when the gap along x closes), 0.01 away;
// relative speed 1. The penetration is h_1 + h_2 - (x_2 - x_1) along x
CubeCollision cube_collision(double n)
{
    const double half = 15.0 * M_PI / 180.0;
    double q[4]       = {std::cos(half), std::sin(half), std::sin(half), std::sin(half)};
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double &qk : q)
        qk /= norm;
    const double w = q[0], x = q[1], y = q[2], z = q[3];
    const double R[3][3] = {
        {w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)},
        {2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)},
        {2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z}};
    double h2, X[3];
    cube_support(n, R, h2, X);
    const double h1 = 0.5, gap = 0.01, dt = 1.0e-5;
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj",
              "atom_style ellipsoid superellipsoid",
              "atom_modify map array",
              "comm_modify vel yes",
              "boundary f f f",
              "region box block -3 3 -3 3 -3 3",
              "create_box 1 box",
              "create_atoms 1 single 0.0 0.0 0.0 units box",
              fmt::format("create_atoms 1 single {:.17g} {:.17g} {:.17g} units box", h1 + h2 + gap,
                          -X[1], -X[2]),
              "set group all mass 1.0",
              "set group all shape 1.0 1.0 1.0",
              fmt::format("set group all block {} {}", n, n),
              "set atom 2 quat 1 1 1 30",
              "velocity all set 0 0 0",
              "set atom 1 vx 0.5",
              "set atom 2 vx -0.5",
              "pair_style granular/superellipsoid",
              "pair_coeff * * hooke 1.0e5 20.0 tangential linear_history 2.0e4 0.5 0.3 damping "
              "mass_velocity",
              fmt::format("timestep {}", dt),
              "fix 1 all nve/asphere",
              "compute rot all erotate/asphere",
              "compute kin all ke",
              fmt::format("variable pen equal {:.17g}-(x[2]-x[1])", h1 + h2),
              "variable fx equal fx[1]",
              "thermo_style custom step v_pen v_fx c_kin c_rot",
              "thermo_modify format float %.17g norm no",
              "thermo 1"});
    const std::string out = run_capture(lmp, {"run 2500"});
    CubeCollision r{};
    r.first_contact       = -1;
    const std::string num = " +([-+.0-9e]+)";
    const std::regex row("\\n *([0-9]+)" + num + num + num + num);
    bool first = true;
    for (auto it = std::sregex_iterator(out.begin(), out.end(), row); it != std::sregex_iterator();
         ++it) {
        const int step   = std::stoi((*it)[1]);
        const double pen = std::stod((*it)[2]), fx = std::stod((*it)[3]);
        const double e = std::stod((*it)[4]) + std::stod((*it)[5]);
        if (first) r.e0 = e;
        first = false;
        r.e1  = e;
        if (fx != 0.0 && r.first_contact < 0) r.first_contact = step;
        r.max_penetration = std::max(r.max_penetration, pen);
        r.fx_end          = fx;
    }
    std::smatch m;
    const std::regex stats("([0-9]+) midway solves, [0-9]+ contacts, [0-9.]+ mean Newton "
                           "iterations, ([0-9]+) not converged");
    EXPECT_TRUE(std::regex_search(out, m, stats)) << "n " << n;
    r.solves        = m.empty() ? -1 : std::stoi(m[1]);
    r.not_converged = m.empty() ? -1 : std::stoi(m[2]);
    destroy(lmp);
    return r;
}

TEST(PairGranSuperellipsoid, blocky_cubes_collision)
{
    if (!have_styles()) GTEST_SKIP();
    for (double n : {8.0, 30.0, 50.0, 68.0, 100.0}) {
        const CubeCollision r = cube_collision(n);
        if (verbose)
            std::cout << "n " << n << ": " << r.solves << " solves, " << r.not_converged
                      << " not converged, contact from step " << r.first_contact
                      << ", max penetration " << r.max_penetration << ", E " << r.e0 << " -> "
                      << r.e1 << "\n";
        EXPECT_EQ(r.not_converged, 0) << "n " << n;
        EXPECT_GT(r.solves, 0) << "n " << n;
        // the gap of 0.01 closes at step 1000 (relative speed 1, dt 1e-5)
        EXPECT_GE(r.first_contact, 1000) << "n " << n;
        EXPECT_LE(r.first_contact, 1002) << "n " << n;
        // hooke, m_eff 0.5: at most 1 / sqrt(2e5) = 2.2e-3 deep; 1% of the size is late
        EXPECT_LT(r.max_penetration, 0.01) << "n " << n;
        EXPECT_LE(r.e1, r.e0) << "n " << n;
        EXPECT_GT(r.e1, 0.5 * r.e0) << "n " << n; // damped, not stopped (e ~ 0.93)
        EXPECT_EQ(r.fx_end, 0.0) << "n " << n;    // apart again
    }
}

// the thermo rows (step, kinetic, rotational energy) of a run and its statistics line: the
// total kinetic energy of each row, the solves, contacts and non-converged solves (solves -1:
// no statistics line)
struct DampedRun {
    std::vector<double> energy;
    int solves = -1, contacts = 0, failed = 0;
};

DampedRun damped_run(const std::string &out)
{
    DampedRun r;
    const std::string num = " +([-+.0-9e]+)";
    const std::regex row("\\n *([0-9]+)" + num + num);
    for (auto it = std::sregex_iterator(out.begin(), out.end(), row); it != std::sregex_iterator();
         ++it)
        r.energy.push_back(std::stod((*it)[2]) + std::stod((*it)[3]));
    std::smatch m;
    const std::regex stats("([0-9]+) midway solves, ([0-9]+) contacts, [0-9.]+ mean Newton "
                           "iterations, ([0-9]+) not converged");
    if (std::regex_search(out, m, stats)) {
        r.solves   = std::stoi(m[1]);
        r.contacts = std::stoi(m[2]);
        r.failed   = std::stoi(m[3]);
    }
    if (verbose && r.energy.size() == 2)
        std::cout << r.solves << " solves, " << r.contacts << " contacts, " << r.failed
                  << " not converged, E " << r.energy[0] << " -> " << r.energy[1] << "\n";
    return r;
}

// --------------------------------------------------------------------------
// hostile D2 (issue 15): a 10:1 ellipsoid falling tilted by 45 degrees onto a frozen
// 400 x 400 x 4 plate (n = 8), damped, frictionless: before the elongated continuation no new
// contact converged, the tip sank into the plate and was shot out (kinetic energy x8.4)
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoid, needle_falls_on_plate)
{
    if (!have_styles()) GTEST_SKIP();
    const double z0 = 0.5 * 10.0 * std::sin(M_PI / 4) + 0.5 * std::cos(M_PI / 4) + 1.0;
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "comm_modify vel yes",
              "atom_modify map array", "boundary f f f", "region box block -210 210 -210 210 -10 30",
              "create_box 2 box", "create_atoms 1 single 0 0 -2",
              fmt::format("create_atoms 2 single 0 0 {:.17g}", z0), "group floor type 1",
              "group mob type 2", "set group all mass 1.0", "set type 1 shape 400 400 4 block 8 8",
              "set type 2 shape 10 1 1 block 2 2", "set type 2 quat 0 1 0 45",
              "velocity mob set 0 0 -10", "pair_style granular/superellipsoid",
              "pair_coeff * * hooke 1e4 20 tangential linear_history 0 0 0 damping mass_velocity",
              "neighbor 1.0 bin", "fix fr floor freeze", "fix 1 mob nve/asphere",
              "timestep 0.0005", "compute rke mob erotate/asphere", "compute kin mob ke",
              "thermo_style custom step c_kin c_rke", "thermo_modify format float %.17g norm no",
              "thermo 3000"});
    const std::string out = run_capture(lmp, {"run 3000"});
    destroy(lmp);
    const DampedRun r = damped_run(out);
    ASSERT_EQ(r.energy.size(), 2u);
    ASSERT_GE(r.solves, 0);
    const std::vector<double> &energy = r.energy;
    EXPECT_GT(r.contacts, 0);    // it bounces
    EXPECT_EQ(r.failed, 0);
    EXPECT_LE(energy[1], energy[0]);    // damped
    EXPECT_GT(energy[1], 0.05 * energy[0]);
}

// --------------------------------------------------------------------------
// hostile D3 (issue 15): two 100:1 needles (n = 8) from a settling heap, just before their
// contact, no gravity, damped and frictional: before the elongated continuation 12 of 20
// solves did not converge and the kinetic energy grew from 205.8 to 704.3
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoid, needles_100_collision)
{
    if (!have_styles()) GTEST_SKIP();
    const std::string data = "needles_100_collision.data";
    {
        std::ofstream out(data);
        out << "LAMMPS data file\n\n2 atoms\n1 atom types\n2 ellipsoids\n\n"
               "-210 210 xlo xhi\n-210 210 ylo yhi\n-50 400 zlo zhi\n\nAtoms # ellipsoid\n\n"
               "5 1 1 0.01064296781106337 -112.09481950329192 -26.6006341146237 "
               "13.615804848668771 0 0 0\n"
               "11 1 1 0.01064296781106337 -93.99643089244134 -90.0139791553897 "
               "25.05636968494624 0 0 0\n\nVelocities\n\n"
               "5 0.619142444234621 -2.191902687332584 -1.1754185330968254 -141.67128658693161 "
               "9.516805307511834 27.237484350966312\n"
               "11 0.6032658501950809 0.8216020199909809 -19.259453416396784 0 0 0\n\n"
               "Ellipsoids\n\n"
               "5 100 1 1 0.6085265464642192 0.3112024959956539 -0.3130510028628071 "
               "-0.6594296917344534 8 8\n"
               "11 100 1 1 0.47050266676991453 -0.1984119034240174 -0.09928581484456886 "
               "0.8540505161363158 8 8\n";
    }
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
              "comm_modify vel yes", "boundary f f f", "read_data " + data,
              "pair_style granular/superellipsoid",
              "pair_coeff * * hooke 1e4 20 tangential linear_history 5e3 0.5 0.5 damping "
              "mass_velocity",
              "neighbor 2.0 bin", "fix 1 all nve/asphere", "timestep 0.002",
              "compute rke all erotate/asphere", "compute kin all ke",
              "thermo_style custom step c_kin c_rke", "thermo_modify format float %.17g norm no",
              "thermo 1500"});
    const std::string out = run_capture(lmp, {"run 1500"});
    destroy(lmp);
    std::remove(data.c_str());
    const DampedRun r = damped_run(out);
    ASSERT_EQ(r.energy.size(), 2u);
    ASSERT_GE(r.solves, 0);
    const std::vector<double> &energy = r.energy;
    EXPECT_GT(r.contacts, 0);    // they collide
    EXPECT_EQ(r.failed, 0);
    EXPECT_LE(energy[1], energy[0]);    // damped
    EXPECT_NEAR(energy[0], 205.8, 0.1);
}

// --------------------------------------------------------------------------
// a block sliding on a frozen floor decelerates at mu g
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoid, sliding_block_decelerates_at_mu_g)
{
    if (!have_styles()) GTEST_SKIP();
    const double mu = 0.3, g = 1.0, kn = 1.0e5, m = 1.0;
    LAMMPS *lmp = make_lammps();
    // floor: flat-topped slab (half thickness 0.5), block: cube-like (half size 0.5)
    // resting at its equilibrium overlap m g / kn
    const double zblock = 0.5 + 0.5 - m * g / kn;
    run(lmp, {"units lj",
              "atom_style ellipsoid superellipsoid",
              "atom_modify map array",
              "comm_modify vel yes",
              "boundary f f f",
              "region box block -20 20 -20 20 -3 5",
              "create_box 2 box",
              "create_atoms 1 single 0.0 0.0 0.0 units box",
              fmt::format("create_atoms 2 single -4.0 0.0 {} units box", zblock),
              "set type 1 shape 24.0 6.0 1.0",
              "set type 1 block 10.0 10.0",
              "set type 2 shape 1.0 1.0 1.0",
              "set type 2 block 8.0 8.0",
              "set type 1 mass 1000.0",
              fmt::format("set type 2 mass {}", m),
              "group floor type 1",
              "group block type 2",
              "velocity all set 0 0 0",
              "pair_style granular/superellipsoid",
              fmt::format("pair_coeff * * hooke {} 200.0 tangential linear_history {} 0.0 {} "
                          "damping mass_velocity",
                          kn, 0.5 * kn, mu),
              "timestep 0.0005",
              "fix 1 block nve/asphere",
              "fix 2 floor freeze",
              fmt::format("fix 3 block gravity {} vector 0 0 -1", g),
              "run 2000 post no", // settle vertically
              "velocity block set 1.5 0.0 0.0",
              "run 200 post no"});
    const double t1 = lmp->update->ntimestep * 0.0005;
    const double v1 = lmp->atom->v[1][0];
    run(lmp, {"run 4000 post no"});
    const double t2    = lmp->update->ntimestep * 0.0005;
    const double v2    = lmp->atom->v[1][0];
    const double decel = (v1 - v2) / (t2 - t1);
    if (verbose) std::cout << "sliding: v1 " << v1 << " v2 " << v2 << " decel " << decel << "\n";
    ASSERT_GT(v2, 0.0); // still sliding
    EXPECT_NEAR(decel, mu * g, 0.01 * mu * g);
    destroy(lmp);
}

// --------------------------------------------------------------------------
// virial: a pair across a periodic boundary gives the same pressure as the
// same pair inside the box, and equals (X_i - X_j) F_i / V
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoid, virial_periodic_image)
{
    if (!have_styles()) GTEST_SKIP();
    auto pressure = [](double shift, double P[6], double Fi[3], double dX[3]) {
        LAMMPS *lmp = make_lammps();
        run(lmp,
            {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
             "comm_modify vel yes", "region box block 0 6 0 6 0 6", "create_box 1 box",
             fmt::format("create_atoms 1 single {} 3.0 3.0 units box", 2.6 + shift),
             fmt::format("create_atoms 1 single {} 3.3 3.1 units box", fmod(3.8 + shift, 6.0)),
             "set group all shape 1.6 1.0 0.8", "set group all block 3.0 2.5",
             "set atom 1 quat 0 0 1 30", "set atom 2 quat 1 0 1 -20", "set group all mass 1.0",
             "velocity all set 0 0 0", "pair_style granular/superellipsoid",
             std::string("pair_coeff * * ") + COEFF_HOOKE, "compute p all pressure NULL virial",
             "thermo_style custom step c_p", "run 0 post no"});
        auto *c = lmp->modify->get_compute_by_id("p");
        c->compute_vector();
        for (int k = 0; k < 6; k++)
            P[k] = c->vector[k];
        int i = lmp->atom->map(1), j = lmp->atom->map(2);
        double xi[3], xj[3];
        lmp->domain->unmap(lmp->atom->x[i], lmp->atom->image[i], xi);
        lmp->domain->unmap(lmp->atom->x[j], lmp->atom->image[j], xj);
        for (int k = 0; k < 3; k++) {
            Fi[k] = lmp->atom->f[i][k];
            dX[k] = xi[k] - xj[k];
        }
        destroy(lmp);
    };
    double P0[6], P1[6], F0[3], F1[3], d0[3], d1[3];
    pressure(0.0, P0, F0, d0);
    pressure(2.7, P1, F1, d1); // atom 2 wraps to the other side of the box
    const double V         = 216.0;
    const double expect[6] = {-d0[0] * F0[0] / V, -d0[1] * F0[1] / V, -d0[2] * F0[2] / V,
                              -d0[0] * F0[1] / V, -d0[0] * F0[2] / V, -d0[1] * F0[2] / V};
    double scale           = 0.0;
    for (int k = 0; k < 3; k++)
        scale = std::max(scale, std::fabs(expect[k]));
    ASSERT_GT(scale, 1.0e-3);
    for (int k = 0; k < 6; k++) {
        // pressure = -virial/V in LAMMPS sign convention (repulsion -> positive pressure)
        EXPECT_NEAR(P0[k], -expect[k], 1.0e-12 * scale) << k;
        EXPECT_NEAR(P1[k], P0[k], 1.0e-10 * scale) << k;
    }
    // repulsive contact: positive normal pressure
    EXPECT_GT(P0[0] + P0[1] + P0[2], 0.0);
}

// hostile-user findings: as a sub-style of pair hybrid for some type pairs only (the cutoff
// check looked at the pairs it does not own); a run without a single midway solve still prints
// the statistics line (a missing line means another implementation ran)
TEST(PairGranSuperellipsoid, hybrid_sub_style_and_quiet_runs)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
              "comm_modify vel yes", "region box block -4 4 -4 4 -4 4", "create_box 2 box",
              "create_atoms 1 single 0.0 0.0 0.0 units box",
              "create_atoms 1 single 0.9 0.1 0.0 units box",
              "create_atoms 2 single -2.5 0.0 0.0 units box", "set group all shape 1.0 0.8 0.6",
              "set group all block 3.0 2.5", "set group all mass 1.0", "velocity all set 0 0 0",
              "pair_style hybrid granular/superellipsoid zero 1.0",
              std::string("pair_coeff 1 1 granular/superellipsoid ") + COEFF_HOOKE,
              "pair_coeff 1 2 zero", "pair_coeff 2 2 zero", "fix 1 all nve/asphere",
              "timestep 0.0001"});
    const std::string out = run_capture(lmp, {"run 10 post no"});
    EXPECT_THAT(out, ::testing::ContainsRegex("midway solves, [1-9][0-9]* contacts"));
    EXPECT_GT(max_abs(gather(lmp, "f")), 1.0);
    // apart: no solve at all, and still the statistics line
    run(lmp, {"set atom 2 x 2.5"});
    const std::string quiet = run_capture(lmp, {"run 5 post no"});
    EXPECT_THAT(quiet, ::testing::ContainsRegex("contact solver: 0 midway solves, 0 contacts"));
    destroy(lmp);
}

// issue 15, defect 5: with newton off a pair across a periodic boundary was counted twice in
// the solver statistics (computed by the owners of both atoms), even on one rank
TEST(PairGranSuperellipsoid, statistics_count_image_pairs_once)
{
    if (!have_styles()) GTEST_SKIP();
    auto statistics = [](const char *newton, double shift) {
        LAMMPS *lmp = make_lammps();
        run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
                  "comm_modify vel yes", std::string("newton ") + newton,
                  "region box block 0 6 0 6 0 6", "create_box 1 box",
                  fmt::format("create_atoms 1 single {} 3.0 3.0 units box", 2.6 + shift),
                  fmt::format("create_atoms 1 single {} 3.3 3.1 units box", fmod(3.8 + shift, 6.0)),
                  "set group all shape 1.6 1.0 0.8", "set group all block 3.0 2.5",
                  "set atom 1 quat 0 0 1 30", "set atom 2 quat 1 0 1 -20", "set group all mass 1.0",
                  "velocity all set 0 0 0", "pair_style granular/superellipsoid",
                  std::string("pair_coeff * * ") + COEFF_HOOKE, "fix 1 all nve/asphere",
                  "timestep 0.0001"});
        const std::string out = run_capture(lmp, {"run 20 post no"});
        destroy(lmp);
        std::smatch m;
        const std::regex line("([0-9]+) midway solves, ([0-9]+) contacts");
        EXPECT_TRUE(std::regex_search(out, m, line)) << out;
        return std::make_pair(std::stod(m[1]), std::stod(m[2]));
    };
    // 21 force computations (setup + 20 steps) of one touching pair
    for (double shift : {0.0, 2.7}) {
        for (const char *newton : {"on", "off"}) {
            const auto stats = statistics(newton, shift);
            EXPECT_EQ(stats.second, 21.0) << "newton " << newton << " shift " << shift;
            EXPECT_EQ(stats.first, 21.0) << "newton " << newton << " shift " << shift;
        }
    }
}

// --------------------------------------------------------------------------
// single() through compute pair/local: normal force and diagnostics
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoid, single_pair_local)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
              "comm_modify vel yes", "region box block 0 6 0 6 0 6", "create_box 1 box",
              "create_atoms 1 single 2.6 3.0 3.0 units box",
              "create_atoms 1 single 3.8 3.3 3.1 units box", "set group all shape 1.6 1.0 0.8",
              "set group all block 3.0 2.5", "set atom 1 quat 0 0 1 30",
              "set atom 2 quat 1 0 1 -20", "set group all mass 1.0", "velocity all set 0 0 0",
              "set atom 1 vx 0.3 vy 0.2", "pair_style granular/superellipsoid",
              // no damping: pair/local calls single() with v(t), compute() used v(t - dt/2)
              "pair_coeff * * hooke 5000.0 0.0 tangential linear_history 2000.0 0.0 0.5",
              "fix 1 all nve/asphere", "timestep 0.0001",
              // p1-p12 as pair granular (p1-3 tangential force on I), p13-15 the normal,
              // p16 the overlap, p17-19 the branch vector of I
              "compute pl all pair/local force p1 p2 p3 p4 p5 p6 p7 p8 p9 p10 p11 p12 p13 p14 "
              "p15 p16 p17 p18 p19",
              "compute sum all reduce sum c_pl[1] c_pl[2] c_pl[3] c_pl[4] c_pl[5] c_pl[6] "
              "c_pl[7] c_pl[8] c_pl[9] c_pl[10] c_pl[11] c_pl[12] c_pl[13] c_pl[14] c_pl[15] "
              "c_pl[16] c_pl[17] c_pl[18] c_pl[19] c_pl[20] inputs local",
              "thermo_style custom step c_sum[1]", "run 20 post no"});
    auto *c = lmp->modify->get_compute_by_id("sum");
    c->compute_vector();
    const double *s   = c->vector;
    const int i       = lmp->atom->map(1);
    const double *f   = lmp->atom->f[i];
    const double n[3] = {s[13], s[14], s[15]};
    // F_i = -F_n n + F_t  =>  F_n = -F_i . n, F_t = F_i + F_n n
    const double fn = -(f[0] * n[0] + f[1] * n[1] + f[2] * n[2]);
    ASSERT_GT(fn, 1.0);
    EXPECT_NEAR(s[0], fn, 1.0e-10 * fn); // pair/local "force" = fforce * r
    EXPECT_NEAR(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1.0, 1e-12);
    for (int k = 0; k < 3; k++)
        EXPECT_NEAR(s[1 + k], f[k] + fn * n[k], 1.0e-10 * fn);
    EXPECT_GT(s[16], 0.0); // overlap
    // the tangential force's magnitude, x_I - x_J and the contact point X_I + branch, which
    // lies between the centres
    EXPECT_NEAR(s[4], sqrt(s[1] * s[1] + s[2] * s[2] + s[3] * s[3]), 1e-12 * fn);
    const int j = lmp->atom->map(2);
    for (int k = 0; k < 3; k++)
        EXPECT_NEAR(s[10 + k], lmp->atom->x[i][k] - lmp->atom->x[j][k], 1e-14);
    const double point_x = lmp->atom->x[i][0] + s[17];
    EXPECT_GT(point_x, std::min(lmp->atom->x[i][0], lmp->atom->x[j][0]));
    EXPECT_LT(point_x, std::max(lmp->atom->x[i][0], lmp->atom->x[j][0]));
    destroy(lmp);
}

// --------------------------------------------------------------------------
// mixing: unset i,j pairs use the geometric mean of every coefficient
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoid, mixing_geometric_mean)
{
    if (!have_styles()) GTEST_SKIP();
    const char *c1 = "hertz 50000.0 40.0 tangential linear_history 20000.0 1.0 0.4";
    const char *c2 = "hertz 20000.0 10.0 tangential linear_history 5000.0 0.25 0.1";
    const std::string c12 =
        fmt::format("hertz {:.17g} {:.17g} tangential linear_history {:.17g} {:.17g} {:.17g}",
                    sqrt(50000.0 * 20000.0), sqrt(40.0 * 10.0), sqrt(20000.0 * 5000.0),
                    sqrt(1.0 * 0.25), sqrt(0.4 * 0.1));
    LAMMPS *mixed      = make_lammps();
    LAMMPS *explicit12 = make_lammps();
    LAMMPS *other      = make_lammps();
    run(mixed, dense_superellipsoids("on", "", c1, c2));
    run(explicit12, dense_superellipsoids("on", "", c1, c2));
    run(explicit12, {"pair_coeff 1 2 " + c12});
    run(other, dense_superellipsoids("on", "", c1, c2));
    run(other, {std::string("pair_coeff 1 2 ") + c1});
    for (auto *l : {mixed, explicit12, other})
        run(l, {"run 100 post no"});
    const double fscale = max_abs(gather(mixed, "f"));
    EXPECT_LT(max_diff(gather(mixed, "f"), gather(explicit12, "f")), 1.0e-12 * fscale);
    EXPECT_LT(max_diff(gather(mixed, "x"), gather(explicit12, "x")), 1.0e-13);
    // and the 1-2 coefficients matter in this system
    EXPECT_GT(max_diff(gather(mixed, "f"), gather(other, "f")), 1.0e-3 * fscale);
    destroy(mixed);
    destroy(explicit12);
    destroy(other);
}

// a small particle falling onto a much larger flat slab (average radii 0.47 vs 3.5) bounces
// with both formulations, and alike (the geometric one once failed here: the particle
// passed through the slab; kernel fixed with its GEOMETRIC -> MIDWAY fallback)
TEST(PairGranSuperellipsoid, geometric_large_size_ratio)
{
    if (!have_styles()) GTEST_SKIP();
    auto bounce = [](const std::string &settings) {
        LAMMPS *lmp = make_lammps();
        run(lmp, {"units lj",
                  "atom_style ellipsoid superellipsoid",
                  "atom_modify map array",
                  "comm_modify vel yes",
                  "boundary f f f",
                  "region box block -10 10 -6 6 -3 6",
                  "create_box 2 box",
                  "create_atoms 1 single 0.0 0.0 0.0 units box",
                  "create_atoms 2 single -1.0 0.0 1.1 units box",
                  "set type 1 shape 12.0 8.0 1.0",
                  "set type 1 block 6.0 6.0",
                  "set type 2 shape 1.4 0.8 0.6",
                  "set type 2 block 4.0 3.0",
                  "set atom 2 quat 0 1 0.3 35",
                  "set type 1 mass 1000.0",
                  "set type 2 mass 1.0",
                  "group floor type 1",
                  "group particle type 2",
                  "velocity all set 0.0 0.0 0.0",
                  "set atom 2 vx 2.0 vz -1.0",
                  "pair_style granular/superellipsoid " + settings,
                  "pair_coeff * * hertz 2.0e5 20.0 tangential linear_history 5.0e4 1.0 0.3",
                  "timestep 1.0e-4",
                  "fix integr particle nve/asphere",
                  "fix frozen floor freeze",
                  "run 3000 post no"});
        const double vz = lmp->atom->v[lmp->atom->map(2)][2];
        destroy(lmp);
        return vz;
    };
    const double midway = bounce(""), geometric = bounce("geometric");
    if (verbose) std::cout << "rebound vz: midway " << midway << " geometric " << geometric << "\n";
    EXPECT_GT(midway, 0.1);
    EXPECT_NEAR(geometric, midway, 0.05 * midway);
}

// --------------------------------------------------------------------------
// per-contact history: tangential displacement only while touching, geometric
// caches while the bounding spheres overlap, nothing advances in setup (run 0)
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoid, history_lifecycle)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    // two needles (half axes 1.0, 0.15, 0.15) side by side, sliding along their length
    run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
              "comm_modify vel yes", "boundary f f f", "region box block -6 6 -6 6 -6 6",
              "create_box 1 box", "create_atoms 1 single 0.0 0.0 0.0 units box",
              "create_atoms 1 single 0.2 0.28 0.0 units box", "set group all shape 2.0 0.3 0.3",
              "set group all block 2.0 2.0", "set group all mass 1.0", "velocity all set 0 0 0",
              "set atom 2 vx 0.5", "pair_style granular/superellipsoid",
              "pair_coeff * * hooke 1000.0 0.0 tangential linear_history 500.0 0.0 0.9",
              "timestep 0.0001", "run 0 post no"});
    auto *fix = dynamic_cast<LAMMPS_NS::FixNeighHistory *>(
        lmp->modify->get_fix_by_id("NEIGH_HISTORY_GRANSE0"));
    // the history layout: the contact protocol's cache (the warm start's multiplier nu at 3, the
    // contact flag at 11), then linear_history's tangential displacement
    constexpr int NU = 3, TOUCH = 11, XI = 12, HIST = 15;
    ASSERT_EQ(fix->get_dnum(), HIST);
    ASSERT_NE(fix, nullptr);
    auto slot = [&]() -> std::pair<int, const double *> {
        const int i = lmp->atom->map(1) < lmp->atom->map(2) ? lmp->atom->map(1) : lmp->atom->map(2);
        const int j = i == lmp->atom->map(1) ? lmp->atom->map(2) : lmp->atom->map(1);
        auto *list  = lmp->force->pair->list;
        for (int jj = 0; jj < list->numneigh[i]; jj++)
            if ((list->firstneigh[i][jj] & NEIGHMASK) == j)
                return {fix->firstflag[i][jj], &fix->firstvalue[i][HIST * jj]};
        return {-1, nullptr};
    };
    // in contact, setup only: touch set, no displacement accumulated yet
    auto h = slot();
    ASSERT_NE(h.second, nullptr);
    EXPECT_EQ(h.first, 1);
    for (int k = 0; k < 3; k++)
        EXPECT_EQ(h.second[XI + k], 0.0);
    EXPECT_EQ(h.second[NU], 0.0); // no warm start stored by setup

    // no time integration: particles keep their place while history accumulates v_t dt
    run(lmp, {"run 10 post no"});
    h = slot();
    const double xi =
        sqrt(h.second[XI] * h.second[XI] + h.second[XI + 1] * h.second[XI + 1] +
             h.second[XI + 2] * h.second[XI + 2]);
    // |v_t| dt per step (below the Coulomb limit); n is nearly normal to v = 0.5 x
    EXPECT_NEAR(xi, 10 * 0.0001 * 0.5, 1e-7);
    EXPECT_LE(xi, 10 * 0.0001 * 0.5);
    EXPECT_GT(h.second[NU], 0.0); // nu of the last solve
    const std::vector<double> saved(h.second, h.second + HIST);

    // run 0 does not advance it
    run(lmp, {"run 0 post no"});
    h = slot();
    for (int k = 0; k < HIST; k++)
        EXPECT_EQ(h.second[k], saved[k]) << k;

    // apart, bounding spheres still overlapping: displacement forgotten, caches kept
    lmp->atom->x[lmp->atom->map(2)][1] = 0.6;
    run(lmp, {"run 1 post no"});
    h = slot();
    EXPECT_EQ(h.first, 1);
    for (int k = 0; k < 3; k++)
        EXPECT_EQ(h.second[XI + k], 0.0);
    EXPECT_GT(h.second[NU], 0.0);
    EXPECT_EQ(h.second[TOUCH], 0.0);

    // bounding spheres apart: everything forgotten
    lmp->atom->x[lmp->atom->map(2)][1] = 2.05;
    run(lmp, {"run 1 post no"});
    h = slot();
    ASSERT_NE(h.second, nullptr); // still in the neighbor list (within the skin)
    EXPECT_EQ(h.first, 0);
    for (int k = 0; k < HIST; k++)
        EXPECT_EQ(h.second[k], 0.0) << k;
    destroy(lmp);
}

// shapes changed by "set" between runs are used by the next run (cached kernel shapes)
TEST(PairGranSuperellipsoid, shape_change_between_runs)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *changed = make_lammps();
    LAMMPS *fresh   = make_lammps();
    run(changed, dense_superellipsoids("on", "", COEFF_HOOKE));
    run(changed, {"run 0 post no"});
    const PerAtom before = gather(changed, "f");
    run(changed, {"set type 2 shape 1.0 1.0 0.8", "set type 2 block 3.0 2.5", "run 0 post no"});
    EXPECT_GT(max_diff(before, gather(changed, "f")), 1.0e-3 * max_abs(before));
    auto cmds = dense_superellipsoids("on", "", COEFF_HOOKE);
    cmds.insert(cmds.begin() + 17, {"set type 2 shape 1.0 1.0 0.8", "set type 2 block 3.0 2.5"});
    run(fresh, cmds);
    run(fresh, {"run 0 post no"});
    const double fscale = max_abs(gather(fresh, "f"));
    ASSERT_GT(fscale, 1.0);
    EXPECT_LT(max_diff(gather(changed, "f"), gather(fresh, "f")), 1.0e-12 * fscale);
    EXPECT_LT(max_diff(gather(changed, "torque"), gather(fresh, "torque")), 1.0e-12 * fscale);
    destroy(changed);
    destroy(fresh);
}

// automatic cutoff from the largest bounding radius of each type, or the user's
TEST(PairGranSuperellipsoid, cutoffs)
{
    if (!have_styles()) GTEST_SKIP();
    // bounding radii: type 1 ellipsoid 1.0; type 2 (n1, n2 > 2) the box diagonal sqrt(0.75)
    const double r1 = 1.0, r2 = sqrt(0.75);
    const char *coeff = "hooke 1000.0 0.0 tangential linear_history 500.0 0.0 0.5";
    for (const char *settings : {"", "2.5"}) {
        LAMMPS *lmp = make_lammps();
        run(lmp, {"units lj", "atom_style ellipsoid superellipsoid", "comm_modify vel yes",
                  "region box block 0 10 0 10 0 10", "create_box 3 box",
                  "create_atoms 1 single 2.0 2.0 2.0", "create_atoms 2 single 6.0 6.0 6.0",
                  "create_atoms 3 single 8.0 2.0 2.0", "set type 1 shape 2.0 1.0 1.0",
                  "set type 2*3 shape 1.0 1.0 1.0", "set type 2*3 block 4.0 4.0",
                  "set group all mass 1.0",
                  std::string("pair_style granular/superellipsoid ") + settings,
                  std::string("pair_coeff * * ") + coeff,
                  std::string("pair_coeff 1 3 ") + coeff + " cutoff 3.0", "run 0 post no"});
        auto **cutsq      = lmp->force->pair->cutsq;
        const bool global = settings[0] != '\0';
        EXPECT_NEAR(cutsq[1][1], global ? 6.25 : 4 * r1 * r1, 1e-12) << settings;
        EXPECT_NEAR(cutsq[1][2], global ? 6.25 : (r1 + r2) * (r1 + r2), 1e-12) << settings;
        EXPECT_NEAR(cutsq[2][2], global ? 6.25 : 4 * r2 * r2, 1e-12) << settings;
        EXPECT_NEAR(cutsq[1][3], 9.0, 1e-12) << settings;
        EXPECT_NEAR(cutsq[3][1], 9.0, 1e-12) << settings;
        destroy(lmp);
    }
}

// neigh_modify exclude removes a pair's contact, the others stay
TEST(PairGranSuperellipsoid, neigh_modify_exclude)
{
    if (!have_styles()) GTEST_SKIP();
    auto forces = [](bool exclude) {
        LAMMPS *lmp = make_lammps();
        run(lmp,
            {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
             "comm_modify vel yes", "region box block 0 10 0 10 0 10", "create_box 2 box",
             "create_atoms 1 single 2.0 2.0 2.0", "create_atoms 2 single 2.9 2.0 2.0",
             "create_atoms 2 single 1.1 2.0 2.0", "set group all shape 1.0 1.0 1.0",
             "set group all block 3.0 3.0", "set group all mass 1.0", "group a id 1",
             "group b id 2", "pair_style granular/superellipsoid",
             "pair_coeff * * hooke 1000.0 0.0 tangential linear_history 500.0 0.0 0.5",
             exclude ? "neigh_modify exclude group a b" : "neigh_modify every 1", "run 0 post no"});
        PerAtom f = gather(lmp, "f");
        destroy(lmp);
        return f;
    };
    const PerAtom all = forces(false), excl = forces(true);
    EXPECT_GT(std::fabs(all.at(2)[0]), 10.0);
    EXPECT_EQ(excl.at(2)[0], 0.0);                   // 1-2 excluded
    EXPECT_NEAR(excl.at(3)[0], all.at(3)[0], 1e-12); // 1-3 untouched
    EXPECT_NEAR(excl.at(1)[0], -excl.at(3)[0], 1e-12);
}

// --------------------------------------------------------------------------
// restart: settings, coefficients and contact history survive
// --------------------------------------------------------------------------

TEST(PairGranSuperellipsoid, restart_continues_run)
{
    if (!have_styles()) GTEST_SKIP();
    // without velocity dependent forces (no damping) a restart is exact: the forces at the
    // restart step depend only on positions and the stored tangential history.
    // With damping, the restarted run's first force evaluation sees v(t) instead of
    // v(t - dt/2) (velocity Verlet), so trajectories differ at O(dt eta_n) relative.
    struct Case {
        const char *coeff;
        double tol;
    };
    const Case cases[] = {
        {"hooke 5000.0 0.0 tangential linear_history 2000.0 0.0 0.5", 1.0e-12},
        {COEFF_HOOKE, 1.0e-5},
    };
    for (const auto &cs : cases) {
        const std::string file = "pair_gse_restart.300.bin";
        LAMMPS *full           = make_lammps();
        run(full, dense_superellipsoids("on", "2.0 geometric", cs.coeff));
        // the reference run is not interrupted: the restart file is written during it
        run(full, {"restart 300 pair_gse_restart.*.bin", "run 600 post no"});

        LAMMPS *rst = make_lammps();
        run(rst,
            {"read_restart " + file, "comm_modify vel yes", "neighbor 0.3 bin",
             "neigh_modify every 1 delay 0 check yes", "timestep 0.0002", "fix 1 all nve/asphere"});
        // settings and coefficients restored
        ASSERT_STREQ(rst->force->pair_style, "granular/superellipsoid");
        run(rst, {"run 300 post no"});
        // the global cutoff was restored (the automatic one would be 1.64)
        EXPECT_DOUBLE_EQ(rst->force->pair->cutforce, 2.0);
        const double dx = max_diff(gather(full, "x"), gather(rst, "x"));
        const double dv = max_diff(gather(full, "v"), gather(rst, "v"));
        if (verbose) std::cout << "restart " << cs.coeff << ": dx " << dx << " dv " << dv << "\n";
        EXPECT_LT(dx, cs.tol);
        EXPECT_LT(dv, 100 * cs.tol);

        // and the history mattered: a run from the same restart but with history dropped differs
        LAMMPS *nohist = make_lammps();
        run(nohist,
            {"read_restart " + file, "comm_modify vel yes", "neighbor 0.3 bin",
             "neigh_modify every 1 delay 0 check yes", "timestep 0.0002", "fix 1 all nve/asphere",
             "write_data pair_gse_restart.data", "clear", "atom_style ellipsoid superellipsoid",
             "atom_modify map array", "comm_modify vel yes", "read_data pair_gse_restart.data",
             "pair_style granular/superellipsoid 2.0 geometric",
             std::string("pair_coeff * * ") + cs.coeff, "neighbor 0.3 bin",
             "neigh_modify every 1 delay 0 check yes", "timestep 0.0002", "fix 1 all nve/asphere",
             "run 300 post no"});
        EXPECT_GT(max_diff(gather(full, "x"), gather(nohist, "x")), 1.0e3 * cs.tol);
        destroy(full);
        destroy(rst);
        destroy(nohist);
        std::remove(file.c_str());
        std::remove("pair_gse_restart.600.bin");
        std::remove("pair_gse_restart.data");
    }
}

// --------------------------------------------------------------------------
// solver statistics printed at the end of a run
// --------------------------------------------------------------------------

// failed solves are counted and warned about by atom IDs, at most 10 warnings per run and
// rank, then one line says the rest are suppressed. Two frozen particles at the same place
// are a genuine failure: F_i = F_j everywhere, so no point has anti-parallel gradients.
TEST(PairGranSuperellipsoid, solver_warnings_rate_limited)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp, {"units lj",
              "atom_style ellipsoid superellipsoid",
              "atom_modify map array",
              "comm_modify vel yes",
              "boundary f f f",
              "region box block -5 5 -5 5 -5 5 units box",
              "create_box 1 box",
              "create_atoms 1 single 0.0 0.0 0.0 units box",
              "create_atoms 1 single 0.0 0.0 0.0 units box",
              "set type 1 mass 1.0",
              "set type 1 shape 1.0 0.8 0.6 block 4.0 4.0",
              "pair_style granular/superellipsoid",
              "pair_coeff * * hooke 1.0e5 200.0 tangential linear_history 5.0e4 0.0 0.3 damping "
              "mass_velocity",
              "fix 1 all freeze",
              "thermo_style custom step fmax"});
    const std::string out = run_capture(lmp, {"run 30"});
    destroy(lmp);
    std::smatch m;
    const std::regex stats("([0-9]+) midway solves, [0-9]+ contacts, [0-9.]+ mean Newton "
                           "iterations, ([0-9]+) not converged");
    ASSERT_TRUE(std::regex_search(out, m, stats));
    EXPECT_EQ(std::stoi(m[1]), 31);    // setup + 30 steps
    EXPECT_EQ(std::stoi(m[2]), 31);
    const std::regex warning("WARNING: Pair granular/superellipsoid: midway contact solve did not "
                             "converge for atoms 1 and 2 on step [0-9]+");
    const auto nwarn = std::distance(std::sregex_iterator(out.begin(), out.end(), warning),
                                     std::sregex_iterator());
    EXPECT_EQ(nwarn, 10);
    EXPECT_THAT(out, ::testing::HasSubstr("further warnings about unconverged contact solves are "
                               "suppressed"));
}

TEST(PairGranSuperellipsoid, solver_statistics)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run(lmp, dense_superellipsoids("on", "", COEFF_HOOKE));
    auto out = run_capture(lmp, {"run 50"});
    EXPECT_THAT(out, ContainsRegex("Pair granular/superellipsoid contact solver: [0-9]+ midway "
                                   "solves, [0-9]+ contacts, [0-9.]+ mean Newton iterations, 0 "
                                   "not converged"));
    destroy(lmp);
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
