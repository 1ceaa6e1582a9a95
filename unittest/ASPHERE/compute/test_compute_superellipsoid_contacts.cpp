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

// compute contact/atom/superellipsoid and compute fabric/superellipsoid: in a dense pile of
// blocky grains the contacts are those of the pair style (its statistics, its contact()), the
// fabric tensors are the sums of compute fabric's definitions over compute pair/local's
// contacts, LAMMPS' sphere computes differ (and are warned about); for spheres all equal
// LAMMPS' compute contact/atom and compute fabric with pair granular; the errors.

#include "atom.h"
#include "compute.h"
#include "force.h"
#include "info.h"
#include "input.h"
#include "lammps.h"
#include "modify.h"
#include "neigh_list.h"
#include "pair_granular_superellipsoid.h"

#include "dense_packing.h"
#include "testing/core.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include "../lammps_session.h"

#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <mpi.h>
#include <regex>
#include <string>
#include <vector>

bool verbose = false;

namespace {

using LAMMPS_NS::tagint;
using Tensors = std::vector<double>; // a fabric compute's vector: 6 per tensor
using PerAtom = std::map<tagint, double>;

using LammpsSession::destroy;
using LammpsSession::make_lammps;
using LammpsSession::run_capture;

bool have_styles(bool need_granular = false)
{
    if (!LammpsSession::have_styles(need_granular)) return false;
    LAMMPS *lmp = make_lammps();
    const bool ok = Info(lmp).has_style("compute", "contact/atom/superellipsoid") &&
        Info(lmp).has_style("compute", "fabric/superellipsoid");
    destroy(lmp);
    return ok;
}

// the number of contacts in the solver statistics that pair granular/superellipsoid prints at
// the end of a run (for "run 0": those of the one force computation)
double statistics_contacts(const std::string &out)
{
    std::smatch m;
    const std::regex line("midway solves, ([0-9]+) contacts");
    EXPECT_TRUE(std::regex_search(out, m, line)) << out;
    return std::stod(m[1]);
}

PerAtom per_atom(LAMMPS *lmp, const std::string &id)
{
    auto *c = lmp->modify->get_compute_by_id(id);
    PerAtom out;
    for (int i = 0; i < lmp->atom->nlocal; i++)
        out[lmp->atom->tag[i]] = c->vector_atom[i];
    return out;
}

double total(const PerAtom &a)
{
    double sum = 0.0;
    for (const auto &p : a)
        sum += p.second;
    return sum;
}

Tensors fabric(LAMMPS *lmp, const std::string &id, double *ncontacts = nullptr)
{
    auto *c = lmp->modify->get_compute_by_id(id);
    c->compute_vector();
    if (ncontacts) *ncontacts = c->compute_scalar();
    return Tensors(c->vector, c->vector + c->size_vector);
}

double max_diff(const Tensors &a, const Tensors &b)
{
    EXPECT_EQ(a.size(), b.size());
    double m = 0.0;
    for (size_t k = 0; k < a.size(); k++)
        m = std::max(m, std::fabs(a[k] - b[k]));
    return m;
}

// --------------------------------------------------------------------------
// the dense pile: 100 ellipsoids and (4,3) grains, 200 steps into a run (contact histories
// and overlaps of all sizes), periodic, newton on
// --------------------------------------------------------------------------

const char *const COEFF_1 =
    "hooke 5000.0 30.0 tangential linear_history 2000.0 0.5 0.5 damping mass_velocity";
const char *const COEFF_2 =
    "hooke 4000.0 20.0 tangential linear_history 1500.0 0.5 0.3 damping mass_velocity";

std::vector<std::string> pile(const std::string &suffix = "")
{
    std::vector<std::string> c = {"units lj", "atom_style ellipsoid superellipsoid",
                                  "atom_modify map array", "comm_modify vel yes"};
    if (!suffix.empty()) c.emplace_back("package omp 2");
    for (const std::string &line : dense_packing("0 5 0 5 0 4"))
        c.push_back(line);
    for (const std::string &line :
         {std::string("pair_style granular/superellipsoid") + suffix,
          std::string("pair_coeff 1 1 ") + COEFF_1, std::string("pair_coeff 2 2 ") + COEFF_2,
          std::string("timestep 0.0002"), std::string("neighbor 0.3 bin"),
          std::string("neigh_modify every 1 delay 0 check yes"),
          std::string("fix 1 all nve/asphere"), std::string("group type1 type 1"),
          std::string("group type2 type 2"), std::string("run 200 post no")})
        c.push_back(line);
    return c;
}

// every tensor of compute fabric
const char *const ALL_TENSORS = "contact branch force/normal force/tangential";

// hostile-user finding: the computes refused the /omp variant of the pair style; with it they
// find the same contacts and fabric
TEST(ComputeSuperellipsoidContacts, with_the_omp_pair_style)
{
    if (!have_styles()) GTEST_SKIP();
    {
        LAMMPS *probe = make_lammps();
        const bool omp = Info(probe).has_style("pair", "granular/superellipsoid/omp");
        destroy(probe);
        if (!omp) GTEST_SKIP() << "no OPENMP package";
    }
    std::vector<double> values[2];
    for (int k = 0; k < 2; k++) {
        LAMMPS *lmp = make_lammps();
        run_capture(lmp, pile(k ? "/omp" : ""));
        run_capture(lmp, {"compute ca all contact/atom/superellipsoid",
                          "compute sa all reduce sum c_ca",
                          std::string("compute fab all fabric/superellipsoid radius ") + ALL_TENSORS,
                          "thermo_style custom step c_sa c_fab[1]", "run 0 post no"});
        auto *sum = lmp->modify->get_compute_by_id("sa");
        values[k].push_back(sum->compute_scalar());
        auto *fab = lmp->modify->get_compute_by_id("fab");
        fab->compute_vector();
        for (int m = 0; m < fab->size_vector; m++) values[k].push_back(fab->vector[m]);
        destroy(lmp);
    }
    ASSERT_GT(values[0][0], 10.0);
    ASSERT_EQ(values[0].size(), values[1].size());
    EXPECT_EQ(values[0][0], values[1][0]);
    for (size_t m = 1; m < values[0].size(); m++)
        EXPECT_NEAR(values[1][m], values[0][m], 1e-10 * (1.0 + std::fabs(values[0][m]))) << m;
}

// (a) the per-atom counts are the pair style's contacts: twice the contacts of its statistics
// in total, and atom by atom those its contact() finds over its neighbor list (also with a
// group2-ID); LAMMPS' compute contact/atom counts the overlapping bounding spheres
TEST(ComputeSuperellipsoidContacts, counts_are_the_pair_styles_contacts)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run_capture(lmp, pile());
    const std::string out =
        run_capture(lmp, {"compute ca all contact/atom/superellipsoid",
                          "compute c12 type1 contact/atom/superellipsoid type2",
                          "compute cl all contact/atom", "compute sa all reduce sum c_ca",
                          "compute s12 all reduce sum c_c12", "compute sl all reduce sum c_cl",
                          "thermo_style custom step c_sa c_s12 c_sl", "run 0 post no"});
    const double ncontacts = statistics_contacts(out);
    const PerAtom ours = per_atom(lmp, "ca"), ours12 = per_atom(lmp, "c12");
    const PerAtom lammps = per_atom(lmp, "cl");

