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

// GranularModelSuperellipsoid::compute(), the adapter between our contact geometry and
// LAMMPS' granular sub-models, fed with hand-made contacts: values computed by hand from
// the models' formulas, the Coulomb cap and Luding's eq. 20, the history rotation (Luding
// eq. 17), friction opposing sliding, rolling and twisting resistance, adhesion, heat, and
// the conservation of angular momentum through the branch vectors.

#include "granular_model_superellipsoid.h"

#include "gran_sub_mod.h"
#include "gran_sub_mod_damping.h"
#include "gran_sub_mod_normal.h"
#include "gran_sub_mod_rolling.h"
#include "gran_sub_mod_tangential.h"
#include "input.h"
#include "lammps.h"
#include "utils.h"

#include "gmock/gmock.h"
#include "gtest/gtest.h"

#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <mpi.h>
#include <random>
#include <string>
#include <vector>

bool verbose = false;

using LAMMPS_NS::LAMMPS;
using LAMMPS_NS::Granular_NS::GranularModelSuperellipsoid;
using Model = GranularModelSuperellipsoid;

namespace {

using Vec = std::array<double, 3>;

class GranularModelSuperellipsoidTest : public ::testing::Test {
protected:
    LAMMPS *lmp = nullptr;

    void SetUp() override
    {
        LAMMPS::argv args = {"GMSE", "-log", "none", "-echo", "none", "-screen", "none", "-nocite"};
        lmp               = new LAMMPS(args, MPI_COMM_WORLD);
        lmp->input->one("units lj");
    }

    void TearDown() override { delete lmp; }

    // a model from pair_coeff's words after "I J", its sub-models' histories one after the
    // other (as the pair style lays them out), with time step dt and a zeroed history
    std::unique_ptr<Model> model(const std::string &coeffs, double dt = 1.0e-2)
    {
        auto m     = std::make_unique<Model>(lmp);
        auto words = LAMMPS_NS::utils::split_words(coeffs);
        std::vector<char *> argv;
        for (auto &w : words)
            argv.push_back(&w[0]);
        const int narg = static_cast<int>(argv.size());
        EXPECT_EQ(m->parse(argv.data(), 0, narg, "test", nullptr), narg) << coeffs;
        int offset = 0;
        for (auto *sub : m->sub_models) {
            sub->history_index = offset;
            offset += sub->size_history;
        }
        m->dt             = dt;
        m->history_update = 1;
        history.assign(offset + 1, 0.0);
        return m;
    }

    std::vector<double> history;
};

// i at the origin, j above it: the normal from i to j is +z, LAMMPS' nx (from j to i) is -z;
// the contact point 1 above i and 0.8 below j, overlap 0.01, contact radius 0.05, both at
// rest; curvature radius 0.3
Model::Contact contact(double delta = 0.01, double a = 0.05)
{
    Model::Contact c{};
    c.nx[2]            = -1.0;
    c.delta            = delta;
    c.curvature_radius = 0.3;
    c.contact_radius   = a;
    c.radius_cap       = 1.0;
    c.branch_i[2]      = 1.0;
    c.branch_j[2]      = -0.8;
    c.meff             = 0.5;
    return c;
}

Vec vec(const double *v)
{
    return {v[0], v[1], v[2]};
}

// kn = 1000, eta_n0 = 50 with the normal model given; kt = 100, x_gamma_t = 0.5, mu given
std::string coefficients(const std::string &normal, const std::string &tangential, double mu,
                         const std::string &rest = "")
{
    return fmt::format("{} 1000.0 50.0 tangential {} 100.0 0.5 {} {}", normal, tangential, mu,
                       rest);
}

} // namespace

// hooke: F_ne = kn delta = 10; mass_velocity: eta_n = eta_n0 meff = 25; j approaching at
// 0.2: F_n = 10 + 25 * 0.2 = 15, pushing i along -z; a central contact: no torque
TEST_F(GranularModelSuperellipsoidTest, hooke_mass_velocity)
{
    // the inline path, then the sub-models (which also give the damping prefactor)
    for (int path : {1, 0}) {
        auto m = model(coefficients("hooke", "linear_history", 1.0, "damping mass_velocity"));
        m->inline_path   = path;
        Model::Contact c = contact();
        c.vj[2]          = -0.2;
        m->compute(c, history.data());
        EXPECT_DOUBLE_EQ(m->Fnormal, 10.0);
        if (!path) EXPECT_DOUBLE_EQ(m->damping_model->get_damp_prefactor(), 25.0);
        EXPECT_DOUBLE_EQ(m->Fntot, 15.0);
        EXPECT_DOUBLE_EQ(m->forces[2], -15.0);
        EXPECT_EQ(m->forces[0], 0.0);
        for (int k = 0; k < 3; k++) {
            EXPECT_EQ(m->torquesi[k], 0.0);
            EXPECT_EQ(m->torquesj[k], 0.0);
        }
    }
}

