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

// Every error of pair_style granular/superellipsoid, triggered and its message checked.

#include "atom.h"
#include "info.h"
#include "input.h"
#include "lammps.h"

#include "testing/core.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <mpi.h>
#include <string>

bool verbose = false;

namespace {

const char *const TANG = " tangential linear_history 500.0 1.0 0.5";

class PairGranSuperellipsoidErrors : public LAMMPSTest {
protected:
    void InitSystem() override
    {
        if (!info->has_style("pair", "granular/superellipsoid")) GTEST_SKIP();
        BEGIN_HIDE_OUTPUT();
        command("units lj");
        command("atom_style ellipsoid superellipsoid");
        command("comm_modify vel yes");
        command("region box block 0 6 0 6 0 6");
        command("create_box 2 box");
        command("create_atoms 1 single 1.0 1.0 1.0");
        command("create_atoms 2 single 1.8 1.0 1.0");
        command("set group all shape 1.0 0.8 0.6");
        command("set group all block 3.0 2.5");
        command("set group all mass 1.0");
        command("pair_style granular/superellipsoid");
        END_HIDE_OUTPUT();
    }

    void coeff_ok(const std::string &args)
    {
        BEGIN_HIDE_OUTPUT();
        command("pair_coeff " + args);
        END_HIDE_OUTPUT();
    }

    // the system anew from a data file of two particles whose second has the Ellipsoids line
    // "2 <second>" (what `set` refuses, a data file does not check), with the pair style
    void two_from_data(const std::string &data, const std::string &second)
    {
        {
            std::ofstream out(data);
            out << "LAMMPS data file\n\n2 atoms\n2 ellipsoids\n1 atom types\n\n"
                   "0 6 xlo xhi\n0 6 ylo yhi\n0 6 zlo zhi\n\n"
                   "Atoms # ellipsoid\n\n1 1 1 1.0 1.0 1.0 1.0\n2 1 1 1.0 3.0 1.0 1.0\n\n"
                   "Ellipsoids\n\n1 1.0 0.8 0.6 1 0 0 0 3.0 2.5\n2 "
                << second << "\n";
        }
        BEGIN_HIDE_OUTPUT();
        command("clear");
        command("atom_style ellipsoid superellipsoid");
        command("comm_modify vel yes");
        command("read_data " + data);
        command("pair_style granular/superellipsoid");
        command(std::string("pair_coeff * * hooke 1000.0 5.0") + TANG);
        END_HIDE_OUTPUT();
    }
};

TEST_F(PairGranSuperellipsoidErrors, settings)
{
    TEST_FAILURE(".*ERROR: Unknown pair_style granular/superellipsoid keyword: foo.*",
                 command("pair_style granular/superellipsoid foo"););
    TEST_FAILURE(".*ERROR: Unknown pair_style granular/superellipsoid keyword: 2.0.*",
                 command("pair_style granular/superellipsoid geometric 2.0"););
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid cutoff must be > 0, not -1.0.*",
                 command("pair_style granular/superellipsoid -1.0"););
    // all keywords, in any order after the cutoff
    BEGIN_HIDE_OUTPUT();
    command("pair_style granular/superellipsoid 3.0 geometric curvature_gaussian no_bounding_box");
    END_HIDE_OUTPUT();
}