    // every pair of the pair style's list that its contact() finds touching, by atom ID
    auto *pair = dynamic_cast<LAMMPS_NS::PairGranularSuperellipsoid *>(lmp->force->pair);
    ASSERT_NE(pair, nullptr);
    PerAtom expected, expected12;
    for (const auto &p : ours) {
        expected[p.first]   = 0.0;
        expected12[p.first] = 0.0;
    }
    const auto *tag  = lmp->atom->tag;
    const auto *type = lmp->atom->type;
    LAMMPS_NS::PairGranularSuperellipsoid::ContactReport report;
    auto *list = pair->list;
    int npairs = 0;
    for (int ii = 0; ii < list->inum; ii++) {
        const int i = list->ilist[ii];
        for (int jj = 0; jj < list->numneigh[i]; jj++) {
            const int j = list->firstneigh[i][jj] & NEIGHMASK;
            if (!pair->contact(i, j, report)) continue;
            npairs++;
            expected[tag[i]] += 1.0;
            expected[tag[j]] += 1.0;
            if (type[i] == 1 && type[j] == 2) expected12[tag[i]] += 1.0;
            if (type[j] == 1 && type[i] == 2) expected12[tag[j]] += 1.0;
        }
    }

    ASSERT_GT(ncontacts, 80.0);
    EXPECT_EQ(npairs, ncontacts);
    EXPECT_EQ(total(ours), 2.0 * ncontacts);
    EXPECT_EQ(ours, expected);
    EXPECT_EQ(ours12, expected12);
    EXPECT_GT(total(ours12), 0.1 * total(ours));