// hertz: F_ne = kn a delta = 1000 0.05 0.01 = 0.5; viscoelastic (the default):
// eta_n = eta_n0 a meff = 1.25; i moving into j at 0.4: F_n = 0.5 + 1.25 0.4 = 1
TEST_F(GranularModelSuperellipsoidTest, hertz_viscoelastic)
{
    for (int path : {1, 0}) {
        auto m           = model(coefficients("hertz", "linear_history", 1.0));
        m->inline_path   = path;
        Model::Contact c = contact();
        c.vi[2]          = 0.4;
        m->compute(c, history.data());
        EXPECT_DOUBLE_EQ(m->Fnormal, 0.5);
        if (!path) EXPECT_DOUBLE_EQ(m->damping_model->get_damp_prefactor(), 1.25);
        EXPECT_DOUBLE_EQ(m->Fntot, 1.0);
        EXPECT_DOUBLE_EQ(m->forces[2], -1.0);
    }
}

// separating fast (j at (0.3, 0, 1)): F_n = 10 - 25 = -15 (attractive) unless limit_damping
// clips it to 0; the Coulomb limit mu |F_n| = 1.5 (or 0) caps the tangential trial force
// kt dt 0.3 + 12.5 0.3 = 4.05, which pushes i along +x (j slides away along +x)
TEST_F(GranularModelSuperellipsoidTest, limit_damping)
{
    for (bool limit : {false, true}) {
        auto m = model(
            coefficients("hooke", "linear_history", 0.1,
                         std::string("damping mass_velocity") + (limit ? " limit_damping" : "")));
        Model::Contact c = contact();
        c.vj[0]          = 0.3;
        c.vj[2]          = 1.0;
        m->compute(c, history.data());
        EXPECT_DOUBLE_EQ(m->Fntot, limit ? 0.0 : -15.0);
        EXPECT_DOUBLE_EQ(m->forces[2], limit ? 0.0 : 15.0);
        EXPECT_NEAR(m->forces[0], limit ? 0.0 : 1.5, 1e-14);
    }
}

// linear_history: i slides at (0.1, 0, 0) relative to j, dt = 0.01: xi = 1e-3 along x,
// eta_t = 0.5 25 = 12.5, trial F_t = -100 1e-3 - 12.5 0.1 = -1.35 on i (against its
// sliding). mu = 0.1: F_crit = 1, F_t = -1 and xi = -(F_t + eta_t v_s) / kt = -0.0025
// (Luding eq. 20). Torques through the branch vectors: r_ci x F_i = (0, -1.35, 0) on i and
// r_cj x (-F_i) = (0, -0.8 1.35, 0) on j
TEST_F(GranularModelSuperellipsoidTest, linear_history_coulomb_cap)
{
    {
        auto m = model(coefficients("hooke", "linear_history", 1.0, "damping mass_velocity"));
        Model::Contact c = contact();
        c.vi[0]          = 0.1;
        m->compute(c, history.data());
        EXPECT_DOUBLE_EQ(history[0], 1e-3);
        EXPECT_NEAR(m->forces[0], -1.35, 1e-14);
        EXPECT_DOUBLE_EQ(m->forces[2], -10.0);
        EXPECT_NEAR(m->torquesi[1], -1.35, 1e-14);
        EXPECT_NEAR(m->torquesj[1], -0.8 * 1.35, 1e-14);
        EXPECT_EQ(m->torquesi[0], 0.0);
        EXPECT_EQ(m->torquesi[2], 0.0);
    }
    {
        auto m = model(coefficients("hooke", "linear_history", 0.1, "damping mass_velocity"));
        Model::Contact c = contact();
        c.vi[0]          = 0.1;
        m->compute(c, history.data());
        EXPECT_NEAR(m->forces[0], -1.0, 1e-14);
        EXPECT_NEAR(history[0], -0.0025, 1e-16);
        // a step that does not advance the history (run setup): no increment, the cap still
        // rescales it as pair granular does: F_t = -100 0.05 - 1.25 -> -1, xi = -0.0025
        m->history_update = 0;
        history[0]        = 0.05;
        m->compute(c, history.data());
        EXPECT_NEAR(m->forces[0], -1.0, 1e-14);
        EXPECT_NEAR(history[0], -(-1.0 + 1.25) / 100.0, 1e-16);
    }
}