TEST_F(PairGranSuperellipsoidErrors, coeff)
{
    TEST_FAILURE(".*ERROR: Illegal pair_coeff granular/superellipsoid command: missing argument.*",
                 command("pair_coeff * *"););
    TEST_FAILURE(".*ERROR: Unknown pair_coeff granular/superellipsoid normal model foo: "
                 "expected hooke, hertz, hertz/material, dmt, jkr.*",
                 command("pair_coeff * * foo 1.0 1.0"););
    TEST_FAILURE(".*ERROR: Illegal pair_coeff granular/superellipsoid hooke command: missing "
                 "argument.*",
                 command("pair_coeff * * hooke 1000.0"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid kn must be >= 0, not -1.*",
                 command(std::string("pair_coeff * * hooke -1 1.0") + TANG););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid eta_n0 must be >= 0, not -2.*",
                 command(std::string("pair_coeff * * hertz 1 -2") + TANG););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: the normal model hooke takes 2 "
                 "coefficients \\(kn eta_n0\\), not 'xx'.*",
                 command(std::string("pair_coeff * * hooke xx 1.0") + TANG););
    TEST_FAILURE(".*ERROR: Unknown pair_coeff granular/superellipsoid tangential model foo: "
                 "expected linear_nohistory, linear_history, linear_history_classic, "
                 "mindlin_classic, mindlin, mindlin/force, mindlin_rescale, "
                 "mindlin_rescale/force.*",
                 command("pair_coeff * * hooke 1.0 1.0 tangential foo 1 1 1"););
    TEST_FAILURE(".*ERROR: Illegal pair_coeff granular/superellipsoid linear_history command: "
                 "missing argument.*",
                 command("pair_coeff * * hooke 1.0 1.0 tangential linear_history 1 1"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid kt must be >= 0, not -5.*",
                 command("pair_coeff * * hooke 1.0 1.0 tangential linear_history -5 1 1"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid x_gamma_t must be >= 0.*",
                 command("pair_coeff * * hooke 1.0 1.0 tangential classic 5 -1 1"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid mu must be >= 0.*",
                 command("pair_coeff * * hooke 1.0 1.0 tangential classic 5 1 -1"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: kt must be > 0 when mu > 0.*",
                 command("pair_coeff * * hooke 1.0 1.0 tangential linear_history 0 1 0.5"););
    TEST_FAILURE(".*ERROR: Unknown pair_coeff granular/superellipsoid damping model foo: "
                 "expected velocity, mass_velocity, viscoelastic, tsuji, coeff_restitution.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0 damping foo") + TANG););
    TEST_FAILURE(".*ERROR: Illegal pair_coeff granular/superellipsoid damping command: missing "
                 "argument.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG + " damping"););
    TEST_FAILURE(".*ERROR: Illegal pair_coeff granular/superellipsoid cutoff command: missing "
                 "argument.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG + " cutoff"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid cutoff must be > 0, not 0.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG + " cutoff 0"););
    TEST_FAILURE(".*ERROR: Unknown pair_coeff granular/superellipsoid keyword: rollin.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG + " rollin sds"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid requires a tangential model.*",
                 command("pair_coeff 1 2 hooke 1.0 1.0 damping mass_velocity"););
    TEST_FAILURE(".*ERROR: Numeric index 3 is out of bounds \\(1-2\\).*",
                 command(std::string("pair_coeff 3 3 hooke 1.0 1.0") + TANG););
    // every keyword anywhere after the normal model
    coeff_ok("* * hooke 1.0 1.0 limit_damping cutoff 2.5 damping mass_velocity tangential "
             "classic 1.0 0.5 0.2");
    coeff_ok("* * hertz 1.0 1.0 damping viscoelastic tangential linear_history 1.0 0.5 0.2");
    coeff_ok("* * hertz/material 1e5 0.5 0.3 tangential mindlin NULL 1.0 0.4 rolling sds 100 10 "
             "0.1 twisting marshall damping tsuji");
}

// the models of pair granular that cannot be computed for superellipsoids, and ranges
// LAMMPS' own sub-models do not check
TEST_F(PairGranSuperellipsoidErrors, models_refused)
{
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: the normal model mdr is not "
                 "supported for superellipsoids: its geometry \\(growing apparent radius, "
                 "intersection volumes\\) is defined for spheres.*",
                 command("pair_coeff * * mdr 1e5 0.3 1e3 0.1 0.5 0.5" + std::string(TANG)););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: synchronized_verlet is not "
                 "supported for superellipsoids.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG +
                         " synchronized_verlet"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid hertz/material poisson must be > "
                 "-1 and <= 0.5, not 0.7.*",
                 command(std::string("pair_coeff * * hertz/material 1e5 0.3 0.7") + TANG););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: with damping coeff_restitution "
                 "the normal model's damping coefficient is the coefficient of restitution, it "
                 "must be in \\(0, 1\\], not 1.5.*",
                 command(std::string("pair_coeff * * hertz 1e5 1.5 damping coeff_restitution") +
                         TANG););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: k_roll must be > 0 when mu_roll "
                 "> 0.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG +
                         " rolling sds 0 1 0.1"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid mu_roll must be >= 0, not -0.1.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG +
                         " rolling sds 1 1 -0.1"););
    // a zero stiffness with damping but no friction: the Coulomb limit 0 is exceeded at once
    // and the rescale divides by the stiffness (NaN on the next step)
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: kt must be > 0 when x_gamma_t > "
                 "0.*",
                 command("pair_coeff * * hooke 1.0 1.0 tangential linear_history 0 0.5 0"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: k_roll must be > 0 when "
                 "gamma_roll > 0.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG +
                         " rolling sds 0 1 0"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: k_twist must be > 0 when "
                 "gamma_twist > 0.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG +
                         " twisting sds 0 1 0"););
    // twisting marshall divides by the tangential stiffness: linear_nohistory has none
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid: twisting marshall takes its "
                 "stiffness kt a\\^2/2 from the tangential model, linear_nohistory has none.*",
                 command("pair_coeff * * hertz 1.0 1.0 tangential linear_nohistory 1.0 0.4 "
                         "twisting marshall"););
    coeff_ok("* * hertz 1.0 1.0 tangential linear_nohistory 0.0 0.0 twisting marshall");
    coeff_ok("* * hooke 1.0 1.0 tangential linear_history 0 0 0 rolling sds 0 0 0 twisting sds "
             "0 0 0");
}