    // LAMMPS' count: the bounding spheres, far more for every kind of grain here
    int differ = 0;
    for (const auto &p : lammps)
        if (p.second != ours.at(p.first)) differ++;
    if (verbose)
        std::cout << "contacts: pair style " << ncontacts << ", per-atom sum " << total(ours)
                  << ", compute contact/atom " << total(lammps) << ", " << differ << " of "
                  << lammps.size() << " atoms differ\n";
    EXPECT_GT(total(lammps), 2.0 * total(ours));
    EXPECT_GT(differ, 90);
    destroy(lmp);
}

// --------------------------------------------------------------------------
// (b) the fabric tensors: compute fabric's definitions summed by hand over the contacts of
// compute pair/local (force = F_n, p1-p3 the tangential force, p10-p12 x_i - x_j, p13-p15
// the contact normal n; zero for pairs not in contact)
// --------------------------------------------------------------------------

struct BruteFabric {
    double ncontacts = 0.0;
    double phi[6]    = {0.0};
    Tensors tensors; // contact, branch, force/normal, force/tangential
};

double contract(const double *a, const double *n)
{
    return a[0] * n[0] * n[0] + a[1] * n[1] * n[1] + a[2] * n[2] * n[2] +
           2.0 * (a[3] * n[0] * n[1] + a[4] * n[0] * n[2] + a[5] * n[1] * n[2]);
}

void add_dyad(double *t, double w, const double *u)
{
    const int a[6] = {0, 1, 2, 0, 0, 1}, b[6] = {0, 1, 2, 1, 2, 2};
    for (int k = 0; k < 6; k++)
        t[k] += w * u[a[k]] * u[b[k]];
}

void deviator(const double *t, double scale, double *out)
{
    const double third = (t[0] + t[1] + t[2]) / 3.0;
    for (int k = 0; k < 6; k++)
        out[k] = scale * (t[k] - (k < 3 ? third : 0.0));
}

