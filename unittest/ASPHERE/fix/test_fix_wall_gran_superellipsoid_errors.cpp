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

// Every error of fix wall/gran/superellipsoid and wall/gran/region/superellipsoid, triggered
// and its message checked.

#include "info.h"
#include "input.h"
#include "lammps.h"

#include "testing/core.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cstring>
#include <mpi.h>
#include <string>

bool verbose = false;

namespace {

const char *const MODEL = " hooke 1000.0 10.0 tangential linear_history 500.0 0.5 0.5";

class FixWallGranSuperellipsoidErrors : public LAMMPSTest {
protected:
    void InitSystem() override
    {
        if (!info->has_style("fix", "wall/gran/superellipsoid")) GTEST_SKIP();
        BEGIN_HIDE_OUTPUT();
        command("units lj");
        command("atom_style ellipsoid superellipsoid");
        command("boundary p p f");
        command("region box block 0 6 0 6 0 6");
        command("create_box 1 box");
        command("create_atoms 1 single 1.0 1.0 1.0");
        command("create_atoms 1 single 3.0 3.0 3.0");
        command("set group all shape 1.0 0.8 0.6");
        command("set group all block 3.0 2.5");
        command("set group all mass 1.0");
        command("region ball sphere 3 3 3 2.9 side in units box");
        END_HIDE_OUTPUT();
    }
    void fix(const std::string &args) { command("fix w all wall/gran/superellipsoid" + args); }
    void region_fix(const std::string &args)
    {
        command("fix w all wall/gran/region/superellipsoid" + args);
    }
};

TEST_F(FixWallGranSuperellipsoidErrors, syntax)
{
    TEST_FAILURE(".*ERROR: Illegal fix wall/gran/superellipsoid command: missing argument.*",
                 command("fix w all wall/gran/superellipsoid"););
    // fix wall/gran's classic syntax
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid takes the granular model syntax of "
                 "pair_coeff granular/superellipsoid.*not fix wall/gran's classic 'hooke Kn Kt.*",
                 fix(" hooke 2000.0 NULL 50.0 NULL 0.5 1 zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid takes the granular model syntax.*"
                 "classic 'hertz/history Kn.*",
                 fix(" hertz/history 2000.0 NULL 50.0 NULL 0.5 1 zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid takes the granular model syntax.*",
                 fix(" hooke/history 2000.0 NULL 50.0 NULL 0.5 1 zplane 0.0 NULL"););
    // the wall
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: missing the wall \\(xplane, yplane or "
                 "zplane lo hi\\) after the model.*",
                 fix(MODEL););
    TEST_FAILURE(".*ERROR: Unknown fix wall/gran/superellipsoid keyword or wall style foo.*",
                 fix(std::string(MODEL) + " foo 0 1"););
    TEST_FAILURE(".*ERROR: Illegal fix wall/gran/superellipsoid zplane command: missing "
                 "argument.*",
                 fix(std::string(MODEL) + " zplane 0.0"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: zplane NULL NULL defines no wall.*",
                 fix(std::string(MODEL) + " zplane NULL NULL"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: zplane lo 4 must be below hi 1.*",
                 fix(std::string(MODEL) + " zplane 4.0 1.0"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: walls of a region are fix "
                 "wall/gran/region/superellipsoid.*",
                 fix(std::string(MODEL) + " region ball"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: cannot use a wall in the periodic "
                 "dimension x.*",
                 fix(std::string(MODEL) + " xplane 0.0 NULL"););
    // keywords
    TEST_FAILURE(".*ERROR: Unknown fix wall/gran/superellipsoid keyword foo.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL foo"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: cannot wiggle and shear at once.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL wiggle z 0.1 1.0 shear x 1.0"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: the shear direction z must lie in the "
                 "wall plane.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL shear z 1.0"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: wiggle period must be > 0, not 0.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL wiggle z 0.1 0"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: expected dimension x, y or z, not w.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL wiggle w 0.1 1.0"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: a heat model needs the wall "
                 "temperature \\(keyword temperature\\).*",
                 fix(std::string(MODEL) + " heat radius 1.0 zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: keyword temperature needs a heat "
                 "model.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL temperature 300.0"););
    // a model keyword after the wall
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: the model keyword damping must come "
                 "before the wall.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL damping velocity"););
    // a keyword given twice (the last would silently win), a negative absolute temperature
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: keyword contacts is given twice.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL contacts contacts"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: keyword wiggle is given twice.*",
                 fix(std::string(MODEL) + " zplane 0.0 NULL wiggle z 0.1 1.0 wiggle z 0.2 1.0"););
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: the wall temperature is absolute, it "
                 "must be >= 0, not -5.*",
                 fix(std::string(MODEL) + " heat radius 1.0 zplane 0.0 NULL temperature -5"););
    // accepted: the optional word granular, every keyword
    BEGIN_HIDE_OUTPUT();
    fix(std::string(" granular") + MODEL +
        " zplane 0.0 5.0 wiggle x 0.1 1.0 contacts curvature_gaussian");
    END_HIDE_OUTPUT();
}

// the model's errors are those of pair_coeff granular/superellipsoid, named after the fix
TEST_F(FixWallGranSuperellipsoidErrors, model)
{
    TEST_FAILURE(".*ERROR: Fix wall/gran/superellipsoid requires a tangential model: add "
                 "'tangential linear_history kt x_gamma_t mu'.*",
                 fix(" hooke 1000.0 10.0 zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: Unknown fix wall/gran/superellipsoid normal model foo: expected "
                 "hooke, hertz, hertz/material, dmt, jkr.*",
                 fix(" foo 1.0 1.0 zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: Fix wall/gran/superellipsoid kn must be >= 0, not -1.*",
                 fix(" hooke -1 1.0 tangential linear_history 1 1 1 zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: Fix wall/gran/superellipsoid: the normal model mdr is not supported "
                 "for superellipsoids.*",
                 fix(" mdr 1 1 1 1 1 1 tangential linear_history 1 1 1 zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: Fix wall/gran/superellipsoid: synchronized_verlet is not "
                 "supported.*",
                 fix(std::string(MODEL) + " synchronized_verlet zplane 0.0 NULL"););
    // too few coefficients: the sub-model that is short, and what it takes
    TEST_FAILURE(".*ERROR: Fix wall/gran/superellipsoid: the rolling model sds takes 3 "
                 "coefficients \\(k_roll gamma_roll mu_roll\\), not 'zplane'.*",
                 fix(std::string(MODEL) + " rolling sds 1.0 0.5 zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: Fix wall/gran/superellipsoid: the tangential model linear_history "
                 "takes 3 coefficients \\(kt x_gamma_t mu\\), not 'zplane'.*",
                 fix(" hooke 1000.0 1.0 tangential linear_history 1 1 zplane 0.0 NULL"););
    // a pair_coeff keyword that is not the fix's
    TEST_FAILURE(".*ERROR: Unknown fix wall/gran/superellipsoid keyword or wall style cutoff.*",
                 fix(std::string(MODEL) + " cutoff 2.0 zplane 0.0 NULL"););
}

TEST_F(FixWallGranSuperellipsoidErrors, region)
{
    TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid: region nowhere does not exist.*",
                 region_fix(std::string(MODEL) + " region nowhere"););
    TEST_FAILURE(".*ERROR: Unknown fix wall/gran/region/superellipsoid keyword zplane: expected "
                 "'region ID' after the model.*",
                 region_fix(std::string(MODEL) + " zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid has no keyword wiggle: move or "
                 "rotate the region instead.*",
                 region_fix(std::string(MODEL) + " region ball wiggle z 0.1 1.0"););
    TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid has no keyword shear.*",
                 region_fix(std::string(MODEL) + " region ball shear x 1.0"););
    // a rotating sub-region of a union or intersect (LAMMPS' union and intersect mishandle
    // it): refused at the run, also nested
    BEGIN_HIDE_OUTPUT();
    command("variable theta equal 0.1*time");
    command("region spin cylinder z 3 3 2.5 0.5 5.5 side in rotate v_theta 3 3 3 0 0 1 "
            "units box");
    command("region pair intersect 2 ball spin");
    command("region nest union 2 pair box");
    region_fix(std::string(MODEL) + " region pair");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid: region pair is a union or "
                 "intersect of the rotating region spin: LAMMPS' union and intersect regions do "
                 "not report the surface of a rotating sub-region correctly.*",
                 command("run 0 post no"););
    BEGIN_HIDE_OUTPUT();
    command("unfix w");
    region_fix(std::string(MODEL) + " region nest");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid: region nest is a union or "
                 "intersect of the rotating region spin.*",
                 command("run 0 post no"););
    BEGIN_HIDE_OUTPUT();
    command("unfix w");
    for (const char *id : {"nest", "pair", "spin"}) command(std::string("region ") + id + " delete");
    END_HIDE_OUTPUT();
    // the region deleted before the run
    BEGIN_HIDE_OUTPUT();
    region_fix(std::string(MODEL) + " region ball contacts");
    command("region ball delete");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid: region ball does not exist.*",
                 command("run 0 post no"););
    // LAMMPS' ellipsoid region leaves the curvature radius of its contacts unset (helper-28: a
    // flat or curved face by chance), itself or in a union, also where the region is replaced
    // by one between runs
    BEGIN_HIDE_OUTPUT();
    command("unfix w");
    command("region egg ellipsoid 3 3 3 2.9 2.5 2.0 side in units box");
    command("region both union 2 egg box");
    END_HIDE_OUTPUT();
    for (const char *id : {"egg", "both"})
        TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid: region egg is an ellipsoid, "
                     "whose surface LAMMPS' region reports without its curvature.*",
                     region_fix(std::string(MODEL) + " region " + id););
    BEGIN_HIDE_OUTPUT();
    command("region ball sphere 3 3 3 2.9 side in units box");
    region_fix(std::string(MODEL) + " region ball");
    command("run 0 post no");
    command("region ball delete");
    command("region ball ellipsoid 3 3 3 2.9 2.5 2.0 side in units box");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid: region ball is an ellipsoid.*",
                 command("run 0 post no"););
    // every face open: no surface (helper-32: a sphere on the axis of such a cylinder met its
    // open cap as a plane, energy 0.65 to 3114), itself or in a union
    BEGIN_HIDE_OUTPUT();
    command("unfix w");
    command("region void cylinder z 3 3 2 0 6 side in open 1 open 2 open 3 units box");
    command("region hollow block 0 6 0 6 0 6 side in open 1 open 2 open 3 open 4 open 5 open 6 "
            "units box");
    command("region some union 2 void box");
    END_HIDE_OUTPUT();
    for (const char *id : {"void", "some"})
        TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid: every face of region void "
                     "is open: it has no surface to be a wall.*",
                     region_fix(std::string(MODEL) + " region " + id););
    TEST_FAILURE(".*ERROR: fix wall/gran/region/superellipsoid: every face of region hollow is "
                 "open.*",
                 region_fix(std::string(MODEL) + " region hollow"););
}