// heat conduction needs the per-atom temperature and heat flow
TEST_F(PairGranSuperellipsoidErrors, heat_needs_temperature)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG + " heat radius 1.0");
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid: heat conduction needs the per-atom "
                 "temperature and heatflow properties \\(fix property/atom temperature "
                 "heatflow.*",
                 command("run 0 post no"););
}

TEST_F(PairGranSuperellipsoidErrors, mixing)
{
    coeff_ok(std::string("1 1 hooke 1000.0 5.0") + TANG);
    coeff_ok(std::string("2 2 hertz 1000.0 5.0") + TANG);
    TEST_FAILURE(".*ERROR: Pair granular/superellipsoid: types 1 and 2 use different model forms "
                 "\\(hooke viscoelastic linear_history vs hertz viscoelastic linear_history\\), "
                 "cannot mix; set pair_coeff 1 2 explicitly.*",
                 command("run 0 post no"););
    coeff_ok(std::string("2 2 hooke 1000.0 5.0 damping mass_velocity") + TANG);
    TEST_FAILURE(".*ERROR: Pair granular/superellipsoid: types 1 and 2 use different model forms.*",
                 command("run 0 post no"););
    coeff_ok(std::string("1 2 hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("run 0 post no");
    END_HIDE_OUTPUT();
}

TEST_F(PairGranSuperellipsoidErrors, history_layout)
{
    // the history has the same layout with and without the box test: no_bounding_box may
    // change between runs of one pair style instance
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("run 0 post no");
    command("pair_style granular/superellipsoid no_bounding_box");
    command("run 0 post no");
    END_HIDE_OUTPUT();

    // a restart file of another layout (another version): the size of the contact protocol's
    // cache, after the style name, the cutoff and three flags, patched
    const std::string file = "gse_errors_layout.restart";
    BEGIN_HIDE_OUTPUT();
    command("write_restart " + file);
    END_HIDE_OUTPUT();
    std::string bytes;
    {
        std::ifstream in(file, std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::string style("granular/superellipsoid");
    const auto at = bytes.find(style + '\0');
    ASSERT_NE(at, std::string::npos);
    const size_t offset = at + style.size() + 1 + sizeof(double) + 3 * sizeof(int);
    int layout          = 0;
    std::memcpy(&layout, &bytes[offset], sizeof(int));
    ASSERT_EQ(layout, 12);
    layout = 13;
    std::memcpy(&bytes[offset], &layout, sizeof(int));
    {
        std::ofstream out(file, std::ios::binary);
        out << bytes;
    }
    BEGIN_HIDE_OUTPUT();
    command("clear");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid: the restart file was written by "
                 "another version of this pair style, with a contact cache of 13 values per "
                 "pair; this version uses 12.*",
                 command("read_restart " + file););
    std::remove(file.c_str());
}

TEST_F(PairGranSuperellipsoidErrors, ghost_velocity)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("comm_modify vel no");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid requires ghost atoms store "
                 "velocity: use comm_modify vel yes.*",
                 command("run 0 post no"););
}

TEST_F(PairGranSuperellipsoidErrors, not_superellipsoid)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("create_atoms 1 single 4.0 4.0 4.0"); // atom 3, no shape
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid requires every particle to be a "
                 "superellipsoid with positive shape and blockiness n1, n2 >= 2 \\(init\\): 1 "
                 "particle\\(s\\) violate it, first atom ID 3.*",
                 command("run 0 post no"););
}