BruteFabric brute_fabric(LAMMPS *lmp, const std::string &pair_local)
{
    auto *c = lmp->modify->get_compute_by_id(pair_local);
    c->compute_local();
    struct Row {
        double fn, ft, d[3], n[3];
    };
    std::vector<Row> rows;
    for (int r = 0; r < c->size_local_rows; r++) {
        const double *v = c->array_local[r];
        Row row;
        row.fn = v[0];
        row.ft = sqrt(v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
        for (int k = 0; k < 3; k++) {
            row.d[k] = v[4 + k];
            row.n[k] = v[7 + k];
        }
        if (row.n[0] * row.n[0] + row.n[1] * row.n[1] + row.n[2] * row.n[2] > 0.5)
            rows.push_back(row);
    }
    BruteFabric b;
    b.ncontacts = rows.size();
    for (const Row &r : rows)
        add_dyad(b.phi, 1.0 / b.ncontacts, r.n);
    double C[6], D[6] = {0.0}, N[6] = {0.0}, T[6] = {0.0};
    deviator(b.phi, 7.5, C);
    for (const Row &r : rows) {
        const double w    = 1.0 / (b.ncontacts * (1.0 + contract(C, r.n)));
        const double dlen = sqrt(r.d[0] * r.d[0] + r.d[1] * r.d[1] + r.d[2] * r.d[2]);
        add_dyad(D, w / dlen, r.d);
        add_dyad(N, w * r.fn, r.n);
        add_dyad(T, w * r.ft, r.n);
    }
    const double trD = D[0] + D[1] + D[2], trN = N[0] + N[1] + N[2];
    double B[6], FN[6], FT[6];
    deviator(D, 7.5 / trD, B);
    deviator(N, 7.5 / trN, FN);
    deviator(T, 5.0 / trN, FT);
    for (const double *t : {C, B, FN, FT})
        b.tensors.insert(b.tensors.end(), t, t + 6);
    return b;
}


TEST(ComputeSuperellipsoidContacts, fabric_is_the_sum_over_pair_local_contacts)
{
    if (!have_styles()) GTEST_SKIP();
    LAMMPS *lmp = make_lammps();
    run_capture(lmp, pile());
    const std::string pl  = " pair/local force p1 p2 p3 p10 p11 p12 p13 p14 p15";
    const std::string out = run_capture(
        lmp, {std::string("compute fab all fabric/superellipsoid radius ") + ALL_TENSORS,
              // the 2-2 contacts, by type filter or by group (the cutoff keyword makes no
              // difference)
              std::string("compute fab22 all fabric/superellipsoid type ") + ALL_TENSORS +
                  " type/include 2 2",
              std::string("compute fabg2 type2 fabric/superellipsoid radius ") + ALL_TENSORS,
              std::string("compute fl all fabric radius ") + ALL_TENSORS, "compute pl all" + pl,
              "compute plg2 type2" + pl, "run 0 post no"});
    const double ncontacts = statistics_contacts(out);

    double nc = 0.0, nc22 = 0.0, ncl = 0.0;
    const Tensors ours   = fabric(lmp, "fab", &nc);
    const Tensors ours22 = fabric(lmp, "fab22", &nc22), oursg2 = fabric(lmp, "fabg2");
    const Tensors lammps    = fabric(lmp, "fl", &ncl);
    const BruteFabric brute = brute_fabric(lmp, "pl"), brute22 = brute_fabric(lmp, "plg2");

    EXPECT_EQ(nc, ncontacts);
    EXPECT_EQ(brute.ncontacts, ncontacts);
    EXPECT_EQ(nc22, brute22.ncontacts);
    ASSERT_GT(brute22.ncontacts, 20.0);
    // phi has trace 1 (unit normals), so the contact tensor 15/2 (phi - tr(phi)/3 I) has 0
    EXPECT_NEAR(brute.phi[0] + brute.phi[1] + brute.phi[2], 1.0, 1.0e-14);
    EXPECT_NEAR(ours[0] + ours[1] + ours[2], 0.0, 1.0e-13);

    const double error   = max_diff(ours, brute.tensors);
    const double error22 = std::max(max_diff(ours22, brute22.tensors), max_diff(oursg2, ours22));
    if (verbose) {
        std::cout << "fabric: " << nc << " contacts (compute fabric " << ncl
                  << "), max |ours - brute force| " << error << " (2-2: " << error22
                  << "), max |ours - compute fabric| " << max_diff(ours, lammps) << "\n";
        for (double v : ours)
            std::cout << v << " ";
        std::cout << "\n";
    }
    EXPECT_LT(error, 1.0e-12);
    EXPECT_LT(error22, 1.0e-12);
    // every tensor is there (the tangential one too: friction and tangential damping)
    for (int t = 0; t < 4; t++) {
        double m = 0.0;
        for (int k = 0; k < 6; k++)
            m = std::max(m, std::fabs(ours[6 * t + k]));
        EXPECT_GT(m, 0.02) << "tensor " << t;
    }

    // compute fabric: the bounding spheres and the line of centres
    EXPECT_GT(ncl, 2.0 * nc);
    EXPECT_GT(max_diff(ours, lammps), 0.1);
    destroy(lmp);
}

// --------------------------------------------------------------------------
// (c) spheres: shape D D D, block 2 2 with our pair style and computes against atom_style
// sphere, pair granular and LAMMPS' computes, on the same jostled packing in which some
// neighbours touch and some do not. No damping: LAMMPS' computes read the ghosts' velocities
// of the start of the step, ours the current ones, which matters for damped forces only.
// --------------------------------------------------------------------------

std::vector<std::string> sphere_packing(bool ellipsoid)
{
    std::vector<std::string> c = {
        "units lj",
        ellipsoid ? "atom_style ellipsoid superellipsoid" : "atom_style sphere",
        "atom_modify map array",
        "comm_modify vel yes",
        "lattice sc 1.0",
        "region box block 0 5 0 5 0 4",
        "create_box 1 box",
        "create_atoms 1 box",
        "change_box all x scale 0.97 y scale 0.97 z scale 0.97 remap",
        "displace_atoms all random 0.06 0.06 0.06 8123 units box",
        ellipsoid ? "set group all shape 1.0 1.0 1.0" : "set group all diameter 1.0",
        "set group all mass 1.0",
        "velocity all create 1.0 4928459 loop geom",
        "timestep 0.0005",
        "neighbor 0.3 bin",
        // translation only, as the sphere limit of the pair style's own test
        "fix 1 all nve",
    };
    const std::string coeff = "hooke 2000.0 0.0 tangential linear_history 800.0 0.0 0.4";
    if (ellipsoid) {
        c.emplace_back("set group all block 2.0 2.0");
        c.emplace_back("pair_style granular/superellipsoid");
        c.emplace_back("pair_coeff * * " + coeff + " damping mass_velocity");
        c.emplace_back("compute ca all contact/atom/superellipsoid");
        c.emplace_back(std::string("compute fab all fabric/superellipsoid radius ") + ALL_TENSORS);
    } else {
        c.emplace_back("pair_style granular");
        c.emplace_back("pair_coeff * * " + coeff + " damping mass_velocity");
        c.emplace_back("compute ca all contact/atom");
        c.emplace_back(std::string("compute fab all fabric radius ") + ALL_TENSORS);
    }
    c.emplace_back("compute sum all reduce sum c_ca");
    c.emplace_back("thermo_style custom step c_sum c_fab c_fab[1] c_fab[13] c_fab[19]");
    c.emplace_back("thermo 50");
    c.emplace_back("run 150 post no");
    return c;
}

TEST(ComputeSuperellipsoidContacts, sphere_limit_equals_lammps_computes)
{
    if (!have_styles(true)) GTEST_SKIP();
    LAMMPS *sph = make_lammps();
    LAMMPS *ell = make_lammps();
    run_capture(sph, sphere_packing(false));
    run_capture(ell, sphere_packing(true));

    const PerAtom counts_sph = per_atom(sph, "ca"), counts_ell = per_atom(ell, "ca");
    double nc_sph = 0.0, nc_ell = 0.0;
    const Tensors fab_sph = fabric(sph, "fab", &nc_sph), fab_ell = fabric(ell, "fab", &nc_ell);

    // a packing where the contact number varies
    double lowest = 100.0, highest = 0.0;
    for (const auto &p : counts_ell) {
        lowest  = std::min(lowest, p.second);
        highest = std::max(highest, p.second);
    }
    EXPECT_LE(lowest, 3.0);
    EXPECT_GE(highest, 5.0);
    EXPECT_EQ(counts_sph, counts_ell);
    EXPECT_EQ(nc_sph, nc_ell);
    EXPECT_EQ(nc_ell, total(counts_ell) / 2.0);

    const double error = max_diff(fab_sph, fab_ell);
    if (verbose) {
        std::cout << "sphere limit: " << nc_ell << " contacts, counts " << lowest << " to "
                  << highest << ", max fabric difference " << error << "\n";
        for (double v : fab_ell)
            std::cout << v << " ";
        std::cout << "\n";
    }
    EXPECT_LT(error, 1.0e-10);
    EXPECT_GT(std::fabs(fab_ell[18]) + std::fabs(fab_ell[19]), 1.0e-3); // tangential tensor
    destroy(sph);
    destroy(ell);
}

// --------------------------------------------------------------------------
// (e) errors, and the warning of the pair style about LAMMPS' sphere computes
// --------------------------------------------------------------------------

class ComputeSuperellipsoidContactsErrors : public LAMMPSTest {
protected:
    void InitSystem() override
    {
        if (!info->has_style("compute", "contact/atom/superellipsoid")) GTEST_SKIP();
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
        END_HIDE_OUTPUT();
    }

    void use_our_pair_style()
    {
        BEGIN_HIDE_OUTPUT();
        command("pair_style granular/superellipsoid");
        command(std::string("pair_coeff * * ") + COEFF_1);
        END_HIDE_OUTPUT();
    }
};

TEST_F(ComputeSuperellipsoidContactsErrors, arguments)
{
    TEST_FAILURE(".*ERROR: Illegal compute contact/atom/superellipsoid command: expected at most "
                 "one argument .group2-ID., got 2.*",
                 command("compute c all contact/atom/superellipsoid all all"););
    TEST_FAILURE(".*ERROR: Compute contact/atom/superellipsoid group2-ID foo does not exist.*",
                 command("compute c all contact/atom/superellipsoid foo"););

    TEST_FAILURE(".*ERROR: Illegal compute fabric/superellipsoid command: missing argument.*",
                 command("compute f all fabric/superellipsoid"););
    TEST_FAILURE(".*ERROR: Illegal compute fabric/superellipsoid command: missing argument.*",
                 command("compute f all fabric/superellipsoid radius"););
    TEST_FAILURE(".*ERROR: Illegal compute fabric/superellipsoid cutoff sphere: expected type or "
                 "radius.*",
                 command("compute f all fabric/superellipsoid sphere contact"););
    TEST_FAILURE(".*ERROR: Unknown compute fabric/superellipsoid keyword: normal.*",
                 command("compute f all fabric/superellipsoid radius contact normal"););
    TEST_FAILURE(".*ERROR: Illegal compute fabric/superellipsoid type/include command: missing "
                 "argument.*",
                 command("compute f all fabric/superellipsoid radius contact type/include 1"););
    TEST_FAILURE(".*ERROR: Numeric index 3 is out of bounds .1-2.*",
                 command("compute f all fabric/superellipsoid radius contact type/include 3 1"););
    TEST_FAILURE(".*ERROR: Compute fabric/superellipsoid needs at least one tensor: contact, "
                 "branch, force/normal or force/tangential.*",
                 command("compute f all fabric/superellipsoid radius type/include 1 1"););

    // accepted: the group2-ID, every keyword, both cutoff words
    BEGIN_HIDE_OUTPUT();
    command("group two type 2");
    command("compute c all contact/atom/superellipsoid two");
    command("compute f1 all fabric/superellipsoid type contact branch force/normal "
            "force/tangential type/include 1 1*2 type/include 2 2");
    command("compute f2 all fabric/superellipsoid radius force/tangential contact");
    END_HIDE_OUTPUT();
    EXPECT_EQ(lmp->modify->get_compute_by_id("f1")->size_vector, 24);
    EXPECT_EQ(lmp->modify->get_compute_by_id("f2")->size_vector, 12);
}

// an init that fails leaves the pair style's neighbor request behind: one failing run per
// LAMMPS instance

TEST_F(ComputeSuperellipsoidContactsErrors, contact_atom_needs_our_pair_style)
{
    BEGIN_HIDE_OUTPUT();
    command("compute c all contact/atom/superellipsoid");
    command("compute sc all reduce sum c_c");
    command("thermo_style custom step c_sc");
    command("pair_style zero 2.0");
    command("pair_coeff * *");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Compute contact/atom/superellipsoid requires pair_style "
                 "granular/superellipsoid .for spherical particles use compute contact/atom.*",
                 command("run 0 post no"););
}