// particles: the atom style, the group's shapes
TEST_F(FixWallGranSuperellipsoidErrors, particles)
{
    BEGIN_HIDE_OUTPUT();
    command("create_atoms 1 single 5.0 5.0 5.0"); // no shape: not a superellipsoid
    fix(std::string(MODEL) + " zplane 0.0 NULL");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid requires every particle of group all to "
                 "be a superellipsoid with positive shape and blockiness n1, n2 >= 2: 1 "
                 "particle\\(s\\) violate it, first atom ID 3.*",
                 command("run 0 post no"););
    BEGIN_HIDE_OUTPUT();
    command("fix heat all wall/gran/superellipsoid" + std::string(MODEL) +
            " heat radius 1.0 zplane 0.0 NULL temperature 1.0");
    command("set atom 3 shape 1 1 1");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid: heat conduction needs the per-atom "
                 "temperature and heatflow properties.*",
                 command("run 0 post no"););
}

// blockiness beyond the contact solver's range (SuperEllipsoid::MAX_BLOCKINESS = 100)
TEST_F(FixWallGranSuperellipsoidErrors, particles_too_blocky)
{
    BEGIN_HIDE_OUTPUT();
    command("set atom 2 block 150 3");
    fix(std::string(MODEL) + " zplane 0.0 NULL");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: fix wall/gran/superellipsoid requires every particle of group all to "
                 "be within the supported blockiness n1, n2 <= 100: 1 particle\\(s\\) violate "
                 "it, first atom ID 2.*",
                 command("run 0 post no"););
}