TEST_F(PairGranSuperellipsoidErrors, blockiness)
{
    // "set block" refuses n < 2, a data file does not
    const std::string data = "pair_gse_errors.data";
    two_from_data(data, "1.0 0.8 0.6 1 0 0 0 1.5 2.0");
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid requires every particle to be a "
                 "superellipsoid with positive shape and blockiness n1, n2 >= 2 \\(init\\): 1 "
                 "particle\\(s\\) violate it, first atom ID 2 with half axes 0.5 0.4 0.3 and "
                 "block 1.5 2.*",
                 command("run 0 post no"););
    std::remove(data.c_str());
}

// hostile QA D10: a data file's quaternion 0 0 0 0 (LAMMPS normalises it to NaN) gave NaN
// forces at the first contact with only "not converged" warnings
TEST_F(PairGranSuperellipsoidErrors, zero_quaternion)
{
    const std::string data = "pair_gse_zeroquat.data";
    two_from_data(data, "1.0 0.8 0.6 0 0 0 0 3.0 2.5");
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid requires every particle's "
                 "orientation to be a unit quaternion \\(init\\): 1 particle\\(s\\) without one, "
                 "first atom ID 2.*",
                 command("run 0 post no"););
    std::remove(data.c_str());
}

TEST_F(PairGranSuperellipsoidErrors, blockiness_too_large)
{
    // the contact solver supports 2 <= n1, n2 <= MAX_BLOCKINESS = 100: 100 runs, beyond is
    // refused at init
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("set group all block 100 100");
    command("run 0 post no");
    command("set atom 2 block 150 3");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid supports blockiness 2 <= n1, n2 <= "
                 "100 \\(init\\): 1 particle\\(s\\) beyond it, first atom ID 2 with block 150 3.*",
                 command("run 0 post no"););
}

TEST_F(PairGranSuperellipsoidErrors, aspect_too_large)
{
    // the contact solver supports aspect ratios up to MAX_ASPECT = 100 (issue 15, hostile D3):
    // 100 runs, beyond is refused at init
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("set atom 2 shape 1.5625 0.015625 0.015625");    // half axes 0.78125, 1/128: 100
    command("run 0 post no");
    command("set atom 2 shape 1.5625 0.015625 0.015");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid supports aspect ratios \\(largest "
                 "over smallest half axis\\) up to 100 \\(init\\): 1 particle\\(s\\) beyond "
                 "it, first atom ID 2; for a floor or a wall use fix wall/gran/superellipsoid.*",
                 command("run 0 post no"););
}