TEST_F(ComputeSuperellipsoidContactsErrors, fabric_needs_our_pair_style)
{
    BEGIN_HIDE_OUTPUT();
    command("compute f all fabric/superellipsoid radius contact");
    command("thermo_style custom step c_f");
    END_HIDE_OUTPUT();
    // no pair style at all
    TEST_FAILURE(".*ERROR: Compute fabric/superellipsoid requires pair_style "
                 "granular/superellipsoid .for spherical particles use compute fabric.*",
                 command("run 0 post no"););
}

TEST_F(ComputeSuperellipsoidContactsErrors, not_as_hybrid_sub_style)
{
    BEGIN_HIDE_OUTPUT();
    command("compute c all contact/atom/superellipsoid");
    command("compute sc all reduce sum c_c");
    command("thermo_style custom step c_sc");
    command("pair_style hybrid granular/superellipsoid zero 2.0");
    command(std::string("pair_coeff 1 1 granular/superellipsoid ") + COEFF_1);
    command("pair_coeff 1 2 zero");
    command("pair_coeff 2 2 zero");
    END_HIDE_OUTPUT();
    TEST_FAILURE(".*ERROR: Compute contact/atom/superellipsoid requires pair_style "
                 "granular/superellipsoid as the only pair style, not as a sub-style of "
                 "pair_style hybrid.*",
                 command("run 0 post no"););
}