TEST(FixWallGranSuperellipsoidStyle, atom_style)
{
    LAMMPS::argv args = {"FixWallErrors", "-log", "none", "-echo", "screen", "-nocite"};
    ::testing::internal::CaptureStdout();
    auto *lmp = new LAMMPS(args, MPI_COMM_WORLD);
    if (!LAMMPS_NS::Info(lmp).has_style("fix", "wall/gran/superellipsoid")) {
        delete lmp;
        ::testing::internal::GetCapturedStdout();
        GTEST_SKIP();
    }
    lmp->input->one("atom_style sphere");
    lmp->input->one("boundary p p f");
    lmp->input->one("region box block 0 6 0 6 0 6");
    lmp->input->one("create_box 1 box");
    ::testing::internal::GetCapturedStdout();
    TEST_FAILURE(".*ERROR: Fix wall/gran/superellipsoid requires atom_style ellipsoid "
                 "superellipsoid.*",
                 lmp->input->one(std::string("fix w all wall/gran/superellipsoid") + MODEL +
                                 " zplane 0.0 NULL"););
    TEST_FAILURE(".*ERROR: Fix wall/gran/region/superellipsoid requires atom_style ellipsoid "
                 "superellipsoid.*",
                 lmp->input->one(std::string("fix w all wall/gran/region/superellipsoid") + MODEL +
                                 " region box"););
    ::testing::internal::CaptureStdout();
    delete lmp;
    ::testing::internal::GetCapturedStdout();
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