TEST_F(PairGranSuperellipsoidErrors, elongated_size_ratio)
{
    // a particle of aspect ratio above 10 only against particles at most 3 times larger
    // (largest half axes; issue 15, hostile z02: 100:1 needles on a floor plate 4 times longer)
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("set atom 1 shape 1.5625 1.5625 1.5625");    // half axes 0.78125
    command("set atom 2 shape 0.625 0.05 0.05");         // aspect 12.5, 0.78125 / 0.3125 = 2.5
    command("run 0 post no");
    command("set atom 2 shape 0.5 0.04 0.04");    // 3.125 times smaller
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid supports particles of aspect ratio "
                 "above 10 only against particles at most 3 times larger \\(largest half "
                 "axes\\) \\(init\\): atom type 2 has aspect ratios up to 12.5 and largest half "
                 "axes down to 0.25, atom types 1 and 2 up to 0.78125; for a floor or a wall use "
                 "fix wall/gran/superellipsoid.*",
                 command("run 0 post no"););
    // pairs that never meet are not checked: excluded, or both frozen; an elongated particle
    // larger than the other is fine (a 100:1 plate and a particle 7.8 times smaller)
    BEGIN_HIDE_OUTPUT();
    command("neigh_modify exclude type 1 2");
    command("run 0 post no");
    command("neigh_modify exclude none");
    command("fix fr all freeze");
    command("run 0 post no");
    command("unfix fr");
    command("set atom 1 shape 1.5625 1.5625 0.015625");
    command("set atom 2 shape 0.2 0.2 0.2");
    command("run 0 post no");
    END_HIDE_OUTPUT();
}

TEST_F(PairGranSuperellipsoidErrors, blockiness_too_large_later)
{
    // a particle made blockier than 100 during a run: caught at the next reneighboring
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("set group all block 4 100");
    command("neigh_modify every 1 delay 0 check no");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid supports blockiness 2 <= n1, n2 <= "
                 "100 \\(run\\): 1 particle\\(s\\) beyond it, first atom ID 1 with block 4 "
                 "100.5.*",
                 command("run 4 pre no post no every 2 \"set atom 1 block 4 100.5\""););
}

TEST_F(PairGranSuperellipsoidErrors, arriving_later)
{
    // fix deposit adds an atom without shape during the run: caught at the next reneighboring
    if (!info->has_style("fix", "deposit")) GTEST_SKIP();
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("region top block 3 5 3 5 3 5");
    command("fix 1 all nve/asphere");
    command("fix 2 all deposit 1 1 5 4711 region top");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid requires every particle to be a "
                 "superellipsoid with positive shape and blockiness n1, n2 >= 2 \\(run\\): 1 "
                 "particle\\(s\\) violate it, first atom ID 3.*",
                 command("run 10 post no"););
}

// issue 15, defect 2: a cutoff below the sum of the bounding radii let particles pass through
// each other without a message (kinetic energy 1.0 -> 2.7)
TEST_F(PairGranSuperellipsoidErrors, cutoff_too_small)
{
    BEGIN_HIDE_OUTPUT();
    command("pair_style granular/superellipsoid 0.5");
    command(std::string("pair_coeff * * hooke 1000.0 5.0") + TANG);
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid: the cutoff 0.5 of atom types 1 and "
                 "1 is smaller than the sum [0-9.]+ of the largest bounding radii of their "
                 "particles, so touching pairs would be missed and pass through each other; use "
                 "a cutoff of at least [0-9.]+ \\(pair_style or pair_coeff cutoff\\).*",
                 command("run 0 post no"););
    BEGIN_HIDE_OUTPUT();
    command("pair_style granular/superellipsoid");
    command(std::string("pair_coeff * * hooke 1000.0 5.0") + TANG);
    command(std::string("pair_coeff 1 2 hooke 1000.0 5.0") + TANG + " cutoff 0.2");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid: the cutoff 0.2 of atom types 1 and "
                 "2 is smaller than the sum.*",
                 command("run 0 post no"););
    // exactly the sum of the bounding radii is enough
    BEGIN_HIDE_OUTPUT();
    command(fmt::format("pair_style granular/superellipsoid {:.17g}", 2.0 * lmp->atom->radius[0]));
    command(std::string("pair_coeff * * hooke 1000.0 5.0") + TANG);
    command("run 0 post no");
    END_HIDE_OUTPUT();
}