// with it, the two touching grains of the fixture: one contact each
TEST_F(ComputeSuperellipsoidContactsErrors, with_our_pair_style)
{
    use_our_pair_style();
    BEGIN_HIDE_OUTPUT();
    command("compute c all contact/atom/superellipsoid");
    command("compute f all fabric/superellipsoid radius contact");
    command("compute sc all reduce sum c_c");
    command("thermo_style custom step c_sc c_f");
    command("run 0 post no");
    END_HIDE_OUTPUT();
    EXPECT_EQ(lmp->modify->get_compute_by_id("f")->compute_scalar(), 1.0);
    EXPECT_EQ(lmp->modify->get_compute_by_id("sc")->compute_scalar(), 2.0);
}

TEST_F(ComputeSuperellipsoidContactsErrors, warns_about_sphere_computes_once)
{
    use_our_pair_style();
    BEGIN_HIDE_OUTPUT();
    command("compute c all contact/atom/superellipsoid");
    command("compute f all fabric/superellipsoid radius contact");
    END_HIDE_OUTPUT();
    const std::string warning = "WARNING: Pair style granular/superellipsoid: compute";
    auto runs                 = [&](int n) {
        ::testing::internal::CaptureStdout();
        for (int k = 0; k < n; k++)
            command("run 0 post no");
        auto out = ::testing::internal::GetCapturedStdout();
        if (verbose) std::cout << out;
        int count = 0;
        for (size_t at = out.find(warning); at != std::string::npos; at = out.find(warning, at + 1))
            count++;
        return std::make_pair(count, out);
    };
    // our computes alone: no warning
    EXPECT_EQ(runs(2).first, 0);

    // LAMMPS' computes: named in one warning over several runs, again when another is added
    BEGIN_HIDE_OUTPUT();
    command("compute cl all contact/atom");
    END_HIDE_OUTPUT();
    auto warned = runs(3);
    EXPECT_EQ(warned.first, 1);
    EXPECT_THAT(warned.second,
                ContainsRegex("WARNING: Pair style granular/superellipsoid: compute.s. cl "
                              ".contact/atom. count the pairs whose bounding spheres overlap as "
                              "contacts and take the line of centres as their normal, which is "
                              "wrong for non-spherical particles; use compute "
                              "contact/atom/superellipsoid and compute fabric/superellipsoid "
                              "instead"));
    BEGIN_HIDE_OUTPUT();
    command("compute fl all fabric type contact");
    END_HIDE_OUTPUT();
    warned = runs(2);
    EXPECT_EQ(warned.first, 1);
    EXPECT_THAT(warned.second, ContainsRegex("compute.s. cl .contact/atom. fl .fabric. count"));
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