// Luding eq. 17: the stored displacement is turned into the tangent plane keeping its
// length: (0.3, 0, 0.4) -> (0.5, 0, 0), F_t = -50; for random normals it stays as long and
// ends in the plane
TEST_F(GranularModelSuperellipsoidTest, history_rotation_keeps_length)
{
    auto m = model(coefficients("hooke", "linear_history", 10.0, "damping mass_velocity"));
    Model::Contact c = contact();
    history[0]       = 0.3;
    history[2]       = 0.4;
    m->compute(c, history.data());
    EXPECT_NEAR(history[0], 0.5, 1e-15);
    EXPECT_EQ(history[2], 0.0);
    EXPECT_NEAR(m->forces[0], -50.0, 1e-12);

    auto mr = model(coefficients("hooke", "linear_history", 10.0, "damping mass_velocity"), 0.0);
    std::mt19937 rng(3);
    std::normal_distribution<double> gauss;
    for (int t = 0; t < 1000; t++) {
        Model::Contact r = contact();
        double len       = 0.0;
        for (int k = 0; k < 3; k++) {
            r.nx[k] = gauss(rng);
            len += r.nx[k] * r.nx[k];
        }
        for (double &v : r.nx)
            v /= sqrt(len);
        double h[3]         = {1e-3 * gauss(rng), 1e-3 * gauss(rng), 1e-3 * gauss(rng)};
        const double before = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        history.assign(history.size(), 0.0);
        std::copy(h, h + 3, history.begin());
        mr->compute(r, history.data());
        const double after =
            sqrt(history[0] * history[0] + history[1] * history[1] + history[2] * history[2]);
        EXPECT_NEAR(after, before, 1e-15);
        EXPECT_LT(std::fabs(history[0] * r.nx[0] + history[1] * r.nx[1] + history[2] * r.nx[2]),
                  1e-15);
    }
}

// classic (pair gran/hooke/history, gran/hertz/history): increment, then project onto the
// tangent plane without rescaling: (0.3, 0, 0.4) -> (0.3, 0, 0); the stiffness is kt with
// hooke (linear_history_classic) and kt a with hertz (mindlin_classic); the Coulomb cap sets
// xi = -(F_t + eta_t v_s) / kt
TEST_F(GranularModelSuperellipsoidTest, classic_shear_history)
{
    for (const char *normal : {"hooke", "hertz"}) {
        auto m = model(coefficients(normal, "classic", 100.0, "damping mass_velocity"));
        EXPECT_EQ(m->tangential_model->name,
                  normal[1] == 'o' ? "linear_history_classic" : "mindlin_classic");
        history[0] = 0.3;
        history[2] = 0.4;
        m->compute(contact(), history.data());
        EXPECT_DOUBLE_EQ(history[0], 0.3);
        EXPECT_DOUBLE_EQ(history[2], 0.0);
        const double k = (normal[1] == 'e') ? 100.0 * 0.05 : 100.0;
        EXPECT_NEAR(m->forces[0], -k * 0.3, 1e-12) << normal;
    }
    auto m     = model(coefficients("hooke", "classic", 0.01, "damping mass_velocity"));
    history[0] = 0.3;
    m->compute(contact(), history.data());
    EXPECT_NEAR(m->forces[0], -0.1, 1e-14);
    EXPECT_NEAR(history[0], 0.1 / 100.0, 1e-16);
}