// issue 15, defect 3: particles touching their own periodic images gained energy (0.5 J ->
// 1448 J), and pairs touching directly and through an image mixed their histories (fix
// neigh/history keys histories by atom ID): both refused where they happen
TEST_F(PairGranSuperellipsoidErrors, box_too_small)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    // the atoms 0.8 apart along x (half axes 0.5 along x) touch directly and, in a box 1.6
    // wide, through an image
    BEGIN_HIDE_OUTPUT();
    command("change_box all x final 0 1.6 units box");
    command("set atom 1 x 0.4");
    command("set atom 2 x 1.2");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR on proc 0: Pair style granular/superellipsoid: atoms 1 and 2 touch "
                 "directly and through a periodic image at once \\(periodic shift -?1.6 0 0\\): "
                 "the periodic box is too small for these particles.*",
                 command("run 0 post no"););
    // not periodic along x: fine
    BEGIN_HIDE_OUTPUT();
    command("change_box all boundary f p p");
    command("run 0 post no");
    END_HIDE_OUTPUT();
    // bounding spheres overlapping through the image, the particles not touching: fine
    BEGIN_HIDE_OUTPUT();
    command("change_box all boundary p p p");
    command("set atom 1 x 0.55");
    command("set atom 2 x 1.05");
    command("change_box all x final 0 1.55 units box");
    command("run 0 post no");
    END_HIDE_OUTPUT();
    // a single particle in a box narrower than its width touches its own image
    BEGIN_HIDE_OUTPUT();
    command("delete_atoms group all");
    command("create_atoms 1 single 1.0 0.3 1.0");
    command("set group all shape 1.0 0.8 0.6");
    command("set group all block 3.0 2.5");
    command("set group all mass 1.0");
    command("change_box all x final 0 6 y final 0 0.7 units box");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR on proc 0: Pair style granular/superellipsoid: atom [0-9]+ touches its own "
                 "periodic image \\(bounding radius [0-9.]+\\): the periodic box is too small "
                 "for this particle.*",
                 command("run 0 post no"););
}

// the box shrinking during a run is caught when the neighbor lists are rebuilt
TEST_F(PairGranSuperellipsoidErrors, box_shrinks_in_run)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("fix 1 all nve/asphere");
    command("fix 2 all deform 1 y final 0 0.7 units box");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR on proc 0: Pair style granular/superellipsoid: atom [12] touches its "
                 "own periodic image.*",
                 command("run 1000 post no"););
}

// issue 15, defect 4: pair_write wrote a table of zeros
TEST_F(PairGranSuperellipsoidErrors, pair_write)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid does not support pair_write: its "
                 "forces depend on the shapes, orientations and contact history of two "
                 "particles, not on their distance alone.*",
                 command("pair_write 1 1 100 r 0.1 1.0 pair_gse_write.table GSE"););
    std::remove("pair_gse_write.table");
}

// hostile-user findings: a Young's modulus of zero (dmt gave NaN, jkr an infinite cutoff)
TEST_F(PairGranSuperellipsoidErrors, material_modulus_zero)
{
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid dmt E must be > 0, not 0.*",
                 command("pair_coeff * * dmt 0 10 0.3 0.05 tangential mindlin NULL 1.0 0.5"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid jkr E must be > 0, not 0.*",
                 command("pair_coeff * * jkr 0 10 0.3 0.05 tangential mindlin NULL 1.0 0.5"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid hertz/material E must be > 0, not "
                 "-1.*",
                 command(std::string("pair_coeff * * hertz/material -1 10 0.3") + TANG););
}

// hostile-user finding: other models between runs need another history size; the same style
// given again keeps its instance (and its fix neigh/history): a warning, the histories start
// afresh, and the run goes on
TEST_F(PairGranSuperellipsoidErrors, models_with_another_history_between_runs)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("run 0 post no");
    command("pair_style granular/superellipsoid");
    command(std::string("pair_coeff * * hooke 1000.0 5.0") + TANG + " rolling sds 100 1 0.1");
    END_HIDE_OUTPUT();
    ::testing::internal::CaptureStdout();
    command("run 0 post no");
    const std::string out = ::testing::internal::GetCapturedStdout();
    EXPECT_THAT(out, ::testing::ContainsRegex(
                         "WARNING: Pair style granular/superellipsoid: the models of pair_coeff "
                         "need another contact history \\(18 values per pair\\) than those of "
                         "the earlier runs \\(15\\): every contact starts afresh"));
    EXPECT_THAT(out, ::testing::ContainsRegex("Pair granular/superellipsoid contact solver"));
}

