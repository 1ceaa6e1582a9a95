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

// The same dense run of pair granular/superellipsoid on 1, 2 and 4 MPI ranks gives
// the same trajectory. Run under mpirun with 4 ranks: the world is split into
// sub-communicators of 4, 2 and 1 ranks, each runs the same input, and every rank
// compares the three results gathered by atom ID. Particles drift through the
// periodic box, so contacts cross sub-domain and periodic boundaries.

#include "atom.h"
#include "domain.h"
#include "info.h"
#include "input.h"
#include "lammps.h"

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
int nsteps   = 2000;

// the system is built once on one rank and written to a data file: create_atoms numbers
// atoms in an order that depends on the processor grid, and atom IDs matter (the pair
// style orders each pair by ID), so every run reads the same numbered atoms
const char *const DATAFILE = "pair_gse_mpi.data";
std::vector<std::string> system_commands()
{
    std::vector<std::string> c = {"units lj", "atom_style ellipsoid superellipsoid"};
    for (const std::string &line : dense_packing("0 6 0 5 0 5")) c.push_back(line);
    c.emplace_back("velocity all set 2.0 NULL NULL sum yes");
    c.emplace_back(std::string("write_data ") + DATAFILE);
    return c;
}

const char *const INPUT[] = {
    "units lj",
    "atom_style ellipsoid superellipsoid",
    "atom_modify map array",
    "comm_modify vel yes",
    "read_data pair_gse_mpi.data",
    "pair_style granular/superellipsoid",
    "timestep 0.0005",
    "neighbor 0.3 bin",
    "neigh_modify every 1 delay 0 check yes",
    "fix 1 all nve/asphere",
};

// the coefficients of the two types (the 1-2 pair mixed) and the steps run with them
struct Coefficients {
    const char *type1, *type2;
    int nsteps; // 0: the command line's
};
const Coefficients COEFFS[] = {
    {"hooke 5000.0 30.0 tangential linear_history 2000.0 0.5 0.5 damping mass_velocity",
     "hooke 4000.0 20.0 tangential linear_history 1500.0 0.5 0.3 damping mass_velocity", 0},
    // hertz/material with mindlin (kt from the material), rolling and twisting resistance:
    // their histories cross the sub-domains with the pairs
    {"hertz/material 5.0e4 20.0 0.3 tangential mindlin NULL 0.5 0.5 rolling sds 2000.0 5.0 0.2 "
     "twisting marshall",
     "hertz/material 3.0e4 10.0 0.25 tangential mindlin NULL 0.5 0.3 rolling sds 1000.0 2.0 0.1 "
     "twisting marshall",
     1500},
};

struct Result {
    std::vector<double> x, v, angmom;
    long crossings; // number of atoms whose image flags changed
};

