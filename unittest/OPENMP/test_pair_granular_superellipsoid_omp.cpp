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

// pair_style granular/superellipsoid/omp against the plain style: the same forces, torques,
// heat flows and trajectories up to the order of the force sums (1e-12 after one step, 1e-9
// after 200), the same solver statistics, on 2 threads; with newton on and off, mixed and
// explicit type pairs, rolling, twisting and heat.

#include "atom.h"
#include "info.h"
#include "input.h"
#include "lammps.h"

#include "../ASPHERE/lammps_session.h"
#include "../ASPHERE/pair/dense_packing.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstring>
#include <map>
#include <mpi.h>
#include <regex>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::tagint;

bool verbose = false;

namespace {

using LammpsSession::destroy;
using LammpsSession::make_lammps;
using LammpsSession::run_capture;
using LammpsSession::solver_statistics;

// per-atom values by ID: x (unwrapped by image flags not needed: no atom leaves), v, f,
// torque, heatflow
std::map<tagint, std::vector<double>> gather(LAMMPS *lmp)
{
    std::map<tagint, std::vector<double>> out;
    auto *a = lmp->atom;
    for (int i = 0; i < a->nlocal; i++) {
        std::vector<double> v;
        for (double **data : {a->x, a->v, a->f, a->torque})
            for (int k = 0; k < 3; k++)
                v.push_back(data[i][k]);
        if (a->heatflow) v.push_back(a->heatflow[i]);
        out[a->tag[i]] = v;
    }
    return out;
}

// largest difference of each kind (0 x, 1 v, 2 f, 3 torque, 4 heatflow), and the largest
// magnitudes of the reference
void compare(const std::map<tagint, std::vector<double>> &a,
             const std::map<tagint, std::vector<double>> &b, double diff[5], double scale[5])
{
    for (int k = 0; k < 5; k++)
        diff[k] = scale[k] = 0.0;
    ASSERT_EQ(a.size(), b.size());
    for (const auto &p : a) {
        const auto &q = b.at(p.first);
        ASSERT_EQ(p.second.size(), q.size());
        for (size_t c = 0; c < p.second.size(); c++) {
            const int kind = static_cast<int>(c / 3);
            diff[kind]     = std::max(diff[kind], std::fabs(p.second[c] - q[c]));
            scale[kind]    = std::max(scale[kind], std::fabs(q[c]));
        }
    }
}

struct Case {
    const char *name, *newton, *coeff1, *coeff2, *coeff12;
    bool heat;
};

std::vector<std::string> commands(const Case &c, bool omp)
{
    std::vector<std::string> cmds = {"units lj", "atom_style ellipsoid superellipsoid",
                                     "atom_modify map array", "comm_modify vel yes",
                                     std::string("newton ") + c.newton};
    if (omp) cmds.emplace_back("package omp 2");
    for (const auto &l : dense_packing("0 5 0 4 0 4"))
        cmds.push_back(l);
    if (c.heat) {
        cmds.emplace_back("fix temp all property/atom temperature heatflow");
        cmds.emplace_back("set group all temperature 1.0");
        cmds.emplace_back("set type 2 temperature 2.0");
        cmds.emplace_back("fix heat all heat/flow constant 1.0");
    }
    cmds.push_back(std::string("pair_style granular/superellipsoid") + (omp ? "/omp" : ""));
    cmds.push_back(std::string("pair_coeff 1 1 ") + c.coeff1);
    cmds.push_back(std::string("pair_coeff 2 2 ") + c.coeff2);
    if (c.coeff12) cmds.push_back(std::string("pair_coeff 1 2 ") + c.coeff12);
    cmds.emplace_back("timestep 0.0002");
    cmds.emplace_back("neighbor 0.3 bin");
    cmds.emplace_back("neigh_modify every 1 delay 0 check yes");
    cmds.emplace_back("fix 1 all nve/asphere");
    return cmds;
}

const char *const HERTZ = "hertz 50000.0 40.0 tangential linear_history 20000.0 1.0 0.4";
const char *const HERTZ2 = "hertz 30000.0 20.0 tangential linear_history 10000.0 0.5 0.3";
const char *const MATERIAL =
    "hertz/material 1e5 0.3 0.3 tangential mindlin NULL 1.0 0.4 rolling sds 500 20 0.1 "
    "twisting marshall heat radius 1.0";
const char *const MATERIAL2 =
    "hertz/material 2e5 0.4 0.25 tangential mindlin NULL 1.0 0.3 rolling sds 800 10 0.2 "
    "twisting marshall heat radius 2.0";
const char *const HOOKE =
    "hooke 5000.0 30.0 tangential linear_history 2000.0 0.5 0.5 damping mass_velocity";

class PairOMP : public ::testing::TestWithParam<Case> {};

TEST_P(PairOMP, same_as_plain)
{
    const Case &c = GetParam();
    {
        LAMMPS *probe = make_lammps();
        const bool ok = LAMMPS_NS::Info(probe).has_style("pair", "granular/superellipsoid/omp");
        destroy(probe);
        if (!ok) GTEST_SKIP() << "no OPENMP package";
    }
    LAMMPS *plain = make_lammps();
    LAMMPS *omp   = make_lammps();
    run_capture(plain, commands(c, false));
    run_capture(omp, commands(c, true));

    double diff[5], scale[5];
    const std::string s0 = solver_statistics(run_capture(plain, {"run 1"}));
    const std::string s1 = solver_statistics(run_capture(omp, {"run 1"}));
    compare(gather(omp), gather(plain), diff, scale);
    ASSERT_GT(scale[2], 1.0);
    EXPECT_LT(diff[2], 1e-12 * scale[2]) << "force";
    EXPECT_LT(diff[3], 1e-12 * scale[3]) << "torque";
    if (c.heat) {
        ASSERT_GT(scale[4], 0.0);
        EXPECT_LT(diff[4], 1e-12 * scale[4]) << "heat flow";
    }
    EXPECT_FALSE(s0.empty());
    EXPECT_EQ(s0, s1);

    const std::string t0 = solver_statistics(run_capture(plain, {"run 200"}));
    const std::string t1 = solver_statistics(run_capture(omp, {"run 200"}));
    compare(gather(omp), gather(plain), diff, scale);
    if (verbose)
        std::cout << c.name << ": dx " << diff[0] << " dv " << diff[1] << " df " << diff[2] / scale[2]
                  << "\n";
    EXPECT_LT(diff[0], 1e-9) << "x";
    EXPECT_LT(diff[1], 1e-9 * scale[1]) << "v";
    EXPECT_EQ(t0, t1);
    destroy(plain);
    destroy(omp);
}

INSTANTIATE_TEST_SUITE_P(
    PairGranSuperellipsoid, PairOMP,
    ::testing::Values(Case{"newton_on_mixed", "on", HERTZ, HERTZ2, nullptr, false},
                      Case{"newton_off_explicit", "off", HOOKE, HERTZ, HERTZ2, false},
                      Case{"material_rolling_twisting_heat", "on", MATERIAL, MATERIAL2, nullptr,
                           true},
                      Case{"material_newton_off", "off", MATERIAL, MATERIAL2, nullptr, true}),
    [](const ::testing::TestParamInfo<Case> &info) { return std::string(info.param.name); });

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