// hostile-user finding (helper-16): after read_restart, models with another history layout
// ran on with histories that fix neigh/history had restored with the layout they were written
// with (misread); now an error. The same models, or others with the same layout, continue
TEST_F(PairGranSuperellipsoidErrors, restart_with_models_of_another_history)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    const std::string file = "gse_errors_models.restart";
    BEGIN_HIDE_OUTPUT();
    command("fix 1 all nve/asphere");
    command("run 10 post no");
    command("write_restart " + file);
    END_HIDE_OUTPUT();

    auto restart = [&](const std::string &coeff) {
        BEGIN_HIDE_OUTPUT();
        command("clear");
        command("read_restart " + file);
        command("comm_modify vel yes");
        command("fix 1 all nve/asphere");
        if (!coeff.empty()) command("pair_coeff " + coeff);
        END_HIDE_OUTPUT();
    };
    for (const std::string &coeff :
         {std::string("* * hooke 1000.0 5.0") + TANG + " rolling sds 100 1 0.1",
          std::string("* * hooke 1000.0 5.0 tangential mindlin_rescale 500.0 1.0 0.5"),
          std::string("* * hooke 1000.0 5.0 tangential linear_nohistory 1.0 0.5")}) {
        restart(coeff);
        TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid: the models of pair_coeff "
                     "need another contact history \\([0-9]+ values per pair\\) than those "
                     "of the restart file \\(15\\), whose contacts cannot be continued with "
                     "them.*",
                     command("run 0 post no"););
    }
    // the same layout: the restart's models, other coefficients, another damping
    for (const std::string &coeff :
         {std::string(""), std::string("* * hertz 2000.0 10.0") + TANG,
          std::string("* * hooke 1000.0 5.0 damping velocity") + TANG}) {
        restart(coeff);
        BEGIN_HIDE_OUTPUT();
        command("run 10 post no");
        END_HIDE_OUTPUT();
    }
    std::remove(file.c_str());
}

TEST_F(PairGranSuperellipsoidErrors, atom_style)
{
    for (const char *style : {"sphere", "ellipsoid"}) {
        BEGIN_HIDE_OUTPUT();
        command("clear");
        command(std::string("atom_style ") + style);
        command("comm_modify vel yes");
        command("region box block 0 6 0 6 0 6");
        command("create_box 1 box");
        command("create_atoms 1 single 1.0 1.0 1.0");
        command("pair_style granular/superellipsoid");
        command(std::string("pair_coeff * * hooke 1000.0 5.0") + TANG);
        END_HIDE_OUTPUT();
        TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid requires atom_style ellipsoid "
                     "superellipsoid.*",
                     command("run 0 post no"););
    }
}

TEST_F(PairGranSuperellipsoidErrors, respa)
{
    coeff_ok(std::string("* * hooke 1000.0 5.0") + TANG);
    BEGIN_HIDE_OUTPUT();
    command("run_style respa 2 2 inner 1 1.0 1.5 outer 2");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style does not support rRESPA inner/middle/outer.*",
                 command("run 0 post no"););
    // the pair keyword is fine
    BEGIN_HIDE_OUTPUT();
    command("run_style respa 2 2 pair 2");
    command("run 0 post no");
    END_HIDE_OUTPUT();
}

} // namespace

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleMock(&argc, argv);
    if ((argc > 1) && (strcmp(argv[1], "-v") == 0)) verbose = true;
    int rv = RUN_ALL_TESTS();
    MPI_Finalize();
    return rv;
}