Result run_on(MPI_Comm comm, int natoms_expected, const Coefficients &coeffs)
{
    LAMMPS::argv args = {"PairGSEMPI", "-log", "none", "-screen", "none", "-nocite"};
    auto *lmp         = new LAMMPS(args, comm);
    for (const char *line : INPUT)
        lmp->input->one(line);
    lmp->input->one(std::string("pair_coeff 1 1 ") + coeffs.type1);
    lmp->input->one(std::string("pair_coeff 2 2 ") + coeffs.type2);
    lmp->input->one(fmt::format("run {}", coeffs.nsteps ? coeffs.nsteps : nsteps));

    auto *atom  = lmp->atom;
    const int n = static_cast<int>(atom->natoms);
    EXPECT_EQ(n, natoms_expected);
    Result r;
    std::vector<double> x(3 * n, 0.0), v(3 * n, 0.0), am(3 * n, 0.0);
    long cross = 0;
    for (int i = 0; i < atom->nlocal; i++) {
        const int t = static_cast<int>(atom->tag[i]) - 1;
        double xu[3];
        lmp->domain->unmap(atom->x[i], atom->image[i], xu);
        for (int k = 0; k < 3; k++) {
            x[3 * t + k]  = xu[k];
            v[3 * t + k]  = atom->v[i][k];
            am[3 * t + k] = atom->angmom[i][k];
        }
        if (atom->image[i] != ((LAMMPS_NS::imageint)IMGMAX << IMG2BITS |
                               (LAMMPS_NS::imageint)IMGMAX << IMGBITS | IMGMAX))
            cross++;
    }
    r.x.resize(3 * n);
    r.v.resize(3 * n);
    r.angmom.resize(3 * n);
    MPI_Allreduce(x.data(), r.x.data(), 3 * n, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(v.data(), r.v.data(), 3 * n, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(am.data(), r.angmom.data(), 3 * n, MPI_DOUBLE, MPI_SUM, comm);
    MPI_Allreduce(&cross, &r.crossings, 1, MPI_LONG, MPI_SUM, comm);
    if (verbose) {
        int me, np;
        MPI_Comm_rank(comm, &me);
        MPI_Comm_size(comm, &np);
        if (me == 0) printf("np %d: x1 %.15g %.15g %.15g\n", np, r.x[0], r.x[1], r.x[2]);
    }
    delete lmp;
    return r;
}

double max_diff(const std::vector<double> &a, const std::vector<double> &b)
{
    double m     = 0.0;
    size_t where = 0;
    for (size_t k = 0; k < a.size(); k++)
        if (std::fabs(a[k] - b[k]) > m) {
            m     = std::fabs(a[k] - b[k]);
            where = k;
        }
    if (verbose && m > 1e-9)
        printf("max diff at atom %d dim %d: %g %g\n", (int)where / 3 + 1, (int)where % 3, a[where],
               b[where]);
    return m;
}

TEST(PairGranSuperellipsoidMPI, same_trajectory_on_1_2_4_ranks)
{
    int me, nprocs;
    MPI_Comm_rank(MPI_COMM_WORLD, &me);
    MPI_Comm_size(MPI_COMM_WORLD, &nprocs);
    if (nprocs != 4) GTEST_SKIP() << "needs exactly 4 MPI ranks";

    const int natoms = 6 * 5 * 5;
    if (me == 0) {
        LAMMPS::argv args = {"PairGSEMPI", "-log", "none", "-screen", "none", "-nocite"};
        auto *lmp         = new LAMMPS(args, MPI_COMM_SELF);
        for (const std::string &line : system_commands())
            lmp->input->one(line);
        delete lmp;
    }
    MPI_Barrier(MPI_COMM_WORLD);

    for (const Coefficients &coeffs : COEFFS) {
        std::vector<Result> results;
        for (int size : {4, 2, 1}) {
            MPI_Comm sub;
            MPI_Comm_split(MPI_COMM_WORLD, me / size, me, &sub);
            results.push_back(run_on(sub, natoms, coeffs));
            MPI_Comm_free(&sub);
        }

        // the drift carries particles across the periodic boundaries while in contact
        EXPECT_GT(results[0].crossings, natoms / 4) << coeffs.type1;
        for (int k = 1; k < 3; k++) {
            const double dx = max_diff(results[0].x, results[k].x);
            const double dv = max_diff(results[0].v, results[k].v);
            const double dl = max_diff(results[0].angmom, results[k].angmom);
            if (verbose && me == 0)
                printf("%s: 4 vs %d ranks: dx %g dv %g dangmom %g\n", coeffs.type1, k == 1 ? 2 : 1,
                       dx, dv, dl);
            EXPECT_LT(dx, 1.0e-9) << coeffs.type1;
            EXPECT_LT(dv, 1.0e-8) << coeffs.type1;
            EXPECT_LT(dl, 1.0e-8) << coeffs.type1;
        }
    }
    MPI_Barrier(MPI_COMM_WORLD);
    if (me == 0) remove(DATAFILE);
}

} // namespace

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleMock(&argc, argv);
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "-v") == 0) verbose = true;
        if ((strcmp(argv[i], "-n") == 0) && (i + 1 < argc)) nsteps = atoi(argv[++i]);
    }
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