// mindlin: kt scaled by the contact radius, F_t = -kt a xi - eta_t v_s; mindlin/force
// accumulates the force -kt a v_s dt itself; mindlin_rescale shrinks xi with the contact
// radius on unloading (a < the last step's a, stored after xi); NULL kt: 8 G* from the
// material (G* = E / (4 (2 - nu) (1 + nu)) for two equal particles)
TEST_F(GranularModelSuperellipsoidTest, mindlin_variants)
{
    Model::Contact c = contact();
    c.vi[0]          = 0.1;
    {
        auto m = model(coefficients("hertz", "mindlin", 1.0));
        m->compute(c, history.data());
        // damping prefactor (viscoelastic) 50 0.5 0.05 = 1.25, eta_t = 0.625
        EXPECT_NEAR(m->forces[0], -100.0 * 0.05 * 1e-3 - 0.625 * 0.1, 1e-15);
        EXPECT_DOUBLE_EQ(history[0], 1e-3);
    }
    {
        auto m = model(coefficients("hertz", "mindlin/force", 1.0));
        m->compute(c, history.data());
        EXPECT_NEAR(history[0], -100.0 * 0.05 * 0.1 * 1e-2, 1e-16);
        EXPECT_NEAR(m->forces[0], -100.0 * 0.05 * 1e-3 - 0.625 * 0.1, 1e-15);
    }
    {
        auto m     = model(coefficients("hertz", "mindlin_rescale", 1.0));
        history[0] = 2e-3;
        history[3] = 0.1; // the last step's contact radius, twice today's
        m->compute(c, history.data());
        EXPECT_NEAR(history[0], 1e-3 + 1e-3, 1e-16); // halved, then incremented
        EXPECT_DOUBLE_EQ(history[3], 0.05);
    }
    {
        const double E = 1.0e5, nu = 0.3;
        auto m =
            model(fmt::format("hertz/material {} 50.0 {} tangential mindlin NULL 0.5 1.0", E, nu));
        EXPECT_NEAR(m->tangential_model->get_k(), 8.0 * E / (4.0 * (2.0 - nu) * (1.0 + nu)), 1e-9);
        // and the normal stiffness 4/3 E* with E* = E / (2 (1 - nu^2))
        m->compute(c, history.data());
        EXPECT_NEAR(m->Fnormal, 4.0 / 3.0 * E / (2.0 * (1.0 - nu * nu)) * 0.05 * 0.01, 1e-10);
    }
}

// linear_nohistory: F_t = -min(mu F_n, eta_t |v_s|) v_s / |v_s|, no history
TEST_F(GranularModelSuperellipsoidTest, linear_nohistory)
{
    for (double mu : {1.0, 0.05}) {
        auto m = model(fmt::format("hooke 1000.0 50.0 tangential linear_nohistory 0.5 {} damping "
                                   "mass_velocity",
                                   mu));
        EXPECT_EQ(m->size_history, 0);
        Model::Contact c = contact();
        c.vi[1]          = -0.2;
        m->compute(c, history.data());
        EXPECT_NEAR(m->forces[1], std::min(mu * 10.0, 12.5 * 0.2), 1e-14) << mu;
    }
}

// friction on i opposes the sliding of i's surface against j's, is parallel to it and
// within the Coulomb limit, for every tangential model, a fresh contact
TEST_F(GranularModelSuperellipsoidTest, friction_opposes_sliding)
{
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    const char *models[] = {"linear_history",  "linear_history_classic", "mindlin", "mindlin/force",
                            "mindlin_rescale", "mindlin_rescale/force",  "classic"};
    for (int t = 0; t < 2000; t++) {
        const std::string tangential = models[t % 7];
        const double mu              = 0.01 + 0.5 * (1.0 + uni(rng));
        auto m           = model(coefficients(t % 2 ? "hertz" : "hooke", tangential, mu), 1e-3);
        Model::Contact c = contact(0.01 * (1.0 + uni(rng)), 0.05 * (1.2 + uni(rng)));
        double len       = 0.0;
        for (int k = 0; k < 3; k++) {
            c.nx[k] = uni(rng);
            len += c.nx[k] * c.nx[k];
            c.vi[k] = uni(rng);
            c.vj[k] = uni(rng);
        }
        for (double &v : c.nx)
            v /= sqrt(len);
        m->compute(c, history.data());
        double slide[3], ft[3];
        for (int k = 0; k < 3; k++)
            slide[k] = c.vi[k] - c.vj[k];
        const double sn = slide[0] * c.nx[0] + slide[1] * c.nx[1] + slide[2] * c.nx[2];
        double dot = 0.0, nf = 0.0, ns = 0.0;
        for (int k = 0; k < 3; k++) {
            slide[k] -= sn * c.nx[k];
            ft[k] = m->forces[k] - m->Fntot * c.nx[k];
            dot += ft[k] * slide[k];
            nf += ft[k] * ft[k];
            ns += slide[k] * slide[k];
        }
        ASSERT_GT(nf, 0.0) << tangential;
        EXPECT_LT(dot, 0.0) << tangential;
        EXPECT_NEAR(-dot / sqrt(nf * ns), 1.0, 1e-12) << tangential; // antiparallel
        EXPECT_LE(sqrt(nf), mu * std::fabs(m->Fntot) * (1.0 + 1e-12)) << tangential;
    }
}

