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
                 "expected hooke or hertz.*",
                 command("pair_coeff * * foo 1.0 1.0"););
    TEST_FAILURE(".*ERROR: Illegal pair_coeff hooke command: missing argument.*",
                 command("pair_coeff * * hooke 1000.0"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid kn must be >= 0, not -1.*",
                 command(std::string("pair_coeff * * hooke -1 1.0") + TANG););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid eta_n0 must be >= 0, not -2.*",
                 command(std::string("pair_coeff * * hertz 1 -2") + TANG););
    TEST_FAILURE(".*ERROR: Expected floating point parameter instead of 'xx'.*",
                 command(std::string("pair_coeff * * hooke xx 1.0") + TANG););
    TEST_FAILURE(".*ERROR: Unknown pair_coeff granular/superellipsoid tangential model foo: "
                 "expected linear_history or classic.*",
                 command("pair_coeff * * hooke 1.0 1.0 tangential foo 1 1 1"););
    TEST_FAILURE(".*ERROR: Illegal pair_coeff tangential command: missing argument.*",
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
                 "expected mass_velocity or viscoelastic.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0 damping foo") + TANG););
    TEST_FAILURE(".*ERROR: Illegal pair_coeff damping command: missing argument.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG + " damping"););
    TEST_FAILURE(".*ERROR: Illegal pair_coeff cutoff command: missing argument.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG + " cutoff"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid cutoff must be > 0, not 0.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG + " cutoff 0"););
    TEST_FAILURE(".*ERROR: Unknown pair_coeff granular/superellipsoid keyword: rolling.*",
                 command(std::string("pair_coeff * * hooke 1.0 1.0") + TANG + " rolling sds"););
    TEST_FAILURE(".*ERROR: Pair_coeff granular/superellipsoid 1 2 requires a tangential model.*",
                 command("pair_coeff 1 2 hooke 1.0 1.0 damping mass_velocity"););
    TEST_FAILURE(".*ERROR: Numeric index 3 is out of bounds \\(1-2\\).*",
                 command(std::string("pair_coeff 3 3 hooke 1.0 1.0") + TANG););
    // every keyword anywhere after the normal model
    coeff_ok("* * hooke 1.0 1.0 limit_damping cutoff 2.5 damping mass_velocity tangential "
             "classic 1.0 0.5 0.2");
    coeff_ok("* * hertz 1.0 1.0 damping viscoelastic tangential linear_history 1.0 0.5 0.2");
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

    // a restart file of another layout (another version): its position after the style
    // name, the cutoff and three flags, patched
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
    ASSERT_EQ(layout, 14);
    layout = 13;
    std::memcpy(&bytes[offset], &layout, sizeof(int));
    {
        std::ofstream out(file, std::ios::binary);
        out << bytes;
    }
    BEGIN_HIDE_OUTPUT();
    command("clear");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid: the restart file was written with "
                 "a contact history of 13 values per pair by another version of this pair "
                 "style, which uses 14.*",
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
    {
        std::ofstream out(data);
        out << "LAMMPS data file\n\n2 atoms\n2 ellipsoids\n1 atom types\n\n"
               "0 6 xlo xhi\n0 6 ylo yhi\n0 6 zlo zhi\n\n"
               "Atoms # ellipsoid\n\n1 1 1 1.0 1.0 1.0 1.0\n2 1 1 1.0 3.0 1.0 1.0\n\n"
               "Ellipsoids\n\n1 1.0 0.8 0.6 1 0 0 0 3.0 2.5\n2 1.0 0.8 0.6 1 0 0 0 1.5 2.0\n";
    }
    BEGIN_HIDE_OUTPUT();
    command("clear");
    command("atom_style ellipsoid superellipsoid");
    command("comm_modify vel yes");
    command("read_data " + data);
    command("pair_style granular/superellipsoid");
    command(std::string("pair_coeff * * hooke 1000.0 5.0") + TANG);
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Pair style granular/superellipsoid requires every particle to be a "
                 "superellipsoid with positive shape and blockiness n1, n2 >= 2 \\(init\\): 1 "
                 "particle\\(s\\) violate it, first atom ID 2 with half axes 0.5 0.4 0.3 and "
                 "block 1.5 2.*",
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
