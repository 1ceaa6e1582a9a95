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

// fix wall/gran/superellipsoid/omp against the plain fix on 2 threads: walls only, so that
// every grain's trajectory is its own and must be the same bit for bit (its contacts are
// computed by one thread, with a copy of the model), the contacts array too; the wall loads
// (summed per thread, then over the threads) to round-off; the statistics equal.

#include "../ASPHERE/lammps_session.h"

#include "atom.h"
#include "fix.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"

#include "gtest/gtest.h"

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <mpi.h>
#include <regex>
#include <string>
#include <vector>

using LAMMPS_NS::Fix;
using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::tagint;

bool verbose = false;

namespace {

using LammpsSession::destroy;
using LammpsSession::make_lammps;
using LammpsSession::run;
using LammpsSession::run_capture;

// x, v, angmom, torque, heat flow and the contacts array by atom ID
std::map<tagint, std::vector<double>> gather(LAMMPS *lmp)
{
    std::map<tagint, std::vector<double>> out;
    auto *a        = lmp->atom;
    double **table = lmp->modify->get_fix_by_id("w")->array_atom;
    for (int i = 0; i < a->nlocal; i++) {
        std::vector<double> v;
        for (double **data : {a->x, a->v, a->angmom, a->torque})
            for (int k = 0; k < 3; k++)
                v.push_back(data[i][k]);
        v.push_back(a->heatflow[i]);
        for (int k = 0; k < 9; k++)
            v.push_back(table[i][k]);
        out[a->tag[i]] = v;
    }
    return out;
}

std::string statistics(const std::string &log)
{
    std::smatch m;
    const std::regex line("fix wall/gran/superellipsoid[/omp]* w: ([^\n]*)");
    return std::regex_search(log, m, line) ? m.str(1) : std::string();
}

std::vector<std::string> commands(bool omp)
{
    std::vector<std::string> c = {
        "units lj",
        "atom_style ellipsoid superellipsoid",
        "atom_modify map array sort 100 0.6",
        "boundary p p f",
    };
    if (omp) c.emplace_back("package omp 2");
    for (const char *line : {
             "region box block -4 4 -4 4 0 3",
             "create_box 2 box",
             "region layer block -3.6 3.6 -3.6 3.6 0.6 2.4",
             "create_atoms 1 random 60 8123 layer overlap 1.2 maxtry 200 units box",
             "set type 1 type/fraction 2 0.5 3311",
             "set group all mass 1.0",
             "set type 1 shape 1.2 0.9 0.8",
             "set type 1 block 2.0 2.0",
             "set type 2 shape 1.0 0.8 0.7",
             "set type 2 block 6.0 3.0",
             "set group all quat/random 18238",
             "velocity all create 0.5 4928459 loop geom",
             "fix temp all property/atom temperature heatflow",
             "set group all temperature 1.0",
             "fix heat all heat/flow constant 1.0",
             "timestep 0.0005",
             "fix 1 all nve/asphere",
             "fix g all gravity 10.0 vector 0 0 -1",
         })
        c.emplace_back(line);
    c.push_back(std::string("fix w all wall/gran/superellipsoid") + (omp ? "/omp" : "") +
                " hertz/material 1.0e5 0.2 0.3 tangential mindlin NULL 1.0 0.5 rolling sds "
                "100.0 1.0 0.2 damping tsuji heat area 5.0 zplane 0.0 3.0 shear y 0.5 contacts "
                "temperature 2.0");
    return c;
}

TEST(FixWallGranSuperellipsoidOMP, same_as_plain)
{
    {
        LAMMPS *probe = make_lammps();
        const bool ok = LAMMPS_NS::Info(probe).has_style("fix", "wall/gran/superellipsoid/omp");
        destroy(probe);
        if (!ok) GTEST_SKIP() << "no OPENMP package";
    }
    LAMMPS *plain = make_lammps();
    LAMMPS *omp   = make_lammps();
    run_capture(plain, commands(false));
    run_capture(omp, commands(true));
    const std::string s0 = statistics(run_capture(plain, {"run 2500"}));
    const std::string s1 = statistics(run_capture(omp, {"run 2500"}));
    const auto a = gather(plain), b = gather(omp);
    ASSERT_EQ(a.size(), b.size());
    double touching = 0.0;
    for (const auto &p : a) {
        const auto &q = b.at(p.first);
        for (size_t k = 0; k < p.second.size(); k++)
            EXPECT_EQ(p.second[k], q[k]) << "atom " << p.first << " value " << k;
        touching += p.second[13];
    }
    EXPECT_GT(touching, 10.0);
    double load = 0.0, dload = 0.0;
    for (int k = 0; k < 6; k++) {
        const double u = plain->modify->get_fix_by_id("w")->compute_vector(k);
        const double v = omp->modify->get_fix_by_id("w")->compute_vector(k);
        load           = std::max(load, std::fabs(u));
        dload          = std::max(dload, std::fabs(u - v));
    }
    if (verbose)
        std::cout << "contacts " << touching << " load " << load << " dload " << dload << "\n";
    EXPECT_GT(load, 100.0);
    EXPECT_LT(dload, 1e-12 * load);
    EXPECT_FALSE(s0.empty());
    EXPECT_EQ(s0, s1);
    destroy(plain);
    destroy(omp);
}

// a restart file of either variant read by the other (a run with -sf omp from a plain run's
// restart file, and the reverse; here the /omp style named in the input): the floor's friction
// spring (per-atom data, which LAMMPS passes on by the exact style) and its wiggle's phase
// (global data, by the style without the active suffix) are read back
TEST(FixWallGranSuperellipsoidOMP, restart_between_plain_and_omp)
{
    {
        LAMMPS *probe = make_lammps();
        const bool ok = LAMMPS_NS::Info(probe).has_style("fix", "wall/gran/superellipsoid/omp");
        destroy(probe);
        if (!ok) GTEST_SKIP() << "no OPENMP package";
    }
    const std::string file = "wall_gse_omp.restart";
    const std::string model =
        " hertz 1.0e6 3.0e5 tangential linear_history 7.0e5 1.0 0.5 damping viscoelastic "
        "zplane 0.0 NULL wiggle z 1.0e-5 0.07";
    const auto style = [](bool omp) {
        return std::string(omp ? "wall/gran/superellipsoid/omp" : "wall/gran/superellipsoid");
    };
    const std::vector<std::string> forces = {"fix grav all gravity 9.81 vector 0 0 -1",
                                             "fix push all addforce 0.003 0.0 0.0",
                                             "fix integrate all nve/asphere"};
    // the floor's x and z loads at run 0 after reading the file written with `written`
    const auto load = [&](bool written, bool read, std::string &out) {
        LAMMPS *lmp                    = make_lammps();
        std::vector<std::string> lines = {
            "units si",
            "package omp 1",
            "atom_style ellipsoid superellipsoid",
            "boundary p p f",
            "comm_modify vel yes",
            "region box block -0.05 0.05 -0.05 0.05 -0.01 0.05 units box",
            "create_box 1 box",
            "create_atoms 1 single 0 0 0.0039 units box",
            "set type 1 mass 0.0014661",
            "set type 1 shape 0.014 0.010 0.008 block 4.0 3.0",
            "pair_style granular/superellipsoid",
            "pair_coeff * * hertz 1.0e6 3.0e5 tangential linear_history 7.0e5 1.0 0.5 damping "
            "viscoelastic",
            "fix floor all " + style(written) + model,
        };
        lines.insert(lines.end(), forces.begin(), forces.end());
        for (const char *line : {"timestep 5.0e-5", "run 2000 post no"})
            lines.emplace_back(line);
        lines.push_back("write_restart " + file);
        run(lmp, lines);
        destroy(lmp);
        lmp   = make_lammps();
        lines = {"package omp 1", "read_restart " + file, "fix floor all " + style(read) + model};
        lines.insert(lines.end(), forces.begin(), forces.end());
        lines.emplace_back("run 0 post no");
        out                           = run_capture(lmp, lines);
        Fix *floor                    = lmp->modify->get_fix_by_id("floor");
        const std::array<double, 2> f = {floor->compute_vector(0), floor->compute_vector(2)};
        destroy(lmp);
        remove(file.c_str());
        return f;
    };
    std::string out;
    const auto reference = load(false, false, out);
    EXPECT_GT(std::fabs(reference[0]), 1e-3); // the spring holds the push, 3e-3
    for (const bool written : {false, true})
        for (const bool read : {false, true}) {
            const auto f = load(written, read, out);
            for (int k : {0, 1})
                EXPECT_NEAR(f[k], reference[k], 1e-12 * std::fabs(reference[k]))
                    << "written by " << style(written) << ", read by " << style(read);
            EXPECT_EQ(out.find("Unused restart file peratom fix info"), std::string::npos)
                << "written by " << style(written) << ", read by " << style(read);
        }
}

} // namespace

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleTest(&argc, argv);
    if ((argc > 1) && (strcmp(argv[1], "-v") == 0)) verbose = true;
    int rv = RUN_ALL_TESTS();
    MPI_Finalize();
    return rv;
}