// rolling sds (with Reff = 0.3 as the rolling radius): i rolls about +y at 2 rad/time:
// vrl = Reff (omega_i - omega_j) x nx = (-0.6, 0, 0), xi_r = vrl dt, F_r = -k_r xi_r -
// gamma_r vrl = (1.2, 0, 0), torque Reff nx x F_r = (0, -0.36, 0) on i (against its spin),
// the opposite on j; at the Coulomb limit mu_r F_n the torque is mu_r F_n Reff (the rolling
// resistance torque of the sds model)
TEST_F(GranularModelSuperellipsoidTest, rolling_sds)
{
    for (double mu_roll : {1.0, 0.01}) {
        auto m           = model(coefficients("hooke", "linear_history", 1.0,
                                              fmt::format("damping mass_velocity rolling sds 100.0 "
                                                                    "1.0 {}",
                                                          mu_roll)));
        Model::Contact c = contact();
        c.omegai[1]      = 2.0;
        m->compute(c, history.data());
        // xi_r = vrl dt, or at the limit the spring of the capped force: -(F_r + gamma_r vrl)
        // / k_r = -(0.1 - 0.6) / 100
        const int h = m->rolling_model->history_index;
        EXPECT_NEAR(history[h], (mu_roll == 1.0) ? -0.006 : 0.005, 1e-16);
        const double torque = (mu_roll == 1.0) ? 0.36 : 0.01 * 10.0 * 0.3;
        EXPECT_NEAR(m->torquesi[1], -torque, 1e-14) << mu_roll;
        EXPECT_NEAR(m->torquesj[1], torque, 1e-14) << mu_roll;
        EXPECT_NEAR(m->fr[0], mu_roll == 1.0 ? 1.2 : 0.1, 1e-14);
    }
}

// twisting about the normal: i spins at 3 rad/time about +z, magtwist = (omega_i - omega_j)
// . nx = -3, xi_tw = -0.03 after a step. sds (k 50, damping 0.5): M = -k xi - d magtwist =
// 3, the torque M nx = (0, 0, -3) on i (against its spin); marshall: k = kt a^2 / 2,
// damping eta_t a^2 / 2, limit 2/3 mu a F_n (Marshall eqs. 32, 44)
TEST_F(GranularModelSuperellipsoidTest, twisting_sds_marshall)
{
    Model::Contact c = contact();
    c.omegai[2]      = 3.0;
    {
        auto m = model(coefficients("hooke", "linear_history", 1.0,
                                    "damping mass_velocity twisting sds 50.0 0.5 1.0"));
        m->compute(c, history.data());
        EXPECT_NEAR(m->magtortwist, 3.0, 1e-14);
        EXPECT_NEAR(m->torquesi[2], -3.0, 1e-14);
        EXPECT_NEAR(m->torquesj[2], 3.0, 1e-14);
    }
    for (double mu : {1.0, 0.1}) {
        auto m = model(
            coefficients("hooke", "linear_history", mu, "damping mass_velocity twisting marshall"));
        m->compute(c, history.data());
        const double a = 0.05, k = 0.5 * 100.0 * a * a, d = 0.5 * 12.5 * a * a;
        const double limit = 2.0 / 3.0 * mu * a * 10.0;
        const double M     = std::min(-k * (-0.03) - d * (-3.0), limit);
        EXPECT_NEAR(m->magtortwist, M, 1e-15) << mu;
        EXPECT_NEAR(m->torquesi[2], -M, 1e-15) << mu;
    }
}

// dmt: F = 4/3 E* a delta - 4 pi gamma Reff, the curvature radius in the pull-off force
TEST_F(GranularModelSuperellipsoidTest, dmt_adhesion)
{
    const double E = 1.0e5, nu = 0.3, gamma = 2.0;
    auto m = model(fmt::format("dmt {} 0.0 {} {} tangential mindlin NULL 0.0 0.5", E, nu, gamma));
    Model::Contact c = contact();
    m->compute(c, history.data());
    const double estar = E / (2.0 * (1.0 - nu * nu));
    EXPECT_NEAR(m->Fnormal, 4.0 / 3.0 * estar * 0.05 * 0.01 - 4.0 * M_PI * gamma * 0.3, 1e-10);
    // the Coulomb limit counts the adhesion twice: mu |F_ne + 2 F_pulloff|
    EXPECT_NEAR(m->normal_model->get_fncrit(),
                std::fabs(m->Fnormal + 2.0 * 4.0 * M_PI * gamma * 0.3), 1e-10);
}

