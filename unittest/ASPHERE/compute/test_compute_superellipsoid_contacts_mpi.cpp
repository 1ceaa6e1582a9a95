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

// compute contact/atom/superellipsoid and compute fabric/superellipsoid give the same numbers
// on 2 ranks and on 1, with newton pair on and off. Run under mpirun with 2 ranks: the same
// dense pile runs on both ranks and on rank 0 alone; particles drift through the periodic box,
// so contacts straddle sub-domains and periodic boundaries (ghost pairs, reverse communication).

#include "atom.h"
#include "compute.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"

#include "dense_packing.h"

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

// written once on one rank: atom IDs must not depend on the processor grid
const char *const DATAFILE = "compute_gse_mpi.data";

std::vector<std::string> system_commands()
{
    std::vector<std::string> c = {"units lj", "atom_style ellipsoid superellipsoid"};
    for (const std::string &line : dense_packing("0 6 0 5 0 5"))
        c.push_back(line);
    c.emplace_back("velocity all set 2.0 NULL NULL sum yes");
    c.emplace_back(std::string("write_data ") + DATAFILE);
    return c;
}

struct Result {
    std::vector<double> counts, counts12; // per atom ID
    std::vector<double> fabric, fabric22; // the four tensors, all types and 2-2
    double ncontacts = 0.0;
};

Result run_on(MPI_Comm comm, const std::string &newton)
{
    LAMMPS::argv args = {"ComputeGSEMPI", "-log", "none", "-screen", "none", "-nocite"};
    auto *lmp         = new LAMMPS(args, comm);
    const std::vector<std::string> input = {
        "units lj",
        "atom_style ellipsoid superellipsoid",
        "atom_modify map array",
        "comm_modify vel yes",
        "newton " + newton,
        std::string("read_data ") + DATAFILE,
        std::string("pair_style granular/superellipsoid"),
        std::string("pair_coeff 1 1 hooke 5000.0 30.0 tangential linear_history 2000.0 0.5 "
                    "0.5 damping mass_velocity"),
        std::string("pair_coeff 2 2 hooke 4000.0 20.0 tangential linear_history 1500.0 0.5 "
                    "0.3 damping mass_velocity"),
        std::string("timestep 0.0005"),
        std::string("neighbor 0.3 bin"),
        std::string("neigh_modify every 1 delay 0 check yes"),
        std::string("fix 1 all nve/asphere"),
        std::string("group type1 type 1"),
        std::string("group type2 type 2"),
        std::string("compute ca all contact/atom/superellipsoid"),
        std::string("compute c12 type1 contact/atom/superellipsoid type2"),
        std::string("compute fab all fabric/superellipsoid radius contact branch force/normal "
                    "force/tangential"),
        std::string("compute fab22 all fabric/superellipsoid radius contact branch "
                    "force/normal force/tangential type/include 2 2"),
        std::string("run 150 post no")};
    for (const std::string &line : input)
        lmp->input->one(line);

    Result r;
    const int n   = static_cast<int>(lmp->atom->natoms);
    auto per_atom = [&](const char *id, std::vector<double> &out) {
        auto *c = lmp->modify->get_compute_by_id(id);
        c->compute_peratom();
        std::vector<double> mine(n, 0.0);
        for (int i = 0; i < lmp->atom->nlocal; i++)
            mine[lmp->atom->tag[i] - 1] = c->vector_atom[i];
        out.resize(n);
        MPI_Allreduce(mine.data(), out.data(), n, MPI_DOUBLE, MPI_SUM, comm);
    };
    // the fabric first, while the ghosts' velocities are those of the step's start
    auto *fab = lmp->modify->get_compute_by_id("fab");
    fab->compute_vector();
    r.fabric.assign(fab->vector, fab->vector + fab->size_vector);
    r.ncontacts = fab->compute_scalar();
    auto *fab22 = lmp->modify->get_compute_by_id("fab22");
    fab22->compute_vector();
    r.fabric22.assign(fab22->vector, fab22->vector + fab22->size_vector);
    per_atom("ca", r.counts);
    per_atom("c12", r.counts12);
    delete lmp;
    return r;
}

// rank 0's result on all ranks
void broadcast(Result &r)
{
    auto bcast = [](std::vector<double> &v) {
        int size = static_cast<int>(v.size());
        MPI_Bcast(&size, 1, MPI_INT, 0, MPI_COMM_WORLD);
        v.resize(size);
        MPI_Bcast(v.data(), size, MPI_DOUBLE, 0, MPI_COMM_WORLD);
    };
    bcast(r.counts);
    bcast(r.counts12);
    bcast(r.fabric);
    bcast(r.fabric22);
    MPI_Bcast(&r.ncontacts, 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
}

double max_diff(const std::vector<double> &a, const std::vector<double> &b)
{
    EXPECT_EQ(a.size(), b.size());
    double m = 0.0;
    for (size_t k = 0; k < a.size() && k < b.size(); k++)
        m = std::max(m, std::fabs(a[k] - b[k]));
    return m;
}

TEST(ComputeSuperellipsoidContactsMPI, same_on_1_and_2_ranks_newton_on_off)
{
    int me, nprocs;
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    if (nprocs != 2) GTEST_SKIP() << "needs exactly 2 MPI ranks";

    if (me == 0) {
        LAMMPS::argv args = {"ComputeGSEMPI", "-log", "none", "-screen", "none", "-nocite"};
        auto *lmp         = new LAMMPS(args, MPI_COMM_SELF);
        for (const std::string &line : system_commands())
            lmp->input->one(line);
        delete lmp;
    }
    MPI_Barrier(MPI_COMM_WORLD);

    std::vector<Result> results;
    std::vector<std::string> names;
    for (const char *newton : {"on", "off"}) {
        results.push_back(run_on(MPI_COMM_WORLD, newton));
        names.push_back(std::string("2 ranks newton ") + newton);
        Result single;
        if (me == 0) single = run_on(MPI_COMM_SELF, newton);
        broadcast(single);
        results.push_back(single);
        names.push_back(std::string("1 rank newton ") + newton);
    }

    const Result &ref = results[0];
    double total      = 0.0;
    for (double c : ref.counts)
        total += c;
    EXPECT_EQ(total, 2.0 * ref.ncontacts);
    EXPECT_GT(ref.ncontacts, 80.0);
    for (size_t k = 1; k < results.size(); k++) {
        const Result &r = results[k];
        EXPECT_EQ(r.ncontacts, ref.ncontacts) << names[k];
        EXPECT_EQ(r.counts, ref.counts) << names[k];
        EXPECT_EQ(r.counts12, ref.counts12) << names[k];
        const double df =
            std::max(max_diff(r.fabric, ref.fabric), max_diff(r.fabric22, ref.fabric22));
        if (verbose && me == 0)
            printf("%s vs %s: %.0f contacts, max fabric difference %g\n", names[k].c_str(),
                   names[0].c_str(), r.ncontacts, df);
        EXPECT_LT(df, 1.0e-10) << names[k];
    }
    MPI_Barrier(MPI_COMM_WORLD);
    if (me == 0) remove(DATAFILE);
}

} // namespace

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleMock(&argc, argv);
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "-v") == 0) verbose = true;
    // only rank 0 reports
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
