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

// The wall fixes give the same results on 1 and 2 MPI ranks. Run under mpirun with 2 ranks:
// the world and a sub-communicator of one rank run the same input, every rank compares the
// results gathered by atom ID. Grains slide across the sub-domain boundary while in contact
// with a wall, so their contact histories travel with them (pack/unpack_exchange).
// - floor: walls only, every grain's trajectory its own: identical bit for bit, the load on
//   the floor (summed over the ranks) to round-off;
// - drum: a rotating cylinder (curved face, warm-started ascents) with the pair style: to
//   round-off grown by the pile's chaos, as the pair style's own test.

#include "atom.h"
#include "domain.h"
#include "fix.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <mpi.h>
#include <string>
#include <vector>

using LAMMPS_NS::LAMMPS;

namespace {

bool verbose = false;

// systems built once on one rank and written to data files: create_atoms numbers atoms in an
// order that depends on the processor grid
struct Case {
    const char *name;
    std::vector<std::string> build; // ends with write_data <name>.data
    std::vector<std::string> run;   // after read_data
    int nsteps;
    double tolerance; // positions; 0: bitwise
};

const std::vector<Case> &cases()
{
    static const std::vector<Case> c = {
        {"floor",
         {"units lj", "atom_style ellipsoid superellipsoid", "boundary p p f",
          "region box block -4 4 -4 4 0 4", "create_box 2 box",
          "region layer block -3.6 3.6 -3.6 3.6 0.6 1.6",
          "create_atoms 1 random 40 8123 layer overlap 1.25 maxtry 200 units box",
          "set type 1 type/fraction 2 0.5 3311", "set group all mass 1.0",
          "set type 1 shape 1.2 0.9 0.8", "set type 1 block 2.0 2.0",
          "set type 2 shape 1.0 0.8 0.7", "set type 2 block 6.0 3.0",
          "set group all quat/random 18238", "velocity all create 2.0 4928459 loop geom",
          "velocity all set 3.0 NULL NULL sum yes", "write_data wall_gse_floor.data"},
         {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
          "boundary p p f", "processors * 1 1", "read_data wall_gse_floor.data", "timestep 0.0005",
          "fix 1 all nve/asphere", "fix g all gravity 10.0 vector 0 0 -1",
          "fix w all wall/gran/superellipsoid hertz/material 1.0e5 20.0 0.3 tangential mindlin "
          "NULL 1.0 0.5 rolling sds 100.0 1.0 0.2 zplane 0.0 NULL shear y 0.3"},
         3000,
         0.0},
        {"drum",
         {"units lj", "atom_style ellipsoid superellipsoid", "boundary f f f",
          "region box block -3.5 3.5 -1.5 1.5 -3.5 3.5", "create_box 2 box",
          "region fill block -2.0 2.0 -1.0 1.0 -2.4 0.0",
          "create_atoms 1 random 36 8123 fill overlap 1.25 maxtry 200 units box",
          "set type 1 type/fraction 2 0.5 3311", "set group all mass 1.0",
          "set type 1 shape 1.2 0.9 0.8", "set type 1 block 2.0 2.0",
          "set type 2 shape 1.0 0.8 0.7", "set type 2 block 6.0 3.0",
          "set group all quat/random 18238", "velocity all create 1.0 4928459 loop geom",
          "write_data wall_gse_drum.data"},
         {"units lj", "atom_style ellipsoid superellipsoid", "atom_modify map array",
          "comm_modify vel yes", "boundary f f f", "processors * 1 1",
          "read_data wall_gse_drum.data", "pair_style granular/superellipsoid",
          "pair_coeff * * hooke 5000.0 30.0 tangential linear_history 2000.0 0.5 0.5 damping "
          "mass_velocity",
          "timestep 0.0005", "neighbor 0.3 bin", "fix 1 all nve/asphere",
          "fix g all gravity 10.0 vector 0 0 -1", "variable theta equal 2.0*step*dt",
          "region drum cylinder y 0 0 3.0 -1.2 1.2 side in units box rotate v_theta 0 0 0 0 1 0",
          "fix w all wall/gran/region/superellipsoid hooke 5000.0 30.0 tangential linear_history "
          "2000.0 0.5 0.6 damping mass_velocity region drum"},
         2000,
         1.0e-9},
    };
    return c;
}

struct Result {
    std::vector<double> x, v, angmom, load;
    long crossed; // atoms now on the other side of x = 0 than at the start
};

Result run_on(MPI_Comm comm, const Case &c)
{
    LAMMPS::argv args = {"FixWallGSEMPI", "-log", "none", "-screen", "none", "-nocite"};
    auto *lmp         = new LAMMPS(args, comm);
    for (const auto &line : c.run)
        lmp->input->one(line);
    auto *atom  = lmp->atom;
    const int n = static_cast<int>(atom->natoms);
    std::vector<int> side(n, 0), side_all(n, 0);
    for (int i = 0; i < atom->nlocal; i++)
        side[atom->tag[i] - 1] = (atom->x[i][0] > 0.0) ? 1 : -1;
    MPI_Allreduce(side.data(), side_all.data(), n, MPI_INT, MPI_SUM, comm);
    lmp->input->one(fmt::format("run {} post no", c.nsteps));

    Result r;
    std::vector<double> x(3 * n, 0.0), v(3 * n, 0.0), am(3 * n, 0.0);
    long crossed = 0;
    for (int i = 0; i < atom->nlocal; i++) {
        const int t = static_cast<int>(atom->tag[i]) - 1;
        double xu[3];
        lmp->domain->unmap(atom->x[i], atom->image[i], xu);
        for (int k = 0; k < 3; k++) {
            x[3 * t + k]  = xu[k];
            v[3 * t + k]  = atom->v[i][k];
            am[3 * t + k] = atom->angmom[i][k];
        }
        if (((atom->x[i][0] > 0.0) ? 1 : -1) != side_all[t]) crossed++;
    }
    r.x.resize(3 * n);
    r.v.resize(3 * n);
    r.angmom.resize(3 * n);
    MPI_Allreduce(x.data(), r.x.data(), 3 * n, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(v.data(), r.v.data(), 3 * n, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(am.data(), r.angmom.data(), 3 * n, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(&crossed, &r.crossed, 1, MPI_LONG, MPI_SUM, comm);
    auto *fix = lmp->modify->get_fix_by_id("w");
    for (int k = 0; k < fix->size_vector; k++)
        r.load.push_back(fix->compute_vector(k));
    delete lmp;
    return r;
}

double max_diff(const std::vector<double> &a, const std::vector<double> &b)
{
    double m = 0.0;
    for (size_t k = 0; k < a.size(); k++)
        m = std::max(m, std::fabs(a[k] - b[k]));
    return m;
}

TEST(FixWallGranSuperellipsoidMPI, same_results_on_1_and_2_ranks)
{
    int me, nprocs;
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    if (nprocs != 2) GTEST_SKIP() << "needs exactly 2 MPI ranks";

    for (const Case &c : cases()) {
        if (me == 0) {
            LAMMPS::argv args = {"FixWallGSEMPI", "-log", "none", "-screen", "none", "-nocite"};
            auto *lmp         = new LAMMPS(args, MPI_COMM_SELF);
            for (const auto &line : c.build)
                lmp->input->one(line);
            delete lmp;
        }
        MPI_Barrier(MPI_COMM_WORLD);
        const Result two = run_on(MPI_COMM_WORLD, c);
        MPI_Comm self;
        MPI_Comm_split(MPI_COMM_WORLD, me, me, &self);
        const Result one = run_on(self, c);
        MPI_Comm_free(&self);

        const double dx = max_diff(one.x, two.x), dv = max_diff(one.v, two.v);
        const double dl = max_diff(one.angmom, two.angmom);
        double load = 0.0, dload = 0.0;
        for (size_t k = 0; k < one.load.size(); k++) {
            load  = std::max(load, std::fabs(one.load[k]));
            dload = std::max(dload, std::fabs(one.load[k] - two.load[k]));
        }
        if (verbose && me == 0)
            printf("%s: %ld of %zu grains crossed x = 0; 1 vs 2 ranks: dx %g dv %g dangmom %g, "
                   "load %g, dload %g\n",
                   c.name, two.crossed, one.x.size() / 3, dx, dv, dl, load, dload);
        EXPECT_GT(two.crossed, 3) << c.name;
        EXPECT_GT(load, 10.0) << c.name;
        if (c.tolerance == 0.0) {
            EXPECT_EQ(dx, 0.0) << c.name;
            EXPECT_EQ(dv, 0.0) << c.name;
            EXPECT_EQ(dl, 0.0) << c.name;
            EXPECT_LT(dload, 1e-12 * load) << c.name;
        } else {
            EXPECT_LT(dx, c.tolerance) << c.name;
            EXPECT_LT(dv, 10.0 * c.tolerance) << c.name;
            EXPECT_LT(dl, 10.0 * c.tolerance) << c.name;
            EXPECT_LT(dload, 1e-6 * load) << c.name;
        }
        MPI_Barrier(MPI_COMM_WORLD);
        if (me == 0) remove(fmt::format("wall_gse_{}.data", c.name).c_str());
    }
}

} // namespace

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleMock(&argc, argv);
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "-v") == 0) verbose = true;
    int me;
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    if (me != 0) {
        auto &listeners = ::testing::UnitTest::GetInstance()->listeners();
        delete listeners.Release(listeners.default_result_printer());
    }
    int rv = RUN_ALL_TESTS();
    MPI_Finalize();
    return rv;
}