// jkr: its own contact radius a, from the JKR relation delta = a^2 / R - 2 sqrt(pi gamma a /
// E*) (work of adhesion 2 gamma), positive beyond contact, capped at the smaller bounding
// radius (radius_cap); F = 4 E* a^3 / (3 R) - 4 sqrt(pi gamma E* a^3); in contact beyond
// contact while the gap is below 1.2277 (R gamma^2 / E*^2)^(1/3)
TEST_F(GranularModelSuperellipsoidTest, jkr_contact_radius_and_reach)
{
    const double E = 1.0e5, nu = 0.3, gamma = 2.0, R = 0.3;
    const double estar = E / (2.0 * (1.0 - nu * nu));
    auto m =
        model(fmt::format("jkr {} 0.0 {} {} tangential linear_nohistory 0.0 0.5", E, nu, gamma));
    for (double delta : {0.01, 1e-4, -2e-4}) {
        Model::Contact c = contact(delta, 0.05);
        m->compute(c, history.data());
        const double a = m->contact_radius;
        EXPECT_NEAR(a * a / R - 2.0 * sqrt(M_PI * gamma * a / estar), delta, 1e-12) << delta;
        EXPECT_NEAR(m->Fnormal,
                    4.0 * estar * a * a * a / (3.0 * R) -
                        4.0 * sqrt(M_PI * gamma * estar * a * a * a),
                    1e-9 * std::fabs(m->Fnormal))
            << delta;
        c.radius_cap = 0.5 * a;
        m->compute(c, history.data());
        EXPECT_DOUBLE_EQ(m->contact_radius, 0.5 * a);
    }
    const double pulloff = 1.2277228507842888 * cbrt(R * gamma * gamma / (estar * estar));
    EXPECT_NEAR(m->reach(R), pulloff, 1e-15);
    EXPECT_TRUE(m->acts_beyond_contact());
    for (double gap : {0.5 * pulloff, 0.99 * pulloff, 1.01 * pulloff}) {
        const Model::Contact c = contact(-gap, 0.05);
        EXPECT_EQ(m->in_contact(c, true), gap < pulloff) << gap;
        EXPECT_FALSE(m->in_contact(c, false)) << gap;
    }
    EXPECT_TRUE(m->in_contact(contact(1e-6, 0.05), false));
}

// heat: radius 2 k a (T_j - T_i), area h pi a^2 (T_j - T_i), into i
TEST_F(GranularModelSuperellipsoidTest, heat_radius_area)
{
    for (const char *heat : {"radius 3.0", "area 7.0"}) {
        auto m = model(coefficients("hertz", "linear_history", 0.5, std::string("heat ") + heat));
        m->Ti  = 300.0;
        m->Tj  = 350.0;
        m->compute(contact(), history.data());
        const double a = 0.05;
        EXPECT_NEAR(m->dq, heat[0] == 'r' ? 2.0 * 3.0 * a * 50.0 : 7.0 * M_PI * a * a * 50.0, 1e-12)
            << heat;
    }
}

// total force zero by construction (F_j = -F_i); the angular momentum about any point P:
// T_i + T_j + (X_i - P) x F_i + (X_j - P) x F_j = 0 for random contacts, with rolling and
// twisting torques, which act on the two particles as a couple
TEST_F(GranularModelSuperellipsoidTest, angular_momentum_conservation)
{
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    double worst = 0.0;
    auto cross   = [](const double *a, const double *b, double *out) {
        out[0] = a[1] * b[2] - a[2] * b[1];
        out[1] = a[2] * b[0] - a[0] * b[2];
        out[2] = a[0] * b[1] - a[1] * b[0];
    };
    const char *extra[] = {"", "rolling sds 100.0 1.0 0.3", "twisting marshall",
                           "rolling sds 100.0 1.0 0.3 twisting sds 50.0 0.5 0.2"};
    for (int t = 0; t < 2000; t++) {
        auto m = model(coefficients(t % 2 ? "hertz" : "hooke", t % 3 ? "linear_history" : "mindlin",
                                    0.5, std::string(t % 5 ? "" : "limit_damping ") + extra[t % 4]),
                       1e-3);
        Model::Contact c{};
        double xi[3], xj[3], X0[3], len = 0.0;
        for (int k = 0; k < 3; k++) {
            xi[k]         = 2.0 * uni(rng);
            xj[k]         = 2.0 * uni(rng) + (k == 0);
            X0[k]         = 0.5 * (xi[k] + xj[k]) + 0.2 * uni(rng);
            c.nx[k]       = uni(rng);
            c.vi[k]       = uni(rng);
            c.vj[k]       = uni(rng);
            c.omegai[k]   = 3.0 * uni(rng);
            c.omegaj[k]   = 3.0 * uni(rng);
            c.branch_i[k] = X0[k] - xi[k];
            c.branch_j[k] = X0[k] - xj[k];
            len += c.nx[k] * c.nx[k];
        }
        for (double &v : c.nx)
            v /= sqrt(len);
        c.delta            = 1e-4 + 1e-2 * (1.0 + uni(rng));
        c.curvature_radius = 0.5 + 0.4 * uni(rng);
        c.contact_radius   = 0.05 + 0.04 * uni(rng);
        c.radius_cap       = 1.0;
        c.meff             = 1.0 + 0.9 * uni(rng);
        for (int k = 0; k < 3; k++)
            history[k] = 1e-3 * uni(rng);
        m->compute(c, history.data());
        double P[3], Li[3], Lj[3], fj[3], ri[3], rj[3], total[3];
        for (int k = 0; k < 3; k++) {
            P[k]  = 5.0 * uni(rng);
            fj[k] = -m->forces[k];
            ri[k] = xi[k] - P[k];
            rj[k] = xj[k] - P[k];
        }
        cross(ri, m->forces, Li);
        cross(rj, fj, Lj);
        double fmag = 0.0;
        for (int k = 0; k < 3; k++) {
            total[k] = m->torquesi[k] + m->torquesj[k] + Li[k] + Lj[k];
            fmag += m->forces[k] * m->forces[k];
        }
        const double scale = 10.0 * sqrt(fmag) + 1e-300;
        const double err   = sqrt(total[0] * total[0] + total[1] * total[1] + total[2] * total[2]);
        EXPECT_LT(err, 1e-13 * scale);
        worst = std::max(worst, err / scale);
    }
    if (verbose) std::cout << "max relative angular momentum change " << worst << "\n";
}

// what the pair style reads: the curvature is needed by the models that read Reff or the
// contact radius (hertz, viscoelastic, mindlin, rolling, marshall, heat, cohesion), not by
// hooke with mass_velocity and linear_history
TEST_F(GranularModelSuperellipsoidTest, needs_curvature)
{
    EXPECT_FALSE(model(coefficients("hooke", "linear_history", 0.5, "damping mass_velocity"))
                     ->needs_curvature());
    EXPECT_FALSE(
        model(coefficients("hooke", "linear_history", 0.5, "damping velocity"))->needs_curvature());
    for (const char *extra :
         {"", "damping mass_velocity rolling sds 1.0 0.0 0.1",
          "damping mass_velocity twisting marshall", "damping mass_velocity heat area 1.0"})
        EXPECT_TRUE(model(coefficients("hooke", "linear_history", 0.5, extra))->needs_curvature())
            << extra;
    EXPECT_TRUE(
        model(coefficients("hooke", "mindlin", 0.5, "damping mass_velocity"))->needs_curvature());
    EXPECT_TRUE(
        model("dmt 1.0e5 0.0 0.3 1.0 tangential linear_nohistory 0.0 0.5")->needs_curvature());
}

// compute()'s inline path (hooke or hertz, mass_velocity or viscoelastic, linear_history) gives
// the sub-models' results bit for bit: 400 steps of a contact whose normal, overlap, contact
// radius and velocities wander at random (sliding and sticking, the Coulomb cap, steps that do
// not advance the history, a zero history under the cap), for pairs and walls, with and
// without limit_damping; the other models take the sub-models' path
TEST_F(GranularModelSuperellipsoidTest, inline_path_equals_sub_models)
{
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int capped = 0, rotated = 0;
    for (const char *normal : {"hooke", "hertz"})
        for (const char *damping : {"mass_velocity", "viscoelastic"})
            for (const char *extra : {"", " limit_damping"})
                for (auto type : {LAMMPS_NS::Granular_NS::PAIR, LAMMPS_NS::Granular_NS::WALL}) {
                    const std::string args = coefficients(
                        normal, "linear_history", 0.3, std::string("damping ") + damping + extra);
                    auto fast = model(args);
                    std::vector<double> fast_history(history);
                    auto general = model(args);
                    ASSERT_EQ(fast->inline_path, 1) << args;
                    fast->contact_type = general->contact_type = type;
                    // the history after the sub-models' path: one tangential model, first
                    ASSERT_EQ(general->tangential_model->history_index, 0);

                    Model::Contact c = contact();
                    double n[3]      = {0.0, 0.0, -1.0};
                    for (int step = 0; step < 400; step++) {
                        for (int k = 0; k < 3; k++)
                            n[k] += 0.05 * u(rng);
                        const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
                        for (int k = 0; k < 3; k++) {
                            c.nx[k]       = n[k] / len;
                            c.vi[k]       = 0.3 * u(rng);
                            c.vj[k]       = 0.3 * u(rng);
                            c.branch_i[k] = 0.2 * u(rng) - c.nx[k];
                            c.branch_j[k] = 0.2 * u(rng) + 0.8 * c.nx[k];
                        }
                        c.delta          = 0.01 * (1.0 + u(rng));
                        c.contact_radius = 0.05 * (1.1 + u(rng));
                        c.meff           = 0.5 + 0.4 * u(rng);
                        // the setup of a run, with a history that is zero at first
                        const int update = (step % 13 == 0) ? 0 : 1;
                        fast->history_update = general->history_update = update;

                        const double before[3] = {history[0], history[1], history[2]};
                        fast->compute(c, fast_history.data());
                        general->compute_sub_models(c, history.data());
                        const std::string where =
                            fmt::format("{}, type {}, step {}", args, static_cast<int>(type), step);
                        for (int k = 0; k < 3; k++) {
                            ASSERT_EQ(fast->forces[k], general->forces[k]) << where;
                            ASSERT_EQ(fast->fs[k], general->fs[k]) << where;
                            ASSERT_EQ(fast->torquesi[k], general->torquesi[k]) << where;
                            if (type == LAMMPS_NS::Granular_NS::PAIR)
                                ASSERT_EQ(fast->torquesj[k], general->torquesj[k]) << where;
                            ASSERT_EQ(fast_history[k], history[k]) << where;
                        }
                        ASSERT_EQ(fast->Fnormal, general->Fnormal) << where;
                        ASSERT_EQ(fast->Fntot, general->Fntot) << where;
                        const double ft = std::sqrt(general->fs[0] * general->fs[0] +
                                                    general->fs[1] * general->fs[1] +
                                                    general->fs[2] * general->fs[2]);
                        if (ft > 0.0 && std::fabs(ft - 0.3 * std::fabs(general->Fntot)) <
                                            1e-12 * ft)
                            capped++;
                        const double normal_part = before[0] * c.nx[0] + before[1] * c.nx[1] +
                                                   before[2] * c.nx[2];
                        if (update && normal_part != 0.0) rotated++;
                    }
                }
    // both branches were taken often: the Coulomb cap and the history rotation
    EXPECT_GT(capped, 1000);
    EXPECT_GT(rotated, 1000);

    // the models beyond the inline path
    for (const char *other :
         {"hooke 1000.0 50.0 tangential linear_history_classic 100.0 0.5 0.3",
          "hertz/material 1.0e6 0.5 0.3 tangential linear_history 100.0 0.5 0.3",
          "hertz/material 1.0e6 0.5 0.3 tangential mindlin NULL 0.5 0.3",
          "hooke 1000.0 0.5 tangential linear_history 100.0 0.5 0.3 damping tsuji",
          "hooke 1000.0 50.0 tangential linear_history 100.0 0.5 0.3 rolling sds 1.0 0.0 0.1",
          "hooke 1000.0 50.0 tangential linear_history 100.0 0.5 0.3 twisting marshall",
          "hooke 1000.0 50.0 tangential linear_history 100.0 0.5 0.3 heat area 1.0"})
        EXPECT_EQ(model(other)->inline_path, 0) << other;
}

int main(int argc, char **argv)
{
    MPI_Init(&argc, &argv);
    ::testing::InitGoogleMock(&argc, argv);
    if ((argc > 1) && (strcmp(argv[1], "-v") == 0)) verbose = true;
    int rv = RUN_ALL_TESTS();
    MPI_Finalize();
    return rv;
}
